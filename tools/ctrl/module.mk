# tools/ctrl: snake-ctrl, the controller library behind a bus (docs/processes.md).  It
# builds its controller from the scenario exactly as snake-run does (tools/run's
# run_loop_init, with the sections of tools/app); the bus is bus/, the controller's end of
# a period firmware_ctrl/host/.
CTRL_PROG := $(BIN)/snake-ctrl
CTRL_CPPFLAGS = $(APP_CPPFLAGS) $(BUS_CPPFLAGS) $(SCHOST_CPPFLAGS) $(LCMTYPES_CPPFLAGS) $(NAVP_CPPFLAGS)
$(call objs,tools/ctrl/snake_ctrl.c): CPPFLAGS += $(CTRL_CPPFLAGS)
$(call objs,tools/ctrl/snake_ctrl.c): | $$(LCMTYPES_HDRS)
$(CTRL_PROG): $(call objs,tools/ctrl/snake_ctrl.c) $$(NAVP_LIB) $$(APP_LIBS) $$(BUS_LIBS) $$(SCHOST_LIBS)
	$(link)
$(CTRL_PROG): LDLIBS += $(APP_LDLIBS) $(BUS_LDLIBS) $(LDLIBS_M)
PROGRAMS += $(CTRL_PROG)

# Test helper on LCM (tests/bus/): counts and checks frames, injects defective frames.
all: $(TESTBIN)/lcm-tool
$(call objs,tests/bus/lcm_tool.c): CPPFLAGS += $(WIRE_CPPFLAGS) $(LCMTYPES_CPPFLAGS)
$(call objs,tests/bus/lcm_tool.c): | $$(LCMTYPES_HDRS)
$(TESTBIN)/lcm-tool: $(call objs,tests/bus/lcm_tool.c) $$(LCMTYPES_LIBS) $$(WIRE_LIBS)
	$(link)
$(TESTBIN)/lcm-tool: LDLIBS += $(LCMTYPES_LDLIBS)

# Multi-process tests over LCM loopback (tests/bus/, docs/processes.md): snake-sim and
# snake-ctrl as separate processes.
SCRIPT_TESTS += tests/bus/test_lcm_lockstep.sh tests/bus/test_lcm_realtime.sh \
                tests/bus/test_lcm_logger.sh tests/bus/test_reject.sh tests/bus/test_lcm_nav.sh \
                tests/bus/test_signals.sh tests/bus/test_cli.sh tests/bus/test_rt_overrun.sh \
                tests/bus/test_layering.sh tests/bus/test_torque_watchdog.sh \
                tests/bus/test_ctrl_stall.sh tests/bus/test_peer_lost.sh tests/bus/test_restart.sh \
                tests/bus/test_faults.sh tests/bus/test_nav_restart.sh tests/bus/test_run_faults.sh \
                tests/bus/test_lcm_input.sh tests/bus/test_fd_faults.sh tests/bus/test_flood.sh
# 60 s real-time soak on LCM loopback: no frame may be lost.
.PHONY: soak
soak: all
	DURATION=60 tests/bus/test_lcm_realtime.sh
	SOAK=1 tests/bus/test_faults.sh
	SOAK=1 tests/bus/test_run_faults.sh
	SOAK=1 tests/bus/test_fd_faults.sh
# make bench: lockstep cycles/s over the in-memory bus and LCM, side by side.
BENCHES += tests/bus/bench_bus.sh

# snake-fwconfig: a scenario's controller settings as C source for the firmware's
# processor-in-the-loop image (firmware_ctrl/arm/pil_config.h, docs/porting.md).
FWCONFIG_PROG := $(BIN)/snake-fwconfig
$(call objs,tools/ctrl/fwconfig.c): CPPFLAGS += $(APP_CPPFLAGS)
$(FWCONFIG_PROG): $(call objs,tools/ctrl/fwconfig.c) $$(APP_LIBS)
	$(link)
$(FWCONFIG_PROG): LDLIBS += $(APP_LDLIBS) $(LDLIBS_M)
PROGRAMS += $(FWCONFIG_PROG)

# snake-canbridge: two buses joined frame for frame (the PIL firmware's slcan onto LCM).
CANBRIDGE_PROG := $(BIN)/snake-canbridge
$(call objs,tools/ctrl/canbridge.c): CPPFLAGS += $(BUS_CPPFLAGS) $(TOOLS_COMMON_CPPFLAGS)
$(call objs,tools/ctrl/canbridge.c): | $$(LCMTYPES_HDRS)
$(CANBRIDGE_PROG): $(call objs,tools/ctrl/canbridge.c) $$(BUS_LIBS) $$(TOOLS_COMMON_LIBS)
	$(link)
$(CANBRIDGE_PROG): LDLIBS += $(BUS_LDLIBS)
PROGRAMS += $(CANBRIDGE_PROG)
