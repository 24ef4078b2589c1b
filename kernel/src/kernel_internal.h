/* kernel_internal.h: the kernel's private workspace layout, shared by its sources. */
#ifndef SNAKE_KERNEL_INTERNAL_H
#define SNAKE_KERNEL_INTERNAL_H

#include "snake/kernel.h"

/* Per-link scratch of the three ABA passes.  Every spatial quantity of link i is
 * expressed in the inertial frame F_i whose origin is the link's rear end P_i (the
 * joint to its parent, P_1 = tail tip) with axes parallel to the world axes, so that
 * moving between neighbouring frames is a pure translation (no rotation). */
typedef struct {
    double c, s;        /* cos, sin theta_i                                          */
    double rx, ry;      /* P_{i+1} - P_i = 2 l_i e_i (the child's joint from P_i)    */
    double cb1, cb2;    /* velocity-product acceleration c_i = [0, cb1, cb2]         */
    double vcx, vcy;    /* centre velocity (world)                                   */
    double vd;          /* v(P_i) . (C_i - P_i), for the bias moment                 */
    double zt, zn;      /* friction slip along/across: regularised signs (Coulomb) or
                           velocities (viscous)                                      */
    double dzt, dzn;    /* implicit step, Coulomb: slopes sgn_eps' of zt, zn          */
    double ia[6];       /* rigid-body inertia [I00 I01 I02 I11 I12 I22] at P_i (pass 1;
                           I11 I12 I22 only with the implicit step's damping)         */
    double pa[3];       /* bias force [n, fx, fy] at P_i (pass 1)                    */
    double ud;          /* (joint force - S^T p^A) / D, D = S^T I^A S                 */
    double h, kb, kc;   /* pass 3 gains: a0 + psidd = ud - kb a1' - kc a2' + h a0    */
    /* SK_ROSENBROCK: what its second stage reuses of the first (same q, same damping) */
    double vt, vn;      /* centre velocity along / across the link, first stage       */
    double kt, kn;      /* the damping g h D in the link frame (Coulomb: g h mu m g
                           sgn_eps'(v); viscous: g h c)                               */
    double ft, fn;      /* friction along / across at the first stage (its force is
                           -(ft, fn) in the link frame)                                */
    double et, en;      /* fext's force in the link frame                             */
    double id, sa;      /* 1 / D and s of pass 2                                      */
    double ba, ca;      /* U's translational part (b, c) of pass 2                    */
    double d2, e2, f2;  /* I^a's lower 2x2 block of pass 2                            */
    /* SK_IMPLICIT: its two damped solves at the step's start (h / 2 and h) as the two
     * lanes [2] of one pass: ia, pa, ud, h, kb, kc above, per lane */
    double ia2[6][2], pa2[3][2], ud2[2], hg2[2], kb2[2], kc2[2];
} sk_link_ws;

struct sk_workspace {
    int n;              /* links the workspace was made for                          */
    sk_link_ws *link;   /* (N)                                                       */
    double *wext;       /* (3N) total external wrench of sk_forward (fext + friction) */
    double *q0, *qd0;   /* (N+2) RK4: state at the start of the step                 */
    double *qs, *qds;   /* (N+2) RK4: stage state                                    */
    double *dq, *dqd;   /* (N+2) RK4: weighted sum of stage slopes                   */
    double *acc;        /* (N+2) RK4: stage acceleration                             */
    double *diag_key;   /* (3N+4) diagnostics: the q, qd and half lengths diag_cs is of */
    double *diag_cs;    /* (8N) link centre states (sk_link_states)                  */
    int diag_valid;     /* diag_key holds a state (0 after sk_data_new)              */
    double base_inv[6]; /* SK_ROSENBROCK: the base's 3x3 inverse [00 01 02 11 12 22]  */
};

/* Forward dynamics at an arbitrary state (the integrators' stages): friction (per
 * m->friction) is evaluated from q, qd and written to ffric (3N) when ffric is not
 * NULL; qdd (N+2) gets the accelerations.  No allocation. */
void sk__forward_at(const sk_model *m, sk_workspace *ws, const double *q, const double *qd,
                    const double *tau, const double *fext, double *ffric, double *qdd);

/* The same with the friction's velocity Jacobian taken implicitly over a step h:
 * qdd = (M + h J^T D J)^-1 (forces at q, qd), D = -df/dv_c per link centre (2x2).
 * Without friction it is sk__forward_at.  No allocation. */
void sk__forward_implicit(const sk_model *m, sk_workspace *ws, const double *q,
                          const double *qd, const double *tau, const double *fext, double h,
                          double *ffric, double *qdd);
/* sk__forward_implicit again at the q, qd, tau and fext of the last sk__forward_implicit
 * call on ws, with another h: its kinematics and friction slopes (pass 1's first half,
 * kept in ws) are reused, the result is the same as a full call's bit for bit.  ffric is
 * not written. */
void sk__forward_implicit_again(const sk_model *m, sk_workspace *ws, const double *q,
                                const double *qd, const double *tau, const double *fext,
                                double h, double *qdd);

/* sk__forward_implicit at one q, qd, tau, fext for two steps at once, h0 into qdd0 and h1
 * into qdd1, bit for bit the results of two calls (one pass, the damping-dependent
 * quantities in two lanes); ffric (or NULL) gets the friction at q, qd. ws holds what
 * sk__forward_implicit_again reuses, as after a sk__forward_implicit call.  No allocation. */
void sk__forward_implicit_pair(const sk_model *m, sk_workspace *ws, const double *q,
                               const double *qd, const double *tau, const double *fext,
                               double h0, double h1, double *ffric, double *qdd0,
                               double *qdd1);

/* One SK_ROSENBROCK step of h in place on q, qd (N+2 each), inputs held: qdd gets the
 * step's mean acceleration, ffric (or NULL) the friction of the first stage.  Returns 1
 * when the new state is finite and within m->runaway_speed (then step.c's check_state has
 * nothing to find), else 0.  The scheme: aba.c, docs/kernel-step.md.  No allocation. */
int sk__step_rosenbrock(const sk_model *m, sk_workspace *ws, double *q, double *qd,
                         const double *tau, const double *fext, double h, double *ffric,
                         double *qdd);

#endif
