# tools/bench: benchmarks (make bench) of the kernel (against MuJoCo) and the controller
# library.  Binaries in build/bench/, not installed.
BENCHBIN := $(BUILD)/bench

# Kernel vs MuJoCo's mj_forward, with the acceleration cross-check.
BENCH_KERNEL_SRCS := tools/bench/bench_kernel.c tools/bench/bench_kernel_mj.c
$(call objs,$(BENCH_KERNEL_SRCS)): CPPFLAGS += $(KERNEL_CPPFLAGS) -Itools/bench
$(BENCHBIN)/bench_kernel: $(call objs,$(BENCH_KERNEL_SRCS)) $$(KERNEL_LIBS)
	$(link)
$(BENCHBIN)/bench_kernel: LDLIBS += -lmujoco -lm
BENCHES += $(BENCHBIN)/bench_kernel

# The controller library's step on the host: ns per sc_step (N = 6, 32), its own sincos
# against libm's.  A host program, so it lives here and not in firmware_ctrl/.
$(call objs,tools/bench/bench_ctrl.c): CPPFLAGS += $(SC_CPPFLAGS)
$(BENCHBIN)/bench_ctrl: $(call objs,tools/bench/bench_ctrl.c) $$(SC_LIBS)
	$(link)
$(BENCHBIN)/bench_ctrl: LDLIBS += $(LDLIBS_M)
BENCHES += $(BENCHBIN)/bench_ctrl

# Pinocchio's ABA on the same chain (PyPI pin in build/venv-pin; skipped when it does not
# install), checked against sk_aba through bench_kernel --state.
BENCHES += tools/bench/bench_pinocchio.py
