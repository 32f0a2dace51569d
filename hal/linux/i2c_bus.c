#include "i2c_bus.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "linux_clock.h"

enum i2c_mode i2c_mode_for_funcs(unsigned long funcs)
{
    if (funcs & I2C_FUNC_I2C) {
        return I2C_MODE_RDWR;
    }
    const unsigned long smbus = I2C_FUNC_SMBUS_READ_I2C_BLOCK | I2C_FUNC_SMBUS_WRITE_BYTE_DATA;
    if ((funcs & smbus) == smbus) {
        return I2C_MODE_SMBUS;
    }
    return (enum i2c_mode)0;
}

const char *i2c_mode_name(enum i2c_mode m)
{
    return m == I2C_MODE_RDWR ? "I2C_RDWR" : m == I2C_MODE_SMBUS ? "SMBus I2C-block" : "none";
}

static void real_delay(void *ctx, uint32_t us)
{
    (void)ctx;
    linux_delay_us(us);
}

static int kernel_ioctl(void *ctx, int fd, unsigned long request, void *arg)
{
    (void)ctx;
    return ioctl(fd, request, arg);
}

int i2c_port_init(struct i2c_port *p, int fd, uint16_t addr, i2c_ioctl_fn fn, void *ctx, char *err,
                  size_t cap)
{
    memset(p, 0, sizeof *p);
    p->fd = fd;
    p->addr = addr;
    p->ioctl_fn = fn;
    p->ioctl_ctx = ctx;
    p->delay_fn = real_delay;
    if (addr > 0x7Fu) {
        snprintf(err, cap, "I2C address 0x%x is not a 7-bit address", (unsigned)addr);
        return -1;
    }
    if (fn(ctx, fd, I2C_FUNCS, &p->funcs) != 0) {
        snprintf(err, cap, "I2C_FUNCS: %s (not an i2c-dev adapter?)", strerror(errno));
        return -1;
    }
    p->mode = i2c_mode_for_funcs(p->funcs);
    if (p->mode == 0) {
        snprintf(err, cap, "adapter does neither I2C nor SMBus I2C-block transfers (funcs 0x%lx)", p->funcs);
        return -1;
    }
    /* SMBus transfers go to the address bound to the descriptor; I2C_RDWR names it in
     * every message. */
    if (p->mode == I2C_MODE_SMBUS && fn(ctx, fd, I2C_SLAVE, (void *)(uintptr_t)addr) != 0) {
        snprintf(err, cap, "I2C_SLAVE 0x%02x: %s%s", (unsigned)addr, strerror(errno),
                 errno == EBUSY ? " (a kernel driver owns the address)" : "");
        return -1;
    }
    return 0;
}

int i2c_port_open(struct i2c_port *p, const char *dev, uint16_t addr, char *err, size_t cap)
{
    int fd = open(dev, O_RDWR | O_CLOEXEC);
    if (fd < 0) {
        snprintf(err, cap, "cannot open I2C bus %s: %s", dev, strerror(errno));
        return -1;
    }
    char why[200];
    if (i2c_port_init(p, fd, addr, kernel_ioctl, NULL, why, sizeof why) != 0) {
        snprintf(err, cap, "I2C bus %s, address 0x%02x: %s", dev, (unsigned)addr, why);
        close(fd);
        p->fd = -1;
        return -1;
    }
    return 0;
}

void i2c_port_close(struct i2c_port *p)
{
    if (p->fd >= 0) {
        close(p->fd);
    }
    p->fd = -1;
}

static int bus_error(struct i2c_port *p)
{
    p->errors++;
    return errno == ETIMEDOUT ? SENSOR_ETIMEDOUT : HAL_EIO;
}

static int smbus(struct i2c_port *p, uint8_t rw, uint8_t command, uint32_t size, union i2c_smbus_data *data)
{
    struct i2c_smbus_ioctl_data args = {.read_write = rw, .command = command, .size = size, .data = data};
    return p->ioctl_fn(p->ioctl_ctx, p->fd, I2C_SMBUS, &args);
}

static int i2c_read_regs(void *handle, uint8_t reg, uint8_t *buf, size_t len)
{
    struct i2c_port *p = handle;
    if (len == 0 || len > SENSOR_BUS_MAX_BURST) {
        return HAL_EINVAL;
    }
    p->transfers++;
    if (p->mode == I2C_MODE_RDWR) {
        struct i2c_msg msgs[2] = {
            {.addr = p->addr, .flags = 0, .len = 1, .buf = &reg},
            {.addr = p->addr, .flags = I2C_M_RD, .len = (uint16_t)len, .buf = buf},
        };
        struct i2c_rdwr_ioctl_data rdwr = {.msgs = msgs, .nmsgs = 2};
        return p->ioctl_fn(p->ioctl_ctx, p->fd, I2C_RDWR, &rdwr) == 2 ? HAL_OK : bus_error(p);
    }
    /* SMBus I2C-block read: the same write-address / repeated-start / read sequence, at
     * most I2C_SMBUS_BLOCK_MAX bytes per transfer (a burst here is at most 16). */
    size_t done = 0;
    while (done < len) {
        size_t n = len - done > I2C_SMBUS_BLOCK_MAX ? I2C_SMBUS_BLOCK_MAX : len - done;
        union i2c_smbus_data data;
        memset(&data, 0, sizeof data);
        data.block[0] = (uint8_t)n;
        if (smbus(p, I2C_SMBUS_READ, (uint8_t)(reg + done), I2C_SMBUS_I2C_BLOCK_DATA, &data) != 0) {
            return bus_error(p);
        }
        if (data.block[0] != n) {
            p->errors++;
            return HAL_EIO; /* short block: the adapter did not deliver what was asked */
        }
        memcpy(buf + done, &data.block[1], n);
        done += n;
    }
    return HAL_OK;
}

static int i2c_write_reg(void *handle, uint8_t reg, uint8_t value)
{
    struct i2c_port *p = handle;
    p->transfers++;
    if (p->mode == I2C_MODE_RDWR) {
        uint8_t bytes[2] = {reg, value};
        struct i2c_msg msg = {.addr = p->addr, .flags = 0, .len = 2, .buf = bytes};
        struct i2c_rdwr_ioctl_data rdwr = {.msgs = &msg, .nmsgs = 1};
        return p->ioctl_fn(p->ioctl_ctx, p->fd, I2C_RDWR, &rdwr) == 1 ? HAL_OK : bus_error(p);
    }
    union i2c_smbus_data data;
    memset(&data, 0, sizeof data);
    data.byte = value;
    return smbus(p, I2C_SMBUS_WRITE, reg, I2C_SMBUS_BYTE_DATA, &data) == 0 ? HAL_OK : bus_error(p);
}

static void i2c_delay_us(void *handle, uint32_t us)
{
    struct i2c_port *p = handle;
    p->delay_fn(p->ioctl_ctx, us);
}

void i2c_bus_init(struct sensor_bus *bus, struct i2c_port *p)
{
    bus->read_regs = i2c_read_regs;
    bus->write_reg = i2c_write_reg;
    bus->delay_us = i2c_delay_us;
    bus->handle = p;
}
