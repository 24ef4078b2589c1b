/* aba.c: forward dynamics by the articulated-body algorithm in planar spatial algebra
 * (paper eqs. 1, 2, 4) with the ground friction of eq. 3 fused into the first pass.
 *
 * Planar spatial vectors are 3-vectors: motion [w, vx, vy], force [n, fx, fy].  Link i's
 * quantities live in the inertial frame F_i at its rear end P_i with world-parallel axes
 * (see kernel_internal.h), so a joint's motion subspace is the constant S = [1, 0, 0]
 * and the transform between neighbours is a translation by r = P_i - P_{i-1}:
 *   motion  X v = [w, vx - w ry, vy + w rx],   force  X^* f = [n + rx fy - ry fx, fx, fy].
 * The base is a floating planar joint at the tail tip P_1 with S = I (coordinates
 * [theta_1, x, y]); the other joints are revolute with relative coordinate
 * psi_i = theta_i - theta_{i-1} = -phi_{i-1} (eq. 8), whose generalized force is -tau.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "kernel_internal.h"
#include "sk_sincos.h"

/* Regularised sign for Coulomb friction: sgn_eps(v) = v / sqrt(v^2 + v_eps^2).
 * Smooth (C-infinity), odd, |sgn_eps| < 1, within (v_eps/v)^2 / 2 of sgn(v) for
 * |v| >> v_eps; near zero it acts as a viscous damper of slope 1/v_eps.  Chosen over
 * tanh(v/v_eps) because it costs one sqrt and a division.
 *
 * Both regularised signs of a link at once: [vt, vn] / sqrt([vt, vn]^2 + v_eps^2).  With
 * GCC/Clang the pair is one 2-lane vector (one sqrtpd, one divpd: the square root and
 * the division dominate the friction's cost); lanes round exactly as the scalar code. */
#if defined(__GNUC__)
typedef double sk_v2d __attribute__((vector_size(16)));
static inline void sgn_eps2(double vt, double vn, double eps2, double *st, double *sn)
{
    const sk_v2d v = {vt, vn};
    const sk_v2d e2 = {eps2, eps2};
    const sk_v2d q = v * v + e2;
#if defined(__SSE2__)
    const sk_v2d r = v / __builtin_ia32_sqrtpd(q);
#else
    const sk_v2d sq = {sqrt(q[0]), sqrt(q[1])};
    const sk_v2d r = v / sq;
#endif
    *st = r[0];
    *sn = r[1];
}
#else
static inline void sgn_eps2(double vt, double vn, double eps2, double *st, double *sn)
{
    *st = vt / sqrt(vt * vt + eps2);
    *sn = vn / sqrt(vn * vn + eps2);
}
#endif

/* Always inlined into each entry point with constant flags, so that the per-link loops
 * carry no tests of the friction model or of a missing wrench array. */
#if defined(__GNUC__)
#define SK_INLINE inline __attribute__((always_inline))
#else
#define SK_INLINE inline
#endif

/* Every link's cos, sin of theta_i = q[2 + i] + hq qd[2 + i] into L[i].c, L[i].s (qd NULL:
 * theta_i = q[2 + i]), two angles per vector (sk_sincos.h), in a loop of its own. */
static SK_INLINE void link_trig(sk_link_ws *restrict L, int n, const double *q,
                                const double *qd, double hq)
{
    int i = 0;
#if defined(__GNUC__)
    for (; i + 1 < n; i += 2) {
        double x0 = q[2 + i], x1 = q[3 + i];
        if (qd) {
            x0 = x0 + hq * qd[2 + i];
            x1 = x1 + hq * qd[3 + i];
        }
        if (__builtin_expect(fabs(x0) <= SK_SINCOS_MAX && fabs(x1) <= SK_SINCOS_MAX, 1)) {
            sk_sc_v2d vs, vc;
            sk_sincos_v2((sk_sc_v2d){x0, x1}, &vs, &vc);
            L[i].s = vs[0];
            L[i].c = vc[0];
            L[i + 1].s = vs[1];
            L[i + 1].c = vc[1];
        } else {
            sk_sincos(x0, &L[i].s, &L[i].c);
            sk_sincos(x1, &L[i + 1].s, &L[i + 1].c);
        }
    }
#endif
    for (; i < n; i++)
        sk_sincos(qd ? q[2 + i] + hq * qd[2 + i] : q[2 + i], &L[i].s, &L[i].c);
}

/* With GCC on x86-64 every entry point is compiled twice, for AVX and for the baseline,
 * and the loader picks one (an ifunc): the same operations in the same order without FMA,
 * so the same bits, in about a fifth fewer instructions (three-operand forms, no register
 * copies).  docs/kernel-step.md has the measurement. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define SK_CLONES __attribute__((target_clones("avx", "default")))
#endif
#endif
#ifndef SK_CLONES
#define SK_CLONES
#endif

/* The model's friction parameters, read once per call into locals: the passes store
 * doubles through pointers, which the compiler must assume could alias m's fields (it
 * would reload them, and square v_eps, on every link). */
typedef struct {
    double g, eps2; /* gravity, v_eps^2 */
    const double *mass, *mu_t, *mu_n, *c_t, *c_n;
} fric_par;

static inline fric_par fric_params(const sk_model *m)
{
    fric_par f = {m->gravity, m->v_eps * m->v_eps, m->mass, m->mu_t, m->mu_n, m->c_t, m->c_n};
    return f;
}

/* Ground friction (eq. 3, read in the link frame) in two halves, so that pass 1 can
 * start every link's square root and division in a short loop of their own (their
 * latency then overlaps across links) and assemble the forces in the next loop.
 * friction_slip: the centre velocity (vcx, vcy) (world) along and across the link
 * (c, s = cos, sin theta) and, for Coulomb, its regularised signs: (zt, zn). */
static SK_INLINE void friction_slip(const fric_par *m, sk_friction mode, double c, double s,
                                    double vcx, double vcy, double *zt, double *zn)
{
    const double vt = vcx * c + vcy * s; /* along the link  */
    const double vn = vcy * c - vcx * s; /* across the link */
    if (mode == SK_FRICTION_COULOMB) {
        sgn_eps2(vt, vn, m->eps2, zt, zn);
    } else {
        *zt = vt;
        *zn = vn;
    }
}

/* friction_slip_jac: friction_slip's Coulomb signs (the same values) and their slopes
 * sgn_eps'(v) = v_eps^2 / (v^2 + v_eps^2)^(3/2), in (0, 1/v_eps], for the implicit step. */
static SK_INLINE void friction_slip_jac(const fric_par *m, double c, double s, double vcx,
                                        double vcy, double *zt, double *zn, double *dzt,
                                        double *dzn)
{
    const double vt = vcx * c + vcy * s;
    const double vn = vcy * c - vcx * s;
#if defined(__GNUC__)
    const sk_v2d v = {vt, vn};
    const sk_v2d e2 = {m->eps2, m->eps2};
    const sk_v2d q = v * v + e2;
#if defined(__SSE2__)
    const sk_v2d r = __builtin_ia32_sqrtpd(q);
#else
    const sk_v2d r = {sqrt(q[0]), sqrt(q[1])};
#endif
    const sk_v2d z = v / r, dz = e2 / (q * r);
    *zt = z[0];
    *zn = z[1];
    *dzt = dz[0];
    *dzn = dz[1];
#else
    const double qt = vt * vt + m->eps2, qn = vn * vn + m->eps2;
    const double rt = sqrt(qt), rn = sqrt(qn);
    *zt = vt / rt;
    *zn = vn / rn;
    *dzt = m->eps2 / (qt * rt);
    *dzn = m->eps2 / (qn * rn);
#endif
}

