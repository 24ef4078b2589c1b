/* test_wire.c: the CAN codec (wire/): CRC variant, every frame's round
 * trip within its resolution, saturation, and every kind of rejection with its count. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "snakectl/sc_port.h"
#include "snakewire/sw_wire.h"

#define J6 5 /* joints of the paper's 6-link robot */
/* A decoded value is the nearest count: it differs by at most half a resolution
 * (plus float rounding of the scale, far below a count). */
#define HALF_COUNT 0.5001f

static void test_crc_check_value(void **state)
{
    (void)state;
    /* CRC-8/SAE-J1850 catalogue check value: "123456789" -> 0x4B. */
    const uint8_t s[] = "123456789";
    assert_int_equal(sw_crc8(s, 9), 0x4B);
    /* The AUTOSAR Crc_CalculateCRC8 examples: 00 00 00 00 -> 0x59, F2 01 83 -> 0x37. */
    const uint8_t a[] = { 0, 0, 0, 0 }, b[] = { 0xF2, 0x01, 0x83 };
    assert_int_equal(sw_crc8(a, 4), 0x59);
    assert_int_equal(sw_crc8(b, 3), 0x37);
}

/* Reference CRC-8 (poly 0x1D, MSB first) as a serial shift register, one message bit at a
 * time: independent of the library's byte loop and of its host table (SW_CRC_TABLE). */
static uint8_t crc8_serial(uint8_t crc, const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++)
        for (int b = 7; b >= 0; b--) {
            const unsigned fb = ((unsigned)(crc >> 7) ^ ((unsigned)p[i] >> b)) & 1u;
            crc = (uint8_t)((unsigned)(crc << 1) ^ (fb ? 0x1Du : 0u));
        }
    return crc;
}

static uint32_t xs32(uint32_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return *s;
}

static void test_crc_matches_serial_reference(void **state)
{
    (void)state;
    /* Every register value with every byte: the whole of a byte step (a table or a loop
     * that agrees here agrees on every message, the CRC being one byte step after another). */
    for (unsigned c = 0; c < 256; c++)
        for (unsigned v = 0; v < 256; v++) {
            const uint8_t byte = (uint8_t)v;
            assert_int_equal(sw_crc8_update((uint8_t)c, &byte, 1), crc8_serial((uint8_t)c, &byte, 1));
        }
    /* Random messages of 0..16 bytes from random start values, and random frames. */
    uint32_t seed = 0x12345678u;
    for (int k = 0; k < 20000; k++) {
        uint8_t buf[16];
        const size_t n = xs32(&seed) % 17u;
        for (size_t i = 0; i < n; i++) buf[i] = (uint8_t)xs32(&seed);
        const uint8_t c0 = (uint8_t)xs32(&seed);
        assert_int_equal(sw_crc8_update(c0, buf, n), crc8_serial(c0, buf, n));
        assert_int_equal(sw_crc8(buf, n), (uint8_t)(crc8_serial(0xFFu, buf, n) ^ 0xFFu));
        sw_frame f;
        f.id = (uint16_t)(xs32(&seed) & 0x7FFu);
        f.dlc = (uint8_t)(xs32(&seed) % 9u);
        for (int i = 0; i < 8; i++) f.data[i] = (uint8_t)xs32(&seed);
        uint8_t msg[9] = { (uint8_t)(f.id & 0xFFu), (uint8_t)(f.id >> 8) };
        const size_t m = f.dlc > 1 ? (size_t)f.dlc - 1 : 0;
        memcpy(&msg[2], &f.data[1], m);
        assert_int_equal(sw_frame_crc(&f), (uint8_t)(crc8_serial(0xFFu, msg, 2 + m) ^ 0xFFu));
    }
}

static void test_crc_covers_data_id(void **state)
{
    (void)state;
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f;
    sw_pack_joint(&tx, &f, 0, 0.1f, 0.2f);
    uint8_t crc = f.data[0];
    /* CRC by hand: id low, id high, bytes 1..5, through the public pieces. */
    uint8_t buf[7] = { (uint8_t)(f.id & 0xFF), (uint8_t)(f.id >> 8) };
    memcpy(&buf[2], &f.data[1], 5);
    assert_int_equal(crc, sw_crc8(buf, 7));
    /* The same payload under another identifier fails the CRC. */
    sw_frame g = f;
    g.id = SW_ID_JOINT_BASE + 1;
    assert_int_not_equal(sw_frame_crc(&g), crc);
}

static void roundtrip(const sw_frame *f, sw_msg *m)
{
    sw_rx rx;
    sw_rx_init(&rx);
    assert_int_equal(sw_rx_accept(&rx, f, J6, m), SW_OK);
    assert_int_equal(rx.n.ok, 1);
}

