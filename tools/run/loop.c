/* loop.c: one control period of the closed loop, in stages.
 *
 *   1. plant -> sensors   run_sense: what the robot's sensors would report at time t:
 *                         joint angles phi_i = theta_i - theta_i+1 and rates (encoders),
 *                         the IMU link's absolute yaw wrapped to (-pi, pi] and its rate,
 *                         the body's centre-of-mass velocity (world frame).
 *   2. commands           the command source (seam 2, run_commander) gives heading and
 *                         speed; by default the scenario's schedule (scn_command_at).
 *   3. sensors -> input   the link (seam 1, run_link) fills sc_input from the readings
 *                         and the commands; by default a direct copy to float.
 *   4. controller         sc_step (firmware_ctrl), exactly as on the MCU (or, with a
 *                         link that has step, the controller in another process).
 *   5. output -> plant    the link carries sc_output.tau back to the plant's torques.
 *   6. record             a log.csv row and the metric series, for time t.
 *   7. plant              the torques are held over k plant steps of h = Tc / k
 *                         (zero-order hold, like a motor driver holding its last
 *                         command) and the kernel advances from t to t + Tc.
 *
 * Seams (loop.h): seam 1, the run_link, carries readings to sc_input and sc_output.tau
 * back (the in-memory CAN bus of bus_link.c, or snake-sim's remote controller); seam 2,
 * the run_commander, gives the commands (navigation).  Programs choose them
 * (tools/app/seams.c).  docs/processes.md describes both.
 *
 * Determinism: fixed steps, no clocks, no threads, no randomness here; the same
 * scenario gives the same bytes.
 */
#include "loop.h"
#include "autotune.h"
#include "run_fmt.h"
#include "binlog.h"
#include "snakectl/sc_config_check.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#define RUN_PI 3.14159265358979323846

double run_wrap_pi(double a)
{
    double w = fmod(a + RUN_PI, 2.0 * RUN_PI); /* (-2pi, 2pi) */
    if (w <= 0.0) w += 2.0 * RUN_PI;           /* (0, 2pi]    */
    return w - RUN_PI;                          /* (-pi, pi]   */
}

static double nan_or(double x, double dflt) { return isnan(x) ? dflt : x; }

void run_fill_defaults(scn_scenario *s)
{
    sk_model *m = sk_model_new(s->robot.links);
    if (m) {
        s->friction.v_eps = nan_or(s->friction.v_eps, m->v_eps);
        s->friction.c_t = nan_or(s->friction.c_t, m->c_t[0]);
        s->friction.c_n = nan_or(s->friction.c_n, m->c_n[0]);
        sk_model_free(m);
    }
    sc_config c;
    sc_config_default(&c, (uint8_t)s->robot.links);
    s->gait.omega_min = nan_or(s->gait.omega_min, c.omega_min);
    if (strcmp(s->preset, "auto") != 0) s->gait.omega_max = nan_or(s->gait.omega_max, c.omega_max);
    if (strcmp(s->preset, "auto") != 0) s->gait.gamma_max = nan_or(s->gait.gamma_max, c.gamma_max);
    s->gait.phi_max = nan_or(s->gait.phi_max, c.phi_max);
    s->gait.stop_ramp = nan_or(s->gait.stop_ramp, c.stop_ramp);
    s->gains.tau_max = nan_or(s->gains.tau_max, c.tau_max);
    s->gains.ki_gamma = nan_or(s->gains.ki_gamma, c.ki_gamma);
    s->estimation.vel_filter_tc = nan_or(s->estimation.vel_filter_tc, c.vel_filter_tc);
    /* The timeouts' defaults last at least 10 (sensors) and 5 (commands) control periods,
     * for a loop slower than the controller's default one. */
    const double tc = s->timing.control_period;
    s->supervision.sensor_timeout =
        nan_or(s->supervision.sensor_timeout, fmax(c.sensor_timeout, (float)(10.0 * tc)));
    s->supervision.cmd_timeout =
        nan_or(s->supervision.cmd_timeout, fmax(c.cmd_timeout, (float)(5.0 * tc)));
    /* Steady state: the second half of the run unless the scenario says. */
    s->analysis.settle_time = nan_or(s->analysis.settle_time, 0.5 * s->timing.duration);
    if (s->timing.plant_substeps <= 0) {
        /* The largest plant step h = Tc / k not above the kernel's default step. */
        double k = ceil(s->timing.control_period / sk_default_dt(s->timing.integrator) - 1e-9);
        s->timing.plant_substeps = k < 1.0 ? 1 : (int)k;
    }
    /* Preset auto: the settings derived from the robot (docs/tuning.md). */
    if (strcmp(s->preset, "auto") == 0 && !s->derived) run_autotune(s);
    s->gait.omega_max = nan_or(s->gait.omega_max, c.omega_max);
    s->gait.gamma_max = nan_or(s->gait.gamma_max, c.gamma_max);
    s->gait.start_ramp = nan_or(s->gait.start_ramp, c.start_ramp);
    s->gains.ki_omega = nan_or(s->gains.ki_omega, c.ki_omega);
    s->estimation.heading_filter_tc =
        nan_or(s->estimation.heading_filter_tc, c.heading_filter_tc);
    s->supervision.speed_cmd_max = nan_or(s->supervision.speed_cmd_max, c.speed_cmd_max);
}

