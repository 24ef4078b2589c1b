/* sweep.c: cluttered-field sweeps on all cores (sweep.h). */
#include "sweep.h"

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <jansson.h>

#include "cli.h"
#include "dirs.h"
#include "loop.h"
#include "nav_run.h"
#include "scenario_nav.h"
#include "seams.h"

#define MAX_JOBS 256
#define MAX_SEEDS 100000

/* What a worker sends back for one field: fixed-size, written in one write (< PIPE_BUF). */
typedef struct {
    int seed;           /* field index 0..K-1 */
    int status;         /* 0 ran, -1 the run failed (message in err) */
    nt_run_result r;
    double t_end;       /* simulated time at the end, s */
    char err[200];
} result_msg;

static volatile sig_atomic_t sweep_stop;
static void on_signal(int sig) { (void)sig; sweep_stop = 1; }

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One field: the scenario with the field's seeds, run to its end. */
static void run_field(scn_scenario *s, uint64_t base_field, uint64_t base_noise, int k,
                      result_msg *m)
{
    memset(m, 0, sizeof *m);
    m->seed = k;
    nt_scn_obstacles *o = scn_ext_data(s, "obstacles");
    nt_scn_sensor *se = scn_ext_data(s, "sensor");
    o->random.seed = base_field + (uint64_t)k;
    if (se)
        se->cfg.seed = base_noise + (uint64_t)k;
    run_link link;
    run_commander cmd;
    run_loop *L = calloc(1, sizeof *L);
    if (!L || app_seams_open(s, &link, &cmd, m->err, sizeof m->err)) {
        m->status = -1;
        free(L);
        return;
    }
    if (run_loop_init(L, s, &link, &cmd, NULL, m->err, sizeof m->err)) {
        m->status = -1;
    } else {
        int rc;
        while ((rc = run_loop_period(L, m->err, sizeof m->err)) == 0 && !sweep_stop) {
        }
        if (rc < 0)
            m->status = -1;
        m->t_end = L->data->t;
        nt_run_result_get(&L->cmd, &m->r);
        run_loop_free(L);
    }
    free(L);
    app_seams_close(&link, &cmd);
}

