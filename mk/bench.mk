# mk/bench.mk - `make bench`: speed and accuracy of the core against
# libfixmath (Debian's libfixmath-dev) and plain double code, in one run.
#
#   make bench         install libfixmath-dev if missing, build, run, print the tables
#   make bench-build   build $(BENCH_BIN) only
#
# Nothing asserts on time and nothing here is part of `make test`.  The bench
# itself is always compiled with -O2 (after the user's CFLAGS, so it wins);
# the libraries it links are the ordinary $(LIB) and $(HOST_LIB) of this
# build, whose flags the binary prints (default CFLAGS: -O2 -g).
# Debian ships libfixmath as /usr/include/libfixmath/fix16.h and
# /usr/lib/<triplet>/liblibfixmath.a, hence -llibfixmath.

BENCH_BIN := $(BUILD)/bench/bench_core
BENCH_SRCS := tests/bench/bench_core.c
BENCH_OPT := -O2
BENCH_LIBFIXMATH ?= -llibfixmath

.PHONY: bench-build bench-deps

bench-deps:
	@tools/deps.sh bench

# The order-only bench-deps installs libfixmath-dev before the compile,
# without making the binary out of date every time.
$(BENCH_BIN): $(BENCH_SRCS) $(LIB) $(HOST_LIB) mk/bench.mk | bench-deps
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) -Itests/bench $(CFLAGS) $(BENCH_OPT) \
	  '-DBENCH_CFLAGS="bench $(BENCH_OPT), library $(strip $(CFLAGS) $(QL_DEFS))"' \
	  -MMD -MP $(BENCH_SRCS) -o $@ $(LIB) $(HOST_LIB) $(BENCH_LIBFIXMATH) $(LDFLAGS) -lm

bench-build: $(BENCH_BIN)

# deps first (so the compile can find <libfixmath/fix16.h>), then build, then run.
bench:
	@tools/deps.sh bench
	@$(MAKE) --no-print-directory bench-build
	./$(BENCH_BIN)
	@$(MAKE) --no-print-directory bench-raster-run
	@$(MAKE) --no-print-directory bench-panel
