/* scenario.c: the scenario loader (format: docs/scenario.md).
 *
 * Why all-or-nothing and strict: a typo in a key ("k_gama") silently falling back to a
 * default gives a run that looks right and is not; every key is checked against the
 * list of its section, every value against its type and range.
 */
#include "scenario.h"

#include <math.h>
#include <stdint.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SCN_PI 3.14159265358979323846
#define DEG (SCN_PI / 180.0)
/* plant_step must divide control_period into an integer count within this relative
 * error (decimal steps like 0.0005 are not exact in binary). */
#define SUBSTEP_REL_TOL 1e-9

struct scn_ctx {
    const char *file;
    char *err;
    size_t errlen;
    const scn_scenario *s;
};

const char *const scn_reserved_keys[] = {"waypoints", "obstacles", "sensor", "nav", "bus", NULL};
const char *const scn_preset_names[] = {"paper", "tuned", "auto", NULL};

static const char *const friction_names[] = {"none", "coulomb", "viscous", NULL};
static const char *const integrator_names[] = {"rk4", "euler", "implicit", "rosenbrock", NULL};
static const char *const law_names[] = {"P", "PI", NULL};

/* ---- presets ------------------------------------------------------------------- */

/* The paper's robot and controller (section V; docs/design.md, "The paper's parameters").
 * Settings the paper does not give are NaN / 0: the libraries' defaults, filled in by the
 * program. */
static void preset_paper(scn_scenario *s)
{
    s->robot.links = 6;
    s->robot.mass = 0.1;
    s->robot.link_length = 0.16;
    s->robot.link_width = 0.05;
    s->robot.imu_link = 0; /* resolved to the head link N after loading */

    s->friction.model = SK_FRICTION_COULOMB;
    s->friction.mu_t = 0.05;
    s->friction.mu_n = 0.5;
    s->friction.c_t = NAN;
    s->friction.c_n = NAN;
    s->friction.v_eps = NAN;
    s->friction.gravity = 9.81;

    s->gait.alpha = SCN_PI / 12.0;
    s->gait.beta = 2.0 * SCN_PI / 5.0;
    s->gait.omega0 = 2.0 * SCN_PI;
    s->gait.omega_min = NAN;
    s->gait.omega_max = NAN;
    s->gait.gamma_max = NAN;
    s->gait.phi_max = NAN;
    s->gait.start_ramp = NAN;
    s->gait.stop_ramp = NAN;

    s->gains.kp = 1.25;
    s->gains.kd = 0.1;
    s->gains.tau_max = NAN;
    s->gains.k_gamma = 0.05;
    s->gains.k_omega = 6.0;
    s->gains.heading_law = SCN_LAW_P;
    s->gains.speed_law = SCN_LAW_P;
    s->gains.ki_gamma = NAN;
    s->gains.ki_omega = NAN;

    s->estimation.vel_filter_tc = NAN;
    s->estimation.heading_filter_tc = NAN;
    s->supervision.sensor_timeout = NAN;
    s->supervision.cmd_timeout = NAN;
    s->supervision.speed_cmd_max = NAN;

    /* 2 ms: every frame of one period fits a 1 Mbit/s CAN bus at <= 70 % load. */
    s->timing.control_period = 0.002;
    s->timing.plant_substeps = 0;
    s->timing.integrator = SK_RK4;
    s->timing.duration = 40.0;

    s->initial.x = 0.0;
    s->initial.y = 0.0;
    s->initial.heading = 0.0;

    s->analysis.settle_time = NAN; /* half the duration, resolved by the program */
    s->analysis.heading_tol = 5.0 * DEG;
    s->analysis.log_every = 1;
    s->analysis.log_format = SCN_LOG_CSV;
}

/* The paper's robot and experiments with the gains that reproduce the paper's figures
 * at the 500 Hz control rate of the CAN bus budget (docs/paper-results.md says why
 * each differs):
 *  - kd 0.1 -> 0.05: at Tc = 2 ms the paper's D gain on 0.1 kg links is beyond the
 *    sampled loop's stability limit (the torques chatter between +-tau_max);
 *  - kp 1.25 -> 4: the joints must bend against the ground friction to form the wave;
 *    at 1.25 the wave collapses and the robot barely moves;
 *  - omega0 2 pi -> 2.005 rad/s: the P law (eq. 6) is exact only where the gait's own
 *    speed at omega0 equals the command; this puts it between 0.14 and 0.17 m/s;
 *  - k_gamma 0.05 -> 0.2 rad/rad: the 45 deg turn in about 10 s and 1 m;
 *  - heading filter 1.5 s: gamma_c must not follow theta_bar's +-4 deg gait ripple;
 *  - v_eps pinned at 1 mm/s (the kernel's default when tuned): the speed the gait gives
 *    at omega0, which the P law relies on, depends on the friction's regularisation;
 *  - the controller defaults the figures depend on pinned at their values when tuned
 *    (no speed filter, no start ramp, 30 deg bias limit), so that a change of the
 *    library's defaults does not move the tuned results. */
