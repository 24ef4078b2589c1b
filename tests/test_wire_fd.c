/* test_wire_fd.c: the CAN FD layout's packed frames (wire/fd/sw_fd.c): CRC-16 variant,
 * lengths, round trips with the classic quantisation, every rejection, and that a
 * rejected frame changes nothing; the FD frame times of sw_busload. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "snakewire/sw_busload.h"
#include "snakewire/sw_fd.h"
#include "snakewire/sw_wire.h"

#define NJ31 31 /* joints of a 32-link robot: packed frames 15 + 15 + 1, torques 30 + 1 */

static void test_crc16_check_values(void **state)
{
    (void)state;
    /* CRC-16/CCITT-FALSE catalogue check value and AUTOSAR Crc_CalculateCRC16 examples. */
    const uint8_t s[] = "123456789";
    assert_int_equal(sw_crc16(s, 9), 0x29B1);
    const uint8_t a[] = { 0, 0, 0, 0 }, b[] = { 0xF2, 0x01, 0x83 }, c[] = { 0x0F, 0xAA, 0x00, 0x55 };
    assert_int_equal(sw_crc16(a, 4), 0x84C0);
    assert_int_equal(sw_crc16(b, 3), 0xD374);
    assert_int_equal(sw_crc16(c, 4), 0x2023);
}

static void test_fd_lengths(void **state)
{
    (void)state;
    static const uint8_t want[65] = {
        0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 12, 12, 12, 16, 16, 16, 16, 20, 20, 20, 20, 24, 24, 24, 24,
        32, 32, 32, 32, 32, 32, 32, 32, 48, 48, 48, 48, 48, 48, 48, 48, 48, 48, 48, 48, 48, 48,
        48, 48, 64, 64, 64, 64, 64, 64, 64, 64, 64, 64, 64, 64, 64, 64, 64, 64 };
    for (unsigned n = 0; n <= 64; n++) assert_int_equal(sw_fd_len(n), want[n]);
    assert_int_equal(sw_fd_len(65), 0);
    assert_int_equal(sw_fd_dlc_code(64), 15);
    assert_int_equal(sw_fd_dlc_code(12), 9);
    assert_int_equal(sw_fd_dlc_code(13), -1);
    /* the frame map of a 32-link robot */
    assert_int_equal(sw_fd_joint_groups(NJ31), 3);
    assert_int_equal(sw_fd_torque_groups(NJ31), 2);
    assert_int_equal(sw_fd_packed_len(0x340, NJ31), 64); /* 3 + 15 x 4 = 63 */
    assert_int_equal(sw_fd_packed_len(0x342, NJ31), 7);  /* 3 + 4 */
    assert_int_equal(sw_fd_packed_len(0x343, NJ31), 0);
    assert_int_equal(sw_fd_packed_len(0x140, NJ31), 64); /* 3 + 30 x 2 = 63 */
    assert_int_equal(sw_fd_packed_len(0x141, NJ31), 5);
    assert_int_equal(sw_fd_packed_len(0x140, 15), 48);   /* 16 links: 3 + 30 = 33 */
    assert_true(sw_fd_is_packed(0x344) && !sw_fd_is_packed(0x345) && !sw_fd_is_packed(0x300));
}

/* The packed signals are the classic frames' raw counts, byte for byte. */
static void test_round_trip_matches_classic(void **state)
{
    (void)state;
    float ang[NJ31], rate[NJ31], tau[NJ31];
    for (int j = 0; j < NJ31; j++) {
        ang[j] = 0.37f * sinf(0.7f * (float)j) * (j == 3 ? 20.0f : 1.0f); /* j 3 saturates */
        rate[j] = -2.1f + 0.13f * (float)j;
        tau[j] = 0.05f * (float)(j - 15) * (j == 7 ? 100.0f : 1.0f);
    }
    sw_fd_tx tx;
    sw_fd_rx rx;
    sw_tx ctx;
    sw_fd_tx_init(&tx);
    sw_fd_rx_init(&rx);
    sw_tx_init(&ctx);
    for (uint8_t g = 0; g < sw_fd_joint_groups(NJ31); g++) {
        uint8_t first = (uint8_t)(15 * g), k = (uint8_t)(NJ31 - first > 15 ? 15 : NJ31 - first);
        sw_fdframe f;
        sw_fd_pack_joints(&tx, &f, g, &ang[first], &rate[first], k);
        assert_int_equal(f.id, 0x340 + g);
        assert_int_equal(f.len, sw_fd_packed_len(f.id, NJ31));
        assert_int_equal(f.flags, SW_FD_FDF | SW_FD_BRS);
        sw_fdmsg m;
        assert_int_equal(sw_fd_rx_accept(&rx, &f, NJ31, &m), SW_OK);
        assert_int_equal(m.type, SW_FD_T_JOINTS);
        assert_int_equal(m.first, first);
        assert_int_equal(m.n, k);
        for (uint8_t i = 0; i < k; i++) {
            sw_frame c;
            sw_pack_joint(&ctx, &c, (uint8_t)(first + i), ang[first + i], rate[first + i]);
            assert_memory_equal(&f.data[3 + 4 * i], &c.data[2], 4);
            sw_msg cm;
            assert_int_equal(sw_unpack(&c, NJ31, &cm), SW_OK);
            assert_true(m.a[i] == cm.u.joint.angle && m.b[i] == cm.u.joint.rate);
        }
    }
    for (uint8_t g = 0; g < sw_fd_torque_groups(NJ31); g++) {
        uint8_t first = (uint8_t)(30 * g), k = (uint8_t)(NJ31 - first > 30 ? 30 : NJ31 - first);
        sw_fdframe f;
        sw_fd_pack_torque(&tx, &f, g, &tau[first], k);
        sw_fdmsg m;
        assert_int_equal(sw_fd_rx_accept(&rx, &f, NJ31, &m), SW_OK);
        assert_int_equal(m.type, SW_FD_T_TORQUE);
        for (uint8_t i = 0; i < k; i++) {
            float one = tau[first + i];
            sw_frame c;
            sw_pack_torque(&ctx, &c, 0, &one, 1);
            assert_memory_equal(&f.data[3 + 2 * i], &c.data[2], 2);
        }
        assert_true(g != 0 || m.a[7] == -3.0f); /* joint 8 (group 0) saturated at -3 N m */
    }
    assert_int_equal(rx.n.ok, 5);
}