/* ---- stage 1: the plant's sensors ---------------------------------------------- */

void run_sense(const run_loop *L, run_sensors *s)
{
    const sk_model *m = L->model;
    const sk_data *d = L->data;
    int n = m->n;
    s->t = (double)L->period * L->tc;
    s->nj = n - 1;
    for (int j = 0; j < n - 1; j++) {
        s->phi[j] = d->q[2 + j] - d->q[3 + j];        /* eq. 8: phi = H theta */
        s->phi_rate[j] = d->qd[2 + j] - d->qd[3 + j];
    }
    int imu = L->scn->robot.imu_link - 1;
    s->imu_yaw = run_wrap_pi(d->q[2 + imu]); /* a real IMU reports yaw in (-pi, pi] */
    s->imu_rate = d->qd[2 + imu];
    sk_com(m, d, s->com, s->vel);
}

/* ---- stages 3 and 5 with the direct link ------------------------------------------- */

static void direct_to_ctrl(const run_loop *L, const run_sensors *s, double hc, double vc,
                           sc_input *in)
{
    memset(in, 0, sizeof *in);
    /* Controller clock in microseconds, wrapping like a 32-bit MCU timer. */
    in->t_us = (uint32_t)((uint64_t)llround(s->t * 1e6) & 0xffffffffu);
    for (int j = 0; j < s->nj; j++) {
        in->phi[j] = (float)s->phi[j];
        in->phi_rate[j] = (float)s->phi_rate[j];
    }
    in->joints_fresh = s->nj >= 64 ? ~(uint64_t)0 : (((uint64_t)1 << s->nj) - 1);
    in->imu_yaw = (float)s->imu_yaw;
    in->imu_rate = (float)s->imu_rate;
    in->vel[0] = (float)s->vel[0];
    in->vel[1] = (float)s->vel[1];
    in->heading_cmd = (float)hc;
    in->speed_cmd = (float)vc;
    in->fresh = SC_IN_IMU | SC_IN_VEL | SC_IN_CMD;
    in->start = L->period == 0;
    in->stop = false;
}

/* ---- set-up ------------------------------------------------------------------------ */

/* Grows the series to hold cap entries (nothing is lost on failure). */
static int series_reserve(run_series *r, long cap)
{
    if (cap <= r->cap) return 0;
    double **cols[] = {&r->t, &r->heading, &r->heading_cmd, &r->speed, &r->speed_cmd,
                       &r->com_x, &r->com_y, &r->omega};
    for (size_t i = 0; i < sizeof cols / sizeof cols[0]; i++) {
        double *p = realloc(*cols[i], (size_t)cap * sizeof(double));
        if (!p) return -1;
        *cols[i] = p;
    }
    r->cap = cap;
    return 0;
}

