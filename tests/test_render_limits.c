/* snake-render at its limits (docs/render.md, "Limits"): options and log values that once
 * crashed it, exhausted memory or made it ignore SIGTERM are refused with one line naming the
 * option or file:line, exit 2 and no image; in-range extremes (a far outlier, a millimetre
 * view) render with bounded memory; SIGTERM ends it promptly at every stage.  Each child runs
 * with an address-space limit and a wall-clock limit, so a regression fails the test instead
 * of the machine. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <png.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "lcmtypes/snake_pose_t.h"
#include "runlog.h"
#include "scene.h"
#include "synth.h"
#include "render_test_util.h"

static int setup(void **state)
{
    (void)state;
    return tmpdir_make("test_render_limits");
}

static int teardown(void **state)
{
    (void)state;
    return tmpdir_remove();
}

/* Address space a child may use: a normal render of these small runs needs a few hundred MB
 * (llvmpipe's threads and code included); the defects grew to many GB.  Not with
 * AddressSanitizer (make SANITIZE=address), which reserves terabytes of shadow space. */
#if defined(__SANITIZE_ADDRESS__)
#define CHILD_AS_BYTES 0L
#else
#define CHILD_AS_BYTES (3L << 30)
#endif
/* Wall-clock limit of one child, s: the renders here take well under 2 s on this machine;
 * the CPU loop of the old --view defect never ended. */
#define CHILD_WALL_S 30.0
/* How soon after SIGTERM the program must have exited, s: one frame or one band of PNG rows
 * at the largest size takes under a second (docs/render.md); the bound leaves room for a
 * loaded machine. */
#define SIGTERM_EXIT_S 5.0

static const char *renderer(void)
{
    const char *p = getenv("SNAKE_RENDER");
    return p ? p : "build/bin/snake-render";
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Waits up to limit s; returns the exit status, 128 + signal when killed by one, or -1 on
 * timeout (the child is then killed). */
static int wait_limited(pid_t pid, double limit)
{
    double t0 = now_s();
    for (;;) {
        int st;
        pid_t w = waitpid(pid, &st, WNOHANG);
        if (w == pid)
            return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        if (now_s() - t0 > limit) {
            kill(pid, SIGKILL);
            waitpid(pid, &st, 0);
            return -1;
        }
        nanosleep(&(struct timespec){0, 5 * 1000 * 1000}, NULL);
    }
}

static int run_limited(const char *const argv[], const char *errfile)
{
    return wait_limited(rt_spawn(argv, errfile, CHILD_AS_BYTES), CHILD_WALL_S);
}

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return strdup("");
    static char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    return strdup(buf);
}

/* The synthetic run of these tests, 2 s at 10 ms, written to tmpdir/name. */
static void make_run(const char *name, double duration, char dir[300])
{
    synth_cfg c;
    synth_defaults(&c);
    c.duration = duration;
    c.dt = 0.01;
    c.speed = 0.2;
    c.amplitude = 0.5;
    c.omega = 2.0;
    c.nav = 1;
    c.obstacle[0] = 1.0, c.obstacle[1] = 0.7, c.obstacle[2] = 0.1;
    c.target_dy = 0.35;
    snprintf(dir, 300, "%s/%s", tmpdir, name);
    mkdir(dir, 0777);
    assert_int_equal(synth_write(&c, dir), 0);
}

/* Replaces field `col` of line `line` (1 = the header) of dir/log.csv with value. */
static void set_field(const char *dir, int line, const char *col, const char *value)
{
    char path[400];
    snprintf(path, sizeof path, "%s/log.csv", dir);
    char *s = NULL;
    size_t n = 0;
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 22];
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    s = buf;
    /* the column's index from the header */
    int ci = -1, k = 0;
    for (char *p = s; *p != '\n'; k++) {
        size_t len = strcspn(p, ",\n");
        if (len == strlen(col) && strncmp(p, col, len) == 0)
            ci = k;
        p += len;
        if (*p == ',')
            p++;
    }
    assert_true(ci >= 0);
    char *p = s;
    for (int l = 1; l < line; l++) {
        p = strchr(p, '\n');
        assert_non_null(p);
        p++;
    }
    for (int c = 0; c < ci; c++)
        p = strchr(p, ',') + 1;
    char *e = p + strcspn(p, ",\n");
    f = fopen(path, "wb");
    fwrite(s, 1, (size_t)(p - s), f);
    fputs(value, f);
    fputs(e, f);
    fclose(f);
}