static void test_roundtrip_every_frame(void **state)
{
    (void)state;
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f;
    sw_msg m;

    sw_pack_joint(&tx, &f, 3, -1.23456f, 7.654321f);
    assert_int_equal(f.id, SW_ID_JOINT_BASE + 3);
    assert_int_equal(f.dlc, SW_DLC_JOINT);
    roundtrip(&f, &m);
    assert_int_equal(m.type, SW_T_JOINT);
    assert_int_equal(m.index, 3);
    assert_float_equal(m.u.joint.angle, -1.23456f, HALF_COUNT * SW_RES_ANGLE);
    assert_float_equal(m.u.joint.rate, 7.654321f, HALF_COUNT * SW_RES_RATE);

    sw_pack_imu(&tx, &f, 2.5f, -3.21f);
    roundtrip(&f, &m);
    assert_int_equal(m.type, SW_T_IMU);
    assert_float_equal(m.u.imu.yaw, 2.5f, HALF_COUNT * SW_RES_YAW);
    assert_float_equal(m.u.imu.rate, -3.21f, HALF_COUNT * SW_RES_RATE);
    /* Yaw is sent modulo 2 pi. */
    sw_pack_imu(&tx, &f, 2.5f + 6.283185307f, 0.0f);
    roundtrip(&f, &m);
    assert_float_equal(m.u.imu.yaw, 2.5f, 2.0f * SW_RES_YAW);
    /* Any yaw packs: one whose count does not fit int32 (|yaw| beyond 2.06e5 rad; its
     * conversion was undefined behaviour, which libFuzzer found) encodes as 0, as NaN. */
    sw_pack_imu(&tx, &f, 1.9e5f, 0.0f);
    roundtrip(&f, &m);
    assert_int_not_equal(m.u.imu.yaw_raw, 0);
    sw_pack_imu(&tx, &f, 2.1e5f, 0.0f);
    roundtrip(&f, &m);
    assert_int_equal(m.u.imu.yaw_raw, 0);
    sw_pack_imu(&tx, &f, -1.0e30f, 0.0f);
    roundtrip(&f, &m);
    assert_int_equal(m.u.imu.yaw_raw, 0);

    sw_pack_body_vel(&tx, &f, 0.1712f, -0.0333f);
    roundtrip(&f, &m);
    assert_int_equal(m.type, SW_T_BODY_VEL);
    assert_float_equal(m.u.vel.vx, 0.1712f, HALF_COUNT * SW_RES_VEL);
    assert_float_equal(m.u.vel.vy, -0.0333f, HALF_COUNT * SW_RES_VEL);

    const float tau[3] = { 0.5f, -1.25f, 2.9999f };
    sw_pack_torque(&tx, &f, 0, tau, 3);
    assert_int_equal(f.dlc, 8);
    roundtrip(&f, &m);
    assert_int_equal(m.type, SW_T_TORQUE);
    assert_int_equal(m.u.torque.n, 3);
    for (int i = 0; i < 3; i++)
        assert_float_equal(m.u.torque.tau[i], tau[i], HALF_COUNT * SW_RES_TORQUE);
    sw_pack_torque(&tx, &f, 1, tau, 2);
    assert_int_equal(f.id, SW_ID_TORQUE_BASE + 1);
    assert_int_equal(f.dlc, 6);
    roundtrip(&f, &m);
    assert_int_equal(m.u.torque.n, 2);

    sw_pack_nav_cmd(&tx, &f, 0.785398f, 0.17f, SW_NAV_FLAG_START);
    roundtrip(&f, &m);
    assert_int_equal(m.type, SW_T_NAV_CMD);
    assert_float_equal(m.u.nav.heading, 0.785398f, HALF_COUNT * SW_RES_HEADING);
    assert_float_equal(m.u.nav.speed, 0.17f, HALF_COUNT * SW_RES_SPEED);
    assert_int_equal(m.u.nav.flags, SW_NAV_FLAG_START);

    sw_pack_sync(&tx, &f, 54321);
    roundtrip(&f, &m);
    assert_int_equal(m.type, SW_T_SYNC);
    assert_int_equal(m.u.sync.step, 54321);
    assert_int_equal(m.u.sync.flags, 0);
    sw_pack_sync_flags(&tx, &f, 7, SW_SYNC_FLAG_END);
    roundtrip(&f, &m);
    assert_int_equal(m.u.sync.flags, SW_SYNC_FLAG_END);
    sw_pack_sync_flags(&tx, &f, 8, SW_SYNC_FLAG_CMD);
    roundtrip(&f, &m);
    assert_int_equal(m.u.sync.flags, SW_SYNC_FLAG_CMD);
    f.data[1] |= 0x40; /* an undefined SYNC flag */
    f.data[0] = sw_frame_crc(&f);
    assert_int_equal(sw_unpack(&f, J6, &m), SW_REJ_RANGE);

    sw_pack_status(&tx, &f, 2, 0x0B, 65535);
    roundtrip(&f, &m);
    assert_int_equal(m.type, SW_T_STATUS);
    assert_int_equal(m.u.status.mode, 2);
    assert_int_equal(m.u.status.faults, 0x0B);
    assert_int_equal(m.u.status.step, 65535);

    sw_counts c = { .length = 1, .unknown_id = 2, .crc = 3, .counter = 400, .range = 5 };
    sw_pack_rejects(&tx, &f, &c);
    roundtrip(&f, &m);
    assert_int_equal(m.type, SW_T_REJECTS);
    assert_int_equal(m.u.rejects.length, 1);
    assert_int_equal(m.u.rejects.unknown_id, 2);
    assert_int_equal(m.u.rejects.crc, 3);
    assert_int_equal(m.u.rejects.counter, 255); /* saturated */
    assert_int_equal(m.u.rejects.range, 5);

    sw_pack_telem(&tx, &f, SW_TEL_PHI_REF + 4, -0.123456789f);
    roundtrip(&f, &m);
    assert_int_equal(m.type, SW_T_TELEM);
    assert_int_equal(m.index, SW_TEL_PHI_REF + 4);
    assert_true(m.u.telem.value == -0.123456789f); /* float32 carried bit for bit */
}

