# tools/busload: snake-busload, the CAN bus-load report (docs/wire.md, "Bus load"), and
# snake-canframe: NAV_CMD frames for cansend, a decoder for candump -L logs, the DBC for N
# links.  Uses wire/.
$(call objs,tools/busload/snake_busload.c tools/busload/snake_canframe.c): CPPFLAGS += $(WIRE_CPPFLAGS)
BUSLOAD := $(BIN)/snake-busload
$(BUSLOAD): $(call objs,tools/busload/snake_busload.c) $$(WIRE_LIBS)
	$(link)
PROGRAMS += $(BUSLOAD)

CANFRAME := $(BIN)/snake-canframe
$(CANFRAME): $(call objs,tools/busload/snake_canframe.c) $$(WIRE_LIBS)
	$(link)
PROGRAMS += $(CANFRAME)

# The bus budget where a bus is configured (docs/wire.md, "Bus load").
SCRIPT_TESTS += tests/bus/test_bus_budget.sh
