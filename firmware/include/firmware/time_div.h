/*
 * time_div.h — microseconds to whole seconds without a 64-bit division: on the Cortex-M4 a
 * uint64_t / constant pulls the library's __aeabi_uldivmod (__udivmoddi4, ~700 B of flash);
 * this is a long division in 16-bit digits on the hardware's 32-bit UDIV.
 */
#ifndef FIRMWARE_TIME_DIV_H
#define FIRMWARE_TIME_DIV_H

#include <stdint.h>

/* (uint32_t)(t_us / 1000000), exactly (the quotient truncated to 32 bits as the cast does). */
uint32_t time_us_to_s(uint64_t t_us);

#endif
