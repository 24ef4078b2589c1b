/* sequence.c: the fixed input sequence (see sequence.h).  A toy joint plant (each
 * joint a damped inertia driven by its torque).  First phase, the P laws: a yaw turning
 * steadily through +-180 deg, the clock wrapping, a stale joint, a NaN, sparse commands,
 * a stop and a restart.  Second phase (seq_run_pi), the PI laws on both loops with
 * filters, ramps, binding limits, a stop, a restart and a command timeout: every law and
 * mode of sc_step runs.  No libm, no stdio: the same code runs on
 * the MCU and on the host. */
#include "sequence.h"
#include "snakectl/sc_math.h"

#define SEQ_N 6
#define SEQ_NJ (SEQ_N - 1)
#define SEQ_J 0.002f   /* joint inertia seen by the drive, kg m^2 */
#define SEQ_B 0.02f    /* joint damping, N m s/rad                */

static uint32_t float_bits(float x)
{
    union { float f; uint32_t u; } v; /* type punning through a union: C99 TC3 */
    v.f = x;
    return v.u;
}

static char *put_hex(char *p, uint32_t v, int digits)
{
    for (int i = digits - 1; i >= 0; i--) {
        const uint32_t d = (v >> (4 * i)) & 0xfu;
        *p++ = (char)(d < 10u ? '0' + (int)d : 'a' + (int)d - 10);
    }
    return p;
}

static char *put_dec4(char *p, uint32_t v)
{
    *p++ = (char)('0' + (int)(v / 1000u % 10u));
    *p++ = (char)('0' + (int)(v / 100u % 10u));
    *p++ = (char)('0' + (int)(v / 10u % 10u));
    *p++ = (char)('0' + (int)(v % 10u));
    return p;
}

static char *put_str(char *p, const char *s)
{
    while (*s) *p++ = *s++;
    return p;
}

/* FNV-1a over 32-bit words. */
static uint32_t fnv(uint32_t h, uint32_t w)
{
    for (int i = 0; i < 4; i++) {
        h ^= (w >> (8 * i)) & 0xffu;
        h *= 16777619u;
    }
    return h;
}

/* One output line "k=NNNN m=M f=FF tau=XXXXXXXX ..." for period k. */
static void emit_line(uint32_t k, const sc_output *out, seq_emit_fn emit, void *ctx)
{
    char line[128];
    char *p = line;
    p = put_str(p, "k=");
    p = put_dec4(p, k);
    p = put_str(p, " m=");
    *p++ = (char)('0' + (int)out->mode);
    p = put_str(p, " f=");
    p = put_hex(p, out->faults, 2);
    p = put_str(p, " tau=");
    for (int j = 0; j < SEQ_NJ; j++) {
        p = put_hex(p, float_bits(out->tau[j]), 8);
        *p++ = j + 1 < SEQ_NJ ? ' ' : '\n';
    }
    *p = '\0';
    emit(line, ctx);
}

/* The second phase, periods SEQ_STEPS .. SEQ_STEPS + SEQ_PI_STEPS - 1: the PI laws on both
 * loops with the filters on, a start ramp, limits that bind, and both ways out of RUNNING.
 * A toy body closes the outer loops: the heading turns at -SEQ_TURN gamma_c (a positive
 * bias turns right) and the speed follows SEQ_GAIT omega_c with time constant SEQ_VTC.
 * Its inputs: a heading command of 2.5 rad from a yaw of 0 (the bias saturates at
 * gamma_max, the heading integrator clamps), then back to 0.2 rad; speed commands of 0.12,
 * 0.6 (clipped to speed_cmd_max and beyond what omega_max allows: the speed integrator
 * clamps) and 0.05 m/s (it unwinds); tau_max low enough to saturate; IDLE before the
 * first start, a stop request ramping down over stop_ramp, a restart (start released and
 * pressed, ramping up over start_ramp) and, at the end, commands that stop coming
 * (command timeout, safe stop). */
#define SEQ_PI_STEPS 1500
#define SEQ_TURN 2.0f  /* heading rate per rad of gait bias, 1/s */
#define SEQ_GAIT 0.02f /* m/s of speed per rad/s of gait frequency */
#define SEQ_VTC 0.3f   /* s */

