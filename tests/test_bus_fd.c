/* test_bus_fd.c: the CAN FD layout over a bus (bus/src/sb_fd.c): a period's classic frames
 * cross an in-memory FD bus packed and come out as the same classic frames (values, order,
 * a valid E2E protection); the frames on the bus are the FD layout's; a packed frame that
 * fails a check is dropped and counted and changes nothing; the fault injection acts on the
 * FD frames. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "snakebus/sb_bus.h"
#include "snakewire/sw_fd.h"
#include "snakewire/sw_wire.h"

#define NJ 31 /* a 32-link robot */

static float angle_of(int j) { return 0.3f * sinf(0.5f * (float)j); }
static float rate_of(int j) { return -1.0f + 0.07f * (float)j; }
static float tau_of(int j) { return 0.02f * (float)(j - 10); }

/* One plant period (31 joint states, IMU, SYNC) from a to b; b's frames checked by a
 * classic receiver, in order, with the values sent. */
static void plant_period(sb_bus *a, sb_bus *b, sw_tx *tx, sw_rx *rx, uint16_t step)
{
    sw_frame f;
    for (int j = 0; j < NJ; j++) {
        sw_pack_joint(tx, &f, (uint8_t)j, angle_of(j), rate_of(j));
        assert_int_equal(sb_send(a, &f), 0);
    }
    sw_pack_imu(tx, &f, 0.5f, 0.1f);
    assert_int_equal(sb_send(a, &f), 0);
    sw_pack_sync(tx, &f, step);
    assert_int_equal(sb_send(a, &f), 0);
    assert_int_equal(sb_flush(a), 0);
    for (int j = 0; j < NJ; j++) {
        sw_msg m;
        assert_int_equal(sb_recv(b, &f, 0), 1);
        assert_int_equal(f.id, SW_ID_JOINT_BASE + j);
        assert_int_equal(sw_rx_accept(rx, &f, NJ, &m), SW_OK);
        sw_frame c;
        sw_tx t2;
        sw_tx_init(&t2);
        sw_pack_joint(&t2, &c, (uint8_t)j, angle_of(j), rate_of(j));
        assert_memory_equal(&f.data[2], &c.data[2], 4); /* the counts sent */
    }
    sw_msg m;
    assert_int_equal(sb_recv(b, &f, 0), 1);
    assert_int_equal(f.id, SW_ID_IMU);
    assert_int_equal(sw_rx_accept(rx, &f, NJ, &m), SW_OK);
    assert_int_equal(sb_recv(b, &f, 0), 1);
    assert_int_equal(f.id, SW_ID_SYNC);
    assert_int_equal(sw_rx_accept(rx, &f, NJ, &m), SW_OK);
    assert_int_equal(m.u.sync.step, step);
    assert_int_equal(sb_recv(b, &f, 0), 0);
}