static void test_saturation_and_nan(void **state)
{
    (void)state;
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f;
    sw_msg m;
    const float big[3] = { 100.0f, -100.0f, NAN };
    sw_pack_torque(&tx, &f, 0, big, 3);
    roundtrip(&f, &m);
    assert_float_equal(m.u.torque.tau[0], SW_MAX_TORQUE, SW_RES_TORQUE);
    assert_float_equal(m.u.torque.tau[1], -SW_MAX_TORQUE, SW_RES_TORQUE);
    assert_float_equal(m.u.torque.tau[2], 0.0f, 0.0f);
    sw_pack_nav_cmd(&tx, &f, 1.0f, -0.5f, 0);
    roundtrip(&f, &m);
    assert_float_equal(m.u.nav.speed, 0.0f, 0.0f); /* negative speed saturates to 0 */
}

/* The scaled counts at and near the valid limits, from the raw bytes: every value within
 * +-max gives the nearest count (within QUANT_TOL of x / res in double: two float32
 * roundings, the quotient's and the half's addition, each below 2^-9 counts for counts
 * below 2^15), never beyond the limit count (docs/wire.md: round(max / res)); beyond
 * +-max the limit count, NaN 0.  Swept over the 20000 floats next to each limit and
 * 20000 random values in [-1.25 max, 1.25 max], for the joint angle, the rates, the
 * torque and the body velocity. */
#define QUANT_TOL (0.5 + 0.005)
static int16_t raw16(const sw_frame *f, int at)
{
    return (int16_t)(uint16_t)(f->data[at] | (f->data[at + 1] << 8));
}

static void check_count(float x, double res, float max, int32_t lim, int16_t raw)
{
    if (x != x) {
        if (raw != 0) fail_msg("NaN: count %d, want 0", raw);
        return;
    }
    if (raw > lim || raw < -lim) fail_msg("%.9g: count %d beyond the limit %d", (double)x, raw, lim);
    if (x > max && raw != lim) fail_msg("%.9g > max: count %d, want %d", (double)x, raw, lim);
    if (x < -max && raw != -lim) fail_msg("%.9g < -max: count %d, want %d", (double)x, raw, -lim);
    if (x >= -max && x <= max && fabs((double)raw - (double)x / res) > QUANT_TOL)
        fail_msg("%.9g: count %d, x / res = %.6f", (double)x, raw, (double)x / res);
}

static void test_counts_near_limits(void **state)
{
    (void)state;
    /* resolution and limit count per signal (docs/wire.md) */
    const struct { double res; float max; int32_t lim; } sig[4] = {
        { 1e-4, SW_MAX_ANGLE, 31416 }, { 1e-3, SW_MAX_RATE, 30000 },
        { 1e-4, SW_MAX_TORQUE, 30000 }, { 1e-4, SW_MAX_VEL, 30000 } };
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f;
    uint32_t seed = 0x9e3779b9u;
    float x[4], near[4][4]; /* near[side][signal]: walks away from +max, -max */
    for (int side = 0; side < 4; side++)
        for (int s = 0; s < 4; s++) near[side][s] = (side & 1) ? -sig[s].max : sig[s].max;
    for (int k = 0; k < 4 * 20000 + 20000 + 3; k++) {
        for (int s = 0; s < 4; s++) {
            const float mx = sig[s].max;
            if (k < 4 * 20000) {
                /* sides 0, 1: from +max, -max towards 0; 2, 3: outwards */
                const int side = k / 20000;
                const float towards = (side < 2) ? 0.0f : ((side & 1) ? -INFINITY : INFINITY);
                x[s] = near[side][s];
                near[side][s] = nextafterf(near[side][s], towards);
            } else if (k < 5 * 20000) {
                x[s] = mx * 1.25f * (2.0f * (float)(xs32(&seed) >> 8) / 16777216.0f - 1.0f);
            } else {
                const float special[3] = { INFINITY, -INFINITY, NAN };
                x[s] = special[k - 5 * 20000];
            }
        }
        sw_pack_joint(&tx, &f, 0, x[0], x[1]);
        check_count(x[0], sig[0].res, sig[0].max, sig[0].lim, raw16(&f, 2));
        check_count(x[1], sig[1].res, sig[1].max, sig[1].lim, raw16(&f, 4));
        sw_pack_imu(&tx, &f, 0.0f, x[1]);
        check_count(x[1], sig[1].res, sig[1].max, sig[1].lim, raw16(&f, 4));
        sw_pack_torque(&tx, &f, 0, &x[2], 1);
        check_count(x[2], sig[2].res, sig[2].max, sig[2].lim, raw16(&f, 2));
        sw_pack_body_vel(&tx, &f, x[3], -x[3]);
        check_count(x[3], sig[3].res, sig[3].max, sig[3].lim, raw16(&f, 2));
        check_count(-x[3], sig[3].res, sig[3].max, sig[3].lim, raw16(&f, 4));
    }
}

