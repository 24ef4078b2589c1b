/* _glue.h: C helpers of the Python package (see _glue.c). */
#ifndef SNKPY_GLUE_H
#define SNKPY_GLUE_H

#include "snake/kernel.h"
#include "snakectl/controller.h"
#include "snakeplant/range_sensor.h"

/* Steps count robots that share model m.  Robot r, when active is NULL or active[r]
 * is not 0, gets joint torques tau[r*(N-1)..] (tau NULL: keeps d[r]->tau), then
 * substeps steps of h with integrator integ (stopping at the first warning).  For every
 * robot, q, qd (count x (N+2)), comd (count x 2, centre-of-mass velocity) and status
 * (count, sk_status) receive the state; each may be NULL.  Returns the number of
 * robots with a warning. */
int snkpy_batch_step(const sk_model *m, sk_data *const *d, int count, const double *tau,
                     const unsigned char *active, int substeps, double h, int integ, double *q,
                     double *qd, double *comd, int *status);

/* The controller's input from the plant's truth, as snake-run's direct link makes it:
 * phi_i = theta_i - theta_{i+1}, IMU yaw (wrapped) and rate of link imu_link (1-based),
 * centre-of-mass velocity, the commands; every input fresh. */
void snkpy_sense(const sk_model *m, const sk_data *d, int imu_link, double heading_cmd,
                 double speed_cmd, int start, sc_input *in);

/* One control period in closed loop: sense, sc_step, apply out->tau, substeps kernel
 * steps.  Returns the sk_status after the steps. */
int snkpy_closed_loop(const sk_model *m, sk_data *d, sc_ctrl *c, int imu_link,
                      double heading_cmd, double speed_cmd, int start, int substeps, double h,
                      int integ, sc_output *out);


/* The tracking environment's observation of count robots (python/snake/envs.py):
 * row r of obs (2(N-1) + 6 floats) = [phi (wrapped to [-pi, pi]), phi rates, sin e,
 * cos e, v_par, v_perp, mean link rate, v_d] for commands cmd[2r] (heading, rad) and
 * cmd[2r+1] (speed, m/s), e = wrap(heading - mean link angle), v_par/v_perp the
 * centre-of-mass velocity along/across the heading; NaN becomes 0, beyond +-big becomes
 * +-big, then each entry is clipped to [lo, hi].  err, vpar, vperp (count, may be NULL)
 * get e, v_par, v_perp unclipped. */
void snkpy_track_observe(const sk_model *m, sk_data *const *d, int count, const double *cmd,
                         const double *lo, const double *hi, double big, float *obs,
                         double *err, double *vpar, double *vperp);
/* The navigation environment's step: periods closed-loop control periods (as
 * snkpy_closed_loop, start only in the first) with the commands held, the smallest
 * body-obstacle clearance after any of them into *min_clear (INFINITY without
 * obstacles), then, when the plant is still sound, one scan of sensor into ranges.
 * Returns the sk_status. */
int snkpy_nav_step(const sk_model *m, sk_data *d, sc_ctrl *c, int imu_link,
                   double heading_cmd, double speed_cmd, int start, int periods, int substeps,
                   double h, int integ, const sp_circle *obs, int n_obs, double *min_clear,
                   sp_range_sensor *sensor, double *ranges, sc_output *out);

#endif
