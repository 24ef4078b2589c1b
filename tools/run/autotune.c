/* autotune.c: the design rule of docs/tuning.md (preset "auto").  Reasoning and the
 * runs behind each constant are in docs/tuning.md; the contract is in autotune.h. */
#include "autotune.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "loop.h"
#include "snakewire/sw_wire.h"

#define AT_PI 3.14159265358979323846

/* Margins of the rule (docs/tuning.md says why each). */
#define KD_MARGIN 0.5        /* kd at half the sampled loop's stability limit          */
#define EPS_TRACK 0.25       /* wave tracking error under the ground's full demand, x alpha */
#define KP_TAU_FRACTION 0.9  /* kp alpha at most this share of tau_max                 */
#define GROUND_SHARE_MAX 0.5 /* the ground's demand at most half the torque limit      */
#define OMEGA_HEADROOM 1.25  /* the first omega_top tried: omega_max / 1.25             */
#define OMEGA_MAX_DEFAULT 18.84955592153876 /* 6 pi, the controller's default limit  */
#define GAMMA_MAX_DEFAULT 0.52359877559829887 /* pi / 6, the controller's bias limit */
#define OMEGA_OVER 1.15      /* derived omega_max = 1.15 omega_top: the speed law's room,
                                checked to give at least OVER_KEEP of the top speed     */
#define OVER_KEEP 0.98
#define LOOP_GAIN 1.0        /* G = k_omega omega0 dv/domega of the speed law (eq. 6)  */
#define TURN_TC_PER_L 1.5    /* heading distance constant: 2/3 of a body length of travel */
#define GAMMA_CAL 0.1        /* rad of bias in the turn calibration (linear range)     */
#define SAT_MAX 0.01         /* calibration runs with saturated periods above this fail */
#define SLIP_MIN 0.05        /* v / (wave speed along the body) below this: no propulsion */
#define CAL_PERIODS 6.0      /* gait periods of a turn run (periods 2 and 6 compared), and
                                the least of a straight run                            */
#define CAL_STEADY 0.01      /* straight runs end when three gait-period mean speeds agree
                                within 1 %; the speed is the mean of the last two      */
#define CAL_MAX_PERIODS 40.0 /* ... or after max(40 gait periods, 60 s)                */
#define CAL_MAX_TIME 60.0
#define TURN_TOL 0.0872664625997164915 /* 5 deg: a turn is settled within this        */
#define TURN_ACCEPT_L 1.5    /* a turn trial settled within 1.5 body lengths is taken   */
#define TURN_TRIAL_L 3.0     /* a turn trial lasts 3 body lengths of travel at v_ref    */
/* The heading law's candidates, tried in order: (k_gamma / its nominal 1.5 / (kappa L),
 * heading filter / T0).  Each is a closed-loop 90 deg turn from rest at the reference
 * speed; the first settled within TURN_ACCEPT_L is taken, else the one settled soonest. */
static const double TURN_CANDIDATES[][2] = {
    {1.0, 0.5}, {1.0, 0.25}, {0.75, 0.25}, {0.6, 0.25}, {0.45, 0.25}};

static double sq(double x) { return x * x; }

void run_robot_figures_of(const scn_scenario *s, run_robot_figures *f)
{
    int n = s->robot.links;
    double m = s->robot.mass, l = 0.5 * s->robot.link_length, w = 0.5 * s->robot.link_width;
    double I = m * (sq(2.0 * l) + sq(2.0 * w)) / 12.0;
    f->J = (double)n * I / (4.0 * (double)(n - 1));
    f->kd_max = 2.0 * f->J / s->timing.control_period;
    double beta = fabs(s->gait.beta) > 1e-6 ? fabs(s->gait.beta) : 1e-6;
    f->n_h = fmin(0.5 * n, AT_PI / beta);
    f->tau_g = sq(f->n_h) * s->friction.mu_n * m * s->friction.gravity * l;
    f->kp_need = s->gait.alpha > 0.0 ? f->tau_g / (EPS_TRACK * s->gait.alpha) : NAN;
    f->body_length = s->robot.link_length * n;
}

/* ---- calibration: short runs of the closed loop ----------------------------------- */

