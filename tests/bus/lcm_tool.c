/* lcm_tool.c: test helper on an LCM bus (channel SNAKE_CAN, snake.can_batch_t).
 *   lcm-tool count URL SECONDS   counts the frames seen per identifier, checking each
 *                                frame's E2E CRC; prints "ID COUNT" lines, then
 *                                "crc_bad N" and "batches N"; ends after SECONDS of silence
 *   lcm-tool inject URL FRAMES   waits for the controller's heartbeat and the plant's SYNC,
 *                                then publishes the frames of the file FRAMES as they are,
 *                                one per line "ID DLC BYTE..." in hex, 2 ms apart
 *                                (test_reject.sh writes them with its own CRC and counters,
 *                                apart from the codec)
 *   lcm-tool forge URL ROUNDS    forged and malformed LCM messages, written byte by byte
 *                                (not through the generated encoder's checks): on the
 *                                plant's poses 100, 300, 500, ... (ROUNDS of them) one round
 *                                of every case of forge_round() below, on SNAKE_CAN,
 *                                SNAKE_NAV_CMD (stamped with that pose's step, racing
 *                                snake-nav's answer), SNAKE_POSE and SNAKE_SCAN; prints what
 *                                it sent as JSON {CHANNEL: {REASON: N}} (test_lcm_input.sh)
 *   lcm-tool navcmd URL SECONDS HEADING SPEED
 *                                a command source for snake-ctrl --nav-lcm: snake.nav_cmd_t
 *                                (start, HEADING rad, SPEED m/s) every 20 ms for SECONDS,
 *                                and after each good one a forged one in turn: NaN heading,
 *                                NaN speed, heading 100 rad, speed -1, a reserved flag, cut;
 *                                prints {"good": N, "SNAKE_NAV_CMD": {REASON: N}}
 *   lcm-tool navrace URL STEP WAYPOINT
 *                                a plant at step STEP tracking WAYPOINT, as a snake-nav
 *                                that subscribed between the plant's SNAKE_NAV_STATE and
 *                                its repeated pose hears it: for 2 s the pose of STEP alone
 *                                (every 50 ms), then, every 100 ms until an answer (at
 *                                most 5 s), the state and the pose; prints the answers
 *                                "before_state N WAYPOINT" and "after_state N STEP WAYPOINT"
 *                                (WAYPOINT of the first, -1 when none)
 *   lcm-tool flood URL SECONDS RATE
 *                                a flooded bus: waits for the controller's heartbeat and
 *                                the plant's SYNC, then for SECONDS publishes RATE batches
 *                                a second of 32 frames that each fail a check: the
 *                                schedule's identifiers with random lengths and bytes and
 *                                a wrong CRC, and identifiers outside the table; prints
 *                                {"batches": N, "frames": N} */
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "lcmtypes/snake_can_batch_t.h"
#include "lcmtypes/snake_nav_cmd_t.h"
#include "lcmtypes/snake_pose_t.h"
#include "lcmtypes/snake_range_scan_t.h"
#include "lcmtypes/snake_status_t.h"
#include "snakewire/sw_wire.h"

static unsigned long counts[0x800], crc_bad, batches;
static int seen_status, seen_sync;

static void on_batch(const lcm_recv_buf_t *rbuf, const char *ch, const snake_can_batch_t *m,
                     void *user)
{
    (void)rbuf;
    (void)ch;
    (void)user;
    batches++;
    for (int i = 0; i < m->n; i++) {
        sw_frame f = { .id = (uint16_t)(m->frames[i].id & 0x7FF), .dlc = (uint8_t)m->frames[i].dlc };
        memcpy(f.data, m->frames[i].data, 8);
        if (f.id == SW_ID_STATUS) seen_status = 1;
        if (f.id == SW_ID_SYNC) seen_sync = 1;
        if (f.dlc < 1 || f.dlc > 8 || f.data[0] != sw_frame_crc(&f)) crc_bad++;
        counts[f.id]++;
    }
}