/* Recomputes the CRC (after an edit meant to fail a later check). */
static void reprotect(sw_fdframe *f)
{
    uint16_t c = sw_fd_frame_crc(f);
    f->data[0] = (uint8_t)(c & 0xFF);
    f->data[1] = (uint8_t)(c >> 8);
}

static void fresh(sw_fd_tx *tx, sw_fdframe *f)
{
    float a[15], r[15];
    for (int i = 0; i < 15; i++) { a[i] = 0.01f * (float)i; r[i] = -0.02f * (float)i; }
    sw_fd_pack_joints(tx, f, 0, a, r, 15);
}

/* Every check, and that the state is unchanged by a rejected frame. */
static void test_rejections_change_nothing(void **state)
{
    (void)state;
    sw_fd_tx tx;
    sw_fd_rx rx;
    sw_fd_tx_init(&tx);
    sw_fd_rx_init(&rx);
    sw_fdframe good, bad;
    sw_fdmsg m;
    fresh(&tx, &good);
    assert_int_equal(sw_fd_rx_accept(&rx, &good, NJ31, &m), SW_OK);
    struct { sw_result want; int what; } cases[] = {
        { SW_REJ_UNKNOWN_ID, 0 }, { SW_REJ_UNKNOWN_ID, 1 }, { SW_REJ_LENGTH, 2 },
        { SW_REJ_LENGTH, 3 },     { SW_REJ_CRC, 4 },        { SW_REJ_RANGE, 5 },
        { SW_REJ_RANGE, 6 },      { SW_REJ_RANGE, 7 },      { SW_REJ_COUNTER, 8 },
        { SW_REJ_COUNTER, 9 },
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        sw_fd_tx t2 = tx;
        fresh(&t2, &bad); /* the next frame in sequence, then broken */
        uint8_t nj = NJ31;
        switch (cases[c].what) {
        case 0: bad.id = 0x345; reprotect(&bad); break;             /* not in the table   */
        case 1: nj = 14; bad.id = 0x341; reprotect(&bad); break;   /* group 1 of 14 joints */
        case 2: bad.len = 48; reprotect(&bad); break;               /* wrong FD length    */
        case 3: bad.flags = 0; break;                               /* a classic frame    */
        case 4: bad.data[40] ^= 0x10; break;                        /* one bit            */
        case 5: bad.data[63] = 1; reprotect(&bad); break;           /* padding not zero   */
        case 6: bad.data[2] |= 0x40; reprotect(&bad); break;        /* reserved bits      */
        case 7: bad.data[3] = 0xFF; bad.data[4] = 0x7F; reprotect(&bad); break; /* 3.2767 rad */
        case 8: bad = good; break;                                  /* repetition         */
        case 9: bad.data[2] = (uint8_t)((good.data[2] + 6) & 0xF); reprotect(&bad); break; /* 5 lost */
        }
        sw_fd_rx before = rx;
        assert_int_equal(sw_fd_rx_accept(&rx, &bad, nj, &m), cases[c].want);
        /* only the count (and, for an out-of-window counter, the resync candidate) moved */
        assert_memory_equal(rx.last, before.last, sizeof rx.last);
        assert_memory_equal(rx.seen, before.seen, sizeof rx.seen);
        if (cases[c].want != SW_REJ_COUNTER) {
            assert_memory_equal(rx.cand_n, before.cand_n, sizeof rx.cand_n);
        }
    }
    assert_int_equal(rx.n.unknown_id, 2);
    assert_int_equal(rx.n.length, 2);
    assert_int_equal(rx.n.crc, 1);
    assert_int_equal(rx.n.range, 3);
    assert_int_equal(rx.n.counter, 2);
    /* after all that, the next good frame is accepted */
    fresh(&tx, &good);
    assert_int_equal(sw_fd_rx_accept(&rx, &good, NJ31, &m), SW_OK);
    /* every single-bit error over the whole frame is caught by the CRC-16 (or earlier) */
    for (unsigned byte = 0; byte < good.len; byte++)
        for (int bit = 0; bit < 8; bit++) {
            bad = good;
            bad.data[byte] ^= (uint8_t)(1u << bit);
            sw_fd_rx r2 = rx;
            assert_int_not_equal(sw_fd_rx_accept(&r2, &bad, NJ31, &m), SW_OK);
        }
}

