/*
 * Fuzz target "records": what the device finds in its parameter flash at boot.
 *   data[0] % 4 == 0: the rest is a raw flash image (from address 0; the rest erased) —
 *                     headers, lengths, CRCs, page states as arbitrary as they come;
 *   otherwise:        a real record of one kind (1 factory, 2 on-site, 3 configuration),
 *                     data[1] picks a realistic base, the rest are (offset, byte) pairs
 *                     written over it, then stored with a VALID CRC through the real
 *                     parameter store — the range checks are the only defence.
 * Asserts: boot says OK/BLANK/CORRUPT/OLD_VERSION for every store; a store reported OK
 * holds a record its own validity check accepts; every reply and output sentence is valid
 * and at most 82 characters, and the replies that print stored numbers are not errors.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "firmware/app.h"
#include "fuzz_check.h"

static struct fake_board board;
static struct app app;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void mutate(uint8_t *rec, size_t len, const uint8_t *pairs, size_t n)
{
    for (size_t i = 0; i + 1u < n; i += 2u) {
        rec[pairs[i] % len] = pairs[i + 1u];
    }
}

static void store_mutated(uint8_t kind_sel, uint8_t base, const uint8_t *pairs, size_t n)
{
    union {
        struct factory_record f;
        struct onsite_record o;
        struct config c;
        uint8_t b[1];
    } rec;
    memset(&rec, 0, sizeof rec);
    enum param_area area;
    uint16_t kind, version;
    size_t len;
    if (kind_sel == 1) {
        factory_record_nominal(&rec.f);
        area = PARAM_AREA_FACTORY, kind = FACTORY_RECORD_KIND, version = FACTORY_RECORD_VERSION, len = sizeof rec.f;
    } else if (kind_sel == 2) {
        onsite_record_none(&rec.o);
        if (base & 1u) {
            rec.o.mode = (uint8_t)(1u + (base >> 1) % 4u);
            rec.o.level_only = rec.o.mode <= ONSITE_PLANE_POINTS;
            rec.o.params.c = vec3f(5.0f, -3.0f, 2.0f);
            rec.o.field_ut = 48.0f;
            rec.o.dip_deg = 62.0f;
            rec.o.predicted_error_deg = 0.4f;
            rec.o.points = 18;
        }
        area = PARAM_AREA_ONSITE, kind = ONSITE_RECORD_KIND, version = ONSITE_RECORD_VERSION, len = sizeof rec.o;
    } else {
        config_defaults(&rec.c);
        if (base & 1u) {
            rec.c.decl = (struct decl_config){DECL_AUTO, 6, 1, 0, 2026, 0, 5.1f, 55.7f, 12.6f, 0.0f, 50.7f, 70.5f};
        }
        area = PARAM_AREA_CONFIG, kind = CONFIG_RECORD_KIND, version = CONFIG_RECORD_VERSION, len = sizeof rec.c;
    }
    mutate(rec.b, len, pairs, n);
    if (param_store_save(&board.hal, area, kind, version, &rec, len) != HAL_OK) {
        fuzz_fail("a save to a fresh flash failed (harness)", "", 0);
    }
}

static void ask(const char *line)
{
    fake_board_rx_line(&board, line);
    app_poll(&app);
    if (fuzz_tx_has(&board, "$PMCL,ERR,")) {
        fuzz_fail("a reply printing a stored record is an error", board.tx, board.tx_len);
    }
    fuzz_check_tx(&board);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) {
        return 0;
    }
    fake_board_init(&board);
    if (data[0] % 4u == 0u) {
        size_t n = size - 1u;
        size_t total = (size_t)board.flash.nv.page_size * board.flash.nv.page_count;
        memcpy(board.flash.mem, data + 1, n < total ? n : total);
    } else {
        store_mutated((uint8_t)(data[0] % 4u), size > 1 ? data[1] : 0u, size > 2 ? data + 2 : data, size > 2 ? size - 2u : 0u);
    }
    app_init(&app, &board.hal);
    if (!fuzz_tx_has(&board, "$PMCL,BOOT,")) {
        fuzz_fail("no boot banner", board.tx, board.tx_len);
    }
    fuzz_check_tx(&board);
    if ((app.cfg_status == PARAM_LOADED && !config_valid(&app.cfg)) ||
        (app.onsite_status == PARAM_LOADED && !onsite_record_valid(&app.onsite)) ||
        (app.factory_status == PARAM_LOADED && !factory_record_valid(&app.factory))) {
        fuzz_fail("a record loaded as OK that its own check refuses", "", 0);
    }
    ask("$PMCL,GET,DECL");
    ask("$PMCL,GET,CAL");
    ask("$PMCL,GET,DISTURB");
    ask("$PMCL,GET,FILTER");
    ask("$PMCL,GET,MOUNT");
    ask("$PMCL,GET,OUTPUT");
    ask("$PMCL,INFO");
    uint64_t t_us = 1000000u;
    for (int i = 0; i < 30; i++) {
        struct hal_sample s = fake_sample(t_us, 20.0, -3.0, 40.0, 0.01, -0.02, 1.0);
        t_us += 20000u;
        fake_board_push_sample(&board, &s);
        app_poll(&app);
        fuzz_check_tx(&board);
    }
    return 0;
}
