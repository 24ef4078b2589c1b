/* sw_wire.c: CAN frame codec, E2E protection and receiver checks (docs/wire.md). */
#include "snakewire/sw_wire.h"
#include "sw_scale.h"

#include <string.h>

/* ---- CRC-8 SAE J1850 ----------------------------------------------------- */

/* MSB-first CRC with polynomial x^8 + x^4 + x^3 + x^2 + 1 (0x1D).  The MCU build takes
 * the bitwise loop (8 shifts per byte; a table would be 256 bytes of flash for a 6-byte
 * frame); the host build defines SW_CRC_TABLE (wire/module.mk) and takes one lookup per
 * byte in sw_crc8_table, T[i] = the bitwise CRC register after 8 shifts of i.  Both give
 * the same value for every input (tests/test_wire.c compares them over random frames). */
#if defined(SW_CRC_TABLE) && SW_CRC_TABLE
static const uint8_t sw_crc8_table[256] = {
    0x00u, 0x1Du, 0x3Au, 0x27u, 0x74u, 0x69u, 0x4Eu, 0x53u, 0xE8u, 0xF5u, 0xD2u, 0xCFu,
    0x9Cu, 0x81u, 0xA6u, 0xBBu, 0xCDu, 0xD0u, 0xF7u, 0xEAu, 0xB9u, 0xA4u, 0x83u, 0x9Eu,
    0x25u, 0x38u, 0x1Fu, 0x02u, 0x51u, 0x4Cu, 0x6Bu, 0x76u, 0x87u, 0x9Au, 0xBDu, 0xA0u,
    0xF3u, 0xEEu, 0xC9u, 0xD4u, 0x6Fu, 0x72u, 0x55u, 0x48u, 0x1Bu, 0x06u, 0x21u, 0x3Cu,
    0x4Au, 0x57u, 0x70u, 0x6Du, 0x3Eu, 0x23u, 0x04u, 0x19u, 0xA2u, 0xBFu, 0x98u, 0x85u,
    0xD6u, 0xCBu, 0xECu, 0xF1u, 0x13u, 0x0Eu, 0x29u, 0x34u, 0x67u, 0x7Au, 0x5Du, 0x40u,
    0xFBu, 0xE6u, 0xC1u, 0xDCu, 0x8Fu, 0x92u, 0xB5u, 0xA8u, 0xDEu, 0xC3u, 0xE4u, 0xF9u,
    0xAAu, 0xB7u, 0x90u, 0x8Du, 0x36u, 0x2Bu, 0x0Cu, 0x11u, 0x42u, 0x5Fu, 0x78u, 0x65u,
    0x94u, 0x89u, 0xAEu, 0xB3u, 0xE0u, 0xFDu, 0xDAu, 0xC7u, 0x7Cu, 0x61u, 0x46u, 0x5Bu,
    0x08u, 0x15u, 0x32u, 0x2Fu, 0x59u, 0x44u, 0x63u, 0x7Eu, 0x2Du, 0x30u, 0x17u, 0x0Au,
    0xB1u, 0xACu, 0x8Bu, 0x96u, 0xC5u, 0xD8u, 0xFFu, 0xE2u, 0x26u, 0x3Bu, 0x1Cu, 0x01u,
    0x52u, 0x4Fu, 0x68u, 0x75u, 0xCEu, 0xD3u, 0xF4u, 0xE9u, 0xBAu, 0xA7u, 0x80u, 0x9Du,
    0xEBu, 0xF6u, 0xD1u, 0xCCu, 0x9Fu, 0x82u, 0xA5u, 0xB8u, 0x03u, 0x1Eu, 0x39u, 0x24u,
    0x77u, 0x6Au, 0x4Du, 0x50u, 0xA1u, 0xBCu, 0x9Bu, 0x86u, 0xD5u, 0xC8u, 0xEFu, 0xF2u,
    0x49u, 0x54u, 0x73u, 0x6Eu, 0x3Du, 0x20u, 0x07u, 0x1Au, 0x6Cu, 0x71u, 0x56u, 0x4Bu,
    0x18u, 0x05u, 0x22u, 0x3Fu, 0x84u, 0x99u, 0xBEu, 0xA3u, 0xF0u, 0xEDu, 0xCAu, 0xD7u,
    0x35u, 0x28u, 0x0Fu, 0x12u, 0x41u, 0x5Cu, 0x7Bu, 0x66u, 0xDDu, 0xC0u, 0xE7u, 0xFAu,
    0xA9u, 0xB4u, 0x93u, 0x8Eu, 0xF8u, 0xE5u, 0xC2u, 0xDFu, 0x8Cu, 0x91u, 0xB6u, 0xABu,
    0x10u, 0x0Du, 0x2Au, 0x37u, 0x64u, 0x79u, 0x5Eu, 0x43u, 0xB2u, 0xAFu, 0x88u, 0x95u,
    0xC6u, 0xDBu, 0xFCu, 0xE1u, 0x5Au, 0x47u, 0x60u, 0x7Du, 0x2Eu, 0x33u, 0x14u, 0x09u,
    0x7Fu, 0x62u, 0x45u, 0x58u, 0x0Bu, 0x16u, 0x31u, 0x2Cu, 0x97u, 0x8Au, 0xADu, 0xB0u,
    0xE3u, 0xFEu, 0xD9u, 0xC4u,
};

