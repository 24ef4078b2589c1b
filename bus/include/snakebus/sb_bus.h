/* sb_bus.h: one CAN bus interface, three backends (host port of the controller).
 *
 *   in-memory   sb_mem_pair: two ends in one process (snake-run); no daemon, no root
 *   can:IFACE   SocketCAN raw socket (vcan0, can0)
 *   slcan:DEV   serial-line CAN (Lawicel ASCII) on a tty or a unix socket (a USB-CAN
 *               adapter, an emulated board's UART)
 *   lcm[:URL]   the frames of a period as one snake.can_batch_t on channel SNAKE_CAN
 *               (CAN FD: snake.canfd_batch_t on SNAKE_CANFD);
 *               URL is udpm://239.255.76.67:7667?ttl=0 (the default) or memq://
 *
 * Every backend carries exactly the codec's frames (wire/); a node does not
 * receive its own frames.  sb_send queues or writes a frame, sb_flush ends the period
 * (LCM publishes the batch; CAN and memory have nothing to do), sb_recv takes one frame.
 */
#ifndef SB_BUS_H
#define SB_BUS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "snakewire/sw_fd.h"
#include "snakewire/sw_wire.h"

typedef struct sb_bus sb_bus;

typedef struct {
    uint64_t tx_frames, rx_frames; /* frames sent and received                  */
    uint64_t tx_batches;           /* LCM batches published                      */
    uint64_t rx_dropped;           /* frames lost in this end (queue full, gaps)  */
    uint64_t rx_stale_batches;     /* LCM: replayed or late batches dropped whole */
    uint64_t tx_by_id[0x800];      /* frames sent per identifier                  */
} sb_stats;

/* Opens "can:IFACE", "slcan:DEVICE" or "lcm" / "lcm:URL".  NULL with a one-line message saying what
 * to do (create vcan0, run make test-vm, use the ttl=0 URL) on failure. */
sb_bus *sb_open(const char *spec, char *err, size_t errlen);
/* Checks the syntax of a spec (and the LCM URL rule) without opening anything: 0, or -1
 * with a message (a usage error). */
int sb_check_spec(const char *spec, char *err, size_t errlen);
/* Two connected in-memory ends, queue capacity in frames each way. */
int sb_mem_pair(sb_bus **a, sb_bus **b, size_t capacity);
/* The clock an in-memory end stamps the frames it sends with (ns; default sb_now_ns), e.g.
 * a simulation's time: the receive time sb_recv_at gives at the other end.  b: an end of
 * sb_mem_pair itself (not a wrapper); others: nothing. */
void sb_mem_set_clock(sb_bus *b, int64_t (*now_ns)(void *ctx), void *ctx);

int sb_send(sb_bus *b, const sw_frame *f);  /* 0, or -1 (sb_error) */
int sb_flush(sb_bus *b);                    /* 0, or -1            */
/* The n frames f[0..n-1] in order, as n calls of sb_send (0, or -1 at the first failure,
 * sb_error); the in-memory bus takes them in one pass and stamps them with one reading of
 * its clock. */
int sb_send_many(sb_bus *b, const sw_frame *f, int n);
/* The frames that are there now (no wait), at most max, into f[0..] and, when rx_ns is not
 * NULL, their receive times into rx_ns[0..], as sb_recv_at would give them one by one:
 * the count (0: none), or -1 on an error before the first (sb_error). */
int sb_recv_many(sb_bus *b, sw_frame *f, int64_t *rx_ns, int max);
/* One frame: 1 got one, 0 none within timeout_us (0: do not wait; < 0: wait for ever),
 * -1 error (sb_error). */
int sb_recv(sb_bus *b, sw_frame *f, int64_t timeout_us);
/* sb_recv, and the frame's receive time in *rx_ns (when rx_ns is not NULL): when the
 * transport took the frame in, not when it is read, in ns on sb_now_ns's clock
 * (CLOCK_MONOTONIC, sb_rt.h).  can: the kernel's receive timestamp (SO_TIMESTAMPNS);
 * lcm: the batch's recv_utime (udpm: the kernel's SO_TIMESTAMP, in LCM 1.3.1 only on a
 * receive buffer's first use, then its receive thread's read; memq: the publish);
 * slcan: the read that brought the line's last byte; in-memory: the sending end's clock
 * at the send (sb_mem_set_clock).  Kernel and LCM stamps are CLOCK_REALTIME, moved to
 * the monotonic clock by the two clocks' offset at the read. */
int sb_recv_at(sb_bus *b, sw_frame *f, int64_t *rx_ns, int64_t timeout_us);
const char *sb_error(const sb_bus *b);

/* CAN FD frames (sw_fd.h) on a backend that carries them (in-memory, LCM, can:IFACE with an
 * interface of MTU 72; not slcan): sb_enable_fd first (can: CAN_RAW_FD_FRAMES and the MTU check;
 * -1 with a message saying what to do), then sb_send_fd / sb_recv_fd as sb_send /
 * sb_recv.  A classic frame received by sb_recv_fd has flags 0. */
int sb_enable_fd(sb_bus *b);
int sb_send_fd(sb_bus *b, const sw_fdframe *f);
int sb_recv_fd(sb_bus *b, sw_fdframe *f, int64_t timeout_us);
int sb_recv_fd_at(sb_bus *b, sw_fdframe *f, int64_t *rx_ns, int64_t timeout_us); /* as sb_recv_at */

