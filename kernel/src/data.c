/* data.c: the mutable data (state, inputs, outputs) and its workspace, allocated once. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kernel_internal.h"

typedef struct {
    sk_data pub;          /* first member: a sk_data * points here */
    sk_workspace ws;
    double *block;
    sk_link_ws *links;
} sk_data_alloc;

sk_data *sk_data_new(const sk_model *m)
{
    if (!m || m->n < SK_MIN_LINKS || m->n > SK_MAX_LINKS)
        return NULL;
    const size_t n = (size_t)m->n, nq = n + 2;
    sk_data_alloc *a = calloc(1, sizeof *a);
    if (!a)
        return NULL;
    /* q qd qdd, tau, fext ffric, ws: wext, 7 RK4 vectors, the diagnostics' key and centres */
    const size_t total = 3 * nq + (n - 1) + 6 * n + 3 * n + 7 * nq + (2 * nq + n) + SK_LINK_STATE * n;
    a->block = calloc(total, sizeof(double));
    a->links = calloc(n, sizeof(sk_link_ws));
    if (!a->block || !a->links) {
        free(a->block);
        free(a->links);
        free(a);
        return NULL;
    }
    double *b = a->block;
    sk_data *d = &a->pub;
    d->q = b, b += nq;
    d->qd = b, b += nq;
    d->qdd = b, b += nq;
    d->tau = b, b += n - 1;
    d->fext = b, b += 3 * n;
    d->ffric = b, b += 3 * n;
    sk_workspace *ws = &a->ws;
    ws->n = m->n;
    ws->link = a->links;
    ws->wext = b, b += 3 * n;
    ws->q0 = b, b += nq;
    ws->qd0 = b, b += nq;
    ws->qs = b, b += nq;
    ws->qds = b, b += nq;
    ws->dq = b, b += nq;
    ws->dqd = b, b += nq;
    ws->acc = b, b += nq;
    ws->diag_key = b, b += 2 * nq + n;
    ws->diag_cs = b, b += SK_LINK_STATE * n;
    ws->diag_valid = 0;
    d->ws = ws;
    sk_reset(m, d);
    return d;
}

void sk_data_free(sk_data *d)
{
    if (!d)
        return;
    sk_data_alloc *a = (sk_data_alloc *)d;
    free(a->block);
    free(a->links);
    free(a);
}

void sk_reset(const sk_model *m, sk_data *d)
{
    const size_t n = (size_t)m->n, nq = n + 2;
    memset(d->q, 0, nq * sizeof(double));
    memset(d->qd, 0, nq * sizeof(double));
    memset(d->qdd, 0, nq * sizeof(double));
    memset(d->tau, 0, (n - 1) * sizeof(double));
    memset(d->fext, 0, 3 * n * sizeof(double));
    memset(d->ffric, 0, 3 * n * sizeof(double));
    d->t = 0.0;
    d->step = 0;
    d->warn.code = SK_OK;
    d->warn.step = 0;
    d->warn.link = 0;
}

const char *sk_warning_str(const sk_warning *w, char *buf, size_t len)
{
    if (!buf || !len)
        return "";
    switch (w->code) {
    case SK_OK:
        snprintf(buf, len, "no numerical problem");
        break;
    case SK_WARN_NONFINITE:
        snprintf(buf, len, "non-finite state at step %ld, link %d", w->step, w->link);
        break;
    case SK_WARN_RUNAWAY:
        snprintf(buf, len, "runaway speed at step %ld, link %d", w->step, w->link);
        break;
    default:
        snprintf(buf, len, "unknown warning %d at step %ld, link %d", (int)w->code, w->step,
                 w->link);
        break;
    }
    return buf;
}
