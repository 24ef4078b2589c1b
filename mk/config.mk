# Build configuration shared by every module.  Plain GNU make, no generated files.
BUILD   ?= build
BIN     := $(BUILD)/bin
LIB     := $(BUILD)/lib
OBJDIR  := $(BUILD)/obj
TESTBIN := $(BUILD)/tests
GEN     := $(BUILD)/gen

PREFIX  ?= /usr/local
DESTDIR ?=

CC      ?= cc
AR      ?= ar
# make's built-in default for CC is "cc"; keep it unless the user chose another.
PKG_CONFIG ?= pkg-config

WARN := -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
        -Wpointer-arith -Wcast-qual -Wwrite-strings -Wundef -Wformat=2 -Wvla \
        -Wold-style-definition -Werror
OPT  ?= -O2 -g
# No -ffast-math anywhere: runs must be bit-identical run after run.
CFLAGS   ?= $(OPT)
CFLAGS   += -std=c11 $(WARN) -fno-strict-aliasing
CPPFLAGS += -D_POSIX_C_SOURCE=200809L -MMD -MP
LDLIBS_M := -lm

# Sanitizers: make test SANITIZE=address,undefined (every host object and program; the
# MCU builds are untouched).  Errors abort the test that hit them (scripts/run-tests.sh
# sets the runtime options and the suppressions of tests/sanitize/).
SANITIZE ?=
ifneq ($(SANITIZE),)
CFLAGS  += -fsanitize=$(SANITIZE) -fno-omit-frame-pointer -fno-sanitize-recover=all
LDFLAGS += -fsanitize=$(SANITIZE)
endif
# Objects follow a change of compiler or flags (e.g. SANITIZE or OPT on the command line).
CONFIG_STAMP := $(BUILD)/.config
CONFIG_TEXT := $(CC) $(CFLAGS) $(LDFLAGS)

CMOCKA_CFLAGS := $(shell $(PKG_CONFIG) --cflags cmocka 2>/dev/null)
CMOCKA_LIBS   := $(shell $(PKG_CONFIG) --libs cmocka 2>/dev/null || echo -lcmocka)
LCM_CFLAGS    := $(shell $(PKG_CONFIG) --cflags lcm 2>/dev/null)
LCM_LIBS      := $(shell $(PKG_CONFIG) --libs lcm 2>/dev/null || echo -llcm)
JANSSON_CFLAGS:= $(shell $(PKG_CONFIG) --cflags jansson 2>/dev/null)
JANSSON_LIBS  := $(shell $(PKG_CONFIG) --libs jansson 2>/dev/null || echo -ljansson)
