/*
 * sim_io_semihost.h — struct sim_io (host-sim/replay/sim_runner.h) over semihosting:
 * the QEMU image reads the log/script/CAN files and writes stdout, stderr, the CAN log and
 * the state file on the host that runs QEMU.
 */
#ifndef MPS2_SIM_IO_SEMIHOST_H
#define MPS2_SIM_IO_SEMIHOST_H

#include <stddef.h>
#include <stdint.h>

#include "line_source.h"
#include "qemu_args.h"
#include "sim_runner.h"

#define SIM_IO_OUT_BUFFER 2048u

struct semihost_out {
    int handle;
    size_t len;
    int failed;
    uint8_t buf[SIM_IO_OUT_BUFFER];
};

struct semihost_in {
    int handle;
    struct line_source lines;
};

struct sim_io_semihost {
    struct semihost_in log;
    struct semihost_in script;
    struct semihost_in can_in;
    struct semihost_out out;     /* ":tt" for write = host stdout */
    struct semihost_out can_out; /* --can-out file */
    int err_handle;              /* ":tt" for append = host stderr, -1 if unsupported */
    const char *state_path;
    int state_handle;            /* kept open "r+b" once loaded or created */
};

/* Opens the console: host stdout (":tt" for write) and, when the host has
 * SH_EXT_STDOUT_STDERR, host stderr (":tt" for append). Returns 0, or 1 without stdout. */
int sim_io_semihost_init(struct sim_io_semihost *s);

/* Opens every file args names (args->log_path must be set) and fills io; callbacks are
 * NULL for absent flags. Reports a failure on stderr and returns the exit status for it:
 * 0 when all is open, 1 when a file cannot be opened (as compass-sim: ICD §3). */
int sim_io_semihost_open(struct sim_io_semihost *s, const struct qemu_args *args,
                         struct sim_io *io);

/* Writes len bytes to the host's stdout (buffered until close). */
void sim_io_semihost_stdout(struct sim_io_semihost *s, const char *buf, size_t len);

/* Writes text as it is to the host's stderr (or the debug console as a fallback). */
void sim_io_semihost_stderr(const struct sim_io_semihost *s, const char *text);

/* Writes a message line to the host's stderr (or the debug console as a fallback). */
void sim_io_semihost_error(struct sim_io_semihost *s, const char *msg);

/* Flushes the buffered outputs and closes everything. Returns 0, or -1 when some output
 * could not be written completely. */
int sim_io_semihost_close(struct sim_io_semihost *s);

#endif /* MPS2_SIM_IO_SEMIHOST_H */
