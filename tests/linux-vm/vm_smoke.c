/*
 * vm_smoke.c — the kernel pieces on their own, before compass-linux uses them: a 29-bit
 * frame sent on vcan0 by one raw socket arrives at another; a gpio-sim line pulled up and
 * down gives a rising and a falling edge event on the GPIO character device (v2 uAPI);
 * bytes written to i2c-stub's registers through i2c-dev read back, one by one and as an
 * I2C block. Proves the harness independently of the program under test.
 */
#include "vm_check.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/gpio.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

int vm_can_open(const char *ifname)
{
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        return -1;
    }
    struct sockaddr_can addr = {.can_family = AF_CAN, .can_ifindex = (int)if_nametoindex(ifname)};
    if (addr.can_ifindex == 0 || bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

static void smoke_can(const struct vm_env *env)
{
    int tx = vm_can_open(env->can_if);
    int rx = vm_can_open(env->can_if);
    if (tx < 0 || rx < 0) {
        vm_report(0, "smoke.can", "raw socket on %s: %s", env->can_if, strerror(errno));
        return;
    }
    /* ISO Request (PGN 59904) for the address claim, to the global address, from 0xfe. */
    struct can_frame out = {.can_id = CAN_EFF_FLAG | (6u << 26) | (0xEAFFu << 8) | 0xFEu, .len = 3,
                            .data = {0x00, 0xEE, 0x00}};
    struct can_frame in = {0};
    ssize_t n = write(tx, &out, sizeof out);
    struct pollfd p = {.fd = rx, .events = POLLIN};
    int ready = n == (ssize_t)sizeof out ? poll(&p, 1, 1000) : -1;
    ssize_t got = ready > 0 ? read(rx, &in, sizeof in) : -1;
    int ok = got == (ssize_t)sizeof in && in.can_id == out.can_id && in.len == out.len &&
             memcmp(in.data, out.data, out.len) == 0;
    vm_report(ok, "smoke.can", "29-bit frame %08X#%02X%02X%02X looped through %s (got id %08X len %u)",
              out.can_id & CAN_EFF_MASK, out.data[0], out.data[1], out.data[2], env->can_if,
              in.can_id & CAN_EFF_MASK, in.len);
    close(tx);
    close(rx);
}

/* Waits for one edge event on the line request; returns its id or -1. */
static int gpio_event(int fd, int timeout_ms, struct gpio_v2_line_event *ev)
{
    struct pollfd p = {.fd = fd, .events = POLLIN};
    if (poll(&p, 1, timeout_ms) <= 0) {
        return -1;
    }
    if (read(fd, ev, sizeof *ev) != (ssize_t)sizeof *ev) {
        return -1;
    }
    return (int)ev->id;
}

static void smoke_gpio(const struct vm_env *env)
{
    int chip = open(env->gpiochip, O_RDWR | O_CLOEXEC);
    if (chip < 0) {
        vm_report(0, "smoke.gpio", "open %s: %s", env->gpiochip, strerror(errno));
        return;
    }
    struct gpiochip_info info = {0};
    int rc = ioctl(chip, GPIO_GET_CHIPINFO_IOCTL, &info);
    vm_report(rc == 0 && info.lines == 2, "smoke.gpio.chip", "%s: label %s, %u lines (want 2)", env->gpiochip,
              info.label, info.lines);

    /* Both lines pulled low first, so the request starts from a known level. */
    vm_sim_pull(env, VM_MAG_DRDY_LINE, 0);
    vm_sim_pull(env, VM_ACC_DRDY_LINE, 0);
    struct gpio_v2_line_request req = {0};
    req.offsets[0] = VM_MAG_DRDY_LINE;
    req.offsets[1] = VM_ACC_DRDY_LINE;
    req.num_lines = 2;
    req.config.flags = GPIO_V2_LINE_FLAG_INPUT | GPIO_V2_LINE_FLAG_EDGE_RISING | GPIO_V2_LINE_FLAG_EDGE_FALLING;
    snprintf(req.consumer, sizeof req.consumer, "vm_check");
    if (ioctl(chip, GPIO_V2_GET_LINE_IOCTL, &req) != 0) {
        vm_report(0, "smoke.gpio.edges", "line request: %s", strerror(errno));
        close(chip);
        return;
    }
    int events_ok = 1;
    char detail[160] = "";
    for (unsigned line = 0; line < 2; line++) {
        struct gpio_v2_line_event up = {0}, down = {0};
        int r1 = vm_sim_pull(env, line, 1) == 0 ? gpio_event(req.fd, 1000, &up) : -1;
        int r2 = vm_sim_pull(env, line, 0) == 0 ? gpio_event(req.fd, 1000, &down) : -1;
        int ok = r1 == GPIO_V2_LINE_EVENT_RISING_EDGE && up.offset == line &&
                 r2 == GPIO_V2_LINE_EVENT_FALLING_EDGE && down.offset == line && down.timestamp_ns > up.timestamp_ns;
        events_ok &= ok;
        size_t used = strlen(detail);
        snprintf(detail + used, sizeof detail - used, "%sline %u rising=%d falling=%d dt=%lluns", line ? "; " : "",
                 line, r1 == GPIO_V2_LINE_EVENT_RISING_EDGE, r2 == GPIO_V2_LINE_EVENT_FALLING_EDGE,
                 (unsigned long long)(down.timestamp_ns - up.timestamp_ns));
    }
    vm_report(events_ok, "smoke.gpio.edges", "%s", detail);
    close(req.fd);
    close(chip);
}

static int smbus(int fd, uint8_t rw, uint8_t cmd, int size, union i2c_smbus_data *data)
{
    struct i2c_smbus_ioctl_data a = {.read_write = rw, .command = cmd, .size = (uint32_t)size, .data = data};
    return ioctl(fd, I2C_SMBUS, &a);
}

static void smoke_i2c(const struct vm_env *env)
{
    int fd = open(env->i2c_dev, O_RDWR | O_CLOEXEC);
    if (fd < 0) {
        vm_report(0, "smoke.i2c", "open %s: %s", env->i2c_dev, strerror(errno));
        return;
    }
    unsigned long funcs = 0;
    ioctl(fd, I2C_FUNCS, &funcs);
    /* i2c-stub is an SMBus adapter: plain I2C transfers (I2C_RDWR) are not offered, which
     * is why compass-linux needs its SMBus fallback here. */
    vm_report((funcs & I2C_FUNC_SMBUS_BYTE_DATA) && (funcs & I2C_FUNC_SMBUS_READ_I2C_BLOCK), "smoke.i2c.funcs",
              "funcs %#lx: byte data %d, I2C block read %d, plain I2C %d", funcs,
              !!(funcs & I2C_FUNC_SMBUS_BYTE_DATA), !!(funcs & I2C_FUNC_SMBUS_READ_I2C_BLOCK),
              !!(funcs & I2C_FUNC_I2C));
    const uint8_t addrs[2] = {VM_MAG_ADDR, VM_ACC_ADDR};
    for (int k = 0; k < 2; k++) {
        int ok = ioctl(fd, I2C_SLAVE, (unsigned long)addrs[k]) == 0;
        /* Eight bytes from register 0x10, each a function of address and register. */
        for (uint8_t r = 0; ok && r < 8; r++) {
            union i2c_smbus_data d = {.byte = (uint8_t)(addrs[k] ^ (0x10u + r) ^ 0xA5u)};
            ok = smbus(fd, I2C_SMBUS_WRITE, (uint8_t)(0x10u + r), I2C_SMBUS_BYTE_DATA, &d) == 0;
        }
        union i2c_smbus_data one = {0};
        ok = ok && smbus(fd, I2C_SMBUS_READ, 0x13, I2C_SMBUS_BYTE_DATA, &one) == 0 &&
             one.byte == (uint8_t)(addrs[k] ^ 0x13u ^ 0xA5u);
        union i2c_smbus_data blk = {0};
        blk.block[0] = 8;
        int bok = ok && smbus(fd, I2C_SMBUS_READ, 0x10, I2C_SMBUS_I2C_BLOCK_DATA, &blk) == 0 && blk.block[0] == 8;
        for (uint8_t r = 0; bok && r < 8; r++) {
            bok = blk.block[1 + r] == (uint8_t)(addrs[k] ^ (0x10u + r) ^ 0xA5u);
        }
        vm_report(ok && bok, "smoke.i2c.regs", "chip %#x: 8 registers written, read back as bytes and as a block",
                  addrs[k]);
    }
    close(fd);
}

void vm_smoke(const struct vm_env *env)
{
    smoke_can(env);
    smoke_gpio(env);
    smoke_i2c(env);
}
