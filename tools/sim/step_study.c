/* step_study.c: snake-step-study, the convergence study behind sk_default_dt
 * (docs/kernel-step.md).  The paper's 6-link robot under the paper's gait: a PD joint
 * controller (eq. 9, kp = 1.25, kd = 0.1) tracking the serpentine of eq. 7 (alpha = pi/12,
 * omega = 2 pi, beta = 2 pi/5, gamma = 0), torques computed every control period
 * (1 ms) and held.  For several steps and each integrator: error against RK4 at a
 * much finer step, and cost; then the energy of a free, frictionless chain.  The controller is written here on purpose, so the study
 * depends on the kernel alone. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "snake/kernel.h"

#define PI 3.14159265358979323846
#define GAIT_ALPHA (PI / 12.0)
#define GAIT_OMEGA (2.0 * PI)
#define GAIT_BETA (2.0 * PI / 5.0)
#define GAIT_GAMMA 0.0
#define KP 1.25
#define KD_DEFAULT 0.1
/* Control period of the study: 1 ms.  At 2 ms the paper's gains make the sampled PD
 * loop itself unstable on this robot (kd T / J > 2 for the lightest joint mode, J ~ 1e-4
 * kg m^2): the links spin whatever the integrator step (see docs/kernel-step.md). */
#define CONTROL_PERIOD_DEFAULT 1e-3
#define N_INTEG 4 /* SK_RK4, SK_EULER, SK_IMPLICIT, SK_ROSENBROCK */
#define REF_SUBSTEPS 128 /* reference step = control period / 128 */

#define STABLE_ANGLE_TOL 1e-4 /* rad: the accuracy asked of the default step */

/* Energy study: a frictionless, torque-free chain from a bent, spinning state (its kinetic
 * energy is conserved exactly), ENERGY_T seconds. */
#define ENERGY_T 10.0

static const char *integ_name(sk_integrator integ)
{
    return integ == SK_RK4        ? "rk4"
           : integ == SK_EULER    ? "euler"
           : integ == SK_IMPLICIT ? "implicit"
                                  : "rosenbrock";
}

static double CONTROL_PERIOD = CONTROL_PERIOD_DEFAULT;
static double KD = KD_DEFAULT; /* --kd */

typedef struct {
    double com[2];   /* centre of mass at the end */
    double max_dth;  /* filled by comparison: max |theta_i - ref| over the run */
    double ns_per_s; /* wall ns per simulated second */
    int ok;          /* no kernel warning */
    double max_rate; /* max |theta_i'| seen (rad/s) */
    double *th_log;  /* theta_1..N at every control period */
} run_result;

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}

/* eq. 9 on eq. 7's reference; phi = theta_i - theta_{i+1} (eq. 8). */
static void pd_gait(const sk_model *m, sk_data *d)
{
    for (int i = 0; i < m->n - 1; i++) {
        const double arg = GAIT_OMEGA * d->t + i * GAIT_BETA;
        const double phid = GAIT_ALPHA * sin(arg) + GAIT_GAMMA;
        const double phidd = GAIT_ALPHA * GAIT_OMEGA * cos(arg);
        const double phi = d->q[2 + i] - d->q[3 + i];
        const double phidot = d->qd[2 + i] - d->qd[3 + i];
        d->tau[i] = KP * (phid - phi) + KD * (phidd - phidot);
    }
}

static run_result run(double v_eps, double duration, int substeps, sk_integrator integ)
{
    sk_model *m = sk_model_new(6);
    m->v_eps = v_eps;
    if (sk_model_finish(m, NULL, 0) != 0)
        exit(2);
    sk_data *d = sk_data_new(m);
    const long periods = lround(duration / CONTROL_PERIOD);
    const double h = CONTROL_PERIOD / substeps;
    run_result r;
    memset(&r, 0, sizeof r);
    r.th_log = malloc(sizeof(double) * 6 * (size_t)periods);
    r.ok = 1;
    const double t0 = now_ns();
    for (long k = 0; k < periods; k++) {
        pd_gait(m, d);
        for (int s = 0; s < substeps; s++)
            sk_step(m, d, h, integ);
        memcpy(r.th_log + 6 * k, d->q + 2, 6 * sizeof(double));
        for (int i = 0; i < 6; i++)
            r.max_rate = fmax(r.max_rate, fabs(d->qd[2 + i]));
        if (d->warn.code != SK_OK) {
            r.ok = 0;
            break;
        }
    }
    r.ns_per_s = (now_ns() - t0) / duration;
    sk_com(m, d, r.com, NULL);
    sk_data_free(d);
    sk_model_free(m);
    return r;
}

