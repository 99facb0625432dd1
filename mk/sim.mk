# mk/sim.mk - the host simulator (build/qlight-sim), the double-precision
# pipeline, PPM I/O, the named scenes, `make demo`, `make docs-images` and
# their tests (issue 3, "The host simulator").
HOST_SRCS += ports/host/ppm.c ports/host/scenes.c ports/host/ref/pipeline.c