static void test_counter_sequence(void **state)
{
    (void)state;
    sw_tx tx;
    sw_tx_init(&tx);
    sw_rx rx;
    sw_rx_init(&rx);
    sw_frame f;
    sw_msg m;
    /* 40 frames: the counter wraps 15 -> 0 twice and every frame is accepted. */
    for (int i = 0; i < 40; i++) {
        sw_pack_sync(&tx, &f, (uint16_t)i);
        assert_int_equal(f.data[1] & 0x0F, i % 16);
        assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
        assert_int_equal(m.counter, i % 16); /* decoded from the frame's low nibble */
    }
    /* Each identifier has its own sequence. */
    sw_pack_imu(&tx, &f, 0, 0);
    assert_int_equal(f.data[1] & 0x0F, 0);
    assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
    assert_int_equal(rx.n.ok, 41);
}

/* Every identifier of the protocol has a counter slot of its own (sw_slot one-to-one onto
 * 0 .. slots-1), and no other identifier has one; so frames of every identifier, interleaved
 * with their own alive counters, are all accepted by one receiver. */
static void test_slots_one_per_identifier(void **state)
{
    (void)state;
    static int owner[0x800];
    int n_ids = 0, top = -1;
    for (int s = 0; s < 0x800; s++) owner[s] = -1;
    for (unsigned id = 0; id < 0x800u; id++) {
        const int fixed = id == SW_ID_NAV_CMD || id == SW_ID_SYNC || id == SW_ID_STATUS ||
                          id == SW_ID_REJECTS || id == SW_ID_IMU || id == SW_ID_BODY_VEL ||
                          id == SW_ID_TELEM;
        const int torque = id >= SW_ID_TORQUE_BASE && id < SW_ID_TORQUE_BASE + SW_MAX_TORQUE_GROUPS;
        const int joint = id >= SW_ID_JOINT_BASE && id < SW_ID_JOINT_BASE + SW_MAX_JOINTS;
        const int s = sw_slot((uint16_t)id);
        if (!(fixed || torque || joint)) {
            if (s != -1) fail_msg("identifier 0x%03X has slot %d, want -1", id, s);
            continue;
        }
        if (s < 0 || s >= 0x800) fail_msg("identifier 0x%03X: slot %d", id, s);
        if (owner[s] >= 0) fail_msg("identifiers 0x%03X and 0x%03X share slot %d", owner[s], id, s);
        owner[s] = (int)id;
        n_ids++;
        if (s > top) top = s;
    }
    assert_int_equal(n_ids, 7 + SW_MAX_TORQUE_GROUPS + SW_MAX_JOINTS);
    assert_int_equal(sw_slot(SW_ID_SYNC), SW_SLOT_SYNC); /* the constant sc_port keeps */
    assert_int_equal(top, n_ids - 1);
    /* joints and torque groups interleaved, three rounds: counters 0, 1, 2 on each */
    sw_tx tx;
    sw_tx_init(&tx);
    sw_rx rx;
    sw_rx_init(&rx);
    sw_frame f;
    sw_msg m;
    const float tau[3] = { 0.1f, 0.2f, 0.3f };
    for (int round = 0; round < 3; round++) {
        for (int j = 0; j < SW_MAX_JOINTS; j++) {
            sw_pack_joint(&tx, &f, (uint8_t)j, 0.1f, 0.2f);
            assert_int_equal(sw_rx_accept(&rx, &f, SW_MAX_JOINTS, &m), SW_OK);
            assert_int_equal(m.counter, round);
            if (j % SW_TORQUE_PER_FRAME == 0) {
                sw_pack_torque(&tx, &f, (uint8_t)(j / SW_TORQUE_PER_FRAME), tau, 3);
                assert_int_equal(sw_rx_accept(&rx, &f, SW_MAX_JOINTS, &m), SW_OK);
                assert_int_equal(m.counter, round);
            }
        }
    }
    assert_int_equal(rx.n.ok, 3 * (SW_MAX_JOINTS + SW_MAX_TORQUE_GROUPS));
}

/* A valid frame modified by fn, then re-CRC'd when recrc. */
static sw_result reject_one(void (*fn)(sw_frame *), int recrc, sw_counts *after)
{
    sw_tx tx;
    sw_tx_init(&tx);
    sw_rx rx;
    sw_rx_init(&rx);
    sw_frame f;
    sw_msg m;
    sw_pack_joint(&tx, &f, 1, 0.5f, 1.0f);
    assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
    sw_pack_joint(&tx, &f, 1, 0.5f, 1.0f);
    fn(&f);
    if (recrc)
        f.data[0] = sw_frame_crc(&f);
    sw_result r = sw_rx_accept(&rx, &f, J6, &m);
    *after = rx.n;
    return r;
}

