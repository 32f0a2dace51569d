/*
 * bench_wmm.c - host benchmark for wmm_evaluate(), for instruction counts:
 *   valgrind --tool=callgrind --toggle-collect=wmm_evaluate ./bench_wmm 1000
 * then divide the Ir of wmm_evaluate (inclusive) by the count. Prints a checksum so the
 * calls cannot be optimised away.
 */
#include <stdio.h>
#include <stdlib.h>

#include "calib/wmm.h"

int main(int argc, char **argv)
{
    const long count = (argc > 1) ? strtol(argv[1], NULL, 10) : 1000;
    float checksum = 0.0f;
    for (long i = 0; i < count; i++) {
        /* Spread over the globe and the window so no branch is always taken. */
        const float lat = -89.0f + (float)(i % 179);
        const float lon = -179.5f + (float)((i * 37) % 359);
        const float year = 2025.0f + (float)(i % 50) * 0.1f;
        struct wmm_result r;
        if (wmm_evaluate(lat, lon, 1000.0f, year, &r) < 0) {
            fprintf(stderr, "wmm_evaluate refused %f %f\n", (double)lat, (double)lon);
            return 1;
        }
        checksum += r.decl_deg;
    }
    printf("%ld evaluations, checksum %.3f\n", count, (double)checksum);
    return 0;
}
