/* snake-render end to end: synthetic runs with known poses are rendered by the program, the
 * PNGs are decoded with libpng and pixels are checked where the geometry says they must be;
 * rendering is repeated for byte equality; bad logs must give one line naming file:line and
 * leave no image behind. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <png.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "scene.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include "synth.h"
#include "render_test_util.h"

static int setup(void **state)
{
    (void)state;
    return tmpdir_make("test_render");
}

static int teardown(void **state)
{
    (void)state;
    return tmpdir_remove();
}

/* The obstacle's pixel centroid may differ from its mapped centre by rasterisation of the
 * rim (one pixel) and by the estimate's centre cross drawn over one side of it: 1.5 pixels. */
#define CENTROID_TOL_PX 1.5
/* Its area in pixels against pi r^2 s^2: the rim's anti-aliased pixels and the dark outline
 * (1.5 px wide, a different colour) are not counted, so allow 15 %. */
#define AREA_TOL_REL 0.15

static const char *renderer(void)
{
    const char *p = getenv("SNAKE_RENDER");
    return p ? p : "build/bin/snake-render";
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

typedef struct {
    int w, h;
    uint8_t *rgb;
} image;

static int load_png(const char *path, image *im)
{
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&pi, path))
        return -1;
    pi.format = PNG_FORMAT_RGB;
    im->w = (int)pi.width, im->h = (int)pi.height;
    im->rgb = malloc(PNG_IMAGE_SIZE(pi));
    if (!png_image_finish_read(&pi, NULL, im->rgb, 0, NULL)) {
        free(im->rgb);
        return -1;
    }
    return 0;
}

static unsigned pixel(const image *im, double col, double row)
{
    int c = (int)floor(col), r = (int)floor(row);
    if (c < 0 || r < 0 || c >= im->w || r >= im->h)
        return 0xFFFFFFFFu;
    const uint8_t *p = im->rgb + 3 * ((size_t)r * (size_t)im->w + (size_t)c);
    return (unsigned)p[0] << 16 | (unsigned)p[1] << 8 | p[2];
}

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static int same_bytes(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int same = fa && fb;
    while (same) {
        int ca = fgetc(fa), cb = fgetc(fb);
        if (ca != cb)
            same = 0;
        if (ca == EOF || cb == EOF)
            break;
    }
    if (fa)
        fclose(fa);
    if (fb)
        fclose(fb);
    return same;
}

/* The synthetic run of these tests: 10 s, 10 ms period, one obstacle away from the path. */
static void test_cfg(synth_cfg *c)
{
    synth_defaults(c);
    c->duration = 10;
    c->dt = 0.01;
    c->speed = 0.2;
    c->amplitude = 0.5;
    c->omega = 2.0;
    c->obstacle[0] = 1.0, c->obstacle[1] = 0.7, c->obstacle[2] = 0.1;
    c->target_dy = 0.35;
}

#define SNAP_W 800
#define SNAP_H 500
#define VIEW "-0.8,-0.5,2.8,1.2"
static const double view[4] = {-0.8, -0.5, 2.8, 1.2};

static void render_dir(const char *logdir, const char *out, int frames, int *status, char errfile[600])
{
    char log[600], sizearg[32];
    snprintf(log, sizeof log, "%s/log.csv", logdir);
    snprintf(sizearg, sizeof sizearg, "%dx%d", SNAP_W, SNAP_H);
    snprintf(errfile, 600, "%s.err", out);
    const char *argv[] = {renderer(), log, "--out", out, "--snapshot-size", sizearg, "--view", VIEW,
                    "--every", "5", "--size", "320x200", "--fps", "10", "--to", "1", "--no-mp4", "-q",
                    frames ? NULL : "--no-frames", NULL};
    *status = run(argv, errfile);
}

/* Where the test's geometry puts link i at time t (independent of the renderer's code). */
static void link_centre(const synth_cfg *c, int i, double t, double *x, double *y)
{
    double px, py;
    synth_tail(c, t, &px, &py);
    for (int j = 0; j < i; j++) {
        px += c->link_length * cos(synth_theta(c, j, t));
        py += c->link_length * sin(synth_theta(c, j, t));
    }
    *x = px + 0.5 * c->link_length * cos(synth_theta(c, i, t));
    *y = py + 0.5 * c->link_length * sin(synth_theta(c, i, t));
}

