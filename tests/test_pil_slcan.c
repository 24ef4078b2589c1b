/* test_pil_slcan.c: the PIL firmware's slcan end (firmware_ctrl/arm/pil_slcan.c) on the
 * host: the commands slcand and the host transport send (C, S8, O), frames in both
 * directions, and the refusals (frames while closed, bad lengths, bad hex, S while open,
 * over-long lines) each answered with BEL. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "pil_slcan.h"

/* Feeds a whole line; returns the event of its CR, the reply in reply. */
static pil_slcan_event feed(pil_slcan *s, const char *line, sw_frame *f, char reply[8])
{
    pil_slcan_event ev = PIL_SLCAN_NONE;
    for (const char *p = line; *p; p++) {
        ev = pil_slcan_byte(s, (uint8_t)*p, f, reply);
        if (p[1]) assert_int_equal(ev, PIL_SLCAN_NONE);
    }
    return ev;
}

static void test_session(void **state)
{
    (void)state;
    pil_slcan s;
    sw_frame f;
    char r[8];
    pil_slcan_init(&s);
    /* a frame before the channel is open is refused */
    assert_int_equal(feed(&s, "t1232AABB\r", &f, r), PIL_SLCAN_REPLIED);
    assert_string_equal(r, "\a");
    assert_int_equal(feed(&s, "C\r", &f, r), PIL_SLCAN_REPLIED); /* closed already */
    assert_string_equal(r, "\a");
    assert_int_equal(feed(&s, "S8\r", &f, r), PIL_SLCAN_REPLIED);
    assert_string_equal(r, "\r");
    assert_int_equal(s.bitrate, 8);
    assert_int_equal(feed(&s, "S9\r", &f, r), PIL_SLCAN_REPLIED);
    assert_string_equal(r, "\a");
    assert_int_equal(feed(&s, "O\r", &f, r), PIL_SLCAN_REPLIED);
    assert_string_equal(r, "\r");
    assert_true(s.open);
    assert_int_equal(feed(&s, "S6\r", &f, r), PIL_SLCAN_REPLIED); /* not while open */
    assert_string_equal(r, "\a");
    /* frames: data, a time stamp, lower-case hex, zero length */
    assert_int_equal(feed(&s, "t1232AABB\r", &f, r), PIL_SLCAN_FRAME);
    assert_string_equal(r, "z\r");
    assert_int_equal(f.id, 0x123);
    assert_int_equal(f.dlc, 2);
    assert_int_equal(f.data[0], 0xAA);
    assert_int_equal(f.data[1], 0xBB);
    assert_int_equal(f.data[2], 0);
    assert_int_equal(feed(&s, "t7ff1c31234\r", &f, r), PIL_SLCAN_FRAME);
    assert_int_equal(f.id, 0x7FF);
    assert_int_equal(f.data[0], 0xC3);
    assert_int_equal(feed(&s, "t0800\r", &f, r), PIL_SLCAN_FRAME);
    assert_int_equal(f.dlc, 0);
    /* 29-bit and remote frames: acknowledged, passed on as the unknown identifier 0x7FF */
    assert_int_equal(feed(&s, "T1234567810A\r", &f, r), PIL_SLCAN_FRAME);
    assert_string_equal(r, "Z\r");
    assert_int_equal(f.id, 0x7FF);
    assert_int_equal(feed(&s, "r1232\r", &f, r), PIL_SLCAN_FRAME);
    assert_int_equal(f.id, 0x7FF);
    /* refused: short data, long data, dlc 9, bad hex, id beyond 11 bits, over-long line */
    const char *bad[] = { "t1232AA\r", "t1231AABB\r", "t1239AABBCCDDEEFF0011\r",
                          "t12X1AA\r", "t1G31AA\r", "t8001AA\r",
                          "t1238001122334455667788990011223344\r" };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(feed(&s, bad[i], &f, r), PIL_SLCAN_REPLIED);
        assert_string_equal(r, "\a");
    }
    /* after an over-long line the next one is read normally */
    assert_int_equal(feed(&s, "t1230\r", &f, r), PIL_SLCAN_FRAME);
    assert_int_equal(feed(&s, "?\r", &f, r), PIL_SLCAN_REPLIED);
    assert_string_equal(r, "\a");
    assert_int_equal(feed(&s, "V\r", &f, r), PIL_SLCAN_REPLIED);
    assert_string_equal(r, "V1013\r");
    assert_int_equal(feed(&s, "C\r", &f, r), PIL_SLCAN_REPLIED);
    assert_string_equal(r, "\r");
    assert_false(s.open);
}

static void test_format(void **state)
{
    (void)state;
    sw_frame f;
    memset(&f, 0, sizeof f);
    f.id = 0x180;
    f.dlc = 3;
    f.data[0] = 0x0F;
    f.data[1] = 0xA0;
    f.data[2] = 0xFF;
    char out[24];
    int n = pil_slcan_format(&f, out);
    assert_int_equal(n, 12);
    assert_memory_equal(out, "t18030FA0FF\r", 12);
    /* and it reads back */
    pil_slcan s;
    pil_slcan_init(&s);
    char r[8];
    sw_frame g;
    assert_int_equal(feed(&s, "O\r", &g, r), PIL_SLCAN_REPLIED);
    out[n] = '\0';
    assert_int_equal(feed(&s, out, &g, r), PIL_SLCAN_FRAME);
    assert_int_equal(g.id, f.id);
    assert_int_equal(g.dlc, f.dlc);
    assert_memory_equal(g.data, f.data, 8);
}

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(test_session),
                                        cmocka_unit_test(test_format) };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
