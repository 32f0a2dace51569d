/*
 * mps2-an386.ld — QEMU's mps2-an386 (Cortex-M4F, AN386 FPGA image).
 *
 * QEMU models ZBT SSRAM1 (4 MiB at 0x00000000, where the CPU fetches its vector table) and
 * ZBT SSRAM2/3 (4 MiB at 0x20000000); see qemu hw/arm/mps2.c. Both are RAM in QEMU, but
 * the image keeps the product's discipline: code and constants in the low region, .data
 * copied from there by the startup code, .bss zeroed.
 *
 * This image also runs the replay engine (host-sim/replay), which parses CSV text; the
 * stack is larger than the product's and there is still no heap.
 */
ENTRY(Reset_Handler)

_stack_size = 0x10000;  /* 64 KiB */

MEMORY
{
    CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

SECTIONS
{
    .isr_vector ORIGIN(CODE) :
    {
        KEEP(*(.isr_vector))
    } > CODE

    .text :
    {
        *(.text .text.*)
        *(.rodata .rodata.* .constdata .constdata.*)
        . = ALIGN(4);
    } > CODE

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > CODE
    .ARM.exidx :
    {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > CODE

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
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > CODE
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

ASSERT(ADDR(.isr_vector) == ORIGIN(CODE), "vector table must be at address 0")
