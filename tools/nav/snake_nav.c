/* snake-nav: navigation as a host process.  Subscribes to the robot's pose (motion capture)
 * and the head's range scans on LCM, answers every pose with a navigation command for the
 * controller (nav_proc.h has the contract), ends when the mission is complete or failed.
 * docs/nav.md ("snake-nav") and docs/processes.md say how it runs with snake-sim and
 * snake-ctrl. */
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

#include <jansson.h>
#include <lcm/lcm.h>

#include "cli.h"
#include "dirs.h"
#include "bus_link.h"
#include "loop.h"
#include "nav_proc.h"
#include "nav_summary.h"
#include "scenario_nav.h"

#define DEFAULT_URL "udpm://239.255.76.67:7667?ttl=0"

static volatile sig_atomic_t stop_requested;
static void on_signal(int sig) { (void)sig; stop_requested = 1; }

static void usage(FILE *f)
{
    fputs("Usage: snake-nav --bus lcm[:URL] SCENARIO.json [--out DIR] [--timeout S] [--state FILE]\n"
          "                 [--quiet]\n"
          "Navigation (PTEM from range scans, virtual-target guidance, decision rules) as a\n"
          "host process: subscribes to snake.pose_t (SNAKE_POSE) and snake.range_scan_t\n"
          "(SNAKE_SCAN), publishes one snake.nav_cmd_t (SNAKE_NAV_CMD) per pose, stamped with\n"
          "the pose's step.  Waypoints and navigation settings come from the scenario\n"
          "(docs/nav.md); the obstacles never do (only scans).  Ends when the mission is\n"
          "complete or failed (the last command carries the stop flag).\n"
          "\n"
          "Options:\n"
          "  -b, --bus SPEC     lcm (" DEFAULT_URL ") or lcm:memq:// or lcm:" DEFAULT_URL "\n"
          "  -o, --out DIR      write DIR/nav.csv (one row per command) and DIR/nav.json\n"
          "                     (the summary's nav section)\n"
          "  -t, --timeout S    give up when no pose arrives for S seconds (default 10)\n"
          "      --state FILE   keep the mission's progress in FILE (JSON, the waypoint being\n"
          "                     tracked) and, when it is there for this scenario, resume from\n"
          "                     it: a restarted snake-nav goes on where the last one was\n"
          "                     (without it, a restarted one takes the plant's mission state,\n"
          "                     SNAKE_NAV_STATE, which snake-sim sends with a repeated pose)\n"
          "  -q, --quiet        no summary line on stdout\n"
          "  -h, --help         this text\n"
          "      --version      print the program's name and version\n"
          "\n"
          "Examples:\n"
          "  snake-nav --bus lcm scenarios/paper_nav_obstacle.json --out out/nav\n"
          "  snake-nav --bus lcm:" DEFAULT_URL " scenarios/paper_nav.json\n"
          "\n"
          "Exit status: 0 mission over (complete or failed: see nav.json), 1 bus failure or\n"
          "plant silent, 2 bad arguments or scenario, 130 interrupted.\n",
          f);
}

static int usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int rc = cli_verror(fmt, ap);
    va_end(ap);
    return rc;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The mission from waypoint K of the scenario's (the ones before it reached). */
static void from_waypoint(sn_config *c, const sn_config *full, int k)
{
    *c = *full;
    if (k >= full->n_waypoints) k = full->n_waypoints - 1;
    if (k <= 0) return;
    c->n_waypoints = full->n_waypoints - k;
    memmove(c->waypoints, full->waypoints + k, (size_t)c->n_waypoints * sizeof c->waypoints[0]);
}

/* The plant told us where it is in the mission (nav_proc.h, SNAKE_NAV_STATE): the
 * navigation starts again at that waypoint. */
typedef struct {
    nt_proc_state *p;
    sn_config full;     /* the scenario's whole mission */
    const char *scenario;
    int quiet;
} resume_ctx;

static int resume_at(void *ctx, int k)
{
    resume_ctx *r = ctx;
    if (k >= r->full.n_waypoints) return -1; /* not this mission's */
    sn_config c;
    from_waypoint(&c, &r->full, k);
    char err[256];
    sn_nav *nav = sn_nav_new(&c, err, sizeof err);
    if (!nav) {
        fprintf(stderr, "snake-nav: %s: cannot resume at waypoint %d: %s\n", r->scenario, k, err);
        return -1;
    }
    sn_nav_free(r->p->nav);
    r->p->nav = nav;
    r->p->wp_offset = k;
    if (!r->quiet)
        printf("snake-nav: resuming %s at waypoint %d (the plant's mission state)\n", r->scenario, k);
    fflush(stdout);
    return 0;
}