static int series_init(run_series *r, long n_periods)
{
    memset(r, 0, sizeof *r);
    /* Start small for long runs (an interrupted long run need not reserve it all). */
    return series_reserve(r, n_periods + 1 < 65536 ? n_periods + 1 : 65536);
}

static void series_free(run_series *r)
{
    free(r->t);
    free(r->heading);
    free(r->heading_cmd);
    free(r->speed);
    free(r->speed_cmd);
    free(r->com_x);
    free(r->com_y);
    free(r->omega);
    memset(r, 0, sizeof *r);
}

static void config_from_scenario(const scn_scenario *s, sc_config *c)
{
    sc_config_default(c, (uint8_t)s->robot.links);
    c->n_links = (uint8_t)s->robot.links;
    c->imu_link = (uint8_t)s->robot.imu_link;
    c->period = (float)s->timing.control_period;
    c->alpha = (float)s->gait.alpha;
    c->beta = (float)s->gait.beta;
    c->omega0 = (float)s->gait.omega0;
    c->omega_min = (float)s->gait.omega_min;
    c->omega_max = (float)s->gait.omega_max;
    c->gamma_max = (float)s->gait.gamma_max;
    c->phi_max = (float)s->gait.phi_max;
    c->start_ramp = (float)s->gait.start_ramp;
    c->stop_ramp = (float)s->gait.stop_ramp;
    c->kp = (float)s->gains.kp;
    c->kd = (float)s->gains.kd;
    c->tau_max = (float)s->gains.tau_max;
    c->k_gamma = (float)s->gains.k_gamma;
    c->k_omega = (float)s->gains.k_omega;
    c->heading_law = s->gains.heading_law == SCN_LAW_PI ? SC_LAW_PI : SC_LAW_P;
    c->speed_law = s->gains.speed_law == SCN_LAW_PI ? SC_LAW_PI : SC_LAW_P;
    c->ki_gamma = (float)s->gains.ki_gamma;
    c->ki_omega = (float)s->gains.ki_omega;
    c->vel_filter_tc = (float)s->estimation.vel_filter_tc;
    c->heading_filter_tc = (float)s->estimation.heading_filter_tc;
    c->sensor_timeout = (float)s->supervision.sensor_timeout;
    c->cmd_timeout = (float)s->supervision.cmd_timeout;
    c->speed_cmd_max = (float)s->supervision.speed_cmd_max;
}

static void write_header(run_loop *L)
{
    const char *names[RUN_LOG_MAX_COLS], *units[RUN_LOG_MAX_COLS];
    char buf[RUN_LOG_MAX_COLS][24];
    int nc = run_log_columns(L, names, units, buf);
    for (int c = 0; c < nc; c++) {
        if (c) fputc(',', L->log);
        fputs(names[c], L->log);
    }
    fputc('\n', L->log);
}