uint8_t sw_crc8_update(uint8_t crc_in, const uint8_t *p, size_t n)
{
    uint8_t crc = crc_in;
    for (size_t i = 0; i < n; i++) {
        crc = sw_crc8_table[(uint8_t)(crc ^ p[i])];
    }
    return crc;
}
#else
uint8_t sw_crc8_update(uint8_t crc_in, const uint8_t *p, size_t n)
{
    uint8_t crc = crc_in;
    for (size_t i = 0; i < n; i++) {
        crc ^= p[i];
        for (int b = 0; b < 8; b++)
            crc = (uint8_t)((crc & 0x80u) ? (uint8_t)(crc << 1) ^ 0x1Du : (uint8_t)(crc << 1));
    }
    return crc;
}
#endif

uint8_t sw_crc8(const uint8_t *p, size_t n)
{
    return (uint8_t)(sw_crc8_update(0xFFu, p, n) ^ 0xFFu);
}

/* E2E profile 1 style, data ID mode "both bytes": the 16-bit data ID (here the CAN
 * identifier) enters first, low byte then high byte, then the frame's bytes after
 * the CRC byte.  The host build runs the table unrolled over the frame's length (one
 * lookup per byte, no loop counter); frame_crc is what the packers and the receiver
 * inline, sw_frame_crc its public name. */
/* HOT: a function the host build inlines into its callers (the MCU build, which is
 * compiled for size without SW_CRC_TABLE, keeps one copy). */
#if defined(SW_CRC_TABLE) && SW_CRC_TABLE && defined(__GNUC__)
#define HOT __attribute__((always_inline)) inline
#else
#define HOT
#endif

#if defined(SW_CRC_TABLE) && SW_CRC_TABLE
/* One byte into the register: crc = T[crc ^ b]. */
static HOT void crc_step(uint8_t *crc, uint8_t b)
{
    *crc = sw_crc8_table[(uint8_t)(*crc ^ b)];
}

