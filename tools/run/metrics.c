/* metrics.c: the figures a run is judged by (summary.json -> metrics), from the plant
 * truth recorded each control period.  Definitions in docs/paper-results.md.
 *
 * The heading is theta_bar, the mean of the absolute link angles (eq. 5), continuous;
 * the forward speed is the centre-of-mass velocity along theta_bar (eq. 6).  Both
 * oscillate with the gait, so the times (heading reached, speed rise) are taken on the
 * signals averaged over one base gait period 2 pi / omega0, a centred window (no lag);
 * the paper does not say how its "average velocity" is averaged (docs/design.md, "Where the
 * paper is loose").  Errors and bands (+-4 deg) are on the raw signals.
 */
#include "loop.h"
#include "autotune.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RAD2DEG (180.0 / 3.14159265358979323846)
/* "Cannot follow" (summary.json metrics.following): the gait-period mean speed never
 * within SPEED_BAND of the command, the heading never within analysis.heading_tol, or
 * torques saturated in more than SAT_BAND of the periods. */
#define SPEED_BAND 0.10
#define SAT_BAND 0.01

static void put(json_t *o, const char *key, double x)
{
    json_object_set_new(o, key, isfinite(x) ? json_real(x) : json_null());
}

/* Start of the command segment the metrics refer to: the last schedule entry (with a
 * command source other than the schedule, the whole run). */
static double segment_start(const run_loop *L)
{
    if (L->cmd.command) return 0.0;
    return L->scn->cmds[L->scn->n_cmds - 1].t;
}

/* out[i] = mean of x over the centred window of w samples (shorter at the ends). */
static void centred_mean(const double *x, long n, long w, double *out)
{
    long half = w / 2;
    double acc = 0.0;
    long lo = 0, hi = -1; /* window [lo, hi] */
    for (long i = 0; i < n; i++) {
        long want_hi = i + half < n - 1 ? i + half : n - 1;
        long want_lo = i - half > 0 ? i - half : 0;
        while (hi < want_hi) acc += x[++hi];
        while (lo < want_lo) acc -= x[lo++];
        out[i] = acc / (double)(hi - lo + 1);
    }
}