static int failures;

/* Runs the renderer on dir's log with extra options; expects exit 2, a single line holding
 * `expect`, and no image. */
static void refused(const char *dir, const char *const extra[], const char *expect)
{
    char log[400], out[400], errf[500];
    static int calls;
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(out, sizeof out, "%s/out%d", dir, calls++);
    snprintf(errf, sizeof errf, "%s/err", dir);
    const char *argv[40] = {renderer(), log, "--out", out, "--no-mp4", "-q"};
    int n = 6;
    for (int i = 0; extra[i]; i++)
        argv[n++] = extra[i];
    argv[n] = NULL;
    int st = run_limited(argv, errf);
    char *msg = read_text(errf), *nl = strchr(msg, '\n');
    int outputs = count_outputs(out);
    /* input errors are one line; option errors one line and the pointer to --help */
    int one_line = nl && (nl[1] == 0 || (strncmp(expect, "--", 2) == 0 &&
                                         strcmp(nl + 1, "Try 'snake-render --help'.\n") == 0));
    if (st != 2 || !strstr(msg, expect) || !one_line || outputs) {
        print_error("%s %s: exit %d, %d images, stderr '%.200s'; expected exit 2, no image and '%s'\n", dir,
                    extra[0] ? extra[0] : "", st, outputs, msg, expect);
        failures++;
    }
    free(msg);
}

/* Each case is reported; the test fails at its end if any did. */
static void check_failures(void)
{
    int n = failures;
    failures = 0;
    if (n)
        fail_msg("%d cases failed", n);
}

/* --every 1e-300 made 2e300 drawings (an int overflow: SIGSEGV); tiny and tiny-but-finite
 * view boxes made pixel scales of 1e9 and more (SIGSEGV in OSMesa, memory growing by GB, a
 * loop deaf to SIGTERM). */
static void test_option_limits(void **state)
{
    (void)state;
    char dir[300];
    make_run("opts", 2, dir);
    refused(dir, (const char *const[]){"--every", "1e-300", NULL}, "--every: 1e-300 s gives more than 1000");
    refused(dir, (const char *const[]){"--view", "0,0,1e-6,1e-6", NULL}, "--view: X1 - X0 and Y1 - Y0 must be");
    refused(dir, (const char *const[]){"--view", "0,0,1e-9,1e-9", NULL}, "--view: X1 - X0 and Y1 - Y0 must be");
    refused(dir, (const char *const[]){"--view", "0,0,1e-300,1e-300", NULL}, "--view: X1 - X0 and Y1 - Y0 must be");
    refused(dir, (const char *const[]){"--view", "0,0,1e300,1e300", NULL}, "--view: 1e+300 is beyond");
    refused(dir, (const char *const[]){"--view", "nan,0,1,1", NULL}, "--view:");
    refused(dir, (const char *const[]){"--from", "-1e300", NULL}, "--from:");
    refused(dir, (const char *const[]){"--to", "1e300", NULL}, "--to:");
    /* 1 s at 1000 frames/s and speed 0.001: 1e6 frames, over the 100 000 limit */
    refused(dir, (const char *const[]){"--fps", "1000", "--speed", "0.001", "--to", "1", NULL},
            "exceed the limit of 100000");
    check_failures();
}

/* In-range extremes render: a 1 mm view deep inside a link and inside the obstacle (pixel
 * scales of about 10^6 px/m, everything else far out of the image and clipped), with an
 * --every near the most drawings (953 of 1000). */