static int wait_fd(lcm_t *l, int ms)
{
    struct pollfd p = { lcm_get_fileno(l), POLLIN, 0 };
    return poll(&p, 1, ms);
}

static void publish(lcm_t *l, const sw_frame *f)
{
    snake_can_frame_t c = { .id = (int16_t)f->id, .dlc = (int8_t)f->dlc };
    memcpy(c.data, f->data, 8);
    snake_can_batch_t b = { .utime = 0, .source = 0x1A2B3C4D, .seq = 0, .n = 1, .frames = &c };
    static int32_t seq;
    b.seq = seq++;
    snake_can_batch_t_publish(l, "SNAKE_CAN", &b);
    struct timespec ts = { 0, 2000000 }; /* 2 ms apart: each is its own period's traffic */
    nanosleep(&ts, NULL);
}

/* ---- forge ---------------------------------------------------------------------- */
enum { F_FINGERPRINT, F_COUNT, F_LENGTH, F_VALUE, F_N };
static const char *const f_names[F_N] = { "fingerprint", "count", "length", "value" };
enum { C_CAN, C_NAV, C_POSE, C_SCAN, C_N };
static const char *const c_names[C_N] = { "SNAKE_CAN", "SNAKE_NAV_CMD", "SNAKE_POSE", "SNAKE_SCAN" };
static unsigned long sent[C_N][F_N];
static long pose_step = -1;

static void on_pose(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    /* the step: bytes 8..15, big-endian, after the fingerprint */
    if (rb->data_size < 16) return;
    const uint8_t *d = rb->data;
    int64_t k = 0;
    for (int i = 8; i < 16; i++) k = (k << 8) | d[i];
    pose_step = (long)k;
}

static void put(uint8_t *b, int at, uint64_t v, int n)
{
    for (int i = 0; i < n; i++) b[at + i] = (uint8_t)(v >> (8 * (n - 1 - i)));
}

/* A message of type T encoded by lcm-gen, then damaged: dst gets it, returns its size. */
#define ENC(T, msg, dst)                                                         \
    T##_encode(dst, 0, T##_encoded_size(msg), msg)

static void send_raw(lcm_t *l, int ch, int why, const uint8_t *b, int len)
{
    lcm_publish(l, c_names[ch], b, len);
    sent[ch][why]++;
    struct timespec ts = { 0, 200000 };
    nanosleep(&ts, NULL);
}

