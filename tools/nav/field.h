/* field.h: seeded generator of cluttered obstacle fields (beyond the paper: success rates
 * over many fields, `snake-run --sweep`).
 *
 * Circles of radius uniform in [r_min, r_max] are drawn uniformly in the box, one after
 * the other, and a draw is rejected (and redrawn, up to NVF_MAX_TRIES per obstacle) when it
 * comes within min_gap of an earlier obstacle's surface, within clear_start of the start
 * segment (the robot's initial body), or within clear_waypoints of a waypoint.  The
 * generator is xoshiro256** seeded through splitmix64: a seed gives the same field on any
 * machine.  Count: `count`, or when it is 0, round(density x box area).
 */
#ifndef SNAKE_TOOLS_NAV_FIELD_H
#define SNAKE_TOOLS_NAV_FIELD_H

#include <stdint.h>

#include "snakeplant/range_sensor.h"

#define NVF_MAX_TRIES 1000
#define NVS_MAX_OBSTACLES 256

typedef struct {
    int count;                 /* obstacles wanted (0: from density)            */
    double density;            /* obstacles per m^2 of the box (count 0)        */
    double r_min, r_max;       /* radius range, m                               */
    double box[4];             /* x_min, x_max, y_min, y_max, m                 */
    double clear_start;        /* clearance around the start segment, m         */
    double clear_waypoints;    /* clearance around every waypoint, m            */
    double min_gap;            /* smallest surface gap between obstacles, m     */
    uint64_t seed;
} nt_field_params;

/* Generates the field; returns the number placed (fewer than asked when the box is too
 * full), at most cap.  start is the segment [start[0..1] -> start[2..3]]. */
int nt_field_generate(const nt_field_params *p, const double start[4], const double (*wp)[2], int n_wp,
                 sp_circle *out, int cap);

/* Obstacles asked for by p (count, or density x area). */
int nt_field_wanted(const nt_field_params *p);

#endif
