/* libFuzzer target: log.bin's reader (tools/common/binlog.c) on arbitrary bytes, as
 * snake-log reads it (the header, then row by row, each number formatted as log.csv's) and
 * as snake-render and snake-plot read it (tools/render/runlog.c, the whole table, then the
 * run's poses).  The reader must refuse with a message or accept, never read past the
 * input, and never allocate more than the input's size and the names block allow. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "binlog.h"
#include "run_fmt.h"
#include "runlog.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* snake-log's path: a stream of `size` bytes */
    FILE *f = fmemopen((void *)(uintptr_t)data, size ? size : 1, "rb");
    if (f) {
        blog_reader r;
        char err[BLOG_ERR_LEN];
        if (blog_open_stream(&r, f, "log.bin", size, err) == 0) {
            double *v = malloc(sizeof *v * (size_t)r.ncols);
            char num[RUN_FMT_G9_MAX];
            size_t chars = 0;
            while (v && blog_read_row(&r, v, err) == 1)
                for (int c = 0; c < r.ncols; c++)
                    chars += (size_t)run_fmt_g9(num, v[c]);
            (void)chars;
            free(v);
        } else if (!memchr(err, 0, sizeof err) || strncmp(err, "log.bin", 7) != 0) {
            abort(); /* every refusal is one message naming the file */
        }
        blog_close(&r);
        fclose(f);
    }
    /* the renderer's path: the whole table, then what the figures ask of it */
    rl_run run;
    char err[RL_ERR_LEN];
    if (rl_run_parse_csv(&run, "log.bin", (const char *)data, size, NULL, err) == 0) {
        double cx[RL_MAX_LINKS], cy[RL_MAX_LINKS];
        rl_run_link_centres(&run, rl_run_index_at(&run, run.t[run.n - 1]), cx, cy);
        rl_run_free(&run);
    }
    return 0;
}