static void short_frame(sw_frame *f) { f->dlc = 5; }
static void unknown_id(sw_frame *f) { f->id = 0x555; }
static void absent_joint(sw_frame *f) { f->id = SW_ID_JOINT_BASE + 7; } /* joint 8 of 5 */
static void flip_bit(sw_frame *f) { f->data[3] ^= 0x10; }
static void repeat_counter(sw_frame *f) { f->data[1] = (uint8_t)((f->data[1] & 0xF0) | 0); }
/* 9 ahead of the last (0): beyond SW_COUNTER_WINDOW */
static void skip_counter(sw_frame *f) { f->data[1] = (uint8_t)((f->data[1] & 0xF0) | 9); }
static void angle_out(sw_frame *f) { f->data[2] = 0x00; f->data[3] = 0x80; } /* -32768 */
static void rate_out(sw_frame *f) { f->data[4] = 0x31; f->data[5] = 0x75; }  /* 30001 */
static void flags_set(sw_frame *f) { f->data[1] |= 0x40; }

static void test_every_rejection_counted(void **state)
{
    (void)state;
    sw_counts n;
    assert_int_equal(reject_one(short_frame, 1, &n), SW_REJ_LENGTH);
    assert_int_equal(n.length, 1);
    assert_int_equal(n.ok, 1);
    assert_int_equal(reject_one(unknown_id, 1, &n), SW_REJ_UNKNOWN_ID);
    assert_int_equal(n.unknown_id, 1);
    assert_int_equal(reject_one(absent_joint, 1, &n), SW_REJ_UNKNOWN_ID);
    assert_int_equal(n.unknown_id, 1);
    assert_int_equal(reject_one(flip_bit, 0, &n), SW_REJ_CRC);
    assert_int_equal(n.crc, 1);
    assert_int_equal(reject_one(repeat_counter, 1, &n), SW_REJ_COUNTER);
    assert_int_equal(n.counter, 1);
    assert_int_equal(reject_one(skip_counter, 1, &n), SW_REJ_COUNTER);
    assert_int_equal(n.counter, 1);
    assert_int_equal(reject_one(angle_out, 1, &n), SW_REJ_RANGE);
    assert_int_equal(n.range, 1);
    assert_int_equal(reject_one(rate_out, 1, &n), SW_REJ_RANGE);
    assert_int_equal(n.range, 1);
    assert_int_equal(reject_one(flags_set, 1, &n), SW_REJ_RANGE);
    assert_int_equal(n.range, 1);
    /* Each case counted exactly one rejection and nothing else. */
    assert_int_equal(n.ok + n.length + n.unknown_id + n.crc + n.counter + n.range, 2);
}

/* The receiver's sequence state, for "unchanged" checks (the counts aside). */
static int same_state(const sw_rx *a, const sw_rx *b)
{
    return memcmp(a->last, b->last, sizeof a->last) == 0 &&
           memcmp(a->seen, b->seen, sizeof a->seen) == 0;
}

/* Loss within the window: up to SW_COUNTER_WINDOW - 1 frames lost before a frame, it is
 * accepted, and so is every frame after it. */
static void test_counter_tolerates_loss(void **state)
{
    (void)state;
    for (unsigned lost = 0; lost < SW_COUNTER_WINDOW; lost++) {
        sw_tx tx;
        sw_tx_init(&tx);
        sw_rx rx;
        sw_rx_init(&rx);
        sw_frame f;
        sw_msg m;
        sw_pack_body_vel(&tx, &f, 0, 0);
        assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
        for (unsigned k = 0; k < lost; k++) sw_pack_body_vel(&tx, &f, 0, 0); /* lost */
        for (int k = 0; k < 20; k++) {
            sw_pack_body_vel(&tx, &f, 0.1f, 0);
            assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
        }
        assert_int_equal(rx.n.counter, 0);
    }
}

/* Repetition and delay: a duplicate (at once or late), and a frame overtaken by the next
 * one, are rejected without moving the sequence; the good frames after are all
 * accepted. */