/* The renderer's mapping for the snapshot's options. */
static sr_scene *snapshot_mapping(const synth_cfg *c, const char *dir, rl_run *r)
{
    char log[600], err[RL_ERR_LEN];
    snprintf(log, sizeof log, "%s/log.csv", dir);
    assert_int_equal(rl_run_load_csv(r, log, NULL, err), 0);
    (void)c;
    sr_opts o = {.width = SNAP_W, .height = SNAP_H, .layers = SR_ALL & ~(unsigned)SR_TIME, .t0 = r->t[0],
                 .t1 = r->t[r->n - 1], .have_view = 1, .samples = 0};
    memcpy(o.view, view, sizeof view);
    sr_scene *s = sr_create(r, &o, err);
    assert_non_null(s);
    return s;
}

static void test_snapshot_pixels(void **state)
{
    (void)state;
    synth_cfg c;
    test_cfg(&c);
    char dir[300], out[400], errf[600];
    snprintf(dir, sizeof dir, "%s/run", tmpdir);
    mkdir(dir, 0777);
    assert_int_equal(synth_write(&c, dir), 0);
    snprintf(out, sizeof out, "%s/out1", tmpdir);
    int st;
    render_dir(dir, out, 1, &st, errf);
    if (st != 0)
        fail_msg("snake-render failed (%d): %s", st, read_text(errf));

    char png[700];
    snprintf(png, sizeof png, "%s/snapshot.png", out);
    image im = {0};
    assert_int_equal(load_png(png, &im), 0);
    assert_int_equal(im.w, SNAP_W);
    assert_int_equal(im.h, SNAP_H);

    rl_run r;
    sr_scene *s = snapshot_mapping(&c, dir, &r);
    double col, row;

    /* The obstacle: its centre pixel, and the centroid and area of its fill colour. */
    sr_world_to_pixel(s, c.obstacle[0], c.obstacle[1], &col, &row);
    assert_int_equal(pixel(&im, col, row), SR_RGB_OBSTACLE);
    double c0, r0, c1, r1;
    sr_world_to_pixel(s, 0, 0, &c0, &r0);
    sr_world_to_pixel(s, 1, 0, &c1, &r1);
    double px_per_m = c1 - c0, rpx = c.obstacle[2] * px_per_m;
    /* Fill-coloured pixels within two radii (the legend's swatch is elsewhere). */
    double sc = 0, sr2 = 0, n = 0;
    for (int y = (int)(row - 2 * rpx); y <= (int)(row + 2 * rpx); y++)
        for (int x = (int)(col - 2 * rpx); x <= (int)(col + 2 * rpx); x++)
            if (pixel(&im, x, y) == SR_RGB_OBSTACLE)
                sc += x + 0.5, sr2 += y + 0.5, n++;
    assert_true(n > 0);
    print_message("obstacle centre (%.1f, %.1f) px, fill centroid (%.1f, %.1f), area %.0f px\n", col, row, sc / n,
                  sr2 / n, n);
    assert_true(fabs(sc / n - col) < CENTROID_TOL_PX);
    assert_true(fabs(sr2 / n - row) < CENTROID_TOL_PX);
    double area = M_PI * rpx * rpx;
    assert_true(fabs(n - area) < AREA_TOL_REL * area);

    /* The background: a corner of the image and a point of the plot away from everything
     * and off the grid lines (grid steps are 1, 2 or 5 x 10^k m). */
    assert_int_equal(pixel(&im, 1, 1), SR_RGB_BACKGROUND);
    sr_world_to_pixel(s, -0.63, -0.37, &col, &row);
    assert_int_equal(pixel(&im, col, row), SR_RGB_BACKGROUND);

    /* Links at t = 0 (a snapshot instant away from the waypoints' circles): the link farthest
     * from the centre-of-mass line (so the dashed path drawn over the links cannot hide it),
     * and the head. */
    int best = 0;
    double bestd = -1;
    for (int i = 0; i < c.nlinks - 1; i++) {
        double x, y;
        link_centre(&c, i, 0.0, &x, &y);
        if (fabs(y - c.y0) > bestd)
            bestd = fabs(y - c.y0), best = i;
    }
    assert_true(bestd * px_per_m > 6);
    double x, y;
    link_centre(&c, best, 0.0, &x, &y);
    sr_world_to_pixel(s, x, y, &col, &row);
    assert_int_equal(pixel(&im, col, row), SR_RGB_LINK);
    link_centre(&c, c.nlinks - 1, 0.0, &x, &y);
    sr_world_to_pixel(s, x, y, &col, &row);
    assert_int_equal(pixel(&im, col, row), SR_RGB_HEAD);
    /* A waypoint marker sits at each waypoint: the synthetic run puts the first at (1, 0). */
    sr_world_to_pixel(s, r.waypoints[0][0], r.waypoints[0][1], &col, &row);
    assert_int_equal(pixel(&im, col, row), SR_RGB_WAYPOINT);
    sr_destroy(s);
    rl_run_free(&r);
    free(im.rgb);

    /* Frames: 1 s at 10 frames/s gives 11 frames of the stated size; in frame 6 (t = 0.5 s)
     * the head link is where the geometry puts it. */
    for (int k = 1; k <= 11; k++) {
        snprintf(png, sizeof png, "%s/frames/frame_%05d.png", out, k);
        assert_int_equal(load_png(png, &im), 0);
        assert_int_equal(im.w, 320);
        assert_int_equal(im.h, 200);
        if (k == 6) {
            char log[600], err[RL_ERR_LEN];
            snprintf(log, sizeof log, "%s/log.csv", dir);
            assert_int_equal(rl_run_load_csv(&r, log, NULL, err), 0);
            sr_opts o = {.width = 320, .height = 200, .layers = SR_ALL, .t0 = r.t[0], .t1 = 1.0, .have_view = 1};
            memcpy(o.view, view, sizeof view);
            s = sr_create(&r, &o, err);
            assert_non_null(s);
            link_centre(&c, c.nlinks - 1, 0.5, &x, &y);
            sr_world_to_pixel(s, x, y, &col, &row);
            assert_int_equal(pixel(&im, col, row), SR_RGB_HEAD);
            sr_destroy(s);
            rl_run_free(&r);
        }
        free(im.rgb);
    }
    snprintf(png, sizeof png, "%s/frames/frame_%05d.png", out, 12);
    assert_int_equal(file_size(png), -1);
}

