/* sb_slcan.c: serial-line CAN backend ("slcan:DEVICE"), the host's end of a USB-CAN
 * adapter's slcan (Lawicel ASCII) protocol.
 *
 * DEVICE is a tty (a real adapter, /dev/ttyACM0 or /dev/ttyUSB0, a pty) set raw at
 * 115200 baud, or a unix stream socket path (qemu's -chardev socket,server=on: the
 * emulated board's UART).  On open: C (close, in case), S8 (1 Mbit/s), O (open); on
 * close: C.  Frames go out as "tIIILDD..\r"; received t lines are frames, T and r/R
 * lines (29-bit, remote) are passed on as identifier 0x7FF so that the receiver counts
 * them as unknown, the adapter's replies (CR, z, Z) are skipped, BEL is an error reply.
 * The same device a process opens here can instead be attached by slcand as slcanN
 * and used through can:slcanN. */
#define _DEFAULT_SOURCE /* cfmakeraw */
#include "sb_internal.h"

#include "snakebus/sb_rt.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#ifndef MSG_NOSIGNAL
#define MSG_NOSIGNAL 0
#endif

#define SLCAN_LINE 64

typedef struct {
    int fd;
    char rx[4096];      /* bytes read, not yet taken */
    size_t rx_len;
    char line[SLCAN_LINE];
    size_t line_len;
    int overflow;
    uint64_t bell;      /* BEL replies (the adapter refused a command or frame) */
    int64_t rx_ns;      /* the last read (sb_now_ns): the receive time of a line it ended */
} slcan_impl;

static int64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

/* send(MSG_NOSIGNAL) on a socket: a peer that went away is an error, not SIGPIPE */
static int write_all(int fd, const char *p, size_t n)
{
    while (n > 0) {
        ssize_t w = send(fd, p, n, MSG_NOSIGNAL);
        if (w < 0 && errno == ENOTSOCK) w = write(fd, p, n);
        if (w > 0) {
            p += w;
            n -= (size_t)w;
            continue;
        }
        if (w < 0 && (errno == EINTR || errno == EAGAIN)) {
            struct pollfd pf = { fd, POLLOUT, 0 };
            poll(&pf, 1, 100);
            continue;
        }
        return -1;
    }
    return 0;
}

