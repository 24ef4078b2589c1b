# nav/: navigation (paper section IV): scan clustering, PTEM, virtual target, decision
# rules.  C11, double, no dependence on the kernel: it knows the robot only by messages.
NAV_SRCS := nav/src/cluster.c nav/src/ptem.c nav/src/guidance.c nav/src/decision.c nav/src/nav.c
NAV_LIB  := $(LIB)/libsnakenav.a
NAV_CPPFLAGS = -Inav/include
NAV_LIBS = $(NAV_LIB)

$(call objs,$(NAV_SRCS)): CPPFLAGS += $(NAV_CPPFLAGS)
$(NAV_LIB): $(call objs,$(NAV_SRCS)) ; $(archive)
$(eval $(call installed_lib,snakenav,$(NAV_SRCS),NAV_CPPFLAGS,NAV_OWN_CFLAGS,,-lm))

LIBS += $(NAV_LIB)
PC_snakenav_DESC := Snake robot navigation: PTEM from range scans, virtual-target guidance, decision rules
PC_snakenav_LIBS := -lm
INSTALL_HEADERS += $(wildcard nav/include/snakenav/*.h)

# cmocka tests, one per module
NAV_TESTS := cluster ptem guidance decision nav
$(foreach t,$(NAV_TESTS),$(eval $(TESTBIN)/test_nav_$(t): $(OBJDIR)/tests/test_nav_$(t).o $(NAV_LIB) ; $$(link)))
$(patsubst %,$(OBJDIR)/tests/test_nav_%.o,$(NAV_TESTS)): CPPFLAGS += $(NAV_CPPFLAGS) $(CMOCKA_CFLAGS)
$(patsubst %,$(TESTBIN)/test_nav_%,$(NAV_TESTS)): LDLIBS += $(CMOCKA_LIBS) $(LDLIBS_M)
TESTS += $(patsubst %,$(TESTBIN)/test_nav_%,$(NAV_TESTS))
