/* test_wire_bus.c: the bus interface (bus/): the in-memory pair, the --bus
 * spec rules (only the ttl=0 LCM group), the SocketCAN errors that say what to do, LCM
 * batches between two nodes (own batches dropped, gaps counted), the controller side's
 * step unwrapping and clock; the receive times every backend gives with a frame
 * (sb_recv_at) and the controller's timeouts counting from them. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <cmocka.h>

#include <lcm/lcm.h>

#include "lcmtypes/snake_can_batch_t.h"
#include "snakebus/sb_bus.h"
#include "snakebus/sb_rt.h"
#include "snakectl/controller.h"
#include "snakectl/sc_host.h"

static void test_mem_pair(void **state)
{
    (void)state;
    sb_bus *a, *b;
    assert_int_equal(sb_mem_pair(&a, &b, 4), 0);
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f, g;
    for (int i = 0; i < 4; i++) {
        sw_pack_sync(&tx, &f, (uint16_t)i);
        assert_int_equal(sb_send(a, &f), 0);
    }
    assert_int_equal(sb_send(a, &f), -1); /* full: an error, not a silent drop */
    assert_non_null(strstr(sb_error(a), "full"));
    assert_int_equal(sb_recv(a, &g, 0), 0); /* a sender does not hear itself */
    for (int i = 0; i < 4; i++) {
        assert_int_equal(sb_recv(b, &g, 0), 1);
        assert_int_equal(g.data[2], i); /* in order */
    }
    assert_int_equal(sb_recv(b, &g, 0), 0);
    assert_int_equal(sb_get_stats(a)->tx_by_id[SW_ID_SYNC], 4);
    sb_close(a);
    sb_close(b);
}

/* sb_send_many / sb_recv_many: the same frames, order, receive times and counts as one
 * frame at a time; one clock reading per sb_send_many on the in-memory bus; a batch
 * that does not fit is an error at the first frame that does not (as sb_send's); a
 * wrapped end (sb_fault) and a ring that has carried FD frames take the general path. */
static int64_t many_ns;
static int many_reads;
static int64_t many_clock(void *ctx)
{
    (void)ctx;
    many_reads++;
    return many_ns;
}

static void pack_batch(sw_tx *tx, sw_frame *f, int n, int salt)
{
    for (int i = 0; i < n; i++) {
        if (i % 3 == 0) sw_pack_sync(tx, &f[i], (uint16_t)(salt + i));
        else if (i % 3 == 1) sw_pack_joint(tx, &f[i], (uint8_t)(i % 7), 0.001f * (float)(salt + i), -0.5f);
        else {
            const float tau[2] = { 0.25f, -(float)i * 0.01f };
            sw_pack_torque(tx, &f[i], 1, tau, 2);
        }
    }
    f[0].data[7] = 0xA5; /* a byte past the SYNC's length: not carried */
}

