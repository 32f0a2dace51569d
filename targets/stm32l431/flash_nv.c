/*
 * flash_nv.c — program/erase of the parameter pages (RM0394, "Flash program and erase
 * operations"): unlock with the two keys, clear stale error flags, set PG or PER, write /
 * start, wait for BSY to clear, check the error flags, lock again.
 */
#include "flash_nv.h"

#include <string.h>

#include "stm32l431_regs.h"

void NMI_Handler(void);

/* From linker/stm32l431xc.ld: the address of the PARAM region and its size (as an
 * address). The C constants below must agree; flash_nv_geometry() is what the HAL uses. */
extern const uint8_t __param_flash_start[];
extern const uint8_t __param_flash_size[];

/* Uncorrectable ECC errors seen by the NMI handler; nv_read compares before/after. */
static volatile uint32_t s_ecc_double_errors;

void NMI_Handler(void)
{
    uint32_t eccr = FLASH_ECCR;
    if ((eccr & FLASH_ECCR_ECCD) != 0u) {
        /* Write 1 to clear ECCD only; keep ECCIE, leave ECCC for its own handler. */
        FLASH_ECCR = (eccr & FLASH_ECCR_ECCIE) | FLASH_ECCR_ECCD;
        s_ecc_double_errors = s_ecc_double_errors + 1u;
        return;
    }
    /* Any other NMI (clock security system) has no recovery here: park, IWDG resets. */
    for (;;) {
    }
}

static uintptr_t area_base(void)
{
    return (uintptr_t)__param_flash_start;
}

static uint32_t area_bytes(void)
{
    return FLASH_NV_PAGE_BYTES * FLASH_NV_PAGE_COUNT;
}

static int range_ok(uint32_t addr, size_t len)
{
    return addr <= area_bytes() && len <= (size_t)(area_bytes() - addr) &&
           (uintptr_t)__param_flash_size == area_bytes();
}

static void wait_not_busy(void)
{
    while ((FLASH_SR & FLASH_SR_BSY) != 0u) {
    }
}

static int unlock(void)
{
    if ((FLASH_CR & FLASH_CR_LOCK) != 0u) {
        FLASH_KEYR = FLASH_KEY1;
        FLASH_KEYR = FLASH_KEY2;
    }
    return (FLASH_CR & FLASH_CR_LOCK) == 0u ? HAL_OK : HAL_EIO;
}

static void lock(void)
{
    FLASH_CR |= FLASH_CR_LOCK;
}

/* The flash data cache may still hold the old contents of what was just changed. */
static void flush_data_cache(void)
{
    uint32_t acr = FLASH_ACR;
    if ((acr & FLASH_ACR_DCEN) != 0u) {
        FLASH_ACR = acr & ~FLASH_ACR_DCEN;
        FLASH_ACR = (acr & ~FLASH_ACR_DCEN) | FLASH_ACR_DCRST;
        FLASH_ACR = acr & ~FLASH_ACR_DCEN;
        FLASH_ACR = acr;
    }
}

/* Clears flags left by an earlier operation (or set at reset, e.g. OPTVERR), which would
 * otherwise block the next one with PGSERR. Flags are write-1-to-clear. */
static void clear_status(void)
{
    FLASH_SR = FLASH_SR_ERRORS | FLASH_SR_EOP;
}

struct hal_nv_geometry flash_nv_geometry(void)
{
    struct hal_nv_geometry g = {FLASH_NV_PAGE_BYTES, FLASH_NV_PAGE_COUNT, FLASH_NV_PROG_BYTES};
    return g;
}

int flash_nv_read(uint32_t addr, void *buf, size_t len)
{
    if (!range_ok(addr, len) || (buf == NULL && len > 0u)) {
        return HAL_EINVAL;
    }
    uint32_t ecc_before = s_ecc_double_errors;
    memcpy(buf, (const void *)(area_base() + addr), len);
    cm_dsb(); /* the NMI for the last read has been taken before we compare */
    return s_ecc_double_errors == ecc_before ? (int)HAL_OK : (int)HAL_EIO;
}

int flash_nv_prog(uint32_t addr, const void *buf, size_t len)
{
    if (!range_ok(addr, len) || (addr % FLASH_NV_PROG_BYTES) != 0u ||
        (len % FLASH_NV_PROG_BYTES) != 0u || (buf == NULL && len > 0u)) {
        return HAL_EINVAL;
    }
    const uint8_t *target = (const uint8_t *)(area_base() + addr);
    for (size_t i = 0; i < len; i++) {
        if (target[i] != 0xFFu) {
            return HAL_EPROG;
        }
    }
    if (len == 0u) {
        return HAL_OK;
    }

    wait_not_busy();
    if (unlock() != HAL_OK) {
        return HAL_EIO;
    }
    clear_status();
    FLASH_CR |= FLASH_CR_PG;

    int rc = HAL_OK;
    const uint8_t *src = buf;
    for (size_t off = 0; off < len; off += FLASH_NV_PROG_BYTES) {
        uint32_t lo;
        uint32_t hi;
        memcpy(&lo, src + off, 4u); /* buf need not be word-aligned */
        memcpy(&hi, src + off + 4u, 4u);
        volatile uint32_t *dst = (volatile uint32_t *)(area_base() + addr + off);
        /* The two words form one double-word program; keep them back to back. */
        uint32_t primask = cm_irq_save();
        dst[0] = lo;
        cm_isb();
        dst[1] = hi;
        cm_irq_restore(primask);
        wait_not_busy();
        uint32_t sr = FLASH_SR;
        if ((sr & FLASH_SR_ERRORS) != 0u) {
            rc = HAL_EIO;
            break;
        }
        FLASH_SR = FLASH_SR_EOP;
    }
    FLASH_CR &= ~FLASH_CR_PG;
    clear_status();
    lock();
    flush_data_cache();

    if (rc == HAL_OK && memcmp(target, buf, len) != 0) {
        rc = HAL_EIO;
    }
    return rc;
}

int flash_nv_erase(uint32_t page)
{
    if (page >= FLASH_NV_PAGE_COUNT) {
        return HAL_EINVAL;
    }
    uint32_t flash_page =
        (uint32_t)((area_base() - STM32_FLASH_BASE) / STM32_FLASH_PAGE_BYTES) + page;
    if (flash_page >= STM32_FLASH_PAGES) {
        return HAL_EINVAL;
    }

    wait_not_busy();
    if (unlock() != HAL_OK) {
        return HAL_EIO;
    }
    clear_status();
    uint32_t cr = FLASH_CR & ~(FLASH_CR_PG | FLASH_CR_PNB_MASK);
    FLASH_CR = cr | FLASH_CR_PER | (flash_page << FLASH_CR_PNB_SHIFT);
    FLASH_CR |= FLASH_CR_STRT;
    wait_not_busy();
    int rc = (FLASH_SR & FLASH_SR_ERRORS) != 0u ? HAL_EIO : HAL_OK;
    FLASH_CR &= ~(FLASH_CR_PER | FLASH_CR_PNB_MASK);
    clear_status();
    lock();
    flush_data_cache();
    return rc;
}
