#include "firmware/text.h"

#include <math.h>
#include <string.h>

void text_init(struct text_buf *t, char *buf, size_t cap)
{
    t->buf = buf;
    t->cap = cap;
    t->len = 0;
    t->overflow = (cap == 0);
    if (cap > 0) {
        buf[0] = '\0';
    }
}

void text_putc(struct text_buf *t, char c)
{
    if (t->len + 1 >= t->cap) {
        t->overflow = 1;
        return;
    }
    t->buf[t->len++] = c;
    t->buf[t->len] = '\0';
}

void text_puts(struct text_buf *t, const char *s)
{
    while (*s) {
        text_putc(t, *s++);
    }
}

void text_put_uint(struct text_buf *t, uint32_t v)
{
    char digits[10];
    int n = 0;
    do {
        digits[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u);
    while (n > 0) {
        text_putc(t, digits[--n]);
    }
}

void text_put_int(struct text_buf *t, int32_t v)
{
    if (v < 0) {
        text_putc(t, '-');
        /* Negate in unsigned arithmetic: -INT32_MIN does not fit an int32. */
        text_put_uint(t, 0u - (uint32_t)v);
    } else {
        text_put_uint(t, (uint32_t)v);
    }
}

void text_put_fixed(struct text_buf *t, float v, int decimals)
{
    static const uint32_t pow10[] = {1u, 10u, 100u, 1000u, 10000u, 100000u, 1000000u};
    if (decimals < 0) {
        decimals = 0;
    }
    if (decimals > 6) {
        decimals = 6;
    }
    if (!isfinite(v) || fabsf(v) >= 1e9f) {
        t->overflow = 1;
        return;
    }
    /* Split into integer and fraction before scaling so that 1e9 · 1e6 never overflows. */
    float mag = fabsf(v);
    uint32_t ip = (uint32_t)mag;
    float frac = mag - (float)ip;
    uint32_t scale = pow10[decimals];
    uint32_t fp = (uint32_t)(frac * (float)scale + 0.5f);
    if (fp >= scale) {
        fp -= scale;
        ip += 1u;
    }
    if (v < 0.0f && (ip != 0u || fp != 0u)) {
        text_putc(t, '-');
    }
    text_put_uint(t, ip);
    if (decimals > 0) {
        text_putc(t, '.');
        for (int d = decimals - 1; d >= 0; d--) {
            text_putc(t, (char)('0' + (fp / pow10[d]) % 10u));
        }
    }
}

void text_put_hex2(struct text_buf *t, uint8_t v)
{
    static const char hex[] = "0123456789ABCDEF";
    text_putc(t, hex[v >> 4]);
    text_putc(t, hex[v & 0x0Fu]);
}

static int is_digit(char c) { return c >= '0' && c <= '9'; }

int text_scan_decimal(const char *s, size_t len, struct text_decimal *d)
{
    size_t i = 0;
    int neg = 0;
    if (i < len && (s[i] == '+' || s[i] == '-')) {
        neg = (s[i] == '-');
        i++;
    }
    uint64_t mant = 0;
    int exp10 = 0, digits = 0;
    while (i < len && is_digit(s[i])) {
        if (mant < 100000000000000000ull) {
            mant = mant * 10u + (uint64_t)(s[i] - '0');
        } else {
            exp10++;
        }
        digits++;
        i++;
    }
    if (i < len && s[i] == '.') {
        i++;
        while (i < len && is_digit(s[i])) {
            if (mant < 100000000000000000ull) {
                mant = mant * 10u + (uint64_t)(s[i] - '0');
                exp10--;
            }
            digits++;
            i++;
        }
    }
    if (digits == 0) {
        return 0;
    }
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        i++;
        int eneg = 0, e = 0, edigits = 0;
        if (i < len && (s[i] == '+' || s[i] == '-')) {
            eneg = (s[i] == '-');
            i++;
        }
        while (i < len && is_digit(s[i]) && edigits < 3) {
            e = e * 10 + (s[i] - '0');
            edigits++;
            i++;
        }
        if (edigits == 0 || edigits > 2) {
            return 0;
        }
        exp10 += eneg ? -e : e;
    }
    if (i != len) {
        return 0;
    }
    d->mant = mant;
    d->exp10 = exp10;
    d->neg = neg;
    return 1;
}

/* Powers of ten that are exact in float (10^10 = 2^10 · 5^10, and 5^10 < 2^24). */
static const float exact_pow10f[11] = {1e0f, 1e1f, 1e2f, 1e3f, 1e4f, 1e5f, 1e6f, 1e7f, 1e8f, 1e9f, 1e10f};

int text_parse_float(const char *s, size_t len, float *out)
{
    struct text_decimal d;
    if (!text_scan_decimal(s, len, &d)) {
        return 0;
    }
    /* Float arithmetic only (no soft double on the device): with up to 7 significant
     * digits and |exponent| ≤ 10 the one rounding of the exact product or quotient makes
     * the result correctly rounded; longer inputs stay within 2 ulp. */
    float v = (float)d.mant;
    int e = d.exp10;
    for (; e > 10; e -= 10) {
        v *= 1e10f;
        if (!isfinite(v)) {
            return 0;   /* out of range (and e is still above the table's 10) */
        }
    }
    for (; e < -10; e += 10) {
        v /= 1e10f;
    }
    v = (e < 0) ? v / exact_pow10f[-e] : v * exact_pow10f[e];
    if (!isfinite(v)) {
        return 0;
    }
    *out = d.neg ? -v : v;
    return 1;
}

int text_parse_int(const char *s, size_t len, int32_t *out)
{
    size_t i = 0;
    int neg = 0;
    if (i < len && (s[i] == '+' || s[i] == '-')) {
        neg = (s[i] == '-');
        i++;
    }
    if (i == len || len - i > 10) {
        return 0;
    }
    int64_t v = 0;
    for (; i < len; i++) {
        if (!is_digit(s[i])) {
            return 0;
        }
        v = v * 10 + (s[i] - '0');
    }
    if (neg) {
        v = -v;
    }
    if (v < INT32_MIN || v > INT32_MAX) {
        return 0;
    }
    *out = (int32_t)v;
    return 1;
}