static void test_period_crosses_packed(void **state)
{
    (void)state;
    sb_bus *a, *b;
    char err[256];
    assert_int_equal(sb_mem_pair(&a, &b, 256), 0);
    a = sb_fd_layout(a, NJ, err, sizeof err);
    b = sb_fd_layout(b, NJ, err, sizeof err);
    assert_non_null(a);
    assert_non_null(b);
    sw_tx tx;
    sw_rx rx;
    sw_tx_init(&tx);
    sw_rx_init(&rx);
    for (uint16_t k = 0; k < 20; k++) plant_period(a, b, &tx, &rx, k);
    assert_int_equal(rx.n.ok, 20 * (NJ + 2));
    /* on the bus: 3 packed joint frames and the two others, per period */
    const sb_stats *st = sb_get_stats(a);
    assert_int_equal(st->tx_by_id[0x340], 20);
    assert_int_equal(st->tx_by_id[0x341], 20);
    assert_int_equal(st->tx_by_id[0x342], 20);
    assert_int_equal(st->tx_by_id[0x300], 0);
    assert_int_equal(st->tx_by_id[SW_ID_SYNC], 20);
    assert_int_equal(st->tx_frames, 20 * 5);
    /* torques the other way: 11 classic groups, 2 packed frames, 11 groups back */
    sw_frame f;
    float tau[NJ];
    for (int j = 0; j < NJ; j++) tau[j] = tau_of(j);
    for (uint8_t g = 0; g < sw_torque_groups(NJ); g++) {
        uint8_t k = (uint8_t)(NJ - 3 * g > 3 ? 3 : NJ - 3 * g);
        sw_pack_torque(&tx, &f, g, &tau[3 * g], k);
        assert_int_equal(sb_send(b, &f), 0);
    }
    sw_pack_status(&tx, &f, 1, 0, 19);
    assert_int_equal(sb_send(b, &f), 0);
    assert_int_equal(sb_get_stats(b)->tx_by_id[0x140], 1);
    assert_int_equal(sb_get_stats(b)->tx_by_id[0x141], 1);
    for (uint8_t g = 0; g < sw_torque_groups(NJ); g++) {
        sw_msg m;
        assert_int_equal(sb_recv(a, &f, 0), 1);
        assert_int_equal(f.id, SW_ID_TORQUE_BASE + g);
        assert_int_equal(sw_rx_accept(&rx, &f, NJ, &m), SW_OK);
        for (int i = 0; i < m.u.torque.n; i++)
            assert_true(fabsf(m.u.torque.tau[i] - tau[3 * g + i]) <= 0.5001f * SW_RES_TORQUE);
    }
    assert_int_equal(sb_recv(a, &f, 0), 1);
    assert_int_equal(f.id, SW_ID_STATUS);
    sb_close(a);
    sb_close(b);
}

/* A raw FD end (x) puts frames on the bus the layout end (y) receives. */
static void test_bad_packed_frames_change_nothing(void **state)
{
    (void)state;
    sb_bus *x, *y;
    char err[256];
    assert_int_equal(sb_mem_pair(&x, &y, 64), 0);
    assert_int_equal(sb_enable_fd(x), 0);
    y = sb_fd_layout(y, NJ, err, sizeof err);
    assert_non_null(y);
    sw_fd_tx tx;
    sw_fd_tx_init(&tx);
    float a[15], r[15];
    for (int i = 0; i < 15; i++) { a[i] = angle_of(i); r[i] = rate_of(i); }
    sw_fdframe good, bad;
    sw_fd_pack_joints(&tx, &good, 0, a, r, 15);
    sw_frame f;
    /* one flipped bit, a wrong length, a frame of 12 bytes on a classic identifier */
    bad = good;
    bad.data[20] ^= 0x01;
    assert_int_equal(sb_send_fd(x, &bad), 0);
    bad = good;
    bad.len = 48;
    assert_int_equal(sb_send_fd(x, &bad), 0);
    bad = good;
    bad.id = SW_ID_IMU;
    bad.len = 12;
    assert_int_equal(sb_send_fd(x, &bad), 0);
    assert_int_equal(sb_recv(y, &f, 0), 0); /* nothing came through */
    const sw_counts *c = sb_fd_get_counts(y);
    assert_non_null(c);
    assert_int_equal(c->crc, 1);
    assert_int_equal(c->length, 2);
    assert_int_equal(c->ok, 0);
    /* the good frame after them is taken (the sequence was not moved), then its repeat is not */
    assert_int_equal(sb_send_fd(x, &good), 0);
    assert_int_equal(sb_send_fd(x, &good), 0);
    for (int i = 0; i < 15; i++) {
        assert_int_equal(sb_recv(y, &f, 0), 1);
        assert_int_equal(f.id, SW_ID_JOINT_BASE + i);
    }
    assert_int_equal(sb_recv(y, &f, 0), 0);
    assert_int_equal(c->ok, 1);
    assert_int_equal(c->counter, 1);
    sb_close(x);
    sb_close(y);
}

/* The fault injection on FD frames (sb_fault under the layout): a duplicate is the same
 * FD frame (length, flags, 64 bytes); a corrupted frame differs from the one sent in
 * exactly one bit of its identifier, of its DLC code (the length becoming that code's) or
 * of its len data bytes, never beyond; the same seed gives the same frames. */
static int popcount(unsigned v) { int n = 0; for (; v; v &= v - 1) n++; return n; }

