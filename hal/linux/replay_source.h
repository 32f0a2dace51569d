/*
 * replay_source.h — compass-linux --replay: an ICD §2 sensor log in place of the chips.
 * Rows are parsed by host-sim's log parser (the same code compass-sim uses) and released
 * when the device clock reaches their time; the clock is the log's time mapped as
 * compass-sim maps it (the first event one second after power-on), so the same log gives
 * the same sentences on both.
 */
#ifndef REPLAY_SOURCE_H
#define REPLAY_SOURCE_H

#include <stdint.h>
#include <stdio.h>

#include "hal/hal.h"
#include "log_parser.h"

struct replay_source {
    FILE *f;
    const char *path;
    struct log_parser parser;
    long line_no;
    struct log_row row;
    int have_row;     /* row holds the next sample */
    double origin_s;  /* log time of device time 0 */
    char *line;       /* getline buffer */
    size_t line_cap;
    uint32_t bad_rows;
};

enum replay_open_status { REPLAY_OPEN_OK = 0, REPLAY_OPEN_CANNOT = -1, REPLAY_OPEN_NO_HEADER = -2 };

/* Open the log and read up to its first row. Messages go to stderr. */
enum replay_open_status replay_source_open(struct replay_source *rs, const char *path);
void replay_source_close(struct replay_source *rs);

/* 1 while rows remain. */
int replay_source_pending(const struct replay_source *rs);
/* Device time (us) at which the next row is due; only while pending. */
uint64_t replay_source_due_us(const struct replay_source *rs);
/* hal.sensor_read: the next row once now_us has reached it (1), else 0. */
int replay_source_take(struct replay_source *rs, uint64_t now_us, struct hal_sample *out);

#endif
