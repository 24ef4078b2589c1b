/* sb_fault.c: the fault-injection layer (see sb_bus.h, sb_fault): wraps any backend and
 * does to the frames this end sends what a faulty bus or peer would, classic frames and,
 * on a backend switched to CAN FD (sb_enable_fd), FD frames alike. */
#include "sb_internal.h"

#include <errno.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define HIST 64      /* frames remembered for replays                         */
#define HELD 4096    /* frames held back (delayed, stalled) at once             */

/* A frame as it goes to the inner bus: classic (sb_send) or CAN FD (sb_send_fd); a
 * classic one keeps its 8 data bytes in data[0..7] and its DLC in len. */
typedef struct {
    sw_fdframe f;
    bool fd;
} wire_frame;

typedef struct {
    wire_frame f;
    int64_t due_ns;
} held_frame;

typedef struct {
    sb_bus *inner;
    sb_fault_spec s;
    uint64_t rng;
    int64_t t0;
    int64_t burst_until;
    wire_frame hist[HIST];
    uint64_t n_hist;
    held_frame held[HELD];
    size_t n_held;
    bool have_swap;       /* reorder: a frame waiting to go after the next one */
    wire_frame swap;
    sb_fault_counts n;
    int64_t (*clock)(void *); /* the time base (NULL: CLOCK_MONOTONIC), ns */
    void *clock_ctx;
} fault_impl;

static int64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static int64_t now_of(const fault_impl *x)
{
    return x->clock ? x->clock(x->clock_ctx) : mono_ns();
}

