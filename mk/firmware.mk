# mk/firmware.mk - qlight on microcontrollers, under qemu (issue 5).
#
#   make firmware    the library and the example firmware for every target
#   make test-mcu    unit tests and frame CRCs on every target, in qemu
#   make bench-mcu   instruction counts under -icount (figures, never asserted)
#   make size        .text/.rodata/.data/.bss per module and target, stack depth
#
# Targets (code) and the qemu machines that run them:
#   m0plus  -mcpu=cortex-m0plus (armv6-m)   microbit (Cortex-M0, 16 KB RAM) and
#                                            mps2-an385 (4 MB: RP2040-class RAM)
#   m4      -mcpu=cortex-m4, hard-float ABI mps2-an386
#   rv32    rv32imac / ilp32                 virt (-bios none)
# The runtime (startup, semihosting, printf, instruction counter) is in
# examples/firmware; test glue and scripts in tests/mcu.

FW_DIR := examples/firmware
FWB := build/fw
FW_TARGETS := m0plus m4 rv32
FW_MACHINES := microbit mps2-an385 mps2-an386 virt
FW_OPTS := O2 Os

FW_CC_m0plus := arm-none-eabi-gcc
FW_CC_m4 := arm-none-eabi-gcc
FW_CC_rv32 := riscv64-unknown-elf-gcc
FW_ARCH_m0plus := -mcpu=cortex-m0plus -mthumb -mfloat-abi=soft
FW_ARCH_m4 := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
# -misa-spec=2.2 keeps the rv32imac multilib and still accepts CSR instructions.
FW_ARCH_rv32 := -march=rv32imac -mabi=ilp32 -mcmodel=medany -misa-spec=2.2

# machine -> target, linker script, SysTick period (ps; see count.c)
FW_T_microbit := m0plus
FW_T_mps2-an385 := m0plus
FW_T_mps2-an386 := m4
FW_T_virt := rv32
FW_LD_microbit := microbit.ld
FW_LD_mps2-an385 := mps2.ld
FW_LD_mps2-an386 := mps2.ld
FW_LD_virt := rv_virt.ld
FW_TICK_microbit := 62500
FW_TICK_mps2-an385 := 40000
FW_TICK_mps2-an386 := 40000
FW_TICK_virt := 0
# -icount shift for the counting runs: 64 ns per instruction on Arm (a
# SysTick tick is 62.5 or 40 ns), 1 ns on RISC-V (minstret is exact anyway).
FW_SHIFT_microbit := 6
FW_SHIFT_mps2-an385 := 6
FW_SHIFT_mps2-an386 := 6
FW_SHIFT_virt := 0

# Generated sources and the scene files the programs use.
FW_GEN := $(FWB)/gen
# mk/scene.mk is read after this file: its TEAPOT_C/TEAPOT_H/TEAPOT_INC are
# taken here by their documented values (checked against scene.mk's own
# when the teapot object is built, so a change there fails loudly).
FW_TEAPOT_INC := $(BUILD)/gen
FW_TEAPOT_C := $(FW_TEAPOT_INC)/teapot.c
FW_TEAPOT_H := $(FW_TEAPOT_INC)/teapot.h
FW_SCENE_INC := -Iports/host -I$(FW_TEAPOT_INC) -I$(FW_GEN)

# Flags of the runtime and programs (not the library's, which are QL_LIB_FLAGS).
FW_CFLAGS := -std=c99 -O2 -g -ffreestanding -fno-builtin -fno-tree-loop-distribute-patterns \
	-ffunction-sections -fdata-sections -Wall -Wextra -Wno-unused-function \
	-I$(FW_DIR) $(QLIGHT_CPPFLAGS)
FW_LDFLAGS := -nostdlib -nostartfiles -Wl,--gc-sections -L$(FW_DIR)/ld
FW_LDFLAGS_rv32 := -Wl,--no-warn-rwx-segments

FW_RT_C := semihost.c printf.c count.c mem.c crc32.c
FW_RT_arm := startup_cm.c
FW_RT_rv := startup_rv.S trap_rv.c
fw_rt_srcs = $(FW_RT_C) $(if $(filter virt,$(1)),$(FW_RT_rv),$(FW_RT_arm))

