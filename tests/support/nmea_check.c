#include "nmea_check.h"

#include <string.h>

unsigned nmea_check_xor(const char *body)
{
    unsigned x = 0;
    for (; *body; body++) {
        x ^= (unsigned char)*body;
    }
    return x;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1; /* lower case is not what we send */
}

const char *nmea_check_sentence(const char *s, size_t len)
{
    if (len > 82) {
        return "longer than 82 characters";
    }
    if (len < 7 || s[0] != '$') {
        return "does not start with '$' or too short";
    }
    if (s[len - 2] != '\r' || s[len - 1] != '\n') {
        return "does not end in CR LF";
    }
    size_t star = len - 5;
    if (s[star] != '*') {
        return "no '*hh' before CR LF";
    }
    unsigned x = 0;
    for (size_t i = 1; i < star; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c < 0x20 || c > 0x7E || c == '$' || c == '*') {
            return "bad byte in body";
        }
        x ^= c;
    }
    int hi = hexval(s[star + 1]), lo = hexval(s[star + 2]);
    if (hi < 0 || lo < 0) {
        return "checksum not two upper-case hex digits";
    }
    if ((unsigned)(hi * 16 + lo) != x) {
        return "checksum mismatch";
    }
    return NULL;
}

int nmea_split_stream(const char *buf, size_t len, struct nmea_line *lines, int max)
{
    int n = 0;
    size_t start = 0;
    for (size_t i = 0; i < len && n < max; i++) {
        if (buf[i] == '\n' || i + 1 == len) {
            lines[n].s = buf + start;
            lines[n].len = i + 1 - start;
            n++;
            start = i + 1;
        }
    }
    return n;
}
