/* snake-canframe: make and read the protocol's CAN frames in can-utils' text form.
 *   snake-canframe nav --heading RAD --speed M/S [--counter N] [--start] [--stop]
 *       prints a NAV_CMD frame for cansend, e.g. "010#..."
 *   snake-canframe decode [--links N] [FRAME ...]
 *       decodes frames given as arguments or read from stdin, as "ID#HEX" or candump -L
 *       lines "(time) iface ID#HEX"; every frame passes the receiver's full check
 *       (identifier, length, CRC, alive counter per identifier, range) and is printed
 *       with its verdict; a last line counts the verdicts.  Exit 0 when all were
 *       accepted, 1 when some were rejected, 2 on bad input.
 *   snake-canframe dbc [--links N] [--fd]
 *       prints the DBC of the protocol for an N-link robot, from the codec's table
 *       (wire/snake.dbc is the output for 6 links); --fd: the CAN FD layout's
 *       (wire/snake_fd.dbc is the output for 16 links). */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "snakewire/sw_fd.h"
#include "snakewire/sw_wire.h"

static void usage(FILE *f)
{
    fputs("Usage: snake-canframe nav --heading RAD --speed M/S [--counter N] [--start] [--stop]\n"
          "       snake-canframe decode [--links N] [--quiet] [FRAME ...]   (FRAME: ID#HEX; stdin if none)\n"
          "       snake-canframe dbc [--links N] [--fd]  the DBC for an N-link robot (default 6);\n"
          "                                      --fd: of the CAN FD layout\n"
          "Makes NAV_CMD frames for cansend and decodes the snake robot's frames (docs/wire.md).\n"
          "  -q, --quiet     decode: no totals line (the exit status tells)\n"
          "  -h, --help      this text\n"
          "  --version       print the program's name and version\n"
          "Examples:\n"
          "  cansend vcan0 $(snake-canframe nav --heading 1.0 --speed 0.1 --start)\n"
          "  candump -L vcan0 | snake-canframe decode\n"
          "  snake-canframe decode 010#8D10E803E803\n",
          f);
}

/* A number in [lo, hi] for option --opt; exits 2 with the one-line error. */
static double num(const char *opt, const char *s, double lo, double hi)
{
    char flag[32];
    double v;
    snprintf(flag, sizeof flag, "--%s", opt);
    if (cli_number(flag, s, lo, hi, &v)) exit(CLI_EXIT_USAGE);
    return v;
}

/* A whole number in [lo, hi] for option --opt; exits 2 with the one-line error. */
static int whole(const char *opt, const char *s, long lo, long hi)
{
    char flag[32];
    long v;
    snprintf(flag, sizeof flag, "--%s", opt);
    if (cli_int(flag, s, lo, hi, &v)) exit(CLI_EXIT_USAGE);
    return (int)v;
}

static const char *verdict[] = { "ok", "unknown-id", "length", "crc", "counter", "range" };

