# Snake robot simulation and control stack: top-level build.
#   make            build every library and program into build/
#   make run        the main job: a paper scenario end to end (see README)
#   make test       build everything and run every test
#   make bench      benchmarks, printed as tables
#   make firmware   the controller library for an MCU (TARGET=cortex-m4f, ..., all), with its checks
#   make pil        whole missions with the controller in the emulated MCUs
#   make install    PREFIX=/usr/local DESTDIR=
.DEFAULT_GOAL := all
include mk/config.mk
include mk/rules.mk

LIBS :=
PROGRAMS :=
TESTS :=
SCRIPT_TESTS :=
BENCHES :=
PCFILES :=
INSTALL_HEADERS :=
RUN_SCENARIO ?= scenarios/paper_nav_obstacle.json

# Each part of the tree describes itself in its own module.mk (docs/design.md).  The
# order they are read in does not matter (MODULE_ORDER=reverse reads them backwards;
# tests/bus/test_layering.sh checks that the build is the same).
MODULE_MKS := $(sort $(wildcard */module.mk */*/module.mk))
ifeq ($(MODULE_ORDER),reverse)
MODULE_MKS := $(shell printf '%s\n' $(MODULE_MKS) | tac)
endif
include $(MODULE_MKS)

.PHONY: all deps deps-run test test-unit bench-record bench-throughput run bench firmware clean \
        install check-deps \
        build-everything check-opt
all: $(LIBS) $(SHLIBS) $(PROGRAMS) $(PCFILES)

# Installs missing Debian packages (apt-get, sudo when not root); quick when all are there.
# deps-run: the same without the VM kernel that only the vcan tests need (make run).
deps:
	@scripts/deps.sh
deps-run:
	@scripts/deps.sh --no-vm

test: deps
	@$(MAKE) --no-print-directory all $(TESTS)
	@SNAKE_BUILD_DIR=$(BUILD) scripts/run-tests.sh $(TESTS) $(SCRIPT_TESTS)

# The cmocka unit tests only (CI runs them once more under SANITIZE=address,undefined).
test-unit: deps
	@$(MAKE) --no-print-directory all $(TESTS)
	@SNAKE_BUILD_DIR=$(BUILD) scripts/run-tests.sh $(TESTS)

# Every program, library, test and benchmark, without running anything.
build-everything: all $(TESTS) $(filter-out %.sh %.py,$(BENCHES))

# The build at other optimisation levels: everything at -O1 and at -O3 with -Werror, each in
# its own folder (build-O1/, build-O3/), and the unit tests run there.
check-opt: deps
	@set -e; for o in 1 3; do \
	  $(MAKE) --no-print-directory BUILD=build-O$$o OPT="-O$$o -g" build-everything; \
	  $(MAKE) --no-print-directory BUILD=build-O$$o OPT="-O$$o -g" test-unit; done

bench: deps
	@$(MAKE) --no-print-directory all $(filter-out %.sh %.py,$(BENCHES))
	@scripts/run-benches.sh $(BENCHES)

# docs/bench.md: make bench, make firmware, snake-busload and make soak, recorded together;
# with BENCH_ONLY="bench ..." BENCH_SECTION="title": those alone, into that section.
bench-record: all
	@$(if $(BENCH_ONLY),$(MAKE) --no-print-directory $(filter-out %.sh %.py,$(BENCH_ONLY)) && \
	  scripts/record-bench.sh --section "$(BENCH_SECTION)" $(BENCH_ONLY),scripts/record-bench.sh)

# docs/bench.md, "Throughput run": bench_kernel, bench_pinocchio.py and bench_run.py with
# snake-run built at the commit the throughput targets were set on (THROUGHPUT_FILED) and at
# the one before this round's bus path, dynamics step and log rows (THROUGHPUT_BASE) in the
# same rounds (scripts/build-baseline.sh builds them once under build/baselines/).
THROUGHPUT_FILED ?= 7983c9d
THROUGHPUT_BASE ?= 6156365
bench-throughput: all
	@filed=$$(scripts/build-baseline.sh $(THROUGHPUT_FILED)) && \
	 base=$$(scripts/build-baseline.sh $(THROUGHPUT_BASE)) && \
	 SNAKE_RUN_FILED=$$filed SNAKE_RUN_FILED_LABEL="filed $(THROUGHPUT_FILED)" \
	 SNAKE_RUN_BASELINE=$$base SNAKE_RUN_BASELINE_LABEL="main $(THROUGHPUT_BASE)" \
	 $(MAKE) --no-print-directory bench-record BENCH_SECTION="Throughput run" \
	   BENCH_ONLY="build/bench/bench_kernel tools/bench/bench_pinocchio.py tools/run/bench_run.py"

clean:
	rm -rf $(BUILD) build-O1 build-O3 out
	git worktree prune 2>/dev/null || true

# Installs the programs and the installed libraries (static and shared, each with its
# headers and .pc file; the programs' own libraries stay in build/), the generated LCM
# headers and the .lcm files (share/snake/lcmtypes/).
install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include
	$(if $(PROGRAMS),install -m 755 $(PROGRAMS) $(DESTDIR)$(PREFIX)/bin/)
	$(if $(INSTALL_LIBS),install -m 644 $(INSTALL_LIBS) $(DESTDIR)$(PREFIX)/lib/)
	@set -e; for s in $(notdir $(SHLIBS)); do b=$${s%.so.*}; \
	  ln -sf $$s $(DESTDIR)$(PREFIX)/lib/$$b.so.$(SOVERSION); \
	  ln -sf $$b.so.$(SOVERSION) $(DESTDIR)$(PREFIX)/lib/$$b.so; done
	$(if $(PCFILES),install -m 644 $(PCFILES) $(DESTDIR)$(PREFIX)/lib/pkgconfig/)
	@set -e; for h in $(INSTALL_HEADERS); do \
	  dst=$(DESTDIR)$(PREFIX)/include/$${h#*/include/}; \
	  install -d $$(dirname $$dst); install -m 644 $$h $$dst; done
	@set -e; for h in $(INSTALL_GEN_HEADERS); do \
	  dst=$(DESTDIR)$(PREFIX)/include/$${h#$(GEN)/}; \
	  install -d $$(dirname $$dst); install -m 644 $$h $$dst; done
	$(if $(INSTALL_DATA),install -d $(DESTDIR)$(PREFIX)/share/snake/lcmtypes)
	$(if $(INSTALL_DATA),install -m 644 $(INSTALL_DATA) $(DESTDIR)$(PREFIX)/share/snake/lcmtypes/)

# pkg-config file for a library: $(BUILD)/pkgconfig/NAME.pc, from PC_<NAME>_DESC and PC_<NAME>_LIBS.
# The .pc files carry PREFIX: a stamp that changes with it makes them follow.
PREFIX_STAMP := $(BUILD)/pkgconfig/.prefix
$(PREFIX_STAMP): FORCE
	@mkdir -p $(@D)
	@echo '$(PREFIX)' | cmp -s - $@ || echo '$(PREFIX)' > $@
$(BUILD)/pkgconfig/%.pc: Makefile $(PREFIX_STAMP)
	@mkdir -p $(@D)
	@printf 'prefix=%s\nlibdir=$${prefix}/lib\nincludedir=$${prefix}/include\n\nName: %s\nDescription: %s\nVersion: $(VERSION)\nLibs: -L$${libdir} -l%s %s\nCflags: -I$${includedir}\n' \
	  '$(PREFIX)' '$*' '$(PC_$*_DESC)' '$*' '$(PC_$*_LIBS)' > $@

-include $(shell find $(OBJDIR) -name '*.d' 2>/dev/null)