static void preset_tuned(scn_scenario *s)
{
    preset_paper(s);
    s->gains.kd = 0.05;
    s->gains.kp = 4.0;
    s->gait.omega0 = 2.005;
    s->gains.k_gamma = 0.2;
    s->estimation.heading_filter_tc = 1.5;
    s->friction.v_eps = 1e-3;
    s->estimation.vel_filter_tc = 0.0;
    s->gait.start_ramp = 0.0;
    s->gait.gamma_max = SCN_PI / 6.0;
}

/* The paper's robot (replaced by the file's robot and friction) with every setting the
 * design rule of docs/tuning.md derives left NaN: the program computes them from the
 * robot, the friction, the control period and the torque limit (run_fill_defaults,
 * tools/run/autotune.c).  A value the file gives wins over the derived one.  The laws
 * are PI (the P law leaves an error wherever the feed-forward is not exact). */
static void preset_auto(scn_scenario *s)
{
    preset_paper(s);
    s->gains.kp = NAN;
    s->gains.kd = NAN;
    s->gait.omega0 = NAN;
    s->gains.k_gamma = NAN;
    s->gains.k_omega = NAN;
    s->gains.speed_law = SCN_LAW_PI;
    s->gains.ki_omega = NAN;
    s->estimation.heading_filter_tc = NAN;
    s->estimation.vel_filter_tc = 0.0;
    s->gait.start_ramp = NAN;
    s->supervision.speed_cmd_max = NAN;
}

int scn_preset(scn_scenario *s, const char *name)
{
    void (*fill)(scn_scenario *) = NULL;
    if (strcmp(name, "paper") == 0) fill = preset_paper;
    else if (strcmp(name, "tuned") == 0) fill = preset_tuned;
    else if (strcmp(name, "auto") == 0) fill = preset_auto;
    else return -1;
    memset(s, 0, sizeof *s);
    snprintf(s->preset, sizeof s->preset, "%s", name);
    fill(s);
    return 0;
}

/* ---- helpers ------------------------------------------------------------------- */

const scn_scenario *scn_ctx_scenario(const scn_ctx *ctx) { return ctx->s; }

int scn_fail(scn_ctx *ctx, const char *path, const char *key, const char *fmt, ...)
{
    char msg[SCN_ERR_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    const char *dot = (path && *path && key && *key) ? "." : "";
    snprintf(ctx->err, ctx->errlen, "%s: %s%s%s: %s", ctx->file, path ? path : "", dot,
             key ? key : "", msg);
    return -1;
}

static const char *type_name(const json_t *v)
{
    switch (json_typeof(v)) {
    case JSON_OBJECT: return "an object";
    case JSON_ARRAY: return "an array";
    case JSON_STRING: return "a string";
    case JSON_INTEGER: return "an integer";
    case JSON_REAL: return "a number";
    case JSON_TRUE:
    case JSON_FALSE: return "a boolean";
    case JSON_NULL: return "null";
    }
    return "?";
}

int scn_expect_object(scn_ctx *ctx, const json_t *obj, const char *path)
{
    if (json_is_object(obj)) return 0;
    return scn_fail(ctx, path, NULL, "must be an object, not %s", type_name(obj));
}

int scn_check_keys(scn_ctx *ctx, const json_t *obj, const char *path,
                   const char *const *allowed)
{
    const char *key;
    json_t *v;
    json_object_foreach((json_t *)(uintptr_t)obj, key, v) {
        int ok = 0;
        for (const char *const *a = allowed; *a; a++)
            if (strcmp(*a, key) == 0) { ok = 1; break; }
        if (!ok) {
            char list[SCN_ERR_LEN] = "";
            size_t n = 0;
            for (const char *const *a = allowed; *a && n < sizeof list; a++)
                n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "", *a);
            return scn_fail(ctx, path, key, "unknown key (known: %s)", list);
        }
    }
    return 0;
}

static int get_num_raw(scn_ctx *ctx, const json_t *obj, const char *path, const char *key,
                       double *out, int *present)
{
    const json_t *v = json_object_get(obj, key);
    *present = v != NULL;
    if (!v) return 0;
    if (!json_is_number(v))
        return scn_fail(ctx, path, key, "must be a number, not %s", type_name(v));
    *out = json_number_value(v);
    if (!isfinite(*out)) return scn_fail(ctx, path, key, "must be finite");
    return 0;
}

int scn_get_number(scn_ctx *ctx, const json_t *obj, const char *path, const char *key,
                   double lo, double hi, double *out)
{
    double x = 0.0;
    int present;
    if (get_num_raw(ctx, obj, path, key, &x, &present)) return -1;
    if (!present) return 0;
    if (!(x >= lo && x <= hi))
        return scn_fail(ctx, path, key, "%.9g is out of range [%.9g, %.9g]", x, lo, hi);
    *out = x;
    return 0;
}

/* Optional number in (0, hi]. */
static int get_positive(scn_ctx *ctx, const json_t *obj, const char *path, const char *key,
                        double hi, double *out)
{
    double x = 0.0;
    int present;
    if (get_num_raw(ctx, obj, path, key, &x, &present)) return -1;
    if (!present) return 0;
    if (!(x > 0.0 && x <= hi))
        return scn_fail(ctx, path, key, "%.9g is out of range (0, %.9g]", x, hi);
    *out = x;
    return 0;
}

