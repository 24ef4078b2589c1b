/* snake-ctrl: the controller library (firmware_ctrl) behind a bus, as on the robot's MCU.
 *
 * Receives the plant's sensor frames (joint states, IMU, body velocity, SYNC) and the
 * navigation commands (NAV_CMD frames, or snake.nav_cmd_t on LCM channel SNAKE_NAV_CMD),
 * runs sc_step once per control period and sends the torque commands, its status
 * (heartbeat with the step echo), the rejected-frame counters and, in lockstep, the
 * telemetry frames that carry its internal signals to the plant's log.
 *
 *   --lockstep   one period per SYNC frame: the plant waits for our answer
 *   --realtime   CLOCK_MONOTONIC absolute deadlines at the control rate; the latest
 *                data is used, whatever arrived
 * The controller is built from the scenario exactly as snake-run builds it (tools/run's
 * run_loop_init); the bus is the controller's host port (bus/, libsnakebus; its end of a period: firmware_ctrl/host).
 * docs/processes.md lists what each process sends and receives.
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>
#include <lcm/lcm.h>

#include "lcmtypes/snake_nav_cmd_t.h"
#include "lcmtypes/snake_status_t.h"
#include "lcmtypes/snake_torque_cmd_t.h"
#include "nav_proc.h"
#include "snakelcm/lcm_rx.h"
#include "bus_link.h"
#include "cli.h"
#include "loop.h"
#include "budget.h"
#include "snakebus/sb_bus.h"
#include "snakectl/sc_host.h"
#include "snakebus/sb_rt.h"
#include "seams.h"

#define HELLO_NS 100000000LL /* heartbeat every 100 ms until the plant's first SYNC */

static volatile sig_atomic_t stop_requested;
static void on_signal(int sig) { (void)sig; stop_requested = 1; }

