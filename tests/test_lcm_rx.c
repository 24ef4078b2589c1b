/* test_lcm_rx.c: checked LCM reception (lcmtypes/src/lcm_rx.c): the raw layouts agree
 * with lcm-gen's encoder for every type and count, each refusal reason is given for the
 * message that earns it (negative and huge counts, cut and padded buffers, another type's
 * fingerprint, forged values), refused messages never reach the handler and are counted
 * per reason, and a good message decodes to what was encoded. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "snakelcm/lcm_rx.h"
#include "lcmtypes/snake_sensors_t.h"
#include "lcmtypes/snake_status_t.h"
#include "lcmtypes/snake_torque_cmd_t.h"

static const snake_rx_nav_limits LIM = { 32.0f, 1.0f, 3, 7, 3 };

/* Encodes with lcm-gen's encoder into a fresh buffer of exactly its size. */
#define DEF_ENC(T)                                                          \
    static uint8_t *enc_##T(const T *m, size_t *len)                       \
    {                                                                       \
        int n = T##_encoded_size(m);                                        \
        uint8_t *b = malloc((size_t)n + 16);                                \
        assert_non_null(b);                                                 \
        assert_int_equal(T##_encode(b, 0, n, m), n);                        \
        *len = (size_t)n;                                                   \
        return b;                                                           \
    }
DEF_ENC(snake_can_batch_t)
DEF_ENC(snake_pose_t)
DEF_ENC(snake_range_scan_t)
DEF_ENC(snake_sensors_t)
DEF_ENC(snake_torque_cmd_t)
DEF_ENC(snake_nav_cmd_t)
DEF_ENC(snake_status_t)
DEF_ENC(snake_canfd_batch_t)
#define ENCODE(T, msg, len) enc_##T(msg, len)

static void test_layouts_match_lcm_gen(void **state)
{
    (void)state;
    for (int n = 0; n <= 3; n++) {
        size_t len;
        snake_can_frame_t fr[3] = { { 0x10, 6, { 1, 2, 3, 4, 5, 6 } }, { 0x80, 4, { 9 } }, { 0, 0, { 0 } } };
        snake_can_batch_t cb = { 1, 2, 3, (int16_t)n, fr };
        uint8_t *b = ENCODE(snake_can_batch_t, &cb, &len);
        assert_int_equal(snake_rx_check_raw(SNAKE_RX_CAN_BATCH, b, len, NULL, 0), SNAKE_RX_OK);
        free(b);
        double l0[3] = { 1, 2, 3 }, *links[3] = { l0, l0, l0 };
        snake_pose_t po = { 5, 0.01, { 1, 2 }, { 0, 0 }, 0.3, (int16_t)n, links };
        b = ENCODE(snake_pose_t, &po, &len);
        assert_int_equal(snake_rx_check_raw(SNAKE_RX_POSE, b, len, NULL, 0), SNAKE_RX_OK);
        free(b);
        float r[3] = { 1, 2, 3 };
        snake_range_scan_t sc = { 5, 0.1, { 0, 0, 0 }, -1.0f, 0.01f, 4.0f, (int16_t)n, r };
        b = ENCODE(snake_range_scan_t, &sc, &len);
        assert_int_equal(snake_rx_check_raw(SNAKE_RX_RANGE_SCAN, b, len, NULL, 0), SNAKE_RX_OK);
        free(b);
        snake_sensors_t se = { 1, 0.0, (int16_t)n, r, r, 0, 0, { 0, 0 } };
        b = ENCODE(snake_sensors_t, &se, &len);
        assert_int_equal(snake_rx_check_raw(SNAKE_RX_SENSORS, b, len, NULL, 0), SNAKE_RX_OK);
        free(b);
        snake_torque_cmd_t tq = { 1, (int16_t)n, r };
        b = ENCODE(snake_torque_cmd_t, &tq, &len);
        assert_int_equal(snake_rx_check_raw(SNAKE_RX_TORQUE_CMD, b, len, NULL, 0), SNAKE_RX_OK);
        free(b);
    }
    size_t len;
    snake_nav_cmd_t nc = { 0 };
    uint8_t *b = ENCODE(snake_nav_cmd_t, &nc, &len);
    assert_int_equal(snake_rx_check_raw(SNAKE_RX_NAV_CMD, b, len, NULL, 0), SNAKE_RX_OK);
    /* another type's fingerprint */
    assert_int_equal(snake_rx_check_raw(SNAKE_RX_STATUS, b, len, NULL, 0), SNAKE_RX_FINGERPRINT);
    free(b);
    snake_status_t st = { 0 };
    b = ENCODE(snake_status_t, &st, &len);
    assert_int_equal(snake_rx_check_raw(SNAKE_RX_STATUS, b, len, NULL, 0), SNAKE_RX_OK);
    free(b);
}

static void test_counts_and_lengths(void **state)
{
    (void)state;
    size_t len;
    double l0[3] = { 1, 2, 3 }, *links[2] = { l0, l0 };
    snake_pose_t po = { 5, 0.01, { 1, 2 }, { 0, 0 }, 0.3, 2, links };
    uint8_t *b = ENCODE(snake_pose_t, &po, &len);
    char why[200];
    snake_pose_t m;
    /* count -1 and 30000 (the int16 at offset 64): refused before any allocation */
    b[64] = 0xFF, b[65] = 0xFF;
    assert_int_equal(snake_rx_decode_pose(b, len, &m, why, sizeof why), SNAKE_RX_COUNT);
    assert_non_null(strstr(why, "n_links = -1"));
    b[64] = 0x75, b[65] = 0x30;
    assert_int_equal(snake_rx_decode_pose(b, len, &m, why, sizeof why), SNAKE_RX_COUNT);
    /* 3 links claimed, 2 sent: cut */
    b[64] = 0, b[65] = 3;
    assert_int_equal(snake_rx_decode_pose(b, len, &m, why, sizeof why), SNAKE_RX_LENGTH);
    /* the right count, one byte missing, one byte too many */
    b[65] = 2;
    assert_int_equal(snake_rx_decode_pose(b, len - 1, &m, NULL, 0), SNAKE_RX_LENGTH);
    assert_int_equal(snake_rx_decode_pose(b, len + 1, &m, NULL, 0), SNAKE_RX_LENGTH);
    assert_int_equal(snake_rx_decode_pose(b, 7, &m, NULL, 0), SNAKE_RX_FINGERPRINT);
    assert_int_equal(snake_rx_decode_pose(b, 40, &m, NULL, 0), SNAKE_RX_LENGTH);
    /* as sent: decodes to what was encoded */
    assert_int_equal(snake_rx_decode_pose(b, len, &m, NULL, 0), SNAKE_RX_OK);
    assert_int_equal(m.n_links, 2);
    assert_true(m.links[1][2] == 3.0 && m.com[1] == 2.0);
    snake_pose_t_decode_cleanup(&m);
    /* a NaN link */
    l0[1] = NAN;
    free(b);
    b = ENCODE(snake_pose_t, &po, &len);
    assert_int_equal(snake_rx_decode_pose(b, len, &m, why, sizeof why), SNAKE_RX_VALUE);
    assert_null(m.links); /* nothing left allocated */
    free(b);
}

static uint8_t *nav_buf(snake_nav_cmd_t c, size_t *len)
{
    return ENCODE(snake_nav_cmd_t, &c, len);
}

static int handled;
static snake_nav_cmd_t last;
static void on_nav(const snake_nav_cmd_t *m, void *u)
{
    (void)u;
    handled++;
    last = *m;
}

static void test_nav_cmd_values(void **state)
{
    (void)state;
    const snake_nav_cmd_t good = { 7, 0.014, 0.785f, 0.15f, 0, { 1.0, 0.5 }, 0, 1 };
    snake_nav_cmd_t bad[] = { good, good, good, good, good, good, good, good, good, good };
    bad[0].waypoint = 9999;
    bad[1].target[0] = NAN;
    bad[2].heading = NAN;
    bad[3].speed = NAN;
    bad[4].heading = 40.0f;       /* beyond HeadingCmd's +-32 rad */
    bad[5].speed = -0.01f;
    bad[6].flags = 4;             /* a reserved flag bit          */
    bad[7].state = 7;
    bad[8].step = -2;
    bad[9].t = INFINITY;
    snake_rx_counts c = { 0 };
    snake_rx_sub *s = snake_rx_subscribe_nav_cmd(NULL, "SNAKE_NAV_CMD", &LIM, on_nav, NULL, &c, NULL);
    assert_non_null(s);
    size_t len;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        uint8_t *b = nav_buf(bad[i], &len);
        assert_int_equal(snake_rx_feed(s, b, len), SNAKE_RX_VALUE);
        free(b);
    }
    assert_int_equal(handled, 0);
    uint8_t *b = nav_buf(good, &len);
    assert_int_equal(snake_rx_feed(s, b, len), SNAKE_RX_OK);
    assert_int_equal(snake_rx_feed(s, b, len - 1), SNAKE_RX_LENGTH);
    free(b);
    assert_int_equal(handled, 1);
    assert_true(last.waypoint == 1 && last.heading == 0.785f && last.step == 7);
    assert_int_equal(c.accepted, 1);
    assert_int_equal(c.rejected[SNAKE_RX_VALUE], 10);
    assert_int_equal(c.rejected[SNAKE_RX_LENGTH], 1);
    assert_int_equal(snake_rx_rejected(&c), 11);
    assert_string_equal(c.channel, "SNAKE_NAV_CMD");
    snake_rx_unsubscribe(NULL, s);
}