/* Optional angle in degrees, [lo, hi] degrees, stored in radians. */
static int get_deg(scn_ctx *ctx, const json_t *obj, const char *path, const char *key,
                   double lo, double hi, double *out_rad)
{
    double x = NAN;
    if (scn_get_number(ctx, obj, path, key, lo, hi, &x)) return -1;
    if (!isnan(x)) *out_rad = x * DEG;
    return 0;
}

/* An angle in (0, hi] degrees, into radians. */
static int get_deg_positive(scn_ctx *ctx, const json_t *obj, const char *path,
                            const char *key, double hi, double *out_rad)
{
    double x = NAN;
    if (get_positive(ctx, obj, path, key, hi, &x)) return -1;
    if (!isnan(x)) *out_rad = x * DEG;
    return 0;
}

int scn_get_int(scn_ctx *ctx, const json_t *obj, const char *path, const char *key,
                long lo, long hi, int *out)
{
    const json_t *v = json_object_get(obj, key);
    if (!v) return 0;
    if (!json_is_integer(v))
        return scn_fail(ctx, path, key, "must be an integer, not %s", type_name(v));
    json_int_t x = json_integer_value(v);
    if (x < lo || x > hi)
        return scn_fail(ctx, path, key, "%lld is out of range [%ld, %ld]", (long long)x, lo, hi);
    *out = (int)x;
    return 0;
}

int scn_get_bool(scn_ctx *ctx, const json_t *obj, const char *path, const char *key,
                 bool *out)
{
    const json_t *v = json_object_get(obj, key);
    if (!v) return 0;
    if (!json_is_boolean(v))
        return scn_fail(ctx, path, key, "must be true or false, not %s", type_name(v));
    *out = json_is_true(v);
    return 0;
}

int scn_get_enum(scn_ctx *ctx, const json_t *obj, const char *path, const char *key,
                 const char *const *names, int *out)
{
    const json_t *v = json_object_get(obj, key);
    if (!v) return 0;
    if (!json_is_string(v))
        return scn_fail(ctx, path, key, "must be a string, not %s", type_name(v));
    const char *str = json_string_value(v);
    char list[256] = "";
    size_t n = 0;
    for (int i = 0; names[i]; i++) {
        if (strcmp(names[i], str) == 0) { *out = i; return 0; }
        if (n < sizeof list)
            n += (size_t)snprintf(list + n, sizeof list - n, "%s\"%s\"", i ? ", " : "", names[i]);
    }
    return scn_fail(ctx, path, key, "\"%s\" is not one of %s", str, list);
}

/* Optional sub-object: *sub = obj[key] or NULL; refuses a non-object. */
static int get_section(scn_ctx *ctx, const json_t *root, const char *key,
                       const char *const *allowed, const json_t **sub)
{
    *sub = json_object_get(root, key);
    if (!*sub) return 0;
    if (!json_is_object(*sub))
        return scn_fail(ctx, key, NULL, "must be an object, not %s", type_name(*sub));
    return scn_check_keys(ctx, *sub, key, allowed);
}

/* ---- the core sections ----------------------------------------------------------- */

static int parse_robot(scn_ctx *c, const json_t *root, scn_scenario *s)
{
    static const char *const keys[] = {"links", "mass", "link_length", "link_width",
                                       "imu_link", NULL};
    const json_t *o;
    if (get_section(c, root, "robot", keys, &o)) return -1;
    if (!o) return 0;
    const char *p = "robot";
    if (scn_get_int(c, o, p, "links", 2, SC_MAX_LINKS, &s->robot.links) ||
        get_positive(c, o, p, "mass", 1e3, &s->robot.mass) ||
        get_positive(c, o, p, "link_length", 10.0, &s->robot.link_length) ||
        scn_get_number(c, o, p, "link_width", 0.0, 10.0, &s->robot.link_width) ||
        scn_get_int(c, o, p, "imu_link", 1, SC_MAX_LINKS, &s->robot.imu_link))
        return -1;
    if (s->robot.imu_link > s->robot.links)
        return scn_fail(c, p, "imu_link", "%d is beyond robot.links (%d)", s->robot.imu_link,
                        s->robot.links);
    return 0;
}

static int parse_friction(scn_ctx *c, const json_t *root, scn_scenario *s)
{
    static const char *const keys[] = {"model", "mu_t", "mu_n", "c_t", "c_n", "v_eps",
                                       "gravity", NULL};
    const json_t *o;
    if (get_section(c, root, "friction", keys, &o)) return -1;
    if (!o) return 0;
    const char *p = "friction";
    int model = (int)s->friction.model;
    if (scn_get_enum(c, o, p, "model", friction_names, &model) ||
        scn_get_number(c, o, p, "mu_t", 0.0, 10.0, &s->friction.mu_t) ||
        scn_get_number(c, o, p, "mu_n", 0.0, 10.0, &s->friction.mu_n) ||
        scn_get_number(c, o, p, "c_t", 0.0, 1e3, &s->friction.c_t) ||
        scn_get_number(c, o, p, "c_n", 0.0, 1e3, &s->friction.c_n) ||
        get_positive(c, o, p, "v_eps", 1.0, &s->friction.v_eps) ||
        scn_get_number(c, o, p, "gravity", 0.0, 100.0, &s->friction.gravity))
        return -1;
    s->friction.model = (sk_friction)model;
    return 0;
}

