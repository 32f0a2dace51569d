/*
 * clock.h — system clock of the STM32L431 board.
 */
#ifndef STM32L431_CLOCK_H
#define STM32L431_CLOCK_H

/* SYSCLK = HCLK = PCLK1 = PCLK2 = HSI16. See clock.c for why not the 80 MHz PLL. */
#define BOARD_SYSCLK_HZ 16000000u
#define BOARD_PCLK1_HZ BOARD_SYSCLK_HZ

/* Switches SYSCLK from the reset MSI (4 MHz) to HSI16 and stops MSI. Busy-waits for the
 * oscillator (a few microseconds). Call once, first thing in board_init(). */
void clock_init_hsi16(void);

#endif /* STM32L431_CLOCK_H */
