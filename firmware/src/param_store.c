#include "firmware/param_store.h"

#include <string.h>

#include "firmware/crc32.h"

#define RECORD_MAGIC 0x4C434D50u  /* "PMCL" little-endian */
#define COMMIT_MAGIC 0x5AFEC0DEu

struct record_header {
    uint32_t magic;
    uint16_t kind;
    uint16_t version;
    uint32_t seq;
    uint32_t len;
};

struct record_commit {
    uint32_t crc;
    uint32_t magic;
};

_Static_assert(sizeof(struct record_header) == 16, "header is two flash double-words");
_Static_assert(sizeof(struct record_commit) == 8, "commit is one flash double-word");

static size_t round_up(size_t n, size_t unit) { return (n + unit - 1u) / unit * unit; }

/* The geometry comes from the board: a program unit of 1..32 bytes that divides the page,
 * and the area's two pages inside the flash. Anything else is refused before any
 * arithmetic depends on it. */
static int geometry_ok(const struct hal *hal, enum param_area area)
{
    const struct hal_nv_geometry *g = &hal->nv;
    return g->prog_size >= 1u && g->prog_size <= 32u && g->page_size >= 64u && g->page_size % g->prog_size == 0u &&
           (uint32_t)area + 2u <= g->page_count;
}

/* What one page holds. */
struct page_scan {
    int valid;              /* a complete record with a good CRC */
    int any;                /* not blank */
    struct record_header h;
};

static int page_is_blank(const struct hal *hal, uint32_t base, uint32_t size)
{
    uint8_t chunk[32];
    for (uint32_t off = 0; off < size; off += sizeof chunk) {
        if (hal->nv_read(hal->ctx, base + off, chunk, sizeof chunk) != HAL_OK) {
            return 0;
        }
        for (size_t i = 0; i < sizeof chunk; i++) {
            if (chunk[i] != 0xFFu) {
                return 0;
            }
        }
    }
    return 1;
}

static void scan_page(const struct hal *hal, uint32_t page, uint16_t kind, struct page_scan *s)
{
    const uint32_t psize = hal->nv.page_size, base = page * psize;
    memset(s, 0, sizeof *s);
    s->any = !page_is_blank(hal, base, psize);
    if (!s->any || hal->nv_read(hal->ctx, base, &s->h, sizeof s->h) != HAL_OK) {
        return;
    }
    /* Every field from flash is external input: check before use. */
    size_t body = round_up(s->h.len, hal->nv.prog_size);
    if (s->h.magic != RECORD_MAGIC || s->h.kind != kind ||
        s->h.len > psize || sizeof s->h + body + sizeof(struct record_commit) > psize) {
        return;
    }
    uint32_t crc = crc32_update(0, &s->h, sizeof s->h);
    uint8_t chunk[32];
    for (uint32_t off = 0; off < s->h.len; off += sizeof chunk) {
        uint32_t n = s->h.len - off < sizeof chunk ? s->h.len - off : (uint32_t)sizeof chunk;
        if (hal->nv_read(hal->ctx, base + (uint32_t)sizeof s->h + off, chunk, n) != HAL_OK) {
            return;
        }
        crc = crc32_update(crc, chunk, n);
    }
    struct record_commit c;
    if (hal->nv_read(hal->ctx, base + (uint32_t)(sizeof s->h + body), &c, sizeof c) != HAL_OK) {
        return;
    }
    s->valid = (c.magic == COMMIT_MAGIC && c.crc == crc);
}

/* Sequence numbers compare by serial arithmetic, so a wrap after 2³² saves still works. */
static int seq_newer(uint32_t a, uint32_t b) { return (int32_t)(a - b) > 0; }

/* Index (0/1) of the page with the newest valid record, or -1. */
static int newest_page(const struct page_scan s[2])
{
    if (s[0].valid && s[1].valid) {
        return seq_newer(s[1].h.seq, s[0].h.seq) ? 1 : 0;
    }
    return s[0].valid ? 0 : (s[1].valid ? 1 : -1);
}

