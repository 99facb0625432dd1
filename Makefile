# qlight - top-level Makefile.
#
#   make                 build/libqlight.a (host, or CROSS_COMPILE=arm-none-eabi-)
#   make demo            render the demo scene to out/demo.ppm
#   make test            every check of the suite; ends with "N passed, N failed"
#   make bench           speed and accuracy figures (never asserted)
#   make install         PREFIX=/usr/local DESTDIR= : headers, library, qlight.pc
#
# Conventions: CROSS_COMPILE prefixes the tools, CC/AR/CFLAGS/LDFLAGS are the
# user's; the library's own flags (QL_LIB_FLAGS) are kept apart from them.
# Parts of the project add their targets in mk/*.mk.

.DEFAULT_GOAL := all
.SUFFIXES:
.DELETE_ON_ERROR:

CROSS_COMPILE ?=
ifeq ($(origin CC),default)
CC := $(CROSS_COMPILE)gcc
endif
ifeq ($(origin AR),default)
AR := $(CROSS_COMPILE)ar
endif
CFLAGS ?= -O2 -g
LDFLAGS ?=
PREFIX ?= /usr/local
DESTDIR ?=

# BUILD is where every output goes; variants of the suite use their own.
BUILD ?= build
# QL_DEFS: -D options for the library (e.g. -DQL_CONFIG_WIDE_MUL=0).
QL_DEFS ?=
# SAN: sanitizer flags applied to everything of a build (library, ports, tests).
SAN ?=

QLIGHT_DIR := .
include qlight.mk

# The warning set of the project (see ../shared/STYLE.md), used everywhere.
QL_WARN := -Wall -Wextra -Wpedantic -Wdouble-promotion -Wshadow -Wcast-align \
	-Wundef -Wmissing-prototypes -Wstrict-prototypes -Wcast-qual \
	-Wpointer-arith -Wwrite-strings -Wvla -Wformat=2
QL_LIB_FLAGS := $(QLIGHT_CFLAGS) $(QLIGHT_CPPFLAGS) $(QL_WARN)
# Host port, tools and tests: hosted C99 with POSIX.
QL_HOST_FLAGS := -std=c99 -D_POSIX_C_SOURCE=200809L $(QLIGHT_CPPFLAGS) -Iports/host $(QL_WARN)

LIB_SRCS := $(patsubst ./%,%,$(QLIGHT_SRCS))
LIB_OBJS := $(LIB_SRCS:%.c=$(BUILD)/obj/%.o)
LIB := $(BUILD)/libqlight.a

# The host port (ports/host): its own library; parts add to HOST_SRCS.
HOST_SRCS := ports/host/ref/ref.c
HOST_LIB := $(BUILD)/libqlight-host.a
# The generated meshes (teapot), built by mk/scene.mk.
ASSETS_LIB := $(BUILD)/libqlight-assets.a

# Test binaries: TEST_CORE_BINS run in every variant of the suite (including
# the 16x16-partial-product build), TEST_BINS in the main and sanitizer runs.
TEST_CORE_BINS :=
TEST_BINS :=
# Extra checks run by `make test` (shell commands, see tests/run.sh).
TEST_CHECKS :=

all: $(LIB)

-include mk/*.mk

HOST_OBJS = $(HOST_SRCS:%.c=$(BUILD)/obj/%.o)

$(BUILD)/obj/src/%.o: src/%.c
	@mkdir -p $(dir $@)
	$(CC) $(QL_LIB_FLAGS) $(QL_DEFS) $(CFLAGS) $(SAN) -MMD -MP -c $< -o $@

$(BUILD)/obj/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) $(CFLAGS) $(SAN) -MMD -MP -c $< -o $@

$(LIB): $(LIB_OBJS)
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $^

$(HOST_LIB): $(HOST_OBJS)
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $^

$(BUILD)/tests/%: tests/%.c $(HOST_LIB) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) -Itests $(QL_DEFS) $(CFLAGS) $(SAN) -MMD -MP $< -o $@ $(HOST_LIB) $(LIB) $(LDFLAGS) -lm

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)

# ---------------------------------------------------------------- tests
.PHONY: all test test-bins test-core-bins bench demo install clean cross-check

test-bins: $(TEST_BINS) $(TEST_CORE_BINS)
test-core-bins: $(TEST_CORE_BINS)

ASAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
TOTALS = build/test-totals

# Each group adds "passed failed" to $(TOTALS); a group whose build fails
# counts as one failure, so the closing line is always printed.
define run_group
	@echo "==== $(1)"
	@if $(MAKE) --no-print-directory $(2); then \
	  RUN_TOTALS=$(TOTALS) tests/run.sh $(3) || true; \
	else echo "FAIL: build of group '$(1)'"; echo "0 1" >> $(TOTALS); fi
endef

test:
	@tools/deps.sh host test
	@tools/sanitizer-env.sh -q || echo "make test: the ASan run below may hang (see above)"
	@mkdir -p build; rm -f $(TOTALS)
	$(call run_group,host (gcc $(CFLAGS)),test-bins,$(addprefix ./,$(TEST_CORE_BINS) $(TEST_BINS)) $(TEST_CHECKS))
	$(call run_group,16x16 partial products (QL_CONFIG_WIDE_MUL=0),BUILD=build/narrow QL_DEFS=-DQL_CONFIG_WIDE_MUL=0 test-core-bins,$(foreach b,$(TEST_CORE_BINS),"QL_EXPECT_WIDE_MUL=0 ./$(subst build/,build/narrow/,$(b))"))
	$(call run_group,clang ASan+UBSan,BUILD=build/asan CC=clang "SAN=$(ASAN_FLAGS)" test-bins,$(foreach b,$(TEST_CORE_BINS) $(TEST_BINS),./$(subst build/,build/asan/,$(b))))
	@awk '{p += $$1; f += $$2} END {printf "%d passed, %d failed\n", p, f; exit (f > 0)}' $(TOTALS)

# ---------------------------------------------------------------- install
define QLIGHT_PC
prefix=$(PREFIX)
libdir=$${prefix}/lib
includedir=$${prefix}/include

Name: qlight
Description: integer-only lighting and rasterization for microcontrollers
Version: $(QL_VERSION)
Libs: -L$${libdir} -lqlight
Cflags: -I$${includedir}
endef
export QLIGHT_PC
QL_VERSION = $(shell sed -n 's/^\#define QL_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\).*/\2/p' include/qlight/qlight.h | paste -sd.)

$(BUILD)/qlight.pc: include/qlight/qlight.h Makefile
	@mkdir -p $(dir $@)
	echo "$$QLIGHT_PC" > $@

install: $(LIB) $(BUILD)/qlight.pc
	install -d $(DESTDIR)$(PREFIX)/include/qlight $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 644 include/qlight/*.h $(DESTDIR)$(PREFIX)/include/qlight/
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/
	install -m 644 $(BUILD)/qlight.pc $(DESTDIR)$(PREFIX)/lib/pkgconfig/

clean:
	rm -rf build out
