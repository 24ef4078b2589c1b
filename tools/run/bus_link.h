/* bus_link.h: snake-run's plant <-> controller link over the in-memory CAN bus (seam 1
 * of loop.c).  The plant's joint nodes and sensors (plant/nodes) pack their
 * readings and the schedule's commands into the protocol's frames, the frames cross an
 * in-memory bus to the controller's port (firmware_ctrl/host/sc_host, the code that
 * snake-ctrl runs), and the torque and status frames come back the same way: the same
 * encoded frames as the multi-process runs, so the logs are the same bytes. */
#ifndef SNAKE_RUN_BUS_LINK_H
#define SNAKE_RUN_BUS_LINK_H

#include "loop.h"
#include "snakewire/sw_wire.h"

/* Fills *link with the in-memory bus link for scenario s.  0, or -1 with a message. */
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
