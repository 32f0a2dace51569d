/*
 * semihost.c — the semihosting operations used by the QEMU image.
 */
#include "semihost.h"

#include <string.h>

enum {
    SYS_OPEN = 0x01,
    SYS_CLOSE = 0x02,
    SYS_WRITE0 = 0x04,
    SYS_WRITE = 0x05,
    SYS_READ = 0x06,
    SYS_SEEK = 0x0A,
    SYS_FLEN = 0x0C,
    SYS_ERRNO = 0x13,
    SYS_GET_CMDLINE = 0x15,
    SYS_EXIT = 0x18,
    SYS_EXIT_EXTENDED = 0x20,
};

/* angel_SWIreason_ReportException reasons. */
#define ADP_STOPPED_RUN_TIME_ERROR_UNKNOWN 0x20023u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

/* r0 = operation, r1 = argument (usually a parameter block); result in r0. The "memory"
 * clobber: the host reads and writes the blocks and buffers r1 points to. */
static int32_t semihost_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return (int32_t)r0;
}

int semihost_open(const char *path, enum semihost_open_mode mode)
{
    uint32_t block[3] = {(uint32_t)(uintptr_t)path, (uint32_t)mode, (uint32_t)strlen(path)};
    int32_t h = semihost_call(SYS_OPEN, block);
    return h < 0 ? -1 : (int)h;
}

int semihost_close(int handle)
{
    uint32_t block[1] = {(uint32_t)handle};
    return semihost_call(SYS_CLOSE, block) == 0 ? 0 : -1;
}

size_t semihost_write(int handle, const void *buf, size_t len)
{
    uint32_t block[3] = {(uint32_t)handle, (uint32_t)(uintptr_t)buf, (uint32_t)len};
    return (size_t)(uint32_t)semihost_call(SYS_WRITE, block);
}

long semihost_read(int handle, void *buf, size_t len)
{
    uint32_t block[3] = {(uint32_t)handle, (uint32_t)(uintptr_t)buf, (uint32_t)len};
    int32_t not_read = semihost_call(SYS_READ, block);
    if (not_read < 0 || (uint32_t)not_read > len) {
        return -1;
    }
    return (long)(len - (uint32_t)not_read);
}

int semihost_seek(int handle, uint32_t pos)
{
    uint32_t block[2] = {(uint32_t)handle, pos};
    return semihost_call(SYS_SEEK, block) == 0 ? 0 : -1;
}

long semihost_flen(int handle)
{
    uint32_t block[1] = {(uint32_t)handle};
    int32_t n = semihost_call(SYS_FLEN, block);
    return n < 0 ? -1 : (long)n;
}

int semihost_errno(void)
{
    return (int)semihost_call(SYS_ERRNO, NULL);
}

long semihost_get_cmdline(char *buf, size_t cap)
{
    uint32_t block[2] = {(uint32_t)(uintptr_t)buf, (uint32_t)cap};
    if (cap == 0u || semihost_call(SYS_GET_CMDLINE, block) != 0 || block[1] >= cap) {
        return -1;
    }
    buf[block[1]] = '\0';
    return (long)block[1];
}

void semihost_write0(const char *s)
{
    (void)semihost_call(SYS_WRITE0, s);
}

unsigned semihost_features(void)
{
    static int cached = -1;
    if (cached >= 0) {
        return (unsigned)cached;
    }
    cached = 0;
    int h = semihost_open(":semihosting-features", SEMIHOST_MODE_RB);
    if (h >= 0) {
        uint8_t magic[5];
        if (semihost_read(h, magic, sizeof magic) == (long)sizeof magic && magic[0] == 'S' &&
            magic[1] == 'H' && magic[2] == 'F' && magic[3] == 'B') {
            cached = magic[4];
        }
        (void)semihost_close(h);
    }
    return (unsigned)cached;
}

void semihost_exit(int status)
{
    if ((semihost_features() & SEMIHOST_EXT_EXIT_EXTENDED) != 0u) {
        uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
        (void)semihost_call(SYS_EXIT_EXTENDED, block);
    }
    /* AArch32 SYS_EXIT takes the reason itself in r1, not a block. */
    (void)semihost_call(SYS_EXIT, (const void *)(uintptr_t)(status == 0
                                                                ? ADP_STOPPED_APPLICATION_EXIT
                                                                : ADP_STOPPED_RUN_TIME_ERROR_UNKNOWN));
    for (;;) {
    }
}
