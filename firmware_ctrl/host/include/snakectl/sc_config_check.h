/* sc_config_check.h: which of sc_init's rules a configuration breaks, for hosts that
 * name the setting at fault (the controller library itself only returns a status). */
#ifndef SC_CONFIG_CHECK_H
#define SC_CONFIG_CHECK_H

#include "snakectl/controller.h"

/* Which rule of sc_init a configuration breaks (sc_config_check). */
typedef enum {
    SC_CHECK_LINKS = 0,         /* n_links outside [lo, hi]                             */
    SC_CHECK_RANGE = 1,         /* the field outside [lo, hi] ((lo, hi] when strict), or
                                   NaN/Inf                                              */
    SC_CHECK_ABOVE_PHI_MAX = 2, /* alpha or gamma_max above phi_max (= hi)              */
    SC_CHECK_OMEGA_ORDER = 3,   /* omega_min <= omega0 <= omega_max broken: [lo, hi]    */
    SC_CHECK_BELOW_PERIOD = 4,  /* a timeout shorter than the period (= lo)             */
    SC_CHECK_LAW = 5            /* a law neither SC_LAW_P nor SC_LAW_PI                 */
} sc_check;
typedef struct {
    uint8_t off;    /* offsetof(sc_config, the field at fault) */
    uint8_t strict; /* SC_CHECK_RANGE: lo itself refused       */
    sc_check rule;
    float lo, hi;   /* the bounds the rule gives the field     */
} sc_config_fault;
/* sc_init's checks alone: SC_OK, or the status sc_init would return and, in *why (may be
 * NULL), the first rule broken (the rules in the order sc_init checks them).  Changes
 * nothing. */
sc_status sc_config_check(const sc_config *cfg, sc_config_fault *why);

#endif
