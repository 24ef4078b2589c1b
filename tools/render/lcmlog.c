/* LCM log input: events are read with lcm_eventlog_create / lcm_eventlog_read_next_event and
 * the SNAKE_POSE ones decoded with snake_pose_t_decode. */
#include "lcmlog.h"

#include <errno.h>
#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stdint.h>
#include <sys/stat.h>

#include "lcmtypes/snake_pose_t.h"

static int grow(rl_run *r, size_t *cap, int nlinks)
{
    if (r->n < *cap)
        return 0;
    size_t nc = *cap ? 2 * *cap : 4096;
    double **cols[5] = {&r->t, &r->x, &r->y, &r->com_x, &r->com_y};
    for (int i = 0; i < 5; i++) {
        double *p = realloc(*cols[i], nc * sizeof **cols[i]);
        if (!p)
            return -1;
        *cols[i] = p;
    }
    double *th = realloc(r->theta, nc * (size_t)nlinks * sizeof *th);
    if (!th)
        return -1;
    r->theta = th;
    *cap = nc;
    return 0;
}

/* lcm-logger's event header (LCM's eventlog format): sync word, event number, time stamp,
 * channel length, data length, big-endian; then the channel and the data. */
#define RL_STR_(x) #x
#define RL_STR(x) RL_STR_(x)
#define EV_SYNC 0xEDA1DA01u
#define EV_HEADER 28
/* snake.pose_t's encoding: fingerprint 8, step 8, t 8, com 16, com_vel 16, heading 8, then
 * n_links (int16) and n_links x 3 doubles. */
#define POSE_NLINKS_AT 64
#define POSE_SIZE(n) (66 + 24 * (long)(n))