static int hexval(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* A classic frame in cansend/candump -L form, ID#HEX: the identifier 1 to 3 hex digits
 * (11 bits, no sign, no 0x), then 0 to 8 bytes as pairs of hex digits, then the end of the
 * text or of the line.  In a candump -L line the frame is the last field.  0, or -1. */
static int parse_frame(const char *text, sw_frame *f)
{
    const char *hash = strchr(text, '#');
    if (!hash) return -1;
    const char *id_start = hash;
    while (id_start > text && id_start[-1] != ' ') id_start--;
    unsigned long id = 0;
    int digits = 0;
    for (const char *p = id_start; p < hash; p++, digits++) {
        int v = hexval(*p);
        if (v < 0 || digits == 3) return -1;
        id = id * 16 + (unsigned long)v;
    }
    if (digits == 0 || id > 0x7FF) return -1;
    memset(f, 0, sizeof *f);
    f->id = (uint16_t)id;
    const char *h = hash + 1;
    while (hexval(h[0]) >= 0) {
        int hi = hexval(h[0]), lo = hexval(h[1]);
        if (lo < 0 || f->dlc == 8) return -1; /* an odd nibble, or more than 8 bytes */
        f->data[f->dlc++] = (uint8_t)(hi * 16 + lo);
        h += 2;
    }
    while (*h == '\n' || *h == '\r') h++;
    return *h ? -1 : 0; /* nothing may follow the data */
}

static int decode_one(sw_rx *rx, uint8_t nj, const char *text, unsigned long *n)
{
    sw_frame f;
    if (parse_frame(text, &f)) return -1;
    unsigned long id = f.id;
    sw_msg m;
    sw_result r = sw_rx_accept(rx, &f, nj, &m);
    n[r]++;
    printf("%03lX %s", id, verdict[r]);
    if (r == SW_OK) {
        printf(" ctr=%u", m.counter);
        switch (m.type) {
        case SW_T_NAV_CMD: printf(" NAV_CMD heading=%.4f speed=%.4f flags=%u", m.u.nav.heading, m.u.nav.speed, m.u.nav.flags); break;
        case SW_T_SYNC: printf(" SYNC step=%u flags=%u", m.u.sync.step, m.u.sync.flags); break;
        case SW_T_TORQUE:
            printf(" TORQUE_CMD group=%u", m.index);
            for (int i = 0; i < m.u.torque.n; i++) printf(" tau%d=%.4f", m.index * 3 + i + 1, m.u.torque.tau[i]);
            break;
        case SW_T_STATUS: printf(" CTRL_STATUS mode=%u faults=0x%02X step=%u", m.u.status.mode, m.u.status.faults, m.u.status.step); break;
        case SW_T_REJECTS:
            printf(" CTRL_REJECTS length=%u unknown_id=%u crc=%u counter=%u range=%u", m.u.rejects.length,
                   m.u.rejects.unknown_id, m.u.rejects.crc, m.u.rejects.counter, m.u.rejects.range);
            break;
        case SW_T_IMU: printf(" IMU yaw=%.4f rate=%.3f", m.u.imu.yaw, m.u.imu.rate); break;
        case SW_T_BODY_VEL: printf(" BODY_VEL vx=%.4f vy=%.4f", m.u.vel.vx, m.u.vel.vy); break;
        case SW_T_JOINT: printf(" JOINT_STATE_%d angle=%.4f rate=%.3f", m.index + 1, m.u.joint.angle, m.u.joint.rate); break;
        case SW_T_TELEM: printf(" CTRL_TELEM index=%u value=%.9g", m.index, m.u.telem.value); break;
        }
    }
    putchar('\n');
    return 0;
}


/* ---- the DBC, from the codec's own table -------------------------------------------- */

static void e2e(const char *rx, const char *flags, int flags_max)
{
    printf(" SG_ CRC : 0|8@1+ (1,0) [0|255] \"\" %s\n", rx);
    printf(" SG_ Alive : 8|4@1+ (1,0) [0|15] \"\" %s\n", rx);
    if (flags) printf(" SG_ %s : 12|4@1+ (1,0) [0|%d] \"\" %s\n", flags, flags_max, rx);
}

/* The packed frames of the CAN FD layout (sw_fd.h): CRC-16 and counter, then the joints. */
static void fd_e2e(const char *rx)
{
    printf(" SG_ CRC16 : 0|16@1+ (1,0) [0|65535] \"\" %s\n", rx);
    printf(" SG_ Alive : 16|4@1+ (1,0) [0|15] \"\" %s\n", rx);
}

static void print_fd_torque(int nj)
{
    for (int g = 0; g < sw_fd_torque_groups((uint8_t)nj); g++) {
        unsigned id = SW_FD_ID_TORQUE_BASE + (unsigned)g;
        printf("BO_ %u TORQUE_CMD_FD_%c: %u CTRL\n", id, 'A' + g, sw_fd_packed_len((uint16_t)id, (uint8_t)nj));
        fd_e2e("PLANT");
        for (int i = 0; i < (int)SW_FD_TORQUE_PER_FRAME && 30 * g + i < nj; i++)
            printf(" SG_ Tau%d : %d|16@1- (0.0001,0) [-3|3] \"N.m\" PLANT\n", 30 * g + i + 1, 24 + 16 * i);
        printf("\n");
    }
}

static void print_fd_joints(int nj)
{
    for (int g = 0; g < sw_fd_joint_groups((uint8_t)nj); g++) {
        unsigned id = SW_FD_ID_JOINTS_BASE + (unsigned)g;
        printf("BO_ %u JOINT_STATES_FD_%c: %u PLANT\n", id, 'A' + g, sw_fd_packed_len((uint16_t)id, (uint8_t)nj));
        fd_e2e("CTRL");
        for (int i = 0; i < (int)SW_FD_JOINTS_PER_FRAME && 15 * g + i < nj; i++)
            printf(" SG_ Angle%d : %d|16@1- (0.0001,0) [-3.1416|3.1416] \"rad\" CTRL\n"
                   " SG_ Rate%d : %d|16@1- (0.001,0) [-30|30] \"rad/s\" CTRL\n",
                   15 * g + i + 1, 24 + 32 * i, 15 * g + i + 1, 40 + 32 * i);
        printf("\n");
    }
}

/* The frame attributes of a CAN FD DBC as cantools and CANdb++ read them: every frame an
 * FD frame (VFrameFormat 14, StandardCAN_FD) with the bit-rate switch. */
static void print_fd_attributes(int nj)
{
    unsigned ids[8 + SW_FD_SLOTS];
    int n = 0;
    ids[n++] = SW_ID_NAV_CMD;
    ids[n++] = SW_ID_SYNC;
    for (int g = 0; g < sw_fd_torque_groups((uint8_t)nj); g++) ids[n++] = SW_FD_ID_TORQUE_BASE + (unsigned)g;
    ids[n++] = SW_ID_STATUS;
    ids[n++] = SW_ID_REJECTS;
    ids[n++] = SW_ID_IMU;
    ids[n++] = SW_ID_BODY_VEL;
    for (int g = 0; g < sw_fd_joint_groups((uint8_t)nj); g++) ids[n++] = SW_FD_ID_JOINTS_BASE + (unsigned)g;
    ids[n++] = SW_ID_TELEM;
    printf("BA_DEF_ BO_  \"VFrameFormat\" ENUM  \"StandardCAN\",\"ExtendedCAN\",\"reserved\",\"J1939PG\","
           "\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\","
           "\"reserved\",\"reserved\",\"reserved\",\"StandardCAN_FD\",\"ExtendedCAN_FD\";\n");
    printf("BA_DEF_ BO_  \"CANFD_BRS\" ENUM  \"0\",\"1\";\n");
    printf("BA_DEF_  \"BusType\" STRING ;\n");
    printf("BA_DEF_  \"Baudrate\" INT 0 10485760;\n");
    printf("BA_DEF_  \"BaudrateCANFD\" INT 0 16000000;\n");
    printf("BA_DEF_DEF_  \"VFrameFormat\" \"StandardCAN\";\n");
    printf("BA_DEF_DEF_  \"CANFD_BRS\" \"1\";\n");
    printf("BA_DEF_DEF_  \"BusType\" \"CAN FD\";\n");
    printf("BA_DEF_DEF_  \"Baudrate\" 1000000;\n");
    printf("BA_DEF_DEF_  \"BaudrateCANFD\" 5000000;\n");
    printf("BA_ \"BusType\" \"CAN FD\";\n");
    printf("BA_ \"Baudrate\" 1000000;\n");
    printf("BA_ \"BaudrateCANFD\" 5000000;\n");
    for (int i = 0; i < n; i++) printf("BA_ \"VFrameFormat\" BO_ %u 14;\n", ids[i]);
    for (int i = 0; i < n; i++) printf("BA_ \"CANFD_BRS\" BO_ %u 1;\n", ids[i]);
}

/* snake.dbc for a robot of n_links links; for 6 links it is wire/snake.dbc.  fd: the
 * CAN FD layout's (packed joint and torque frames, FD attributes). */
static void print_dbc(int n_links, int fd)
{
    int nj = n_links - 1, groups = sw_torque_groups((uint8_t)nj);
    static const char *tel[] = { "Heading", "HeadingCmd", "Speed", "SpeedCmd", "GammaC", "OmegaC" };
    static const char *tel_unit[] = { "rad", "rad", "m/s", "m/s", "rad", "rad/s" };
    static const char *rej[] = { "RejLength", "RejUnknownId", "RejCrc", "RejCounter", "RejRange" };
    printf("VERSION \"\"\n\n\nNS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tSIG_VALTYPE_\n\nBS_:\n\n"
           "BU_: PLANT CTRL NAV\n\n");
    printf("BO_ %u NAV_CMD: %d NAV\n", SW_ID_NAV_CMD, SW_DLC_NAV_CMD);
    e2e("CTRL", "Flags", 3);
    printf(" SG_ HeadingCmd : 16|16@1- (0.001,0) [-32|32] \"rad\" CTRL\n"
           " SG_ SpeedCmd : 32|16@1- (0.0001,0) [0|1] \"m/s\" CTRL\n\n");
    printf("BO_ %u SYNC: %d PLANT\n", SW_ID_SYNC, SW_DLC_SYNC);
    e2e("CTRL", "Flags", 3);
    printf(" SG_ Step : 16|16@1+ (1,0) [0|65535] \"\" CTRL\n\n");
    if (fd) print_fd_torque(nj);
    for (int g = 0; !fd && g < groups; g++) {
        int k = nj - 3 * g > 3 ? 3 : nj - 3 * g;
        printf("BO_ %u TORQUE_CMD_%c: %d CTRL\n", SW_ID_TORQUE_BASE + (unsigned)g, 'A' + g, 2 + 2 * k);
        e2e("PLANT", NULL, 0);
        for (int i = 0; i < k; i++)
            printf(" SG_ Tau%d : %d|16@1- (0.0001,0) [-3|3] \"N.m\" PLANT\n", 3 * g + i + 1, 16 + 16 * i);
        printf("\n");
    }
    printf("BO_ %u CTRL_STATUS: %d CTRL\n", SW_ID_STATUS, SW_DLC_STATUS);
    e2e("PLANT,NAV", NULL, 0);
    printf(" SG_ Mode : 16|8@1+ (1,0) [0|2] \"\" PLANT,NAV\n"
           " SG_ Faults : 24|8@1+ (1,0) [0|255] \"\" PLANT,NAV\n"
           " SG_ StepEcho : 32|16@1+ (1,0) [0|65535] \"\" PLANT,NAV\n\n");
    printf("BO_ %u CTRL_REJECTS: %d CTRL\n", SW_ID_REJECTS, SW_DLC_REJECTS);
    e2e("PLANT,NAV", NULL, 0);
    for (int i = 0; i < 5; i++)
        printf(" SG_ %s : %d|8@1+ (1,0) [0|255] \"\" PLANT,NAV\n", rej[i], 16 + 8 * i);
    printf("\n");
    printf("BO_ %u IMU: %d PLANT\n", SW_ID_IMU, SW_DLC_IMU);
    e2e("CTRL", NULL, 0);
    printf(" SG_ Yaw : 16|16@1- (9.58737992428526e-05,0) [-3.14159265358979|3.14149677979054] \"rad\" CTRL\n"
           " SG_ YawRate : 32|16@1- (0.001,0) [-30|30] \"rad/s\" CTRL\n\n");
    printf("BO_ %u BODY_VEL: %d PLANT\n", SW_ID_BODY_VEL, SW_DLC_BODY_VEL);
    e2e("CTRL", NULL, 0);
    printf(" SG_ Vx : 16|16@1- (0.0001,0) [-3|3] \"m/s\" CTRL\n"
           " SG_ Vy : 32|16@1- (0.0001,0) [-3|3] \"m/s\" CTRL\n\n");
    if (fd) print_fd_joints(nj);
    for (int j = 0; !fd && j < nj; j++) {
        printf("BO_ %u JOINT_STATE_%d: %d PLANT\n", SW_ID_JOINT_BASE + (unsigned)j, j + 1, SW_DLC_JOINT);
        e2e("CTRL", NULL, 0);
        printf(" SG_ Angle : 16|16@1- (0.0001,0) [-3.1416|3.1416] \"rad\" CTRL\n"
               " SG_ Rate : 32|16@1- (0.001,0) [-30|30] \"rad/s\" CTRL\n\n");
    }
    printf("BO_ %u CTRL_TELEM: %d CTRL\n", SW_ID_TELEM, SW_DLC_TELEM);
    e2e("PLANT", NULL, 0);
    printf(" SG_ Index M : 16|8@1+ (1,0) [0|%d] \"\" PLANT\n", SW_TEL_COUNT(nj) - 1);
    for (int i = 0; i < SW_TEL_COUNT(nj); i++) {
        char name[32];
        if (i < SW_TEL_PHI_REF) snprintf(name, sizeof name, "%s", tel[i]);
        else snprintf(name, sizeof name, "PhiRef%d", i - SW_TEL_PHI_REF + 1);
        printf(" SG_ %s m%d : 24|32@1- (1,0) [-3.4e+38|3.4e+38] \"%s\" PLANT\n", name, i,
               i < SW_TEL_PHI_REF ? tel_unit[i] : "rad");
    }
    printf("\n\n");
    printf("CM_ BO_ %u \"Navigation command: desired heading (not wrapped) and forward speed. Flags bit0 start, bit1 stop.\";\n", SW_ID_NAV_CMD);
    printf("CM_ BO_ %u \"End of the sensor frames of plant step k (low 16 bits). Flags bit0: the run is over, no step k follows; bit1: the period carried a NAV_CMD (a lockstep controller waits for it).\";\n", SW_ID_SYNC);
    for (int g = 0; !fd && g < groups; g++) {
        int k = nj - 3 * g > 3 ? 3 : nj - 3 * g;
        printf("CM_ BO_ %u \"Torque commands, joints %d..%d.\";\n", SW_ID_TORQUE_BASE + (unsigned)g, 3 * g + 1, 3 * g + k);
    }
    for (int g = 0; fd && g < sw_fd_torque_groups((uint8_t)nj); g++)
        printf("CM_ BO_ %u \"Torque commands, joints %d..%d (CAN FD, packed).\";\n", SW_FD_ID_TORQUE_BASE + (unsigned)g,
               30 * g + 1, 30 * g + 30 < nj ? 30 * g + 30 : nj);
    printf("CM_ BO_ %u \"Controller heartbeat: mode, fault bits, step of the sensor data the torques were computed from.\";\n", SW_ID_STATUS);
    printf("CM_ BO_ %u \"Rejected-frame counters by kind, saturating at 255; sent at 10 Hz.\";\n", SW_ID_REJECTS);
    printf("CM_ BO_ %u \"IMU on the robot: absolute yaw of its link (binary angle, wraps) and yaw rate.\";\n", SW_ID_IMU);
    printf("CM_ BO_ %u \"Centre-of-mass velocity, world frame.\";\n", SW_ID_BODY_VEL);
    for (int j = 0; !fd && j < nj; j++)
        printf("CM_ BO_ %u \"Joint node %d: joint angle phi_%d = theta_%d - theta_%d and its rate.\";\n",
               SW_ID_JOINT_BASE + (unsigned)j, j + 1, j + 1, j + 1, j + 2);
    for (int g = 0; fd && g < sw_fd_joint_groups((uint8_t)nj); g++)
        printf("CM_ BO_ %u \"Joint segment node %c: angles phi_i = theta_i - theta_i+1 and rates of joints %d..%d (CAN FD, packed).\";\n",
               SW_FD_ID_JOINTS_BASE + (unsigned)g, 'A' + g, 15 * g + 1, 15 * g + 15 < nj ? 15 * g + 15 : nj);
    printf("CM_ BO_ %u \"Controller internal signals for the log (float32), multiplexed by Index; lockstep runs only.\";\n", SW_ID_TELEM);
    printf("CM_ SG_ %u CRC \"CRC-8 SAE J1850 (poly 0x1D, init 0xFF, xorout 0xFF) over id low byte, id high byte, bytes 1..DLC-1\";\n", SW_ID_NAV_CMD);
    if (fd) {
        printf("CM_ SG_ %u CRC16 \"CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, xorout 0) over id low byte, id high byte, bytes 2..len-1; padding bytes 0\";\n",
               SW_FD_ID_TORQUE_BASE);
        print_fd_attributes(nj);
    }
    printf("VAL_ %u Mode 0 \"idle\" 1 \"running\" 2 \"safe_stop\" ;\n", SW_ID_STATUS);
    for (int i = 0; i < SW_TEL_COUNT(nj); i++) {
        if (i < SW_TEL_PHI_REF) printf("SIG_VALTYPE_ %u %s : 1;\n", SW_ID_TELEM, tel[i]);
        else printf("SIG_VALTYPE_ %u PhiRef%d : 1;\n", SW_ID_TELEM, i - SW_TEL_PHI_REF + 1);
    }
}

int main(int argc, char **argv)
{
    double heading = 0, speed = 0;
    int counter = 0, start = 0, stop = 0, links = 6, have_h = 0, have_s = 0, quiet = 0, fd = 0, c;
    static const struct option opts[] = {
        { "heading", required_argument, 0, 'H' }, { "speed", required_argument, 0, 'S' },
        { "counter", required_argument, 0, 'c' }, { "start", no_argument, 0, 'a' },
        { "stop", no_argument, 0, 'z' },          { "links", required_argument, 0, 'n' },
        { "fd", no_argument, 0, 'F' },
        CLI_COMMON_OPTIONS,                        { 0, 0, 0, 0 }
    };
    cli_init("snake-canframe");
    opterr = 0;
    /* the command (nav, decode, dbc) is the first argument that is not an option */
    while ((c = getopt_long(argc, argv, ":" CLI_SHORT, opts, NULL)) != -1) {
        switch (c) {
        case 'H': heading = num("heading", optarg, -SW_MAX_HEADING, SW_MAX_HEADING); have_h = 1; break;
        case 'S': speed = num("speed", optarg, 0, SW_MAX_SPEED); have_s = 1; break;
        case 'c': counter = whole("counter", optarg, 0, 15); break;
        case 'a': start = 1; break;
        case 'z': stop = 1; break;
        case 'n': links = whole("links", optarg, 2, SW_MAX_JOINTS + 1); break;
        case 'F': fd = 1; break;
        case 'q': quiet = 1; break;
        case 'h': usage(stdout); return 0;
        case CLI_OPT_VERSION: return cli_print_version();
        default: return cli_getopt_error(c, argv, opts);
        }
    }
    if (optind >= argc) return cli_error("no command given (nav, decode or dbc)");
    const char *cmd = argv[optind++];
    if (!strcmp(cmd, "nav")) {
        if (!have_h || !have_s) return cli_error("nav needs --heading and --speed");
        if (optind != argc) return cli_error("nav: unexpected argument '%s'", argv[optind]);
        sw_tx tx;
        sw_tx_init(&tx);
        tx.next[sw_slot(SW_ID_NAV_CMD)] = (uint8_t)counter;
        sw_frame f;
        sw_pack_nav_cmd(&tx, &f, (float)heading, (float)speed,
                        (uint8_t)((start ? SW_NAV_FLAG_START : 0) | (stop ? SW_NAV_FLAG_STOP : 0)));
        printf("%03X#", f.id);
        for (int i = 0; i < f.dlc; i++) printf("%02X", f.data[i]);
        printf("\n");
        return 0;
    }
    if (!strcmp(cmd, "dbc")) {
        if (optind != argc) return cli_error("dbc: unexpected argument '%s'", argv[optind]);
        print_dbc(links, fd);
        return 0;
    }
    if (strcmp(cmd, "decode")) return cli_error("unknown command '%s' (nav, decode or dbc)", cmd);
    sw_rx rx;
    sw_rx_init(&rx);
    unsigned long n[SW_NUM_RESULTS] = { 0 };
    uint8_t nj = (uint8_t)(links - 1);
    int lineno = 0;
    if (optind < argc) {
        for (int a = optind; a < argc; a++)
            if (decode_one(&rx, nj, argv[a], n)) {
                fprintf(stderr, "snake-canframe: argument %d: '%s' is not ID#HEX\n", a, argv[a]);
                return 2;
            }
    } else {
        char line[512];
        while (fgets(line, sizeof line, stdin)) {
            lineno++;
            if (decode_one(&rx, nj, line, n)) {
                fprintf(stderr, "snake-canframe: stdin:%d: not a frame (ID#HEX): %s", lineno, line);
                return 2;
            }
        }
    }
    if (!quiet)
        printf("frames: ok %lu, unknown-id %lu, length %lu, crc %lu, counter %lu, range %lu\n", n[0], n[1],
           n[2], n[3], n[4], n[5]);
    return n[1] + n[2] + n[3] + n[4] + n[5] ? 1 : 0;
}
