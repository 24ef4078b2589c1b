/* map_history.h: the obstacle map as it grew, for drawing it as it was at each instant
 * (summary.json -> nav.map_history, docs/logs.md).
 *
 * After every scan merged, nt_hist_record compares the PTEM (one Gaussian per mapped obstacle:
 * centre, obstacle radius, sigma) with the last entry kept; a new entry is kept when the
 * number of obstacles changed (a new cluster, a merge) or a centre, radius or sigma moved by
 * more than NVH_MIN_CHANGE.  Entries are therefore at most one per scan.  nt_hist_finish adds the
 * final map when it differs at all from the last entry, so the last entry is exactly the
 * map of nav.obstacles_est and nav.ptem.gaussians.  Storage is fixed (NVH_MAX_ENTRIES,
 * NVH_MAX_CLUSTERS); once full, the last entry is overwritten with the newest state (so the
 * end is always right) and the overwritten ones are counted in `dropped`.
 */
#ifndef SNAKE_TOOLS_NAV_MAP_HISTORY_H
#define SNAKE_TOOLS_NAV_MAP_HISTORY_H

#include "snakenav/nav.h"

/* Smallest change kept, m: a millimetre is below what a 1280-pixel frame of a 5 m field
 * shows (about 4 mm per pixel), and it keeps the sensor noise's jitter out of the file. */
#define NVH_MIN_CHANGE 1e-3
/* Entries kept: a paper mission records a few dozen; 512 leaves room for cluttered fields
 * while keeping summary.json under about 1 MB. */
#define NVH_MAX_ENTRIES 512
/* Obstacle records over all entries (4 doubles each: 256 KB). */
#define NVH_MAX_CLUSTERS 8192

typedef struct { double x, y, r, sigma; } nt_hist_cluster;
typedef struct { double t; int first, n; } nt_hist_entry;

typedef struct {
    nt_hist_entry entries[NVH_MAX_ENTRIES];
    nt_hist_cluster clusters[NVH_MAX_CLUSTERS];
    int n_entries, n_clusters;
    long dropped;            /* entries overwritten because the storage was full */
    int pending;             /* the map changed (below the threshold) since the last entry */
    double t_pending;        /* time of that change, s */
} nt_hist_history;

void nt_hist_init(nt_hist_history *h);
/* After a scan at time t was merged into nav: keeps an entry when the map changed. */
void nt_hist_record(nt_hist_history *h, double t, const sn_nav *nav);
/* At the end of the run: makes the last entry the final map exactly. */
void nt_hist_finish(nt_hist_history *h, const sn_nav *nav);

#endif
