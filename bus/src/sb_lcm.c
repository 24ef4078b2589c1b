/* sb_lcm.c: LCM backend ("lcm[:URL]"): a period's frames as one snake.can_batch_t. */
#include "sb_internal.h"

#include <errno.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "lcmtypes/snake_can_batch_t.h"
#include "lcmtypes/snake_canfd_batch_t.h"
#include "snakebus/sb_rt.h"
#include "snakelcm/lcm_rx.h"

#define LCM_BATCH_MAX SNAKE_RX_MAX_FRAMES /* frames per published batch (a period needs < 100) */
#define LCM_QUEUE 8192     /* received frames waiting to be taken               */
#define LCM_PEERS 8        /* senders whose batch sequence is tracked            */

typedef struct {
    lcm_t *lcm;
    snake_rx_sub *sub;
    snake_rx_counts rx; /* batches accepted and refused (malformed) by reason */
    int64_t source;
    int32_t seq;
    snake_can_frame_t pending[LCM_BATCH_MAX];
    int n_pending;
    /* CAN FD (sb_enable_fd): batches of snake.canfd_batch_t on SNAKE_CANFD instead */
    int fd;
    snake_rx_sub *fd_sub;
    snake_rx_counts fd_rx; /* FD batches accepted and refused by reason */
    snake_canfd_frame_t fd_pending[LCM_BATCH_MAX];
    sw_fdframe q[LCM_QUEUE]; /* classic frames have flags 0 */
    int64_t q_ns[LCM_QUEUE]; /* their batch's receive time (sb_recv_at) */
    size_t head, len;
    sb_bus *bus;
    struct { int64_t source; int32_t seq; } peer[LCM_PEERS]; /* last batch per sender */
    int n_peers, evict;
} lcm_impl;

static int64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

/* Per sender, batch numbers only go up: a batch at or below the last one seen is a
 * replay or a late duplicate, dropped whole (counted); a gap is a lost batch.  1 to take
 * the batch. */
static int batch_fresh(lcm_impl *l, int64_t source, int32_t seq)
{
    if (source == l->source) return 0; /* our own batch, looped back */
    int i = 0;
    while (i < l->n_peers && l->peer[i].source != source) i++;
    if (i < l->n_peers) {
        const int32_t d = (int32_t)((uint32_t)seq - (uint32_t)l->peer[i].seq);
        if (d <= 0) {
            l->bus->stats.rx_stale_batches++;
            return 0;
        }
        if (d != 1) l->bus->stats.rx_dropped += 1; /* a batch of the peer went missing */
    } else if (l->n_peers < LCM_PEERS) {
        i = l->n_peers++;
    } else {
        i = l->evict;
        l->evict = (l->evict + 1) % LCM_PEERS;
    }
    l->peer[i].source = source;
    l->peer[i].seq = seq;
    return 1;
}

/* The receive time of the batch being handled on sub: its recv_utime on the monotonic
 * clock (sb_recv_at); a batch without one (fed, not received) is taken now. */
static int64_t batch_time(const snake_rx_sub *sub)
{
    const int64_t us = snake_rx_recv_utime(sub);
    return us > 0 ? sb_real_to_mono_ns(us * 1000) : sb_now_ns();
}

/* The next free queue slot, stamped t_ns; NULL (counted) when the queue is full. */
static sw_fdframe *queue_slot(lcm_impl *l, int64_t t_ns)
{
    if (l->len == LCM_QUEUE) {
        l->bus->stats.rx_dropped++;
        return NULL;
    }
    const size_t k = (l->head + l->len) % LCM_QUEUE;
    sw_fdframe *f = &l->q[k];
    l->q_ns[k] = t_ns;
    l->len++;
    memset(f, 0, sizeof *f);
    return f;
}

/* A batch that passed the checks of snakelcm/lcm_rx.h (length, count, frame fields). */
static void on_batch(const snake_can_batch_t *msg, void *user)
{
    lcm_impl *l = user;
    if (!batch_fresh(l, msg->source, msg->seq)) return;
    const int64_t t = batch_time(l->sub);
    for (int i = 0; i < msg->n; i++) {
        sw_fdframe *f = queue_slot(l, t);
        if (!f) continue;
        const snake_can_frame_t *c = &msg->frames[i];
        f->id = (uint16_t)c->id;
        f->len = (uint8_t)c->dlc;
        memcpy(f->data, c->data, 8);
    }
}