static void test_extreme_views_render(void **state)
{
    (void)state;
    char dir[300], log[400], out[400], errf[500], png[600];
    make_run("views", 2, dir);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(errf, sizeof errf, "%s/err", dir);
    /* the obstacle at (1, 0.7) with r = 0.1: a box 6 cm from its centre is all fill */
    snprintf(out, sizeof out, "%s/obstacle", dir);
    const char *a1[] = {renderer(), log, "--out", out, "--view", "0.95,0.65,0.951,0.651", "--snapshot-size", "400x400",
                        "--layers", "obstacles", "--fps", "10", "--no-mp4", "-q", NULL};
    int st = run_limited(a1, errf);
    if (st != 0)
        fail_msg("exit %d: %s", st, read_text(errf));
    /* the first link's centre at t = 0 (tools/render/synth.c: theta_1(0) = 0) */
    rl_run r;
    char err[RL_ERR_LEN];
    assert_int_equal(rl_run_load_csv(&r, log, NULL, err), 0);
    double cx, cy, ang;
    rl_run_link_pose(&r, 0, 0, &cx, &cy, &ang);
    char view[128];
    snprintf(view, sizeof view, "%.6f,%.6f,%.6f,%.6f", cx - 5e-4, cy - 5e-4, cx + 5e-4, cy + 5e-4);
    snprintf(out, sizeof out, "%s/link", dir);
    const char *a2[] = {renderer(), log, "--out", out, "--view", view, "--snapshot-size", "400x400", "--every",
                        "0.0021", "--layers", "links", "--no-frames", "-q", NULL};
    st = run_limited(a2, errf);
    if (st != 0)
        fail_msg("exit %d: %s", st, read_text(errf));
    static const struct {
        const char *sub;
        unsigned rgb;
    } want[] = {{"obstacle", SR_RGB_OBSTACLE}, {"link", SR_RGB_LINK}};
    for (int i = 0; i < 2; i++) {
        snprintf(png, sizeof png, "%s/%s/snapshot.png", dir, want[i].sub);
        png_image pi;
        memset(&pi, 0, sizeof pi);
        pi.version = PNG_IMAGE_VERSION;
        assert_true(png_image_begin_read_from_file(&pi, png));
        pi.format = PNG_FORMAT_RGB;
        uint8_t *buf = malloc(PNG_IMAGE_SIZE(pi));
        assert_true(png_image_finish_read(&pi, NULL, buf, 0, NULL));
        /* the centre of the image is the centre of the view */
        const uint8_t *p = buf + 3 * ((size_t)(pi.height / 2) * pi.width + pi.width / 2);
        unsigned rgb = (unsigned)p[0] << 16 | (unsigned)p[1] << 8 | p[2];
        free(buf);
        if (rgb != want[i].rgb)
            fail_msg("%s: centre pixel %06x, expected %06x", want[i].sub, rgb, want[i].rgb);
    }
    rl_run_free(&r);
}

/* One finite outlier: com_y = -1e15 m once made dashes for 10^17 pixels of path (8.4 GB in
 * 6 s); a time of 1e300 s made a frame count beyond a long (exit 0, no frames).  Both are
 * beyond the limits of a log value now.  An outlier within them (-1e5 m) renders: only the
 * part of the path inside the image makes dashes, and the rest of the figure is right. */
