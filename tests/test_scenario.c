/* test_scenario.c: the scenario loader (tools/common/scenario.c, docs/scenario.md).
 * Every refusal the loader makes is exercised here, with the key path the message
 * must name; then what it accepts: presets, units, schedules, round trip, extensions. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"

#define PI 3.14159265358979323846
/* Degrees <-> radians conversions are one multiplication each: a few ulps. */
#define ANGLE_TOL 1e-12

typedef struct {
    const char *json;
    const char *expect; /* substring the message must contain (the key path) */
} refusal;

static const refusal refusals[] = {
    /* syntax and top level */
    {"{\"robot\": {\"links\": 6,}}", "t.json:1:"},
    {"[1, 2]", "top level must be an object"},
    {"{\"robots\": {}}", "t.json: robots: unknown key"},
    {"{\"gains\": {\"kp\": 1}, \"gains\": {\"kp\": 2}}", "duplicate"},
    {"{\"waypoints\": [[2, 0]]}", "waypoints: section reserved"},
    {"{\"bus\": {}}", "bus: section reserved"},
    {"{\"preset\": \"fast\"}", "preset: \"fast\" is not one of"},
    {"{\"preset\": 3}", "preset: must be a string"},
    {"{\"description\": 3}", "description: must be a string"},
    /* sections of the wrong type, unknown keys */
    {"{\"robot\": 6}", "robot: must be an object"},
    {"{\"gains\": {\"k_gama\": 1}}", "gains.k_gama: unknown key"},
    {"{\"friction\": {\"mu\": 1}}", "friction.mu: unknown key"},
    {"{\"timing\": {\"dt\": 1}}", "timing.dt: unknown key"},
    {"{\"gait\": {\"alpha\": 0.2}}", "gait.alpha: unknown key"},
    {"{\"estimation\": {\"tc\": 1}}", "estimation.tc: unknown key"},
    {"{\"supervision\": {\"timeout\": 1}}", "supervision.timeout: unknown key"},
    {"{\"initial\": {\"theta\": 1}}", "initial.theta: unknown key"},
    {"{\"analysis\": {\"settle\": 1}}", "analysis.settle: unknown key"},
    {"{\"commands\": {\"heading\": 1}}", "commands.heading: unknown key"},
    /* robot */
    {"{\"robot\": {\"links\": 1}}", "robot.links: 1 is out of range"},
    {"{\"robot\": {\"links\": 1000}}", "robot.links: 1000 is out of range"},
    {"{\"robot\": {\"links\": 6.5}}", "robot.links: must be an integer"},
    {"{\"robot\": {\"links\": \"6\"}}", "robot.links: must be an integer"},
    {"{\"robot\": {\"mass\": 0}}", "robot.mass: 0 is out of range (0,"},
    {"{\"robot\": {\"mass\": -1}}", "robot.mass: -1 is out of range"},
    {"{\"robot\": {\"link_length\": \"long\"}}", "robot.link_length: must be a number"},
    {"{\"robot\": {\"link_width\": -0.1}}", "robot.link_width: -0.1 is out of range"},
    {"{\"robot\": {\"links\": 4, \"imu_link\": 5}}", "robot.imu_link: 5 is beyond robot.links"},
    {"{\"robot\": {\"imu_link\": 0}}", "robot.imu_link: 0 is out of range"},
    {"{\"robot\": {\"imu_link\": 6}, \"robot\": {\"links\": 3}}", "duplicate"},
    /* friction */
    {"{\"friction\": {\"model\": \"dry\"}}", "friction.model: \"dry\" is not one of"},
    {"{\"friction\": {\"model\": 1}}", "friction.model: must be a string"},
    {"{\"friction\": {\"mu_n\": -0.5}}", "friction.mu_n: -0.5 is out of range"},
    {"{\"friction\": {\"mu_t\": null}}", "friction.mu_t: must be a number, not null"},
    {"{\"friction\": {\"v_eps\": 0}}", "friction.v_eps: 0 is out of range"},
    {"{\"friction\": {\"gravity\": -9.81}}", "friction.gravity: -9.81 is out of range"},
    {"{\"friction\": {\"c_n\": true}}", "friction.c_n: must be a number, not a boolean"},
    /* gait */
    {"{\"gait\": {\"alpha_deg\": 120}}", "gait.alpha_deg: 120 is out of range"},
    {"{\"gait\": {\"beta_deg\": 400}}", "gait.beta_deg: 400 is out of range"},
    {"{\"gait\": {\"beta_deg\": -10}}", "gait.beta_deg: -10 is out of range [0, 360]"},
    {"{\"supervision\": {\"sensor_timeout\": 0}}", "supervision.sensor_timeout: 0 is out of range (0, 1000]"},
    {"{\"gait\": {\"omega0\": 0}}", "gait.omega0: 0 is out of range"},
    {"{\"gait\": {\"omega_min\": 3, \"omega_max\": 2}}", "gait.omega_min: 3 is above gait.omega_max"},
    {"{\"gait\": {\"omega_max\": 5}}", "gait.omega0: 6.28318531 is above gait.omega_max"},
    {"{\"gait\": {\"omega_min\": 7}}", "gait.omega0: 6.28318531 is below gait.omega_min"},
    {"{\"gait\": {\"gamma_max_deg\": -1}}", "gait.gamma_max_deg: -1 is out of range"},
    {"{\"gait\": {\"phi_max_deg\": 200}}", "gait.phi_max_deg: 200 is out of range"},
    {"{\"gait\": {\"start_ramp\": -1}}", "gait.start_ramp: -1 is out of range"},
    {"{\"gait\": {\"stop_ramp\": \"1\"}}", "gait.stop_ramp: must be a number"},
    /* gains */
    {"{\"gains\": {\"kp\": \"abc\"}}", "gains.kp: must be a number, not a string"},
    {"{\"gains\": {\"kd\": -0.1}}", "gains.kd: -0.1 is out of range"},
    {"{\"gains\": {\"k_gamma\": -1}}", "gains.k_gamma: -1 is out of range"},
    {"{\"gains\": {\"k_omega\": [6]}}", "gains.k_omega: must be a number, not an array"},
    {"{\"gains\": {\"tau_max\": 0}}", "gains.tau_max: 0 is out of range"},
    {"{\"gains\": {\"heading_law\": \"PID\"}}", "gains.heading_law: \"PID\" is not one of"},
    {"{\"gains\": {\"speed_law\": \"p\"}}", "gains.speed_law: \"p\" is not one of"},
    {"{\"gains\": {\"ki_gamma\": -1}}", "gains.ki_gamma: -1 is out of range"},
    {"{\"gains\": {\"ki_omega\": {}}}", "gains.ki_omega: must be a number, not an object"},
    /* estimation, supervision */
    {"{\"estimation\": {\"vel_filter_tc\": -1}}", "estimation.vel_filter_tc: -1 is out of range"},
    {"{\"estimation\": {\"heading_filter_tc\": \"x\"}}", "estimation.heading_filter_tc: must be a number"},
    {"{\"supervision\": {\"sensor_timeout\": -1}}", "supervision.sensor_timeout: -1 is out of range"},
    {"{\"supervision\": {\"cmd_timeout\": -1}}", "supervision.cmd_timeout: -1 is out of range"},
    {"{\"supervision\": {\"speed_cmd_max\": 0}}", "supervision.speed_cmd_max: 0 is out of range"},
    /* timing */
    {"{\"timing\": {\"control_period\": 0}}", "timing.control_period: 0 is out of range"},
    {"{\"timing\": {\"control_period\": 2}}", "timing.control_period: 2 is out of range"},
    {"{\"timing\": {\"plant_substeps\": 0}}", "timing.plant_substeps: 0 is out of range"},
    {"{\"timing\": {\"plant_substeps\": 2.5}}", "timing.plant_substeps: must be an integer"},
    {"{\"timing\": {\"plant_step\": 0.0003}}", "timing.plant_step: 0.0003 does not divide control_period"},
    {"{\"timing\": {\"plant_step\": 0.004}}", "timing.plant_step: 0.004 does not divide"},
    {"{\"timing\": {\"plant_step\": 0.0005, \"plant_substeps\": 2}}", "timing.plant_step: 0.0005 disagrees with plant_substeps 2"},
    {"{\"timing\": {\"integrator\": \"rk45\"}}", "timing.integrator: \"rk45\" is not one of"},
    {"{\"timing\": {\"duration\": -5}}", "timing.duration: -5 is out of range"},
    {"{\"timing\": {\"duration\": 10}, \"analysis\": {\"settle_time\": 20}}", "analysis.settle_time: 20 leaves nothing to measure"},
    /* commands */
    {"{\"commands\": {\"heading_deg\": \"north\"}}", "commands.heading_deg: must be a number"},
    {"{\"commands\": {\"speed\": -0.1}}", "commands.speed: -0.1 is out of range"},
    {"{\"commands\": {\"heading_deg\": 1e5}}", "commands.heading_deg: 100000 is out of range"},
    {"{\"commands\": {\"speed\": 0.1, \"schedule\": []}}", "commands.schedule: give either"},
    {"{\"commands\": {\"schedule\": {}}}", "commands.schedule: must be an array"},
    {"{\"commands\": {\"schedule\": []}}", "commands.schedule: must have 1 to"},
    {"{\"commands\": {\"schedule\": [5]}}", "commands.schedule[0]: must be an object"},
    {"{\"commands\": {\"schedule\": [{\"speed\": 0.1}]}}", "commands.schedule[0].t: missing"},
    {"{\"commands\": {\"schedule\": [{\"t\": 1}]}}", "commands.schedule[0].t: the first entry must start at 0"},
    {"{\"commands\": {\"schedule\": [{\"t\": 0}, {\"t\": 5}, {\"t\": 5}]}}", "commands.schedule[2].t: 5 is not after"},
    {"{\"commands\": {\"schedule\": [{\"t\": 0}, {\"t\": 3, \"v\": 1}]}}", "commands.schedule[1].v: unknown key"},
    {"{\"commands\": {\"schedule\": [{\"t\": 0}, {\"t\": 3, \"speed\": 11}]}}", "commands.schedule[1].speed: 11 is out of range"},
    {"{\"commands\": {\"schedule\": [{\"t\": 0}, {\"t\": 50}]}}", "commands.schedule: the last entry (t = 50) starts at or after"},
    /* initial, analysis */
    {"{\"initial\": {\"x\": \"0\"}}", "initial.x: must be a number"},
    {"{\"initial\": {\"heading_deg\": 400}}", "initial.heading_deg: 400 is out of range"},
    {"{\"analysis\": {\"settle_time\": -1}}", "analysis.settle_time: -1 is out of range"},
    {"{\"analysis\": {\"heading_tol_deg\": 0}}", "analysis.heading_tol_deg: must be > 0"},
    {"{\"analysis\": {\"log_every\": 0}}", "analysis.log_every: 0 is out of range"},
};