static void test_same_bytes_twice(void **state)
{
    (void)state;
    synth_cfg c;
    test_cfg(&c);
    char dir[300], a[300], b[300], errf[600], fa[700], fb[700];
    snprintf(dir, sizeof dir, "%s/run2", tmpdir);
    mkdir(dir, 0777);
    assert_int_equal(synth_write(&c, dir), 0);
    snprintf(a, sizeof a, "%s/a", tmpdir);
    snprintf(b, sizeof b, "%s/b", tmpdir);
    int st;
    render_dir(dir, a, 1, &st, errf);
    assert_int_equal(st, 0);
    render_dir(dir, b, 1, &st, errf);
    assert_int_equal(st, 0);
    snprintf(fa, sizeof fa, "%s/snapshot.png", a);
    snprintf(fb, sizeof fb, "%s/snapshot.png", b);
    assert_true(file_size(fa) > 1000);
    assert_true(same_bytes(fa, fb));
    for (int k = 1; k <= 11; k += 5) {
        snprintf(fa, sizeof fa, "%s/frames/frame_%05d.png", a, k);
        snprintf(fb, sizeof fb, "%s/frames/frame_%05d.png", b, k);
        assert_true(file_size(fa) > 100);
        assert_true(same_bytes(fa, fb));
    }
    /* And a different run gives different bytes, so the comparison can fail. */
    c.obstacle[0] += 0.2;
    assert_int_equal(synth_write(&c, dir), 0);
    render_dir(dir, b, 0, &st, errf);
    assert_int_equal(st, 0);
    snprintf(fa, sizeof fa, "%s/snapshot.png", a);
    snprintf(fb, sizeof fb, "%s/snapshot.png", b);
    assert_false(same_bytes(fa, fb));
}

