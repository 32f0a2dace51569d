/*
 * clock.c — SYSCLK from HSI16, all buses undivided.
 *
 * Why 16 MHz and not the 80 MHz PLL: the work per sample (tilt compensation, a few hundred
 * float operations, atan2f/sinf) and per output (NMEA formatting at <= 50 Hz) is well under
 * 10 % of a 16 MHz Cortex-M4F; the heaviest job, an on-site calibration solve, runs once
 * per session. 16 MHz in voltage range 1 needs zero flash wait states, and HSI16 is
 * factory-trimmed to about +/-1 % over temperature, good enough for the 19200 baud UART
 * without a crystal (MSI is worse unless PLL-locked to an LSE this board does not have).
 * If profiling ever demands it, HSI16 -> PLL (M=1, N=10, R=2) gives 80 MHz with 4 wait
 * states; BOARD_SYSCLK_HZ is the only constant the rest of the board code depends on.
 */
#include "clock.h"

#include "stm32l431_regs.h"

void clock_init_hsi16(void)
{
    RCC_CR |= RCC_CR_HSION;
    while ((RCC_CR & RCC_CR_HSIRDY) == 0u) {
    }
    /* 0 wait states: valid up to 16 MHz in range 1 (RM0394 flash latency table). */
    FLASH_ACR &= ~FLASH_ACR_LATENCY_MASK;

    uint32_t cfgr = RCC_CFGR;
    cfgr &= ~(RCC_CFGR_SW_MASK | RCC_CFGR_HPRE_MASK | RCC_CFGR_PPRE1_MASK | RCC_CFGR_PPRE2_MASK);
    /* STOPWUCK: if a later low-power mode uses Stop, wake up on HSI16, not MSI. */
    cfgr |= RCC_CFGR_SW_HSI16 | RCC_CFGR_STOPWUCK;
    RCC_CFGR = cfgr;
    while ((RCC_CFGR & RCC_CFGR_SWS_MASK) != RCC_CFGR_SWS_HSI16) {
    }
    RCC_CR &= ~RCC_CR_MSION;
}
