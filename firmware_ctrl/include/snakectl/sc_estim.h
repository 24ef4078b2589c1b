/* sc_estim.h: heading and forward-speed estimation from the robot's sensors only.
 *
 * Inputs: the IMU yaw of one link (wrapped to (-pi, pi] by the sensor), the joint
 * angles phi_i = theta_i - theta_{i+1}, and the body (centre-of-mass) velocity in
 * the world frame.
 *  - The yaw is unwrapped by counting whole turns: a jump of more than pi between two
 *    samples is a crossing of +-180 deg (at 2 ms and any plausible yaw rate the true
 *    change is far below pi).  The count is an integer, so the estimate does not
 *    drift however many turns the robot makes.
 *  - Absolute link angles (0-based k, IMU link m): theta_k = theta_m - sum_{j=m}^{k-1}
 *    phi_j for k > m, theta_m + sum_{j=k}^{m-1} phi_j for k < m.  Their mean, the
 *    heading theta_bar (paper section III.A), in closed form:
 *      theta_bar = theta_m + (1/N) (sum_{j<m} (j+1) phi_j - sum_{j>=m} (N-1-j) phi_j)
 *  - Forward speed v_t = v . (cos theta_bar, sin theta_bar): the body velocity
 *    projected on the heading (docs/design.md; the paper's J^t q-dot).
 *  - Optional first-order low-pass on each (time constant tc, 0 = none), backward
 *    Euler: y += a (x - y), a = Tc / (tc + Tc); started at the first sample.  The
 *    gait makes both signals oscillate at 2 omega; the filter trades that ripple for
 *    lag in the outer loop.  The projection uses the unfiltered heading. */
#ifndef SC_ESTIM_H
#define SC_ESTIM_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint8_t n_links;     /* N                                                   */
    uint8_t imu_link;    /* 0-based index m of the IMU link                     */
    float a_heading;     /* low-pass coefficients, 1 = no filter                */
    float a_speed;
    float yaw_last;      /* last wrapped yaw sample, rad                        */
    int32_t turns;       /* whole turns added by the unwrapping                 */
    float heading_raw;   /* unfiltered theta_bar, rad                           */
    float heading;       /* filtered theta_bar, rad (continuous)                */
    float speed;         /* filtered v_t, m/s                                   */
    bool have_yaw;       /* a yaw sample has been seen                          */
    bool have_est;       /* heading and speed hold values                       */
} sc_estim;

/* imu_link is 1-based as in sc_config; tc in s (0 = none), period Tc > 0. */
void sc_estim_init(sc_estim *e, uint8_t n_links, uint8_t imu_link, float period,
                   float heading_tc, float speed_tc);
void sc_estim_reset(sc_estim *e);
/* Feed a yaw sample; returns the continuous yaw of the IMU link. */
float sc_estim_yaw(sc_estim *e, float yaw_wrapped);
/* Continuous yaw of the IMU link (0 before the first sample). */
float sc_estim_yaw_cont(const sc_estim *e);
/* Absolute link angles theta[0..N-1] from the IMU link's angle and the joints. */
void sc_estim_link_angles(const sc_estim *e, float theta_imu, const float phi[],
                          float theta[]);
/* theta_bar from the IMU link's angle and the joints (closed form above). */
float sc_estim_mean_angle(const sc_estim *e, float theta_imu, const float phi[]);
/* One period (after sc_estim_yaw): heading and speed from the held joint angles and
 * velocity; updates e->heading and e->speed. */
void sc_estim_step(sc_estim *e, const float phi[], const float vel[2]);

#endif
