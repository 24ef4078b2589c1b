/* test_ctrl_layout.c: a program compiled with another SC_MAX_LINKS than the library is
 * refused by sc_init (SC_ERR_LAYOUT) and its instance left untouched; compiled with the
 * library's, it is accepted.  Built twice (firmware_ctrl/module.mk): test_ctrl_layout
 * with the library's SC_MAX_LINKS, test_ctrl_layout_mismatch with -DSC_MAX_LINKS=8 and
 * -DEXPECT_MISMATCH. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "snakectl/controller.h"

static void test_layout(void **state)
{
    (void)state;
    static sc_ctrl c;
    sc_config cfg;
    sc_config_default(&cfg, 6);
    memset(&c, 0xA5, sizeof c);
    const sc_status st = sc_init(&c, &cfg);
#ifdef EXPECT_MISMATCH
    assert_int_equal(st, SC_ERR_LAYOUT);
    /* nothing written: every byte of the caller's instance as it was */
    for (size_t i = 0; i < sizeof c; i++) assert_int_equal(((unsigned char *)&c)[i], 0xA5);
    /* and a null instance or config is still reported as the layout error first: the
     * library cannot read the caller's structs at all */
    assert_int_equal(sc_init(NULL, &cfg), SC_ERR_LAYOUT);
#else
    assert_int_equal(st, SC_OK);
    sc_input in;
    sc_output out;
    memset(&in, 0, sizeof in);
    sc_step(&c, &in, &out);
    assert_int_equal(out.mode, SC_MODE_IDLE);
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(test_layout) };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
