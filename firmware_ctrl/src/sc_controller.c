/* sc_controller.c: the controller's step, tying the modules together:
 * inputs -> (checks, timeouts) -> estimation -> modes -> outer laws (eqs. 5, 6)
 * -> gait (eq. 7) -> inner PD (eq. 9) -> outputs. */
#include "snakectl/controller.h"
#include "snakectl/sc_math.h"
#include "sc_check.h" /* sc_ranges, first_bad */

void sc_config_default(sc_config *cfg, uint8_t n_links)
{
    if (!cfg) return;
    *cfg = (sc_config){0};
    cfg->n_links = n_links;
    cfg->imu_link = n_links;          /* IMU in the head module                   */
    cfg->period = 0.002f;             /* 500 Hz control loop                      */
    /* gait, eq. 7 (paper section V) */
    cfg->alpha = SC_PI / 12.0f;
    cfg->beta = 2.0f * SC_PI / 5.0f;
    cfg->omega0 = 2.0f * SC_PI;
    cfg->omega_min = 0.0f;            /* never reverse the wave                   */
    cfg->omega_max = 6.0f * SC_PI;    /* 3 Hz, 3 omega0: above the paper's peaks  */
    cfg->gamma_max = SC_PI / 6.0f;    /* 30 deg of bias                           */
    /* inner layer, eq. 9 */
    cfg->kp = 1.25f;
    cfg->kd = 0.1f;
    cfg->tau_max = 2.0f;              /* a small hobby-servo-class joint drive    */
    /* outer layer, eqs. 5 and 6: the paper's P laws */
    cfg->k_gamma = 0.05f;
    cfg->k_omega = 6.0f;
    cfg->heading_law = SC_LAW_P;
    cfg->speed_law = SC_LAW_P;
    cfg->ki_gamma = 0.0f;
    cfg->ki_omega = 0.0f;
    /* estimation: the paper filters nothing */
    cfg->vel_filter_tc = 0.0f;
    cfg->heading_filter_tc = 0.0f;
    /* supervision */
    cfg->sensor_timeout = 0.02f;      /* 10 periods                               */
    cfg->cmd_timeout = 0.5f;          /* navigation runs at 10 Hz or faster       */
    cfg->speed_cmd_max = 0.3f;        /* about twice the paper's fastest run      */
    cfg->phi_max = SC_PI / 2.0f;      /* joint range +-90 deg                     */
    cfg->start_ramp = 0.0f;           /* the paper starts at full amplitude       */
    cfg->stop_ramp = 1.0f;            /* one gait cycle at omega0                 */
}

static sc_status check_config(const sc_config *g)
{
    const int bad = first_bad(g);
    sc_status st = SC_ERR_RANGE;
    if (bad < 0) {
        st = SC_OK;
    } else if (bad == BAD_LINKS) {
        st = SC_ERR_LINKS;
    } else {
        /* a range or a relation */
    }
    return st;
}

sc_status sc_init_layout(sc_ctrl *c, const sc_config *cfg, uint32_t links_ctrl,
                         uint32_t in_out, uint32_t cfg_size)
{
    /* the caller's structs must be the library's: checked before anything is written */
    const bool layout_ok = (links_ctrl == SC_LAYOUT_LINKS_CTRL) && (in_out == SC_LAYOUT_IN_OUT) &&
                           (cfg_size == (uint32_t)sizeof(sc_config));
    if (!layout_ok || !c || !cfg) return layout_ok ? SC_ERR_ARG : SC_ERR_LAYOUT;
    const sc_status st = check_config(cfg);
    if (st != SC_OK) return st;
    c->cfg = *cfg;
    const uint8_t nj = (uint8_t)(cfg->n_links - 1u);
    sc_gait_init(&c->gait, nj, cfg->alpha, cfg->beta, cfg->gamma_max, cfg->phi_max);
    sc_pd_init(&c->pd, nj, cfg->kp, cfg->kd, cfg->tau_max);
    sc_heading_law_init(&c->heading_law, cfg->k_gamma, cfg->ki_gamma,
                        cfg->heading_law == SC_LAW_PI, cfg->gamma_max);
    sc_speed_law_init(&c->speed_law, cfg->omega0, cfg->k_omega, cfg->ki_omega,
                      cfg->speed_law == SC_LAW_PI, cfg->omega_min, cfg->omega_max);
    sc_estim_init(&c->est, cfg->n_links, cfg->imu_link, cfg->period,
                  cfg->heading_filter_tc, cfg->vel_filter_tc);
    sc_super_init(&c->sup, nj, cfg->period, cfg->sensor_timeout, cfg->cmd_timeout,
                  cfg->start_ramp, cfg->stop_ramp);
    c->magic = SC_CTRL_MAGIC;
    sc_reset(c);
    return SC_OK;
}