static void forge_round(lcm_t *l, long step)
{
    static uint8_t b[70000];
    int n;
    /* SNAKE_CAN: a batch of two good-looking frames, then damaged */
    snake_can_frame_t fr[2] = { { 0x300, 6, { 0 } }, { 0x080, 4, { 0 } } };
    snake_can_batch_t cb = { 0, 0x5EED, 1000000 + (int32_t)step, 2, fr };
    n = ENC(snake_can_batch_t, &cb, b);
    put(b, 28, 0xFFFF, 2);                    /* n = -1                    */
    send_raw(l, C_CAN, F_COUNT, b, n);
    put(b, 28, 0x7FFF, 2);                    /* n = 32767, 2 frames sent  */
    send_raw(l, C_CAN, F_COUNT, b, n);
    put(b, 28, 100, 2);                       /* n = 100, 2 frames sent    */
    send_raw(l, C_CAN, F_LENGTH, b, n);
    put(b, 28, 2, 2);
    send_raw(l, C_CAN, F_LENGTH, b, 12);      /* cut                       */
    b[n] = 0;
    send_raw(l, C_CAN, F_LENGTH, b, n + 1);   /* a byte too many           */
    snake_status_t st = { 0 };
    send_raw(l, C_CAN, F_FINGERPRINT, b, ENC(snake_status_t, &st, b));
    fr[0].id = 0x7FFF;                        /* not an 11-bit identifier  */
    send_raw(l, C_CAN, F_VALUE, b, ENC(snake_can_batch_t, &cb, b));
    fr[0].id = 0x300;
    fr[1].dlc = 12;                           /* DLC beyond 8              */
    send_raw(l, C_CAN, F_VALUE, b, ENC(snake_can_batch_t, &cb, b));
    /* SNAKE_NAV_CMD for this very step: values the CAN path would refuse */
    const snake_nav_cmd_t good = { step, (double)step * 0.002, 0.3f, 0.1f, 0, { 1.0, 0.0 }, 0, 0 };
    snake_nav_cmd_t c = good;
    c.waypoint = 9999;
    send_raw(l, C_NAV, F_VALUE, b, ENC(snake_nav_cmd_t, &c, b));
    c = good, c.target[0] = NAN;
    send_raw(l, C_NAV, F_VALUE, b, ENC(snake_nav_cmd_t, &c, b));
    c = good, c.heading = NAN;
    send_raw(l, C_NAV, F_VALUE, b, ENC(snake_nav_cmd_t, &c, b));
    c = good, c.speed = NAN;
    send_raw(l, C_NAV, F_VALUE, b, ENC(snake_nav_cmd_t, &c, b));
    c = good, c.heading = 100.0f;
    send_raw(l, C_NAV, F_VALUE, b, ENC(snake_nav_cmd_t, &c, b));
    c = good, c.flags = 0x10;
    send_raw(l, C_NAV, F_VALUE, b, ENC(snake_nav_cmd_t, &c, b));
    n = ENC(snake_nav_cmd_t, &good, b);
    send_raw(l, C_NAV, F_LENGTH, b, n - 3);
    b[n] = 0;
    send_raw(l, C_NAV, F_LENGTH, b, n + 1);
    /* SNAKE_POSE (for a step far ahead: taken, it would end the mission's answers) */
    double l0[3] = { 0, 0, 0 }, *links[2] = { l0, l0 };
    snake_pose_t po = { 1000000 + step, 0.1, { 0, 0 }, { 0, 0 }, 0, 2, links };
    n = ENC(snake_pose_t, &po, b);
    put(b, 64, 0xFFFF, 2);                    /* n_links = -1              */
    send_raw(l, C_POSE, F_COUNT, b, n);
    put(b, 64, 30000, 2);
    send_raw(l, C_POSE, F_COUNT, b, n);
    put(b, 64, 2, 2);
    send_raw(l, C_POSE, F_LENGTH, b, n - 8);
    po.com[0] = NAN;
    send_raw(l, C_POSE, F_VALUE, b, ENC(snake_pose_t, &po, b));
    /* SNAKE_SCAN */
    float r[3] = { 1.0f, 2.0f, 3.0f };
    snake_range_scan_t sc = { 1000000 + step, 0.1, { 0, 0, 0 }, -1.0f, 0.01f, 4.0f, 3, r };
    n = ENC(snake_range_scan_t, &sc, b);
    put(b, 60, 0xFFFF, 2);                    /* n = -1                    */
    send_raw(l, C_SCAN, F_COUNT, b, n);
    put(b, 60, 5000, 2);                      /* beyond the sensor's 1081  */
    send_raw(l, C_SCAN, F_COUNT, b, n);
    r[1] = NAN;
    send_raw(l, C_SCAN, F_VALUE, b, ENC(snake_range_scan_t, &sc, b));
    r[1] = 2.0f, sc.range_max = -1.0f;
    send_raw(l, C_SCAN, F_VALUE, b, ENC(snake_range_scan_t, &sc, b));
}