/* Writes a good run into dir, then lets edit() damage log.csv or summary.json. */
static void bad_case(const char *name, void (*edit)(const char *dir), const char *expect)
{
    synth_cfg c;
    test_cfg(&c);
    c.duration = 0.1;
    char dir[300], out[400], errf[600];
    snprintf(dir, sizeof dir, "%s/bad_%s", tmpdir, name);
    mkdir(dir, 0777);
    assert_int_equal(synth_write(&c, dir), 0);
    edit(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    int st;
    render_dir(dir, out, 1, &st, errf);
    char *msg = read_text(errf);
    if (st != 2 || !strstr(msg, expect))
        fail_msg("%s: exit %d, stderr '%s', expected exit 2 and '%s'", name, st, msg, expect);
    /* One line. */
    char *nl = strchr(msg, '\n');
    assert_non_null(nl);
    assert_int_equal(nl[1], 0);
    free(msg);
    assert_int_equal(count_outputs(out), 0);
}

static void rewrite(const char *dir, const char *file, long cut, const char *from, const char *to)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    FILE *f = fopen(path, "rb");
    static char buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    if (cut >= 0)
        buf[cut] = 0;
    f = fopen(path, "wb");
    if (from) {
        char *p = strstr(buf, from);
        assert_non_null(p);
        fwrite(buf, 1, (size_t)(p - buf), f);
        fputs(to, f);
        fputs(p + strlen(from), f);
    } else {
        fputs(buf, f);
    }
    fclose(f);
}

/* Cut in the middle of line 6 (the header is line 1). */
static void cut_line6(const char *dir)
{
    char path[600];
    snprintf(path, sizeof path, "%s/log.csv", dir);
    FILE *f = fopen(path, "rb");
    int line = 1;
    long pos = 0;
    for (int ch; (ch = fgetc(f)) != EOF; pos++)
        if (ch == '\n' && ++line == 6)
            break;
    fclose(f);
    rewrite(dir, "log.csv", pos + 20, NULL, NULL);
}

static void cut_fields(const char *dir)
{
    /* Line 4 loses its last fields but keeps its newline. */
    char path[600];
    snprintf(path, sizeof path, "%s/log.csv", dir);
    FILE *f = fopen(path, "rb");
    static char buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    char *p = buf;
    for (int i = 0; i < 3; i++)
        p = strchr(p, '\n') + 1;
    char *eol = strchr(p, '\n');
    char *mid = p + (eol - p) / 2;
    f = fopen(path, "wb");
    fwrite(buf, 1, (size_t)(mid - buf), f);
    fputs(eol, f);
    fclose(f);
}

static void bad_number(const char *dir) { rewrite(dir, "log.csv", -1, "\n0.03,", "\n0.03,abc"); }
static void no_theta(const char *dir) { rewrite(dir, "log.csv", -1, ",theta1,", ",theta_one,"); }
static void bad_json(const char *dir) { rewrite(dir, "summary.json", -1, "\"proximity\": 0.1", "\"proximity\": 0.1,,"); }
static void bad_link_length(const char *dir) { rewrite(dir, "summary.json", -1, "\"link_length\": 0.16", "\"link_length\": \"long\""); }
/* Line 7 (t = 0.05 s) gets x = nan. */
static void nan_pose(const char *dir)
{
    char path[600];
    snprintf(path, sizeof path, "%s/log.csv", dir);
    FILE *f = fopen(path, "rb");
    static char buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    char *p = strstr(buf, "\n0.05,") + 6, *comma = strchr(p, ',');
    f = fopen(path, "wb");
    fwrite(buf, 1, (size_t)(p - buf), f);
    fputs("nan", f);
    fputs(comma, f);
    fclose(f);
}

static void history_back(const char *dir);
static void history_sigma(const char *dir);

static void test_bad_logs(void **state)
{
    (void)state;
    bad_case("truncated", cut_line6, "log.csv:6: last line has no newline");
    bad_case("fields", cut_fields, "log.csv:4:");
    bad_case("number", bad_number, "log.csv:5: column 'x': not a number");
    bad_case("column", no_theta, "log.csv:1: no column 'theta1'");
    bad_case("json", bad_json, "summary.json:");
    bad_case("length", bad_link_length, "summary.json: settings.robot.link_length");
    bad_case("history_back", history_back, "summary.json: nav.map_history[1][0]: time goes back");
    bad_case("history_sigma", history_sigma, "summary.json: nav.map_history[0][1][0]: radius");
    bad_case("nan", nan_pose, "log.csv:7: column 'x': not finite");
}

/* The log cut at every byte: the reader accepts it only when the cut falls at the end of a
 * line after at least one data row, and otherwise names the line the cut is in. */
