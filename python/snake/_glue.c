/* _glue.c: C helpers of the Python package (compiled into snake._csnake with the
 * kernel and the controller sources of the repository).  They only loop over the
 * kernel's and the controller's own calls, so that Python makes one call per step of
 * many robots or of one closed-loop control period. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "snake/kernel.h"
#include "snakectl/controller.h"
#include "_glue.h"
#include "snakeplant/range_sensor.h"

int snkpy_batch_step(const sk_model *m, sk_data *const *d, int count, const double *tau,
                     const unsigned char *active, int substeps, double h, int integ, double *q,
                     double *qd, double *comd, int *status)
{
    const int n = m->n, nq = n + 2;
    int bad = 0;
    for (int r = 0; r < count; r++) {
        sk_data *dr = d[r];
        if (tau && (!active || active[r]))
            memcpy(dr->tau, tau + (size_t)r * (size_t)(n - 1), (size_t)(n - 1) * sizeof(double));
        sk_status st = dr->warn.code;
        if (!active || active[r])
            for (int k = 0; k < substeps && st == SK_OK; k++)
                st = sk_step(m, dr, h, (sk_integrator)integ);
        if (q)
            memcpy(q + (size_t)r * nq, dr->q, (size_t)nq * sizeof(double));
        if (qd)
            memcpy(qd + (size_t)r * nq, dr->qd, (size_t)nq * sizeof(double));
        if (comd)
            sk_com(m, dr, NULL, comd + 2 * (size_t)r);
        if (status)
            status[r] = (int)st;
        bad += st != SK_OK;
    }
    return bad;
}

/* wrap to (-pi, pi] */
static double wrap_pi(double a)
{
    const double two_pi = 6.283185307179586;
    a = fmod(a, two_pi);
    if (a > 3.141592653589793)
        a -= two_pi;
    else if (a <= -3.141592653589793)
        a += two_pi;
    return a;
}

void snkpy_sense(const sk_model *m, const sk_data *d, int imu_link, double heading_cmd,
                 double speed_cmd, int start, sc_input *in)
{
    const int nj = m->n - 1;
    memset(in, 0, sizeof *in);
    in->t_us = (uint32_t)((uint64_t)llround(d->t * 1e6) & 0xffffffffu);
    for (int j = 0; j < nj && j < SC_MAX_JOINTS; j++) {
        in->phi[j] = (float)(d->q[2 + j] - d->q[3 + j]);
        in->phi_rate[j] = (float)(d->qd[2 + j] - d->qd[3 + j]);
    }
    in->joints_fresh = nj >= 64 ? ~(uint64_t)0 : (((uint64_t)1 << nj) - 1);
    in->imu_yaw = (float)wrap_pi(d->q[1 + imu_link]);
    in->imu_rate = (float)d->qd[1 + imu_link];
    double com[2], vel[2];
    sk_com(m, d, com, vel);
    in->vel[0] = (float)vel[0];
    in->vel[1] = (float)vel[1];
    in->heading_cmd = (float)heading_cmd;
    in->speed_cmd = (float)speed_cmd;
    in->fresh = SC_IN_IMU | SC_IN_VEL | SC_IN_CMD;
    in->start = start != 0;
    in->stop = false;
}

int snkpy_closed_loop(const sk_model *m, sk_data *d, sc_ctrl *c, int imu_link,
                      double heading_cmd, double speed_cmd, int start, int substeps, double h,
                      int integ, sc_output *out)
{
    sc_input in;
    snkpy_sense(m, d, imu_link, heading_cmd, speed_cmd, start, &in);
    sc_step(c, &in, out);
    for (int j = 0; j < m->n - 1; j++)
        d->tau[j] = (double)out->tau[j];
    sk_status st = d->warn.code;
    for (int k = 0; k < substeps && st == SK_OK; k++)
        st = sk_step(m, d, h, (sk_integrator)integ);
    return (int)st;
}

/* atan2 form of the wrap: exact for any finite angle's sine and cosine */
static double wrap_atan2(double a) { return atan2(sin(a), cos(a)); }

static double clampd(double v, double lo, double hi, double big)
{
    if (v != v)
        v = 0.0;
    else if (v > big)
        v = big;
    else if (v < -big)
        v = -big;
    return v < lo ? lo : (v > hi ? hi : v);
}

void snkpy_track_observe(const sk_model *m, sk_data *const *d, int count, const double *cmd,
                         const double *lo, const double *hi, double big, float *obs,
                         double *err, double *vpar, double *vperp)
{
    const int n = m->n, nj = n - 1, no = 2 * nj + 6;
    for (int r = 0; r < count; r++) {
        const sk_data *dr = d[r];
        const double *th = dr->q + 2, *thd = dr->qd + 2;
        float *o = obs + (size_t)r * (size_t)no;
        double sum = 0.0, sumd = 0.0;
        for (int i = 0; i < n; i++) {
            sum += th[i];
            sumd += thd[i];
        }
        for (int j = 0; j < nj; j++) {
            o[j] = (float)clampd(wrap_atan2(th[j] - th[j + 1]), lo[j], hi[j], big);
            o[nj + j] = (float)clampd(thd[j] - thd[j + 1], lo[nj + j], hi[nj + j], big);
        }
        const double hc = cmd[2 * r], vc = cmd[2 * r + 1];
        const double e = wrap_atan2(hc - sum / n);
        double com[2], v[2];
        sk_com(m, dr, com, v);
        const double c = cos(hc), s = sin(hc);
        const double vp = v[0] * c + v[1] * s, vq = -v[0] * s + v[1] * c;
        const double rest[6] = {sin(e), cos(e), vp, vq, sumd / n, vc};
        for (int k = 0; k < 6; k++)
            o[2 * nj + k] = (float)clampd(rest[k], lo[2 * nj + k], hi[2 * nj + k], big);
        if (err)
            err[r] = e;
        if (vpar)
            vpar[r] = vp;
        if (vperp)
            vperp[r] = vq;
    }
}

int snkpy_nav_step(const sk_model *m, sk_data *d, sc_ctrl *c, int imu_link,
                   double heading_cmd, double speed_cmd, int start, int periods, int substeps,
                   double h, int integ, const sp_circle *obs, int n_obs, double *min_clear,
                   sp_range_sensor *sensor, double *ranges, sc_output *out)
{
    int st = (int)d->warn.code;
    double clear = INFINITY;
    for (int k = 0; k < periods && st == SK_OK; k++) {
        st = snkpy_closed_loop(m, d, c, imu_link, heading_cmd, speed_cmd, start && k == 0,
                               substeps, h, integ, out);
        if (n_obs > 0) {
            const double cl = sp_body_clearance(m, d, obs, n_obs, NULL, NULL);
            if (cl < clear)
                clear = cl;
        }
    }
    if (min_clear)
        *min_clear = clear;
    if (sensor && ranges && st == SK_OK)
        sp_range_scan(sensor, m, d, obs, n_obs, NULL, ranges);
    return st;
}