int run_log_columns(const run_loop *L, const char **names, const char **units,
                    char (*namebuf)[24])
{
    int n = L->model->n, k = 0, b = 0;
#define RUN_COL(nm, un) (names[k] = (nm), units[k++] = (un))
#define RUN_COLN(fmt, i, un) (snprintf(namebuf[b], 24, fmt, i), RUN_COL(namebuf[b++], un))
    RUN_COL("t", "s");
    RUN_COL("x", "m");
    RUN_COL("y", "m");
    for (int i = 1; i <= n; i++) RUN_COLN("theta%d", i, "rad");
    static const char *const mid[10][2] = {{"com_x", "m"},      {"com_y", "m"},
                                           {"com_vx", "m/s"},   {"com_vy", "m/s"},
                                           {"heading", "rad"},  {"heading_cmd", "rad"},
                                           {"vt", "m/s"},       {"vt_cmd", "m/s"},
                                           {"gamma_c", "rad"},  {"omega_c", "rad/s"}};
    for (int c = 0; c < 10; c++) RUN_COL(mid[c][0], mid[c][1]);
    for (int j = 1; j < n; j++) RUN_COLN("phi%d", j, "rad");
    for (int j = 1; j < n; j++) RUN_COLN("phi_ref%d", j, "rad");
    for (int j = 1; j < n; j++) RUN_COLN("tau%d", j, "N m");
    RUN_COL("mode", "");
    int nc = L->cmd.n_cols < 64 ? L->cmd.n_cols : 64;
    for (int c = 0; c < nc; c++) {
        /* navigation's columns (docs/logs.md): positions in m, the others codes */
        const char *nm = L->cmd.col_names[c];
        RUN_COL(nm, strcmp(nm, "target_x") == 0 || strcmp(nm, "target_y") == 0 ? "m" : "");
    }
#undef RUN_COL
#undef RUN_COLN
    return k;
}

int run_loop_binlog(run_loop *L, blog_writer *w, FILE *f, char *err, size_t errlen)
{
    const char *names[RUN_LOG_MAX_COLS], *units[RUN_LOG_MAX_COLS];
    char buf[RUN_LOG_MAX_COLS][24];
    int nc = run_log_columns(L, names, units, buf);
    if (blog_begin(w, f, nc, names, units, err, errlen)) return -1;
    L->blog = w;
    return 0;
}

/* Where each controller setting comes from in a scenario, for naming the one refused. */
typedef struct {
    size_t off;        /* offsetof(sc_config, field) */
    const char *key;   /* the scenario's key path     */
    double scale;      /* interface unit per SI unit  */
    const char *unit;
} run_setting;

#define RUN_DEG (180.0 / RUN_PI)
static const run_setting run_settings[] = {
    {offsetof(sc_config, n_links), "robot.links", 1.0, ""},
    {offsetof(sc_config, imu_link), "robot.imu_link", 1.0, ""},
    {offsetof(sc_config, period), "timing.control_period", 1.0, " s"},
    {offsetof(sc_config, alpha), "gait.alpha_deg", RUN_DEG, " deg"},
    {offsetof(sc_config, beta), "gait.beta_deg", RUN_DEG, " deg"},
    {offsetof(sc_config, omega0), "gait.omega0", 1.0, " rad/s"},
    {offsetof(sc_config, omega_min), "gait.omega_min", 1.0, " rad/s"},
    {offsetof(sc_config, omega_max), "gait.omega_max", 1.0, " rad/s"},
    {offsetof(sc_config, gamma_max), "gait.gamma_max_deg", RUN_DEG, " deg"},
    {offsetof(sc_config, kp), "gains.kp", 1.0, " N m/rad"},
    {offsetof(sc_config, kd), "gains.kd", 1.0, " N m s/rad"},
    {offsetof(sc_config, tau_max), "gains.tau_max", 1.0, " N m"},
    {offsetof(sc_config, k_gamma), "gains.k_gamma", 1.0, ""},
    {offsetof(sc_config, k_omega), "gains.k_omega", 1.0, " s/m"},
    {offsetof(sc_config, heading_law), "gains.heading_law", 1.0, ""},
    {offsetof(sc_config, speed_law), "gains.speed_law", 1.0, ""},
    {offsetof(sc_config, ki_gamma), "gains.ki_gamma", 1.0, " 1/s"},
    {offsetof(sc_config, ki_omega), "gains.ki_omega", 1.0, " 1/m"},
    {offsetof(sc_config, vel_filter_tc), "estimation.vel_filter_tc", 1.0, " s"},
    {offsetof(sc_config, heading_filter_tc), "estimation.heading_filter_tc", 1.0, " s"},
    {offsetof(sc_config, sensor_timeout), "supervision.sensor_timeout", 1.0, " s"},
    {offsetof(sc_config, cmd_timeout), "supervision.cmd_timeout", 1.0, " s"},
    {offsetof(sc_config, speed_cmd_max), "supervision.speed_cmd_max", 1.0, " m/s"},
    {offsetof(sc_config, phi_max), "gait.phi_max_deg", RUN_DEG, " deg"},
    {offsetof(sc_config, start_ramp), "gait.start_ramp", 1.0, " s"},
    {offsetof(sc_config, stop_ramp), "gait.stop_ramp", 1.0, " s"},
};