/* friction_force: the force (fx, fy) (world) of link i from friction_slip's (zt, zn).
 * mode is a constant at every call (the callers are specialized per model). */
static SK_INLINE void friction_force(const fric_par *m, sk_friction mode, int i, double c,
                                     double s, double zt, double zn, double *fx, double *fy)
{
    double ft, fn;
    if (mode == SK_FRICTION_COULOMB) {
        const double mg = m->mass[i] * m->g;
        ft = -(m->mu_t[i] * mg) * zt;
        fn = -(m->mu_n[i] * mg) * zn;
    } else if (mode == SK_FRICTION_VISCOUS) {
        ft = -m->c_t[i] * zt;
        fn = -m->c_n[i] * zn;
    } else {
        ft = 0.0;
        fn = 0.0;
    }
    *fx = ft * c - fn * s;
    *fy = ft * s + fn * c;
}

/* Kinematics, tail to head, of the links whose cos, sin are in L (link_trig): joint point
 * velocities, velocity-product terms, centre velocities and the friction's slip (with its
 * slopes when jac, for Coulomb friction; nothing for none).  Its square roots and divisions
 * overlap across the iterations of this short loop.  aba_run's and aba_pair_run's. */
static SK_INLINE void link_kinematics(sk_link_ws *restrict L, int n, const double *half_len,
                                      const double *qd, const fric_par *fp, sk_friction mode,
                                      int jac)
{
    double vx = qd[0], vy = qd[1]; /* velocity of the joint point P_i */
    double wprev = 0.0;
    for (int i = 0; i < n; i++) {
        sk_link_ws *k = &L[i];
        const double c = k->c, s = k->s;
        const double li = half_len[i], w = qd[2 + i];
        const double psid = w - wprev; /* base: w itself */
        /* c_i = v_i x S psid = psid [0, vy, -vx] (also the base's, with S = I). */
        k->cb1 = psid * vy;
        k->cb2 = -psid * vx;
        const double cx = li * c, cy = li * s;             /* centre from P_i */
        const double vcx = vx - w * cy, vcy = vy + w * cx; /* centre velocity */
        k->vcx = vcx;
        k->vcy = vcy;
        k->vd = vx * cx + vy * cy;
        if (jac && mode == SK_FRICTION_COULOMB)
            friction_slip_jac(fp, c, s, vcx, vcy, &k->zt, &k->zn, &k->dzt, &k->dzn);
        else if (mode != SK_FRICTION_NONE)
            friction_slip(fp, mode, c, s, vcx, vcy, &k->zt, &k->zn);
        /* the next joint point: r = P_{i+1} - P_i = 2 l e_i (past the head: unused) */
        const double rx = 2.0 * cx, ry = 2.0 * cy;
        k->rx = rx;
        k->ry = ry;
        vx -= w * ry;
        vy += w * rx;
        wprev = w;
    }
}

/* The three passes.  wext: applied wrenches at link centres (3N; read only when
 * has_wext); mode: the ground friction to add (SK_FRICTION_NONE for none), written to
 * ffric when ffric is not NULL.  implicit (a constant at every call): add hd G^T D G to
 * each link's inertia, D the friction's 2x2 velocity Jacobian -df/dv_c at the centre and
 * G the centre's velocity map (v_c = G v), so that qdd = (M + hd J^T D J)^-1 F.  (One
 * function: split into three, the passes measured 5-9 % slower, docs/kernel-step.md.) */
