/* libFuzzer target: the summary.json / nav.json reader of the figures (tools/render/runlog.c)
 * on arbitrary bytes, then the map history queries of a summary it accepted. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "runlog.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rl_run r;
    memset(&r, 0, sizeof r);
    char err[RL_ERR_LEN];
    if (rl_run_parse_summary(&r, "summary.json", (const char *)data, size, err) == 0) {
        rl_map m;
        static const double times[] = {-INFINITY, 0, 0.5, 1e3, INFINITY};
        for (int i = 0; i < 5; i++)
            rl_run_map_at(&r, times[i], &m);
    }
    rl_run_free(&r);
    return 0;
}
