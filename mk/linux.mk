# mk/linux.mk - the Linux SPI/GPIO panel port (ports/linux), the demo
# build/qlight-panel, the libgpiod v2 fetch and the real-kernel VM test.
#
#   make linux-port        build/qlight-panel (the system's libgpiod: v1 on Debian 12)
#   make linux-port-v2     build/qlight-panel-v2 (libgpiod 2.2.1 from trixie, see tools/fetch-gpiod2.sh)
#   make linux-all         both (make test runs this as one check)
#   make test-linux-vm     boot Debian's kernel under qemu, run the static demo (v1 and v2) against
#                          the real spidev and gpio-sim (tests/linux-vm/run.sh)
#   make bench-panel       bytes, ioctls and skipped bands per frame (emulated bus)
#
# The libgpiod API is picked per variant with
# `pkg-config --atleast-version=2.0 libgpiod` (gpio_v2.c, else gpio_v1.c).

LINUX_PORT_SRCS := ports/linux/spidev.c ports/linux/panel_bus.c ports/linux/errmsg.c ports/linux/gpio_common.c \
  ports/linux/count_bus.c
PANEL_DEMO_SRCS := examples/linux/qlight-panel.c examples/linux/scene_teapot.c
GPIOD2_DIR := $(BUILD)/gpiod2
# The demo shows the named scenes, so it links the teapot (ASSETS_LIB, set
# in the Makefile before mk/*.mk are read).
QLL_ASSETS := $(ASSETS_LIB)

# One variant of the port and demo.
#   $(1) name (objects in $(BUILD)/linux/$(1))   $(2) PKG_CONFIG_PATH for libgpiod ('' = system)
#   $(3) extra link flags (-static)               $(4) output binary
#   $(5) order-only prerequisite (the v2 fetch)   $(6) 'a' to link libgpiod.a by path
define QL_LINUX_VARIANT
QLL_$(1)_PC := $(if $(2),PKG_CONFIG_PATH=$(abspath $(2)))
QLL_$(1)_OBJS := $$(patsubst %.c,$(BUILD)/linux/$(1)/%.o,$(LINUX_PORT_SRCS) $(PANEL_DEMO_SRCS)) $(BUILD)/linux/$(1)/gpio.o
$(BUILD)/linux/$(1)/%.o: %.c | $(5)
	@mkdir -p $$(dir $$@)
	$$(CC) $$(QL_HOST_FLAGS) -Iports/linux -Iexamples/linux $$$$($$(QLL_$(1)_PC) pkg-config --cflags libgpiod) $$(CFLAGS) $$(SAN) -MMD -MP -c $$< -o $$@
# The backend follows the libgpiod version pkg-config reports.
$(BUILD)/linux/$(1)/gpio.o: ports/linux/gpio_v1.c ports/linux/gpio_v2.c ports/linux/gpio.h ports/linux/errmsg.h | $(5)
	@mkdir -p $$(dir $$@)
	@$$(QLL_$(1)_PC) pkg-config --exists libgpiod || { echo "libgpiod not found by pkg-config (run tools/deps.sh gpiod)"; exit 1; }
	src=ports/linux/gpio_v$$$$($$(QLL_$(1)_PC) pkg-config --atleast-version=2.0 libgpiod && echo 2 || echo 1).c; \
	echo "$(4): $$$$src (libgpiod $$$$($$(QLL_$(1)_PC) pkg-config --modversion libgpiod))"; \
	$$(CC) $$(QL_HOST_FLAGS) -Iports/linux $$$$($$(QLL_$(1)_PC) pkg-config --cflags libgpiod) $$(CFLAGS) $$(SAN) -MMD -MP -c $$$$src -o $$@
