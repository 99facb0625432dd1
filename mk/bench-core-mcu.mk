# mk/bench-core-mcu.mk - instruction counts of the core arithmetic and of
# ql_shade_fast on cortex-m0plus code (qemu mps2-an385, -icount), at -O2
# and -Os: the core's own tuning loop (figures, never asserted).
#
#   make bench-core-mcu   -> build/fw/bench-core/table.txt
# Reuses mk/firmware.mk's libraries, runtime and link command (this file is
# read before it, so paths are spelled out and its variables are expanded
# only in recipes).

BCF_B := build/fw/mps2-an385
BCF_OPTS := O2 Os

define bcf_rules
$(BCF_B)/bench-core-$(1)/bench_core_fast.o: examples/firmware/bench_core_fast.c examples/firmware/fw.h
	@mkdir -p $$(dir $$@)
	$$(FW_CC_m0plus) $$(FW_CFLAGS) $$(FW_ARCH_m0plus) -DFW_LIB_OPT='"$(1)"' -c $$< -o $$@
$(BCF_B)/bench-core-$(1).elf: $(BCF_B)/bench-core-$(1)/bench_core_fast.o \
		build/fw/lib/m0plus-$(1)/libqlight.a $(BCF_B)/librt-nofloat.a
	$$(call fw_link_cmd,mps2-an385,$$@,$$< build/fw/lib/m0plus-$(1)/libqlight.a,librt-nofloat,)
endef
$(foreach o,$(BCF_OPTS),$(eval $(call bcf_rules,$(o))))

.PHONY: bench-core-mcu
bench-core-mcu: fw-deps $(foreach o,$(BCF_OPTS),$(BCF_B)/bench-core-$(o).elf)
	@mkdir -p build/fw/bench-core
	@for o in $(BCF_OPTS); do \
	  tests/mcu/qemu.sh --icount 6 --timeout 120 mps2-an385 \
	    $(BCF_B)/bench-core-$$o.elf > build/fw/bench-core/$$o.txt 2>&1 || \
	    { echo "bench-core-mcu: -$$o failed"; tail -5 build/fw/bench-core/$$o.txt; exit 1; }; \
	done
	@{ printf '%-28s %10s %10s\n' "m0plus (mps2-an385)" "-O2" "-Os"; \
	  for k in $$(grep '^@' build/fw/bench-core/O2.txt | cut -d' ' -f2); do \
	    a=$$(grep "^@ $$k " build/fw/bench-core/O2.txt | cut -d' ' -f3); \
	    b=$$(grep "^@ $$k " build/fw/bench-core/Os.txt | cut -d' ' -f3); \
	    printf '%-28s %8d.%d %8d.%d\n' $$k $$((a/10)) $$((a%10)) $$((b/10)) $$((b%10)); \
	  done; } | tee build/fw/bench-core/table.txt