typedef struct {
    double omega;       /* gait frequency held, rad/s                   */
    double v;           /* mean forward speed over the last three periods */
    double kappa;       /* turn runs: heading change per metre per rad of bias */
    double sat;         /* fraction of periods with a saturated torque  */
    double tau_v;       /* straight runs: time to 63 % of the final speed, s */
    int steady;         /* the speed became steady before the run's cap    */
} cal_point;

/* A trial's scenario: base with the one command *cmd (held from t = 0), no external
 * forces, no derived settings and preset "auto-calibration"; cmd must outlive it. */
static scn_scenario trial_scenario(const scn_scenario *base, scn_cmd *cmd)
{
    scn_scenario c = *base;
    c.cmds = cmd;
    c.n_cmds = 1;
    c.n_ext = 0;
    c.derived = NULL;
    c.infeasible[0] = '\0';
    snprintf(c.preset, sizeof c.preset, "auto-calibration");
    return c;
}

/* One run of CAL_PERIODS gait periods at omega (speed law off: k_omega 0), straight
 * (k_gamma 0) or with the bias held at -GAMMA_CAL (turn: k_gamma large, gamma_max
 * GAMMA_CAL, the command 90 deg to the left). */
static int cal_run(const scn_scenario *base, double omega, int turn, cal_point *p,
                   char *err, size_t errlen)
{
    scn_cmd cmd = {0.0, turn ? 0.5 * AT_PI : 0.0, 0.0};
    scn_scenario c = trial_scenario(base, &cmd);
    c.gait.omega0 = omega;
    if (isnan(c.gait.omega_max)) c.gait.omega_max = OMEGA_MAX_DEFAULT;
    c.gait.start_ramp = 0.0;
    c.gains.k_omega = 0.0;
    c.gains.speed_law = SCN_LAW_P;
    c.gains.ki_omega = 0.0;
    c.gains.heading_law = SCN_LAW_P;
    c.gains.ki_gamma = 0.0;
    c.gains.k_gamma = turn ? 1e3 : 0.0;
    if (turn) c.gait.gamma_max = GAMMA_CAL;
    else if (isnan(c.gait.gamma_max)) c.gait.gamma_max = GAMMA_MAX_DEFAULT; /* k_gamma 0 */
    c.estimation.heading_filter_tc = 0.0;
    c.estimation.vel_filter_tc = 0.0;
    c.supervision.speed_cmd_max = 1e3;
    double T = 2.0 * AT_PI / omega;
    /* Straight runs last until the gait-period mean speed is steady (a robot on slippery
     * ground accelerates for many periods); turn runs CAL_PERIODS periods. */
    c.timing.duration = turn ? CAL_PERIODS * T : fmax(CAL_MAX_PERIODS * T, CAL_MAX_TIME);
    c.analysis.settle_time = 0.5 * c.timing.duration;
    c.initial.x = c.initial.y = c.initial.heading = 0.0;

    run_loop L;
    if (run_loop_init(&L, &c, NULL, NULL, NULL, err, errlen)) return -1;
    long w = (long)floor(T / L.tc + 0.5);
    if (w < 1) w = 1;
    int rc;
    long sat_first = 0; /* saturated periods in the first gait period (the start) */
    double vk[3] = {NAN, NAN, NAN}; /* the last three gait-period mean speeds */
    int steady = 0;
    p->tau_v = NAN;
    while ((rc = run_loop_period(&L, err, errlen)) == 0) {
        if (L.period <= w) sat_first = L.tau_saturated;
        if (turn || L.period % w) continue;
        double vs = 0.0;
        for (long i = L.series.n - w; i < L.series.n; i++) vs += L.series.speed[i];
        vk[0] = vk[1];
        vk[1] = vk[2];
        vk[2] = vs / (double)w;
        if (L.period >= (long)CAL_PERIODS * w &&
            fabs(vk[2] - vk[1]) <= CAL_STEADY * fabs(vk[2]) &&
            fabs(vk[1] - vk[0]) <= CAL_STEADY * fabs(vk[2])) {
            steady = 1;
            break;
        }
    }
    if (rc < 0) {
        run_loop_free(&L);
        return -1;
    }
    const run_series *r = &L.series;
    long n = r->n;
    double vs = 0.0;
    long m = n < 2 * w ? n : 2 * w;
    for (long i = n - m; i < n; i++) vs += r->speed[i];
    p->omega = omega;
    p->v = vs / (double)m;
    p->steady = turn || steady;
    p->sat = (double)(L.tau_saturated - sat_first) / (double)(n - w > 0 ? n - w : 1);
    /* the speed's time constant: the first gait-period mean at 63 % of the final speed */
    for (long i = w; i <= n && !turn && p->v > 0.0; i += w) {
        double a = 0.0;
        for (long j = i - w; j < i; j++) a += r->speed[j];
        if (a / (double)w >= 0.63 * p->v) { p->tau_v = r->t[i - 1]; break; }
    }
    p->kappa = NAN;
    if (turn) {
        /* heading means over periods 2 and 6, path length between their centres */
        double h1 = 0.0, h2 = 0.0, s = 0.0;
        for (long i = w; i < 2 * w; i++) h1 += r->heading[i];
        for (long i = 5 * w; i < 6 * w && i < n; i++) h2 += r->heading[i];
        for (long i = w + w / 2 + 1; i <= 5 * w + w / 2 && i < n; i++)
            s += hypot(r->com_x[i] - r->com_x[i - 1], r->com_y[i] - r->com_y[i - 1]);
        p->kappa = s > 0.0 ? (h2 - h1) / (double)w / s / GAMMA_CAL : NAN;
    }
    run_loop_free(&L);
    return 0;
}

