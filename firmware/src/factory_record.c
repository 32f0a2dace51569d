#include "firmware/factory_record.h"

#include <string.h>

void factory_record_nominal(struct factory_record *r)
{
    memset(r, 0, sizeof *r);
    factory_params_nominal(&r->params);
    memcpy(r->unlock_code, FACTORY_DEFAULT_CODE, sizeof FACTORY_DEFAULT_CODE);
}

int factory_record_valid(const struct factory_record *r)
{
    size_t n = 0;
    while (n < FACTORY_CODE_MAX && r->unlock_code[n] != '\0') {
        char c = r->unlock_code[n];
        if (c <= 0x20 || c > 0x7E || c == ',' || c == '*' || c == '$') {
            return 0;
        }
        n++;
    }
    return n > 0 && n < FACTORY_CODE_MAX && factory_params_valid(&r->params);
}
