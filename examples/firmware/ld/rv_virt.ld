/* qemu-system-riscv32 -M virt -bios none: the ELF is loaded into DRAM at 0x80000000. */
ENTRY(_start)
MEMORY { RAM (rwx) : ORIGIN = 0x80000000, LENGTH = 8M }
FW_STACK_SIZE = 16K;
SECTIONS
{
  .text : { KEEP(*(.text.init)) *(.text .text.*) *(.rodata .rodata.* .srodata .srodata.*) . = ALIGN(4); } > RAM
  _sidata = LOADADDR(.data);
  .data : { . = ALIGN(4); _sdata = .; *(.data .data.*)
            __global_pointer$ = . + 0x800;
            *(.sdata .sdata.*) . = ALIGN(4); _edata = .; } > RAM
  .bss (NOLOAD) : { . = ALIGN(4); _sbss = .; *(.sbss .sbss.* .bss .bss.* COMMON) . = ALIGN(4); _ebss = .; } > RAM
  _estack = ORIGIN(RAM) + LENGTH(RAM);
  /* picolibc's malloc (unit tests only): the RAM between .bss and the stack */
  PROVIDE(__heap_start = _ebss);
  PROVIDE(__heap_end = _estack - FW_STACK_SIZE);
  ASSERT(_ebss + FW_STACK_SIZE <= _estack, "RAM overflow: .data + .bss + stack do not fit")
}
