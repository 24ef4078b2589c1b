/* budget.h: the bus budget of a scenario's configuration, for the programs that put it
 * on a bus (snake-sim --bus, snake-ctrl --bus, snake-run's in-memory bus).
 * The load is sw_busload's (wire/, docs/wire.md "Bus load") for the scenario's control
 * rate 1 / Tc and link count on 1 Mbit/s classic CAN, NAV_CMD at 10 Hz, the telemetry
 * frames when asked; the limit is SW_BUSLOAD_LIMIT (70 % worst case). */
#ifndef SNAKE_APP_BUDGET_H
#define SNAKE_APP_BUDGET_H

#include <stddef.h>

#include <jansson.h>

#include "scenario.h"

/* 1 when over the limit, 0 when it fits, -1 for a configuration out of range; msg gets
 * the figures and, when over, what fits. */
int app_bus_budget(const scn_scenario *s, int telemetry, char *msg, size_t len);
/* The same as a summary.json object: rate, links, bitrate, load, limit, fits, message. */
json_t *app_bus_budget_json(const scn_scenario *s, int telemetry);

#endif
