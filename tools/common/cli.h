/* cli.h: the one command-line style of the programs (docs/design.md, "Command lines").
 *
 * Every program: getopt_long with CLI_COMMON_OPTIONS in its table and CLI_SHORT ("hq")
 * in its short options, "-o/--out" for its output, "-q/--quiet", "-h/--help" (usage on
 * stdout, exit 0), "--version" ("<prog> <version>", exit 0).  An argument error is one
 * line "<prog>: <what, naming the flag and the value>" and "Try '<prog> --help'." on
 * stderr, exit CLI_EXIT_USAGE.  The number parsers print that error themselves and
 * return CLI_EXIT_USAGE; they return 0 and set *out on success.
 */
#ifndef SNAKE_TOOLS_CLI_H
#define SNAKE_TOOLS_CLI_H

#include <getopt.h>
#include <stdarg.h>
#include <stdio.h>

#define CLI_EXIT_USAGE 2
#define CLI_OPT_VERSION 0x5601 /* getopt_long value of --version (no short form) */
#define CLI_SHORT "hq"         /* short forms of --help and --quiet */
#define CLI_COMMON_OPTIONS                                                                   \
    { "help", no_argument, NULL, 'h' }, { "quiet", no_argument, NULL, 'q' },               \
    { "version", no_argument, NULL, CLI_OPT_VERSION }
/* The common options' lines for a usage text. */
#define CLI_COMMON_USAGE                                                                     \
    "  -q, --quiet          print nothing on success\n"                                      \
    "  -h, --help           this text\n"                                                    \
    "      --version        print the program's name and version\n"

/* Names the program in every message (call first in main). */
void cli_init(const char *prog);
const char *cli_prog(void);
/* The project's version (mk/rules.mk VERSION). */
const char *cli_version(void);
/* Prints "<prog> <version>" on stdout; returns 0. */
int cli_print_version(void);

/* Prints "<prog>: <message>" and "Try '<prog> --help'." on stderr; returns CLI_EXIT_USAGE. */
int cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
int cli_verror(const char *fmt, va_list ap) __attribute__((format(printf, 1, 0)));
/* The error for getopt_long's ':' (missing value) or '?' (unknown or ambiguous option, a
 * value given to a flag); call it from the switch's default with the returned character
 * and the option table (NULL: no check for ambiguity).  Needs opterr = 0 and an optstring
 * starting with ':'. */
int cli_getopt_error(int c, char **argv, const struct option *opts);
/* A warning "<prog>: <message>" on stderr, at most once per key (e.g. a deprecated flag). */
void cli_warn_once(const char *key, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* A finite number in [lo, hi]. */
int cli_number(const char *flag, const char *v, double lo, double hi, double *out);
/* A positive number of seconds, at most max: "--duration: 0 s is not a positive duration". */
int cli_seconds(const char *flag, const char *v, double max, double *out);
/* A number of seconds in [0, max] (0 has a meaning, e.g. "off"). */
int cli_seconds0(const char *flag, const char *v, double max, double *out);
/* A positive finite number, at most max. */
int cli_positive(const char *flag, const char *v, double max, double *out);
/* A whole number in [lo, hi]. */
int cli_int(const char *flag, const char *v, long lo, long hi, long *out);

#endif
