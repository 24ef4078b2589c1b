/* snakenav/guidance.h: the virtual target (paper section IV.C) and the commands toward it.
 *
 *   v = v_max clamp(d / lead, v_min_frac, 1) max(1 - |e| / turn_slow, v_turn_frac)
 *
 * d: robot to target, m; lead = v_max lead_time; e = heading_cmd - heading, rad.  Offsets
 * are + to the left of the leg.  The rules and their reasons: docs/nav.md, "Guidance rules". */
#ifndef SNAKENAV_GUIDANCE_H
#define SNAKENAV_GUIDANCE_H

#include "msg.h"
#include "ptem.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double v_max;       /* target speed and speed-command limit, m/s                    */
    double lead_time;   /* Delta t: the target runs up to v_max Delta t ahead, s        */
    double slack;       /* beyond the lead the target slows to a stop over this, m     */
    double offset_step; /* lateral search step around restricted areas, m              */
    double offset_max;  /* largest lateral offset, m                                    */
    double bend_extra;  /* extra offset beyond the restricted boundary, m              */
    double los_step;    /* sampling of line-of-sight checks, m                          */
    double v_min_frac;  /* speed-command floor, fraction of v_max (turning needs speed) */
    double aim_min;     /* closer than this to the target, the heading command is held  */
    double proximity;   /* waypoint proximity radius, m (for the end point search)      */
    double turn_slow;   /* heading error at which the speed factor reaches its floor,
                           rad (0: no slowing in turns)                                 */
    double v_turn_frac; /* that floor, fraction of the speed command                    */
    double approach_in;    /* missed approach: robot this close to the waypoint ...     */
    double approach_angle; /* ... with the waypoint this far off its heading, rad ...   */
    double approach_out;   /* ... goes straight until this far from it, m (0: never)    */
    double pass_lead;      /* the target may run this far past an intermediate waypoint
                              onto the next leg before the robot has reached it, m      */
    double ref_back;       /* judge the missed approach this far behind the steered
                              pose along its heading, m (default 0)                     */
    double aim_hold;       /* a target on the path closer than this to the steered point
                              is aimed at along the path's bearing there, not by atan2
                              of the short (or backward) vector to it, m (0: never)      */
    double pass_tol;       /* the target runs past an intermediate waypoint only while the
                              robot's heading line passes within this of the waypoint
                              ahead of it (or the robot is within pass_near of it), m
                              (0: no such check)                                         */
    double pass_near;      /* see pass_tol, m                                            */
    double los_near;       /* a robot this close to the target judges line of sight from
                              the target's place, m (0: always from the robot)           */
} sn_guide_cfg;

/* What the last step did (bits). */
#define SN_G_BENT     (1u << 0) /* target offset from the leg around a restricted area */
#define SN_G_SLOWED   (1u << 1) /* target slowed because the robot lags               */
#define SN_G_WAIT_LAG (1u << 2) /* target stopped: robot too far behind              */
#define SN_G_WAIT_LOS (1u << 3) /* target stopped: no line of sight to the next point */
#define SN_G_BLOCKED  (1u << 4) /* no free point at any offset: target stopped       */
#define SN_G_AT_END   (1u << 5) /* target at the leg's end                           */
#define SN_G_END_BLOCKED (1u << 6) /* the waypoint's proximity circle is all restricted */
#define SN_G_GO_OUT   (1u << 7) /* missed approach: straight out, to come back aligned */
#define SN_G_PASS_HELD (1u << 8) /* held at (or short of) an intermediate waypoint: the
                                    robot is not lined up with it (pass_tol)            */

typedef struct {
    double a[2], b[2];   /* leg: from a to waypoint b, m                 */
    double s;            /* progress of the nominal point along the leg, m */
    double offset;       /* lateral offset of the target (+ left), m     */
    double side;         /* bend side: +1 left, -1 right, 0 none yet     */
    double target[2];    /* the virtual target, m                        */
    double heading_cmd;  /* last heading command, rad                    */
    int have_heading;    /* heading_cmd valid                            */
    unsigned flags;      /* SN_G_* of the last step                      */
    int waiting;         /* stopped for the robot (hysteresis state)     */
    int go_out;          /* missed approach in progress                  */
    double c[2];         /* the waypoint after b, when has_c             */
    int has_c;
    int no_pass;         /* after a missed approach: stop at b           */
} sn_guide;

/* Defaults for v_max: lead_time 3 s, slack 0.3 m, offset_step 0.01 m, offset_max 1.5 m,
 * bend_extra 0.05 m, los_step 0.01 m, v_min_frac 0.5, aim_min 0.03 m, proximity 0.1 m,
 * turn_slow 0.6 rad, v_turn_frac 0.3, approach_in 0.5 m, approach_angle 80 deg,
 * approach_out 0.9 m, pass_lead 0.45 m, aim_hold 0.1 m, pass_tol 0.05 m, pass_near 0.15 m,
 * los_near 0.15 m. */
void sn_guide_cfg_default(sn_guide_cfg *cfg, double v_max);

/* Starts a leg a -> b with the target at a (no next waypoint). */
void sn_guide_leg(sn_guide *g, const double a[2], const double b[2]);
/* The waypoint after b (NULL: b is the last): the target passes b onto b -> c. */
void sn_guide_set_next(sn_guide *g, const double c[2]);
/* b reached: the leg becomes b -> c, the target keeps its place; c_next is the waypoint
 * after c (NULL: none). */
void sn_guide_advance(sn_guide *g, const double c_next[2]);

/* One step of dt s for the steered pose p and the map (n Gaussians, threshold fr); returns
 * SN_G_* flags.  The target's progress grows by v_max dt, times 1 - (d - lead) / slack for
 * d > lead (0 below 5 %, until back at 25 %), up to the waypoint, or pass_lead past an
 * intermediate one while the robot is lined up with it (pass_tol, pass_near), and only to
 * a point outside A_r (offset up to +-offset_max, bend_extra clear) in line of sight
 * (los_step, los_near).  heading_cmd = p->heading + wrap(bearing to the target), rad: the
 * path's bearing within aim_hold, held within aim_min, p->heading while a missed approach
 * (approach_in, approach_angle, approach_out) goes straight out.  speed_cmd = v <= v_max. */
unsigned sn_guide_step(sn_guide *g, const sn_guide_cfg *cfg, const sn_pose *p,
                       const sn_gauss *gs, int n, double fr, double dt,
                       double *heading_cmd, double *speed_cmd);

/* The free point where a leg ending at b stops (b itself, or the nearest free point of its
 * proximity circle as seen from `from`); returns 0, or -1 when there is none. */
int sn_guide_end_point(const sn_guide_cfg *cfg, const sn_gauss *gs, int n, double fr,
                       const double b[2], const double from[2], double out[2]);

/* Angle a wrapped to (-pi, pi], rad. */
double sn_wrap(double a);

#ifdef __cplusplus
}
#endif
#endif