static void test_send_recv_many(void **state)
{
    (void)state;
    enum { N = 23 };
    sw_frame f[N], g[N + 4], h;
    int64_t t[N + 4];
    sw_tx tx;
    sw_tx_init(&tx);
    pack_batch(&tx, f, N, 100);
    for (int wrapped = 0; wrapped < 2; wrapped++) {
        sb_bus *a, *b, *c, *d;
        assert_int_equal(sb_mem_pair(&a, &b, 40), 0); /* batches */
        assert_int_equal(sb_mem_pair(&c, &d, 40), 0); /* one at a time */
        sb_mem_set_clock(a, many_clock, NULL);
        sb_mem_set_clock(c, many_clock, NULL);
        char err[256];
        if (wrapped) {
            a = sb_fault(a, "drop=0", err, sizeof err);
            b = sb_fault(b, "drop=0", err, sizeof err);
            assert_non_null(a);
            assert_non_null(b);
        }
        many_ns = 777;
        many_reads = 0;
        assert_int_equal(sb_send_many(a, f, N), 0);
        if (!wrapped) assert_int_equal(many_reads, 1); /* one stamp for the batch */
        for (int i = 0; i < N; i++) assert_int_equal(sb_send(c, &f[i]), 0);
        assert_int_equal(sb_recv(a, &h, 0), 0); /* a sender does not hear itself */
        many_ns = 999; /* read later: the times stay those of the sends */
        assert_int_equal(sb_recv_many(b, g, t, 5), 5);
        assert_int_equal(sb_recv_many(b, &g[5], NULL, N + 4 - 5), N - 5);
        assert_int_equal(sb_recv_many(b, g, t, 4), 0);
        for (int i = 0; i < N; i++) {
            int64_t u = -1;
            assert_int_equal(sb_recv_at(d, &h, &u, 0), 1);
            assert_int_equal(g[i].id, h.id);
            assert_int_equal(g[i].dlc, h.dlc);
            assert_memory_equal(g[i].data, h.data, 8);
            assert_int_equal(g[i].id, f[i].id);
            assert_memory_equal(g[i].data, f[i].data, f[i].dlc);
            if (i < 5) assert_true(t[i] == 777 && u == 777);
        }
        assert_int_equal(g[0].data[7], 0); /* bytes past the length arrive as zeros */
        const sb_stats *sa = sb_get_stats(a), *sc = sb_get_stats(c);
        assert_int_equal(sa->tx_frames, N);
        assert_memory_equal(sa->tx_by_id, sc->tx_by_id, sizeof sa->tx_by_id);
        assert_int_equal(sb_get_stats(b)->rx_frames, N);
        /* full: the frames that fit go, the first that does not is an error */
        assert_int_equal(sb_send_many(a, f, N), 0);
        assert_int_equal(sb_send_many(a, f, N), -1);
        assert_non_null(strstr(sb_error(a), "full"));
        assert_int_equal(sb_recv_many(b, g, t, N + 4), N + 4);
        assert_int_equal(sb_recv_many(b, g, t, N + 4), 40 - N - 4);
        assert_int_equal(sb_recv_many(b, g, t, N + 4), 0);
        /* after an FD frame the ring holds FD slots: the batch goes frame by frame */
        if (!wrapped) {
            assert_int_equal(sb_enable_fd(a), 0);
            sw_fdframe x;
            memset(&x, 0, sizeof x);
            x.id = 0x321;
            x.len = 12;
            x.flags = SW_FD_FDF;
            assert_int_equal(sb_send_fd(a, &x), 0);
            assert_int_equal(sb_send_many(a, f, 3), 0);
            assert_int_equal(sb_recv_many(b, g, t, 8), 4);
            assert_int_equal(g[0].id, 0x7FF); /* longer than 8 bytes: no classic frame */
            for (int i = 0; i < 3; i++) {
                assert_int_equal(g[1 + i].id, f[i].id);
                assert_int_equal(g[1 + i].dlc, f[i].dlc);
            }
            assert_int_equal(g[1].data[7], 0);
        }
        sb_close(a);
        sb_close(b);
        sb_close(c);
        sb_close(d);
    }
}

static void test_spec_rules(void **state)
{
    (void)state;
    char err[512];
    assert_int_equal(sb_check_spec("lcm", err, sizeof err), 0);
    assert_int_equal(sb_check_spec("lcm:memq://", err, sizeof err), 0);
    assert_int_equal(sb_check_spec("lcm:udpm://239.255.76.67:7667?ttl=0", err, sizeof err), 0);
    assert_int_equal(sb_check_spec("lcm:udpm://239.255.76.67:23456?ttl=0", err, sizeof err), 0);
    assert_int_equal(sb_check_spec("can:vcan0", err, sizeof err), 0);
    const char *bad[] = { "lcm:udpm://239.255.76.67:7667?ttl=1", "lcm:udpm://239.255.76.67:7667",
                          "lcm:udpm://10.0.0.1:7667?ttl=0", "lcm:tcpq://localhost", "can:",
                          "vcan0", "" };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = 0;
        assert_int_equal(sb_check_spec(bad[i], err, sizeof err), -1);
        assert_true(strlen(err) > 0);
    }
    assert_string_equal(sb_lcm_url("lcm", err, sizeof err), SB_LCM_DEFAULT_URL);
}

static void test_can_errors_say_what_to_do(void **state)
{
    (void)state;
    char err[512] = "";
    /* No such interface here, or no CAN in this kernel at all: either way one message
     * naming the interface and how to get one. */
    sb_bus *b = sb_open("can:snkbogus0", err, sizeof err);
    assert_null(b);
    assert_non_null(strstr(err, "can:snkbogus0"));
    assert_non_null(strstr(err, "ip link add dev snkbogus0 type vcan"));
    assert_null(strstr(err, "vcan0")); /* the interface asked for, not a stock name */
    assert_non_null(strstr(err, "make test-vm"));
    assert_null(sb_open("can:an_interface_name_too_long", err, sizeof err));
    assert_non_null(strstr(err, "longer"));
}

