/* libFuzzer target: the CAN frame codec (wire/src/sw_wire.c).  Each input is a list of
 * 12-byte records; each record is used twice:
 *  - as a frame (id 2 bytes, dlc, 8 data bytes; the last byte unused): sw_unpack and
 *    sw_rx_accept must not crash, sw_rx_accept counts exactly one verdict, and a frame
 *    that sw_unpack accepts packs back from its decoded values to the same bytes
 *    (decode then encode is the identity on valid frames: bytes 1..dlc-1, then the CRC);
 *  - as values (two floats, a selector): every packer's frame is accepted by a fresh
 *    receiver (but a NaN telemetry value) and decodes to the value within half a count
 *    of its saturated value (encode then decode). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "snakewire/sw_wire.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define CHECK(c) do { if (!(c)) abort(); } while (0)

static uint32_t total(const sw_counts *c)
{
    return c->ok + c->unknown_id + c->length + c->crc + c->counter + c->range;
}

/* The frame packed again from m (the receiver's decoding of f), with f's counter. */
static void repack(const sw_frame *f, const sw_msg *m, uint8_t nj, sw_frame *g)
{
    sw_tx tx;
    sw_tx_init(&tx);
    int s = sw_slot(f->id);
    tx.next[s] = m->counter;
    switch (m->type) {
    case SW_T_NAV_CMD: sw_pack_nav_cmd(&tx, g, m->u.nav.heading, m->u.nav.speed, m->u.nav.flags); break;
    case SW_T_SYNC: sw_pack_sync_flags(&tx, g, m->u.sync.step, m->u.sync.flags); break;
    case SW_T_TORQUE: sw_pack_torque(&tx, g, m->index, m->u.torque.tau, m->u.torque.n); break;
    case SW_T_STATUS: sw_pack_status(&tx, g, m->u.status.mode, m->u.status.faults, m->u.status.step); break;
    case SW_T_REJECTS: {
        sw_counts c = { 0, m->u.rejects.unknown_id, m->u.rejects.length, m->u.rejects.crc,
                        m->u.rejects.counter, m->u.rejects.range };
        sw_pack_rejects(&tx, g, &c);
        break;
    }
    case SW_T_IMU: sw_pack_imu(&tx, g, m->u.imu.yaw, m->u.imu.rate); break;
    case SW_T_BODY_VEL: sw_pack_body_vel(&tx, g, m->u.vel.vx, m->u.vel.vy); break;
    case SW_T_JOINT: sw_pack_joint(&tx, g, m->index, m->u.joint.angle, m->u.joint.rate); break;
    case SW_T_TELEM: sw_pack_telem(&tx, g, m->index, m->u.telem.value); break;
    }
    (void)nj;
}

static float clampf(float x, float lo, float hi)
{
    return x != x ? 0.0f : x < lo ? lo : x > hi ? hi : x;
}

static void near(float got, float want, float res)
{
    CHECK(fabsf(got - want) <= 0.5f * res * 1.001f + 1e-6f * fabsf(want));
}

