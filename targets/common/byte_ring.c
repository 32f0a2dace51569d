/*
 * byte_ring.c — SPSC byte queue; see byte_ring.h for the ownership rules.
 */
#include "byte_ring.h"

/* The data byte must be in memory before the index that publishes it (and read before the
 * index that frees its slot). A single Cortex-M core observes its own stores in order, so
 * keeping the compiler from reordering is enough. */
#define RING_PUBLISH_BARRIER() __asm__ volatile("" ::: "memory")

int byte_ring_init(struct byte_ring *r, uint8_t *storage, uint32_t capacity)
{
    if (r == NULL || storage == NULL || capacity < 2u || capacity > 0x80000000u ||
        (capacity & (capacity - 1u)) != 0u) {
        return -22;
    }
    r->buf = storage;
    r->mask = capacity - 1u;
    r->head = 0u;
    r->tail = 0u;
    return 0;
}

size_t byte_ring_count(const struct byte_ring *r)
{
    return (size_t)(r->head - r->tail);
}

int byte_ring_push(struct byte_ring *r, uint8_t byte)
{
    uint32_t head = r->head;
    if (head - r->tail > r->mask) {
        return 0;
    }
    r->buf[head & r->mask] = byte;
    RING_PUBLISH_BARRIER();
    r->head = head + 1u;
    return 1;
}

int byte_ring_pop(struct byte_ring *r, uint8_t *byte)
{
    uint32_t tail = r->tail;
    if (r->head == tail) {
        return 0;
    }
    *byte = r->buf[tail & r->mask];
    RING_PUBLISH_BARRIER();
    r->tail = tail + 1u;
    return 1;
}

size_t byte_ring_write(struct byte_ring *r, const uint8_t *data, size_t len)
{
    uint32_t head = r->head;
    size_t room = (size_t)(r->mask + 1u) - (size_t)(head - r->tail);
    size_t n = len < room ? len : room;
    for (size_t i = 0; i < n; i++) {
        r->buf[(head + (uint32_t)i) & r->mask] = data[i];
    }
    RING_PUBLISH_BARRIER();
    r->head = head + (uint32_t)n;
    return n;
}

size_t byte_ring_read(struct byte_ring *r, uint8_t *out, size_t cap)
{
    uint32_t tail = r->tail;
    size_t avail = (size_t)(r->head - tail);
    size_t n = cap < avail ? cap : avail;
    for (size_t i = 0; i < n; i++) {
        out[i] = r->buf[(tail + (uint32_t)i) & r->mask];
    }
    RING_PUBLISH_BARRIER();
    r->tail = tail + (uint32_t)n;
    return n;
}
