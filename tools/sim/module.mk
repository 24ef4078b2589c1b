# tools/sim: snake-sim (the plant as a command: open loop, or its nodes and sensors on a bus
# against a controller process) and snake-step-study (the kernel's step study).
# Uses tools/app (the scenario sections), tools/run, plant/, bus/, lcmtypes/, kernel/.
SNAKE_SIM_SRCS := tools/sim/sim_main.c tools/sim/sim_options.c tools/sim/sim_modes.c \
                  tools/sim/sim_openloop.c tools/sim/sim_bus.c
SNAKE_SIM_CPPFLAGS = -Itools/sim $(TOOLS_COMMON_CPPFLAGS) $(KERNEL_CPPFLAGS)
$(call objs,$(SNAKE_SIM_SRCS)): CPPFLAGS += $(SNAKE_SIM_CPPFLAGS)
# --bus (sim_bus.c, docs/processes.md): snake-run's loop, the plant's nodes, the bus.
$(call objs,tools/sim/sim_bus.c): CPPFLAGS += $(APP_CPPFLAGS) $(BUS_CPPFLAGS) $(SCHOST_CPPFLAGS) \
                                             $(LCMTYPES_CPPFLAGS) $(NAVP_CPPFLAGS)
$(call objs,tools/sim/sim_bus.c): | $$(LCMTYPES_HDRS)

$(BIN)/snake-sim: $(call objs,$(SNAKE_SIM_SRCS)) $$(NAVP_LIB) $$(APP_LIBS) $$(BUS_LIBS) $$(TOOLS_COMMON_LIBS) \
                  $$(KERNEL_LIBS)
	$(link)
$(BIN)/snake-sim: LDLIBS += $(APP_LDLIBS) $(BUS_LDLIBS) $(LDLIBS_M)
PROGRAMS += $(BIN)/snake-sim
SCRIPT_TESTS += tests/test_kernel_sim_cli.sh

PROGRAMS += $(BIN)/snake-step-study
$(call objs,tools/sim/step_study.c): CPPFLAGS += $(KERNEL_CPPFLAGS) $(TOOLS_COMMON_CPPFLAGS)
$(BIN)/snake-step-study: $(call objs,tools/sim/step_study.c) $$(TOOLS_COMMON_LIBS) $$(KERNEL_LIBS)
	$(link)
$(BIN)/snake-step-study: LDLIBS += -lm
