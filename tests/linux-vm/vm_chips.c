/*
 * vm_chips.c — register-level MMC5983MA (0x30) and ADXL355 (0x1d) behind i2c-stub.
 * Register map and scale factors from the datasheets (MEMSIC MMC5983MA rev. A,
 * Analog Devices ADXL354/ADXL355 rev. D); written here on their own, not taken from the
 * drivers under test.
 *
 * The drivers' boot sequence needs the chips to react: the MMC5983MA's null-field offset
 * is measured as the mean of a SET and a RESET conversion, so the output must follow the
 * polarity of the last SET/RESET pulse; its self-test coil adds a field; the ADXL355 must
 * come back in standby after the 0x52 reset code, and show the self-test force on Z.
 * The thread polls those control registers every POLL_US (well inside the drivers'
 * 1 ms SET/RESET wait) at real-time priority.
 */
#include "vm_chips.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

/* MMC5983MA */
#define MAG_XOUT0 0x00u
#define MAG_TOUT 0x07u
#define MAG_STATUS 0x08u
#define MAG_CTRL0 0x09u
#define MAG_CTRL1 0x0Au
#define MAG_CTRL3 0x0Cu
#define MAG_PRODUCT_ID 0x2Fu
#define MAG_ID 0x30u
#define MAG_ST_MEAS_DONE 0x01u
#define MAG_ST_OTP_DONE 0x10u
#define MAG_C0_SET 0x08u
#define MAG_C0_RESET 0x10u
#define MAG_C1_SW_RST 0x80u
#define MAG_C3_ST_ENP 0x02u
#define MAG_C3_ST_ENM 0x04u
#define MAG_NULL 131072.0    /* 18-bit output, zero field at mid-scale */
#define MAG_MAX 262143.0
#define MAG_UT_PER_COUNT (100.0 / 16384.0) /* 16384 counts/G, 1 G = 100 uT */
#define MAG_COIL_UT 40.0     /* self-test coil field used here (the driver accepts 2..500) */

/* ADXL355 */
#define ACC_STATUS 0x04u
#define ACC_TEMP2 0x06u
#define ACC_XDATA3 0x08u
#define ACC_FILTER 0x28u
#define ACC_RANGE 0x2Cu
#define ACC_RESET_CODE 0x52u
#define ACC_ST_FORCE_G 0.5   /* self-test force on Z used here (the driver accepts 0.1..3) */
#define ACC_TEMP_25C 1885u   /* nominal: 1885 LSB at 25 degC */

#define POLL_US 250u

/* A bridge offset in the magnetometer, chip frame: the driver's SET/RESET pair must cancel
 * it (a driver or HAL that got the polarity sequence wrong shows it in the heading). */
static const double k_mag_bridge_offset_ut[3] = {21.0, -14.0, 9.0};

static struct {
    const struct vm_env *env;
    int fd;
    uint32_t period_us;
    pthread_t thread;
    int running;
    volatile int stop;
    pthread_mutex_t lock;
    double mag_body_ut[3], acc_body_g[3]; /* under lock */
    int power_on_pending;                 /* under lock */
    /* thread-only state */
    int polarity;        /* +1 after SET, -1 after RESET */
    uint8_t mag_ctrl3, acc_range, acc_selftest;
    uint8_t last_ctrl0;
    uint64_t k;          /* sample number: dither */
    struct vm_chips_stats st; /* under lock when read */
} g = {.fd = -1, .lock = PTHREAD_MUTEX_INITIALIZER};

static void count(uint64_t *counter)
{
    pthread_mutex_lock(&g.lock);
    (*counter)++;
    pthread_mutex_unlock(&g.lock);
}

static int xfer(uint8_t addr, uint8_t rw, uint8_t cmd, uint32_t size, union i2c_smbus_data *d)
{
    struct i2c_smbus_ioctl_data a = {.read_write = rw, .command = cmd, .size = size, .data = d};
    int ok = ioctl(g.fd, I2C_SLAVE, (unsigned long)addr) == 0 && ioctl(g.fd, I2C_SMBUS, &a) == 0;
    pthread_mutex_lock(&g.lock);
    g.st.i2c_xfers++;
    g.st.errors += !ok;
    pthread_mutex_unlock(&g.lock);
    return ok ? 0 : -1;
}

