/* snake-plot end to end: the PNG files exist, decode, and have the stated sizes; navigation
 * runs get the extra figure; a bad log gives one line with file:line and no plots; a
 * real-time log whose controller columns are NaN gets the plots it has data for and one line
 * per skipped series; the joints' legend is outside the panels, off the curves. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "synth.h"
#include "render_test_util.h"

static int setup(void **state)
{
    (void)state;
    return tmpdir_make("test_plot");
}

static int teardown(void **state)
{
    (void)state;
    return tmpdir_remove();
}

static int run_plot(const char *log, const char *out, const char *size, const char *errfile)
{
    pid_t pid = fork();
    if (pid == 0) {
        FILE *e = freopen(errfile, "w", stderr);
        FILE *o = freopen("/dev/null", "w", stdout);
        (void)e;
        (void)o;
        const char *p = getenv("SNAKE_PLOT");
        char *args[] = {strdup(p ? p : "build/bin/snake-plot"), strdup(log), strdup("--out"), strdup(out),
                        strdup("--size"), strdup(size), NULL};
        execv(args[0], args);
        _exit(127);
    }
    int st;
    if (waitpid(pid, &st, 0) < 0)
        return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Decodes a PNG fully; returns 0 and its size, or -1. */
static int png_size(const char *path, int *w, int *h)
{
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&pi, path))
        return -1;
    pi.format = PNG_FORMAT_RGB;
    void *buf = malloc(PNG_IMAGE_SIZE(pi));
    int ok = png_image_finish_read(&pi, NULL, buf, 0, NULL);
    free(buf);
    *w = (int)pi.width, *h = (int)pi.height;
    return ok ? 0 : -1;
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static void make_run(const char *name, int nav, char dir[300])
{
    synth_cfg c;
    synth_defaults(&c);
    c.duration = 5;
    c.dt = 0.01;
    c.nav = nav;
    snprintf(dir, 300, "%s/%s", tmpdir, name);
    mkdir(dir, 0777);
    assert_int_equal(synth_write(&c, dir), 0);
}

static void test_plots_decode_with_size(void **state)
{
    (void)state;
    char dir[300], log[400], out[400], errf[400], png[500];
    make_run("plain", 0, dir);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(out, sizeof out, "%s/plots", dir);
    snprintf(errf, sizeof errf, "%s/err", dir);
    assert_int_equal(run_plot(log, out, "640x300", errf), 0);
    static const char *const names[] = {"heading", "velocity", "torques"};
    int w, h;
    for (int i = 0; i < 3; i++) {
        snprintf(png, sizeof png, "%s/%s.png", out, names[i]);
        assert_int_equal(png_size(png, &w, &h), 0);
        assert_int_equal(w, 640);
        assert_int_equal(h, 300);
    }
    /* One panel a joint: the synthetic robot has 6 links, 5 joints. */
    snprintf(png, sizeof png, "%s/joints.png", out);
    assert_int_equal(png_size(png, &w, &h), 0);
    assert_int_equal(w, 640);
    assert_int_equal(h, 60 + 170 * 5);
    snprintf(png, sizeof png, "%s/navigation.png", out);
    assert_false(exists(png));

    make_run("nav", 1, dir);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(out, sizeof out, "%s/plots", dir);
    assert_int_equal(run_plot(log, out, "640x300", errf), 0);
    snprintf(png, sizeof png, "%s/navigation.png", out);
    assert_int_equal(png_size(png, &w, &h), 0);
    assert_int_equal(w, 640);
    assert_int_equal(h, 600);
}

static void test_bad_log_no_plots(void **state)
{
    (void)state;
    char dir[300], log[400], out[400], errf[400], png[500];
    make_run("bad", 0, dir);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    /* Truncate in the middle of line 3. */
    FILE *f = fopen(log, "rb");
    static char buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    char *p = buf;
    for (int i = 0; i < 2; i++)
        p = (char *)memchr(p, '\n', n - (size_t)(p - buf)) + 1;
    f = fopen(log, "wb");
    fwrite(buf, 1, (size_t)(p - buf) + 10, f);
    fclose(f);
    snprintf(out, sizeof out, "%s/plots", dir);
    snprintf(errf, sizeof errf, "%s/err", dir);
    assert_int_equal(run_plot(log, out, "640x300", errf), 2);
    f = fopen(errf, "r");
    char msg[1024] = "";
    size_t m = fread(msg, 1, sizeof msg - 1, f);
    msg[m] = 0;
    fclose(f);
    assert_non_null(strstr(msg, "log.csv:3:"));
    snprintf(png, sizeof png, "%s/heading.png", out);
    assert_false(exists(png));
}

