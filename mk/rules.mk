# Generic rules.  Each module (a folder with a module.mk) lists its sources and exports,
# as recursive (=) variables so that the order the modules are read in never matters:
#   <M>_CPPFLAGS  what a user of M adds to its own objects (M's include path and those its
#                 public headers need)
#   <M>_LIBS      M's library followed by the libraries it needs, in link order
#   <M>_LDLIBS    system libraries M needs at link time
# A user adds them to its own targets only (`$(call objs,...): CPPFLAGS += $(M_CPPFLAGS)`);
# no module appends to the global flags or edits another module's targets.  Prerequisites
# naming another module's variables are written $$(M_LIBS) (second expansion, below), so
# they are read when every module is known.  docs/design.md has the table of which module
# may use which; tests/bus/test_layering.sh checks it.
# A module's module.mk appends to these registries:
#   LIBS        static libraries it builds   (built by `all`, installed)
#   PROGRAMS    programs in $(BIN)            (built by `all`, installed)
#   TESTS       cmocka test binaries          (run by `make test`)
#   SCRIPT_TESTS test scripts (exit 0 = pass) (run by `make test`, after TESTS)
#   BENCHES     benchmark programs/scripts    (run by `make bench`)
#   HEADERS_<lib> public headers to install, PCFILES pkg-config files
# Helpers:
#   $(call objs,SRCS)  object files for C sources
objs = $(patsubst %.c,$(OBJDIR)/%.o,$(1))
.SECONDEXPANSION:

$(OBJDIR)/%.o: %.c $(CONFIG_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@
$(CONFIG_STAMP): FORCE
	@mkdir -p $(@D)
	@echo '$(CONFIG_TEXT)' | cmp -s - $@ || echo '$(CONFIG_TEXT)' > $@
.PHONY: FORCE
FORCE:

# Position-independent objects for the shared libraries: build/obj/pic/<path>.o.
picobjs = $(patsubst %.c,$(OBJDIR)/pic/%.o,$(1))
$(OBJDIR)/pic/%.o: %.c $(CONFIG_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -fPIC -c $< -o $@

# An installed library (headers in INSTALL_HEADERS, a .pc file): the static archive the
# module builds, plus a versioned shared library with its soname and links.
#   $(eval $(call installed_lib,NAME,SRCS,CPPFLAGS_VAR,CFLAGS_VAR,SHARED_DEPS,LDLIBS))
# NAME: snakekernel for libsnakekernel; CPPFLAGS_VAR/CFLAGS_VAR: names of the variables with
# the flags its objects get; SHARED_DEPS: names of the installed libraries it needs
# (DT_NEEDED); LDLIBS: system libraries.  Also writes PC_<NAME>_LIBS's default.
VERSION   := 0.1.0
SOVERSION := 0
define installed_lib
INSTALL_LIBS += $(LIB)/lib$(1).a $(LIB)/lib$(1).so.$(VERSION)
SHLIBS += $(LIB)/lib$(1).so.$(VERSION)
PCFILES += $(BUILD)/pkgconfig/$(1).pc
$(call picobjs,$(2)): CPPFLAGS += $$($(3))
$(call picobjs,$(2)): CFLAGS += $$($(4))
$(LIB)/lib$(1).so.$(VERSION): $(call picobjs,$(2)) $(foreach d,$(5),$(LIB)/lib$(d).so.$(VERSION))
	@mkdir -p $$(@D)
	$$(CC) -shared $$(LDFLAGS) -Wl,-soname,lib$(1).so.$(SOVERSION) -o $$@ $$(filter %.o,$$^) \
	  -L$(LIB) $(foreach d,$(5),-l$(d)) $(6)
	ln -sf lib$(1).so.$(VERSION) $(LIB)/lib$(1).so.$(SOVERSION)
	ln -sf lib$(1).so.$(SOVERSION) $(LIB)/lib$(1).so
endef

# Archive:  $(LIB)/libfoo.a: $(call objs,...) ; $(archive)
define archive
@mkdir -p $(@D)
rm -f $@
$(AR) rcs $@ $^
endef

# Link a program or test from the objects and archives in its prerequisites.  Archives
# keep their order and repeats ($+): a library listed again after a later one that needs
# it resolves that one's references.  Set <target>: LDLIBS += ... for extra libraries.
define link
@mkdir -p $(@D)
$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $(filter %.o,$^) $(filter %.a,$+) $(LDLIBS)
endef