static SK_INLINE void aba_run(const sk_model *m, sk_workspace *ws, const double *q,
                              const double *qd, const double *tau, int has_wext,
                              const double *wext, sk_friction mode, double *ffric,
                              int implicit, int again, double hd, double *qdd)
{
    const int n = m->n;
    sk_link_ws *restrict L = ws->link;
    const double *mass = m->mass, *half_len = m->half_len, *inertia = m->inertia;
    const fric_par fp = fric_params(m);

    /* Pass 1, tail to head (eq. 1): velocities, velocity-product terms, rigid-body
     * inertias and bias forces p_i = v_i x* I_i v_i - f_i^ext. */
    /* again (a constant at every call): the trigonometry and the kinematics below are
     * those of the last call on ws, at the same q and qd; only hd differs. */
    /* The trigonometry first, in a loop of its own (sk_sincos.h). */
    if (!again) {
        link_trig(L, n, q, NULL, 0.0);
        link_kinematics(L, n, half_len, qd, &fp, mode, implicit);
    }
    /* Forces: link i's rigid-body inertia at P_i is [J + m l^2, -m cy, m cx; ., m, 0;
     * ., 0, m] with (cx, cy) = l e_i the centre from P_i (only the first row is stored,
     * pass 2 adds the mass on the diagonal itself) and its bias force. */
    double chx = 0.0, chy = 0.0; /* implicit: the link's velocity-product acceleration */
    for (int i = 0; i < n; i++) {
        sk_link_ws *k = &L[i];
        const double c = k->c, s = k->s;
        const double mi = mass[i], li = half_len[i], w = qd[2 + i];
        const double cx = li * c, cy = li * s;
        double fx = 0.0, fy = 0.0, nz = 0.0;
        if (has_wext) {
            nz = wext[3 * i];
            fx = wext[3 * i + 1];
            fy = wext[3 * i + 2];
        }
        if (mode != SK_FRICTION_NONE) {
            double ffx, ffy;
            friction_force(&fp, mode, i, c, s, k->zt, k->zn, &ffx, &ffy);
            if (ffric) {
                ffric[3 * i] = 0.0;
                ffric[3 * i + 1] = ffx;
                ffric[3 * i + 2] = ffy;
            }
            fx += ffx;
            fy += ffy;
        }
        const double nP = nz + (cx * fy - cy * fx); /* applied moment about P_i */
        /* v x* I v with I v = [J w + (c x m vc), m vc]: the moment part reduces to
         * m w (v . c) since v x v = 0. */
        const double mw = mi * w;
        k->ia[0] = inertia[i] + mi * li * li;
        k->ia[1] = -mi * cy;
        k->ia[2] = mi * cx;
        k->pa[0] = mw * k->vd - nP;
        k->pa[1] = -mw * k->vcy - fx;
        k->pa[2] = mw * k->vcx - fy;
        if (implicit) {
            /* Damping of the friction in the link frame, hd diag(kt, kn): Coulomb
             * mu m g sgn_eps'(v) (pass 1 left sgn_eps' in dzt, dzn); viscous c. */
            double kt, kn;
            if (mode == SK_FRICTION_COULOMB) {
                const double mg = mass[i] * fp.g;
                kt = hd * (fp.mu_t[i] * mg) * k->dzt;
                kn = hd * (fp.mu_n[i] * mg) * k->dzn;
            } else if (mode == SK_FRICTION_VISCOUS) {
                kt = hd * fp.c_t[i];
                kn = hd * fp.c_n[i];
            } else {
                kt = 0.0;
                kn = 0.0;
            }
            /* in the world frame: H = kt e e^T + kn n n^T, e = (c, s), n = (-s, c) */
            const double hxx = kt * c * c + kn * s * s, hyy = kt * s * s + kn * c * c;
            const double hxy = (kt - kn) * c * s;
            /* G = [rp | I2], rp = (-cy, cx): G^T H G = [rp.H rp, (H rp)^T; H rp, H] */
            const double ux = hxy * cx - hxx * cy, uy = hyy * cx - hxy * cy; /* H rp */
            k->ia[0] += -cy * ux + cx * uy;
            k->ia[1] += ux;
            k->ia[2] += uy;
            k->ia[3] = hxx;
            k->ia[4] = hxy;
            k->ia[5] = hyy;
            /* The passes apply the damping to the link's whole acceleration J qdd + c^_i,
             * c^_i = sum_{j<=i} c_j ([0, chx, chy]: pure linear parts, unchanged by X);
             * the bias takes back h K c^_i so that (M + h J^T D J) qdd = F exactly. */
            chx += k->cb1;
            chy += k->cb2;
            k->pa[0] -= ux * chx + uy * chy;
            k->pa[1] -= hxx * chx + hxy * chy;
            k->pa[2] -= hxy * chx + hyy * chy;
        }
    }

    /* Pass 2, head to tail (eq. 2): articulated inertias and bias forces.  With
     * S = [1,0,0], U = I^A S is the first column, D = I^A_00, and I^a = I^A - U U^T/D
     * has a zero first row and column.  The parent gets X^T I^a X and X^* p^a; its
     * first column is written as (terms free of 1/D) - (terms times s/D) so that the
     * serial chain from one link's D to its parent's is one division, one multiply and
     * two adds long; likewise the bias force's moment.  The running articulated
     * inertia (a..f) and bias (q0..q2) stay in registers. */
#if defined(__GNUC__)
    /* The same operations on lane pairs (b, c), (d, e), (e, f), (q1, q2): each lane computes
     * the scalar expression of the #else branch, so the bits are the same.  Adding -0.0
     * (the identity, also for -0) fills a lane that has nothing to add. */
    double a = L[n - 1].ia[0], q0 = L[n - 1].pa[0];
    sk_v2d bc = {L[n - 1].ia[1], L[n - 1].ia[2]};
    /* e = +0 as mh - mh (mh finite): a literal zero lane compiles, with AVX, to a form of
     * vmovq that valgrind 3.19 cannot decode */
    const double mh = mass[n - 1], zh = mh - mh;
    sk_v2d de = {mh, zh}, ef = {zh, mh};
    if (implicit) { /* pass 1's friction damping: the lower 2x2 block */
        de = (sk_v2d){mass[n - 1] + L[n - 1].ia[3], L[n - 1].ia[4]};
        ef = (sk_v2d){L[n - 1].ia[4], mass[n - 1] + L[n - 1].ia[5]};
    }
    sk_v2d q12 = {L[n - 1].pa[1], L[n - 1].pa[2]};
    for (int i = n - 1; i >= 1; i--) {
        sk_link_ws *k = &L[i];
        const sk_link_ws *p = &L[i - 1];
        const double rx = p->rx, ry = p->ry, cb1 = k->cb1, cb2 = k->cb2;
        const double mp = mass[i - 1], tq = tau[i - 1];
        const double b = bc[0], c = bc[1];
        const double inv_d = 1.0 / a;
        const double ud = (-tq - q0) * inv_d;
        const double s = ry * b - rx * c;
        const sk_v2d bcd = bc * inv_d; /* bd, cd */
        const double sd = s * inv_d;
        const sk_v2d de2 = de - b * bcd;     /* d2 = d - b bd, e2 = e - b cd */
        const sk_v2d ef2 = ef - bc * bcd[1]; /* e2 = e - b cd, f2 = f - c cd */
        k->ud = ud;
        k->h = sd;
        k->kb = bcd[0];
        k->kc = bcd[1];
        const sk_v2d r = q12 + (de2 * cb1 + ef2 * cb2); /* r1, r2 */
        const double w0 = (p->pa[0] - tq) + (rx * r[1] - ry * r[0]);
        const sk_v2d g = rx * ef - ry * de; /* g1 = rx e - ry d, g2 = rx f - ry e */
        a = (p->ia[0] + (rx * g[1] - ry * g[0])) - (s * s) * inv_d;
        q0 = w0 - s * ud;
        q12 = (sk_v2d){p->pa[1], p->pa[2]} + (r + bc * ud); /* before bc moves on */
        bc = ((sk_v2d){p->ia[1], p->ia[2]} + g) + bc * sd;
        if (implicit) {
            de = (sk_v2d){mp + p->ia[3], p->ia[4]} + de2;
            ef = (sk_v2d){p->ia[4], mp + p->ia[5]} + ef2;
        } else {
            de = (sk_v2d){mp, -0.0} + de2;
            ef = (sk_v2d){-0.0, mp} + ef2;
        }
    }
    const double b = bc[0], c = bc[1], d = de[0], e = de[1], f = ef[1];
    const double q1 = q12[0], q2 = q12[1];
#else
    double a = L[n - 1].ia[0], b = L[n - 1].ia[1], c = L[n - 1].ia[2];
    double d = mass[n - 1], e = 0.0, f = mass[n - 1];
    if (implicit) { /* pass 1's friction damping: the lower 2x2 block */
        d += L[n - 1].ia[3];
        e = L[n - 1].ia[4];
        f += L[n - 1].ia[5];
    }
    double q0 = L[n - 1].pa[0], q1 = L[n - 1].pa[1], q2 = L[n - 1].pa[2];
    for (int i = n - 1; i >= 1; i--) {
        sk_link_ws *k = &L[i];
        const sk_link_ws *p = &L[i - 1];
        const double rx = p->rx, ry = p->ry, cb1 = k->cb1, cb2 = k->cb2;
        const double mp = mass[i - 1], tq = tau[i - 1];
        const double inv_d = 1.0 / a;
        const double ud = (-tq - q0) * inv_d; /* u / D, u = -tau - S^T p^A */
        const double s = ry * b - rx * c;     /* a - (X^T U)_0 */
        const double bd = b * inv_d, cd = c * inv_d, sd = s * inv_d;
        const double d2 = d - b * bd, e2 = e - b * cd, f2 = f - c * cd; /* I^a */
        /* pass 3: U^T a' = a0 (a - s) + b a1' + c a2', so that
         * a0 + psidd = (ud - bd a1' - cd a2') + sd a0 */
        k->ud = ud;
        k->h = sd;
        k->kb = bd;
        k->kc = cd;
        /* p^a = p^A + I^a c + U u / D (its moment part is the joint force -tau), moved
         * to the parent: X^* p^a = [-tau + rx pa2 - ry pa1, pa1, pa2]. */
        const double r1 = q1 + (d2 * cb1 + e2 * cb2); /* pa1 = r1 + b ud */
        const double r2 = q2 + (e2 * cb1 + f2 * cb2); /* pa2 = r2 + c ud */
        const double w0 = (p->pa[0] - tq) + (rx * r2 - ry * r1);
        /* the parent's articulated inertia and bias so far: own + X^T I^a X, X^* p^a */
        const double g1 = rx * e - ry * d, g2 = rx * f - ry * e; /* X^T I^A X - I^A */
        const double na = (p->ia[0] + (rx * g2 - ry * g1)) - (s * s) * inv_d;
        const double nb = (p->ia[1] + g1) + b * sd;
        const double nc = (p->ia[2] + g2) + c * sd;
        q0 = w0 - s * ud;
        q1 = p->pa[1] + (r1 + b * ud);
        q2 = p->pa[2] + (r2 + c * ud);
        a = na;
        b = nb;
        c = nc;
        if (implicit) {
            d = (mp + p->ia[3]) + d2;
            e = p->ia[4] + e2;
            f = (mp + p->ia[5]) + f2;
        } else {
            d = mp + d2;
            e = e2;
            f = mp + f2;
        }
    }

#endif

    /* Base: free joint, I^A_1 a_1 = -p^A_1.  The 3x3 articulated inertia is symmetric
     * positive definite; its inverse by cofactors needs one division (a factorization
     * would chain five), and the base is solved once per call. */
    double a0, a1, a2;
    {
        const sk_link_ws *k = &L[0];
        const double m00 = a, m01 = b, m02 = c, m11 = d, m12 = e, m22 = f;
        const double c00 = m11 * m22 - m12 * m12;
        const double c01 = m02 * m12 - m01 * m22;
        const double c02 = m01 * m12 - m02 * m11;
        const double c11 = m00 * m22 - m02 * m02;
        const double c12 = m01 * m02 - m00 * m12;
        const double c22 = m00 * m11 - m01 * m01;
        const double inv_det = 1.0 / (m00 * c00 + m01 * c01 + m02 * c02);
        const double b0 = -q0, b1 = -q1, b2 = -q2;
        a0 = (c00 * b0 + c01 * b1 + c02 * b2) * inv_det;
        a1 = (c01 * b0 + c11 * b1 + c12 * b2) * inv_det;
        a2 = (c02 * b0 + c12 * b1 + c22 * b2) * inv_det;
        /* a_1 = S qdd + c_1: [thdd_1, xdd + thd_1 yd, ydd - thd_1 xd]. */
        qdd[0] = a1 - k->cb1;
        qdd[1] = a2 - k->cb2;
        qdd[2] = a0;
    }

    /* Pass 3, tail to head (eq. 4): accelerations a_i = X a_{i-1} + c_i + S psidd_i,
     * psidd_i = (u - U^T (X a_{i-1} + c_i)) / D with the gains of pass 2 (the joint's
     * own acceleration a0 + psidd directly). */
    for (int i = 1; i < n; i++) {
        const sk_link_ws *k = &L[i];
        const double b1 = a1 + k->cb1, b2 = a2 + k->cb2;
        /* a0 enters last: it is the end of the longest dependency chain */
        const double a0n = (k->ud - k->kb * b1 - k->kc * b2) + k->h * a0; /* a0 + psidd */
        a1 = b1 - a0 * L[i - 1].ry;
        a2 = b2 + a0 * L[i - 1].rx;
        a0 = a0n;
        qdd[2 + i] = a0;
    }
}

