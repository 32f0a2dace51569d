/*
 * line_reader.h — assembles received bytes into command lines (ICD §5).
 *
 * A line ends at CR, LF or CR LF. Lines longer than NMEA_MAX_SENTENCE - 2 characters (the
 * sentence without its CR LF), or holding bytes outside printable ASCII, are reported once as
 * invalid and their content dropped; empty lines are ignored. Memory: one line buffer.
 */
#ifndef FIRMWARE_LINE_READER_H
#define FIRMWARE_LINE_READER_H

#include <stddef.h>
#include <stdint.h>

#include "firmware/nmea.h"

#define LINE_READER_MAX (NMEA_MAX_SENTENCE - 2)

enum line_status {
    LINE_NONE = 0,      /* nothing complete yet */
    LINE_READY,         /* a line is in buf[0..len) */
    LINE_TOO_LONG,      /* a line overflowed: answer one error */
    LINE_BAD_BYTES,     /* a line held non-printable bytes: answer one error */
};

struct line_reader {
    char buf[LINE_READER_MAX + 1];
    size_t len;
    uint8_t overflow;
    uint8_t bad_byte;
};

void line_reader_init(struct line_reader *r);
/* Feed one byte. Returns the status of the line this byte completed (LINE_NONE while the
 * line goes on). After LINE_READY, r->buf holds the NUL-terminated line until the next feed. */
enum line_status line_reader_feed(struct line_reader *r, uint8_t byte);

#endif /* FIRMWARE_LINE_READER_H */
