/* Memory of the pendulum firmware on the Arm MPS2-AN386 board (Cortex-M4F; QEMU mps2-an386).
 * The board has 4 MiB of code memory at 0x0 and 4 MiB of SRAM at 0x20000000; the controller
 * gets the budget of an STM32F4-class part instead, so that the link itself proves the fit:
 * FLASH 256 KiB (code, constants, .data's initial values) and RAM 64 KiB (.data, .bss and the
 * stack, which takes all RAM above .bss). The replay input is test data, not firmware: it
 * lives in the rest of the board's code memory (REPLAY) and counts in no budget. */
MEMORY
{
  FLASH  (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  REPLAY (r)   : ORIGIN = 0x00040000, LENGTH = 4096K - 256K
  RAM    (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}

ENTRY(reset_handler)

/* Below this the stack would overrun .bss: the link fails instead. */
minimum_stack_size = 4K;

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    init_array_end = .;
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .data :
  {
    . = ALIGN(4);
    data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    data_end = .;
  } > RAM AT > FLASH
  data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    bss_end = .;
  } > RAM

  stack_limit = bss_end;
  stack_top = ORIGIN(RAM) + LENGTH(RAM);
  ASSERT(stack_top - stack_limit >= minimum_stack_size, "RAM: no room left for the stack")

  .replay_data : { KEEP(*(.replay_data)) } > REPLAY

  /DISCARD/ : { *(.ARM.attributes.discard) }
}
