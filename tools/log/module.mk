# tools/log: snake-log, a run's log.bin (docs/logs.md) as its log.csv, byte for byte, and
# the tests of the binary log (the writer in tools/run, the readers in tools/render and
# python/snake).  Uses tools/common (binlog.c) and tools/run's run_fmt.h.
$(call objs,tools/log/snake_log.c): CPPFLAGS += -Itools/common -Itools/run
$(BIN)/snake-log: $(call objs,tools/log/snake_log.c) $$(TOOLS_COMMON_LIBS)
	$(link)
$(BIN)/snake-log: LDLIBS += $(TOOLS_COMMON_LDLIBS) $(LDLIBS_M)
PROGRAMS += $(BIN)/snake-log
SCRIPT_TESTS += tests/log/test_binlog.sh
