/* scenario.h: the scenario file (JSON) that describes one run, and its loader.
 *
 * The format is documented in one place, docs/scenario.md.  At the interface angles
 * are degrees (keys ending in _deg); inside this struct everything is SI and radians.
 *
 * Loading is all-or-nothing: the first unknown key, wrong type or out-of-range value
 * stops the load with a one-line message "FILE: KEY.PATH: what is wrong" (jansson's
 * "FILE:LINE:COLUMN: ..." for syntax errors) and the struct is left freed.
 *
 * Settings that the scenario does not give and that belong to a library (the kernel's
 * friction regularisation, the controller's limits and timeouts, the plant step) are
 * NaN (or 0 for counts) here; the program fills them from that library's defaults and
 * writes the filled values to summary.json.
 *
 * Extension sections: top-level keys owned by other modules (navigation, bus, ...) are
 * parsed by an scn_section the program passes to scn_load_file; see docs/scenario.md,
 * "Adding a section".
 */
#ifndef SNAKE_TOOLS_SCENARIO_H
#define SNAKE_TOOLS_SCENARIO_H

#include <stdbool.h>
#include <stddef.h>

#include <jansson.h>

#include "snake/kernel.h"
#include "snakectl/sc_config.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SCN_MAX_EXT 8      /* extension sections one load can carry */
#define SCN_MAX_CMDS 4096  /* entries of a command schedule        */
#define SCN_ERR_LEN 512    /* a buffer this long holds any message */

/* Outer-layer law (the controller's sc_law): the paper's P law, or PI. */
typedef enum { SCN_LAW_P = 0, SCN_LAW_PI = 1 } scn_law;

/* One entry of the command schedule: from time t on, hold heading and speed. */
typedef struct {
    double t;       /* s                      */
    double heading; /* desired heading, rad   */
    double speed;   /* desired speed, m/s     */
} scn_cmd;

/* An extension section's parsed data, owned by the scenario. */
typedef struct {
    const struct scn_section *section;
    void *data;
} scn_ext;

typedef struct {
    char *path;            /* file it came from ("<string>" for scn_load_string) */
    char preset[32];       /* preset the values started from                      */
    char *description;     /* free text, may be NULL                              */

    struct {
        int links;          /* N                                               */
        double mass;        /* per link, kg                                    */
        double link_length; /* 2 l, m                                          */
        double link_width;  /* 2 w, m                                          */
        int imu_link;       /* 1-based link carrying the IMU                   */
    } robot;

    struct {
        sk_friction model;
        double mu_t, mu_n;  /* Coulomb coefficients (eq. 3)                    */
        double c_t, c_n;    /* viscous coefficients, N s/m                     */
        double v_eps;       /* regularised sign velocity scale, m/s (NaN: kernel default) */
        double gravity;     /* m/s^2                                           */
    } friction;

    struct {
        double alpha;       /* amplitude, rad (eq. 7)                          */
        double beta;        /* phase shift between joints, rad                 */
        double omega0;      /* base frequency, rad/s (eq. 6)                   */
        double omega_min, omega_max; /* rad/s (NaN: controller default)        */
        double gamma_max;   /* |gamma_c| limit, rad (NaN: controller default)  */
        double phi_max;     /* |phi_d| limit (joint range), rad (NaN: controller default) */
        double start_ramp;  /* s to ramp the amplitude up on start (NaN: controller default) */
        double stop_ramp;   /* s to ramp it down in safe stop (NaN: controller default) */
    } gait;

    struct {
        double kp, kd;      /* inner PD (eq. 9), N m/rad, N m s/rad            */
        double tau_max;     /* N m (NaN: controller default)                   */
        double k_gamma;     /* heading gain, rad of gamma per rad of error (eq. 5) */
        double k_omega;     /* velocity gain, s/m (eq. 6)                      */
        scn_law heading_law, speed_law;
        double ki_gamma;    /* 1/s, PI law only                                */
        double ki_omega;    /* 1/m, PI law only                                */
    } gains;

    struct {
        double vel_filter_tc;     /* s (NaN: controller default) */
        double heading_filter_tc; /* s (NaN: controller default) */
    } estimation;

    struct {
        double sensor_timeout;    /* s (NaN: controller default) */
        double cmd_timeout;       /* s (NaN: controller default) */
        double speed_cmd_max;     /* m/s (NaN: controller default) */
    } supervision;

    struct {
        double control_period;    /* Tc, s                                        */
        int plant_substeps;       /* k, plant step h = Tc / k (0: from sk_default_dt) */
        sk_integrator integrator;
        double duration;          /* s                                            */
    } timing;

    scn_cmd *cmds;                /* schedule, cmds[0].t == 0, strictly increasing t */
    int n_cmds;

    struct {
        double x, y;              /* tail tip P1, m                             */
        double heading;           /* absolute angle of every link, rad (straight body) */
    } initial;

    struct {
        double settle_time;       /* metrics use t >= settle_time, s (NaN: duration / 2) */
        double heading_tol;       /* "reached" band around the heading command, rad */
        int log_every;            /* one log.csv row every log_every periods    */
        int log_format;           /* SCN_LOG_CSV (default), _BINARY, _BOTH      */
    } analysis;

    scn_ext ext[SCN_MAX_EXT];     /* extension sections present in the file      */
    int n_ext;

    /* Preset "auto" (docs/tuning.md): the settings derived from the robot, filled by
     * the program (run_fill_defaults), with the bound each came from; NULL otherwise.
     * infeasible: empty, or why this robot cannot follow the command (a run refuses). */
    json_t *derived;
    char infeasible[SCN_ERR_LEN];
} scn_scenario;

