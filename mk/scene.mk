# mk/scene.mk - transforms, meshes, the teapot asset, the OBJ reader and the
# draw call (issue 3, "scene" part).
TEST_CORE_BINS += $(BUILD)/tests/test_mat
TEST_BINS += $(BUILD)/tests/test_mesh

# ---------------------------------------------------------------- teapot
# The Utah teapot, tessellated at build time by a host tool into a const
# mesh (generated, never committed).  Firmware builds compile $(TEAPOT_C)
# with -I$(TEAPOT_INC); host programs link $(ASSETS_LIB).
HOSTCC ?= cc
TEAPOT_LEVEL ?= 8
TEAPOT_GEN := $(BUILD)/tools/teapot_gen
TEAPOT_INC := $(BUILD)/gen
TEAPOT_C := $(TEAPOT_INC)/teapot.c
TEAPOT_H := $(TEAPOT_INC)/teapot.h
# ASSETS_LIB (the generated meshes' library) is set in the Makefile, before
# mk/*.mk, so parts included earlier (bench-raster.mk) see it.

$(TEAPOT_GEN): tools/teapot_gen.c tools/teapot_patches.h
	@mkdir -p $(dir $@)
	$(HOSTCC) -std=c99 -O2 $(QL_WARN) -Itools $< -o $@ -lm

# One rule makes both files (the .h is a by-product, ordered after the .c).
$(TEAPOT_C): $(TEAPOT_GEN) mk/scene.mk
	@mkdir -p $(dir $@)
	$(TEAPOT_GEN) $(TEAPOT_LEVEL) $@ $(TEAPOT_H)
$(TEAPOT_H): $(TEAPOT_C)

$(BUILD)/obj/gen/teapot.o: $(TEAPOT_C) $(TEAPOT_H)
	@mkdir -p $(dir $@)
	$(CC) $(QL_LIB_FLAGS) $(QL_DEFS) $(CFLAGS) $(SAN) -I$(TEAPOT_INC) -c $< -o $@

$(ASSETS_LIB): $(BUILD)/obj/gen/teapot.o
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $^

.PHONY: teapot assets
teapot: $(TEAPOT_C)
assets: $(ASSETS_LIB)
all: $(ASSETS_LIB)

# Tests that use the teapot: explicit rules (they take precedence over the
# Makefile's pattern rule) adding the asset library.
$(BUILD)/tests/test_mesh: tests/test_mesh.c $(HOST_LIB) $(LIB) $(ASSETS_LIB) $(TEAPOT_H)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) -Itests -I$(TEAPOT_INC) -DQL_TEST_TEAPOT $(CFLAGS) $(SAN) -MMD -MP $< -o $@ \
	  $(ASSETS_LIB) $(HOST_LIB) $(LIB) $(LDFLAGS) -lm
$(BUILD)/tests/test_draw: tests/test_draw.c $(HOST_LIB) $(LIB) $(ASSETS_LIB) $(TEAPOT_H)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) -Itests -I$(TEAPOT_INC) $(CFLAGS) $(SAN) -MMD -MP $< -o $@ \
	  $(ASSETS_LIB) $(HOST_LIB) $(LIB) $(LDFLAGS) -lm
TEST_BINS += $(BUILD)/tests/test_draw
HOST_SRCS += ports/host/obj.c

# ---------------------------------------------------------------- OBJ
# obj2c: OBJ -> const C mesh (16-bit indices) for firmware.
OBJ2C := $(BUILD)/obj2c
$(OBJ2C): tools/obj2c.c $(HOST_LIB) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) $(CFLAGS) $(SAN) -MMD -MP $< -o $@ $(HOST_LIB) $(LIB) $(LDFLAGS) -lm
.PHONY: obj2c
obj2c: $(OBJ2C)
ifeq ($(CROSS_COMPILE),)
all: $(OBJ2C)
endif
TEST_BINS += $(BUILD)/tests/test_obj
# test_obj runs BUILD/obj2c: build it first.
$(BUILD)/tests/test_obj: $(OBJ2C)
