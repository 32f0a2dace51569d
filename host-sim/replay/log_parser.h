/*
 * log_parser.h — the ICD §2 sensor log: header by column names, rows validated strictly.
 * Pure C, no I/O: the caller feeds lines.
 */
#ifndef LOG_PARSER_H
#define LOG_PARSER_H

#include <stddef.h>

enum log_column { COL_T, COL_MX, COL_MY, COL_MZ, COL_AX, COL_AY, COL_AZ, COL_TEMP, COL_COUNT };

struct log_parser {
    int header_done;
    int col_index[COL_COUNT]; /* field index of each column, -1 when absent */
    int max_needed;           /* highest field index a row must have */
    int have_last_t;
    double last_t;
};

struct log_row {
    double t_s;
    double v[COL_COUNT];  /* v[COL_T] == t_s */
    int has_temp;
    char t_text[32];      /* the t_s field as written (for --stamp) */
};

enum log_line_kind {
    LOG_SKIP = 0,     /* comment or blank */
    LOG_HEADER,       /* the header was accepted */
    LOG_ROW,          /* *row is filled */
    LOG_BAD_ROW,      /* malformed: *why says what; skip it */
    LOG_BAD_HEADER,   /* the first non-comment line is not a usable header */
};

void log_parser_init(struct log_parser *p);
/* Classify one line (no line end; a trailing CR is ignored). O(len). */
enum log_line_kind log_parser_line(struct log_parser *p, const char *line, size_t len,
                                   struct log_row *row, const char **why);

#endif
