/*
 * iwdg.h — the independent watchdog (IWDG), clocked by the LSI oscillator.
 */
#ifndef STM32L431_IWDG_H
#define STM32L431_IWDG_H

/* Timeout, nominal. The HAL contract (hal.h) is "kick at least every 500 ms"; LSI may be
 * anywhere in 29.5..34 kHz (datasheet), so the real timeout is 0.94..1.08 s: never below
 * the contract, and a stuck loop still resets in about a second. */
#define IWDG_TIMEOUT_MS 1000u

/* Starts the watchdog (it cannot be stopped again until reset) and freezes it while a
 * debugger halts the core. Busy-waits for the register update (up to ~6 LSI cycles). */
void iwdg_start(void);

/* Reloads the counter. O(1), safe from any context. */
void iwdg_kick(void);

#endif /* STM32L431_IWDG_H */
