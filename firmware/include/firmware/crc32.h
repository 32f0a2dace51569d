/* crc32.h — CRC-32 (IEEE 802.3, reflected, poly 0xEDB88320), as zlib computes it.
 * Bitwise: no table (saves 1 KiB flash; records are hashed only at boot and on save). */
#ifndef FIRMWARE_CRC32_H
#define FIRMWARE_CRC32_H

#include <stddef.h>
#include <stdint.h>

/* Continue a CRC: start with crc = 0; crc32_update(crc32_update(0, a), b) == crc of a||b. */
uint32_t crc32_update(uint32_t crc, const void *data, size_t len);

#endif
