/*
 * The i2c-dev bus context: which transfer the adapter's functionality mask selects (I2C_RDWR
 * or the SMBus I2C-block fallback that the kernel's i2c-stub needs), the exact ioctls each
 * mode issues, and the real MMC5983MA and ADXL355 drivers booting and reading a known field
 * through either mode. The "adapter" is a fake ioctl that checks the kernel's rules for each
 * request and delivers the transactions to the host-sim register emulators, so a driver
 * over I2C is judged by the same chip model as over SPI.
 */
#include <errno.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "adxl355.h"
#include "adxl355_emu.h"
#include "i2c_bus.h"
#include "mcl601_sensors.h"
#include "mmc5983ma.h"
#include "mmc5983ma_emu.h"

struct fake_adapter {
    unsigned long funcs;
    long bound_addr;          /* I2C_SLAVE, -1 until set */
    struct mmc5983ma_emu mag;
    struct adxl355_emu acc;
    uint64_t t_us;
    unsigned rdwr_calls, smbus_calls, slave_calls;
    unsigned max_block;       /* largest SMBus block asked for */
    int short_block;          /* deliver one byte less than asked */
};

static void advance(struct fake_adapter *a, uint32_t us)
{
    a->t_us += us;
    mmc5983ma_emu_advance(&a->mag, a->t_us);
    adxl355_emu_advance(&a->acc, a->t_us);
}

/* One register transaction on the chip at addr, in the chip's own SPI framing (the
 * emulators' interface): read n from reg, or write one byte. */
static int chip_xfer(struct fake_adapter *a, unsigned addr, int read, uint8_t reg, uint8_t *data, size_t n)
{
    uint8_t tx[40] = {0}, rx[40] = {0};
    advance(a, 20); /* bus time */
    if (addr == I2C_ADDR_MMC5983MA) {
        tx[0] = (uint8_t)((reg & 0x7Fu) | (read ? 0x80u : 0u));
    } else if (addr == I2C_ADDR_ADXL355) {
        tx[0] = (uint8_t)(((reg & 0x7Fu) << 1) | (read ? 1u : 0u));
    } else {
        errno = ENXIO; /* nobody acknowledges */
        return -1;
    }
    if (!read) {
        tx[1] = data[0];
    }
    int rc = addr == I2C_ADDR_MMC5983MA ? mmc5983ma_emu_xfer(&a->mag, tx, rx, n + 1u)
                                        : adxl355_emu_xfer(&a->acc, tx, rx, n + 1u);
    if (rc != 0) {
        errno = EREMOTEIO;
        return -1;
    }
    if (read) {
        memcpy(data, rx + 1, n);
    }
    return 0;
}

static int fake_ioctl(void *ctx, int fd, unsigned long req, void *arg)
{
    struct fake_adapter *a = ctx;
    assert_int_equal(fd, 42);
    if (req == I2C_FUNCS) {
        *(unsigned long *)arg = a->funcs;
        return 0;
    }
    if (req == I2C_SLAVE) {
        a->slave_calls++;
        a->bound_addr = (long)(uintptr_t)arg;
        return 0;
    }
    if (req == I2C_RDWR) {
        a->rdwr_calls++;
        if (!(a->funcs & I2C_FUNC_I2C)) {
            errno = EOPNOTSUPP; /* what i2c-dev answers for an SMBus-only adapter */
            return -1;
        }
        struct i2c_rdwr_ioctl_data *d = arg;
        if (d->nmsgs == 2) {
            /* register read: write the address, repeated start, read */
            assert_int_equal(d->msgs[0].flags, 0);
            assert_int_equal(d->msgs[0].len, 1);
            assert_int_equal(d->msgs[1].flags, I2C_M_RD);
            assert_int_equal(d->msgs[0].addr, d->msgs[1].addr);
            if (chip_xfer(a, d->msgs[0].addr, 1, d->msgs[0].buf[0], d->msgs[1].buf, d->msgs[1].len) != 0) {
                return -1;
            }
            return 2;
        }
        assert_int_equal(d->nmsgs, 1);
        assert_int_equal(d->msgs[0].flags, 0);
        assert_int_equal(d->msgs[0].len, 2);
        return chip_xfer(a, d->msgs[0].addr, 0, d->msgs[0].buf[0], &d->msgs[0].buf[1], 1) == 0 ? 1 : -1;
    }
    if (req == I2C_SMBUS) {
        a->smbus_calls++;
        struct i2c_smbus_ioctl_data *d = arg;
        assert_true(a->bound_addr >= 0); /* SMBus goes to the bound address */
        if (d->size == I2C_SMBUS_I2C_BLOCK_DATA && d->read_write == I2C_SMBUS_READ) {
            assert_true(a->funcs & I2C_FUNC_SMBUS_READ_I2C_BLOCK);
            unsigned n = d->data->block[0];
            assert_true(n >= 1 && n <= I2C_SMBUS_BLOCK_MAX);
            if (n > a->max_block) {
                a->max_block = n;
            }
            if (chip_xfer(a, (unsigned)a->bound_addr, 1, d->command, &d->data->block[1], n) != 0) {
                return -1;
            }
            if (a->short_block) {
                d->data->block[0] = (uint8_t)(n - 1u);
            }
            return 0;
        }
        if (d->size == I2C_SMBUS_BYTE_DATA && d->read_write == I2C_SMBUS_WRITE) {
            assert_true(a->funcs & I2C_FUNC_SMBUS_WRITE_BYTE_DATA);
            return chip_xfer(a, (unsigned)a->bound_addr, 0, d->command, &d->data->byte, 1);
        }
        fail_msg("unexpected SMBus transfer size %u rw %u", d->size, d->read_write);
    }
    fail_msg("unexpected ioctl 0x%lx", req);
    return -1;
}

