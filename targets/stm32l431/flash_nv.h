/*
 * flash_nv.h — the parameter area in internal flash: the last 16 KiB of the STM32L431's
 * 256 KiB, 8 pages of 2 KiB (pages 120..127, 0x0803C000..0x0803FFFF), reserved by the
 * linker script (linker/stm32l431xc.ld, region PARAM) so the image can never overlap it.
 *
 * Implements the hal.h nv_* semantics over real flash: addresses are byte offsets into the
 * area; erase sets a page to 0xFF; program writes whole 64-bit double-words (the STM32L4
 * programming unit, protected by ECC) and only onto erased ones.
 */
#ifndef STM32L431_FLASH_NV_H
#define STM32L431_FLASH_NV_H

#include <stddef.h>
#include <stdint.h>

#include "hal/hal.h"

#define FLASH_NV_PAGE_BYTES 2048u
#define FLASH_NV_PAGE_COUNT 8u
#define FLASH_NV_PROG_BYTES 8u

/* The geometry above, for struct hal. */
struct hal_nv_geometry flash_nv_geometry(void);

/* Copies len bytes at offset addr into buf. O(len). Errors: HAL_EINVAL outside the area;
 * HAL_EIO when the flash reported an uncorrectable ECC error while reading (a double-word
 * whose programming was cut by power loss) — buf then holds unusable data. */
int flash_nv_read(uint32_t addr, void *buf, size_t len);

/* Programs len bytes from buf at offset addr. addr and len must be multiples of 8.
 * O(len), about 90 us per double-word, the CPU stalls on flash fetches meanwhile.
 * Errors: HAL_EINVAL misaligned / outside the area; HAL_EPROG when any target byte is not
 * erased (nothing is written then); HAL_EIO when the flash controller flags an error or
 * the read-back differs. */
int flash_nv_prog(uint32_t addr, const void *buf, size_t len);

/* Erases page 0..7 of the area. Takes about 22 ms (datasheet t_ERASE), during which the
 * CPU stalls on every flash fetch, interrupt handlers included: UART bytes arriving then
 * can be lost (overrun, counted by usart2). Errors: HAL_EINVAL bad page; HAL_EIO on a
 * controller error. */
int flash_nv_erase(uint32_t page);

#endif /* STM32L431_FLASH_NV_H */
