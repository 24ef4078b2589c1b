/* snake-plot: time-series figures of a run (log.csv) as PNG, drawn by gnuplot's pngcairo
 * terminal: heading and its command, speed and its command, joint angles against their
 * references, joint torques (the paper's Figs. 6, 8, 10, 12 and 14).  Angles in degrees. */
#include <errno.h>
#include <getopt.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "dirs.h"
#include "run_fmt.h"
#include "runlog.h"

#define EXIT_USAGE 2
#define MAX_JOINTS 64

static void usage(FILE *f)
{
    fprintf(f,
            "Usage: snake-plot LOG --out DIR [options]\n"
            "Plots a run's log.csv or log.bin (LOG may be the run's folder) with gnuplot\n"
            "(pngcairo) into DIR:\n"
            "  heading.png   heading estimate and its command, deg\n"
            "  velocity.png  forward speed estimate and its command, m/s\n"
            "  joints.png    joint angles and their references (eq. 7), deg, one panel a joint\n"
            "  torques.png   joint torques, N m\n"
            "  navigation.png  speed and heading in two panels (runs with navigation)\n"
            "\n"
            "Options:\n"
            "  -o, --out DIR      output folder (created when missing)\n"
            "  -s, --size WxH     size of each plot (default 960x360; joints.png is taller)\n"
            "      --from T       start time, s\n"
            "      --to T         end time, s\n"
            "      --title TEXT   title over each plot (default: the scenario's name)\n"
            "  -q, --quiet        print nothing but errors\n"
            "  -h, --help         this help\n"
            "      --version      print the program's name and version\n"
            "\n"
            "Examples:\n"
            "  snake-plot out/paper_heading_45/log.csv --out out/paper_heading_45\n"
            "  snake-plot run/log.csv --out plots --from 10 --to 20 --size 1200x400\n"
            "\n"
            "Exit status: 0 done, 1 gnuplot or a write failed, 2 bad arguments or input.\n");
}

static int bad_usage(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int bad_usage(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int rc = cli_verror(fmt, ap);
    va_end(ap);
    return rc;
}

/* A string for a gnuplot single-quoted literal (quotes doubled). */
static void gp_quote(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'')
            fputc('\'', f);
        fputc(*s, f);
    }
    fputc('\'', f);
}

typedef struct {
    const char *name;
    char tmp[1200], fin[1200];
    int drawn; /* 1: in the script; 0: nothing to draw (the reason was printed) */
} output;

/* One curve: a log column, its legend title, gnuplot style, and whether it is in radians
 * (drawn in degrees). */
typedef struct {
    const char *col, *title, *style;
    int deg;
} series;

typedef struct {
    const rl_table *tb;
    FILE *g;
    size_t every;   /* gnuplot's "every": the rows plotted */
    double t0, t1;  /* time range, s */
    int ct;         /* gnuplot column of t (1-based) */
    int quiet;
} plotctx;

/* Columns of the controller's telemetry: NaN in a real-time run without snake-ctrl --telemetry. */
static int is_telemetry(const char *c)
{
    return !strcmp(c, "heading") || !strcmp(c, "heading_cmd") || !strcmp(c, "vt") || !strcmp(c, "vt_cmd") ||
           !strncmp(c, "phi_ref", 7) || !strcmp(c, "gamma_c") || !strcmp(c, "omega_c");
}

/* Whether a series has a finite value among the rows gnuplot plots in the time range; when
 * not and file is given (and not quiet), says so in one line. */
static int usable(const plotctx *P, const char *file, const series *s)
{
    int c = rl_col(P->tb, s->col), ct = P->ct - 1;
    const char *why = NULL;
    char buf[200];
    if (c < 0) {
        snprintf(buf, sizeof buf, "no column '%s' in the log", s->col);
        why = buf;
    } else {
        size_t nc = (size_t)P->tb->ncols;
        for (size_t k = 0; k < P->tb->nrows; k += P->every) {
            double t = P->tb->v[k * nc + (size_t)ct], v = P->tb->v[k * nc + (size_t)c];
            if (t >= P->t0 && t <= P->t1 && isfinite(v))
                return 1;
        }
        snprintf(buf, sizeof buf, "column '%s' has no finite value in [%g, %g] s%s", s->col, P->t0, P->t1,
                 is_telemetry(s->col) ? " (controller telemetry: a real-time run logs it with snake-ctrl --telemetry)"
                                      : "");
        why = buf;
    }
    if (file && !P->quiet)
        fprintf(stderr, "snake-plot: %s: skipped '%s': %s\n", file, s->title, why);
    return 0;
}

