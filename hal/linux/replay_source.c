#include "replay_source.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

/* compass-sim reads lines into 1 KiB; a longer one is skipped there, so here too. */
#define REPLAY_LINE_MAX 1023

static void advance(struct replay_source *rs, int *bad_header)
{
    rs->have_row = 0;
    for (;;) {
        ssize_t n = getline(&rs->line, &rs->line_cap, rs->f);
        if (n < 0) {
            return;
        }
        rs->line_no++;
        if (n > 0 && rs->line[n - 1] == '\n') {
            rs->line[--n] = '\0';
        }
        if (n > REPLAY_LINE_MAX) {
            fprintf(stderr, "compass-linux: log:%ld: line too long; skipped\n", rs->line_no);
            continue;
        }
        const char *why = "";
        switch (log_parser_line(&rs->parser, rs->line, (size_t)n, &rs->row, &why)) {
        case LOG_SKIP:
        case LOG_HEADER:
            break;
        case LOG_ROW:
            rs->have_row = 1;
            return;
        case LOG_BAD_ROW:
            rs->bad_rows++;
            fprintf(stderr, "compass-linux: log:%ld: %s\n", rs->line_no, why);
            break;
        case LOG_BAD_HEADER:
            fprintf(stderr, "compass-linux: log:%ld: %s\n", rs->line_no, why);
            *bad_header = 1;
            return;
        }
    }
}

enum replay_open_status replay_source_open(struct replay_source *rs, const char *path)
{
    memset(rs, 0, sizeof *rs);
    rs->path = path;
    rs->f = fopen(path, "rb");
    if (!rs->f) {
        fprintf(stderr, "compass-linux: cannot open replay log '%s': %s\n", path, strerror(errno));
        return REPLAY_OPEN_CANNOT;
    }
    log_parser_init(&rs->parser);
    int bad_header = 0;
    advance(rs, &bad_header);
    if (bad_header || !rs->parser.header_done) {
        fprintf(stderr, "compass-linux: log '%s': no valid header (need t_s,mag_x_uT,mag_y_uT,"
                "mag_z_uT,acc_x_g,acc_y_g,acc_z_g[,temp_C])\n", path);
        replay_source_close(rs);
        return REPLAY_OPEN_NO_HEADER;
    }
    /* Power-on one second before the first sample, as compass-sim does. */
    rs->origin_s = (rs->have_row ? rs->row.t_s : 0.0) - 1.0;
    return REPLAY_OPEN_OK;
}

void replay_source_close(struct replay_source *rs)
{
    if (rs->f) {
        fclose(rs->f);
        rs->f = NULL;
    }
    free(rs->line);
    rs->line = NULL;
    rs->have_row = 0;
}

int replay_source_pending(const struct replay_source *rs)
{
    return rs->have_row;
}

uint64_t replay_source_due_us(const struct replay_source *rs)
{
    double us = (rs->row.t_s - rs->origin_s) * 1e6;
    return us <= 0.0 ? 0u : (uint64_t)llround(us);
}

int replay_source_take(struct replay_source *rs, uint64_t now_us, struct hal_sample *out)
{
    if (!rs->have_row || replay_source_due_us(rs) > now_us) {
        return 0;
    }
    const struct log_row *row = &rs->row;
    out->t_us = replay_source_due_us(rs);
    for (int i = 0; i < 3; i++) {
        out->mag_ut[i] = (float)row->v[COL_MX + i];
        out->acc_g[i] = (float)row->v[COL_AX + i];
    }
    out->temp_c = row->has_temp ? (float)row->v[COL_TEMP] : 0.0f;
    out->flags = HAL_SAMPLE_MAG_OK | HAL_SAMPLE_ACC_OK | (row->has_temp ? HAL_SAMPLE_TEMP_OK : 0u);
    int bad_header = 0;
    advance(rs, &bad_header);
    if (bad_header) {
        rs->have_row = 0; /* a second header cannot happen: the parser only reports it first */
    }
    return 1;
}
