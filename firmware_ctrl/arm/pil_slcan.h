/* pil_slcan.h: the adapter's end of the serial-line CAN protocol (slcan, Lawicel ASCII),
 * as a USB-CAN adapter speaks it to its host: one command per line ending in CR.
 *   tIIILDD..   11-bit data frame (IIII hex identifier, L length 0..8, DD data bytes)
 *   TIIIIIIIILDD..  29-bit data frame; rIIIL / RIIIIIIIIL remote frames
 *   O / C       open / close the channel;  S0..S8 bit rate (10k..1M), sXXYY BTR
 *   V, v, N, F  version, serial number, status flags;  Z0/Z1 time stamps off/on
 * Replies: CR for OK, BEL for an error, "z"/"Z" CR after a transmitted frame; received
 * frames are sent to the host as the same t/T lines while the channel is open. */
#ifndef PIL_SLCAN_H
#define PIL_SLCAN_H

#include <stdbool.h>
#include <stdint.h>

#include "snakewire/sw_wire.h"

#define PIL_SLCAN_LINE 32 /* longest line: T + 8 + 1 + 16 + time stamp + CR */

typedef struct {
    char line[PIL_SLCAN_LINE];
    uint8_t len;
    bool overflow;
    bool open;
    uint8_t bitrate;    /* S command, 0..8 (8 = 1 Mbit/s) */
} pil_slcan;

typedef enum {
    PIL_SLCAN_NONE = 0, /* byte taken, line not complete                      */
    PIL_SLCAN_FRAME,    /* a data frame for the bus: *f filled                 */
    PIL_SLCAN_REPLIED   /* a command (or bad line): the reply is in reply[]    */
} pil_slcan_event;

void pil_slcan_init(pil_slcan *s);
/* One byte from the host.  On PIL_SLCAN_FRAME and PIL_SLCAN_REPLIED, reply[] holds the
 * NUL-terminated answer to send back (possibly empty). 29-bit and remote frames are
 * acknowledged and passed on with identifier 0x7FF (not in the codec's table: counted
 * as unknown by the receiver). */
pil_slcan_event pil_slcan_byte(pil_slcan *s, uint8_t c, sw_frame *f, char reply[8]);
/* A frame as a t line with its CR into out (at least 22 bytes); returns the length. */
int pil_slcan_format(const sw_frame *f, char *out);

#endif
