/* range_sensor.h: a simulated range sensor (2D lidar) on the snake's head link, plant side.
 *
 * It sees the true circular obstacles of the world: beams fan out over the field of view
 * from a point on the head link's axis, each beam returns the distance to the first
 * obstacle it meets within range_max (ray-circle intersection), plus Gaussian noise from a
 * seeded generator of its own (xoshiro256** seeded through splitmix64, Box-Muller), so a
 * scenario gives the same scans run after run.  Scans are in the head frame (beam angles
 * relative to the head link's axis) with the sensor's world pose.
 *
 * The same file holds the body-obstacle clearance used to judge runs: the smallest
 * distance between any link's rectangle (2 l x 2 w) and an obstacle's circle.
 * SI units and radians.
 */
#ifndef SNAKE_PLANT_RANGE_SENSOR_H
#define SNAKE_PLANT_RANGE_SENSOR_H

#include <stddef.h>
#include <stdint.h>

#include "snake/kernel.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most beams a sensor may have (matches navigation's SN_SCAN_MAX). */
#define SP_RANGE_MAX_BEAMS 1081

typedef struct { double x, y, r; } sp_circle; /* an obstacle: centre and radius, m */

typedef struct {
    double fov;        /* field of view, rad (0 < fov <= 2 pi), centred on the head axis */
    double resolution; /* angle between beams, rad (> 0)                                 */
    double range_max;  /* longest range, m; no return reads range_max                    */
    double noise_sd;   /* standard deviation of the range noise, m (>= 0)                */
    uint64_t seed;     /* noise generator seed                                           */
    double mount;      /* sensor position along the head link from its centre, m
                          (NaN: the link's front end, l)                                 */
} sp_range_cfg;

typedef struct {
    sp_range_cfg cfg;
    int n_beams;        /* floor(fov / resolution) + 1 (fov < 2 pi), fov/resolution (= 2 pi) */
    double angle_min;   /* first beam relative to the head axis, rad                         */
    uint64_t rng[4];    /* xoshiro256** state                                                */
    int have_spare;     /* Box-Muller's second value pending                                 */
    double spare;
} sp_range_sensor;

/* Defaults: 180 deg, 1 deg, 1.5 m, noise 0.005 m, seed 1, mount at the front end. */
void sp_range_cfg_default(sp_range_cfg *cfg);

/* Checks cfg; returns 0, or -1 with a one-line message naming the bad setting. */
int sp_range_init(sp_range_sensor *s, const sp_range_cfg *cfg, char *err, size_t errlen);
/* Restarts the noise sequence from the seed. */
void sp_range_reset(sp_range_sensor *s);

/* Distance along the ray from o in direction a to circle c, or INFINITY when it misses;
 * 0 when o is inside the circle. */
double sp_ray_circle(const double o[2], double a, const sp_circle *c);

/* One scan from the sensor pose (x, y, theta) (world): ranges[0..n_beams-1], beam i at
 * theta + angle_min + i resolution.  Returns n_beams. */
int sp_range_scan_pose(sp_range_sensor *s, const double pose[3], const sp_circle *obs,
                       int n_obs, double *ranges);

/* The sensor's world pose on the plant's head link (link N). */
void sp_range_pose(const sp_range_sensor *s, const sk_model *m, const sk_data *d, double pose[3]);

/* One scan from the plant's head: pose written (may be NULL), returns n_beams. */
int sp_range_scan(sp_range_sensor *s, const sk_model *m, const sk_data *d,
                  const sp_circle *obs, int n_obs, double pose[3], double *ranges);

/* Signed distance from a rectangle (centre c, axis angle th, half sizes hl x hw) to a
 * circle: > 0 apart, 0 touching, < 0 overlapping (minus the penetration depth). */
double sp_rect_circle_distance(const double c[2], double th, double hl, double hw,
                               const sp_circle *o);

/* Smallest rect-circle distance over every link and obstacle; the link (0-based) and the
 * obstacle index where it occurs into *link / *obstacle (either may be NULL).  INFINITY
 * without obstacles. */
double sp_body_clearance(const sk_model *m, const sk_data *d, const sp_circle *obs, int n_obs,
                         int *link, int *obstacle);
/* sp_body_clearance (value, link, obstacle) where it is below limit; INFINITY (link and
 * obstacle -1) when it is limit or more.  For a caller that only needs clearances below
 * limit (a running minimum): pairs whose bound shows them above it are not measured. */
double sp_body_clearance_below(const sk_model *m, const sk_data *d, const sp_circle *obs,
                               int n_obs, double limit, int *link, int *obstacle);

#ifdef __cplusplus
}
#endif
#endif