static void test_lcm_two_nodes(void **state)
{
    (void)state;
    char err[512], url[96];
    snprintf(url, sizeof url, "lcm:udpm://239.255.76.67:%d?ttl=0", 40000 + (int)(getpid() % 20000));
    sb_bus *a = sb_open(url, err, sizeof err), *b = sb_open(url, err, sizeof err);
    assert_non_null(a);
    assert_non_null(b);
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f, g;
    for (int i = 0; i < 3; i++) {
        sw_pack_joint(&tx, &f, (uint8_t)i, 0.1f * (float)i, 0.0f);
        assert_int_equal(sb_send(a, &f), 0);
    }
    assert_int_equal(sb_flush(a), 0); /* one batch */
    for (int i = 0; i < 3; i++) {
        assert_int_equal(sb_recv(b, &g, 1000000), 1);
        assert_int_equal(g.id, SW_ID_JOINT_BASE + i);
        assert_int_equal(g.dlc, SW_DLC_JOINT);
    }
    /* a does not receive its own batch back */
    assert_int_equal(sb_recv(a, &g, 100000), 0);
    assert_int_equal(sb_get_stats(a)->tx_batches, 1);
    assert_int_equal(sb_get_stats(b)->rx_frames, 3);
    assert_int_equal(sb_get_stats(b)->rx_dropped, 0);
    sb_close(a);
    sb_close(b);
}

static void test_ctrlside_steps(void **state)
{
    (void)state;
    sc_host c;
    sc_host_init(&c, 6, 0.002);
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f;
    sw_result r;
    /* steps across the 16-bit wrap unwrap to a continuous count */
    long steps[] = { 65534, 65535, 65536, 65537 };
    for (int i = 0; i < 4; i++) {
        sw_pack_sync(&tx, &f, (uint16_t)(steps[i] & 0xFFFF));
        assert_int_equal(sc_host_rx(&c, &f, &r), 1);
        assert_int_equal(r, SW_OK);
        assert_int_equal(c.step, steps[i]);
    }
    sc_input in;
    sc_host_input(&c, &in);
    assert_int_equal(in.t_us, (uint32_t)(65537L * 2000L)); /* k Tc in microseconds */
    /* a joint frame is not a period; the end flag is not one either */
    sw_pack_joint(&tx, &f, 0, 0.0f, 0.0f);
    assert_int_equal(sc_host_rx(&c, &f, &r), 0);
    sw_pack_sync_flags(&tx, &f, 2, SW_SYNC_FLAG_END);
    assert_int_equal(sc_host_rx(&c, &f, &r), 0);
    assert_true(c.port.ended);
    assert_int_equal(c.step, 65537);
    assert_int_equal(sc_host_step_t_us(3, 0.002), 6000);
}

/* One lockstep period of the plant into c: the sensor frames, a NAV_CMD unless lost
 * (cmd 0: the period has none), the SYNC flagged when the period carried one.  Returns
 * sc_host_rx's verdict on the SYNC. */
static int plant_period(sc_host *c, sw_tx *tx, uint16_t k, int cmd, bool cmd_lost, float speed)
{
    sw_frame f;
    sw_result r;
    for (uint8_t j = 0; j < 5; j++) {
        sw_pack_joint(tx, &f, j, 0.01f * (float)k, 0.0f);
        assert_int_equal(sc_host_rx(c, &f, &r), 0);
    }
    sw_pack_imu(tx, &f, 0.0f, 0.0f);
    assert_int_equal(sc_host_rx(c, &f, &r), 0);
    sw_pack_body_vel(tx, &f, 0.0f, 0.0f);
    assert_int_equal(sc_host_rx(c, &f, &r), 0);
    if (cmd) {
        sw_pack_nav_cmd(tx, &f, 0.0f, speed, 0);
        if (!cmd_lost) assert_int_equal(sc_host_rx(c, &f, &r), 0);
    }
    sw_pack_sync_flags(tx, &f, k, cmd ? SW_SYNC_FLAG_CMD : 0u);
    return sc_host_rx(c, &f, &r);
}

/* Lockstep: a period whose SYNC says it carried a command is not ready until the
 * command is in (a lost one comes with the plant's repeat); one without is ready on its
 * sensor frames. */
static void test_ctrlside_waits_for_command(void **state)
{
    (void)state;
    sc_host c;
    sc_host_init(&c, 6, 0.002);
    sw_tx tx;
    sw_tx_init(&tx);
    sc_input in;
    assert_int_equal(plant_period(&c, &tx, 0, 0, false, 0.0f), 1);
    assert_true(sc_host_ready(&c));
    sc_host_input(&c, &in);
    assert_int_equal(plant_period(&c, &tx, 1, 1, true, 0.2f), 1);
    assert_false(sc_host_ready(&c)); /* the command was lost: wait */
    assert_int_equal(plant_period(&c, &tx, 1, 1, false, 0.2f), 2); /* the repeat */
    assert_true(sc_host_ready(&c));
    sc_host_input(&c, &in);
    assert_float_equal(in.speed_cmd, 0.2, 0.5 * SW_RES_SPEED);
    assert_true(in.fresh & SC_IN_CMD);
    assert_int_equal(plant_period(&c, &tx, 2, 1, false, 0.3f), 1);
    assert_true(sc_host_ready(&c));
}

