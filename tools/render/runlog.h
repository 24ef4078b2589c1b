/* Reading a run's outputs for the renderer and the plots: log.csv (columns by name, as in
 * docs/logs.md) and summary.json (robot geometry, navigation data).  Every error message is
 * one line naming the file and the line (or the JSON key). */
#ifndef SNAKE_RENDER_RUNLOG_H
#define SNAKE_RENDER_RUNLOG_H

#include <stddef.h>

#define RL_ERR_LEN 512

/* Input limits (docs/render.md, "Limits"): a file or value beyond them is refused with a
 * one-line message naming the file and line (or key, or event), so that no input makes the
 * figures exhaust memory or time. */
#define RL_MAX_FILE_BYTES (1L << 30) /* log.csv, LCM log: 1 GiB */
#define RL_MAX_COLS 4096             /* log.csv columns */
#define RL_MAX_LINKS 1000            /* links of the robot */
#define RL_MAX_ENTRIES 10000         /* waypoints, obstacles, Gaussians, each */
#define RL_MAX_HISTORY 100000        /* nav.map_history entries */
#define RL_MAX_COORD 1e6             /* |position|, radius, sigma, m */
#define RL_MIN_SIGMA 1e-6            /* smallest PTEM sigma, m */
#define RL_MAX_TIME 1e9              /* |t|, s */
#define RL_MAX_ANGLE 1e6             /* |theta|, rad */
#define RL_MIN_LINK 1e-4             /* link length and width, m: at least ... */
#define RL_MAX_LINK 100.0              /* ... and at most */

/* A CSV file read whole: a header of names, then nrows rows of ncols numbers. */
typedef struct {
    char *path;     /* the file's path, for messages */
    int ncols;      /* number of columns */
    char **names;   /* column names (ncols) */
    size_t nrows;   /* number of data rows */
    double *v;      /* values, row-major (nrows x ncols) */
    int binary;     /* read from a log.bin (docs/logs.md): messages name rows, not lines */
} rl_table;

/* Reads a log: log.csv, or log.bin when the file starts with its magic (docs/logs.md), at
 * most RL_MAX_FILE_BYTES of values and RL_MAX_COLS columns.  Returns 0, or -1 with a
 * one-line "file:line: why" (log.bin: "file: row K: why", "file: header: why") in err. */
int rl_table_read(rl_table *t, const char *path, char err[RL_ERR_LEN]);
void rl_table_free(rl_table *t);
/* Reads a log held in memory (buf[len], need not end in NUL; CSV or binary as above);
 * path names it in messages. */
int rl_table_parse(rl_table *t, const char *path, const char *buf, size_t len, char err[RL_ERR_LEN]);
/* Where row k (0-based; -1: the header) of t is, for messages: "path:LINE" for a CSV,
 * "path: row K" (1-based) or "path: header" for a binary log.  Returns buf. */
#define RL_WHERE_LEN 600
const char *rl_where(const rl_table *t, long k, char buf[RL_WHERE_LEN]);
/* The log of a run's folder: DIR/log.csv, or DIR/log.bin when there is no log.csv; NULL
 * when dir is not a folder.  Returns buf. */
const char *rl_log_in_dir(const char *dir, char *buf, size_t len);
/* Index of the column with this name, or -1. */
int rl_col(const rl_table *t, const char *name);

/* A circle in the plane: centre and radius, m. */
typedef struct {
    double x, y, r;
} rl_circle;

/* One state of the obstacle map: from time t on, n obstacles and their Gaussians. */
typedef struct {
    double t;             /* s */
    int nest, ngauss;     /* obstacles, Gaussians (equal in a history) */
    rl_circle *est;       /* (nest) centre and radius, m */
    double (*gauss)[3];   /* (ngauss) centre and sigma, m */
} rl_map;