static int write_byte(uint8_t addr, uint8_t reg, uint8_t v)
{
    union i2c_smbus_data d = {.byte = v};
    return xfer(addr, I2C_SMBUS_WRITE, reg, I2C_SMBUS_BYTE_DATA, &d);
}

static int write_block(uint8_t addr, uint8_t reg, const uint8_t *b, uint8_t n)
{
    union i2c_smbus_data d;
    d.block[0] = n;
    memcpy(&d.block[1], b, n);
    return xfer(addr, I2C_SMBUS_WRITE, reg, I2C_SMBUS_I2C_BLOCK_DATA, &d);
}

static int read_block(uint8_t addr, uint8_t reg, uint8_t *b, uint8_t n)
{
    union i2c_smbus_data d;
    d.block[0] = n;
    if (xfer(addr, I2C_SMBUS_READ, reg, I2C_SMBUS_I2C_BLOCK_DATA, &d) != 0 || d.block[0] != n) {
        return -1;
    }
    memcpy(b, &d.block[1], n);
    return 0;
}

static void power_on_registers(void)
{
    uint8_t zero[24] = {0}; /* an I2C block is at most 32 bytes: 0x00..0x2F in two */
    write_block(VM_MAG_ADDR, 0x00, zero, 24);
    write_block(VM_MAG_ADDR, 24, zero, 24);
    write_byte(VM_MAG_ADDR, MAG_STATUS, MAG_ST_OTP_DONE | MAG_ST_MEAS_DONE);
    write_byte(VM_MAG_ADDR, MAG_TOUT, 125); /* (25 degC + 75) / 0.8 */
    write_byte(VM_MAG_ADDR, MAG_PRODUCT_ID, MAG_ID);
    const uint8_t acc_id[8] = {0xAD, 0x1D, 0xED, 0x01, 0x01 /* DATA_RDY */, 0x00,
                               (uint8_t)(ACC_TEMP_25C >> 8), (uint8_t)ACC_TEMP_25C};
    write_block(VM_ACC_ADDR, 0x00, zero, 24);
    write_block(VM_ACC_ADDR, 24, zero, 24);
    write_block(VM_ACC_ADDR, 0x00, acc_id, sizeof acc_id);
    /* RANGE 0x81 (I2C_HS, +-2 g), POWER_CTL 0x01 (standby), SELF_TEST 0, RESET 0 */
    const uint8_t acc_ctl[4] = {0x81, 0x01, 0x00, 0x00};
    write_block(VM_ACC_ADDR, ACC_RANGE, acc_ctl, sizeof acc_ctl);
    g.polarity = 1;
    g.mag_ctrl3 = 0;
    g.acc_range = 0x81;
    g.acc_selftest = 0;
    g.last_ctrl0 = 0;
}

static uint32_t mag_counts(double ut)
{
    double c = MAG_NULL + floor(ut / MAG_UT_PER_COUNT + 0.5);
    return (uint32_t)(c < 0.0 ? 0.0 : c > MAG_MAX ? MAG_MAX : c);
}

static void write_mag(const double body_ut[3], int dither)
{
    /* Chip frame: X forward, Y left, Z up = (x, -y, -z) of the body frame. */
    const double chip[3] = {body_ut[0], -body_ut[1], -body_ut[2]};
    double coil = (g.mag_ctrl3 & MAG_C3_ST_ENP) ? MAG_COIL_UT : (g.mag_ctrl3 & MAG_C3_ST_ENM) ? -MAG_COIL_UT : 0.0;
    uint32_t c[3];
    for (int i = 0; i < 3; i++) {
        c[i] = mag_counts((double)g.polarity * (chip[i] + coil) + k_mag_bridge_offset_ut[i] +
                          (double)dither * MAG_UT_PER_COUNT);
    }
    uint8_t b[7];
    for (int i = 0; i < 3; i++) {
        b[2 * i] = (uint8_t)(c[i] >> 10);
        b[2 * i + 1] = (uint8_t)(c[i] >> 2);
    }
    b[6] = (uint8_t)(((c[0] & 3u) << 6) | ((c[1] & 3u) << 4) | ((c[2] & 3u) << 2));
    write_block(VM_MAG_ADDR, MAG_XOUT0, b, sizeof b);
}

