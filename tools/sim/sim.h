/* sim.h: snake-sim, the plant as a command.  Shared options and the mode table.
 *
 * Each mode (--open-loop here; others in their own files) is a sim_mode: the option
 * that selects it, its own options, its usage lines and its run function.  The modes
 * are listed in sim_modes.c; adding a mode is adding a file and one line there. */
#ifndef SNAKE_SIM_H
#define SNAKE_SIM_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#include "snake/kernel.h"

#define SIM_MAX_MODE_OPTS 32

/* An option of a mode: "--name VALUE" (has_value) or a flag "--name". */
typedef struct {
    const char *name;  /* without the leading "--" */
    int has_value;
} sim_opt;

typedef struct sim_options sim_options;

typedef struct {
    const char *select;   /* option that selects the mode, without "--" (must be in opts) */
    const sim_opt *opts;  /* the mode's options, ended by {NULL, 0}                       */
    const char *usage;    /* synopsis and option lines for --help                        */
    int (*run)(const sim_options *o); /* exit status: 0, 1 run failure, 2 input error     */
    const char *arg_name; /* a positional argument the mode takes ("SCENARIO.json"), or NULL */
} sim_mode;

/* Options common to every mode (defaults: the paper's robot; docs/design.md, "The paper's
 * parameters"). */
struct sim_options {
    int links;             /* --links N                                    */
    double mu_t, mu_n;     /* --mu-t, --mu-n                               */
    double mass;           /* --mass KG (every link)                       */
    double length, width;  /* --length M, --width M (every link, full size) */
    double v_eps;          /* --v-eps M/S (regularised sign scale)         */
    sk_friction friction;  /* --friction coulomb|viscous|none              */
    double dt;             /* --dt S (0: sk_default_dt)                    */
    sk_integrator integ;   /* --integrator rk4|euler                       */
    double duration;       /* --duration S (< 0: the mode's default)       */
    const char *out;       /* --out PATH (--out-dir, deprecated): file or folder, as the mode writes */
    int quiet;             /* -q, --quiet                                  */
    const sim_mode *mode;  /* selected mode                                */
    const char *arg;       /* the positional argument, when the mode takes one */
    /* the selected mode's options as given: name and value (NULL for flags) */
    int n_mode_opts;
    const char *mode_name[SIM_MAX_MODE_OPTS];
    const char *mode_value[SIM_MAX_MODE_OPTS];
};

/* Modes, NULL-terminated (sim_modes.c). */
extern const sim_mode *const sim_modes[];

/* Set by SIGINT/SIGTERM: the mode's loop ends cleanly at the next step or period.
 * --open-loop then writes nothing (no partial trajectory file; exit 1);
 * --bus writes what ran (log.csv holds the periods done, summary.json says
 * "completed": false) and exits 130. */
extern volatile sig_atomic_t sim_stop;
/* SIGUSR1: a new start request (the plant's command source sends START once more: a
 * controller in safe stop resumes, docs/faults.md). */
extern volatile sig_atomic_t sim_start_request;

/* Parses argv.  0 ok, 1 --help or --version printed, 2 usage error (message printed). */
int sim_parse(int argc, char **argv, sim_options *o);
void sim_usage(FILE *f);
/* "snake-sim: <message>" and "Try 'snake-sim --help'." on stderr; returns 2. */
int sim_usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* Value of a mode option, or NULL when not given. */
const char *sim_mode_opt(const sim_options *o, const char *name);
/* The model from the common options; NULL with a message in err. */
sk_model *sim_make_model(const sim_options *o, char *err, size_t errlen);
/* The step to use: --dt, or sk_default_dt(integ). */
double sim_step(const sim_options *o);

#endif
