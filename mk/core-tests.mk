# mk/core-tests.mk - the core error-bound tests (issue 2) and the reference.
#
# They run in every variant of `make test`: gcc, the 16x16 partial-product
# build (QL_CONFIG_WIDE_MUL=0) and clang ASan+UBSan.  The double-precision
# reference they judge against is ports/host/ref/ref.c (in HOST_SRCS).
TEST_CORE_BINS += $(BUILD)/tests/test_fix
TEST_CORE_BINS += $(BUILD)/tests/test_vec
TEST_CORE_BINS += $(BUILD)/tests/test_pow
TEST_CORE_BINS += $(BUILD)/tests/test_shade
TEST_CORE_BINS += $(BUILD)/tests/test_tables
