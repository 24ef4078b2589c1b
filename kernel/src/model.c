/* model.c: the constant model (paper's robot as defaults), its checks and derived data. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "snake/kernel.h"

/* The public struct plus the size it was allocated for, so that sk_model_finish can
 * catch a changed n. */
typedef struct {
    sk_model pub; /* first member: a sk_model * points here */
    int cap;      /* links the arrays hold                   */
    double *block;
} sk_model_alloc;

/* Paper's robot (docs/design.md, "The paper's parameters", paper section V). */
#define SK_DEFAULT_MASS 0.1      /* kg   */
#define SK_DEFAULT_HALF_LEN 0.08 /* m: link length 0.16 m */
#define SK_DEFAULT_HALF_WID 0.025 /* m: link width 0.05 m  */
#define SK_DEFAULT_MU_T 0.05
#define SK_DEFAULT_MU_N 0.5
#define SK_DEFAULT_GRAVITY 9.81
/* Viscous alternative: the same force as the Coulomb model at 0.1 m/s (a typical link
 * speed of the paper's gait): c = mu m g / 0.1 m/s. */
#define SK_DEFAULT_C_T (SK_DEFAULT_MU_T * SK_DEFAULT_MASS * SK_DEFAULT_GRAVITY / 0.1)
#define SK_DEFAULT_C_N (SK_DEFAULT_MU_N * SK_DEFAULT_MASS * SK_DEFAULT_GRAVITY / 0.1)
/* Velocity scale of the regularised sign (docs/kernel.md, docs/kernel-step.md):
 * 1 mm/s, small against the gait's link speeds (several cm/s). */
#define SK_DEFAULT_V_EPS 1e-3
/* |qd| component limit for SK_WARN_RUNAWAY: 1e3 m/s or rad/s is far beyond anything a
 * snake robot can do, and well before a blow-up overflows. */
#define SK_DEFAULT_RUNAWAY_SPEED 1e3

sk_model *sk_model_new(int n)
{
    if (n < SK_MIN_LINKS || n > SK_MAX_LINKS)
        return NULL;
    sk_model_alloc *a = calloc(1, sizeof *a);
    if (!a)
        return NULL;
    a->block = calloc((size_t)8 * (size_t)n, sizeof(double));
    if (!a->block) {
        free(a);
        return NULL;
    }
    a->cap = n;
    sk_model *m = &a->pub;
    m->n = n;
    double *b = a->block;
    m->mass = b;
    m->half_len = b + n;
    m->half_wid = b + 2 * n;
    m->mu_t = b + 3 * n;
    m->mu_n = b + 4 * n;
    m->c_t = b + 5 * n;
    m->c_n = b + 6 * n;
    m->inertia = b + 7 * n;
    for (int i = 0; i < n; i++) {
        m->mass[i] = SK_DEFAULT_MASS;
        m->half_len[i] = SK_DEFAULT_HALF_LEN;
        m->half_wid[i] = SK_DEFAULT_HALF_WID;
        m->mu_t[i] = SK_DEFAULT_MU_T;
        m->mu_n[i] = SK_DEFAULT_MU_N;
        m->c_t[i] = SK_DEFAULT_C_T;
        m->c_n[i] = SK_DEFAULT_C_N;
    }
    m->gravity = SK_DEFAULT_GRAVITY;
    m->v_eps = SK_DEFAULT_V_EPS;
    m->friction = SK_FRICTION_COULOMB;
    m->runaway_speed = SK_DEFAULT_RUNAWAY_SPEED;
    if (sk_model_finish(m, NULL, 0) != 0) {
        sk_model_free(m);
        return NULL;
    }
    return m;
}

void sk_model_free(sk_model *m)
{
    if (!m)
        return;
    sk_model_alloc *a = (sk_model_alloc *)m;
    free(a->block);
    free(a);
}

static int bad(char *err, size_t len, const char *what, int link, const char *req, double v)
{
    if (err && len) {
        if (link > 0)
            snprintf(err, len, "%s of link %d must be %s (got %g)", what, link, req, v);
        else
            snprintf(err, len, "%s must be %s (got %g)", what, req, v);
    }
    return -1;
}

int sk_model_finish(sk_model *m, char *err, size_t errlen)
{
    const sk_model_alloc *a = (const sk_model_alloc *)m;
    if (m->n < SK_MIN_LINKS || m->n > SK_MAX_LINKS || m->n != a->cap) {
        if (err && errlen)
            snprintf(err, errlen, "links n must be %d..%d and equal to sk_model_new's (got %d)",
                     SK_MIN_LINKS, SK_MAX_LINKS, m->n);
        return -1;
    }
    for (int i = 0; i < m->n; i++) {
        if (!(m->mass[i] > 0.0) || !isfinite(m->mass[i]))
            return bad(err, errlen, "mass", i + 1, "positive and finite", m->mass[i]);
        if (!(m->half_len[i] > 0.0) || !isfinite(m->half_len[i]))
            return bad(err, errlen, "half_len", i + 1, "positive and finite", m->half_len[i]);
        if (!(m->half_wid[i] >= 0.0) || !isfinite(m->half_wid[i]))
            return bad(err, errlen, "half_wid", i + 1, "finite and >= 0", m->half_wid[i]);
        if (!(m->mu_t[i] >= 0.0) || !isfinite(m->mu_t[i]))
            return bad(err, errlen, "mu_t", i + 1, "finite and >= 0", m->mu_t[i]);
        if (!(m->mu_n[i] >= 0.0) || !isfinite(m->mu_n[i]))
            return bad(err, errlen, "mu_n", i + 1, "finite and >= 0", m->mu_n[i]);
        if (!(m->c_t[i] >= 0.0) || !isfinite(m->c_t[i]))
            return bad(err, errlen, "c_t", i + 1, "finite and >= 0", m->c_t[i]);
        if (!(m->c_n[i] >= 0.0) || !isfinite(m->c_n[i]))
            return bad(err, errlen, "c_n", i + 1, "finite and >= 0", m->c_n[i]);
    }
    if (!(m->gravity >= 0.0) || !isfinite(m->gravity))
        return bad(err, errlen, "gravity", 0, "finite and >= 0", m->gravity);
    if (!(m->v_eps > 0.0) || !isfinite(m->v_eps))
        return bad(err, errlen, "v_eps", 0, "positive and finite", m->v_eps);
    if (!(m->runaway_speed > 0.0))
        return bad(err, errlen, "runaway_speed", 0, "positive (or +inf: no check)",
                   m->runaway_speed);
    if (m->friction != SK_FRICTION_NONE && m->friction != SK_FRICTION_COULOMB &&
        m->friction != SK_FRICTION_VISCOUS)
        return bad(err, errlen, "friction model", 0, "NONE, COULOMB or VISCOUS", (double)m->friction);
    for (int i = 0; i < m->n; i++) {
        const double l2 = 2.0 * m->half_len[i], w2 = 2.0 * m->half_wid[i];
        /* Rectangle of length 2l and width 2w about its centre: m (4l^2 + 4w^2) / 12. */
        m->inertia[i] = m->mass[i] * (l2 * l2 + w2 * w2) / 12.0;
    }
    return 0;
}
