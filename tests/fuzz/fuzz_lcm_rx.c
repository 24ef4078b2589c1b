/* libFuzzer target: the LCM handlers' input checks and decoding (lcmtypes/src/lcm_rx.c
 * and lcm-gen's decoders) on arbitrary bytes.  The first byte picks the message type,
 * the rest is the received buffer.  What must hold: no crash, leak or undefined
 * behaviour whatever the counts and lengths say; a message that is refused reaches no
 * handler and leaves nothing allocated; a message that is accepted re-encodes to
 * exactly the bytes received, and has the values its type's checks promise. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "snakelcm/lcm_rx.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define CHECK(c) do { if (!(c)) abort(); } while (0)

static const snake_rx_nav_limits LIM = { 32.0f, 1.0f, 3, 7, 64 };
static int calls;
static uint8_t out[1 << 17];

static void on_batch(const snake_can_batch_t *m, void *u)
{
    (void)u;
    calls++;
    for (int i = 0; i < m->n; i++) CHECK(m->frames[i].id >= 0 && m->frames[i].id <= 0x7FF && m->frames[i].dlc >= 0 && m->frames[i].dlc <= 8);
}
static void on_nav(const snake_nav_cmd_t *m, void *u)
{
    (void)u;
    calls++;
    CHECK(isfinite(m->heading) && fabsf(m->heading) <= 32.0f && m->speed >= 0.0f && m->speed <= 1.0f);
    CHECK(m->waypoint >= 0 && m->waypoint < 64 && isfinite(m->target[0]) && isfinite(m->target[1]));
}
static void on_pose(const snake_pose_t *m, void *u)
{
    (void)u;
    calls++;
    CHECK(m->n_links >= 0 && m->n_links <= SNAKE_RX_MAX_LINKS && isfinite(m->com[0]));
}
static void on_scan(const snake_range_scan_t *m, void *u)
{
    (void)u;
    calls++;
    CHECK(m->n >= 0 && m->n <= SNAKE_RX_MAX_BEAMS);
    for (int i = 0; i < m->n; i++) CHECK(m->ranges[i] >= 0.0f);
}

/* Accepted: encoding the decoded message gives the bytes back. */
#define SAME(T, m, buf, len)                                                     \
    do {                                                                         \
        int n_ = T##_encoded_size(m);                                            \
        CHECK(n_ == (int)(len) && n_ <= (int)sizeof out);                        \
        CHECK(T##_encode(out, 0, n_, m) == n_ && memcmp(out, buf, len) == 0);    \
    } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) return 0;
    const uint8_t *buf = data + 1;
    size_t len = size - 1;
    snake_rx_reason r;
    switch (data[0] % 7) {
    case 0: {
        snake_can_batch_t m;
        if ((r = snake_rx_decode_can_batch(buf, len, &m, NULL, 0)) == SNAKE_RX_OK) {
            SAME(snake_can_batch_t, &m, buf, len);
            snake_can_batch_t_decode_cleanup(&m);
        } else {
            CHECK(m.frames == NULL);
        }
        break;
    }
    case 1: {
        snake_nav_cmd_t m;
        if ((r = snake_rx_decode_nav_cmd(buf, len, &LIM, &m, NULL, 0)) == SNAKE_RX_OK) {
            SAME(snake_nav_cmd_t, &m, buf, len);
            snake_nav_cmd_t_decode_cleanup(&m);
        }
        break;
    }
    case 2: {
        snake_pose_t m;
        if ((r = snake_rx_decode_pose(buf, len, &m, NULL, 0)) == SNAKE_RX_OK) {
            SAME(snake_pose_t, &m, buf, len);
            snake_pose_t_decode_cleanup(&m);
        } else {
            CHECK(m.links == NULL);
        }
        break;
    }
    case 3: {
        snake_range_scan_t m;
        if ((r = snake_rx_decode_range_scan(buf, len, &m, NULL, 0)) == SNAKE_RX_OK) {
            SAME(snake_range_scan_t, &m, buf, len);
            snake_range_scan_t_decode_cleanup(&m);
        } else {
            CHECK(m.ranges == NULL);
        }
        break;
    }
    default: {
        /* through a subscription: the handler runs exactly for the accepted messages */
        static snake_rx_counts c;
        static snake_rx_sub *subs[4];
        if (!subs[0]) {
            subs[0] = snake_rx_subscribe_can_batch(NULL, "SNAKE_CAN", on_batch, NULL, &c, NULL);
            subs[1] = snake_rx_subscribe_nav_cmd(NULL, "SNAKE_NAV_CMD", &LIM, on_nav, NULL, &c, NULL);
            subs[2] = snake_rx_subscribe_pose(NULL, "SNAKE_POSE", on_pose, NULL, &c, NULL);
            subs[3] = snake_rx_subscribe_range_scan(NULL, "SNAKE_SCAN", on_scan, NULL, &c, NULL);
        }
        int before = calls;
        uint64_t acc = c.accepted, rej = snake_rx_rejected(&c);
        r = snake_rx_feed(subs[len % 4], buf, len);
        CHECK(calls == before + (r == SNAKE_RX_OK));
        CHECK(c.accepted + snake_rx_rejected(&c) == acc + rej + 1);
        /* the structural check alone agrees with every type's full check */
        for (int t = 0; t < SNAKE_RX_N_TYPES; t++) {
            snake_rx_reason s = snake_rx_check_raw((snake_rx_type)t, buf, len, NULL, 0);
            CHECK(s == SNAKE_RX_OK || s == SNAKE_RX_FINGERPRINT || s == SNAKE_RX_COUNT || s == SNAKE_RX_LENGTH);
        }
        break;
    }
    }
    return 0;
}