static int parse_gait(scn_ctx *c, const json_t *root, scn_scenario *s)
{
    static const char *const keys[] = {"alpha_deg", "beta_deg", "omega0", "omega_min",
                                       "omega_max", "gamma_max_deg", "phi_max_deg",
                                       "start_ramp", "stop_ramp", NULL};
    const json_t *o;
    if (get_section(c, root, "gait", keys, &o)) return -1;
    if (!o) return 0;
    const char *p = "gait";
    if (get_deg(c, o, p, "alpha_deg", 0.0, 90.0, &s->gait.alpha) ||
        get_deg(c, o, p, "beta_deg", 0.0, 360.0, &s->gait.beta) ||
        get_positive(c, o, p, "omega0", 1e3, &s->gait.omega0) ||
        scn_get_number(c, o, p, "omega_min", 0.0, 1e3, &s->gait.omega_min) ||
        get_positive(c, o, p, "omega_max", 1e3, &s->gait.omega_max) ||
        get_deg(c, o, p, "gamma_max_deg", 0.0, 90.0, &s->gait.gamma_max) ||
        get_deg_positive(c, o, p, "phi_max_deg", 180.0, &s->gait.phi_max) ||
        scn_get_number(c, o, p, "start_ramp", 0.0, 1e3, &s->gait.start_ramp) ||
        scn_get_number(c, o, p, "stop_ramp", 0.0, 1e3, &s->gait.stop_ramp))
        return -1;
    return 0;
}

static int parse_gains(scn_ctx *c, const json_t *root, scn_scenario *s)
{
    static const char *const keys[] = {"kp", "kd", "tau_max", "k_gamma", "k_omega",
                                       "heading_law", "speed_law", "ki_gamma", "ki_omega",
                                       NULL};
    const json_t *o;
    if (get_section(c, root, "gains", keys, &o)) return -1;
    if (!o) return 0;
    const char *p = "gains";
    int hl = (int)s->gains.heading_law, sl = (int)s->gains.speed_law;
    if (scn_get_number(c, o, p, "kp", 0.0, 1e3, &s->gains.kp) ||
        scn_get_number(c, o, p, "kd", 0.0, 1e3, &s->gains.kd) ||
        get_positive(c, o, p, "tau_max", 1e3, &s->gains.tau_max) ||
        scn_get_number(c, o, p, "k_gamma", 0.0, 1e3, &s->gains.k_gamma) ||
        scn_get_number(c, o, p, "k_omega", 0.0, 1e3, &s->gains.k_omega) ||
        scn_get_enum(c, o, p, "heading_law", law_names, &hl) ||
        scn_get_enum(c, o, p, "speed_law", law_names, &sl) ||
        scn_get_number(c, o, p, "ki_gamma", 0.0, 1e3, &s->gains.ki_gamma) ||
        scn_get_number(c, o, p, "ki_omega", 0.0, 1e3, &s->gains.ki_omega))
        return -1;
    s->gains.heading_law = (scn_law)hl;
    s->gains.speed_law = (scn_law)sl;
    return 0;
}

static int parse_estimation(scn_ctx *c, const json_t *root, scn_scenario *s)
{
    static const char *const keys[] = {"vel_filter_tc", "heading_filter_tc", NULL};
    const json_t *o;
    if (get_section(c, root, "estimation", keys, &o)) return -1;
    if (!o) return 0;
    return scn_get_number(c, o, "estimation", "vel_filter_tc", 0.0, 100.0,
                          &s->estimation.vel_filter_tc) ||
           scn_get_number(c, o, "estimation", "heading_filter_tc", 0.0, 100.0,
                          &s->estimation.heading_filter_tc)
               ? -1 : 0;
}

static int parse_supervision(scn_ctx *c, const json_t *root, scn_scenario *s)
{
    static const char *const keys[] = {"sensor_timeout", "cmd_timeout", "speed_cmd_max", NULL};
    const json_t *o;
    if (get_section(c, root, "supervision", keys, &o)) return -1;
    if (!o) return 0;
    const char *p = "supervision";
    return get_positive(c, o, p, "sensor_timeout", 1e3, &s->supervision.sensor_timeout) ||
           get_positive(c, o, p, "cmd_timeout", 1e3, &s->supervision.cmd_timeout) ||
           get_positive(c, o, p, "speed_cmd_max", 10.0, &s->supervision.speed_cmd_max)
               ? -1 : 0;
}

