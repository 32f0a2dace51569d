/*
 * startup_common.h — what every board's startup file shares: the symbols the linker
 * scripts in linker/ define, and the C run-time set-up every Reset_Handler runs first.
 */
#ifndef TARGETS_STARTUP_COMMON_H
#define TARGETS_STARTUP_COMMON_H

#include <stdint.h>

/* Linker-script symbols: addresses only, never read as values. */
extern uint32_t __stack_top;
extern uint32_t __data_load;
extern uint32_t __data_start;
extern uint32_t __data_end;
extern uint32_t __bss_start;
extern uint32_t __bss_end;

/* The exception-vector entry type: the first entry is the initial stack pointer. */
typedef void (*vector_fn)(void);

/* Enables the FPU, copies .data from its load address, zeroes .bss. Must run first in
 * Reset_Handler, before anything that touches a float or a static. O(size of RAM data). */
void startup_init_runtime(void);

int main(void);

#endif /* TARGETS_STARTUP_COMMON_H */