$(4): $$(QLL_$(1)_OBJS) $$(HOST_LIB) $$(LIB) $$(QLL_ASSETS)
	@mkdir -p $$(dir $$@)
	$$(CC) $(3) $$(CFLAGS) $$(SAN) -o $$@ $$(QLL_$(1)_OBJS) $$(HOST_LIB) $$(QLL_ASSETS) $$(LIB) \
	  $(if $(filter a,$(6)),$$$$($$(QLL_$(1)_PC) pkg-config --variable=libdir libgpiod)/libgpiod.a,$$$$($$(QLL_$(1)_PC) pkg-config $(if $(3),--static) --libs libgpiod)) $$(LDFLAGS) -lm
endef

$(GPIOD2_DIR)/.complete: tools/fetch-gpiod2.sh
	tools/fetch-gpiod2.sh $(GPIOD2_DIR)

$(eval $(call QL_LINUX_VARIANT,sys,,,$(BUILD)/qlight-panel,,))
$(eval $(call QL_LINUX_VARIANT,v2,$(GPIOD2_DIR)/pkgconfig,,$(BUILD)/qlight-panel-v2,$(GPIOD2_DIR)/.complete,a))
$(eval $(call QL_LINUX_VARIANT,vm1,,-static,$(BUILD)/linux-vm/qlight-panel-v1,,))
$(eval $(call QL_LINUX_VARIANT,vm2,$(GPIOD2_DIR)/pkgconfig,-static,$(BUILD)/linux-vm/qlight-panel-v2,$(GPIOD2_DIR)/.complete,a))

.PHONY: linux-port linux-port-v2 linux-all linux-vm-bins test-linux-vm bench-panel
linux-port:
	@tools/deps.sh gpiod
	@$(MAKE) --no-print-directory $(BUILD)/qlight-panel
linux-port-v2:
	@tools/deps.sh gpiod
	@$(MAKE) --no-print-directory $(GPIOD2_DIR)/.complete
	@$(MAKE) --no-print-directory $(BUILD)/qlight-panel-v2
linux-all: linux-port linux-port-v2

# The VM's user space: both demos and the checker, statically linked.
$(BUILD)/linux-vm/vmcheck: tests/linux-vm/vmcheck.c $(HOST_LIB) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) -Itests -Iports/linux $(CFLAGS) -static -pthread -o $@ $< $(HOST_LIB) $(LIB) -lgpiod $(LDFLAGS)
linux-vm-bins:
	@tools/deps.sh gpiod
	@$(MAKE) --no-print-directory $(GPIOD2_DIR)/.complete
	@$(MAKE) --no-print-directory $(BUILD)/linux-vm/qlight-panel-v1 $(BUILD)/linux-vm/qlight-panel-v2 $(BUILD)/linux-vm/vmcheck

test-linux-vm:
	@tools/deps.sh vm gpiod
	@$(MAKE) --no-print-directory linux-vm-bins
	@tests/linux-vm/run.sh $(BUILD)/linux-vm

$(BUILD)/tests/bench_panel: tests/bench_panel.c examples/linux/scene_teapot.c $(HOST_LIB) $(LIB) $(QLL_ASSETS)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) -Iexamples/linux $(CFLAGS) -o $@ tests/bench_panel.c examples/linux/scene_teapot.c \
	  $(HOST_LIB) $(QLL_ASSETS) $(LIB) $(LDFLAGS) -lm
bench-panel: $(BUILD)/tests/bench_panel
	@$(BUILD)/tests/bench_panel

# make test: the port builds with both libgpiod APIs, and the demo drives the
# emulator for every panel and rotation.
TEST_CHECKS += "$(MAKE) --no-print-directory -s linux-all"
TEST_CHECKS += "tests/panel_demo_check.sh $(BUILD)/qlight-panel $(BUILD)/qlight-panel-v2"
# Exit paths and bad input of the demo without hardware (tests/panel_shim.c
# stands in for spidev and libgpiod v1).
TEST_CHECKS += "tests/panel_port_check.sh $(BUILD)/qlight-panel $(BUILD)/qlight-panel-v2"
# The 64-bit byte counters of the --emulate statistics (ports/linux/count_bus.c).
TEST_BINS += $(BUILD)/tests/test_linux_count
