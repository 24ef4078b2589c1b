/* inverse.c: inverse dynamics (recursive Newton-Euler, O(N)), the joint-space mass
 * matrix (N+2 RNEA passes with unit accelerations, O(N^2)) and the link-centre
 * Jacobians, in the kernel's absolute coordinates q = [x, y, theta_1..theta_N].
 *
 * Newton-Euler in absolute angles: link i's rear joint P_i (P_1 = tail tip), its
 * centre C_i = P_i + l_i e_i and the next joint P_{i+1} = P_i + 2 l_i e_i, with
 * e_i = (cos theta_i, sin theta_i).  Forward (tail to head), with r = P_{i+1} - P_i:
 *   a(P_1) = (xdd, ydd),  a(C_i) = a(P_i) + thdd_i (r/2)^perp - thd_i^2 r/2,
 *   a(P_{i+1}) = a(P_i) + thdd_i r^perp - thd_i^2 r,     v^perp = (-v_y, v_x).
 * Backward (head to tail): the wrench W_i = [n_i about P_i, F_i] that the rear joint
 * must transmit to links i..N,
 *   F_i = m_i a(C_i) - f_i + F_{i+1},
 *   n_i = J_i thdd_i - nz_i + (C_i - P_i) x (m_i a(C_i) - f_i) + n_{i+1} + r x F_{i+1}.
 * Changing theta_i rotates link i about P_i and translates links i+1..N by r^perp, so
 * the generalized forces are Q_x, Q_y = F_1 and Q_theta_i = n_i - n_{i+1} (n_{N+1} = 0):
 * Q = M(q) qdd + b(q, qd) - Q_ext.  A joint's moment through its pin is its torque:
 * tau_i = -n_{i+1} (sign of kernel.h), and [F_1, n_1] is what the base would have to
 * supply (zero when qdd is the free chain's forward dynamics).
 */
#include <math.h>

#include "kernel_internal.h"
#include "sk_sincos.h"

/* Per-link scratch of the RNEA in the kernel workspace (its link array, which every
 * other entry point rewrites before reading): c, s = cos, sin theta_i; rx, ry =
 * P_{i+1} - P_i; pa = the link's own wrench [n about C_i, fx, fy] = inertial minus
 * external. */
static void rnea_trig(const sk_model *m, sk_link_ws *L, const double *q)
{
    for (int i = 0; i < m->n; i++) {
        sk_sincos(q[2 + i], &L[i].s, &L[i].c);
        L[i].rx = 2.0 * m->half_len[i] * L[i].c;
        L[i].ry = 2.0 * m->half_len[i] * L[i].s;
    }
}

/* The two passes for trig already in L.  qd may be NULL (zero rates), wext may be NULL
 * (no external wrenches).  gf (N+2) gets the generalized forces Q. */
static void rnea_passes(const sk_model *m, sk_link_ws *L, const double *qd,
                        const double *qdd, const double *wext, double *gf)
{
    const int n = m->n;
    double ax = qdd[0], ay = qdd[1]; /* acceleration of the joint point P_i */
    for (int i = 0; i < n; i++) {
        sk_link_ws *k = &L[i];
        const double w = qd ? qd[2 + i] : 0.0, al = qdd[2 + i];
        const double rx = k->rx, ry = k->ry, w2 = w * w;
        const double acx = ax - al * 0.5 * ry - w2 * 0.5 * rx;
        const double acy = ay + al * 0.5 * rx - w2 * 0.5 * ry;
        const double mi = m->mass[i];
        double fx = mi * acx, fy = mi * acy, nz = m->inertia[i] * al;
        if (wext) {
            nz -= wext[3 * i];
            fx -= wext[3 * i + 1];
            fy -= wext[3 * i + 2];
        }
        k->pa[0] = nz;
        k->pa[1] = fx;
        k->pa[2] = fy;
        ax += -al * ry - w2 * rx;
        ay += al * rx - w2 * ry;
    }
    double Fx = 0.0, Fy = 0.0, nn = 0.0; /* W_{i+1}: force and moment about P_{i+1} */
    for (int i = n - 1; i >= 0; i--) {
        const sk_link_ws *k = &L[i];
        const double rx = k->rx, ry = k->ry;
        /* moment about P_i: own moment + (C_i - P_i) x own force + n_{i+1} + r x F_{i+1} */
        const double ni = k->pa[0] + 0.5 * (rx * k->pa[2] - ry * k->pa[1]) + nn +
                          (rx * Fy - ry * Fx);
        gf[2 + i] = ni - nn;
        nn = ni;
        Fx += k->pa[1];
        Fy += k->pa[2];
    }
    gf[0] = Fx;
    gf[1] = Fy;
}

