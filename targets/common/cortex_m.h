/*
 * cortex_m.h — the few Cortex-M4 core registers and instructions the boards use
 * (ARMv7-M Architecture Reference Manual, System Control Space at 0xE000E000).
 * Header-only; every function is O(1).
 */
#ifndef TARGETS_CORTEX_M_H
#define TARGETS_CORTEX_M_H

#include <stdint.h>

#define CM_REG32(addr) (*(volatile uint32_t *)(uintptr_t)(addr))

/* System control block. */
#define CM_SCB_ICSR CM_REG32(0xE000ED04u)
#define CM_SCB_VTOR CM_REG32(0xE000ED08u)
#define CM_SCB_AIRCR CM_REG32(0xE000ED0Cu)
#define CM_SCB_CFSR CM_REG32(0xE000ED28u)
#define CM_SCB_HFSR CM_REG32(0xE000ED2Cu)
#define CM_SCB_CPACR CM_REG32(0xE000ED88u)
#define CM_CPACR_CP10_CP11_FULL (0xFu << 20) /* CP10 + CP11 = the FPU, privileged+user */
#define CM_AIRCR_VECTKEY (0x05FAu << 16)
#define CM_AIRCR_SYSRESETREQ (1u << 2)

/* SysTick. */
#define CM_SYST_CSR CM_REG32(0xE000E010u)
#define CM_SYST_RVR CM_REG32(0xE000E014u)
#define CM_SYST_CVR CM_REG32(0xE000E018u)
#define CM_SYST_CSR_ENABLE (1u << 0)
#define CM_SYST_CSR_TICKINT (1u << 1)
#define CM_SYST_CSR_CLKSOURCE_CPU (1u << 2)

/* NVIC: one set-enable / clear-enable / priority byte per external interrupt. */
#define CM_NVIC_ISER(n) CM_REG32(0xE000E100u + 4u * (n))
#define CM_NVIC_ICER(n) CM_REG32(0xE000E180u + 4u * (n))
#define CM_NVIC_IPR8(irq) (*(volatile uint8_t *)(uintptr_t)(0xE000E400u + (irq)))

static inline void cm_nvic_enable(unsigned irq) { CM_NVIC_ISER(irq / 32u) = 1u << (irq % 32u); }
static inline void cm_nvic_disable(unsigned irq) { CM_NVIC_ICER(irq / 32u) = 1u << (irq % 32u); }

/* Priority 0 (highest) .. 15; the STM32L4 implements the top 4 bits of each byte. */
static inline void cm_nvic_set_priority(unsigned irq, unsigned prio)
{
    CM_NVIC_IPR8(irq) = (uint8_t)((prio & 0xFu) << 4);
}

static inline void cm_dsb(void) { __asm__ volatile("dsb" ::: "memory"); }
static inline void cm_isb(void) { __asm__ volatile("isb" ::: "memory"); }
static inline void cm_wfi(void) { __asm__ volatile("wfi"); }

/* Critical section: returns the previous PRIMASK to hand back to cm_irq_restore(). */
static inline uint32_t cm_irq_save(void)
{
    uint32_t primask;
    __asm__ volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask)::"memory");
    return primask;
}

static inline void cm_irq_restore(uint32_t primask)
{
    __asm__ volatile("msr primask, %0" ::"r"(primask) : "memory");
}

/* The FPU (CP10/CP11) is off at reset: any float instruction before this faults. */
static inline void cm_enable_fpu(void)
{
    CM_SCB_CPACR |= CM_CPACR_CP10_CP11_FULL;
    cm_dsb();
    cm_isb();
}

static inline void cm_system_reset(void)
{
    cm_dsb();
    CM_SCB_AIRCR = CM_AIRCR_VECTKEY | CM_AIRCR_SYSRESETREQ;
    cm_dsb();
    for (;;) {
    }
}

#endif /* TARGETS_CORTEX_M_H */