/* ---- extension sections ------------------------------------------------------- */

typedef struct scn_ctx scn_ctx; /* parse context: the file name, the error buffer */

typedef struct scn_section {
    const char *key;  /* the top-level key it owns, e.g. "waypoints"                  */
    /* Parse value (the key's JSON) into a new *data; the core sections are already
     * parsed and scn_ctx_scenario gives them.  Returns 0, or -1 after scn_fail. */
    int (*parse)(scn_ctx *ctx, const json_t *value, void **data);
    /* The section's settings, defaults filled, as a new JSON reference (summary.json). */
    json_t *(*dump)(const void *data);
    void (*free)(void *data);
} scn_section;

/* Top-level keys reserved for sections of other modules.  A file that uses one of
 * them without a parser passed to the loader is refused with a clear message. */
extern const char *const scn_reserved_keys[];

/* Helpers for section parsers.  path is the JSON path of obj ("" at top level);
 * each returns 0, or -1 with the message set. */
const scn_scenario *scn_ctx_scenario(const scn_ctx *ctx);
int scn_fail(scn_ctx *ctx, const char *path, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* Refuses any key of obj not in the NULL-terminated list allowed. */
int scn_check_keys(scn_ctx *ctx, const json_t *obj, const char *path,
                   const char *const *allowed);
/* Optional number obj[key] in [lo, hi] into *out (unchanged when absent). */
int scn_get_number(scn_ctx *ctx, const json_t *obj, const char *path, const char *key,
                   double lo, double hi, double *out);
int scn_get_int(scn_ctx *ctx, const json_t *obj, const char *path, const char *key,
                long lo, long hi, int *out);
int scn_get_bool(scn_ctx *ctx, const json_t *obj, const char *path, const char *key,
                 bool *out);
/* Optional string obj[key], one of the NULL-terminated names; *out = its index. */
int scn_get_enum(scn_ctx *ctx, const json_t *obj, const char *path, const char *key,
                 const char *const *names, int *out);
/* obj must be a JSON object (message names path). */
int scn_expect_object(scn_ctx *ctx, const json_t *obj, const char *path);

/* ---- loading ------------------------------------------------------------------ */

/* analysis.log_format: log.csv, log.bin (docs/logs.md) or both; names NULL-terminated. */
enum { SCN_LOG_CSV = 0, SCN_LOG_BINARY = 1, SCN_LOG_BOTH = 2 };
extern const char *const scn_log_format_names[];

/* Names of the presets ("paper", ...), NULL-terminated. */
extern const char *const scn_preset_names[];

/* Fills s with a preset's values (s is overwritten, nothing is freed).  Returns 0,
 * or -1 for an unknown name. */
int scn_preset(scn_scenario *s, const char *name);

/* Loads a scenario file.  ext (n_ext entries, may be NULL) are the extension sections
 * this program understands.  Returns 0, or -1 with a one-line message in err. */
int scn_load_file(scn_scenario *s, const char *path, const scn_section *const *ext,
                  int n_ext, char *err, size_t errlen);
/* The same from a string; name stands for the file in messages. */
int scn_load_string(scn_scenario *s, const char *text, const char *name,
                    const scn_section *const *ext, int n_ext, char *err, size_t errlen);
void scn_free(scn_scenario *s);

/* The data of extension section key, or NULL when the file did not have it. */
void *scn_ext_data(const scn_scenario *s, const char *key);

/* Command in force at time t (the last schedule entry with entry.t <= t). */
void scn_command_at(const scn_scenario *s, double t, double *heading, double *speed);

/* Every setting in the scenario format (degrees at the interface), as a new JSON
 * object; NaN values (library defaults not filled) are written as null. */
json_t *scn_settings_json(const scn_scenario *s);

#ifdef __cplusplus
}
#endif
#endif
