/*
 * spidev_bus.h — a sensor chip on a Linux spidev device (/dev/spidevB.C: the kernel drives
 * the chip select): mode 0, 8 bits, 8 MHz as on the STM32 board, one SPI_IOC_MESSAGE per
 * register transaction, under the chip's command-byte framing (hal/drivers/spi_regs.c).
 */
#ifndef SPIDEV_BUS_H
#define SPIDEV_BUS_H

#include <stddef.h>
#include <stdint.h>

#include "sensor_bus.h"
#include "spi_regs.h"

#define SPIDEV_SPEED_HZ 8000000u

struct spidev_port {
    int fd;
    uint32_t speed_hz;
    struct spi_reg_port regs;
    uint32_t transfers, errors;
};

/* Open and configure dev; framing as the chip needs (SPI_FRAME_RW_MSB for the MMC5983MA,
 * SPI_FRAME_ADDR_RW_LSB for the ADXL355). Returns 0, or -1 with a message. */
int spidev_port_open(struct spidev_port *p, const char *dev, enum spi_reg_framing framing, char *err,
                     size_t cap);
void spidev_port_close(struct spidev_port *p);
/* bus over p (p must outlive bus). */
void spidev_bus_init(struct sensor_bus *bus, struct spidev_port *p);

#endif
