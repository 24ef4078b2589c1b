/* snake-render on LCM logs: poses (snake.pose_t) written with LCM's eventlog API, and a log
 * recorded by lcm-logger from messages published over LCM (udpm, ttl=0), are rendered with
 * the links where the geometry puts them; a truncated log gives one line naming the event
 * and leaves no image. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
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

#include "lcmlog.h"
#include "lcmtypes/snake_pose_t.h"
#include "scene.h"
#include "synth.h"
#include "render_test_util.h"

static int setup(void **state)
{
    (void)state;
    return tmpdir_make("test_render_lcm");
}

static int teardown(void **state)
{
    (void)state;
    return tmpdir_remove();
}

/* The link length is recovered from neighbouring link centres in double precision: the
 * only error is rounding, far below a nanometre. */
#define LINK_LENGTH_TOL 1e-9
#define LCM_URL "udpm://239.255.76.67:7667?ttl=0"

static void test_cfg(synth_cfg *c)
{
    synth_defaults(c);
    c->duration = 4;
    c->dt = 0.02;
    c->speed = 0.25;
    c->amplitude = 0.5;
    c->omega = 2.0;
}

/* The pose message of the synthetic run at time t (links: centre x, y and angle). */
static void make_pose(const synth_cfg *c, long k, double t, snake_pose_t *m, double links[][3], double *rows[])
{
    double px, py;
    synth_tail(c, t, &px, &py);
    for (int i = 0; i < c->nlinks; i++) {
        double th = synth_theta(c, i, t);
        links[i][0] = px + 0.5 * c->link_length * cos(th);
        links[i][1] = py + 0.5 * c->link_length * sin(th);
        links[i][2] = th;
        px += c->link_length * cos(th);
        py += c->link_length * sin(th);
    }
    memset(m, 0, sizeof *m);
    m->step = k;
    m->t = t;
    m->com[0] = c->x0 + c->speed * t;
    m->com[1] = c->y0;
    m->n_links = (int16_t)c->nlinks;
    for (int i = 0; i < c->nlinks; i++)
        rows[i] = links[i]; /* lcm-gen's double[n][3] is an array of row pointers */
    m->links = rows;
}

static long write_log(const synth_cfg *c, const char *path)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "w");
    assert_non_null(log);
    long n = lround(c->duration / c->dt), ev = 0;
    uint8_t buf[4096];
    for (long k = 0; k <= n; k++) {
        snake_pose_t m;
        double links[64][3], *rows[64];
        make_pose(c, k, k * c->dt, &m, links, rows);
        int len = snake_pose_t_encode(buf, 0, sizeof buf, &m);
        assert_true(len > 0);
        lcm_eventlog_event_t e = {.eventnum = ev++, .timestamp = 1000000 + k * 20000,
                                  .channellen = (int32_t)strlen("SNAKE_POSE"), .datalen = len,
                                  .channel = (char *)(uintptr_t)"SNAKE_POSE", .data = buf};
        assert_int_equal(lcm_eventlog_write_event(log, &e), 0);
        /* Another channel between the poses: the reader must skip it. */
        uint8_t junk[7] = {1, 2, 3, 4, 5, 6, 7};
        lcm_eventlog_event_t j = {.eventnum = ev++, .timestamp = 1000000 + k * 20000 + 1,
                                  .channellen = (int32_t)strlen("SNAKE_STATUS"), .datalen = 7,
                                  .channel = (char *)(uintptr_t)"SNAKE_STATUS", .data = junk};
        assert_int_equal(lcm_eventlog_write_event(log, &j), 0);
    }
    lcm_eventlog_destroy(log);
    return ev;
}

static const char *renderer(void)
{
    const char *p = getenv("SNAKE_RENDER");
    return p ? p : "build/bin/snake-render";
}

static unsigned pixel_at(const char *png, double col, double row, int *w, int *h)
{
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&pi, png))
        return 0xFFFFFFFFu;
    pi.format = PNG_FORMAT_RGB;
    uint8_t *buf = malloc(PNG_IMAGE_SIZE(pi));
    if (!png_image_finish_read(&pi, NULL, buf, 0, NULL)) {
        free(buf);
        return 0xFFFFFFFFu;
    }
    *w = (int)pi.width, *h = (int)pi.height;
    int c = (int)floor(col), r = (int)floor(row);
    unsigned v = 0xFFFFFFFEu;
    if (c >= 0 && r >= 0 && c < *w && r < *h) {
        const uint8_t *p = buf + 3 * ((size_t)r * (size_t)*w + (size_t)c);
        v = (unsigned)p[0] << 16 | (unsigned)p[1] << 8 | p[2];
    }
    free(buf);
    return v;
}

#define VIEW "-0.8,-0.5,1.8,0.8"
static const double view[4] = {-0.8, -0.5, 1.8, 0.8};

