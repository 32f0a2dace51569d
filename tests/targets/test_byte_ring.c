/*
 * test_byte_ring.c — the SPSC ring between UART interrupt and main loop: capacity rules,
 * FIFO order, partial writes when full, and wrap-around of the free-running counters.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "byte_ring.h"

static void test_capacity_must_be_power_of_two(void **state)
{
    (void)state;
    struct byte_ring r;
    uint8_t buf[8];
    assert_int_equal(byte_ring_init(&r, buf, 0), -22);
    assert_int_equal(byte_ring_init(&r, buf, 1), -22);
    assert_int_equal(byte_ring_init(&r, buf, 6), -22);
    assert_int_equal(byte_ring_init(&r, NULL, 8), -22);
    assert_int_equal(byte_ring_init(&r, buf, 8), 0);
    assert_int_equal(byte_ring_count(&r), 0);
}

static void test_fills_to_capacity_then_refuses(void **state)
{
    (void)state;
    struct byte_ring r;
    uint8_t buf[4];
    assert_int_equal(byte_ring_init(&r, buf, 4), 0);
    for (int i = 0; i < 4; i++) {
        assert_int_equal(byte_ring_push(&r, (uint8_t)(10 + i)), 1);
    }
    assert_int_equal(byte_ring_push(&r, 99), 0);
    assert_int_equal(byte_ring_count(&r), 4);
    uint8_t b = 0;
    for (int i = 0; i < 4; i++) {
        assert_int_equal(byte_ring_pop(&r, &b), 1);
        assert_int_equal(b, 10 + i);
    }
    assert_int_equal(byte_ring_pop(&r, &b), 0);
}

static void test_write_accepts_what_fits(void **state)
{
    (void)state;
    struct byte_ring r;
    uint8_t buf[8];
    assert_int_equal(byte_ring_init(&r, buf, 8), 0);
    const uint8_t msg[] = "0123456789";
    assert_int_equal(byte_ring_write(&r, msg, 5), 5);
    assert_int_equal(byte_ring_write(&r, msg + 5, 5), 3); /* only 3 slots left */
    uint8_t out[16] = {0};
    assert_int_equal(byte_ring_read(&r, out, 3), 3);
    assert_memory_equal(out, "012", 3);
    assert_int_equal(byte_ring_read(&r, out, sizeof out), 5);
    assert_memory_equal(out, "34567", 5);
    assert_int_equal(byte_ring_read(&r, out, sizeof out), 0);
}

/* The counters run freely and wrap at 2^32; the fill level must survive that. */
static void test_counters_wrap_at_2_pow_32(void **state)
{
    (void)state;
    struct byte_ring r;
    uint8_t buf[16];
    assert_int_equal(byte_ring_init(&r, buf, 16), 0);
    r.head = r.tail = 0xFFFFFFF8u;
    uint8_t in[12];
    for (int i = 0; i < 12; i++) {
        in[i] = (uint8_t)(0xA0 + i);
    }
    assert_int_equal(byte_ring_write(&r, in, 12), 12);
    assert_true(r.head < r.tail); /* head wrapped past zero */
    assert_int_equal(byte_ring_count(&r), 12);
    assert_int_equal(byte_ring_write(&r, in, 12), 4);
    uint8_t out[16];
    assert_int_equal(byte_ring_read(&r, out, 16), 16);
    assert_memory_equal(out, in, 12);
    assert_memory_equal(out + 12, in, 4);
    assert_int_equal(byte_ring_count(&r), 0);
}

/* Interleaved producer/consumer traffic, many times around the ring: order preserved. */
static void test_long_interleaved_stream_keeps_order(void **state)
{
    (void)state;
    struct byte_ring r;
    uint8_t buf[32];
    assert_int_equal(byte_ring_init(&r, buf, 32), 0);
    uint32_t next_in = 0, next_out = 0;
    for (int round = 0; round < 1000; round++) {
        uint8_t chunk[13];
        size_t want = (size_t)(round % 13) + 1u;
        for (size_t i = 0; i < want; i++) {
            chunk[i] = (uint8_t)(next_in + i);
        }
        next_in += (uint32_t)byte_ring_write(&r, chunk, want);
        uint8_t out[11];
        size_t got = byte_ring_read(&r, out, (size_t)(round % 11) + 1u);
        for (size_t i = 0; i < got; i++) {
            assert_int_equal(out[i], (uint8_t)(next_out + i));
        }
        next_out += (uint32_t)got;
        assert_int_equal(byte_ring_count(&r), next_in - next_out);
    }
    assert_true(next_out > 1000u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_capacity_must_be_power_of_two),
        cmocka_unit_test(test_fills_to_capacity_then_refuses),
        cmocka_unit_test(test_write_accepts_what_fits),
        cmocka_unit_test(test_counters_wrap_at_2_pow_32),
        cmocka_unit_test(test_long_interleaved_stream_keeps_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
