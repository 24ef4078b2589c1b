/* scenario_nav.h: the navigation sections of a scenario file (docs/nav.md):
 *   "waypoints"  the mission: points in order and their proximity circles
 *   "obstacles"  circles of the world (the plant's range sensor sees them; navigation
 *                never reads them), given one by one and/or as a seeded random field
 *   "sensor"     the range sensor on the head
 *   "nav"        guidance, PTEM and decision settings, the navigation rate
 * Each is an scn_section (tools/common/scenario.h, "Adding a section").
 */
#ifndef SNAKE_TOOLS_SCENARIO_NAV_H
#define SNAKE_TOOLS_SCENARIO_NAV_H

#include <stddef.h>

#include "field.h"
#include "snakeplant/range_sensor.h"
#include "scenario.h"
#include "snakenav/nav.h"

typedef struct {
    int n;                                 /* 1..SN_MAX_WAYPOINTS */
    double pts[SN_MAX_WAYPOINTS][2];       /* m                   */
    double proximity;                      /* m                   */
} nt_scn_waypoints;

typedef struct {
    int n;                                 /* circles given one by one */
    sp_circle c[NVS_MAX_OBSTACLES];
    int has_random;                        /* a "random" field as well  */
    nt_field_params random;
} nt_scn_obstacles;

typedef struct {
    sp_range_cfg cfg;
    double rate;                           /* scans per second, Hz */
} nt_scn_sensor;

typedef struct {
    sn_config cfg;                         /* waypoints are filled from "waypoints" */
    double rate;                           /* navigation periods per second, Hz     */
} nt_scn_nav;

extern const scn_section nt_scn_waypoints_section, nt_scn_obstacles_section, nt_scn_sensor_section,
    nt_scn_nav_section;
/* The four, for scn_load_file: nt_scn_sections[0..nt_scn_n_sections-1]. */
extern const scn_section *const nt_scn_sections[];
extern const int nt_scn_n_sections;

/* Everything a navigation run needs, from a loaded scenario (the sections absent take
 * their defaults; the random field is generated here).  Returns 0, or -1 with a one-line
 * message (no waypoints while "nav", "sensor" or "obstacles" is given, ...). */
typedef struct {
    sn_config nav;            /* navigation, waypoints in                      */
    double nav_rate;          /* Hz                                            */
    sp_range_cfg sensor;
    double sensor_rate;       /* Hz                                            */
    int n_obs;
    sp_circle obs[NVS_MAX_OBSTACLES * 2];
} nt_scn_setup;

/* 1 when the scenario has any navigation section (a navigation run), else 0. */
int nt_scn_present(const scn_scenario *s);
int nt_scn_build(const scn_scenario *s, nt_scn_setup *out, char *err, size_t errlen);

/* Centre-of-mass start and the start segment (the robot's initial straight body). */
void nt_scn_start_segment(const scn_scenario *s, double seg[4]);

#endif
