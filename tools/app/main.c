/* snake-run: one scenario, closed loop in one process (kernel as plant, the controller
 * library as controller), written to DIR/log.csv and DIR/summary.json (docs/logs.md). */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "dirs.h"
#include "atomic_file.h"
#include "budget.h"
#include "bus_link.h"
#include "loop.h"
#include "run_logs.h"
#include "seams.h"
#include "sweep.h" /* --sweep: cluttered-field sweeps (tools/app/sweep.c, docs/nav.md) */

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

static void usage(FILE *f)
{
    fputs("Usage: snake-run SCENARIO.json --out DIR [--duration S] [--faults SPEC]\n"
          "                 [--log-format csv|binary|both] [--quiet]\n"
          "       snake-run --sweep SCENARIO --seeds K [--jobs J] [--shard I/N] [--resume]\n"
          "                 [--out DIR]\n"
          "       snake-run --merge DIR... --out DIR\n"
          "Runs a scenario in one process: the dynamics kernel as the plant, the controller\n"
          "library as the controller, at fixed steps (the same scenario gives the same bytes).\n"
          "Writes DIR/log.csv (a row per control period) and DIR/summary.json (metrics and\n"
          "every setting used); DIR is created if missing.  Formats: docs/logs.md,\n"
          "scenario format: docs/scenario.md; the paper's results: docs/paper-results.md.\n"
          "\n"
          "Options:\n"
          "  -o, --out DIR        output folder (required)\n"
          "  -d, --duration S     simulated seconds, instead of the scenario's timing.duration\n"
          "      --log-format F   csv (log.csv, the default), binary (log.bin, the same rows\n"
          "                       as float64: faster to write; snake-log csv prints the\n"
          "                       log.csv) or both, instead of the scenario's\n"
          "                       analysis.log_format (docs/logs.md)\n"
          "      --faults SPEC    inject faults into the frames both ends of the in-memory bus\n"
          "                       send (drop=P, burst=P:S, dup=P, delay=P:S, reorder=P,\n"
          "                       corrupt=P, replay=P:N, stall=T:S, kill=T, seed=N; times in\n"
          "                       simulated s), instead of the scenario's bus.faults; the\n"
          "                       bus then works as in real time (docs/faults.md)\n"
          "      --sweep SCENARIO --seeds K [--jobs J]\n"
          "                       K cluttered fields of SCENARIO's obstacles.random on all\n"
          "                       cores (J workers); success rate, collisions, timeouts, time\n"
          "                       to goal; --out DIR gets DIR/sweep.json and DIR/fields.jsonl\n"
          "                       (a record per field as it finishes: the same command\n"
          "                       resumes an interrupted sweep; docs/sweeps.md)\n"
          "      --shard I/N      only the fields k with k mod N = I (0 <= I < N), e.g.\n"
          "                       $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT; needs --out\n"
          "      --resume         DIR/fields.jsonl must hold this sweep's results: run the\n"
          "                       fields it lacks (without it, an interrupted sweep of the\n"
          "                       same command is resumed, anything else started afresh)\n"
          "      --merge DIR...   join the shards' DIR/fields.jsonl into --out DIR: the same\n"
          "                       fields.jsonl and sweep.json as one unsharded sweep\n"
          CLI_COMMON_USAGE
          "\n"
          "Examples:\n"
          "  snake-run scenarios/tuned_heading_45.json --out out/tuned_heading_45\n"
          "  snake-run scenarios/paper_heading_45.json --out out/heading_45   (the paper's gains)\n"
          "  snake-run scenarios/paper_velocity_014.json --out /tmp/v014 --duration 10 --quiet\n"
          "  snake-run --sweep scenarios/nav_clutter.json --seeds 40 --out out/sweep\n"
          "  snake-run --sweep scenarios/nav_clutter.json --seeds 40 --shard 1/4 --out out/s1\n"
          "  snake-run --merge out/s0 out/s1 out/s2 out/s3 --out out/sweep\n"
          "\n"
          "Exit status: 0 done, 1 the run failed (plant diverged, cannot write), 2 bad\n"
          "arguments or scenario, 130 interrupted (what ran is written, marked so).\n",
          f);
}

