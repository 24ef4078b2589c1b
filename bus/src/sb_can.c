/* sb_can.c: SocketCAN raw-socket backend ("can:IFACE"). */
#define _DEFAULT_SOURCE /* struct ifreq, IFF_UP (net/if.h) */
#include "sb_internal.h"

#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/sockios.h> /* SIOCGSTAMPNS */

/* What to do when the interface is not there, for the interface the user named (a virtual
 * bus for tests; a real adapter is configured with its bit rate instead). */
#define HOWTO_FMT "create it with `ip link add dev %s type vcan && ip link set up %s` (root, " \
                  "a kernel with the vcan module; a real adapter: `ip link set %s up type can " \
                  "bitrate 1000000`), or run the VM tests with `make test-vm`"

typedef struct {
    int fd;
    int canfd;          /* CAN_RAW_FD_FRAMES is on: reads return CAN_MTU or CANFD_MTU bytes */
    char iface[IFNAMSIZ];
} can_impl;

/* Writes one frame of n bytes (struct can_frame or canfd_frame), waiting for room. */
static int can_write(sb_bus *b, const void *cf, size_t n)
{
    can_impl *c = b->impl;
    for (int tries = 0; tries < 100; tries++) {
        ssize_t w = write(c->fd, cf, n);
        if (w == (ssize_t)n) return 0;
        if (w < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EINTR)) {
            struct pollfd p = { c->fd, POLLOUT, 0 };
            poll(&p, 1, 1);
            continue;
        }
        sb_seterr(b, "%s: write: %s", b->name, w < 0 ? strerror(errno) : "short write");
        return -1;
    }
    sb_seterr(b, "%s: write: transmit queue stayed full", b->name);
    return -1;
}

static int can_send(sb_bus *b, const sw_frame *f)
{
    can_impl *c = b->impl;
    (void)c;
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->id & CAN_SFF_MASK;
    cf.can_dlc = f->dlc;
    memcpy(cf.data, f->data, f->dlc);
    /* transmit queue full: can_write waits for room (a 1 Mbit/s bus drains a frame in ~0.1 ms) */
    return can_write(b, &cf, sizeof cf);
}

static int can_enable_fd(sb_bus *b)
{
    can_impl *c = b->impl;
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    memcpy(ifr.ifr_name, c->iface, strlen(c->iface));
    if (ioctl(c->fd, SIOCGIFMTU, &ifr) < 0) {
        sb_seterr(b, "%s: SIOCGIFMTU: %s", b->name, strerror(errno));
        return -1;
    }
    if (ifr.ifr_mtu != CANFD_MTU) {
        sb_seterr(b, "%s: the interface has MTU %d and carries no CAN FD frames (the CAN FD "
                  "layout needs MTU %d): `ip link set %s mtu %d` (vcan), or a CAN FD adapter "
                  "`ip link set %s up type can bitrate 1000000 dbitrate 5000000 fd on`",
                  b->name, ifr.ifr_mtu, (int)CANFD_MTU, c->iface, (int)CANFD_MTU, c->iface);
        return -1;
    }
    int on = 1;
    if (setsockopt(c->fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) {
        sb_seterr(b, "%s: setsockopt(CAN_RAW_FD_FRAMES): %s", b->name, strerror(errno));
        return -1;
    }
    c->canfd = 1;
    return 0;
}

static int can_send_fd(sb_bus *b, const sw_fdframe *f)
{
    if (!(f->flags & SW_FD_FDF)) {
        sw_frame g;
        memset(&g, 0, sizeof g);
        g.id = f->id;
        g.dlc = f->len > 8 ? 8 : f->len;
        memcpy(g.data, f->data, g.dlc);
        return can_send(b, &g);
    }
    struct canfd_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->id & CAN_SFF_MASK;
    cf.len = f->len > CANFD_MAX_DLEN ? CANFD_MAX_DLEN : f->len;
    cf.flags = (f->flags & SW_FD_BRS) ? CANFD_BRS : 0;
    memcpy(cf.data, f->data, cf.len);
    return can_write(b, &cf, CANFD_MTU);
}

/* The kernel's receive time of the message just read (SCM_TIMESTAMPNS, asked for with
 * SO_TIMESTAMPNS at open; SIOCGSTAMPNS if the message had none), CLOCK_REALTIME ns; -1
 * when the kernel gave none. */
static int64_t rx_stamp(int fd, struct msghdr *m)
{
    for (struct cmsghdr *c = CMSG_FIRSTHDR(m); c; c = CMSG_NXTHDR(m, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS &&
            c->cmsg_len >= CMSG_LEN(sizeof(struct timespec))) {
            struct timespec ts;
            memcpy(&ts, CMSG_DATA(c), sizeof ts);
            return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
        }
    }
#ifdef SIOCGSTAMPNS
    struct timespec ts;
    if (ioctl(fd, SIOCGSTAMPNS, &ts) == 0) return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
#else
    (void)fd;
#endif
    return -1;
}

/* One frame, classic (CAN_MTU bytes) or, once enable_fd, FD (CANFD_MTU), with the
 * kernel's receive time. */
static int can_recv_fd(sb_bus *b, sw_fdframe *f, int64_t *rx_ns, int64_t timeout_us)
{
    can_impl *c = b->impl;
    for (;;) {
        struct pollfd p = { c->fd, POLLIN, 0 };
        int ms = timeout_us < 0 ? -1 : (int)((timeout_us + 999) / 1000);
        int r = poll(&p, 1, ms);
        if (r < 0) {
            if (errno == EINTR) return 0;
            sb_seterr(b, "%s: poll: %s", b->name, strerror(errno));
            return -1;
        }
        if (r == 0) return 0;
        struct canfd_frame cf;
        struct iovec iov = { &cf, sizeof cf };
        union {
            char buf[CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(3 * sizeof(struct timespec))];
            struct cmsghdr align;
        } ctl;
        struct msghdr m;
        memset(&m, 0, sizeof m);
        m.msg_iov = &iov;
        m.msg_iovlen = 1;
        m.msg_control = ctl.buf;
        m.msg_controllen = sizeof ctl.buf;
        ssize_t n = recvmsg(c->fd, &m, 0);
        if (n < 0) {
            if (errno == EINTR || errno == EAGAIN) return 0;
            sb_seterr(b, "%s: read: %s", b->name, strerror(errno));
            return -1;
        }
        /* (FD frames come only after enable_fd) */
        if (n != (ssize_t)CANFD_MTU && n != (ssize_t)CAN_MTU) continue;
        const int64_t t = rx_stamp(c->fd, &m);
        if (t < 0) {
            sb_seterr(b, "%s: the kernel gave no receive timestamp (SO_TIMESTAMPNS)", b->name);
            return -1;
        }
        *rx_ns = sb_real_to_mono_ns(t);
        memset(f, 0, sizeof *f);
        const int fd = n == (ssize_t)CANFD_MTU;
        const unsigned max = fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
        f->len = cf.len > max ? (uint8_t)max : cf.len;
        f->flags = fd ? (uint8_t)(SW_FD_FDF | ((cf.flags & CANFD_BRS) ? SW_FD_BRS : 0)) : 0;
        /* not an 11-bit data frame (extended, remote or error frame): an identifier no
         * table has (0x7FF), so that the receiver counts it */
        f->id = (cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG))
                    ? 0x7FF : (uint16_t)(cf.can_id & CAN_SFF_MASK);
        memcpy(f->data, cf.data, f->len);
        return 1;
    }
}

