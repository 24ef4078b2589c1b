/* sim_options.c: snake-sim's command line (common options, mode selection, --help). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim.h"

volatile sig_atomic_t sim_stop = 0;
volatile sig_atomic_t sim_start_request = 0;

void sim_usage(FILE *f)
{
    fprintf(f, "usage:\n");
    for (int k = 0; sim_modes[k]; k++)
        fprintf(f, "%s", sim_modes[k]->usage);
    fprintf(f,
            "common options (defaults: the paper's robot):\n"
            "  --links N              number of links, %d..%d (6)\n"
            "  --mu-t MU, --mu-n MU   Coulomb coefficients along / across a link (0.05, 0.5)\n"
            "  --mass KG              mass of every link (0.1)\n"
            "  --length M, --width M  link length 2l and width 2w (0.16, 0.05)\n"
            "  --friction MODEL       coulomb | viscous | none (coulomb)\n"
            "  --v-eps V              velocity scale of the regularised sign, m/s (0.001)\n"
            "  --dt S                 integration step (rk4 0.00025, euler 0.0000625)\n"
            "  --integrator NAME      rk4 | euler (semi-implicit) (rk4)\n"
            "  --duration S           simulated time (mode's default)\n"
            "  --help                 this text\n",
            SK_MIN_LINKS, SK_MAX_LINKS);
}

static int usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "snake-sim: ");
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n");
    sim_usage(stderr);
    return 2;
}

static int parse_num(const char *name, const char *v, double *out)
{
    char *end;
    const double x = strtod(v, &end);
    if (*v == '\0' || *end != '\0' || !isfinite(x))
        return usage_error("--%s: '%s' is not a finite number", name, v);
    *out = x;
    return 0;
}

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
    for (int a = 1; a < argc; a++) {
        const char *arg = argv[a];
        if (!strcmp(arg, "--help") || !strcmp(arg, "-h")) {
            sim_usage(stdout);
            return 1;
        }
        if (strncmp(arg, "--", 2) != 0) {
            if (o->arg) return usage_error("unexpected argument '%s'", arg);
            o->arg = arg; /* checked against the mode below */
            continue;
        }
        const char *name = arg + 2;
        const sim_opt *mopt = NULL;
        const sim_mode *mode = find_mode_opt(name, &mopt);
        const int is_common =
            !strcmp(name, "links") || !strcmp(name, "mu-t") || !strcmp(name, "mu-n") ||
            !strcmp(name, "mass") || !strcmp(name, "length") || !strcmp(name, "width") ||
            !strcmp(name, "friction") || !strcmp(name, "v-eps") || !strcmp(name, "dt") ||
            !strcmp(name, "integrator") || !strcmp(name, "duration");
        if (!is_common && !mode)
            return usage_error("unknown option '%s'", arg);
        const char *val = NULL;
        if (is_common || mopt->has_value) {
            if (a + 1 >= argc)
                return usage_error("option '%s' needs a value", arg);
            val = argv[++a];
        }
        if (mode) {
            if (o->n_mode_opts == SIM_MAX_MODE_OPTS)
                return usage_error("too many options");
            o->mode_name[o->n_mode_opts] = name;
            o->mode_value[o->n_mode_opts++] = val;
            if (!strcmp(name, mode->select)) {
                if (o->mode && o->mode != mode)
                    return usage_error("--%s cannot be combined with --%s", name,
                                       o->mode->select);
                o->mode = mode;
            }
            continue;
        }
        double x = 0.0;
        if (!strcmp(name, "integrator")) {
            if (!strcmp(val, "rk4"))
                o->integ = SK_RK4;
            else if (!strcmp(val, "euler"))
                o->integ = SK_EULER;
            else
                return usage_error("--integrator: '%s' is not rk4 or euler", val);
        } else if (!strcmp(name, "friction")) {
            if (!strcmp(val, "coulomb"))
                o->friction = SK_FRICTION_COULOMB;
            else if (!strcmp(val, "viscous"))
                o->friction = SK_FRICTION_VISCOUS;
            else if (!strcmp(val, "none"))
                o->friction = SK_FRICTION_NONE;
            else
                return usage_error("--friction: '%s' is not coulomb, viscous or none", val);
        } else if (parse_num(name, val, &x) != 0) {
            return 2;
        } else if (!strcmp(name, "links")) {
            if (x != floor(x) || x < SK_MIN_LINKS || x > SK_MAX_LINKS)
                return usage_error("--links: '%s' is not a whole number in 2..4096", val);
            o->links = (int)x;
        } else if (!strcmp(name, "dt")) {
            if (!(x > 0.0) || x > 0.1)
                return usage_error("--dt: '%s' must be positive and at most 0.1 s", val);
            o->dt = x;
        } else if (!strcmp(name, "duration")) {
            if (!(x > 0.0) || x > 1e6)
                return usage_error("--duration: '%s' must be positive (at most 1e6 s)", val);
            o->duration = x;
        } else if (!strcmp(name, "mu-t")) {
            o->mu_t = x;
        } else if (!strcmp(name, "mu-n")) {
            o->mu_n = x;
        } else if (!strcmp(name, "mass")) {
            o->mass = x;
        } else if (!strcmp(name, "length")) {
            o->length = x;
        } else if (!strcmp(name, "width")) {
            o->width = x;
        } else if (!strcmp(name, "v-eps")) {
            o->v_eps = x;
        }
    }
    if (!o->mode)
        return usage_error("no mode given (e.g. --open-loop TORQUES.csv)");
    if (o->arg && !o->mode->arg_name)
        return usage_error("unexpected argument '%s'", o->arg);
    /* options of another mode than the selected one */
    for (int k = 0; k < o->n_mode_opts; k++) {
        const sim_opt *p = NULL;
        if (find_mode_opt(o->mode_name[k], &p) != o->mode)
            return usage_error("--%s does not apply to --%s", o->mode_name[k], o->mode->select);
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