static int write_all(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

static int read_all(int fd, void *buf, size_t n)
{
    char *p = buf;
    while (n > 0) {
        ssize_t r = read(fd, p, n);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return -1;
        p += r;
        n -= (size_t)r;
    }
    return 0;
}

/* Worker: reads field indices from `in` (int, -1 ends), answers on `out`. */
static void worker(scn_scenario *s, uint64_t bf, uint64_t bn, int in, int out)
{
    int k;
    while (read_all(in, &k, sizeof k) == 0 && k >= 0) {
        result_msg m;
        run_field(s, bf, bn, k, &m);
        if (write_all(out, &m, sizeof m))
            break;
    }
    _exit(0);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void progress(int done, int total, int ok, int coll, int tmo, int fail, double t0)
{
    int width = 30, bar = total ? done * width / total : width;
    double el = now_s() - t0;
    double eta = done ? el * (total - done) / done : 0.0;
    fprintf(stderr, "\rsweep [%.*s%*s] %d/%d fields: %d reached, %d collided, %d timed out, "
                    "%d failed; %.0f s, ETA %.0f s ",
            bar, "##############################", width - bar, "", done, total, ok, coll, tmo,
            fail, el, eta);
    fflush(stderr);
}

/* An error before any field ran: frees what the sweep holds; the exit status 1. */
static int sweep_abort(scn_scenario *s, result_msg *res, char *got)
{
    free(res);
    free(got);
    scn_free(s);
    return 1;
}

int app_sweep(const char *scenario, const char *seeds_arg, int jobs, const char *out, int quiet)
{
    long K;
    if (cli_int("--seeds", seeds_arg, 1, MAX_SEEDS, &K)) return 2;
    static scn_scenario s;
    char err[SCN_ERR_LEN];
    if (scn_load_file(&s, scenario, app_sections, app_n_sections, err, sizeof err)) {
        fprintf(stderr, "snake-run: %s\n", err);
        return 2;
    }
    run_fill_defaults(&s);
    nt_scn_obstacles *o = scn_ext_data(&s, "obstacles");
    if (!scn_ext_data(&s, "waypoints") || !o || !o->has_random) {
        fprintf(stderr, "snake-run: %s: obstacles.random: required for --sweep (the fields to "
                        "draw; docs/nav.md)\n", scenario);
        scn_free(&s);
        return 2;
    }
    nt_scn_sensor *se = scn_ext_data(&s, "sensor");
    uint64_t bf = o->random.seed, bn = se ? se->cfg.seed : 1;
    if (jobs <= 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        jobs = n > 0 ? (int)n : 1;
    }
    if (jobs > MAX_JOBS)
        jobs = MAX_JOBS;
    if (jobs > K)
        jobs = (int)K;
    /* the results array and the files, before any run (no partial output later) */
    result_msg *res = calloc((size_t)K, sizeof *res);
    char *got = calloc((size_t)K, 1);
    if (!res || !got) {
        fprintf(stderr, "snake-run: out of memory\n");
        return sweep_abort(&s, res, got);
    }
    if (out && dirs_make(out)) {
        fprintf(stderr, "snake-run: %s: cannot create folder: %s\n", out, strerror(errno));
        return sweep_abort(&s, res, got);
    }

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);

    pid_t pid[MAX_JOBS];
    int to_w[MAX_JOBS], from_w[MAX_JOBS], busy[MAX_JOBS];
    fflush(NULL);
    for (int w = 0; w < jobs; w++) {
        int a[2], b[2];
        if (pipe(a) || pipe(b)) {
            perror("snake-run: pipe");
            return sweep_abort(&s, res, got); /* started workers read EOF and end */
        }
        pid[w] = fork();
        if (pid[w] < 0) {
            perror("snake-run: fork");
            return sweep_abort(&s, res, got);
        }
        if (pid[w] == 0) {
            close(a[1]);
            close(b[0]);
            for (int j = 0; j < w; j++) {
                close(to_w[j]);
                close(from_w[j]);
            }
            worker(&s, bf, bn, a[0], b[1]);
        }
        close(a[0]);
        close(b[1]);
        to_w[w] = a[1];
        from_w[w] = b[0];
        busy[w] = 0;
    }
    int next = 0, done = 0, ok = 0, coll = 0, tmo = 0, fail = 0, rc = 0;
    double t0 = now_s();
    for (int w = 0; w < jobs && next < K; w++) {
        write_all(to_w[w], &next, sizeof next);
        busy[w] = 1;
        next++;
    }
    if (!quiet)
        progress(0, (int)K, 0, 0, 0, 0, t0);
    while (done < next && !sweep_stop) {
        struct pollfd pf[MAX_JOBS];
        for (int w = 0; w < jobs; w++) {
            pf[w].fd = busy[w] ? from_w[w] : -1;
            pf[w].events = POLLIN;
            pf[w].revents = 0;
        }
        int n = poll(pf, (nfds_t)jobs, 1000);
        if (n < 0 && errno == EINTR)
            continue;
        for (int w = 0; w < jobs; w++) {
            if (!(pf[w].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            result_msg m;
            if (read_all(from_w[w], &m, sizeof m)) {
                fprintf(stderr, "\nsnake-run: sweep worker %d died\n", w);
                busy[w] = 0;
                rc = 1;
                done++; /* its field stays unrun (counted as failed below) */
                fail++;
                continue;
            }
            if (m.seed >= 0 && m.seed < K) {
                res[m.seed] = m;
                got[m.seed] = 1;
            }
            done++;
            if (m.status)
                fail++, rc = 1;
            else if (m.r.complete && m.r.collision_periods == 0)
                ok++;
            if (!m.status && m.r.collision_periods > 0)
                coll++;
            if (!m.status && (m.r.failure == SN_FAIL_TIMEOUT || (!m.r.complete && !m.r.failed)))
                tmo++;
            else if (!m.status && m.r.failed)
                fail++;
            if (next < K) {
                write_all(to_w[w], &next, sizeof next);
                next++;
            } else {
                busy[w] = 0;
            }
            if (!quiet)
                progress(done, (int)K, ok, coll, tmo, fail, t0);
        }
    }
    int stop = -1;
    for (int w = 0; w < jobs; w++) {
        write_all(to_w[w], &stop, sizeof stop);
        close(to_w[w]);
    }
    for (int w = 0; w < jobs; w++) {
        if (sweep_stop)
            kill(pid[w], SIGTERM);
        waitpid(pid[w], NULL, 0);
        close(from_w[w]);
    }
    if (!quiet)
        fputc('\n', stderr);

    /* figures over the fields that ran */
    int ran = 0;
    double *ttg = calloc((size_t)K, sizeof *ttg), *clr = calloc((size_t)K, sizeof *clr);
    if (!ttg || !clr) {
        fprintf(stderr, "snake-run: out of memory\n");
        free(ttg);
        free(clr);
        return sweep_abort(&s, res, got);
    }
    int nt = 0, nc = 0;
    long obs_sum = 0;
    for (long k = 0; k < K; k++) {
        if (!got[k] || res[k].status)
            continue;
        ran++;
        obs_sum += res[k].r.n_obstacles;
        if (res[k].r.complete)
            ttg[nt++] = res[k].r.time_to_goal;
        if (isfinite(res[k].r.min_clearance))
            clr[nc++] = res[k].r.min_clearance;
    }
    qsort(ttg, (size_t)nt, sizeof *ttg, cmp_double);
    qsort(clr, (size_t)nc, sizeof *clr, cmp_double);
    double elapsed = now_s() - t0;
    json_t *j = json_object();
    json_object_set_new(j, "scenario", json_string(scenario));
    json_object_set_new(j, "fields", json_integer(K));
    json_object_set_new(j, "ran", json_integer(ran));
    json_object_set_new(j, "jobs", json_integer(jobs));
    json_object_set_new(j, "mean_obstacles", json_real(ran ? (double)obs_sum / ran : 0.0));
    json_object_set_new(j, "success", json_integer(ok));
    json_object_set_new(j, "success_rate", json_real(ran ? (double)ok / ran : 0.0));
    json_object_set_new(j, "collisions", json_integer(coll));
    json_object_set_new(j, "timeouts", json_integer(tmo));
    json_object_set_new(j, "failures", json_integer(fail));
    json_t *tg = json_object();
    if (nt) {
        double sum = 0;
        for (int i = 0; i < nt; i++)
            sum += ttg[i];
        json_object_set_new(tg, "median", json_real(ttg[nt / 2]));
        json_object_set_new(tg, "mean", json_real(sum / nt));
        json_object_set_new(tg, "min", json_real(ttg[0]));
        json_object_set_new(tg, "max", json_real(ttg[nt - 1]));
    }
    json_object_set_new(j, "time_to_goal", tg);
    json_object_set_new(j, "min_clearance_median", nc ? json_real(clr[nc / 2]) : json_null());
    json_object_set_new(j, "wall_seconds", json_real(elapsed));
    json_t *per = json_array();
    for (long k = 0; k < K; k++) {
        if (!got[k])
            continue;
        const result_msg *m = &res[k];
        json_array_append_new(per, json_pack("{sIsIsisssosfsisosf}", "field", (json_int_t)k,
            "seed", (json_int_t)(bf + (uint64_t)k), "obstacles", m->r.n_obstacles,
            "outcome", m->status ? "error" : m->r.complete ? "complete" : m->r.failed ? "failed" : "unfinished",
            "time_to_goal", isfinite(m->r.time_to_goal) ? json_real(m->r.time_to_goal) : json_null(),
            "t_end", m->t_end, "collision_periods", (int)m->r.collision_periods,
            "min_clearance", isfinite(m->r.min_clearance) ? json_real(m->r.min_clearance) : json_null(),
            "path_length", m->r.path_length));
        if (m->status)
            json_object_set_new(json_array_get(per, json_array_size(per) - 1), "error", json_string(m->err));
        else if (m->r.failed)
            json_object_set_new(json_array_get(per, json_array_size(per) - 1), "failure",
                                json_string(sn_failure_str(m->r.failure)));
    }
    json_object_set_new(j, "per_field", per);
    if (out) {
        char path[4200], tmp[4300];
        snprintf(path, sizeof path, "%s/sweep.json", out);
        snprintf(tmp, sizeof tmp, "%s.tmp", path);
        if (json_dump_file(j, tmp, JSON_INDENT(2) | JSON_REAL_PRECISION(9)) || rename(tmp, path)) {
            fprintf(stderr, "snake-run: %s: %s\n", path, strerror(errno));
            remove(tmp);
            rc = 1;
        }
    }
    if (!quiet || !out) {
        printf("sweep %s: %d fields (%d ran, %.1f obstacles each on average), %d jobs, %.0f s\n",
               scenario, (int)K, ran, ran ? (double)obs_sum / ran : 0.0, jobs, elapsed);
        printf("  success (all waypoints, no contact): %d (%.0f %%)\n", ok, ran ? 100.0 * ok / ran : 0.0);
        printf("  collisions (body touched an obstacle): %d\n", coll);
        printf("  timeouts: %d, other failures: %d\n", tmo, fail);
        if (nt)
            printf("  time to goal (complete runs): median %.1f s, min %.1f s, max %.1f s\n",
                   ttg[nt / 2], ttg[0], ttg[nt - 1]);
        if (nc)
            printf("  smallest body clearance: median %.3f m, worst %.3f m\n", clr[nc / 2], clr[0]);
    }
    json_decref(j);
    free(ttg);
    free(clr);
    free(res);
    free(got);
    scn_free(&s);
    if (sweep_stop)
        return 130;
    return rc;
}
