# tools/common: helpers shared by the programs (scenario loader, CSV and JSON writers,
# atomic output files, output folders).  Uses kernel/ and firmware_ctrl/ (their settings).
TOOLS_COMMON_SRCS := tools/common/scenario.c tools/common/csv.c tools/common/atomic_file.c \
                     tools/common/binlog.c \
                     tools/common/dirs.c tools/common/cli.c
TOOLS_COMMON_CPPFLAGS = -Itools/common $(KERNEL_CPPFLAGS) $(SC_CPPFLAGS) $(JANSSON_CFLAGS)
TOOLS_COMMON_LIB := $(LIB)/libsnaketools.a
TOOLS_COMMON_LIBS = $(TOOLS_COMMON_LIB)
TOOLS_COMMON_LDLIBS = $(JANSSON_LIBS)

$(call objs,$(TOOLS_COMMON_SRCS)): CPPFLAGS += $(TOOLS_COMMON_CPPFLAGS)
# The one place the programs' --version comes from (mk/rules.mk VERSION).
$(call objs,tools/common/cli.c): CPPFLAGS += -DSNAKE_VERSION='"$(VERSION)"'
$(TOOLS_COMMON_LIB): $(call objs,$(TOOLS_COMMON_SRCS))
	$(archive)
LIBS += $(TOOLS_COMMON_LIB)

$(TESTBIN)/test_scenario: $(call objs,tests/test_scenario.c) $(TOOLS_COMMON_LIBS)
	$(link)
$(TESTBIN)/test_scenario: LDLIBS += $(JANSSON_LIBS) $(CMOCKA_LIBS) $(LDLIBS_M)
$(call objs,tests/test_scenario.c): CPPFLAGS += $(TOOLS_COMMON_CPPFLAGS) $(CMOCKA_CFLAGS)
TESTS += $(TESTBIN)/test_scenario

# Every program in $(BIN) follows the one command-line style (tools/common/cli.h).
SCRIPT_TESTS += tests/test_cli_style.sh
