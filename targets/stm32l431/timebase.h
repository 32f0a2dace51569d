/*
 * timebase.h — the board's monotonic microsecond clock and its wake-up tick.
 */
#ifndef STM32L431_TIMEBASE_H
#define STM32L431_TIMEBASE_H

#include <stdint.h>

/* Starts TIM2 (32-bit) at 1 MHz, free running, with its overflow counted in software to
 * make 64 bits; and SysTick at 1 kHz, whose only job is to wake the main loop from WFI so
 * the output scheduler runs on time while no other interrupt arrives. Needs clock_init. */
void timebase_init(void);

/* Microseconds since timebase_init(). O(1); briefly masks interrupts (a few cycles) so
 * the 32-bit overflow count and the counter are read as one value. */
uint64_t timebase_now_us(void);

#endif /* STM32L431_TIMEBASE_H */
