/* wire_codec.c: the C codec as a filter, for the DBC cross-check (test_dbc.sh).
 *   wire-codec encode   stdin: "MSG Sig=value ..."   stdout: "ID DLC HEX"
 *   wire-codec decode   stdin: "ID DLC HEX"          stdout: "ok MSG Sig=value ..." or "reject N"
 *   wire-codec fd-encode  stdin: "MSG Sig=value ..."   stdout: "ID LEN HEX"   (packed frames)
 *   wire-codec fd-decode  stdin: "ID LEN HEX"          stdout: "ok MSG Sig=value ..." or "reject N"
 * Message and signal names are those of wire/snake.dbc (5 joints), for fd-* those of
 * wire/snake_fd.dbc's packed frames (15 joints). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snakewire/sw_fd.h"
#include "snakewire/sw_wire.h"

#define NJ 5

static double get(const char *line, const char *sig)
{
    char key[64];
    snprintf(key, sizeof key, " %s=", sig);
    const char *p = strstr(line, key);
    if (!p) {
        fprintf(stderr, "wire-codec: signal %s missing in: %s\n", sig, line);
        exit(2);
    }
    return strtod(p + strlen(key), NULL);
}

static void print_frame(const sw_frame *f)
{
    printf("%03X %u ", f->id, f->dlc);
    for (int i = 0; i < f->dlc; i++)
        printf("%02X", f->data[i]);
    printf("\n");
}

static int encode(const char *line)
{
    char name[64];
    if (sscanf(line, "%63s", name) != 1)
        return -1;
    sw_tx tx;
    sw_tx_init(&tx);
    /* The alive counter comes from the line: advance tx to it. */
    sw_frame f;
    int alive = (int)get(line, "Alive");
    static const char *tel[] = { "Heading", "HeadingCmd", "Speed", "SpeedCmd", "GammaC",
                                 "OmegaC", "PhiRef1", "PhiRef2", "PhiRef3", "PhiRef4", "PhiRef5" };
    for (int k = 0; k <= alive; k++) {
        if (!strcmp(name, "NAV_CMD"))
            sw_pack_nav_cmd(&tx, &f, (float)get(line, "HeadingCmd"), (float)get(line, "SpeedCmd"),
                            (uint8_t)get(line, "Flags"));
        else if (!strcmp(name, "SYNC"))
            sw_pack_sync_flags(&tx, &f, (uint16_t)get(line, "Step"), (uint8_t)get(line, "Flags"));
        else if (!strcmp(name, "TORQUE_CMD_A")) {
            float t[3] = { (float)get(line, "Tau1"), (float)get(line, "Tau2"), (float)get(line, "Tau3") };
            sw_pack_torque(&tx, &f, 0, t, 3);
        } else if (!strcmp(name, "TORQUE_CMD_B")) {
            float t[2] = { (float)get(line, "Tau4"), (float)get(line, "Tau5") };
            sw_pack_torque(&tx, &f, 1, t, 2);
        } else if (!strcmp(name, "CTRL_STATUS"))
            sw_pack_status(&tx, &f, (uint8_t)get(line, "Mode"), (uint8_t)get(line, "Faults"),
                           (uint16_t)get(line, "StepEcho"));
        else if (!strcmp(name, "CTRL_REJECTS")) {
            sw_counts c = { 0, (uint32_t)get(line, "RejUnknownId"), (uint32_t)get(line, "RejLength"),
                            (uint32_t)get(line, "RejCrc"), (uint32_t)get(line, "RejCounter"),
                            (uint32_t)get(line, "RejRange") };
            sw_pack_rejects(&tx, &f, &c);
        } else if (!strcmp(name, "IMU"))
            sw_pack_imu(&tx, &f, (float)get(line, "Yaw"), (float)get(line, "YawRate"));
        else if (!strcmp(name, "BODY_VEL"))
            sw_pack_body_vel(&tx, &f, (float)get(line, "Vx"), (float)get(line, "Vy"));
        else if (!strncmp(name, "JOINT_STATE_", 12))
            sw_pack_joint(&tx, &f, (uint8_t)(atoi(name + 12) - 1), (float)get(line, "Angle"),
                          (float)get(line, "Rate"));
        else if (!strcmp(name, "CTRL_TELEM")) {
            int i = (int)get(line, "Index");
            sw_pack_telem(&tx, &f, (uint8_t)i, (float)get(line, tel[i < 11 && i >= 0 ? i : 0]));
        } else {
            fprintf(stderr, "wire-codec: unknown message %s\n", name);
            return -1;
        }
    }
    print_frame(&f);
    return 0;
}