static void can_close(sb_bus *b)
{
    can_impl *c = b->impl;
    close(c->fd);
    free(c);
}

/* (classic frames: sb_recv through can_recv_fd and sb_fd_to_classic; a classic socket
 * reads CAN_MTU bytes into the canfd_frame, whose first 16 bytes are a can_frame) */
static const sb_ops can_ops = { can_send, NULL, NULL, can_close,
                                can_enable_fd, can_send_fd, can_recv_fd, NULL, NULL };

sb_bus *sb_can_open(const char *iface, char *err, size_t errlen)
{
    if (strlen(iface) >= IFNAMSIZ) {
        snprintf(err, errlen, "can:%s: interface name longer than %d characters", iface,
                 IFNAMSIZ - 1);
        return NULL;
    }
    int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        if (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT)
            snprintf(err, errlen,
                     "can:%s: this kernel has no SocketCAN (socket(AF_CAN): %s); on a kernel "
                     "with CAN, " HOWTO_FMT, iface, strerror(errno), iface, iface, iface);
        else
            snprintf(err, errlen, "can:%s: socket(AF_CAN): %s", iface, strerror(errno));
        return NULL;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    memcpy(ifr.ifr_name, iface, strlen(iface));
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
        snprintf(err, errlen, "can:%s: no such CAN interface (%s); " HOWTO_FMT, iface,
                 strerror(errno), iface, iface, iface);
        close(fd);
        return NULL;
    }
    int index = ifr.ifr_ifindex;
    if (ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && !(ifr.ifr_flags & IFF_UP)) {
        snprintf(err, errlen, "can:%s: interface is down; bring it up with `ip link set up %s`",
                 iface, iface);
        close(fd);
        return NULL;
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = index;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        snprintf(err, errlen, "can:%s: bind: %s", iface, strerror(errno));
        close(fd);
        return NULL;
    }
    /* A large receive buffer: a lockstep peer may send a whole period before we read. */
    int rcv = 1 << 20;
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcv, sizeof rcv);
    /* every frame with the kernel's receive time (sb_recv_at): a frame read late, after a
     * stall, is known as old */
    int on = 1;
    if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) < 0) {
        snprintf(err, errlen, "can:%s: setsockopt(SO_TIMESTAMPNS): %s", iface, strerror(errno));
        close(fd);
        return NULL;
    }
    can_impl *c = malloc(sizeof *c);
    char name[64];
    snprintf(name, sizeof name, "can:%s", iface);
    sb_bus *b = c ? sb_new(&can_ops, name, c) : NULL;
    if (!b) {
        free(c);
        close(fd);
        snprintf(err, errlen, "can:%s: out of memory", iface);
        return NULL;
    }
    c->fd = fd;
    c->canfd = 0;
    snprintf(c->iface, sizeof c->iface, "%s", iface);
    return b;
}
