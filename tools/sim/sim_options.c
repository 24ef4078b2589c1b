/* sim_options.c: snake-sim's command line (common options, mode selection, --help). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sim.h"

volatile sig_atomic_t sim_stop = 0;
volatile sig_atomic_t sim_start_request = 0;

void sim_usage(FILE *f)
{
    fprintf(f, "Usage:\n");
    for (int k = 0; sim_modes[k]; k++)
        fprintf(f, "%s", sim_modes[k]->usage);
    fprintf(f,
            "common options (defaults: the paper's robot):\n"
            "  -o, --out PATH         the output: TRAJ.csv (--open-loop) or a folder (--bus);\n"
            "                         --out-dir DIR: the same (deprecated)\n"
            "  --links N              number of links, %d..%d (6)\n"
            "  --mu-t MU, --mu-n MU   Coulomb coefficients along / across a link (0.05, 0.5)\n"
            "  --mass KG              mass of every link (0.1)\n"
            "  --length M, --width M  link length 2l and width 2w (0.16, 0.05)\n"
            "  --friction MODEL       coulomb | viscous | none (coulomb)\n"
            "  --v-eps V              velocity scale of the regularised sign, m/s (0.001)\n"
            "  --dt S                 integration step (rk4 0.00025, euler 0.0000625)\n"
            "  --integrator NAME      rk4 | euler (semi-implicit) (rk4)\n"
            "  -d, --duration S       simulated time (mode's default)\n"
            "  -q, --quiet            print nothing on success\n"
            "  -h, --help             this text\n"
            "      --version          print the program's name and version\n",
            SK_MIN_LINKS, SK_MAX_LINKS);
}

int sim_usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int rc = cli_verror(fmt, ap);
    va_end(ap);
    return rc;
}
#define usage_error sim_usage_error

/* Finds a mode option (any mode) by name. */
static const sim_mode *find_mode_opt(const char *name, const sim_opt **opt)
{
    for (int k = 0; sim_modes[k]; k++)
        for (const sim_opt *p = sim_modes[k]->opts; p->name; p++)
            if (!strcmp(p->name, name)) {
                *opt = p;
                return sim_modes[k];
            }
    return NULL;
}

/* The common options; getopt_long values from OPT_COMMON up are the modes' options,
 * in the order of sim_modes. */
enum { OPT_LINKS = 0x100, OPT_MU_T, OPT_MU_N, OPT_MASS, OPT_LENGTH, OPT_WIDTH, OPT_FRICTION,
       OPT_V_EPS, OPT_DT, OPT_INTEGRATOR, OPT_OUT_DIR, OPT_MODE };
static const struct option common_opts[] = {
    {"links", required_argument, NULL, OPT_LINKS},
    {"mu-t", required_argument, NULL, OPT_MU_T},
    {"mu-n", required_argument, NULL, OPT_MU_N},
    {"mass", required_argument, NULL, OPT_MASS},
    {"length", required_argument, NULL, OPT_LENGTH},
    {"width", required_argument, NULL, OPT_WIDTH},
    {"friction", required_argument, NULL, OPT_FRICTION},
    {"v-eps", required_argument, NULL, OPT_V_EPS},
    {"dt", required_argument, NULL, OPT_DT},
    {"integrator", required_argument, NULL, OPT_INTEGRATOR},
    {"duration", required_argument, NULL, 'd'},
    {"out", required_argument, NULL, 'o'},
    {"out-dir", required_argument, NULL, OPT_OUT_DIR},
    CLI_COMMON_OPTIONS,
};
#define N_COMMON (int)(sizeof common_opts / sizeof common_opts[0])
#define MAX_OPTS (N_COMMON + SIM_MAX_MODE_OPTS + 1)

/* The modes' options after the common ones; val OPT_MODE + k names mode_opt[k]. */
static int build_options(struct option *opts, const sim_opt **mode_opt)
{
    int n = 0, k = 0;
    for (; n < N_COMMON; n++) opts[n] = common_opts[n];
    for (int m = 0; sim_modes[m]; m++)
        for (const sim_opt *p = sim_modes[m]->opts; p->name; p++) {
            if (k == SIM_MAX_MODE_OPTS) return -1;
            mode_opt[k] = p;
            opts[n++] = (struct option){p->name, p->has_value ? required_argument : no_argument,
                                        NULL, OPT_MODE + k};
            k++;
        }
    opts[n] = (struct option){NULL, 0, NULL, 0};
    return 0;
}

static int parse_num(const char *name, const char *v, double *out)
{
    char flag[40];
    snprintf(flag, sizeof flag, "--%s", name);
    return cli_number(flag, v, -HUGE_VAL, HUGE_VAL, out);
}

