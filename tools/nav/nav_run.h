/* nav_run.h: navigation plugged into snake-run's loop (seam 2, run_commander).
 *
 * Every control period: the body-obstacle clearance (every link a rectangle against the
 * true circles) and the path length of the centre of mass are measured.  Every
 * 1/sensor.rate: the plant's range sensor scans from the head link and navigation merges
 * the scan.  Every 1/nav.rate: the pose (centre of mass and mean link angle, as motion
 * capture gives them) goes to navigation, whose heading and speed commands are held until
 * the next navigation period.  The scan and the command cross as the LCM messages do
 * (float ranges and angles, float commands: lcmtypes/), so the one-process run and the
 * multi-process run compute the same numbers.  The run ends when the mission is complete
 * or failed.
 */
#ifndef SNAKE_TOOLS_NAV_RUN_H
#define SNAKE_TOOLS_NAV_RUN_H

#include <stddef.h>

#include <jansson.h>

#include "loop.h"
#include "scenario_nav.h"

typedef struct nt_run_state nt_run_state;

/* Fills *cmd for a scenario with navigation sections; returns 0, or -1 with a message.
 * The commander owns its state until nt_run_close. */
int nt_run_open(const scn_scenario *s, run_commander *cmd, char *err, size_t errlen);
void nt_run_close(run_commander *cmd);

/* Figures of a finished run (for the sweep), from the commander's state. */
typedef struct {
    int complete;           /* mission complete                        */
    int failed;             /* mission failed (see failure)            */
    int failure;            /* sn_failure                              */
    double time_to_goal;    /* s, NaN unless complete                  */
    double min_clearance;   /* m                                       */
    long collision_periods; /* control periods with clearance < 0      */
    double path_length;     /* m                                       */
    int n_obstacles;        /* true obstacles in the field             */
} nt_run_result;
void nt_run_result_get(const run_commander *cmd, nt_run_result *r);

#endif
