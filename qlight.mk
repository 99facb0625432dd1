# qlight.mk - the library's source list, for other build systems.
#
#   QLIGHT_DIR := path/to/qlight        (defaults to this file's folder)
#   include $(QLIGHT_DIR)/qlight.mk
#   SRCS   += $(QLIGHT_SRCS)
#   CFLAGS += $(QLIGHT_CPPFLAGS) $(QLIGHT_CFLAGS)
#
# Every source is freestanding C99: no OS header, no libc beyond what the
# compiler emits for struct copies.  Sources are listed, never globbed.
QLIGHT_DIR ?= $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
QLIGHT_CPPFLAGS = -I$(QLIGHT_DIR)/include
QLIGHT_CFLAGS = -std=c99 -ffreestanding -ffunction-sections -fdata-sections
QLIGHT_SRCS = $(addprefix $(QLIGHT_DIR)/src/,$(QLIGHT_SRC_NAMES))

# One line a module.
QLIGHT_SRC_NAMES := fix.c
QLIGHT_SRC_NAMES += vec.c
QLIGHT_SRC_NAMES += pow.c
QLIGHT_SRC_NAMES += light.c
QLIGHT_SRC_NAMES += tables.c
QLIGHT_SRC_NAMES += panel.c
QLIGHT_SRC_NAMES += trig.c
QLIGHT_SRC_NAMES += mat.c
QLIGHT_SRC_NAMES += mesh.c
QLIGHT_SRC_NAMES += shade_fast.c
QLIGHT_SRC_NAMES += draw.c
QLIGHT_SRC_NAMES += pack.c
QLIGHT_SRC_NAMES += raster.c
QLIGHT_SRC_NAMES += frame.c
