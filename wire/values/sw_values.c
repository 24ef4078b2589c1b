/* sw_values.c: the values a decoder reads from the frames the packers make, without the
 * frames (snakewire/sw_values.h).  Host side: not in the MCU build. */
#include "snakewire/sw_values.h"

#include "../src/sw_scale.h"

/* The decoder's value of the count the packers store for x (sw_values.h). */
static float value_of(float x, float res, float max)
{
    const uint16_t u = (uint16_t)scale(x, res, max); /* put16, then get16 */
    return (float)(int16_t)u * res;
}

float sw_value_angle(float x)
{
    return value_of(x, SW_RES_ANGLE, SW_MAX_ANGLE);
}

float sw_value_rate(float x)
{
    return value_of(x, SW_RES_RATE, SW_MAX_RATE);
}

float sw_value_vel(float x)
{
    return value_of(x, SW_RES_VEL, SW_MAX_VEL);
}

float sw_value_torque(float x)
{
    return value_of(x, SW_RES_TORQUE, SW_MAX_TORQUE);
}

uint16_t sw_value_yaw_raw(float yaw)
{
    return (uint16_t)(uint32_t)yaw_counts(yaw);
}
