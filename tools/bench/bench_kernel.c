/* bench_kernel.c: nanoseconds per forward-dynamics call of the kernel against MuJoCo's
 * mj_forward on the same planar chain (medians of repetitions, measured side by side in
 * one run), and the independent cross-check of accelerations against MuJoCo, which
 * fails the bench (exit 1) when they disagree.
 *   bench_kernel           cross-check, then the timing table
 *   bench_kernel --check   cross-check only
 *   bench_kernel --state N the bench's frictionless state for N links and sk_aba's qdd, one
 *                          line each of q, qd, tau, qdd (for tools/bench/bench_pinocchio.py) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_kernel_mj.h"
#include "snake/kernel.h"

/* Relative 2-norm difference allowed between MuJoCo's accelerations and the kernel's:
 * both are exact up to rounding (MuJoCo factorizes the dense chain mass matrix), so
 * they differ by about cond(M) * 1e-16; 1e-8 leaves room for cond(M) ~ 1e7. */
#define MJ_REL_TOL 1e-8
#define CHECK_STATES 25
#define REPS 21             /* batches per measurement; the median is reported */
#define BATCH_NS 1e6        /* each batch lasts about 1 ms of CPU time */
#define TARGET_MJ_RATIO 10.0 /* N = 6: at least 10x faster than mj_forward */
#define TARGET_LINEAR 20.0   /* N = 96 costs no more than 20x N = 6 */

/* CPU time of this thread: on a shared machine the time the thread spends descheduled
 * would otherwise land in whichever batch it interrupts. */
static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int crosscheck(void)
{
    const int ns[] = {2, 3, 6, 17, 64};
    int bad = 0;
    printf("Cross-check against MuJoCo %s mj_forward (frictionless, random states, torques "
           "and link wrenches, %d states each; tolerance %.0e relative):\n",
           mj_versionString(), CHECK_STATES, MJ_REL_TOL);
    for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
        char err[1000] = "";
        const double e = bkmj_crosscheck(ns[k], CHECK_STATES, 1000u + k, err, sizeof err);
        const int ok = e <= MJ_REL_TOL;
        printf("  N = %3d: max relative difference %.2e  %s%s%s\n", ns[k], e,
               ok ? "agree" : "DISAGREE", err[0] ? ": " : "", err);
        bad |= !ok;
    }
    return bad;
}

typedef struct {
    double sk_fwd, sk_aba, mj, sk_damped, st_imp, st_ros;
} timing;

static char mj_note[100]; /* why MuJoCo could not be timed, for the table */

/* Calls per batch so that a batch lasts about BATCH_NS. */
static long calibrate(double per_call_ns)
{
    long c = (long)(BATCH_NS / per_call_ns);
    return c < 1 ? 1 : c;
}

/* The timed state: a serpentine shape in motion, with torques. */
static void bench_state(const sk_model *m, sk_data *d)
{
    const int n = m->n;
    for (int i = 0; i < n; i++) {
        d->q[2 + i] = 0.3 * sin(0.9 * i);
        d->qd[2 + i] = 0.5 * cos(0.7 * i);
    }
    d->qd[0] = 0.05;
    d->qd[1] = 0.01;
    for (int i = 0; i < n - 1; i++)
        d->tau[i] = 0.01 * sin(1.3 * i);
}

static int print_state(int n)
{
    sk_model *m = sk_model_new(n);
    if (!m) {
        fprintf(stderr, "bench_kernel: --state: N must be %d..%d\n", SK_MIN_LINKS, SK_MAX_LINKS);
        return 2;
    }
    m->friction = SK_FRICTION_NONE;
    sk_model_finish(m, NULL, 0);
    sk_data *d = sk_data_new(m);
    bench_state(m, d);
    sk_aba(m, d->ws, d->q, d->qd, d->tau, NULL, d->qdd);
    const double *rows[4] = {d->q, d->qd, d->tau, d->qdd};
    const int len[4] = {n + 2, n + 2, n - 1, n + 2};
    printf("links %d mass %.17g half_len %.17g inertia %.17g\n", n, m->mass[0], m->half_len[0],
           m->inertia[0]);
    for (int r = 0; r < 4; r++)
        for (int k = 0; k < len[r]; k++)
            printf("%.17g%c", rows[r][k], k + 1 < len[r] ? ' ' : '\n');
    sk_data_free(d);
    sk_model_free(m);
    return 0;
}

