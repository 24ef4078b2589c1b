/* seams.h: what snake-run plugs into the loop beyond the core: the scenario sections
 * it understands and, from them, the plant <-> controller link (seam 1) and the
 * command source (seam 2).  See loop.c for the seams and docs/scenario.md for sections. */
#ifndef SNAKE_RUN_SEAMS_H
#define SNAKE_RUN_SEAMS_H

#include "loop.h"

/* Extension sections (scn_section) snake-run passes to the loader. */
extern const scn_section *const app_sections[];
extern const int app_n_sections;

/* Chooses the link and the command source for a loaded scenario.  On return *link and
 * *cmd are set (the defaults: direct link, the scenario's schedule).  Returns 0, or -1
 * with a one-line message. */
int app_seams_open(const scn_scenario *s, run_link *link, run_commander *cmd, char *err,
                   size_t errlen);
/* Releases what app_seams_open made. */
void app_seams_close(run_link *link, run_commander *cmd);

#endif