/* A closed-loop 90 deg turn from rest at the speed v_ref with every setting derived so
 * far and the candidate k_gamma and heading filter: the path length of the centre of
 * mass until the gait-period mean heading stays within TURN_TOL of the command
 * (INFINITY when it does not within TURN_TRIAL_L body lengths), the largest overshoot
 * of that mean (rad) and the fraction of saturated periods. */
static int turn_trial(const scn_scenario *base, double v_ref, double k_gamma, double tc_f,
                      double body_length, double tau_v, double *settle, double *over,
                      double *sat, char *err, size_t errlen)
{
    scn_cmd cmd = {0.0, 0.5 * AT_PI, v_ref};
    scn_scenario c = trial_scenario(base, &cmd);
    c.gains.k_gamma = k_gamma;
    c.estimation.heading_filter_tc = tc_f;
    double T = 2.0 * AT_PI / c.gait.omega0;
    c.timing.duration = TURN_TRIAL_L * body_length / v_ref + 2.0 * tau_v + 2.0 * T;
    c.analysis.settle_time = 0.5 * c.timing.duration;
    c.initial.x = c.initial.y = c.initial.heading = 0.0;
    run_loop L;
    if (run_loop_init(&L, &c, NULL, NULL, NULL, err, errlen)) return -1;
    int rc;
    while ((rc = run_loop_period(&L, err, errlen)) == 0) {}
    if (rc < 0) {
        run_loop_free(&L);
        return -1;
    }
    const run_series *r = &L.series;
    long n = r->n, w = (long)floor(T / L.tc + 0.5);
    if (w < 1) w = 1;
    double path = 0.0, hs = 0.0, s_out = 0.0;
    int outside = 1;
    *over = 0.0;
    for (long i = 1; i < n; i++) {
        path += hypot(r->com_x[i] - r->com_x[i - 1], r->com_y[i] - r->com_y[i - 1]);
        hs += r->heading[i];
        if (i >= w) hs -= r->heading[i - w];
        if (i < w) continue;
        /* the mean over the gait period ending at i: its centre is half a period back */
        double e = hs / (double)w - cmd.heading;
        if (e > *over) *over = e;
        if (fabs(e) > TURN_TOL) { outside = 1; s_out = path; }
        else outside = 0;
    }
    /* the path at the centre of the last window outside the band (half a period back) */
    *settle = outside ? INFINITY : fmax(s_out - 0.5 * v_ref * T, 0.0);
    *sat = (double)L.tau_saturated / (double)(L.period > 0 ? L.period : 1);
    run_loop_free(&L);
    return 0;
}

/* v(omega) piecewise linear through the origin and the calibration points (sorted by
 * omega); its inverse, and its slope at omega. */