static const run_setting *setting_at(size_t off)
{
    for (size_t i = 0; i < sizeof run_settings / sizeof run_settings[0]; i++)
        if (run_settings[i].off == off) return &run_settings[i];
    return NULL;
}

int run_check_settings(const scn_scenario *s, char *err, size_t errlen)
{
    const double tc = s->timing.control_period;
    if (!(tc >= RUN_PERIOD_MIN)) {
        snprintf(err, errlen, "%s: timing.control_period: %.9g s is below the shortest the "
                 "loop runs, %.9g s", s->path, tc, RUN_PERIOD_MIN);
        return -1;
    }
    if (!(s->timing.duration / tc <= RUN_PERIODS_MAX)) {
        snprintf(err, errlen, "%s: timing.duration: %.9g s is %.3g control periods of %.9g s, "
                 "more than the %.3g a run counts (a shorter duration or a longer period)",
                 s->path, s->timing.duration, s->timing.duration / tc, tc, RUN_PERIODS_MAX);
        return -1;
    }
    sc_config cfg;
    config_from_scenario(s, &cfg);
    sc_config_fault why;
    if (sc_config_check(&cfg, &why) == SC_OK) return 0;
    const run_setting *k = setting_at(why.off);
    const char *key = k ? k->key : "a controller setting";
    const double sc = k ? k->scale : 1.0;
    const char *u = k ? k->unit : "";
    double x = NAN;
    if (why.off == offsetof(sc_config, n_links)) x = cfg.n_links;
    else if (why.off == offsetof(sc_config, imu_link)) x = cfg.imu_link;
    else if (why.off == offsetof(sc_config, heading_law)) x = (double)cfg.heading_law;
    else if (why.off == offsetof(sc_config, speed_law)) x = (double)cfg.speed_law;
    else x = (double)*(const float *)(const void *)((const char *)&cfg + why.off);
    x *= sc;
    const double lo = (double)why.lo * sc, hi = (double)why.hi * sc;
    switch (why.rule) {
    case SC_CHECK_ABOVE_PHI_MAX:
        snprintf(err, errlen, "%s: %s: %.6g%s is above gait.phi_max_deg %.6g deg, the joints' "
                 "range", s->path, key, x, u, (double)why.hi * RUN_DEG);
        break;
    case SC_CHECK_OMEGA_ORDER:
        snprintf(err, errlen, "%s: %s: %.6g%s breaks gait.omega_min <= gait.omega0 <= "
                 "gait.omega_max (the controller takes %.6g to %.6g here)", s->path, key, x, u,
                 lo, hi);
        break;
    case SC_CHECK_BELOW_PERIOD:
        snprintf(err, errlen, "%s: %s: %.6g%s is shorter than timing.control_period %.6g s "
                 "(a timeout lasts at least one period)", s->path, key, x, u, lo);
        break;
    case SC_CHECK_LAW:
        snprintf(err, errlen, "%s: %s: not a law the controller has", s->path, key);
        break;
    case SC_CHECK_LINKS:
    case SC_CHECK_RANGE:
    default:
        snprintf(err, errlen, "%s: %s: %.6g%s is refused by the controller, which takes %s%.6g, "
                 "%.6g]", s->path, key, x, u, why.strict ? "(" : "[", lo, hi);
        break;
    }
    return -1;
}

