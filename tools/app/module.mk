# tools/app: what the programs plug into the closed loop: the scenario sections they know and
# the seams chosen from them (seams.c: navigation as command source, the in-memory bus as the
# link), the cluttered-field sweep, and snake-run itself.  Uses tools/run and tools/nav.
APP_CPPFLAGS = -Itools/app $(NAVT_CPPFLAGS)
APP_LIB  := $(LIB)/libsnakeapp.a
APP_LIBS = $(APP_LIB) $(NAVT_LIBS)
APP_LDLIBS = $(NAVT_LDLIBS)
APP_SRCS := tools/app/seams.c tools/app/sweep.c tools/app/sweep_journal.c tools/app/budget.c

$(call objs,$(APP_SRCS) tools/app/main.c): CPPFLAGS += $(APP_CPPFLAGS)
$(APP_LIB): $(call objs,$(APP_SRCS))
	$(archive)
LIBS += $(APP_LIB)

$(BIN)/snake-run: $(call objs,tools/app/main.c) $$(APP_LIBS)
	$(link)
$(BIN)/snake-run: LDLIBS += $(APP_LDLIBS)
PROGRAMS += $(BIN)/snake-run
# snake-run with tools/run's loop.c built with RUN_LOG_PRINTF (log.csv by snprintf): the
# baseline of tools/run/bench_run.py, not installed.
$(BUILD)/bench/snake-run-printf: $$(RUN_LOOP_PRINTF_OBJ) $(call objs,tools/app/main.c) $$(APP_LIBS)
	$(link)
$(BUILD)/bench/snake-run-printf: LDLIBS += $(APP_LDLIBS)

# The paper's heading and velocity results (section V.A-B), and snake-run at the command line.
SCRIPT_TESTS += tests/test_scenario_cli.sh tests/paper/paper_results.py
# every documented scenario range taken, every refused value named by its key
SCRIPT_TESTS += tests/test_scenario_ranges.py
# Sweeps: shards merged byte for byte (N = 1, 2, 3, 7), a killed or interrupted sweep
# resumed, and a 40-field sweep through Slurm job arrays on a single-node cluster started by
# the test (docs/sweeps.md; about 45 s of CPU together, 2 to 4 min on this shared machine).
SCRIPT_TESTS += tests/sweep/test_shard.sh tests/sweep/test_resume.sh tests/sweep/test_slurm.sh
# snake-run's in-memory link: the values without the frames give the frames' outputs
SCRIPT_TESTS += tests/bus/test_values_link.sh
# The auto preset on a few robots (< 60 s); make validate: the whole grid (docs/tuning.md).
SCRIPT_TESTS += tests/paper/validate_subset.sh tests/paper/autotune_rule.py
.PHONY: validate
validate: $(BIN)/snake-run
	tools/app/validate.py --jobs 2 --out out/validate.json

# make sweep: the moderate-clutter field of docs/nav.md (not part of make test)
SWEEP_SCENARIO ?= scenarios/nav_clutter.json
SWEEP_SEEDS ?= 40
.PHONY: sweep
sweep: $(BIN)/snake-run
	$(BIN)/snake-run --sweep $(SWEEP_SCENARIO) --seeds $(SWEEP_SEEDS) --out out/sweep

# The sweep's results file: bits read back, CRC-32 against zlib's, cut and damaged lines
# (cmocka).
$(TESTBIN)/test_app_journal: $(call objs,tests/test_app_journal.c) $$(APP_LIBS)
	$(link)
$(TESTBIN)/test_app_journal: LDLIBS += $(APP_LDLIBS) $(CMOCKA_LIBS) -lz
$(call objs,tests/test_app_journal.c): CPPFLAGS += $(APP_CPPFLAGS) $(CMOCKA_CFLAGS)
TESTS += $(TESTBIN)/test_app_journal
