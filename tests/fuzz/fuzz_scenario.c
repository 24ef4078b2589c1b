/* libFuzzer target: the scenario loader (tools/common/scenario.c, scn_load_string) on
 * arbitrary JSON text, then what the programs ask of a scenario it accepted (the
 * settings as JSON, the command schedule).  No crash, leak or undefined behaviour; an
 * accepted scenario has finite timing and a command at every time. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define CHECK(c) do { if (!(c)) abort(); } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = 0;
    scn_scenario s;
    char err[1024];
    if (scn_load_string(&s, text, "fuzz.json", NULL, 0, err, sizeof err) == 0) {
        CHECK(isfinite(s.timing.control_period) && s.timing.control_period > 0.0);
        CHECK(isfinite(s.timing.duration));
        double h, v;
        scn_command_at(&s, 0.5 * s.timing.duration, &h, &v);
        json_t *j = scn_settings_json(&s);
        json_decref(j);
        scn_free(&s);
    } else {
        CHECK(err[0] != 0 && strchr(err, '\n') == NULL);
    }
    free(text);
    return 0;
}
