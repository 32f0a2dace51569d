/*
 * The compass-linux command line: the defaults the VM harness and docs/linux.md rely on,
 * every option landing where it should, and refusals with a message for what cannot work.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "linux_options.h"

static int parse(struct linux_options *o, char *err, const char *const *args)
{
    char *argv[40];
    int argc = 0;
    argv[argc++] = (char *)"compass-linux";
    for (; *args; args++) {
        argv[argc++] = (char *)*args;
    }
    argv[argc] = NULL;
    return linux_options_parse(o, argc, argv, err, 200);
}

static void defaults(void **state)
{
    (void)state;
    struct linux_options o;
    char err[200];
    const char *a[] = {"--i2c", "/dev/i2c-0", NULL};
    assert_int_equal(parse(&o, err, a), 0);
    assert_string_equal(o.serial, "-");
    assert_int_equal(o.baud, 19200);
    assert_int_equal(o.baud_given, 0);
    assert_int_equal(o.mag_addr, 0x30);
    assert_int_equal(o.acc_addr, 0x1D);
    assert_string_equal(o.params, "./compass-params.bin");
    assert_null(o.can);
    assert_null(o.replay);
    assert_true(o.rate_hz == 100.0);
}

static void every_option(void **state)
{
    (void)state;
    struct linux_options o;
    char err[200];
    const char *a[] = {"--serial", "/dev/ttyS1", "--baud", "38400", "--i2c", "/dev/i2c-1", "--mag-addr", "0x31",
                       "--acc-addr", "0x53", "--gpiochip", "/dev/gpiochip2", "--mag-drdy", "5", "--acc-drdy",
                       "ACC_DRDY", "--can", "vcan0", "--params", "/var/lib/compass/p.bin", "--rate", "62.5", NULL};
    assert_int_equal(parse(&o, err, a), 0);
    assert_string_equal(o.serial, "/dev/ttyS1");
    assert_int_equal(o.baud, 38400);
    assert_int_equal(o.baud_given, 1);
    assert_string_equal(o.i2c, "/dev/i2c-1");
    assert_int_equal(o.mag_addr, 0x31);
    assert_int_equal(o.acc_addr, 0x53);
    assert_string_equal(o.gpiochip, "/dev/gpiochip2");
    assert_string_equal(o.mag_drdy, "5");
    assert_string_equal(o.acc_drdy, "ACC_DRDY");
    assert_string_equal(o.can, "vcan0");
    assert_string_equal(o.params, "/var/lib/compass/p.bin");
    assert_true(o.rate_hz == 62.5);

    const char *s[] = {"--spi-mag", "/dev/spidev0.0", "--spi-acc", "/dev/spidev0.1", NULL};
    assert_int_equal(parse(&o, err, s), 0);
    assert_string_equal(o.spi_mag, "/dev/spidev0.0");
    assert_string_equal(o.spi_acc, "/dev/spidev0.1");

    const char *r[] = {"--replay", "x.csv", "--replay-speed", "4", "--serial", "/dev/pts/3", NULL};
    assert_int_equal(parse(&o, err, r), 0);
    assert_string_equal(o.replay, "x.csv");
    assert_true(o.replay_speed == 4.0);

    const char *h[] = {"--help", "--bogus", NULL}; /* --help wins: nothing else is checked */
    assert_int_equal(parse(&o, err, h), 0);
    assert_true(o.help);
    const char *v[] = {"--version", NULL};
    assert_int_equal(parse(&o, err, v), 0);
    assert_true(o.version);
}

static void refusals(void **state)
{
    (void)state;
    struct linux_options o;
    char err[200];
    static const struct {
        const char *args[8];
        const char *says;
    } cases[] = {
        {{NULL}, "no sensors"},
        {{"--spi-mag", "/dev/spidev0.0", NULL}, "no sensors"},
        {{"--i2c", "/dev/i2c-0", "--bogus", NULL}, "unknown option '--bogus'"},
        {{"--i2c", NULL}, "--i2c needs a value"},
        {{"--i2c", "", NULL}, "--i2c needs a value"},
        {{"--i2c", "/dev/i2c-0", "--baud", "12345", NULL}, "--baud 12345"},
        {{"--i2c", "/dev/i2c-0", "--mag-addr", "0x80", NULL}, "--mag-addr 0x80"},
        {{"--i2c", "/dev/i2c-0", "--acc-addr", "zz", NULL}, "--acc-addr zz"},
        {{"--i2c", "/dev/i2c-0", "--rate", "0", NULL}, "--rate 0"},
        {{"--i2c", "/dev/i2c-0", "--rate", "nan", NULL}, "--rate nan"},
        {{"--i2c", "/dev/i2c-0", "--mag-drdy", "3", NULL}, "need --gpiochip"},
        {{"--i2c", "/dev/i2c-0", "--gpiochip", "/dev/gpiochip0", NULL}, "--gpiochip needs"},
        {{"--replay", "x.csv", "--i2c", "/dev/i2c-0", NULL}, "--replay replaces the chips"},
        {{"--i2c", "/dev/i2c-0", "--replay-speed", "2", NULL}, "--replay-speed needs --replay"},
        {{"--replay", "x.csv", "--replay-speed", "0", NULL}, "--replay-speed 0"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        err[0] = '\0';
        assert_int_equal(parse(&o, err, cases[i].args), -1);
        if (!strstr(err, cases[i].says)) {
            fail_msg("case %zu: '%s' does not say '%s'", i, err, cases[i].says);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(defaults),
        cmocka_unit_test(every_option),
        cmocka_unit_test(refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
