# mk/sim.mk - the host simulator (build/qlight-sim), the double-precision
# image pipeline, PPM I/O, the named scenes, `make demo`, `make docs-images`
# and their tests (issue 3, "The host simulator").
#
#   make demo          tools/deps.sh host, build qlight-sim, render the default
#                      scene (teapot, Phong, two coloured lights) to out/demo.ppm
#   make sim           build $(SIM_BIN) only
#   make docs-images   PNGs of the demo and the named scenes in docs/ (netpbm)

HOST_SRCS += ports/host/ppm.c ports/host/scenes.c ports/host/ref/pipeline.c ports/host/sim.c

SIM_BIN := $(BUILD)/qlight-sim
DEMO_OUT := out/demo.ppm

# scenes.c includes the generated teapot header (mk/scene.mk), so it has its
# own compile rule, and everything that links it adds $(ASSETS_LIB).
SIM_LINK = $(HOST_LIB) $(ASSETS_LIB) $(LIB) $(LDFLAGS) -lm

$(BUILD)/obj/ports/host/scenes.o: ports/host/scenes.c $(TEAPOT_H)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) -I$(TEAPOT_INC) $(CFLAGS) $(SAN) -MMD -MP -c $< -o $@

$(SIM_BIN): examples/sim/qlight-sim.c $(HOST_LIB) $(LIB) $(ASSETS_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) $(CFLAGS) $(SAN) -MMD -MP $< -o $@ $(SIM_LINK)

# The simulator's tests link the scenes, hence the asset library.
define sim_test_rule
$(BUILD)/tests/$(1): tests/$(1).c $(HOST_LIB) $(LIB) $(ASSETS_LIB)
	@mkdir -p $$(dir $$@)
	$$(CC) $$(QL_HOST_FLAGS) -Itests $$(CFLAGS) $$(SAN) -MMD -MP $$< -o $$@ $$(SIM_LINK)
endef
$(foreach t,test_ppm test_sphere test_pipeline,$(eval $(call sim_test_rule,$(t))))

.PHONY: sim docs-images
sim: $(SIM_BIN)

# The Makefile declares demo .PHONY.  deps first (a fresh Debian 12 may lack
# gcc/make's friends), then the build, then the render (which times itself).
demo:
	@tools/deps.sh host
	@$(MAKE) --no-print-directory $(SIM_BIN)
	@mkdir -p $(dir $(DEMO_OUT))
	@./$(SIM_BIN) -o $(DEMO_OUT)
	@echo "demo: $(DEMO_OUT) (view it with any PPM viewer, or: pnmtopng $(DEMO_OUT) > demo.png)"

# ---------------------------------------------------------------- tests
TEST_BINS += $(BUILD)/tests/test_ppm $(BUILD)/tests/test_sphere $(BUILD)/tests/test_pipeline
TEST_CHECKS += "tests/test_ppm.sh $(SIM_BIN)"
# test_ppm.sh runs the simulator of the same build.
test-bins: $(SIM_BIN)

# ---------------------------------------------------------------- docs
# Small PNGs the README shows (committed; regenerate with make docs-images).
DOCS_IMAGES := docs/demo.png docs/sphere.png docs/torus.png docs/cube.png \
	docs/teapot-flat.png docs/teapot-gouraud.png \
	docs/teapot-rgb565.png docs/teapot-rgb565-dither.png docs/sphere-diff.png

docs-images:
	@tools/deps.sh host test
	@$(MAKE) --no-print-directory $(SIM_BIN)
	@mkdir -p docs out/docs
	./$(SIM_BIN) -o out/docs/demo.ppm
	./$(SIM_BIN) --scene sphere -o out/docs/sphere.ppm
	./$(SIM_BIN) --scene torus -o out/docs/torus.ppm
	./$(SIM_BIN) --scene cube -o out/docs/cube.ppm
	./$(SIM_BIN) --scene teapot --shading flat -o out/docs/teapot-flat.ppm
	./$(SIM_BIN) --scene teapot --shading gouraud -o out/docs/teapot-gouraud.ppm
	./$(SIM_BIN) --scene teapot --format rgb565 -o out/docs/teapot-rgb565.ppm
	./$(SIM_BIN) --scene teapot --format rgb565 --dither -o out/docs/teapot-rgb565-dither.ppm
	./$(SIM_BIN) --scene sphere --diff out/docs/sphere-diff.ppm -o out/docs/sphere-fixed.ppm
	for f in $(DOCS_IMAGES); do \
	  b=$$(basename $$f .png); pnmtopng -compression 9 out/docs/$$b.ppm > $$f || exit 1; \
	done
	@ls -l $(DOCS_IMAGES)