static int decode(const char *line)
{
    unsigned id, dlc;
    char hex[40];
    if (sscanf(line, "%x %u %39s", &id, &dlc, hex) != 3 || dlc > 8 || strlen(hex) != 2 * dlc)
        return -1;
    sw_frame f = { .id = (uint16_t)id, .dlc = (uint8_t)dlc };
    for (unsigned i = 0; i < dlc && i < sizeof f.data; i++) {
        unsigned b;
        sscanf(hex + 2 * i, "%2x", &b);
        f.data[i] = (uint8_t)b;
    }
    sw_rx rx;
    sw_rx_init(&rx);
    sw_msg m;
    sw_result r = sw_rx_accept(&rx, &f, NJ, &m);
    if (r != SW_OK) {
        printf("reject %d\n", (int)r);
        return 0;
    }
    static const char *tel[] = { "Heading", "HeadingCmd", "Speed", "SpeedCmd", "GammaC",
                                 "OmegaC", "PhiRef1", "PhiRef2", "PhiRef3", "PhiRef4", "PhiRef5" };
    switch (m.type) {
    case SW_T_NAV_CMD:
        printf("ok NAV_CMD HeadingCmd=%.9g SpeedCmd=%.9g Flags=%u\n", m.u.nav.heading, m.u.nav.speed, m.u.nav.flags);
        break;
    case SW_T_SYNC: printf("ok SYNC Step=%u Flags=%u\n", m.u.sync.step, m.u.sync.flags); break;
    case SW_T_TORQUE:
        if (m.index == 0)
            printf("ok TORQUE_CMD_A Tau1=%.9g Tau2=%.9g Tau3=%.9g\n", m.u.torque.tau[0], m.u.torque.tau[1], m.u.torque.tau[2]);
        else
            printf("ok TORQUE_CMD_B Tau4=%.9g Tau5=%.9g\n", m.u.torque.tau[0], m.u.torque.tau[1]);
        break;
    case SW_T_STATUS:
        printf("ok CTRL_STATUS Mode=%u Faults=%u StepEcho=%u\n", m.u.status.mode, m.u.status.faults, m.u.status.step);
        break;
    case SW_T_REJECTS:
        printf("ok CTRL_REJECTS RejLength=%u RejUnknownId=%u RejCrc=%u RejCounter=%u RejRange=%u\n",
               m.u.rejects.length, m.u.rejects.unknown_id, m.u.rejects.crc, m.u.rejects.counter, m.u.rejects.range);
        break;
    case SW_T_IMU: printf("ok IMU Yaw=%.9g YawRate=%.9g\n", m.u.imu.yaw, m.u.imu.rate); break;
    case SW_T_BODY_VEL: printf("ok BODY_VEL Vx=%.9g Vy=%.9g\n", m.u.vel.vx, m.u.vel.vy); break;
    case SW_T_JOINT:
        printf("ok JOINT_STATE_%u Angle=%.9g Rate=%.9g\n", m.index + 1, m.u.joint.angle, m.u.joint.rate);
        break;
    case SW_T_TELEM: printf("ok CTRL_TELEM Index=%u %s=%.9g\n", m.index, tel[m.index], m.u.telem.value); break;
    }
    return 0;
}

#define NJ_FD 15 /* joints of wire/snake_fd.dbc's 16-link robot */

