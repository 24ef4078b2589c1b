/* snake/kernel.h: planar N-link snake robot forward dynamics (the plant).
 *
 * A constant model (sk_model: sizes and parameters) and a mutable data struct
 * (sk_data: state, inputs, outputs, workspace) allocated once; stepping never
 * allocates.  Featherstone's articulated-body algorithm in planar spatial algebra
 * (3-vectors [w, vx, vy]), three O(N) passes (paper eqs. 1, 2, 4).
 *
 * Conventions (paper section II, docs/design.md "The model"):
 *  - links 1..N, link 1 = tail, link N = head; arrays are 0-based (index i-1).
 *  - q = [x, y, theta_1 .. theta_N]  (N+2): (x, y) is the tail tip P1, the rear end
 *    of link 1; theta_i are absolute link angles (rad) from the world x axis.
 *    Link i's centre is P1 + sum_{j<i} 2 l_j e_j + l_i e_i, e_j = (cos theta_j, sin theta_j).
 *  - joint i (i = 1..N-1) joins the front end of link i to the rear end of link i+1;
 *    joint angle phi_i = theta_i - theta_{i+1} (eq. 8).  Torque tau_i acts +tau_i on
 *    link i and -tau_i on link i+1, so a positive tau_i drives phi_i up.
 *  - external wrenches are per link, world frame, about / at the link centre:
 *    fext[3 i + 0] = torque n_z (N m), [3 i + 1] = f_x (N), [3 i + 2] = f_y (N).
 *  - SI units and radians throughout.
 */
#ifndef SNAKE_KERNEL_H
#define SNAKE_KERNEL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SK_MIN_LINKS 2
#define SK_MAX_LINKS 4096

/* Ground friction models (applied at each link centre, in the link frame). */
typedef enum {
    SK_FRICTION_NONE = 0,
    SK_FRICTION_COULOMB = 1, /* f = -m g [mu_t sgn_eps(v_t), mu_n sgn_eps(v_n)]  (eq. 3) */
    SK_FRICTION_VISCOUS = 2  /* f = -[c_t v_t, c_n v_n]                                   */
} sk_friction;

/* Integrators of sk_step.  RK4: classic 4th order (the reference).  EULER: semi-implicit
 * (symplectic) Euler, qd += h qdd; q += h qd.  IMPLICIT: EULER with the friction's
 * velocity Jacobian taken implicitly (qdd from (M + h J^T D J) qdd = F(q, qd), D = -df/dv
 * per link centre), extrapolated from two half steps and one full step: second order,
 * 3 forward-dynamics calls, damps the friction at steps far above v_eps / (mu g).
 * ROSENBROCK: a two-stage Rosenbrock W-method (ROS2, g = 1 - 1/sqrt 2: second order,
 * L-stable) on the velocities at the step's midpoint position q + h qd / 2, both stages
 * solved with one set of articulated inertias, M + g h J^T D J (the second reruns only
 * the velocity terms, the bias and the solve), then q += h (qd + qd_new) / 2. */
typedef enum { SK_RK4 = 0, SK_EULER = 1, SK_IMPLICIT = 2, SK_ROSENBROCK = 3 } sk_integrator;

/* Constant model.  Per-link arrays have N entries.  Fill through sk_model_new (paper's
 * robot as defaults), change fields, then call sk_model_finish to derive and check. */
typedef struct {
    int n;                /* number of links N (SK_MIN_LINKS..SK_MAX_LINKS)          */
    double *mass;         /* (N) link mass m_i, kg                                   */
    double *half_len;     /* (N) half-length l_i, m (link length 2 l_i)              */
    double *half_wid;     /* (N) half-width w_i, m (link width 2 w_i)                */
    double *mu_t;         /* (N) Coulomb coefficient along the link                  */
    double *mu_n;         /* (N) Coulomb coefficient across the link                 */
    double *c_t;          /* (N) viscous coefficient along the link, N s/m           */
    double *c_n;          /* (N) viscous coefficient across the link, N s/m          */
    double *inertia;      /* (N) derived: m (4 l^2 + 4 w^2) / 12 about the centre    */
    double gravity;       /* g, m/s^2                                                */
    double v_eps;         /* velocity scale of the regularised sign, m/s             */
    sk_friction friction; /* which ground model                                      */
    double runaway_speed; /* |qd| component limit for SK_WARN_RUNAWAY (default 1e3;
                             +inf: no check); positive                             */
} sk_model;