static void fake_delay(void *ctx, uint32_t us)
{
    advance(ctx, us);
}

static struct fake_adapter g_a;

static void adapter_reset(unsigned long funcs)
{
    memset(&g_a, 0, sizeof g_a);
    g_a.funcs = funcs;
    g_a.bound_addr = -1;
    mmc5983ma_emu_init(&g_a.mag);
    adxl355_emu_init(&g_a.acc);
    g_a.acc.force_g[2] = 1.0f;
}

/* The functionality masks of real adapters (include/uapi/linux/i2c.h): a full I2C master
 * (I2C | SMBUS_EMUL), and the kernel's i2c-stub (SMBus quick/byte/byte-data/word-data/
 * I2C-block, no plain I2C). */
#define FUNCS_I2C_MASTER (I2C_FUNC_I2C | I2C_FUNC_SMBUS_EMUL)
#define FUNCS_I2C_STUB (I2C_FUNC_SMBUS_QUICK | I2C_FUNC_SMBUS_BYTE | I2C_FUNC_SMBUS_BYTE_DATA | \
                        I2C_FUNC_SMBUS_WORD_DATA | I2C_FUNC_SMBUS_I2C_BLOCK)

static void mode_follows_functionality(void **state)
{
    (void)state;
    assert_int_equal(i2c_mode_for_funcs(FUNCS_I2C_MASTER), I2C_MODE_RDWR);
    assert_int_equal(i2c_mode_for_funcs(I2C_FUNC_I2C), I2C_MODE_RDWR);
    assert_int_equal(i2c_mode_for_funcs(FUNCS_I2C_STUB), I2C_MODE_SMBUS);
    /* Reading blocks but not writing bytes, or neither: unusable. */
    assert_int_equal(i2c_mode_for_funcs(I2C_FUNC_SMBUS_READ_I2C_BLOCK), 0);
    assert_int_equal(i2c_mode_for_funcs(I2C_FUNC_SMBUS_BYTE_DATA), 0);
    assert_int_equal(i2c_mode_for_funcs(0), 0);
}

static void init_binds_address_only_for_smbus(void **state)
{
    (void)state;
    struct i2c_port p;
    char err[200];
    adapter_reset(FUNCS_I2C_MASTER);
    assert_int_equal(i2c_port_init(&p, 42, 0x30, fake_ioctl, &g_a, err, sizeof err), 0);
    assert_int_equal(p.mode, I2C_MODE_RDWR);
    assert_int_equal(g_a.slave_calls, 0);

    adapter_reset(FUNCS_I2C_STUB);
    assert_int_equal(i2c_port_init(&p, 42, 0x1D, fake_ioctl, &g_a, err, sizeof err), 0);
    assert_int_equal(p.mode, I2C_MODE_SMBUS);
    assert_int_equal(g_a.slave_calls, 1);
    assert_int_equal(g_a.bound_addr, 0x1D);

    adapter_reset(I2C_FUNC_SMBUS_BYTE_DATA);
    assert_int_equal(i2c_port_init(&p, 42, 0x1D, fake_ioctl, &g_a, err, sizeof err), -1);
    assert_non_null(strstr(err, "neither I2C nor SMBus"));
    adapter_reset(FUNCS_I2C_MASTER);
    assert_int_equal(i2c_port_init(&p, 42, 0x80, fake_ioctl, &g_a, err, sizeof err), -1);
}

