/*
 * line_source.c — see line_source.h.
 */
#include "line_source.h"

void line_source_init(struct line_source *ls, line_source_read_fn read, void *src)
{
    ls->read = read;
    ls->src = src;
    ls->pos = 0u;
    ls->len = 0u;
    ls->at_end = 0;
}

/* Next byte, or -1 at the end of input. */
static int next_byte(struct line_source *ls)
{
    if (ls->pos == ls->len) {
        if (ls->at_end) {
            return -1;
        }
        long n = ls->read(ls->src, ls->chunk, sizeof ls->chunk);
        if (n <= 0) {
            ls->at_end = 1;
            return -1;
        }
        ls->pos = 0u;
        ls->len = (size_t)n;
    }
    return ls->chunk[ls->pos++];
}

int line_source_next(struct line_source *ls, char *buf, size_t cap)
{
    size_t seen = 0u; /* bytes before the '\n' */
    for (;;) {
        int c = next_byte(ls);
        if (c < 0) {
            if (seen == 0u) {
                return -1;
            }
            break;
        }
        if (c == '\n') {
            break;
        }
        /* Store while there is room for the NUL; past that only count, so a long line is
         * swallowed whole. */
        if (seen + 1u < cap) {
            buf[seen] = (char)c;
        }
        seen++;
    }
    /* Same limit as compass-sim's fgets() reader: a line of cap-1 or more bytes is "too
     * long" there, so it is here too, and both replays skip the same lines. */
    if (seen + 2u > cap) {
        return -2;
    }
    buf[seen] = '\0';
    return (int)seen;
}
