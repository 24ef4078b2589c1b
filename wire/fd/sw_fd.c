/* sw_fd.c: the CAN FD layout's packed frames (contract in sw_fd.h, docs/wire.md). */
#include "snakewire/sw_fd.h"

#include <string.h>

/* ---- CRC-16/CCITT-FALSE ---------------------------------------------------- */

uint16_t sw_crc16_update(uint16_t crc_in, const uint8_t *p, size_t n)
{
    uint16_t crc = crc_in;
    for (size_t i = 0; i < n; i++) {
        crc ^= (uint16_t)((uint16_t)p[i] << 8);
        for (int b = 0; b < 8; b++)
            crc = (uint16_t)((crc & 0x8000u) ? (uint16_t)(crc << 1) ^ 0x1021u : (uint16_t)(crc << 1));
    }
    return crc;
}

uint16_t sw_crc16(const uint8_t *p, size_t n)
{
    return sw_crc16_update(0xFFFFu, p, n);
}

uint16_t sw_fd_frame_crc(const sw_fdframe *f)
{
    const uint8_t id[2] = { (uint8_t)(f->id & 0xFFu), (uint8_t)(f->id >> 8) };
    uint16_t crc = sw_crc16_update(0xFFFFu, id, 2);
    if (f->len > 2u)
        crc = sw_crc16_update(crc, &f->data[2], (size_t)(f->len - 2u));
    return crc;
}

/* ---- lengths and the frame table ------------------------------------------- */

static const uint8_t fd_lens[16] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64 };

uint8_t sw_fd_len(unsigned n)
{
    for (int i = 0; i < 16; i++)
        if (fd_lens[i] >= n)
            return fd_lens[i];
    return 0;
}

int sw_fd_dlc_code(unsigned len)
{
    for (int i = 0; i < 16; i++)
        if (fd_lens[i] == len)
            return i;
    return -1;
}

uint8_t sw_fd_joint_groups(uint8_t nj)
{
    return (uint8_t)((nj + SW_FD_JOINTS_PER_FRAME - 1u) / SW_FD_JOINTS_PER_FRAME);
}

uint8_t sw_fd_torque_groups(uint8_t nj)
{
    return (uint8_t)((nj + SW_FD_TORQUE_PER_FRAME - 1u) / SW_FD_TORQUE_PER_FRAME);
}

bool sw_fd_is_packed(uint16_t id)
{
    return (id >= SW_FD_ID_JOINTS_BASE && id < SW_FD_ID_JOINTS_BASE + SW_FD_JOINT_GROUPS) ||
           (id >= SW_FD_ID_TORQUE_BASE && id < SW_FD_ID_TORQUE_BASE + SW_FD_TORQUE_GROUPS);
}

/* Slot, kind, first joint and joint count of a packed id on this robot; -1 if none. */
static int fd_entry(uint16_t id, uint8_t nj, bool *joints, unsigned *first, unsigned *k)
{
    unsigned per, g;
    int slot;
    if (nj > SW_MAX_JOINTS)
        nj = SW_MAX_JOINTS;
    if (id >= SW_FD_ID_JOINTS_BASE && id < SW_FD_ID_JOINTS_BASE + SW_FD_JOINT_GROUPS) {
        g = id - SW_FD_ID_JOINTS_BASE;
        per = SW_FD_JOINTS_PER_FRAME;
        *joints = true;
        slot = (int)g;
    } else if (id >= SW_FD_ID_TORQUE_BASE && id < SW_FD_ID_TORQUE_BASE + SW_FD_TORQUE_GROUPS) {
        g = id - SW_FD_ID_TORQUE_BASE;
        per = SW_FD_TORQUE_PER_FRAME;
        *joints = false;
        slot = (int)(SW_FD_JOINT_GROUPS + g);
    } else {
        return -1;
    }
    *first = g * per;
    if (*first >= nj)
        return -1;
    *k = nj - *first < per ? nj - *first : per;
    return slot;
}

uint8_t sw_fd_packed_len(uint16_t id, uint8_t nj)
{
    bool joints;
    unsigned first, k;
    if (fd_entry(id, nj, &joints, &first, &k) < 0)
        return 0;
    return sw_fd_len(SW_FD_HEADER + (joints ? 4u : 2u) * k);
}

/* ---- scaled integers (as sw_wire.c) ------------------------------------------ */

