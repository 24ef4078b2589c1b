/* snake-log: a run's log.bin (docs/logs.md) as the log.csv the same run writes, byte for
 * byte (numbers by run_fmt_g9, printf's "%.9g"), or its header.  Streams: memory stays that
 * of one row whatever the file's size. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "atomic_file.h"
#include "binlog.h"
#include "cli.h"
#include "run_fmt.h"

static void usage(FILE *f)
{
    fputs("Usage: snake-log csv LOG [--out FILE]\n"
          "       snake-log info LOG\n"
          "Reads a run's binary log (log.bin, written by snake-run --log-format binary or the\n"
          "scenario's analysis.log_format; format: docs/logs.md).  LOG may be the run's folder.\n"
          "  csv   prints the log as CSV: the same bytes as the log.csv the run writes with\n"
          "        the csv format\n"
          "  info  prints the format version, the row count, whether the run completed and\n"
          "        each column with its unit\n"
          "\n"
          "Options:\n"
          "  -o, --out FILE       csv: write FILE (whole or not at all) instead of stdout\n" CLI_COMMON_USAGE
          "\n"
          "Examples:\n"
          "  snake-log csv out/nav/log.bin > log.csv\n"
          "  snake-log csv out/nav --out out/nav/log.csv\n"
          "  snake-log info out/nav/log.bin\n"
          "\n"
          "Exit status: 0 done, 1 cannot write, 2 bad arguments or a bad log (one line on\n"
          "stderr naming the file and what is wrong).\n",
          f);
}

/* The CSV text: header, then the rows, each number as "%.9g". */
static int to_csv(blog_reader *r, FILE *out, char err[BLOG_ERR_LEN])
{
    for (int c = 0; c < r->ncols; c++) {
        if (c) fputc(',', out);
        fputs(r->names[c], out);
    }
    fputc('\n', out);
    double *v = malloc(sizeof *v * (size_t)r->ncols * 256);
    char *line = malloc((size_t)r->ncols * (RUN_FMT_G9_MAX + 1) + 2);
    if (!v || !line) {
        free(v);
        free(line);
        snprintf(err, BLOG_ERR_LEN, "%s: out of memory", r->path);
        return -1;
    }
    long n;
    while ((n = blog_read_rows(r, v, 256, err)) > 0) {
        for (long k = 0; k < n; k++) {
            const double *row = v + k * r->ncols;
            size_t len = 0;
            for (int c = 0; c < r->ncols; c++) {
                if (c) line[len++] = ',';
                len += (size_t)run_fmt_g9(line + len, row[c]);
            }
            line[len++] = '\n';
            fwrite(line, 1, len, out);
        }
    }
    free(v);
    free(line);
    return n < 0 ? -1 : 0;
}

static void info(const blog_reader *r)
{
    printf("%s: binary log version %u, %llu rows of %d columns, %s\n", r->path, r->version,
           (unsigned long long)r->nrows, r->ncols,
           r->flags & BLOG_FLAG_COMPLETE ? "run completed" : "run interrupted (the rows are what ran)");
    for (int c = 0; c < r->ncols; c++)
        printf("%s\t%s\n", r->names[c], r->units[c][0] ? r->units[c] : "-");
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {
        {"out", required_argument, NULL, 'o'},
        CLI_COMMON_OPTIONS,
        {NULL, 0, NULL, 0},
    };
    const char *out = NULL;
    int quiet = 0, c;
    cli_init("snake-log");
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:" CLI_SHORT, opts, NULL)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 'q': quiet = 1; break;
        case 'h': usage(stdout); return 0;
        case CLI_OPT_VERSION: return cli_print_version();
        default: return cli_getopt_error(c, argv, opts);
        }
    }
    (void)quiet;
    if (optind >= argc) return cli_error("no command given (csv or info)");
    const char *cmd = argv[optind];
    int is_csv = strcmp(cmd, "csv") == 0, is_info = strcmp(cmd, "info") == 0;
    if (!is_csv && !is_info) return cli_error("unknown command '%s' (csv or info)", cmd);
    if (optind + 1 >= argc) return cli_error("%s: no LOG given", cmd);
    if (optind + 2 < argc) return cli_error("%s: one LOG only (extra: %s)", cmd, argv[optind + 2]);
    if (out && !is_csv) return cli_error("--out goes with csv");
    const char *path = argv[optind + 1];
    char pbuf[4200];
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) { /* a run's folder stands for its log.bin */
        snprintf(pbuf, sizeof pbuf, "%s/log.bin", path);
        path = pbuf;
    }
    blog_reader r;
    char err[BLOG_ERR_LEN];
    if (blog_open(&r, path, err)) {
        fprintf(stderr, "snake-log: %s\n", err);
        return 2;
    }
    if (is_info) {
        info(&r);
        blog_close(&r);
        return fflush(stdout) ? 1 : 0;
    }
    atomic_file af = {0};
    FILE *f = stdout;
    if (out) {
        char e[4400];
        if (atomic_file_open(&af, out, e, sizeof e)) {
            fprintf(stderr, "snake-log: %s\n", e);
            blog_close(&r);
            return 1;
        }
        f = af.f;
    }
    static char obuf[1 << 20];
    setvbuf(f, obuf, _IOFBF, sizeof obuf);
    int rc = to_csv(&r, f, err);
    blog_close(&r);
    if (rc) {
        fprintf(stderr, "snake-log: %s\n", err);
        atomic_file_abort(&af);
        return 2;
    }
    if (out) {
        char e[4400];
        if (atomic_file_commit(&af, e, sizeof e)) {
            fprintf(stderr, "snake-log: %s\n", e);
            return 1;
        }
    } else if (fflush(stdout) || ferror(stdout)) {
        fprintf(stderr, "snake-log: cannot write the CSV: %s\n", strerror(errno));
        return 1;
    }
    return 0;
}
