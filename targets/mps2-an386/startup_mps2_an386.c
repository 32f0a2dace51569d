/*
 * startup_mps2_an386.c — reset entry and vector table of the QEMU mps2-an386 image.
 *
 * Reset_Handler enables the FPU, sets up .data/.bss, runs main() and hands its return
 * value to the host as the exit status. A fault is reported on the host's stderr with the
 * faulting PC and the fault status registers, then QEMU exits with status 70 (EX_SOFTWARE)
 * instead of hanging the test run.
 */
#include <stdint.h>

#include "cortex_m.h"
#include "semihost.h"
#include "startup_common.h"

#define MPS2_IRQ_COUNT 32u /* the AN386 interrupt lines QEMU wires up (UARTs, timers, ...) */
#define FAULT_EXIT_STATUS 70

void Reset_Handler(void);
void Fault_Handler(void);
/* An interrupt nobody enabled is as much a bug as a fault: same report. */
void Default_Handler(void) __attribute__((alias("Fault_Handler")));
void fault_report(const uint32_t *frame, uint32_t exc_return);

void NMI_Handler(void) __attribute__((weak, alias("Fault_Handler")));
void HardFault_Handler(void) __attribute__((weak, alias("Fault_Handler")));
void MemManage_Handler(void) __attribute__((weak, alias("Fault_Handler")));
void BusFault_Handler(void) __attribute__((weak, alias("Fault_Handler")));
void UsageFault_Handler(void) __attribute__((weak, alias("Fault_Handler")));
void SVC_Handler(void) __attribute__((weak, alias("Default_Handler")));
void DebugMon_Handler(void) __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

#define IRQ_DEFAULT_16 Default_Handler, Default_Handler, Default_Handler, Default_Handler, \
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, \
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, \
    Default_Handler, Default_Handler

__attribute__((section(".isr_vector"), used))
const vector_fn mps2_vectors[16u + MPS2_IRQ_COUNT] = {
    (vector_fn)(uintptr_t)&__stack_top,
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    0,
    0,
    0,
    0,
    SVC_Handler,
    DebugMon_Handler,
    0,
    PendSV_Handler,
    SysTick_Handler,
    IRQ_DEFAULT_16,
    IRQ_DEFAULT_16,
};

void Reset_Handler(void)
{
    startup_init_runtime();
    semihost_exit(main());
}

/* Finds the stacked exception frame (MSP or PSP, from EXC_RETURN bit 2) and reports it. */
__attribute__((naked)) void Fault_Handler(void)
{
    __asm__ volatile("tst lr, #4\n\t"
                     "ite eq\n\t"
                     "mrseq r0, msp\n\t"
                     "mrsne r0, psp\n\t"
                     "mov r1, lr\n\t"
                     "b fault_report\n\t");
}

static void put_hex32(char *out, uint32_t v)
{
    static const char k_hex[] = "0123456789abcdef";
    for (int i = 7; i >= 0; i--) {
        out[i] = k_hex[v & 0xFu];
        v >>= 4;
    }
}

void fault_report(const uint32_t *frame, uint32_t exc_return)
{
    /* "compass-qemu: fault exc=........ pc=........ lr=........ cfsr=........ hfsr=........\n" */
    char msg[] = "compass-qemu: fault exc=xxxxxxxx pc=xxxxxxxx lr=xxxxxxxx cfsr=xxxxxxxx "
                 "hfsr=xxxxxxxx\n";
    put_hex32(msg + 24, CM_SCB_ICSR & 0x1FFu); /* active exception number */
    put_hex32(msg + 36, frame[6]);             /* stacked PC */
    put_hex32(msg + 48, frame[5]);             /* stacked LR */
    put_hex32(msg + 62, CM_SCB_CFSR);
    put_hex32(msg + 76, CM_SCB_HFSR);
    (void)exc_return;
    int h = semihost_open(":tt", SEMIHOST_MODE_A);
    if (h >= 0) {
        (void)semihost_write(h, msg, sizeof msg - 1u);
    } else {
        semihost_write0(msg);
    }
    semihost_exit(FAULT_EXIT_STATUS);
}