static void test_truncation_everywhere(void **state)
{
    (void)state;
    synth_cfg c;
    test_cfg(&c);
    c.duration = 0.01; /* 2 rows */
    char dir[300], log[400], cut[400];
    snprintf(dir, sizeof dir, "%s/cut", tmpdir);
    mkdir(dir, 0777);
    assert_int_equal(synth_write(&c, dir), 0);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(cut, sizeof cut, "%s/log.csv", dir);
    FILE *f = fopen(log, "rb");
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    assert_true(n > 0 && n < sizeof buf);
    int accepted = 0;
    for (size_t len = 0; len < n; len++) {
        f = fopen(cut, "wb");
        fwrite(buf, 1, len, f);
        fclose(f);
        int line = 1, lines_done = 0;
        for (size_t i = 0; i < len; i++)
            if (buf[i] == '\n')
                line++, lines_done++;
        int at_eol = len > 0 && buf[len - 1] == '\n';
        rl_run r;
        char err[RL_ERR_LEN];
        int rc = rl_run_load_csv(&r, cut, NULL, err);
        if (at_eol && lines_done >= 2) {
            if (rc != 0)
                fail_msg("cut at %zu (end of line %d) refused: %s", len, lines_done, err);
            assert_int_equal((int)r.n, lines_done - 1);
            rl_run_free(&r);
            accepted++;
            continue;
        }
        if (rc == 0)
            fail_msg("cut at %zu accepted", len);
        /* The line named: the one the cut is in (an empty file or a header alone: line 1, 2). */
        char want[450];
        snprintf(want, sizeof want, "%s:%d:", cut, line);
        if (!strstr(err, want))
            fail_msg("cut at %zu: '%s' lacks '%s'", len, err, want);
    }
    assert_int_equal(accepted, 1); /* after row 1; the full file (2 rows) is len == n */
    f = fopen(cut, "wb");
    fwrite(buf, 1, n, f);
    fclose(f);
}

/* A failure while writing (the frames folder cannot be made) removes the snapshot too. */
static void test_write_failure_leaves_nothing(void **state)
{
    (void)state;
    synth_cfg c;
    test_cfg(&c);
    c.duration = 0.5;
    char dir[300], out[400], errf[600], blocker[600];
    snprintf(dir, sizeof dir, "%s/wf", tmpdir);
    mkdir(dir, 0777);
    assert_int_equal(synth_write(&c, dir), 0);
    snprintf(out, sizeof out, "%s/out", dir);
    mkdir(out, 0777);
    snprintf(blocker, sizeof blocker, "%s/frames", out);
    FILE *f = fopen(blocker, "w");
    fclose(f);
    int st;
    render_dir(dir, out, 1, &st, errf);
    assert_int_equal(st, 1);
    assert_int_equal(count_outputs(out), 0);
}

/* SIGINT while frames are being written: exit 1, the temporaries removed, no image. */
static void test_interrupt_leaves_nothing(void **state)
{
    (void)state;
    synth_cfg c;
    test_cfg(&c);
    c.duration = 60; /* 1801 frames: several seconds of work */
    char dir[300], out[400], log[600], frames[600];
    snprintf(dir, sizeof dir, "%s/sig", tmpdir);
    mkdir(dir, 0777);
    assert_int_equal(synth_write(&c, dir), 0);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(frames, sizeof frames, "%s/frames", out);
    pid_t pid = fork();
    if (pid == 0) {
        FILE *e = freopen("/dev/null", "w", stderr);
        (void)e;
        execl(renderer(), renderer(), log, "--out", out, "--no-mp4", "-q", (char *)NULL);
        _exit(127);
    }
    /* Wait for the first temporary frame (the handler is installed before any is written). */
    int seen = 0;
    for (int i = 0; i < 2000 && !seen; i++) {
        DIR *d = opendir(frames);
        if (d) {
            for (struct dirent *e; (e = readdir(d));)
                seen |= strstr(e->d_name, ".tmp") != NULL;
            closedir(d);
        }
        if (!seen)
            nanosleep(&(struct timespec){0, 5 * 1000 * 1000}, NULL);
    }
    assert_true(seen);
    kill(pid, SIGINT);
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 1);
    assert_int_equal(count_outputs(out), 0);
}

