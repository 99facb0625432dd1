/* Cortex-M layout; MEMORY { FLASH, RAM } and the stack size come from the machine file. */
ENTRY(Reset_Handler)
SECTIONS
{
  .text : {
    KEEP(*(.isr_vector))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  _sidata = LOADADDR(.data);
  .data : { . = ALIGN(4); _sdata = .; *(.data .data.*) . = ALIGN(4); _edata = .; } > RAM AT > FLASH
  .bss (NOLOAD) : { . = ALIGN(4); _sbss = .; *(.bss .bss.* COMMON) . = ALIGN(4); _ebss = .; } > RAM
  _estack = ORIGIN(RAM) + LENGTH(RAM);
  /* The link fails when data, bss and the reserved stack do not fit. */
  ASSERT(_ebss + FW_STACK_SIZE <= _estack, "RAM overflow: .data + .bss + stack do not fit")
}
