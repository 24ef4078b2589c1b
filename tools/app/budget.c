/* budget.c: a scenario's bus budget (contract in budget.h). */
#include "budget.h"

#include "bus_link.h"
#include "snakewire/sw_busload.h"

#define NAV_HZ 10.0 /* NAV_CMD frames per second (the plant's nodes, snake-nav) */

static sw_busload_cfg cfg_of(const scn_scenario *s, int telemetry)
{
    const run_bus_cfg b = run_bus_settings(s);
    sw_busload_cfg c = { 1.0 / s->timing.control_period, s->robot.links, b.bitrate,
                         NAV_HZ, telemetry, b.fd, b.data_bitrate };
    return c;
}

int app_bus_budget(const scn_scenario *s, int telemetry, char *msg, size_t len)
{
    sw_busload_cfg c = cfg_of(s, telemetry);
    return sw_busload_check(&c, SW_BUSLOAD_LIMIT, msg, len);
}

json_t *app_bus_budget_json(const scn_scenario *s, int telemetry)
{
    sw_busload_cfg c = cfg_of(s, telemetry);
    sw_busload_report r;
    char msg[512];
    int over = sw_busload_check(&c, SW_BUSLOAD_LIMIT, msg, sizeof msg);
    json_t *o = json_object();
    json_object_set_new(o, "rate", json_real(c.rate));
    json_object_set_new(o, "links", json_integer(c.links));
    json_object_set_new(o, "bitrate", json_real(c.bitrate));
    if (c.fd) {
        json_object_set_new(o, "layout", json_string("fd"));
        json_object_set_new(o, "data_bitrate", json_real(c.data_bitrate));
    }
    if (sw_busload(&c, &r) == 0) {
        json_object_set_new(o, "frames_per_s", json_real(r.frames_per_s));
        json_object_set_new(o, "load", json_real(r.load));
    }
    json_object_set_new(o, "limit", json_real(SW_BUSLOAD_LIMIT));
    json_object_set_new(o, "fits", json_boolean(over == 0));
    json_object_set_new(o, "message", json_string(msg));
    return o;
}