/* What the figures draw of one run, in SI units and radians. */
typedef struct {
    char scenario[256];   /* scenario path from summary.json, or "" */
    int nlinks;           /* N */
    double link_length;   /* 2l, m */
    double link_width;    /* 2w, m */
    size_t n;             /* samples */
    double *t;            /* time, s (n) */
    double *x, *y;        /* tail tip P1, m (n) */
    double *theta;        /* absolute link angles, rad (n x nlinks), row-major */
    double *com_x, *com_y;/* centre of mass, m (n) */
    double *target_x, *target_y; /* virtual target, m (n), NULL when absent */
    /* navigation (from summary.json "nav", or the LCM log) */
    int nwaypoints;
    double (*waypoints)[2];
    double proximity;     /* proximity-circle radius, m (0 = none) */
    int nobs_true, nobs_est;
    rl_circle *obs_true, *obs_est;
    int ngauss;           /* PTEM: isotropic Gaussians [x, y, sigma] */
    double (*gauss)[3];
    double ptem_threshold;/* f_r, 0 when not given */
    /* The map as it grew (summary.json nav.map_history): nmaps states in time order, each
     * the obstacles (x, y, r) and Gaussians (x, y, sigma) known from its time on; none when
     * the summary has no history (the final map above is drawn throughout). */
    int nmaps;
    rl_map *maps;
    char metrics[512];    /* a few "name=value" metrics for people, or "" */
} rl_run;

/* The paper's link geometry, used when summary.json does not give it (section V). */
#define RL_DEFAULT_LINK_LENGTH 0.16
#define RL_DEFAULT_LINK_WIDTH 0.05

/* Loads a run from log.csv and, when present, summary.json beside it (or at summary_path
 * when not NULL).  Positions must lie within +-RL_MAX_COORD m, times within +-RL_MAX_TIME s,
 * angles within +-RL_MAX_ANGLE rad.  Returns 0, or -1 with a one-line message in err. */
int rl_run_load_csv(rl_run *r, const char *log_path, const char *summary_path, char err[RL_ERR_LEN]);
/* The same from a log.csv held in memory, with the summary (if any) from summary_path. */
int rl_run_parse_csv(rl_run *r, const char *log_path, const char *buf, size_t len, const char *summary_path,
                     char err[RL_ERR_LEN]);
/* The summary part alone, from a JSON text in memory (path names it in messages). */
int rl_run_parse_summary(rl_run *r, const char *path, const char *buf, size_t len, char err[RL_ERR_LEN]);
void rl_run_free(rl_run *r);
/* Reads robot geometry and navigation data from a summary.json (or snake-nav's nav.json)
 * into r; a missing file is no error unless required.  0, or -1 with a message. */
int rl_run_load_summary(rl_run *r, const char *path, int required, char err[RL_ERR_LEN]);

/* A history entry counts from this much before its time, s: log.csv prints times with
 * %.9g (1e-6 s resolution below 1000 s) while the history keeps them at full precision, so
 * the sample of the scan that changed the map reads up to 5e-7 s earlier than the entry. */
#define RL_MAP_TIME_EPS 1e-6
/* The map as of time: from the history when there is one (empty before the first entry),
 * else the final map.  Fills *m with pointers into r. */
void rl_run_map_at(const rl_run *r, double time, rl_map *m);
/* Index of the map state rl_run_map_at gives (-1: before the history's first entry,
 * -2: no history, the final map). */
int rl_run_map_index(const rl_run *r, double time);

/* Index of the last sample with t <= time (0 when time is before the first). */
size_t rl_run_index_at(const rl_run *r, double time);
/* Link i's (0 = tail) centre and angle at sample k (O(i): walks the chain from the tail). */
void rl_run_link_pose(const rl_run *r, size_t k, int i, double *cx, double *cy, double *angle);
/* Every link's centre at sample k in one walk (O(N)); angles are r->theta + k * nlinks. */
void rl_run_link_centres(const rl_run *r, size_t k, double *cx, double *cy);

#endif