/* The window and the resync of the classic receiver. */
static void test_counter_window(void **state)
{
    (void)state;
    sw_fd_tx tx;
    sw_fd_rx rx;
    sw_fd_tx_init(&tx);
    sw_fd_rx_init(&rx);
    sw_fdframe f;
    sw_fdmsg m;
    fresh(&tx, &f);
    assert_int_equal(sw_fd_rx_accept(&rx, &f, NJ31, &m), SW_OK); /* counter 0 */
    for (int lost = 0; lost < 4; lost++) fresh(&tx, &f);
    assert_int_equal(sw_fd_rx_accept(&rx, &f, NJ31, &m), SW_OK); /* 3 lost: 4 ahead */
    for (int lost = 0; lost < 5; lost++) fresh(&tx, &f);
    /* 5 ahead: out of the window; two more in sequence resynchronise on the third */
    assert_int_equal(sw_fd_rx_accept(&rx, &f, NJ31, &m), SW_REJ_COUNTER);
    fresh(&tx, &f);
    assert_int_equal(sw_fd_rx_accept(&rx, &f, NJ31, &m), SW_REJ_COUNTER);
    fresh(&tx, &f);
    assert_int_equal(sw_fd_rx_accept(&rx, &f, NJ31, &m), SW_OK);
    assert_int_equal(m.counter, 11);
    /* a torque group has a sequence of its own */
    float tau[30] = { 0 };
    sw_fd_pack_torque(&tx, &f, 0, tau, 30);
    assert_int_equal(f.data[2] & 0xF, 0);
    assert_int_equal(sw_fd_rx_accept(&rx, &f, NJ31, &m), SW_OK);
    sw_fd_rx_forget_all(&rx);
    fresh(&tx, &f);
    fresh(&tx, &f); /* 2 ahead of 10... any counter after forget */
    f.data[2] = 3;
    reprotect(&f);
    assert_int_equal(sw_fd_rx_accept(&rx, &f, NJ31, &m), SW_OK);
}

/* FD frame times against the formula of Bordoloi and Samii ("The frame packing problem
 * for CAN-FD", RTSS 2014): 32 arbitration bits and 28 + 5 ceil((n - 16) / 64) + 10 n
 * data bits; ours counts 2 more arbitration bits (stuff bits among SOF .. BRS and the
 * CRC delimiter at the slow rate) and the CRC field's fixed stuff bits, so it is never
 * below theirs and within 10 % above it for n >= 8. */
static void test_fd_frame_time(void **state)
{
    (void)state;
    for (int n = 0; n >= 0 && n <= 64; n = n == 64 ? -1 : (int)sw_fd_len((unsigned)n + 1)) {
        int arb, total = sw_busload_fd_worst_bits(n, &arb);
        double ours = arb / 1e6 + (total - arb) / 5e6;
        int c = n <= 16 ? 0 : (n - 16 + 63) / 64;
        double theirs = 32 / 1e6 + (28 + 5 * c + 10 * n) / 5e6;
        assert_true(ours >= theirs);
        if (n >= 8) assert_true(ours <= 1.10 * theirs);
        if (n == 64) assert_int_equal(total, 712);
    }
    /* the load: sum over the rows of frames/s x frame time; FD fits the goals */
    sw_busload_cfg c = { 500, 32, 1e6, 10, 0, 1, 5e6 };
    sw_busload_report r;
    assert_int_equal(sw_busload(&c, &r), 0);
    double busy = 0;
    for (int i = 0; i < r.n_rows; i++) {
        int arb, total = sw_busload_fd_worst_bits(r.rows[i].dlc, &arb);
        busy += r.rows[i].hz * r.rows[i].ids * (arb / 1e6 + (total - arb) / 5e6);
    }
    assert_true(fabs(busy - r.load) < 1e-12);
    assert_true(r.load < SW_BUSLOAD_LIMIT);
    c.rate = 1000;
    c.links = 16;
    assert_int_equal(sw_busload(&c, &r), 0);
    assert_true(r.load < SW_BUSLOAD_LIMIT);
    c.fd = 0;
    assert_int_equal(sw_busload(&c, &r), 0);
    assert_true(r.load > 2.0); /* classic: 284 % */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc16_check_values),
        cmocka_unit_test(test_fd_lengths),
        cmocka_unit_test(test_round_trip_matches_classic),
        cmocka_unit_test(test_rejections_change_nothing),
        cmocka_unit_test(test_counter_window),
        cmocka_unit_test(test_fd_frame_time),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
