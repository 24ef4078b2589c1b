/* lcm_rx.c: checked reception of the snake LCM messages (snakelcm/lcm_rx.h). */
#include "snakelcm/lcm_rx.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lcmtypes/snake_sensors_t.h"
#include "lcmtypes/snake_status_t.h"
#include "lcmtypes/snake_torque_cmd_t.h"

/* The encoded layout of each type (LCM: big-endian, an 8-byte fingerprint first): the
 * offset of its int16 array count (< 0: no array), and its size: base + per * count.
 * test_lcm_rx checks these against lcm-gen's encoded sizes. */
typedef struct {
    const char *name;
    int64_t (*hash)(void);
    int count_off;
    size_t base, per;
    int max;
    const char *count_name;
} rx_layout;

static const rx_layout layouts[SNAKE_RX_N_TYPES] = {
    [SNAKE_RX_CAN_BATCH] = { "snake.can_batch_t", __snake_can_batch_t_get_hash, 28, 30, 11,
                             SNAKE_RX_MAX_FRAMES, "n" },
    [SNAKE_RX_NAV_CMD] = { "snake.nav_cmd_t", __snake_nav_cmd_t_get_hash, -1, 53, 0, 0, NULL },
    [SNAKE_RX_POSE] = { "snake.pose_t", __snake_pose_t_get_hash, 64, 66, 24, SNAKE_RX_MAX_LINKS,
                        "n_links" },
    [SNAKE_RX_RANGE_SCAN] = { "snake.range_scan_t", __snake_range_scan_t_get_hash, 60, 62, 4,
                              SNAKE_RX_MAX_BEAMS, "n" },
    [SNAKE_RX_STATUS] = { "snake.status_t", __snake_status_t_get_hash, -1, 109, 0, 0, NULL },
    [SNAKE_RX_SENSORS] = { "snake.sensors_t", __snake_sensors_t_get_hash, 24, 42, 8,
                           SNAKE_RX_MAX_JOINTS, "n_joints" },
    [SNAKE_RX_TORQUE_CMD] = { "snake.torque_cmd_t", __snake_torque_cmd_t_get_hash, 16, 18, 4,
                              SNAKE_RX_MAX_JOINTS, "n_joints" },
    [SNAKE_RX_CANFD_BATCH] = { "snake.canfd_batch_t", __snake_canfd_batch_t_get_hash, 28, 30,
                               68, SNAKE_RX_MAX_FRAMES, "n" },
};

const char *snake_rx_reason_name(snake_rx_reason r)
{
    static const char *const names[SNAKE_RX_N_REASONS] = { "ok", "fingerprint", "count", "length",
                                                           "value" };
    return (unsigned)r < SNAKE_RX_N_REASONS ? names[r] : "?";
}

uint64_t snake_rx_rejected(const snake_rx_counts *c)
{
    uint64_t n = 0;
    for (int i = 1; i < SNAKE_RX_N_REASONS; i++) n += c->rejected[i];
    return n;
}

#define WHY(...) ((why && whylen) ? (void)snprintf(why, whylen, __VA_ARGS__) : (void)0)

