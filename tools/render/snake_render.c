/* snake-render: draws a run (log.csv + summary.json, or an LCM log) as a snapshot figure,
 * a frame sequence and an MP4.  Images are written under temporary names and renamed only
 * when everything has been written, so an error or an interrupt leaves no partial images. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <png.h>

#include "cli.h"
#include "dirs.h"
#include "lcmlog.h"
#include "pngout.h"
#include "runlog.h"
#include "scene.h"

#define EXIT_USAGE 2
/* Limits (docs/render.md): the snapshot's robot drawings and the frames of one render. */
#define MAX_DRAWINGS 1000
#define MAX_FRAMES 100000

static volatile sig_atomic_t interrupted;
/* 1 from the moment the first temporary image may exist: until then a signal ends the
 * program at once (the drawing inside OSMesa cannot be stopped midway); after it, every
 * loop stops at the flag and the temporaries are removed. */
static volatile sig_atomic_t have_temporaries;

static void on_signal(int sig)
{
    (void)sig;
    interrupted = 1;
    if (!have_temporaries) {
        static const char msg[] = "snake-render: interrupted; no images written\n";
        ssize_t w = write(2, msg, sizeof msg - 1);
        (void)w;
        _exit(1);
    }
}

static const struct {
    const char *name;
    unsigned bit;
    const char *what;
} layer_names[] = {
    {"grid", SR_GRID, "metric grid, axes and their labels"},
    {"ptem", SR_PTEM, "PTEM heat map f(r)"},
    {"obstacles", SR_OBSTACLES, "true obstacles"},
    {"estimates", SR_ESTIMATES, "obstacles identified by the PTEM"},
    {"waypoints", SR_WAYPOINTS, "waypoints and proximity circles"},
    {"target", SR_TARGET, "virtual target's path"},
    {"com", SR_COM, "centre-of-mass path"},
    {"links", SR_LINKS, "the robot's links"},
    {"legend", SR_LEGEND, "legend"},
    {"scale", SR_SCALE, "scale bar"},
    {"time", SR_TIME, "time label (frames)"},
};
#define NLAYERS (int)(sizeof layer_names / sizeof layer_names[0])

static void usage(FILE *f)
{
    fprintf(f,
            "Usage: snake-render LOG --out DIR [options]\n"
            "Draws a run as a snapshot figure (DIR/snapshot.png), a frame sequence\n"
            "(DIR/frames/frame_NNNNN.png) and, when ffmpeg is installed, DIR/video.mp4.\n"
            "LOG is a run's log.csv or log.bin (summary.json is read from beside it), the run's folder,\n"
            "or an LCM log recorded with lcm-logger holding snake.pose_t on SNAKE_POSE\n"
            "(snake-sim --pose);\n"
            "for an LCM log, geometry and navigation come from --summary, or a summary.json\n"
            "or nav.json beside it.\n"
            "\n"
            "Options:\n"
            "  -o, --out DIR          output folder (created when missing)\n"
            "  -s, --size WxH         frame size in pixels (default 1280x720)\n"
            "      --snapshot-size W[xH]  snapshot size; with W alone the height follows the\n"
            "                         run's shape, from W/4 to W (default 1600)\n"
            "  -r, --fps R            frames per second of video (default 30)\n"
            "      --speed X          run seconds per video second (default 1; 4 = time-lapse)\n"
            "      --from T           start time, s (default: the log's first)\n"
            "      --to T             end time, s (default: the log's last)\n"
            "      --every S          time between the snapshot's robot drawings, s\n"
            "                         (default: a round number giving about 8)\n"
            "  -l, --layers LIST      comma-separated layers to draw; 'all', 'none', and\n"
            "                         '-name' to remove one (default all)\n"
            "      --view X0,Y0,X1,Y1 world box to show, m (default: fit the run)\n"
            "      --aa N             snapshot anti-aliasing samples (default 4, 0 = off)\n"
            "      --frame-aa N       frames' anti-aliasing samples (default 0: 4 looks\n"
            "                         smoother but renders about three times slower)\n"
            "      --summary FILE     summary.json (or nav.json) to use (default: beside LOG)\n"
            "      --channel NAME     LCM log: the snake.pose_t channel (default SNAKE_POSE)\n"
            "      --no-snapshot      skip the snapshot figure\n"
            "      --no-frames        skip the frame sequence (and the MP4)\n"
            "      --no-mp4           skip the MP4\n"
            "      --threads N        PNG encoder threads for frames (default 1; 0 = inline)\n"
            "      --level N          zlib level for frames, 0..9 (default 1)\n"
            "      --progress         show progress on stderr (default: when it is a terminal)\n"
            "      --no-progress      never show progress\n"
            "  -q, --quiet            print nothing but errors\n"
            "  -h, --help             this help\n"
            "      --version          print the program's name and version\n"
            "\n"
            "Layers:\n");
    for (int i = 0; i < NLAYERS; i++)
        fprintf(f, "  %-10s %s\n", layer_names[i].name, layer_names[i].what);
    fprintf(f,
            "\n"
            "Examples:\n"
            "  snake-render out/paper_heading_45/log.csv --out out/paper_heading_45\n"
            "  snake-render run/log.csv --out fig --no-frames --snapshot-size 1200x500 --every 5\n"
            "  snake-render run/log.csv --out vid --from 10 --to 30 --fps 25 --layers all,-ptem\n"
            "  snake-render run.lcmlog --out fig --no-frames\n"
            "\n"
            "Exit status: 0 done, 1 a write or rendering failure, 2 bad arguments or input.\n");
}

