/* sb_open.c: "--bus SPEC" to a backend (kept apart from sb_bus.c so that a program
 * using only the in-memory bus does not link SocketCAN and LCM). */
#include "sb_internal.h"

#include <string.h>

const char *sb_lcm_url(const char *spec, char *err, size_t errlen)
{
    if (!strcmp(spec, "lcm")) return SB_LCM_DEFAULT_URL;
    const char *url = spec + 4; /* after "lcm:" */
    if (!strncmp(url, "memq://", 7)) return url;
    /* The only network address this project uses: LCM's default group, ttl=0 so that
     * nothing leaves the host. */
    if (!strncmp(url, "udpm://239.255.76.67:", 21)) {
        const char *q = strstr(url, "ttl=");
        if (q && q[4] == '0' && (q[5] == '\0' || q[5] == '&')) return url;
    }
    snprintf(err, errlen,
             "--bus %s: only lcm (= lcm:%s), lcm:udpm://239.255.76.67:PORT?ttl=0 or lcm:memq:// "
             "are allowed", spec, SB_LCM_DEFAULT_URL);
    return NULL;
}

sb_bus *sb_open(const char *spec, char *err, size_t errlen)
{
    if (!strncmp(spec, "can:", 4) && spec[4]) return sb_can_open(spec + 4, err, errlen);
    if (!strncmp(spec, "slcan:", 6) && spec[6]) return sb_slcan_open(spec + 6, err, errlen);
    if (!strcmp(spec, "lcm") || !strncmp(spec, "lcm:", 4)) {
        const char *url = sb_lcm_url(spec, err, errlen);
        return url ? sb_lcm_open(url, err, errlen) : NULL;
    }
    snprintf(err, errlen, "--bus %s: expected can:IFACE (e.g. can:vcan0), slcan:DEVICE, lcm or lcm:URL", spec);
    return NULL;
}


int sb_check_spec(const char *spec, char *err, size_t errlen)
{
    if (!strncmp(spec, "can:", 4) && spec[4]) return 0;
    if (!strncmp(spec, "slcan:", 6) && spec[6]) return 0;
    if (!strcmp(spec, "lcm") || !strncmp(spec, "lcm:", 4))
        return sb_lcm_url(spec, err, errlen) ? 0 : -1;
    snprintf(err, errlen, "--bus %s: expected can:IFACE (e.g. can:vcan0), slcan:DEVICE, lcm or lcm:URL", spec);
    return -1;
}
