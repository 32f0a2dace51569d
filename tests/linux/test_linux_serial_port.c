/*
 * The serial port: termios raw 8N1 at the configured speed on a real pseudo-terminal (this
 * host has ptys, not UARTs), a speed change that waits for the queued output, --baud fixing
 * the line, bytes both ways through the rings, and stdin/stdout left alone.
 */
#include <errno.h>
#include <fcntl.h>
#include <pty.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

#include <cmocka.h>

#include "hal/hal.h"
#include "serial_port.h"

struct pty_pair {
    int master, slave;
    char name[128];
};

static int open_pty(struct pty_pair *p)
{
    if (openpty(&p->master, &p->slave, p->name, NULL, NULL) != 0) {
        return -1;
    }
    /* Leave the slave in its default (cooked) state: the port must make it raw itself. */
    return 0;
}

static void close_pty(struct pty_pair *p)
{
    close(p->master);
    close(p->slave);
}

static void baud_table(void **state)
{
    (void)state;
    assert_int_equal(serial_speed_for_baud(4800), B4800);
    assert_int_equal(serial_speed_for_baud(19200), B19200);
    assert_int_equal(serial_speed_for_baud(115200), B115200);
    assert_int_equal(serial_speed_for_baud(19201), 0);
    assert_int_equal(serial_speed_for_baud(0), 0);
}

static void raw_termios_flags(void **state)
{
    (void)state;
    struct termios t;
    memset(&t, 0xFF, sizeof t); /* everything set: the function must clear what matters */
    serial_termios_raw(&t, B9600);
    assert_int_equal(t.c_cflag & CSIZE, CS8);
    assert_int_equal(t.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0);
    assert_true(t.c_cflag & CLOCAL);
    assert_true(t.c_cflag & CREAD);
    assert_int_equal(t.c_lflag & (ICANON | ECHO | ISIG | IEXTEN), 0);
    assert_int_equal(t.c_iflag & (ICRNL | INLCR | IGNCR | IXON | IXOFF | ISTRIP), 0);
    assert_int_equal(t.c_oflag & OPOST, 0);
    assert_int_equal(t.c_cc[VMIN], 0);
    assert_int_equal(t.c_cc[VTIME], 0);
    assert_int_equal(cfgetospeed(&t), B9600);
    assert_int_equal(cfgetispeed(&t), B9600);
}

static void opens_pty_raw_and_moves_bytes(void **state)
{
    (void)state;
    struct pty_pair p;
    assert_int_equal(open_pty(&p), 0);
    struct serial_port sp;
    char err[200];
    assert_int_equal(serial_port_open_path(&sp, p.name, 19200, 0, err, sizeof err), 0);
    struct termios t;
    assert_int_equal(tcgetattr(p.slave, &t), 0);
    assert_int_equal(cfgetospeed(&t), B19200);
    assert_int_equal(t.c_lflag & ICANON, 0);
    assert_int_equal(t.c_oflag & OPOST, 0);

    /* Device -> terminal: CR LF go out unchanged (no output processing). */
    const char *s = "$HCHDG,1.00,,,,*7B\r\n";
    assert_int_equal(serial_port_write(&sp, (const uint8_t *)s, strlen(s)), (int)strlen(s));
    assert_int_equal(serial_port_flush(&sp, err, sizeof err), 0);
    char got[64] = {0};
    ssize_t n = read(p.master, got, sizeof got);
    assert_int_equal(n, (ssize_t)strlen(s));
    assert_memory_equal(got, s, strlen(s));

    /* Terminal -> device: a CR is not turned into LF (no ICRNL), nothing echoed. */
    const char *cmd = "$PMCL,INFO\r\n";
    assert_int_equal(write(p.master, cmd, strlen(cmd)), (ssize_t)strlen(cmd));
    usleep(20000);
    assert_int_equal(serial_port_fill(&sp), (int)strlen(cmd));
    uint8_t in[64];
    assert_int_equal(serial_port_read(&sp, in, sizeof in), (int)strlen(cmd));
    assert_memory_equal(in, cmd, strlen(cmd));
    assert_int_equal(serial_port_read(&sp, in, sizeof in), 0);
    int fl = fcntl(p.master, F_GETFL);
    fcntl(p.master, F_SETFL, fl | O_NONBLOCK);
    assert_true(read(p.master, got, sizeof got) < 0); /* no echo */
    serial_port_close(&sp);
    close_pty(&p);
}

static void speed_change_waits_for_queued_output(void **state)
{
    (void)state;
    struct pty_pair p;
    assert_int_equal(open_pty(&p), 0);
    struct serial_port sp;
    char err[200];
    assert_int_equal(serial_port_open_path(&sp, p.name, 19200, 0, err, sizeof err), 0);
    const char *ack = "$PMCL,ACK,SET,BAUD,38400*00\r\n";
    serial_port_write(&sp, (const uint8_t *)ack, strlen(ack));
    assert_int_equal(serial_port_set_baud(&sp, 38400), HAL_OK);
    struct termios t;
    tcgetattr(p.slave, &t);
    assert_int_equal(cfgetospeed(&t), B19200); /* the ACK is still queued: old speed */
    assert_int_equal(serial_port_flush(&sp, err, sizeof err), 0);
    tcgetattr(p.slave, &t);
    assert_int_equal(cfgetospeed(&t), B38400);
    assert_int_equal(sp.baud, 38400);
    assert_int_equal(serial_port_set_baud(&sp, 12345), HAL_EINVAL);
    serial_port_close(&sp);

    /* --baud: the line stays where it was put. */
    assert_int_equal(serial_port_open_path(&sp, p.name, 4800, 1, err, sizeof err), 0);
    assert_int_equal(serial_port_set_baud(&sp, 115200), HAL_OK);
    assert_int_equal(serial_port_flush(&sp, err, sizeof err), 0);
    tcgetattr(p.slave, &t);
    assert_int_equal(cfgetospeed(&t), B4800);
    serial_port_close(&sp);
    close_pty(&p);
}

static void missing_device_message_names_it(void **state)
{
    (void)state;
    struct serial_port sp;
    char err[200];
    assert_int_equal(serial_port_open_path(&sp, "/dev/ttyNOPE9", 19200, 0, err, sizeof err), -1);
    assert_non_null(strstr(err, "/dev/ttyNOPE9"));
    assert_non_null(strstr(err, strerror(ENOENT)));
}

static void tx_ring_counts_what_does_not_fit(void **state)
{
    (void)state;
    struct serial_port sp;
    serial_port_open_stdio(&sp, 19200);
    static uint8_t big[SERIAL_TX_RING + 100];
    memset(big, 'x', sizeof big);
    assert_int_equal(serial_port_write(&sp, big, sizeof big), (int)SERIAL_TX_RING);
    assert_int_equal(sp.tx_dropped, 100);
    /* stdin/stdout have no speed: accepted, nothing to change */
    assert_int_equal(serial_port_set_baud(&sp, 9600), HAL_OK);
    assert_int_equal(sp.pending_baud, 0);
}

int main(void)
{
    /* No pseudo-terminals (a container without devpts): say so and be counted as skipped. */
    struct pty_pair probe;
    if (open_pty(&probe) != 0) {
        printf("SKIP: openpty: %s\n", strerror(errno));
        return 77;
    }
    close_pty(&probe);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(baud_table),
        cmocka_unit_test(raw_termios_flags),
        cmocka_unit_test(opens_pty_raw_and_moves_bytes),
        cmocka_unit_test(speed_change_waits_for_queued_output),
        cmocka_unit_test(missing_device_message_names_it),
        cmocka_unit_test(tx_ring_counts_what_does_not_fit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
