/* sb_bus.c: the bus interface, its spec parsing and the in-memory backend. */
#include "sb_internal.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "snakebus/sb_rt.h"

sb_bus *sb_new(const sb_ops *ops, const char *name, void *impl)
{
    sb_bus *b = calloc(1, sizeof *b);
    if (!b) return NULL;
    b->ops = ops;
    b->impl = impl;
    snprintf(b->name, sizeof b->name, "%s", name);
    return b;
}

void sb_seterr(sb_bus *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(b->err, sizeof b->err, fmt, ap);
    va_end(ap);
}

int sb_send(sb_bus *b, const sw_frame *f)
{
    int r = b->ops->send(b, f);
    if (r == 0 && !b->own_stats) {
        b->stats.tx_frames++;
        b->stats.tx_by_id[f->id & 0x7FF]++;
    }
    return r;
}

int sb_send_many(sb_bus *b, const sw_frame *f, int n)
{
    if (n <= 0) return 0;
    if (b->ops->send_many) {
        const int r = b->ops->send_many(b, f, n);
        if (r < 0) return -1;
        if (r == 0) {
            if (!b->own_stats) {
                b->stats.tx_frames += (uint64_t)n;
                for (int i = 0; i < n; i++) b->stats.tx_by_id[f[i].id & 0x7FF]++;
            }
            return 0;
        }
    }
    for (int i = 0; i < n; i++)
        if (sb_send(b, &f[i])) return -1;
    return 0;
}

int sb_flush(sb_bus *b) { return b->ops->flush ? b->ops->flush(b) : 0; }

static int64_t ns_of(const struct timespec *t)
{
    return (int64_t)t->tv_sec * 1000000000LL + t->tv_nsec;
}

int64_t sb_real_to_mono_ns(int64_t real_ns)
{
    /* the offset from a realtime reading between two monotonic ones (their midpoint),
     * the tightest of three tries: a process preempted between the readings would
     * otherwise shift the offset by the time it was away */
    int64_t off = 0, best = -1;
    for (int i = 0; i < 3; i++) {
        struct timespec m1, rt, m2;
        clock_gettime(CLOCK_MONOTONIC, &m1);
        clock_gettime(CLOCK_REALTIME, &rt);
        clock_gettime(CLOCK_MONOTONIC, &m2);
        const int64_t w = ns_of(&m2) - ns_of(&m1);
        if (best < 0 || w < best) {
            best = w;
            off = ns_of(&rt) - (ns_of(&m1) + w / 2);
        }
        if (w < 20000) break; /* within 20 us: good enough */
    }
    return real_ns - off;
}

int sb_recv_at(sb_bus *b, sw_frame *f, int64_t *rx_ns, int64_t timeout_us)
{
    int64_t t = 0;
    int r;
    if (b->ops->recv) {
        r = b->ops->recv(b, f, &t, timeout_us);
    } else {
        sw_fdframe g;
        r = b->ops->recv_fd(b, &g, &t, timeout_us);
        if (r == 1) sb_fd_to_classic(&g, f);
    }
    if (r == 1) {
        b->stats.rx_frames++;
        if (rx_ns) *rx_ns = t;
    }
    return r;
}

int sb_recv(sb_bus *b, sw_frame *f, int64_t timeout_us) { return sb_recv_at(b, f, NULL, timeout_us); }

int sb_recv_many(sb_bus *b, sw_frame *f, int64_t *rx_ns, int max)
{
    if (max <= 0) return 0;
    if (b->ops->recv_many) {
        const int k = b->ops->recv_many(b, f, rx_ns, max);
        if (k > 0) b->stats.rx_frames += (uint64_t)k;
        return k;
    }
    int k = 0;
    while (k < max) {
        const int r = sb_recv_at(b, &f[k], rx_ns ? &rx_ns[k] : NULL, 0);
        if (r == 1) {
            k++;
            continue;
        }
        if (r < 0 && k == 0) return -1;
        break; /* none left (or an error, reported by the next call) */
    }
    return k;
}

int sb_enable_fd(sb_bus *b)
{
    if (!b->ops->enable_fd) {
        sb_seterr(b, "%s carries classic CAN frames only, not the CAN FD layout (use can:IFACE "
                  "or the in-memory bus)", b->name);
        return -1;
    }
    return b->ops->enable_fd(b);
}

int sb_send_fd(sb_bus *b, const sw_fdframe *f)
{
    if (!b->ops->send_fd) {
        sb_seterr(b, "%s: no CAN FD", b->name);
        return -1;
    }
    int r = b->ops->send_fd(b, f);
    if (r == 0 && !b->own_stats) {
        b->stats.tx_frames++;
        b->stats.tx_by_id[f->id & 0x7FF]++;
    }
    return r;
}