/* Numerical trouble, recorded with where it happened (never silently propagated). */
typedef enum {
    SK_OK = 0,
    SK_WARN_NONFINITE = 1, /* NaN or Inf in q, qd or qdd                       */
    SK_WARN_RUNAWAY = 2    /* a speed beyond sk_model.runaway_speed            */
} sk_status;

typedef struct {
    sk_status code;  /* first problem seen; SK_OK when none                         */
    long step;       /* step count at which it was seen                             */
    int link;        /* 1-based link whose coordinate was bad; 0 for x, y (base)    */
} sk_warning;

typedef struct sk_workspace sk_workspace; /* private to the kernel */

/* Mutable data: state, inputs and outputs, and the workspace. */
typedef struct {
    double t;             /* simulated time, s                                        */
    long step;            /* steps taken by sk_step                                   */
    double *q;            /* (N+2) generalized coordinates                            */
    double *qd;           /* (N+2) their rates                                        */
    double *qdd;          /* (N+2) output of sk_forward                               */
    double *tau;          /* (N-1) joint torques, input, N m                          */
    double *fext;         /* (3N)  external link wrenches, input (see header comment) */
    double *ffric;        /* (3N)  friction wrenches of the last sk_forward, output   */
    sk_warning warn;      /* first numerical problem, if any                          */
    sk_workspace *ws;     /* scratch for the passes and the integrators               */
} sk_data;

/* Model with the paper's robot (N links: m 0.1 kg, 2l 0.16 m, 2w 0.05 m, mu_t 0.05,
 * mu_n 0.5, g 9.81, Coulomb friction, runaway_speed 1e3).  NULL on bad n or out of memory. */
sk_model *sk_model_new(int n);
void sk_model_free(sk_model *m);
/* Derives inertia and checks every parameter; returns 0, or -1 with a one-line
 * message naming the parameter (and link) in err. */
int sk_model_finish(sk_model *m, char *err, size_t errlen);

/* Data for a finished model: state zero (straight along +x, tail tip at the origin). */
sk_data *sk_data_new(const sk_model *m);
void sk_data_free(sk_data *d);
/* Zero state, inputs, time, step count and warning. */
void sk_reset(const sk_model *m, sk_data *d);

/* Ground friction wrenches for the current q, qd into d->ffric. */
void sk_friction_eval(const sk_model *m, sk_data *d);

/* Forward dynamics: qdd from q, qd, tau, fext and (per m->friction) ground friction. */
void sk_forward(const sk_model *m, sk_data *d);

/* Forward dynamics with the friction's velocity Jacobian taken implicitly over a step h
 * (s, >= 0): qdd from (M + h J^T D J) qdd = F(q, qd), D = -df/dv_c (2x2 per link centre,
 * positive semi-definite), F the forces of sk_forward; h = 0 or no friction: sk_forward's
 * qdd.  The acceleration of one linearly implicit Euler step of h (SK_IMPLICIT). */
void sk_forward_damped(const sk_model *m, sk_data *d, double h);

/* Articulated-body algorithm alone: qdd for given q, qd, tau and total external
 * wrenches wext (3N, friction included by the caller).  No allocation. */
void sk_aba(const sk_model *m, sk_workspace *ws, const double *q, const double *qd,
            const double *tau, const double *wext, double *qdd);

/* One fixed step of length h; tau and fext are held over the step, friction is
 * re-evaluated at every stage.  d->ffric keeps its value at the start of the step
 * (ROSENBROCK: at its first stage, q + h qd / 2 and qd), and d->qdd too (RK4, EULER) or
 * the step's (qd_new - qd) / h (IMPLICIT, ROSENBROCK).  Returns the
 * d->warn.code after the step (SK_OK when the state is finite and bounded). */
sk_status sk_step(const sk_model *m, sk_data *d, double h, sk_integrator integ);