static HOT uint8_t frame_crc(const sw_frame *f)
{
    uint8_t crc = sw_crc8_table[(uint8_t)(0xFFu ^ (f->id & 0xFFu))];
    crc_step(&crc, (uint8_t)(f->id >> 8));
    const uint8_t *d = f->data;
    switch (f->dlc) {
    case 8: crc_step(&crc, d[1]); crc_step(&crc, d[2]); crc_step(&crc, d[3]); crc_step(&crc, d[4]);
            crc_step(&crc, d[5]); crc_step(&crc, d[6]); crc_step(&crc, d[7]); break;
    case 7: crc_step(&crc, d[1]); crc_step(&crc, d[2]); crc_step(&crc, d[3]); crc_step(&crc, d[4]);
            crc_step(&crc, d[5]); crc_step(&crc, d[6]); break;
    case 6: crc_step(&crc, d[1]); crc_step(&crc, d[2]); crc_step(&crc, d[3]); crc_step(&crc, d[4]);
            crc_step(&crc, d[5]); break;
    case 5: crc_step(&crc, d[1]); crc_step(&crc, d[2]); crc_step(&crc, d[3]); crc_step(&crc, d[4]); break;
    case 4: crc_step(&crc, d[1]); crc_step(&crc, d[2]); crc_step(&crc, d[3]); break;
    case 3: crc_step(&crc, d[1]); crc_step(&crc, d[2]); break;
    case 2: crc_step(&crc, d[1]); break;
    case 1: case 0: break;
    default: /* no classic frame: the bytes the general loop takes */
        for (uint8_t i = 1u; i < f->dlc; i++) crc_step(&crc, d[i]);
        break;
    }
    return (uint8_t)(crc ^ 0xFFu);
}
#else
static inline uint8_t frame_crc(const sw_frame *f)
{
    uint8_t id[2] = { (uint8_t)(f->id & 0xFFu), (uint8_t)(f->id >> 8) };
    uint8_t crc = sw_crc8_update(0xFFu, id, 2);
    if (f->dlc > 1)
        crc = sw_crc8_update(crc, &f->data[1], (size_t)(f->dlc - 1));
    return (uint8_t)(crc ^ 0xFFu);
}
#endif

uint8_t sw_frame_crc(const sw_frame *f)
{
    return frame_crc(f);
}

/* ---- frame table --------------------------------------------------------- */

/* Counter slots: the fixed frames, then torque groups, joints, telemetry. */
#define SLOT_NAV 0
#define SLOT_SYNC SW_SLOT_SYNC
#define SLOT_STATUS 2
#define SLOT_REJECTS 3
#define SLOT_IMU 4
#define SLOT_VEL 5
#define SLOT_TORQUE 6
#define SLOT_JOINT (SLOT_TORQUE + SW_MAX_TORQUE_GROUPS)
#define SLOT_TELEM (SLOT_JOINT + SW_MAX_JOINTS)

static inline int slot_of(uint16_t id)
{
    /* the joints first: most of the bus's frames */
    if (id >= SW_ID_JOINT_BASE && id < SW_ID_JOINT_BASE + SW_MAX_JOINTS)
        return SLOT_JOINT + (int)(id - SW_ID_JOINT_BASE);
    switch (id) {
    case SW_ID_NAV_CMD: return SLOT_NAV;
    case SW_ID_SYNC: return SLOT_SYNC;
    case SW_ID_STATUS: return SLOT_STATUS;
    case SW_ID_REJECTS: return SLOT_REJECTS;
    case SW_ID_IMU: return SLOT_IMU;
    case SW_ID_BODY_VEL: return SLOT_VEL;
    case SW_ID_TELEM: return SLOT_TELEM;
    default: break;
    }
    if (id >= SW_ID_TORQUE_BASE && id < SW_ID_TORQUE_BASE + SW_MAX_TORQUE_GROUPS)
        return SLOT_TORQUE + (int)(id - SW_ID_TORQUE_BASE);
    return -1;
}

int sw_slot(uint16_t id)
{
    return slot_of(id);
}

/* The DLC of the frame in counter slot s (-1: no slot), 0 when this robot has none. */
static uint8_t slot_dlc(int s, uint8_t n_joints)
{
    static const uint8_t fixed[SLOT_TORQUE] = { SW_DLC_NAV_CMD, SW_DLC_SYNC, SW_DLC_STATUS,
                                               SW_DLC_REJECTS, SW_DLC_IMU, SW_DLC_BODY_VEL };
    const unsigned nj = (n_joints > SW_MAX_JOINTS) ? SW_MAX_JOINTS : n_joints;
    uint8_t dlc = 0u;
    if (s < 0) {
        /* not in the frame table */
    } else if (s < SLOT_TORQUE) {
        dlc = fixed[s];
    } else if (s < SLOT_JOINT) {
        /* torque group g: k = min(3, J - 3g) joints, none past the robot's last */
        const unsigned first = (unsigned)(s - SLOT_TORQUE) * SW_TORQUE_PER_FRAME;
        if (first < nj) {
            const unsigned k = nj - first;
            dlc = (uint8_t)(2u + (2u * ((k > SW_TORQUE_PER_FRAME) ? SW_TORQUE_PER_FRAME : k)));
        }
    } else if (s < SLOT_TELEM) {
        dlc = ((unsigned)(s - SLOT_JOINT) < nj) ? SW_DLC_JOINT : 0u;
    } else {
        dlc = SW_DLC_TELEM;
    }
    return dlc;
}

