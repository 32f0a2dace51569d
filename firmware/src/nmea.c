#include "firmware/nmea.h"

#include <string.h>

uint8_t nmea_checksum(const char *body, size_t len)
{
    uint8_t x = 0;
    for (size_t i = 0; i < len; i++) {
        x ^= (uint8_t)body[i];
    }
    return x;
}

void nmea_begin(struct text_buf *t, const char *address)
{
    text_putc(t, '$');
    text_puts(t, address);
}

int nmea_finish(struct text_buf *t)
{
    if (t->overflow || t->len < 1) {
        return 0;
    }
    uint8_t cs = nmea_checksum(t->buf + 1, t->len - 1);
    text_putc(t, '*');
    text_put_hex2(t, cs);
    text_puts(t, "\r\n");
    return !t->overflow && t->len <= NMEA_MAX_SENTENCE;
}

static int hex_value(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

enum nmea_parse_result nmea_split(const char *line, size_t len, struct nmea_fields *out)
{
    out->count = 0;
    if (len < 2 || line[0] != '$') {
        return NMEA_PARSE_NOT_SENTENCE;
    }
    size_t body_end = len;
    const char *star = memchr(line, '*', len);
    if (star) {
        body_end = (size_t)(star - line);
        /* Exactly two hex digits must follow, nothing else. */
        if (len - body_end != 3) {
            return NMEA_PARSE_BAD_CHECKSUM;
        }
        int hi = hex_value(line[body_end + 1]), lo = hex_value(line[body_end + 2]);
        if (hi < 0 || lo < 0) {
            return NMEA_PARSE_BAD_CHECKSUM;
        }
        if (nmea_checksum(line + 1, body_end - 1) != (uint8_t)(hi * 16 + lo)) {
            return NMEA_PARSE_BAD_CHECKSUM;
        }
    }
    if (body_end < 2) {
        return NMEA_PARSE_NOT_SENTENCE;
    }
    size_t start = 1;
    for (size_t i = 1; i <= body_end; i++) {
        if (i == body_end || line[i] == ',') {
            if (out->count >= NMEA_MAX_FIELDS) {
                return NMEA_PARSE_TOO_MANY_FIELDS;
            }
            out->field[out->count] = line + start;
            out->len[out->count] = (uint8_t)(i - start);
            out->count++;
            start = i + 1;
        }
    }
    return NMEA_PARSE_OK;
}

int nmea_field_is(const struct nmea_fields *f, int i, const char *w)
{
    if (i < 0 || i >= f->count) {
        return 0;
    }
    size_t n = strlen(w);
    return f->len[i] == n && memcmp(f->field[i], w, n) == 0;
}
