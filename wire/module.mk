# wire/: the CAN wire protocol every part speaks: the frame codec (CRC-8 SAE J1850, alive
# counters, scaled signals) and the DBC file.  Portable C99, freestanding, float32; built
# for the host here and for the MCU targets by firmware_ctrl/arm/.  Uses nothing else.
WIRE_CPPFLAGS = -Iwire/include
WIRE_LIB  := $(LIB)/libsnakewire.a
WIRE_LIBS = $(WIRE_LIB)
WIRE_SRCS := wire/src/sw_wire.c
WIRE_DBC  := wire/snake.dbc
# The same portable-core flags as the controller library (last, so they win over C11).
# SW_CRC_TABLE: the CRC-8 by a 256-byte table on the host (the MCU build, which does not
# use these flags, keeps the bitwise loop; sw_wire.c).
WIRE_CFLAGS := -std=c99 -ffreestanding -Wdouble-promotion -Wfloat-conversion -DSW_CRC_TABLE=1

# The CAN FD layout's packed frames (snakewire/sw_fd.h): freestanding like the codec, a
# unit of its own outside wire/src, so the classic MCU image does not take it.
WIRE_FD_SRCS := wire/fd/sw_fd.c
WIRE_SRCS += $(WIRE_FD_SRCS)
$(call objs,$(WIRE_SRCS)): CPPFLAGS += $(WIRE_CPPFLAGS)
$(call objs,$(WIRE_SRCS)): CFLAGS += $(WIRE_CFLAGS)
# The bus-load report (host-side, double precision): in the host library only, not in
# the MCU build (firmware_ctrl/arm takes wire/src/*.c).
# The values without the frames (snakewire/sw_values.h, snake-run's in-memory link): host
# side too, the same freestanding float32 flags as the codec it shares sw_scale.h with.
WIRE_VALUES_SRCS := wire/values/sw_values.c
$(call objs,$(WIRE_VALUES_SRCS)): CPPFLAGS += $(WIRE_CPPFLAGS)
$(call objs,$(WIRE_VALUES_SRCS)): CFLAGS += $(WIRE_CFLAGS)
WIRE_HOST_SRCS := wire/busload/sw_busload.c $(WIRE_VALUES_SRCS)
$(call objs,$(WIRE_HOST_SRCS)): CPPFLAGS += $(WIRE_CPPFLAGS)
$(WIRE_LIB): $(call objs,$(WIRE_SRCS) $(WIRE_HOST_SRCS))
	$(archive)
$(eval $(call installed_lib,snakewire,$(WIRE_SRCS) $(WIRE_HOST_SRCS),WIRE_CPPFLAGS,WIRE_CFLAGS,,))
LIBS += $(WIRE_LIB)
INSTALL_HEADERS += wire/include/snakewire/sw_wire.h wire/include/snakewire/sw_busload.h \
    wire/include/snakewire/sw_values.h \
    wire/include/snakewire/sw_fd.h
PC_snakewire_DESC := Snake robot CAN wire protocol (frame codec, CRC-8, alive counters)
PC_snakewire_LIBS :=

# The codec and the controller's port (cmocka).
TESTS += $(TESTBIN)/test_wire
$(call objs,tests/test_wire.c): CPPFLAGS += $(SC_CPPFLAGS) $(CMOCKA_CFLAGS)
$(TESTBIN)/test_wire: $(call objs,tests/test_wire.c) $$(SC_LIBS)
	$(link)
$(TESTBIN)/test_wire: LDLIBS += $(CMOCKA_LIBS) $(LDLIBS_M)

# DBC cross-check against cantools (tests/bus/test_dbc.sh) uses the codec as a filter.
all: $(TESTBIN)/wire-codec
$(call objs,tests/bus/wire_codec.c): CPPFLAGS += $(WIRE_CPPFLAGS)
$(TESTBIN)/wire-codec: $(call objs,tests/bus/wire_codec.c) $$(WIRE_LIBS)
	$(link)
SCRIPT_TESTS += tests/bus/test_dbc.sh

# The CAN FD layout's codec and frame times (cmocka).
TESTS += $(TESTBIN)/test_wire_fd
$(call objs,tests/test_wire_fd.c): CPPFLAGS += $(WIRE_CPPFLAGS) $(CMOCKA_CFLAGS)
$(TESTBIN)/test_wire_fd: $(call objs,tests/test_wire_fd.c) $$(WIRE_LIBS)
	$(link)
$(TESTBIN)/test_wire_fd: LDLIBS += $(CMOCKA_LIBS) $(LDLIBS_M)