static int bad_usage(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int bad_usage(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int rc = cli_verror(fmt, ap);
    va_end(ap);
    return rc;
}

static int parse_size(const char *s, int *w, int *h)
{
    char *end;
    long a = strtol(s, &end, 10);
    if (*end != 'x' && *end != 'X')
        return -1;
    long b = strtol(end + 1, &end, 10);
    if (*end || a < 64 || b < 64 || a > 8192 || b > 8192)
        return -1;
    *w = (int)a, *h = (int)b;
    return 0;
}

static int parse_double(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return (end == s || *end || errno || !isfinite(*v)) ? -1 : 0;
}

static int parse_int(const char *s, int lo, int hi, int *v)
{
    char *end;
    long x = strtol(s, &end, 10);
    if (end == s || *end || x < lo || x > hi)
        return -1;
    *v = (int)x;
    return 0;
}

static int parse_layers(const char *s, unsigned *out)
{
    unsigned m = SR_ALL;
    int first = 1;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", s);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ","), first = 0) {
        int neg = tok[0] == '-';
        const char *name = tok + neg;
        unsigned bit = 0;
        if (strcmp(name, "all") == 0)
            bit = SR_ALL;
        else if (strcmp(name, "none") == 0)
            bit = 0, neg = 0, m = 0;
        else {
            for (int i = 0; i < NLAYERS; i++)
                if (strcmp(name, layer_names[i].name) == 0)
                    bit = layer_names[i].bit;
            if (!bit)
                return -1;
        }
        if (first && !neg && strcmp(name, "all") && strcmp(name, "none"))
            m = 0; /* "com,links" means only those */
        if (neg)
            m &= ~bit;
        else
            m |= bit;
    }
    *out = m;
    return 0;
}

/* The temporary files written so far, removed on failure or renamed on success. */
typedef struct {
    char **tmp, **final;
    size_t n, cap;
} pending;

static void pending_add(pending *p, const char *tmp, const char *final)
{
    have_temporaries = 1; /* before the file is made: see on_signal */
    if (p->n == p->cap) {
        p->cap = p->cap ? 2 * p->cap : 64;
        p->tmp = realloc(p->tmp, p->cap * sizeof *p->tmp);
        p->final = realloc(p->final, p->cap * sizeof *p->final);
    }
    p->tmp[p->n] = strdup(tmp);
    p->final[p->n] = strdup(final);
    p->n++;
}

static void pending_discard(pending *p)
{
    for (size_t i = 0; i < p->n; i++) {
        unlink(p->tmp[i]);
        free(p->tmp[i]);
        free(p->final[i]);
    }
    free(p->tmp);
    free(p->final);
    memset(p, 0, sizeof *p);
}