static void test_can_batch_frames(void **state)
{
    (void)state;
    snake_can_frame_t fr[2] = { { 0x10, 6, { 1, 2, 3, 4, 5, 6 } }, { 0x80, 4, { 9 } } };
    snake_can_batch_t cb = { 1, 2, 3, 2, fr };
    size_t len;
    snake_can_batch_t m;
    uint8_t *b = ENCODE(snake_can_batch_t, &cb, &len);
    assert_int_equal(snake_rx_decode_can_batch(b, len, &m, NULL, 0), SNAKE_RX_OK);
    assert_true(m.n == 2 && m.frames[1].id == 0x80 && m.frames[0].data[5] == 6);
    snake_can_batch_t_decode_cleanup(&m);
    /* n = -1, n = 32767 with 2 frames sent */
    b[28] = 0xFF, b[29] = 0xFF;
    assert_int_equal(snake_rx_decode_can_batch(b, len, &m, NULL, 0), SNAKE_RX_COUNT);
    b[28] = 0x7F;
    assert_int_equal(snake_rx_decode_can_batch(b, len, &m, NULL, 0), SNAKE_RX_COUNT);
    free(b);
    snake_can_frame_t bad[3] = { { 0x800, 4, { 0 } }, { 0x10, 9, { 0 } }, { 0x10, 2, { 1, 2, 3 } } };
    for (int i = 0; i < 3; i++) {
        cb.n = 1;
        cb.frames = &bad[i];
        b = ENCODE(snake_can_batch_t, &cb, &len);
        assert_int_equal(snake_rx_decode_can_batch(b, len, &m, NULL, 0), SNAKE_RX_VALUE);
        free(b);
    }
}