/* The mission result of a navigation run (summary.json "nav"), one line. */
static void print_mission(const json_t *nav)
{
    const json_t *m = json_object_get(nav, "mission");
    if (!json_is_string(m)) return;
    const json_t *wt = json_object_get(nav, "waypoint_times");
    const json_t *wp = json_object_get(nav, "waypoints");
    printf("snake-run: mission %s", json_string_value(m));
    const json_t *f = json_object_get(nav, "failure");
    if (json_is_string(f) && strcmp(json_string_value(f), "none") != 0)
        printf(" (%s)", json_string_value(f));
    size_t reached = 0; /* waypoint_times: null when not reached */
    for (size_t i = 0; i < json_array_size(wt); i++) reached += json_is_number(json_array_get(wt, i));
    printf(": %zu of %zu waypoints", reached, json_array_size(wp));
    for (size_t i = 0, k = 0; i < json_array_size(wt); i++)
        if (json_is_number(json_array_get(wt, i)))
            printf("%s%.1f", k++ ? ", " : " at ", json_number_value(json_array_get(wt, i)));
    if (reached) printf(" s");
    const json_t *c = json_object_get(nav, "min_clearance");
    if (json_is_number(c)) printf("; smallest clearance body-obstacle %.3f m", json_number_value(c));
    const json_t *p = json_object_get(nav, "path_length");
    if (json_is_number(p)) printf("; path %.2f m", json_number_value(p));
    printf("\n");
}

