/* qemu -M mps2-an385 / mps2-an386: 4 MB ZBT SSRAM1 at 0 (code), 4 MB SSRAM2/3 at 0x20000000. */
MEMORY { FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
         RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M }
FW_STACK_SIZE = 16K;
INCLUDE cm_common.ld