/* How many of n series have data (reporting the others for file when report); a plot with
 * none is not drawn, and says so. */
static int usable_count(const plotctx *P, const char *file, const series *s, int n, int report)
{
    int k = 0;
    for (int i = 0; i < n; i++)
        k += usable(P, report ? file : NULL, &s[i]);
    if (k == 0 && report && file && !P->quiet && n > 1 && strcmp(file, "joints.png"))
        fprintf(stderr, "snake-plot: %s: not drawn: none of its %d series has data\n", file, n);
    return k;
}

/* "plot ..." of the series that have data. */
static void plot_series(const plotctx *P, const series *s, int n)
{
    int first = 1;
    for (int i = 0; i < n; i++) {
        if (!usable(P, NULL, &s[i]))
            continue;
        int c = rl_col(P->tb, s[i].col) + 1;
        fprintf(P->g, "%s f skip 1 every %zu using %d:", first ? "plot" : ", \\\n    ", P->every, P->ct);
        if (s[i].deg)
            fprintf(P->g, "($%d*d)", c);
        else
            fprintf(P->g, "%d", c);
        fprintf(P->g, " with lines %s title ", s[i].style);
        gp_quote(P->g, s[i].title);
        first = 0;
    }
    fprintf(P->g, "\n");
}

/* A panel of a multiplot with a note instead of curves. */
static void empty_panel(FILE *g, const char *note)
{
    fprintf(g, "set label 1 '%s' at graph 0.5,0.5 center\nset yrange [-1:1]\n", note);
    fprintf(g, "plot 0 with lines lt nodraw notitle\nunset label 1\nset autoscale y\n");
}

/* The table as log.csv's text: its header, then each number as "%.9g" (run_fmt_g9). */
static int write_csv(const rl_table *t, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    for (int c = 0; c < t->ncols; c++)
        fprintf(f, "%s%s", c ? "," : "", t->names[c]);
    fputc('\n', f);
    char num[RUN_FMT_G9_MAX];
    for (size_t k = 0; k < t->nrows; k++) {
        for (int c = 0; c < t->ncols; c++) {
            if (c)
                fputc(',', f);
            fwrite(num, 1, (size_t)run_fmt_g9(num, t->v[k * (size_t)t->ncols + (size_t)c]), f);
        }
        fputc('\n', f);
    }
    int bad = ferror(f);
    return fclose(f) || bad ? -1 : 0;
}

