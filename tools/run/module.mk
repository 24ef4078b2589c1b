# tools/run: the closed loop in one process as a library (libsnakerun): kernel as plant,
# controller library as controller, the seams (plant <-> controller link, command source),
# the metrics, and the in-memory CAN bus link through the plant's nodes and the
# controller's host port.  It knows nothing of navigation: a program plugs that in.
RUN_CPPFLAGS = -Itools/run $(TOOLS_COMMON_CPPFLAGS) $(KERNEL_CPPFLAGS) $(SC_CPPFLAGS)
RUN_LIB := $(LIB)/libsnakerun.a
RUN_LIBS = $(RUN_LIB) $(TOOLS_COMMON_LIBS) $(PLANT_LIBS) $(BUS_LIBS) $(SCHOST_LIBS) $(KERNEL_LIBS)
RUN_LDLIBS = $(TOOLS_COMMON_LDLIBS) $(BUS_LDLIBS) $(LDLIBS_M)
RUN_LIB_SRCS := tools/run/loop.c tools/run/metrics.c tools/run/bus_link.c tools/run/autotune.c \
                tools/run/run_logs.c

$(call objs,$(RUN_LIB_SRCS)): CPPFLAGS += $(RUN_CPPFLAGS)
$(call objs,tools/run/bus_link.c): CPPFLAGS += $(PLANT_CPPFLAGS) $(BUS_CPPFLAGS) $(SCHOST_CPPFLAGS)
$(call objs,tools/run/loop.c): CPPFLAGS += $(SCHOST_CPPFLAGS)
$(RUN_LIB): $(call objs,$(RUN_LIB_SRCS))
	$(archive)
LIBS += $(RUN_LIB)

# The loop's stages and seams (cmocka).
$(TESTBIN)/test_scenario_loop: $(call objs,tests/test_scenario_loop.c) $$(RUN_LIBS)
	$(link)
$(TESTBIN)/test_scenario_loop: LDLIBS += $(RUN_LDLIBS) $(CMOCKA_LIBS)
$(call objs,tests/test_scenario_loop.c): CPPFLAGS += $(RUN_CPPFLAGS) $(CMOCKA_CFLAGS)
TESTS += $(TESTBIN)/test_scenario_loop
# The in-memory bus's values against its frames, period by period (cmocka).
$(TESTBIN)/test_values_link: $(call objs,tests/test_values_link.c) $$(RUN_LIBS)
	$(link)
$(TESTBIN)/test_values_link: LDLIBS += $(RUN_LDLIBS) $(CMOCKA_LIBS)
$(call objs,tests/test_values_link.c): CPPFLAGS += $(RUN_CPPFLAGS) $(CMOCKA_CFLAGS)
TESTS += $(TESTBIN)/test_values_link
# metrics.c against figures recomputed from log.csv (tests/paper/recompute.py)
SCRIPT_TESTS += tests/paper/test_metrics.py

# snake-run's wall time per scenario (make bench), against build/bench/snake-run-printf
# (tools/app/module.mk): the same program with log.csv formatted by snprintf.
BENCHES += tools/run/bench_run.py
# loop.c with RUN_LOG_PRINTF: log.csv rows by snprintf (the bench's baseline)
RUN_LOOP_PRINTF_OBJ := $(BUILD)/bench/obj/loop_printf.o
$(RUN_LOOP_PRINTF_OBJ): tools/run/loop.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(RUN_CPPFLAGS) $(SCHOST_CPPFLAGS) -DRUN_LOG_PRINTF $(CFLAGS) -c $< -o $@
# ns per number, run_fmt_g9 against snprintf, on a log.csv (run by bench_run.py)
$(call objs,tools/run/bench_fmt.c): CPPFLAGS += $(RUN_CPPFLAGS)
$(BUILD)/bench/bench_fmt: $(call objs,tools/run/bench_fmt.c)
	$(link)

# log.csv's number formatter against snprintf (cmocka).
$(TESTBIN)/test_run_fmt: $(call objs,tests/test_run_fmt.c)
	$(link)
$(TESTBIN)/test_run_fmt: LDLIBS += $(CMOCKA_LIBS) $(LDLIBS_M)
$(call objs,tests/test_run_fmt.c): CPPFLAGS += $(RUN_CPPFLAGS) $(CMOCKA_CFLAGS)
TESTS += $(TESTBIN)/test_run_fmt
