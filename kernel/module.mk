# kernel/: the planar snake's forward dynamics (ABA), friction, integrators, diagnostics.
# Uses nothing else of the project.
KERNEL_CPPFLAGS = -Ikernel/include
KERNEL_LIB  := $(LIB)/libsnakekernel.a
KERNEL_LIBS = $(KERNEL_LIB)
KERNEL_LDLIBS = -lm
KERNEL_SRCS := $(sort $(wildcard kernel/src/*.c))

LIBS            += $(KERNEL_LIB)
PC_snakekernel_DESC := Planar N-link snake robot forward dynamics (articulated-body algorithm)
PC_snakekernel_LIBS := -lm
INSTALL_HEADERS += kernel/include/snake/kernel.h

$(call objs,$(KERNEL_SRCS)): CPPFLAGS += $(KERNEL_CPPFLAGS)
# sqrt without the errno branch: same values, a shorter hot path (no -ffast-math).
$(call objs,$(KERNEL_SRCS)): CFLAGS += -fno-math-errno
$(KERNEL_LIB): $(call objs,$(KERNEL_SRCS))
	$(archive)
KERNEL_OWN_CFLAGS := -fno-math-errno
$(eval $(call installed_lib,snakekernel,$(KERNEL_SRCS),KERNEL_CPPFLAGS,KERNEL_OWN_CFLAGS,,-lm))

# Verification tests (tests/test_kernel_*.c) with the O(N^3) reference in tests/ref/.
KERNEL_REF_SRCS := $(sort $(wildcard tests/ref/*.c))
KERNEL_TEST_SRCS := $(sort $(wildcard tests/test_kernel_*.c))
KERNEL_TESTS := $(patsubst tests/%.c,$(TESTBIN)/%,$(KERNEL_TEST_SRCS))
TESTS += $(KERNEL_TESTS)
$(call objs,$(KERNEL_TEST_SRCS) $(KERNEL_REF_SRCS)): CPPFLAGS += $(KERNEL_CPPFLAGS) -Itests/ref
$(call objs,$(KERNEL_TEST_SRCS)): CFLAGS += $(CMOCKA_CFLAGS)
$(KERNEL_TESTS): $(TESTBIN)/%: $(OBJDIR)/tests/%.o $(call objs,$(KERNEL_REF_SRCS)) $(KERNEL_LIB)
	$(link)
$(KERNEL_TESTS): LDLIBS += $(CMOCKA_LIBS) -lm
# Counts every allocation of the process (stepping must make none).
$(TESTBIN)/test_kernel_noalloc: LDFLAGS += -Wl,--wrap=malloc -Wl,--wrap=calloc \
                                           -Wl,--wrap=realloc -Wl,--wrap=free
# Inverse dynamics, mass matrix, Jacobians: counts allocations the same way.
$(TESTBIN)/test_kernel_inverse: LDFLAGS += -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc \
                                           -Wl,--wrap=free
# The MuJoCo cross-check shares the MJCF chain with the benchmark (tools/bench/).
$(TESTBIN)/test_kernel_mujoco: $(call objs,tools/bench/bench_kernel_mj.c)
$(TESTBIN)/test_kernel_mujoco: LDLIBS += -lmujoco
$(call objs,tests/test_kernel_mujoco.c): CPPFLAGS += -Itools/bench