uint8_t sw_dlc(uint16_t id, uint8_t n_joints)
{
    return slot_dlc(slot_of(id), n_joints);
}

/* ---- scaled integers ----------------------------------------------------- */

static void put16(uint8_t *p, int32_t v)
{
    uint16_t u = (uint16_t)v;
    p[0] = (uint8_t)(u & 0xFFu);
    p[1] = (uint8_t)(u >> 8);
}

static int16_t get16(const uint8_t *p)
{
    uint16_t u = (uint16_t)(p[0] | ((uint16_t)p[1] << 8));
    return (int16_t)u;
}

static uint16_t getu16(const uint8_t *p)
{
    return (uint16_t)(p[0] | ((uint16_t)p[1] << 8));
}

static bool in_range(int16_t raw, float res, float max)
{
    int32_t lim = round_f(max / res);
    return raw >= -lim && raw <= lim;
}

/* ---- transmit side ------------------------------------------------------- */

void sw_tx_init(sw_tx *tx)
{
    memset(tx, 0, sizeof *tx);
}

/* Sets the alive counter of slot s (-1: none, counter 0) and writes the CRC. */
static HOT void protect_slot(sw_tx *tx, sw_frame *f, int s)
{
    uint8_t ctr = 0;
    if (s >= 0) {
        ctr = tx->next[s];
        tx->next[s] = (uint8_t)((ctr + 1u) & 0x0Fu);
    }
    f->data[1] = (uint8_t)((f->data[1] & 0xF0u) | ctr);
    f->data[0] = frame_crc(f);
}

void sw_protect(sw_tx *tx, sw_frame *f)
{
    protect_slot(tx, f, slot_of(f->id));
}

/* f = identifier, length, flags nibble, every other byte zero (stores the compiler
 * merges, not a memset call: the library is built freestanding). */
static void start(sw_frame *f, uint16_t id, uint8_t dlc, uint8_t flags)
{
    static const sw_frame zero = { 0u, 0u, { 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u } };
    *f = zero;
    f->id = id;
    f->dlc = dlc;
    f->data[1] = (uint8_t)((flags & 0x0Fu) << 4);
}

void sw_pack_nav_cmd(sw_tx *tx, sw_frame *f, float heading, float speed, uint8_t flags)
{
    start(f, SW_ID_NAV_CMD, SW_DLC_NAV_CMD, flags & (SW_NAV_FLAG_START | SW_NAV_FLAG_STOP));
    put16(&f->data[2], scale(heading, SW_RES_HEADING, SW_MAX_HEADING));
    int32_t s = scale(speed, SW_RES_SPEED, SW_MAX_SPEED);
    put16(&f->data[4], s < 0 ? 0 : s);
    protect_slot(tx, f, SLOT_NAV);
}

void sw_pack_sync_flags(sw_tx *tx, sw_frame *f, uint16_t step, uint8_t flags)
{
    start(f, SW_ID_SYNC, SW_DLC_SYNC, flags & (SW_SYNC_FLAG_END | SW_SYNC_FLAG_CMD));
    put16(&f->data[2], step);
    protect_slot(tx, f, SLOT_SYNC);
}

void sw_pack_sync(sw_tx *tx, sw_frame *f, uint16_t step)
{
    sw_pack_sync_flags(tx, f, step, 0);
}