static int hexv(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

static int hexn(const char *p, int n, unsigned long *v)
{
    unsigned long x = 0;
    for (int i = 0; i < n; i++) {
        int d = hexv(p[i]);
        if (d < 0) return -1;
        x = x << 4 | (unsigned long)d;
    }
    *v = x;
    return 0;
}

/* One line (without its CR).  1: *f is a frame; 0: a reply or noise, skipped; 2: BEL. */
static int parse_line(const char *l, size_t n, sw_frame *f)
{
    if (n == 0) return 0;
    if (l[0] == '\a') return 2;
    const int ext = l[0] == 'T' || l[0] == 'R', rtr = l[0] == 'r' || l[0] == 'R';
    if (l[0] != 't' && !ext && !rtr) return 0; /* z, Z, V.., N.., F.. replies */
    const int idw = ext ? 8 : 3;
    unsigned long id, dlc;
    if (n < (size_t)idw + 2 || hexn(l + 1, idw, &id) || hexn(l + 1 + idw, 1, &dlc) || dlc > 8)
        return 0;
    size_t need = (size_t)(1 + idw + 1) + (rtr ? 0 : 2 * dlc);
    if (n != need && n != need + 4) return 0; /* optional time stamp */
    memset(f, 0, sizeof *f);
    f->id = (uint16_t)(ext || rtr ? 0x7FF : id);
    f->dlc = (uint8_t)dlc;
    for (unsigned long i = 0; !rtr && i < dlc; i++) {
        unsigned long b;
        if (hexn(l + 1 + idw + 1 + 2 * i, 2, &b)) return 0;
        f->data[i] = (uint8_t)b;
    }
    return 1;
}

/* Reads what is there (waiting up to timeout_us, < 0 for ever).  1 bytes added, 0 none,
 * -1 error or end of file. */
static int fill(sb_bus *b, int64_t timeout_us)
{
    slcan_impl *s = b->impl;
    struct pollfd pf = { s->fd, POLLIN, 0 };
    int ms = timeout_us < 0 ? -1 : (int)((timeout_us + 999) / 1000);
    int r = poll(&pf, 1, ms);
    if (r < 0) {
        if (errno == EINTR) return 0;
        sb_seterr(b, "%s: poll: %s", b->name, strerror(errno));
        return -1;
    }
    if (r == 0) return 0;
    ssize_t n = read(s->fd, s->rx + s->rx_len, sizeof s->rx - s->rx_len);
    if (n < 0) {
        if (errno == EINTR || errno == EAGAIN) return 0;
        sb_seterr(b, "%s: read: %s", b->name, strerror(errno));
        return -1;
    }
    if (n == 0) {
        sb_seterr(b, "%s: the adapter closed the line", b->name);
        return -1;
    }
    s->rx_len += (size_t)n;
    /* a serial line has no kernel frame timestamp: a line's receive time is the read
     * that brought its last byte (the lines in the buffer are taken before the next read) */
    s->rx_ns = sb_now_ns();
    return 1;
}

/* Next complete line from the buffer: 1 frame, 2 BEL, 3 a reply (CR alone or text),
 * 0 no complete line yet. */
static int take_line(slcan_impl *s, sw_frame *f)
{
    size_t i = 0;
    int got = 0;
    while (i < s->rx_len && !got) {
        char c = s->rx[i++];
        if (c == '\r' || c == '\a' || c == '\n') {
            if (c == '\n' && s->line_len == 0) continue;
            if (c == '\a') {
                s->line_len = 0;
                s->overflow = 0;
                got = 2;
                break;
            }
            if (s->overflow) got = 3;
            else got = parse_line(s->line, s->line_len, f) == 1 ? 1 : 3;
            s->line_len = 0;
            s->overflow = 0;
        } else if (s->line_len < SLCAN_LINE) {
            s->line[s->line_len++] = c;
        } else {
            s->overflow = 1;
        }
    }
    memmove(s->rx, s->rx + i, s->rx_len - i);
    s->rx_len -= i;
    return got;
}

static int slcan_send(sb_bus *b, const sw_frame *f)
{
    slcan_impl *s = b->impl;
    static const char hex[] = "0123456789ABCDEF";
    char out[24];
    int n = 0;
    uint8_t dlc = f->dlc > 8 ? 8 : f->dlc;
    out[n++] = 't';
    out[n++] = hex[(f->id >> 8) & 7];
    out[n++] = hex[(f->id >> 4) & 15];
    out[n++] = hex[f->id & 15];
    out[n++] = (char)('0' + dlc);
    for (int i = 0; i < dlc; i++) {
        out[n++] = hex[f->data[i] >> 4];
        out[n++] = hex[f->data[i] & 15];
    }
    out[n++] = '\r';
    if (write_all(s->fd, out, (size_t)n)) {
        sb_seterr(b, "%s: write: %s", b->name, strerror(errno));
        return -1;
    }
    return 0;
}

static int slcan_recv(sb_bus *b, sw_frame *f, int64_t *rx_ns, int64_t timeout_us)
{
    slcan_impl *s = b->impl;
    int64_t end = timeout_us < 0 ? -1 : now_us() + timeout_us;
    for (;;) {
        int got = take_line(s, f);
        if (got == 1) {
            *rx_ns = s->rx_ns;
            return 1;
        }
        if (got == 2) {
            s->bell++;
            continue;
        }
        if (got == 3) continue;
        int64_t left = end < 0 ? -1 : end - now_us();
        if (end >= 0 && left < 0) left = 0;
        int r = fill(b, left);
        if (r < 0) return -1;
        if (r == 0 && end >= 0 && now_us() >= end) return 0;
        if (r == 0 && timeout_us == 0) return 0;
    }
}

static int command(sb_bus *b, const char *cmd);

static void slcan_close(sb_bus *b)
{
    slcan_impl *s = b->impl;
    /* close the channel and wait (up to 5 s) for the answer or the line's end: the
     * adapter has then taken every frame sent before, which a socket peer might
     * otherwise drop when it sees the hang-up first */
    (void)command(b, "C\r");
    close(s->fd);
    free(s);
}

static const sb_ops slcan_ops = { slcan_send, NULL, slcan_recv, slcan_close, NULL, NULL, NULL, NULL, NULL };

/* A command and its reply (CR or BEL) within wait_us; frames arriving meanwhile stay
 * queued.  0 CR, 1 BEL, -1 no reply or error. */
static int command_wait(sb_bus *b, const char *cmd, int64_t wait_us)
{
    slcan_impl *s = b->impl;
    if (write_all(s->fd, cmd, strlen(cmd))) return -1;
    int64_t end = now_us() + wait_us;
    size_t scan = 0;
    while (now_us() < end) {
        /* the reply is the first CR or BEL that ends an empty line */
        for (; scan < s->rx_len; scan++) {
            char c = s->rx[scan];
            if ((c == '\r' || c == '\a') && (scan == 0 || s->rx[scan - 1] == '\r' ||
                                             s->rx[scan - 1] == '\a' || s->rx[scan - 1] == '\n')) {
                memmove(s->rx + scan, s->rx + scan + 1, s->rx_len - scan - 1);
                s->rx_len--;
                return c == '\a';
            }
        }
        if (s->rx_len == sizeof s->rx) return -1;
        if (fill(b, end - now_us()) < 0) return -1;
    }
    return -1;
}

static int command(sb_bus *b, const char *cmd)
{
    return command_wait(b, cmd, 5000000);
}

sb_bus *sb_slcan_open(const char *dev, char *err, size_t errlen)
{
    struct stat st;
    if (stat(dev, &st) < 0) {
        snprintf(err, errlen, "slcan:%s: %s (a serial CAN adapter's tty, a pty, or the unix "
                 "socket of qemu's -chardev socket,path=...,server=on)", dev, strerror(errno));
        return NULL;
    }
    int fd;
    if (S_ISSOCK(st.st_mode)) {
        struct sockaddr_un a;
        memset(&a, 0, sizeof a);
        a.sun_family = AF_UNIX;
        if (strlen(dev) >= sizeof a.sun_path) {
            snprintf(err, errlen, "slcan:%s: socket path too long", dev);
            return NULL;
        }
        memcpy(a.sun_path, dev, strlen(dev));
        fd = socket(AF_UNIX, SOCK_STREAM, 0);
        if (fd < 0 || connect(fd, (struct sockaddr *)&a, sizeof a) < 0) {
            snprintf(err, errlen, "slcan:%s: connect: %s", dev, strerror(errno));
            if (fd >= 0) close(fd);
            return NULL;
        }
    } else if (S_ISCHR(st.st_mode)) {
        fd = open(dev, O_RDWR | O_NOCTTY);
        if (fd < 0) {
            snprintf(err, errlen, "slcan:%s: open: %s", dev, strerror(errno));
            return NULL;
        }
        struct termios t;
        if (tcgetattr(fd, &t) == 0) {
            cfmakeraw(&t);
            cfsetispeed(&t, B115200);
            cfsetospeed(&t, B115200);
            t.c_cflag |= CLOCAL | CREAD;
            tcsetattr(fd, TCSANOW, &t);
        }
    } else {
        snprintf(err, errlen, "slcan:%s: neither a tty nor a unix socket", dev);
        return NULL;
    }
    slcan_impl *s = calloc(1, sizeof *s);
    char name[160];
    snprintf(name, sizeof name, "slcan:%.150s", dev);
    sb_bus *b = s ? sb_new(&slcan_ops, name, s) : NULL;
    if (!b) {
        free(s);
        close(fd);
        snprintf(err, errlen, "slcan:%s: out of memory", dev);
        return NULL;
    }
    s->fd = fd;
    /* First an empty line until the adapter answers (10 tries, 0.5 s each): what it had
     * of a line is ended, and bytes sent while it was still starting (a UART that resets
     * its FIFO when it is set up) are not waited for.  C may be refused (BEL) when the
     * channel was closed already. */
    int rc = -1;
    for (int i = 0; i < 10 && rc < 0; i++) rc = command_wait(b, "\r", 500000) < 0 ? -1 : 0;
    if (rc == 0) {
        /* late answers to earlier tries: 0.2 s for them to come, then all dropped */
        int64_t until = now_us() + 200000;
        while (now_us() < until && s->rx_len < sizeof s->rx)
            if (fill(b, until - now_us()) < 0) break;
        s->rx_len = 0;
        s->line_len = 0;
        rc = command(b, "C\r") < 0 ? -1 : 0;
    }
    if (rc == 0) rc = command(b, "S8\r");
    if (rc == 0) rc = command(b, "O\r");
    if (rc != 0) {
        snprintf(err, errlen, "slcan:%s: the adapter %s (sent C, S8, O)", dev,
                 rc > 0 ? "refused a command" : "did not answer (5 s per command)");
        close(fd);
        free(s);
        free(b);
        return NULL;
    }
    return b;
}