/* An FD batch that passed the checks of snakelcm/lcm_rx.h. */
static void on_fd_batch(const snake_canfd_batch_t *msg, void *user)
{
    lcm_impl *l = user;
    if (!batch_fresh(l, msg->source, msg->seq)) return;
    const int64_t t = batch_time(l->fd_sub);
    for (int i = 0; i < msg->n; i++) {
        sw_fdframe *f = queue_slot(l, t);
        if (!f) continue;
        const snake_canfd_frame_t *c = &msg->frames[i];
        f->id = (uint16_t)(c->id & 0x7FF);
        f->flags = (uint8_t)(c->flags & (SW_FD_FDF | SW_FD_BRS));
        const int max = (f->flags & SW_FD_FDF) ? 64 : 8;
        f->len = (uint8_t)(c->len < 0 ? 0 : c->len > max ? max : c->len);
        memcpy(f->data, c->data, f->len);
    }
}

static int lcm_send_fd(sb_bus *b, const sw_fdframe *f)
{
    lcm_impl *l = b->impl;
    if (l->n_pending == LCM_BATCH_MAX && b->ops->flush(b)) return -1;
    snake_canfd_frame_t *c = &l->fd_pending[l->n_pending++];
    c->id = (int16_t)f->id;
    c->len = (int8_t)(f->len > 64 ? 64 : f->len);
    c->flags = (int8_t)f->flags;
    memset(c->data, 0, sizeof c->data);
    memcpy(c->data, f->data, (size_t)c->len);
    return 0;
}

static int lcm_send_frame(sb_bus *b, const sw_frame *f)
{
    lcm_impl *l = b->impl;
    if (l->fd) { /* on the FD channel: a classic frame among the FD ones */
        sw_fdframe g;
        sb_classic_to_fd(f, &g);
        return lcm_send_fd(b, &g);
    }
    if (l->n_pending == LCM_BATCH_MAX && b->ops->flush(b)) return -1;
    snake_can_frame_t *c = &l->pending[l->n_pending++];
    c->id = (int16_t)f->id;
    c->dlc = (int8_t)f->dlc;
    memset(c->data, 0, sizeof c->data);
    memcpy(c->data, f->data, f->dlc);
    return 0;
}

static int lcm_flush(sb_bus *b)
{
    lcm_impl *l = b->impl;
    if (l->n_pending == 0) return 0;
    int bad;
    if (l->fd) {
        snake_canfd_batch_t m = { .utime = mono_us(), .source = l->source, .seq = l->seq++,
                                  .n = (int16_t)l->n_pending, .frames = l->fd_pending };
        bad = snake_canfd_batch_t_publish(l->lcm, SB_LCM_FD_CHANNEL, &m) != 0;
    } else {
        snake_can_batch_t m = { .utime = mono_us(), .source = l->source, .seq = l->seq++,
                                .n = (int16_t)l->n_pending, .frames = l->pending };
        bad = snake_can_batch_t_publish(l->lcm, SB_LCM_CHANNEL, &m) != 0;
    }
    l->n_pending = 0;
    if (bad) {
        sb_seterr(b, "%s: lcm publish failed", b->name);
        return -1;
    }
    b->stats.tx_batches++;
    return 0;
}

static int lcm_recv_fd(sb_bus *b, sw_fdframe *f, int64_t *rx_ns, int64_t timeout_us)
{
    lcm_impl *l = b->impl;
    int64_t deadline = timeout_us < 0 ? -1 : mono_us() + timeout_us;
    while (l->len == 0) {
        int ms;
        if (deadline < 0) ms = -1;
        else {
            int64_t left = deadline - mono_us();
            if (left <= 0 && timeout_us > 0) return 0;
            ms = left <= 0 ? 0 : (int)((left + 999) / 1000);
        }
        struct pollfd p = { lcm_get_fileno(l->lcm), POLLIN, 0 };
        int r = poll(&p, 1, ms);
        if (r < 0) {
            if (errno == EINTR) return 0;
            sb_seterr(b, "%s: poll: %s", b->name, strerror(errno));
            return -1;
        }
        if (r == 0) return 0;
        if (lcm_handle(l->lcm) != 0) {
            sb_seterr(b, "%s: lcm_handle failed", b->name);
            return -1;
        }
        /* (our own batches loop back and are dropped: keep reading while data is there) */
    }
    *f = l->q[l->head];
    *rx_ns = l->q_ns[l->head];
    l->head = (l->head + 1) % LCM_QUEUE;
    l->len--;
    return 1;
}