snake_rx_reason snake_rx_check_raw(snake_rx_type t, const void *buf, size_t len, char *why,
                                   size_t whylen)
{
    if ((unsigned)t >= SNAKE_RX_N_TYPES) {
        WHY("unknown message type %d", (int)t);
        return SNAKE_RX_FINGERPRINT;
    }
    const rx_layout *L = &layouts[t];
    const uint8_t *b = buf;
    if (len < 8) {
        WHY("%zu bytes: shorter than a fingerprint", len);
        return SNAKE_RX_FINGERPRINT;
    }
    uint64_t h = 0;
    for (int i = 0; i < 8; i++) h = (h << 8) | b[i];
    if ((int64_t)h != L->hash()) {
        WHY("fingerprint %016llx is not %s's", (unsigned long long)h, L->name);
        return SNAKE_RX_FINGERPRINT;
    }
    long n = 0;
    if (L->count_off >= 0) {
        if (len < (size_t)L->count_off + 2) {
            WHY("%s: %zu bytes, cut before its count %s", L->name, len, L->count_name);
            return SNAKE_RX_LENGTH;
        }
        n = (int16_t)(uint16_t)((b[L->count_off] << 8) | b[L->count_off + 1]);
        if (n < 0 || n > L->max) {
            WHY("%s: count %s = %ld outside 0..%d", L->name, L->count_name, n, L->max);
            return SNAKE_RX_COUNT;
        }
    }
    size_t want = L->base + L->per * (size_t)n;
    if (len != want) {
        WHY("%s: %zu bytes where its %s%s%ld make %zu", L->name, len,
            L->count_name ? L->count_name : "layout", L->count_name ? " = " : "",
            L->count_name ? n : 0L, want);
        return SNAKE_RX_LENGTH;
    }
    return SNAKE_RX_OK;
}

