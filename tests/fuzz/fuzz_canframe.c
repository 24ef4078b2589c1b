/* libFuzzer target: snake-canframe's candump parser (tools/busload/snake_canframe.c:
 * parse_frame, decode_one; the program's source is included so that its static parser is
 * the one tested) on arbitrary lines.  What must hold: no crash; a line it accepts is
 * "ID#HEX" (1..3 hex digits, at most 0x7FF, whole bytes, at most 8, nothing after), and
 * printing the frame back in that form and parsing it again gives the same frame. */
#define main snake_canframe_main
#include "../../tools/busload/snake_canframe.c"
#undef main

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define CHECK(c) do { if (!(c)) abort(); } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int quiet;
    if (!quiet) {
        quiet = 1;
        if (!freopen("/dev/null", "w", stdout)) abort(); /* decode_one prints each frame */
    }
    if (size > 4096) return 0;
    char line[4100];
    memcpy(line, data, size);
    line[size] = 0;
    sw_frame f;
    if (parse_frame(line, &f) == 0) {
        CHECK(f.id <= 0x7FF && f.dlc <= 8);
        char again[32];
        int n = snprintf(again, sizeof again, "%03X#", f.id);
        for (int i = 0; i < f.dlc; i++) n += snprintf(again + n, sizeof again - (size_t)n, "%02X", f.data[i]);
        sw_frame g;
        CHECK(parse_frame(again, &g) == 0 && g.id == f.id && g.dlc == f.dlc &&
              memcmp(g.data, f.data, f.dlc) == 0);
        static sw_rx rx;
        static int init;
        if (!init) { sw_rx_init(&rx); init = 1; }
        unsigned long counts[SW_NUM_RESULTS] = { 0 };
        CHECK(decode_one(&rx, 5, line, counts) == 0);
    }
    return 0;
}
