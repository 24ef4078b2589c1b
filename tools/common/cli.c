/* cli.c: the programs' shared command-line helpers (cli.h). */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#ifndef SNAKE_VERSION
#error "SNAKE_VERSION is set by tools/common/module.mk from mk/rules.mk VERSION"
#endif

static const char *prog_name = "snake";

void cli_init(const char *prog) { prog_name = prog; }
const char *cli_prog(void) { return prog_name; }
const char *cli_version(void) { return SNAKE_VERSION; }

int cli_print_version(void)
{
    printf("%s %s\n", prog_name, SNAKE_VERSION);
    return 0;
}

static void verror(const char *fmt, va_list ap)
{
    fprintf(stderr, "%s: ", prog_name);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

int cli_verror(const char *fmt, va_list ap)
{
    verror(fmt, ap);
    fprintf(stderr, "Try '%s --help'.\n", prog_name);
    return CLI_EXIT_USAGE;
}

int cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int rc = cli_verror(fmt, ap);
    va_end(ap);
    return rc;
}

int cli_getopt_error(int c, char **argv, const struct option *opts)
{
    /* getopt_long has advanced optind past a long option; a short one is in optopt. */
    const char *arg = optind > 0 ? argv[optind - 1] : "";
    if (c == ':') {
        if (optopt && strncmp(arg, "--", 2) != 0) return cli_error("-%c needs a value", optopt);
        return cli_error("%s needs a value", arg);
    }
    const char *eq = strchr(arg, '=');
    if (optopt && !strncmp(arg, "--", 2) && eq) /* --flag=VALUE for a flag without one */
        return cli_error("%.*s takes no value", (int)(eq - arg), arg);
    if (optopt) return cli_error("unknown option -%c", optopt);
    if (opts && !strncmp(arg, "--", 2)) { /* an abbreviation of more than one option? */
        const char *name = arg + 2;
        const size_t len = eq ? (size_t)(eq - name) : strlen(name);
        char which[200] = "";
        int n = 0;
        for (const struct option *o = opts; o->name; o++)
            if (len && !strncmp(o->name, name, len)) {
                size_t w = strlen(which);
                snprintf(which + w, sizeof which - w, "%s--%s", n++ ? ", " : "", o->name);
            }
        if (n > 1) return cli_error("%.*s is ambiguous (%s)", (int)len + 2, arg, which);
    }
    return cli_error("unknown option %s", arg);
}

void cli_warn_once(const char *key, const char *fmt, ...)
{
    static const char *said[8];
    static int n_said;
    for (int k = 0; k < n_said; k++)
        if (!strcmp(said[k], key)) return;
    if (n_said < 8) said[n_said++] = key;
    va_list ap;
    va_start(ap, fmt);
    verror(fmt, ap);
    va_end(ap);
}

/* 0 and *x when v is a whole finite number; -1 otherwise. */
static int to_double(const char *v, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(v, &end);
    return (*v == '\0' || *end != '\0' || errno == ERANGE || !isfinite(*x)) ? -1 : 0;
}

int cli_number(const char *flag, const char *v, double lo, double hi, double *out)
{
    double x;
    if (to_double(v, &x)) return cli_error("%s: '%s' is not a number", flag, v);
    if (x < lo || x > hi) return cli_error("%s: %s is not in [%g, %g]", flag, v, lo, hi);
    *out = x;
    return 0;
}

int cli_seconds(const char *flag, const char *v, double max, double *out)
{
    double x;
    if (to_double(v, &x)) return cli_error("%s: '%s' is not a number of seconds", flag, v);
    if (!(x > 0.0)) return cli_error("%s: %s s is not a positive duration", flag, v);
    if (x > max) return cli_error("%s: %s s is longer than %g s", flag, v, max);
    *out = x;
    return 0;
}

int cli_seconds0(const char *flag, const char *v, double max, double *out)
{
    double x;
    if (to_double(v, &x)) return cli_error("%s: '%s' is not a number of seconds", flag, v);
    if (x < 0.0) return cli_error("%s: %s s is negative", flag, v);
    if (x > max) return cli_error("%s: %s s is longer than %g s", flag, v, max);
    *out = x;
    return 0;
}

int cli_positive(const char *flag, const char *v, double max, double *out)
{
    double x;
    if (to_double(v, &x)) return cli_error("%s: '%s' is not a number", flag, v);
    if (!(x > 0.0)) return cli_error("%s: %s is not positive", flag, v);
    if (x > max) return cli_error("%s: %s is larger than %g", flag, v, max);
    *out = x;
    return 0;
}

int cli_int(const char *flag, const char *v, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    const long x = strtol(v, &end, 10);
    if (*v == '\0' || *end != '\0' || errno == ERANGE)
        return cli_error("%s: '%s' is not a whole number", flag, v);
    if (x < lo || x > hi) return cli_error("%s: %ld is not in %ld..%ld", flag, x, lo, hi);
    *out = x;
    return 0;
}
