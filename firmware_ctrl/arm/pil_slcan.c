/* pil_slcan.c: the adapter's end of slcan (see pil_slcan.h). */
#include "pil_slcan.h"

static int hexval(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

static int hexn(const char *p, int n, uint32_t *v)
{
    uint32_t x = 0;
    for (int i = 0; i < n; i++) {
        int d = hexval(p[i]);
        if (d < 0) return -1;
        x = x << 4 | (uint32_t)d;
    }
    *v = x;
    return 0;
}

void pil_slcan_init(pil_slcan *s)
{
    s->len = 0;
    s->overflow = false;
    s->open = false;
    s->bitrate = 8;
}

static void put(char *reply, const char *r)
{
    int i = 0;
    for (; r[i] && i < 7; i++) reply[i] = r[i];
    reply[i] = '\0';
}

/* A frame line: kind 't'/'T'/'r'/'R', the identifier width from it. */
static pil_slcan_event frame_line(const pil_slcan *s, int len, sw_frame *f, char *reply)
{
    const char *l = s->line;
    const bool ext = l[0] == 'T' || l[0] == 'R';
    const bool rtr = l[0] == 'r' || l[0] == 'R';
    const int idw = ext ? 8 : 3;
    uint32_t id, dlc;
    if (!s->open || len < 1 + idw + 1 || hexn(l + 1, idw, &id) || hexn(l + 1 + idw, 1, &dlc) ||
        dlc > 8u || (ext ? id > 0x1FFFFFFFu : id > 0x7FFu)) {
        put(reply, "\a");
        return PIL_SLCAN_REPLIED;
    }
    const int need = 1 + idw + 1 + (rtr ? 0 : 2 * (int)dlc);
    /* optional 4-digit time stamp after the data */
    if (len != need && len != need + 4) {
        put(reply, "\a");
        return PIL_SLCAN_REPLIED;
    }
    f->id = (uint16_t)(ext || rtr ? 0x7FFu : id);
    f->dlc = (uint8_t)dlc;
    for (int i = 0; i < 8; i++) f->data[i] = 0;
    for (uint32_t i = 0; !rtr && i < dlc; i++) {
        uint32_t b;
        if (hexn(l + 1 + idw + 1 + 2 * i, 2, &b)) {
            put(reply, "\a");
            return PIL_SLCAN_REPLIED;
        }
        f->data[i] = (uint8_t)b;
    }
    put(reply, ext ? "Z\r" : "z\r");
    return PIL_SLCAN_FRAME;
}

pil_slcan_event pil_slcan_byte(pil_slcan *s, uint8_t c, sw_frame *f, char reply[8])
{
    reply[0] = '\0';
    if (c == '\n') return PIL_SLCAN_NONE; /* tolerate CR LF from terminals */
    if (c != '\r') {
        if (s->len < PIL_SLCAN_LINE) s->line[s->len++] = (char)c;
        else s->overflow = true;
        return PIL_SLCAN_NONE;
    }
    const uint8_t n = s->len;
    const bool over = s->overflow;
    s->len = 0;
    s->overflow = false;
    if (over) {
        put(reply, "\a");
        return PIL_SLCAN_REPLIED;
    }
    if (n == 0) {
        put(reply, "\r"); /* an empty line: slcand and others send one to flush */
        return PIL_SLCAN_REPLIED;
    }
    const char *l = s->line;
    switch (l[0]) {
    case 't': case 'T': case 'r': case 'R':
        return frame_line(s, n, f, reply);
    case 'O':
        if (s->open) put(reply, "\a");
        else { s->open = true; put(reply, "\r"); }
        return PIL_SLCAN_REPLIED;
    case 'L': /* listen-only open: not offered (the controller must transmit) */
        put(reply, "\a");
        return PIL_SLCAN_REPLIED;
    case 'C':
        if (!s->open) put(reply, "\a");
        else { s->open = false; put(reply, "\r"); }
        return PIL_SLCAN_REPLIED;
    case 'S':
        if (n == 2 && l[1] >= '0' && l[1] <= '8' && !s->open) {
            s->bitrate = (uint8_t)(l[1] - '0');
            put(reply, "\r");
        } else {
            put(reply, "\a");
        }
        return PIL_SLCAN_REPLIED;
    case 's': case 'M': case 'm': case 'Z': case 'X': case 'W': case 'Q':
        put(reply, s->open && l[0] != 'Z' ? "\a" : "\r");
        return PIL_SLCAN_REPLIED;
    case 'V': put(reply, "V1013\r"); return PIL_SLCAN_REPLIED;
    case 'v': put(reply, "v1013\r"); return PIL_SLCAN_REPLIED;
    case 'N': put(reply, "NSNK1\r"); return PIL_SLCAN_REPLIED;
    case 'F': put(reply, s->open ? "F00\r" : "\a"); return PIL_SLCAN_REPLIED;
    default: put(reply, "\a"); return PIL_SLCAN_REPLIED;
    }
}

int pil_slcan_format(const sw_frame *f, char *out)
{
    static const char hex[] = "0123456789ABCDEF";
    int n = 0;
    out[n++] = 't';
    out[n++] = hex[(f->id >> 8) & 7u];
    out[n++] = hex[(f->id >> 4) & 15u];
    out[n++] = hex[f->id & 15u];
    const uint8_t dlc = f->dlc > 8 ? 8 : f->dlc;
    out[n++] = (char)('0' + dlc);
    for (uint8_t i = 0; i < dlc; i++) {
        out[n++] = hex[f->data[i] >> 4];
        out[n++] = hex[f->data[i] & 15u];
    }
    out[n++] = '\r';
    return n;
}
