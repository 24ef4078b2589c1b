# tools/nav: navigation around the programs: the scenario sections (waypoints, obstacles,
# sensor, nav), the cluttered-field generator, the map history and summary, navigation as
# the loop's command source (libsnakenavtools); navigation as an LCM host process
# (libsnakenavproc) and its program, snake-nav.  Uses tools/run, tools/common, nav/, plant/.
NAVT_CPPFLAGS = -Itools/nav $(RUN_CPPFLAGS) $(NAV_CPPFLAGS) $(PLANT_CPPFLAGS)
NAVT_LIB  := $(LIB)/libsnakenavtools.a
NAVT_LIBS = $(NAVT_LIB) $(RUN_LIBS) $(NAV_LIBS) $(PLANT_LIBS)
NAVT_LDLIBS = $(RUN_LDLIBS)
NAVT_SRCS := tools/nav/scenario_nav.c tools/nav/field.c tools/nav/nav_summary.c \
             tools/nav/map_history.c tools/nav/nav_run.c

$(call objs,$(NAVT_SRCS)): CPPFLAGS += $(NAVT_CPPFLAGS)
$(NAVT_LIB): $(call objs,$(NAVT_SRCS))
	$(archive)
LIBS += $(NAVT_LIB)

# the paper's navigation results and the failure modes, through snake-run (tests/nav/)
SCRIPT_TESTS += tests/nav/paper_nav.py tests/nav/nav_failures.sh tests/nav/snake_nav_cli.sh \
                tests/nav/sweep_small.sh

# snake-nav: navigation as a host process on LCM (nav_proc.c; docs/nav.md)
NAVP_CPPFLAGS = $(NAVT_CPPFLAGS) $(LCMTYPES_CPPFLAGS)
NAVP_LIB := $(LIB)/libsnakenavproc.a
NAVP_LIBS = $(NAVP_LIB) $(NAVT_LIBS) $(LCMTYPES_LIBS)
NAVP_LDLIBS = $(NAVT_LDLIBS) $(LCMTYPES_LDLIBS)
$(call objs,tools/nav/nav_proc.c tools/nav/snake_nav.c): CPPFLAGS += $(NAVP_CPPFLAGS)
$(call objs,tools/nav/nav_proc.c tools/nav/snake_nav.c): | $$(LCMTYPES_HDRS)
$(NAVP_LIB): $(call objs,tools/nav/nav_proc.c)
	$(archive)
LIBS += $(NAVP_LIB)
$(BIN)/snake-nav: $(call objs,tools/nav/snake_nav.c) $$(NAVP_LIBS)
	$(link)
$(BIN)/snake-nav: LDLIBS += $(NAVP_LDLIBS)
PROGRAMS += $(BIN)/snake-nav
$(TESTBIN)/test_nav_proc: $(OBJDIR)/tests/test_nav_proc.o $$(NAVP_LIBS)
	$(link)
$(TESTBIN)/test_nav_proc: LDLIBS += $(NAVP_LDLIBS) $(CMOCKA_LIBS)
$(OBJDIR)/tests/test_nav_proc.o: CPPFLAGS += $(NAVP_CPPFLAGS) $(CMOCKA_CFLAGS)
$(OBJDIR)/tests/test_nav_proc.o: | $$(LCMTYPES_HDRS)
TESTS += $(TESTBIN)/test_nav_proc