void sk_rnea(const sk_model *m, sk_workspace *ws, const double *q, const double *qd,
             const double *qdd, const double *wext, double *gf)
{
    rnea_trig(m, ws->link, q);
    rnea_passes(m, ws->link, qd, qdd, wext, gf);
}

void sk_gf_to_torques(const sk_model *m, const double *gf, double *tau, double base[3])
{
    const int n = m->n;
    /* Q_theta_N = -tau_{N-1}, Q_theta_i = tau_i - tau_{i-1}, Q_theta_1 = n_base + tau_1:
     * tau_{i-1} = -n_i = -(sum_{j >= i} Q_theta_j). */
    double acc = 0.0;
    for (int i = n - 1; i >= 1; i--) {
        acc += gf[2 + i];
        if (tau)
            tau[i - 1] = -acc;
    }
    acc += gf[2];
    if (base) {
        base[0] = gf[0];
        base[1] = gf[1];
        base[2] = acc;
    }
}

void sk_inverse(const sk_model *m, sk_data *d, const double *qdd, double *tau,
                double base[3])
{
    const int n = m->n;
    sk_friction_eval(m, d); /* friction of the model at q, qd into d->ffric */
    double *wext = d->ws->wext;
    for (int k = 0; k < 3 * n; k++)
        wext[k] = d->fext[k] + d->ffric[k];
    /* the generalized forces go to the workspace's N+2 scratch of the integrators */
    double *gf = d->ws->acc;
    sk_rnea(m, d->ws, d->q, d->qd, qdd, wext, gf);
    sk_gf_to_torques(m, gf, tau, base);
}

void sk_mass_matrix(const sk_model *m, sk_workspace *ws, const double *q, double *M)
{
    const int nq = m->n + 2;
    double *e = ws->acc; /* unit acceleration, N+2 */
    for (int k = 0; k < nq; k++)
        e[k] = 0.0;
    rnea_trig(m, ws->link, q);
    /* Column k of M is Q for qd = 0, qdd = e_k and no wrench; M is symmetric, so the
     * column is written as row k (row-major either way). */
    for (int k = 0; k < nq; k++) {
        e[k] = 1.0;
        rnea_passes(m, ws->link, NULL, e, NULL, M + (size_t)k * (size_t)nq);
        e[k] = 0.0;
    }
    /* Symmetrize exactly (the two triangles agree to rounding). */
    for (int r = 0; r < nq; r++)
        for (int c = r + 1; c < nq; c++) {
            const double v = 0.5 * (M[(size_t)r * nq + c] + M[(size_t)c * nq + r]);
            M[(size_t)r * nq + c] = v;
            M[(size_t)c * nq + r] = v;
        }
}

void sk_link_jacobian(const sk_model *m, const double *q, int idx, double *jac)
{
    const int n = m->n, nq = n + 2;
    if (idx < 0 || idx >= n)
        return;
    double *jx = jac, *jy = jac + nq, *jt = jac + 2 * nq;
    for (int k = 0; k < nq; k++)
        jx[k] = jy[k] = jt[k] = 0.0;
    jx[0] = 1.0;
    jy[1] = 1.0;
    jt[2 + idx] = 1.0;
    /* C_idx = P_1 + sum_{j < idx} 2 l_j e_j + l_idx e_idx: d/dtheta_j = arm_j e_j^perp */
    for (int j = 0; j <= idx; j++) {
        double s, c;
        sk_sincos(q[2 + j], &s, &c);
        const double arm = (j < idx ? 2.0 : 1.0) * m->half_len[j];
        jx[2 + j] = -arm * s;
        jy[2 + j] = arm * c;
    }
}

void sk_link_jacobians(const sk_model *m, const double *q, double *jac)
{
    const int n = m->n, nq = n + 2;
    for (int k = 0; k < 3 * n * nq; k++)
        jac[k] = 0.0;
    /* theta_j moves link j's centre by l_j e_j^perp and every later one by 2 l_j e_j^perp */
    for (int j = 0; j < n; j++) {
        double s, c;
        sk_sincos(q[2 + j], &s, &c);
        const double l = m->half_len[j];
        for (int i = j; i < n; i++) {
            const double arm = (i == j ? 1.0 : 2.0) * l;
            double *row = jac + (size_t)(3 * i) * nq;
            row[2 + j] = -arm * s;
            row[nq + 2 + j] = arm * c;
        }
    }
    for (int i = 0; i < n; i++) {
        double *row = jac + (size_t)(3 * i) * nq;
        row[0] = 1.0;
        row[nq + 1] = 1.0;
        row[2 * nq + 2 + i] = 1.0;
    }
}
