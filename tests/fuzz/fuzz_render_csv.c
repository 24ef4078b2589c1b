/* libFuzzer target: snake-render's log.csv reader (tools/render/runlog.c) on arbitrary bytes,
 * then the queries the figures make of a run it accepted. */
#include <stddef.h>
#include <stdint.h>

#include "runlog.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rl_run r;
    char err[RL_ERR_LEN];
    if (rl_run_parse_csv(&r, "log.csv", (const char *)data, size, NULL, err) == 0) {
        double cx[RL_MAX_LINKS], cy[RL_MAX_LINKS], x, y, a;
        size_t k = rl_run_index_at(&r, 0.5 * (r.t[0] + r.t[r.n - 1]));
        rl_run_link_centres(&r, k, cx, cy);
        rl_run_link_pose(&r, r.n - 1, r.nlinks - 1, &x, &y, &a);
        rl_run_free(&r);
    }
    return 0;
}
