/* libFuzzer target: snake-render's LCM log reader (tools/render/lcmlog.c: the event checks,
 * LCM's eventlog reader, the generated snake.pose_t decoder) on arbitrary bytes.  LCM's
 * reader opens a path, so each input is a memory file reached through /proc/self/fd. */
#define _GNU_SOURCE
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

#include "lcmlog.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int fd = -1;
    static char path[64];
    if (fd < 0) {
        fd = memfd_create("fuzz_lcmlog", 0);
        if (fd < 0)
            abort();
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    }
    if (ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != (ssize_t)size)
        abort();
    rl_run r;
    char err[RL_ERR_LEN];
    if (lcmlog_load(&r, path, NULL, NULL, err) == 0)
        rl_run_free(&r);
    return 0;
}