void sc_reset(sc_ctrl *c)
{
    if (!c || c->magic != SC_CTRL_MAGIC) return;
    sc_gait_reset(&c->gait);
    sc_pi_reset(&c->heading_law);
    sc_pi_reset(&c->speed_law);
    sc_estim_reset(&c->est);
    sc_super_reset(&c->sup);
    for (int j = 0; j < SC_MAX_JOINTS; j++) c->phi[j] = c->phi_rate[j] = 0.0f;
    c->vel[0] = c->vel[1] = 0.0f;
    c->heading_cmd = 0.0f;
    c->speed_cmd = 0.0f;
    c->gamma_c = 0.0f;
    c->omega_c = 0.0f;
}

/* Take this period's inputs that arrived and are finite; returns the fault bits
 * for rejected or clipped ones and the accepted presence bits. */
static uint32_t accept_inputs(sc_ctrl *c, const sc_input *in, uint64_t *joints,
                              uint32_t *fresh)
{
    uint32_t faults = 0u;
    const int nj = c->cfg.n_links - 1;
    uint64_t jf = 0u;
    for (int j = 0; j < nj; j++) {
        const uint64_t bit = (uint64_t)1 << j;
        if (!(in->joints_fresh & bit)) continue;
        if (sc_isfinitef(in->phi[j]) && sc_isfinitef(in->phi_rate[j])) {
            c->phi[j] = in->phi[j];
            c->phi_rate[j] = in->phi_rate[j];
            jf |= bit;
        } else {
            faults |= SC_FAULT_BAD_INPUT;
        }
    }
    uint32_t f = 0u;
    if (in->fresh & SC_IN_IMU) {
        if (sc_isfinitef(in->imu_yaw) && sc_isfinitef(in->imu_rate)) {
            (void)sc_estim_yaw(&c->est, in->imu_yaw);
            f |= SC_IN_IMU;
        } else {
            faults |= SC_FAULT_BAD_INPUT;
        }
    }
    if (in->fresh & SC_IN_VEL) {
        if (sc_isfinitef(in->vel[0]) && sc_isfinitef(in->vel[1])) {
            c->vel[0] = in->vel[0];
            c->vel[1] = in->vel[1];
            f |= SC_IN_VEL;
        } else {
            faults |= SC_FAULT_BAD_INPUT;
        }
    }
    if (in->fresh & SC_IN_CMD) {
        if (sc_isfinitef(in->heading_cmd) && sc_isfinitef(in->speed_cmd)) {
            /* The gait cannot run backwards (omega_min >= 0): speeds are 0..max. */
            const float v = sc_clampf(in->speed_cmd, 0.0f, c->cfg.speed_cmd_max);
            if (v != in->speed_cmd) faults |= SC_FAULT_CMD_LIMITED;
            c->heading_cmd = in->heading_cmd;
            c->speed_cmd = v;
            f |= SC_IN_CMD;
        } else {
            faults |= SC_FAULT_BAD_INPUT;
        }
    }
    *joints = jf;
    *fresh = f;
    return faults;
}

/* The outputs' joint arrays to 0, in one loop over the three. */
static void zero_joints(sc_output *out)
{
    for (int j = 0; j < SC_MAX_JOINTS; j++) {
        out->tau[j] = 0.0f;
        out->phi_ref[j] = 0.0f;
        out->phi_rate_ref[j] = 0.0f;
    }
}