static int parse_timing(scn_ctx *c, const json_t *root, scn_scenario *s)
{
    static const char *const keys[] = {"control_period", "plant_substeps", "plant_step",
                                       "integrator", "duration", NULL};
    const json_t *o;
    if (get_section(c, root, "timing", keys, &o)) return -1;
    if (!o) return 0;
    const char *p = "timing";
    int integ = (int)s->timing.integrator;
    double h = NAN;
    if (get_positive(c, o, p, "control_period", 1.0, &s->timing.control_period) ||
        scn_get_int(c, o, p, "plant_substeps", 1, 100000, &s->timing.plant_substeps) ||
        get_positive(c, o, p, "plant_step", 1.0, &h) ||
        scn_get_enum(c, o, p, "integrator", integrator_names, &integ) ||
        get_positive(c, o, p, "duration", 1e6, &s->timing.duration))
        return -1;
    s->timing.integrator = (sk_integrator)integ;
    if (!isnan(h)) {
        /* The plant step must be Tc / k: torques are held over whole plant steps. */
        double k = s->timing.control_period / h;
        double kr = floor(k + 0.5);
        if (kr < 1.0 || fabs(k - kr) > SUBSTEP_REL_TOL * kr || kr > 100000.0)
            return scn_fail(c, p, "plant_step",
                            "%.9g does not divide control_period %.9g into whole steps", h,
                            s->timing.control_period);
        if (json_object_get(o, "plant_substeps") && (int)kr != s->timing.plant_substeps)
            return scn_fail(c, p, "plant_step",
                            "%.9g disagrees with plant_substeps %d (control_period / "
                            "plant_substeps = %.9g)",
                            h, s->timing.plant_substeps,
                            s->timing.control_period / s->timing.plant_substeps);
        s->timing.plant_substeps = (int)kr;
    }
    return 0;
}

static int parse_cmd_entry(scn_ctx *c, const json_t *o, const char *path, scn_cmd *cmd,
                           int need_t)
{
    static const char *const keys_t[] = {"t", "heading_deg", "speed", NULL};
    static const char *const keys_c[] = {"heading_deg", "speed", NULL};
    if (scn_expect_object(c, o, path) || scn_check_keys(c, o, path, need_t ? keys_t : keys_c))
        return -1;
    if (need_t) {
        if (!json_object_get(o, "t")) return scn_fail(c, path, "t", "missing");
        if (scn_get_number(c, o, path, "t", 0.0, 1e6, &cmd->t)) return -1;
    }
    /* Heading is continuous (theta_bar is never wrapped), so turns beyond 180 deg are
     * meaningful; the bound only catches nonsense. */
    return get_deg(c, o, path, "heading_deg", -3600.0, 3600.0, &cmd->heading) ||
           scn_get_number(c, o, path, "speed", 0.0, 10.0, &cmd->speed)
               ? -1 : 0;
}

static int parse_commands(scn_ctx *c, const json_t *root, scn_scenario *s)
{
    static const char *const keys[] = {"heading_deg", "speed", "schedule", NULL};
    const json_t *o;
    if (get_section(c, root, "commands", keys, &o)) return -1;
    if (!o) return 0;
    const json_t *sch = json_object_get(o, "schedule");
    if (!sch) return parse_cmd_entry(c, o, "commands", &s->cmds[0], 0);
    if (json_object_get(o, "heading_deg") || json_object_get(o, "speed"))
        return scn_fail(c, "commands", "schedule",
                        "give either heading_deg and speed or a schedule, not both");
    if (!json_is_array(sch))
        return scn_fail(c, "commands", "schedule", "must be an array, not %s", type_name(sch));
    size_t n = json_array_size(sch);
    if (n < 1 || n > SCN_MAX_CMDS)
        return scn_fail(c, "commands", "schedule", "must have 1 to %d entries, not %zu",
                        SCN_MAX_CMDS, n);
    scn_cmd *cmds = calloc(n, sizeof *cmds);
    if (!cmds) return scn_fail(c, "commands", "schedule", "out of memory");
    free(s->cmds);
    s->cmds = cmds;
    s->n_cmds = (int)n;
    for (size_t i = 0; i < n; i++) {
        char path[64];
        snprintf(path, sizeof path, "commands.schedule[%zu]", i);
        /* Each entry holds what it does not give from the entry before it. */
        cmds[i] = i ? cmds[i - 1] : (scn_cmd){0.0, 0.0, 0.17};
        if (parse_cmd_entry(c, json_array_get(sch, i), path, &cmds[i], 1)) return -1;
        if (i == 0 && cmds[i].t != 0.0)
            return scn_fail(c, path, "t", "the first entry must start at 0, not %.9g",
                            cmds[i].t);
        if (i > 0 && !(cmds[i].t > cmds[i - 1].t))
            return scn_fail(c, path, "t", "%.9g is not after the entry before (%.9g)",
                            cmds[i].t, cmds[i - 1].t);
    }
    return 0;
}

static int parse_initial(scn_ctx *c, const json_t *root, scn_scenario *s)
{
    static const char *const keys[] = {"x", "y", "heading_deg", NULL};
    const json_t *o;
    if (get_section(c, root, "initial", keys, &o)) return -1;
    if (!o) return 0;
    return scn_get_number(c, o, "initial", "x", -1e6, 1e6, &s->initial.x) ||
           scn_get_number(c, o, "initial", "y", -1e6, 1e6, &s->initial.y) ||
           get_deg(c, o, "initial", "heading_deg", -360.0, 360.0, &s->initial.heading)
               ? -1 : 0;
}

