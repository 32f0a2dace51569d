/*
 * SocketCAN error frames into the node's controller status (this host has no AF_CAN; the
 * VM test runs the socket itself). The frames are built from the kernel's documented
 * layout (include/uapi/linux/can/error.h): class bits in the id, controller state in
 * data[1], TX/RX error counters in data[6]/data[7] with CAN_ERR_CNT.
 */
#include <linux/can.h>
#include <linux/can/error.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "socketcan.h"

static void bus_off_then_restart(void **state)
{
    (void)state;
    struct hal_can_status st;
    memset(&st, 0, sizeof st);
    const uint8_t none[8] = {0};
    socketcan_apply_error(&st, CAN_ERR_FLAG | CAN_ERR_BUSOFF, none);
    assert_int_equal(st.bus_off, 1);
    assert_int_equal(st.bus_off_events, 1);
    /* Repeated bus-off frames while off are one event. */
    socketcan_apply_error(&st, CAN_ERR_FLAG | CAN_ERR_BUSOFF, none);
    assert_int_equal(st.bus_off_events, 1);
    socketcan_apply_error(&st, CAN_ERR_FLAG | CAN_ERR_RESTARTED, none);
    assert_int_equal(st.bus_off, 0);
    socketcan_apply_error(&st, CAN_ERR_FLAG | CAN_ERR_BUSOFF, none);
    assert_int_equal(st.bus_off_events, 2);
}

static void passive_counters_overflow(void **state)
{
    (void)state;
    struct hal_can_status st;
    memset(&st, 0, sizeof st);
    uint8_t d[8] = {0};
    d[1] = CAN_ERR_CRTL_TX_PASSIVE;
    d[6] = 130; /* TEC above 127: error passive */
    d[7] = 12;
    socketcan_apply_error(&st, CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT, d);
    assert_int_equal(st.error_passive, 1);
    assert_int_equal(st.tx_errors, 130);
    assert_int_equal(st.rx_errors, 12);
    memset(d, 0, sizeof d);
    d[1] = CAN_ERR_CRTL_ACTIVE;
    socketcan_apply_error(&st, CAN_ERR_FLAG | CAN_ERR_CRTL, d);
    assert_int_equal(st.error_passive, 0);
    assert_int_equal(st.tx_errors, 130); /* no CAN_ERR_CNT: counters not in this frame */
    d[1] = CAN_ERR_CRTL_RX_OVERFLOW;
    socketcan_apply_error(&st, CAN_ERR_FLAG | CAN_ERR_CRTL, d);
    assert_int_equal(st.rx_overruns, 1);
}

static void no_can_here_is_an_error_not_a_crash(void **state)
{
    (void)state;
    struct socketcan c;
    char err[200];
    int rc = socketcan_open(&c, "vcan-nope", err, sizeof err);
    if (rc == 0) {
        socketcan_close(&c);
        fail_msg("an interface called vcan-nope exists");
    }
    assert_non_null(strstr(err, "CAN"));
    assert_int_equal(socketcan_fd(&c), -1);
    assert_int_equal(socketcan_open(&c, "a-name-much-longer-than-ifnamsiz", err, sizeof err), -1);
    assert_non_null(strstr(err, "too long"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bus_off_then_restart),
        cmocka_unit_test(passive_counters_overflow),
        cmocka_unit_test(no_can_here_is_an_error_not_a_crash),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