static int fd_encode(const char *line)
{
    char name[64], key[32];
    if (sscanf(line, "%63s", name) != 1 || strlen(name) < 2)
        return -1;
    const uint8_t g = (uint8_t)(name[strlen(name) - 1] - 'A');
    sw_fd_tx tx;
    sw_fd_tx_init(&tx);
    sw_fdframe f;
    float a[30], b[30];
    const int joints = !strncmp(name, "JOINT_STATES_FD_", 16);
    if (!joints && strncmp(name, "TORQUE_CMD_FD_", 14)) {
        fprintf(stderr, "wire-codec: unknown message %s\n", name);
        return -1;
    }
    const int per = joints ? 15 : 30, first = g * per;
    const int k = NJ_FD - first < per ? NJ_FD - first : per;
    for (int i = 0; i < k; i++) {
        snprintf(key, sizeof key, joints ? "Angle%d" : "Tau%d", first + i + 1);
        a[i] = (float)get(line, key);
        snprintf(key, sizeof key, "Rate%d", first + i + 1);
        b[i] = joints ? (float)get(line, key) : 0.0f;
    }
    const int alive = (int)get(line, "Alive");
    for (int n = 0; n <= alive; n++) {
        if (joints) sw_fd_pack_joints(&tx, &f, g, a, b, (uint8_t)k);
        else sw_fd_pack_torque(&tx, &f, g, a, (uint8_t)k);
    }
    printf("%03X %u ", f.id, f.len);
    for (int i = 0; i < f.len; i++) printf("%02X", f.data[i]);
    printf("\n");
    return 0;
}

static int fd_decode(const char *line)
{
    unsigned id, len;
    char hex[140];
    if (sscanf(line, "%x %u %139s", &id, &len, hex) != 3 || len > 64 || strlen(hex) != 2 * len)
        return -1;
    sw_fdframe f = { .id = (uint16_t)id, .len = (uint8_t)len, .flags = SW_FD_FDF | SW_FD_BRS };
    for (unsigned i = 0; i < len; i++) {
        unsigned v;
        sscanf(hex + 2 * i, "%2x", &v);
        f.data[i] = (uint8_t)v;
    }
    sw_fd_rx rx;
    sw_fd_rx_init(&rx);
    sw_fdmsg m;
    sw_result r = sw_fd_rx_accept(&rx, &f, NJ_FD, &m);
    if (r != SW_OK) {
        printf("reject %d\n", (int)r);
        return 0;
    }
    printf("ok %s_%c Alive=%u", m.type == SW_FD_T_JOINTS ? "JOINT_STATES_FD" : "TORQUE_CMD_FD",
           'A' + m.group, m.counter);
    for (int i = 0; i < m.n; i++) {
        if (m.type == SW_FD_T_JOINTS)
            printf(" Angle%d=%.9g Rate%d=%.9g", m.first + i + 1, m.a[i], m.first + i + 1, m.b[i]);
        else
            printf(" Tau%d=%.9g", m.first + i + 1, m.a[i]);
    }
    printf("\n");
    return 0;
}

int main(int argc, char **argv)
{
    static const char *modes[] = { "encode", "decode", "fd-encode", "fd-decode" };
    int mode = -1;
    for (int i = 0; argc == 2 && i < 4; i++)
        if (!strcmp(argv[1], modes[i])) mode = i;
    if (mode < 0) {
        fprintf(stderr, "usage: wire-codec encode|decode|fd-encode|fd-decode < lines\n");
        return 2;
    }
    int (*const fn[4])(const char *) = { encode, decode, fd_encode, fd_decode };
    char line[1024];
    int lineno = 0;
    while (fgets(line, sizeof line, stdin)) {
        lineno++;
        line[strcspn(line, "\n")] = ' ';
        if (fn[mode](line) != 0) {
            fprintf(stderr, "wire-codec: stdin:%d: bad line\n", lineno);
            return 2;
        }
    }
    return 0;
}
