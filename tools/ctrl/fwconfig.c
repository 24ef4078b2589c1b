/* snake-fwconfig: the controller settings of a scenario as C source for a firmware image.
 *
 *   snake-fwconfig SCENARIO.json OUT.c
 *
 * Builds the controller's sc_config exactly as snake-run and snake-ctrl do (tools/run's
 * run_loop_init) and writes it as a constant initialiser (every float as its exact
 * hexadecimal literal), with the control period in whole microseconds and the rejected-
 * frame decimation, for firmware_ctrl/arm/pil_config.h.  The file is written whole or
 * not at all.  Exit 0 done, 2 bad arguments, scenario or a period that is not a whole
 * number of microseconds, 1 output error.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "cli.h"
#include "loop.h"
#include "seams.h"

static void fl(FILE *f, const char *name, float v)
{
    fprintf(f, "    .%s = %af,\n", name, (double)v);
}

static int write_config(const char *scn_path, const char *out, const scn_scenario *sp,
                        const run_loop *L);

int main(int argc, char **argv)
{
    static const struct option opts[] = { CLI_COMMON_OPTIONS, { NULL, 0, NULL, 0 } };
    int opt;
    cli_init("snake-fwconfig");
    opterr = 0;
    while ((opt = getopt_long(argc, argv, ":" CLI_SHORT, opts, NULL)) != -1) {
        switch (opt) {
        case 'q': break; /* it prints nothing on success anyway */
        case 'h':
            puts("Usage: snake-fwconfig SCENARIO.json OUT.c\n"
                 "The scenario's controller settings as C source for a firmware image "
                 "(firmware_ctrl/arm/pil_config.h).\n" CLI_COMMON_USAGE);
            return 0;
        case CLI_OPT_VERSION: return cli_print_version();
        default: return cli_getopt_error(opt, argv, opts);
        }
    }
    if (argc - optind != 2) return cli_error("give SCENARIO.json and OUT.c");
    argv += optind - 1;
    char err[1024];
    scn_scenario s;
    if (scn_load_file(&s, argv[1], app_sections, app_n_sections, err, sizeof err)) {
        fprintf(stderr, "snake-fwconfig: %s\n", err);
        return 2;
    }
    run_fill_defaults(&s);
    run_loop *L = calloc(1, sizeof *L);
    if (!L || run_loop_init(L, &s, NULL, NULL, NULL, err, sizeof err)) {
        fprintf(stderr, "snake-fwconfig: %s\n", L ? err : "out of memory");
        free(L);
        scn_free(&s);
        return 2;
    }
    int rc = write_config(argv[1], argv[2], &s, L);
    run_loop_free(L);
    free(L);
    scn_free(&s);
    return rc;
}

/* The constant initialiser of L's controller settings into out (0, or 1/2 with a message). */
static int write_config(const char *scn_path, const char *out, const scn_scenario *sp,
                        const run_loop *L)
{
    char err[1024];
    const double tc = sp->timing.control_period;
    const long us = lround(tc * 1e6);
    if (us < 1 || fabs(tc * 1e6 - (double)us) > 1e-6) {
        fprintf(stderr, "snake-fwconfig: %s: control period %g s is not a whole number of "
                "microseconds (the firmware's clock is step * period in us)\n", scn_path, tc);
        return 2;
    }
    long every = lround(0.1 / tc); /* as sc_host_init: rejected counters at 10 Hz */
    every = every < 1 ? 1 : every > 65535 ? 65535 : every;
    const sc_config *c = &L->cfg;
    atomic_file af;
    if (atomic_file_open(&af, out, err, sizeof err)) {
        fprintf(stderr, "snake-fwconfig: %s\n", err);
        return 1;
    }
    FILE *f = af.f;
    fprintf(f, "/* Controller settings of %s, written by snake-fwconfig. */\n"
               "#include \"pil_config.h\"\n\nconst sc_config pil_config = {\n", scn_path);
    fprintf(f, "    .n_links = %u,\n    .imu_link = %u,\n", (unsigned)c->n_links,
            (unsigned)c->imu_link);
    fl(f, "period", c->period);
    fl(f, "alpha", c->alpha);
    fl(f, "beta", c->beta);
    fl(f, "omega0", c->omega0);
    fl(f, "omega_min", c->omega_min);
    fl(f, "omega_max", c->omega_max);
    fl(f, "gamma_max", c->gamma_max);
    fl(f, "kp", c->kp);
    fl(f, "kd", c->kd);
    fl(f, "tau_max", c->tau_max);
    fl(f, "k_gamma", c->k_gamma);
    fl(f, "k_omega", c->k_omega);
    fprintf(f, "    .heading_law = %s,\n    .speed_law = %s,\n",
            c->heading_law == SC_LAW_PI ? "SC_LAW_PI" : "SC_LAW_P",
            c->speed_law == SC_LAW_PI ? "SC_LAW_PI" : "SC_LAW_P");
    fl(f, "ki_gamma", c->ki_gamma);
    fl(f, "ki_omega", c->ki_omega);
    fl(f, "vel_filter_tc", c->vel_filter_tc);
    fl(f, "heading_filter_tc", c->heading_filter_tc);
    fl(f, "sensor_timeout", c->sensor_timeout);
    fl(f, "cmd_timeout", c->cmd_timeout);
    fl(f, "speed_cmd_max", c->speed_cmd_max);
    fl(f, "phi_max", c->phi_max);
    fl(f, "start_ramp", c->start_ramp);
    fl(f, "stop_ramp", c->stop_ramp);
    fprintf(f, "};\nconst uint32_t pil_period_us = %ldu;\nconst uint16_t pil_rejects_every = %ldu;\n",
            us, every);
    if (atomic_file_commit(&af, err, sizeof err)) {
        fprintf(stderr, "snake-fwconfig: %s\n", err);
        atomic_file_abort(&af);
        return 1;
    }
    return 0;
}