static void test_usage(void **state)
{
    (void)state;
    char errf[600];
    snprintf(errf, sizeof errf, "%s/usage.err", tmpdir);
    const char *a1[] = {renderer(), "--help", NULL};
    assert_int_equal(run(a1, errf), 0);
    const char *a2[] = {renderer(), "x.csv", "--out", "o", "--size", "12", NULL};
    assert_int_equal(run(a2, errf), 2);
    char *m = read_text(errf);
    /* one line naming the flag and the value, then the pointer to --help */
    assert_non_null(strstr(m, "snake-render: --size"));
    assert_non_null(strstr(m, "'12'"));
    assert_null(strstr(m, "Usage:"));
    char *nl = strchr(m, '\n');
    assert_non_null(nl);
    assert_string_equal(nl + 1, "Try 'snake-render --help'.\n");
    free(m);
    const char *a3[] = {renderer(), "x.csv", NULL};
    assert_int_equal(run(a3, errf), 2);
    const char *a4[] = {renderer(), "x.csv", "--out", "o", "--layers", "links,bogus", NULL};
    assert_int_equal(run(a4, errf), 2);
    const char *a5[] = {renderer(), "/nonexistent/log.csv", "--out", "o", NULL};
    assert_int_equal(run(a5, errf), 2);
    m = read_text(errf);
    assert_non_null(strstr(m, "/nonexistent/log.csv"));
    free(m);
}

/* --speed: run seconds per video second set the frame count; a shorter render into the same
 * folder removes the frames left over from the longer one; --progress reports on stderr. */
static void test_speed_and_stale_frames(void **state)
{
    (void)state;
    synth_cfg c;
    test_cfg(&c);
    c.duration = 2;
    char dir[300], out[400], errf[600] = "", log[600], png[700];
    snprintf(dir, sizeof dir, "%s/speed", tmpdir);
    mkdir(dir, 0777);
    assert_int_equal(synth_write(&c, dir), 0);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(errf, sizeof errf, "%s/err", dir);
    const char *a1[] = {renderer(), log, "--out", out, "--size", "160x100", "--fps", "10", "--to", "1",
                        "--no-snapshot", "--no-mp4", "-q", NULL};
    assert_int_equal(run(a1, errf), 0);
    snprintf(png, sizeof png, "%s/frames/frame_%05d.png", out, 11);
    assert_true(file_size(png) > 0);
    /* 1 s at 10 frames/s and 2 run s per video s: t = 0, 0.2, ..., 1.0, six frames. */
    const char *a2[] = {renderer(), log, "--out", out, "--size", "160x100", "--fps", "10", "--to", "1",
                        "--speed", "2", "--no-snapshot", "--no-mp4", "--progress", NULL};
    assert_int_equal(run(a2, errf), 0);
    snprintf(png, sizeof png, "%s/frames/frame_%05d.png", out, 6);
    assert_true(file_size(png) > 0);
    for (int k = 7; k <= 11; k++) {
        snprintf(png, sizeof png, "%s/frames/frame_%05d.png", out, k);
        assert_int_equal(file_size(png), -1);
    }
    char *m = read_text(errf);
    assert_non_null(strstr(m, "frame 6/6"));
    free(m);
}

/* Layers: without the obstacle layer its centre shows the heat map or the background. */
static void test_layers(void **state)
{
    (void)state;
    synth_cfg c;
    test_cfg(&c);
    c.duration = 1;
    char dir[300], out[400], errf[600] = "", log[600], png[700];
    snprintf(dir, sizeof dir, "%s/layers", tmpdir);
    mkdir(dir, 0777);
    assert_int_equal(synth_write(&c, dir), 0);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    const char *argv[] = {renderer(), log, "--out", out, "--snapshot-size", "800x500", "--view", VIEW,
                    "--layers", "all,-obstacles,-ptem,-estimates", "--no-frames", "-q", NULL};
    assert_int_equal(run(argv, errf), 0);
    snprintf(png, sizeof png, "%s/snapshot.png", out);
    image im = {0};
    assert_int_equal(load_png(png, &im), 0);
    rl_run r;
    sr_scene *s = snapshot_mapping(&c, dir, &r);
    double col, row;
    sr_world_to_pixel(s, c.obstacle[0], c.obstacle[1], &col, &row);
    unsigned p = pixel(&im, col, row);
    assert_true(p == SR_RGB_BACKGROUND || p == SR_RGB_GRID);
    sr_destroy(s);
    rl_run_free(&r);
    free(im.rgb);
}


/* The map as it grew (summary.json nav.map_history): one obstacle first known at t = 0.5 s,
 * away from the true obstacle and the final estimate the synthetic summary also gives. */