int run_loop_init(run_loop *L, const scn_scenario *s, const run_link *link,
                  const run_commander *cmd, FILE *log, char *err, size_t errlen)
{
    memset(L, 0, sizeof *L);
    if (s->infeasible[0]) {
        snprintf(err, errlen, "%s: preset auto: %s", s->path, s->infeasible);
        return -1;
    }
    if (isnan(s->gains.kp) || isnan(s->gains.kd) || isnan(s->gait.omega0) ||
        isnan(s->gains.k_gamma) || isnan(s->gains.k_omega)) {
        snprintf(err, errlen, "%s: a gain is not set (preset auto: derive it with "
                 "run_fill_defaults)", s->path);
        return -1;
    }
    if (run_check_settings(s, err, errlen)) return -1;
    L->scn = s;
    L->log = log;
    L->link = link ? *link : (run_link){.name = "direct"};
    L->cmd = cmd ? *cmd : (run_commander){.name = "schedule"};
    L->tc = s->timing.control_period;
    L->k = s->timing.plant_substeps;
    L->h = L->tc / L->k;
    L->n_periods = (long)floor(s->timing.duration / L->tc + 0.5);

    L->model = sk_model_new(s->robot.links);
    if (!L->model) {
        snprintf(err, errlen, "%s: cannot make a %d-link model", s->path, s->robot.links);
        return -1;
    }
    sk_model *m = L->model;
    for (int i = 0; i < m->n; i++) {
        m->mass[i] = s->robot.mass;
        m->half_len[i] = s->robot.link_length / 2.0;
        m->half_wid[i] = s->robot.link_width / 2.0;
        m->mu_t[i] = s->friction.mu_t;
        m->mu_n[i] = s->friction.mu_n;
        m->c_t[i] = s->friction.c_t;
        m->c_n[i] = s->friction.c_n;
    }
    m->gravity = s->friction.gravity;
    m->v_eps = s->friction.v_eps;
    m->friction = s->friction.model;
    char kerr[256];
    if (sk_model_finish(m, kerr, sizeof kerr)) {
        snprintf(err, errlen, "%s: robot/friction: %s", s->path, kerr);
        run_loop_free(L);
        return -1;
    }
    L->data = sk_data_new(m);
    if (!L->data || series_init(&L->series, L->n_periods + 1)) {
        snprintf(err, errlen, "%s: out of memory", s->path);
        run_loop_free(L);
        return -1;
    }
    /* A straight body at rest, every link along initial.heading. */
    L->data->q[0] = s->initial.x;
    L->data->q[1] = s->initial.y;
    for (int i = 0; i < m->n; i++) L->data->q[2 + i] = s->initial.heading;

    config_from_scenario(s, &L->cfg);
    sc_status st = sc_init(&L->ctrl, &L->cfg);
    if (st != SC_OK) {
        /* run_check_settings passed: only a library built another way gets here */
        snprintf(err, errlen, "%s: the controller refused the settings (sc_init status %d: %s)",
                 s->path, (int)st,
                 st == SC_ERR_LAYOUT ? "built with another SC_MAX_LINKS or layout than the library"
                                     : "a value out of range");
        run_loop_free(L);
        return -1;
    }
    if (L->log) write_header(L);
    return 0;
}

void run_loop_free(run_loop *L)
{
    if (L->data) sk_data_free(L->data);
    if (L->model) sk_model_free(L->model);
    series_free(&L->series);
    L->data = NULL;
    L->model = NULL;
}

/* ---- stage 6: record ---------------------------------------------------------------- */

/* A log.csv row being written: characters collect in buf and go to f in blocks. */
typedef struct {
    FILE *f;
    size_t len;
    char buf[4096];
} log_row;

static void row_flush(log_row *w)
{
    fwrite(w->buf, 1, w->len, w->f);
    w->len = 0;
}

/* v[0 .. n-1] as ",%.9g" each (the first without its comma when comma is 0).
 * RUN_LOG_PRINTF: with snprintf instead of run_fmt_g9, the same bytes (the baseline of
 * tools/run/bench_run.py). */
