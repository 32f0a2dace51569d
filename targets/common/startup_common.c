/*
 * startup_common.c — C run-time set-up shared by the boards' Reset_Handlers.
 */
#include "startup_common.h"

#include "cortex_m.h"

/* The copy loops must stay loops: GCC would otherwise turn them into memcpy/memset calls,
 * which is harmless today but hides library code inside the reset path. */
__attribute__((optimize("no-tree-loop-distribute-patterns"))) void startup_init_runtime(void)
{
    /* First: with hard float, the compiler may use FPU registers anywhere after this. */
    cm_enable_fpu();

    const uint32_t *src = &__data_load;
    for (uint32_t *dst = &__data_start; dst < &__data_end;) {
        *dst++ = *src++;
    }
    for (uint32_t *dst = &__bss_start; dst < &__bss_end;) {
        *dst++ = 0u;
    }
}
