/* Drawing a run with OpenGL in an OSMesa context (software, no display): the snapshot figure
 * (robot at regular instants, paths, waypoints, obstacles, PTEM heat map, metric grid) and
 * the frames of a video (the same scene at one instant). */
#ifndef SNAKE_RENDER_SCENE_H
#define SNAKE_RENDER_SCENE_H

#include <signal.h>
#include <stdint.h>

#include "runlog.h"

/* Layers, selectable with --layers. */
enum {
    SR_GRID = 1u << 0,      /* metric grid, axes, tick labels */
    SR_PTEM = 1u << 1,      /* PTEM heat map f(r) */
    SR_OBSTACLES = 1u << 2, /* true obstacles (filled) */
    SR_ESTIMATES = 1u << 3, /* PTEM-identified obstacles (outlined) */
    SR_WAYPOINTS = 1u << 4, /* waypoints and proximity circles */
    SR_TARGET = 1u << 5,    /* virtual target's path */
    SR_COM = 1u << 6,       /* centre-of-mass path */
    SR_LINKS = 1u << 7,     /* the robot's links */
    SR_LEGEND = 1u << 8,    /* legend box */
    SR_SCALE = 1u << 9,     /* scale bar */
    SR_TIME = 1u << 10,     /* time label (frames) */
    SR_ALL = (1u << 11) - 1
};

/* Colours (8-bit sRGB), documented in docs/render.md; tests check pixels against them. */
#define SR_RGB_BACKGROUND 0xFFFFFF
#define SR_RGB_GRID 0xDCDCDC
#define SR_RGB_AXES 0x000000
#define SR_RGB_TEXT 0x202020
#define SR_RGB_LINK 0xF0A830      /* link fill */
#define SR_RGB_HEAD 0xC85020      /* head link fill */
#define SR_RGB_LINK_EDGE 0x503010 /* link outline */
#define SR_RGB_COM 0x00A000       /* centre-of-mass path (dashed) */
#define SR_RGB_TARGET 0x1E50DC    /* virtual target's path */
#define SR_RGB_WAYPOINT 0xDC0000  /* waypoint marker */
#define SR_RGB_PROXIMITY 0x00BEDC /* proximity circle */
#define SR_RGB_OBSTACLE 0x404040  /* true obstacle fill */
#define SR_RGB_OBSTACLE_EDGE 0x000000
#define SR_RGB_ESTIMATE 0xDC00DC  /* PTEM-identified obstacle outline */

typedef struct {
    int width, height;  /* image size, pixels */
    unsigned layers;    /* SR_* bits */
    double t0, t1;      /* time range drawn, s */
    int have_view;      /* 1: use view[] as given; 0: fit everything drawn */
    double view[4];     /* world box x0, y0, x1, y1 (m), grown to the image's aspect */
    int samples;        /* multisample anti-aliasing samples (0 or 1 = off) */
} sr_opts;

typedef struct sr_scene sr_scene;

/* The smallest world box shown, m, across and up (a --view, or the fitted one). */
#define SR_MIN_VIEW 1e-3
/* Whether a world box x0, y0, x1, y1 is one the figures can draw: every value within
 * +-RL_MAX_COORD m, at least SR_MIN_VIEW across and up.  0, or -1 with a message. */
int sr_check_view(const double v[4], char err[RL_ERR_LEN]);

/* A flag (set by a signal handler) that makes the long loops of sr_create and the drawing
 * end early; the caller then discards what was drawn.  NULL: none. */
void sr_set_interrupt(const volatile sig_atomic_t *flag);

/* Creates the context and everything that does not change from frame to frame.
 * Returns NULL with a one-line message in err. */
sr_scene *sr_create(const rl_run *run, const sr_opts *o, char err[RL_ERR_LEN]);
void sr_destroy(sr_scene *s);

/* The snapshot figure: links at times[0..n-1], paths over [t0, t1], label "every" (s, 0 = none).
 * Writes width*height RGBA pixels, bottom row first. */
void sr_draw_snapshot(sr_scene *s, const double *times, int n, double every, uint8_t *rgba);
/* One video frame at time t: paths up to t, the robot at t. */
void sr_draw_frame(sr_scene *s, double t, uint8_t *rgba);

/* The height (within [min_h, max_h]) at which o->width shows the fitted view without empty
 * bands, for a snapshot whose height follows the run's shape. */
int sr_fit_height(const rl_run *run, const sr_opts *o, int min_h, int max_h);

/* Where a world point lands in the image: pixel column and row (row 0 = top). */
void sr_world_to_pixel(const sr_scene *s, double wx, double wy, double *col, double *row);

/* f(r) of the PTEM at a point: sum of isotropic 2-D Gaussians (paper eq. 10, docs/nav.md). */
double sr_ptem_value(const rl_run *run, double x, double y);

#endif
