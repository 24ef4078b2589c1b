# tools/render: snake-render (OSMesa + libpng), its tests, its benchmark, and `make run`.
# Uses nav/ (the PTEM drawn on the frames), lcmtypes/ (lcm-logger files), tools/common.
RENDER_SRCS := tools/render/font5x7.c tools/render/runlog.c tools/render/scene.c tools/render/pngout.c \
               tools/render/lcmlog.c tools/render/synth.c
RENDER_LIB  := $(BUILD)/obj/tools/render/librender.a
OSMESA_CFLAGS := $(shell $(PKG_CONFIG) --cflags osmesa 2>/dev/null)
OSMESA_LIBS   := $(shell $(PKG_CONFIG) --libs osmesa 2>/dev/null || echo -lOSMesa)
PNG_CFLAGS    := $(shell $(PKG_CONFIG) --cflags libpng 2>/dev/null)
PNG_LIBS      := $(shell $(PKG_CONFIG) --libs libpng zlib 2>/dev/null || echo -lpng16 -lz)
RENDER_CPPFLAGS = -Itools/render -Itools/common $(NAV_CPPFLAGS) $(LCMTYPES_CPPFLAGS) $(OSMESA_CFLAGS) $(PNG_CFLAGS) $(JANSSON_CFLAGS)
RENDER_LDLIBS := $(OSMESA_LIBS) $(PNG_LIBS) $(JANSSON_LIBS) $(LCM_LIBS) -lpthread $(LDLIBS_M)

$(call objs,$(RENDER_SRCS) tools/render/snake_render.c): CPPFLAGS += $(RENDER_CPPFLAGS)
$(RENDER_LIB): $(call objs,$(RENDER_SRCS)) ; $(archive)
# lcmlog.c decodes the generated types (lcmtypes/module.mk): headers first, library at link.
$(call objs,tools/render/lcmlog.c): | $$(LCMTYPES_HDRS)
RENDER_LIBS = $(RENDER_LIB) $(LCMTYPES_LIBS) $(NAV_LIBS) $(TOOLS_COMMON_LIBS)

$(BIN)/snake-render: $(call objs,tools/render/snake_render.c) $$(RENDER_LIBS) $$(TOOLS_COMMON_LIBS) ; $(link)
$(BIN)/snake-render: LDLIBS += $(RENDER_LDLIBS)
PROGRAMS += $(BIN)/snake-render

# Tests: the program end to end on synthetic runs (tests/test_render.c); they run
# $(BIN)/snake-render, which `make test` builds with `all`.
$(call objs,tests/test_render.c): CPPFLAGS += $(RENDER_CPPFLAGS) $(CMOCKA_CFLAGS)
$(TESTBIN)/test_render: $(call objs,tests/test_render.c) $$(RENDER_LIBS) ; $(link)
$(TESTBIN)/test_render: LDLIBS += $(RENDER_LDLIBS) $(CMOCKA_LIBS)
TESTS += $(TESTBIN)/test_render

# snake-plot's test (tests/test_render_plot.c); it runs $(BIN)/snake-plot.
$(call objs,tests/test_render_plot.c): CPPFLAGS += $(RENDER_CPPFLAGS) $(CMOCKA_CFLAGS)
$(TESTBIN)/test_render_plot: $(call objs,tests/test_render_plot.c) $$(RENDER_LIBS) ; $(link)
$(TESTBIN)/test_render_plot: LDLIBS += $(RENDER_LDLIBS) $(CMOCKA_LIBS)
TESTS += $(TESTBIN)/test_render_plot

# `make run`: the main job.  Runs RUN_SCENARIO (set in the top-level Makefile) with snake-run
# into out/<scenario name>/, then draws it there: snapshot.png, frames/, video.mp4 (when
# ffmpeg is installed) and the plots; ends with a short summary and the paths.
RUN_NAME := $(basename $(notdir $(RUN_SCENARIO)))
RUN_OUT  := out/$(RUN_NAME)
# Frames as a time-lapse (4 run seconds per video second) so a 200 s run is a 50 s video.
RUN_RENDER_FLAGS ?= --speed 4
run: deps-run
	@$(MAKE) --no-print-directory all
	$(BIN)/snake-run $(RUN_SCENARIO) --out $(RUN_OUT)
	$(BIN)/snake-render $(RUN_OUT)/log.csv --out $(RUN_OUT) $(RUN_RENDER_FLAGS)
	$(BIN)/snake-plot $(RUN_OUT)/log.csv --out $(RUN_OUT)
	@tools/render/run_summary.py $(RUN_OUT)

# Benchmark (make bench): frames per second at 1280x720 for a full 60 s run, settings side by side.
$(call objs,tools/render/bench_render.c): CPPFLAGS += $(RENDER_CPPFLAGS)
$(BUILD)/bench/bench_render: $(call objs,tools/render/bench_render.c) $$(RENDER_LIBS) ; $(link)
$(BUILD)/bench/bench_render: LDLIBS += $(RENDER_LDLIBS)
BENCHES += $(BUILD)/bench/bench_render

# Limits (tests/test_render_limits.c): options and log values that are refused, extremes that
# render, SIGTERM at every stage; it runs $(BIN)/snake-render.
$(call objs,tests/test_render_limits.c): CPPFLAGS += $(RENDER_CPPFLAGS) $(CMOCKA_CFLAGS)
$(call objs,tests/test_render_limits.c): | $$(LCMTYPES_HDRS)
$(TESTBIN)/test_render_limits: $(call objs,tests/test_render_limits.c) $$(RENDER_LIBS) ; $(link)
$(TESTBIN)/test_render_limits: LDLIBS += $(RENDER_LDLIBS) $(CMOCKA_LIBS)
TESTS += $(TESTBIN)/test_render_limits

# LCM log input (tests/test_render_lcm.c): eventlog-written and lcm-logger-recorded poses.
$(call objs,tests/test_render_lcm.c): CPPFLAGS += $(RENDER_CPPFLAGS) $(CMOCKA_CFLAGS)
$(call objs,tests/test_render_lcm.c): | $$(LCMTYPES_HDRS)
$(TESTBIN)/test_render_lcm: $(call objs,tests/test_render_lcm.c) $$(RENDER_LIBS) ; $(link)
$(TESTBIN)/test_render_lcm: LDLIBS += $(RENDER_LDLIBS) $(CMOCKA_LIBS)
TESTS += $(TESTBIN)/test_render_lcm
# A real LCM lockstep run recorded by lcm-logger renders like its log.csv.
SCRIPT_TESTS += tests/render/test_lcm_logger_render.sh tests/render/test_map_history.sh
