/*
 * startup_common.c — C run-time set-up shared by the boards' Reset_Handlers.
 */
#include "startup_common.h"

#include "cortex_m.h"

#include <stdint.h>

/* The copy loops must stay loops: GCC would otherwise turn them into memcpy/memset calls,
 * which is harmless today but hides library code inside the reset path. */
__attribute__((optimize("no-tree-loop-distribute-patterns"))) void startup_init_runtime(void)
{
    /* First: with hard float, the compiler may use FPU registers anywhere after this. */
    cm_enable_fpu();

    /* The linker symbols are separate objects to C: take their addresses as integers and
     * walk by word count, instead of comparing pointers into different objects. */
    const uintptr_t data_words = ((uintptr_t)&__data_end - (uintptr_t)&__data_start) / sizeof(uint32_t);
    const uintptr_t bss_words = ((uintptr_t)&__bss_end - (uintptr_t)&__bss_start) / sizeof(uint32_t);
    const uint32_t *src = (const uint32_t *)(uintptr_t)&__data_load;
    uint32_t *dst = (uint32_t *)(uintptr_t)&__data_start;
    for (uintptr_t i = 0; i < data_words; i++) {
        dst[i] = src[i];
    }
    uint32_t *bss = (uint32_t *)(uintptr_t)&__bss_start;
    for (uintptr_t i = 0; i < bss_words; i++) {
        bss[i] = 0u;
    }
}
