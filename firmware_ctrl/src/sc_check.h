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

/* The rules after the table, in the order checked (codes of first_bad from SC_NR on). */
#define SC_NR 22 /* entries of sc_ranges (firmware_ctrl/host/sc_config_check.c checks) */
#define BAD_LINKS (SC_NR + 0)
#define BAD_IMU (SC_NR + 1)
#define BAD_ALPHA (SC_NR + 2)
#define BAD_GAMMA (SC_NR + 3)
#define BAD_OMEGA_MAX (SC_NR + 4)
#define BAD_OMEGA0 (SC_NR + 5)
#define BAD_SENSOR_TIMEOUT (SC_NR + 6)
#define BAD_CMD_TIMEOUT (SC_NR + 7)
#define BAD_HEADING_LAW (SC_NR + 8)
#define BAD_SPEED_LAW (SC_NR + 9)

/* -1 when g passes every rule, else the first rule it breaks: k < SC_NR the range of
 * sc_ranges[k], or one of BAD_*. */
static inline int first_bad(const sc_config *g)
{
    int bad = -1;
    if ((g->n_links < 2u) || (g->n_links > (uint8_t)SC_MAX_LINKS)) {
        bad = BAD_LINKS;
    } else if ((g->imu_link < 1u) || (g->imu_link > g->n_links)) {
        bad = BAD_IMU;
    } else {
        for (int k = 0; (k < SC_NR) && (bad < 0); k++) {
            const sc_range *r = &sc_ranges[k];
            const float x = *(const float *)(const void *)((const char *)g + r->off);
            /* written so that NaN fails every test */
            if (!sc_isfinitef(x) || !(x >= r->lo) || !(x <= r->hi) ||
                ((r->strict != 0u) && !(x > r->lo))) {
                bad = k;
            }
        }
    }
    /* the relations between parameters */
    if (bad >= 0) {
        /* the first rule broken is found */
    } else if (g->alpha > g->phi_max) {
        bad = BAD_ALPHA;
    } else if (g->gamma_max > g->phi_max) {
        bad = BAD_GAMMA;
    } else if (g->omega_max < g->omega_min) {
        bad = BAD_OMEGA_MAX;
    } else if ((g->omega0 < g->omega_min) || (g->omega0 > g->omega_max)) {
        bad = BAD_OMEGA0;
    } else if (g->sensor_timeout < g->period) {
        /* a timeout shorter than one period would expire every input between arrivals */
        bad = BAD_SENSOR_TIMEOUT;
    } else if (g->cmd_timeout < g->period) {
        bad = BAD_CMD_TIMEOUT;
    } else if ((g->heading_law != SC_LAW_P) && (g->heading_law != SC_LAW_PI)) {
        bad = BAD_HEADING_LAW;
    } else if ((g->speed_law != SC_LAW_P) && (g->speed_law != SC_LAW_PI)) {
        bad = BAD_SPEED_LAW;
    } else {
        /* every rule holds */
    }
    return bad;
}

#endif
