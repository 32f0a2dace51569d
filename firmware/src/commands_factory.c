/* FACTORY commands (ICD §8): the protected factory area behind an unlock code. */
#include <string.h>

#include "firmware/command_args.h"
#include "firmware/reply.h"

static int code_acceptable(const struct args *a, int i)
{
    int k = a->base + i;
    if (k >= a->f->count || a->f->len[k] == 0 || a->f->len[k] >= FACTORY_CODE_MAX) {
        return 0;
    }
    return 1; /* nmea_split already guarantees printable ASCII without ',' and '*' */
}

static int code_matches(const struct app *app, const struct args *a, int i)
{
    int k = a->base + i;
    size_t n = strlen(app->factory.unlock_code);
    return a->f->len[k] == n && memcmp(a->f->field[k], app->factory.unlock_code, n) == 0;
}

static void factory_save(struct app *app, struct args *a)
{
    if (param_store_save(app->hal, PARAM_AREA_FACTORY, FACTORY_RECORD_KIND, FACTORY_RECORD_VERSION,
                         &app->factory, sizeof app->factory) != HAL_OK) {
        reply_error(app, ERR_STORE, "FACTORY_WRITE_FAILED");
        return;
    }
    app->factory_status = PARAM_LOADED;
    ack_echo(app, a);
}

void commands_factory(struct app *app, struct args *a)
{
    if (arg_is(a, 0, "UNLOCK")) {
        if (argc_left(a) != 2 || !code_acceptable(a, 1) || !code_matches(app, a, 1)) {
            reply_error(app, ERR_LOCKED, "WRONG_CODE");
            return;
        }
        app->factory_unlocked = 1;
        struct reply r;
        reply_begin(&r, "ACK");
        reply_field(&r, "FACTORY");
        reply_field(&r, "UNLOCK");
        reply_send(app, &r); /* the code is not echoed */
        return;
    }
    if (!app->factory_unlocked) {
        reply_error(app, ERR_LOCKED, "FACTORY_LOCKED");
        return;
    }
    if (arg_is(a, 0, "LOCK") && argc_left(a) == 1) {
        app->factory_unlocked = 0;
        ack_echo(app, a);
    } else if (arg_is(a, 0, "CODE") && argc_left(a) == 2) {
        if (!code_acceptable(a, 1)) {
            reply_error(app, ERR_BAD_ARG, "CODE_1_TO_15_CHARACTERS");
            return;
        }
        int k = a->base + 1;
        memset(app->factory.unlock_code, 0, sizeof app->factory.unlock_code);
        memcpy(app->factory.unlock_code, a->f->field[k], a->f->len[k]);
        /* The new code must survive a power cycle, or the operator is locked out. */
        factory_save(app, a);
    } else if (arg_is(a, 0, "RESET") && argc_left(a) == 1) {
        factory_params_nominal(&app->factory.params);
        ack_echo(app, a);
    } else if (arg_is(a, 0, "SAVE") && argc_left(a) == 1) {
        factory_save(app, a);
    } else if (arg_is(a, 0, "START") || arg_is(a, 0, "POINT") || arg_is(a, 0, "END")) {
        /* The factory solve is its own issue; until it lands the command says so. */
        reply_error(app, ERR_STATE, "FACTORY_SOLVE_NOT_IN_THIS_BUILD");
    } else {
        reply_error(app, ERR_BAD_ARG, "UNKNOWN_FACTORY_COMMAND");
    }
}