static int navcmd(lcm_t *l, double secs, float heading, float speed)
{
    static uint8_t b[256];
    unsigned long good = 0;
    /* the controller is subscribed once it sends its heartbeat */
    snake_can_batch_t_subscription_t *sub = snake_can_batch_t_subscribe(l, "SNAKE_CAN", on_batch, NULL);
    for (int i = 0; i < 200 && !seen_status; i++)
        if (wait_fd(l, 100) > 0) lcm_handle(l);
    if (!seen_status) {
        fprintf(stderr, "lcm-tool: no CTRL_STATUS heartbeat\n");
        snake_can_batch_t_unsubscribe(l, sub);
        return 1;
    }
    for (long i = 0; i < (long)(secs / 0.02); i++) {
        const snake_nav_cmd_t g = { -1, 0.0, heading, speed, 1, { 0.0, 0.0 }, 0, 0 };
        lcm_publish(l, "SNAKE_NAV_CMD", b, ENC(snake_nav_cmd_t, &g, b));
        good++;
        snake_nav_cmd_t c = g;
        switch (i % 6) {
        case 0: c.heading = NAN; break;
        case 1: c.speed = NAN; break;
        case 2: c.heading = 100.0f; break;
        case 3: c.speed = -1.0f; break;
        case 4: c.flags = 0x11; break;
        default: break;
        }
        int n = ENC(snake_nav_cmd_t, &c, b);
        send_raw(l, C_NAV, i % 6 == 5 ? F_LENGTH : F_VALUE, b, i % 6 == 5 ? n - 1 : n);
        struct timespec ts = { 0, 20000000 };
        nanosleep(&ts, NULL);
        while (wait_fd(l, 0) > 0) lcm_handle(l); /* keep our receive queue short */
    }
    snake_can_batch_t_unsubscribe(l, sub);
    printf("{\"good\": %lu, \"SNAKE_NAV_CMD\": {", good);
    for (int f = 0; f < F_N; f++) printf("%s\"%s\": %lu", f ? ", " : "", f_names[f], sent[C_NAV][f]);
    printf("}}\n");
    return 0;
}

static long race_n[2];
static int64_t race_step[2] = { -1, -1 };
static int race_wp[2] = { -1, -1 }, race_phase;

static void on_race_answer(const lcm_recv_buf_t *rb, const char *ch, const snake_nav_cmd_t *m, void *u)
{
    (void)rb;
    (void)ch;
    (void)u;
    if (race_n[race_phase]++ == 0) {
        race_step[race_phase] = m->step;
        race_wp[race_phase] = m->waypoint;
    }
}

static void sleep_handle(lcm_t *l, int ms)
{
    struct timespec t0, t;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        clock_gettime(CLOCK_MONOTONIC, &t);
        int left = ms - (int)((t.tv_sec - t0.tv_sec) * 1000 + (t.tv_nsec - t0.tv_nsec) / 1000000);
        if (left <= 0) return;
        if (wait_fd(l, left) > 0) lcm_handle(l);
    }
}

static int navrace(lcm_t *l, long step, int waypoint)
{
    snake_nav_cmd_t_subscription_t *sub = snake_nav_cmd_t_subscribe(l, "SNAKE_NAV_CMD", on_race_answer, NULL);
    double links[2][3] = { { 1.0, 0.0, 0.0 }, { 1.1, 0.0, 0.0 } };
    double *rows[2] = { links[0], links[1] };
    const snake_pose_t pose = { .step = step, .t = (double)step * 0.002, .com = { 1.05, 0.0 },
                                .com_vel = { 0.1, 0.0 }, .heading = 0.0, .n_links = 2, .links = rows };
    const snake_nav_cmd_t state = { .step = step - 1, .t = (double)(step - 1) * 0.002, .heading = 0.1f,
                                    .speed = 0.1f, .flags = 0, .target = { 2.0, 0.0 }, .state = 0,
                                    .waypoint = (int16_t)waypoint };
    for (int i = 0; i < 40; i++) {
        snake_pose_t_publish(l, "SNAKE_POSE", &pose);
        sleep_handle(l, 50);
    }
    race_phase = 1;
    for (int i = 0; i < 50 && !race_n[1]; i++) {
        snake_nav_cmd_t_publish(l, "SNAKE_NAV_STATE", &state);
        snake_pose_t_publish(l, "SNAKE_POSE", &pose);
        sleep_handle(l, 100);
    }
    snake_nav_cmd_t_unsubscribe(l, sub);
    printf("before_state %ld %d\nafter_state %ld %lld %d\n", race_n[0], race_wp[0], race_n[1],
           (long long)race_step[1], race_wp[1]);
    return 0;
}

