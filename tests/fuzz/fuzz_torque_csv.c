/* libFuzzer target: snake-sim's torque CSV reader (tools/sim/sim_openloop.c: read_torques,
 * over tools/common/csv.c; the program's source is included so that its static reader is
 * the one tested) on arbitrary bytes, for a robot of 6 links.  What must hold: no crash,
 * leak or undefined behaviour; a file it accepts has rows with t >= 0 strictly
 * increasing and finite torques; one it refuses leaves nothing allocated.  The reader
 * opens a path: each input is a memory file reached through /proc/self/fd. */
#define _GNU_SOURCE
#include <stdint.h>
#include <sys/mman.h>
#include <unistd.h>

#include "../../tools/sim/sim_openloop.c"

/* snake-sim's mode list (sim_modes.c), with the one mode linked here */
const sim_mode *const sim_modes[] = { &sim_mode_open_loop, NULL };

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define CHECK(c) do { if (!(c)) abort(); } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int fd = -1;
    static char path[64];
    if (fd < 0) {
        fd = memfd_create("fuzz_torque_csv", 0);
        /* the reader's one message per refusal goes nowhere: the stdio stream is replaced,
         * not reopened, so that libFuzzer (which kept the old one) still reports */
        FILE *null = fopen("/dev/null", "w");
        if (fd < 0 || !null) abort();
        stderr = null;
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    }
    if (ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != (ssize_t)size) abort();
    torque_table tt;
    if (read_torques(path, 6, &tt) == 0) {
        CHECK(tt.rows > 0 && tt.ntau == 5);
        for (long i = 0; i < tt.rows; i++) {
            CHECK(isfinite(tt.t[i]) && tt.t[i] >= 0.0 && (i == 0 || tt.t[i] > tt.t[i - 1]));
            for (int k = 0; k < tt.ntau; k++) CHECK(isfinite(tt.tau[i * tt.ntau + k]));
        }
        free(tt.t);
        free(tt.tau);
    } else {
        CHECK(tt.t == NULL && tt.tau == NULL && tt.rows == 0);
    }
    return 0;
}