# ---------------------------------------------------------------- library
# $(FWB)/lib/TARGET-OPT/libqlight.a: the library exactly as a user builds it
# from qlight.mk, for one target at one optimisation level.
define fw_lib
FW_LIB_OBJS_$(1)-$(2) := $$(LIB_SRCS:src/%.c=$(FWB)/lib/$(1)-$(2)/%.o)
$(FWB)/lib/$(1)-$(2)/%.o: src/%.c
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(1)) $$(QL_LIB_FLAGS) $(FW_ARCH_$(1)) -$(2) -g -fstack-usage -fcallgraph-info=su -MMD -MP -c $$< -o $$@
$(FWB)/lib/$(1)-$(2)/libqlight.a: $$(FW_LIB_OBJS_$(1)-$(2))
	rm -f $$@
	$(patsubst %gcc,%ar,$(FW_CC_$(1))) rcs $$@ $$^
endef
$(foreach t,$(FW_TARGETS),$(foreach o,$(FW_OPTS),$(eval $(call fw_lib,$(t),$(o)))))

# ---------------------------------------------------------------- runtime
# One runtime a machine (the SysTick period differs); NOFLOAT: printf
# without %f, for programs that must link no float helper.
define fw_rt
$(FWB)/$(1)/rt/%.o: $(FW_DIR)/%.c $(FW_DIR)/fw.h
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(FW_T_$(1))) $(FW_CFLAGS) $(FW_ARCH_$(FW_T_$(1))) -DFW_TICK_PS=$(FW_TICK_$(1)) \
		-DFW_ICOUNT_SHIFT=$(FW_SHIFT_$(1)) -c $$< -o $$@
$(FWB)/$(1)/rt/%.o: $(FW_DIR)/%.S
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(FW_T_$(1))) $(FW_ARCH_$(FW_T_$(1))) -c $$< -o $$@
$(FWB)/$(1)/rt/printf-nofloat.o: $(FW_DIR)/printf.c $(FW_DIR)/fw.h
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(FW_T_$(1))) $(FW_CFLAGS) $(FW_ARCH_$(FW_T_$(1))) -DFW_PRINTF_NO_FLOAT -c $$< -o $$@
FW_RT_OBJS_$(1) := $$(patsubst %,$(FWB)/$(1)/rt/%.o,$$(basename $$(filter-out printf.c,$$(call fw_rt_srcs,$(1)))))
$(FWB)/$(1)/librt.a: $$(FW_RT_OBJS_$(1)) $(FWB)/$(1)/rt/printf.o
	rm -f $$@
	$(patsubst %gcc,%ar,$(FW_CC_$(FW_T_$(1)))) rcs $$@ $$^
$(FWB)/$(1)/librt-nofloat.a: $$(FW_RT_OBJS_$(1)) $(FWB)/$(1)/rt/printf-nofloat.o
	rm -f $$@
	$(patsubst %gcc,%ar,$(FW_CC_$(FW_T_$(1)))) rcs $$@ $$^
endef
$(foreach m,$(FW_MACHINES),$(eval $(call fw_rt,$(m))))

# fw_link MACHINE, ELF, OBJS/ARCHIVES (before the runtime), RUNTIME (librt or
# librt-nofloat), extra libraries (after the runtime, so its mem* win)
define fw_link_cmd
	@mkdir -p $(dir $(2))
	$(FW_CC_$(FW_T_$(1))) $(FW_ARCH_$(FW_T_$(1))) $(FW_LDFLAGS) $(FW_LDFLAGS_$(FW_T_$(1))) -T $(FW_LD_$(1)) \
		-Wl,-Map=$(2:.elf=.map) $(3) $(FWB)/$(1)/$(4).a $(5) -lgcc -o $(2)
endef

.PHONY: firmware test-mcu bench-mcu size fw-deps

fw-deps:
	@tools/deps.sh mcu

