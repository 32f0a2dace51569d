/*
 * vm_chips.h — the board's two sensor chips, emulated in i2c-stub's register files from
 * inside the VM: a thread writes each sample's output registers (one I2C block write, so
 * a reader never sees half a sample), pulses the chip's gpio-sim data-ready line, and
 * watches the control registers the drivers write, answering as the chips do (soft
 * reset, the MMC5983MA's SET/RESET polarity and self-test coil, the ADXL355's reset code,
 * range and self-test force). i2c-stub itself only stores bytes.
 */
#ifndef VM_CHIPS_H
#define VM_CHIPS_H

#include <stdint.h>

#include "vm_check.h"

struct vm_chips_stats {
    uint64_t samples;        /* samples written (mag and acc together) */
    uint64_t edges;          /* data-ready pulses (rising edges) on the two lines */
    uint64_t i2c_xfers;      /* SMBus transactions of the emulation */
    uint64_t mag_resets, acc_resets;   /* soft resets seen */
    uint64_t mag_set, mag_reset;       /* SET / RESET pulses seen */
    uint64_t mag_selftest, acc_selftest; /* self-test enables seen */
    uint64_t errors;         /* failed transactions */
};

/* Fills both register files (power-on state) and starts the thread: one sample every
 * period_us. Returns 0 or -1 (message printed). */
int vm_chips_start(const struct vm_env *env, uint32_t period_us);
void vm_chips_stop(void);

/* What the next samples show, in the compass body frame (X fwd, Y right, Z down): the
 * field the magnetometer sees (uT) and gravity-positive acceleration (g). */
void vm_chips_set(const double mag_body_ut[3], const double acc_body_g[3]);

/* Power-on register contents again (a power cycle of the chips, e.g. before a restart). */
void vm_chips_power_on(void);

struct vm_chips_stats vm_chips_stats(void);

#endif