/* path.tmp written, then renamed: no partial output */
static int write_json(const char *path, json_t *j)
{
    char tmp[4200];
    if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp", path) >= sizeof tmp) {
        fprintf(stderr, "snake-nav: %s: path too long\n", path);
        return -1;
    }
    if (json_dump_file(j, tmp, JSON_INDENT(2) | JSON_REAL_PRECISION(9)) || rename(tmp, path)) {
        fprintf(stderr, "snake-nav: %s: %s\n", path, strerror(errno));
        remove(tmp);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *bus = NULL, *out = NULL, *state = NULL;
    double timeout = 10.0;
    int quiet = 0, c;
    static const struct option opts[] = {
        {"bus", required_argument, NULL, 'b'}, {"out", required_argument, NULL, 'o'},
        {"timeout", required_argument, NULL, 't'}, {"state", required_argument, NULL, 'S'},
        CLI_COMMON_OPTIONS, {NULL, 0, NULL, 0}};
    cli_init("snake-nav");
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":b:o:t:" CLI_SHORT, opts, NULL)) != -1) {
        switch (c) {
        case 'b': bus = optarg; break;
        case 'o': out = optarg; break;
        case 't':
            if (cli_seconds("--timeout", optarg, 1e6, &timeout)) return 2;
            break;
        case 'q': quiet = 1; break;
        case 'S': state = optarg; break;
        case 'h': usage(stdout); return 0;
        case CLI_OPT_VERSION: return cli_print_version();
        default: return cli_getopt_error(c, argv, opts);
        }
    }
    if (!bus)
        return usage_error("--bus is required");
    if (optind != argc - 1)
        return usage_error(optind >= argc ? "a scenario file is required" : "one scenario file only");
    const char *url;
    if (strcmp(bus, "lcm") == 0)
        url = DEFAULT_URL;
    else if (strncmp(bus, "lcm:", 4) == 0 &&
             (strcmp(bus + 4, DEFAULT_URL) == 0 || strcmp(bus + 4, "memq://") == 0 ||
              /* the same group on another port (tests keep apart that way), ttl=0 */
              (strncmp(bus + 4, "udpm://239.255.76.67:", 21) == 0 &&
               strlen(bus + 4) > 6 && strcmp(bus + strlen(bus) - 6, "?ttl=0") == 0)))
        url = bus + 4;
    else
        return usage_error("--bus: \"%s\": only lcm, lcm:" DEFAULT_URL " or lcm:memq:// (ttl=0, "
                           "this host's network only)", bus);

    scn_scenario s;
    char err[SCN_ERR_LEN];
    /* the navigation's sections, and the bus's (its faults are the plant's and the
     * controller's business) */
    const scn_section *sections[8];
    int n_sections = 0;
    for (int i = 0; i < nt_scn_n_sections && n_sections < 7; i++) sections[n_sections++] = nt_scn_sections[i];
    sections[n_sections++] = &run_bus_section;
    if (scn_load_file(&s, argv[optind], sections, n_sections, err, sizeof err)) {
        fprintf(stderr, "snake-nav: %s\n", err);
        return 2;
    }
    run_fill_defaults(&s);
    nt_scn_setup *setup = calloc(1, sizeof *setup);
    if (!setup || nt_scn_build(&s, setup, err, sizeof err)) {
        fprintf(stderr, "snake-nav: %s\n", setup ? err : "out of memory");
        scn_free(&s);
        free(setup);
        return 2;
    }
    /* a restarted navigation resumes the mission: the waypoints already reached go
     * (from --state FILE here; from the plant's mission state when it sends one, below) */
    static resume_ctx rs;
    rs.full = setup->nav;
    rs.scenario = argv[optind];
    rs.quiet = quiet;
    int wp_offset = 0;
    if (state) {
        wp_offset = nt_proc_load_state(state, argv[optind], err, sizeof err);
        if (wp_offset < 0) {
            fprintf(stderr, "snake-nav: --state %s\n", err);
            return 2;
        }
        if (wp_offset >= setup->nav.n_waypoints) wp_offset = setup->nav.n_waypoints - 1;
        if (wp_offset > 0) {
            from_waypoint(&setup->nav, &rs.full, wp_offset);
            if (!quiet)
                printf("snake-nav: resuming %s at waypoint %d (%s)\n", argv[optind], wp_offset, state);
        }
    }
    double tc = s.timing.control_period;
    long nav_every = lround(1.0 / (setup->nav_rate * tc));
    long scan_every = lround(1.0 / (setup->sensor_rate * tc));
    sn_nav *nav = sn_nav_new(&setup->nav, err, sizeof err);
    if (!nav) {
        fprintf(stderr, "snake-nav: %s: nav: %s\n", argv[optind], err);
        return 2;
    }
    char csv[4200] = "", csv_tmp[4300] = "", js[4200] = "";
    FILE *log = NULL;
    if (out) {
        if (dirs_make(out)) {
            fprintf(stderr, "snake-nav: %s: cannot create folder: %s\n", out, strerror(errno));
            return 1;
        }
        snprintf(csv, sizeof csv, "%s/nav.csv", out);
        snprintf(csv_tmp, sizeof csv_tmp, "%s.tmp", csv);
        snprintf(js, sizeof js, "%s/nav.json", out);
        log = fopen(csv_tmp, "w");
        if (!log) {
            fprintf(stderr, "snake-nav: %s: %s\n", csv_tmp, strerror(errno));
            return 1;
        }
    }
    lcm_t *lcm = lcm_create(url);
    if (!lcm) {
        fprintf(stderr, "snake-nav: lcm_create(%s) failed\n", url);
        return 1;
    }
    nt_proc_state p;
    if (nt_proc_open(&p, lcm, nav, nav_every, scan_every, log)) {
        fprintf(stderr, "snake-nav: LCM subscription failed\n");
        return 1;
    }
    p.wp_offset = wp_offset;
    rs.p = &p;
    p.resume = resume_at;
    p.resume_ctx = &rs;
    p.state_path = state;
    p.scenario = argv[optind];
    nt_hist_history *hist = calloc(1, sizeof *hist);
    if (!hist) {
        fprintf(stderr, "snake-nav: out of memory\n");
        return 1;
    }
    nt_hist_init(hist);
    p.hist = hist;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);

    int rc = 0;
    double silent = 0.0, last_heard = now_s();
    /* after the mission's last command, linger for a second of silence: a plant that
     * lost it publishes its pose again and gets it again */
    while (!stop_requested && (!p.done || silent < 1.0)) {
        long before = p.poses + p.scans;
        int r = lcm_handle_timeout(lcm, 100);
        if (r < 0) {
            fprintf(stderr, "snake-nav: lcm_handle_timeout failed\n");
            rc = 1;
            break;
        }
        /* by the clock: other channels of the group (the CAN batches) wake us up too */
        double t = now_s();
        if (p.poses + p.scans != before)
            last_heard = t;
        silent = t - last_heard;
        if (!p.done && silent >= timeout) {
            fprintf(stderr, "snake-nav: no pose or scan for %.3g s (%ld poses so far); giving up\n",
                    timeout, p.poses);
            rc = 1;
            break;
        }
    }
    if (stop_requested)
        rc = 130;
    nt_proc_close(&p);
    nav = p.nav; /* a resume at the plant's mission state made a new one */
    if (log) {
        if (fclose(log) || rename(csv_tmp, csv)) {
            fprintf(stderr, "snake-nav: %s: %s\n", csv, strerror(errno));
            rc = rc ? rc : 1;
        }
        json_t *j = nt_scn_nav_json(nav, setup->obs, setup->n_obs);
        nt_hist_finish(hist, nav);
        nt_scn_add_map_history(j, hist);
        /* what ran is written whatever ended it; "completed": false when the plant fell
         * silent, a signal came or the mission did not end (docs/faults.md) */
        json_object_set_new(j, "completed", json_boolean(rc == 0 && p.done));
        json_object_set_new(j, "poses", json_integer(p.poses));
        json_object_set_new(j, "scans", json_integer(p.scans));
        json_object_set_new(j, "commands", json_integer(p.cmds));
        json_object_set_new(j, "late_scans", json_integer(p.late_scans));
        json_object_set_new(j, "repeats", json_integer(p.repeats));
        json_object_set_new(j, "unanswered_before_state", json_integer(p.unanswered));
        json_object_set_new(j, "resumed_at", json_integer(p.resumed_from_plant >= 0 ? p.resumed_from_plant
                                                                                    : p.wp_offset));
        const snake_rx_counts *rxc[3] = { &p.rx_pose, &p.rx_scan, &p.rx_state };
        json_object_set_new(j, "lcm_rx", nt_lcm_rx_json(rxc, 3));
        if (write_json(js, j))
            rc = rc ? rc : 1;
        json_decref(j);
    }
    if (!quiet) {
        const sn_decision *d = sn_nav_decision(nav);
        printf("snake-nav: mission %s%s%s after %ld poses, %ld scans, %ld commands\n",
               d->state == SN_MISSION_COMPLETE ? "complete"
               : d->state == SN_MISSION_FAILED ? "failed" : "unfinished",
               d->state == SN_MISSION_FAILED ? ": " : "",
               d->state == SN_MISSION_FAILED ? sn_failure_str(d->failure) : "", p.poses, p.scans,
               p.cmds);
    }
    lcm_destroy(lcm);
    free(hist);
    sn_nav_free(nav);
    free(setup);
    scn_free(&s);
    return rc;
}
