/* sc_config_check.c: sc_init's rules (firmware_ctrl/src/sc_check.h), reporting the rule
 * broken and its bounds. */
#include "snakectl/sc_config_check.h"

#include "../src/sc_check.h"

_Static_assert(sizeof sc_ranges / sizeof sc_ranges[0] == (size_t)SC_NR,
               "SC_NR is the count of sc_ranges");

sc_status sc_config_check(const sc_config *cfg, sc_config_fault *why)
{
    if (!cfg) return SC_ERR_ARG;
    const int bad = first_bad(cfg);
    if (bad < 0) return SC_OK;
    if (why) {
        sc_config_fault w = {0u, 0u, SC_CHECK_RANGE, 0.0f, 0.0f};
        if (bad < SC_NR) {
            w.off = sc_ranges[bad].off;
            w.strict = sc_ranges[bad].strict;
            w.lo = sc_ranges[bad].lo;
            w.hi = sc_ranges[bad].hi;
        } else if (bad == BAD_LINKS || bad == BAD_IMU) {
            w.off = (uint8_t)(bad == BAD_LINKS ? offsetof(sc_config, n_links)
                                               : offsetof(sc_config, imu_link));
            w.rule = bad == BAD_LINKS ? SC_CHECK_LINKS : SC_CHECK_RANGE;
            w.lo = bad == BAD_LINKS ? 2.0f : 1.0f;
            w.hi = bad == BAD_LINKS ? (float)SC_MAX_LINKS : (float)cfg->n_links;
        } else if (bad == BAD_ALPHA || bad == BAD_GAMMA) {
            w.off = (uint8_t)(bad == BAD_ALPHA ? offsetof(sc_config, alpha)
                                               : offsetof(sc_config, gamma_max));
            w.rule = SC_CHECK_ABOVE_PHI_MAX;
            w.hi = cfg->phi_max;
        } else if (bad == BAD_OMEGA_MAX || bad == BAD_OMEGA0) {
            w.off = (uint8_t)(bad == BAD_OMEGA0 ? offsetof(sc_config, omega0)
                                                : offsetof(sc_config, omega_max));
            w.rule = SC_CHECK_OMEGA_ORDER;
            w.lo = cfg->omega_min;
            w.hi = bad == BAD_OMEGA0 ? cfg->omega_max : SC_BIG;
        } else if (bad == BAD_SENSOR_TIMEOUT || bad == BAD_CMD_TIMEOUT) {
            w.off = (uint8_t)(bad == BAD_SENSOR_TIMEOUT ? offsetof(sc_config, sensor_timeout)
                                                        : offsetof(sc_config, cmd_timeout));
            w.rule = SC_CHECK_BELOW_PERIOD;
            w.lo = cfg->period;
            w.hi = SC_TIME_MAX;
        } else {
            w.off = (uint8_t)(bad == BAD_HEADING_LAW ? offsetof(sc_config, heading_law)
                                                     : offsetof(sc_config, speed_law));
            w.rule = SC_CHECK_LAW;
        }
        *why = w;
    }
    return bad == BAD_LINKS ? SC_ERR_LINKS : SC_ERR_RANGE;
}

