/* libFuzzer target: the controller's bus port (firmware_ctrl/src/sc_port.c, sc_port_rx and
 * sc_port_input) on a sequence of frames.  Records of 12 bytes: a mode byte, then either a
 * raw frame (id, dlc, 8 bytes) or values that the plant's packers turn into a well-formed
 * frame (with its own counters: most are accepted), optionally damaged in one byte.
 * What must hold for every frame: exactly one verdict counted; a rejected frame changes
 * nothing of the port but the rejection counters and the resynchronisation candidates
 * (docs/wire.md, "Receiver checks"); the input handed to the controller holds only
 * finite values within the signals' ranges. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "snakectl/sc_port.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define CHECK(c) do { if (!(c)) abort(); } while (0)

static uint32_t total(const sw_counts *c)
{
    return c->ok + c->unknown_id + c->length + c->crc + c->counter + c->range;
}

static void build(sw_tx *tx, const uint8_t *r, uint8_t nj, sw_frame *f)
{
    float a, b;
    memcpy(&a, r + 2, 4);
    memcpy(&b, r + 6, 4);
    uint8_t k = r[1];
    if (a != a) a = 0.0f;
    switch (r[0] % 6) {
    case 1: sw_pack_nav_cmd(tx, f, a, b, k & 3); break;
    case 2: sw_pack_sync_flags(tx, f, (uint16_t)(r[2] | (r[3] << 8)), (k & 0x30) == 0x30); break;
    case 3: sw_pack_imu(tx, f, a, b); break;
    case 4: sw_pack_body_vel(tx, f, a, b); break;
    default: sw_pack_joint(tx, f, (uint8_t)(k % nj), a, b); break;
    }
    if (r[10] & 0x80) f->data[r[10] & 7] ^= r[11]; /* one damaged byte */
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) return 0;
    const uint8_t links = (uint8_t)(2 + data[0] % 16), nj = (uint8_t)(links - 1);
    static sc_port p, before;
    memset(&p, 0, sizeof p);
    sc_port_init(&p, links, 50);
    sw_tx tx;
    sw_tx_init(&tx);
    for (size_t at = 1; at + 12 <= size; at += 12) {
        const uint8_t *r = data + at;
        sw_frame f;
        memset(&f, 0, sizeof f);
        if (r[0] < 0x40) { /* raw */
            f.id = (uint16_t)((r[1] | (r[2] << 8)) & 0x7FF);
            f.dlc = (uint8_t)(r[3] % 9);
            memcpy(f.data, r + 4, 8);
        } else {
            build(&tx, r, nj, &f);
        }
        memcpy(&before, &p, sizeof p);
        sw_result v = sc_port_rx(&p, &f);
        CHECK(total(&p.rx.n) == total(&before.rx.n) + 1);
        if (v != SW_OK) {
            /* what a rejection may change: its counter, the resync candidates */
            before.rx.n = p.rx.n;
            memcpy(before.rx.cand, p.rx.cand, sizeof p.rx.cand);
            memcpy(before.rx.cand_n, p.rx.cand_n, sizeof p.rx.cand_n);
            before.sync_cand = p.sync_cand;
            before.sync_cand_n = p.sync_cand_n;
            CHECK(memcmp(&before, &p, sizeof p) == 0);
        }
        if (r[0] == 0x3F || r[0] == 0xFF) {
            sc_input in;
            sc_port_input(&p, &in);
            CHECK(isfinite(in.heading_cmd) && isfinite(in.speed_cmd) && isfinite(in.imu_yaw) &&
                  isfinite(in.imu_rate) && isfinite(in.vel[0]) && isfinite(in.vel[1]));
            CHECK(fabsf(in.heading_cmd) <= SW_MAX_HEADING && in.speed_cmd >= 0.0f &&
                  in.speed_cmd <= SW_MAX_SPEED);
            for (int j = 0; j < nj; j++)
                CHECK(isfinite(in.phi[j]) && fabsf(in.phi[j]) <= SW_MAX_ANGLE * 1.0001f &&
                      isfinite(in.phi_rate[j]) && fabsf(in.phi_rate[j]) <= SW_MAX_RATE * 1.0001f);
        }
    }
    return 0;
}
