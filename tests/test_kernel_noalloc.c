/* test_kernel_noalloc.c: stepping never allocates.  The binary is linked with
 * --wrap=malloc/calloc/realloc/free (kernel/module.mk), so every allocation anywhere in
 * the process is counted; sk_forward, sk_forward_damped, sk_aba, sk_step (every
 * integrator, every friction model) and the diagnostics must leave the count unchanged. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

#include "snake/kernel.h"

#include "alloc_count.h"

static void test_no_allocation_when_stepping(void **st)
{
    (void)st;
    const int sizes[] = {2, 6, 100};
    for (size_t z = 0; z < sizeof sizes / sizeof sizes[0]; z++) {
        const long before_new = n_alloc;
        sk_model *m = sk_model_new(sizes[z]);
        sk_data *d = sk_data_new(m);
        assert_true(n_alloc > before_new); /* the counter does see the kernel's allocations */
        for (int i = 0; i < m->n - 1; i++)
            d->tau[i] = 0.01 * (i % 3 - 1);
        d->qd[0] = 0.1;
        const long a0 = n_alloc, f0 = n_free;
        for (int fr = 0; fr < 3; fr++) {
            m->friction = (sk_friction)fr;
            for (int k = 0; k < 50; k++) {
                sk_step(m, d, sk_default_dt(SK_RK4), SK_RK4);
                sk_step(m, d, sk_default_dt(SK_EULER), SK_EULER);
                sk_step(m, d, sk_default_dt(SK_IMPLICIT), SK_IMPLICIT);
                sk_step(m, d, sk_default_dt(SK_ROSENBROCK), SK_ROSENBROCK);
                sk_forward_damped(m, d, 1e-3);
                sk_forward(m, d);
                sk_aba(m, d->ws, d->q, d->qd, d->tau, d->fext, d->qdd);
                sk_friction_eval(m, d);
            }
            double p[2], l, c[2], cd[2], pose[3], vel[3];
            (void)sk_kinetic_energy(m, d);
            sk_momentum(m, d, p, &l);
            sk_com(m, d, c, cd);
            sk_link_pose(m, d, m->n - 1, pose, vel);
            sk_link_centres(m, d, NULL, NULL);
        }
        assert_int_equal(n_alloc - a0, 0);
        assert_int_equal(n_free - f0, 0);
        sk_data_free(d);
        sk_model_free(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_allocation_when_stepping),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