static timing time_links(int n)
{
    sk_model *m = sk_model_new(n); /* the paper's links, Coulomb friction */
    sk_data *d = sk_data_new(m);
    bench_state(m, d);
    /* MuJoCo 2.2.2's XML parser refuses elements nested deeper than 100 (one body per
     * link), so long chains have no MuJoCo column. */
    char err[1000] = "";
    mjModel *mm = bkmj_model(m, err, sizeof err);
    mjData *md = mm ? mj_makeData(mm) : NULL;
    if (md)
        bkmj_set(m, d, mm, md);
    else
        snprintf(mj_note, sizeof mj_note, "%s",
                 strstr(err, "XML_ELEMENT_DEPTH_EXCEEDED") ? "XML_ELEMENT_DEPTH_EXCEEDED"
                                                           : "model load failed");
    /* the two friction-implicit steps of 2 ms, each on its own data stepping on from the
     * timed state (friction keeps it bounded) */
    sk_data *di = sk_data_new(m), *dr = sk_data_new(m);
    bench_state(m, di);
    bench_state(m, dr);
    sk_model *mf = sk_model_new(n); /* same, frictionless, for the ABA alone */
    mf->friction = SK_FRICTION_NONE;
    sk_model_finish(mf, NULL, 0);

    /* rough per-call costs for the batch sizes */
    double t0 = now_ns();
    for (int k = 0; k < 50; k++)
        sk_forward(m, d);
    const long c_sk = calibrate((now_ns() - t0) / 50);
    long c_mj = 1;
    if (md) {
        t0 = now_ns();
        for (int k = 0; k < 5; k++)
            mj_forward(mm, md);
        c_mj = calibrate((now_ns() - t0) / 5);
    }

    double a[REPS], b[REPS], c[REPS], e[REPS], fi[REPS], fr[REPS];
    for (int r = 0; r < REPS; r++) { /* interleaved, so that noise hits all alike */
        t0 = now_ns();
        for (long k = 0; k < c_sk; k++)
            sk_forward(m, d);
        a[r] = (now_ns() - t0) / (double)c_sk;
        t0 = now_ns();
        for (long k = 0; k < c_sk; k++)
            sk_aba(mf, d->ws, d->q, d->qd, d->tau, d->fext, d->qdd);
        b[r] = (now_ns() - t0) / (double)c_sk;
        t0 = now_ns();
        for (long k = 0; k < c_sk; k++)
            sk_forward_damped(m, d, 2e-3);
        e[r] = (now_ns() - t0) / (double)c_sk;
        t0 = now_ns();
        for (long k = 0; k < c_sk / 3; k++)
            sk_step(m, di, 2e-3, SK_IMPLICIT);
        fi[r] = (now_ns() - t0) / (double)(c_sk / 3);
        t0 = now_ns();
        for (long k = 0; k < c_sk / 3; k++)
            sk_step(m, dr, 2e-3, SK_ROSENBROCK);
        fr[r] = (now_ns() - t0) / (double)(c_sk / 3);
        c[r] = NAN;
        if (md) {
            t0 = now_ns();
            for (long k = 0; k < c_mj; k++)
                mj_forward(mm, md);
            c[r] = (now_ns() - t0) / (double)c_mj;
        }
    }
    qsort(a, REPS, sizeof a[0], cmp_double);
    qsort(b, REPS, sizeof b[0], cmp_double);
    qsort(e, REPS, sizeof e[0], cmp_double);
    qsort(fi, REPS, sizeof fi[0], cmp_double);
    qsort(fr, REPS, sizeof fr[0], cmp_double);
    if (md)
        qsort(c, REPS, sizeof c[0], cmp_double);
    timing t = {a[REPS / 2], b[REPS / 2], c[REPS / 2], e[REPS / 2], fi[REPS / 2], fr[REPS / 2]};
    if (di->warn.code != SK_OK || dr->warn.code != SK_OK)
        fprintf(stderr, "bench_kernel: N = %d: a timed step went wrong\n", n);
    sk_data_free(di);
    sk_data_free(dr);
    if (md)
        mj_deleteData(md);
    if (mm)
        mj_deleteModel(mm);
    sk_data_free(d);
    sk_model_free(m);
    sk_model_free(mf);
    return t;
}