/* mkdir -p */
static double wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {
        {"out", required_argument, NULL, 'o'},
        {"duration", required_argument, NULL, 'd'},
        CLI_COMMON_OPTIONS,
        {"sweep", required_argument, NULL, 'S'},
        {"seeds", required_argument, NULL, 'K'},
        {"jobs", required_argument, NULL, 'J'},
        {"shard", required_argument, NULL, 'H'},
        {"resume", no_argument, NULL, 'R'},
        {"merge", no_argument, NULL, 'M'},
        {"faults", required_argument, NULL, 'F'},
        {"log-format", required_argument, NULL, 'L'},
        {NULL, 0, NULL, 0},
    };
    const char *sweep = NULL, *seeds = NULL;
    int jobs = 0;
    const char *out_dir = NULL, *faults = NULL;
    double duration = NAN;
    int quiet = 0, c, resume = 0, merge = 0, log_format = -1;
    long jobs_l = 0, shard_i = 0, shard_n = 0;
    cli_init("snake-run");
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:d:" CLI_SHORT, opts, NULL)) != -1) {
        switch (c) {
        case 'o': out_dir = optarg; break;
        case 'd':
            if (cli_seconds("--duration", optarg, 1e6, &duration)) return 2;
            break;
        case 'q': quiet = 1; break;
        case 'S': sweep = optarg; break;
        case 'F': faults = optarg; break; /* checked with the scenario */
        case 'L':
            for (int i = 0; scn_log_format_names[i]; i++)
                if (strcmp(optarg, scn_log_format_names[i]) == 0) log_format = i;
            if (log_format < 0)
                return cli_error("--log-format: expected csv, binary or both, got '%s'", optarg);
            break;
        case 'K': seeds = optarg; break;
        case 'J':
            if (cli_int("--jobs", optarg, 1, 256, &jobs_l)) return 2;
            jobs = (int)jobs_l;
            break;
        case 'H':
            if (app_sweep_shard_arg(optarg, 100000, &shard_i, &shard_n)) return 2;
            break;
        case 'R': resume = 1; break;
        case 'M': merge = 1; break;
        case 'h': usage(stdout); return 0;
        case CLI_OPT_VERSION: return cli_print_version();
        default: return cli_getopt_error(c, argv, opts);
        }
    }
    if (merge) {
        if (sweep || seeds || shard_n || resume || jobs || faults || log_format >= 0)
            return cli_error("--merge takes the shards' folders and --out DIR only");
        if (optind >= argc) return cli_error("--merge: no folder given (the shards' --out)");
        if (!out_dir) return cli_error("--merge: --out DIR is required");
        return app_sweep_merge(argv + optind, argc - optind, out_dir, quiet);
    }
    if (sweep || seeds) {
        if (!sweep || !seeds) return cli_error("--sweep SCENARIO and --seeds K go together");
        if (faults) return cli_error("--faults applies to one run, not to --sweep (use the scenario's bus.faults)");
        if (log_format >= 0) return cli_error("--log-format applies to one run (a sweep writes no log)");
        if (optind < argc) return cli_error("--sweep: unexpected argument %s", argv[optind]);
        if (shard_n && !out_dir)
            return cli_error("--shard %ld/%ld: --out DIR is required (the results to merge)",
                             shard_i, shard_n);
        if (resume && !out_dir) return cli_error("--resume: --out DIR is required");
        app_sweep_opts so = {sweep, seeds, jobs, out_dir, quiet, shard_i, shard_n, resume};
        return app_sweep(&so);
    }
    if (shard_n || resume) return cli_error("--shard and --resume go with --sweep");
    if (optind >= argc) return cli_error("no scenario file given");
    if (optind + 1 < argc) return cli_error("one scenario file only (extra: %s)", argv[optind + 1]);
    if (!out_dir) return cli_error("--out DIR is required");
    const char *path = argv[optind];

    char err[8192];
    scn_scenario s;
    if (scn_load_file(&s, path, app_sections, app_n_sections, err, sizeof err)) {
        fprintf(stderr, "snake-run: %s\n", err);
        return 2;
    }
    if (!isnan(duration)) {
        s.timing.duration = duration;
        /* A shorter run keeps something to measure (docs/scenario.md, analysis). */
        if (s.analysis.settle_time >= duration) s.analysis.settle_time = 0.5 * duration;
    }
    run_fill_defaults(&s);
    if (log_format >= 0) s.analysis.log_format = log_format;
    if (faults && run_bus_set_faults(&s, faults, faults, err, sizeof err)) {
        scn_free(&s);
        return cli_error("%s", err);
    }

    run_link link;
    run_commander cmd;
    if (app_seams_open(&s, &link, &cmd, err, sizeof err)) {
        fprintf(stderr, "snake-run: %s\n", err);
        scn_free(&s);
        return 2;
    }
    if (dirs_make(out_dir)) {
        fprintf(stderr, "snake-run: cannot create the output folder %s: %s\n", out_dir,
                strerror(errno));
        app_seams_close(&link, &cmd);
        scn_free(&s);
        return 1;
    }
    run_logs log;
    atomic_file sum = {0};
    char sum_path[4096];
    snprintf(sum_path, sizeof sum_path, "%s/summary.json", out_dir);
    if (run_logs_open(&log, out_dir, s.analysis.log_format, err, sizeof err) ||
        atomic_file_open(&sum, sum_path, err, sizeof err)) {
        fprintf(stderr, "snake-run: %s\n", err);
        run_logs_abort(&log);
        atomic_file_abort(&sum);
        app_seams_close(&link, &cmd);
        scn_free(&s);
        return 1;
    }

    run_loop *L = malloc(sizeof *L);
    int lrc = !L || run_loop_init(L, &s, &link, &cmd, run_logs_csv(&log), err, sizeof err);
    if (!lrc && run_logs_attach(&log, L, err, sizeof err)) {
        run_loop_free(L);
        lrc = 1;
    }
    if (lrc) {
        fprintf(stderr, "snake-run: %s\n", L ? err : "out of memory");
        free(L);
        run_logs_abort(&log);
        atomic_file_abort(&sum);
        app_seams_close(&link, &cmd);
        scn_free(&s);
        return 2;
    }

    /* The in-memory bus carries every frame a real bus would: say so when a real
     * 1 Mbit/s classic CAN bus could not (the run goes on; docs/wire.md, "Bus load"). */
    json_t *bus_budget = NULL;
    if (L->link.name && strcmp(L->link.name, "inmem-can") == 0) {
        char bmsg[512];
        if (app_bus_budget(&s, 0, bmsg, sizeof bmsg) == 1) {
            fprintf(stderr, "snake-run: warning: %s: the in-memory bus carries more than a real "
                    "bus could: %s\n", path, bmsg);
            bus_budget = app_bus_budget_json(&s, 0);
        }
    }

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    double w0 = wall_seconds();
    int rc;
    while ((rc = run_loop_period(L, err, sizeof err)) == 0 && !stop_requested) {}
    double wall = wall_seconds() - w0;
    if (rc < 0) {
        fprintf(stderr, "snake-run: %s\n", err);
        run_logs_abort(&log);
        atomic_file_abort(&sum);
        run_loop_free(L);
        free(L);
        app_seams_close(&link, &cmd);
        scn_free(&s);
        return 1;
    }
    int interrupted = rc == 0 && stop_requested;

    /* summary.json: no wall-clock figures, so that the same scenario gives the same bytes */
    json_t *root = json_object();
    json_object_set_new(root, "scenario", json_string(path));
    json_object_set_new(root, "program", json_string("snake-run"));
    json_object_set_new(root, "link", json_string(L->link.name ? L->link.name : "direct"));
    json_object_set_new(root, "commands", json_string(L->cmd.name ? L->cmd.name : "schedule"));
    json_object_set_new(root, "completed", json_boolean(!interrupted));
    json_object_set_new(root, "settings", scn_settings_json(&s));
    json_object_set_new(root, "metrics", run_metrics(L));
    if (L->link.summary) json_object_set_new(root, "bus", L->link.summary(L->link.self));
    if (bus_budget) json_object_set_new(root, "bus_budget", bus_budget);
    if (L->cmd.summary && L->cmd.summary_key)
        json_object_set_new(root, L->cmd.summary_key, L->cmd.summary(L->cmd.self));
    int werr = json_dumpf(root, sum.f, JSON_INDENT(2) | JSON_REAL_PRECISION(15)) != 0;
    werr |= fputc('\n', sum.f) == EOF;
    if (!werr && !quiet) {
        json_t *h = json_object_get(json_object_get(root, "metrics"), "heading");
        json_t *v = json_object_get(json_object_get(root, "metrics"), "speed");
        double sim = (double)L->period * L->tc;
        char steady[160] = "";
        json_t *em = json_object_get(h, "err_max_abs_deg"), *vm = json_object_get(v, "mean");
        json_t *ve = json_object_get(v, "err_pct");
        if (json_is_number(em) && json_is_number(vm))
            snprintf(steady, sizeof steady, "; after %.3g s: heading error max %.2f deg, speed "
                     "%.4f m/s (%+.2f %%)", s.analysis.settle_time, json_number_value(em),
                     json_number_value(vm), json_is_number(ve) ? json_number_value(ve) : 0.0);
        char follow[768] = "";
        json_t *fo = json_object_get(json_object_get(root, "metrics"), "following");
        if (fo && !json_is_true(json_object_get(fo, "ok"))) {
            json_t *lc = json_object_get(fo, "likely_cause");
            char what[128] = "";
            if (!json_is_true(json_object_get(fo, "speed_in_band")))
                strcat(what, ", speed never within its band");
            if (!json_is_true(json_object_get(fo, "heading_in_band")))
                strcat(what, ", heading never within its band");
            if (json_number_value(json_object_get(fo, "saturated_pct")) > 1.0)
                strcat(what, ", torques saturated");
            snprintf(follow, sizeof follow, "; CANNOT FOLLOW: %s (likely: %s)",
                     what[0] ? what + 2 : "?", json_is_string(lc) ? json_string_value(lc) : "?");
        }
        char names[4200];
        run_logs_names(&log, names, sizeof names);
        if (strcmp(names, "log.csv and log.bin") == 0)
            snprintf(names, sizeof names, "log.csv, %s/log.bin", out_dir);
        printf("snake-run: %s: %.3g s simulated in %.3g s (%.0fx real time)%s%s; wrote %s/%s, "
               "%s/summary.json%s\n",
               path, sim, wall, wall > 0 ? sim / wall : 0.0, steady, follow, out_dir, names,
               out_dir, interrupted ? " (interrupted)" : "");
        print_mission(json_object_get(root, "nav"));
    }
    json_decref(root);
    run_loop_free(L);
    free(L);
    app_seams_close(&link, &cmd);
    scn_free(&s);
    if (werr) snprintf(err, sizeof err, "%s: cannot write: %s", sum_path, strerror(errno));
    if (werr || run_logs_commit(&log, !interrupted, err, sizeof err) ||
        atomic_file_commit(&sum, err, sizeof err)) {
        fprintf(stderr, "snake-run: %s\n", err);
        run_logs_abort(&log);
        atomic_file_abort(&sum);
        return 1;
    }
    return interrupted ? 130 : 0;
}