/* Renders log (channel) to out and checks the head link at t = 0 against the geometry. */
static void render_and_check(const synth_cfg *c, const char *log, const char *channel, const char *out)
{
    char errf[600];
    snprintf(errf, sizeof errf, "%s.err", out);
    const char *argv[] = {renderer(), log, "--out", out, "--snapshot-size", "640x400", "--view", VIEW,
                          "--every", "2", "--no-frames", "-q", "--channel", channel, NULL};
    int st = run(argv, errf);
    assert_int_equal(st, 0);
    rl_run r;
    char err[RL_ERR_LEN];
    assert_int_equal(lcmlog_load(&r, log, NULL, channel, err), 0);
    assert_true(fabs(r.link_length - c->link_length) < LINK_LENGTH_TOL);
    sr_opts o = {.width = 640, .height = 400, .layers = SR_ALL & ~(unsigned)SR_TIME, .t0 = r.t[0],
                 .t1 = r.t[r.n - 1], .have_view = 1};
    memcpy(o.view, view, sizeof view);
    sr_scene *s = sr_create(&r, &o, err);
    assert_non_null(s);
    /* Head link at the first drawing (t = first pose's time). */
    double t = r.t[0], px, py, col, row;
    synth_tail(c, t, &px, &py);
    for (int i = 0; i < c->nlinks - 1; i++) {
        px += c->link_length * cos(synth_theta(c, i, t));
        py += c->link_length * sin(synth_theta(c, i, t));
    }
    double th = synth_theta(c, c->nlinks - 1, t);
    sr_world_to_pixel(s, px + 0.5 * c->link_length * cos(th), py + 0.5 * c->link_length * sin(th), &col, &row);
    char png[700];
    snprintf(png, sizeof png, "%s/snapshot.png", out);
    int w = 0, h = 0;
    assert_int_equal(pixel_at(png, col, row, &w, &h), SR_RGB_HEAD);
    assert_int_equal(w, 640);
    assert_int_equal(h, 400);
    sr_destroy(s);
    rl_run_free(&r);
}

static void test_eventlog_file(void **state)
{
    (void)state;
    synth_cfg c;
    test_cfg(&c);
    char log[400], out[400];
    snprintf(log, sizeof log, "%s/run.lcmlog", tmpdir);
    write_log(&c, log);
    snprintf(out, sizeof out, "%s/out", tmpdir);
    render_and_check(&c, log, "SNAKE_POSE", out);
}

static void test_truncated_and_empty(void **state)
{
    (void)state;
    synth_cfg c;
    test_cfg(&c);
    char log[400], out[400], errf[500], cmd[1200];
    snprintf(log, sizeof log, "%s/cut.lcmlog", tmpdir);
    long nev = write_log(&c, log);
    struct stat st;
    assert_int_equal(stat(log, &st), 0);
    assert_int_equal(truncate(log, st.st_size - 30), 0); /* inside the last event */
    snprintf(out, sizeof out, "%s/cut_out", tmpdir);
    snprintf(errf, sizeof errf, "%s/cut.err", tmpdir);
    const char *argv[] = {renderer(), log, "--out", out, "--no-mp4", "-q", NULL};
    assert_int_equal(run(argv, errf), 2);
    FILE *f = fopen(errf, "r");
    char msg[1024] = "";
    size_t m = fread(msg, 1, sizeof msg - 1, f);
    msg[m] = 0;
    fclose(f);
    /* Events count from 1: the last one written (number nev) is the one cut. */
    char want[64];
    snprintf(want, sizeof want, "event %ld: truncated", nev);
    if (!strstr(msg, want))
        fail_msg("stderr '%s' lacks '%s'", msg, want);
    assert_int_equal(count_outputs(out), 0);
    snprintf(cmd, sizeof cmd, "%s/frames", out);
    assert_int_equal(count_outputs(cmd), 0);

    /* A log without poses on the channel. */
    const char *argv2[] = {renderer(), log, "--out", out, "--channel", "NOT_THERE", "-q", NULL};
    assert_int_equal(run(argv2, errf), 2);
}

/* lcm-logger records poses published over LCM; the recording renders like the written one. */
static void test_lcm_logger_recording(void **state)
{
    (void)state;
    if (system("command -v lcm-logger >/dev/null 2>&1") != 0)
        skip();
    synth_cfg c;
    test_cfg(&c);
    char log[400], channel[64], chopt[80], out[400];
    snprintf(log, sizeof log, "%s/rec.lcmlog", tmpdir);
    /* A channel of this test's own, so that other runs on the same LCM network do not mix in. */
    snprintf(channel, sizeof channel, "RENDER_TEST_POSE_%ld", (long)getpid());
    snprintf(chopt, sizeof chopt, "--channel=%s", channel);
    pid_t logger = fork();
    if (logger == 0) {
        FILE *o = freopen("/dev/null", "w", stdout);
        (void)o;
        execlp("lcm-logger", "lcm-logger", "-q", "-f", "--lcm-url=" LCM_URL, chopt, log, (char *)NULL);
        _exit(127);
    }
    lcm_t *lcm = lcm_create(LCM_URL);
    assert_non_null(lcm);
    struct timespec pause = {0, 300 * 1000 * 1000};
    nanosleep(&pause, NULL); /* the logger subscribes */
    long n = lround(c.duration / c.dt);
    for (long k = 0; k <= n; k++) {
        snake_pose_t m;
        double links[64][3], *rows[64];
        make_pose(&c, k, k * c.dt, &m, links, rows);
        assert_int_equal(snake_pose_t_publish(lcm, channel, &m), 0);
        struct timespec gap = {0, 2 * 1000 * 1000};
        nanosleep(&gap, NULL);
    }
    nanosleep(&pause, NULL);
    lcm_destroy(lcm);
    kill(logger, SIGINT);
    int st;
    waitpid(logger, &st, 0);
    rl_run r;
    char err[RL_ERR_LEN];
    if (lcmlog_load(&r, log, NULL, channel, err))
        fail_msg("%s", err);
    print_message("lcm-logger recorded %zu of %ld poses\n", r.n, n + 1);
    /* Everything sent from this host to itself arrives; the first drawing is the first
     * recorded pose, so the check below holds even if one were lost. */
    assert_true(r.n > 0);
    rl_run_free(&r);
    snprintf(out, sizeof out, "%s/rec_out", tmpdir);
    render_and_check(&c, log, channel, out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eventlog_file),
        cmocka_unit_test(test_truncated_and_empty),
        cmocka_unit_test(test_lcm_logger_recording),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