/* Rewrites dir/log.csv with fn(column name, line, value) deciding each field's text. */
static void edit_log(const char *dir, const char *(*fn)(const char *col, int line, const char *v))
{
    char path[400];
    snprintf(path, sizeof path, "%s/log.csv", dir);
    FILE *f = fopen(path, "rb");
    static char buf[1 << 22];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    char *names[256];
    int nc = 0, line = 1;
    f = fopen(path, "wb");
    for (char *p = buf; *p; line++) {
        char *eol = strchr(p, '\n');
        *eol = 0;
        int c = 0;
        for (char *fld = p;; c++) {
            char *comma = strchr(fld, ',');
            if (comma)
                *comma = 0;
            if (line == 1) {
                names[nc++] = fld;
                fputs(fld, f);
            } else {
                fputs(fn(names[c], line, fld), f);
            }
            if (!comma)
                break;
            fputc(',', f);
            fld = comma + 1;
        }
        fputc('\n', f);
        p = eol + 1;
    }
    fclose(f);
}

static int is_telem(const char *c)
{
    return !strcmp(c, "heading") || !strcmp(c, "heading_cmd") || !strcmp(c, "vt") || !strcmp(c, "vt_cmd") ||
           !strncmp(c, "phi_ref", 7) || !strcmp(c, "gamma_c") || !strcmp(c, "omega_c");
}

/* A real-time run without snake-ctrl --telemetry: the controller's columns are nan. */
static const char *nan_telemetry(const char *col, int line, const char *v)
{
    (void)line;
    return is_telem(col) ? "nan" : v;
}

/* The same, with the telemetry arriving from line 100 on. */
static const char *late_telemetry(const char *col, int line, const char *v)
{
    return is_telem(col) && line < 100 ? "nan" : v;
}

static int count_lines_with(const char *text, const char *what)
{
    int n = 0;
    for (const char *p = text; (p = strstr(p, what)); p++)
        n++;
    return n;
}

static void test_realtime_log(void **state)
{
    (void)state;
    char dir[300], log[400], out[400], errf[400], png[500];
    make_run("rt", 1, dir);
    edit_log(dir, nan_telemetry);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(out, sizeof out, "%s/plots", dir);
    snprintf(errf, sizeof errf, "%s/err", dir);
    /* a stale heading.png from an earlier run in the folder must not pass for this log's */
    mkdir(out, 0777);
    snprintf(png, sizeof png, "%s/heading.png", out);
    FILE *f = fopen(png, "w");
    fclose(f);
    int st = run_plot(log, out, "640x300", errf);
    f = fopen(errf, "r");
    static char msg[8192];
    size_t m = fread(msg, 1, sizeof msg - 1, f);
    msg[m] = 0;
    fclose(f);
    if (st != 0)
        fail_msg("exit %d: %s", st, msg);
    int w, h;
    /* drawn: the joint angles (from the plant) and the torques */
    snprintf(png, sizeof png, "%s/joints.png", out);
    assert_int_equal(png_size(png, &w, &h), 0);
    assert_int_equal(h, 60 + 170 * 5);
    snprintf(png, sizeof png, "%s/torques.png", out);
    assert_int_equal(png_size(png, &w, &h), 0);
    /* not drawn: heading and speed, which only the controller's telemetry carries */
    snprintf(png, sizeof png, "%s/heading.png", out);
    assert_false(exists(png));
    snprintf(png, sizeof png, "%s/velocity.png", out);
    assert_false(exists(png));
    /* one line for each skipped series, naming its column and why */
    for (const char *p = msg; *p;) { /* line by line: cmocka's messages are short */
        size_t n = strcspn(p, "\n");
        print_message("%.*s\n", (int)n, p);
        p += n + (p[n] == '\n');
    }
    static const char *const skipped[] = {"heading.png: skipped 'heading': column 'heading' has no finite value",
                                          "heading.png: skipped 'command': column 'heading_cmd'",
                                          "velocity.png: skipped 'speed': column 'vt'",
                                          "velocity.png: skipped 'command': column 'vt_cmd'",
                                          "joints.png: skipped 'reference': column 'phi_ref1'",
                                          "joints.png: skipped 'reference': column 'phi_ref5'"};
    for (size_t i = 0; i < sizeof skipped / sizeof skipped[0]; i++)
        if (!strstr(msg, skipped[i]))
            fail_msg("no line '%s' in:\n%s", skipped[i], msg);
    assert_int_equal(count_lines_with(msg, "skipped '"), 2 + 2 + 5);
    assert_int_equal(count_lines_with(msg, "snake-ctrl --telemetry"), 2 + 2 + 5);

    /* telemetry that starts late: every plot is drawn, nothing skipped */
    make_run("rt_late", 1, dir);
    edit_log(dir, late_telemetry);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(out, sizeof out, "%s/plots", dir);
    st = run_plot(log, out, "640x300", errf);
    assert_int_equal(st, 0);
    static const char *const names[] = {"heading", "velocity", "joints", "torques"};
    for (int i = 0; i < 4; i++) {
        snprintf(png, sizeof png, "%s/%s.png", out, names[i]);
        assert_int_equal(png_size(png, &w, &h), 0);
    }
    f = fopen(errf, "r");
    m = fread(msg, 1, sizeof msg - 1, f);
    msg[m] = 0;
    fclose(f);
    assert_null(strstr(msg, "skipped"));
}