static int seq_run_pi(sc_ctrl *c, uint32_t *crc, seq_emit_fn emit, void *ctx)
{
    sc_config cfg;
    sc_config_default(&cfg, SEQ_N);
    cfg.heading_law = SC_LAW_PI;
    cfg.speed_law = SC_LAW_PI;
    cfg.k_gamma = 0.3f;
    cfg.ki_gamma = 0.4f;
    cfg.k_omega = 6.0f;
    cfg.ki_omega = 3.0f;
    cfg.omega_max = 3.0f * SC_PI; /* 0.19 m/s at most through the toy body */
    cfg.gamma_max = 0.35f;
    cfg.tau_max = 0.15f;
    cfg.vel_filter_tc = 0.05f;
    cfg.heading_filter_tc = 0.1f;
    cfg.start_ramp = 0.25f;
    cfg.stop_ramp = 0.15f;
    cfg.speed_cmd_max = 0.25f;
    if (sc_init(c, &cfg) != SC_OK) return 1;

    float phi[SEQ_NJ] = {0}, rate[SEQ_NJ] = {0};
    float yaw = 0.0f, yaw_rate = 0.0f, v = 0.0f;
    sc_input in = {0};
    sc_output out;
    const float dt = cfg.period;
    for (uint32_t i = 0; i < SEQ_PI_STEPS; i++) {
        const uint32_t k = SEQ_STEPS + i;
        in.t_us = 0x10000000u + i * 2000u;
        in.joints_fresh = 0x1fu;
        for (int j = 0; j < SEQ_NJ; j++) { in.phi[j] = phi[j]; in.phi_rate[j] = rate[j]; }
        float sy, cy;
        sc_sincosf(yaw, &sy, &cy);
        in.imu_yaw = sc_wrap_pi(yaw);
        in.imu_rate = yaw_rate;
        in.vel[0] = v * cy;
        in.vel[1] = v * sy;
        in.fresh = SC_IN_IMU | SC_IN_VEL;
        if (i % 25u == 0u && i < 1200u) { /* navigation at 20 Hz, silent from 2.4 s */
            in.fresh |= SC_IN_CMD;
            in.heading_cmd = i < 500u ? 2.5f : 0.2f;
            in.speed_cmd = i < 300u ? 0.12f : (i < 700u ? 0.6f : 0.05f);
        }
        in.stop = (i >= 900u && i < 905u);
        /* IDLE until start at 0.12 s; released after the stop, pressed again */
        in.start = i >= 60u && !(i >= 1000u && i < 1020u);

        sc_step(c, &in, &out);

        for (int j = 0; j < SEQ_NJ; j++) {
            *crc = fnv(*crc, float_bits(out.tau[j]));
            rate[j] += dt * (out.tau[j] - SEQ_B * rate[j]) / SEQ_J;
            phi[j] += dt * rate[j];
        }
        *crc = fnv(*crc, float_bits(out.gamma_c));
        *crc = fnv(*crc, float_bits(out.omega_c));
        yaw_rate = -SEQ_TURN * out.gamma_c;
        yaw += dt * yaw_rate;
        v += dt * (SEQ_GAIT * out.omega_c - v) / SEQ_VTC;
        if (k % SEQ_EMIT_EVERY == 0u) emit_line(k, &out, emit, ctx);
    }
    return 0;
}

int seq_run(sc_ctrl *c, seq_emit_fn emit, void *ctx)
{
    sc_config cfg;
    sc_config_default(&cfg, SEQ_N);
    cfg.stop_ramp = 0.2f;
    if (sc_init(c, &cfg) != SC_OK) return 1;

    float phi[SEQ_NJ] = {0}, rate[SEQ_NJ] = {0};
    sc_input in = {0};
    sc_output out;
    uint32_t crc = 2166136261u;
    char line[32];
    const float dt = cfg.period;

    for (uint32_t k = 0; k < SEQ_STEPS; k++) {
        const float t = (float)k * dt;
        in.t_us = 0xfff80000u + k * 2000u; /* wraps at k = 262 */
        in.joints_fresh = 0x1fu;
        if (k % 7u == 3u) in.joints_fresh &= ~0x4u; /* joint 2 misses a frame now and then */
        for (int j = 0; j < SEQ_NJ; j++) { in.phi[j] = phi[j]; in.phi_rate[j] = rate[j]; }
        if (k == 300u) in.phi[1] = 0.0f / 0.0f * 0.0f; /* a NaN on the bus */
        const float yaw = 0.3f + 0.9f * t;              /* 0.9 rad/s: crosses +-pi */
        float sy, cy;
        sc_sincosf(yaw, &sy, &cy);
        in.imu_yaw = sc_wrap_pi(yaw);
        in.imu_rate = 0.9f;
        in.vel[0] = 0.12f * cy;
        in.vel[1] = 0.12f * sy;
        in.fresh = SC_IN_IMU | SC_IN_VEL;
        if (k % 25u == 0u) { /* navigation at 20 Hz */
            in.fresh |= SC_IN_CMD;
            in.heading_cmd = 1.2f;
            in.speed_cmd = k < 1000u ? 0.15f : 0.4f; /* the second one gets clipped */
        }
        in.start = !(k >= 1700u && k < 1750u);      /* held, released, pressed again */
        in.stop = (k >= 1500u && k < 1510u);

        sc_step(c, &in, &out);

        for (int j = 0; j < SEQ_NJ; j++) {
            crc = fnv(crc, float_bits(out.tau[j]));
            /* semi-implicit Euler of J phi'' = tau - b phi' */
            rate[j] += dt * (out.tau[j] - SEQ_B * rate[j]) / SEQ_J;
            phi[j] += dt * rate[j];
        }
        if (k % SEQ_EMIT_EVERY == 0u) emit_line(k, &out, emit, ctx);
    }
    if (seq_run_pi(c, &crc, emit, ctx)) return 1;
    char *p = put_str(line, "crc=");
    p = put_hex(p, crc, 8);
    *p++ = '\n';
    *p = '\0';
    emit(line, ctx);
    return 0;
}
