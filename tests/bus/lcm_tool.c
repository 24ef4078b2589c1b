/* lcm_tool.c: test helper on an LCM bus (channel SNAKE_CAN, snake.can_batch_t).
 *   lcm-tool count URL SECONDS   counts the frames seen per identifier, checking each
 *                                frame's E2E CRC; prints "ID COUNT" lines, then
 *                                "crc_bad N" and "batches N"; ends after SECONDS of silence
 *   lcm-tool inject URL FRAMES   waits for the controller's heartbeat and the plant's SYNC,
 *                                then publishes the frames of the file FRAMES as they are,
 *                                one per line "ID DLC BYTE..." in hex, 2 ms apart
 *                                (test_reject.sh writes them with its own CRC and counters,
 *                                apart from the codec) */
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "lcmtypes/snake_can_batch_t.h"
#include "snakewire/sw_wire.h"

static unsigned long counts[0x800], crc_bad, batches;
static int seen_status, seen_sync;

static void on_batch(const lcm_recv_buf_t *rbuf, const char *ch, const snake_can_batch_t *m,
                     void *user)
{
    (void)rbuf;
    (void)ch;
    (void)user;
    batches++;
    for (int i = 0; i < m->n; i++) {
        sw_frame f = { .id = (uint16_t)(m->frames[i].id & 0x7FF), .dlc = (uint8_t)m->frames[i].dlc };
        memcpy(f.data, m->frames[i].data, 8);
        if (f.id == SW_ID_STATUS) seen_status = 1;
        if (f.id == SW_ID_SYNC) seen_sync = 1;
        if (f.dlc < 1 || f.dlc > 8 || f.data[0] != sw_frame_crc(&f)) crc_bad++;
        counts[f.id]++;
    }
}

static int wait_fd(lcm_t *l, int ms)
{
    struct pollfd p = { lcm_get_fileno(l), POLLIN, 0 };
    return poll(&p, 1, ms);
}

static void publish(lcm_t *l, const sw_frame *f)
{
    snake_can_frame_t c = { .id = (int16_t)f->id, .dlc = (int8_t)f->dlc };
    memcpy(c.data, f->data, 8);
    snake_can_batch_t b = { .utime = 0, .source = 0x1A2B3C4D, .seq = 0, .n = 1, .frames = &c };
    static int32_t seq;
    b.seq = seq++;
    snake_can_batch_t_publish(l, "SNAKE_CAN", &b);
    struct timespec ts = { 0, 2000000 }; /* 2 ms apart: each is its own period's traffic */
    nanosleep(&ts, NULL);
}

int main(int argc, char **argv)
{
    if (argc < 3 || (strcmp(argv[1], "count") && strcmp(argv[1], "inject")) ||
        (!strcmp(argv[1], "inject") && argc < 4)) {
        fprintf(stderr, "usage: lcm-tool count URL SECONDS | lcm-tool inject URL FRAMES\n");
        return 2;
    }
    lcm_t *l = lcm_create(argv[2]);
    if (!l) {
        fprintf(stderr, "lcm-tool: lcm_create(%s) failed\n", argv[2]);
        return 1;
    }
    snake_can_batch_t_subscribe(l, "SNAKE_CAN", on_batch, NULL);
    if (!strcmp(argv[1], "count")) {
        int quiet_ms = (int)(1000 * atof(argc > 3 ? argv[3] : "2"));
        while (wait_fd(l, quiet_ms) > 0) lcm_handle(l);
        for (int id = 0; id < 0x800; id++)
            if (counts[id]) printf("%03X %lu\n", id, counts[id]);
        printf("crc_bad %lu\nbatches %lu\n", crc_bad, batches);
        lcm_destroy(l);
        return 0;
    }
    /* inject: wait (at most 20 s) for the controller's heartbeat and the plant's first
     * SYNC, so that both are subscribed and both count every injected frame (the plant's
     * nodes hear the same bus); injecting on the heartbeat alone raced a slow plant start. */
    for (int i = 0; i < 200 && !(seen_status && seen_sync); i++)
        if (wait_fd(l, 100) > 0) lcm_handle(l);
    if (!seen_status || !seen_sync) {
        fprintf(stderr, "lcm-tool: no %s on %s\n", seen_status ? "SYNC" : "CTRL_STATUS", argv[2]);
        return 1;
    }
    FILE *in = fopen(argv[3], "r");
    if (!in) {
        fprintf(stderr, "lcm-tool: cannot open %s\n", argv[3]);
        return 1;
    }
    char line[256];
    int lineno = 0;
    while (fgets(line, sizeof line, in)) {
        lineno++;
        unsigned id, dlc, b[8] = {0};
        int got = sscanf(line, "%x %u %x %x %x %x %x %x %x %x", &id, &dlc, &b[0], &b[1], &b[2],
                         &b[3], &b[4], &b[5], &b[6], &b[7]);
        if (got < 2 || id > 0x7FF || dlc > 8 || got != 2 + (int)dlc) {
            fprintf(stderr, "lcm-tool: %s:%d: want \"ID DLC BYTE...\" (hex id, DLC bytes)\n",
                    argv[3], lineno);
            fclose(in);
            return 1;
        }
        sw_frame f = { .id = (uint16_t)id, .dlc = (uint8_t)dlc };
        for (unsigned k = 0; k < dlc; k++) f.data[k] = (uint8_t)b[k];
        publish(l, &f);
    }
    fclose(in);
    lcm_destroy(l);
    return 0;
}