int sb_recv_fd_at(sb_bus *b, sw_fdframe *f, int64_t *rx_ns, int64_t timeout_us)
{
    if (!b->ops->recv_fd) {
        sb_seterr(b, "%s: no CAN FD", b->name);
        return -1;
    }
    int64_t t = 0;
    int r = b->ops->recv_fd(b, f, &t, timeout_us);
    if (r == 1) {
        b->stats.rx_frames++;
        if (rx_ns) *rx_ns = t;
    }
    return r;
}

int sb_recv_fd(sb_bus *b, sw_fdframe *f, int64_t timeout_us)
{
    return sb_recv_fd_at(b, f, NULL, timeout_us);
}

const char *sb_error(const sb_bus *b) { return b->err; }
const char *sb_name(const sb_bus *b) { return b->name; }
const sb_stats *sb_get_stats(const sb_bus *b) { return &b->stats; }

void sb_close(sb_bus *b)
{
    if (!b) return;
    if (b->ops->close) b->ops->close(b);
    free(b);
}

/* ---- in-memory: two ends, a ring each way ----------------------------------------- */

typedef struct {
    sw_fdframe f; /* classic frames have flags 0 */
    int64_t t_ns; /* the sending end's clock at the send */
} mem_slot;

typedef struct {
    mem_slot *q;
    size_t cap, head, len;
    int refs;
    int fd; /* an FD frame was sent: slots may hold bytes past 8 */
} mem_ring;

typedef struct {
    mem_ring *in, *out;
    int64_t (*clock)(void *); /* the time stamped on sent frames (NULL: sb_now_ns) */
    void *clock_ctx;
} mem_end;

static int mem_send_fd(sb_bus *b, const sw_fdframe *f)
{
    mem_end *e = b->impl;
    mem_ring *r = e->out;
    if (r->len == r->cap) {
        sb_seterr(b, "%s: in-memory bus full (%zu frames)", b->name, r->cap);
        return -1;
    }
    size_t tail = r->head + r->len; /* < 2 cap: one wrap at most, no division */
    if (tail >= r->cap)
        tail -= r->cap;
    r->q[tail].f = *f;
    r->q[tail].t_ns = e->clock ? e->clock(e->clock_ctx) : sb_now_ns();
    r->len++;
    r->fd = 1;
    return 0;
}

/* dst[0..7] = the first n (<= 8) bytes of src, zeros after them. */
static void copy8(uint8_t *dst, const uint8_t *src, unsigned n)
{
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    uint64_t u;
    memcpy(&u, src, 8);
    if (n < 8) u &= ((uint64_t)1 << (8 * n)) - 1; /* byte i is bits 8i..8i+7 */
    memcpy(dst, &u, 8);
#else
    memset(dst, 0, 8);
    memcpy(dst, src, n);
#endif
}

static int mem_send(sb_bus *b, const sw_frame *f)
{
    mem_end *e = b->impl;
    mem_ring *r = e->out;
    if (r->fd || r->len == r->cap) {
        sw_fdframe g;
        sb_classic_to_fd(f, &g);
        return mem_send_fd(b, &g);
    }
    /* in place: classic frames only so far, so bytes 8.. of every slot are zero */
    size_t tail = r->head + r->len;
    if (tail >= r->cap)
        tail -= r->cap;
    mem_slot *sl = &r->q[tail];
    sl->f.id = f->id;
    sl->f.len = f->dlc > 8 ? 8 : f->dlc;
    sl->f.flags = 0;
    copy8(sl->f.data, f->data, sl->f.len);
    sl->t_ns = e->clock ? e->clock(e->clock_ctx) : sb_now_ns();
    r->len++;
    return 0;
}

static int mem_recv_fd(sb_bus *b, sw_fdframe *f, int64_t *rx_ns, int64_t timeout_us)
{
    (void)timeout_us; /* one process: nothing can arrive while waiting */
    mem_end *e = b->impl;
    mem_ring *r = e->in;
    if (r->len == 0) return 0;
    *f = r->q[r->head].f;
    *rx_ns = r->q[r->head].t_ns;
    if (++r->head == r->cap)
        r->head = 0;
    r->len--;
    return 1;
}

/* Frames sent in one call, in place as mem_send's, under one reading of the clock;
 * declined (1) when they do not all fit or the ring carries FD frames. */
