/* sc_gait.c: serpentine gait generator, paper eq. 7 with an integrated phase. */
#include "snakectl/sc_gait.h"
#include "snakectl/sc_math.h"

/* 2 pi in two parts, so that taking a whole turn off the phase adds no drift
 * beyond one rounding of psi itself. */
#define TWO_PI_HI 6.28125f
#define TWO_PI_LO 1.9353071795864769e-3f

void sc_gait_init(sc_gait *g, uint8_t n_joints, float alpha, float beta,
                  float gamma_max, float phi_max)
{
    g->alpha = alpha;
    sc_sincosf(beta, &g->sin_beta, &g->cos_beta);
    g->gamma_max = gamma_max;
    g->phi_max = phi_max;
    g->n_joints = n_joints;
    g->psi = 0.0f;
}

void sc_gait_reset(sc_gait *g)
{
    g->psi = 0.0f;
}

bool sc_gait_step(sc_gait *g, float omega, float gamma, float s, float s_rate,
                  float dt, float phi_d[], float phi_rate_d[])
{
    bool limited = false;
    if (gamma > g->gamma_max) { gamma = g->gamma_max; limited = true; }
    else if (gamma < -g->gamma_max) { gamma = -g->gamma_max; limited = true; }
    if (s > 1.0f) s = 1.0f;
    else if (s < 0.0f) s = 0.0f;

    /* sin/cos(psi + i beta) by the angle-addition recurrence from one sincos:
     * rounding grows by about one ulp per joint, far below the drives' resolution. */
    float sn, cs;
    sc_sincosf(g->psi, &sn, &cs);
    const float a = s * g->alpha;
    for (uint8_t i = 0; i < g->n_joints; i++) {
        float p = a * sn + s * gamma;
        float r = a * omega * cs + s_rate * (g->alpha * sn + gamma);
        if (p > g->phi_max) { p = g->phi_max; r = 0.0f; limited = true; }
        else if (p < -g->phi_max) { p = -g->phi_max; r = 0.0f; limited = true; }
        phi_d[i] = p;
        phi_rate_d[i] = r;
        const float sn1 = sn * g->cos_beta + cs * g->sin_beta;
        cs = cs * g->cos_beta - sn * g->sin_beta;
        sn = sn1;
    }

    /* dpsi/dt = omega_c: the reference is continuous whatever omega_c does. */
    float psi = g->psi + omega * dt;
    if (psi >= SC_TWO_PI || psi < 0.0f) {
        float k = (float)(int32_t)(psi * (1.0f / SC_TWO_PI));
        if (psi < 0.0f) k -= 1.0f;
        psi = (psi - k * TWO_PI_HI) - k * TWO_PI_LO;
        if (psi >= SC_TWO_PI) psi -= SC_TWO_PI;
        if (psi < 0.0f) psi += SC_TWO_PI;
    }
    g->psi = psi;
    return limited;
}
