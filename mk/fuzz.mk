# mk/fuzz.mk - robustness: libFuzzer targets, the unit suite under gcc's
# sanitizers and under valgrind (issue 6).
#
#   make fuzz FUZZ_SECONDS=N   every fuzz target for N s, FUZZ_JOBS (2) at a time;
#                              prints executions and coverage per target, fails
#                              if a target crashed or broke an invariant
#   make fuzz-build            build the fuzz targets only (build/fuzz/fuzzers/)
#   make test-sanitize-gcc     the unit suite built with gcc ASan+UBSan (build/gsan)
#   make test-valgrind         the unit suite (default build) under valgrind memcheck,
#                              QL_TEST_SCALE=$(VALGRIND_SCALE)
# Each ends with "N passed, N failed"; build/{fuzz,gsan,valgrind}-totals hold
# the "P F" counts for .ci/run.
#
# Fuzz targets are listed only when the library module they exercise is in
# the tree (header present and source listed in qlight.mk), so a target is
# never skipped-as-passed: it is either built and run, or absent.

# Tests of this part, in every run of the suite (make test, test-sanitize-gcc,
# test-valgrind): one case per contract sentence, and a regression test for
# every bug the fuzzers found (inputs in tests/fuzz/crashes).
TEST_BINS += $(BUILD)/tests/test_contract
TEST_BINS += $(BUILD)/tests/test_regress_panel
TEST_BINS += $(BUILD)/tests/test_regress_reflect
TEST_BINS += $(BUILD)/tests/test_regress_raster
TEST_BINS += $(BUILD)/tests/test_regress_frame
TEST_BINS += $(BUILD)/tests/test_regress_shade

FUZZ_SECONDS ?= 10
FUZZ_JOBS ?= 2
FUZZ_BUILD := build/fuzz
FUZZ_BIN_DIR := $(FUZZ_BUILD)/fuzzers
FUZZ_SAN := -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all \
	-fno-omit-frame-pointer
FUZZ_CFLAGS := -O1 -g

# have_mod HEADER, SOURCE: non-empty when the module exists.
fz_have = $(and $(wildcard include/qlight/$(1)),$(filter $(2),$(QLIGHT_SRC_NAMES)))

# Recursively expanded: HOST_SRCS grows in mk files read after this one, so
# the list is only used in recipes (expanded after every makefile is read).
fz_list = fuzz_fix fuzz_shade \
	$(if $(filter shade_fast.c,$(QLIGHT_SRC_NAMES)),fuzz_shade_fast) \
	$(if $(and $(call fz_have,panel.h,panel.c),$(filter ports/host/panel_emu.c,$(HOST_SRCS))),fuzz_panel) \
	$(if $(call fz_have,raster.h,raster.c),fuzz_raster) \
	$(if $(and $(call fz_have,mesh.h,mesh.c),$(call fz_have,draw.h,draw.c)),fuzz_mesh) \
	$(if $(and $(wildcard ports/host/obj.h),$(filter ports/host/obj.c,$(HOST_SRCS))),fuzz_obj)
FUZZ_TARGETS = $(strip $(fz_list))

# Built inside the sub-make (BUILD=$(FUZZ_BUILD) CC=clang SAN=$(FUZZ_SAN)):
# the library and host port carry coverage instrumentation, the target
# links libFuzzer's main.
$(BUILD)/fuzzers/%: tests/fuzz/%.c tests/fuzz/fz.h $(HOST_LIB) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) -Itests -Itests/fuzz $(CFLAGS) \
	  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer \
	  -MMD -MP $< -o $@ $(HOST_LIB) $(LIB) $(LDFLAGS) -lm

.PHONY: fuzz fuzz-build fuzz-bins fuzz-deps fuzz-list test-sanitize-gcc test-valgrind

fuzz-list:
	@echo $(FUZZ_TARGETS)

fuzz-bins:
	@$(MAKE) --no-print-directory $(addprefix $(BUILD)/fuzzers/,$(FUZZ_TARGETS))

fuzz-deps:
	@tools/deps.sh host fuzz

fuzz-build: fuzz-deps
	@$(MAKE) --no-print-directory BUILD=$(FUZZ_BUILD) CC=clang "CFLAGS=$(FUZZ_CFLAGS)" \
	  "SAN=$(FUZZ_SAN)" fuzz-bins

fuzz: fuzz-build
	@tools/sanitizer-env.sh -q
	@rm -f build/fuzz-totals
	@echo "fuzz: targets $(FUZZ_TARGETS), $(FUZZ_SECONDS) s each, $(FUZZ_JOBS) at a time"
	@start=$$(date +%s); FUZZ_TOTALS=build/fuzz-totals tests/fuzz/run.sh $(FUZZ_SECONDS) \
	  $(FUZZ_JOBS) $(FUZZ_BIN_DIR) $(FUZZ_TARGETS); rc=$$?; \
	  echo "fuzz: took $$(( $$(date +%s) - start )) s"; exit $$rc

# ---------------------------------------------------------------- gcc sanitizers
GSAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
GSAN_TOTALS := build/gsan-totals
GSAN_RUN = $(foreach b,$(TEST_CORE_BINS) $(TEST_BINS),./$(subst build/,build/gsan/,$(b)))

test-sanitize-gcc:
	@tools/deps.sh host
	@tools/sanitizer-env.sh
	@mkdir -p build; rm -f $(GSAN_TOTALS)
	@echo "==== gcc ASan+UBSan ($(GSAN_FLAGS))"
	@start=$$(date +%s); \
	if $(MAKE) --no-print-directory BUILD=build/gsan CC=gcc "SAN=$(GSAN_FLAGS)" test-bins; then \
	  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
	  RUN_TOTALS=$(GSAN_TOTALS) tests/run.sh $(GSAN_RUN) || true; \
	else echo "FAIL: build of the gcc sanitizer suite"; echo "0 1" >> $(GSAN_TOTALS); fi; \
	echo "test-sanitize-gcc: took $$(( $$(date +%s) - start )) s"
	@awk '{p += $$1; f += $$2} END {printf "%d passed, %d failed\n", p, f; exit (f > 0)}' $(GSAN_TOTALS)

# ---------------------------------------------------------------- valgrind
# Random-case counts scaled by QL_TEST_SCALE (tests/qtest.h qt_scaled).
VALGRIND_SCALE ?= 0.01
VALGRIND := valgrind -q --tool=memcheck --error-exitcode=99 --leak-check=full \
	--errors-for-leak-kinds=definite,indirect,possible --track-origins=no
VALGRIND_TOTALS := build/valgrind-totals
VALGRIND_RUN = $(foreach b,$(TEST_CORE_BINS) $(TEST_BINS),"QL_TEST_SCALE=$(VALGRIND_SCALE) $(VALGRIND) ./$(b)")

test-valgrind:
	@tools/deps.sh host fuzz
	@mkdir -p build; rm -f $(VALGRIND_TOTALS)
	@echo "==== valgrind memcheck (QL_TEST_SCALE=$(VALGRIND_SCALE))"
	@start=$$(date +%s); \
	if $(MAKE) --no-print-directory test-bins; then \
	  RUN_TOTALS=$(VALGRIND_TOTALS) tests/run.sh $(VALGRIND_RUN) || true; \
	else echo "FAIL: build of the suite"; echo "0 1" >> $(VALGRIND_TOTALS); fi; \
	echo "test-valgrind: took $$(( $$(date +%s) - start )) s"
	@awk '{p += $$1; f += $$2} END {printf "%d passed, %d failed\n", p, f; exit (f > 0)}' $(VALGRIND_TOTALS)
