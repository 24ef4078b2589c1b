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

$(OBJDIR)/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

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