/* Default step (s), chosen by the convergence study in docs/kernel-step.md:
 * RK4 0.25 ms, semi-implicit Euler 0.0625 ms, IMPLICIT 1 ms, ROSENBROCK 1 ms (all divide
 * 1 ms and 2 ms). */
double sk_default_dt(sk_integrator integ);

/* Diagnostics for the current q, qd.  They keep every link's centre state in d's
 * workspace (recomputed when q, qd or a half length changes): not for one sk_data from
 * two threads at once. */
double sk_kinetic_energy(const sk_model *m, const sk_data *d);
void sk_momentum(const sk_model *m, const sk_data *d, double p[2], double *lz); /* about origin */
void sk_com(const sk_model *m, const sk_data *d, double com[2], double comd[2]);
/* Link i (0-based) centre pose: x, y, theta, and its velocity vx, vy, omega. */
void sk_link_pose(const sk_model *m, const sk_data *d, int i, double pose[3], double vel[3]);
/* All link centres: xy (2N) and velocities (2N); either may be NULL. */
/* Every link's centre state, SK_LINK_STATE doubles per link i from SK_LINK_STATE i: x, y,
 * theta, vx, vy, omega (the values of sk_link_pose), cos theta, sin theta (libm's), from
 * the workspace's cache: valid until q, qd or the model changes, or d is freed. */
#define SK_LINK_STATE 8
const double *sk_link_states(const sk_model *m, const sk_data *d);
void sk_link_centres(const sk_model *m, const sk_data *d, double *xy, double *vxy);

/* Human-readable text of a warning: "non-finite state at step 123, link 4". */
const char *sk_warning_str(const sk_warning *w, char *buf, size_t len);


/* ---- Inverse dynamics, mass matrix, Jacobians (kernel/src/inverse.c) ----
 * All O(N) per call except where noted, no allocation; q, qd, qdd are (N+2), in the
 * coordinates above; gf are generalized forces (N+2) dual to q:
 *   gf = M(q) qdd + b(q, qd) - Q_ext(wext),
 * gf[0], gf[1] the force on the tail tip P1 (N), gf[2 + i] the moment conjugate to
 * theta_{i+1} (N m).  A chain driven by joint torques tau alone has
 *   gf = [0, 0, tau_1, tau_2 - tau_1, ..., -tau_{N-1}]. */

/* Recursive Newton-Euler: gf for q, qd (NULL: zero), qdd and total external link
 * wrenches wext (3N, as fext, friction included by the caller; NULL: none). */
void sk_rnea(const sk_model *m, sk_workspace *ws, const double *q, const double *qd,
             const double *qdd, const double *wext, double *gf);
/* Splits gf into joint torques tau (N-1; tau_i = minus the moment the joint transmits
 * to the links ahead of it) and the wrench base = [f_x, f_y, n_z] the tail tip would
 * need from outside (zero when gf is due to joint torques alone).  Either may be NULL. */
void sk_gf_to_torques(const sk_model *m, const double *gf, double *tau, double base[3]);
/* Inverse of sk_forward: the torques tau (N-1) and base wrench (3) that give qdd at
 * d->q, d->qd with d->fext and the model's friction (evaluated into d->ffric).
 * sk_inverse(m, d, qdd_of_sk_forward, tau, base) returns d->tau and base = 0. */
void sk_inverse(const sk_model *m, sk_data *d, const double *qdd, double *tau,
                double base[3]);
/* Joint-space mass matrix M(q), (N+2) x (N+2) row-major, symmetric positive definite:
 * kinetic energy = qd^T M qd / 2.  N+2 RNEA passes with unit accelerations: O(N^2). */
void sk_mass_matrix(const sk_model *m, sk_workspace *ws, const double *q, double *M);
/* Jacobian of link idx's (0-based) centre pose [x, y, theta] w.r.t. q: 3 x (N+2)
 * row-major, so [vx, vy, omega] of sk_link_pose = jac qd.  Nothing written on bad idx. */
void sk_link_jacobian(const sk_model *m, const double *q, int idx, double *jac);
/* All of them stacked: 3N x (N+2) row-major (rows 3i..3i+2 are link i's). O(N^2). */
void sk_link_jacobians(const sk_model *m, const double *q, double *jac);

#ifdef __cplusplus
}
#endif
#endif
