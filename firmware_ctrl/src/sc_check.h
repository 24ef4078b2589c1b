/* sc_check.h: sc_init's rules on a configuration, private to the controller library and
 * its host port (firmware_ctrl/host/sc_config_check.c names the rule broken).  One table,
 * so that what the host reports is what the controller checks. */
#ifndef SC_CHECK_H
#define SC_CHECK_H

#include <stddef.h>
#include "snakectl/controller.h"
#include "snakectl/sc_math.h"

/* Largest timeout, ramp or filter constant accepted, s: keeps every age far below
 * the 2^32 us clock wrap. */
#define SC_TIME_MAX 1000.0f
#define SC_BIG 3.0e38f /* "no upper bound" (Inf and NaN are refused anyway) */

/* The range of each float parameter, as a table: smaller code on the MCU than a
 * chain of comparisons.  strict: the lower bound itself is refused. */
typedef struct {
    uint8_t off;   /* offsetof(sc_config, field) */
    uint8_t strict;
    float lo, hi;
} sc_range;

#define R(field, strict, lo, hi) {(uint8_t)offsetof(sc_config, field), strict, lo, hi}
static const sc_range sc_ranges[] = {
    R(period, 1, 0.0f, 1.0f),
    R(phi_max, 1, 0.0f, SC_PI),
    R(alpha, 0, 0.0f, SC_PI),
    R(beta, 0, 0.0f, SC_TWO_PI),   /* negative beta would send the wave tail first */
    R(omega0, 1, 0.0f, SC_BIG),
    R(omega_min, 0, 0.0f, SC_BIG), /* the gait never runs backwards */
    R(omega_max, 0, 0.0f, SC_BIG),
    R(gamma_max, 0, 0.0f, SC_PI),
    R(kp, 0, 0.0f, SC_BIG),
    R(kd, 0, 0.0f, SC_BIG),
    R(tau_max, 1, 0.0f, SC_BIG),
    R(k_gamma, 0, 0.0f, SC_BIG),
    R(k_omega, 0, 0.0f, SC_BIG),
    R(ki_gamma, 0, 0.0f, SC_BIG),
    R(ki_omega, 0, 0.0f, SC_BIG),
    R(vel_filter_tc, 0, 0.0f, SC_TIME_MAX),
    R(heading_filter_tc, 0, 0.0f, SC_TIME_MAX),
    R(sensor_timeout, 1, 0.0f, SC_TIME_MAX),
    R(cmd_timeout, 1, 0.0f, SC_TIME_MAX),
    R(speed_cmd_max, 0, 0.0f, SC_BIG),
    R(start_ramp, 0, 0.0f, SC_TIME_MAX),
    R(stop_ramp, 0, 0.0f, SC_TIME_MAX),
};
#undef R

/* The rules after the table, in the order checked (codes NR + k of first_bad). */
enum {
    SC_NR = (int)(sizeof sc_ranges / sizeof sc_ranges[0]),
    BAD_LINKS = SC_NR, BAD_IMU, BAD_ALPHA, BAD_GAMMA, BAD_OMEGA_MAX, BAD_OMEGA0,
    BAD_SENSOR_TIMEOUT, BAD_CMD_TIMEOUT, BAD_HEADING_LAW, BAD_SPEED_LAW
};

/* -1 when g passes every rule, else the first rule it breaks: k < SC_NR the range of
 * sc_ranges[k], or one of BAD_*. */
static inline int first_bad(const sc_config *g)
{
    if (g->n_links < 2 || g->n_links > SC_MAX_LINKS) return BAD_LINKS;
    if (g->imu_link < 1 || g->imu_link > g->n_links) return BAD_IMU;
    for (int k = 0; k < SC_NR; k++) {
        const sc_range *r = &sc_ranges[k];
        const float x = *(const float *)(const void *)((const char *)g + r->off);
        /* written so that NaN fails every test */
        if (!sc_isfinitef(x) || !(x >= r->lo) || !(x <= r->hi)) return k;
        if (r->strict && !(x > r->lo)) return k;
    }
    /* the relations between parameters */
    if (g->alpha > g->phi_max) return BAD_ALPHA;
    if (g->gamma_max > g->phi_max) return BAD_GAMMA;
    if (g->omega_max < g->omega_min) return BAD_OMEGA_MAX;
    if (g->omega0 < g->omega_min || g->omega0 > g->omega_max) return BAD_OMEGA0;
    /* a timeout shorter than one period would expire every input between arrivals */
    if (g->sensor_timeout < g->period) return BAD_SENSOR_TIMEOUT;
    if (g->cmd_timeout < g->period) return BAD_CMD_TIMEOUT;
    if (g->heading_law != SC_LAW_P && g->heading_law != SC_LAW_PI) return BAD_HEADING_LAW;
    if (g->speed_law != SC_LAW_P && g->speed_law != SC_LAW_PI) return BAD_SPEED_LAW;
    return -1;
}

#endif