static double model_inverse(const cal_point *p, int n, double v)
{
    double w0 = 0.0, v0 = 0.0;
    for (int i = 0; i < n; i++) {
        if (v <= p[i].v && p[i].v > v0)
            return w0 + (v - v0) * (p[i].omega - w0) / (p[i].v - v0);
        if (p[i].v > v0) { w0 = p[i].omega; v0 = p[i].v; }
    }
    return w0 > 0.0 && v0 > 0.0 ? w0 * v / v0 : NAN;
}

static double model_slope(const cal_point *p, int n, double omega)
{
    double w0 = 0.0, v0 = 0.0;
    for (int i = 0; i < n; i++) {
        if (omega <= p[i].omega || i == n - 1)
            return (p[i].v - v0) / (p[i].omega - w0);
        w0 = p[i].omega;
        v0 = p[i].v;
    }
    return NAN;
}

static void sort_points(cal_point *p, int n)
{
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && p[j].omega < p[j - 1].omega; j--) {
            cal_point t = p[j];
            p[j] = p[j - 1];
            p[j - 1] = t;
        }
}

/* ---- the rule ------------------------------------------------------------------------ */

/* The bias limit (docs/tuning.md): its largest step, a reversal from +gamma_max to
 * -gamma_max (a command behind the robot flips the sign of the heading error while the
 * heading ripples across it), at kp within the torque the ground's demand leaves, but
 * not below the bias a 45 deg error asks at the heading gain k_gamma. */
static double gamma_max_for(const scn_scenario *s, const run_robot_figures *f, double k_gamma);
static void derive_gamma_max(scn_scenario *s, json_t *g, const run_robot_figures *f,
                             double k_gamma);

