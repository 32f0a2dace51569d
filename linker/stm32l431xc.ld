/*
 * stm32l431xc.ld — STM32L431xC (256 KiB flash, 64 KiB SRAM), the product board.
 *
 * Flash: the image gets the first 240 KiB; the last 16 KiB (pages 120..127, 2 KiB each) is
 * the parameter area, its own region so the image can never grow into it (the link fails
 * first). SRAM: SRAM1 (48 KiB at 0x20000000) and SRAM2 (16 KiB, at 0x10000000 and aliased
 * at 0x2000C000) form one contiguous 64 KiB at 0x20000000 (RM0394, memory organisation).
 *
 * The stack sits at the BOTTOM of RAM: an overflow runs below 0x20000000 and faults instead
 * of silently overwriting .data/.bss. No heap: nothing here defines a heap region and the
 * image has no _sbrk, so a stray malloc fails the link.
 */
ENTRY(Reset_Handler)

/* 6 KiB: the measured worst case with every handler nested is 4 896 B in the LTO image
 * (4 168 B without LTO) since the solves run as jobs from app_poll instead of under the
 * command path (tools/stack_report.py, which fails the stack target above this reserve):
 * 1.2 KiB margin. */
_stack_size = 0x1800;
/* RAM budget (issue 15): stack, .data and .bss within 16 KiB of the chip's 64 KiB. */
_ram_budget = 16K;
/* The image budget: code and constants (vectors, text, rodata, unwind tables and the .data
 * initialisers), so growth is caught at link time (tools/memory_report.py prints the
 * figures and reads this symbol). It was 64 KiB for the core alone; with the factory solve
 * (14 KiB), the NMEA 2000 node (7 KiB), the sensor drivers (4 KiB) and the rolling-deck
 * fit and its job stages (7 KiB) the image is about 96 KiB after issue 15's diet (LTO, own sin/cos, no 64-bit
 * division), so the budget is 100 KiB of the 240 KiB the chip leaves for the image
 * (docs/benchmarks.md: what each feature costs). */
_image_budget = 100K;

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 240K
    PARAM (r)   : ORIGIN = 0x0803C000, LENGTH = 16K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}

/* For targets/stm32l431/flash_nv.c: where the parameter area is. */
__param_flash_start = ORIGIN(PARAM);
__param_flash_size = LENGTH(PARAM);

SECTIONS
{
    .isr_vector ORIGIN(FLASH) :
    {
        KEEP(*(.isr_vector))
    } > FLASH

    .text :
    {
        *(.text .text.*)
        *(.rodata .rodata.* .constdata .constdata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx :
    {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > FLASH

    .stack (NOLOAD) :
    {
        . = ALIGN(8);
        __stack_bottom = .;
        . += _stack_size;
        . = ALIGN(8);
        __stack_top = .;
    } > RAM

    .data :
    {
        . = ALIGN(4);
        __data_start = .;
        *(.data .data.*)
        *(.ramfunc .ramfunc.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > FLASH
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        __bss_start = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM

    /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}

ASSERT(ADDR(.isr_vector) == ORIGIN(FLASH), "vector table must be at the start of flash")
ASSERT(__data_load + (__data_end - __data_start) <= ORIGIN(PARAM),
       "image overlaps the parameter flash area")
ASSERT(__data_load + (__data_end - __data_start) - ORIGIN(FLASH) <= _image_budget,
       "image exceeds its budget of code and constants (_image_budget)")
ASSERT(__bss_end - ORIGIN(RAM) <= _ram_budget, "stack + .data + .bss exceed the 16 KiB RAM budget")