const char *const scn_log_format_names[] = {"csv", "binary", "both", NULL};

static int parse_analysis(scn_ctx *c, const json_t *root, scn_scenario *s)
{
    static const char *const keys[] = {"settle_time", "heading_tol_deg", "log_every",
                                       "log_format", NULL};
    const json_t *o;
    if (get_section(c, root, "analysis", keys, &o)) return -1;
    if (!o) return 0;
    double tol = NAN;
    if (scn_get_number(c, o, "analysis", "settle_time", 0.0, 1e6, &s->analysis.settle_time) ||
        scn_get_number(c, o, "analysis", "heading_tol_deg", 0.0, 90.0, &tol) ||
        scn_get_int(c, o, "analysis", "log_every", 1, 1000000, &s->analysis.log_every) ||
        scn_get_enum(c, o, "analysis", "log_format", scn_log_format_names,
                     &s->analysis.log_format))
        return -1;
    if (!isnan(tol)) {
        if (!(tol > 0.0)) return scn_fail(c, "analysis", "heading_tol_deg", "must be > 0");
        s->analysis.heading_tol = tol * DEG;
    }
    return 0;
}

/* ---- loading -------------------------------------------------------------------- */

static const char *const core_keys[] = {"preset", "description", "robot", "friction",
                                        "gait", "gains", "estimation", "supervision",
                                        "timing", "commands", "initial", "analysis", NULL};

static int is_in(const char *const *list, const char *key)
{
    for (; *list; list++)
        if (strcmp(*list, key) == 0) return 1;
    return 0;
}

static const scn_section *find_ext(const scn_section *const *ext, int n_ext, const char *key)
{
    for (int i = 0; i < n_ext; i++)
        if (ext[i] && strcmp(ext[i]->key, key) == 0) return ext[i];
    return NULL;
}

static int load_root(scn_scenario *s, const json_t *root, scn_ctx *c,
                     const scn_section *const *ext, int n_ext)
{
    if (!json_is_object(root))
        return scn_fail(c, "", NULL, "the top level must be an object, not %s", type_name(root));

    const char *preset = "paper";
    const json_t *pv = json_object_get(root, "preset");
    if (pv) {
        if (!json_is_string(pv))
            return scn_fail(c, "preset", NULL, "must be a string, not %s", type_name(pv));
        preset = json_string_value(pv);
    }
    if (scn_preset(s, preset)) {
        char list[128] = "";
        size_t n = 0;
        for (int i = 0; scn_preset_names[i]; i++)
            n += (size_t)snprintf(list + n, sizeof list - n, "%s\"%s\"", i ? ", " : "",
                                  scn_preset_names[i]);
        return scn_fail(c, "preset", NULL, "\"%s\" is not one of %s", preset, list);
    }
    c->s = s;
    s->cmds = calloc(1, sizeof *s->cmds);
    if (!s->cmds) return scn_fail(c, "commands", NULL, "out of memory");
    s->n_cmds = 1;
    s->cmds[0] = (scn_cmd){0.0, 0.0, 0.17};

    const char *key;
    json_t *v;
    json_object_foreach((json_t *)(uintptr_t)root, key, v) {
        if (is_in(core_keys, key) || find_ext(ext, n_ext, key)) continue;
        if (is_in(scn_reserved_keys, key))
            return scn_fail(c, key, NULL,
                            "section reserved for a module this program does not include "
                            "(see docs/scenario.md)");
        char list[SCN_ERR_LEN] = "";
        size_t n = 0;
        for (const char *const *a = core_keys; *a; a++)
            n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "", *a);
        for (int i = 0; i < n_ext && n < sizeof list; i++)
            n += (size_t)snprintf(list + n, sizeof list - n, ", %s", ext[i]->key);
        return scn_fail(c, key, NULL, "unknown key (known: %s)", list);
    }

    const json_t *d = json_object_get(root, "description");
    if (d) {
        if (!json_is_string(d))
            return scn_fail(c, "description", NULL, "must be a string, not %s", type_name(d));
        s->description = strdup(json_string_value(d));
    }

    if (parse_robot(c, root, s) || parse_friction(c, root, s) || parse_gait(c, root, s) ||
        parse_gains(c, root, s) || parse_estimation(c, root, s) ||
        parse_supervision(c, root, s) || parse_timing(c, root, s) ||
        parse_commands(c, root, s) || parse_initial(c, root, s) || parse_analysis(c, root, s))
        return -1;

    /* Checks across keys. */
    if (s->robot.imu_link == 0) s->robot.imu_link = s->robot.links;
    if (s->robot.imu_link > s->robot.links)
        return scn_fail(c, "robot", "imu_link", "%d is beyond robot.links (%d)",
                        s->robot.imu_link, s->robot.links);
    if (!isnan(s->gait.omega_min) && !isnan(s->gait.omega_max) &&
        !(s->gait.omega_min <= s->gait.omega_max))
        return scn_fail(c, "gait", "omega_min", "%.9g is above gait.omega_max %.9g",
                        s->gait.omega_min, s->gait.omega_max);
    if (!isnan(s->gait.omega_max) && s->gait.omega0 > s->gait.omega_max)
        return scn_fail(c, "gait", "omega0", "%.9g is above gait.omega_max %.9g",
                        s->gait.omega0, s->gait.omega_max);
    if (!isnan(s->gait.omega_min) && s->gait.omega0 < s->gait.omega_min)
        return scn_fail(c, "gait", "omega0", "%.9g is below gait.omega_min %.9g",
                        s->gait.omega0, s->gait.omega_min);
    if (!isnan(s->analysis.settle_time) && s->analysis.settle_time >= s->timing.duration)
        return scn_fail(c, "analysis", "settle_time",
                        "%.9g leaves nothing to measure: timing.duration is %.9g",
                        s->analysis.settle_time, s->timing.duration);
    if (s->cmds[s->n_cmds - 1].t >= s->timing.duration)
        return scn_fail(c, "commands", "schedule",
                        "the last entry (t = %.9g) starts at or after timing.duration %.9g",
                        s->cmds[s->n_cmds - 1].t, s->timing.duration);

    /* Extension sections, in the order the program lists them. */
    for (int i = 0; i < n_ext; i++) {
        const json_t *ev = json_object_get(root, ext[i]->key);
        if (!ev) continue;
        if (s->n_ext >= SCN_MAX_EXT)
            return scn_fail(c, ext[i]->key, NULL, "too many extension sections");
        void *data = NULL;
        if (ext[i]->parse(c, ev, &data)) {
            if (data && ext[i]->free) ext[i]->free(data);
            return -1;
        }
        s->ext[s->n_ext].section = ext[i];
        s->ext[s->n_ext].data = data;
        s->n_ext++;
    }
    return 0;
}

