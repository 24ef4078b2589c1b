/* sim_openloop.c: snake-sim --open-loop TORQUES.csv --out TRAJ.csv
 *
 * Replays prescribed joint torques (recorded on a robot, or designed for system
 * identification) through the plant.  Input: header "t,tau1,...,tau{N-1}", then rows
 * with strictly increasing t >= 0; each row's torques hold from its t until the next
 * row's (zero-order hold), the last row's until the end; before the first row the
 * torques are zero.  The whole file is read and checked before anything runs.
 * Output: "t,x,y,theta1..thetaN,xdot,ydot,thetadot1..thetadotN,tau1..tau{N-1}" every
 * --out-dt seconds (the torques are those applied from that time on), written to a
 * temporary file and renamed into place only when the run succeeded. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "csv.h"
#include "cli.h"
#include "sim.h"

#define OUT_DT_DEFAULT 1e-3 /* s: 1 kHz output unless --out-dt */
#define TIME_SLACK 1e-9     /* relative to h: row times that fall on a step boundary */

static const sim_opt open_loop_opts[] = {
    {"open-loop", 1},
    {"out-dt", 1},
    {NULL, 0},
};

typedef struct {
    long rows;
    int ntau;
    double *t;   /* (rows)        */
    double *tau; /* (rows x ntau) */
} torque_table;

/* Reads and checks the whole torque file; 0, or 2 with the message printed. */
static int read_torques(const char *path, int links, torque_table *tt)
{
    csv_reader r;
    memset(tt, 0, sizeof *tt);
    if (csv_open(&r, path) != 0) {
        fprintf(stderr, "snake-sim: %s\n", r.err);
        return 2;
    }
    const int ncol = links;              /* t + (N-1) torques                    */
    const int maxcol = SK_MAX_LINKS + 16; /* read wider rows, to say how wide they are */
    char **f = malloc(sizeof(char *) * (size_t)maxcol);
    long cap = 0;
    int rc = 0;
    int got = f ? csv_read_row(&r, f, maxcol) : -1;
    if (got == 0) {
        r.line = 1;
        rc = csv_fail(&r, "empty file: expected a header t,tau1,...,tau%d", links - 1);
    } else if (got > 0) {
        if (strcmp(f[0], "t") != 0)
            rc = csv_fail(&r, "header column 1 is '%s', expected 't'", f[0]);
        else if (got != ncol)
            rc = csv_fail(&r, "header has %d torque columns, --links %d needs %d (tau1..tau%d)",
                          got - 1, links, links - 1, links - 1);
        for (int k = 1; rc == 0 && k < got; k++) {
            char want[32];
            snprintf(want, sizeof want, "tau%d", k);
            if (strcmp(f[k], want) != 0)
                rc = csv_fail(&r, "header column %d is '%s', expected '%s'", k + 1, f[k], want);
        }
    } else {
        rc = -1;
    }
    tt->ntau = links - 1;
    while (rc == 0 && (got = csv_read_row(&r, f, maxcol)) > 0) {
        if (got != ncol) {
            rc = csv_fail(&r, "row has %d columns, expected %d", got, ncol);
            break;
        }
        if (tt->rows == cap) {
            cap = cap ? 2 * cap : 1024;
            double *nt = realloc(tt->t, sizeof(double) * (size_t)cap);
            if (nt)
                tt->t = nt;
            double *nu = realloc(tt->tau, sizeof(double) * (size_t)cap * (size_t)tt->ntau);
            if (nu)
                tt->tau = nu;
            if (!nt || !nu) {
                rc = csv_fail(&r, "out of memory");
                break;
            }
        }
        double t;
        if (csv_field_double(&r, f[0], 1, "t", &t) != 0) {
            rc = -1;
            break;
        }
        if (t < 0.0) {
            rc = csv_fail(&r, "t = %g is negative", t);
            break;
        }
        if (tt->rows > 0 && !(t > tt->t[tt->rows - 1])) {
            rc = csv_fail(&r, "t = %g does not increase (previous row t = %g)", t,
                          tt->t[tt->rows - 1]);
            break;
        }
        tt->t[tt->rows] = t;
        for (int k = 1; k < ncol; k++) {
            char name[32];
            snprintf(name, sizeof name, "tau%d", k);
            if (csv_field_double(&r, f[k], k + 1, name, &tt->tau[tt->rows * tt->ntau + k - 1])) {
                rc = -1;
                break;
            }
        }
        tt->rows++;
    }
    if (rc == 0 && got < 0)
        rc = -1;
    if (rc == 0 && tt->rows == 0)
        rc = csv_fail(&r, "no data rows after the header");
    if (rc != 0)
        fprintf(stderr, "snake-sim: %s\n", r.err);
    csv_close(&r);
    free(f);
    if (rc != 0) {
        free(tt->t);
        free(tt->tau);
        memset(tt, 0, sizeof *tt);
        return 2;
    }
    return 0;
}

static void write_header(FILE *f, int n)
{
    fprintf(f, "t,x,y");
    for (int i = 1; i <= n; i++)
        fprintf(f, ",theta%d", i);
    fprintf(f, ",xdot,ydot");
    for (int i = 1; i <= n; i++)
        fprintf(f, ",thetadot%d", i);
    for (int i = 1; i < n; i++)
        fprintf(f, ",tau%d", i);
    fprintf(f, "\n");
}

