# firmware_ctrl/: the controller library (C99, float32, freestanding, no heap, no stdio)
# for the host, with its tests; its MCU build is firmware_ctrl/arm/, its host port
# firmware_ctrl/host/.  Uses wire/ (the controller's bus port, sc_port, speaks it).
SC_CPPFLAGS = -Ifirmware_ctrl/include $(WIRE_CPPFLAGS)
SC_LIB    := $(LIB)/libsnakectl.a
SC_LIBS   = $(SC_LIB) $(WIRE_LIBS)
SC_SRCS   := $(sort $(wildcard firmware_ctrl/src/*.c))
SC_OBJS   := $(call objs,$(SC_SRCS))
SC_HEADERS := $(sort $(wildcard firmware_ctrl/include/snakectl/*.h))
# The portable core's own flags, last on the line so they win over the project's C11.
SC_CFLAGS := -std=c99 -ffreestanding -Wdouble-promotion -Wfloat-conversion

$(SC_OBJS): CPPFLAGS += $(SC_CPPFLAGS)
$(SC_OBJS): CFLAGS += $(SC_CFLAGS)
$(SC_LIB): $(SC_OBJS)
	$(archive)
$(eval $(call installed_lib,snakectl,$(SC_SRCS),SC_CPPFLAGS,SC_CFLAGS,snakewire,))

LIBS += $(SC_LIB)
INSTALL_HEADERS += $(SC_HEADERS)
PC_snakectl_DESC := Snake robot controller (gait, PD, heading and speed laws, supervision)
PC_snakectl_LIBS := -lsnakewire

# Unit tests, one per module: tests/test_ctrl_<module>.c -> build/tests/test_ctrl_<module>
SC_TEST_SRCS := $(sort $(wildcard tests/test_ctrl_*.c))
SC_TESTS     := $(patsubst tests/%.c,$(TESTBIN)/%,$(SC_TEST_SRCS))
SC_TEST_OBJS := $(call objs,$(SC_TEST_SRCS))

$(SC_TEST_OBJS): CPPFLAGS += $(SC_CPPFLAGS) $(CMOCKA_CFLAGS)
$(SC_TESTS): $(TESTBIN)/%: $(OBJDIR)/tests/%.o $$(SC_LIBS)
	$(link)
$(SC_TESTS): LDLIBS += $(CMOCKA_LIBS) $(LDLIBS_M)
TESTS += $(SC_TESTS)

# test_ctrl_turn checks the signs on the plant: it links the kernel too.
$(OBJDIR)/tests/test_ctrl_turn.o: CPPFLAGS += $(KERNEL_CPPFLAGS)
$(TESTBIN)/test_ctrl_turn: $$(KERNEL_LIBS)

# MISRA C:2012 over firmware_ctrl/src and wire/src (cppcheck addon; docs/misra.md).
SCRIPT_TESTS += tests/firmware/test_misra.sh
.PHONY: misra
misra:
	@firmware_ctrl/misra/misra.sh

# The layout check (sc_init, SC_ERR_LAYOUT): test_ctrl_layout (above) is compiled with the
# library's SC_MAX_LINKS; the same source with another one must be refused.
SC_LAYOUT_OTHER_LINKS := 8
$(OBJDIR)/tests/test_ctrl_layout_mismatch.o: tests/test_ctrl_layout.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(SC_CPPFLAGS) $(CMOCKA_CFLAGS) -DSC_MAX_LINKS=$(SC_LAYOUT_OTHER_LINKS) \
	  -DEXPECT_MISMATCH $(CFLAGS) -c $< -o $@
$(TESTBIN)/test_ctrl_layout_mismatch: $(OBJDIR)/tests/test_ctrl_layout_mismatch.o $$(SC_LIBS)
	$(link)
$(TESTBIN)/test_ctrl_layout_mismatch: LDLIBS += $(CMOCKA_LIBS) $(LDLIBS_M)
TESTS += $(TESTBIN)/test_ctrl_layout_mismatch
