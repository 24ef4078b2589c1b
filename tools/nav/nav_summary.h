/* nav_summary.h: navigation's section of summary.json (docs/logs.md), shared by snake-run
 * and snake-nav: waypoints, proximity, obstacles (true, for drawing; estimated), PTEM,
 * states, transitions, waypoint times, mission outcome, each true obstacle against its
 * nearest estimate.  The plant-side figures (path length, clearance) are added by the
 * program that has the plant. */
#ifndef SNAKE_TOOLS_NAV_SUMMARY_H
#define SNAKE_TOOLS_NAV_SUMMARY_H

#include <jansson.h>

#include "map_history.h"
#include "snakeplant/range_sensor.h"
#include "snakenav/nav.h"

/* A new JSON object; obs (n_obs) are the true obstacles (may be NULL, 0). */
json_t *nt_scn_nav_json(const sn_nav *nav, const sp_circle *obs, int n_obs);
/* Adds "map_history" [[t, [[x, y, r, sigma], ...]], ...] and "map_history_dropped" to o. */
void nt_scn_add_map_history(json_t *o, const nt_hist_history *h);

#endif
