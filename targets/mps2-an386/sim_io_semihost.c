/*
 * sim_io_semihost.c — struct sim_io over semihosting, mirroring compass-sim's stdio
 * implementation (host-sim/compass_sim_main.c) so the two replays behave the same:
 * same line limits, same state-file rules, same messages (with this program's name).
 */
#include "sim_io_semihost.h"

#include <string.h>

#include "firmware/text.h"
#include "semihost.h"

#define HOST_ENOENT 2 /* Linux errno: QEMU reports the host's value */
#define PROGRAM_NAME "compass-qemu"

/* ---- output ---- */

static void out_flush(struct semihost_out *o)
{
    if (o->handle >= 0 && o->len > 0u) {
        if (semihost_write(o->handle, o->buf, o->len) != 0u) {
            o->failed = 1;
        }
    }
    o->len = 0u;
}

static void out_append(struct semihost_out *o, const void *data, size_t len)
{
    const uint8_t *p = data;
    while (len > 0u) {
        if (o->len == sizeof o->buf) {
            out_flush(o);
        }
        size_t room = sizeof o->buf - o->len;
        size_t n = len < room ? len : room;
        memcpy(o->buf + o->len, p, n);
        o->len += n;
        p += n;
        len -= n;
    }
}

static void out_init(struct semihost_out *o, int handle)
{
    o->handle = handle;
    o->len = 0u;
    o->failed = 0;
}

void sim_io_semihost_stderr(const struct sim_io_semihost *s, const char *text)
{
    if (s->err_handle >= 0) {
        (void)semihost_write(s->err_handle, text, strlen(text));
    } else {
        semihost_write0(text); /* no stderr on this host: the debug console instead */
    }
}

void sim_io_semihost_error(struct sim_io_semihost *s, const char *msg)
{
    /* One write per message when it fits, so it reaches the host's stderr in one piece. */
    char line[512];
    struct text_buf t;
    text_init(&t, line, sizeof line);
    text_puts(&t, PROGRAM_NAME ": ");
    text_puts(&t, msg);
    text_putc(&t, '\n');
    if (t.overflow) {
        sim_io_semihost_stderr(s, PROGRAM_NAME ": ");
        sim_io_semihost_stderr(s, msg);
        sim_io_semihost_stderr(s, "\n");
    } else {
        sim_io_semihost_stderr(s, line);
    }
}

/* ---- input ---- */

static long semihost_source_read(void *src, uint8_t *buf, size_t cap)
{
    return semihost_read(*(const int *)src, buf, cap);
}

static int open_input(struct sim_io_semihost *s, struct semihost_in *in, const char *path,
                      const char *what)
{
    in->handle = semihost_open(path, SEMIHOST_MODE_RB);
    if (in->handle < 0) {
        char msg[200];
        struct text_buf t;
        text_init(&t, msg, sizeof msg);
        text_puts(&t, "cannot open ");
        text_puts(&t, what);
        text_puts(&t, " '");
        text_puts(&t, path);
        text_puts(&t, "' (host errno ");
        text_put_int(&t, semihost_errno());
        text_puts(&t, ")");
        sim_io_semihost_error(s, msg);
        return -1;
    }
    line_source_init(&in->lines, semihost_source_read, &in->handle);
    return 0;
}

/* ---- sim_io callbacks ---- */

static int cb_log_line(void *ctx, char *buf, size_t cap)
{
    return line_source_next(&((struct sim_io_semihost *)ctx)->log.lines, buf, cap);
}

static int cb_script_line(void *ctx, char *buf, size_t cap)
{
    return line_source_next(&((struct sim_io_semihost *)ctx)->script.lines, buf, cap);
}

static int cb_can_in_line(void *ctx, char *buf, size_t cap)
{
    return line_source_next(&((struct sim_io_semihost *)ctx)->can_in.lines, buf, cap);
}

static void cb_out(void *ctx, const char *buf, size_t len)
{
    out_append(&((struct sim_io_semihost *)ctx)->out, buf, len);
}

static void cb_err(void *ctx, const char *msg)
{
    sim_io_semihost_error(ctx, msg);
}

static void cb_can_out(void *ctx, const char *line)
{
    struct semihost_out *o = &((struct sim_io_semihost *)ctx)->can_out;
    out_append(o, line, strlen(line));
    out_append(o, "\n", 1u);
}

/* State file rules as compass-sim: a missing file is created (and the replay then writes
 * it as erased flash); a file of the wrong size is reported, read as far as it goes and
 * rewritten to size; any other failure is -1. */
