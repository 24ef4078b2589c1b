/* loop.h: the closed loop in one process: kernel as plant, controller library as
 * controller, fixed steps, deterministic.  The stages of one control period and the
 * two seams (plant <-> controller link, command source) are described in loop.c. */
#ifndef SNAKE_RUN_LOOP_H
#define SNAKE_RUN_LOOP_H

#include <stdio.h>

#include <jansson.h>

#include "scenario.h"
#include "snake/kernel.h"
#include "snakectl/controller.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What the robot's sensors report at one instant (plant side, double precision):
 * joint encoders, the IMU on robot.imu_link, the body-velocity estimate. */
typedef struct {
    double t;                      /* plant time, s                                */
    int nj;                        /* joints, N-1                                  */
    double phi[SC_MAX_JOINTS];     /* (nj) joint angles theta_i - theta_i+1, rad   */
    double phi_rate[SC_MAX_JOINTS];/* (nj) their rates, rad/s                      */
    double imu_yaw;                /* absolute angle of the IMU link, (-pi, pi]    */
    double imu_rate;               /* its rate, rad/s                              */
    double vel[2];                 /* centre-of-mass velocity, world frame, m/s    */
    double com[2];                 /* centre of mass, world, m (sk_com of the state;
                                      for the loop's own use, no sensor reads it)  */
} run_sensors;

typedef struct run_loop run_loop;

/* Seam 1, plant <-> controller (the in-memory CAN bus plugs in here).
 * to_ctrl carries one period's sensor readings and the commands to the controller's
 * input; to_plant carries its torque commands back to the plant.  Return 0, or -1
 * with a one-line message in err.  NULL functions mean the direct (memory) link. */
typedef struct {
    const char *name;  /* "direct", "inmem-can", ... (summary.json: link)          */
    void *self;
    int (*to_ctrl)(void *self, const run_sensors *sens, double heading_cmd,
                   double speed_cmd, long period, sc_input *in, char *err, size_t errlen);
    int (*to_plant)(void *self, const sc_output *out, int nj, long period, double *tau,
                    char *err, size_t errlen);
    json_t *(*summary)(void *self); /* optional: figures for summary.json (new ref) */
    /* optional: the controller runs in another process (snake-sim --bus): step fills
     * out from the frames it sent, in place of sc_step.  0, or -1 with a message. */
    int (*step)(void *self, const sc_input *in, sc_output *out, long period, char *err,
                size_t errlen);
} run_link;

/* Seam 2, the command source (navigation plugs in here).  Called once
 * per control period before the controller; may read the loop (plant truth as motion
 * capture, the scenario) and sets the heading (rad) and speed (m/s) commands.
 * Returns 0 to go on, 1 when the mission is over (the run ends), -1 on error.
 * The default (NULL command) is the scenario's schedule. */
typedef struct {
    const char *name;  /* "schedule", "nav", ...                                   */
    void *self;
    int (*command)(void *self, const run_loop *L, double *heading_cmd, double *speed_cmd,
                   char *err, size_t errlen);
    int n_cols;                       /* extra log.csv columns (docs/logs.md)     */
    const char *const *col_names;     /* (n_cols)                                 */
    void (*cols)(void *self, double *vals); /* their values for this period       */
    json_t *(*summary)(void *self);   /* optional: summary.json section (new ref)  */
    const char *summary_key;          /* its key, e.g. "nav"                       */
} run_commander;

/* Time series kept for the metrics (plant truth), one entry per control period. */
typedef struct {
    long n, cap;
    double *t, *heading, *heading_cmd, *speed, *speed_cmd, *com_x, *com_y;
    double *omega;           /* the controller's gait frequency omega_c, rad/s    */
} run_series;

struct run_loop {
    const scn_scenario *scn;
    sk_model *model;
    sk_data *data;
    sc_config cfg;
    sc_ctrl ctrl;
    sc_input in;
    sc_output out;
    double tc;               /* control period, s                                 */
    double h;                /* plant step Tc / k, s                              */
    int k;                   /* plant steps per control period                    */
    long period;             /* control periods done                              */
    long n_periods;          /* periods the run lasts                             */
    run_sensors sens;        /* this period's sensor readings                     */
    double heading_cmd, speed_cmd;   /* this period's commands                    */
    double tau[SC_MAX_JOINTS];       /* torques applied over this period, N m     */
    long tau_saturated;      /* periods with SC_FAULT_TAU_SATURATED               */
    uint32_t faults_seen;    /* OR of every period's faults                       */
    run_link link;
    run_commander cmd;
    run_series series;
    FILE *log;               /* log.csv being written, or NULL                    */
    struct blog_writer_s *blog; /* log.bin being written (run_loop_binlog), or NULL */
};

/* Fills the settings the scenario left to the libraries (NaN / 0) with the kernel's
 * and the controller's defaults and the plant step from sk_default_dt. */
void run_fill_defaults(scn_scenario *s);

/* The loop's limits: the shortest control period, s, and the most periods a run counts
 * (1e6 s, the longest duration, at the shortest period). */
#define RUN_PERIOD_MIN 1e-5
#define RUN_PERIODS_MAX 1e11
/* The scenario's settings (defaults filled) against the loop's limits and every rule of
 * sc_init (sc_config_check): 0, or -1 with a one-line message naming the key path, its
 * value in the interface's unit and the bound broken.  run_loop_init calls it first. */
int run_check_settings(const scn_scenario *s, char *err, size_t errlen);

/* Builds the plant and the controller for a scenario whose defaults are filled.
 * link and cmd may be NULL (direct link, schedule).  log may be NULL.  Returns 0,
 * or -1 with a one-line message. */
int run_loop_init(run_loop *L, const scn_scenario *s, const run_link *link,
                  const run_commander *cmd, FILE *log, char *err, size_t errlen);
/* log.bin (docs/logs.md, tools/common/binlog.h) beside or instead of log.csv: writes its
 * header (log.csv's columns with their units) to f through w, and from then on each
 * period's row, the same rows and values as log.csv.  Call after run_loop_init; close with
 * blog_finish(w, complete, ...).  0, or -1 with a message. */
#define RUN_LOG_MAX_COLS 256
int run_loop_binlog(run_loop *L, struct blog_writer_s *w, FILE *f, char *err, size_t errlen);
/* log.csv's columns: names[c] and units[c] (SI: "s", "m", "rad", "m/s", "rad/s", "N m";
 * "" for a code or an index), at most RUN_LOG_MAX_COLS; namebuf holds the numbered names.
 * The count. */
int run_log_columns(const run_loop *L, const char **names, const char **units,
                    char (*namebuf)[24]);
/* One control period (the stages in loop.c).  Returns 0 to go on, 1 when the run is
 * over (duration reached or mission over), -1 on error (message in err). */
int run_loop_period(run_loop *L, char *err, size_t errlen);
void run_loop_free(run_loop *L);

/* The plant's sensors for the current state (stage 1). */
void run_sense(const run_loop *L, run_sensors *sens);

/* The scenario's metrics for the run so far (docs/paper-results.md), a new object. */
json_t *run_metrics(const run_loop *L);

/* metrics.following: flags for a run that never reaches its speed band, its heading
 * band, or whose torques saturate (sat: fraction of periods), with the likely cause
 * from the design rule's bounds (docs/tuning.md).  A new object. */
json_t *run_follow_check(const run_loop *L, int speed_in_band, int heading_in_band,
                         double sat);

/* Wrap an angle to (-pi, pi]. */
double run_wrap_pi(double a);

#ifdef __cplusplus
}
#endif
#endif