#define HIST_X 1.8
#define HIST_Y (-0.25)
#define HIST_R 0.08
#define HIST_SIGMA 0.1
#define HIST_T 0.5
#define HIST_W 640
#define HIST_H 400
/* The heat map's colour at a point against the ramp of docs/render.md: the texture has about
 * one texel per two pixels and is filtered linearly, and its peak is the largest texel, not
 * the Gaussian's exact peak; 12 levels a channel covers both at this size and distance. */
#define HEAT_TOL 12
/* A ring is looked for this far around the point where the geometry puts it, px: the line is
 * 1.4 px wide at 400 rows and its rasterisation rounds to whole pixels. */
#define RING_SEARCH_PX 2

static void add_history(const char *dir)
{
    char h[200];
    snprintf(h, sizeof h, "\"transitions\": [], \"map_history\": [[%g, [[%g, %g, %g, %g]]]]}", HIST_T, HIST_X,
             HIST_Y, HIST_R, HIST_SIGMA);
    rewrite(dir, "summary.json", -1, "\"transitions\": []}", h);
}

/* The heat map's colour where f / f_peak = v: the ramp (docs/render.md) over white. */
static unsigned heat_rgb(double v)
{
    double a = lround(200 * sqrt(v)) / 255.0;
    double ch[3] = {lround(255 - 25 * v), lround(230 - 190 * v), lround(80 - 60 * v)};
    unsigned rgb = 0;
    for (int k = 0; k < 3; k++)
        rgb = rgb << 8 | (unsigned)lround(a * ch[k] + (1 - a) * 255);
    return rgb;
}

static int near_rgb(unsigned p, unsigned q, int tol)
{
    for (int k = 0; k < 3; k++)
        if (abs((int)(p >> (8 * k) & 255) - (int)(q >> (8 * k) & 255)) > tol)
            return 0;
    return 1;
}

/* Whether a pixel within RING_SEARCH_PX of (col, row) has colour rgb. */
static int colour_near(const image *im, double col, double row, unsigned rgb)
{
    for (int dy = -RING_SEARCH_PX; dy <= RING_SEARCH_PX; dy++)
        for (int dx = -RING_SEARCH_PX; dx <= RING_SEARCH_PX; dx++)
            if (pixel(im, col + dx, row + dy) == rgb)
                return 1;
    return 0;
}

/* Renders dir's run to out: 1 s of frames at 10 frames/s (frame k at t = (k - 1) / 10 s). */
static void render_history(const char *dir, const char *out)
{
    char log[600], errf[700], size[32];
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(errf, sizeof errf, "%s.err", out);
    snprintf(size, sizeof size, "%dx%d", HIST_W, HIST_H);
    const char *argv[] = {renderer(), log, "--out", out, "--size", size, "--snapshot-size", size, "--view", VIEW,
                          "--fps", "10", "--to", "1", "--no-mp4", "-q", NULL};
    int st = run(argv, errf);
    if (st != 0)
        fail_msg("snake-render failed (%d): %s", st, read_text(errf));
}