void sc_step(sc_ctrl *c, const sc_input *in, sc_output *out)
{
    if (!out) return;
    zero_joints(out);
    if (!c || !in || c->magic != SC_CTRL_MAGIC) {
        /* Not initialised: drives off. */
        out->heading = out->speed = out->gamma_c = out->omega_c = 0.0f;
        out->heading_cmd = out->speed_cmd = out->heading_err = out->gait_scale = 0.0f;
        out->mode = SC_MODE_IDLE;
        out->faults = SC_FAULT_BAD_INPUT;
        return;
    }
    const float dt = c->cfg.period; /* fixed-rate loop: the step is called every Tc */

    uint64_t joints;
    uint32_t fresh;
    uint32_t faults = accept_inputs(c, in, &joints, &fresh);
    sc_super_arrive(&c->sup, in->t_us, joints, fresh, in->rx_stamped ? in->t_rx_joint : NULL,
                    in->rx_stamped ? in->t_rx_in : NULL);
    const uint32_t timeouts = sc_super_check(&c->sup, in->t_us);
    faults |= timeouts;

    sc_estim_step(&c->est, c->phi, c->vel);

    const sc_mode before = c->sup.mode;
    const sc_mode mode = sc_super_update(&c->sup, in->start, in->stop, timeouts);
    const float e_heading = sc_heading_error(c->heading_cmd, c->est.heading);

    float omega = 0.0f;
    if (mode == SC_MODE_RUNNING) {
        if (before != SC_MODE_RUNNING) {
            /* A fresh start: no integral carried over from an earlier run. */
            sc_pi_reset(&c->heading_law);
            sc_pi_reset(&c->speed_law);
        }
        bool lim_h = false, lim_v = false;
        c->gamma_c = sc_pi_step(&c->heading_law, e_heading, dt, &lim_h);       /* eq. 5 */
        c->omega_c = sc_pi_step(&c->speed_law, c->speed_cmd - c->est.speed, dt, &lim_v); /* eq. 6 */
        omega = c->omega_c;
    } else if (mode == SC_MODE_IDLE) {
        c->gamma_c = 0.0f;
        c->omega_c = 0.0f;
    } else {
        /* Safe stop: the phase stands still and the whole reference (wave and bias,
         * gamma_c held) shrinks to straight joints with the ramp. */
        c->omega_c = 0.0f;
    }

    if (mode != SC_MODE_IDLE) {
        (void)sc_gait_step(&c->gait, omega, c->gamma_c, c->sup.scale, c->sup.scale_rate,
                           dt, out->phi_ref, out->phi_rate_ref);                 /* eq. 7 */
        if (sc_super_joints_ok(&c->sup)) {
            const uint64_t sat = sc_pd_step(&c->pd, out->phi_ref, out->phi_rate_ref,
                                            c->phi, c->phi_rate, out->tau);       /* eq. 9 */
            if (sat) faults |= SC_FAULT_TAU_SATURATED;
            if (mode == SC_MODE_SAFE_STOP) {
                /* Safe stop: |tau| <= s tau_max SC_STOP_TAU_FRACTION, the limit ramping
                 * down with the reference to 0 (drives off) when the ramp ends. */
                const float lim = c->sup.scale * SC_STOP_TAU_FRACTION * c->cfg.tau_max;
                for (int j = 0; j < (int)c->cfg.n_links - 1; j++) {
                    out->tau[j] = sc_clampf(out->tau[j], -lim, lim);
                }
            }
        }
        /* else: no joint feedback, so no PD: torques stay 0 (drives limp). */
    }

    out->heading = c->est.heading;
    out->speed = c->est.speed;
    out->gamma_c = c->gamma_c;
    out->omega_c = c->omega_c;
    out->mode = mode;
    out->faults = faults;
    out->heading_cmd = c->heading_cmd;
    out->speed_cmd = c->speed_cmd;
    out->heading_err = e_heading;
    out->gait_scale = c->sup.scale;
}
