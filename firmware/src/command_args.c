#include "firmware/command_args.h"

#include "firmware/reply.h"

int argc_left(const struct args *a) { return a->f->count - a->base; }

int arg_is(const struct args *a, int i, const char *w) { return nmea_field_is(a->f, a->base + i, w); }

int arg_float(const struct args *a, int i, float *out)
{
    int k = a->base + i;
    return k < a->f->count && text_parse_float(a->f->field[k], a->f->len[k], out);
}

int arg_int(const struct args *a, int i, int32_t *out)
{
    int k = a->base + i;
    return k < a->f->count && text_parse_int(a->f->field[k], a->f->len[k], out);
}

void ack_echo(struct app *app, const struct args *a)
{
    struct reply r;
    reply_begin(&r, "ACK");
    for (int i = 1; i < a->f->count; i++) {
        reply_field_n(&r, a->f->field[i], a->f->len[i]);
    }
    reply_send(app, &r);
}