static void test_log_value_limits(void **state)
{
    (void)state;
    char dir[300];
    make_run("outlier", 2, dir);
    set_field(dir, 51, "com_y", "-1e15");
    refused(dir, (const char *const[]){NULL}, "log.csv:51: column 'com_y': -1e+15 is beyond +-1e+06 m");
    make_run("time", 2, dir);
    set_field(dir, 202, "t", "1e300");
    refused(dir, (const char *const[]){NULL}, "log.csv:202: column 't': 1e+300 is beyond +-1e+09 s");
    make_run("theta", 2, dir);
    set_field(dir, 7, "theta3", "1e300");
    refused(dir, (const char *const[]){NULL}, "log.csv:7: column 'theta3': 1e+300 is beyond");
    /* a time within the limit but a range of 1e6 s: the frames' count is refused, the
     * snapshot alone is drawn */
    make_run("long", 2, dir);
    set_field(dir, 202, "t", "1e6");
    refused(dir, (const char *const[]){NULL}, "exceed the limit of 100000");
    check_failures();
    char log[400], out[400], errf[500];
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(out, sizeof out, "%s/snap", dir);
    snprintf(errf, sizeof errf, "%s/err", dir);
    const char *a0[] = {renderer(), log, "--out", out, "--no-frames", "-q", NULL};
    int st0 = run_limited(a0, errf);
    if (st0 != 0)
        fail_msg("exit %d: %s", st0, read_text(errf));
    assert_int_equal(count_outputs(out), 1);

    make_run("far", 2, dir);
    set_field(dir, 51, "com_y", "-1e5");
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    const char *a1[] = {renderer(), log, "--out", out, "--view", "-0.8,-0.5,2.8,1.2", "--snapshot-size", "800x500",
                        "--size", "320x200", "--fps", "10", "--to", "1", "--no-mp4", "-q", NULL};
    int st = run_limited(a1, errf);
    if (st != 0)
        fail_msg("exit %d: %s", st, read_text(errf));
    /* the obstacle's centre keeps its colour in the snapshot */
    rl_run r;
    char err[RL_ERR_LEN];
    assert_int_equal(rl_run_load_csv(&r, log, NULL, err), 0);
    sr_opts o = {.width = 800, .height = 500, .layers = SR_ALL & ~(unsigned)SR_TIME, .t0 = r.t[0],
                 .t1 = r.t[r.n - 1], .have_view = 1, .view = {-0.8, -0.5, 2.8, 1.2}};
    sr_scene *s = sr_create(&r, &o, err);
    assert_non_null(s);
    double col, row;
    sr_world_to_pixel(s, 1.0, 0.7, &col, &row);
    sr_destroy(s);
    rl_run_free(&r);
    char png[600];
    snprintf(png, sizeof png, "%s/snapshot.png", out);
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    assert_true(png_image_begin_read_from_file(&pi, png));
    pi.format = PNG_FORMAT_RGB;
    uint8_t *buf = malloc(PNG_IMAGE_SIZE(pi));
    assert_true(png_image_finish_read(&pi, NULL, buf, 0, NULL));
    const uint8_t *p = buf + 3 * ((size_t)floor(row) * pi.width + (size_t)floor(col));
    assert_int_equal((unsigned)p[0] << 16 | (unsigned)p[1] << 8 | p[2], SR_RGB_OBSTACLE);
    free(buf);
}

/* A header of 100 000 columns took 17 s (a quadratic duplicate check) and failed later; it is
 * refused at once naming the count.  The limit itself (4096) is accepted. */
static void test_wide_header(void **state)
{
    (void)state;
    char dir[300], path[400];
    make_run("wide", 0.1, dir);
    snprintf(path, sizeof path, "%s/log.csv", dir);
    FILE *f = fopen(path, "wb");
    for (int i = 0; i < 100000; i++)
        fprintf(f, "%sc%d", i ? "," : "", i);
    fprintf(f, "\n");
    for (int i = 0; i < 100000; i++)
        fprintf(f, "%s0", i ? "," : "");
    fprintf(f, "\n");
    fclose(f);
    refused(dir, (const char *const[]){NULL}, "log.csv:1: 100000 columns, more than the limit of 4096");
    check_failures();
    /* the run's own columns and padding up to exactly 4096: read */
    rl_table t;
    char err[RL_ERR_LEN];
    f = fopen(path, "wb");
    for (int i = 0; i < RL_MAX_COLS; i++)
        fprintf(f, "%sc%d", i ? "," : "", i);
    fprintf(f, "\n");
    for (int i = 0; i < RL_MAX_COLS; i++)
        fprintf(f, "%s%d", i ? "," : "", i);
    fprintf(f, "\n");
    fclose(f);
    if (rl_table_read(&t, path, err))
        fail_msg("%s", err);
    assert_int_equal(t.ncols, RL_MAX_COLS);
    assert_int_equal((int)t.nrows, 1);
    assert_true(t.v[RL_MAX_COLS - 1] == RL_MAX_COLS - 1);
    rl_table_free(&t);
}

