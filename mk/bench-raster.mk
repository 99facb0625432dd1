# mk/bench-raster.mk - the rasterizer's part of `make bench` (issue 3,
# "Speed and memory"): Mpix/s of the draw call against the double pipeline,
# the RAM of a banded 240x240 frame, and a callgrind profile on request.
#
#   make bench                 ... then runs bench-raster-run (see mk/bench.mk)
#   make bench-raster-run      build and run $(BR_BIN) with the stack figures
#   make bench-raster-profile  callgrind over the Phong sphere (not in bench)
#
# Stack: the library is compiled once more, with the same flags as
# $(LIB) plus -fstack-usage -fcallgraph-info=su, into $(BR_DIR)/su, and
# tests/mcu/size.sh finds ql_draw_band's deepest chain there; with the Arm
# toolchain installed, also in mk/firmware.mk's Cortex-M0+ -O2 library.

BR_DIR := $(BUILD)/bench-raster
BR_BIN := $(BR_DIR)/bench_raster
BR_SRCS := tests/bench/bench_raster.c
BR_OPT := -O2
BR_SU_OBJS := $(LIB_SRCS:src/%.c=$(BR_DIR)/su/%.o)
BR_STACK := $(BR_DIR)/stack.txt
BR_M0_LIB := build/fw/lib/m0plus-O2/libqlight.a
BR_ENTRIES := ql_draw_band ql_draw_begin ql_frame_render

$(BR_BIN): $(BR_SRCS) $(LIB) $(HOST_LIB) $(ASSETS_LIB) mk/bench-raster.mk
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) -Itests/bench $(CFLAGS) $(BR_OPT) \
	  '-DBENCH_CFLAGS="bench $(BR_OPT), library $(strip $(CFLAGS) $(QL_DEFS))"' \
	  -MMD -MP $(BR_SRCS) -o $@ $(HOST_LIB) $(ASSETS_LIB) $(LIB) $(LDFLAGS) -lm

$(BR_DIR)/su/%.o: src/%.c
	@mkdir -p $(dir $@)
	$(CC) $(QL_LIB_FLAGS) $(QL_DEFS) $(CFLAGS) -fstack-usage -fcallgraph-info=su -MMD -MP -c $< -o $@

# Only the stack lines of size.sh (its module table is make size's business).
$(BR_STACK): $(BR_SU_OBJS) tests/mcu/size.sh
	@tests/mcu/size.sh size "host x86-64 $(CC) $(strip $(CFLAGS) $(QL_DEFS))" $(BR_DIR)/su \
	  $(BR_ENTRIES) | grep -E '^== |stack ' > $@.tmp
	@if command -v arm-none-eabi-gcc >/dev/null 2>&1 && \
	    $(MAKE) --no-print-directory $(BR_M0_LIB) >/dev/null; then \
	  tests/mcu/size.sh arm-none-eabi-size "cortex-m0plus -O2 (mk/firmware.mk library)" \
	    $(dir $(BR_M0_LIB)) $(BR_ENTRIES) | grep -E '^== |stack ' >> $@.tmp; \
	else echo "== cortex-m0plus: arm-none-eabi-gcc not available" >> $@.tmp; fi
	@mv $@.tmp $@

.PHONY: bench-raster-build bench-raster-run bench-raster-profile
bench-raster-build: $(BR_BIN) $(BR_STACK)

bench-raster-run: bench-raster-build
	./$(BR_BIN) --stack $(BR_STACK)

# One callgrind run each of 3 Phong sphere frames (ql_shade per pixel), the
# same prepared, 3 prepared Phong teapot frames and 3 Gouraud teapot frames (RGB565 BE):
# functions by their own (exclusive) instructions,
# inlined code summed into the function it was written as
# (callgrind_annotate lists inlined parts under their header's file).
BR_PROFILE_FRAMES ?= 3
BR_PROFILE_TOP = callgrind_annotate --threshold=100 $(1) 2>/dev/null | awk ' \
	  /PROGRAM TOTALS/ { t = $$1; gsub(",", "", t); tot = t; next } \
	  /file:function/ { on = 1; next } \
	  on && /^-/ { next } \
	  on && /^ *$$/ { if (seen) on = 0; next } \
	  on { seen = 1; n = $$1; gsub(",", "", n); f = $$0; sub(/^.*%\) +/, "", f); \
	    sub(/ \[.*$$/, "", f); sub(/^.*:/, "", f); s[f] += n } \
	  END { for (f in s) printf "%12d %6.2f%%  %s\n", s[f], 100 * s[f] / tot, f }' | sort -rn | head -12
bench-raster-profile: $(BR_BIN)
	@command -v valgrind >/dev/null || tools/deps.sh bench
	valgrind -q --tool=callgrind --callgrind-out-file=$(BR_DIR)/callgrind-phong.out \
	  ./$(BR_BIN) --profile-phong-sphere $(BR_PROFILE_FRAMES)
	valgrind -q --tool=callgrind --callgrind-out-file=$(BR_DIR)/callgrind-prepared.out \
	  ./$(BR_BIN) --profile-prepared-sphere $(BR_PROFILE_FRAMES)
	valgrind -q --tool=callgrind --callgrind-out-file=$(BR_DIR)/callgrind-prepared-teapot.out \
	  ./$(BR_BIN) --profile-prepared-teapot $(BR_PROFILE_FRAMES)
	valgrind -q --tool=callgrind --callgrind-out-file=$(BR_DIR)/callgrind-gouraud.out \
	  ./$(BR_BIN) --profile-gouraud-teapot $(BR_PROFILE_FRAMES)
	@echo "== Phong sphere 240x240: own instructions per function (share of the run)"
	@$(call BR_PROFILE_TOP,$(BR_DIR)/callgrind-phong.out)
	@echo "== Phong sphere 240x240, prepared (params.prep, ql_shade_fast): own instructions per function"
	@$(call BR_PROFILE_TOP,$(BR_DIR)/callgrind-prepared.out)
	@echo "== Phong teapot 320x240, prepared: own instructions per function"
	@$(call BR_PROFILE_TOP,$(BR_DIR)/callgrind-prepared-teapot.out)
	@echo "== Gouraud teapot 320x240: own instructions per function (share of the run)"
	@$(call BR_PROFILE_TOP,$(BR_DIR)/callgrind-gouraud.out)
	@echo "(inclusive view: callgrind_annotate --inclusive=yes $(BR_DIR)/callgrind-*.out)"