static int finite_all(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* The structural checks, then the generated decoder (which cannot fail on a buffer that
 * passed them; if it does, the message is refused as of the wrong length). */
#define DECODE(T, type)                                                                  \
    do {                                                                                 \
        memset(m, 0, sizeof *m);                                                         \
        snake_rx_reason r_ = snake_rx_check_raw(type, buf, len, why, whylen);            \
        if (r_ != SNAKE_RX_OK) return r_;                                                \
        if (T##_decode(buf, 0, (int)len, m) != (int)len) {                               \
            T##_decode_cleanup(m);                                                       \
            memset(m, 0, sizeof *m);                                                     \
            WHY("%s: does not decode", layouts[type].name);                              \
            return SNAKE_RX_LENGTH;                                                      \
        }                                                                                \
    } while (0)

#define REFUSE(T, ...)                                                                   \
    do {                                                                                 \
        WHY(__VA_ARGS__);                                                                \
        T##_decode_cleanup(m);                                                           \
        memset(m, 0, sizeof *m);                                                         \
        return SNAKE_RX_VALUE;                                                           \
    } while (0)

snake_rx_reason snake_rx_decode_can_batch(const void *buf, size_t len, snake_can_batch_t *m,
                                          char *why, size_t whylen)
{
    DECODE(snake_can_batch_t, SNAKE_RX_CAN_BATCH);
    for (int i = 0; i < m->n; i++) {
        const snake_can_frame_t *f = &m->frames[i];
        if (f->id < 0 || f->id > 0x7FF)
            REFUSE(snake_can_batch_t, "snake.can_batch_t: frame %d: id %d outside 0..0x7FF", i, f->id);
        if (f->dlc < 0 || f->dlc > 8)
            REFUSE(snake_can_batch_t, "snake.can_batch_t: frame %d: dlc %d outside 0..8", i, f->dlc);
        for (int k = f->dlc; k < 8; k++)
            if (f->data[k] != 0)
                REFUSE(snake_can_batch_t, "snake.can_batch_t: frame %d: data byte %d beyond dlc %d "
                       "is not 0", i, k, f->dlc);
    }
    return SNAKE_RX_OK;
}

static int fd_len_ok(int len, int fd)
{
    if (len >= 0 && len <= 8) return 1;
    return fd && (len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 ||
                  len == 64);
}

snake_rx_reason snake_rx_decode_canfd_batch(const void *buf, size_t len, snake_canfd_batch_t *m,
                                            char *why, size_t whylen)
{
    DECODE(snake_canfd_batch_t, SNAKE_RX_CANFD_BATCH);
    for (int i = 0; i < m->n; i++) {
        const snake_canfd_frame_t *f = &m->frames[i];
        if (f->id < 0 || f->id > 0x7FF)
            REFUSE(snake_canfd_batch_t, "snake.canfd_batch_t: frame %d: id %d outside 0..0x7FF",
                   i, f->id);
        if (f->flags & ~3)
            REFUSE(snake_canfd_batch_t, "snake.canfd_batch_t: frame %d: flags %d beyond FD (1) "
                   "and bit-rate switch (2)", i, f->flags);
        if (!fd_len_ok(f->len, f->flags & 1))
            REFUSE(snake_canfd_batch_t, "snake.canfd_batch_t: frame %d: length %d is not a %s "
                   "length", i, f->len, (f->flags & 1) ? "CAN FD" : "classic CAN");
        for (int k = f->len; k < 64; k++)
            if (f->data[k] != 0)
                REFUSE(snake_canfd_batch_t, "snake.canfd_batch_t: frame %d: data byte %d beyond "
                       "length %d is not 0", i, k, f->len);
    }
    return SNAKE_RX_OK;
}

snake_rx_reason snake_rx_decode_nav_cmd(const void *buf, size_t len, const snake_rx_nav_limits *lim,
                                        snake_nav_cmd_t *m, char *why, size_t whylen)
{
    DECODE(snake_nav_cmd_t, SNAKE_RX_NAV_CMD);
    if (m->step < -1)
        REFUSE(snake_nav_cmd_t, "snake.nav_cmd_t: step %lld below -1", (long long)m->step);
    if (!isfinite(m->t) || !finite_all(m->target, 2))
        REFUSE(snake_nav_cmd_t, "snake.nav_cmd_t: t or target not finite");
    if (!isfinite(m->heading) || fabsf(m->heading) > lim->max_heading)
        REFUSE(snake_nav_cmd_t, "snake.nav_cmd_t: heading %g outside +-%g rad", (double)m->heading,
               (double)lim->max_heading);
    if (!isfinite(m->speed) || m->speed < 0.0f || m->speed > lim->max_speed)
        REFUSE(snake_nav_cmd_t, "snake.nav_cmd_t: speed %g outside 0..%g m/s", (double)m->speed,
               (double)lim->max_speed);
    if ((m->flags & ~lim->flag_mask) != 0)
        REFUSE(snake_nav_cmd_t, "snake.nav_cmd_t: flags %d beyond the bits %d", m->flags, lim->flag_mask);
    if (m->state < 0 || m->state >= lim->n_states)
        REFUSE(snake_nav_cmd_t, "snake.nav_cmd_t: state %d outside 0..%d", m->state, lim->n_states - 1);
    if (m->waypoint < 0 || m->waypoint >= lim->n_waypoints)
        REFUSE(snake_nav_cmd_t, "snake.nav_cmd_t: waypoint %d outside 0..%d", m->waypoint,
               lim->n_waypoints - 1);
    return SNAKE_RX_OK;
}

snake_rx_reason snake_rx_decode_pose(const void *buf, size_t len, snake_pose_t *m, char *why,
                                     size_t whylen)
{
    DECODE(snake_pose_t, SNAKE_RX_POSE);
    if (m->step < 0) REFUSE(snake_pose_t, "snake.pose_t: step %lld below 0", (long long)m->step);
    if (!isfinite(m->t) || !finite_all(m->com, 2) || !finite_all(m->com_vel, 2) ||
        !isfinite(m->heading))
        REFUSE(snake_pose_t, "snake.pose_t: t, com, com_vel or heading not finite");
    for (int i = 0; i < m->n_links; i++)
        if (!finite_all(m->links[i], 3)) REFUSE(snake_pose_t, "snake.pose_t: link %d not finite", i);
    return SNAKE_RX_OK;
}

snake_rx_reason snake_rx_decode_range_scan(const void *buf, size_t len, snake_range_scan_t *m,
                                           char *why, size_t whylen)
{
    DECODE(snake_range_scan_t, SNAKE_RX_RANGE_SCAN);
    if (m->step < 0)
        REFUSE(snake_range_scan_t, "snake.range_scan_t: step %lld below 0", (long long)m->step);
    if (!isfinite(m->t) || !finite_all(m->origin, 3) || !isfinite(m->angle_min) ||
        !isfinite(m->angle_step))
        REFUSE(snake_range_scan_t, "snake.range_scan_t: t, origin or angles not finite");
    if (!isfinite(m->range_max) || !(m->range_max > 0.0f))
        REFUSE(snake_range_scan_t, "snake.range_scan_t: range_max %g not a positive number",
               (double)m->range_max);
    for (int i = 0; i < m->n; i++)
        if (!(m->ranges[i] >= 0.0f))
            REFUSE(snake_range_scan_t, "snake.range_scan_t: range %d = %g (want >= 0)", i,
                   (double)m->ranges[i]);
    return SNAKE_RX_OK;
}

/* ---- subscriptions ---------------------------------------------------------------- */

struct snake_rx_sub {
    lcm_subscription_t *ls;
    snake_rx_type type;
    snake_rx_nav_limits lim;
    union {
        void (*can_batch)(const snake_can_batch_t *, void *);
        void (*canfd_batch)(const snake_canfd_batch_t *, void *);
        void (*nav_cmd)(const snake_nav_cmd_t *, void *);
        void (*pose)(const snake_pose_t *, void *);
        void (*range_scan)(const snake_range_scan_t *, void *);
    } h;
    void *user;
    snake_rx_counts *counts;
    const char *who;
    int64_t recv_utime; /* of the message being handled (0: none, snake_rx_feed) */
};

int64_t snake_rx_recv_utime(const snake_rx_sub *s) { return s ? s->recv_utime : 0; }

snake_rx_reason snake_rx_feed(snake_rx_sub *s, const void *buf, size_t len)
{
    char why[200] = "";
    snake_rx_reason r;
    switch (s->type) {
    case SNAKE_RX_CAN_BATCH: {
        snake_can_batch_t m;
        if ((r = snake_rx_decode_can_batch(buf, len, &m, why, sizeof why)) == SNAKE_RX_OK) {
            s->counts->accepted++;
            s->h.can_batch(&m, s->user);
            snake_can_batch_t_decode_cleanup(&m);
        }
        break;
    }
    case SNAKE_RX_CANFD_BATCH: {
        snake_canfd_batch_t m;
        if ((r = snake_rx_decode_canfd_batch(buf, len, &m, why, sizeof why)) == SNAKE_RX_OK) {
            s->counts->accepted++;
            s->h.canfd_batch(&m, s->user);
            snake_canfd_batch_t_decode_cleanup(&m);
        }
        break;
    }
    case SNAKE_RX_NAV_CMD: {
        snake_nav_cmd_t m;
        if ((r = snake_rx_decode_nav_cmd(buf, len, &s->lim, &m, why, sizeof why)) == SNAKE_RX_OK) {
            s->counts->accepted++;
            s->h.nav_cmd(&m, s->user);
            snake_nav_cmd_t_decode_cleanup(&m);
        }
        break;
    }
    case SNAKE_RX_POSE: {
        snake_pose_t m;
        if ((r = snake_rx_decode_pose(buf, len, &m, why, sizeof why)) == SNAKE_RX_OK) {
            s->counts->accepted++;
            s->h.pose(&m, s->user);
            snake_pose_t_decode_cleanup(&m);
        }
        break;
    }
    case SNAKE_RX_RANGE_SCAN: {
        snake_range_scan_t m;
        if ((r = snake_rx_decode_range_scan(buf, len, &m, why, sizeof why)) == SNAKE_RX_OK) {
            s->counts->accepted++;
            s->h.range_scan(&m, s->user);
            snake_range_scan_t_decode_cleanup(&m);
        }
        break;
    }
    default:
        r = snake_rx_check_raw(s->type, buf, len, why, sizeof why);
        if (r == SNAKE_RX_OK) s->counts->accepted++;
        break;
    }
    if (r != SNAKE_RX_OK) {
        s->counts->rejected[r]++;
        if (!s->counts->printed && s->who) {
            fprintf(stderr, "%s: %s: message refused (%s: %s); further refusals are counted in "
                    "the summary (lcm_rx), not printed\n", s->who,
                    s->counts->channel ? s->counts->channel : "?", snake_rx_reason_name(r), why);
        }
        s->counts->printed = 1;
    }
    return r;
}

static void stub(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    (void)channel;
    snake_rx_sub *s = user;
    s->recv_utime = rb->recv_utime;
    snake_rx_feed(s, rb->data, rb->data_size);
    s->recv_utime = 0;
}

static snake_rx_sub *subscribe(lcm_t *lcm, const char *channel, snake_rx_type type, void *user,
                               snake_rx_counts *counts, const char *who)
{
    snake_rx_sub *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->type = type;
    s->user = user;
    s->counts = counts;
    s->who = who;
    if (!counts->channel) counts->channel = channel;
    if (lcm) {
        s->ls = lcm_subscribe(lcm, channel, stub, s);
        if (!s->ls) {
            free(s);
            return NULL;
        }
    }
    return s;
}

snake_rx_sub *snake_rx_subscribe_can_batch(lcm_t *lcm, const char *channel,
                                           void (*h)(const snake_can_batch_t *, void *),
                                           void *user, snake_rx_counts *counts, const char *who)
{
    snake_rx_sub *s = subscribe(lcm, channel, SNAKE_RX_CAN_BATCH, user, counts, who);
    if (s) s->h.can_batch = h;
    return s;
}

snake_rx_sub *snake_rx_subscribe_canfd_batch(lcm_t *lcm, const char *channel,
                                             void (*h)(const snake_canfd_batch_t *, void *),
                                             void *user, snake_rx_counts *counts,
                                             const char *who)
{
    snake_rx_sub *s = subscribe(lcm, channel, SNAKE_RX_CANFD_BATCH, user, counts, who);
    if (s) s->h.canfd_batch = h;
    return s;
}

snake_rx_sub *snake_rx_subscribe_nav_cmd(lcm_t *lcm, const char *channel,
                                         const snake_rx_nav_limits *lim,
                                         void (*h)(const snake_nav_cmd_t *, void *), void *user,
                                         snake_rx_counts *counts, const char *who)
{
    snake_rx_sub *s = subscribe(lcm, channel, SNAKE_RX_NAV_CMD, user, counts, who);
    if (s) {
        s->h.nav_cmd = h;
        s->lim = *lim;
    }
    return s;
}

snake_rx_sub *snake_rx_subscribe_pose(lcm_t *lcm, const char *channel,
                                      void (*h)(const snake_pose_t *, void *), void *user,
                                      snake_rx_counts *counts, const char *who)
{
    snake_rx_sub *s = subscribe(lcm, channel, SNAKE_RX_POSE, user, counts, who);
    if (s) s->h.pose = h;
    return s;
}

snake_rx_sub *snake_rx_subscribe_range_scan(lcm_t *lcm, const char *channel,
                                            void (*h)(const snake_range_scan_t *, void *),
                                            void *user, snake_rx_counts *counts, const char *who)
{
    snake_rx_sub *s = subscribe(lcm, channel, SNAKE_RX_RANGE_SCAN, user, counts, who);
    if (s) s->h.range_scan = h;
    return s;
}

void snake_rx_set_queue_capacity(snake_rx_sub *s, int n)
{
    if (s && s->ls) lcm_subscription_set_queue_capacity(s->ls, n);
}

void snake_rx_unsubscribe(lcm_t *lcm, snake_rx_sub *s)
{
    if (!s) return;
    if (lcm && s->ls) lcm_unsubscribe(lcm, s->ls);
    free(s);
}
