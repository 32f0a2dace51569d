/*
 * byte_ring.h — single-producer / single-consumer byte queue between an interrupt handler
 * and the main loop (UART RX: ISR produces, main consumes; UART TX: the reverse).
 *
 * Lock-free on a single core: only the producer writes `head`, only the consumer writes
 * `tail`; both are free-running counters (capacity is a power of two, so head - tail is the
 * fill level even across wrap). Storage is caller-provided (static): no heap.
 */
#ifndef TARGETS_BYTE_RING_H
#define TARGETS_BYTE_RING_H

#include <stddef.h>
#include <stdint.h>

struct byte_ring {
    uint8_t *buf;
    uint32_t mask;          /* capacity - 1 */
    volatile uint32_t head; /* total bytes ever pushed (producer-owned) */
    volatile uint32_t tail; /* total bytes ever popped (consumer-owned) */
};

/* Sets up an empty ring over storage[capacity]. capacity must be a power of two in
 * 2..2^31. Returns 0, or -22 (HAL_EINVAL) for a bad capacity / NULL storage. O(1). */
int byte_ring_init(struct byte_ring *r, uint8_t *storage, uint32_t capacity);

/* Producer side: appends up to len bytes, returns how many fit (0 when full). O(len). */
size_t byte_ring_write(struct byte_ring *r, const uint8_t *data, size_t len);

/* Producer side, one byte: returns 1 when queued, 0 when the ring is full. O(1). */
int byte_ring_push(struct byte_ring *r, uint8_t byte);

/* Consumer side: removes up to cap bytes into out, returns how many. O(cap). */
size_t byte_ring_read(struct byte_ring *r, uint8_t *out, size_t cap);

/* Consumer side, one byte: returns 1 with *byte set, 0 when empty. O(1). */
int byte_ring_pop(struct byte_ring *r, uint8_t *byte);

/* Bytes queued now (a snapshot; either side may call it). O(1). */
size_t byte_ring_count(const struct byte_ring *r);

#endif /* TARGETS_BYTE_RING_H */
