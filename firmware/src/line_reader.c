#include "firmware/line_reader.h"

void line_reader_init(struct line_reader *r)
{
    r->len = 0;
    r->overflow = 0;
    r->bad_byte = 0;
    r->buf[0] = '\0';
}

enum line_status line_reader_feed(struct line_reader *r, uint8_t byte)
{
    if (byte == '\r' || byte == '\n') {
        enum line_status st = LINE_READY;
        if (r->overflow) {
            st = LINE_TOO_LONG;
        } else if (r->bad_byte) {
            st = LINE_BAD_BYTES;
        } else if (r->len == 0) {
            st = LINE_NONE; /* empty line, or the LF of a CR LF */
        }
        r->buf[r->len] = '\0';
        if (st != LINE_READY) {
            r->buf[0] = '\0';
        }
        r->len = 0;
        r->overflow = 0;
        r->bad_byte = 0;
        return st;
    }
    if (byte < 0x20 || byte > 0x7E) {
        r->bad_byte = 1;
        return LINE_NONE;
    }
    if (r->len >= LINE_READER_MAX) {
        r->overflow = 1;
        return LINE_NONE;
    }
    r->buf[r->len++] = (char)byte;
    return LINE_NONE;
}