/* Summary values out of range: named with their key. */
static void rewrite_summary(const char *dir, const char *from, const char *to)
{
    char path[400];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *s = read_text(path);
    char *p = strstr(s, from);
    if (!p)
        fail_msg("'%s' not in %s", from, path);
    FILE *f = fopen(path, "wb");
    fwrite(s, 1, (size_t)(p - s), f);
    fputs(to, f);
    fputs(p + strlen(from), f);
    fclose(f);
    free(s);
}

static void test_summary_limits(void **state)
{
    (void)state;
    static const struct {
        const char *from, *to, *expect;
    } cases[] = {
        {"\"link_length\": 0.16", "\"link_length\": 1e-300", "settings.robot.link_length"},
        {"\"link_width\": 0.05", "\"link_width\": 1e300", "settings.robot.link_width"},
        {"\"links\": 6", "\"links\": 100000", "settings.robot.links"},
        {"[[0.2, 0]", "[[1e300, 0]", "nav.waypoints[0][0]: 1e+300 is beyond"},
        {"[[1, 0.7, 0.08]]", "[[1, 0.7, 1e-300]]", "nav.ptem.gaussians[0][2]: sigma must be at least"},
        {"[[1, 0.7, 0.1]]", "[[1, 0.7, -0.1]]", "nav.obstacles_true[0][2]: radius"},
        {"\"proximity\": 0.1", "\"proximity\": 1e300", "nav.proximity"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char dir[300], name[32];
        snprintf(name, sizeof name, "sum%zu", i);
        make_run(name, 2, dir);
        rewrite_summary(dir, cases[i].from, cases[i].to);
        refused(dir, (const char *const[]){NULL}, cases[i].expect);
    }
    check_failures();
}

/* LCM logs: an event header claiming 2 GB of data in a small file (LCM's reader allocates
 * what the header says: a crash under the address-space limit), a pose whose link count is
 * negative (the generated decoder allocates it before checking), and bytes between two
 * events (LCM's reader skips them silently) are refused naming the event. */
static void put32(FILE *f, uint32_t v)
{
    unsigned char b[4] = {(unsigned char)(v >> 24), (unsigned char)(v >> 16), (unsigned char)(v >> 8),
                          (unsigned char)v};
    fwrite(b, 1, 4, f);
}

static void put_event(FILE *f, long num, const char *ch, const uint8_t *data, uint32_t len, uint32_t claimed)
{
    put32(f, 0xEDA1DA01u);
    put32(f, 0), put32(f, (uint32_t)num);
    put32(f, 0), put32(f, (uint32_t)(1000 + num));
    put32(f, (uint32_t)strlen(ch));
    put32(f, claimed);
    fwrite(ch, 1, strlen(ch), f);
    fwrite(data, 1, len, f);
}

static int pose_bytes(double t, uint8_t *buf, int cap)
{
    double links[3][3] = {{0.08, 0, 0}, {0.24, 0, 0}, {0.40, 0, 0}}, *rows[3] = {links[0], links[1], links[2]};
    snake_pose_t m;
    memset(&m, 0, sizeof m);
    m.t = t;
    m.com[0] = 0.24;
    m.n_links = 3;
    m.links = rows;
    return snake_pose_t_encode(buf, 0, cap, &m);
}

static void lcm_refused(const char *name, void (*write)(FILE *f), const char *expect)
{
    char dir[300], log[400], out[400], errf[500];
    snprintf(dir, sizeof dir, "%s/%s", tmpdir, name);
    mkdir(dir, 0777);
    snprintf(log, sizeof log, "%s/run.lcmlog", dir);
    FILE *f = fopen(log, "wb");
    write(f);
    fclose(f);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(errf, sizeof errf, "%s/err", dir);
    const char *argv[] = {renderer(), log, "--out", out, "--no-frames", "-q", NULL};
    int st = run_limited(argv, errf);
    char *msg = read_text(errf);
    int outputs = count_outputs(out);
    if (st != 2 || !strstr(msg, expect) || outputs) {
        print_error("%s: exit %d, %d images, stderr '%.200s'; expected exit 2, no image and '%s'\n", name, st,
                    outputs, msg, expect);
        failures++;
    }
    free(msg);
}

static void write_huge_claim(FILE *f)
{
    uint8_t b[256];
    int n = pose_bytes(0, b, sizeof b);
    put_event(f, 0, "SNAKE_POSE", b, (uint32_t)n, (uint32_t)n);
    put_event(f, 1, "SNAKE_POSE", b, (uint32_t)n, 0x7ffffff0u);
}

static void write_negative_links(FILE *f)
{
    uint8_t b[256];
    int n = pose_bytes(0, b, sizeof b);
    b[64] = 0xff, b[65] = 0xf0; /* n_links = -16 */
    put_event(f, 0, "SNAKE_POSE", b, (uint32_t)n, (uint32_t)n);
}

static void write_gap(FILE *f)
{
    uint8_t b[256];
    int n = pose_bytes(0, b, sizeof b);
    put_event(f, 0, "SNAKE_POSE", b, (uint32_t)n, (uint32_t)n);
    fwrite("garbage", 1, 7, f);
    n = pose_bytes(0.01, b, sizeof b);
    put_event(f, 1, "SNAKE_POSE", b, (uint32_t)n, (uint32_t)n);
}

static void test_lcm_limits(void **state)
{
    (void)state;
    lcm_refused("lcm_claim", write_huge_claim, "event 2: truncated or damaged after byte");
    lcm_refused("lcm_links", write_negative_links, "event 1 (SNAKE_POSE): not a snake.pose_t");
    lcm_refused("lcm_gap", write_gap, "event 2: truncated or damaged after byte");
    check_failures();
}

/* SIGTERM at any stage of a heavy render (8192 x 8192 snapshot with 16 samples, frames of the
 * same size): the program exits with status 1 within SIGTERM_EXIT_S and leaves no image. */
static void test_sigterm_every_stage(void **state)
{
    (void)state;
    char dir[300], log[400], out[400], errf[500];
    make_run("term", 10, dir);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(errf, sizeof errf, "%s/err", dir);
    const char *argv[] = {renderer(), log, "--out", out, "--snapshot-size", "8192x8192", "--aa", "16",
                          "--size", "4096x4096", "--frame-aa", "16", "--to", "1", "--fps", "10", "--no-mp4",
                          "-q", NULL};
    static const double at[] = {0.05, 0.3, 1, 2, 3.5, 5};
    for (size_t i = 0; i < sizeof at / sizeof at[0]; i++) {
        snprintf(out, sizeof out, "%s/out%zu", dir, i);
        pid_t pid = rt_spawn(argv, errf, CHILD_AS_BYTES);
        nanosleep(&(struct timespec){(time_t)at[i], (long)((at[i] - floor(at[i])) * 1e9)}, NULL);
        double t0 = now_s();
        kill(pid, SIGTERM);
        int st = wait_limited(pid, SIGTERM_EXIT_S);
        double dt = now_s() - t0;
        print_message("SIGTERM at %.2f s: exit %d after %.2f s\n", at[i], st, dt);
        if (st == 0)
            continue; /* finished before the signal (a fast machine): nothing to check */
        if (st == 128 + SIGTERM)
            continue; /* before the handler is installed: the default action, at once */
        if (st != 1)
            fail_msg("SIGTERM at %.2f s: exit %d (-1: still running after %.1f s)", at[i], st, SIGTERM_EXIT_S);
        assert_int_equal(count_outputs(out), 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_option_limits),
        cmocka_unit_test(test_extreme_views_render),
        cmocka_unit_test(test_log_value_limits),
        cmocka_unit_test(test_wide_header),
        cmocka_unit_test(test_summary_limits),
        cmocka_unit_test(test_lcm_limits),
        cmocka_unit_test(test_sigterm_every_stage),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