/* One specialization per friction model and per presence of the wrenches. */
static SK_INLINE void aba_wext(const sk_model *m, sk_workspace *ws, const double *q, const double *qd,
                     const double *tau, const double *wext, double *qdd)
{
    aba_run(m, ws, q, qd, tau, 1, wext, SK_FRICTION_NONE, NULL, 0, 0, 0.0, qdd);
}

static SK_INLINE void aba_nowext(const sk_model *m, sk_workspace *ws, const double *q,
                       const double *qd, const double *tau, double *qdd)
{
    aba_run(m, ws, q, qd, tau, 0, NULL, SK_FRICTION_NONE, NULL, 0, 0, 0.0, qdd);
}

static SK_INLINE void aba_coulomb(const sk_model *m, sk_workspace *ws, const double *q,
                        const double *qd, const double *tau, const double *wext,
                        double *ffric, double *qdd)
{
    aba_run(m, ws, q, qd, tau, 1, wext, SK_FRICTION_COULOMB, ffric, 0, 0, 0.0, qdd);
}

static SK_INLINE void aba_viscous(const sk_model *m, sk_workspace *ws, const double *q,
                        const double *qd, const double *tau, const double *wext,
                        double *ffric, double *qdd)
{
    aba_run(m, ws, q, qd, tau, 1, wext, SK_FRICTION_VISCOUS, ffric, 0, 0, 0.0, qdd);
}

SK_CLONES
void sk_aba(const sk_model *m, sk_workspace *ws, const double *q, const double *qd,
            const double *tau, const double *wext, double *qdd)
{
    if (wext)
        aba_wext(m, ws, q, qd, tau, wext, qdd);
    else
        aba_nowext(m, ws, q, qd, tau, qdd);
}

SK_CLONES
void sk__forward_at(const sk_model *m, sk_workspace *ws, const double *q, const double *qd,
                    const double *tau, const double *fext, double *ffric, double *qdd)
{
    if (m->friction == SK_FRICTION_COULOMB && fext) {
        aba_coulomb(m, ws, q, qd, tau, fext, ffric, qdd);
        return;
    }
    if (m->friction == SK_FRICTION_VISCOUS && fext) {
        aba_viscous(m, ws, q, qd, tau, fext, ffric, qdd);
        return;
    }
    if (m->friction == SK_FRICTION_COULOMB)
        aba_run(m, ws, q, qd, tau, 0, NULL, SK_FRICTION_COULOMB, ffric, 0, 0, 0.0, qdd);
    else if (m->friction == SK_FRICTION_VISCOUS)
        aba_run(m, ws, q, qd, tau, 0, NULL, SK_FRICTION_VISCOUS, ffric, 0, 0, 0.0, qdd);
    else
        sk_aba(m, ws, q, qd, tau, fext, qdd);
    if (m->friction == SK_FRICTION_NONE && ffric) {
        for (int i = 0; i < 3 * m->n; i++)
            ffric[i] = 0.0;
    }
}

SK_CLONES
void sk__forward_implicit(const sk_model *m, sk_workspace *ws, const double *q,
                          const double *qd, const double *tau, const double *fext, double h,
                          double *ffric, double *qdd)
{
    if (m->friction == SK_FRICTION_COULOMB)
        aba_run(m, ws, q, qd, tau, fext != NULL, fext, SK_FRICTION_COULOMB, ffric, 1, 0, h, qdd);
    else if (m->friction == SK_FRICTION_VISCOUS)
        aba_run(m, ws, q, qd, tau, fext != NULL, fext, SK_FRICTION_VISCOUS, ffric, 1, 0, h, qdd);
    else
        sk__forward_at(m, ws, q, qd, tau, fext, ffric, qdd); /* no damping: explicit */
}

SK_CLONES
void sk__forward_implicit_again(const sk_model *m, sk_workspace *ws, const double *q,
                                const double *qd, const double *tau, const double *fext,
                                double h, double *qdd)
{
    if (m->friction == SK_FRICTION_COULOMB)
        aba_run(m, ws, q, qd, tau, fext != NULL, fext, SK_FRICTION_COULOMB, NULL, 1, 1, h, qdd);
    else if (m->friction == SK_FRICTION_VISCOUS)
        aba_run(m, ws, q, qd, tau, fext != NULL, fext, SK_FRICTION_VISCOUS, NULL, 1, 1, h, qdd);
    else
        sk__forward_at(m, ws, q, qd, tau, fext, NULL, qdd); /* explicit: nothing to reuse */
}

#if defined(__GNUC__)
/* ---- SK_IMPLICIT's two solves at the step's start (h/2, h) in one pass ----
 * aba_run with implicit = 1 and the damping-dependent quantities (the inertias and biases
 * from the damping on, pass 2, the base, pass 3) in two lanes, one per h: every lane goes
 * through the operations of aba_run, in the same order, so each gives its call's bits;
 * the trigonometry, the kinematics and the friction are computed once. */
