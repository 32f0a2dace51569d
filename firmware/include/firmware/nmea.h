/*
 * nmea.h — NMEA 0183 framing: checksums, sentence start/finish, and splitting a received
 * sentence into fields (ICD §4, §5).
 */
#ifndef FIRMWARE_NMEA_H
#define FIRMWARE_NMEA_H

#include <stddef.h>
#include <stdint.h>

#include "firmware/text.h"

/* Longest sentence on the wire, '$' to LF inclusive (NMEA 0183: 82 characters). */
#define NMEA_MAX_SENTENCE 82
/* Most fields a received command may have (word and arguments). */
#define NMEA_MAX_FIELDS 16

/* XOR of the bytes, as in the 0183 checksum. O(len). */
uint8_t nmea_checksum(const char *body, size_t len);

/* Start a sentence: writes '$' and the talker/type, e.g. "HCHDG". */
void nmea_begin(struct text_buf *t, const char *address);
/* Finish: '*', checksum of everything after '$', CR LF. Returns 1 when the sentence is
 * complete and within NMEA_MAX_SENTENCE, 0 when it overflowed (discard it). */
int nmea_finish(struct text_buf *t);

enum nmea_parse_result {
    NMEA_PARSE_OK = 0,
    NMEA_PARSE_NOT_SENTENCE,   /* does not start with '$' or has no body */
    NMEA_PARSE_BAD_CHECKSUM,   /* '*hh' present and wrong, or malformed */
    NMEA_PARSE_TOO_MANY_FIELDS,
};

struct nmea_fields {
    int count;
    const char *field[NMEA_MAX_FIELDS]; /* field 0 is the address, e.g. "PMCL" */
    uint8_t len[NMEA_MAX_FIELDS];
};

/* Split "$ADDR,f1,f2*hh" (no line end) in place-free fashion: fields point into `line`.
 * The checksum is optional; when present it must match. O(len). */
enum nmea_parse_result nmea_split(const char *line, size_t len, struct nmea_fields *out);

/* Field i equals the NUL-terminated word w. */
int nmea_field_is(const struct nmea_fields *f, int i, const char *w);

#endif /* FIRMWARE_NMEA_H */
