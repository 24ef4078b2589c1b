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
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>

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

static int can_recv_fd(sb_bus *b, sw_fdframe *f, int64_t timeout_us)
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
        ssize_t n = read(c->fd, &cf, sizeof cf);
        if (n < 0) {
            if (errno == EINTR || errno == EAGAIN) return 0;
            sb_seterr(b, "%s: read: %s", b->name, strerror(errno));
            return -1;
        }
        if (n != (ssize_t)CANFD_MTU && n != (ssize_t)CAN_MTU) continue;
        memset(f, 0, sizeof *f);
        const int fd = n == (ssize_t)CANFD_MTU;
        const unsigned max = fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
        f->len = cf.len > max ? (uint8_t)max : cf.len;
        f->flags = fd ? (uint8_t)(SW_FD_FDF | ((cf.flags & CANFD_BRS) ? SW_FD_BRS : 0)) : 0;
        /* not an 11-bit data frame: an identifier no table has (0x7FF) */
        f->id = (cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG))
                    ? 0x7FF : (uint16_t)(cf.can_id & CAN_SFF_MASK);
        memcpy(f->data, cf.data, f->len);
        return 1;
    }
}

static int can_recv_fd(sb_bus *b, sw_fdframe *f, int64_t timeout_us);

static int can_recv(sb_bus *b, sw_frame *f, int64_t timeout_us)
{
    can_impl *c = b->impl;
    if (c->canfd) {
        /* an FD socket: read either size, hand over what a classic frame can hold */
        sw_fdframe g;
        int r = can_recv_fd(b, &g, timeout_us);
        if (r != 1) return r;
        memset(f, 0, sizeof *f);
        f->id = g.len > 8 ? 0x7FF : g.id;
        f->dlc = g.len > 8 ? 8 : g.len;
        memcpy(f->data, g.data, f->dlc);
        return 1;
    }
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
        struct can_frame cf;
        ssize_t n = read(c->fd, &cf, sizeof cf);
        if (n < 0) {
            if (errno == EINTR || errno == EAGAIN) return 0;
            sb_seterr(b, "%s: read: %s", b->name, strerror(errno));
            return -1;
        }
        if (n != (ssize_t)sizeof cf) continue; /* (FD frames come only after enable_fd) */
        if (cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) {
            /* not an 11-bit data frame: pass it on as an unknown identifier so that the
             * receiver counts it (0x7FF+1 never matches the table) */
            f->id = 0x7FF;
            f->dlc = cf.can_dlc > 8 ? 8 : cf.can_dlc;
            memcpy(f->data, cf.data, 8);
            return 1;
        }
        f->id = (uint16_t)(cf.can_id & CAN_SFF_MASK);
        f->dlc = cf.can_dlc > 8 ? 8 : cf.can_dlc;
        memset(f->data, 0, sizeof f->data);
        memcpy(f->data, cf.data, f->dlc);
        return 1;
    }
}

static void can_close(sb_bus *b)
{
    can_impl *c = b->impl;
    close(c->fd);
    free(c);
}

static const sb_ops can_ops = { can_send, NULL, can_recv, can_close,
                                can_enable_fd, can_send_fd, can_recv_fd };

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