# ---------------------------------------------------------------- programs
# Program objects are built per machine: $(FWB)/MACHINE/obj/PATH.o
# (FW_PROG_DEFS: extra -D options, set per object where needed).
define fw_obj
$(FWB)/$(1)/obj/%.o: %.c $(FW_DIR)/fw.h
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(FW_T_$(1))) $(FW_CFLAGS) $(FW_ARCH_$(FW_T_$(1))) -DQL_FW -Itests $$(FW_PROG_DEFS) \
		-MMD -MP -c $$< -o $$@
endef
$(foreach m,$(FW_MACHINES),$(eval $(call fw_obj,$(m))))

# The core test on the targets (tests/mcu/test_mcu_core.c).
define fw_core_test
$(FWB)/$(1)/test_mcu_core.elf: $(FWB)/$(1)/obj/tests/mcu/test_mcu_core.o \
		$(FWB)/lib/$(FW_T_$(1))-O2/libqlight.a $(FWB)/$(1)/librt.a
	$$(call fw_link_cmd,$(1),$$@,$$< $(FWB)/lib/$(FW_T_$(1))-O2/libqlight.a,librt)
endef
$(foreach m,$(FW_MACHINES),$(eval $(call fw_core_test,$(m))))

# The same test on the host, with gcc and with clang, for the digests.
FW_HOST_CCS := gcc clang
define fw_host_prog
$(FWB)/host-$(1)/$(2): $(3) $$(LIB_SRCS) $$(wildcard include/qlight/*.h src/*.h)
	@mkdir -p $$(dir $$@)
	$(1) $$(QL_HOST_FLAGS) -O2 -Itests -I$(FW_DIR) $(3) $$(LIB_SRCS) -o $$@ -lm
endef
$(foreach c,$(FW_HOST_CCS),$(eval $(call fw_host_prog,$(c),test_mcu_core,tests/mcu/test_mcu_core.c)))

FW_CORE_ELFS := $(foreach m,$(FW_MACHINES),$(FWB)/$(m)/test_mcu_core.elf)
FW_HOST_BINS := $(foreach c,$(FW_HOST_CCS),$(FWB)/host-$(c)/test_mcu_core)

-include $(shell find $(FWB) -name '*.d' 2>/dev/null)

# ---------------------------------------------------------------- checks in `make test`
# The cortex-m0plus library at -Os and -O2 leaves undefined only the
# symbols check_syms.sh allows; the same script must reject an object with
# a 64-bit product and a libc call (so the check is known to be able to fail).
TEST_CHECKS += "$(MAKE) --no-print-directory -s fw-check-syms"
TEST_CHECKS += "$(MAKE) --no-print-directory -s fw-check-syms-can-fail"
# The library compiles for every target with -std=c99 -pedantic -Werror and QL_WARN.
TEST_CHECKS += "$(MAKE) --no-print-directory -s fw-check-pedantic"

.PHONY: fw-check-syms fw-check-syms-can-fail fw-check-pedantic
fw-check-syms: $(FWB)/lib/m0plus-O2/libqlight.a $(FWB)/lib/m0plus-Os/libqlight.a
	@for a in $^; do tests/mcu/check_syms.sh arm-none-eabi-nm $$a || exit 1; done

$(FWB)/bad64.o: tests/mcu/bad64.c
	@mkdir -p $(dir $@)
	arm-none-eabi-gcc $(FW_ARCH_m0plus) -O2 -ffreestanding -c $< -o $@

fw-check-syms-can-fail: $(FWB)/bad64.o
	@if tests/mcu/check_syms.sh arm-none-eabi-nm $<; then \
	  echo "fw-check-syms-can-fail: FAIL the symbol check accepted $<"; exit 1; \
	else echo "fw-check-syms-can-fail: ok, the symbol check rejects a bad object"; fi

fw-check-pedantic:
	@n=0; for t in $(FW_TARGETS); do for o in O2 Os; do for s in $(LIB_SRCS); do \
	  case $$t in m0plus) cc=arm-none-eabi-gcc a="$(FW_ARCH_m0plus)";; m4) cc=arm-none-eabi-gcc a="$(FW_ARCH_m4)";; \
	    rv32) cc=riscv64-unknown-elf-gcc a="$(FW_ARCH_rv32)";; esac; \
	  $$cc $(QL_LIB_FLAGS) -pedantic -Werror $$a -$$o -c $$s -o /dev/null || \
	    { echo "fw-check-pedantic: FAIL $$s for $$t -$$o"; exit 1; }; n=$$((n + 1)); \
	done; done; done; echo "fw-check-pedantic: ok, $$n compiles (-std=c99 -pedantic -Werror, QL_WARN) for $(FW_TARGETS) at -O2 and -Os"

# ---------------------------------------------------------------- bench-mcu
FW_BENCH_DEFS_microbit := -DFW_BENCH_VERTEX_BUFFER=0
FW_BENCH_DEFS_mps2-an385 := -DFW_BENCH_VERTEX_BUFFER=1
FW_BENCH_DEFS_mps2-an386 := -DFW_BENCH_VERTEX_BUFFER=1
FW_BENCH_DEFS_virt := -DFW_BENCH_VERTEX_BUFFER=1
# The bench links libm for the float/double comparison code (newlib on Arm,
# picolibc on RISC-V, whose riscv64-unknown-elf toolchain has no libc).
FW_PICOLIBC := /usr/lib/picolibc/riscv64-unknown-elf/lib/rv32imac/ilp32
FW_LIBM_m0plus := -lm
FW_LIBM_m4 := -lm
FW_LIBM_rv32 := -L$(FW_PICOLIBC) -lc

define fw_bench
$(FWB)/$(1)/bench-$(2)/bench.o: $(FW_DIR)/bench.c $(FW_DIR)/fw.h tests/bench/bench_shade.h $(FW_GEN)/fw_sphere.h
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(FW_T_$(1))) $(FW_CFLAGS) $(FW_ARCH_$(FW_T_$(1))) -DQL_FW -Itests $(FW_SCENE_INC) \
		-DFW_MACHINE='"$(1)"' -DFW_LIB_OPT='"$(2)"' $(FW_BENCH_DEFS_$(1)) -MMD -MP -c $$< -o $$@
$(FWB)/$(1)/bench-$(2).elf: $(FWB)/$(1)/bench-$(2)/bench.o $(FWB)/$(1)/main/scenes.o $(FWB)/$(1)/main/fw_sphere.o \
		$(FWB)/$(1)/main/teapot.o $(FWB)/lib/$(FW_T_$(1))-$(2)/libqlight.a $(FWB)/$(1)/librt-nofloat.a
	$$(call fw_link_cmd,$(1),$$@,$$< $(FWB)/$(1)/main/scenes.o $(FWB)/$(1)/main/fw_sphere.o $(FWB)/$(1)/main/teapot.o $(FWB)/lib/$(FW_T_$(1))-$(2)/libqlight.a,librt-nofloat,$(FW_LIBM_$(FW_T_$(1))))
endef
$(foreach m,$(FW_MACHINES),$(foreach o,$(FW_OPTS),$(eval $(call fw_bench,$(m),$(o)))))
FW_BENCH_ELFS := $(foreach m,$(FW_MACHINES),$(foreach o,$(FW_OPTS),$(FWB)/$(m)/bench-$(o).elf))

# ---------------------------------------------------------------- profile-mcu
# Per-function instruction counts on cortex-m0plus code (qemu trace), for
# the note on where the instructions go; not part of test-mcu or bench-mcu.
$(FWB)/mps2-an385/profile/bench.o: $(FW_DIR)/bench.c $(FW_DIR)/fw.h tests/bench/bench_shade.h $(FW_GEN)/fw_sphere.h
	@mkdir -p $(dir $@)
	$(FW_CC_m0plus) $(FW_CFLAGS) $(FW_ARCH_m0plus) -DQL_FW -Itests $(FW_SCENE_INC) -DFW_PROFILE \
		-DFW_MACHINE='"mps2-an385"' $(FW_BENCH_DEFS_mps2-an385) -c $< -o $@
FW_PROFILE_OBJS := $(addprefix $(FWB)/mps2-an385/main/,scenes.o teapot.o fw_sphere.o)
$(FWB)/mps2-an385/profile.elf: $(FWB)/mps2-an385/profile/bench.o $(FW_PROFILE_OBJS) \
		$(FWB)/lib/m0plus-O2/libqlight.a $(FWB)/mps2-an385/librt-nofloat.a
	$(call fw_link_cmd,mps2-an385,$@,$< $(FW_PROFILE_OBJS) $(FWB)/lib/m0plus-O2/libqlight.a,librt-nofloat,-lm)

.PHONY: profile-mcu
profile-mcu: fw-deps $(FWB)/mps2-an385/profile.elf
	tests/mcu/profile.sh mps2-an385 $(FWB)/mps2-an385/profile.elf

FW_BENCH_LOGS := $(FWB)/bench-logs
# One qemu run a machine and library level; a failed run stops bench-mcu.
define fw_bench_run
	@tests/mcu/qemu.sh --icount $(FW_SHIFT_$(1)) --timeout 300 $(1) $(FWB)/$(1)/bench-$(2).elf \
	  > $(FW_BENCH_LOGS)/bench-$(1)-$(2).txt 2>&1 || { echo "bench-mcu: $(1) -$(2) failed:"; \
	  tail -5 $(FW_BENCH_LOGS)/bench-$(1)-$(2).txt; exit 1; }
	@tests/mcu/qemu.sh --icount $(FW_SHIFT_$(1)) --timeout 300 $(1) $(FWB)/$(1)/main-$(2).elf \
	  >> $(FW_BENCH_LOGS)/bench-$(1)-$(2).txt 2>&1 || { echo "bench-mcu: frames on $(1) -$(2) failed:"; \
	  tail -5 $(FW_BENCH_LOGS)/bench-$(1)-$(2).txt; exit 1; }

endef
bench-mcu: fw-deps
	@$(MAKE) --no-print-directory $(FW_BENCH_ELFS) $(FW_MAIN_ELFS)
	@rm -rf $(FW_BENCH_LOGS); mkdir -p $(FW_BENCH_LOGS)
	$(foreach m,$(FW_MACHINES),$(foreach o,$(FW_OPTS),$(call fw_bench_run,$(m),$(o))))
	@tests/mcu/bench_table.sh $(FW_BENCH_LOGS) | tee $(FW_BENCH_LOGS)/table.txt

# ---------------------------------------------------------------- example firmware
# The sphere scene's mesh as a const C array (generated on the host by the
# library itself; the 16 KB microbit keeps meshes in flash), the teapot
# from mk/scene.mk ($(TEAPOT_C)), the scene definitions from ports/host/scenes.c.
FW_GEN_MESH := $(FWB)/tools/gen_mesh
$(FW_GEN_MESH): $(FW_DIR)/gen_mesh.c ports/host/scenes.c ports/host/scenes.h $(FW_TEAPOT_C) $(LIB_SRCS)
	@mkdir -p $(dir $@)
	$(HOSTCC) $(QL_HOST_FLAGS) -O2 -Iports/host -I$(FW_TEAPOT_INC) $< ports/host/scenes.c $(FW_TEAPOT_C) $(LIB_SRCS) -o $@ -lm
$(FW_GEN)/fw_sphere.c: $(FW_GEN_MESH)
	@mkdir -p $(dir $@)
	$(FW_GEN_MESH) sphere fw_sphere $@ $(FW_GEN)/fw_sphere.h
$(FW_GEN)/fw_sphere.h: $(FW_GEN)/fw_sphere.c

FW_SCENE_SRCS := ports/host/scenes.c $(FW_TEAPOT_C) $(FW_GEN)/fw_sphere.c
# Band height and vertex work per machine (see main.c).
FW_MAIN_DEFS_microbit := -DFW_BAND_ROWS=8 -DFW_VERTEX_BUFFER=0
FW_MAIN_DEFS_mps2-an385 := -DFW_BAND_ROWS=16 -DFW_VERTEX_BUFFER=1
FW_MAIN_DEFS_mps2-an386 := -DFW_BAND_ROWS=16 -DFW_VERTEX_BUFFER=1
FW_MAIN_DEFS_virt := -DFW_BAND_ROWS=16 -DFW_VERTEX_BUFFER=1

define fw_main
$(FWB)/$(1)/main/main.o: $(FW_DIR)/main.c $(FW_DIR)/fw.h $(FW_TEAPOT_H) $(FW_GEN)/fw_sphere.h
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(FW_T_$(1))) $(FW_CFLAGS) $(FW_ARCH_$(FW_T_$(1))) -DQL_FW $(FW_SCENE_INC) \
		$(FW_MAIN_DEFS_$(1)) -MMD -MP -c $$< -o $$@
$(FWB)/$(1)/main/scenes.o: ports/host/scenes.c ports/host/scenes.h
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(FW_T_$(1))) $$(QL_LIB_FLAGS) $(FW_ARCH_$(FW_T_$(1))) -O2 $(FW_SCENE_INC) -c $$< -o $$@
$(FWB)/$(1)/main/teapot.o: $(FW_TEAPOT_C) $(FW_TEAPOT_H)
	@mkdir -p $$(dir $$@)
	@test "$$(TEAPOT_C)" = "$(FW_TEAPOT_C)" || { echo "firmware.mk: TEAPOT_C moved to $$(TEAPOT_C)"; exit 1; }
	$(FW_CC_$(FW_T_$(1))) $$(QL_LIB_FLAGS) $(FW_ARCH_$(FW_T_$(1))) -O2 $(FW_SCENE_INC) -c $$< -o $$@
$(FWB)/$(1)/main/fw_sphere.o: $(FW_GEN)/fw_sphere.c $(FW_GEN)/fw_sphere.h
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(FW_T_$(1))) $$(QL_LIB_FLAGS) $(FW_ARCH_$(FW_T_$(1))) -O2 $(FW_SCENE_INC) -c $$< -o $$@
FW_MAIN_OBJS_$(1) := $(addprefix $(FWB)/$(1)/main/,main.o scenes.o teapot.o fw_sphere.o)
endef
$(foreach m,$(FW_MACHINES),$(eval $(call fw_main,$(m))))

define fw_main_link
$(FWB)/$(1)/main-$(2).elf: $$(FW_MAIN_OBJS_$(1)) $(FWB)/lib/$(FW_T_$(1))-$(2)/libqlight.a $(FWB)/$(1)/librt-nofloat.a
	$$(call fw_link_cmd,$(1),$$@,$$(FW_MAIN_OBJS_$(1)) $(FWB)/lib/$(FW_T_$(1))-$(2)/libqlight.a,librt-nofloat)
endef
$(foreach m,$(FW_MACHINES),$(foreach o,$(FW_OPTS),$(eval $(call fw_main_link,$(m),$(o)))))

# The same example on the host (gcc, clang): the CRCs every target must match.
define fw_host_main
$(FWB)/host-$(1)/main: $(FW_DIR)/main.c $$(FW_SCENE_SRCS) $(FW_GEN)/fw_sphere.h $(FW_TEAPOT_H) $$(LIB_SRCS)
	@mkdir -p $$(dir $$@)
	$(1) $$(QL_HOST_FLAGS) -O2 $(FW_SCENE_INC) $$< $$(FW_SCENE_SRCS) $$(LIB_SRCS) -o $$@
endef
$(foreach c,$(FW_HOST_CCS),$(eval $(call fw_host_main,$(c))))

FW_MAIN_ELFS := $(foreach m,$(FW_MACHINES),$(foreach o,$(FW_OPTS),$(FWB)/$(m)/main-$(o).elf))
FW_HOST_MAINS := $(foreach c,$(FW_HOST_CCS),$(FWB)/host-$(c)/main)

firmware: fw-deps
	@$(MAKE) --no-print-directory $(foreach t,$(FW_TARGETS),$(foreach o,$(FW_OPTS),$(FWB)/lib/$(t)-$(o)/libqlight.a)) $(FW_MAIN_ELFS)
	@for e in $(FW_MAIN_ELFS); do echo "firmware: $$e"; done



# ---------------------------------------------------------------- size
# Per module and target at -Os and -O2 (tests/mcu/size.sh), and the deepest
# stack of the draw call's entry points from -fcallgraph-info.
FW_SIZE_ENTRIES := ql_draw_band ql_draw_begin ql_shade ql_raster_triangle
FW_SIZE_arm := arm-none-eabi-size
FW_SIZE_rv32 := riscv64-unknown-elf-size
FW_TNAME_m0plus := cortex-m0plus
FW_TNAME_m4 := cortex-m4 (hard-float ABI)
FW_TNAME_rv32 := rv32imac
size: fw-deps
	@$(MAKE) --no-print-directory $(foreach t,$(FW_TARGETS),$(foreach o,$(FW_OPTS),$(FWB)/lib/$(t)-$(o)/libqlight.a)) $(FW_MAIN_ELFS)
	@$(foreach t,$(FW_TARGETS),$(foreach o,Os O2,tests/mcu/size.sh $(if $(filter rv32,$(t)),$(FW_SIZE_rv32),$(FW_SIZE_arm)) \
	  "$(FW_TNAME_$(t)) -$(o) (bytes; .o files before --gc-sections)" $(FWB)/lib/$(t)-$(o) $(FW_SIZE_ENTRIES) &&)) true
	@echo; echo "== the example firmware (examples/firmware/main.c: draw, frame, panel; after --gc-sections)"
	@$(foreach m,$(FW_MACHINES),$(foreach o,Os O2,echo "   $(m) -$(o):" && tests/mcu/linked_size.sh $(FWB)/$(m)/main-$(o).map \
	  $(FWB)/$(m)/main-$(o).elf $(if $(filter virt,$(m)),$(FW_SIZE_rv32),$(FW_SIZE_arm)) &&)) true

# ---------------------------------------------------------------- unit tests on targets
# The project's unit tests that need no 128-bit reference (ports/host/ref
# uses __int128, which 32-bit targets lack) and no files, cross-built as
# they are against newlib (Arm) or picolibc (RISC-V) with the system calls
# of tests/mcu/sys_hosted.c, QL_TEST_SCALE = FW_TEST_SCALE.  They run on
# the 4 MB+ machines; the 16 KB microbit runs test_mcu_core and the frames.
# test_raster and test_draw are left out: at a qemu-friendly scale their
# own minimum-coverage checks fail (drawn > 100000 pixels; both rejection
# outcomes seen), and unscaled they take minutes; the frame CRCs cover
# raster, draw, frame, pack and panel bit for bit on every target instead.
FW_UNIT_TESTS := test_contract test_mesh test_shade_fast \
	test_regress_raster test_regress_reflect test_regress_panel
FW_UNIT_MACHINES := mps2-an385 mps2-an386 virt
FW_TEST_SCALE ?= 0.01
FW_HOSTED_INC_rv32 := -isystem /usr/lib/picolibc/riscv64-unknown-elf/include
FW_HOSTED_LIBS_m0plus := -lc -lm
FW_HOSTED_LIBS_m4 := -lc -lm
FW_HOSTED_LIBS_rv32 := -L$(FW_PICOLIBC) -lc
FW_HOSTED_CFLAGS = -std=c99 -D_POSIX_C_SOURCE=200809L -O2 -g -Wall -Wno-unused-function -Wno-format \
	-ffunction-sections -fdata-sections $(QLIGHT_CPPFLAGS) -Iports/host -Itests -I$(FW_DIR) \
	-I$(FW_TEAPOT_INC) -DQL_TEST_TEAPOT

define fw_unit
$(FWB)/$(1)/unit/%.o: tests/%.c $(FW_TEAPOT_H)
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(FW_T_$(1))) $$(FW_HOSTED_CFLAGS) $(FW_HOSTED_INC_$(FW_T_$(1))) $(FW_ARCH_$(FW_T_$(1))) \
		-MMD -MP -c $$< -o $$@
$(FWB)/$(1)/unit/sys_hosted.o: tests/mcu/sys_hosted.c
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(FW_T_$(1))) $$(FW_HOSTED_CFLAGS) $(FW_HOSTED_INC_$(FW_T_$(1))) $(FW_ARCH_$(FW_T_$(1))) \
		-DFW_TEST_SCALE='"$(FW_TEST_SCALE)"' -c $$< -o $$@
$(FWB)/$(1)/unit/panel_emu.o: ports/host/panel_emu.c
	@mkdir -p $$(dir $$@)
	$(FW_CC_$(FW_T_$(1))) $$(FW_HOSTED_CFLAGS) $(FW_HOSTED_INC_$(FW_T_$(1))) $(FW_ARCH_$(FW_T_$(1))) -c $$< -o $$@
FW_UNIT_SUPPORT_$(1) := $(FWB)/$(1)/unit/sys_hosted.o $(FWB)/$(1)/unit/panel_emu.o $(FWB)/$(1)/main/teapot.o
$(FWB)/$(1)/unit/%.elf: $(FWB)/$(1)/unit/%.o $$(FW_UNIT_SUPPORT_$(1)) \
		$(FWB)/lib/$(FW_T_$(1))-O2/libqlight.a $(FWB)/$(1)/librt-nofloat.a
	$$(call fw_link_cmd,$(1),$$@,$$< $$(FW_UNIT_SUPPORT_$(1)) $(FWB)/lib/$(FW_T_$(1))-O2/libqlight.a,librt-nofloat,$(FW_HOSTED_LIBS_$(FW_T_$(1))))
endef
$(foreach m,$(FW_UNIT_MACHINES),$(eval $(call fw_unit,$(m))))
FW_UNIT_ELFS := $(foreach m,$(FW_UNIT_MACHINES),$(foreach t,$(FW_UNIT_TESTS),$(FWB)/$(m)/unit/$(t).elf))

# ---------------------------------------------------------------- test-mcu
# 1. tests/mcu/test_mcu_core.c on every machine and on the host (gcc,
#    clang); its digests must be equal everywhere;
# 2. the example firmware (main.c, library -O2) on every machine, under
#    -icount (so its instruction counts are the real ones), and on the host:
#    the six frame CRCs must be equal everywhere, the microbit rendering
#    8-line bands with per-band vertex work, the others 16-line bands with
#    the per-frame vertex buffer;
# 3. the project's unit tests that build for 32-bit targets (FW_UNIT_TESTS)
#    on the machines with RAM for them (FW_UNIT_MACHINES).
FW_LOGS := $(FWB)/logs
FW_TEST_CMDS = \
	$(foreach m,$(FW_MACHINES),"tests/mcu/qemu.sh --log $(FW_LOGS)/core-$(m).txt $(m) $(FWB)/$(m)/test_mcu_core.elf") \
	$(foreach c,$(FW_HOST_CCS),"set -o pipefail; $(FWB)/host-$(c)/test_mcu_core | tee $(FW_LOGS)/core-host-$(c).txt") \
	"tests/mcu/same_digests.sh $(foreach c,$(FW_HOST_CCS),$(FW_LOGS)/core-host-$(c).txt) $(foreach m,$(FW_MACHINES),$(FW_LOGS)/core-$(m).txt)" \
	$(foreach m,$(FW_MACHINES),"tests/mcu/qemu.sh --icount $(FW_SHIFT_$(m)) --log $(FW_LOGS)/frames-$(m).txt $(m) $(FWB)/$(m)/main-O2.elf") \
	$(foreach c,$(FW_HOST_CCS),"set -o pipefail; $(FWB)/host-$(c)/main | tee $(FW_LOGS)/frames-host-$(c).txt") \
	"tests/mcu/same_digests.sh $(foreach c,$(FW_HOST_CCS),$(FW_LOGS)/frames-host-$(c).txt) $(foreach m,$(FW_MACHINES),$(FW_LOGS)/frames-$(m).txt)" \
	$(foreach m,$(FW_UNIT_MACHINES),$(foreach t,$(FW_UNIT_TESTS),"tests/mcu/qemu.sh --timeout 60 $(m) $(FWB)/$(m)/unit/$(t).elf"))

.PHONY: fw-test-build
fw-test-build: $(FW_CORE_ELFS) $(FW_HOST_BINS) $(foreach m,$(FW_MACHINES),$(FWB)/$(m)/main-O2.elf) $(FW_HOST_MAINS) \
	$(FW_UNIT_ELFS)

test-mcu: fw-deps
	@$(MAKE) --no-print-directory fw-test-build
	@rm -rf $(FW_LOGS); mkdir -p $(FW_LOGS)
	@tests/run.sh $(FW_TEST_CMDS)