void sw_pack_torque(sw_tx *tx, sw_frame *f, uint8_t group, const float *tau, uint8_t k)
{
    if (k > SW_TORQUE_PER_FRAME)
        k = SW_TORQUE_PER_FRAME;
    start(f, (uint16_t)(SW_ID_TORQUE_BASE + group), (uint8_t)(2u + 2u * k), 0);
    for (uint8_t i = 0; i < k; i++)
        put16(&f->data[2 + 2 * i], scale(tau[i], SW_RES_TORQUE, SW_MAX_TORQUE));
    protect_slot(tx, f, group < SW_MAX_TORQUE_GROUPS ? SLOT_TORQUE + group : slot_of(f->id));
}

void sw_pack_status(sw_tx *tx, sw_frame *f, uint8_t mode, uint8_t faults, uint16_t step)
{
    start(f, SW_ID_STATUS, SW_DLC_STATUS, 0);
    f->data[2] = mode;
    f->data[3] = faults;
    put16(&f->data[4], step);
    protect_slot(tx, f, SLOT_STATUS);
}

static uint8_t sat8(uint32_t v)
{
    return v > 255u ? 255u : (uint8_t)v;
}

void sw_pack_rejects(sw_tx *tx, sw_frame *f, const sw_counts *c)
{
    start(f, SW_ID_REJECTS, SW_DLC_REJECTS, 0);
    f->data[2] = sat8(c->length);
    f->data[3] = sat8(c->unknown_id);
    f->data[4] = sat8(c->crc);
    f->data[5] = sat8(c->counter);
    f->data[6] = sat8(c->range);
    protect_slot(tx, f, SLOT_REJECTS);
}

void sw_pack_imu(sw_tx *tx, sw_frame *f, float yaw, float rate)
{
    start(f, SW_ID_IMU, SW_DLC_IMU, 0);
    /* Binary angle: the count modulo 2^16 is the yaw modulo 2 pi. */
    int32_t raw = yaw_counts(yaw);
    put16(&f->data[2], (int32_t)(uint16_t)(uint32_t)raw);
    put16(&f->data[4], scale(rate, SW_RES_RATE, SW_MAX_RATE));
    protect_slot(tx, f, SLOT_IMU);
}

void sw_pack_body_vel(sw_tx *tx, sw_frame *f, float vx, float vy)
{
    start(f, SW_ID_BODY_VEL, SW_DLC_BODY_VEL, 0);
    put16(&f->data[2], scale(vx, SW_RES_VEL, SW_MAX_VEL));
    put16(&f->data[4], scale(vy, SW_RES_VEL, SW_MAX_VEL));
    protect_slot(tx, f, SLOT_VEL);
}

void sw_pack_joint(sw_tx *tx, sw_frame *f, uint8_t joint, float angle, float rate)
{
    start(f, (uint16_t)(SW_ID_JOINT_BASE + joint), SW_DLC_JOINT, 0);
    put16(&f->data[2], scale(angle, SW_RES_ANGLE, SW_MAX_ANGLE));
    put16(&f->data[4], scale(rate, SW_RES_RATE, SW_MAX_RATE));
    protect_slot(tx, f, joint < SW_MAX_JOINTS ? SLOT_JOINT + joint : slot_of(f->id));
}

void sw_pack_telem(sw_tx *tx, sw_frame *f, uint8_t index, float value)
{
    start(f, SW_ID_TELEM, SW_DLC_TELEM, 0);
    f->data[2] = index;
    uint32_t u;
    memcpy(&u, &value, sizeof u);
    f->data[3] = (uint8_t)(u & 0xFFu);
    f->data[4] = (uint8_t)((u >> 8) & 0xFFu);
    f->data[5] = (uint8_t)((u >> 16) & 0xFFu);
    f->data[6] = (uint8_t)(u >> 24);
    protect_slot(tx, f, SLOT_TELEM);
}

/* ---- receive side -------------------------------------------------------- */

/* The receiver's checks but the alive counter's, in its order (identifier, length, the
 * CRC when crc is true, signals), and the signals into m: the verdict, the frame's counter
 * slot in *slot. */