static void put16(uint8_t *p, int32_t v)
{
    uint16_t u = (uint16_t)v;
    p[0] = (uint8_t)(u & 0xFFu);
    p[1] = (uint8_t)(u >> 8);
}

static int16_t get16(const uint8_t *p)
{
    return (int16_t)(uint16_t)(p[0] | ((uint16_t)p[1] << 8));
}

static int32_t round_f(float x)
{
    return x >= 0.0f ? (int32_t)(x + 0.5f) : -(int32_t)(-x + 0.5f);
}

static int32_t scale(float x, float res, float max)
{
    if (!(x == x))
        return 0;
    int32_t lim = round_f(max / res);
    if (x > max)
        return lim;
    if (x < -max)
        return -lim;
    int32_t r = round_f(x / res);
    return r > lim ? lim : (r < -lim ? -lim : r);
}

static bool in_range(int16_t raw, float res, float max)
{
    int32_t lim = round_f(max / res);
    return raw >= -lim && raw <= lim;
}

/* ---- transmit ---------------------------------------------------------------- */

void sw_fd_tx_init(sw_fd_tx *tx)
{
    memset(tx, 0, sizeof *tx);
}

static void fd_protect(sw_fd_tx *tx, sw_fdframe *f, int slot)
{
    uint8_t ctr = 0;
    if (slot >= 0) {
        ctr = tx->next[slot];
        tx->next[slot] = (uint8_t)((ctr + 1u) & 0x0Fu);
    }
    f->data[2] = ctr; /* reserved bits 7:4 are 0 */
    uint16_t crc = sw_fd_frame_crc(f);
    f->data[0] = (uint8_t)(crc & 0xFFu);
    f->data[1] = (uint8_t)(crc >> 8);
}

static void fd_start(sw_fdframe *f, uint16_t id, unsigned payload)
{
    memset(f, 0, sizeof *f);
    f->id = id;
    f->len = sw_fd_len(SW_FD_HEADER + payload);
    f->flags = SW_FD_FDF | SW_FD_BRS;
}

void sw_fd_pack_joints(sw_fd_tx *tx, sw_fdframe *f, uint8_t group, const float *angle,
                       const float *rate, uint8_t k)
{
    if (k > SW_FD_JOINTS_PER_FRAME)
        k = SW_FD_JOINTS_PER_FRAME;
    if (group >= SW_FD_JOINT_GROUPS)
        group = SW_FD_JOINT_GROUPS - 1u;
    fd_start(f, (uint16_t)(SW_FD_ID_JOINTS_BASE + group), 4u * k);
    for (unsigned i = 0; i < k; i++) {
        put16(&f->data[SW_FD_HEADER + 4u * i], scale(angle[i], SW_RES_ANGLE, SW_MAX_ANGLE));
        put16(&f->data[SW_FD_HEADER + 4u * i + 2u], scale(rate[i], SW_RES_RATE, SW_MAX_RATE));
    }
    fd_protect(tx, f, (int)group);
}

void sw_fd_pack_torque(sw_fd_tx *tx, sw_fdframe *f, uint8_t group, const float *tau, uint8_t k)
{
    if (k > SW_FD_TORQUE_PER_FRAME)
        k = SW_FD_TORQUE_PER_FRAME;
    if (group >= SW_FD_TORQUE_GROUPS)
        group = SW_FD_TORQUE_GROUPS - 1u;
    fd_start(f, (uint16_t)(SW_FD_ID_TORQUE_BASE + group), 2u * k);
    for (unsigned i = 0; i < k; i++)
        put16(&f->data[SW_FD_HEADER + 2u * i], scale(tau[i], SW_RES_TORQUE, SW_MAX_TORQUE));
    fd_protect(tx, f, (int)(SW_FD_JOINT_GROUPS + group));
}

/* ---- receive ----------------------------------------------------------------- */

void sw_fd_rx_init(sw_fd_rx *rx)
{
    memset(rx, 0, sizeof *rx);
}

void sw_fd_rx_forget_all(sw_fd_rx *rx)
{
    memset(rx->seen, 0, sizeof rx->seen);
    memset(rx->cand_n, 0, sizeof rx->cand_n);
}