static void write_acc(const double body_g[3], int dither)
{
    /* The chip reads specific force (a level chip face up: +1 g on its Z), in its frame
     * (x, -y, -z) of the body: force = -gravity-positive reading. */
    const double force_chip[3] = {-body_g[0], body_g[1], body_g[2]};
    unsigned r = g.acc_range & 3u;
    double lsb_per_g = r == 1 ? 256000.0 : r == 2 ? 128000.0 : r == 3 ? 64000.0 : 256000.0;
    uint8_t b[9];
    for (int i = 0; i < 3; i++) {
        double f = force_chip[i];
        if (i == 2 && (g.acc_selftest & 3u) == 3u) {
            f += ACC_ST_FORCE_G;
        }
        double v = floor(f * lsb_per_g + 0.5) + dither;
        v = v > 524287.0 ? 524287.0 : v < -524288.0 ? -524288.0 : v;
        uint32_t u = (uint32_t)(int32_t)v & 0xFFFFFu; /* 20-bit two's complement */
        b[3 * i] = (uint8_t)(u >> 12);
        b[3 * i + 1] = (uint8_t)(u >> 4);
        b[3 * i + 2] = (uint8_t)((u & 0xFu) << 4);
    }
    write_block(VM_ACC_ADDR, ACC_XDATA3, b, sizeof b);
}

/* Reads the control registers the drivers write and answers as the chips would.
 * Returns 1 when the output registers must be rewritten. */
static int react(void)
{
    int changed = 0;
    uint8_t m[4]; /* CTRL0..CTRL3 (write-only on the chip; i2c-stub keeps them) */
    if (read_block(VM_MAG_ADDR, MAG_CTRL0, m, sizeof m) == 0) {
        if (m[1] & MAG_C1_SW_RST) {
            /* Soft reset: registers to power-on (OTP read done), SET polarity. */
            const uint8_t ctl[4] = {0, 0, 0, 0};
            write_block(VM_MAG_ADDR, MAG_CTRL0, ctl, sizeof ctl);
            write_byte(VM_MAG_ADDR, MAG_STATUS, MAG_ST_OTP_DONE | MAG_ST_MEAS_DONE);
            count(&g.st.mag_resets);
            g.polarity = 1;
            g.mag_ctrl3 = 0;
            g.last_ctrl0 = 0;
            return 1;
        }
        if (m[0] != g.last_ctrl0) {
            if ((m[0] & MAG_C0_SET) && g.polarity != 1) {
                g.polarity = 1;
                changed = 1;
            }
            if (m[0] & MAG_C0_SET) {
                count(&g.st.mag_set);
            }
            if (m[0] & MAG_C0_RESET) {
                count(&g.st.mag_reset);
                changed |= g.polarity != -1;
                g.polarity = -1;
            }
            g.last_ctrl0 = m[0];
        }
        /* Meas_M_Done stays set: the driver clears it by writing 1, which i2c-stub stores
         * as the value 1 (still "done"); a new sample is there at every data-ready. */
        if (m[3] != g.mag_ctrl3) {
            if (m[3] & (MAG_C3_ST_ENP | MAG_C3_ST_ENM)) {
                count(&g.st.mag_selftest);
            }
            g.mag_ctrl3 = m[3];
            changed = 1;
        }
    }
    uint8_t a[4]; /* RANGE, POWER_CTL, SELF_TEST, RESET */
    if (read_block(VM_ACC_ADDR, ACC_RANGE, a, sizeof a) == 0) {
        if (a[3] == ACC_RESET_CODE) {
            const uint8_t ctl[4] = {0x81, 0x01, 0x00, 0x00};
            write_block(VM_ACC_ADDR, ACC_RANGE, ctl, sizeof ctl);
            write_byte(VM_ACC_ADDR, ACC_FILTER, 0x00);
            count(&g.st.acc_resets);
            g.acc_range = 0x81;
            g.acc_selftest = 0;
            return 1;
        }
        if (a[0] != g.acc_range || a[2] != g.acc_selftest) {
            if ((a[2] & 3u) == 3u && (g.acc_selftest & 3u) != 3u) {
                count(&g.st.acc_selftest);
            }
            g.acc_range = a[0];
            g.acc_selftest = a[2];
            changed = 1;
        }
    }
    return changed;
}