static void test_counter_tolerates_repetition_and_delay(void **state)
{
    (void)state;
    sw_tx tx;
    sw_tx_init(&tx);
    sw_rx rx;
    sw_rx_init(&rx);
    sw_frame f[40];
    sw_msg m;
    for (int k = 0; k < 40; k++) sw_pack_joint(&tx, &f[k], 2, 0.01f * (float)k, 0.0f);
    int good = 0;
    for (int k = 0; k < 40; k++) {
        if (k == 11) { /* 11 and 12 swap: 12 first (11 counted lost), 11 then late */
            assert_int_equal(sw_rx_accept(&rx, &f[12], J6, &m), SW_OK);
            sw_rx before = rx;
            assert_int_equal(sw_rx_accept(&rx, &f[11], J6, &m), SW_REJ_COUNTER);
            assert_true(same_state(&before, &rx));
            k = 12;
            good++;
            continue;
        }
        assert_int_equal(sw_rx_accept(&rx, &f[k], J6, &m), SW_OK);
        assert_true(fabsf(m.u.joint.angle - 0.01f * (float)k) < 1e-4f);
        good++;
        sw_rx before = rx;
        /* a duplicate at once */
        assert_int_equal(sw_rx_accept(&rx, &f[k], J6, &m), SW_REJ_COUNTER);
        assert_true(same_state(&before, &rx));
        /* a duplicate of a frame up to 15 - WINDOW frames old */
        if (k >= 16 - (int)SW_COUNTER_WINDOW - 1) {
            const int old = k - (15 - (int)SW_COUNTER_WINDOW);
            assert_int_equal(sw_rx_accept(&rx, &f[old], J6, &m), SW_REJ_COUNTER);
            assert_true(same_state(&before, &rx));
        }
    }
    assert_int_equal(good, 39);
    assert_int_equal(rx.n.ok, 39);
}

/* A frame that fails any check never changes the receiver's state: the next good frame
 * is accepted (before, a range or counter failure moved the sequence and cost it). */
static void test_failed_frame_changes_nothing(void **state)
{
    (void)state;
    void (*bad[])(sw_frame *) = { short_frame, unknown_id, flip_bit, repeat_counter,
                                  skip_counter, angle_out, rate_out, flags_set };
    const int recrc[] = { 1, 1, 0, 1, 1, 1, 1, 1 };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        sw_tx tx;
        sw_tx_init(&tx);
        sw_rx rx;
        sw_rx_init(&rx);
        sw_frame f, g;
        sw_msg m;
        sw_pack_joint(&tx, &f, 1, 0.5f, 1.0f);
        assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
        sw_pack_joint(&tx, &g, 1, 0.5f, 1.0f);
        f = g;
        bad[i](&f);
        if (recrc[i]) f.data[0] = sw_frame_crc(&f);
        sw_rx before = rx;
        assert_true(sw_rx_accept(&rx, &f, J6, &m) != SW_OK);
        assert_true(same_state(&before, &rx));
        /* the good frame with the same counter is still accepted */
        assert_int_equal(sw_rx_accept(&rx, &g, J6, &m), SW_OK);
    }
}

/* A sender that restarts (counter back to 0 from anywhere) or a loss longer than the
 * window: SW_COUNTER_RESYNC in-sequence frames re-synchronise, the last accepted. */
static void test_counter_resync(void **state)
{
    (void)state;
    sw_tx tx;
    sw_tx_init(&tx);
    sw_rx rx;
    sw_rx_init(&rx);
    sw_frame f;
    sw_msg m;
    for (int k = 0; k < 8; k++) { /* last accepted counter: 7 */
        sw_pack_sync(&tx, &f, (uint16_t)k);
        assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
    }
    for (int k = 0; k < 20; k++) sw_pack_sync(&tx, &f, 0); /* 20 lost: next counter 12 */
    for (unsigned k = 1; k <= SW_COUNTER_RESYNC; k++) {
        sw_pack_sync(&tx, &f, 0);
        assert_int_equal(sw_rx_accept(&rx, &f, J6, &m),
                         k < SW_COUNTER_RESYNC ? SW_REJ_COUNTER : SW_OK);
    }
    for (int k = 0; k < 20; k++) {
        sw_pack_sync(&tx, &f, 0);
        assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
    }
    /* scattered out-of-window frames (not in sequence) never resync */
    sw_rx before = rx;
    const uint8_t odd[] = { 9, 6, 12, 7, 14, 5 }; /* ahead of the last, never +1 apart */
    for (size_t i = 0; i < sizeof odd; i++) {
        sw_frame x = f;
        x.data[1] = (uint8_t)((x.data[1] & 0xF0u) | (uint8_t)((odd[i] + (f.data[1] & 0x0Fu)) & 0x0Fu));
        x.data[0] = sw_frame_crc(&x);
        assert_int_equal(sw_rx_accept(&rx, &x, J6, &m), SW_REJ_COUNTER);
    }
    assert_true(same_state(&before, &rx));
    sw_pack_sync(&tx, &f, 0);
    assert_int_equal(sw_rx_accept(&rx, &f, J6, &m), SW_OK);
}

static void test_other_out_of_range(void **state)
{
    (void)state;
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f;
    sw_msg m;
    sw_pack_status(&tx, &f, 1, 0, 0);
    f.data[2] = 3; /* mode 3 does not exist */
    f.data[0] = sw_frame_crc(&f);
    assert_int_equal(sw_unpack(&f, J6, &m), SW_REJ_RANGE);
    sw_pack_nav_cmd(&tx, &f, 0, 0.1f, 0);
    f.data[4] = 0xFF; f.data[5] = 0xFF; /* speed -1 count */
    assert_int_equal(sw_unpack(&f, J6, &m), SW_REJ_RANGE);
    sw_pack_telem(&tx, &f, SW_TEL_COUNT(J6), 1.0f); /* index beyond phi_ref5 */
    assert_int_equal(sw_unpack(&f, J6, &m), SW_REJ_RANGE);
    sw_pack_telem(&tx, &f, 0, NAN);
    assert_int_equal(sw_unpack(&f, J6, &m), SW_REJ_RANGE);
    const float t[3] = { 0, 0, 0 };
    sw_pack_torque(&tx, &f, 1, t, 3); /* group 1 of 5 joints has 2 */
    assert_int_equal(sw_unpack(&f, J6, &m), SW_REJ_LENGTH);
    sw_pack_torque(&tx, &f, 2, t, 1); /* no group 2 */
    assert_int_equal(sw_unpack(&f, J6, &m), SW_REJ_UNKNOWN_ID);
}