static sw_result decode(const sw_frame *f, uint8_t n_joints, bool crc, sw_msg *m, int *slot)
{
    static const sw_msg zero; /* m is zeroed by stores the compiler inlines (no memset) */
    const int s = slot_of(f->id);
    const uint8_t want = slot_dlc(s, n_joints); /* 0: not a frame of this robot */
    *slot = s;
    if (want == 0u)
        return SW_REJ_UNKNOWN_ID;
    if (f->dlc != want)
        return SW_REJ_LENGTH;
    if (crc && (f->data[0] != frame_crc(f)))
        return SW_REJ_CRC;
    const uint8_t *d = f->data;
    uint8_t flags = (uint8_t)(d[1] >> 4);
    *m = zero;
    m->counter = (uint8_t)(d[1] & 0x0Fu);
    if (s >= SLOT_JOINT && s < SLOT_TELEM) {
        /* joint state: most of the bus's frames, checked first */
        int16_t a = get16(&d[2]), r = get16(&d[4]);
        if (flags != 0 || !in_range(a, SW_RES_ANGLE, SW_MAX_ANGLE) ||
            !in_range(r, SW_RES_RATE, SW_MAX_RATE))
            return SW_REJ_RANGE;
        m->type = SW_T_JOINT;
        m->index = (uint8_t)(f->id - SW_ID_JOINT_BASE);
        m->u.joint.angle = (float)a * SW_RES_ANGLE;
        m->u.joint.rate = (float)r * SW_RES_RATE;
        return SW_OK;
    }
    if (s == SLOT_NAV) {
        int16_t h = get16(&d[2]), sp = get16(&d[4]);
        if ((flags & ~(SW_NAV_FLAG_START | SW_NAV_FLAG_STOP)) != 0 ||
            !in_range(h, SW_RES_HEADING, SW_MAX_HEADING) || sp < 0 ||
            !in_range(sp, SW_RES_SPEED, SW_MAX_SPEED))
            return SW_REJ_RANGE;
        m->type = SW_T_NAV_CMD;
        m->u.nav.heading = (float)h * SW_RES_HEADING;
        m->u.nav.speed = (float)sp * SW_RES_SPEED;
        m->u.nav.flags = flags;
        return SW_OK;
    }
    if (s == SLOT_SYNC) {
        if ((flags & ~(SW_SYNC_FLAG_END | SW_SYNC_FLAG_CMD)) != 0)
            return SW_REJ_RANGE;
        m->type = SW_T_SYNC;
        m->u.sync.step = getu16(&d[2]);
        m->u.sync.flags = flags;
        return SW_OK;
    }
    if (flags != 0)
        return SW_REJ_RANGE; /* reserved bits must be zero */
    switch (s) {
    case SLOT_STATUS:
        if (d[2] > SW_MAX_MODE)
            return SW_REJ_RANGE;
        m->type = SW_T_STATUS;
        m->u.status.mode = d[2];
        m->u.status.faults = d[3];
        m->u.status.step = getu16(&d[4]);
        return SW_OK;
    case SLOT_REJECTS:
        m->type = SW_T_REJECTS;
        m->u.rejects.length = d[2];
        m->u.rejects.unknown_id = d[3];
        m->u.rejects.crc = d[4];
        m->u.rejects.counter = d[5];
        m->u.rejects.range = d[6];
        return SW_OK;
    case SLOT_IMU: {
        int16_t r = get16(&d[4]);
        if (!in_range(r, SW_RES_RATE, SW_MAX_RATE))
            return SW_REJ_RANGE;
        m->type = SW_T_IMU;
        m->u.imu.yaw_raw = get16(&d[2]);
        m->u.imu.yaw = (float)m->u.imu.yaw_raw * SW_RES_YAW;
        m->u.imu.rate = (float)r * SW_RES_RATE;
        return SW_OK;
    }
    case SLOT_VEL: {
        int16_t vx = get16(&d[2]), vy = get16(&d[4]);
        if (!in_range(vx, SW_RES_VEL, SW_MAX_VEL) || !in_range(vy, SW_RES_VEL, SW_MAX_VEL))
            return SW_REJ_RANGE;
        m->type = SW_T_BODY_VEL;
        m->u.vel.vx = (float)vx * SW_RES_VEL;
        m->u.vel.vy = (float)vy * SW_RES_VEL;
        return SW_OK;
    }
    case SLOT_TELEM: {
        uint32_t u = (uint32_t)d[3] | ((uint32_t)d[4] << 8) | ((uint32_t)d[5] << 16) |
                     ((uint32_t)d[6] << 24);
        float v;
        memcpy(&v, &u, sizeof v);
        if (d[2] >= SW_TEL_COUNT(n_joints) || !(v == v) || v > 3.0e38f || v < -3.0e38f)
            return SW_REJ_RANGE;
        m->type = SW_T_TELEM;
        m->index = d[2];
        m->u.telem.value = v;
        return SW_OK;
    }
    default:
        break;
    }
    if (s >= SLOT_TORQUE && s < SLOT_JOINT) {
        uint8_t k = (uint8_t)((f->dlc - 2u) / 2u);
        m->type = SW_T_TORQUE;
        m->index = (uint8_t)(f->id - SW_ID_TORQUE_BASE);
        m->u.torque.n = k;
        for (uint8_t i = 0; i < k; i++) {
            int16_t t = get16(&d[2 + 2 * i]);
            if (!in_range(t, SW_RES_TORQUE, SW_MAX_TORQUE))
                return SW_REJ_RANGE;
            m->u.torque.tau[i] = (float)t * SW_RES_TORQUE;
        }
        return SW_OK;
    }
    return SW_REJ_UNKNOWN_ID; /* not reached: every slot is handled above */
}

