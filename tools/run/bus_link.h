/* bus_link.h: snake-run's plant <-> controller link over the in-memory CAN bus (seam 1
 * of loop.c).  The plant's joint nodes and sensors (plant/nodes) pack their
 * readings and the schedule's commands into the protocol's frames, the frames cross an
 * in-memory bus to the controller's port (firmware_ctrl/host/sc_host, the code that
 * snake-ctrl runs), and the torque and status frames come back the same way: the same
 * encoded frames as the multi-process runs, so the logs are the same bytes.
 * Without faults, on the classic layout, the link carries the values those frames would
 * deliver (the wire's scaled counts, sw_value_*) instead of the frames, unless the
 * scenario's bus section says "carry": "frames": the same outputs (every shipped
 * scenario: tests/bus/test_values_link.sh), without the per-frame codec work. */
#ifndef SNAKE_RUN_BUS_LINK_H
#define SNAKE_RUN_BUS_LINK_H

#include "loop.h"
#include "scenario.h"
#include "snakewire/sw_wire.h"

typedef struct sb_bus sb_bus; /* snakebus/sb_bus.h */

/* The bus section's frame layout and the bit rates the budget is computed for.
 *   layout        "classic" (default) or "fd" (the CAN FD layout, docs/wire.md)
 *   bitrate       bit/s, classic or FD arbitration rate (default 1e6; 1e4 .. 1e6)
 *   data_bitrate  bit/s, FD data phase (default 5e6; 1e5 .. 1.6e7; "fd" only)
 * and "carry": "values" (default: the frames' values without faults on the classic
 * layout, the frames otherwise) or "frames" (always the encoded frames). */
typedef struct {
    int fd;
    double bitrate, data_bitrate;
} run_bus_cfg;
/* The scenario section "bus" (docs/scenario.md): {"faults": SPEC} injects SPEC into the
 * frames every sender sends, {"faults": {"plant": SPEC, "controller": SPEC}} per side
 * (sb_fault's spec, checked at load); "layout", "bitrate", "data_bitrate" choose the
 * frame layout and the bit rates (run_bus_cfg below).  snake-run, snake-sim and
 * snake-ctrl list it. */
extern const scn_section run_bus_section;
/* The settings of s (the defaults when it has no bus section). */
run_bus_cfg run_bus_settings(const scn_scenario *s);
/* b with the scenario's layout: b itself (classic), or sb_fd_layout(b) (fd; NULL with a
 * message, b closed, when b cannot carry CAN FD). */
sb_bus *run_bus_apply_layout(const scn_scenario *s, sb_bus *b, char *err, size_t errlen);
/* The fault spec of one side (ctrl_side 0: the plant's frames, 1: the controller's), or
 * NULL.  run_bus_set_faults replaces both (a command-line --faults wins over the file;
 * NULL: none), adding the section when the file had none: 0, or -1 with a message (a
 * bad spec: "--faults: ..."). */
const char *run_bus_faults(const scn_scenario *s, int ctrl_side);
int run_bus_set_faults(scn_scenario *s, const char *plant, const char *ctrl, char *err, size_t errlen);

/* Fills *link with the in-memory bus link for scenario s.  0, or -1 with a message.
 * With faults in the scenario (run_bus_faults) each end's frames go through sb_fault on
 * the simulation's clock and the link works as a real-time bus does: a lost SYNC or
 * torque is a period without news (the controller runs on its own clock, the joints hold
 * their last command until their watchdog), a stalled or killed controller reads
 * nothing either; without, every frame must arrive (an error otherwise). */
int run_bus_open(run_link *link, const scn_scenario *s, char *err, size_t errlen);
void run_bus_close(run_link *link);

/* Frames per identifier sent so far on both ends (for the bus-load check), 0x800 entries. */
const uint64_t *run_bus_counts(const run_link *link, int ctrl_end);

/* A receiver's frame counts (accepted, and rejected by reason) as the JSON object every
 * bus summary writes: {"ok", "length", "unknown_id", "crc", "counter", "range"} (docs/logs.md). */
json_t *run_bus_counts_json(const sw_counts *c);
/* Sets one key "0x%03X" in obj per CAN identifier (0x000..0x7FF) that sent frames, its
 * value the frame count (sb_stats.tx_by_id): the summaries' frames-per-identifier object. */
void run_bus_tx_by_id_json(json_t *obj, const uint64_t tx_by_id[0x800]);

#endif
