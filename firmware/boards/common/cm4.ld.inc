/*
 * cm4.ld.inc - output sections common to the Cortex-M4F boards. The board's
 * script defines the regions FLASH and RAM (and STACK_REGION, STACK_SIZE)
 * and includes this file.
 */
ENTRY(Reset_Handler)

SECTIONS
{
    .isr_vector : ALIGN(512) { KEEP(*(.isr_vector)) } > FLASH
    .text : {
        *(.text .text.*)
        *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
        KEEP(*(.init)) KEEP(*(.fini))
    } > FLASH
    .rodata : ALIGN(4) { *(.rodata .rodata.*) } > FLASH
    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx : {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > FLASH
    .data : ALIGN(4) {
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > FLASH
    __data_load = LOADADDR(.data);
    .bss (NOLOAD) : ALIGN(4) {
        __bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM
    .stack (NOLOAD) : ALIGN(8) {
        __stack_bottom = .;
        . += STACK_SIZE;
        . = ALIGN(8);
        __stack_top = .;
    } > STACK_REGION
    /* No heap: nothing may call the allocator (make firmware checks). */
    /DISCARD/ : { *(.ARM.attributes.discard) }
}