/* joint 1 held at 0.5 rad (28.6 deg, the top of its panel's autoscaled 0..30 range) with a
 * reference of 0.25 rad: the line runs along the top of the panel, where an inside legend
 * sits. */
static const char *flat_joint(const char *col, int line, const char *v)
{
    (void)v;
    if (!strcmp(col, "phi1"))
        return line == 2 ? "0" : "0.5";
    if (!strcmp(col, "phi_ref1"))
        return "0.25";
    return v;
}

typedef struct {
    int w, h;
    uint8_t *rgb;
} image;

static int near(const uint8_t *p, unsigned rgb, int tol)
{
    for (int k = 0; k < 3; k++)
        if (abs((int)p[k] - (int)(rgb >> (16 - 8 * k) & 255)) > tol)
            return 0;
    return 1;
}

/* Anti-aliased lines: a channel within this of the curve's colour counts as the curve. */
#define CURVE_TOL 60
/* A border is a dark column this many pixels long within the first panel. */
#define BORDER_MIN_PX 60

static void test_joints_legend_outside(void **state)
{
    (void)state;
    char dir[300], log[400], out[400], errf[400], png[500];
    make_run("legend", 0, dir);
    edit_log(dir, flat_joint);
    snprintf(log, sizeof log, "%s/log.csv", dir);
    snprintf(out, sizeof out, "%s/plots", dir);
    snprintf(errf, sizeof errf, "%s/err", dir);
    assert_int_equal(run_plot(log, out, "640x300", errf), 0);
    snprintf(png, sizeof png, "%s/joints.png", out);
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    assert_true(png_image_begin_read_from_file(&pi, png));
    pi.format = PNG_FORMAT_RGB;
    image im = {(int)pi.width, (int)pi.height, malloc(PNG_IMAGE_SIZE(pi))};
    assert_true(png_image_finish_read(&pi, NULL, im.rgb, 0, NULL));
    /* the first panel: the top fifth of the image (5 joints) */
    int rows = im.h / 5;
    /* its plot area: between the two dark border columns */
    int left = -1, right = -1;
    for (int x = 0; x < im.w; x++) {
        int run_len = 0, best = 0;
        for (int y = 0; y < rows; y++) {
            const uint8_t *p = im.rgb + 3 * ((size_t)y * (size_t)im.w + (size_t)x);
            run_len = (p[0] < 90 && p[1] < 90 && p[2] < 90) ? run_len + 1 : 0;
            if (run_len > best)
                best = run_len;
        }
        if (best >= BORDER_MIN_PX) {
            if (left < 0)
                left = x;
            right = x;
        }
    }
    assert_true(left >= 0 && right - left > im.w / 3);
    /* the joint's line is visible in every column of the plot area (none hidden by the key) */
    int hidden = 0;
    for (int x = left + 3; x <= right - 3; x++) {
        int seen = 0;
        for (int y = 0; y < rows && !seen; y++)
            seen = near(im.rgb + 3 * ((size_t)y * (size_t)im.w + (size_t)x), 0x1E50DC, CURVE_TOL);
        hidden += !seen;
    }
    print_message("plot area columns %d..%d, %d without the curve\n", left, right, hidden);
    assert_int_equal(hidden, 0);
    free(im.rgb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plots_decode_with_size),
        cmocka_unit_test(test_bad_log_no_plots),
        cmocka_unit_test(test_realtime_log),
        cmocka_unit_test(test_joints_legend_outside),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
