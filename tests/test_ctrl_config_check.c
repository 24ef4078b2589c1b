/* test_ctrl_config_check.c: sc_config_check (the host port) against sc_init.  On random
 * configurations (each field of the paper's defaults replaced, one to three at a time, by a
 * value drawn from both sides of its bounds, NaN and Inf included): the status is sc_init's,
 * and when it refuses, the field named is at fault: putting that field (for a relation,
 * with the fields it relates to it) back to its default changes the verdict (the
 * configuration passes, or breaks another rule). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "snakectl/controller.h"
#include "snakectl/sc_config_check.h"

#define CASES 20000

static uint64_t rng_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/* The float fields of sc_config. */
static const size_t float_fields[] = {
    offsetof(sc_config, period), offsetof(sc_config, alpha), offsetof(sc_config, beta),
    offsetof(sc_config, omega0), offsetof(sc_config, omega_min), offsetof(sc_config, omega_max),
    offsetof(sc_config, gamma_max), offsetof(sc_config, kp), offsetof(sc_config, kd),
    offsetof(sc_config, tau_max), offsetof(sc_config, k_gamma), offsetof(sc_config, k_omega),
    offsetof(sc_config, ki_gamma), offsetof(sc_config, ki_omega),
    offsetof(sc_config, vel_filter_tc), offsetof(sc_config, heading_filter_tc),
    offsetof(sc_config, sensor_timeout), offsetof(sc_config, cmd_timeout),
    offsetof(sc_config, speed_cmd_max), offsetof(sc_config, phi_max),
    offsetof(sc_config, start_ramp), offsetof(sc_config, stop_ramp)};
#define N_FLOAT (sizeof float_fields / sizeof float_fields[0])

static float *field(sc_config *c, size_t off) { return (float *)(void *)((char *)c + off); }

/* One field of c (a float, the link counts or a law) set to a value around its bounds. */
static void perturb(sc_config *c, uint64_t *rng)
{
    static const float values[] = {-1.0f, -1e-6f, 0.0f, 1e-7f, 1e-4f, 0.002f, 0.05f, 0.5f,
                                   1.0f, 3.0f, 3.1416f, 6.2832f, 7.0f, 100.0f, 999.0f,
                                   1001.0f, 1e30f, NAN, INFINITY, -INFINITY};
    const uint64_t k = rng_next(rng) % (N_FLOAT + 4);
    const float v = values[rng_next(rng) % (sizeof values / sizeof values[0])];
    if (k < N_FLOAT) *field(c, float_fields[k]) = v;
    else if (k == N_FLOAT) c->n_links = (uint8_t)(rng_next(rng) % (SC_MAX_LINKS + 3));
    else if (k == N_FLOAT + 1) c->imu_link = (uint8_t)(rng_next(rng) % (SC_MAX_LINKS + 3));
    else if (k == N_FLOAT + 2) c->heading_law = (sc_law)(rng_next(rng) % 3);
    else c->speed_law = (sc_law)(rng_next(rng) % 3);
}

/* Field off of c back to the one of d. */
static void restore(sc_config *c, const sc_config *d, size_t off)
{
    if (off == offsetof(sc_config, n_links)) c->n_links = d->n_links;
    else if (off == offsetof(sc_config, imu_link)) c->imu_link = d->imu_link;
    else if (off == offsetof(sc_config, heading_law)) c->heading_law = d->heading_law;
    else if (off == offsetof(sc_config, speed_law)) c->speed_law = d->speed_law;
    else memcpy((char *)c + off, (const char *)d + off, sizeof(float));
}

static int same_fault(const sc_config_fault *a, const sc_config_fault *b)
{
    return a->off == b->off && a->rule == b->rule;
}

static void test_agrees_with_sc_init(void **st)
{
    (void)st;
    uint64_t rng = 42;
    int refused = 0, by_rule[6] = {0};
    for (int i = 0; i < CASES; i++) {
        sc_config dflt, c;
        const uint8_t n = (uint8_t)(2 + rng_next(&rng) % (SC_MAX_LINKS - 1));
        sc_config_default(&dflt, n);
        c = dflt;
        const int changes = 1 + (int)(rng_next(&rng) % 3);
        for (int k = 0; k < changes; k++) perturb(&c, &rng);
        sc_ctrl ctl;
        sc_config_fault why;
        memset(&why, 0xA5, sizeof why);
        const sc_status want = sc_init(&ctl, &c);
        const sc_status got = sc_config_check(&c, &why);
        assert_int_equal(got, want);
        if (got == SC_OK) continue;
        refused++;
        assert_true(why.rule >= SC_CHECK_LINKS && why.rule <= SC_CHECK_LAW);
        by_rule[why.rule]++;
        assert_true(why.off < sizeof(sc_config));
        /* the field named is at fault: with it back to the default (a relation: with the
         * fields it relates to it as well) the verdict changes */
        sc_config fixed = c;
        restore(&fixed, &dflt, why.off);
        if (why.rule == SC_CHECK_ABOVE_PHI_MAX) restore(&fixed, &dflt, offsetof(sc_config, phi_max));
        if (why.rule == SC_CHECK_OMEGA_ORDER) {
            restore(&fixed, &dflt, offsetof(sc_config, omega_min));
            restore(&fixed, &dflt, offsetof(sc_config, omega_max));
        }
        if (why.rule == SC_CHECK_BELOW_PERIOD) restore(&fixed, &dflt, offsetof(sc_config, period));
        if (why.off == offsetof(sc_config, imu_link)) restore(&fixed, &dflt, offsetof(sc_config, n_links));
        sc_config_fault why2;
        const sc_status after = sc_config_check(&fixed, &why2);
        assert_true(after == SC_OK || !same_fault(&why, &why2));
        /* a range rule's bounds hold the default (the defaults pass every rule) */
        if (why.rule == SC_CHECK_RANGE && why.off != offsetof(sc_config, imu_link)) {
            const float x = *field(&dflt, why.off);
            assert_true(x >= why.lo && x <= why.hi);
        }
    }
    /* the draws reach refusals of every kind, and pass often enough to mean something */
    assert_true(refused > CASES / 4 && refused < CASES);
    for (int r = 0; r <= SC_CHECK_LAW; r++) assert_true(by_rule[r] > 0);
    assert_int_equal(sc_config_check(NULL, NULL), SC_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_agrees_with_sc_init)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
