/* sw_values.h: the values a receiver decodes from the frames the packers make of them,
 * without the frames.  Host side (libsnakewire on the host; not in the MCU build). */
#ifndef SNAKEWIRE_SW_VALUES_H
#define SNAKEWIRE_SW_VALUES_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* What a receiver decodes from a frame its packer made of x, without the frame: the
 * signal's count (round(x / resolution), saturated to its limit, NaN as 0, as the
 * packers store it) back in SI as the decoder computes it.  For a link that carries the
 * values a fault-free bus would (snake-run's in-memory link, docs/wire.md): its results
 * are those of the frames, bit for bit. */
float sw_value_angle(float x);  /* joint angle (sw_pack_joint)                        */
float sw_value_rate(float x);   /* joint rate (sw_pack_joint), yaw rate (sw_pack_imu) */
float sw_value_vel(float x);    /* body velocity component (sw_pack_body_vel)        */
float sw_value_torque(float x); /* torque command (sw_pack_torque)                   */
uint16_t sw_value_yaw_raw(float yaw); /* the IMU frame's binary angle (sw_pack_imu)  */

#ifdef __cplusplus
}
#endif
#endif