/* (not inlined, so that callgrind shows the formatting apart: tools/run/bench_run.py) */
__attribute__((noinline)) static void row_num(log_row *w, const double *v, int n, int comma)
{
    size_t len = w->len;
    for (int c = 0; c < n; c++) {
        if (len + RUN_FMT_G9_MAX + 1 > sizeof w->buf) {
            w->len = len;
            row_flush(w);
            len = 0;
        }
        if (comma || c > 0) w->buf[len++] = ',';
#ifdef RUN_LOG_PRINTF
        len += (size_t)snprintf(w->buf + len, RUN_FMT_G9_MAX, "%.9g", v[c]);
#else
        len += (size_t)run_fmt_g9(w->buf + len, v[c]);
#endif
    }
    w->len = len;
}

/* ",%d", without snprintf */
static void row_int(log_row *w, int v)
{
    if (w->len + 16 > sizeof w->buf) row_flush(w);
    char *o = w->buf + w->len;
    *o++ = ',';
    unsigned u = (unsigned)v;
    if (v < 0) {
        *o++ = '-';
        u = 0u - u;
    }
    char t[12];
    int k = 0;
    do {
        t[k++] = (char)('0' + u % 10u);
        u /= 10u;
    } while (u);
    while (k) *o++ = t[--k];
    w->len = (size_t)(o - w->buf);
}

/* Mean of the absolute link angles theta_bar (plant truth), continuous. */
static double truth_heading(const run_loop *L)
{
    double sum = 0.0;
    for (int i = 0; i < L->model->n; i++) sum += L->data->q[2 + i];
    return sum / L->model->n;
}

static int record(run_loop *L)
{
    const sk_model *m = L->model;
    const sk_data *d = L->data;
    int n = m->n;
    /* the state run_sense read this period (the plant steps after record) */
    const double *com = L->sens.com, *comd = L->sens.vel;
    double hb = truth_heading(L);

    run_series *r = &L->series;
    if (r->n >= r->cap && series_reserve(r, 2 * r->cap)) return -1;
    {
        r->t[r->n] = L->sens.t;
        r->heading[r->n] = hb;
        r->heading_cmd[r->n] = L->heading_cmd;
        r->speed[r->n] = comd[0] * cos(hb) + comd[1] * sin(hb); /* v_t along theta_bar */
        r->speed_cmd[r->n] = L->speed_cmd;
        r->com_x[r->n] = com[0];
        r->com_y[r->n] = com[1];
        r->omega[r->n] = (double)L->out.omega_c;
        r->n++;
    }

    if ((!L->log && !L->blog) || L->period % L->scn->analysis.log_every) return 0;
    /* One row of values in log.csv's column order (run_log_columns). */
    double v[RUN_LOG_MAX_COLS];
    int nv = 0;
    const sc_output *o = &L->out;
    v[nv++] = L->sens.t;
    v[nv++] = d->q[0];
    v[nv++] = d->q[1];
    for (int i = 0; i < n; i++) v[nv++] = d->q[2 + i];
    v[nv++] = com[0];
    v[nv++] = com[1];
    v[nv++] = comd[0]; /* the plant's centre-of-mass velocity (vt is the controller's estimate) */
    v[nv++] = comd[1];
    v[nv++] = (double)o->heading;
    v[nv++] = (double)o->heading_cmd;
    v[nv++] = (double)o->speed;
    v[nv++] = (double)o->speed_cmd;
    v[nv++] = (double)o->gamma_c;
    v[nv++] = (double)o->omega_c;
    for (int j = 0; j < n - 1; j++) v[nv++] = (double)L->in.phi[j];
    for (int j = 0; j < n - 1; j++) v[nv++] = (double)o->phi_ref[j];
    for (int j = 0; j < n - 1; j++) v[nv++] = L->tau[j];
    const int imode = nv;
    v[nv++] = (double)o->mode;
    if (L->cmd.n_cols > 0 && L->cmd.cols) {
        double vals[64];
        int nc = L->cmd.n_cols < 64 ? L->cmd.n_cols : 64;
        L->cmd.cols(L->cmd.self, vals);
        for (int c = 0; c < nc; c++) v[nv++] = vals[c];
    }
    if (L->blog) blog_row(L->blog, v);
    if (!L->log) return 0;
    /* The row formatted by run_fmt_g9 (snprintf's "%.9g", byte for byte; mode by "%d") into a
     * buffer written when nearly full and at the end of the row. */
    log_row w; /* buf written before it is read */
    w.f = L->log;
    w.len = 0;
    row_num(&w, v, imode, 0);
    row_int(&w, (int)o->mode);
    row_num(&w, v + imode + 1, nv - imode - 1, 1);
    if (w.len == sizeof w.buf) row_flush(&w);
    w.buf[w.len++] = '\n';
    row_flush(&w);
    return 0;
}