sw_result sw_unpack(const sw_frame *f, uint8_t n_joints, sw_msg *m)
{
    int s;
    return decode(f, n_joints, false, m, &s);
}

void sw_rx_init(sw_rx *rx)
{
    memset(rx, 0, sizeof *rx);
}

void sw_rx_forget(sw_rx *rx, uint16_t id)
{
    const int s = sw_slot(id);
    if (s >= 0) {
        rx->seen[s] = 0u;
        rx->cand_n[s] = 0u;
    }
}

static sw_result count(sw_rx *rx, sw_result r)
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

/* The alive-counter check of an accepted-so-far frame in slot s (sw_wire.h,
 * SW_COUNTER_WINDOW): true to accept, updating the sequence only then. */
static bool counter_accept(sw_rx *rx, int s, uint8_t ctr)
{
    const uint8_t delta = (uint8_t)((ctr - rx->last[s]) & 0x0Fu);
    /* first frame, or 1..WINDOW ahead (delta 0 wraps to a large unsigned) */
    const unsigned ahead = (unsigned)delta - 1u; /* 0 wraps to a large value */
    bool take = (rx->seen[s] == 0u) || (ahead < SW_COUNTER_WINDOW);
    if (!take && (delta != 0u)) {
        /* out of the window: late, replayed, or a sender that jumped (restart, long
         * loss); SW_COUNTER_RESYNC in sequence take the sequence over */
        const bool next = (rx->cand_n[s] != 0u) && (ctr == (uint8_t)((rx->cand[s] + 1u) & 0x0Fu));
        rx->cand_n[s] = next ? (uint8_t)(rx->cand_n[s] + 1u) : 1u;
        rx->cand[s] = ctr;
        take = rx->cand_n[s] >= SW_COUNTER_RESYNC;
    }
    if (take) { /* only an accepted frame moves the sequence */
        rx->seen[s] = 1u;
        rx->last[s] = ctr;
        rx->cand_n[s] = 0u;
    }
    return take;
}

sw_result sw_rx_accept(sw_rx *rx, const sw_frame *f, uint8_t n_joints, sw_msg *m)
{
    int s;
    sw_result r = decode(f, n_joints, true, m, &s);
    if ((r == SW_OK) && !counter_accept(rx, s, (uint8_t)(f->data[1] & 0x0Fu))) {
        r = SW_REJ_COUNTER;
    }
    return count(rx, r);
}