json_t *run_metrics(const run_loop *L)
{
    const run_series *r = &L->series;
    const scn_scenario *s = L->scn;
    json_t *m = json_object();
    long n = r->n;
    if (n < 2) return m;

    double tol = s->analysis.heading_tol;
    double t_seg = segment_start(L);
    double t_set = s->analysis.settle_time > t_seg ? s->analysis.settle_time : t_seg;
    double hc = r->heading_cmd[n - 1], vc = r->speed_cmd[n - 1];

    long w = (long)floor(2.0 * 3.14159265358979323846 / s->gait.omega0 / L->tc + 0.5);
    if (w < 1) w = 1;
    /* path length of the centre of mass, cumulative; gait-period means */
    double *path = malloc((size_t)n * sizeof *path);
    double *hav = malloc((size_t)n * sizeof *hav);
    double *vav = malloc((size_t)n * sizeof *vav);
    if (!path || !hav || !vav) {
        free(path);
        free(hav);
        free(vav);
        return m;
    }
    centred_mean(r->heading, n, w, hav);
    centred_mean(r->speed, n, w, vav);
    /* The heading's gait-period mean after settling, on the gait's own period there
     * (the mean omega_c after settling: the speed law moves it off omega0). */
    double *hav2 = malloc((size_t)n * sizeof *hav2);
    double wsum = 0.0;
    long wcnt = 0;
    for (long i = 0; i < n; i++)
        if (r->t[i] >= t_set && r->omega[i] > 0.0) { wsum += r->omega[i]; wcnt++; }
    long w2 = wcnt ? (long)floor(2.0 * 3.14159265358979323846 / (wsum / wcnt) / L->tc + 0.5) : w;
    if (w2 < 1) w2 = 1;
    if (hav2) centred_mean(r->heading, n, w2, hav2);
    path[0] = 0.0;
    for (long i = 1; i < n; i++)
        path[i] = path[i - 1] + hypot(r->com_x[i] - r->com_x[i - 1], r->com_y[i] - r->com_y[i - 1]);

    /* ---- heading ---- */
    double sum = 0.0, sum2 = 0.0, maxabs = 0.0, hmin = INFINITY, hmax = -INFINITY;
    double mean_maxabs = 0.0; /* gait-period mean heading's largest error after settling */
    long cnt = 0, first_reach = -1, settle = -1;
    for (long i = 0; i < n; i++) {
        double e = r->heading[i] - r->heading_cmd[i];
        if (r->heading[i] < hmin) hmin = r->heading[i];
        if (r->heading[i] > hmax) hmax = r->heading[i];
        if (r->t[i] >= t_seg) {
            /* gait-period mean, the short way round (a 180 deg turn may go either way) */
            double ea = run_wrap_pi(hav[i] - r->heading_cmd[i]);
            if (first_reach < 0 && fabs(ea) <= tol) first_reach = i;
            if (fabs(ea) > tol) settle = -1;
            else if (settle < 0) settle = i;
        }
        if (r->t[i] >= t_set) {
            sum += e;
            sum2 += e * e;
            if (fabs(e) > maxabs) maxabs = fabs(e);
            /* where the whole window fits (the last half period's mean is partial) */
            double ea = fabs(run_wrap_pi((hav2 ? hav2[i] : hav[i]) - r->heading_cmd[i]));
            if (ea > mean_maxabs && i - w2 / 2 >= 0 && i + w2 / 2 < n) mean_maxabs = ea;
            cnt++;
        }
    }
    /* Which way the robot turned first: the sign of the first excursion of the
     * gait-period mean heading beyond tol. */
    const char *turn = "none";
    for (long i = 0; i < n; i++) {
        double dh = hav[i] - hav[0];
        if (fabs(dh) > tol) { turn = dh > 0 ? "left" : "right"; break; }
    }
    json_t *h = json_object();
    put(h, "cmd_deg", hc * RAD2DEG);
    put(h, "err_mean_deg", cnt ? sum / cnt * RAD2DEG : NAN);
    put(h, "err_rms_deg", cnt ? sqrt(sum2 / cnt) * RAD2DEG : NAN);
    put(h, "err_max_abs_deg", cnt ? maxabs * RAD2DEG : NAN);
    put(h, "mean_err_max_abs_deg", cnt ? mean_maxabs * RAD2DEG : NAN);
    put(h, "min_deg", hmin * RAD2DEG);
    put(h, "max_deg", hmax * RAD2DEG);
    put(h, "tol_deg", tol * RAD2DEG);
    json_object_set_new(h, "turn", json_string(turn));
    long i0 = 0;
    while (i0 < n - 1 && r->t[i0] < t_seg) i0++;
    put(h, "reach_time", first_reach >= 0 ? r->t[first_reach] - t_seg : NAN);
    put(h, "reach_distance", first_reach >= 0 ? path[first_reach] - path[i0] : NAN);
    put(h, "settle_time", settle >= 0 ? r->t[settle] - t_seg : NAN);
    put(h, "settle_distance", settle >= 0 ? path[settle] - path[i0] : NAN);
    /* 10-90 % rise of the gait-period mean heading, from its value at the segment's
     * start to the command (the paper compares it with the speed's, section V.B). */
    {
        double h0 = hav[i0], step = hc - h0, h10 = NAN, h90 = NAN;
        for (long i = i0; i < n && fabs(step) > tol; i++) {
            double frac = (hav[i] - h0) / step;
            if (isnan(h10) && frac >= 0.1) h10 = r->t[i];
            if (isnan(h90) && frac >= 0.9) { h90 = r->t[i]; break; }
        }
        put(h, "rise_time", h90 - h10);
    }
    json_object_set_new(m, "heading", h);

    /* ---- speed ---- */
    double vs = 0.0, vs2 = 0.0;
    long vc_n = 0;
    for (long i = 0; i < n; i++)
        if (r->t[i] >= t_set) { vs += r->speed[i]; vs2 += r->speed[i] * r->speed[i]; vc_n++; }
    double vmean = vc_n ? vs / vc_n : NAN;
    double vstd = vc_n ? sqrt(fmax(vs2 / vc_n - vmean * vmean, 0.0)) : NAN;
    /* 10-90 % rise on the gait-period mean speed, from the segment's starting value
     * (0 when the segment starts the run: the robot starts at rest). */
    double v_start = NAN, t10 = NAN, t90 = NAN;
    for (long i = 0; i < n; i++) {
        double avg = vav[i];
        if (r->t[i] < t_seg) continue;
        if (isnan(v_start)) v_start = i == 0 ? 0.0 : avg;
        double step = vc - v_start;
        if (step == 0.0) break;
        double frac = (avg - v_start) / step;
        if (isnan(t10) && frac >= 0.1) t10 = r->t[i];
        if (isnan(t90) && frac >= 0.9) { t90 = r->t[i]; break; }
    }
    json_t *v = json_object();
    put(v, "cmd", vc);
    put(v, "mean", vmean);
    put(v, "std", vstd);
    put(v, "err_pct", vc > 0.0 ? 100.0 * (vmean - vc) / vc : NAN);
    put(v, "t10", isnan(t10) ? NAN : t10 - t_seg);
    put(v, "t90", isnan(t90) ? NAN : t90 - t_seg);
    put(v, "rise_time", t90 - t10);
    put(v, "window", (double)w * L->tc);
    json_object_set_new(m, "speed", v);

    /* ---- motion ---- */
    double all = 0.0;
    for (long i = 0; i < n; i++) all += r->speed[i];
    double dx = r->com_x[n - 1] - r->com_x[0], dy = r->com_y[n - 1] - r->com_y[0];
    json_t *mo = json_object();
    put(mo, "forward_speed_mean", all / n);
    put(mo, "progress_along_cmd", dx * cos(hc) + dy * sin(hc));
    put(mo, "displacement", hypot(dx, dy));
    put(mo, "path_length", path[n - 1]);
    json_object_set_new(mo, "head_first", json_boolean(vmean > 0.0 && all > 0.0));
    put(mo, "com_final_x", r->com_x[n - 1]);
    put(mo, "com_final_y", r->com_y[n - 1]);
    json_object_set_new(m, "motion", mo);

    /* ---- following: does the robot reach its command at all? ---- */
    {
        int v_in = vc <= 0.0, h_in = first_reach >= 0;
        for (long i = 0; i < n && !v_in; i++)
            if (r->t[i] >= t_seg && fabs(vav[i] - vc) <= SPEED_BAND * vc) v_in = 1;
        double sat = (double)L->tau_saturated / (double)(L->period > 0 ? L->period : 1);
        json_object_set_new(m, "following", run_follow_check(L, v_in, h_in, sat));
    }

    /* ---- controller ---- */
    json_t *c = json_object();
    json_object_set_new(c, "final_mode", json_integer((int)L->out.mode));
    json_object_set_new(c, "faults_seen", json_integer((json_int_t)L->faults_seen));
    json_object_set_new(c, "tau_saturated_periods", json_integer(L->tau_saturated));
    json_object_set_new(m, "controller", c);

    put(m, "simulated_time", (double)L->period * L->tc);
    json_object_set_new(m, "periods", json_integer(L->period));
    free(path);
    free(hav);
    free(hav2);
    free(vav);
    return m;
}