/* ---- one period ----------------------------------------------------------------------- */

int run_loop_period(run_loop *L, char *err, size_t errlen)
{
    if (L->period >= L->n_periods) return 1;
    int nj = L->model->n - 1;

    /* 1. plant -> sensors */
    run_sense(L, &L->sens);

    /* 2. commands */
    if (L->cmd.command) {
        int rc = L->cmd.command(L->cmd.self, L, &L->heading_cmd, &L->speed_cmd, err, errlen);
        if (rc) return rc;
    } else {
        scn_command_at(L->scn, L->sens.t, &L->heading_cmd, &L->speed_cmd);
    }

    /* 3. sensors and commands -> controller input */
    if (L->link.to_ctrl) {
        if (L->link.to_ctrl(L->link.self, &L->sens, L->heading_cmd, L->speed_cmd, L->period,
                            &L->in, err, errlen))
            return -1;
    } else {
        direct_to_ctrl(L, &L->sens, L->heading_cmd, L->speed_cmd, &L->in);
    }

    /* 4. the controller (here, or in another process behind the link) */
    if (L->link.step) {
        if (L->link.step(L->link.self, &L->in, &L->out, L->period, err, errlen)) return -1;
    } else {
        sc_step(&L->ctrl, &L->in, &L->out);
    }
    L->faults_seen |= L->out.faults;
    if (L->out.faults & SC_FAULT_TAU_SATURATED) L->tau_saturated++;

    /* 5. controller output -> plant torques */
    if (L->link.to_plant) {
        if (L->link.to_plant(L->link.self, &L->out, nj, L->period, L->tau, err, errlen))
            return -1;
    } else {
        for (int j = 0; j < nj; j++) L->tau[j] = (double)L->out.tau[j];
    }

    /* 6. record time t */
    if (record(L)) {
        snprintf(err, errlen, "%s: out of memory for the metric series", L->scn->path);
        return -1;
    }

    /* 7. plant: zero-order hold over k steps */
    for (int j = 0; j < nj; j++) L->data->tau[j] = L->tau[j];
    for (int s = 0; s < L->k; s++) {
        if (sk_step(L->model, L->data, L->h, L->scn->timing.integrator) != SK_OK) {
            char wb[128], hint[200] = "";
            run_robot_figures f;
            run_robot_figures_of(L->scn, &f);
            /* The likeliest cause of a diverging plant: the sampled PD loop unstable. */
            if (L->scn->gains.kd > f.kd_max)
                snprintf(hint, sizeof hint, "; gains.kd %.6g N m s/rad is above this robot's "
                         "sampled-PD stability limit 2J/Tc = %.3g (docs/tuning.md; preset "
                         "auto derives it)", L->scn->gains.kd, f.kd_max);
            snprintf(err, errlen, "%s: plant: %s (t = %.6g s)%s", L->scn->path,
                     sk_warning_str(&L->data->warn, wb, sizeof wb), L->data->t, hint);
            return -1;
        }
    }
    L->period++;
    return L->period >= L->n_periods ? 1 : 0;
}
