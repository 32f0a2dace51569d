/*
 * i2c_bus.h — a struct sensor_bus over Linux i2c-dev, one chip (address) per port.
 *
 * Register reads are "write the register address, repeated start, read n bytes"; both chips
 * auto-increment the address on a multi-byte read (MMC5983MA, ADXL355 datasheets), so a burst
 * is one transaction and its bytes come from the same conversion. The port uses I2C_RDWR
 * when the adapter reports I2C_FUNC_I2C. Adapters that only speak SMBus (the kernel's
 * i2c-stub, many SMBus host controllers) get the same transaction as an SMBus "I2C block
 * read" (I2C_SMBUS ioctl, at most 32 bytes a transfer) and register writes as SMBus
 * write-byte-data. The drivers see only read_regs/write_reg either way.
 *
 * The kernel is reached through an ioctl function pointer so tests can put a fake adapter
 * behind it.
 */
#ifndef I2C_BUS_H
#define I2C_BUS_H

#include <stddef.h>
#include <stdint.h>

#include "sensor_bus.h"

/* 7-bit addresses: MMC5983MA 0110000b; ADXL355 0x1D with ASEL low, 0x53 with ASEL high. */
#define I2C_ADDR_MMC5983MA 0x30u
#define I2C_ADDR_ADXL355 0x1Du
#define I2C_ADDR_ADXL355_ALT 0x53u

enum i2c_mode {
    I2C_MODE_RDWR = 1,  /* plain I2C messages (I2C_RDWR) */
    I2C_MODE_SMBUS = 2, /* SMBus I2C-block read + write-byte-data (I2C_SMBUS) */
};

typedef int (*i2c_ioctl_fn)(void *ctx, int fd, unsigned long request, void *arg);

struct i2c_port {
    int fd;
    uint16_t addr;
    enum i2c_mode mode;
    unsigned long funcs;      /* the adapter's I2C_FUNCS mask */
    i2c_ioctl_fn ioctl_fn;
    void *ioctl_ctx;
    /* The drivers' boot waits: linux_delay_us, or a test's clock (called with ioctl_ctx). */
    void (*delay_fn)(void *ctx, uint32_t us);
    uint32_t transfers, errors;
};

/* The transfer mode for an adapter's functionality mask; 0 when it can do neither. */
enum i2c_mode i2c_mode_for_funcs(unsigned long funcs);
const char *i2c_mode_name(enum i2c_mode m);

/* Query the adapter (I2C_FUNCS), pick the mode and, for SMBus, bind the address
 * (I2C_SLAVE). Returns 0, or -1 with a message. fd stays the caller's. */
int i2c_port_init(struct i2c_port *p, int fd, uint16_t addr, i2c_ioctl_fn fn, void *ctx, char *err,
                  size_t cap);
/* Open dev (e.g. /dev/i2c-1) for one chip with the kernel's ioctl. Returns 0 or -1. */
int i2c_port_open(struct i2c_port *p, const char *dev, uint16_t addr, char *err, size_t cap);
void i2c_port_close(struct i2c_port *p);

/* bus->handle = p; delay through linux_delay_us. */
void i2c_bus_init(struct sensor_bus *bus, struct i2c_port *p);

#endif