static void corrupt_run(uint64_t seed, int kinds[3], uint8_t *digest)
{
    char err[256], spec[64];
    sb_bus *a, *b;
    assert_int_equal(sb_mem_pair(&a, &b, 16), 0);
    snprintf(spec, sizeof spec, "corrupt=1,seed=%llu", (unsigned long long)seed);
    a = sb_fault(a, spec, err, sizeof err);
    assert_non_null(a);
    assert_int_equal(sb_enable_fd(a), 0);
    for (int i = 0; i < 300; i++) {
        sw_fdframe f, g;
        memset(&f, 0, sizeof f);
        f.id = (uint16_t)(0x340 + (i % 3));
        f.len = 48;
        f.flags = SW_FD_FDF | SW_FD_BRS;
        for (int k = 0; k < f.len; k++) f.data[k] = (uint8_t)(i * 7 + k);
        assert_int_equal(sb_send_fd(a, &f), 0);
        assert_int_equal(sb_recv_fd(b, &g, 0), 1);
        assert_int_equal(g.flags, f.flags);
        int bits = popcount((unsigned)(f.id ^ g.id));
        const int cf = sw_fd_dlc_code(f.len), cg = sw_fd_dlc_code(g.len);
        assert_true(cg >= 0);
        bits += popcount((unsigned)(cf ^ cg));
        const int n = f.len < g.len ? f.len : g.len;
        for (int k = 0; k < n; k++) bits += popcount((unsigned)(f.data[k] ^ g.data[k]));
        for (int k = n; k < g.len; k++) assert_int_equal(g.data[k], 0); /* grown: zeros */
        assert_int_equal(bits, 1);
        kinds[f.id != g.id ? 0 : f.len != g.len ? 1 : 2]++;
        digest[i] = (uint8_t)(g.id ^ g.len ^ g.data[i % 48]);
    }
    assert_int_equal(sb_fault_get_counts(a)->corrupted, 300);
    sb_close(a);
    sb_close(b);
}

static void test_faults_on_fd_frames(void **state)
{
    (void)state;
    char err[256];
    sb_bus *a, *b;
    assert_int_equal(sb_mem_pair(&a, &b, 16), 0);
    a = sb_fault(a, "dup=1", err, sizeof err);
    assert_non_null(a);
    assert_int_equal(sb_enable_fd(a), 0);
    sw_fdframe f, g;
    memset(&f, 0, sizeof f);
    f.id = 0x340;
    f.len = 64;
    f.flags = SW_FD_FDF | SW_FD_BRS;
    for (int k = 0; k < 64; k++) f.data[k] = (uint8_t)(k * 13 + 1);
    assert_int_equal(sb_send_fd(a, &f), 0);
    for (int r = 0; r < 2; r++) {
        assert_int_equal(sb_recv_fd(b, &g, 0), 1);
        assert_int_equal(g.id, f.id);
        assert_int_equal(g.len, 64);
        assert_int_equal(g.flags, f.flags);
        assert_memory_equal(g.data, f.data, 64);
    }
    assert_int_equal(sb_recv_fd(b, &g, 0), 0);
    assert_int_equal(sb_fault_get_counts(a)->duplicated, 1);
    /* the counts are reachable through the layout over the wrapper */
    sb_bus *x = sb_fd_layout(a, NJ, err, sizeof err);
    assert_non_null(x);
    assert_ptr_equal(sb_fault_get_counts(x), sb_fault_get_counts(a));
    sb_close(x);
    sb_close(b);

    int k1[3] = { 0 }, k2[3] = { 0 };
    uint8_t d1[300], d2[300];
    corrupt_run(3, k1, d1);
    assert_true(k1[0] > 0 && k1[1] > 0 && k1[2] > 0); /* identifier, DLC and data all hit */
    corrupt_run(3, k2, d2);
    assert_memory_equal(d1, d2, sizeof d1); /* seeded */
    assert_memory_equal(k1, k2, sizeof k1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_period_crosses_packed),
        cmocka_unit_test(test_bad_packed_frames_change_nothing),
        cmocka_unit_test(test_faults_on_fd_frames),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