static void test_port_input_output(void **state)
{
    (void)state;
    sc_port p;
    sc_port_init(&p, 6, 2);
    sw_tx plant;
    sw_tx_init(&plant);
    sw_frame f;
    for (uint8_t j = 0; j < J6; j++) {
        sw_pack_joint(&plant, &f, j, 0.1f * (float)j, -0.2f);
        assert_int_equal(sc_port_rx(&p, &f), SW_OK);
    }
    /* Yaw crossing +pi is unwrapped: 3.1 -> 3.2 (sent as 3.2 - 2 pi). */
    sw_pack_imu(&plant, &f, 3.1f, 1.0f);
    assert_int_equal(sc_port_rx(&p, &f), SW_OK);
    sw_pack_imu(&plant, &f, 3.2f, 1.0f);
    assert_int_equal(sc_port_rx(&p, &f), SW_OK);
    sw_pack_body_vel(&plant, &f, 0.15f, 0.01f);
    assert_int_equal(sc_port_rx(&p, &f), SW_OK);
    sw_pack_nav_cmd(&plant, &f, 0.5f, 0.1f, SW_NAV_FLAG_START);
    assert_int_equal(sc_port_rx(&p, &f), SW_OK);
    sw_pack_sync(&plant, &f, 7);
    assert_int_equal(sc_port_rx(&p, &f), SW_OK);
    assert_true(p.sync_seen);
    assert_int_equal(p.sync_step, 7);
    assert_false(p.ended);

    sc_input in;
    sc_port_input(&p, &in);
    assert_int_equal(in.joints_fresh, 0x1F);
    assert_int_equal(in.fresh, SC_IN_IMU | SC_IN_VEL | SC_IN_CMD);
    assert_true(in.start);
    assert_float_equal(in.phi[4], 0.4f, HALF_COUNT * SW_RES_ANGLE);
    assert_float_equal(in.imu_yaw, 3.2f, HALF_COUNT * SW_RES_YAW + 1e-6f);
    assert_float_equal(in.heading_cmd, 0.5f, HALF_COUNT * SW_RES_HEADING);
    sc_input in2;
    sc_port_input(&p, &in2);
    assert_int_equal(in2.joints_fresh, 0);
    assert_int_equal(in2.fresh, 0);
    assert_false(in2.start);
    assert_float_equal(in2.phi[4], in.phi[4], 0.0f); /* values held */

    sc_output o;
    memset(&o, 0, sizeof o);
    for (int j = 0; j < J6; j++)
        o.tau[j] = 0.01f * (float)(j + 1);
    o.mode = SC_MODE_RUNNING;
    sw_frame out[SC_PORT_MAX_TX];
    /* Period 1: 2 torque + status; period 2: + rejects (every 2nd); with telemetry + 11. */
    assert_int_equal(sc_port_output(&p, &o, &in, 9, false, out), 3);
    assert_int_equal(out[2].id, SW_ID_STATUS);
    int n = sc_port_output(&p, &o, &in, 10, true, out);
    assert_int_equal(n, 2 + SW_TEL_COUNT(J6) + 1 + 1);
    assert_int_equal(out[n - 2].id, SW_ID_REJECTS);
    assert_int_equal(out[n - 1].id, SW_ID_STATUS);
    /* The plant decodes the torques back. */
    sw_rx rx;
    sw_rx_init(&rx);
    sw_msg m;
    assert_int_equal(sw_rx_accept(&rx, &out[1], J6, &m), SW_OK);
    assert_float_equal(m.u.torque.tau[1], 0.05f, HALF_COUNT * SW_RES_TORQUE);
    assert_int_equal(sw_rx_accept(&rx, &out[n - 1], J6, &m), SW_OK);
    assert_int_equal(m.u.status.step, 10);
    assert_int_equal(m.u.status.mode, SC_MODE_RUNNING);
}

static void test_port_end_of_run(void **state)
{
    (void)state;
    sc_port p;
    sc_port_init(&p, 6, 0);
    sw_tx plant;
    sw_tx_init(&plant);
    sw_frame f;
    sw_pack_sync(&plant, &f, 41);
    assert_int_equal(sc_port_rx(&p, &f), SW_OK);
    sc_input in;
    sc_port_input(&p, &in);
    sw_pack_sync_flags(&plant, &f, 42, SW_SYNC_FLAG_END);
    assert_int_equal(sc_port_rx(&p, &f), SW_OK);
    assert_true(p.ended);
    assert_false(p.sync_seen); /* the end is not a period */
    assert_int_equal(p.sync_step, 41);
}

