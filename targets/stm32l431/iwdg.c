/*
 * iwdg.c — IWDG: LSI 32 kHz / 32 = 1 kHz tick, reload 1000 ticks.
 */
#include "iwdg.h"

#include "stm32l431_regs.h"

#define IWDG_PRESCALER_DIV32 3u
#define IWDG_TICKS_PER_MS 1u /* 32 kHz / 32 */
#define IWDG_SR_BUSY 7u      /* PVU | RVU | WVU: a register update is still in flight */

void iwdg_start(void)
{
    DBGMCU_APB1FZR1 |= DBGMCU_APB1FZR1_IWDG_STOP;
    IWDG_KR = IWDG_KEY_START; /* also starts the LSI */
    IWDG_KR = IWDG_KEY_UNLOCK;
    IWDG_PR = IWDG_PRESCALER_DIV32;
    IWDG_RLR = IWDG_TIMEOUT_MS * IWDG_TICKS_PER_MS - 1u;
    while ((IWDG_SR & IWDG_SR_BUSY) != 0u) {
    }
    IWDG_KR = IWDG_KEY_RELOAD;
}

void iwdg_kick(void)
{
    IWDG_KR = IWDG_KEY_RELOAD;
}