static void write_row(FILE *f, const sk_model *m, const sk_data *d, double t)
{
    const int n = m->n;
    fprintf(f, "%.12g", t);
    for (int k = 0; k < n + 2; k++)
        fprintf(f, ",%.12g", d->q[k]);
    for (int k = 0; k < n + 2; k++)
        fprintf(f, ",%.12g", d->qd[k]);
    for (int k = 0; k < n - 1; k++)
        fprintf(f, ",%.12g", d->tau[k]);
    fprintf(f, "\n");
}

static int run_open_loop(const sim_options *o)
{
    const char *in = sim_mode_opt(o, "open-loop");
    const char *out = o->out;
    const char *out_dt_s = sim_mode_opt(o, "out-dt");
    if (!out || !*out) return sim_usage_error("--open-loop needs --out TRAJ.csv");
    const double h = sim_step(o);
    double out_dt = OUT_DT_DEFAULT > h ? OUT_DT_DEFAULT : h;
    if (out_dt_s && cli_seconds("--out-dt", out_dt_s, 1e6, &out_dt)) return 2;
    const long every = lround(out_dt / h);
    if (every < 1 || fabs(every * h - out_dt) > 1e-9 * out_dt) {
        fprintf(stderr, "snake-sim: --out-dt %g is not a whole multiple of the step %g\n",
                out_dt, h);
        return 2;
    }
    char err[600];
    sk_model *m = sim_make_model(o, err, sizeof err);
    if (!m) {
        fprintf(stderr, "snake-sim: %s\n", err);
        return 2;
    }
    torque_table tt;
    if (read_torques(in, m->n, &tt) != 0) {
        sk_model_free(m);
        return 2;
    }
    double duration = o->duration;
    if (duration <= 0.0) {
        duration = tt.t[tt.rows - 1];
        if (!(duration > 0.0) || !(duration <= 1e6)) {
            fprintf(stderr, duration > 0.0 ? "snake-sim: %s: the torques' last t = %g s is beyond "
                                             "the 1e6 s a run may last: give --duration\n"
                                           : "snake-sim: %s: the torques span no time (last t = %g): "
                                             "give --duration\n", in, duration);
            free(tt.t);
            free(tt.tau);
            sk_model_free(m);
            return 2;
        }
    }
    const long steps = lround(duration / h);
    sk_data *d = sk_data_new(m);
    atomic_file af;
    if (!d || atomic_file_open(&af, out, err, sizeof err) != 0) {
        fprintf(stderr, "snake-sim: %s\n", d ? err : "out of memory");
        sk_data_free(d);
        free(tt.t);
        free(tt.tau);
        sk_model_free(m);
        return d ? 2 : 1;
    }
    write_header(af.f, m->n);
    int rc = 0;
    long row = -1; /* last row whose time has come */
    for (long k = 0; k <= steps; k++) {
        const double t = (double)k * h;
        while (row + 1 < tt.rows && tt.t[row + 1] <= t + TIME_SLACK * h)
            row++;
        for (int j = 0; j < tt.ntau; j++)
            d->tau[j] = row >= 0 ? tt.tau[row * tt.ntau + j] : 0.0;
        if (k % every == 0)
            write_row(af.f, m, d, t);
        if (k == steps)
            break;
        if (sim_stop) {
            fprintf(stderr, "snake-sim: interrupted at t = %g s; no output written\n", t);
            rc = 1;
            break;
        }
        if (sk_step(m, d, h, o->integ) != SK_OK) {
            char w[128];
            fprintf(stderr, "snake-sim: %s (t = %g s); no output written\n",
                    sk_warning_str(&d->warn, w, sizeof w), t + h);
            rc = 1;
            break;
        }
    }
    if (rc == 0 && atomic_file_commit(&af, err, sizeof err) != 0) {
        fprintf(stderr, "snake-sim: %s\n", err);
        rc = 1;
    }
    if (rc != 0)
        atomic_file_abort(&af);
    sk_data_free(d);
    free(tt.t);
    free(tt.tau);
    sk_model_free(m);
    return rc;
}

const sim_mode sim_mode_open_loop = {
    "open-loop",
    open_loop_opts,
    "  snake-sim --open-loop TORQUES.csv --out TRAJ.csv [--out-dt S] [common options]\n"
    "      replay joint torques (CSV header t,tau1,...,tau{N-1}; zero-order hold between\n"
    "      rows) through the plant from rest, straight along +x; writes the trajectory\n"
    "      t,x,y,theta1..N,xdot,ydot,thetadot1..N,tau1..N-1 every --out-dt s (0.001)\n"
    "      for --duration s (default: the last row's t)\n"
    "  examples:\n"
    "      snake-sim --open-loop torques.csv --out traj.csv\n"
    "      snake-sim --open-loop torques.csv --out traj.csv --links 8 --mu-n 0.3 \\\n"
    "                --integrator euler --dt 0.0000625 --duration 20\n",
    run_open_loop,
    NULL, /* no positional argument */
};