static inline sk_v2d ld2(const double *p)
{
    sk_v2d v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline void st2(double *p, sk_v2d v)
{
    memcpy(p, &v, sizeof v);
}

static SK_INLINE void aba_pair_run(const sk_model *m, sk_workspace *ws, const double *q,
                                   const double *qd, const double *tau, int has_wext,
                                   const double *wext, sk_friction mode, double *ffric,
                                   double h0, double h1, double *qdd0, double *qdd1)
{
    const int n = m->n;
    sk_link_ws *restrict L = ws->link;
    const double *mass = m->mass, *half_len = m->half_len, *inertia = m->inertia;
    const fric_par fp = fric_params(m);
    const sk_v2d hd = {h0, h1};

    link_trig(L, n, q, NULL, 0.0);
    link_kinematics(L, n, half_len, qd, &fp, mode, 1);
    double chx = 0.0, chy = 0.0;
    for (int i = 0; i < n; i++) {
        sk_link_ws *k = &L[i];
        const double c = k->c, s = k->s;
        const double mi = mass[i], li = half_len[i], w = qd[2 + i];
        const double cx = li * c, cy = li * s;
        double fx = 0.0, fy = 0.0, nz = 0.0;
        if (has_wext) {
            nz = wext[3 * i];
            fx = wext[3 * i + 1];
            fy = wext[3 * i + 2];
        }
        double ffx, ffy;
        friction_force(&fp, mode, i, c, s, k->zt, k->zn, &ffx, &ffy);
        if (ffric) {
            ffric[3 * i] = 0.0;
            ffric[3 * i + 1] = ffx;
            ffric[3 * i + 2] = ffy;
        }
        fx += ffx;
        fy += ffy;
        const double nP = nz + (cx * fy - cy * fx);
        const double mw = mi * w;
        const double i0 = inertia[i] + mi * li * li, i1 = -mi * cy, i2 = mi * cx;
        const double p0 = mw * k->vd - nP, p1 = -mw * k->vcy - fx, p2 = mw * k->vcx - fy;
        sk_v2d kt, kn;
        if (mode == SK_FRICTION_COULOMB) {
            const double mg = mass[i] * fp.g;
            kt = hd * (fp.mu_t[i] * mg) * k->dzt;
            kn = hd * (fp.mu_n[i] * mg) * k->dzn;
        } else {
            kt = hd * fp.c_t[i];
            kn = hd * fp.c_n[i];
        }
        const sk_v2d hxx = kt * c * c + kn * s * s, hyy = kt * s * s + kn * c * c;
        const sk_v2d hxy = (kt - kn) * c * s;
        const sk_v2d ux = hxy * cx - hxx * cy, uy = hyy * cx - hxy * cy;
        st2(k->ia2[0], i0 + (-cy * ux + cx * uy));
        st2(k->ia2[1], i1 + ux);
        st2(k->ia2[2], i2 + uy);
        st2(k->ia2[3], hxx);
        st2(k->ia2[4], hxy);
        st2(k->ia2[5], hyy);
        chx += k->cb1;
        chy += k->cb2;
        st2(k->pa2[0], p0 - (ux * chx + uy * chy));
        st2(k->pa2[1], p1 - (hxx * chx + hxy * chy));
        st2(k->pa2[2], p2 - (hxy * chx + hyy * chy));
    }
    /* pass 2 as aba_run's (its scalar form), per lane */
    const sk_link_ws *kl = &L[n - 1];
    sk_v2d a = ld2(kl->ia2[0]), b = ld2(kl->ia2[1]), c = ld2(kl->ia2[2]);
    sk_v2d d = mass[n - 1] + ld2(kl->ia2[3]), e = ld2(kl->ia2[4]);
    sk_v2d f = mass[n - 1] + ld2(kl->ia2[5]);
    sk_v2d q0 = ld2(kl->pa2[0]), q1 = ld2(kl->pa2[1]), q2 = ld2(kl->pa2[2]);
    for (int i = n - 1; i >= 1; i--) {
        sk_link_ws *k = &L[i];
        const sk_link_ws *p = &L[i - 1];
        const double rx = p->rx, ry = p->ry, cb1 = k->cb1, cb2 = k->cb2;
        const double mp = mass[i - 1], tq = tau[i - 1];
        const sk_v2d inv_d = 1.0 / a;
        const sk_v2d ud = (-tq - q0) * inv_d;
        const sk_v2d s = ry * b - rx * c;
        const sk_v2d bd = b * inv_d, cd = c * inv_d, sd = s * inv_d;
        const sk_v2d d2 = d - b * bd, e2 = e - b * cd, f2 = f - c * cd;
        st2(k->ud2, ud);
        st2(k->hg2, sd);
        st2(k->kb2, bd);
        st2(k->kc2, cd);
        const sk_v2d r1 = q1 + (d2 * cb1 + e2 * cb2);
        const sk_v2d r2 = q2 + (e2 * cb1 + f2 * cb2);
        const sk_v2d w0 = (ld2(p->pa2[0]) - tq) + (rx * r2 - ry * r1);
        const sk_v2d g1 = rx * e - ry * d, g2 = rx * f - ry * e;
        const sk_v2d na = (ld2(p->ia2[0]) + (rx * g2 - ry * g1)) - (s * s) * inv_d;
        const sk_v2d nb = (ld2(p->ia2[1]) + g1) + b * sd;
        const sk_v2d nc = (ld2(p->ia2[2]) + g2) + c * sd;
        q0 = w0 - s * ud;
        q1 = ld2(p->pa2[1]) + (r1 + b * ud);
        q2 = ld2(p->pa2[2]) + (r2 + c * ud);
        a = na;
        b = nb;
        c = nc;
        d = (mp + ld2(p->ia2[3])) + d2;
        e = ld2(p->ia2[4]) + e2;
        f = (mp + ld2(p->ia2[5])) + f2;
    }
    /* the base and pass 3 as aba_run's, per lane */
    sk_v2d a0, a1, a2;
    {
        const sk_v2d c00 = d * f - e * e, c01 = c * e - b * f, c02 = b * e - c * d;
        const sk_v2d c11 = a * f - c * c, c12 = b * c - a * e, c22 = a * d - b * b;
        const sk_v2d inv_det = 1.0 / (a * c00 + b * c01 + c * c02);
        const sk_v2d b0 = -q0, b1 = -q1, b2 = -q2;
        a0 = (c00 * b0 + c01 * b1 + c02 * b2) * inv_det;
        a1 = (c01 * b0 + c11 * b1 + c12 * b2) * inv_det;
        a2 = (c02 * b0 + c12 * b1 + c22 * b2) * inv_det;
        const sk_v2d x = a1 - L[0].cb1, y = a2 - L[0].cb2;
        qdd0[0] = x[0];
        qdd1[0] = x[1];
        qdd0[1] = y[0];
        qdd1[1] = y[1];
        qdd0[2] = a0[0];
        qdd1[2] = a0[1];
    }
    for (int i = 1; i < n; i++) {
        const sk_link_ws *k = &L[i];
        const sk_v2d b1 = a1 + k->cb1, b2 = a2 + k->cb2;
        const sk_v2d a0n = (ld2(k->ud2) - ld2(k->kb2) * b1 - ld2(k->kc2) * b2) + ld2(k->hg2) * a0;
        a1 = b1 - a0 * L[i - 1].ry;
        a2 = b2 + a0 * L[i - 1].rx;
        a0 = a0n;
        qdd0[2 + i] = a0[0];
        qdd1[2 + i] = a0[1];
    }
}
#endif

SK_CLONES
void sk__forward_implicit_pair(const sk_model *m, sk_workspace *ws, const double *q,
                               const double *qd, const double *tau, const double *fext,
                               double h0, double h1, double *ffric, double *qdd0, double *qdd1)
{
#if defined(__GNUC__)
    if (m->friction == SK_FRICTION_COULOMB) {
        if (fext)
            aba_pair_run(m, ws, q, qd, tau, 1, fext, SK_FRICTION_COULOMB, ffric, h0, h1, qdd0,
                         qdd1);
        else
            aba_pair_run(m, ws, q, qd, tau, 0, NULL, SK_FRICTION_COULOMB, ffric, h0, h1, qdd0,
                         qdd1);
        return;
    }
    if (m->friction == SK_FRICTION_VISCOUS) {
        aba_pair_run(m, ws, q, qd, tau, fext != NULL, fext, SK_FRICTION_VISCOUS, ffric, h0, h1,
                     qdd0, qdd1);
        return;
    }
#endif
    sk__forward_implicit(m, ws, q, qd, tau, fext, h0, ffric, qdd0);
    sk__forward_implicit_again(m, ws, q, qd, tau, fext, h1, qdd1);
}

void sk_forward(const sk_model *m, sk_data *d)
{
    sk__forward_at(m, d->ws, d->q, d->qd, d->tau, d->fext, d->ffric, d->qdd);
}

void sk_forward_damped(const sk_model *m, sk_data *d, double h)
{
    sk__forward_implicit(m, d->ws, d->q, d->qd, d->tau, d->fext, h, d->ffric, d->qdd);
}

SK_CLONES
void sk_friction_eval(const sk_model *m, sk_data *d)
{
    const int n = m->n;
    const sk_friction mode = m->friction;
    const fric_par fp = fric_params(m);
    double vx = d->qd[0], vy = d->qd[1];
    for (int i = 0; i < n; i++) {
        const double w = d->qd[2 + i], l = m->half_len[i];
        double c, s;
        sk_sincos(d->q[2 + i], &s, &c); /* as in aba_run */
        const double cx = l * c, cy = l * s;
        const double vcx = vx - w * cy, vcy = vy + w * cx;
        double zt, zn, fx = 0.0, fy = 0.0;
        if (mode == SK_FRICTION_COULOMB) {
            friction_slip(&fp, SK_FRICTION_COULOMB, c, s, vcx, vcy, &zt, &zn);
            friction_force(&fp, SK_FRICTION_COULOMB, i, c, s, zt, zn, &fx, &fy);
        } else if (mode == SK_FRICTION_VISCOUS) {
            friction_slip(&fp, SK_FRICTION_VISCOUS, c, s, vcx, vcy, &zt, &zn);
            friction_force(&fp, SK_FRICTION_VISCOUS, i, c, s, zt, zn, &fx, &fy);
        }
        d->ffric[3 * i] = 0.0;
        d->ffric[3 * i + 1] = fx;
        d->ffric[3 * i + 2] = fy;
        vx -= w * (2.0 * cy); /* velocity of the next joint point (as in aba_run) */
        vy += w * (2.0 * cx);
    }
}

/* ---- SK_ROSENBROCK: two stages at the midpoint position sharing one factorisation ----
 *
 * With q_m = q + h qd / 2 held, the velocities take one step of the W-method ROS2
 * (Verwer et al. 1999; second order whatever W and g, L-stable for g = 1 -+ 1/sqrt 2;
 * 1 - 1/sqrt 2 has the smaller error, docs/kernel-step.md):
 *   W k1 = a(q_m, v0),  W k2 = a(q_m, v0 + h k1) - 2 k1,  v1 = v0 + h (3 k1 + k2) / 2,
 * W = I + g h M^-1 K, K = J^T D J at (q_m, v0).  Multiplied by M, with k2' = k2 + 2 k1:
 *   (M + g h K) k1 = F(q_m, v0),  (M + g h K) k2' = F(q_m, v0 + h k1) + 2 g h K k1,
 *   v1 = v0 + h (k1 + k2') / 2,
 * so both solves use the articulated inertias of the first (pass 2's inertia half and the
 * base's inverse are kept).  The friction of stage 2 is stage 1's linearised,
 * f(v0) - D (v_c2 - v_c1): it differs from f(v_c2) by O(h^2), which keeps the order, and at
 * steps far above v_eps / (mu g) one linearisation in the step is far more accurate than
 * the stiff sign evaluated where stage 1 overshoots (docs/kernel-step.md); with
 * 2 g h K k1 = 2 g D (v_c2 - v_c1) the centre force of stage 2 is
 * f(v0) + (2 g - 1) D (v_c2 - v_c1).  Then q1 = q_m + h v1 / 2.
 *
 * Everything at a link centre is taken in the link frame (e, n) = ((c, s), (-s, c)):
 * there D = diag(kt, kn) / (g h), the centre velocity is (vt, vn) = (v_P . e, v_P . n +
 * l w) with v_P the rear joint's, a force (Ft, Fn) at the centre has the moment l Fn about
 * P, and H rp = kn l n, so the damping adds kn (l^2, -l s, l c) to the inertia's first row
 * and kn I + (kt - kn) e e^T to its lower block. */
#define SK_ROS2_GAMMA 0.29289321881345247560 /* 1 - 1/sqrt(2) */

/* friction_slip_jac's signs and slopes of a slip (vt, vn) already in the link frame. */
static SK_INLINE void sgn_eps2_jac(double vt, double vn, double eps2, double *zt, double *zn,
                                   double *dzt, double *dzn)
{
#if defined(__GNUC__)
    const sk_v2d v = {vt, vn};
    const sk_v2d e2 = {eps2, eps2};
    const sk_v2d q = v * v + e2;
#if defined(__SSE2__)
    const sk_v2d r = __builtin_ia32_sqrtpd(q);
#else
    const sk_v2d r = {sqrt(q[0]), sqrt(q[1])};
#endif
    const sk_v2d z = v / r, dz = e2 / (q * r);
    *zt = z[0];
    *zn = z[1];
    *dzt = dz[0];
    *dzn = dz[1];
#else
    const double qt = vt * vt + eps2, qn = vn * vn + eps2;
    const double rt = sqrt(qt), rn = sqrt(qn);
    *zt = vt / rt;
    *zn = vn / rn;
    *dzt = eps2 / (qt * rt);
    *dzn = eps2 / (qn * rn);
#endif
}

static SK_INLINE int ros2_run(const sk_model *m, sk_workspace *ws, double *restrict q,
                               double *restrict qd, const double *tau, int has_wext,
                               const double *wext, sk_friction mode, double *ffric, double h,
                               double *restrict qdd)
{
    const int n = m->n, nq = n + 2;
    sk_link_ws *restrict L = ws->link;
    const double *mass = m->mass, *half_len = m->half_len, *inertia = m->inertia;
    const fric_par fp = fric_params(m);
    const int damp = mode != SK_FRICTION_NONE;
    const double hh = 0.5 * h, hd = SK_ROS2_GAMMA * h, eps2 = fp.eps2;
    double *restrict k1 = ws->acc;

    /* ---- stage 1 at (q_m, v0): the damped forward dynamics, keeping what stage 2 reuses */
    link_trig(L, n, q, qd, hh);
    /* kinematics and the friction's slip (square roots and divisions overlap across links) */
    double vx = qd[0], vy = qd[1], wprev = 0.0;
    for (int i = 0; i < n; i++) {
        sk_link_ws *k = &L[i];
        const double c = k->c, s = k->s, li = half_len[i], w = qd[2 + i];
        const double psid = w - wprev;
        k->cb1 = psid * vy;
        k->cb2 = -psid * vx;
        const double vt = vx * c + vy * s, vn = (vy * c - vx * s) + li * w;
        k->vt = vt;
        k->vn = vn;
        if (mode == SK_FRICTION_COULOMB) {
            sgn_eps2_jac(vt, vn, eps2, &k->zt, &k->zn, &k->dzt, &k->dzn);
        }
        const double rx = 2.0 * li * c, ry = 2.0 * li * s;
        k->rx = rx;
        k->ry = ry;
        vx -= w * ry;
        vy += w * rx;
        wprev = w;
    }
    /* forces, rigid-body inertias with the damping, bias forces */
    double chx = 0.0, chy = 0.0;
    for (int i = 0; i < n; i++) {
        sk_link_ws *k = &L[i];
        const double c = k->c, s = k->s;
        const double mi = mass[i], li = half_len[i], w = qd[2 + i];
        double Ft = 0.0, Fn = 0.0, nz = 0.0;
        if (has_wext) {
            nz = wext[3 * i];
            const double ex = wext[3 * i + 1], ey = wext[3 * i + 2];
            Ft = ex * c + ey * s;
            Fn = ey * c - ex * s;
            k->et = Ft;
            k->en = Fn;
        }
        double mk = mi;
        if (damp) {
            double st, sn, kt, kn;
            if (mode == SK_FRICTION_COULOMB) {
                const double mg = mi * fp.g;
                st = fp.mu_t[i] * mg;
                sn = fp.mu_n[i] * mg;
                kt = hd * st * k->dzt;
                kn = hd * sn * k->dzn;
                st *= k->zt;
                sn *= k->zn;
            } else {
                st = fp.c_t[i] * k->vt;
                sn = fp.c_n[i] * k->vn;
                kt = hd * fp.c_t[i];
                kn = hd * fp.c_n[i];
            }
            if (ffric) { /* the friction (-st, -sn) in the world frame */
                ffric[3 * i] = 0.0;
                ffric[3 * i + 1] = -st * c + sn * s;
                ffric[3 * i + 2] = -st * s - sn * c;
            }
            k->kt = kt;
            k->kn = kn;
            k->ft = st;
            k->fn = sn;
            /* the damping acts on the whole acceleration J qdd + c^_i; the bias takes back
             * H c^_i (c^_i = sum_{j<=i} c_j, pure linear), a force at the centre */
            chx += k->cb1;
            chy += k->cb2;
            const double cht = chx * c + chy * s, chn = chy * c - chx * s;
            Ft += kt * cht - st;
            Fn += kn * chn - sn;
            mk += kn;
            const double dk = kt - kn;
            k->ia[3] = mk + dk * c * c;
            k->ia[4] = dk * c * s;
            k->ia[5] = mk + dk * s * s;
        }
        const double mw = mi * w;
        const double Pt = -mw * k->vn - Ft, Pn = mw * k->vt - Fn;
        const double cx = 0.5 * k->rx, cy = 0.5 * k->ry;
        k->ia[0] = inertia[i] + li * li * mk;
        k->ia[1] = -cy * mk;
        k->ia[2] = cx * mk;
        k->pa[0] = li * Pn - nz;
        k->pa[1] = Pt * c - Pn * s;
        k->pa[2] = Pt * s + Pn * c;
    }
    /* pass 2 (as aba_run's, the lower block whole in ia[3..5]), keeping its inertia half */
    double a = L[n - 1].ia[0], b = L[n - 1].ia[1], c = L[n - 1].ia[2];
    double d = mass[n - 1], e = 0.0, f = mass[n - 1];
    if (damp) {
        d = L[n - 1].ia[3];
        e = L[n - 1].ia[4];
        f = L[n - 1].ia[5];
    }
    double q0 = L[n - 1].pa[0], q1 = L[n - 1].pa[1], q2 = L[n - 1].pa[2];
    for (int i = n - 1; i >= 1; i--) {
        sk_link_ws *k = &L[i];
        const sk_link_ws *p = &L[i - 1];
        const double rx = p->rx, ry = p->ry, cb1 = k->cb1, cb2 = k->cb2;
        const double tq = tau[i - 1];
        const double inv_d = 1.0 / a;
        const double ud = (-tq - q0) * inv_d;
        const double s = ry * b - rx * c;
        const double bd = b * inv_d, cd = c * inv_d, sd = s * inv_d;
        const double d2 = d - b * bd, e2 = e - b * cd, f2 = f - c * cd;
        k->ud = ud;
        k->h = sd;
        k->kb = bd;
        k->kc = cd;
        k->id = inv_d;
        k->sa = s;
        k->ba = b;
        k->ca = c;
        k->d2 = d2;
        k->e2 = e2;
        k->f2 = f2;
        const double r1 = q1 + (d2 * cb1 + e2 * cb2);
        const double r2 = q2 + (e2 * cb1 + f2 * cb2);
        const double w0 = (p->pa[0] - tq) + (rx * r2 - ry * r1);
        const double g1 = rx * e - ry * d, g2 = rx * f - ry * e;
        q0 = w0 - s * ud;
        q1 = p->pa[1] + (r1 + b * ud);
        q2 = p->pa[2] + (r2 + c * ud);
        a = (p->ia[0] + (rx * g2 - ry * g1)) - (s * s) * inv_d;
        b = (p->ia[1] + g1) + b * sd;
        c = (p->ia[2] + g2) + c * sd;
        if (damp) {
            d = p->ia[3] + d2;
            e = p->ia[4] + e2;
            f = p->ia[5] + f2;
        } else {
            const double mp = mass[i - 1];
            d = mp + d2;
            e = e2;
            f = mp + f2;
        }
    }
    double *restrict bi = ws->base_inv;
    {
        const double c00 = d * f - e * e, c01 = c * e - b * f, c02 = b * e - c * d;
        const double c11 = a * f - c * c, c12 = b * c - a * e, c22 = a * d - b * b;
        const double inv_det = 1.0 / (a * c00 + b * c01 + c * c02);
        bi[0] = c00 * inv_det;
        bi[1] = c01 * inv_det;
        bi[2] = c02 * inv_det;
        bi[3] = c11 * inv_det;
        bi[4] = c12 * inv_det;
        bi[5] = c22 * inv_det;
    }
    /* stage 1's base and pass 3 (as aba_run's) into k1, fused with stage 2's velocity
     * terms, friction and bias at (q_m, v2 = v0 + h k1), link by link tail to head; the
     * friction f(v0) + (2 g - 1) D (v_c2 - v_c1) is -(ft, fn) + (2 g - 1) / (g h) diag(kt, kn)
     * (dvt, dvn) in the link frame */
    double a0 = -(bi[0] * q0 + bi[1] * q1 + bi[2] * q2);
    double a1 = -(bi[1] * q0 + bi[3] * q1 + bi[4] * q2);
    double a2 = -(bi[2] * q0 + bi[4] * q1 + bi[5] * q2);
    k1[0] = a1 - L[0].cb1;
    k1[1] = a2 - L[0].cb2;
    const double kf = (2.0 * SK_ROS2_GAMMA - 1.0) / (SK_ROS2_GAMMA * h);
    vx = qd[0] + h * k1[0];
    vy = qd[1] + h * k1[1];
    wprev = 0.0;
    chx = 0.0;
    chy = 0.0;
    for (int i = 0; i < n; i++) {
        sk_link_ws *k = &L[i];
        k1[2 + i] = a0;
        const double cs = k->c, sn = k->s, li = half_len[i];
        const double w = qd[2 + i] + h * a0;
        const double psid = w - wprev;
        const double cb1 = psid * vy, cb2 = -psid * vx;
        const double vt = vx * cs + vy * sn, vn = (vy * cs - vx * sn) + li * w;
        double Ft = 0.0, Fn = 0.0, nz = 0.0;
        if (has_wext) {
            nz = wext[3 * i];
            Ft = k->et;
            Fn = k->en;
        }
        if (damp) {
            chx += cb1;
            chy += cb2;
            const double cht = chx * cs + chy * sn, chn = chy * cs - chx * sn;
            Ft += k->kt * (cht + kf * (vt - k->vt)) - k->ft;
            Fn += k->kn * (chn + kf * (vn - k->vn)) - k->fn;
        }
        const double mw = mass[i] * w;
        const double Pt = -mw * vn - Ft, Pn = mw * vt - Fn;
        k->pa[0] = li * Pn - nz;
        k->pa[1] = Pt * cs - Pn * sn;
        k->pa[2] = Pt * sn + Pn * cs;
        vx -= w * k->ry;
        vy += w * k->rx;
        wprev = w;
        if (i + 1 < n) { /* stage 1's pass 3 to the next link (its stage-1 c_i) */
            const sk_link_ws *kn1 = &L[i + 1];
            const double b1 = a1 + kn1->cb1, b2 = a2 + kn1->cb2;
            const double a0n = (kn1->ud - kn1->kb * b1 - kn1->kc * b2) + kn1->h * a0;
            a1 = b1 - a0 * k->ry;
            a2 = b2 + a0 * k->rx;
            a0 = a0n;
        }
        k->cb1 = cb1; /* stage 2's from here on */
        k->cb2 = cb2;
    }
    /* stage 2: pass 2's bias half with the kept inertias */
    q0 = L[n - 1].pa[0];
    q1 = L[n - 1].pa[1];
    q2 = L[n - 1].pa[2];
    for (int i = n - 1; i >= 1; i--) {
        sk_link_ws *k = &L[i];
        const sk_link_ws *p = &L[i - 1];
        const double rx = p->rx, ry = p->ry, cb1 = k->cb1, cb2 = k->cb2;
        const double tq = tau[i - 1];
        const double ud = (-tq - q0) * k->id;
        k->ud = ud;
        const double r1 = q1 + (k->d2 * cb1 + k->e2 * cb2);
        const double r2 = q2 + (k->e2 * cb1 + k->f2 * cb2);
        const double w0 = (p->pa[0] - tq) + (rx * r2 - ry * r1);
        q0 = w0 - k->sa * ud;
        q1 = p->pa[1] + (r1 + k->ba * ud);
        q2 = p->pa[2] + (r2 + k->ca * ud);
    }
    /* stage 2's base and pass 3 into k2', fused with the update: v1 = v0 + h (k1 + k2') / 2,
     * q1 = q_m + h v1 / 2 = q0 + h (v0 + v1) / 2; and the quick state check (step.c) */
    double nan_sum = 0.0, vmax = 0.0;
#define SK_ROS2_UPDATE(j, k2j)                                                             \
    do {                                                                                   \
        const double acc_ = 0.5 * (k1[j] + (k2j)), v0_ = qd[j], v1_ = v0_ + h * acc_;      \
        const double q1_ = q[j] + hh * (v0_ + v1_);                                        \
        qdd[j] = acc_;                                                                     \
        q[j] = q1_;                                                                        \
        qd[j] = v1_;                                                                       \
        nan_sum += ((q1_ + v1_) + acc_) * 0.0; /* NaN: one not finite (or overflow) */      \
        const double av_ = fabs(v1_);                                                      \
        vmax = av_ > vmax ? av_ : vmax;                                                    \
    } while (0)
    a0 = -(bi[0] * q0 + bi[1] * q1 + bi[2] * q2);
    a1 = -(bi[1] * q0 + bi[3] * q1 + bi[4] * q2);
    a2 = -(bi[2] * q0 + bi[4] * q1 + bi[5] * q2);
    SK_ROS2_UPDATE(0, a1 - L[0].cb1);
    SK_ROS2_UPDATE(1, a2 - L[0].cb2);
    SK_ROS2_UPDATE(2, a0);
    for (int i = 1; i < n; i++) {
        const sk_link_ws *k = &L[i];
        const double b1 = a1 + k->cb1, b2 = a2 + k->cb2;
        const double a0n = (k->ud - k->kb * b1 - k->kc * b2) + k->h * a0;
        a1 = b1 - a0 * L[i - 1].ry;
        a2 = b2 + a0 * L[i - 1].rx;
        a0 = a0n;
        SK_ROS2_UPDATE(2 + i, a0);
    }
#undef SK_ROS2_UPDATE
    (void)nq;
    return nan_sum == 0.0 && !(vmax > m->runaway_speed);
}

SK_CLONES
int sk__step_rosenbrock(const sk_model *m, sk_workspace *ws, double *q, double *qd,
                        const double *tau, const double *fext, double h, double *ffric,
                        double *qdd)
{
    /* zero wrenches (the usual case) take the loops without them: the bits of all of them
     * but the signs ORed together (a branch-free loop) are zero only if each is +-0 */
    uint64_t bits = 0;
    if (fext) {
        const int nw = 3 * m->n;
        int k = 0;
#if defined(__GNUC__)
        typedef uint64_t sk_v2u __attribute__((vector_size(16)));
        sk_v2u acc = {0, 0};
        for (; k + 1 < nw; k += 2) {
            sk_v2u u;
            memcpy(&u, &fext[k], sizeof u);
            acc |= u;
        }
        bits = acc[0] | acc[1];
#endif
        for (; k < nw; k++) {
            uint64_t u;
            memcpy(&u, &fext[k], sizeof u);
            bits |= u;
        }
    }
    const int wext = (bits << 1) != 0;
    if (m->friction == SK_FRICTION_COULOMB) {
        if (wext)
            return ros2_run(m, ws, q, qd, tau, 1, fext, SK_FRICTION_COULOMB, ffric, h, qdd);
        return ros2_run(m, ws, q, qd, tau, 0, NULL, SK_FRICTION_COULOMB, ffric, h, qdd);
    }
    if (m->friction == SK_FRICTION_VISCOUS)
        return ros2_run(m, ws, q, qd, tau, wext, fext, SK_FRICTION_VISCOUS, ffric, h, qdd);
    if (ffric)
        for (int i = 0; i < 3 * m->n; i++)
            ffric[i] = 0.0;
    return ros2_run(m, ws, q, qd, tau, wext, fext, SK_FRICTION_NONE, NULL, h, qdd);
}
