#include "firmware/time_div.h"

/* 1e6 = 2^6 · 15625: shift, then divide by 15625 (< 2^14) one 16-bit digit at a time, so
 * that (remainder << 16 | digit) < 2^30 always fits 32 bits. */
uint32_t time_us_to_s(uint64_t t_us)
{
    const uint64_t x = t_us >> 6;
    uint32_t r = 0u, q = 0u;
    for (int shift = 48; shift >= 0; shift -= 16) {
        uint32_t cur = (r << 16) | (uint32_t)((x >> shift) & 0xFFFFu);
        q = (q << 16) | (cur / 15625u);   /* the top digits fall off: the cast's truncation */
        r = cur % 15625u;
    }
    return q;
}
