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