static sw_result count(sw_fd_rx *rx, sw_result r)
{
    switch (r) {
    case SW_OK: rx->n.ok++; break;
    case SW_REJ_UNKNOWN_ID: rx->n.unknown_id++; break;
    case SW_REJ_LENGTH: rx->n.length++; break;
    case SW_REJ_CRC: rx->n.crc++; break;
    case SW_REJ_COUNTER: rx->n.counter++; break;
    case SW_REJ_RANGE: rx->n.range++; break;
    }
    return r;
}

/* The alive-counter window of the classic receiver (sw_wire.c, counter_accept; its
 * contract in sw_wire.h at SW_COUNTER_WINDOW), for the packed frames' slots. */
static bool counter_accept(sw_fd_rx *rx, int s, uint8_t ctr)
{
    const uint8_t delta = (uint8_t)((ctr - rx->last[s]) & 0x0Fu);
    const unsigned ahead = (unsigned)delta - 1u; /* 0 wraps to a large value */
    bool take = (rx->seen[s] == 0u) || (ahead < SW_COUNTER_WINDOW);
    if (!take && (delta != 0u)) {
        const bool next = (rx->cand_n[s] != 0u) && (ctr == (uint8_t)((rx->cand[s] + 1u) & 0x0Fu));
        rx->cand_n[s] = next ? (uint8_t)(rx->cand_n[s] + 1u) : 1u;
        rx->cand[s] = ctr;
        take = rx->cand_n[s] >= SW_COUNTER_RESYNC;
    }
    if (take) {
        rx->seen[s] = 1u;
        rx->last[s] = ctr;
        rx->cand_n[s] = 0u;
    }
    return take;
}

sw_result sw_fd_rx_accept(sw_fd_rx *rx, const sw_fdframe *f, uint8_t nj, sw_fdmsg *m)
{
    bool joints;
    unsigned first, k;
    const int s = fd_entry(f->id, nj, &joints, &first, &k);
    if (s < 0)
        return count(rx, SW_REJ_UNKNOWN_ID);
    const unsigned used = SW_FD_HEADER + (joints ? 4u : 2u) * k;
    if (!(f->flags & SW_FD_FDF) || f->len != sw_fd_len(used))
        return count(rx, SW_REJ_LENGTH);
    const uint16_t crc = (uint16_t)(f->data[0] | ((uint16_t)f->data[1] << 8));
    if (crc != sw_fd_frame_crc(f))
        return count(rx, SW_REJ_CRC);
    /* range: reserved bits, padding, every signal; m is filled only when all pass */
    bool ok = (f->data[2] & 0xF0u) == 0u;
    for (unsigned i = used; i < f->len; i++)
        ok = ok && f->data[i] == 0u;
    for (unsigned i = 0; ok && i < k; i++) {
        if (joints) {
            const int16_t a = get16(&f->data[SW_FD_HEADER + 4u * i]);
            const int16_t r = get16(&f->data[SW_FD_HEADER + 4u * i + 2u]);
            ok = in_range(a, SW_RES_ANGLE, SW_MAX_ANGLE) && in_range(r, SW_RES_RATE, SW_MAX_RATE);
        } else {
            ok = in_range(get16(&f->data[SW_FD_HEADER + 2u * i]), SW_RES_TORQUE, SW_MAX_TORQUE);
        }
    }
    if (!ok)
        return count(rx, SW_REJ_RANGE);
    if (!counter_accept(rx, s, (uint8_t)(f->data[2] & 0x0Fu)))
        return count(rx, SW_REJ_COUNTER);
    memset(m, 0, sizeof *m);
    m->type = joints ? SW_FD_T_JOINTS : SW_FD_T_TORQUE;
    m->group = (uint8_t)(joints ? f->id - SW_FD_ID_JOINTS_BASE : f->id - SW_FD_ID_TORQUE_BASE);
    m->first = (uint8_t)first;
    m->n = (uint8_t)k;
    m->counter = (uint8_t)(f->data[2] & 0x0Fu);
    for (unsigned i = 0; i < k; i++) {
        if (joints) {
            m->a[i] = (float)get16(&f->data[SW_FD_HEADER + 4u * i]) * SW_RES_ANGLE;
            m->b[i] = (float)get16(&f->data[SW_FD_HEADER + 4u * i + 2u]) * SW_RES_RATE;
        } else {
            m->a[i] = (float)get16(&f->data[SW_FD_HEADER + 2u * i]) * SW_RES_TORQUE;
        }
    }
    return count(rx, SW_OK);
}
