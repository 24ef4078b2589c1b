/* sw_scale.h: the codec's scaled integers (private to wire/: sw_wire.c packs with them,
 * wire/values/sw_values.c gives the values a decoder reads back from them). */
#ifndef SW_SCALE_H
#define SW_SCALE_H

#include <stdint.h>

#include "snakewire/sw_wire.h"

/* Round to nearest (half away from zero) without libm. */
static inline int32_t round_f(float x)
{
    return x >= 0.0f ? (int32_t)(x + 0.5f) : -(int32_t)(-x + 0.5f);
}

/* raw = round(x / res), saturated to +-max (physical); NaN maps to 0 so that a
 * non-finite value never becomes an arbitrary count.  Within [-max, max] the count is
 * already within +-round(max / res) (x / res and round_f are monotonic), so only the
 * value is compared. */
static inline int32_t scale(float x, float res, float max)
{
    if (!(x == x))
        return 0;
    const int32_t lim = round_f(max / res);
    if (x > max)
        return lim;
    if (x < -max)
        return -lim;
    return round_f(x / res);
}

/* The yaw in counts of SW_RES_YAW.  A yaw whose count does not fit int32_t (|yaw| beyond
 * 2.06e5 rad: no heading, and its conversion would be undefined) encodes as 0, as NaN. */
static inline int32_t yaw_counts(float yaw)
{
    const float q = yaw / SW_RES_YAW;
    return ((q > -2147483520.0f) && (q < 2147483520.0f)) ? round_f(q) : 0;
}

#endif