/* A raw LCM sender: one batch of a joint frame with the given sequence number. */
static void raw_batch(lcm_t *l, int64_t source, int32_t seq, float angle)
{
    static sw_tx tx;
    sw_frame f;
    sw_pack_joint(&tx, &f, 0, angle, 0.0f);
    snake_can_frame_t c = { .id = (int16_t)f.id, .dlc = (int8_t)f.dlc };
    memcpy(c.data, f.data, 8);
    snake_can_batch_t m = { .utime = 0, .source = source, .seq = seq, .n = 1, .frames = &c };
    assert_int_equal(snake_can_batch_t_publish(l, SB_LCM_CHANNEL, &m), 0);
}

/* LCM batches replayed or late (a sequence number at or below the sender's last) are
 * dropped whole and counted; a gap is counted as lost; each sender has its own sequence. */
static void test_lcm_replayed_batches_dropped(void **state)
{
    (void)state;
    char err[512], url[96];
    snprintf(url, sizeof url, "lcm:udpm://239.255.76.67:%d?ttl=0", 40000 + (int)((getpid() + 7) % 20000));
    sb_bus *b = sb_open(url, err, sizeof err);
    assert_non_null(b);
    lcm_t *l = lcm_create(url + 4);
    assert_non_null(l);
    const int32_t seqs[] = { 10, 11, 11, 5, 12, 14, 13 }; /* 11 again, 5 and 13 late */
    const int want[] = { 1, 1, 0, 0, 1, 1, 0 };
    for (size_t i = 0; i < sizeof seqs / sizeof seqs[0]; i++) {
        raw_batch(l, 4242, seqs[i], 0.01f * (float)i);
        sw_frame g;
        int r = sb_recv(b, &g, want[i] ? 1000000 : 100000);
        assert_int_equal(r, want[i]);
        if (r == 1) assert_int_equal(g.id, SW_ID_JOINT_BASE);
    }
    raw_batch(l, 77, 0, 0.0f); /* another sender: its own sequence */
    sw_frame g;
    assert_int_equal(sb_recv(b, &g, 1000000), 1);
    assert_int_equal(sb_get_stats(b)->rx_stale_batches, 3);
    assert_int_equal(sb_get_stats(b)->rx_dropped, 1); /* 13 missing when 14 came */
    lcm_destroy(l);
    sb_close(b);
}

/* A forged or stale SYNC cannot end the run or move the step: the end flag is taken only
 * as the next step of the sequence, and a SYNC far off the sequence is rejected unless
 * SW_COUNTER_RESYNC in-sequence ones follow (a restarted plant). */
static void test_ctrlside_sync_window(void **state)
{
    (void)state;
    sc_host c;
    sc_host_init(&c, 6, 0.002);
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f;
    sw_result r;
    for (int k = 100; k < 110; k++) {
        sw_pack_sync(&tx, &f, (uint16_t)k);
        assert_int_equal(sc_host_rx(&c, &f, &r), 1);
    }
    /* a forger with a valid CRC and the right counter, but a far step: no end, no step */
    sw_tx forge = tx;
    sw_pack_sync_flags(&forge, &f, 60000, SW_SYNC_FLAG_END);
    assert_int_equal(sc_host_rx(&c, &f, &r), 0);
    assert_int_equal(r, SW_REJ_COUNTER);
    assert_false(c.port.ended);
    forge = tx;
    sw_pack_sync(&forge, &f, 40000); /* a step jump would end a lockstep controller */
    assert_int_equal(sc_host_rx(&c, &f, &r), 0);
    assert_int_equal(c.step, 109);
    /* a stale SYNC (an old step, replayed) changes nothing either */
    forge = tx;
    sw_pack_sync(&forge, &f, 105);
    assert_int_equal(sc_host_rx(&c, &f, &r), 0);
    assert_int_equal(c.step, 109);
    /* the real next step is still taken: the rejected ones moved nothing */
    sw_pack_sync(&tx, &f, 110);
    assert_int_equal(sc_host_rx(&c, &f, &r), 1);
    assert_int_equal(c.step, 110);
    /* a restarted plant: steps from 0 again, taken after SW_COUNTER_RESYNC of them */
    sw_tx fresh;
    sw_tx_init(&fresh);
    int taken = 0;
    for (int k = 0; k < 6; k++) {
        sw_pack_sync(&fresh, &f, (uint16_t)k);
        taken += sc_host_rx(&c, &f, &r);
    }
    assert_true(taken >= 1);
    assert_int_equal(c.step, 5);
    /* the real end: the next step, with the end flag */
    sw_pack_sync_flags(&fresh, &f, 6, SW_SYNC_FLAG_END);
    assert_int_equal(sc_host_rx(&c, &f, &r), 0);
    assert_int_equal(r, SW_OK);
    assert_true(c.port.ended);
}

