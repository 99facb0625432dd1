# mk/scene.mk - transforms, meshes, the teapot asset, the OBJ reader and the
# draw call (issue 3, "scene" part).
TEST_BINS += $(BUILD)/tests/test_mat
TEST_BINS += $(BUILD)/tests/test_mesh
