/* sweep.c: cluttered-field sweeps on all cores, in shards, resumable (sweep.h). */
#include "sweep.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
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
#include "sweep_journal.h"

#define MAX_JOBS 256
#define MAX_SEEDS 100000
#define DRAIN_TIMEOUT_MS 10000 /* a stopped worker answers within a control period */

static volatile sig_atomic_t sweep_stop;
static void on_signal(int sig) { (void)sig; sweep_stop = 1; }

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One field: the scenario with the field's seeds, run to its end (status 1: stopped by a
 * signal before its end, no result). */
static void run_field(scn_scenario *s, uint64_t base_field, uint64_t base_noise, int k,
                      sj_result *m)
{
    memset(m, 0, sizeof *m);
    m->field = k;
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
        else if (rc == 0)
            m->status = 1; /* interrupted */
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

/* Worker: reads field indices from `in` (int, -1 ends), answers on `out`; dies with the
 * sweep process (a killed sweep leaves no worker running). */
static void worker(scn_scenario *s, uint64_t bf, uint64_t bn, int in, int out, pid_t parent)
{
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent)
        _exit(0);
    int k;
    while (read_all(in, &k, sizeof k) == 0 && k >= 0) {
        sj_result m;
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

/* The outcome counts of the fields with a result (every field counted in ran is in
 * per_field; an interrupted field has no result). */
typedef struct {
    int ran, ok, coll, tmo, fail;
} tally;

static void tally_add(tally *t, const sj_result *m)
{
    t->ran++;
    if (m->status) {
        t->fail++;
        return;
    }
    if (m->r.complete && m->r.collision_periods == 0)
        t->ok++;
    if (m->r.collision_periods > 0)
        t->coll++;
    if (m->r.failure == SN_FAIL_TIMEOUT || (!m->r.complete && !m->r.failed))
        t->tmo++;
    else if (m->r.failed)
        t->fail++;
}

/* done of total fields; the ETA from the done_here of todo_here run by this process */
static void progress(const tally *t, int total, int done_here, int todo_here, double t0)
{
    int done = t->ran;
    int width = 30, bar = total ? done * width / total : width;
    double el = now_s() - t0;
    double eta = done_here ? el * (todo_here - done_here) / done_here : 0.0;
    fprintf(stderr, "\rsweep [%.*s%*s] %d/%d fields: %d reached, %d collided, %d timed out, "
                    "%d failed; %.0f s, ETA %.0f s ",
            bar, "##############################", width - bar, "", done, total, t->ok,
            t->coll, t->tmo, t->fail, el, eta);
    fflush(stderr);
}

/* What the report says of the run besides the results. */
typedef struct {
    const char *scenario;
    long fields;       /* fields asked for (a shard's share) */
    const char *shard; /* "i/n", or NULL for the whole sweep */
    int jobs;          /* worker processes this process started */
    const char *how;   /* "N jobs" in the printed line, or NULL */
    double t0;
} report_info;

/* The figures over the fields with a result: DIR/sweep.json (when out) and the printed
 * report (unless quiet with out).  0, or 1 when sweep.json cannot be written. */
static int sweep_report(const report_info *ri, const sj_header *h, const sj_result *res,
                        const char *got, const char *out, int quiet)
{
    long K = h->fields;
    tally t = {0};
    double *ttg = calloc((size_t)K, sizeof *ttg), *clr = calloc((size_t)K, sizeof *clr);
    if (!ttg || !clr) {
        fprintf(stderr, "snake-run: out of memory\n");
        free(ttg);
        free(clr);
        return 1;
    }
    int nt = 0, nc = 0, nr = 0, rc = 0;
    long obs_sum = 0;
    for (long k = 0; k < K; k++) {
        if (!got[k])
            continue;
        tally_add(&t, &res[k]);
        if (res[k].status)
            continue;
        nr++;
        obs_sum += res[k].r.n_obstacles;
        if (res[k].r.complete)
            ttg[nt++] = res[k].r.time_to_goal;
        if (isfinite(res[k].r.min_clearance))
            clr[nc++] = res[k].r.min_clearance;
    }
    qsort(ttg, (size_t)nt, sizeof *ttg, cmp_double);
    qsort(clr, (size_t)nc, sizeof *clr, cmp_double);
    double elapsed = now_s() - ri->t0;
    double mean_obs = nr ? (double)obs_sum / nr : 0.0;
    int ran = t.ran;
    json_t *j = json_object();
    json_object_set_new(j, "scenario", json_string(ri->scenario));
    json_object_set_new(j, "fields", json_integer(ri->fields));
    if (ri->shard)
        json_object_set_new(j, "shard", json_string(ri->shard));
    json_object_set_new(j, "ran", json_integer(ran));
    json_object_set_new(j, "jobs", json_integer(ri->jobs));
    json_object_set_new(j, "mean_obstacles", json_real(mean_obs));
    json_object_set_new(j, "success", json_integer(t.ok));
    json_object_set_new(j, "success_rate", json_real(ran ? (double)t.ok / ran : 0.0));
    json_object_set_new(j, "collisions", json_integer(t.coll));
    json_object_set_new(j, "timeouts", json_integer(t.tmo));
    json_object_set_new(j, "failures", json_integer(t.fail));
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
        const sj_result *m = &res[k];
        json_array_append_new(per, json_pack("{sIsIsisssosfsisosf}", "field", (json_int_t)k,
            "seed", (json_int_t)(h->field_seed + k), "obstacles", m->r.n_obstacles,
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
        char how[64];
        if (ri->how)
            snprintf(how, sizeof how, "%s", ri->how);
        else
            snprintf(how, sizeof how, "%d jobs", ri->jobs);
        char shard[80] = "";
        if (ri->shard)
            snprintf(shard, sizeof shard, ", shard %s", ri->shard);
        printf("sweep %s%s: %d fields (%d ran, %.1f obstacles each on average), %s, %.0f s\n",
               ri->scenario, shard, (int)ri->fields, ran, mean_obs, how, elapsed);
        printf("  success (all waypoints, no contact): %d (%.0f %%)\n", t.ok, ran ? 100.0 * t.ok / ran : 0.0);
        printf("  collisions (body touched an obstacle): %d\n", t.coll);
        printf("  timeouts: %d, other failures: %d\n", t.tmo, t.fail);
        if (nt)
            printf("  time to goal (complete runs): median %.1f s, min %.1f s, max %.1f s\n",
                   ttg[nt / 2], ttg[0], ttg[nt - 1]);
        if (nc)
            printf("  smallest body clearance: median %.3f m, worst %.3f m\n", clr[nc / 2], clr[0]);
    }
    json_decref(j);
    free(ttg);
    free(clr);
    return rc;
}

int app_sweep_shard_arg(const char *v, long max, long *i, long *n)
{
    char *end;
    errno = 0;
    long a = strtol(v, &end, 10);
    if (end == v || *end != '/' || errno)
        return cli_error("--shard: '%s' is not I/N (shard I of N, I from 0 to N-1)", v);
    const char *q = end + 1;
    long b = strtol(q, &end, 10);
    if (end == q || *end || errno)
        return cli_error("--shard: '%s' is not I/N (shard I of N, I from 0 to N-1)", v);
    if (b < 1 || b > max)
        return cli_error("--shard: %s: N = %ld is not in 1..%ld", v, b, max);
    if (a < 0 || a >= b)
        return cli_error("--shard: %s: I = %ld is not in 0..%ld (shards are numbered from 0)",
                         v, a, b - 1);
    *i = a;
    *n = b;
    return 0;
}

/* The header that names this sweep (the program, its build, the scenario's bytes). */
static int sweep_header(sj_header *h, const char *scenario, long K, long long bf,
                        long long bn, long si, long sn)
{
    memset(h, 0, sizeof *h);
    snprintf(h->program, sizeof h->program, "%s %s", cli_prog(), cli_version());
    if (sj_hash_file("/proc/self/exe", h->program_hash))
        snprintf(h->program_hash, sizeof h->program_hash, "unknown");
    if (strlen(scenario) >= sizeof h->scenario) {
        fprintf(stderr, "snake-run: %.60s...: the scenario path is longer than %zu bytes\n",
                scenario, sizeof h->scenario - 1);
        return 2;
    }
    snprintf(h->scenario, sizeof h->scenario, "%s", scenario);
    if (sj_hash_file(scenario, h->scenario_hash)) {
        fprintf(stderr, "snake-run: %s: cannot read: %s\n", scenario, strerror(errno));
        return 2;
    }
    h->fields = K;
    h->field_seed = bf;
    h->noise_seed = bn;
    h->shard_i = si;
    h->shard_n = sn;
    return 0;
}

/* An error before any field ran: frees what the sweep holds; the exit status rc. */
static int sweep_abort(scn_scenario *s, sj_result *res, char *got, int *todo, int rc)
{
    free(res);
    free(got);
    free(todo);
    scn_free(s);
    return rc;
}

int app_sweep(const app_sweep_opts *op)
{
    long K;
    if (cli_int("--seeds", op->seeds, 1, MAX_SEEDS, &K)) return 2;
    const char *scenario = op->scenario, *out = op->out;
    int jobs = op->jobs, quiet = op->quiet;
    long si = op->shard_i, sn = op->shard_n > 0 ? op->shard_n : 1;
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
    sj_header h;
    int hrc = sweep_header(&h, scenario, K, (long long)bf, (long long)bn, si, sn);
    if (hrc) {
        scn_free(&s);
        return hrc;
    }
    long share = K > si ? (K - si + sn - 1) / sn : 0;
    /* the results array and the files, before any run (no partial output later) */
    sj_result *res = calloc((size_t)K, sizeof *res);
    char *got = calloc((size_t)K, 1);
    int *todo = calloc((size_t)share + 1, sizeof *todo);
    if (!res || !got || !todo) {
        fprintf(stderr, "snake-run: out of memory\n");
        return sweep_abort(&s, res, got, todo, 1);
    }

    /* DIR/fields.jsonl: resume this sweep's unfinished results, or start it afresh */
    char jpath[4200] = "";
    int jfd = -1;
    tally t = {0};
    if (out) {
        snprintf(jpath, sizeof jpath, "%s/%s", out, SJ_FILE);
        sj_journal j;
        char jerr[4600];
        int r = sj_read(jpath, &j, jerr, sizeof jerr);
        int fresh = 1;
        if (r == 0 && !(sj_same_sweep(&j.h, &h) && j.h.shard_i == si && j.h.shard_n == sn)) {
            char d[2300];
            sj_header_diff(&j.h, &h, d, sizeof d);
            sj_free(&j);
            if (op->resume) {
                fprintf(stderr, "snake-run: --resume: %s: another sweep's results (%s)\n", jpath, d);
                return sweep_abort(&s, res, got, todo, 2);
            }
            fprintf(stderr, "snake-run: %s: another sweep's results (%s): starting afresh\n", jpath, d);
        } else if (r == 0) {
            if (j.n_records < share || op->resume) {
                fresh = 0;
                memcpy(res, j.res, (size_t)K * sizeof *res);
                memcpy(got, j.got, (size_t)K);
                for (long k = 0; k < K; k++)
                    if (got[k])
                        tally_add(&t, &res[k]);
                if (!quiet)
                    fprintf(stderr, "snake-run: %s: resuming: %ld of %ld fields done%s, %ld to run\n",
                            jpath, j.n_records, share,
                            j.dropped_tail ? " (a partial last record dropped)" : "",
                            share - j.n_records);
                if (j.dropped_tail && truncate(jpath, j.good_bytes)) {
                    fprintf(stderr, "snake-run: %s: cannot truncate: %s\n", jpath, strerror(errno));
                    sj_free(&j);
                    return sweep_abort(&s, res, got, todo, 1);
                }
            }
            sj_free(&j);
        } else if (r < 0) {
            if (op->resume) {
                fprintf(stderr, "snake-run: --resume: %s\n", jerr);
                return sweep_abort(&s, res, got, todo, 2);
            }
            fprintf(stderr, "snake-run: %s: starting afresh\n", jerr);
        } else if (op->resume) {
            fprintf(stderr, "snake-run: --resume: %s: no sweep to resume there\n", jpath);
            return sweep_abort(&s, res, got, todo, 2);
        }
        if (fresh && dirs_make(out)) {
            fprintf(stderr, "snake-run: %s: cannot create folder: %s\n", out, strerror(errno));
            return sweep_abort(&s, res, got, todo, 1);
        }
        if (fresh && sj_write_sorted(jpath, &h, res, got, jerr, sizeof jerr)) {
            fprintf(stderr, "snake-run: %s\n", jerr);
            return sweep_abort(&s, res, got, todo, 1);
        }
        jfd = open(jpath, O_WRONLY | O_APPEND | O_CLOEXEC);
        if (jfd < 0) {
            fprintf(stderr, "snake-run: %s: cannot open: %s\n", jpath, strerror(errno));
            return sweep_abort(&s, res, got, todo, 1);
        }
    } else if (op->resume) {
        fprintf(stderr, "snake-run: --resume: the results to resume are in --out DIR\n");
        return sweep_abort(&s, res, got, todo, 2);
    }
    int ntodo = 0;
    for (long k = si; k < K; k += sn)
        if (!got[k])
            todo[ntodo++] = (int)k;

    if (jobs <= 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        jobs = n > 0 ? (int)n : 1;
    }
    if (jobs > MAX_JOBS)
        jobs = MAX_JOBS;
    if (jobs > ntodo)
        jobs = ntodo;

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);

    pid_t pid[MAX_JOBS], self = getpid();
    int to_w[MAX_JOBS], from_w[MAX_JOBS], busy[MAX_JOBS]; /* busy: its field + 1, or 0 */
    fflush(NULL);
    for (int w = 0; w < jobs; w++) {
        int a[2], b[2];
        if (pipe(a) || pipe(b)) {
            perror("snake-run: pipe");
            if (jfd >= 0) close(jfd);
            return sweep_abort(&s, res, got, todo, 1); /* started workers read EOF and end */
        }
        pid[w] = fork();
        if (pid[w] < 0) {
            perror("snake-run: fork");
            if (jfd >= 0) close(jfd);
            return sweep_abort(&s, res, got, todo, 1);
        }
        if (pid[w] == 0) {
            close(a[1]);
            close(b[0]);
            if (jfd >= 0)
                close(jfd);
            for (int j = 0; j < w; j++) {
                close(to_w[j]);
                close(from_w[j]);
            }
            worker(&s, bf, bn, a[0], b[1], self);
        }
        close(a[0]);
        close(b[1]);
        to_w[w] = a[1];
        from_w[w] = b[0];
        busy[w] = 0;
    }
    int next = 0, nbusy = 0, done_here = 0, halt = 0, rc = 0;
    double t0 = now_s();
    for (int w = 0; w < jobs && next < ntodo; w++) {
        write_all(to_w[w], &todo[next], sizeof todo[next]);
        busy[w] = todo[next++] + 1;
        nbusy++;
    }
    if (!quiet)
        progress(&t, (int)share, 0, ntodo, t0);
    /* A finished field: into the results and onto the journal (an interrupted one is
     * dropped: it has no result, and the next run of the same command runs it). */
    char line[SJ_LINE_MAX];
    int draining = 0;
    while (nbusy > 0) {
        if (sweep_stop && !draining) { /* stop the workers; keep what they finished */
            draining = 1;
            for (int w = 0; w < jobs; w++)
                if (busy[w])
                    kill(pid[w], SIGTERM);
        }
        struct pollfd pf[MAX_JOBS];
        for (int w = 0; w < jobs; w++) {
            pf[w].fd = busy[w] ? from_w[w] : -1;
            pf[w].events = POLLIN;
            pf[w].revents = 0;
        }
        int n = poll(pf, (nfds_t)jobs, draining ? DRAIN_TIMEOUT_MS : 1000);
        if (n < 0 && errno == EINTR)
            continue;
        if (n == 0 && draining)
            break; /* a stopped worker that does not answer: killed below */
        for (int w = 0; w < jobs; w++) {
            if (!(pf[w].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            sj_result m;
            int k = busy[w] - 1;
            busy[w] = 0;
            nbusy--;
            if (read_all(from_w[w], &m, sizeof m) || m.field != k) {
                fprintf(stderr, "\nsnake-run: sweep worker %d died (field %d not run)\n", w, k);
                rc = 1;
                continue;
            }
            if (m.status != 1) {
                res[k] = m;
                got[k] = 1;
                tally_add(&t, &m);
                done_here++;
                if (jfd >= 0) {
                    int len = sj_format_record(&m, (long long)(bf + (uint64_t)k), line, sizeof line);
                    if (len < 0 || sj_append(jfd, line, (size_t)len)) {
                        fprintf(stderr, "\nsnake-run: %s: cannot append field %d: %s\n", jpath,
                                k, len < 0 ? "record too long" : strerror(errno));
                        close(jfd);
                        jfd = -1;
                        halt = 1;
                        rc = 1;
                    }
                }
                if (m.status)
                    rc = 1;
            }
            if (!sweep_stop && !halt && next < ntodo) {
                write_all(to_w[w], &todo[next], sizeof todo[next]);
                busy[w] = todo[next++] + 1;
                nbusy++;
            }
            if (!quiet)
                progress(&t, (int)share, done_here, ntodo, t0);
        }
    }
    int stop = -1;
    for (int w = 0; w < jobs; w++) {
        write_all(to_w[w], &stop, sizeof stop);
        close(to_w[w]);
    }
    for (int w = 0; w < jobs; w++) {
        if (busy[w])
            kill(pid[w], SIGKILL);
        waitpid(pid[w], NULL, 0);
        close(from_w[w]);
    }
    if (!quiet)
        fputc('\n', stderr);
    int journal_ok = jfd >= 0;
    if (jfd >= 0)
        close(jfd);

    /* all the share's fields: the journal in field order (its bytes then depend on the
     * results only) */
    if (journal_ok && t.ran == share) {
        char jerr[4600];
        if (sj_write_sorted(jpath, &h, res, got, jerr, sizeof jerr)) {
            fprintf(stderr, "snake-run: %s\n", jerr);
            rc = 1;
        }
    }
    char shard[64];
    snprintf(shard, sizeof shard, "%ld/%ld", si, sn);
    report_info ri = {scenario, share, op->shard_n > 0 ? shard : NULL, jobs, NULL, t0};
    if (sweep_report(&ri, &h, res, got, out, quiet))
        rc = 1;
    free(res);
    free(got);
    free(todo);
    scn_free(&s);
    if (sweep_stop)
        return 130;
    return rc;
}

int app_sweep_merge(char *const *dirs, int n_dirs, const char *out, int quiet)
{
    double t0 = now_s();
    sj_header h0;
    sj_result *res = NULL;
    char *got = NULL;
    int *from = NULL, rc = 2;
    char path[4200], first[4200] = "", err[4600];
    char line_a[SJ_LINE_MAX], line_b[SJ_LINE_MAX];
    for (int d = 0; d < n_dirs; d++) {
        snprintf(path, sizeof path, "%s/%s", dirs[d], SJ_FILE);
        sj_journal j;
        int r = sj_read(path, &j, err, sizeof err);
        if (r == 1) {
            fprintf(stderr, "snake-run: --merge: %s: no sweep results there (no %s)\n", dirs[d], SJ_FILE);
            goto done;
        }
        if (r < 0) {
            fprintf(stderr, "snake-run: --merge: %s\n", err);
            goto done;
        }
        if (d == 0) {
            h0 = j.h;
            snprintf(first, sizeof first, "%s", path);
            res = calloc((size_t)h0.fields, sizeof *res);
            got = calloc((size_t)h0.fields, 1);
            from = calloc((size_t)h0.fields, sizeof *from);
            if (!res || !got || !from) {
                fprintf(stderr, "snake-run: out of memory\n");
                sj_free(&j);
                rc = 1;
                goto done;
            }
        } else if (!sj_same_sweep(&j.h, &h0)) {
            char diff[2300];
            sj_header_diff(&j.h, &h0, diff, sizeof diff);
            fprintf(stderr, "snake-run: --merge: %s: another sweep than %s (%s)\n", path, first, diff);
            sj_free(&j);
            goto done;
        }
        for (long k = 0; k < h0.fields; k++) {
            if (!j.got[k])
                continue;
            if (got[k]) {
                int la = sj_format_record(&res[k], h0.field_seed + k, line_a, sizeof line_a);
                int lb = sj_format_record(&j.res[k], h0.field_seed + k, line_b, sizeof line_b);
                if (la != lb || memcmp(line_a, line_b, (size_t)la)) {
                    fprintf(stderr, "snake-run: --merge: field %ld differs between %s/%s and %s\n",
                            k, dirs[from[k]], SJ_FILE, path);
                    sj_free(&j);
                    goto done;
                }
                continue;
            }
            res[k] = j.res[k];
            got[k] = 1;
            from[k] = d;
        }
        sj_free(&j);
    }
    long missing = 0;
    char list[200] = "";
    for (long k = 0; k < h0.fields; k++) {
        if (got[k])
            continue;
        size_t l = strlen(list);
        if (missing < 8)
            snprintf(list + l, sizeof list - l, "%s%ld", missing ? ", " : "", k);
        else if (missing == 8)
            snprintf(list + l, sizeof list - l, ", ...");
        missing++;
    }
    if (missing) {
        fprintf(stderr, "snake-run: --merge: %ld of %ld fields are in none of the folders "
                        "(%s): a shard is missing or unfinished (the same command finishes it)\n",
                missing, h0.fields, list);
        goto done;
    }
    if (dirs_make(out)) {
        fprintf(stderr, "snake-run: %s: cannot create folder: %s\n", out, strerror(errno));
        rc = 1;
        goto done;
    }
    h0.shard_i = 0;
    h0.shard_n = 1;
    snprintf(path, sizeof path, "%s/%s", out, SJ_FILE);
    if (sj_write_sorted(path, &h0, res, got, err, sizeof err)) {
        fprintf(stderr, "snake-run: %s\n", err);
        rc = 1;
        goto done;
    }
    char how[64];
    snprintf(how, sizeof how, "merged from %d folder%s", n_dirs, n_dirs == 1 ? "" : "s");
    report_info ri = {h0.scenario, h0.fields, NULL, 0, how, t0};
    rc = sweep_report(&ri, &h0, res, got, out, quiet);
done:
    free(res);
    free(got);
    free(from);
    return rc;
}
