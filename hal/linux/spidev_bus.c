#include "spidev_bus.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "linux_clock.h"

static int spidev_xfer(void *ctx, const uint8_t *tx, uint8_t *rx, size_t len)
{
    struct spidev_port *p = ctx;
    struct spi_ioc_transfer t;
    memset(&t, 0, sizeof t);
    t.tx_buf = (uint64_t)(uintptr_t)tx;
    t.rx_buf = (uint64_t)(uintptr_t)rx;
    t.len = (uint32_t)len;
    t.speed_hz = p->speed_hz;
    t.bits_per_word = 8;
    p->transfers++;
    if (ioctl(p->fd, SPI_IOC_MESSAGE(1), &t) != (int)len) {
        p->errors++;
        return errno == ETIMEDOUT ? SENSOR_ETIMEDOUT : HAL_EIO;
    }
    return HAL_OK;
}

static void spidev_delay(void *ctx, uint32_t us)
{
    (void)ctx;
    linux_delay_us(us);
}

int spidev_port_open(struct spidev_port *p, const char *dev, enum spi_reg_framing framing, char *err,
                     size_t cap)
{
    memset(p, 0, sizeof *p);
    p->speed_hz = SPIDEV_SPEED_HZ;
    p->fd = open(dev, O_RDWR | O_CLOEXEC);
    if (p->fd < 0) {
        snprintf(err, cap, "cannot open SPI device %s: %s", dev, strerror(errno));
        return -1;
    }
    uint8_t mode = SPI_MODE_0, bits = 8;
    uint32_t speed = p->speed_hz;
    if (ioctl(p->fd, SPI_IOC_WR_MODE, &mode) != 0 || ioctl(p->fd, SPI_IOC_WR_BITS_PER_WORD, &bits) != 0 ||
        ioctl(p->fd, SPI_IOC_WR_MAX_SPEED_HZ, &speed) != 0) {
        snprintf(err, cap, "cannot set SPI device %s to mode 0, 8 bits, %u Hz: %s", dev, (unsigned)speed,
                 strerror(errno));
        close(p->fd);
        p->fd = -1;
        return -1;
    }
    p->regs.xfer = spidev_xfer;
    p->regs.delay_us = spidev_delay;
    p->regs.ctx = p;
    p->regs.framing = framing;
    return 0;
}

void spidev_port_close(struct spidev_port *p)
{
    if (p->fd >= 0) {
        close(p->fd);
    }
    p->fd = -1;
}

void spidev_bus_init(struct sensor_bus *bus, struct spidev_port *p)
{
    spi_reg_bus_init(bus, &p->regs);
}