/* encode then decode */
static void values(const uint8_t *r, uint8_t nj)
{
    float a, b;
    memcpy(&a, r, 4);
    memcpy(&b, r + 4, 4);
    uint8_t sel = r[8], idx = r[9];
    sw_tx tx;
    sw_tx_init(&tx);
    sw_rx rx;
    sw_rx_init(&rx);
    sw_frame f;
    sw_msg m;
    switch (sel % 8) {
    case 0:
        sw_pack_nav_cmd(&tx, &f, a, b, idx & 3);
        CHECK(sw_rx_accept(&rx, &f, nj, &m) == SW_OK);
        near(m.u.nav.heading, clampf(a, -SW_MAX_HEADING, SW_MAX_HEADING), SW_RES_HEADING);
        near(m.u.nav.speed, clampf(b, 0.0f, SW_MAX_SPEED), SW_RES_SPEED);
        CHECK(m.u.nav.flags == (idx & 3));
        break;
    case 1:
        sw_pack_imu(&tx, &f, a, b);
        CHECK(sw_rx_accept(&rx, &f, nj, &m) == SW_OK);
        near(m.u.imu.rate, clampf(b, -SW_MAX_RATE, SW_MAX_RATE), SW_RES_RATE);
        CHECK(m.u.imu.yaw >= -3.1416f && m.u.imu.yaw < 3.1416f);
        if (a == a && fabsf(a) < 3.0f) near(m.u.imu.yaw, a, SW_RES_YAW);
        break;
    case 2:
        sw_pack_body_vel(&tx, &f, a, b);
        CHECK(sw_rx_accept(&rx, &f, nj, &m) == SW_OK);
        near(m.u.vel.vx, clampf(a, -SW_MAX_VEL, SW_MAX_VEL), SW_RES_VEL);
        near(m.u.vel.vy, clampf(b, -SW_MAX_VEL, SW_MAX_VEL), SW_RES_VEL);
        break;
    case 3:
        sw_pack_joint(&tx, &f, (uint8_t)(idx % nj), a, b);
        CHECK(sw_rx_accept(&rx, &f, nj, &m) == SW_OK);
        CHECK(m.type == SW_T_JOINT && m.index == idx % nj);
        near(m.u.joint.angle, clampf(a, -SW_MAX_ANGLE, SW_MAX_ANGLE), SW_RES_ANGLE);
        near(m.u.joint.rate, clampf(b, -SW_MAX_RATE, SW_MAX_RATE), SW_RES_RATE);
        break;
    case 4: {
        float tau[3] = { a, b, -a };
        uint8_t g = (uint8_t)(idx % sw_torque_groups(nj)), k = (uint8_t)(nj - 3 * g < 3 ? nj - 3 * g : 3);
        sw_pack_torque(&tx, &f, g, tau, k);
        CHECK(sw_rx_accept(&rx, &f, nj, &m) == SW_OK);
        CHECK(m.u.torque.n == k);
        for (int i = 0; i < k; i++) near(m.u.torque.tau[i], clampf(tau[i], -SW_MAX_TORQUE, SW_MAX_TORQUE), SW_RES_TORQUE);
        break;
    }
    case 5: {
        uint8_t i = (uint8_t)(idx % SW_TEL_COUNT(nj));
        sw_pack_telem(&tx, &f, i, a);
        sw_result v = sw_rx_accept(&rx, &f, nj, &m);
        if (a != a || a > 3.0e38f || a < -3.0e38f) CHECK(v == SW_REJ_RANGE);
        else CHECK(v == SW_OK && m.u.telem.value == a && m.index == i);
        break;
    }
    case 6: {
        uint16_t step;
        memcpy(&step, r, 2);
        sw_pack_sync_flags(&tx, &f, step, idx & 1);
        CHECK(sw_rx_accept(&rx, &f, nj, &m) == SW_OK);
        CHECK(m.u.sync.step == step && m.u.sync.flags == (idx & 1));
        break;
    }
    default:
        sw_pack_status(&tx, &f, (uint8_t)(idx % 3), r[0], (uint16_t)(r[1] | (r[2] << 8)));
        CHECK(sw_rx_accept(&rx, &f, nj, &m) == SW_OK);
        CHECK(m.u.status.mode == idx % 3 && m.u.status.faults == r[0]);
        break;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) return 0;
    const uint8_t nj = (uint8_t)(1 + data[0] % SW_MAX_JOINTS);
    sw_rx rx;
    sw_rx_init(&rx);
    for (size_t at = 1; at + 12 <= size; at += 12) {
        const uint8_t *r = data + at;
        sw_frame f;
        f.id = (uint16_t)((r[0] | (r[1] << 8)) & 0x7FF);
        f.dlc = (uint8_t)(r[2] % 9);
        memcpy(f.data, r + 3, 8);
        sw_msg m;
        sw_result u = sw_unpack(&f, nj, &m);
        if (u == SW_OK) {
            sw_frame g;
            repack(&f, &m, nj, &g);
            CHECK(g.id == f.id && g.dlc == f.dlc);
            CHECK(memcmp(g.data + 1, f.data + 1, (size_t)f.dlc - 1) == 0);
            CHECK(g.data[0] == sw_frame_crc(&g));
        }
        uint32_t before = total(&rx.n);
        sw_result v = sw_rx_accept(&rx, &f, nj, &m);
        CHECK(total(&rx.n) == before + 1);
        if (u != SW_OK) CHECK(v != SW_OK);
        values(r, nj);
    }
    return 0;
}
