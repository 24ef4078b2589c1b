/* seams.c: the one place snake-run names the modules it plugs into the loop.
 *
 * To add a module (navigation, a bus):
 *  - its scenario section: add &its_section to app_sections (docs/scenario.md,
 *    "Adding a section");
 *  - its seam: in app_seams_open, when its section is present (scn_ext_data), fill
 *    *cmd (a run_commander, seam 2) or *link (a run_link, seam 1) and release it in
 *    app_seams_close;
 *  - link its library into snake-run (tools/run/module.mk, RUN_LIBS).
 */
#include "seams.h"

#include "bus_link.h"
#include "nav_run.h" /* navigation: sections and command source (tools/nav, docs/nav.md) */

#include <string.h>

const scn_section *const app_sections[] = {
    &nt_scn_waypoints_section, &nt_scn_obstacles_section, &nt_scn_sensor_section, &nt_scn_nav_section,
    &run_bus_section, /* bus: fault injection (docs/faults.md), frame layout and bit rates (docs/wire.md); tools/run/bus_link.h */
    NULL, /* keeps the array non-empty; entries before it are the sections */
};
const int app_n_sections = (int)(sizeof app_sections / sizeof app_sections[0]) - 1;

int app_seams_open(const scn_scenario *s, run_link *link, run_commander *cmd, char *err,
                   size_t errlen)
{
    memset(link, 0, sizeof *link);
    memset(cmd, 0, sizeof *cmd);
    cmd->name = "schedule";
    /* Seam 2: navigation when the scenario has its sections. */
    if (nt_scn_present(s) && nt_run_open(s, cmd, err, errlen)) return -1;
    /* Seam 1: the same encoded CAN frames as the multi-process runs, through memory. */
    if (run_bus_open(link, s, err, errlen)) {
        if (cmd->self) nt_run_close(cmd);
        return -1;
    }
    return 0;
}

void app_seams_close(run_link *link, run_commander *cmd)
{
    if (cmd->self) nt_run_close(cmd);
    run_bus_close(link);
}