/* Boot both real drivers through one mode and read a known field and attitude. */
static void drivers_over(unsigned long funcs, unsigned *rdwr, unsigned *smbus)
{
    adapter_reset(funcs);
    struct i2c_port pm, pa;
    char err[200];
    assert_int_equal(i2c_port_init(&pm, 42, I2C_ADDR_MMC5983MA, fake_ioctl, &g_a, err, sizeof err), 0);
    assert_int_equal(i2c_port_init(&pa, 42, I2C_ADDR_ADXL355, fake_ioctl, &g_a, err, sizeof err), 0);
    pm.delay_fn = pa.delay_fn = fake_delay;
    struct sensor_bus bm, ba;
    i2c_bus_init(&bm, &pm);
    i2c_bus_init(&ba, &pa);
    /* SMBus binds one address per descriptor: re-bind before each chip's transfers, as two
     * descriptors would in the program (i2c_port_open opens one per chip). */
    const struct mmc5983ma_config mc = {&bm, MCL601_MAG_AXIS_MAP};
    const struct adxl355_config ac = {&ba, MCL601_ACC_AXIS_MAP};
    struct mmc5983ma_data md;
    struct adxl355_data ad;
    g_a.bound_addr = I2C_ADDR_MMC5983MA;
    assert_int_equal(mmc5983ma_init(&mc, &md), HAL_OK);
    assert_int_equal(md.selftest, SENSOR_ST_PASS);
    g_a.bound_addr = I2C_ADDR_ADXL355;
    assert_int_equal(adxl355_init(&ac, &ad), HAL_OK);
    assert_int_equal(ad.selftest, SENSOR_ST_PASS);

    g_a.mag.clocked_by_caller = 1;
    g_a.acc.clocked_by_caller = 1;
    g_a.mag.field_ut[0] = 20.0f;
    g_a.mag.field_ut[1] = 5.0f;
    g_a.mag.field_ut[2] = -40.0f;
    g_a.acc.force_g[0] = 0.5f; /* nose 30 deg down: the chip's +X feels sin(30) g */
    g_a.acc.force_g[2] = 0.8660254f;
    advance(&g_a, 20000);
    mmc5983ma_emu_convert_now(&g_a.mag);
    adxl355_emu_convert_now(&g_a.acc);
    struct mmc5983ma_reading mr;
    struct adxl355_reading ar;
    g_a.bound_addr = I2C_ADDR_MMC5983MA;
    assert_int_equal(mmc5983ma_read(&mc, &md, &mr), 1);
    g_a.bound_addr = I2C_ADDR_ADXL355;
    assert_int_equal(adxl355_read(&ac, &ad, &ar), 1);
    const float lsb = 100.0f / 16384.0f; /* about one count of the 18-bit output (0.0625 mG) */
    assert_float_equal(mr.mag_ut[0], 20.0f, lsb);
    assert_float_equal(mr.mag_ut[1], -5.0f, lsb);
    assert_float_equal(mr.mag_ut[2], 40.0f, lsb);
    assert_float_equal(ar.acc_g[0], -0.5f, 1e-5f);
    assert_float_equal(ar.acc_g[2], 0.8660254f, 1e-5f);
    assert_int_equal(pm.errors + pa.errors, 0);
    *rdwr = g_a.rdwr_calls;
    *smbus = g_a.smbus_calls;
}

static void drivers_work_over_i2c_rdwr(void **state)
{
    (void)state;
    unsigned rdwr, smbus;
    drivers_over(FUNCS_I2C_MASTER, &rdwr, &smbus);
    assert_true(rdwr > 10);
    assert_int_equal(smbus, 0);
}

static void drivers_work_over_smbus_i2c_block(void **state)
{
    (void)state;
    unsigned rdwr, smbus;
    drivers_over(FUNCS_I2C_STUB, &rdwr, &smbus);
    assert_int_equal(rdwr, 0);
    assert_true(smbus > 10);
    assert_true(g_a.max_block >= 6 && g_a.max_block <= SENSOR_BUS_MAX_BURST);
}

static void short_smbus_block_is_an_error(void **state)
{
    (void)state;
    adapter_reset(FUNCS_I2C_STUB);
    struct i2c_port p;
    char err[200];
    assert_int_equal(i2c_port_init(&p, 42, I2C_ADDR_MMC5983MA, fake_ioctl, &g_a, err, sizeof err), 0);
    struct sensor_bus b;
    i2c_bus_init(&b, &p);
    uint8_t buf[7];
    assert_int_equal(b.read_regs(b.handle, 0x00, buf, sizeof buf), HAL_OK);
    g_a.short_block = 1;
    assert_int_equal(b.read_regs(b.handle, 0x00, buf, sizeof buf), HAL_EIO);
    assert_int_equal(p.errors, 1);
    assert_int_equal(b.read_regs(b.handle, 0x00, buf, 0), HAL_EINVAL);
    assert_int_equal(b.read_regs(b.handle, 0x00, buf, SENSOR_BUS_MAX_BURST + 1u), HAL_EINVAL);
}

static void absent_chip_is_an_io_error(void **state)
{
    (void)state;
    adapter_reset(FUNCS_I2C_MASTER);
    struct i2c_port p;
    char err[200];
    assert_int_equal(i2c_port_init(&p, 42, 0x53, fake_ioctl, &g_a, err, sizeof err), 0);
    struct sensor_bus b;
    i2c_bus_init(&b, &p);
    uint8_t v;
    assert_int_equal(b.read_regs(b.handle, 0x00, &v, 1), HAL_EIO);
    assert_int_equal(b.write_reg(b.handle, 0x2F, 0x52), HAL_EIO);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(mode_follows_functionality),
        cmocka_unit_test(init_binds_address_only_for_smbus),
        cmocka_unit_test(drivers_work_over_i2c_rdwr),
        cmocka_unit_test(drivers_work_over_smbus_i2c_block),
        cmocka_unit_test(short_smbus_block_is_an_error),
        cmocka_unit_test(absent_chip_is_an_io_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
