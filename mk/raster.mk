# mk/raster.mk - the rasterizer, bands, packing and frame helper (issue 3).
TEST_BINS += $(BUILD)/tests/test_raster