/* The CAN FD layout's batches: lengths CAN FD has, flags FD and BRS only, zero padding. */
static void test_canfd_batch_frames(void **state)
{
    (void)state;
    snake_canfd_frame_t fr[3] = { { 0x340, 64, 3, { 1, 2 } }, { 0x140, 48, 3, { 9 } },
                                  { 0x010, 6, 0, { 1, 2, 3, 4, 5, 6 } } };
    fr[0].data[63] = 7;
    snake_canfd_batch_t cb = { 1, 2, 3, 3, fr };
    size_t len;
    snake_canfd_batch_t m;
    uint8_t *b = ENCODE(snake_canfd_batch_t, &cb, &len);
    assert_int_equal(len, 30 + 3 * 68); /* the layout lcm_rx.c gives the type */
    assert_int_equal(snake_rx_check_raw(SNAKE_RX_CANFD_BATCH, b, len, NULL, 0), SNAKE_RX_OK);
    assert_int_equal(snake_rx_decode_canfd_batch(b, len, &m, NULL, 0), SNAKE_RX_OK);
    assert_true(m.n == 3 && m.frames[0].data[63] == 7 && m.frames[2].len == 6);
    snake_canfd_batch_t_decode_cleanup(&m);
    b[28] = 0xFF, b[29] = 0xFF; /* n = -1 */
    assert_int_equal(snake_rx_decode_canfd_batch(b, len, &m, NULL, 0), SNAKE_RX_COUNT);
    free(b);
    /* another type's fingerprint */
    snake_can_frame_t cf = { 0x10, 1, { 1 } };
    snake_can_batch_t other = { 1, 2, 3, 1, &cf };
    b = ENCODE(snake_can_batch_t, &other, &len);
    assert_int_equal(snake_rx_decode_canfd_batch(b, len, &m, NULL, 0), SNAKE_RX_FINGERPRINT);
    free(b);
    snake_canfd_frame_t bad[5] = { { 0x800, 8, 1, { 0 } }, { 0x10, 13, 1, { 0 } },
                                   { 0x10, 12, 0, { 0 } }, { 0x10, 2, 4, { 0 } },
                                   { 0x10, 2, 1, { 1, 2, 3 } } };
    for (int i = 0; i < 5; i++) {
        cb.n = 1;
        cb.frames = &bad[i];
        b = ENCODE(snake_canfd_batch_t, &cb, &len);
        assert_int_equal(snake_rx_decode_canfd_batch(b, len, &m, NULL, 0), SNAKE_RX_VALUE);
        free(b);
    }
}

