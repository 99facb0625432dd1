# mk/panel.mk - panel driver (src/panel.c, in qlight.mk), its host emulator
# and the host panel tests.
HOST_SRCS += ports/host/panel_emu.c
# The spidev chunking is plain C: built into the host library so that
# tests/test_panel.c can check it without a Linux header.
HOST_SRCS += ports/linux/spi_chunk.c
TEST_BINS += $(BUILD)/tests/test_panel
