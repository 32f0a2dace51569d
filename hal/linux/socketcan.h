/*
 * socketcan.h — the NMEA 2000 port on Linux SocketCAN: a CAN_RAW socket bound to one
 * interface (vcan0, can0), classic frames with 29-bit identifiers.
 *
 * Kernel filters pass only what the node reads (firmware/app_can.c, ICD §6): ISO Address
 * Claim (PF 0xEE), ISO Request (PF 0xEA) and the proprietary addressed command PGN 126720
 * (DP 1, PF 0xEF), extended data frames only, the destination byte checked by the node.
 * Error frames are enabled and turned into the hal_can_status the node reports in INFO:
 * bus-off entries and state, error-passive, TX/RX error counters (when the driver sends
 * them), controller overflows and the socket's own receive-queue drops (SO_RXQ_OVFL).
 * When the interface goes down (ENETDOWN, ENODEV) the socket is closed and reopened every
 * second until the interface is up again; meanwhile sends are refused and counted.
 */
#ifndef SOCKETCAN_H
#define SOCKETCAN_H

#include <stddef.h>
#include <stdint.h>

#include "hal/hal.h"

#define SOCKETCAN_RETRY_US 1000000u

struct socketcan {
    char ifname[16]; /* IFNAMSIZ */
    int fd;                  /* -1 while down */
    uint64_t next_retry_us;
    struct hal_can_status st;
    uint32_t ovfl_base;      /* rx_overruns counted before the current socket's SO_RXQ_OVFL */
    uint32_t ovfl_socket;    /* the current socket's SO_RXQ_OVFL drop count */
    uint32_t reconnects, error_frames, down_events;
};

/* Open and bind. Returns 0, or -1 with a message (no AF_CAN in the kernel, no such
 * interface, ...). */
int socketcan_open(struct socketcan *c, const char *ifname, char *err, size_t cap);
void socketcan_close(struct socketcan *c);
/* The descriptor for poll(), -1 while down. */
int socketcan_fd(const struct socketcan *c);
/* While down: try to reopen once SOCKETCAN_RETRY_US has passed. */
void socketcan_maintain(struct socketcan *c, uint64_t now_us);

/* hal.h operations. recv: 1 frame, 0 none (error frames are consumed into the status). */
int socketcan_recv(struct socketcan *c, struct hal_can_frame *out, uint64_t now_us);
int socketcan_send(struct socketcan *c, const struct hal_can_frame *f, uint64_t now_us);
void socketcan_status(const struct socketcan *c, struct hal_can_status *out);

/* The status change one error frame means (exposed for tests: can_id with CAN_ERR_FLAG,
 * 8 data bytes). */
void socketcan_apply_error(struct hal_can_status *st, uint32_t can_id, const uint8_t data[8]);

#endif
