/* SET,DECL,AUTO (ICD §5): declination from WMM2025 on the device. */
#include "firmware/command_args.h"
#include "firmware/reply.h"

void commands_set_decl_auto(struct app *app, struct args *a)
{
    (void)a;
    reply_error(app, ERR_STATE, "WMM_NOT_IN_THIS_BUILD");
}