static int mem_send_many(sb_bus *b, const sw_frame *f, int n)
{
    mem_end *e = b->impl;
    mem_ring *r = e->out;
    if (r->fd || r->cap - r->len < (size_t)n) return 1;
    const int64_t t = e->clock ? e->clock(e->clock_ctx) : sb_now_ns();
    const size_t cap = r->cap;
    mem_slot *q = r->q;
    size_t tail = r->head + r->len;
    if (tail >= cap)
        tail -= cap;
    for (int i = 0; i < n; i++) {
        mem_slot *sl = &q[tail];
        const uint8_t len = f[i].dlc > 8 ? 8 : f[i].dlc;
        sl->f.id = f[i].id;
        sl->f.len = len;
        sl->f.flags = 0;
        copy8(sl->f.data, f[i].data, len);
        sl->t_ns = t;
        if (++tail == cap)
            tail = 0;
    }
    r->len += (size_t)n;
    return 0;
}

/* The head slot as a classic frame, read in place (sb_fd_to_classic's result without the
 * copy of the slot); the ring must not be empty. */
static void mem_take(mem_ring *r, sw_frame *f, int64_t *rx_ns)
{
    const mem_slot *sl = &r->q[r->head];
    const sw_fdframe *g = &sl->f;
    const int big = g->len > 8;
    f->id = big ? 0x7FF : g->id;
    f->dlc = big ? 8 : g->len;
    copy8(f->data, g->data, f->dlc);
    if (rx_ns) *rx_ns = sl->t_ns;
    if (++r->head == r->cap)
        r->head = 0;
    r->len--;
}

static int mem_recv(sb_bus *b, sw_frame *f, int64_t *rx_ns, int64_t timeout_us)
{
    (void)timeout_us;
    mem_ring *r = ((mem_end *)b->impl)->in;
    if (r->len == 0) return 0;
    mem_take(r, f, rx_ns);
    return 1;
}

static int mem_recv_many(sb_bus *b, sw_frame *f, int64_t *rx_ns, int max)
{
    mem_ring *r = ((mem_end *)b->impl)->in;
    const int k = r->len < (size_t)max ? (int)r->len : max;
    if (r->fd) {
        for (int i = 0; i < k; i++) mem_take(r, &f[i], rx_ns ? &rx_ns[i] : NULL);
        return k;
    }
    /* classic frames only: every slot's bytes past its length are zero (mem_send) */
    const size_t cap = r->cap;
    const mem_slot *q = r->q;
    size_t head = r->head;
    for (int i = 0; i < k; i++) {
        const mem_slot *sl = &q[head];
        f[i].id = sl->f.id;
        f[i].dlc = sl->f.len;
        memcpy(f[i].data, sl->f.data, 8);
        if (rx_ns) rx_ns[i] = sl->t_ns;
        if (++head == cap)
            head = 0;
    }
    r->head = head;
    r->len -= (size_t)k;
    return k;
}

static int mem_enable_fd(sb_bus *b)
{
    (void)b;
    return 0;
}

static void ring_unref(mem_ring *r)
{
    if (r && --r->refs == 0) {
        free(r->q);
        free(r);
    }
}

static void mem_close(sb_bus *b)
{
    mem_end *e = b->impl;
    ring_unref(e->in);
    ring_unref(e->out);
    free(e);
}

static const sb_ops mem_ops = { mem_send, NULL, mem_recv, mem_close, mem_enable_fd,
                                mem_send_fd, mem_recv_fd, mem_send_many, mem_recv_many };

void sb_mem_set_clock(sb_bus *b, int64_t (*now_ns)(void *ctx), void *ctx)
{
    if (!b || b->ops != &mem_ops) return;
    mem_end *e = b->impl;
    e->clock = now_ns;
    e->clock_ctx = ctx;
}

static mem_ring *ring_new(size_t cap)
{
    mem_ring *r = calloc(1, sizeof *r);
    if (!r) return NULL;
    r->q = calloc(cap, sizeof *r->q);
    if (!r->q) {
        free(r);
        return NULL;
    }
    r->cap = cap;
    r->refs = 2;
    return r;
}

int sb_mem_pair(sb_bus **a, sb_bus **b, size_t capacity)
{
    *a = *b = NULL;
    mem_ring *ab = ring_new(capacity), *ba = ring_new(capacity);
    mem_end *ea = calloc(1, sizeof *ea), *eb = calloc(1, sizeof *eb);
    sb_bus *x = ea ? sb_new(&mem_ops, "mem", ea) : NULL;
    sb_bus *y = eb ? sb_new(&mem_ops, "mem", eb) : NULL;
    if (!ab || !ba || !x || !y) {
        for (mem_ring **r = (mem_ring *[]){ ab, ba }, **e = r + 2; r < e; r++)
            if (*r) {
                free((*r)->q);
                free(*r);
            }
        free(ea);
        free(eb);
        free(x);
        free(y);
        return -1;
    }
    /* each end writes the other's ring and reads its own; a ring lives while both ends do */
    ea->out = ab;
    ea->in = ba;
    eb->out = ba;
    eb->in = ab;
    *a = x;
    *b = y;
    return 0;
}