/* The FD layout's batches on their own channel; the classic channel is left, so that a
 * classic node on the same LCM group is not mixed in. */
static int lcm_enable_fd(sb_bus *b)
{
    lcm_impl *l = b->impl;
    if (l->fd) return 0;
    if (l->n_pending && b->ops->flush(b)) return -1;
    l->fd_sub = snake_rx_subscribe_canfd_batch(l->lcm, SB_LCM_FD_CHANNEL, on_fd_batch, l,
                                               &l->fd_rx, sb_name(b));
    if (!l->fd_sub) {
        sb_seterr(b, "%s: cannot subscribe to %s", b->name, SB_LCM_FD_CHANNEL);
        return -1;
    }
    snake_rx_set_queue_capacity(l->fd_sub, 1000);
    if (l->sub) snake_rx_unsubscribe(l->lcm, l->sub);
    l->sub = NULL;
    l->fd = 1;
    return 0;
}

static void lcm_close_bus(sb_bus *b)
{
    lcm_impl *l = b->impl;
    snake_rx_unsubscribe(l->lcm, l->fd_sub);
    if (l->sub) snake_rx_unsubscribe(l->lcm, l->sub);
    lcm_destroy(l->lcm);
    free(l);
}

/* (classic frames: sb_recv through lcm_recv_fd and sb_fd_to_classic) */
static const sb_ops lcm_ops = { lcm_send_frame, lcm_flush, NULL, lcm_close_bus,
                                lcm_enable_fd, lcm_send_fd, lcm_recv_fd, NULL, NULL };

struct _lcm_t *sb_lcm(sb_bus *b)
{
    sb_bus *inner = sb_fault_inner(b);
    if (!inner) inner = sb_fd_inner(b);
    if (inner) return sb_lcm(inner);
    return b->ops == &lcm_ops ? ((lcm_impl *)b->impl)->lcm : NULL;
}

const struct snake_rx_counts *sb_lcm_rx_counts(sb_bus *b)
{
    sb_bus *inner = sb_fault_inner(b);
    if (!inner) inner = sb_fd_inner(b);
    if (inner) return sb_lcm_rx_counts(inner);
    if (b->ops != &lcm_ops) return NULL;
    lcm_impl *l = b->impl;
    return l->fd ? &l->fd_rx : &l->rx; /* the channel in use */
}

sb_bus *sb_lcm_open(const char *url, char *err, size_t errlen)
{
    lcm_impl *l = calloc(1, sizeof *l);
    if (!l) {
        snprintf(err, errlen, "lcm:%s: out of memory", url);
        return NULL;
    }
    l->lcm = lcm_create(url);
    if (!l->lcm) {
        snprintf(err, errlen,
                 "lcm:%s: lcm_create failed (no multicast route? on one host: "
                 "`ip route add 239.255.76.67/32 dev lo` or add a default route)", url);
        free(l);
        return NULL;
    }
    /* A source tag unique per process: pid and the clock's nanoseconds. */
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    l->source = ((int64_t)getpid() << 32) ^ (int64_t)ts.tv_nsec ^ ((int64_t)ts.tv_sec << 20);
    char name[160];
    snprintf(name, sizeof name, "lcm:%s", url);
    sb_bus *b = sb_new(&lcm_ops, name, l);
    if (!b) {
        lcm_destroy(l->lcm);
        free(l);
        snprintf(err, errlen, "lcm:%s: out of memory", url);
        return NULL;
    }
    l->bus = b;
    l->sub = snake_rx_subscribe_can_batch(l->lcm, SB_LCM_CHANNEL, on_batch, l, &l->rx, sb_name(b));
    if (!l->sub) {
        snprintf(err, errlen, "lcm:%s: cannot subscribe to %s", url, SB_LCM_CHANNEL);
        sb_close(b);
        return NULL;
    }
    snake_rx_set_queue_capacity(l->sub, 1000);
    return b;
}
