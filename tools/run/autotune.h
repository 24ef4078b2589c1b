/* autotune.h: the controller's settings derived from the robot (preset "auto").
 *
 * The design rule, its equations and the bound behind each value: docs/tuning.md.
 * Inputs: N, link mass m, length 2l, width 2w, mu_t, mu_n, g, the control period Tc
 * and the torque limit tau_max (and the gait shape alpha, beta, the omega limits).
 * tau_max is clipped to the torque frame's SW_MAX_TORQUE (what the plant can receive).
 * Outputs, each only where the scenario left it NaN:
 *   kd = KD_MARGIN 2 J / Tc, J = N I / (4 (N - 1)), I = m ((2l)^2 + (2w)^2) / 12
 *   kp = tau_g / (EPS alpha), tau_g = n_h^2 mu_n m g l, n_h = min(N / 2, pi / beta)
 *   omega0 from a speed model v(omega) the function calibrates by short runs of the
 *   closed loop in this process, k_omega = 1 / (omega0 dv/domega), ki_omega =
 *   2 k_omega / T0 (T0 = 2 pi / omega0); k_gamma = c 1.5 / (kappa L) (kappa: path
 *   curvature per rad of bias, calibrated; L = 2 l N) and the heading filter d T0, (c, d)
 *   from closed-loop 90 deg turn trials ((1, 1/2) first); gamma_max = min(pi / 6,
 *   max((tau_max - tau_g) / (2 kp), k_gamma pi / 4)); no start ramp; speed_cmd_max = the
 *   feasible top speed v_top = min(gait's speed at omega_top, SW_MAX_SPEED).
 * The analytic part (kd, kp, the ground's demand) is also computed for every other
 * preset, to name the likely cause when a run cannot follow (run_follow_check). */
#ifndef SNAKE_RUN_AUTOTUNE_H
#define SNAKE_RUN_AUTOTUNE_H

#include <jansson.h>

#include "scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The robot's analytic figures (no simulation). */
typedef struct {
    double J;          /* effective inertia of one joint's fastest mode, kg m^2        */
    double kd_max;     /* sampled PD loop's stability limit 2 J / Tc, N m s/rad         */
    double n_h;        /* links in half a body wave, min(N / 2, pi / beta)             */
    double tau_g;      /* the ground's demand n_h^2 mu_n m g l, N m                    */
    double kp_need;    /* tau_g / (EPS alpha): the wave within EPS of its amplitude    */
    double body_length;/* L = 2 l N, m                                                 */
} run_robot_figures;

void run_robot_figures_of(const scn_scenario *s, run_robot_figures *f);

/* Preset "auto": fills the derived settings (those still NaN), s->derived (every
 * value and its bound) and, for a robot or command that cannot work,
 * s->infeasible.  Called by run_fill_defaults with the library defaults filled for
 * tau_max and the omega limits.  Returns 0, or -1 when a calibration run failed
 * (message in s->infeasible). */
int run_autotune(scn_scenario *s);

#ifdef __cplusplus
}
#endif
#endif