enum param_load_status param_store_load(const struct hal *hal, enum param_area area,
                                        uint16_t kind, uint16_t version, void *payload,
                                        size_t len)
{
    if (!geometry_ok(hal, area)) {
        return PARAM_CORRUPT;
    }
    struct page_scan s[2];
    scan_page(hal, (uint32_t)area, kind, &s[0]);
    scan_page(hal, (uint32_t)area + 1u, kind, &s[1]);
    int best = newest_page(s);
    if (best < 0) {
        return (s[0].any || s[1].any) ? PARAM_CORRUPT : PARAM_BLANK;
    }
    if (s[best].h.version != version || s[best].h.len != len) {
        return PARAM_OLD_VERSION;
    }
    uint32_t base = ((uint32_t)area + (uint32_t)best) * hal->nv.page_size;
    if (hal->nv_read(hal->ctx, base + (uint32_t)sizeof(struct record_header), payload, len) != HAL_OK) {
        return PARAM_CORRUPT;
    }
    return PARAM_LOADED;
}

/* Program `len` bytes from src at addr, padding the last double-word with 0xFF. */
static int program_padded(const struct hal *hal, uint32_t addr, const uint8_t *src, size_t len)
{
    const size_t unit = hal->nv.prog_size;
    uint8_t chunk[32];
    size_t step = sizeof chunk / unit * unit;
    for (size_t off = 0; off < len; off += step) {
        size_t n = len - off < step ? len - off : step;
        size_t padded = round_up(n, unit);
        memset(chunk, 0xFF, padded);
        memcpy(chunk, src + off, n);
        int rc = hal->nv_prog(hal->ctx, addr + (uint32_t)off, chunk, padded);
        if (rc != HAL_OK) {
            return rc;
        }
    }
    return HAL_OK;
}

int param_store_save(const struct hal *hal, enum param_area area, uint16_t kind,
                     uint16_t version, const void *payload, size_t len)
{
    if (!geometry_ok(hal, area)) {
        return HAL_EINVAL;
    }
    const uint32_t psize = hal->nv.page_size;
    size_t body = round_up(len, hal->nv.prog_size);
    if (sizeof(struct record_header) + body + sizeof(struct record_commit) > psize) {
        return HAL_ENOSPC;
    }
    struct page_scan s[2];
    scan_page(hal, (uint32_t)area, kind, &s[0]);
    scan_page(hal, (uint32_t)area + 1u, kind, &s[1]);
    int best = newest_page(s);
    int target = (best == 0) ? 1 : 0;
    uint32_t seq = (best < 0) ? 1u : s[best].h.seq + 1u;
    uint32_t page = (uint32_t)area + (uint32_t)target, base = page * psize;

    struct record_header h = {RECORD_MAGIC, kind, version, seq, (uint32_t)len};
    struct record_commit c = {crc32_update(crc32_update(0, &h, sizeof h), payload, len),
                              COMMIT_MAGIC};
    int rc = hal->nv_erase(hal->ctx, page);
    if (rc == HAL_OK) {
        rc = program_padded(hal, base, (const uint8_t *)&h, sizeof h);
    }
    if (rc == HAL_OK) {
        rc = program_padded(hal, base + (uint32_t)sizeof h, payload, len);
    }
    if (rc == HAL_OK) {
        rc = program_padded(hal, base + (uint32_t)(sizeof h + body), (const uint8_t *)&c, sizeof c);
    }
    if (rc != HAL_OK) {
        return rc;
    }
    struct page_scan check;
    scan_page(hal, page, kind, &check);
    return (check.valid && check.h.seq == seq) ? HAL_OK : HAL_EIO;
}

int param_store_erase(const struct hal *hal, enum param_area area)
{
    if (!geometry_ok(hal, area)) {
        return HAL_EINVAL;
    }
    int rc = hal->nv_erase(hal->ctx, (uint32_t)area);
    if (rc == HAL_OK) {
        rc = hal->nv_erase(hal->ctx, (uint32_t)area + 1u);
    }
    return rc;
}

const char *param_load_status_name(enum param_load_status s)
{
    switch (s) {
    case PARAM_LOADED: return "OK";
    case PARAM_BLANK: return "BLANK";
    case PARAM_CORRUPT: return "CORRUPT";
    case PARAM_OLD_VERSION: return "OLD_VERSION";
    }
    return "?";
}