static int finish_load(scn_scenario *s, json_t *root, const char *name,
                       const scn_section *const *ext, int n_ext, char *err, size_t errlen)
{
    scn_ctx c = {name, err, errlen, NULL};
    memset(s, 0, sizeof *s);
    int rc = load_root(s, root, &c, ext, n_ext);
    json_decref(root);
    if (rc == 0) {
        s->path = strdup(name);
        if (!s->path) { snprintf(err, errlen, "%s: out of memory", name); rc = -1; }
    }
    if (rc) scn_free(s);
    return rc;
}

/* A message stays one line whatever the file holds (a key, or the text near a syntax
 * error, quoted with a newline or another control character in it): those become '?'. */
static int one_line(int rc, char *err)
{
    for (char *p = err; rc != 0 && *p; p++)
        if ((unsigned char)*p < 0x20 || *p == 0x7F) *p = '?';
    return rc;
}

int scn_load_file(scn_scenario *s, const char *path, const scn_section *const *ext,
                  int n_ext, char *err, size_t errlen)
{
    json_error_t je;
    memset(s, 0, sizeof *s);
    json_t *root = json_load_file(path, JSON_REJECT_DUPLICATES, &je);
    if (!root) {
        if (je.line > 0)
            snprintf(err, errlen, "%s:%d:%d: %s", path, je.line, je.column, je.text);
        else
            snprintf(err, errlen, "%s: %s", path, je.text);
        return one_line(-1, err);
    }
    return one_line(finish_load(s, root, path, ext, n_ext, err, errlen), err);
}

int scn_load_string(scn_scenario *s, const char *text, const char *name,
                    const scn_section *const *ext, int n_ext, char *err, size_t errlen)
{
    json_error_t je;
    memset(s, 0, sizeof *s);
    json_t *root = json_loads(text, JSON_REJECT_DUPLICATES, &je);
    if (!root) {
        snprintf(err, errlen, "%s:%d:%d: %s", name, je.line, je.column, je.text);
        return one_line(-1, err);
    }
    return one_line(finish_load(s, root, name, ext, n_ext, err, errlen), err);
}

void scn_free(scn_scenario *s)
{
    if (!s) return;
    for (int i = 0; i < s->n_ext; i++)
        if (s->ext[i].section->free) s->ext[i].section->free(s->ext[i].data);
    free(s->cmds);
    free(s->path);
    free(s->description);
    if (s->derived) json_decref(s->derived);
    memset(s, 0, sizeof *s);
}

void *scn_ext_data(const scn_scenario *s, const char *key)
{
    for (int i = 0; i < s->n_ext; i++)
        if (strcmp(s->ext[i].section->key, key) == 0) return s->ext[i].data;
    return NULL;
}

void scn_command_at(const scn_scenario *s, double t, double *heading, double *speed)
{
    /* Schedules are short; a linear scan from the end is simplest and exact. */
    int i = s->n_cmds - 1;
    while (i > 0 && s->cmds[i].t > t) i--;
    *heading = s->cmds[i].heading;
    *speed = s->cmds[i].speed;
}

/* ---- settings as JSON ------------------------------------------------------------ */

static void put_num(json_t *o, const char *key, double x)
{
    if (!isnan(x)) json_object_set_new(o, key, json_real(x));
}

