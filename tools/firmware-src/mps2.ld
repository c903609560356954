/* Memory map of QEMU's MPS2 boards AN386 (Cortex-M4) and AN500 (Cortex-M7):
 * code in SSRAM1 at 0x00000000 (4 MiB, where the vector table is fetched at
 * reset), data and stack in SSRAM2/3 at 0x20000000 (4 MiB). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)
_estack = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : { *(.text .text.*) } > FLASH
  .rodata : { *(.rodata .rodata.*) } > FLASH
  .ARM.exidx : { *(.ARM.exidx .ARM.exidx.* .gnu.linkonce.armexidx.*) } > FLASH
  _sidata = LOADADDR(.data);
  .data : { _sdata = .; *(.data .data.*) ; . = ALIGN(8); _edata = .; } > RAM AT > FLASH
  .bss (NOLOAD) : { _sbss = .; *(.bss .bss.* COMMON) ; . = ALIGN(8); _ebss = .; } > RAM
}