static int forge(lcm_t *l, int rounds)
{
    lcm_subscribe(l, "SNAKE_POSE", on_pose, NULL);
    for (int k = 0; k < rounds; k++) {
        long at = 100 + 200L * k;
        struct timespec t0;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        while (pose_step < at) {
            struct timespec t;
            clock_gettime(CLOCK_MONOTONIC, &t);
            if (t.tv_sec - t0.tv_sec > 60) {
                fprintf(stderr, "lcm-tool: no pose of step %ld in 60 s\n", at);
                return 1;
            }
            if (wait_fd(l, 100) > 0) lcm_handle(l);
        }
        forge_round(l, pose_step);
    }
    printf("{");
    for (int c = 0; c < C_N; c++) {
        printf("%s\"%s\": {", c ? ", " : "", c_names[c]);
        for (int f = 0; f < F_N; f++) printf("%s\"%s\": %lu", f ? ", " : "", f_names[f], sent[c][f]);
        printf("}");
    }
    printf("}\n");
    return 0;
}

/* ---- flood ---------------------------------------------------------------------- */
static int flood(lcm_t *l, double seconds, double rate)
{
    static const uint16_t ids[] = { 0x010, 0x080, 0x100, 0x101, 0x180, 0x190, 0x200, 0x210,
                                    0x300, 0x301, 0x302, 0x303, 0x304, 0x555, 0x7F0 };
    enum { PER_BATCH = 32 };
    snake_can_batch_t_subscription_t *bsub =
        snake_can_batch_t_subscribe(l, "SNAKE_CAN", on_batch, NULL);
    for (int i = 0; i < 200 && !(seen_status && seen_sync); i++)
        if (wait_fd(l, 100) > 0) lcm_handle(l);
    snake_can_batch_t_unsubscribe(l, bsub);
    if (!seen_status || !seen_sync) {
        fprintf(stderr, "lcm-tool: no %s before the flood\n", seen_status ? "SYNC" : "CTRL_STATUS");
        return 1;
    }
    uint32_t x = 0x9E3779B9u; /* xorshift32: the same flood every run */
    snake_can_frame_t c[PER_BATCH];
    snake_can_batch_t b = { .utime = 0, .source = 0x0F100D, .seq = 0, .n = PER_BATCH, .frames = c };
    long sent_batches = 0, frames = 0, total = (long)(seconds * rate);
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    const long step_ns = (long)(1e9 / rate);
    for (long k = 0; k < total; k++) {
        for (int i = 0; i < PER_BATCH; i++) {
            x ^= x << 13, x ^= x >> 17, x ^= x << 5;
            sw_frame f = { .id = ids[x % (sizeof ids / sizeof ids[0])], .dlc = (uint8_t)(1 + (x >> 8) % 8) };
            for (int j = 0; j < f.dlc; j++) {
                x ^= x << 13, x ^= x >> 17, x ^= x << 5;
                f.data[j] = (uint8_t)x;
            }
            f.data[0] = (uint8_t)(sw_frame_crc(&f) ^ 0xA5); /* never the right CRC */
            c[i].id = (int16_t)f.id;
            c[i].dlc = (int8_t)f.dlc;
            memcpy(c[i].data, f.data, 8);
        }
        b.seq = (int32_t)k;
        snake_can_batch_t_publish(l, "SNAKE_CAN", &b);
        sent_batches++;
        frames += PER_BATCH;
        t.tv_nsec += step_ns;
        while (t.tv_nsec >= 1000000000L) { t.tv_nsec -= 1000000000L; t.tv_sec++; }
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, NULL);
    }
    printf("{\"batches\": %ld, \"frames\": %ld}\n", sent_batches, frames);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3 ||
        (strcmp(argv[1], "count") && strcmp(argv[1], "inject") && strcmp(argv[1], "forge") &&
         strcmp(argv[1], "navcmd") && strcmp(argv[1], "navrace") && strcmp(argv[1], "flood")) ||
        (!strcmp(argv[1], "flood") && argc < 5) ||
        (strcmp(argv[1], "count") && argc < 4) || (!strcmp(argv[1], "navcmd") && argc < 6) ||
        (!strcmp(argv[1], "navrace") && argc < 5)) {
        fprintf(stderr, "usage: lcm-tool count URL SECONDS | lcm-tool inject URL FRAMES | "
                "lcm-tool forge URL ROUNDS | lcm-tool navcmd URL SECONDS HEADING SPEED | "
                "lcm-tool navrace URL STEP WAYPOINT | lcm-tool flood URL SECONDS RATE\n");
        return 2;
    }
    lcm_t *l = lcm_create(argv[2]);
    if (!l) {
        fprintf(stderr, "lcm-tool: lcm_create(%s) failed\n", argv[2]);
        return 1;
    }
    if (!strcmp(argv[1], "navcmd")) {
        int rc = navcmd(l, atof(argv[3]), (float)atof(argv[4]), (float)atof(argv[5]));
        lcm_destroy(l);
        return rc;
    }
    if (!strcmp(argv[1], "navrace")) {
        int rc = navrace(l, atol(argv[3]), atoi(argv[4]));
        lcm_destroy(l);
        return rc;
    }
    if (!strcmp(argv[1], "flood")) {
        int rc = flood(l, atof(argv[3]), atof(argv[4]));
        lcm_destroy(l);
        return rc;
    }
    if (!strcmp(argv[1], "forge")) {
        int rc = forge(l, atoi(argv[3]));
        lcm_destroy(l);
        return rc;
    }
    snake_can_batch_t_subscription_t *bsub =
        snake_can_batch_t_subscribe(l, "SNAKE_CAN", on_batch, NULL);
    if (!strcmp(argv[1], "count")) {
        int quiet_ms = (int)(1000 * atof(argc > 3 ? argv[3] : "2"));
        while (wait_fd(l, quiet_ms) > 0) lcm_handle(l);
        for (int id = 0; id < 0x800; id++)
            if (counts[id]) printf("%03X %lu\n", id, counts[id]);
        printf("crc_bad %lu\nbatches %lu\n", crc_bad, batches);
        snake_can_batch_t_unsubscribe(l, bsub);
        lcm_destroy(l);
        return 0;
    }
    /* inject: wait (at most 20 s) for the controller's heartbeat and the plant's first
     * SYNC, so that both are subscribed and both count every injected frame (the plant's
     * nodes hear the same bus); injecting on the heartbeat alone raced a slow plant start. */
    for (int i = 0; i < 200 && !(seen_status && seen_sync); i++)
        if (wait_fd(l, 100) > 0) lcm_handle(l);
    if (!seen_status || !seen_sync) {
        fprintf(stderr, "lcm-tool: no %s on %s\n", seen_status ? "SYNC" : "CTRL_STATUS", argv[2]);
        return 1;
    }
    FILE *in = fopen(argv[3], "r");
    if (!in) {
        fprintf(stderr, "lcm-tool: cannot open %s\n", argv[3]);
        return 1;
    }
    char line[256];
    int lineno = 0;
    while (fgets(line, sizeof line, in)) {
        lineno++;
        unsigned id, dlc, b[8] = {0};
        int got = sscanf(line, "%x %u %x %x %x %x %x %x %x %x", &id, &dlc, &b[0], &b[1], &b[2],
                         &b[3], &b[4], &b[5], &b[6], &b[7]);
        if (got < 2 || id > 0x7FF || dlc > 8 || got != 2 + (int)dlc) {
            fprintf(stderr, "lcm-tool: %s:%d: want \"ID DLC BYTE...\" (hex id, DLC bytes)\n",
                    argv[3], lineno);
            fclose(in);
            return 1;
        }
        sw_frame f = { .id = (uint16_t)id, .dlc = (uint8_t)dlc };
        for (unsigned k = 0; k < dlc; k++) f.data[k] = (uint8_t)b[k];
        publish(l, &f);
    }
    fclose(in);
    snake_can_batch_t_unsubscribe(l, bsub);
    lcm_destroy(l);
    return 0;
}
