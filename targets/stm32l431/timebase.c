/*
 * timebase.c — TIM2 at 1 MHz extended to 64 bits; SysTick as a 1 kHz wake tick.
 */
#include "timebase.h"

#include "clock.h"
#include "stm32l431_regs.h"

#define TIMEBASE_TICK_HZ 1000000u
#define WAKE_TICK_HZ 1000u
#define TIM2_IRQ_PRIORITY 1u /* above the UART: a lost overflow would jump the clock */

void TIM2_IRQHandler(void);
void SysTick_Handler(void);

/* Number of TIM2 wraps (every 2^32 us = 71.6 min). Written only by TIM2_IRQHandler. */
static volatile uint32_t s_tim2_wraps;

void TIM2_IRQHandler(void)
{
    if ((TIM2_SR & TIM_SR_UIF) != 0u) {
        TIM2_SR = ~TIM_SR_UIF; /* rc_w0: writing 1 elsewhere leaves the other flags alone */
        s_tim2_wraps = s_tim2_wraps + 1u;
    }
}

/* Nothing to do: taking the interrupt is what ends the main loop's WFI. */
void SysTick_Handler(void)
{
}

void timebase_init(void)
{
    RCC_APB1ENR1 |= RCC_APB1ENR1_TIM2EN;
    (void)RCC_APB1ENR1; /* read back: the clock is running before the first register write */

    TIM2_CR1 = 0u;
    TIM2_PSC = BOARD_PCLK1_HZ / TIMEBASE_TICK_HZ - 1u; /* APB1 undivided: timer clock = PCLK1 */
    TIM2_ARR = 0xFFFFFFFFu;
    TIM2_EGR = TIM_EGR_UG; /* load PSC now; this sets UIF, which must not count as a wrap */
    TIM2_SR = 0u;
    TIM2_DIER = TIM_DIER_UIE;
    cm_nvic_set_priority(STM32_IRQ_TIM2, TIM2_IRQ_PRIORITY);
    cm_nvic_enable(STM32_IRQ_TIM2);
    TIM2_CR1 = TIM_CR1_CEN;

    CM_SYST_RVR = BOARD_SYSCLK_HZ / WAKE_TICK_HZ - 1u;
    CM_SYST_CVR = 0u;
    CM_SYST_CSR = CM_SYST_CSR_CLKSOURCE_CPU | CM_SYST_CSR_TICKINT | CM_SYST_CSR_ENABLE;
}

uint64_t timebase_now_us(void)
{
    uint32_t primask = cm_irq_save();
    uint32_t wraps = s_tim2_wraps;
    uint32_t count = TIM2_CNT;
    /* A wrap that happened while interrupts were masked is still pending: count it, and
     * re-read the counter so it is certainly the post-wrap value. */
    if ((TIM2_SR & TIM_SR_UIF) != 0u) {
        count = TIM2_CNT;
        wraps += 1u;
    }
    cm_irq_restore(primask);
    return ((uint64_t)wraps << 32) | count;
}
