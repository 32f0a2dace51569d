/*
 * nmea_check.h — an independent NMEA 0183 validator for test output (does not use the
 * firmware's nmea.c): '$', printable body, '*', two upper-case hex digits equal to the XOR
 * of the body, CR LF, at most 82 characters.
 */
#ifndef TEST_NMEA_CHECK_H
#define TEST_NMEA_CHECK_H

#include <stddef.h>

#define NMEA_CHECK_MAX_LINES 512

struct nmea_line {
    const char *s;  /* points into the stream; '$' .. LF */
    size_t len;     /* with CR LF */
};

/* NULL when s[0..len) is one valid sentence including its CR LF, else the reason. */
const char *nmea_check_sentence(const char *s, size_t len);
/* Split a TX stream into lines ending in LF. Returns the count (at most max); a trailing
 * fragment without LF counts as a line too (and will fail nmea_check_sentence). */
int nmea_split_stream(const char *buf, size_t len, struct nmea_line *lines, int max);
/* The "*hh" checksum a test expects for the body between '$' and '*', computed here. */
unsigned nmea_check_xor(const char *body);

#endif