static void compare(run_result *r, const run_result *ref, long n)
{
    double e = 0.0;
    for (long k = 0; k < 6 * n; k++)
        e = fmax(e, fabs(r->th_log[k] - ref->th_log[k]));
    r->max_dth = r->ok ? e : INFINITY;
}

/* Kinetic energy of a free chain (no friction, no torques) over ENERGY_T s: its largest
 * relative deviation and the relative change at the end, per integrator and step. */
static void energy_study(void)
{
    printf("\nEnergy with friction off: 6 links, no torques, from a bent spinning state "
           "(kinetic energy conserved exactly), %g s; relative deviation of the kinetic "
           "energy\n\n",
           ENERGY_T);
    printf("| integrator | h (ms) | largest deviation | at the end |\n|---|---|---|---|\n");
    const double hs[] = {2e-3, 1e-3, 0.25e-3};
    for (int integ = 0; integ < N_INTEG; integ++) {
        for (size_t k = 0; k < sizeof hs / sizeof hs[0]; k++) {
            sk_model *m = sk_model_new(6);
            m->friction = SK_FRICTION_NONE;
            if (sk_model_finish(m, NULL, 0) != 0)
                exit(2);
            sk_data *d = sk_data_new(m);
            for (int i = 0; i < 6; i++) {
                d->q[2 + i] = 0.4 * sin(1.3 * i);
                d->qd[2 + i] = 1.0 + 0.3 * cos(2.1 * i);
            }
            d->qd[0] = 0.05;
            d->qd[1] = -0.03;
            const double e0 = sk_kinetic_energy(m, d);
            const long steps = lround(ENERGY_T / hs[k]);
            double dev = 0.0;
            int ok = 1;
            for (long s = 0; s < steps && ok; s++) {
                ok = sk_step(m, d, hs[k], (sk_integrator)integ) == SK_OK;
                dev = fmax(dev, fabs(sk_kinetic_energy(m, d) / e0 - 1.0));
            }
            if (ok)
                printf("| %s | %.4g | %.2e | %+.2e |\n", integ_name((sk_integrator)integ),
                       1e3 * hs[k], dev, sk_kinetic_energy(m, d) / e0 - 1.0);
            else
                printf("| %s | %.4g | unstable | unstable |\n", integ_name((sk_integrator)integ),
                       1e3 * hs[k]);
            sk_data_free(d);
            sk_model_free(m);
        }
    }
}

static void usage(FILE *f)
{
    fprintf(f,
            "Usage: snake-step-study [--duration S] [--veps V] [--control-period T] [--kd KD]\n"
            "                        [--quiet]\n"
            "Convergence study of the kernel's integrators on the paper's 6-link robot under\n"
            "the paper's gait (PD eq. 9 on eq. 7, torques held over a control period).\n"
            "Prints markdown tables: step, error against RK4 at (control period)/%d, cost;\n"
            "then the effect of v_eps.\n"
            "  --duration S  simulated seconds (default 10)\n"
            "  --veps V      regularisation velocity scale, m/s (default: the model's)\n"
            "  --control-period T  seconds the PD torques are held (default 0.001)\n"
            "  --kd KD       derivative gain of eq. 9, N m s/rad (default the paper's 0.1)\n"
            "  -q, --quiet   the tables only, without the lines that introduce them\n"
            "  -h, --help    this text\n"
            "  --version     print the program's name and version\n"
            "example: snake-step-study --duration 10\n",
            REF_SUBSTEPS);
}