static void test_port_counts_rejections(void **state)
{
    (void)state;
    sc_port p;
    sc_port_init(&p, 6, 0);
    sw_frame f = { .id = 0x7FF, .dlc = 8 };
    assert_int_equal(sc_port_rx(&p, &f), SW_REJ_UNKNOWN_ID);
    sw_tx tx;
    sw_tx_init(&tx);
    sw_pack_imu(&tx, &f, 0, 0);
    f.dlc = 8;
    assert_int_equal(sc_port_rx(&p, &f), SW_REJ_LENGTH);
    assert_int_equal(p.rx.n.unknown_id, 1);
    assert_int_equal(p.rx.n.length, 1);
    sc_input in;
    sc_port_input(&p, &in);
    assert_int_equal(in.fresh, 0); /* nothing applied */
}

/* Random frames (random identifiers near the table, lengths, bytes, sometimes a valid CRC):
 * the receiver classifies every one, never accepts an out-of-range value, and the counts
 * add up.  A deterministic generator, so a failure repeats. */
#define FUZZ_FRAMES 200000
static uint32_t fuzz_state = 12345u;
static uint32_t fuzz_next(void)
{
    fuzz_state ^= fuzz_state << 13;
    fuzz_state ^= fuzz_state >> 17;
    fuzz_state ^= fuzz_state << 5;
    return fuzz_state;
}

static void test_fuzz_receiver(void **state)
{
    (void)state;
    static const uint16_t ids[] = { SW_ID_NAV_CMD, SW_ID_SYNC, SW_ID_TORQUE_BASE, SW_ID_TORQUE_BASE + 1,
                                    SW_ID_TORQUE_BASE + 2, SW_ID_STATUS, SW_ID_REJECTS, SW_ID_IMU,
                                    SW_ID_BODY_VEL, SW_ID_JOINT_BASE, SW_ID_JOINT_BASE + 4,
                                    SW_ID_JOINT_BASE + 5, SW_ID_TELEM, 0x7FF, 0x000 };
    sc_port p;
    sc_port_init(&p, 6, 0);
    unsigned long ok = 0;
    for (long i = 0; i < FUZZ_FRAMES; i++) {
        sw_frame f;
        uint32_t r = fuzz_next();
        f.id = ids[r % (sizeof ids / sizeof ids[0])];
        f.dlc = (uint8_t)((r >> 8) % 9);
        for (int b = 0; b < 8; b++) f.data[b] = (uint8_t)fuzz_next();
        if ((r >> 12) & 1) f.dlc = sw_dlc(f.id, J6) ? sw_dlc(f.id, J6) : f.dlc;
        if ((r >> 13) & 1) f.data[0] = sw_frame_crc(&f);
        sw_result v = sc_port_rx(&p, &f);
        assert_true(v >= SW_OK && v <= SW_REJ_RANGE);
        if (v == SW_OK) {
            ok++;
            sc_input in;
            sc_port_input(&p, &in);
            for (int j = 0; j < J6; j++) {
                assert_true(in.phi[j] >= -SW_MAX_ANGLE && in.phi[j] <= SW_MAX_ANGLE);
                assert_true(in.phi_rate[j] >= -SW_MAX_RATE && in.phi_rate[j] <= SW_MAX_RATE);
            }
            assert_true(in.speed_cmd >= 0.0f && in.speed_cmd <= SW_MAX_SPEED);
            assert_true(in.vel[0] >= -SW_MAX_VEL && in.vel[0] <= SW_MAX_VEL);
        }
    }
    const sw_counts *n = &p.rx.n;
    assert_int_equal(n->ok + n->unknown_id + n->length + n->crc + n->counter + n->range, FUZZ_FRAMES);
    assert_int_equal(n->ok, ok);
    /* every kind occurred: the generator reaches each branch */
    assert_true(n->ok > 0 && n->unknown_id > 0 && n->length > 0 && n->crc > 0 && n->counter > 0 &&
                n->range > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_check_value),
        cmocka_unit_test(test_crc_covers_data_id),
        cmocka_unit_test(test_crc_matches_serial_reference),
        cmocka_unit_test(test_roundtrip_every_frame),
        cmocka_unit_test(test_saturation_and_nan),
        cmocka_unit_test(test_counts_near_limits),
        cmocka_unit_test(test_counter_sequence),
        cmocka_unit_test(test_slots_one_per_identifier),
        cmocka_unit_test(test_every_rejection_counted),
        cmocka_unit_test(test_counter_tolerates_loss),
        cmocka_unit_test(test_counter_tolerates_repetition_and_delay),
        cmocka_unit_test(test_failed_frame_changes_nothing),
        cmocka_unit_test(test_counter_resync),
        cmocka_unit_test(test_other_out_of_range),
        cmocka_unit_test(test_port_input_output),
        cmocka_unit_test(test_port_end_of_run),
        cmocka_unit_test(test_fuzz_receiver),
        cmocka_unit_test(test_port_counts_rejections),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