int sim_parse(int argc, char **argv, sim_options *o)
{
    memset(o, 0, sizeof *o);
    o->links = 6;
    o->mu_t = 0.05;
    o->mu_n = 0.5;
    o->mass = 0.1;
    o->length = 0.16;
    o->width = 0.05;
    o->v_eps = 1e-3;
    o->friction = SK_FRICTION_COULOMB;
    o->integ = SK_RK4;
    o->duration = -1.0;
    cli_init("snake-sim");
    struct option opts[MAX_OPTS];
    const sim_opt *mode_opt[SIM_MAX_MODE_OPTS];
    if (build_options(opts, mode_opt)) return usage_error("too many mode options");
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":o:d:" CLI_SHORT, opts, NULL)) != -1) {
        const char *val = optarg;
        double x = 0.0;
        long n = 0;
        switch (c) {
        case 'h': sim_usage(stdout); return 1;
        case CLI_OPT_VERSION: cli_print_version(); return 1;
        case 'q': o->quiet = 1; break;
        case 'o': o->out = val; break;
        case OPT_OUT_DIR:
            cli_warn_once("out-dir", "--out-dir is deprecated: use --out %s", val);
            o->out = val;
            break;
        case 'd':
            if (cli_seconds("--duration", val, 1e6, &o->duration)) return 2;
            break;
        case OPT_LINKS:
            if (cli_int("--links", val, SK_MIN_LINKS, SK_MAX_LINKS, &n)) return 2;
            o->links = (int)n;
            break;
        case OPT_DT:
            if (cli_seconds("--dt", val, 0.1, &o->dt)) return 2;
            break;
        case OPT_INTEGRATOR:
            if (!strcmp(val, "rk4"))
                o->integ = SK_RK4;
            else if (!strcmp(val, "euler"))
                o->integ = SK_EULER;
            else
                return usage_error("--integrator: '%s' is not rk4 or euler", val);
            break;
        case OPT_FRICTION:
            if (!strcmp(val, "coulomb"))
                o->friction = SK_FRICTION_COULOMB;
            else if (!strcmp(val, "viscous"))
                o->friction = SK_FRICTION_VISCOUS;
            else if (!strcmp(val, "none"))
                o->friction = SK_FRICTION_NONE;
            else
                return usage_error("--friction: '%s' is not coulomb, viscous or none", val);
            break;
        case OPT_MU_T: case OPT_MU_N: case OPT_MASS: case OPT_LENGTH: case OPT_WIDTH:
        case OPT_V_EPS: {
            /* ranges are the model's (sim_make_model names the option) */
            const char *name = c == OPT_MU_T ? "mu-t" : c == OPT_MU_N ? "mu-n" : c == OPT_MASS ? "mass"
                             : c == OPT_LENGTH ? "length" : c == OPT_WIDTH ? "width" : "v-eps";
            if (parse_num(name, val, &x)) return 2;
            double *dst = c == OPT_MU_T ? &o->mu_t : c == OPT_MU_N ? &o->mu_n : c == OPT_MASS ? &o->mass
                        : c == OPT_LENGTH ? &o->length : c == OPT_WIDTH ? &o->width : &o->v_eps;
            *dst = x;
            break;
        }
        default:
            if (c >= OPT_MODE && c < OPT_MODE + SIM_MAX_MODE_OPTS) {
                const sim_opt *p = mode_opt[c - OPT_MODE], *q = NULL;
                const sim_mode *mode = find_mode_opt(p->name, &q);
                if (o->n_mode_opts == SIM_MAX_MODE_OPTS) return usage_error("too many options");
                o->mode_name[o->n_mode_opts] = p->name;
                o->mode_value[o->n_mode_opts++] = p->has_value ? val : NULL;
                if (!strcmp(p->name, mode->select)) {
                    if (o->mode && o->mode != mode)
                        return usage_error("--%s cannot be combined with --%s", p->name,
                                           o->mode->select);
                    o->mode = mode;
                }
                break;
            }
            return cli_getopt_error(c, argv, opts);
        }
    }
    if (optind < argc) {
        if (optind + 1 < argc) return usage_error("unexpected argument '%s'", argv[optind + 1]);
        o->arg = argv[optind]; /* checked against the mode below */
    }
    if (!o->mode)
        return usage_error("no mode given (--open-loop TORQUES.csv or --bus SPEC)");
    if (o->arg && !o->mode->arg_name)
        return usage_error("unexpected argument '%s'", o->arg);
    /* options of another mode than the selected one */
    for (int k = 0; k < o->n_mode_opts; k++) {
        const sim_opt *p = NULL;
        const sim_mode *m = find_mode_opt(o->mode_name[k], &p);
        if (m != o->mode)
            return usage_error("--%s is an option of --%s: it does not apply to --%s",
                               o->mode_name[k], m->select, o->mode->select);
    }
    return 0;
}

const char *sim_mode_opt(const sim_options *o, const char *name)
{
    const char *v = NULL;
    for (int k = 0; k < o->n_mode_opts; k++)
        if (!strcmp(o->mode_name[k], name))
            v = o->mode_value[k] ? o->mode_value[k] : ""; /* last one wins */
    return v;
}

sk_model *sim_make_model(const sim_options *o, char *err, size_t errlen)
{
    sk_model *m = sk_model_new(o->links);
    if (!m) {
        snprintf(err, errlen, "cannot make a model of %d links", o->links);
        return NULL;
    }
    for (int i = 0; i < m->n; i++) {
        m->mass[i] = o->mass;
        m->half_len[i] = 0.5 * o->length;
        m->half_wid[i] = 0.5 * o->width;
        m->mu_t[i] = o->mu_t;
        m->mu_n[i] = o->mu_n;
    }
    m->v_eps = o->v_eps;
    m->friction = o->friction;
    char why[200];
    if (sk_model_finish(m, why, sizeof why) != 0) {
        /* name the option rather than the per-link field */
        snprintf(err, errlen, "bad model parameter (--mass, --length, --width, --mu-t, --mu-n, "
                              "--v-eps): %s", why);
        sk_model_free(m);
        return NULL;
    }
    return m;
}

double sim_step(const sim_options *o)
{
    return o->dt > 0.0 ? o->dt : sk_default_dt(o->integ);
}