/* A peer silent past its timeout is a new peer: after a command timeout a restarted
 * command source's first NAV_CMD (its counter from 0, START set) is accepted; after a
 * sensor timeout a restarted plant's first SYNC is taken at once.  A SYNC repeating the
 * last step is the plant asking for the answer again (2), not a new period. */
static void test_ctrlside_restarted_peers(void **state)
{
    (void)state;
    sc_host c;
    sc_host_init(&c, 6, 0.002);
    sw_tx src, plant;
    sw_tx_init(&src);
    sw_tx_init(&plant);
    sw_frame f, out[SC_PORT_MAX_TX];
    sw_result r;
    sc_input in;
    sc_output o;
    memset(&o, 0, sizeof o);
    for (int k = 0; k < 7; k++) { /* the source's counter ends at 6 */
        sw_pack_nav_cmd(&src, &f, 0.0f, 0.1f, k == 0 ? SW_NAV_FLAG_START : 0);
        sc_host_rx(&c, &f, &r);
        assert_int_equal(r, SW_OK);
    }
    sc_host_input(&c, &in);
    sc_host_output(&c, &o, &in, false, out); /* no fault yet */
    /* without a timeout, a restarted source (counter 0: 10 behind) is refused */
    sw_tx fresh;
    sw_tx_init(&fresh);
    sw_pack_nav_cmd(&fresh, &f, 0.0f, 0.1f, SW_NAV_FLAG_START);
    sc_host_rx(&c, &f, &r);
    assert_int_equal(r, SW_REJ_COUNTER);
    /* the command times out: its sequence is forgotten, the next first frame is taken */
    o.faults = SC_FAULT_CMD_TIMEOUT;
    sc_host_output(&c, &o, &in, false, out);
    sw_tx_init(&fresh);
    sw_pack_nav_cmd(&fresh, &f, 0.0f, 0.1f, SW_NAV_FLAG_START);
    sc_host_rx(&c, &f, &r);
    assert_int_equal(r, SW_OK);
    sc_host_input(&c, &in);
    assert_true(in.start);
    /* the plant: steps 500.., then the same step again is a repeat request */
    for (int k = 500; k < 505; k++) {
        sw_pack_sync(&plant, &f, (uint16_t)k);
        assert_int_equal(sc_host_rx(&c, &f, &r), 1);
    }
    sw_pack_sync(&plant, &f, 504);
    assert_int_equal(sc_host_rx(&c, &f, &r), 2);
    assert_int_equal(c.step, 504);
    /* a sensor timeout: a restarted plant's first SYNC (step 0, counter 0) is taken */
    o.faults = SC_FAULT_SENSOR_TIMEOUT;
    sc_host_output(&c, &o, &in, false, out);
    sw_tx_init(&plant);
    sw_pack_sync(&plant, &f, 0);
    assert_int_equal(sc_host_rx(&c, &f, &r), 1);
    assert_int_equal(c.step, 0);
}

/* The fault layer on the in-memory bus: what it injects is what the receiver's checks
 * see (drops as counter gaps, corruption as CRC/length/id rejects, duplicates and
 * replays as counter rejects), no corrupted frame is ever accepted with a changed
 * meaning, and the same seed gives the same faults. */
static void fault_run(const char *spec, sw_counts *rx_n, sb_fault_counts *fc, uint32_t *sum)
{
    sb_bus *a, *b;
    assert_int_equal(sb_mem_pair(&a, &b, 1 << 16), 0);
    char err[256];
    a = sb_fault(a, spec, err, sizeof err);
    assert_non_null(a);
    sw_tx tx;
    sw_tx_init(&tx);
    sw_rx rx;
    sw_rx_init(&rx);
    *sum = 0;
    for (int k = 0; k < 4000; k++) {
        sw_frame f, g;
        sw_pack_joint(&tx, &f, (uint8_t)(k % 5), 0.001f * (float)(k % 1000), 0.0f);
        assert_int_equal(sb_send(a, &f), 0);
        assert_int_equal(sb_flush(a), 0);
        while (sb_recv(b, &g, 0) == 1) {
            sw_msg m;
            if (sw_rx_accept(&rx, &g, 5, &m) == SW_OK) {
                /* an accepted frame is one that was sent: its angle is one of the k's */
                const float v = m.u.joint.angle / 0.001f;
                assert_true(fabsf(v - (float)(int)(v + 0.5f)) < 0.01f);
                *sum = *sum * 31u + (uint32_t)(v + 0.5f);
            }
        }
    }
    *rx_n = rx.n;
    *fc = *sb_fault_get_counts(a);
    sb_close(a);
    sb_close(b);
}

