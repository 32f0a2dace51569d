/*
 * line_source.h — buffered line reader over any byte source (a semihosting file handle in
 * the QEMU image, a memory buffer in the host tests). Gives lines the way struct sim_io
 * (host-sim/replay/sim_runner.h) wants them. Portable C, no I/O of its own, no heap.
 */
#ifndef MPS2_LINE_SOURCE_H
#define MPS2_LINE_SOURCE_H

#include <stddef.h>
#include <stdint.h>

#define LINE_SOURCE_CHUNK 1024u /* bytes per read call: few host round trips per log */

/* Reads up to cap bytes into buf: returns the count, 0 at end of input, negative on an
 * error (treated as end of input). */
typedef long (*line_source_read_fn)(void *src, uint8_t *buf, size_t cap);

struct line_source {
    line_source_read_fn read;
    void *src;
    uint8_t chunk[LINE_SOURCE_CHUNK];
    size_t pos;
    size_t len;
    int at_end;
};

void line_source_init(struct line_source *ls, line_source_read_fn read, void *src);

/* Next line into buf without its "\n" (a CR before it is kept: the replay parsers drop
 * it, exactly as for compass-sim), NUL-terminated. A last line without "\n" still counts.
 * Returns the line's length; -1 at end of input; -2 when the line has cap-1 bytes or more
 * (it is consumed and skipped) — the same limit as compass-sim's fgets() reader.
 * O(line length). */
int line_source_next(struct line_source *ls, char *buf, size_t cap);

#endif /* MPS2_LINE_SOURCE_H */
