# firmware_ctrl/host/: the controller's host port: its end of one lockstep period on a host
# (the port plus the plant step from SYNC frames and the controller clock from it), shared
# by snake-ctrl and the in-process run.  Uses the controller library; C11, double.
SCHOST_CPPFLAGS = -Ifirmware_ctrl/host/include $(SC_CPPFLAGS)
SCHOST_LIB  := $(LIB)/libsnakectlhost.a
SCHOST_LIBS = $(SCHOST_LIB) $(SC_LIBS)
SCHOST_SRCS := firmware_ctrl/host/sc_host.c firmware_ctrl/host/sc_config_check.c

$(call objs,$(SCHOST_SRCS)): CPPFLAGS += $(SCHOST_CPPFLAGS)
$(SCHOST_LIB): $(call objs,$(SCHOST_SRCS))
	$(archive)
LIBS += $(SCHOST_LIB)

# sc_config_check against sc_init (tests/test_ctrl_config_check.c, one of firmware_ctrl's
# unit tests: it links this library too).
$(OBJDIR)/tests/test_ctrl_config_check.o: CPPFLAGS += $(SCHOST_CPPFLAGS)
$(TESTBIN)/test_ctrl_config_check: $$(SCHOST_LIBS)