static int cb_state_load(void *ctx, uint8_t *img, size_t len)
{
    struct sim_io_semihost *s = ctx;
    s->state_handle = semihost_open(s->state_path, SEMIHOST_MODE_RPLUS_B);
    if (s->state_handle < 0) {
        if (semihost_errno() != HOST_ENOENT) {
            return -1;
        }
        s->state_handle = semihost_open(s->state_path, SEMIHOST_MODE_WPLUS_B);
        return s->state_handle >= 0 ? 0 : -1;
    }
    long flen = semihost_flen(s->state_handle);
    if (flen < 0) {
        return -1;
    }
    size_t want = (size_t)flen < len ? (size_t)flen : len;
    if (want > 0u && semihost_read(s->state_handle, img, want) != (long)want) {
        return -1;
    }
    if ((size_t)flen != len) {
        char msg[200];
        struct text_buf t;
        text_init(&t, msg, sizeof msg);
        text_puts(&t, "state: ");
        text_puts(&t, s->state_path);
        text_puts(&t, (size_t)flen > len ? " is larger" : " is smaller");
        text_puts(&t, " than the ");
        text_put_int(&t, (int32_t)len);
        text_puts(&t, "-byte flash image; the rest reads as erased and the file is rewritten "
                      "to size");
        sim_io_semihost_error(s, msg);
        (void)semihost_close(s->state_handle);
        s->state_handle = semihost_open(s->state_path, SEMIHOST_MODE_WPLUS_B);
        if (s->state_handle < 0 || semihost_write(s->state_handle, img, len) != 0u) {
            return -1;
        }
    }
    return 1;
}

static int cb_state_store(void *ctx, uint32_t off, const uint8_t *data, size_t len)
{
    struct sim_io_semihost *s = ctx;
    if (s->state_handle < 0 || semihost_seek(s->state_handle, off) != 0 ||
        semihost_write(s->state_handle, data, len) != 0u) {
        return -1;
    }
    return 0;
}

/* ---- set-up / tear-down ---- */

int sim_io_semihost_init(struct sim_io_semihost *s)
{
    memset(s, 0, sizeof *s);
    s->log.handle = -1;
    s->script.handle = -1;
    s->can_in.handle = -1;
    s->state_handle = -1;
    out_init(&s->can_out, -1);
    s->err_handle = (semihost_features() & SEMIHOST_EXT_STDOUT_STDERR) != 0u
                        ? semihost_open(":tt", SEMIHOST_MODE_A)
                        : -1;
    out_init(&s->out, semihost_open(":tt", SEMIHOST_MODE_W));
    if (s->out.handle < 0) {
        sim_io_semihost_error(s, "cannot open the semihosting console for output");
        return 1;
    }
    return 0;
}

int sim_io_semihost_open(struct sim_io_semihost *s, const struct qemu_args *args,
                         struct sim_io *io)
{
    memset(io, 0, sizeof *io);
    io->ctx = s;
    io->out = cb_out;
    io->err = cb_err;
    io->log_line = cb_log_line;
    if (args->script_path != NULL) {
        if (open_input(s, &s->script, args->script_path, "script") != 0) {
            return 1;
        }
        io->script_line = cb_script_line;
    }
    if (args->state_path != NULL) {
        s->state_path = args->state_path;
        io->state_load = cb_state_load;
        io->state_store = cb_state_store;
    }
    if (args->can_in_path != NULL) {
        if (open_input(s, &s->can_in, args->can_in_path, "CAN input") != 0) {
            return 1;
        }
        io->can_in_line = cb_can_in_line;
    }
    if (args->can_out_path != NULL) {
        out_init(&s->can_out, semihost_open(args->can_out_path, SEMIHOST_MODE_WB));
        if (s->can_out.handle < 0) {
            sim_io_semihost_error(s, "cannot open CAN output file");
            return 1;
        }
        io->can_out = cb_can_out;
    }
    if (open_input(s, &s->log, args->log_path, "log") != 0) {
        return 1;
    }
    return 0;
}

/* Writes len bytes to the host's stdout (buffered, flushed by close). */
void sim_io_semihost_stdout(struct sim_io_semihost *s, const char *buf, size_t len)
{
    out_append(&s->out, buf, len);
}

int sim_io_semihost_close(struct sim_io_semihost *s)
{
    out_flush(&s->out);
    out_flush(&s->can_out);
    int rc = (s->out.failed || s->can_out.failed) ? -1 : 0;
    const int handles[] = {s->log.handle, s->script.handle, s->can_in.handle,
                           s->can_out.handle, s->state_handle};
    for (size_t i = 0; i < sizeof handles / sizeof handles[0]; i++) {
        if (handles[i] >= 0) {
            (void)semihost_close(handles[i]);
        }
    }
    return rc;
}