/* The CAN FD layout (docs/wire.md, "CAN FD layout") over inner, which must carry FD
 * frames (it owns inner from then on; NULL, inner closed, with a message otherwise).
 * Above it the nodes speak the classic frames; on inner, the joint states and torque
 * commands of a period travel packed (sw_fd_pack_*), as their groups complete, every
 * other frame as an FD frame of the same bytes.  A packed frame received is checked
 * (sw_fd_rx_accept): a rejected one is counted and dropped, an accepted one is handed up
 * as the classic frames it stands for, protected afresh by this end.  tx_by_id counts
 * the frames on inner (FD identifiers). */
sb_bus *sb_fd_layout(sb_bus *inner, uint8_t n_joints, char *err, size_t errlen);
/* The FD layout's receive counts of a bus made by sb_fd_layout, else NULL. */
const sw_counts *sb_fd_get_counts(const sb_bus *b);
const char *sb_name(const sb_bus *b);       /* "mem", "can:vcan0", "lcm:udpm://..." */
const sb_stats *sb_get_stats(const sb_bus *b);
void sb_close(sb_bus *b);

/* Fault injection (bus/src/sb_fault.c): sb_fault wraps any backend (it owns inner from
 * then on) and does to the frames this end sends what a faulty bus or peer would, seeded
 * (the same spec and frames give the same faults), to classic frames (sb_send) and CAN FD
 * frames (sb_send_fd, after sb_enable_fd, which it passes on: the CAN FD layout goes over
 * it, sb_fd_layout(sb_fault(transport))).  SPEC is comma-separated key=value:
 *   drop=P         each frame lost with probability P
 *   burst=P:S      at each period's end, with probability P, every frame lost for S s
 *   dup=P          a frame sent twice
 *   delay=P:S      a frame held back S s (sent after later ones: reordered, late)
 *   reorder=P      a frame swapped with the next one
 *   corrupt=P      one bit flipped in the identifier, DLC or data (classic: the 8 data
 *                  bytes; FD: the DLC code, the length becoming the code's, and the
 *                  frame's len bytes)
 *   replay=P:N     after a frame, the frame sent N frames before it again (N <= 64)
 *   stall=T:S      from T s after opening, frames held for S s, then sent at once (a
 *                  process stopped and resumed)
 *   kill=T         from T s on nothing is sent (a dead peer)
 *   seed=N         the random sequence (default 1)
 * Times are the monotonic clock since sb_fault. docs/faults.md. */
typedef struct {
    double drop, burst, burst_s, dup, delay, delay_s, reorder, corrupt, replay;
    int replay_age;
    double stall_s, stall_len_s, kill_s; /* < 0: none */
    uint64_t seed;
} sb_fault_spec;
typedef struct {
    uint64_t frames;     /* frames given to send                     */
    uint64_t dropped, bursts, duplicated, delayed, reordered, corrupted, replayed;
    uint64_t stalled, killed; /* frames held by the stall, not sent after kill */
} sb_fault_counts;
/* 0, or -1 with a one-line message naming the bad key or value. */
int sb_fault_parse(const char *spec, sb_fault_spec *s, char *err, size_t errlen);
/* NULL (inner closed) with a message on a bad spec or no memory. */
sb_bus *sb_fault(sb_bus *inner, const char *spec, char *err, size_t errlen);
/* The injected-fault counts of a bus made by sb_fault (or of the CAN FD layout over one),
 * else NULL; the same for the two below. */
const sb_fault_counts *sb_fault_get_counts(const sb_bus *b);
/* The time base of a bus made by sb_fault (others: nothing): now_ns(ctx) in ns instead of
 * CLOCK_MONOTONIC, e.g. a simulation's time, so that a run's faults do not depend on the
 * host's speed; the fault times (stall, kill) count from this call. */
void sb_fault_set_clock(sb_bus *b, int64_t (*now_ns)(void *ctx), void *ctx);
/* True while a bus made by sb_fault is stalled or killed (stall=T:S, kill=T): a process
 * that does not send then, stopped or dead, does not read either.  False for others. */
bool sb_fault_silent(const sb_bus *b);

/* The LCM handle of an lcm bus (for typed host messages), NULL for other backends. */
struct _lcm_t;
struct _lcm_t *sb_lcm(sb_bus *b);
/* What an lcm bus refused of the SNAKE_CAN batches it received (snakelcm/lcm_rx.h: malformed
 * or with impossible frame fields; counted by reason, never queued), NULL for other backends. */
struct snake_rx_counts;
const struct snake_rx_counts *sb_lcm_rx_counts(sb_bus *b);

/* The LCM URL allowed for spec "lcm[:URL]": NULL with a message when URL is not the
 * ttl=0 multicast default or memq://. */
const char *sb_lcm_url(const char *spec, char *err, size_t errlen);

#define SB_LCM_DEFAULT_URL "udpm://239.255.76.67:7667?ttl=0"
#define SB_LCM_CHANNEL "SNAKE_CAN"
#define SB_LCM_FD_CHANNEL "SNAKE_CANFD" /* the CAN FD layout's batches (snake.canfd_batch_t) */

#endif