static void test_every_refusal(void **state)
{
    (void)state;
    int failures = 0;
    for (size_t i = 0; i < sizeof refusals / sizeof refusals[0]; i++) {
        scn_scenario s;
        char err[SCN_ERR_LEN] = "";
        int rc = scn_load_string(&s, refusals[i].json, "t.json", NULL, 0, err, sizeof err);
        int ok = rc == -1 && strstr(err, refusals[i].expect) != NULL &&
                 strncmp(err, "t.json", 6) == 0 && strchr(err, '\n') == NULL;
        if (!ok) {
            print_error("case %zu: %s\n  rc %d, message \"%s\", expected \"%s\"\n", i,
                        refusals[i].json, rc, err, refusals[i].expect);
            failures++;
        }
        /* A refused load leaves nothing allocated behind (checked under valgrind too). */
        if (rc) assert_null(s.cmds);
    }
    assert_int_equal(failures, 0);
}

static void test_missing_file(void **state)
{
    (void)state;
    scn_scenario s;
    char err[SCN_ERR_LEN];
    assert_int_equal(scn_load_file(&s, "/nonexistent/x.json", NULL, 0, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.json"));
}

static void test_file_syntax_error_has_line_and_column(void **state)
{
    (void)state;
    char path[] = "/tmp/test_scenario_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs("{\n  \"gains\": {\n    \"kp\": 1.25\n    \"kd\": 0.1\n  }\n}\n", f);
    fclose(f);
    scn_scenario s;
    char err[SCN_ERR_LEN];
    int rc = scn_load_file(&s, path, NULL, 0, err, sizeof err);
    remove(path);
    assert_int_equal(rc, -1);
    char expect[64];
    snprintf(expect, sizeof expect, "%s:4:", path); /* the error is on line 4 */
    assert_non_null(strstr(err, expect));
}

static void test_empty_is_paper_preset(void **state)
{
    (void)state;
    scn_scenario s;
    char err[SCN_ERR_LEN];
    assert_int_equal(scn_load_string(&s, "{}", "e.json", NULL, 0, err, sizeof err), 0);
    assert_string_equal(s.preset, "paper");
    assert_int_equal(s.robot.links, 6);
    assert_int_equal(s.robot.imu_link, 6); /* default: the head link */
    assert_true(s.robot.mass == 0.1 && s.robot.link_length == 0.16 && s.robot.link_width == 0.05);
    assert_true(s.friction.model == SK_FRICTION_COULOMB);
    assert_true(s.friction.mu_t == 0.05 && s.friction.mu_n == 0.5);
    assert_true(fabs(s.gait.alpha - PI / 12) < ANGLE_TOL);
    assert_true(fabs(s.gait.beta - 2 * PI / 5) < ANGLE_TOL);
    assert_true(fabs(s.gait.omega0 - 2 * PI) < ANGLE_TOL);
    assert_true(s.gains.kp == 1.25 && s.gains.kd == 0.1);
    assert_true(s.gains.k_gamma == 0.05 && s.gains.k_omega == 6.0);
    assert_true(s.gains.heading_law == SCN_LAW_P && s.gains.speed_law == SCN_LAW_P);
    assert_true(s.timing.control_period == 0.002 && s.timing.plant_substeps == 0);
    assert_true(isnan(s.friction.v_eps) && isnan(s.gains.tau_max)); /* library defaults */
    assert_int_equal(s.n_cmds, 1);
    assert_true(s.cmds[0].speed == 0.17 && s.cmds[0].heading == 0.0);
    assert_string_equal(s.path, "e.json");
    scn_free(&s);
}

/* The tuned preset is the paper's with the documented changes, nothing else. */
static void test_tuned_preset(void **state)
{
    (void)state;
    scn_scenario p, t;
    char err[SCN_ERR_LEN];
    assert_int_equal(scn_load_string(&p, "{}", "p.json", NULL, 0, err, sizeof err), 0);
    assert_int_equal(scn_load_string(&t, "{\"preset\": \"tuned\"}", "t.json", NULL, 0, err,
                                     sizeof err), 0);
    assert_string_equal(t.preset, "tuned");
    assert_true(t.gains.kp == 4.0 && t.gains.kd == 0.05 && t.gains.k_gamma == 0.2);
    assert_true(t.gait.omega0 == 2.005 && t.estimation.heading_filter_tc == 1.5);
    /* everything else as the paper */
    t.gains.kp = p.gains.kp;
    t.gains.kd = p.gains.kd;
    t.gains.k_gamma = p.gains.k_gamma;
    t.gait.omega0 = p.gait.omega0;
    assert_true(isnan(p.estimation.heading_filter_tc));
    t.estimation.heading_filter_tc = p.estimation.heading_filter_tc;
    assert_true(t.friction.v_eps == 1e-3 && isnan(p.friction.v_eps));
    t.friction.v_eps = p.friction.v_eps;
    assert_true(t.estimation.vel_filter_tc == 0.0 && t.gait.start_ramp == 0.0);
    assert_true(fabs(t.gait.gamma_max - PI / 6) < ANGLE_TOL);
    t.estimation.vel_filter_tc = p.estimation.vel_filter_tc;
    t.gait.start_ramp = p.gait.start_ramp;
    t.gait.gamma_max = p.gait.gamma_max;
    assert_memory_equal(&t.robot, &p.robot, sizeof p.robot);
    assert_memory_equal(&t.gait, &p.gait, sizeof p.gait);
    assert_memory_equal(&t.gains, &p.gains, sizeof p.gains);
    assert_memory_equal(&t.friction, &p.friction, sizeof p.friction);
    assert_memory_equal(&t.estimation, &p.estimation, sizeof p.estimation);
    assert_memory_equal(&t.timing, &p.timing, sizeof p.timing);
    /* a file's own values still win over its preset */
    scn_free(&t);
    assert_int_equal(scn_load_string(&t, "{\"gains\": {\"kp\": 3}, \"preset\": \"tuned\"}",
                                     "t.json", NULL, 0, err, sizeof err), 0);
    assert_true(t.gains.kp == 3.0 && t.gains.kd == 0.05);
    scn_free(&t);
    scn_free(&p);
}

static void test_units_and_values(void **state)
{
    (void)state;
    const char *j =
        "{\"robot\": {\"links\": 10, \"imu_link\": 1},"
        " \"gait\": {\"alpha_deg\": 30, \"beta_deg\": 270, \"gamma_max_deg\": 45},"
        " \"gains\": {\"heading_law\": \"PI\", \"ki_gamma\": 0.2},"
        " \"friction\": {\"model\": \"viscous\", \"c_t\": 0.1, \"c_n\": 2},"
        " \"timing\": {\"plant_step\": 0.0005, \"integrator\": \"euler\", \"duration\": 30},"
        " \"initial\": {\"x\": 1, \"y\": -2, \"heading_deg\": 90},"
        " \"commands\": {\"heading_deg\": -45, \"speed\": 0.14},"
        " \"analysis\": {\"heading_tol_deg\": 4, \"settle_time\": 10}}";
    scn_scenario s;
    char err[SCN_ERR_LEN];
    assert_int_equal(scn_load_string(&s, j, "u.json", NULL, 0, err, sizeof err), 0);
    assert_int_equal(s.robot.links, 10);
    assert_int_equal(s.robot.imu_link, 1);
    assert_true(fabs(s.gait.alpha - PI / 6) < ANGLE_TOL);
    assert_true(fabs(s.gait.beta - 1.5 * PI) < ANGLE_TOL);
    assert_true(fabs(s.gait.gamma_max - PI / 4) < ANGLE_TOL);
    assert_true(s.gains.heading_law == SCN_LAW_PI && s.gains.ki_gamma == 0.2);
    assert_true(s.friction.model == SK_FRICTION_VISCOUS && s.friction.c_n == 2.0);
    assert_int_equal(s.timing.plant_substeps, 4);
    assert_true(s.timing.integrator == SK_EULER && s.timing.duration == 30.0);
    assert_true(fabs(s.initial.heading - PI / 2) < ANGLE_TOL);
    assert_true(fabs(s.cmds[0].heading + PI / 4) < ANGLE_TOL && s.cmds[0].speed == 0.14);
    assert_true(fabs(s.analysis.heading_tol - 4 * PI / 180) < ANGLE_TOL);
    scn_free(&s);
}

static void test_schedule_lookup(void **state)
{
    (void)state;
    const char *j = "{\"commands\": {\"schedule\": ["
                    "{\"t\": 0, \"heading_deg\": 0, \"speed\": 0.1},"
                    "{\"t\": 10, \"heading_deg\": 90},"
                    "{\"t\": 20, \"speed\": 0.2}]}}";
    scn_scenario s;
    char err[SCN_ERR_LEN];
    assert_int_equal(scn_load_string(&s, j, "s.json", NULL, 0, err, sizeof err), 0);
    assert_int_equal(s.n_cmds, 3);
    double h, v;
    scn_command_at(&s, 0.0, &h, &v);
    assert_true(h == 0.0 && v == 0.1);
    scn_command_at(&s, 9.999, &h, &v);
    assert_true(h == 0.0 && v == 0.1);
    scn_command_at(&s, 10.0, &h, &v); /* a step takes effect at its own time */
    assert_true(fabs(h - PI / 2) < ANGLE_TOL && v == 0.1); /* speed carried over */
    scn_command_at(&s, 35.0, &h, &v);
    assert_true(fabs(h - PI / 2) < ANGLE_TOL && v == 0.2); /* heading carried over */
    scn_free(&s);
}

/* The settings written to summary.json load back as a scenario giving the same settings. */
static void test_settings_round_trip(void **state)
{
    (void)state;
    const char *j = "{\"description\": \"rt\", \"gait\": {\"alpha_deg\": 20, \"omega_max\": 20},"
                    " \"gains\": {\"tau_max\": 2, \"speed_law\": \"PI\", \"ki_omega\": 3},"
                    " \"timing\": {\"plant_substeps\": 8},"
                    " \"commands\": {\"schedule\": [{\"t\": 0, \"heading_deg\": 10, \"speed\": 0.15},"
                    " {\"t\": 5, \"heading_deg\": 45}]}}";
    scn_scenario a, b;
    char err[SCN_ERR_LEN];
    assert_int_equal(scn_load_string(&a, j, "a.json", NULL, 0, err, sizeof err), 0);
    json_t *ja = scn_settings_json(&a);
    char *text = json_dumps(ja, JSON_COMPACT);
    int rc = scn_load_string(&b, text, "b.json", NULL, 0, err, sizeof err);
    if (rc) print_error("%s\n", err);
    assert_int_equal(rc, 0);
    json_t *jb = scn_settings_json(&b);
    /* Equal up to the degree conversions; compare the parsed values directly. */
    assert_true(fabs(a.gait.alpha - b.gait.alpha) < ANGLE_TOL);
    assert_true(a.gait.omega_max == b.gait.omega_max && a.gains.tau_max == b.gains.tau_max);
    assert_true(a.gains.speed_law == b.gains.speed_law && a.gains.ki_omega == b.gains.ki_omega);
    assert_int_equal(a.timing.plant_substeps, b.timing.plant_substeps);
    assert_int_equal(a.n_cmds, b.n_cmds);
    assert_true(fabs(a.cmds[1].heading - b.cmds[1].heading) < ANGLE_TOL);
    assert_true(a.cmds[1].speed == b.cmds[1].speed);
    assert_string_equal(b.description, "rt");
    assert_int_equal(json_object_size(ja), json_object_size(jb));
    free(text);
    json_decref(ja);
    json_decref(jb);
    scn_free(&a);
    scn_free(&b);
}

/* ---- an extension section, as the navigation module would add one ---- */

typedef struct {
    int n;
    double proximity;
} test_wp;

static int wp_parse(scn_ctx *ctx, const json_t *v, void **data)
{
    static const char *const keys[] = {"count", "proximity", NULL};
    if (scn_expect_object(ctx, v, "waypoints") || scn_check_keys(ctx, v, "waypoints", keys))
        return -1;
    test_wp *w = calloc(1, sizeof *w);
    *data = w;
    w->proximity = 0.1;
    /* the core sections are parsed first and visible to the section */
    w->n = scn_ctx_scenario(ctx)->robot.links;
    return scn_get_int(ctx, v, "waypoints", "count", 1, 100, &w->n) ||
           scn_get_number(ctx, v, "waypoints", "proximity", 0.0, 10.0, &w->proximity)
               ? -1 : 0;
}

static json_t *wp_dump(const void *data)
{
    const test_wp *w = data;
    return json_pack("{s:i, s:f}", "count", w->n, "proximity", w->proximity);
}

static const scn_section wp_section = {"waypoints", wp_parse, wp_dump, free};

static void test_extension_section(void **state)
{
    (void)state;
    const scn_section *ext[] = {&wp_section};
    scn_scenario s;
    char err[SCN_ERR_LEN];
    assert_int_equal(scn_load_string(&s, "{\"robot\": {\"links\": 7}, \"waypoints\": {}}", "x.json",
                                     ext, 1, err, sizeof err), 0);
    test_wp *w = scn_ext_data(&s, "waypoints");
    assert_non_null(w);
    assert_int_equal(w->n, 7);
    json_t *j = scn_settings_json(&s);
    assert_non_null(json_object_get(json_object_get(j, "waypoints"), "proximity"));
    json_decref(j);
    scn_free(&s);

    /* its refusals carry its key path like the core ones; its data is freed */
    assert_int_equal(scn_load_string(&s, "{\"waypoints\": {\"proximity\": -1}}", "x.json", ext, 1,
                                     err, sizeof err), -1);
    assert_non_null(strstr(err, "x.json: waypoints.proximity: -1 is out of range"));
    assert_int_equal(scn_load_string(&s, "{\"waypoints\": {\"size\": 1}}", "x.json", ext, 1, err,
                                     sizeof err), -1);
    assert_non_null(strstr(err, "waypoints.size: unknown key"));
    /* without it passed, the same key is refused as reserved */
    assert_int_equal(scn_load_string(&s, "{\"waypoints\": {}}", "x.json", NULL, 0, err,
                                     sizeof err), -1);
    assert_non_null(strstr(err, "reserved"));
    /* and an absent section has no data */
    assert_int_equal(scn_load_string(&s, "{}", "x.json", ext, 1, err, sizeof err), 0);
    assert_null(scn_ext_data(&s, "waypoints"));
    scn_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_refusal),
        cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_file_syntax_error_has_line_and_column),
        cmocka_unit_test(test_empty_is_paper_preset),
        cmocka_unit_test(test_tuned_preset),
        cmocka_unit_test(test_units_and_values),
        cmocka_unit_test(test_schedule_lookup),
        cmocka_unit_test(test_settings_round_trip),
        cmocka_unit_test(test_extension_section),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
