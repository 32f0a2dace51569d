/*
 * semihost.h — Arm semihosting calls (Arm "Semihosting for AArch32 and AArch64", v2/v3),
 * issued with BKPT 0xAB as M-profile cores do. QEMU (-semihosting-config enable=on,
 * target=native) services them on the host. Each call is O(1) for the guest; the host does
 * the I/O synchronously.
 */
#ifndef MPS2_SEMIHOST_H
#define MPS2_SEMIHOST_H

#include <stddef.h>
#include <stdint.h>

/* SYS_OPEN modes: the ISO C fopen() mode strings, by index. */
enum semihost_open_mode {
    SEMIHOST_MODE_R = 0,
    SEMIHOST_MODE_RB = 1,
    SEMIHOST_MODE_RPLUS_B = 3,
    SEMIHOST_MODE_W = 4,
    SEMIHOST_MODE_WB = 5,
    SEMIHOST_MODE_WPLUS_B = 7,
    SEMIHOST_MODE_A = 8, /* on ":tt": the host's stderr (SH_EXT_STDOUT_STDERR) */
};

/* Opens path (":tt" is the console: mode R = stdin, W = stdout, A = stderr). Returns a
 * non-negative handle, or -1. */
int semihost_open(const char *path, enum semihost_open_mode mode);

/* Returns 0 or -1. */
int semihost_close(int handle);

/* Writes len bytes; returns the number of bytes NOT written (0 = all written). */
size_t semihost_write(int handle, const void *buf, size_t len);

/* Reads up to len bytes; returns how many were read (0 at end of file), or -1. */
long semihost_read(int handle, void *buf, size_t len);

/* Moves to absolute byte position pos; returns 0 or -1. */
int semihost_seek(int handle, uint32_t pos);

/* Length of the file in bytes, or -1. */
long semihost_flen(int handle);

/* The host errno of the last failed call (e.g. 2 = ENOENT on Linux). */
int semihost_errno(void);

/* Copies the command line (arguments joined by single spaces, NUL-terminated) into buf.
 * Returns its length, or -1 when it does not fit in cap or the host has none. */
long semihost_get_cmdline(char *buf, size_t cap);

/* Writes a NUL-terminated string to the debug console. */
void semihost_write0(const char *s);

/* Feature bits from the ":semihosting-features" pseudo-file (spec v2); 0 if absent. */
#define SEMIHOST_EXT_EXIT_EXTENDED 0x01u
#define SEMIHOST_EXT_STDOUT_STDERR 0x02u
unsigned semihost_features(void);

/* Ends the program with this exit status: SYS_EXIT_EXTENDED when the host supports it,
 * else SYS_EXIT (status 0 -> ApplicationExit, anything else -> RunTimeErrorUnknown, which
 * QEMU turns into exit status 1). Never returns. */
__attribute__((noreturn)) void semihost_exit(int status);

#endif /* MPS2_SEMIHOST_H */
