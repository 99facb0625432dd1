# mk/sim.mk - the host simulator (build/qlight-sim), the double-precision
# pipeline, PPM I/O, the named scenes, `make demo`, `make docs-images` and
# their tests (issue 3, "The host simulator").
HOST_SRCS += ports/host/ppm.c ports/host/scenes.c ports/host/ref/pipeline.c
HOST_SRCS += ports/host/sim.c

SIM_BIN := $(BUILD)/qlight-sim

$(SIM_BIN): examples/sim/qlight-sim.c $(HOST_LIB) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(QL_HOST_FLAGS) $(CFLAGS) $(SAN) -MMD -MP $< -o $@ $(HOST_LIB) $(LIB) $(LDFLAGS) -lm