int main(int argc, char **argv)
{
    const char *out = NULL, *title = NULL;
    int w = 960, h = 360, quiet = 0;
    double from = NAN, to = NAN;
    static const struct option lo[] = {{"out", required_argument, 0, 'o'},   {"size", required_argument, 0, 's'},
                                       {"from", required_argument, 0, 'F'},  {"to", required_argument, 0, 'T'},
                                       {"title", required_argument, 0, 'i'}, CLI_COMMON_OPTIONS,
                                       {0, 0, 0, 0}};
    int c;
    cli_init("snake-plot");
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:s:" CLI_SHORT, lo, NULL)) != -1) {
        char *end;
        switch (c) {
        case 'o': out = optarg; break;
        case 's': {
            long a = strtol(optarg, &end, 10), b = 0;
            if (*end == 'x')
                b = strtol(end + 1, &end, 10);
            if (*end || a < 200 || b < 150 || a > 8000 || b > 8000)
                return bad_usage("--size: expected WxH (200..8000 x 150..8000), got '%s'", optarg);
            w = (int)a, h = (int)b;
            break;
        }
        case 'F':
            from = strtod(optarg, &end);
            if (end == optarg || *end || !isfinite(from))
                return bad_usage("--from: expected a time in s, got '%s'", optarg);
            break;
        case 'T':
            to = strtod(optarg, &end);
            if (end == optarg || *end || !isfinite(to))
                return bad_usage("--to: expected a time in s, got '%s'", optarg);
            break;
        case 'i': title = optarg; break;
        case 'q': quiet = 1; break;
        case 'h': usage(stdout); return 0;
        case CLI_OPT_VERSION: return cli_print_version();
        default: return cli_getopt_error(c, argv, lo);
        }
    }
    if (optind != argc - 1)
        return bad_usage("%s", "expected exactly one LOG argument");
    if (!out)
        return bad_usage("%s", "--out DIR is required");
    if (strlen(out) > 1000)
        return bad_usage("%s", "--out: path longer than 1000 characters");
    const char *log = argv[optind];
    /* A run's folder stands for its log.csv, or its log.bin when it has no log.csv. */
    char logbuf[1100];
    if (strlen(log) < 1000 && rl_log_in_dir(log, logbuf, sizeof logbuf))
        log = logbuf;
    if (strchr(log, '\n') || strchr(out, '\n'))
        return bad_usage("%s", "paths with newlines are not supported");

    /* Reading the whole log checks it (file:line errors) and finds the columns by name. */
    rl_table tb;
    char err[RL_ERR_LEN];
    if (rl_table_read(&tb, log, err)) {
        fprintf(stderr, "snake-plot: %s\n", err);
        return EXIT_USAGE;
    }
    if (tb.nrows == 0) {
        char wb[RL_WHERE_LEN];
        fprintf(stderr, "snake-plot: %s: no data rows\n", rl_where(&tb, 0, wb));
        rl_table_free(&tb);
        return EXIT_USAGE;
    }
    int ct0 = rl_col(&tb, "t");
    if (ct0 < 0) {
        char wb[RL_WHERE_LEN];
        fprintf(stderr, "snake-plot: %s: no column 't'\n", rl_where(&tb, -1, wb));
        rl_table_free(&tb);
        return EXIT_USAGE;
    }
    for (size_t k = 0; k < tb.nrows; k++)
        if (!isfinite(tb.v[k * (size_t)tb.ncols + (size_t)ct0])) {
            char wb[RL_WHERE_LEN];
            fprintf(stderr, "snake-plot: %s: column 't': not finite\n", rl_where(&tb, (long)k, wb));
            rl_table_free(&tb);
            return EXIT_USAGE;
        }
    double t0 = isnan(from) ? tb.v[ct0] : from;
    double t1 = isnan(to) ? tb.v[(tb.nrows - 1) * (size_t)tb.ncols + (size_t)ct0] : to;
    if (!(t1 > t0)) {
        fprintf(stderr, "snake-plot: time range [%g, %g] s is empty\n", t0, t1);
        rl_table_free(&tb);
        return EXIT_USAGE;
    }
    /* Enough points for smooth curves (the gait's period is about 1 s) without slowing gnuplot. */
    size_t every = tb.nrows / 8000 + 1;
    /* Joints: as many as the log has angle, reference or torque columns for, from 1 on. */
    int J = 0;
    for (; J < MAX_JOINTS; J++) {
        char a[32], b[32], d[32];
        snprintf(a, sizeof a, "phi%d", J + 1);
        snprintf(b, sizeof b, "phi_ref%d", J + 1);
        snprintf(d, sizeof d, "tau%d", J + 1);
        if (rl_col(&tb, a) < 0 && rl_col(&tb, b) < 0 && rl_col(&tb, d) < 0)
            break;
    }
    int nav = rl_col(&tb, "target_x") >= 0;

    char deftitle[300] = "";
    if (!title) {
        /* The scenario's name from summary.json beside the log; without one, no title. */
        char sum[1200];
        const char *slash = strrchr(log, '/');
        snprintf(sum, sizeof sum, "%.*ssummary.json", slash ? (int)(slash - log + 1) : 0, log);
        json_t *root = json_load_file(sum, 0, NULL);
        const char *sc = json_string_value(json_object_get(root, "scenario"));
        if (sc) {
            const char *base = strrchr(sc, '/');
            snprintf(deftitle, sizeof deftitle, "%s", base ? base + 1 : sc);
            char *dot = strstr(deftitle, ".json");
            if (dot)
                *dot = 0;
        }
        json_decref(root);
        title = deftitle;
    }

    if (dirs_make(out)) {
        fprintf(stderr, "snake-plot: cannot create folder %s: %s\n", out, strerror(errno));
        rl_table_free(&tb);
        return 1;
    }
    static const char *const names[5] = {"heading", "velocity", "joints", "torques", "navigation"};
    output outs[5];
    for (int i = 0; i < 5; i++) {
        outs[i].name = names[i];
        outs[i].drawn = 0;
        snprintf(outs[i].tmp, sizeof outs[i].tmp, "%s/.%s.png.tmp", out, outs[i].name);
        snprintf(outs[i].fin, sizeof outs[i].fin, "%s/%s.png", out, outs[i].name);
    }
    /* gnuplot reads CSV: a log.bin is given to it as the log.csv of the same run (the same
     * bytes, snake-log csv), a temporary file in DIR. */
    char csvtmp[1200] = "";
    const char *data = log;
    if (tb.binary) {
        snprintf(csvtmp, sizeof csvtmp, "%s/.log.csv.tmp", out);
        if (write_csv(&tb, csvtmp)) {
            fprintf(stderr, "snake-plot: %s: %s\n", csvtmp, strerror(errno));
            unlink(csvtmp);
            rl_table_free(&tb);
            return 1;
        }
        data = csvtmp;
    }
    char script[1200];
    snprintf(script, sizeof script, "%s/.plot.gp.tmp", out);
    FILE *g = fopen(script, "w");
    if (!g) {
        fprintf(stderr, "snake-plot: %s: %s\n", script, strerror(errno));
        if (csvtmp[0]) unlink(csvtmp);
        rl_table_free(&tb);
        return 1;
    }
    plotctx P = {&tb, g, every, t0, t1, ct0 + 1, quiet};
    fprintf(g, "set datafile separator ','\nset encoding utf8\nset grid\nset key inside top right box opaque\n");
    fprintf(g, "set xrange [%.9g:%.9g]\nset xlabel 't [s]'\nd = 180/pi\nf = ", t0, t1);
    gp_quote(g, data);
    fprintf(g, "\nset title ");
    gp_quote(g, title);
    fprintf(g, " noenhanced\n");
    const char *style_a = "lw 2 lc rgb '#1E50DC'", *style_c = "lw 2 dt 2 lc rgb '#DC0000'";
    const series heading[2] = {{"heading", "heading", style_a, 1}, {"heading_cmd", "command", style_c, 1}};
    const series speed[2] = {{"vt", "speed", style_a, 0}, {"vt_cmd", "command", style_c, 0}};
    /* heading (Figs. 6, 8) */
    if (usable_count(&P, "heading.png", heading, 2, 1)) {
        fprintf(g, "set terminal pngcairo size %d,%d font 'sans,10'\nset output ", w, h);
        gp_quote(g, outs[0].tmp);
        fprintf(g, "\nset ylabel 'heading [deg]'\n");
        plot_series(&P, heading, 2);
        outs[0].drawn = 1;
    }
    /* velocity (Fig. 10) */
    if (usable_count(&P, "velocity.png", speed, 2, 1)) {
        fprintf(g, "set terminal pngcairo size %d,%d font 'sans,10'\nset output ", w, h);
        gp_quote(g, outs[1].tmp);
        fprintf(g, "\nset ylabel 'forward speed [m/s]'\n");
        plot_series(&P, speed, 2);
        outs[1].drawn = 1;
    }
    /* joints: one panel a joint, measured against reference; the legend right of the
     * panels, where it covers no curve */
    char (*jnames)[2][32] = calloc((size_t)(J ? J : 1), sizeof *jnames);
    char (*jtitles)[32] = calloc((size_t)(J ? J : 1), sizeof *jtitles);
    int jdata = 0;
    for (int j = 0; j < J; j++) {
        snprintf(jnames[j][0], sizeof jnames[j][0], "phi%d", j + 1);
        snprintf(jnames[j][1], sizeof jnames[j][1], "phi_ref%d", j + 1);
        snprintf(jtitles[j], sizeof jtitles[j], "joint %d", j + 1);
        const series js[2] = {{jnames[j][0], jtitles[j], style_a, 1},
                              {jnames[j][1], "reference", "lw 1.2 lc rgb '#DC0000'", 1}};
        jdata += usable_count(&P, "joints.png", js, 2, 1);
    }
    if (jdata) {
        fprintf(g, "set terminal pngcairo size %d,%d font 'sans,10'\nset output ", w, 60 + 170 * J);
        gp_quote(g, outs[2].tmp);
        fprintf(g, "\nset key outside right top vertical box\nset multiplot layout %d,1 title ", J);
        gp_quote(g, title);
        fprintf(g, " noenhanced\nunset title\n");
        for (int j = 0; j < J; j++) {
            const series js[2] = {{jnames[j][0], jtitles[j], style_a, 1},
                                  {jnames[j][1], "reference", "lw 1.2 lc rgb '#DC0000'", 1}};
            fprintf(g, "set ylabel 'phi_%d [deg]'\n", j + 1);
            fprintf(g, "%s\n", j + 1 < J ? "unset xlabel" : "set xlabel 't [s]'");
            if (usable_count(&P, NULL, js, 2, 0))
                plot_series(&P, js, 2);
            else
                empty_panel(g, "no data for this joint");
        }
        fprintf(g, "unset multiplot\nset key inside top right box opaque\nset xlabel 't [s]'\nset title ");
        gp_quote(g, title);
        fprintf(g, " noenhanced\n");
        outs[2].drawn = 1;
    } else if (!quiet) {
        fprintf(stderr, "snake-plot: joints.png: not drawn: %s\n",
                J ? "no joint angle or reference has data" : "no phiN or phi_refN columns");
    }
    /* torques */
    char (*tnames)[2][32] = calloc((size_t)(J ? J : 1), sizeof *tnames);
    series *ts = calloc((size_t)(J ? J : 1), sizeof *ts);
    for (int j = 0; j < J; j++) {
        snprintf(tnames[j][0], sizeof tnames[j][0], "tau%d", j + 1);
        snprintf(tnames[j][1], sizeof tnames[j][1], "tau_%d", j + 1);
        ts[j] = (series){tnames[j][0], tnames[j][1], "lw 1.5", 0};
    }
    if (J && usable_count(&P, "torques.png", ts, J, 1)) {
        fprintf(g, "set terminal pngcairo size %d,%d font 'sans,10'\nset output ", w, h);
        gp_quote(g, outs[3].tmp);
        fprintf(g, "\nset ylabel 'joint torque [N m]'\nset key outside right top box\n");
        plot_series(&P, ts, J);
        fprintf(g, "set key inside top right box opaque\n");
        outs[3].drawn = 1;
    } else if (!J && !quiet) {
        fprintf(stderr, "snake-plot: torques.png: not drawn: no tauN columns\n");
    }
    /* navigation runs: speed and heading in two panels (Figs. 12, 14) */
    if (nav && (usable_count(&P, NULL, speed, 2, 0) || usable_count(&P, NULL, heading, 2, 0))) {
        fprintf(g, "set terminal pngcairo size %d,%d font 'sans,10'\nset output ", w, 2 * h);
        gp_quote(g, outs[4].tmp);
        fprintf(g, "\nset multiplot layout 2,1 title ");
        gp_quote(g, title);
        fprintf(g, " noenhanced\nunset title\nunset xlabel\nset ylabel 'forward speed [m/s]'\n");
        if (usable_count(&P, NULL, speed, 2, 0))
            plot_series(&P, speed, 2);
        else
            empty_panel(g, "no speed data");
        fprintf(g, "set xlabel 't [s]'\nset ylabel 'heading [deg]'\n");
        if (usable_count(&P, NULL, heading, 2, 0))
            plot_series(&P, heading, 2);
        else
            empty_panel(g, "no heading data");
        fprintf(g, "unset multiplot\n");
        outs[4].drawn = 1;
    } else if (nav && !quiet) {
        fprintf(stderr, "snake-plot: navigation.png: not drawn: neither speed nor heading has data\n");
    }
    free(jnames);
    free(jtitles);
    free(tnames);
    free(ts);
    rl_table_free(&tb);
    int nout = 5, ndrawn = 0;
    for (int i = 0; i < nout; i++)
        ndrawn += outs[i].drawn;
    if (ndrawn == 0) {
        fclose(g);
        unlink(script);
        if (csvtmp[0]) unlink(csvtmp);
        fprintf(stderr, "snake-plot: %s: nothing to plot (no series has a finite value)\n", log);
        return EXIT_USAGE;
    }
    fprintf(g, "set output\n");
    if (fclose(g) != 0) {
        fprintf(stderr, "snake-plot: %s: %s\n", script, strerror(errno));
        unlink(script);
        if (csvtmp[0]) unlink(csvtmp);
        return 1;
    }

    pid_t pid = fork();
    if (pid == 0) {
        execlp("gnuplot", "gnuplot", script, (char *)NULL);
        fprintf(stderr, "snake-plot: cannot run gnuplot: %s (install gnuplot-nox)\n", strerror(errno));
        _exit(127);
    }
    int st = -1, ok = 0;
    if (pid > 0)
        while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
            ;
    ok = pid > 0 && WIFEXITED(st) && WEXITSTATUS(st) == 0;
    for (int i = 0; ok && i < nout; i++) {
        struct stat sb;
        if (outs[i].drawn && (stat(outs[i].tmp, &sb) != 0 || sb.st_size == 0))
            ok = 0;
    }
    unlink(script);
        if (csvtmp[0]) unlink(csvtmp);
    if (!ok) {
        for (int i = 0; i < nout; i++)
            unlink(outs[i].tmp);
        fprintf(stderr, "snake-plot: gnuplot failed; no plots written\n");
        return 1;
    }
    for (int i = 0; i < nout; i++) {
        if (!outs[i].drawn) {
            unlink(outs[i].fin); /* an earlier run's plot would pass for this log's */
            continue;
        }
        if (rename(outs[i].tmp, outs[i].fin) != 0) {
            fprintf(stderr, "snake-plot: rename %s: %s\n", outs[i].tmp, strerror(errno));
            for (int k = i; k < nout; k++)
                unlink(outs[k].tmp);
            return 1;
        }
        if (!quiet)
            printf("%s\n", outs[i].fin);
    }
    return 0;
}
