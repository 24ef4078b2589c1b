# tools/busload: snake-busload, the CAN bus-load report (docs/wire.md, "Bus load"), and
# snake-canframe: NAV_CMD frames for cansend, a decoder for candump -L logs, the DBC for N
# links.  Uses wire/ and tools/common (the command line, cli.h).
$(call objs,tools/busload/snake_busload.c tools/busload/snake_canframe.c): CPPFLAGS += $(WIRE_CPPFLAGS) \
    $(TOOLS_COMMON_CPPFLAGS)
BUSLOAD := $(BIN)/snake-busload
$(BUSLOAD): $(call objs,tools/busload/snake_busload.c) $$(TOOLS_COMMON_LIBS) $$(WIRE_LIBS)
	$(link)
PROGRAMS += $(BUSLOAD)

CANFRAME := $(BIN)/snake-canframe
$(CANFRAME): $(call objs,tools/busload/snake_canframe.c) $$(TOOLS_COMMON_LIBS) $$(WIRE_LIBS)
	$(link)
PROGRAMS += $(CANFRAME)

# The bus budget where a bus is configured (docs/wire.md, "Bus load").
SCRIPT_TESTS += tests/bus/test_bus_budget.sh
