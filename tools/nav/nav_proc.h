/* nav_proc.h: navigation as a host process on LCM (snake-nav), the part that is testable
 * without a process: subscriptions, step ordering, commands.
 *
 * Contract (docs/nav.md, "snake-nav"): the plant publishes snake.pose_t on SNAKE_POSE every
 * control period k and snake.range_scan_t on SNAKE_SCAN every scan period, both stamped
 * with k.  For every pose we publish one snake.nav_cmd_t on SNAKE_NAV_CMD stamped with the
 * same k (the command held between navigation periods), so a lockstep plant can wait for
 * it.  The scan of period k is merged before the navigation step of period k, whatever
 * order the two arrive in: a pose whose period expects a scan waits for it (its command is
 * sent when the scan arrives, or when a later message shows that the scan will not come).
 * This is the order snake-run uses in one process, so both compute the same commands.
 * A pose received again (a plant that started before we subscribed, or lost our answer,
 * publishes it again while it waits) gets the same command again; a scan received again
 * is ignored.
 * Before it publishes a pose again, the plant publishes on SNAKE_NAV_STATE the last
 * snake.nav_cmd_t it took (its mission state: the waypoint being tracked).  A process that
 * has sent no command yet (a restarted snake-nav) takes that waypoint as its start
 * (resume), so the mission goes on where the plant is in it.  Such a process (with a
 * resume callback) answers no pose of a step > 0 and merges no scan of one before it has
 * heard a mission state: a plant past step 0 has taken commands and sends its state
 * before every pose it repeats, so a process that subscribed between the state and the
 * pose answers the next repeat, from the plant's state, never from its own start.
 */
#ifndef SNAKE_TOOLS_NAV_PROC_H
#define SNAKE_TOOLS_NAV_PROC_H

#include <stdio.h>

#include <stddef.h>
#include <stdio.h>

#include <jansson.h>
#include <lcm/lcm.h>

#include "lcmtypes/snake_nav_cmd_t.h"
#include "lcmtypes/snake_pose_t.h"
#include "lcmtypes/snake_range_scan_t.h"
#include "map_history.h"
#include "snakenav/nav.h"
#include "snakelcm/lcm_rx.h"

#define NVP_CH_POSE "SNAKE_POSE"
#define NVP_CH_SCAN "SNAKE_SCAN"
#define NVP_CH_CMD "SNAKE_NAV_CMD"
#define NVP_CH_STATE "SNAKE_NAV_STATE"

typedef struct {
    lcm_t *lcm;
    sn_nav *nav;
    long nav_every, scan_every;  /* in control periods                          */
    int have_pose;               /* a pose is waiting for its period's scan      */
    sn_pose pose;                /* that pose                                    */
    long pose_step;
    long last_scan_step;         /* step of the last scan merged (-1: none)      */
    sn_cmd cmd;                  /* the command in force                          */
    int have_cmd;
    long poses, scans, cmds;     /* messages received / sent                     */
    long late_scans;             /* scans for periods already answered (dropped) */
    long repeats;                /* poses/scans received again (answered again)  */
    long answered_step;          /* step of the last command sent (-1: none)      */
    snake_nav_cmd_t last_msg;    /* that command, sent again for a repeated pose  */
    int done;                    /* mission complete or failed, final command sent */
    FILE *log;                   /* nav.csv rows (may be NULL)                   */
    nt_hist_history *hist;           /* the map as it grew, after every scan merged
                                    (NULL: not kept; the caller's, set after nt_proc_open) */
    int wp_offset;               /* waypoints reached before this process (resumed) */
    const char *state_path;      /* mission progress saved here (NULL: not)      */
    const char *scenario;        /* its scenario, written with it                */
    int wp_saved;                /* the waypoint last saved                      */
    /* the plant's mission state: before the first command, a waypoint K other than
     * wp_offset calls resume(resume_ctx, K), which makes p->nav start at K and sets
     * wp_offset (0), or refuses (-1: the state is ignored).  NULL: states are ignored. */
    int (*resume)(void *ctx, int waypoint);
    void *resume_ctx;
    long plant_states;           /* SNAKE_NAV_STATE messages received             */
    int heard_state;             /* a mission state received (before the first command) */
    long unanswered;             /* poses and scans of steps > 0 left before a state */
    int resumed_from_plant;      /* the waypoint resumed at from one, -1: none     */
    snake_rx_sub *sub_pose, *sub_scan, *sub_state; /* checked (snakelcm/lcm_rx.h) */
    snake_rx_counts rx_pose, rx_scan, rx_state;   /* taken, and refused by reason */
} nt_proc_state;

/* Mission progress across a restart (snake-nav --state FILE): FILE is JSON
 * {"scenario": PATH, "waypoint": K}, K the waypoint being tracked (0-based, over the
 * whole mission), written whole (temporary file, rename) whenever it changes.
 * nt_proc_load_state reads it: K for the same scenario, 0 when the file is absent,
 * -1 with a message when it is unreadable or for another scenario. */
int nt_proc_load_state(const char *path, const char *scenario, char *err, size_t errlen);

/* Subscribes on lcm; nav is the caller's.  log, when not NULL, gets one row per command:
 * step,t,heading_cmd,speed_cmd,target_x,target_y,nav_state,waypoint. */
int nt_proc_open(nt_proc_state *p, lcm_t *lcm, sn_nav *nav, long nav_every, long scan_every, FILE *log);
void nt_proc_close(nt_proc_state *p);

/* The summary's "lcm_rx" of what the checked subscriptions c[0..n) received:
 * {"accepted", "rejected", "reasons": {"fingerprint", "count", "length", "value"},
 *  "channels": {CHANNEL: {"accepted", "rejected", "reasons"}}}; NULL entries skipped. */
json_t *nt_lcm_rx_json(const snake_rx_counts *const *c, int n);

/* The handlers' work, callable directly (tests): a pose, a scan. */
void nt_proc_on_pose(nt_proc_state *p, const snake_pose_t *m);
void nt_proc_on_scan(nt_proc_state *p, const snake_range_scan_t *m);
void nt_proc_on_state(nt_proc_state *p, const snake_nav_cmd_t *m);

#endif