int main(int argc, char **argv)
{
    double duration = 10.0;
    sk_model *m0 = sk_model_new(6);
    double v_eps = m0->v_eps;
    sk_model_free(m0);
    static const struct option opts[] = {
        {"duration", required_argument, NULL, 'd'}, {"kd", required_argument, NULL, 'k'},
        {"control-period", required_argument, NULL, 'c'}, {"veps", required_argument, NULL, 'v'},
        CLI_COMMON_OPTIONS, {NULL, 0, NULL, 0},
    };
    int c, quiet = 0;
    cli_init("snake-step-study");
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":" CLI_SHORT, opts, NULL)) != -1) {
        int bad = 0;
        switch (c) {
        case 'd': bad = cli_number("--duration", optarg, 0.1, 1e5, &duration); break;
        case 'k': bad = cli_number("--kd", optarg, 0.0, 1e3, &KD); break;
        case 'c': bad = cli_number("--control-period", optarg, 1e-4, 0.01, &CONTROL_PERIOD); break;
        case 'v': bad = cli_positive("--veps", optarg, 10.0, &v_eps); break;
        case 'q': quiet = 1; break;
        case 'h': usage(stdout); return 0;
        case CLI_OPT_VERSION: return cli_print_version();
        default: return cli_getopt_error(c, argv, opts);
        }
        if (bad) return CLI_EXIT_USAGE;
    }
    if (optind < argc) return cli_error("unexpected argument '%s'", argv[optind]);
    const long n = lround(duration / CONTROL_PERIOD);
    run_result ref = run(v_eps, duration, REF_SUBSTEPS, SK_RK4);
    if (!quiet)
        printf("Paper's robot and gait, %g s, control period %g ms, kd %g, v_eps = %g m/s; "
           "reference RK4 h = %.4g ms: centre of mass at the end (%.5f, %.5f) m, max link rate "
           "%.3g rad/s\n\n",
           duration, 1e3 * CONTROL_PERIOD, KD, v_eps, 1e3 * CONTROL_PERIOD / REF_SUBSTEPS,
           ref.com[0], ref.com[1], ref.max_rate);
    printf("| integrator | h (ms) | max angle error (rad) | final CoM error (m) | cost (ms per "
           "simulated s) |\n|---|---|---|---|---|\n");
    const int subs[] = {1, 2, 4, 8, 16, 32};
    for (int integ = 0; integ < N_INTEG; integ++) {
        for (size_t k = 0; k < sizeof subs / sizeof subs[0]; k++) {
            run_result r = run(v_eps, duration, subs[k], (sk_integrator)integ);
            compare(&r, &ref, n);
            const double ec = hypot(r.com[0] - ref.com[0], r.com[1] - ref.com[1]);
            if (r.ok)
                printf("| %s | %.4g | %.2e | %.2e | %.2f |\n", integ_name((sk_integrator)integ),
                       1e3 * CONTROL_PERIOD / subs[k], r.max_dth, ec, 1e-6 * r.ns_per_s);
            else
                printf("| %s | %.4g | unstable | unstable | - |\n",
                       integ_name((sk_integrator)integ), 1e3 * CONTROL_PERIOD / subs[k]);
            free(r.th_log);
        }
    }
    if (!quiet)
        printf("\nEffect of the regularisation scale (RK4, h = control period/%d): distance travelled by the "
           "centre of mass, and the largest RK4 step of the list above whose angles stay "
           "within %g rad of it\n\n",
           REF_SUBSTEPS / 4, STABLE_ANGLE_TOL);
    else
        printf("\n");
    printf("| v_eps (m/s) | CoM displacement (m) | largest RK4 h within tolerance (ms) |\n|---|---|---|\n");
    const double veps_list[] = {1e-2, 3e-3, 1e-3, 3e-4, 1e-4};
    for (size_t v = 0; v < sizeof veps_list / sizeof veps_list[0]; v++) {
        run_result r = run(veps_list[v], duration, REF_SUBSTEPS / 4, SK_RK4);
        double hmax = 0.0;
        for (size_t k = 0; k < sizeof subs / sizeof subs[0] && hmax == 0.0; k++) {
            run_result s = run(veps_list[v], duration, subs[k], SK_RK4);
            /* resolved: no warning, angles within STABLE_ANGLE_TOL of the fine run */
            compare(&s, &r, n);
            if (s.ok && s.max_dth < STABLE_ANGLE_TOL)
                hmax = 1e3 * CONTROL_PERIOD / subs[k];
            free(s.th_log);
        }
        printf("| %g | %.4f | %.4g |\n", veps_list[v], hypot(r.com[0], r.com[1]), hmax);
        free(r.th_log);
    }
    free(ref.th_log);
    energy_study();
    return 0;
}