static void test_map_history(void **state)
{
    (void)state;
    synth_cfg c;
    test_cfg(&c);
    c.duration = 2;
    char dir[300], plain[300], out[400], out_plain[400], png[700], log[600], err[RL_ERR_LEN];
    snprintf(dir, sizeof dir, "%s/hist", tmpdir);
    snprintf(plain, sizeof plain, "%s/hist_plain", tmpdir);
    mkdir(dir, 0777);
    mkdir(plain, 0777);
    assert_int_equal(synth_write(&c, dir), 0);
    assert_int_equal(synth_write(&c, plain), 0);
    add_history(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(out_plain, sizeof out_plain, "%s/out", plain);
    render_history(dir, out);
    render_history(plain, out_plain);

    /* the mapping of the frames (same view and size) */
    snprintf(log, sizeof log, "%s/log.csv", dir);
    rl_run r;
    assert_int_equal(rl_run_load_csv(&r, log, NULL, err), 0);
    assert_int_equal(r.nmaps, 1);
    sr_opts o = {.width = HIST_W, .height = HIST_H, .layers = SR_ALL, .t0 = r.t[0], .t1 = 1.0, .have_view = 1};
    memcpy(o.view, view, sizeof view);
    sr_scene *s = sr_create(&r, &o, err);
    assert_non_null(s);
    /* a point inside the history's obstacle, off its centre cross and off the grid lines */
    const double hx = HIST_X + 0.04, hy = HIST_Y + 0.03;
    double v = exp(-(0.04 * 0.04 + 0.03 * 0.03) / (2 * HIST_SIGMA * HIST_SIGMA));
    double hcol, hrow, rcol, rrow, fcol, frow;
    sr_world_to_pixel(s, hx, hy, &hcol, &hrow);
    sr_world_to_pixel(s, HIST_X - HIST_R, HIST_Y, &rcol, &rrow);
    /* the final estimate's ring, leftmost point (synth.c: 5 cm right, 3 cm below, 1.8 r) */
    sr_world_to_pixel(s, c.obstacle[0] + 0.05 - 1.8 * c.obstacle[2], c.obstacle[1] - 0.03, &fcol, &frow);
    sr_destroy(s);
    rl_run_free(&r);

    image im = {0};
    /* frame 4, t = 0.3 s, before the detection: background where the obstacle will be, no
     * ring there, and not the final map either */
    snprintf(png, sizeof png, "%s/frames/frame_%05d.png", out, 4);
    assert_int_equal(load_png(png, &im), 0);
    print_message("before: %06x at the obstacle\n", pixel(&im, hcol, hrow));
    assert_int_equal(pixel(&im, hcol, hrow), SR_RGB_BACKGROUND);
    assert_false(colour_near(&im, rcol, rrow, SR_RGB_ESTIMATE));
    assert_false(colour_near(&im, fcol, frow, SR_RGB_ESTIMATE));
    free(im.rgb);
    /* frame 8, t = 0.7 s, after it: the heat map's colour and the estimate's ring */
    snprintf(png, sizeof png, "%s/frames/frame_%05d.png", out, 8);
    assert_int_equal(load_png(png, &im), 0);
    unsigned p = pixel(&im, hcol, hrow);
    print_message("after: %06x at the obstacle, ramp %06x (f/f_peak %.3f)\n", p, heat_rgb(v), v);
    assert_true(near_rgb(p, heat_rgb(v), HEAT_TOL));
    assert_true(colour_near(&im, rcol, rrow, SR_RGB_ESTIMATE));
    assert_false(colour_near(&im, fcol, frow, SR_RGB_ESTIMATE));
    free(im.rgb);
    /* the snapshot to t = 1 s: the map as of its end */
    snprintf(png, sizeof png, "%s/snapshot.png", out);
    assert_int_equal(load_png(png, &im), 0);
    assert_true(colour_near(&im, rcol, rrow, SR_RGB_ESTIMATE));
    free(im.rgb);
    /* without a history (older summaries) the final map is drawn from the first frame */
    snprintf(png, sizeof png, "%s/frames/frame_%05d.png", out_plain, 4);
    assert_int_equal(load_png(png, &im), 0);
    assert_true(colour_near(&im, fcol, frow, SR_RGB_ESTIMATE));
    assert_int_equal(pixel(&im, hcol, hrow), SR_RGB_BACKGROUND);
    free(im.rgb);
    /* frames with a history render to the same bytes twice */
    char again[400], fa[700];
    snprintf(again, sizeof again, "%s/again", dir);
    render_history(dir, again);
    for (int k = 1; k <= 11; k++) {
        snprintf(png, sizeof png, "%s/frames/frame_%05d.png", out, k);
        snprintf(fa, sizeof fa, "%s/frames/frame_%05d.png", again, k);
        assert_true(same_bytes(png, fa));
    }
}

/* A history whose time goes back is named with its key. */
static void history_back(const char *dir)
{
    rewrite(dir, "summary.json", -1, "\"transitions\": []}",
            "\"transitions\": [], \"map_history\": [[0.5, []], [0.25, [[1, 1, 0.1, 0.1]]]]}");
}
static void history_sigma(const char *dir)
{
    rewrite(dir, "summary.json", -1, "\"transitions\": []}",
            "\"transitions\": [], \"map_history\": [[0.5, [[1, 1, 0.1, 0]]]]}");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_snapshot_pixels),
        cmocka_unit_test(test_same_bytes_twice),
        cmocka_unit_test(test_bad_logs),
        cmocka_unit_test(test_truncation_everywhere),
        cmocka_unit_test(test_write_failure_leaves_nothing),
        cmocka_unit_test(test_interrupt_leaves_nothing),
        cmocka_unit_test(test_usage),
        cmocka_unit_test(test_layers),
        cmocka_unit_test(test_map_history),
        cmocka_unit_test(test_speed_and_stale_frames),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