static void test_fault_layer(void **state)
{
    (void)state;
    sw_counts n, n2;
    sb_fault_counts fc, fc2;
    uint32_t sum, sum2;
    fault_run("drop=0.1,seed=7", &n, &fc, &sum);
    /* 10 % of 4000: 400 +- 4 sigma (sigma = sqrt(4000 0.1 0.9) = 19) */
    assert_true(fc.dropped > 400 - 76 && fc.dropped < 400 + 76);
    assert_int_equal(n.ok + n.counter, 4000 - fc.dropped);
    fault_run("drop=0.1,seed=7", &n2, &fc2, &sum2); /* seeded: the same again */
    assert_true(fc2.dropped == fc.dropped && sum2 == sum && n2.ok == n.ok);
    fault_run("drop=0.1,seed=8", &n2, &fc2, &sum2);
    assert_true(fc2.dropped != fc.dropped || sum2 != sum);
    fault_run("corrupt=0.1,seed=3", &n, &fc, &sum);
    assert_true(fc.corrupted > 300);
    /* every flipped bit inside the CRC's cover is caught; a flip beyond the DLC is harmless */
    assert_true(n.crc + n.length + n.unknown_id > fc.corrupted / 2);
    fault_run("dup=0.2,replay=0.2:7,seed=4", &n, &fc, &sum);
    assert_true(fc.duplicated > 600 && fc.replayed > 600);
    assert_int_equal(n.ok, 4000); /* every original taken, no copy */
    assert_int_equal(n.counter, fc.duplicated + fc.replayed);
    fault_run("burst=0.01:0.001,seed=2", &n, &fc, &sum);
    assert_true(fc.bursts > 0);
    char err[256];
    sb_fault_spec fs;
    assert_int_equal(sb_fault_parse("drop=2", &fs, err, sizeof err), -1);
    assert_non_null(strstr(err, "drop"));
    assert_int_equal(sb_fault_parse("lose=0.1", &fs, err, sizeof err), -1);
    assert_non_null(strstr(err, "lose"));
    assert_int_equal(sb_fault_parse("delay=0.1", &fs, err, sizeof err), -1);
    assert_int_equal(sb_fault_parse("drop=0.01,burst=0.001:0.05,stall=3:1,kill=9,seed=5", &fs, err, sizeof err), 0);
    assert_true(fs.burst_s == 0.05 && fs.stall_len_s == 1.0 && fs.kill_s == 9.0 && fs.seed == 5);
}


/* ---- receive times ------------------------------------------------------------------ */

static void sleep_ns(int64_t ns)
{
    struct timespec ts = { (time_t)(ns / 1000000000LL), (long)(ns % 1000000000LL) };
    while (nanosleep(&ts, &ts) != 0) {
    }
}

static int64_t fake_ns;
static int64_t fake_clock(void *ctx)
{
    (void)ctx;
    return fake_ns;
}

/* In-memory: a frame's receive time is the sending end's clock at the send (here a
 * clock of the test's own), whenever it is read; through the fault layer too; without a
 * clock of its own, the monotonic clock at the send.  An FD frame too long for a classic
 * one reads as identifier 0x7FF with its first 8 bytes (sb_fd_to_classic). */