int main(int argc, char **argv)
{
    int check_only = 0;
    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--check")) {
            check_only = 1;
        } else if (!strcmp(argv[a], "--state") && a + 1 < argc) {
            return print_state(atoi(argv[a + 1]));
        } else if (!strcmp(argv[a], "--help")) {
            printf("usage: bench_kernel [--check | --state N]\n"
                   "  ns per forward-dynamics call, kernel vs MuJoCo mj_forward, after an\n"
                   "  acceleration cross-check against MuJoCo (--check: only that;\n"
                   "  --state N: the timed state for N links and its frictionless qdd)\n");
            return 0;
        } else {
            fprintf(stderr, "usage: bench_kernel [--check | --state N]\n");
            return 2;
        }
    }
    mju_user_warning = NULL;
    if (crosscheck()) {
        printf("FAIL: the kernel's accelerations disagree with MuJoCo's\n");
        return 1;
    }
    if (check_only)
        return 0;
    const int ns[] = {6, 12, 24, 48, 96, 192, 1000};
    timing t[7];
    int notes = 0;
    char note_text[100] = "";
    printf("\nns of thread CPU time per call, median of %d interleaved batches of ~%.0f ms each "
           "(sk_forward: the paper's links with Coulomb friction; sk_aba: ABA alone; "
           "sk_forward_damped: sk_forward with the friction implicit over h = 2 ms, one "
           "third of an SK_IMPLICIT step; sk_step: one step of 2 ms, SK_IMPLICIT and "
           "SK_ROSENBROCK; mj_forward: MuJoCo %s, no friction, contacts off)\n\n",
           REPS, BATCH_NS / 1e6, mj_versionString());
    printf("| N | sk_forward (ns) | sk_aba (ns) | sk_forward_damped (ns) | sk_step IMPLICIT (ns) | "
           "sk_step ROSENBROCK (ns) | mj_forward (ns) | mj_forward / sk_forward | "
           "sk_forward / sk_forward(N=6) | ns per link |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n");
    for (int k = 0; k < 7; k++) {
        mj_note[0] = '\0';
        t[k] = time_links(ns[k]);
        if (isnan(t[k].mj))
            printf("| %d | %.0f | %.0f | %.0f | %.0f | %.0f | n/a | n/a | %.2f | %.1f |\n", ns[k],
                   t[k].sk_fwd, t[k].sk_aba, t[k].sk_damped, t[k].st_imp, t[k].st_ros,
                   t[k].sk_fwd / t[0].sk_fwd, t[k].sk_fwd / ns[k]);
        else
            printf("| %d | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.1f | %.2f | %.1f |\n", ns[k],
                   t[k].sk_fwd, t[k].sk_aba, t[k].sk_damped, t[k].st_imp, t[k].st_ros, t[k].mj,
                   t[k].mj / t[k].sk_fwd, t[k].sk_fwd / t[0].sk_fwd, t[k].sk_fwd / ns[k]);
        if (mj_note[0])
            notes++, snprintf(note_text, sizeof note_text, "%s", mj_note);
        fflush(stdout);
    }
    if (notes)
        printf("\nn/a: MuJoCo could not load the chain (%s): its MJCF parser limits element "
               "nesting to 100, one level per link.\n",
               note_text);
    const double r6 = t[0].mj / t[0].sk_fwd, lin = t[4].sk_fwd / t[0].sk_fwd;
    const double r6a = t[0].mj / t[0].sk_aba;
    printf("\ntarget N=6 >= %.0fx faster than mj_forward: sk_forward (with friction) %.1fx, "
           "sk_aba (frictionless, like MuJoCo here) %.1fx  %s\n",
           TARGET_MJ_RATIO, r6, r6a, r6 >= TARGET_MJ_RATIO ? "met" : "MISSED");
    printf("target N=96 <= %.0fx the cost of N=6: %.2fx  %s\n", TARGET_LINEAR, lin,
           lin <= TARGET_LINEAR ? "met" : "MISSED");
    return 0;
}
