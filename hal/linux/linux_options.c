#include "linux_options.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "serial_port.h"

static int parse_addr(const char *s, uint16_t *out)
{
    char *end;
    errno = 0;
    unsigned long v = strtoul(s, &end, 0); /* 0x30, 48 or 060 */
    if (*s == '\0' || *end != '\0' || errno != 0 || v < 0x03u || v > 0x77u) {
        return -1; /* 7-bit addresses outside the reserved ones */
    }
    *out = (uint16_t)v;
    return 0;
}

static int parse_double(const char *s, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (*s == '\0' || *end != '\0' || errno != 0 || !isfinite(v) || v < lo || v > hi) {
        return -1;
    }
    *out = v;
    return 0;
}

void linux_options_usage(FILE *f)
{
    fputs("usage: compass-linux [options]\n"
          "The compass firmware core as a Linux program: sensors on I2C or SPI, data-ready on GPIO\n"
          "lines, NMEA 0183 on a serial port, NMEA 2000 on SocketCAN, parameters in a file.\n"
          "  --serial <path>|-    serial port: a tty/pty (raw 8N1), or - for stdin/stdout (default -)\n"
          "  --baud <n>           fix the line at n baud (default: the configuration's, 19200;\n"
          "                       SET,BAUD changes it)\n"
          "  --i2c <dev>          I2C bus of the chips, e.g. /dev/i2c-1\n"
          "  --mag-addr <hex>     MMC5983MA I2C address (default 0x30)\n"
          "  --acc-addr <hex>     ADXL355 I2C address (default 0x1d; 0x53 with ASEL high)\n"
          "  --spi-mag <dev>      MMC5983MA on a spidev device instead, e.g. /dev/spidev0.0\n"
          "  --spi-acc <dev>      ADXL355 on a spidev device instead, e.g. /dev/spidev0.1\n"
          "  --gpiochip <path>    GPIO chip of the data-ready lines, e.g. /dev/gpiochip0\n"
          "  --mag-drdy <line>    MMC5983MA INT line (offset or name)\n"
          "  --acc-drdy <line>    ADXL355 DRDY line (offset or name)\n"
          "  --rate <hz>          poll rate of a chip without a data-ready line (default 100)\n"
          "  --can <ifname>       SocketCAN interface for NMEA 2000, e.g. can0 or vcan0\n"
          "  --params <file>      parameter file (default ./compass-params.bin)\n"
          "  --replay <log>       feed an ICD sensor log instead of the chips\n"
          "  --replay-speed <x>   replay x times faster than real time (default 1)\n"
          "  --help, --version\n"
          "Exit status: 0 clean stop (SIGINT/SIGTERM, end of --replay), 1 a device or file cannot be\n"
          "opened, 2 --replay log without a valid header, 3 parameter file unusable, 64 bad command\n"
          "line, 70 I/O error while running.\n",
          f);
}

/* Options taking a value, and where the value goes. */
struct value_opt {
    const char *name;
    const char **dst;
};

int linux_options_parse(struct linux_options *o, int argc, char **argv, char *err, size_t cap)
{
    memset(o, 0, sizeof *o);
    o->serial = "-";
    o->baud = LINUX_DEFAULT_BAUD;
    o->mag_addr = 0x30;
    o->acc_addr = 0x1D;
    o->params = LINUX_DEFAULT_PARAMS;
    o->rate_hz = LINUX_DEFAULT_RATE_HZ;
    o->replay_speed = 1.0;
    const char *baud = NULL, *mag_addr = NULL, *acc_addr = NULL, *rate = NULL, *speed = NULL;
    const struct value_opt opts[] = {
        {"--serial", &o->serial},     {"--baud", &baud},         {"--i2c", &o->i2c},
        {"--mag-addr", &mag_addr},    {"--acc-addr", &acc_addr}, {"--spi-mag", &o->spi_mag},
        {"--spi-acc", &o->spi_acc},   {"--gpiochip", &o->gpiochip}, {"--mag-drdy", &o->mag_drdy},
        {"--acc-drdy", &o->acc_drdy}, {"--can", &o->can},        {"--params", &o->params},
        {"--replay", &o->replay},     {"--rate", &rate},         {"--replay-speed", &speed},
    };
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            o->help = 1;
            return 0;
        }
        if (strcmp(a, "--version") == 0) {
            o->version = 1;
            return 0;
        }
        size_t k = 0;
        while (k < sizeof opts / sizeof opts[0] && strcmp(a, opts[k].name) != 0) {
            k++;
        }
        if (k == sizeof opts / sizeof opts[0]) {
            snprintf(err, cap, "unknown option '%s'", a);
            return -1;
        }
        if (i + 1 >= argc || argv[i + 1][0] == '\0') {
            snprintf(err, cap, "%s needs a value", a);
            return -1;
        }
        *opts[k].dst = argv[++i];
    }
    if (baud) {
        char *end;
        errno = 0;
        unsigned long b = strtoul(baud, &end, 10);
        if (*end != '\0' || errno != 0 || b > 4000000u || serial_speed_for_baud((uint32_t)b) == 0) {
            snprintf(err, cap, "--baud %s: not a serial speed (1200 ... 921600)", baud);
            return -1;
        }
        o->baud = (uint32_t)b;
        o->baud_given = 1;
    }
    if (mag_addr && parse_addr(mag_addr, &o->mag_addr) != 0) {
        snprintf(err, cap, "--mag-addr %s: not a 7-bit I2C address (0x03 ... 0x77)", mag_addr);
        return -1;
    }
    if (acc_addr && parse_addr(acc_addr, &o->acc_addr) != 0) {
        snprintf(err, cap, "--acc-addr %s: not a 7-bit I2C address (0x03 ... 0x77)", acc_addr);
        return -1;
    }
    if (rate && parse_double(rate, 1.0, 1000.0, &o->rate_hz) != 0) {
        snprintf(err, cap, "--rate %s: needs a rate from 1 to 1000 Hz", rate);
        return -1;
    }
    if (speed && parse_double(speed, 0.01, 1000.0, &o->replay_speed) != 0) {
        snprintf(err, cap, "--replay-speed %s: needs a factor from 0.01 to 1000", speed);
        return -1;
    }
    if (speed && !o->replay) {
        snprintf(err, cap, "--replay-speed needs --replay");
        return -1;
    }
    int chips = o->i2c || o->spi_mag || o->spi_acc || o->gpiochip || o->mag_drdy || o->acc_drdy;
    if (o->replay && chips) {
        snprintf(err, cap, "--replay replaces the chips: no --i2c, --spi-*, --gpiochip or --*-drdy with it");
        return -1;
    }
    if (!o->replay && !(o->i2c || (o->spi_mag && o->spi_acc))) {
        snprintf(err, cap, "no sensors: give --i2c <dev> (and/or --spi-mag/--spi-acc) or --replay <log>");
        return -1;
    }
    if ((o->mag_drdy || o->acc_drdy) && !o->gpiochip) {
        snprintf(err, cap, "--mag-drdy/--acc-drdy need --gpiochip");
        return -1;
    }
    if (o->gpiochip && !o->mag_drdy && !o->acc_drdy) {
        snprintf(err, cap, "--gpiochip needs --mag-drdy and/or --acc-drdy");
        return -1;
    }
    return 0;
}