static void test_rx_times_mem(void **state)
{
    (void)state;
    sb_bus *a, *b;
    assert_int_equal(sb_mem_pair(&a, &b, 16), 0);
    sb_mem_set_clock(a, fake_clock, NULL);
    char err[256];
    b = sb_fault(b, "drop=0", err, sizeof err); /* the reader's end wrapped: times pass through */
    assert_non_null(b);
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f, g;
    const int64_t at[3] = { 1000, 2000000, 7000000123LL };
    for (int i = 0; i < 3; i++) {
        fake_ns = at[i];
        sw_pack_sync(&tx, &f, (uint16_t)i);
        assert_int_equal(sb_send(a, &f), 0);
    }
    fake_ns = 9000000000LL; /* read later: the times stay those of the sends */
    for (int i = 0; i < 3; i++) {
        int64_t t = -1;
        assert_int_equal(sb_recv_at(b, &g, &t, 0), 1);
        assert_int_equal(g.data[2], i);
        assert_true(t == at[i]);
    }
    /* the other way, the default clock: the monotonic time of the send */
    const int64_t t0 = sb_now_ns();
    assert_int_equal(sb_send(b, &f), 0);
    const int64_t t1 = sb_now_ns();
    sleep_ns(20000000LL);
    int64_t t = -1;
    assert_int_equal(sb_recv_at(a, &g, &t, 0), 1);
    assert_true(t >= t0 && t <= t1);
    /* FD frames: a long one as a classic frame of identifier 0x7FF, its first 8 bytes */
    assert_int_equal(sb_enable_fd(a), 0);
    sw_fdframe h;
    memset(&h, 0, sizeof h);
    h.id = 0x123;
    h.len = 12;
    h.flags = SW_FD_FDF;
    for (int i = 0; i < 12; i++) h.data[i] = (uint8_t)(i + 1);
    fake_ns = 42;
    assert_int_equal(sb_send_fd(a, &h), 0);
    h.len = 3;
    assert_int_equal(sb_send_fd(a, &h), 0);
    assert_int_equal(sb_recv_at(b, &g, &t, 0), 1);
    assert_int_equal(g.id, 0x7FF);
    assert_int_equal(g.dlc, 8);
    assert_int_equal(g.data[7], 8);
    assert_true(t == 42);
    assert_int_equal(sb_recv(b, &g, 0), 1);
    assert_int_equal(g.id, 0x123);
    assert_int_equal(g.dlc, 3);
    assert_int_equal(g.data[2], 3);
    assert_int_equal(g.data[3], 0);
    sb_close(a);
    sb_close(b);
}

/* LCM (udpm, ttl=0): a batch read QUEUED_NS after it was published carries the time it
 * arrived (lcm_recv_buf_t.recv_utime, the kernel's SO_TIMESTAMP), not the read: not
 * before the publish began (less CONV_NS), within SLACK_NS after it ended, at least
 * QUEUED_NS - SLACK_NS before the read. */
#define QUEUED_NS 100000000LL /* the batch waits 100 ms in the socket before it is read */
#define SLACK_NS 20000000LL   /* loopback delivery on a loaded host                     */
#define CONV_NS 1000000LL     /* the realtime-to-monotonic conversion and SO_TIMESTAMP's
                                 microseconds (both well below this)                   */
static void test_rx_times_lcm(void **state)
{
    (void)state;
    char err[512], url[96];
    snprintf(url, sizeof url, "lcm:udpm://239.255.76.67:%d?ttl=0", 40000 + (int)((getpid() + 7) % 20000));
    sb_bus *a = sb_open(url, err, sizeof err), *b = sb_open(url, err, sizeof err);
    assert_non_null(a);
    assert_non_null(b);
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f, g;
    sw_pack_sync(&tx, &f, 7);
    assert_int_equal(sb_send(a, &f), 0);
    sw_pack_sync(&tx, &f, 8);
    assert_int_equal(sb_send(a, &f), 0);
    const int64_t t_pub = sb_now_ns();
    assert_int_equal(sb_flush(a), 0);
    const int64_t t_sent = sb_now_ns();
    sleep_ns(QUEUED_NS);
    for (int i = 0; i < 2; i++) {
        int64_t t = 0;
        assert_int_equal(sb_recv_at(b, &g, &t, 1000000), 1);
        const int64_t t_read = sb_now_ns();
        assert_int_equal(g.data[2], 7 + i);
        assert_true(t >= t_pub - CONV_NS && t <= t_sent + SLACK_NS);
        assert_true(t_read - t >= QUEUED_NS - SLACK_NS);
    }
    sb_close(a);
    sb_close(b);
}

/* The controller's timeouts count from the receive times: a period whose sensor frames
 * all arrived 30 ms before it is computed (the sensor timeout 20 ms, sc_config_default)
 * reports the sensor timeout and safe-stops, while the same frames without their times
 * (arriving at the period's time, as before) do not; frames stamped 10 ms back are fresh;
 * a time after the period's is stale at once; the input is stamped as the port's last
 * frame was. */
