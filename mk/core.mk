# mk/core.mk - the README's example and the install tree, checked by `make test`.

MINIMAL_BIN := $(BUILD)/examples/minimal-shade

$(MINIMAL_BIN): examples/minimal/shade.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) $(CFLAGS) $(SAN) $< -o $@ $(LIB) $(LDFLAGS)

TEST_BINS += $(MINIMAL_BIN)
TEST_CHECKS += "tests/scripts/check-example.sh $(MINIMAL_BIN)"
TEST_CHECKS += "tests/scripts/check-install.sh"
TEST_CORE_BINS += $(BUILD)/tests/test_shade_fast

# The README's rendering example: a banded draw of a lit sphere.
RENDER_BIN := $(BUILD)/examples/minimal-render
$(RENDER_BIN): examples/minimal/render.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) $(CFLAGS) $(SAN) $< -o $@ $(LIB) $(LDFLAGS)
TEST_BINS += $(RENDER_BIN)
TEST_CHECKS += "tests/scripts/check-render-example.sh $(RENDER_BIN)"

# The README's firmware example compiles for Cortex-M0+ warning-free.
TEST_CHECKS += "arm-none-eabi-gcc -mcpu=cortex-m0plus -mthumb -std=c99 -ffreestanding $(QL_WARN) -Werror -Iinclude -c examples/firmware/readme_band.c -o $(BUILD)/readme_band.o"
TEST_CHECKS += "tests/scripts/check-config.sh"
TEST_CHECKS += "tests/scripts/check-no-state.sh $(LIB)"
