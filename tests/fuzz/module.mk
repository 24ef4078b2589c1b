# tests/fuzz: libFuzzer targets, built with clang -fsanitize=fuzzer,address,undefined into
# $(BUILD)/fuzz/<name>/ (by `all`, when clang is installed) and run by `make fuzz`, which is
# not part of `make test` (that only runs each target over its seed corpus, briefly):
#   make fuzz FUZZ_SECONDS=60               every target for N seconds, one after the other
#   make fuzz FUZZ=render_csv               only the targets named
# Each run prints one line: executions, coverage (libFuzzer's cov and ft), corpus size and
# crashes; a crash, leak, timeout or sanitizer report fails it and leaves the input in
# $(BUILD)/fuzz/<name>/ (crash-*, leak-*, timeout-*, oom-*).  New inputs found go to
# $(BUILD)/fuzz/<name>/corpus/, never into the committed seeds.
#
# Adding a target is one line in the list of targets below:
#   $(eval $(call fuzz_target,NAME,SOURCES,CPPFLAGS,LIBS))
# SOURCES: its tests/fuzz/fuzz_NAME.c (defines LLVMFuzzerTestOneInput) and the tree's C
# sources it exercises, compiled together with the sanitizers; CPPFLAGS, LIBS: what they
# need.  Seeds: a few small valid and damaged inputs in tests/fuzz/corpus/NAME/; a libFuzzer
# dictionary (tokens of the format) in tests/fuzz/NAME.dict when it helps.
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_CFLAGS  := -g -O1 -fno-omit-frame-pointer -std=c11 -D_POSIX_C_SOURCE=200809L \
                -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
FUZZ_HAVE_CC := $(shell command -v $(FUZZ_CC) 2>/dev/null)
FUZZ_NAMES   :=

# $(call fuzz_target,NAME,SOURCES,CPPFLAGS,LIBS)
define fuzz_target
FUZZ_NAMES += $(1)
$(BUILD)/fuzz/$(1)/fuzz_$(1): $(2) tests/fuzz/module.mk | $$$$(LCMTYPES_HDRS)
	@mkdir -p $$(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -MMD -MP -MF $$@.d $(3) -o $$@ $(2) $(4)
-include $(BUILD)/fuzz/$(1)/fuzz_$(1).d
endef


# ---- targets ----
RENDER_FUZZ_FLAGS := -Itools/render -Itools/common -I$(GEN) $(JANSSON_CFLAGS) $(LCM_CFLAGS)
RENDER_FUZZ_LIBS  := $(LCM_LIBS) $(JANSSON_LIBS) -lm

$(eval $(call fuzz_target,render_csv,tests/fuzz/fuzz_render_csv.c tools/render/runlog.c tools/common/binlog.c,$(RENDER_FUZZ_FLAGS),$(RENDER_FUZZ_LIBS)))
$(eval $(call fuzz_target,render_summary,tests/fuzz/fuzz_render_summary.c tools/render/runlog.c tools/common/binlog.c,$(RENDER_FUZZ_FLAGS),$(RENDER_FUZZ_LIBS)))
$(eval $(call fuzz_target,render_lcmlog,tests/fuzz/fuzz_render_lcmlog.c tools/render/lcmlog.c tools/render/runlog.c tools/common/binlog.c $(GEN)/lcmtypes/snake_pose_t.c,$(RENDER_FUZZ_FLAGS),$(RENDER_FUZZ_LIBS)))

# log.bin: snake-log's streaming reader and the renderer's table reader (binary logs)
$(eval $(call fuzz_target,binlog,tests/fuzz/fuzz_binlog.c tools/common/binlog.c tools/render/runlog.c,$(RENDER_FUZZ_FLAGS) -Itools/run,$(RENDER_FUZZ_LIBS)))

# The sources are named here, not through the other modules' variables: this file may be
# read before them (MODULE_ORDER=reverse).
FUZZ_WIRE_SRCS   := wire/src/sw_wire.c
FUZZ_SC_SRCS     := $(sort $(wildcard firmware_ctrl/src/*.c)) $(FUZZ_WIRE_SRCS)
FUZZ_KERNEL_SRCS := $(sort $(wildcard kernel/src/*.c))
FUZZ_LCM_SRCS    := $(patsubst lcmtypes/%.lcm,$(GEN)/lcmtypes/snake_%.c,$(sort $(wildcard lcmtypes/*.lcm))) \
                    lcmtypes/src/lcm_rx.c
FUZZ_TOOLS_FLAGS := -Itools/common -Ikernel/include -Ifirmware_ctrl/include -Iwire/include $(JANSSON_CFLAGS) \
                    -DSNAKE_VERSION='"$(VERSION)"'

# the CAN frame codec: decode(encode(x)) and encode(decode(f)) on valid frames
$(eval $(call fuzz_target,wire,tests/fuzz/fuzz_wire.c $(FUZZ_WIRE_SRCS),-Iwire/include,-lm))
# the controller's bus port: a rejected frame changes nothing
$(eval $(call fuzz_target,ctrl_port,tests/fuzz/fuzz_ctrl_port.c $(FUZZ_SC_SRCS),-Ifirmware_ctrl/include -Iwire/include,-lm))
# the LCM handlers' checks and lcm-gen's decoders
$(eval $(call fuzz_target,lcm_rx,tests/fuzz/fuzz_lcm_rx.c $(FUZZ_LCM_SRCS),-I$(GEN) -Ilcmtypes/include $(LCM_CFLAGS),$(LCM_LIBS) -lm))
# the scenario loader (JSON text in)
$(eval $(call fuzz_target,scenario,tests/fuzz/fuzz_scenario.c tools/common/scenario.c $(FUZZ_KERNEL_SRCS) $(FUZZ_SC_SRCS),$(FUZZ_TOOLS_FLAGS),$(JANSSON_LIBS) -lm))
# snake-sim's torque CSV reader (tools/common/csv.c under it)
$(eval $(call fuzz_target,torque_csv,tests/fuzz/fuzz_torque_csv.c tools/sim/sim_options.c tools/common/csv.c tools/common/atomic_file.c tools/common/cli.c $(FUZZ_KERNEL_SRCS),$(FUZZ_TOOLS_FLAGS) -Itools/sim,$(JANSSON_LIBS) -lm))
# snake-canframe's candump / cansend line parser
$(eval $(call fuzz_target,canframe,tests/fuzz/fuzz_canframe.c wire/busload/sw_busload.c tools/common/cli.c $(FUZZ_WIRE_SRCS) wire/fd/sw_fd.c,$(FUZZ_TOOLS_FLAGS),-lm))

# (after the targets: the lists above are complete here)
FUZZ ?= $(FUZZ_NAMES)
.PHONY: fuzz fuzz-build
fuzz-build: $(foreach t,$(FUZZ_NAMES),$(BUILD)/fuzz/$(t)/fuzz_$(t))
fuzz: $(foreach t,$(FUZZ),$(BUILD)/fuzz/$(t)/fuzz_$(t))
	@tests/fuzz/run-fuzz.sh $(BUILD)/fuzz $(FUZZ_SECONDS) $(FUZZ)
ifneq ($(FUZZ_HAVE_CC),)
all: fuzz-build
SCRIPT_TESTS += tests/fuzz/test_fuzz_smoke.sh
endif