static uint32_t be32(const unsigned char *b)
{
    return (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | b[3];
}

/* Checks the event header at the reader's position before LCM reads it (LCM's reader skips
 * bytes to the next sync word and allocates the lengths the header claims): the sync word
 * must be right there and the lengths must fit in the file.  Returns 1 for an event, 0 at
 * the end, -1 for damage at *at, -2 for damage right after this event (at *at). */
static int event_ahead(FILE *f, long fsize, long *at)
{
    long pos = ftell(f);
    *at = pos;
    if (pos < 0)
        return -1;
    if (pos == fsize)
        return 0;
    unsigned char h[EV_HEADER];
    size_t got = fread(h, 1, sizeof h, f);
    if (fseek(f, pos, SEEK_SET) != 0)
        return -1;
    if (got < sizeof h || be32(h) != EV_SYNC)
        return -1;
    uint32_t chlen = be32(h + 20), dlen = be32(h + 24);
    if (chlen == 0 || chlen >= 1000 || dlen > 0x7fffffffu)
        return -1;
    if ((long)chlen + (long)dlen > fsize - pos - EV_HEADER)
        return -1;
    /* what follows is the end of the file or the next event's sync word */
    long next = pos + EV_HEADER + (long)chlen + (long)dlen;
    if (next < fsize) {
        unsigned char w[4];
        int ok = fseek(f, next, SEEK_SET) == 0 && fread(w, 1, 4, f) == 4 && be32(w) == EV_SYNC;
        if (fseek(f, pos, SEEK_SET) != 0 || !ok) {
            *at = next;
            return -2;
        }
    }
    return 1;
}

static int file_exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

int lcmlog_load(rl_run *r, const char *path, const char *summary_path, const char *channel,
                char err[RL_ERR_LEN])
{
    if (!channel)
        channel = LCMLOG_POSE_CHANNEL;
    memset(r, 0, sizeof *r);
    r->link_length = 0; /* 0: not given; derived from the poses below */
    r->link_width = RL_DEFAULT_LINK_WIDTH;
    char side[1200];
    const char *slash = strrchr(path, '/');
    int dirlen = slash ? (int)(slash - path + 1) : 0;
    if (!summary_path) {
        snprintf(side, sizeof side, "%.*ssummary.json", dirlen, path);
        if (!file_exists(side))
            snprintf(side, sizeof side, "%.*snav.json", dirlen, path);
        if (file_exists(side))
            summary_path = side;
    }
    if (summary_path && rl_run_load_summary(r, summary_path, 1, err))
        goto fail;
    int summary_links = r->nlinks;

    struct stat st;
    if (stat(path, &st) != 0) {
        snprintf(err, RL_ERR_LEN, "%s: %s", path, strerror(errno));
        goto fail;
    }
    long fsize = (long)st.st_size;
    if (fsize > RL_MAX_FILE_BYTES) {
        snprintf(err, RL_ERR_LEN, "%s: larger than %ld bytes, the limit of a log", path, RL_MAX_FILE_BYTES);
        goto fail;
    }
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    if (!log) {
        snprintf(err, RL_ERR_LEN, "%s: cannot open as an LCM log: %s", path, strerror(errno));
        goto fail;
    }
    size_t cap = 0;
    long nev = 0, npose = 0;
    double est_len = 0;
    for (;;) {
        long at;
        int ahead = event_ahead(log->f, fsize, &at);
        if (ahead == 0)
            break;
        lcm_eventlog_event_t *ev = ahead > 0 ? lcm_eventlog_read_next_event(log) : NULL;
        if (!ev) { /* -2: this event is whole, the bytes after it are not an event */
            snprintf(err, RL_ERR_LEN, "%s: event %ld: truncated or damaged after byte %ld of %ld", path,
                     nev + (ahead == -2 ? 2 : 1), at, fsize);
            lcm_eventlog_destroy(log);
            goto fail;
        }
        nev++;
        if (strcmp(ev->channel, channel) != 0) {
            lcm_eventlog_free_event(ev);
            continue;
        }
        /* The length the message's link count implies, checked before the generated decoder
         * allocates that count. */
        const unsigned char *db = ev->data;
        long nl = ev->datalen >= POSE_NLINKS_AT + 2 ? (int16_t)(db[POSE_NLINKS_AT] << 8 | db[POSE_NLINKS_AT + 1]) : -1;
        snake_pose_t m;
        if (nl < 0 || ev->datalen != POSE_SIZE(nl) || snake_pose_t_decode(ev->data, 0, (int)ev->datalen, &m) < 0) {
            snprintf(err, RL_ERR_LEN, "%s: event %ld (%s): not a snake.pose_t (cannot decode %d bytes)", path, nev,
                     ev->channel, (int)ev->datalen);
            lcm_eventlog_free_event(ev);
            lcm_eventlog_destroy(log);
            goto fail;
        }
        const char *why = NULL;
        if (m.n_links < 1)
            why = "no links";
        else if (m.n_links > RL_MAX_LINKS)
            why = "more links than the limit of " RL_STR(RL_MAX_LINKS);
        else if (npose == 0 && summary_links && m.n_links != summary_links)
            why = "link count differs from the summary's settings.robot.links";
        else if (npose > 0 && m.n_links != r->nlinks)
            why = "link count changes";
        else if (!isfinite(m.t) || (npose > 0 && m.t < r->t[r->n - 1]))
            why = "time missing or going backwards";
        else if (fabs(m.t) > RL_MAX_TIME)
            why = "time beyond the limit of +-1e9 s";
        for (int i = 0; !why && i < m.n_links; i++)
            for (int j = 0; j < 3; j++)
                if (!isfinite(m.links[i][j]))
                    why = "link pose not finite";
                else if (fabs(m.links[i][j]) > (j < 2 ? RL_MAX_COORD : RL_MAX_ANGLE))
                    why = "link pose beyond the limits (+-1e6 m, +-1e6 rad)";
        if (!why && (!isfinite(m.com[0]) || !isfinite(m.com[1])))
            why = "centre of mass not finite";
        if (!why && (fabs(m.com[0]) > RL_MAX_COORD || fabs(m.com[1]) > RL_MAX_COORD))
            why = "centre of mass beyond +-1e6 m";
        if (!why && grow(r, &cap, m.n_links))
            why = "out of memory";
        if (why) {
            snprintf(err, RL_ERR_LEN, "%s: event %ld (%s, t = %g s): %s", path, nev, ev->channel, m.t, why);
            snake_pose_t_decode_cleanup(&m);
            lcm_eventlog_free_event(ev);
            lcm_eventlog_destroy(log);
            goto fail;
        }
        if (npose == 0) {
            r->nlinks = m.n_links;
            /* Half-lengths from neighbouring centres: c_{i+1} - c_i = l (u_i + u_{i+1}). */
            double sum = 0;
            int cnt = 0;
            for (int i = 0; i + 1 < m.n_links; i++) {
                double ux = cos(m.links[i][2]) + cos(m.links[i + 1][2]);
                double uy = sin(m.links[i][2]) + sin(m.links[i + 1][2]);
                double d = hypot(ux, uy);
                if (d > 0.5) {
                    sum += 2 * hypot(m.links[i + 1][0] - m.links[i][0], m.links[i + 1][1] - m.links[i][1]) / d;
                    cnt++;
                }
            }
            est_len = cnt ? sum / cnt : RL_DEFAULT_LINK_LENGTH;
            if (r->link_length <= 0)
                r->link_length = est_len;
            if (!(r->link_length >= RL_MIN_LINK && r->link_length <= RL_MAX_LINK)) {
                snprintf(err, RL_ERR_LEN,
                         "%s: event %ld: link length %g m from the poses is outside %g..%g m (give --summary)", path,
                         nev, r->link_length, RL_MIN_LINK, RL_MAX_LINK);
                snake_pose_t_decode_cleanup(&m);
                lcm_eventlog_free_event(ev);
                lcm_eventlog_destroy(log);
                goto fail;
            }
        }
        size_t k = r->n++;
        r->t[k] = m.t;
        r->com_x[k] = m.com[0];
        r->com_y[k] = m.com[1];
        /* Tail tip P1: the tail link's centre minus half its length along it. */
        r->x[k] = m.links[0][0] - 0.5 * r->link_length * cos(m.links[0][2]);
        r->y[k] = m.links[0][1] - 0.5 * r->link_length * sin(m.links[0][2]);
        for (int i = 0; i < m.n_links; i++)
            r->theta[k * (size_t)m.n_links + (size_t)i] = m.links[i][2];
        npose++;
        snake_pose_t_decode_cleanup(&m);
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    if (npose == 0) {
        snprintf(err, RL_ERR_LEN, "%s: %ld events, none on %s (record snake-sim --pose)", path, nev, channel);
        goto fail;
    }
    return 0;
fail:
    rl_run_free(r);
    return -1;
}