static void usage(FILE *f)
{
    fputs("Usage: snake-ctrl --bus can:IFACE|lcm[:URL] --lockstep|--realtime SCENARIO.json\n"
          "                  [--duration S] [--timeout S] [--telemetry|--no-telemetry]\n"
          "                  [--nav-lcm] [--typed] [--faults SPEC] [--out FILE] [--quiet]\n"
          "The snake robot's controller (the firmware library) behind a CAN bus or LCM.\n"
          "It takes its settings (gains, gait, control period) from the scenario and its\n"
          "commands from the bus (NAV_CMD frames; with --nav-lcm also snake.nav_cmd_t).\n"
          "\n"
          "Options:\n"
          "  -b, --bus SPEC     can:vcan0, lcm (udpm://239.255.76.67:7667?ttl=0) or lcm:memq://\n"
          "  -l, --lockstep     one control period per SYNC frame of the plant (deterministic)\n"
          "  -r, --realtime     paced by the monotonic clock at the control rate\n"
          "  -d, --duration S   stop after S simulated/real seconds (default: the scenario's)\n"
          "  -t, --timeout S    give up when the plant is silent for S seconds (default 10;\n"
          "                     lockstep and real time: exit 1, summary \"completed\": false)\n"
          "      --telemetry    send the internal signals for the plant's log (default in\n"
          "                     lockstep); --no-telemetry: do not (default in real time)\n"
          "      --nav-lcm      also take snake.nav_cmd_t from SNAKE_NAV_CMD (LCM bus only) when\n"
          "                     no plant relays the navigation's commands as NAV_CMD frames\n"
          "      --typed        also publish snake.torque_cmd_t on SNAKE_TORQUE (LCM) each period\n"
          "      --faults SPEC  inject faults into the frames the controller sends: drop=P,\n"
          "                     burst=P:S, dup=P, delay=P:S, reorder=P, corrupt=P, replay=P:N,\n"
          "                     stall=T:S, kill=T, seed=N (docs/faults.md); default: the\n"
          "                     scenario's bus.faults (its controller side)\n"
          "      --allow-overload  run a configuration above 70 % worst-case load of 1 Mbit/s\n"
          "                     CAN (snake-busload; refused with the figures otherwise)\n"
          "  -o, --out FILE     write the run's figures as JSON (latency, misses, rejections);\n"
          "                     -s, --summary FILE: the same\n"
          "  -q, --quiet        no summary line on stdout\n"
          "  -h, --help         this text\n"
          "      --version      print the program's name and version\n"
          "\n"
          "Examples:\n"
          "  snake-ctrl --bus lcm --lockstep scenarios/paper_heading_45.json\n"
          "  snake-ctrl --bus can:vcan0 --realtime scenarios/paper_heading_45.json --duration 10\n"
          "\n"
          "Exit status: 0 done, 1 bus or run failure, 2 bad arguments or scenario, 130 signal.\n",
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

static int parse_seconds(const char *opt, const char *s, double *out)
{
    return cli_seconds(opt, s, 1e6, out);
}

typedef struct {
    sb_bus *bus;
    sc_host cs;
    sw_tx nav_tx;         /* typed LCM commands become NAV_CMD frames of this virtual node */
    sc_ctrl *ctrl;
    bool telemetry;
    long periods;         /* control periods run                                    */
    long stale;           /* real time: periods without a new SYNC                   */
    long misses;          /* real time: periods that ended after the next deadline   */
    long heartbeats;      /* CTRL_STATUS frames sent before the plant's first SYNC     */
    sb_lat lat;           /* per period: deadline (or SYNC arrival) to frames sent   */
    sc_output out;
    lcm_t *lcm;
    bool typed;           /* publish snake.torque_cmd_t on SNAKE_TORQUE each period  */
    sw_frame last_tx[SC_PORT_MAX_TX]; /* the last period's frames, for a repeat        */
    int n_last_tx;
    long resent;          /* lockstep: answers sent again on the plant's repeated SYNC */
    long forced;          /* lockstep: steps run on incomplete inputs after the repeats */
    /* real time: frames carry their receive time (sb_recv_at) to the supervisor */
    int64_t t0;           /* the controller clock's zero, ns (sb_now_ns)              */
    sw_frame held;        /* a frame that arrived after the input in hand was closed  */
    int64_t held_ns;
    bool have_held;
    int64_t late_ns;      /* the sensor timeout, ns                                  */
    long rx_late;         /* frames taken more than late_ns after they arrived        */
} ctrl_proc;

/* A monotonic time (ns) on the real-time controller clock: microseconds since t0,
 * wrapping as the controller's uint32 clock does. */
static uint32_t ctrl_us(int64_t t_ns, int64_t t0)
{
    int64_t d = t_ns - t0;
    int64_t us = d >= 0 ? d / 1000 : -((-d + 999) / 1000); /* floor */
    return (uint32_t)((uint64_t)us & 0xffffffffu);
}

/* A command that passed snakelcm/lcm_rx.h's checks (heading and speed finite and in
 * NAV_CMD's valid ranges, flags start/stop only), relayed as the NAV_CMD frame it is. */
static void on_nav(const snake_nav_cmd_t *msg, void *user)
{
    ctrl_proc *p = user;
    sw_frame f;
    sw_pack_nav_cmd(&p->nav_tx, &f, msg->heading, msg->speed, (uint8_t)msg->flags);
    /* real time (t0 set): stamped as the bus's frames are, at the time it is handled */
    if (p->t0 != 0) sc_host_rx_at(&p->cs, &f, ctrl_us(sb_now_ns(), p->t0), NULL);
    else sc_host_rx(&p->cs, &f, NULL);
}

static int send_all(ctrl_proc *p, const sw_frame *f, int n)
{
    for (int i = 0; i < n; i++)
        if (sb_send(p->bus, &f[i])) return -1;
    return sb_flush(p->bus);
}

static void publish_status(ctrl_proc *p)
{
    if (!p->lcm) return;
    const sw_counts *c = &p->cs.port.rx.n;
    snake_status_t s = {
        .step = p->cs.step, .t = (double)p->cs.step * p->cs.tc, .mode = (int8_t)p->out.mode,
        .faults = (int32_t)p->out.faults, .heading = p->out.heading,
        .heading_cmd = p->out.heading_cmd, .speed = p->out.speed, .speed_cmd = p->out.speed_cmd,
        .gamma_c = p->out.gamma_c, .omega_c = p->out.omega_c, .rx_ok = c->ok,
        .rej_length = c->length, .rej_unknown_id = c->unknown_id, .rej_crc = c->crc,
        .rej_counter = c->counter, .rej_range = c->range, .deadline_misses = p->misses
    };
    snake_status_t_publish(p->lcm, "SNAKE_STATUS", &s);
    if (p->typed) {
        snake_torque_cmd_t tq = { .step = p->cs.step, .n_joints = (int16_t)p->cs.port.n_joints,
                                  .tau = p->out.tau };
        snake_torque_cmd_t_publish(p->lcm, "SNAKE_TORQUE", &tq);
    }
}

/* One control period on the current input; frames out. */
static int period(ctrl_proc *p, sc_input *in)
{
    sc_step(p->ctrl, in, &p->out);
    sw_frame f[SC_PORT_MAX_TX];
    int n = sc_host_output(&p->cs, &p->out, in, p->telemetry, f);
    if (send_all(p, f, n)) return -1;
    memcpy(p->last_tx, f, (size_t)n * sizeof f[0]);
    p->n_last_tx = n;
    publish_status(p);
    p->periods++;
    return 0;
}

static int heartbeat(ctrl_proc *p)
{
    sw_frame f;
    sw_pack_status(&p->cs.port.tx, &f, (uint8_t)SC_MODE_IDLE, 0, 0xFFFF);
    p->heartbeats++;
    return send_all(p, &f, 1);
}

/* Waits for the plant's first SYNC, sending heartbeats so that a lockstep plant knows
 * we listen.  Returns 1 when it came, 0 on a signal, -1 on timeout or bus error. */
static int wait_first_sync(ctrl_proc *p, double timeout, bool *synced)
{
    int64_t t0 = sb_now_ns(), next = t0;
    while (!stop_requested) {
        int64_t now = sb_now_ns();
        if (now >= next) {
            if (heartbeat(p)) return -1;
            next = now + HELLO_NS;
        }
        if ((double)(now - t0) * 1e-9 > timeout) {
            fprintf(stderr, "snake-ctrl: %s: no SYNC from the plant in %g s: is snake-sim running "
                    "on this bus?\n", sb_name(p->bus), timeout);
            return -1;
        }
        sw_frame f;
        int r = sb_recv(p->bus, &f, (next - now) / 1000 + 1);
        if (r < 0) {
            fprintf(stderr, "snake-ctrl: %s\n", sb_error(p->bus));
            return -1;
        }
        if (r == 1 && sc_host_rx(&p->cs, &f, NULL) == 1) {
            *synced = true;
            return 1;
        }
    }
    return 0;
}

/* Repeats of a pending step before it runs on incomplete inputs: a sensor whose counter
 * fell out of its window (4 of its identifier lost in a row) needs 3 repeats in a row that
 * arrive, or the counter to come round, before it is taken again.  test_faults.sh's
 * s_drop30 (30 % of the plant's frames lost) fails with 4. */
#define LOCKSTEP_FORCE_REPEATS 32u

/* One period per SYNC.  A step runs when its SYNC and every sensor frame of it are in, and
 * its command when the SYNC says the period carried one (sc_host_ready); a
 * step whose frames were lost waits for the plant's repeats (which resend them), and is
 * run on what is there after LOCKSTEP_FORCE_REPEATS of them; a repeat of a step already answered gets the same
 * answer again (fresh counters).  So lost, duplicated or late frames never change what
 * the controller computes. */
static int run_lockstep(ctrl_proc *p, long n_periods, double timeout)
{
    bool pending = false;
    int r = wait_first_sync(p, timeout, &pending);
    if (r <= 0) return r < 0 ? -1 : 0;
    int64_t last = sb_now_ns(), t_in = last;
    bool done = false, force = false;
    unsigned pending_repeats = 0;
    for (;;) {
        const bool ready = sc_host_ready(&p->cs);
        if (pending && !done && (force || ready)) {
            if (!ready) p->forced++;
            sc_input in;
            sc_host_input(&p->cs, &in);
            if (period(p, &in)) {
                fprintf(stderr, "snake-ctrl: %s\n", sb_error(p->bus));
                return -1;
            }
            sb_lat_add(&p->lat, sb_now_ns() - t_in);
            pending = force = false;
            if (p->cs.step + 1 >= n_periods) done = true;
        }
        if (stop_requested || p->cs.port.ended) return 0;
        /* after the last period, stay to answer the plant's repeats (a lost last answer)
         * until its end SYNC, or a second of silence */
        if (done && (double)(sb_now_ns() - last) * 1e-9 > 1.0) return 0;
        sw_frame f;
        r = sb_recv(p->bus, &f, 200000);
        if (r < 0) {
            fprintf(stderr, "snake-ctrl: %s\n", sb_error(p->bus));
            return -1;
        }
        int64_t now = sb_now_ns();
        if (r == 0) {
            if ((double)(now - last) * 1e-9 > timeout) {
                fprintf(stderr, "snake-ctrl: %s: the plant has been silent for %g s after step "
                        "%ld\n", sb_name(p->bus), timeout, p->cs.step);
                return -1;
            }
            continue;
        }
        last = now;
        int got = sc_host_rx(&p->cs, &f, NULL);
        if (got == 1) {
            if (p->cs.sync_gap) {
                /* a SYNC was lost before this one: sensor frames of that (repeated)
                 * period may be among the fresh ones; wait for this step's own */
                p->cs.port.in.joints_fresh = 0;
                p->cs.port.in.fresh &=
                    ~(uint32_t)(SC_IN_IMU | SC_IN_VEL | (p->cs.sync_cmd ? SC_IN_CMD : 0u));
            }
        }
        if (got == 1) {
            pending = true; /* a new step (one not run before it is given up) */
            pending_repeats = 0;
            t_in = now;
        } else if (got == 2 && pending) {
            /* the plant resends all it has; a sensor whose counter fell out of its window
             * (SW_COUNTER_WINDOW of it lost in a row) needs SW_COUNTER_RESYNC resends in a
             * row to be taken again, and some of those are lost too: run on what is there
             * only after LOCKSTEP_FORCE_REPEATS (a plant that never sends it) */
            if (++pending_repeats >= LOCKSTEP_FORCE_REPEATS) force = true;
        } else if (got == 2 && p->n_last_tx > 0) {
            /* the plant did not get our answer (lost, or it took us for a new
             * controller): the same frames again, fresh counters */
            sc_host_resend(&p->cs, p->last_tx, p->n_last_tx);
            /* the repeat's sensor frames were for that step: not fresh for the next */
            sc_input stale;
            sc_port_input(&p->cs.port, &stale);
            if (send_all(p, p->last_tx, p->n_last_tx)) {
                fprintf(stderr, "snake-ctrl: %s\n", sb_error(p->bus));
                return -1;
            }
            p->resent++;
        }
        if (p->lcm) lcm_handle_timeout(p->lcm, 0);
    }
}

/* Real time: takes the next frame that arrived by `by` (ns), waiting up to timeout_us,
 * with its receive time to the port (sc_host_rx_at); a frame that arrived later is held
 * for the next period's input.  1 taken, 0 none (or only a later one), -1 error. */
static int rt_take(ctrl_proc *p, int64_t by, int64_t timeout_us)
{
    if (!p->have_held) {
        int r = sb_recv_at(p->bus, &p->held, &p->held_ns, timeout_us);
        if (r != 1) return r;
        p->have_held = true;
    }
    if (p->held_ns > by) return 0;
    p->have_held = false;
    if (sb_now_ns() - p->held_ns > p->late_ns) p->rx_late++;
    sc_host_rx_at(&p->cs, &p->held, ctrl_us(p->held_ns, p->t0), NULL);
    return 1;
}

/* Real time.  The input of the period due at deadline D is what arrived by D (by the
 * frames' receive times), and the controller's clock for it is the time it is computed:
 * the supervisor judges each sample's age from its receive time to then.  On time that
 * is about half a period; a controller stopped past its sensor timeout computes, on
 * waking, the period it was in (or, stopped while computing one, the first one it
 * missed) on what had arrived by that deadline, now older than the timeout: it
 * safe-stops, whatever the transport queued meanwhile.  The frames that arrived while it
 * was stopped go to the periods after (counted in rx_late). */
static int run_realtime(ctrl_proc *p, long n_periods, double timeout)
{
    bool synced = false;
    int r = wait_first_sync(p, timeout, &synced);
    if (r <= 0) return r < 0 ? -1 : 0;
    const int64_t tc_ns = llround(p->cs.tc * 1e9);
    /* Our periods start half a period after the plant's: its frames of step k are in by
     * then and our torques are there before its next step, whatever the jitter. */
    const int64_t t0 = sb_now_ns() + tc_ns / 2;
    p->t0 = t0;
    int64_t deadline = t0;
    int64_t input_end = t0; /* the deadline whose input is being gathered */
    long syncs_before = p->cs.syncs - 1;
    int64_t last_sync = sb_now_ns();
    /* (the plant's end-of-run SYNC does not stop a real-time controller: it runs its own
     * clock for the duration; a plant silent for `timeout` ends it: no SYNC taken in that
     * time, counted at the period's deadline after what was queued has been read, so a
     * stalled controller that wakes reads the plant's frames before it judges) */
    while (!stop_requested && p->periods < n_periods) {
        /* receive until a millisecond before the deadline (poll's resolution), then
         * sleep to the deadline itself */
        for (;;) {
            int64_t left = deadline - sb_now_ns() - 1000000;
            if (left <= 0) break;
            r = rt_take(p, input_end, left / 1000);
            if (r < 0) {
                fprintf(stderr, "snake-ctrl: %s\n", sb_error(p->bus));
                return -1;
            }
            if (stop_requested) return 0;
            if (r == 0 && p->have_held) break; /* the rest is for a later period */
        }
        sb_sleep_until_ns(deadline);
        while ((r = rt_take(p, input_end, 0)) == 1) {
        }
        if (r < 0) {
            fprintf(stderr, "snake-ctrl: %s\n", sb_error(p->bus));
            return -1;
        }
        if (p->cs.syncs == syncs_before) {
            p->stale++;
            const int64_t now = sb_now_ns();
            if ((double)(now - last_sync) * 1e-9 > timeout) {
                fprintf(stderr, "snake-ctrl: %s: the plant has been silent for %g s after step "
                        "%ld (real time: --timeout)\n", sb_name(p->bus), timeout, p->cs.step);
                return -1;
            }
        } else {
            last_sync = sb_now_ns();
        }
        syncs_before = p->cs.syncs;
        sc_input in;
        sc_host_input(&p->cs, &in);
        /* real time: the controller's clock is the monotonic clock since the start, read
         * when the period is computed (the samples' ages count from their receive times) */
        in.t_us = ctrl_us(sb_now_ns(), t0);
        if (period(p, &in)) {
            fprintf(stderr, "snake-ctrl: %s\n", sb_error(p->bus));
            return -1;
        }
        int64_t done = sb_now_ns();
        sb_lat_add(&p->lat, done - deadline);
        deadline += tc_ns;
        input_end = deadline;
        if (done > deadline) {
            /* overran into the next period: count it, and skip periods already past
             * (those within the duration: a late last period ends the run on time); the
             * period computed next takes the input of the first one missed (input_end) */
            p->misses++;
            while (deadline + tc_ns < done && p->periods < n_periods) {
                deadline += tc_ns;
                p->misses++;
                p->periods++;
            }
        }
        if (p->lcm) lcm_handle_timeout(p->lcm, 0);
    }
    return 0;
}

/* An early end of main: frees what it made so far (any of it may be missing). */
static int ctrl_fail(int rc, run_loop *L, scn_scenario *s, ctrl_proc *p, snake_rx_sub *nav_sub)
{
    if (p->bus) {
        snake_rx_unsubscribe(p->lcm, nav_sub);
        sb_close(p->bus);
    }
    sb_lat_free(&p->lat);
    run_loop_free(L);
    free(L);
    scn_free(s);
    return rc;
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {
        { "bus", required_argument, NULL, 'b' },    { "lockstep", no_argument, NULL, 'l' },
        { "realtime", no_argument, NULL, 'r' },     { "duration", required_argument, NULL, 'd' },
        { "timeout", required_argument, NULL, 't' }, { "telemetry", no_argument, NULL, 'T' },
        { "no-telemetry", no_argument, NULL, 'N' }, { "summary", required_argument, NULL, 's' },
        { "out", required_argument, NULL, 'o' },    CLI_COMMON_OPTIONS,
        { "nav-lcm", no_argument, NULL, 'L' },     { "typed", no_argument, NULL, 'Y' },
        { "faults", required_argument, NULL, 'F' },
        { "allow-overload", no_argument, NULL, 'O' },
        { NULL, 0, NULL, 0 },
    };
    const char *spec = NULL, *summary_path = NULL, *faults = NULL;
    int mode = 0, telem = -1, quiet = 0, nav_lcm = 0, typed = 0, allow_overload = 0, c;
    double duration = NAN, timeout = 10.0;
    cli_init("snake-ctrl");
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":b:lrd:t:s:o:" CLI_SHORT, opts, NULL)) != -1) {
        switch (c) {
        case 'b': spec = optarg; break;
        case 'l': mode = mode == 2 ? 3 : 1; break;
        case 'r': mode = mode == 1 ? 3 : 2; break;
        case 'd': if (parse_seconds("--duration", optarg, &duration)) return 2; break;
        case 't': if (parse_seconds("--timeout", optarg, &timeout)) return 2; break;
        case 'T': telem = 1; break;
        case 'N': telem = 0; break;
        case 's': summary_path = optarg; break;
        case 'q': quiet = 1; break;
        case 'L': nav_lcm = 1; break;
        case 'Y': typed = 1; break;
        case 'F': faults = optarg; break;
        case 'O': allow_overload = 1; break;
        case 'o': summary_path = optarg; break;
        case 'h': usage(stdout); return 0;
        case CLI_OPT_VERSION: return cli_print_version();
        default: return cli_getopt_error(c, argv, opts);
        }
    }
    if (!spec) return usage_error("--bus SPEC is required");
    char serr[512];
    if (sb_check_spec(spec, serr, sizeof serr)) return usage_error("%s", serr);
    if (mode == 0 || mode == 3) return usage_error("give exactly one of --lockstep, --realtime");
    if (optind >= argc) return usage_error("no scenario file given");
    if (optind + 1 < argc) return usage_error("one scenario file only (extra: %s)", argv[optind + 1]);
    const bool lockstep = mode == 1;
    const char *path = argv[optind];

    /* From here a signal ends the run the usual way (status 130, what ran written), even
     * one that comes while the controller is still being set up. */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);

    char err[1024];
    scn_scenario s;
    if (scn_load_file(&s, path, app_sections, app_n_sections, err, sizeof err)) {
        /* a signal while the scenario was being read (a slow file system, a FIFO): the
         * run ends as interrupted, before anything ran (no summary: no settings yet) */
        if (stop_requested) {
            fprintf(stderr, "snake-ctrl: %s: interrupted while reading the scenario\n", path);
            return 130;
        }
        fprintf(stderr, "snake-ctrl: %s\n", err);
        return 2;
    }
    if (!isnan(duration)) s.timing.duration = duration;
    run_fill_defaults(&s);
    {
        /* The bus budget of this configuration (docs/wire.md, "Bus load"); the telemetry
         * counts in real time only (in lockstep the bus is not timed). */
        bool tel = telem < 0 ? lockstep : telem == 1;
        char bmsg[512];
        int over = app_bus_budget(&s, tel && !lockstep, bmsg, sizeof bmsg);
        if (over == 1 && !allow_overload) {
            fprintf(stderr, "snake-ctrl: %s: %s (--allow-overload runs it anyway)\n", path, bmsg);
            scn_free(&s);
            return 2;
        }
        if (over == 1 && !quiet) fprintf(stderr, "snake-ctrl: warning: %s\n", bmsg);
    }
    /* The controller exactly as snake-run builds it (the plant model it makes is unused). */
    run_loop *L = calloc(1, sizeof *L);
    if (!L || run_loop_init(L, &s, NULL, NULL, NULL, err, sizeof err)) {
        fprintf(stderr, "snake-ctrl: %s\n", L ? err : "out of memory");
        free(L);
        scn_free(&s);
        return 2;
    }
    ctrl_proc p;
    memset(&p, 0, sizeof p);
    p.ctrl = &L->ctrl;
    p.telemetry = telem < 0 ? lockstep : telem == 1;
    p.late_ns = llround(s.supervision.sensor_timeout * 1e9);
    sc_host_init(&p.cs, s.robot.links, s.timing.control_period);
    sw_tx_init(&p.nav_tx);
    if (sb_lat_init(&p.lat, (size_t)L->n_periods + 16)) {
        fprintf(stderr, "snake-ctrl: out of memory\n");
        return ctrl_fail(1, L, &s, &p, NULL);
    }
    /* --faults, else the scenario's bus.faults for the controller's frames */
    if (!faults) faults = run_bus_faults(&s, 1);
    sb_fault_spec fs;
    if (faults && sb_fault_parse(faults, &fs, serr, sizeof serr))
        return ctrl_fail(usage_error("%s", serr), L, &s, &p, NULL);
    p.bus = sb_open(spec, err, sizeof err);
    if (p.bus && faults) p.bus = sb_fault(p.bus, faults, err, sizeof err);
    p.bus = run_bus_apply_layout(&s, p.bus, err, sizeof err);
    if (!p.bus) {
        fprintf(stderr, "snake-ctrl: %s\n", err);
        return ctrl_fail(1, L, &s, &p, NULL);
    }
    p.lcm = sb_lcm(p.bus);
    p.typed = typed;
    if ((nav_lcm || typed) && !p.lcm) {
        fprintf(stderr, "snake-ctrl: --nav-lcm and --typed need an LCM bus (--bus lcm[:URL])\n");
        return ctrl_fail(2, L, &s, &p, NULL);
    }
    static snake_rx_counts nav_rx;
    snake_rx_sub *nav_sub = NULL;
    if (nav_lcm) {
        /* the controller uses heading, speed and flags; state and waypoint are any >= 0 */
        const snake_rx_nav_limits lim = { SW_MAX_HEADING, SW_MAX_SPEED,
                                          (int)(SW_NAV_FLAG_START | SW_NAV_FLAG_STOP), INT16_MAX,
                                          INT16_MAX };
        nav_sub = snake_rx_subscribe_nav_cmd(p.lcm, "SNAKE_NAV_CMD", &lim, on_nav, &p, &nav_rx,
                                             "snake-ctrl");
        if (!nav_sub) {
            fprintf(stderr, "snake-ctrl: cannot subscribe to SNAKE_NAV_CMD\n");
            return ctrl_fail(1, L, &s, &p, NULL);
        }
    }

    int64_t w0 = sb_now_ns();
    int rc = lockstep ? run_lockstep(&p, L->n_periods, timeout)
                      : run_realtime(&p, L->n_periods, timeout);
    double wall = (double)(sb_now_ns() - w0) * 1e-9;

    const sb_stats *st = sb_get_stats(p.bus);
    const sw_counts *n = &p.cs.port.rx.n;
    int64_t med = sb_lat_quantile(&p.lat, 0.5), p99 = sb_lat_quantile(&p.lat, 0.99),
            mx = sb_lat_quantile(&p.lat, 1.0);
    uint64_t lost = n->counter + st->rx_dropped;
    if (summary_path) {
        json_t *tx = json_object();
        run_bus_tx_by_id_json(tx, st->tx_by_id);
        json_t *root = json_pack(
            "{ss ss ss ss sI sf sI sI sI s{sf sf sf} sI so so sI sI sI}", "program", "snake-ctrl",
            "scenario", path, "bus", sb_name(p.bus), "mode", lockstep ? "lockstep" : "realtime",
            "periods", (json_int_t)p.periods, "wall_s", wall, "stale_periods", (json_int_t)p.stale,
            "deadline_misses", (json_int_t)p.misses, "frames_lost", (json_int_t)lost,
            "latency_us", "median", (double)med * 1e-3, "p99", (double)p99 * 1e-3, "max",
            (double)mx * 1e-3, "last_step", (json_int_t)p.cs.step, "rx", run_bus_counts_json(n),
            "tx_by_id", tx, "tx_frames", (json_int_t)st->tx_frames, "rx_frames",
            (json_int_t)st->rx_frames, "heartbeats", (json_int_t)p.heartbeats);
        /* written whatever ended the run: "completed": false when the plant fell silent,
         * the bus failed or a signal came (docs/faults.md) */
        json_object_set_new(root, "resent", json_integer((json_int_t)p.resent));
        json_object_set_new(root, "forced", json_integer((json_int_t)p.forced));
        /* the CAN FD layout: what its receiver rejected of the packed frames */
        const sw_counts *fdc = sb_fd_get_counts(p.bus);
        if (fdc) json_object_set_new(root, "rx_fd", run_bus_counts_json(fdc));
        const sb_fault_counts *fc = sb_fault_get_counts(p.bus);
        if (fc)
            json_object_set_new(root, "faults_injected",
                json_pack("{sI sI sI sI sI sI sI sI sI sI}", "frames", (json_int_t)fc->frames,
                          "dropped", (json_int_t)fc->dropped, "bursts", (json_int_t)fc->bursts,
                          "duplicated", (json_int_t)fc->duplicated, "delayed", (json_int_t)fc->delayed,
                          "reordered", (json_int_t)fc->reordered, "corrupted", (json_int_t)fc->corrupted,
                          "replayed", (json_int_t)fc->replayed, "stalled", (json_int_t)fc->stalled,
                          "killed", (json_int_t)fc->killed));
        json_object_set_new(root, "stale_batches", json_integer((json_int_t)st->rx_stale_batches));
        /* real time: frames taken more than the sensor timeout after they arrived (a
         * stalled controller's queue) */
        json_object_set_new(root, "rx_late", json_integer((json_int_t)p.rx_late));
        json_object_set_new(root, "completed", json_boolean(rc == 0 && !stop_requested));
        if (p.lcm) {
            /* the LCM messages refused where they entered (snakelcm/lcm_rx.h), by reason */
            const snake_rx_counts *rxc[2] = { sb_lcm_rx_counts(p.bus), &nav_rx };
            json_object_set_new(root, "lcm_rx", nt_lcm_rx_json(rxc, nav_lcm ? 2 : 1));
        }
        char tmp[4200];
        snprintf(tmp, sizeof tmp, "%s.tmp", summary_path);
        if (json_dump_file(root, tmp, JSON_INDENT(2) | JSON_SORT_KEYS) || rename(tmp, summary_path)) {
            fprintf(stderr, "snake-ctrl: cannot write %s: %s\n", summary_path, strerror(errno));
            rc = -1;
        }
        json_decref(root);
    }
    if (!quiet)
        printf("snake-ctrl: %s %s: %ld periods in %.3g s; latency median %.1f us, p99 %.1f us, "
               "max %.1f us; %ld deadline misses, %ld stale periods, %llu frames lost; rejected: "
               "length %u, id %u, crc %u, counter %u, range %u\n",
               sb_name(p.bus), lockstep ? "lockstep" : "realtime", p.periods, wall,
               (double)med * 1e-3, (double)p99 * 1e-3, (double)mx * 1e-3, p.misses, p.stale,
               (unsigned long long)lost, n->length, n->unknown_id, n->crc, n->counter, n->range);
    snake_rx_unsubscribe(p.lcm, nav_sub);
    sb_close(p.bus);
    sb_lat_free(&p.lat);
    run_loop_free(L);
    free(L);
    scn_free(&s);
    if (rc < 0) return 1;
    return stop_requested ? 130 : 0;
}