/* xorshift64*: small, seeded, the same sequence on every machine. */
static double uniform(fault_impl *x)
{
    x->rng ^= x->rng >> 12;
    x->rng ^= x->rng << 25;
    x->rng ^= x->rng >> 27;
    return (double)((x->rng * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}

static bool chance(fault_impl *x, double p)
{
    return p > 0.0 && uniform(x) < p;
}

/* ---- spec ----------------------------------------------------------------------- */

static int num(const char *key, const char *v, double lo, double hi, double *out, char *err,
               size_t errlen)
{
    char *end;
    errno = 0;
    double d = strtod(v, &end);
    if (errno || end == v || (*end && *end != ':' && *end != ',') || !(d >= lo && d <= hi)) {
        snprintf(err, errlen, "--faults: %s: \"%s\" is not a number in [%g, %g]", key, v, lo, hi);
        return -1;
    }
    *out = d;
    return 0;
}

/* "key=A" or "key=A:B" into a (and b when two). */
static int pair(const char *key, const char *v, double lo1, double hi1, double lo2, double hi2,
                bool two, double *a, double *b, char *err, size_t errlen)
{
    if (num(key, v, lo1, hi1, a, err, errlen)) return -1;
    const char *c = strchr(v, ':');
    const char *comma = strchr(v, ',');
    if (comma && c && c > comma) c = NULL;
    if (two) {
        if (!c) {
            snprintf(err, errlen, "--faults: %s needs two values (%s=A:B)", key, key);
            return -1;
        }
        return num(key, c + 1, lo2, hi2, b, err, errlen);
    }
    if (c) {
        snprintf(err, errlen, "--faults: %s takes one value", key);
        return -1;
    }
    return 0;
}

int sb_fault_parse(const char *spec, sb_fault_spec *s, char *err, size_t errlen)
{
    memset(s, 0, sizeof *s);
    s->seed = 1;
    s->kill_s = -1.0;
    s->stall_s = -1.0;
    const char *p = spec;
    if (!*p) {
        snprintf(err, errlen, "--faults: empty (e.g. drop=0.05,seed=1)");
        return -1;
    }
    while (*p) {
        const char *eq = strchr(p, '=');
        const char *comma = strchr(p, ',');
        if (!eq || (comma && comma < eq)) {
            snprintf(err, errlen, "--faults: \"%.*s\" is not key=value", comma ? (int)(comma - p) : (int)strlen(p), p);
            return -1;
        }
        size_t kl = (size_t)(eq - p);
        const char *v = eq + 1;
        double a = 0.0, b = 0.0;
        int r;
#define KEY(k) (kl == strlen(k) && !strncmp(p, k, kl))
        if (KEY("drop")) { r = pair("drop", v, 0, 1, 0, 0, false, &a, &b, err, errlen); s->drop = a; }
        else if (KEY("dup")) { r = pair("dup", v, 0, 1, 0, 0, false, &a, &b, err, errlen); s->dup = a; }
        else if (KEY("corrupt")) { r = pair("corrupt", v, 0, 1, 0, 0, false, &a, &b, err, errlen); s->corrupt = a; }
        else if (KEY("reorder")) { r = pair("reorder", v, 0, 1, 0, 0, false, &a, &b, err, errlen); s->reorder = a; }
        else if (KEY("delay")) { r = pair("delay", v, 0, 1, 0, 10, true, &a, &b, err, errlen); s->delay = a; s->delay_s = b; }
        else if (KEY("replay")) { r = pair("replay", v, 0, 1, 1, HIST, true, &a, &b, err, errlen); s->replay = a; s->replay_age = (int)b; }
        else if (KEY("burst")) { r = pair("burst", v, 0, 1, 0, 10, true, &a, &b, err, errlen); s->burst = a; s->burst_s = b; }
        else if (KEY("stall")) { r = pair("stall", v, 0, 1e6, 0, 1e6, true, &a, &b, err, errlen); s->stall_s = a; s->stall_len_s = b; }
        else if (KEY("kill")) { r = pair("kill", v, 0, 1e6, 0, 0, false, &a, &b, err, errlen); s->kill_s = a; }
        else if (KEY("seed")) { r = pair("seed", v, 0, 4294967295.0, 0, 0, false, &a, &b, err, errlen); s->seed = (uint64_t)a; }
        else {
            snprintf(err, errlen, "--faults: unknown fault \"%.*s\" (drop, burst, dup, delay, reorder, "
                     "corrupt, replay, stall, kill, seed)", (int)kl, p);
            return -1;
        }
#undef KEY
        if (r) return -1;
        p = comma ? comma + 1 : p + strlen(p);
    }
    return 0;
}

/* ---- the wrapper ---------------------------------------------------------------- */

static int hold(fault_impl *x, const wire_frame *f, int64_t due)
{
    if (x->n_held == HELD) {
        x->n.dropped++; /* the holding queue is full: lost */
        return 0;
    }
    x->held[x->n_held].f = *f;
    x->held[x->n_held].due_ns = due;
    x->n_held++;
    return 0;
}

/* A frame to the inner bus, the way it came. */
static int out(fault_impl *x, const wire_frame *w)
{
    if (w->fd) return sb_send_fd(x->inner, &w->f);
    sw_frame f;
    f.id = w->f.id;
    f.dlc = w->f.len;
    memcpy(f.data, w->f.data, sizeof f.data);
    return sb_send(x->inner, &f);
}

/* Frames whose time has come, in the order they were held. */
static int release(fault_impl *x, int64_t now)
{
    size_t k = 0;
    for (size_t i = 0; i < x->n_held; i++) {
        if (x->held[i].due_ns <= now) {
            if (out(x, &x->held[i].f)) return -1;
        } else {
            x->held[k++] = x->held[i];
        }
    }
    x->n_held = k;
    return 0;
}

/* The FD data length of DLC code c (ISO 11898-1). */
static uint8_t fd_len_of_code(unsigned c)
{
    static const uint8_t lens[16] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64 };
    return lens[c & 0x0Fu];
}

/* One bit flipped in what the bus carries of the frame.  Classic: the identifier, the DLC
 * or the 8 data bytes (a flip beyond the DLC changes nothing the receiver reads).  FD:
 * the identifier, the DLC code (the length becomes the code's) or the len data bytes. */
static void corrupt(fault_impl *x, wire_frame *w)
{
    sw_fdframe *g = &w->f;
    if (!w->fd) {
        int bit = (int)(uniform(x) * (11 + 4 + 64));
        if (bit < 11) g->id ^= (uint16_t)(1u << bit);
        else if (bit < 15) g->len = (uint8_t)((g->len ^ (1u << (bit - 11))) & 0x0Fu);
        else g->data[(bit - 15) / 8] ^= (uint8_t)(1u << ((bit - 15) % 8));
        if (g->len > 8) g->len = 8;
        return;
    }
    const int code = sw_fd_dlc_code(g->len);
    const int bit = (int)(uniform(x) * (11 + 4 + 8 * (int)g->len));
    if (bit < 11) {
        g->id ^= (uint16_t)(1u << bit);
    } else if (bit < 15) {
        unsigned c = (unsigned)(code < 0 ? 15 : code) ^ (1u << (bit - 11));
        if (!(g->flags & SW_FD_FDF) && c > 8) c = 8; /* a classic frame: DLC 9..15 means 8 */
        const uint8_t len = fd_len_of_code(c);
        if (len > g->len) memset(&g->data[g->len], 0, (size_t)(len - g->len)); /* the bytes the sender never wrote */
        g->len = len;
    } else {
        g->data[(bit - 15) / 8] ^= (uint8_t)(1u << ((bit - 15) % 8));
    }
}

static int inject(sb_bus *b, const wire_frame *w)
{
    fault_impl *x = b->impl;
    const int64_t now = now_of(x);
    const double t = (double)(now - x->t0) * 1e-9;
    x->n.frames++;
    x->hist[x->n_hist++ % HIST] = *w;
    if (x->s.kill_s >= 0.0 && t >= x->s.kill_s) {
        x->n.killed++;
        return 0; /* a dead peer sends nothing */
    }
    if (x->s.stall_s >= 0.0 && t >= x->s.stall_s && t < x->s.stall_s + x->s.stall_len_s) {
        x->n.stalled++; /* a stalled peer: its frames go out when it wakes */
        return hold(x, w, x->t0 + (int64_t)((x->s.stall_s + x->s.stall_len_s) * 1e9));
    }
    if (now < x->burst_until || chance(x, x->s.drop)) {
        x->n.dropped++;
        return 0;
    }
    wire_frame g = *w;
    if (chance(x, x->s.corrupt)) {
        corrupt(x, &g);
        x->n.corrupted++;
    }
    if (chance(x, x->s.delay)) {
        x->n.delayed++;
        return hold(x, &g, now + (int64_t)(x->s.delay_s * 1e9));
    }
    if (x->have_swap) {
        x->have_swap = false;
        if (out(x, &g) || out(x, &x->swap)) return -1;
    } else if (chance(x, x->s.reorder)) {
        x->n.reordered++;
        x->swap = g;
        x->have_swap = true;
    } else if (out(x, &g)) {
        return -1;
    }
    if (chance(x, x->s.dup)) {
        x->n.duplicated++;
        if (out(x, &g)) return -1;
    }
    if (x->s.replay_age > 0 && x->n_hist > (uint64_t)x->s.replay_age && chance(x, x->s.replay)) {
        x->n.replayed++;
        if (out(x, &x->hist[(x->n_hist - 1 - (uint64_t)x->s.replay_age) % HIST])) return -1;
    }
    return 0;
}

static int fault_send(sb_bus *b, const sw_frame *f)
{
    wire_frame w;
    memset(&w, 0, sizeof w);
    w.f.id = f->id;
    w.f.len = f->dlc;
    memcpy(w.f.data, f->data, sizeof f->data);
    if (inject(b, &w) == 0) return 0;
    sb_seterr(b, "%s", sb_error(((fault_impl *)b->impl)->inner));
    return -1;
}

static int fault_send_fd(sb_bus *b, const sw_fdframe *f)
{
    wire_frame w;
    w.f = *f;
    w.fd = true;
    if (w.f.len > SW_FD_MAX_LEN) w.f.len = SW_FD_MAX_LEN;
    if (inject(b, &w) == 0) return 0;
    sb_seterr(b, "%s", sb_error(((fault_impl *)b->impl)->inner));
    return -1;
}

static int fault_enable_fd(sb_bus *b)
{
    fault_impl *x = b->impl;
    if (sb_enable_fd(x->inner) == 0) return 0;
    sb_seterr(b, "%s", sb_error(x->inner));
    return -1;
}

static int fault_flush(sb_bus *b)
{
    fault_impl *x = b->impl;
    const int64_t now = now_of(x);
    if (x->have_swap) { /* a swapped frame does not wait beyond its period */
        x->have_swap = false;
        if (out(x, &x->swap)) goto fail;
    }
    if (release(x, now)) goto fail;
    /* a burst starts at a period boundary and takes every frame for burst_s */
    if (now >= x->burst_until && chance(x, x->s.burst)) {
        x->burst_until = now + (int64_t)(x->s.burst_s * 1e9);
        x->n.bursts++;
    }
    if (sb_flush(x->inner)) goto fail;
    return 0;
fail:
    sb_seterr(b, "%s", sb_error(x->inner));
    return -1;
}

/* Held frames due, then the inner bus's stats mirrored. */
static void before_recv(fault_impl *x)
{
    if (x->n_held && release(x, now_of(x)) == 0) (void)sb_flush(x->inner);
}

static void after_recv(sb_bus *b, fault_impl *x, int r)
{
    if (r < 0) sb_seterr(b, "%s", sb_error(x->inner));
    const sb_stats *in = sb_get_stats(x->inner);
    b->stats.rx_dropped = in->rx_dropped;
    b->stats.rx_stale_batches = in->rx_stale_batches;
    b->stats.tx_batches = in->tx_batches;
}

static int fault_recv(sb_bus *b, sw_frame *f, int64_t *rx_ns, int64_t timeout_us)
{
    fault_impl *x = b->impl;
    before_recv(x);
    int r = sb_recv_at(x->inner, f, rx_ns, timeout_us);
    after_recv(b, x, r);
    return r;
}

static int fault_recv_fd(sb_bus *b, sw_fdframe *f, int64_t *rx_ns, int64_t timeout_us)
{
    fault_impl *x = b->impl;
    before_recv(x);
    int r = sb_recv_fd_at(x->inner, f, rx_ns, timeout_us);
    after_recv(b, x, r);
    return r;
}

static void fault_close(sb_bus *b)
{
    fault_impl *x = b->impl;
    sb_close(x->inner);
    free(x);
}

static const sb_ops fault_ops = { fault_send, fault_flush, fault_recv, fault_close,
                                  fault_enable_fd, fault_send_fd, fault_recv_fd, NULL, NULL };

sb_bus *sb_fault_inner(sb_bus *b)
{
    return b && b->ops == &fault_ops ? ((fault_impl *)b->impl)->inner : NULL;
}

/* The fault wrapper of b: b itself, or the one under b's CAN FD layout; else NULL. */
static fault_impl *wrapper_of(const sb_bus *b)
{
    if (b && b->ops != &fault_ops) b = sb_fd_inner_const(b);
    return b && b->ops == &fault_ops ? b->impl : NULL;
}

sb_bus *sb_fault(sb_bus *inner, const char *spec, char *err, size_t errlen)
{
    fault_impl *x = calloc(1, sizeof *x);
    if (!x) {
        snprintf(err, errlen, "--faults: out of memory");
        sb_close(inner);
        return NULL;
    }
    if (sb_fault_parse(spec, &x->s, err, errlen)) {
        free(x);
        sb_close(inner);
        return NULL;
    }
    x->inner = inner;
    x->rng = x->s.seed * 0x9E3779B97F4A7C15ULL + 0x2545F4914F6CDD1DULL;
    if (!x->rng) x->rng = 1;
    x->t0 = mono_ns();
    char name[160];
    snprintf(name, sizeof name, "%.120s+faults", sb_name(inner));
    sb_bus *b = sb_new(&fault_ops, name, x);
    if (!b) {
        snprintf(err, errlen, "--faults: out of memory");
        sb_close(inner);
        free(x);
        return NULL;
    }
    return b;
}

void sb_fault_set_clock(sb_bus *b, int64_t (*now_ns)(void *ctx), void *ctx)
{
    fault_impl *x = wrapper_of(b);
    if (!x) return;
    x->clock = now_ns;
    x->clock_ctx = ctx;
    x->t0 = now_of(x);
    x->burst_until = x->t0;
}

bool sb_fault_silent(const sb_bus *b)
{
    const fault_impl *x = wrapper_of(b);
    if (!x) return false;
    const double t = (double)(now_of(x) - x->t0) * 1e-9;
    return (x->s.kill_s >= 0.0 && t >= x->s.kill_s) ||
           (x->s.stall_s >= 0.0 && t >= x->s.stall_s && t < x->s.stall_s + x->s.stall_len_s);
}

const sb_fault_counts *sb_fault_get_counts(const sb_bus *b)
{
    const fault_impl *x = wrapper_of(b);
    return x ? &x->n : NULL;
}
