/* pil_config.h: the settings compiled into a processor-in-the-loop image, written from a
 * scenario file by snake-fwconfig (build/mcu/pil-config/<scenario>.c), as a product's
 * firmware would carry its robot's configuration in flash. */
#ifndef PIL_CONFIG_H
#define PIL_CONFIG_H

#include "snakectl/controller.h"

extern const sc_config pil_config;
/* Control period in whole microseconds: t_us = step * pil_period_us (mod 2^32), the
 * clock the host port derives from the plant's step (firmware_ctrl/host/sc_host.h). */
extern const uint32_t pil_period_us;
/* Periods between rejected-frame counter frames (10 Hz). */
extern const uint16_t pil_rejects_every;

#endif
