# bus/: the host transports that carry wire/'s frames between processes: an in-memory pair,
# LCM (udpm on the host, memq in the process), SocketCAN and serial-line CAN (slcan), behind one interface, plus the
# real-time pacing helpers.  Uses wire/ and lcmtypes/ (the LCM frame batch).
BUS_CPPFLAGS = -Ibus/include $(WIRE_CPPFLAGS)
BUS_LIB  := $(LIB)/libsnakebus.a
BUS_LIBS = $(BUS_LIB) $(LCMTYPES_LIBS) $(WIRE_LIBS)
BUS_LDLIBS = $(LCM_LIBS)
BUS_SRCS := bus/src/sb_rt.c bus/src/sb_bus.c bus/src/sb_open.c bus/src/sb_can.c bus/src/sb_slcan.c \
            bus/src/sb_lcm.c bus/src/sb_fault.c bus/src/sb_fd.c

$(call objs,$(BUS_SRCS)): CPPFLAGS += $(BUS_CPPFLAGS) -Ibus/src $(LCMTYPES_CPPFLAGS)
$(call objs,$(BUS_SRCS)): | $$(LCMTYPES_HDRS)
$(BUS_LIB): $(call objs,$(BUS_SRCS))
	$(archive)
LIBS += $(BUS_LIB)
BUS_OWN_CPPFLAGS = $(BUS_CPPFLAGS) -Ibus/src $(LCMTYPES_CPPFLAGS)
$(eval $(call installed_lib,snakebus,$(BUS_SRCS),BUS_OWN_CPPFLAGS,BUS_OWN_CFLAGS,snakelcm snakewire,$(LCM_LIBS)))
$(call picobjs,$(BUS_SRCS)): | $$(LCMTYPES_HDRS)
INSTALL_HEADERS += $(sort $(wildcard bus/include/snakebus/*.h))
PC_snakebus_DESC := Snake robot host transports for CAN frames: in-memory, LCM, SocketCAN
PC_snakebus_LIBS := -lsnakelcm -lsnakewire $(LCM_LIBS)

# cmocka: the bus interface and the controller's host port on it.
TESTS += $(TESTBIN)/test_wire_bus
$(call objs,tests/test_wire_bus.c): CPPFLAGS += $(BUS_CPPFLAGS) $(SCHOST_CPPFLAGS) $(LCMTYPES_CPPFLAGS) $(CMOCKA_CFLAGS)
$(call objs,tests/test_wire_bus.c): | $$(LCMTYPES_HDRS)
$(TESTBIN)/test_wire_bus: $(call objs,tests/test_wire_bus.c) $$(BUS_LIBS) $$(SCHOST_LIBS)
	$(link)
$(TESTBIN)/test_wire_bus: LDLIBS += $(CMOCKA_LIBS) $(BUS_LDLIBS) $(LDLIBS_M)

# cmocka: the CAN FD layout over a bus (sb_fd_layout on the in-memory FD bus).
TESTS += $(TESTBIN)/test_bus_fd
$(call objs,tests/test_bus_fd.c): CPPFLAGS += $(BUS_CPPFLAGS) $(CMOCKA_CFLAGS)
$(TESTBIN)/test_bus_fd: $(call objs,tests/test_bus_fd.c) $$(BUS_LIBS)
	$(link)
$(TESTBIN)/test_bus_fd: LDLIBS += $(CMOCKA_LIBS) $(BUS_LDLIBS) $(LDLIBS_M)