json_t *run_follow_check(const run_loop *L, int speed_in_band, int heading_in_band,
                         double sat)
{
    const scn_scenario *s = L->scn;
    run_robot_figures f;
    run_robot_figures_of(s, &f);
    json_t *o = json_object();
    int sat_bad = sat > SAT_BAND;
    json_object_set_new(o, "speed_in_band", json_boolean(speed_in_band));
    json_object_set_new(o, "heading_in_band", json_boolean(heading_in_band));
    put(o, "speed_band_pct", 100.0 * SPEED_BAND);
    put(o, "saturated_pct", 100.0 * sat);
    json_object_set_new(o, "ok", json_boolean(speed_in_band && heading_in_band && !sat_bad));
    char cause[512] = "";
    double kp = s->gains.kp, kd = s->gains.kd, tau_max = s->gains.tau_max;
    if (sat_bad || !speed_in_band || !heading_in_band) {
        if (kd > f.kd_max)
            snprintf(cause, sizeof cause, "kd %.3g is above the sampled PD loop's stability limit "
                     "2 J / Tc = %.3g: the torques chatter between +-tau_max (lower kd, a "
                     "shorter control period, or preset auto)", kd, f.kd_max);
        else if (f.tau_g > 0.5 * tau_max)
            snprintf(cause, sizeof cause, "the ground's demand %.3g N m is above half the torque "
                     "limit %.3g N m: the joints cannot bend the body", f.tau_g, tau_max);
        else if (kp < 0.5 * f.kp_need)
            snprintf(cause, sizeof cause, "kp %.3g is below half what the ground demands "
                     "(tau_g / (0.25 alpha) = %.3g): the body wave collapses", kp, f.kp_need);
        else if (sat_bad)
            snprintf(cause, sizeof cause, "torques at tau_max %.3g N m in %.1f %% of periods: "
                     "kp alpha = %.3g N m plus the bias and the D share leave no room",
                     tau_max, 100.0 * sat, kp * s->gait.alpha);
        else if (!speed_in_band && s->gains.speed_law == SCN_LAW_P)
            snprintf(cause, sizeof cause, "the P speed law is exact only where the gait's speed "
                     "at omega0 %.3g rad/s is the command: use the PI law or preset auto",
                     s->gait.omega0);
        else if (!speed_in_band)
            snprintf(cause, sizeof cause, "the command may be above what the gait gives up to "
                     "omega_max %.3g rad/s (preset auto states the feasible top speed)",
                     s->gait.omega_max);
        else
            snprintf(cause, sizeof cause, "the heading law does not bring the heading in: "
                     "k_gamma %.3g, heading filter %.3g s (preset auto derives both)",
                     s->gains.k_gamma, s->estimation.heading_filter_tc);
        json_object_set_new(o, "likely_cause", json_string(cause));
    }
    return o;
}