json_t *scn_settings_json(const scn_scenario *s)
{
    json_t *root = json_object();
    json_object_set_new(root, "preset", json_string(s->preset));
    if (s->description) json_object_set_new(root, "description", json_string(s->description));

    json_t *o = json_object();
    json_object_set_new(o, "links", json_integer(s->robot.links));
    put_num(o, "mass", s->robot.mass);
    put_num(o, "link_length", s->robot.link_length);
    put_num(o, "link_width", s->robot.link_width);
    json_object_set_new(o, "imu_link", json_integer(s->robot.imu_link));
    json_object_set_new(root, "robot", o);

    o = json_object();
    json_object_set_new(o, "model", json_string(friction_names[s->friction.model]));
    put_num(o, "mu_t", s->friction.mu_t);
    put_num(o, "mu_n", s->friction.mu_n);
    put_num(o, "c_t", s->friction.c_t);
    put_num(o, "c_n", s->friction.c_n);
    put_num(o, "v_eps", s->friction.v_eps);
    put_num(o, "gravity", s->friction.gravity);
    json_object_set_new(root, "friction", o);

    o = json_object();
    put_num(o, "alpha_deg", s->gait.alpha / DEG);
    put_num(o, "beta_deg", s->gait.beta / DEG);
    put_num(o, "omega0", s->gait.omega0);
    put_num(o, "omega_min", s->gait.omega_min);
    put_num(o, "omega_max", s->gait.omega_max);
    put_num(o, "gamma_max_deg", s->gait.gamma_max / DEG);
    put_num(o, "phi_max_deg", s->gait.phi_max / DEG);
    put_num(o, "start_ramp", s->gait.start_ramp);
    put_num(o, "stop_ramp", s->gait.stop_ramp);
    json_object_set_new(root, "gait", o);

    o = json_object();
    put_num(o, "kp", s->gains.kp);
    put_num(o, "kd", s->gains.kd);
    put_num(o, "tau_max", s->gains.tau_max);
    put_num(o, "k_gamma", s->gains.k_gamma);
    put_num(o, "k_omega", s->gains.k_omega);
    json_object_set_new(o, "heading_law", json_string(law_names[s->gains.heading_law]));
    json_object_set_new(o, "speed_law", json_string(law_names[s->gains.speed_law]));
    put_num(o, "ki_gamma", s->gains.ki_gamma);
    put_num(o, "ki_omega", s->gains.ki_omega);
    json_object_set_new(root, "gains", o);

    o = json_object();
    put_num(o, "vel_filter_tc", s->estimation.vel_filter_tc);
    put_num(o, "heading_filter_tc", s->estimation.heading_filter_tc);
    json_object_set_new(root, "estimation", o);

    o = json_object();
    put_num(o, "sensor_timeout", s->supervision.sensor_timeout);
    put_num(o, "cmd_timeout", s->supervision.cmd_timeout);
    put_num(o, "speed_cmd_max", s->supervision.speed_cmd_max);
    json_object_set_new(root, "supervision", o);

    o = json_object();
    put_num(o, "control_period", s->timing.control_period);
    if (s->timing.plant_substeps > 0) {
        json_object_set_new(o, "plant_substeps", json_integer(s->timing.plant_substeps));
        put_num(o, "plant_step", s->timing.control_period / s->timing.plant_substeps);
    }
    json_object_set_new(o, "integrator", json_string(integrator_names[s->timing.integrator]));
    put_num(o, "duration", s->timing.duration);
    json_object_set_new(root, "timing", o);

    o = json_object();
    json_t *arr = json_array();
    for (int i = 0; i < s->n_cmds; i++) {
        json_t *e = json_object();
        put_num(e, "t", s->cmds[i].t);
        put_num(e, "heading_deg", s->cmds[i].heading / DEG);
        put_num(e, "speed", s->cmds[i].speed);
        json_array_append_new(arr, e);
    }
    json_object_set_new(o, "schedule", arr);
    json_object_set_new(root, "commands", o);

    o = json_object();
    put_num(o, "x", s->initial.x);
    put_num(o, "y", s->initial.y);
    put_num(o, "heading_deg", s->initial.heading / DEG);
    json_object_set_new(root, "initial", o);

    o = json_object();
    put_num(o, "settle_time", s->analysis.settle_time);
    put_num(o, "heading_tol_deg", s->analysis.heading_tol / DEG);
    json_object_set_new(o, "log_every", json_integer(s->analysis.log_every));
    /* only when not the default, so that a csv run's summary.json keeps its bytes */
    if (s->analysis.log_format != SCN_LOG_CSV)
        json_object_set_new(o, "log_format",
                            json_string(scn_log_format_names[s->analysis.log_format]));
    json_object_set_new(root, "analysis", o);

    for (int i = 0; i < s->n_ext; i++)
        if (s->ext[i].section->dump)
            json_object_set_new(root, s->ext[i].section->key,
                                s->ext[i].section->dump(s->ext[i].data));
    if (s->derived) json_object_set(root, "derived", s->derived);
    return root;
}