static void test_range_scan_values(void **state)
{
    (void)state;
    float r[3] = { 1, INFINITY, 0.5f };
    snake_range_scan_t sc = { 5, 0.1, { 0, 0, 0 }, -1.0f, 0.01f, 4.0f, 3, r };
    size_t len;
    snake_range_scan_t m;
    uint8_t *b = ENCODE(snake_range_scan_t, &sc, &len);
    assert_int_equal(snake_rx_decode_range_scan(b, len, &m, NULL, 0), SNAKE_RX_OK); /* inf: no return */
    snake_range_scan_t_decode_cleanup(&m);
    free(b);
    r[2] = NAN;
    b = ENCODE(snake_range_scan_t, &sc, &len);
    assert_int_equal(snake_rx_decode_range_scan(b, len, &m, NULL, 0), SNAKE_RX_VALUE);
    free(b);
    r[2] = -1.0f;
    b = ENCODE(snake_range_scan_t, &sc, &len);
    assert_int_equal(snake_rx_decode_range_scan(b, len, &m, NULL, 0), SNAKE_RX_VALUE);
    free(b);
    r[2] = 1.0f;
    sc.range_max = 0.0f;
    b = ENCODE(snake_range_scan_t, &sc, &len);
    assert_int_equal(snake_rx_decode_range_scan(b, len, &m, NULL, 0), SNAKE_RX_VALUE);
    free(b);
    sc.range_max = 4.0f;
    sc.n = SNAKE_RX_MAX_BEAMS + 1;
    float *many = calloc(SNAKE_RX_MAX_BEAMS + 1, sizeof *many);
    sc.ranges = many;
    b = ENCODE(snake_range_scan_t, &sc, &len);
    assert_int_equal(snake_rx_decode_range_scan(b, len, &m, NULL, 0), SNAKE_RX_COUNT);
    free(b);
    free(many);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layouts_match_lcm_gen),
        cmocka_unit_test(test_canfd_batch_frames),
        cmocka_unit_test(test_counts_and_lengths),
        cmocka_unit_test(test_nav_cmd_values),
        cmocka_unit_test(test_can_batch_frames),
        cmocka_unit_test(test_range_scan_values),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