#define NL 6 /* links: 5 joints */
static void feed_period(sc_host *c, sw_tx *tx, bool stamped, uint32_t t_rx, bool start)
{
    sw_frame f[NL + 3];
    int n = 0;
    for (int j = 0; j < NL - 1; j++) sw_pack_joint(tx, &f[n++], (uint8_t)j, 0.0f, 0.0f);
    sw_pack_imu(tx, &f[n++], 0.0f, 0.0f);
    sw_pack_body_vel(tx, &f[n++], 0.0f, 0.0f);
    sw_pack_nav_cmd(tx, &f[n++], 0.0f, 0.1f, start ? SW_NAV_FLAG_START : 0);
    for (int i = 0; i < n; i++) {
        sw_result r;
        if (stamped) sc_host_rx_at(c, &f[i], t_rx, &r);
        else sc_host_rx(c, &f[i], &r);
        assert_int_equal(r, SW_OK);
    }
}

static void run_stamped(bool stamped, uint32_t age_us, sc_output *o, sc_input *last)
{
    sc_config cfg;
    sc_config_default(&cfg, NL);
    sc_ctrl ctrl;
    assert_int_equal(sc_init(&ctrl, &cfg), SC_OK);
    sc_host c;
    sc_host_init(&c, NL, 0.002);
    sw_tx tx;
    sw_tx_init(&tx);
    sc_input in;
    uint32_t t = 1000000u;
    for (int k = 0; k < 20; k++, t += 2000u) { /* running, frames 1 ms before each period */
        feed_period(&c, &tx, true, t - 1000u, k == 0);
        sc_host_input(&c, &in);
        in.t_us = t;
        sc_step(&ctrl, &in, o);
    }
    assert_int_equal(o->mode, SC_MODE_RUNNING);
    /* the next period computed 40 ms on, on frames that arrived age_us before it */
    t += 40000u;
    feed_period(&c, &tx, stamped, t - age_us, false);
    sc_host_input(&c, &in);
    in.t_us = t;
    sc_step(&ctrl, &in, o);
    *last = in;
}

static void test_rx_times_supervisor(void **state)
{
    (void)state;
    sc_output o;
    sc_input in;
    run_stamped(true, 30000u, &o, &in); /* queued 30 ms: stale */
    assert_true((o.faults & SC_FAULT_SENSOR_TIMEOUT) != 0u);
    assert_int_equal(o.mode, SC_MODE_SAFE_STOP);
    assert_true(in.rx_stamped);
    assert_true(in.t_rx_joint[4] == in.t_us - 30000u && in.t_rx_in[1] == in.t_us - 30000u);
    run_stamped(false, 30000u, &o, &in); /* the same frames, judged when read: fresh */
    assert_true((o.faults & SC_FAULT_SENSOR_TIMEOUT) == 0u);
    assert_int_equal(o.mode, SC_MODE_RUNNING);
    assert_true(!in.rx_stamped);
    run_stamped(true, 10000u, &o, &in); /* 10 ms: within the timeout */
    assert_true((o.faults & SC_FAULT_SENSOR_TIMEOUT) == 0u);
    assert_int_equal(o.mode, SC_MODE_RUNNING);
    run_stamped(true, (uint32_t)-5000, &o, &in); /* stamped 5 ms after the period: stale */
    assert_true((o.faults & SC_FAULT_SENSOR_TIMEOUT) != 0u);
    assert_int_equal(o.mode, SC_MODE_SAFE_STOP);
    /* the input is stamped as the port's last frame was */
    sc_host c;
    sc_host_init(&c, NL, 0.002);
    sw_tx tx;
    sw_tx_init(&tx);
    sw_frame f;
    sw_pack_imu(&tx, &f, 0.0f, 0.0f);
    sc_host_rx_at(&c, &f, 456u, NULL);
    sc_host_input(&c, &in);
    assert_true(in.rx_stamped && in.t_rx_in[0] == 456u && in.fresh == SC_IN_IMU);
    sw_pack_imu(&tx, &f, 0.0f, 0.0f);
    sc_host_rx(&c, &f, NULL);
    sc_host_input(&c, &in);
    assert_true(!in.rx_stamped && in.fresh == SC_IN_IMU);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mem_pair),
        cmocka_unit_test(test_send_recv_many),
        cmocka_unit_test(test_spec_rules),
        cmocka_unit_test(test_can_errors_say_what_to_do),
        cmocka_unit_test(test_lcm_two_nodes),
        cmocka_unit_test(test_ctrlside_steps),
        cmocka_unit_test(test_ctrlside_waits_for_command),
        cmocka_unit_test(test_ctrlside_sync_window),
        cmocka_unit_test(test_ctrlside_restarted_peers),
        cmocka_unit_test(test_lcm_replayed_batches_dropped),
        cmocka_unit_test(test_fault_layer),
        cmocka_unit_test(test_rx_times_mem),
        cmocka_unit_test(test_rx_times_lcm),
        cmocka_unit_test(test_rx_times_supervisor),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
