/* placeholder until compass-linux exists */
#include "vm_check.h"
void vm_compass(const struct vm_env *env)
{
    (void)env;
    vm_report(0, "compass-linux", "checks not written yet");
}
