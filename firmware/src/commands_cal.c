/* CAL commands (ICD §5): on-site calibration sessions. */
#include "firmware/command_args.h"
#include "firmware/reply.h"

void commands_cal(struct app *app, struct args *a)
{
    (void)a;
    reply_error(app, ERR_STATE, "CAL_ENGINE_NOT_IN_THIS_BUILD");
}