static void put_rule(json_t *o, const char *key, double value, int derived, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
static void put_rule(json_t *o, const char *key, double value, int derived, const char *fmt, ...)
{
    char why[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    json_t *e = json_object();
    json_object_set_new(e, "value", isfinite(value) ? json_real(value) : json_null());
    json_object_set_new(e, "from", json_string(derived ? why : "given by the scenario"));
    json_object_set_new(o, key, e);
}

static double gamma_max_for(const scn_scenario *s, const run_robot_figures *f, double k_gamma)
{
    double gm_torque = (s->gains.tau_max - f->tau_g) / (2.0 * s->gains.kp);
    return fmin(GAMMA_MAX_DEFAULT, fmax(gm_torque, 0.25 * AT_PI * k_gamma));
}

static void derive_gamma_max(scn_scenario *s, json_t *g, const run_robot_figures *f,
                             double k_gamma)
{
    int dgm = isnan(s->gait.gamma_max);
    if (dgm) s->gait.gamma_max = gamma_max_for(s, f, k_gamma);
    put_rule(g, "gamma_max", s->gait.gamma_max, dgm, "the smaller of the controller's %.3g rad "
             "and the larger of (tau_max - tau_g) / (2 kp) = %.4g rad (a reversal of the bias, "
             "a step of 2 gamma_max, within the torque the ground's demand leaves) and the "
             "bias a 45 deg error asks at k_gamma, k_gamma pi / 4 = %.4g rad",
             GAMMA_MAX_DEFAULT, (s->gains.tau_max - f->tau_g) / (2.0 * s->gains.kp),
             0.25 * AT_PI * k_gamma);
}

static int fail(scn_scenario *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int fail(scn_scenario *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->infeasible, sizeof s->infeasible, fmt, ap);
    va_end(ap);
    if (s->derived) {
        json_object_set_new(s->derived, "feasible", json_false());
        json_object_set_new(s->derived, "infeasible", json_string(s->infeasible));
    }
    return 0;
}

int run_autotune(scn_scenario *s)
{
    run_robot_figures f;
    run_robot_figures_of(s, &f);
    double tc = s->timing.control_period, alpha = s->gait.alpha, tau_max = s->gains.tau_max;
    json_t *d = json_object();
    s->derived = d;
    json_t *in = json_object();
    json_object_set_new(in, "effective_joint_inertia", json_real(f.J));
    json_object_set_new(in, "kd_stability_limit", json_real(f.kd_max));
    json_object_set_new(in, "links_per_half_wave", json_real(f.n_h));
    json_object_set_new(in, "ground_torque_demand", json_real(f.tau_g));
    json_object_set_new(in, "body_length", json_real(f.body_length));
    json_object_set_new(d, "figures", in);
    json_t *g = json_object();
    json_object_set_new(d, "settings", g);

    /* The torque the plant can receive: the torque frame carries |tau| <= SW_MAX_TORQUE
     * (the wire clips a larger command), so a stronger drive is limited to it. */
    int bus_tau = tau_max > (double)SW_MAX_TORQUE;
    if (bus_tau) {
        put_rule(g, "tau_max", (double)SW_MAX_TORQUE, 1, "the scenario's %.4g N m clipped to the "
                 "%.4g N m the torque frame carries (the wire clips a larger command, so the "
                 "plant never receives more)", tau_max, (double)SW_MAX_TORQUE);
        s->gains.tau_max = tau_max = (double)SW_MAX_TORQUE;
    }

    /* The ground's demand against the drive: the torque limit must leave room. */
    if (f.tau_g > GROUND_SHARE_MAX * tau_max)
        return fail(s, "the ground's demand n_h^2 mu_n m g l = %.3g N m exceeds %.0f %% of the "
                    "torque limit tau_max %.3g N m%s: the joints cannot bend the body against "
                    "the friction (stronger drives, lighter or shorter links, or less mu_n)",
                    f.tau_g, 100.0 * GROUND_SHARE_MAX, tau_max,
                    bus_tau ? " (the most the torque frame carries)" : "");

    int dp = isnan(s->gains.kp);
    double kp_tau = KP_TAU_FRACTION * tau_max / alpha;
    if (dp) s->gains.kp = fmin(f.kp_need, kp_tau);
    int dk = isnan(s->gains.kd);
    double kd_damp = 2.0 * sqrt(s->gains.kp * f.J); /* critical damping of kp on J */
    if (dk) s->gains.kd = fmin(KD_MARGIN * f.kd_max, kd_damp);
    put_rule(g, "kd", s->gains.kd, dk, "the smaller of %.2f x the sampled PD loop's stability "
             "limit 2 J / Tc = %.4g N m s/rad (J = N I / (4 (N - 1)) = %.4g kg m^2, Tc = %.4g s) "
             "and critical damping 2 sqrt(kp J) = %.4g", KD_MARGIN, f.kd_max, f.J, tc, kd_damp);
    if (dp) {
        double kp_jury = KD_MARGIN * 2.0 * s->gains.kd / tc; /* kd > kp Tc / 2, margin 2 */
        s->gains.kp = fmin(s->gains.kp, kp_jury);
        put_rule(g, "kp", s->gains.kp, 1, "the ground's demand tau_g = n_h^2 mu_n m g l = %.4g "
                 "N m with a tracking error of %.2f alpha: tau_g / (%.2f alpha) = %.4g; capped "
                 "by %.1f tau_max / alpha = %.4g and by the sampled loop (kd > kp Tc / 2, "
                 "margin 2) %.4g", f.tau_g, EPS_TRACK, EPS_TRACK, f.kp_need, KP_TAU_FRACTION,
                 kp_tau, kp_jury);
    } else {
        put_rule(g, "kp", s->gains.kp, 0, "-");
    }

    /* Speed model: the gait's speed at fixed omega, calibrated. */
    int dwm = isnan(s->gait.omega_max);
    double omega_lim = dwm ? OMEGA_MAX_DEFAULT : s->gait.omega_max;
    double omega_top = omega_lim / OMEGA_HEADROOM;
    cal_point pts[8];
    int np = 0;
    char err[SCN_ERR_LEN - 32];
    double last_sat = NAN, last_v_hi = NAN, last_v_mid = NAN;
    double best_v = -INFINITY, best_w = NAN; /* the fastest steady gait seen */
    for (int attempt = 0; attempt < 5; attempt++) {
        cal_point hi, mid;
        if (cal_run(s, omega_top, 0, &hi, err, sizeof err) ||
            cal_run(s, 0.5 * omega_top, 0, &mid, err, sizeof err))
            return snprintf(s->infeasible, sizeof s->infeasible, "calibration: %s", err), -1;
        last_sat = hi.sat;
        last_v_hi = hi.v;
        last_v_mid = mid.v;
        if (hi.sat <= SAT_MAX && hi.v > best_v) { best_v = hi.v; best_w = hi.omega; }
        if (mid.sat <= SAT_MAX && mid.v > best_v) { best_v = mid.v; best_w = mid.omega; }
        if (hi.sat <= SAT_MAX && hi.v >= mid.v && hi.v > 0.0) {
            /* and no collapse just above: the speed law's headroom */
            cal_point over;
            if (cal_run(s, OMEGA_OVER * omega_top, 0, &over, err, sizeof err))
                return snprintf(s->infeasible, sizeof s->infeasible, "calibration: %s", err), -1;
            last_v_mid = hi.v;
            last_v_hi = over.v;
            last_sat = over.sat;
            if (over.sat <= SAT_MAX && over.v >= OVER_KEEP * hi.v) {
                pts[0] = mid;
                pts[1] = hi;
                np = 2;
                break;
            }
        }
        omega_top *= 0.5; /* the wave saturates or collapses: a slower top gait */
    }
    double best_slip = best_v / (best_w / fabs(s->gait.beta) * s->robot.link_length);
    if (np == 0 && !(best_slip >= SLIP_MIN))
        return fail(s, "mu_n / mu_t = %.3g is too small to propel a %d-link body at the gait's "
                    "amplitude %.3g deg: at no gait frequency tried does it advance at %.0f %% of "
                    "its body wave's speed (best %.3g m/s at %.3g rad/s)", s->friction.mu_n /
                    fmax(s->friction.mu_t, 1e-12), s->robot.links, s->gait.alpha * 180.0 / AT_PI,
                    100.0 * SLIP_MIN, isfinite(best_v) ? best_v : 0.0, best_w);
    if (np == 0 && last_sat > SAT_MAX)
        return fail(s, "the joints saturate at every gait frequency tried (at the lowest, %.3g "
                    "rad/s: %.1f %% of periods saturated): the torque limit %.3g N m is too low "
                    "for this robot", 2.0 * omega_top, 100.0 * last_sat, tau_max);
    if (np == 0)
        return fail(s, "the speed does not rise with the gait frequency at any top frequency "
                    "tried (at the lowest, %.3g m/s against %.3g m/s at the frequency below): "
                    "the body wave collapses (the torque limit %.3g N m or the joints' stiffness "
                    "are too low for this robot)", last_v_hi, last_v_mid, tau_max);
    /* the command frame carries speeds up to SW_MAX_SPEED: a faster gait cannot be asked for */
    double v_gait = pts[1].v, v_top = fmin(v_gait, (double)SW_MAX_SPEED);
    double wave_speed = omega_top / fabs(s->gait.beta) * s->robot.link_length;
    double slip = v_gait / wave_speed;
    json_t *cal = json_object();
    json_object_set_new(d, "calibration", cal);
    json_object_set_new(cal, "omega_top", json_real(omega_top));
    if (dwm) s->gait.omega_max = fmin(omega_lim, OMEGA_OVER * omega_top);
    put_rule(g, "omega_max", s->gait.omega_max, dwm, "%.2f omega_top (omega_top = %.4g rad/s, the "
             "top gait frequency: the joints do not saturate, and the speed does not fall at "
             "%.2f omega_top; above it the wave collapses and the speed law would stall there)",
             OMEGA_OVER, omega_top, OMEGA_OVER);
    json_object_set_new(cal, "gait_top_speed", json_real(v_gait));
    json_object_set_new(cal, "top_speed", json_real(v_top));
    json_object_set_new(cal, "top_speed_rule",
                        json_string("the smaller of the gait's steady speed at omega_top = "
                                    "omega_max / 1.25 (halved while the joints saturate or the "
                                    "speed falls with frequency up to 1.15 omega_top), measured "
                                    "in a run of the loop, and the largest speed the command "
                                    "frame carries (SW_MAX_SPEED)"));
    json_object_set_new(cal, "propulsion_ratio", json_real(slip));
    if (!(slip >= SLIP_MIN))
        return fail(s, "mu_n / mu_t = %.3g is too small to propel: the robot advances at %.1f "
                    "%% of its body wave's speed (at least %.0f %% needed; top speed %.3g m/s)",
                    s->friction.mu_n / fmax(s->friction.mu_t, 1e-12), 100.0 * slip,
                    100.0 * SLIP_MIN, v_gait);

    /* The command the feed-forward aims at: the largest speed of the schedule. */
    double v_ref = 0.0;
    for (int i = 0; i < s->n_cmds; i++) v_ref = fmax(v_ref, s->cmds[i].speed);
    json_object_set_new(cal, "reference_speed", json_real(v_ref));
    if (v_ref > v_top && v_top < v_gait)
        return fail(s, "the command %.4g m/s is above the robot's feasible top speed %.4g m/s "
                    "(the largest speed the command frame carries; the gait gives %.4g m/s at "
                    "%.3g rad/s)", v_ref, v_top, v_gait, omega_top);
    if (v_ref > v_top)
        return fail(s, "the command %.4g m/s is above the robot's feasible top speed %.4g m/s "
                    "(the gait's speed at %.3g rad/s)", v_ref, v_top, omega_top);
    if (v_ref < 0.1 * v_top) v_ref = 0.1 * v_top;

    int d0 = isnan(s->gait.omega0);
    if (d0) {
        double w1 = model_inverse(pts, np, v_ref);
        cal_point p1;
        if (cal_run(s, w1, 0, &p1, err, sizeof err))
            return snprintf(s->infeasible, sizeof s->infeasible, "calibration: %s", err), -1;
        pts[np++] = p1;
        sort_points(pts, np);
        s->gait.omega0 = model_inverse(pts, np, v_ref);
    }
    double slope = model_slope(pts, np, s->gait.omega0);
    json_t *arr = json_array();
    for (int i = 0; i < np; i++) {
        json_t *e = json_object();
        json_object_set_new(e, "omega", json_real(pts[i].omega));
        json_object_set_new(e, "speed", json_real(pts[i].v));
        json_object_set_new(e, "saturated_fraction", json_real(pts[i].sat));
        json_object_set_new(e, "time_constant", json_real(pts[i].tau_v));
        json_object_set_new(e, "steady", json_boolean(pts[i].steady));
        json_array_append_new(arr, e);
    }
    json_object_set_new(cal, "speed_points", arr);
    put_rule(g, "omega0", s->gait.omega0, d0, "the speed model v(omega) (piecewise linear "
             "through the calibration points) inverted at the reference speed %.4g m/s", v_ref);
    double T0 = 2.0 * AT_PI / s->gait.omega0;

    int dw = isnan(s->gains.k_omega);
    if (dw) s->gains.k_omega = LOOP_GAIN / (s->gait.omega0 * slope);
    put_rule(g, "k_omega", s->gains.k_omega, dw, "loop gain G = k_omega omega0 dv/domega = "
             "%.2f with dv/domega = %.4g m/rad at omega0", LOOP_GAIN, slope);
    int di = isnan(s->gains.ki_omega);
    /* the speed's time constant at the calibration point nearest omega0 */
    double tau_v = NAN, best = INFINITY;
    for (int i = 0; i < np; i++)
        if (fabs(pts[i].omega - s->gait.omega0) < best) {
            best = fabs(pts[i].omega - s->gait.omega0);
            tau_v = pts[i].tau_v;
        }
    if (!(tau_v > 0.0)) tau_v = 0.0;
    json_object_set_new(cal, "speed_time_constant", json_real(tau_v));
    double t_i = 0.5 * T0;
    if (di) s->gains.ki_omega = s->gains.k_omega / t_i;
    put_rule(g, "ki_omega", s->gains.ki_omega, di, "k_omega / T_i, integral time T_i = T0 / 2 = "
             "%.4g s: half a gait period (the speed ripples at the gait frequency; the open-loop "
             "speed's time constant, calibrated, is tau_v = %.4g s)", t_i, tau_v);
    int df = isnan(s->estimation.heading_filter_tc);
    if (df) s->estimation.heading_filter_tc = 0.5 * T0;
    int dr = isnan(s->gait.start_ramp);
    if (dr) s->gait.start_ramp = 0.0;
    put_rule(g, "start_ramp", s->gait.start_ramp, dr,
             "none: kp alpha <= 0.9 tau_max, the first step does not saturate (a ramp winds the speed integral up)");
    int ds = isnan(s->supervision.speed_cmd_max);
    if (ds) s->supervision.speed_cmd_max = v_top;
    put_rule(g, "speed_cmd_max", s->supervision.speed_cmd_max, ds, "the feasible top speed");

    int dg = isnan(s->gains.k_gamma);
    if (dg) {
        cal_point pt;
        if (cal_run(s, s->gait.omega0, 1, &pt, err, sizeof err))
            return snprintf(s->infeasible, sizeof s->infeasible, "calibration: %s", err), -1;
        json_object_set_new(cal, "turn_curvature_per_rad", json_real(pt.kappa));
        if (!(pt.kappa > 0.0))
            return fail(s, "a bias of %.2g rad does not turn the robot (curvature %.3g /m "
                        "per rad): it cannot steer", GAMMA_CAL, pt.kappa);
        double kg0 = TURN_TC_PER_L / (pt.kappa * f.body_length);
        s->gains.k_gamma = kg0;
        int dgm = isnan(s->gait.gamma_max);
        /* Turn trials: the nominal gain and filter, then a shorter filter and smaller
         * gains, until a 90 deg turn settles within TURN_ACCEPT_L body lengths. */
        int nc = (int)(sizeof TURN_CANDIDATES / sizeof TURN_CANDIDATES[0]), bk = -1;
        double best_s = INFINITY;
        json_t *tr = json_array();
        for (int k = 0; k < nc; k++) {
            double kg = TURN_CANDIDATES[k][0] * kg0;
            double tf = df ? TURN_CANDIDATES[k][1] * T0 : s->estimation.heading_filter_tc;
            if (!df && k > 0 && TURN_CANDIDATES[k][0] == TURN_CANDIDATES[k - 1][0]) continue;
            double st, ov, sat;
            scn_scenario trial = *s;
            if (dgm) trial.gait.gamma_max = gamma_max_for(s, &f, kg);
            if (turn_trial(&trial, v_ref, kg, tf, f.body_length, tau_v, &st, &ov, &sat, err,
                           sizeof err))
                return snprintf(s->infeasible, sizeof s->infeasible, "calibration: %s", err), -1;
            json_t *e = json_object();
            json_object_set_new(e, "k_gamma", json_real(kg));
            json_object_set_new(e, "heading_filter_tc", json_real(tf));
            json_object_set_new(e, "settle_body_lengths",
                                isfinite(st) ? json_real(st / f.body_length) : json_null());
            json_object_set_new(e, "overshoot_deg", json_real(ov * 180.0 / AT_PI));
            json_object_set_new(e, "saturated_fraction", json_real(sat));
            json_array_append_new(tr, e);
            if (st < best_s && sat <= SAT_MAX) { best_s = st; bk = k; }
            if (bk == k && st <= TURN_ACCEPT_L * f.body_length) break;
        }
        json_object_set_new(cal, "turn_trials", tr);
        if (bk < 0) bk = 0;
        s->gains.k_gamma = TURN_CANDIDATES[bk][0] * kg0;
        if (df) s->estimation.heading_filter_tc = TURN_CANDIDATES[bk][1] * T0;
        derive_gamma_max(s, g, &f, s->gains.k_gamma);
        put_rule(g, "k_gamma", s->gains.k_gamma, 1, "%.2f x the nominal %.4g: a turn of one "
                 "body length, heading distance constant 1 / (kappa k_gamma) = L / %.2g with "
                 "kappa = %.4g /m per rad of bias (calibrated) and L = %.4g m; the factor from "
                 "closed-loop 90 deg turn trials at the reference speed (the first settled "
                 "within %.2g L, else the soonest: %.3g L)", TURN_CANDIDATES[bk][0], kg0,
                 TURN_TC_PER_L, pt.kappa, f.body_length, TURN_ACCEPT_L,
                 best_s / f.body_length);
    } else {
        derive_gamma_max(s, g, &f, s->gains.k_gamma);
        put_rule(g, "k_gamma", s->gains.k_gamma, 0, "-");
    }
    put_rule(g, "heading_filter_tc", s->estimation.heading_filter_tc, df,
             "T0 / 2, or T0 / 4 when the turn trials (k_gamma) settle sooner with it: the "
             "heading's gait ripple kept out of the bias (T0 / 4 costs some of the gait's speed "
             "at a held frequency, which the PI speed law makes up; T0 and more lag the turn "
             "into an overshoot)");
    json_object_set_new(d, "feasible", json_true());
    return 0;
}