static uint64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static void *chip_thread(void *arg)
{
    (void)arg;
    struct sched_param sp = {.sched_priority = 50};
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); /* best effort */
    uint64_t next = now_us();
    double mag[3], acc[3];
    while (!g.stop) {
        pthread_mutex_lock(&g.lock);
        int pon = g.power_on_pending;
        g.power_on_pending = 0;
        memcpy(mag, g.mag_body_ut, sizeof mag);
        memcpy(acc, g.acc_body_g, sizeof acc);
        pthread_mutex_unlock(&g.lock);
        if (pon) {
            power_on_registers();
        }
        int dither = (g.k & 1u) ? 1 : -1;
        if (react()) {
            write_mag(mag, dither);
            write_acc(acc, dither);
        }
        uint64_t t = now_us();
        if (t >= next) {
            g.k++;
            dither = (g.k & 1u) ? 1 : -1;
            write_mag(mag, dither);
            write_acc(acc, dither);
            /* Data-ready: a short high pulse on each line (rising edge = new sample). */
            vm_sim_pull(g.env, VM_ACC_DRDY_LINE, 1);
            vm_sim_pull(g.env, VM_MAG_DRDY_LINE, 1);
            vm_sim_pull(g.env, VM_ACC_DRDY_LINE, 0);
            vm_sim_pull(g.env, VM_MAG_DRDY_LINE, 0);
            pthread_mutex_lock(&g.lock);
            g.st.samples++;
            g.st.edges += 2;
            pthread_mutex_unlock(&g.lock);
            next += g.period_us;
            if (next < t) {
                next = t + g.period_us; /* fell behind (TCG): do not burst */
            }
        }
        usleep(POLL_US);
    }
    return NULL;
}

int vm_chips_start(const struct vm_env *env, uint32_t period_us)
{
    g.env = env;
    g.period_us = period_us;
    g.fd = open(env->i2c_dev, O_RDWR | O_CLOEXEC);
    if (g.fd < 0) {
        printf("vm_chips: open %s: %s\n", env->i2c_dev, strerror(errno));
        return -1;
    }
    vm_sim_pull(env, VM_MAG_DRDY_LINE, 0);
    vm_sim_pull(env, VM_ACC_DRDY_LINE, 0);
    power_on_registers();
    g.stop = 0;
    if (pthread_create(&g.thread, NULL, chip_thread, NULL) != 0) {
        printf("vm_chips: no thread\n");
        return -1;
    }
    g.running = 1;
    return 0;
}

void vm_chips_stop(void)
{
    if (g.running) {
        g.stop = 1;
        pthread_join(g.thread, NULL);
        g.running = 0;
    }
    if (g.fd >= 0) {
        close(g.fd);
        g.fd = -1;
    }
}

void vm_chips_set(const double mag_body_ut[3], const double acc_body_g[3])
{
    pthread_mutex_lock(&g.lock);
    memcpy(g.mag_body_ut, mag_body_ut, sizeof g.mag_body_ut);
    memcpy(g.acc_body_g, acc_body_g, sizeof g.acc_body_g);
    pthread_mutex_unlock(&g.lock);
}

void vm_chips_power_on(void)
{
    pthread_mutex_lock(&g.lock);
    g.power_on_pending = 1;
    pthread_mutex_unlock(&g.lock);
}

struct vm_chips_stats vm_chips_stats(void)
{
    pthread_mutex_lock(&g.lock);
    struct vm_chips_stats s = g.st;
    pthread_mutex_unlock(&g.lock);
    return s;
}