static int pending_commit(pending *p)
{
    int rc = 0;
    for (size_t i = 0; i < p->n; i++)
        if (rc == 0 && rename(p->tmp[i], p->final[i]) != 0) {
            fprintf(stderr, "snake-render: rename %s -> %s: %s\n", p->tmp[i], p->final[i], strerror(errno));
            rc = -1;
        }
    if (rc) {
        pending_discard(p);
        return -1;
    }
    for (size_t i = 0; i < p->n; i++) {
        free(p->tmp[i]);
        free(p->final[i]);
    }
    free(p->tmp);
    free(p->final);
    memset(p, 0, sizeof *p);
    return 0;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int find_in_path(const char *prog)
{
    const char *path = getenv("PATH");
    if (!path)
        return 0;
    char buf[4096];
    for (const char *p = path; *p;) {
        const char *c = strchr(p, ':');
        size_t n = c ? (size_t)(c - p) : strlen(p);
        snprintf(buf, sizeof buf, "%.*s/%s", (int)n, p, prog);
        if (access(buf, X_OK) == 0)
            return 1;
        if (!c)
            break;
        p = c + 1;
    }
    return 0;
}

/* ffmpeg: frames -> H.264 MP4, bit-exact flags so the file does not carry a version stamp. */
static int make_mp4(const char *framedir, const char *tmp, double fps, int quiet)
{
    char pattern[1200], rate[32];
    snprintf(pattern, sizeof pattern, "%.1100s/frame_%%05d.png", framedir);
    snprintf(rate, sizeof rate, "%g", fps);
    pid_t pid = fork();
    if (pid < 0) {
        perror("snake-render: fork");
        return -1;
    }
    if (pid == 0) {
        execlp("ffmpeg", "ffmpeg", "-nostdin", "-y", "-loglevel", quiet ? "error" : "warning", "-framerate", rate,
               "-i", pattern, "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", "ultrafast",
               "-crf", "20", "-pix_fmt", "yuv420p", "-threads", "2", "-movflags", "+faststart", "-map_metadata",
               "-1", "-fflags", "+bitexact", "-flags:v", "+bitexact", "-f", "mp4", tmp, (char *)NULL);
        perror("snake-render: exec ffmpeg");
        _exit(127);
    }
    int st;
    while (waitpid(pid, &st, 0) < 0) {
        if (errno != EINTR)
            return -1;
        if (interrupted)
            kill(pid, SIGTERM); /* and wait for it */
    }
    if (interrupted)
        return -1;
    return WIFEXITED(st) && WEXITSTATUS(st) == 0 ? 0 : -1;
}

/* Snapshot spacing: about one drawing per body length travelled (so that the drawings
 * hardly overlap), 3 to 10 of them, rounded up to 1, 2 or 5 x 10^k seconds. */
static double default_every(const rl_run *r, double t0, double t1)
{
    size_t k0 = rl_run_index_at(r, t0), k1 = rl_run_index_at(r, t1);
    double path = 0;
    for (size_t k = k0 + 1; k <= k1; k++)
        path += hypot(r->com_x[k] - r->com_x[k - 1], r->com_y[k] - r->com_y[k - 1]);
    double body = r->nlinks * r->link_length;
    double n = floor(path / body);
    n = n < 3 ? 3 : n > 10 ? 10 : n;
    double raw = (t1 - t0) / n;
    if (raw <= 0)
        return 1;
    double p = pow(10, floor(log10(raw))), m = raw / p;
    double nice = m <= 1 + 1e-9 ? 1 : m <= 2 + 1e-9 ? 2 : m <= 5 + 1e-9 ? 5 : 10;
    return nice * p;
}

static int is_lcm_log(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    unsigned char b[4];
    size_t n = fread(b, 1, 4, f);
    fclose(f);
    /* lcm-logger's event sync word, big-endian. */
    return n == 4 && b[0] == 0xED && b[1] == 0xA1 && b[2] == 0xDA && b[3] == 0x01;
}

int main(int argc, char **argv)
{
    const char *out = NULL, *summary = NULL, *channel = NULL;
    sr_opts fo = {.width = 1280, .height = 720, .layers = SR_ALL, .samples = 0};
    int snap_w = 1600, snap_h = 0, snap_aa = 4; /* snap_h 0: follow the run's shape */
    double fps = 30, speed = 1, from = NAN, to = NAN, every = 0;
    int do_snap = 1, do_frames = 1, do_mp4 = 1, threads = 1, level = 1, quiet = 0;
    int progress = isatty(2);
    /* From the start: reading a large log is interrupted at once (on_signal). */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sr_set_interrupt(&interrupted);
    png_set_interrupt(&interrupted);

    enum { O_SNAPSIZE = 256, O_FROM, O_TO, O_EVERY, O_VIEW, O_AA, O_FRAMEAA, O_SUMMARY, O_NOSNAP, O_NOFRAMES, O_NOMP4,
           O_THREADS, O_LEVEL, O_PROGRESS, O_NOPROGRESS, O_SPEED, O_CHANNEL };
    static const struct option lo[] = {
        {"out", required_argument, 0, 'o'},       {"size", required_argument, 0, 's'},
        {"snapshot-size", required_argument, 0, O_SNAPSIZE},
        {"fps", required_argument, 0, 'r'},       {"speed", required_argument, 0, O_SPEED},       {"from", required_argument, 0, O_FROM},
        {"to", required_argument, 0, O_TO},       {"every", required_argument, 0, O_EVERY},
        {"layers", required_argument, 0, 'l'},    {"view", required_argument, 0, O_VIEW},
        {"aa", required_argument, 0, O_AA}, {"frame-aa", required_argument, 0, O_FRAMEAA},
              {"summary", required_argument, 0, O_SUMMARY},
        {"channel", required_argument, 0, O_CHANNEL},
        {"no-snapshot", no_argument, 0, O_NOSNAP}, {"no-frames", no_argument, 0, O_NOFRAMES},
        {"no-mp4", no_argument, 0, O_NOMP4},      {"threads", required_argument, 0, O_THREADS},
        {"level", required_argument, 0, O_LEVEL}, {"progress", no_argument, 0, O_PROGRESS},
        {"no-progress", no_argument, 0, O_NOPROGRESS}, CLI_COMMON_OPTIONS,
                   {0, 0, 0, 0}};
    int c;
    cli_init("snake-render");
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:s:r:l:" CLI_SHORT, lo, NULL)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 's':
            if (parse_size(optarg, &fo.width, &fo.height))
                return bad_usage("--size: expected WxH, 64..8192 each, got '%s'", optarg);
            break;
        case O_SNAPSIZE:
            if (parse_size(optarg, &snap_w, &snap_h) == 0)
                break;
            snap_h = 0; /* W alone */
            if (parse_int(optarg, 64, 8192, &snap_w))
                return bad_usage("--snapshot-size: expected W or WxH, 64..8192 each, got '%s'", optarg);
            break;
        case 'r':
            if (parse_double(optarg, &fps) || fps <= 0 || fps > 1000)
                return bad_usage("--fps: expected a rate in (0, 1000], got '%s'", optarg);
            break;
        case O_SPEED:
            if (parse_double(optarg, &speed) || speed <= 0 || speed > 1000)
                return bad_usage("--speed: expected a factor in (0, 1000], got '%s'", optarg);
            break;
        case O_FROM:
            if (parse_double(optarg, &from) || fabs(from) > RL_MAX_TIME)
                return bad_usage("--from: expected a time in s within +-%g, got '%s'", RL_MAX_TIME, optarg);
            break;
        case O_TO:
            if (parse_double(optarg, &to) || fabs(to) > RL_MAX_TIME)
                return bad_usage("--to: expected a time in s within +-%g, got '%s'", RL_MAX_TIME, optarg);
            break;
        case O_EVERY:
            if (parse_double(optarg, &every) || every <= 0 || every > 2 * RL_MAX_TIME)
                return bad_usage("--every: expected a positive time in s, got '%s'", optarg);
            break;
        case 'l':
            if (parse_layers(optarg, &fo.layers))
                return bad_usage("--layers: unknown layer in '%s' (--help lists them)", optarg);
            break;
        case O_VIEW: {
            double *v = fo.view;
            char tail;
            if (sscanf(optarg, "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4 || !(v[2] > v[0]) ||
                !(v[3] > v[1]))
                return bad_usage("--view: expected X0,Y0,X1,Y1 with X1 > X0 and Y1 > Y0, got '%s'", optarg);
            char verr[RL_ERR_LEN];
            if (sr_check_view(v, verr))
                return bad_usage("%s, got '%s'", verr, optarg);
            fo.have_view = 1;
            break;
        }
        case O_AA:
            if (parse_int(optarg, 0, 16, &snap_aa))
                return bad_usage("--aa: expected 0..16 samples, got '%s'", optarg);
            break;
        case O_FRAMEAA:
            if (parse_int(optarg, 0, 16, &fo.samples))
                return bad_usage("--frame-aa: expected 0..16 samples, got '%s'", optarg);
            break;
        case O_SUMMARY: summary = optarg; break;
        case O_CHANNEL: channel = optarg; break;
        case O_NOSNAP: do_snap = 0; break;
        case O_NOFRAMES: do_frames = 0; break;
        case O_NOMP4: do_mp4 = 0; break;
        case O_THREADS:
            if (parse_int(optarg, 0, 8, &threads))
                return bad_usage("--threads: expected 0..8, got '%s'", optarg);
            break;
        case O_LEVEL:
            if (parse_int(optarg, 0, 9, &level))
                return bad_usage("--level: expected 0..9, got '%s'", optarg);
            break;
        case O_PROGRESS: progress = 1; break;
        case O_NOPROGRESS: progress = 0; break;
        case 'q': quiet = 1; break;
        case 'h': usage(stdout); return 0;
        case CLI_OPT_VERSION: return cli_print_version();
        default: return cli_getopt_error(c, argv, lo);
        }
    }
    if (optind != argc - 1)
        return bad_usage("%s", optind >= argc ? "expected one LOG argument" : "expected exactly one LOG argument");
    if (!out)
        return bad_usage("%s", "--out DIR is required");
    if (quiet)
        progress = 0;
    if (strlen(out) > 1000)
        return bad_usage("%s", "--out: path longer than 1000 characters");
    const char *log = argv[optind];
    /* A run's folder stands for its log.csv, or its log.bin when it has no log.csv. */
    char logbuf[1100];
    if (strlen(log) < 1000 && rl_log_in_dir(log, logbuf, sizeof logbuf))
        log = logbuf;

    rl_run run;
    char err[RL_ERR_LEN];
    int lrc = is_lcm_log(log) ? lcmlog_load(&run, log, summary, channel, err) : rl_run_load_csv(&run, log, summary, err);
    if (lrc) {
        fprintf(stderr, "snake-render: %s\n", err);
        return EXIT_USAGE;
    }
    double t0 = isnan(from) ? run.t[0] : from, t1 = isnan(to) ? run.t[run.n - 1] : to;
    if (!(t1 >= t0)) {
        fprintf(stderr, "snake-render: time range [%g, %g] s is empty\n", t0, t1);
        rl_run_free(&run);
        return EXIT_USAGE;
    }
    fo.t0 = t0, fo.t1 = t1;
    /* Bounds that depend on the time range: checked before anything is made. */
    if (do_snap && every > 0 && (t1 - t0) / every + 1 > MAX_DRAWINGS) {
        fprintf(stderr, "snake-render: --every: %g s gives more than %d robot drawings over the %g s drawn (at least %g s)\n",
                every, MAX_DRAWINGS, t1 - t0, (t1 - t0) / (MAX_DRAWINGS - 1));
        rl_run_free(&run);
        return EXIT_USAGE;
    }
    double nframes_d = floor((t1 - t0) * fps / speed + 1e-9) + 1;
    if (do_frames && !(nframes_d <= MAX_FRAMES)) {
        fprintf(stderr,
                "snake-render: %.3g frames (%g s at %g frames/s, --speed %g) exceed the limit of %d: "
                "narrow --from/--to, raise --speed or use --no-frames\n",
                nframes_d, t1 - t0, fps, speed, MAX_FRAMES);
        rl_run_free(&run);
        return EXIT_USAGE;
    }
    if (dirs_make(out)) {
        fprintf(stderr, "snake-render: cannot create folder %s: %s\n", out, strerror(errno));
        rl_run_free(&run);
        return 1;
    }


    pending pend = {0};
    int rc = 0;
    char tmp[4096], fin[4096];
    if (do_snap) {
        if (every <= 0)
            every = default_every(&run, t0, t1);
        int n = (int)floor((t1 - t0) / every + 1e-9) + 1;
        double *times = malloc((size_t)(n + 1) * sizeof *times);
        for (int i = 0; i < n; i++)
            times[i] = t0 + i * every;
        if (t1 - times[n - 1] > 0.25 * every)
            times[n++] = t1; /* the final pose too, unless it nearly repeats the last one */
        sr_opts so = fo;
        so.width = snap_w;
        so.samples = snap_aa;
        so.layers &= ~(unsigned)SR_TIME;
        so.height = snap_h ? snap_h : sr_fit_height(&run, &so, snap_w / 4, snap_w);
        snap_h = so.height;
        sr_scene *sc = sr_create(&run, &so, err);
        if (!sc) {
            fprintf(stderr, "snake-render: %s\n", err);
            free(times);
            rl_run_free(&run);
            return 1;
        }
        uint8_t *img = malloc((size_t)snap_w * (size_t)snap_h * 4);
        if (!img) {
            fprintf(stderr, "snake-render: out of memory for a %dx%d snapshot\n", snap_w, snap_h);
            sr_destroy(sc);
            free(times);
            rl_run_free(&run);
            return 1;
        }
        if (!interrupted)
            sr_draw_snapshot(sc, times, n, every, img);
        sr_destroy(sc);
        snprintf(tmp, sizeof tmp, "%s/.snapshot.png.tmp", out);
        snprintf(fin, sizeof fin, "%s/snapshot.png", out);
        /* The figure is kept small for documents: best compression, adaptive filters. */
        png_params pp = {9, PNG_ALL_FILTERS, 0, 1};
        pending_add(&pend, tmp, fin);
        if (!interrupted && png_write_rgba(tmp, img, snap_w, snap_h, &pp, err)) {
            fprintf(stderr, "snake-render: %s\n", err);
            rc = 1;
        }
        free(img);
        free(times);
    }
    char framedir[1100];
    snprintf(framedir, sizeof framedir, "%.1000s/frames", out);
    long nframes = 0;
    if (rc == 0 && do_frames && !interrupted) {
        nframes = (long)nframes_d;
        if (dirs_make(framedir)) {
            fprintf(stderr, "snake-render: cannot create folder %s: %s\n", framedir, strerror(errno));
            rc = 1;
        }
        sr_scene *sc = rc ? NULL : sr_create(&run, &fo, err);
        if (!sc && rc == 0) {
            fprintf(stderr, "snake-render: %s\n", err);
            rc = 1;
        }
        if (sc) {
            png_params pp = {level, PNG_FILTER_UP, 1, 1};
            encpool *pool = encpool_create(threads, fo.width, fo.height, &pp);
            double start = now_s(), last = 0;
            for (long k = 0; k < nframes && !interrupted; k++) {
                double t = t0 + (double)k * speed / fps;
                uint8_t *buf = encpool_acquire(pool);
                sr_draw_frame(sc, t, buf);
                snprintf(tmp, sizeof tmp, "%s/.frame_%05ld.png.tmp", framedir, k + 1);
                snprintf(fin, sizeof fin, "%s/frame_%05ld.png", framedir, k + 1);
                pending_add(&pend, tmp, fin);
                if (encpool_submit(pool, buf, tmp))
                    break;
                double el = now_s() - start;
                if (progress && (el - last > 0.25 || k + 1 == nframes)) {
                    last = el;
                    fprintf(stderr, "\rsnake-render: frame %ld/%ld  %.0f frames/s  ", k + 1, nframes,
                            (double)(k + 1) / (el > 0 ? el : 1));
                }
            }
            if (progress)
                fprintf(stderr, "\n");
            if (encpool_finish(pool, err)) {
                fprintf(stderr, "snake-render: %s\n", err);
                rc = 1;
            }
            sr_destroy(sc);
            if (!quiet && rc == 0 && !interrupted)
                fprintf(stderr, "snake-render: %ld frames in %.1f s (%.0f frames/s)\n", nframes, now_s() - start,
                        (double)nframes / (now_s() - start));
        }
    }
    if (interrupted) {
        fprintf(stderr, "snake-render: interrupted; no images written\n");
        rc = 1;
    }
    if (rc) {
        pending_discard(&pend);
        rl_run_free(&run);
        return rc;
    }
    if (pending_commit(&pend)) {
        rl_run_free(&run);
        return 1;
    }
    if (do_frames) {
        /* Frames left over from an earlier, longer render would join the video: remove them. */
        for (long k = nframes + 1;; k++) {
            snprintf(fin, sizeof fin, "%s/frame_%05ld.png", framedir, k);
            if (unlink(fin) != 0)
                break;
        }
    }
    if (do_snap && !quiet)
        printf("%s/snapshot.png\n", out);
    if (do_frames && !quiet)
        printf("%s/frame_%%05d.png (%ld frames, %g frames/s, %g run s per video s)\n", framedir, nframes, fps,
               speed);
    if (do_frames && do_mp4) {
        if (!find_in_path("ffmpeg")) {
            if (!quiet)
                fprintf(stderr, "snake-render: ffmpeg not installed; no MP4\n");
        } else {
            snprintf(tmp, sizeof tmp, "%s/.video.mp4.tmp", out);
            snprintf(fin, sizeof fin, "%s/video.mp4", out);
            if (make_mp4(framedir, tmp, fps, quiet) != 0 || rename(tmp, fin) != 0) {
                unlink(tmp);
                fprintf(stderr, "snake-render: %s; no MP4 written\n", interrupted ? "interrupted" : "ffmpeg failed");
                rc = 1;
            } else if (!quiet) {
                printf("%s\n", fin);
            }
        }
    }
    rl_run_free(&run);
    return rc;
}
