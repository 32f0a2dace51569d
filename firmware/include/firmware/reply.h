/*
 * reply.h — sending $PMCL replies and other sentences on the serial port.
 */
#ifndef FIRMWARE_REPLY_H
#define FIRMWARE_REPLY_H

#include <stddef.h>

#include "firmware/app_state.h"
#include "firmware/text.h"

/* Error codes of $PMCL,ERR,<code>,<text> (docs/protocol.md). */
enum reply_error {
    ERR_CHECKSUM = 1,     /* '*hh' did not match */
    ERR_UNKNOWN = 2,      /* unknown command word */
    ERR_BAD_ARG = 3,      /* missing, extra or out-of-range argument */
    ERR_TOO_LONG = 4,     /* line longer than 82 characters */
    ERR_NOT_SENTENCE = 5, /* not a $ sentence, or bytes outside printable ASCII */
    ERR_STATE = 6,        /* not possible now (e.g. CAL,POINT without a session) */
    ERR_BANDWIDTH = 7,    /* the sentences at that rate do not fit the baud rate */
    ERR_STORE = 8,        /* non-volatile write failed; the previous contents are kept */
    ERR_LOCKED = 9,       /* FACTORY command while locked, or wrong code */
    ERR_CAL_FAILED = 10,  /* e.g. CAL,SAVE of a FAIL result */
};

/* Write bytes to the serial port; bytes the HAL cannot take are counted, not retried. */
void app_send(struct app *app, const char *buf, size_t len);

/* A reply under construction: "$PMCL," + fields. */
struct reply {
    char buf[NMEA_MAX_SENTENCE + 1];
    struct text_buf t;
};

void reply_begin(struct reply *r, const char *first_field);
void reply_field(struct reply *r, const char *s);
void reply_field_n(struct reply *r, const char *s, size_t n);
void reply_field_uint(struct reply *r, uint32_t v);
void reply_field_fixed(struct reply *r, float v, int decimals);
/* Finish and send. A reply that would exceed 82 characters is replaced by an error reply,
 * so the wire never carries an over-long sentence. */
void reply_send(struct app *app, struct reply *r);

/* $PMCL,ERR,<code>,<text>: text must hold no ',' '*' '$'. */
void reply_error(struct app *app, enum reply_error code, const char *text);

#endif
