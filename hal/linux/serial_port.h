/*
 * serial_port.h — the device's serial port on Linux: a tty or pty opened in raw 8N1 mode
 * through termios (speed from the firmware's configuration, changed on SET,BAUD once the
 * queued output has left), or stdin/stdout (--serial -, no termios changes).
 *
 * The main loop moves bytes between the descriptors and two rings when poll() says so; the
 * HAL's serial_read/serial_write only touch the rings, so they never block.
 */
#ifndef SERIAL_PORT_H
#define SERIAL_PORT_H

#include <stddef.h>
#include <stdint.h>
#include <termios.h>

#define SERIAL_RX_RING 4096u
#define SERIAL_TX_RING 16384u

struct serial_port {
    int rx_fd, tx_fd;     /* the same descriptor for a tty */
    int is_tty;           /* termios applies */
    int owns_fd;          /* close on shutdown (not stdin/stdout) */
    int fixed_baud;       /* --baud: the line stays at `baud` whatever the configuration says */
    uint32_t baud;        /* current line speed */
    uint32_t pending_baud;/* switch to this once tx is empty (0: none) */
    int rx_closed;        /* end of input seen: no more polling for input */
    uint8_t rx[SERIAL_RX_RING];
    size_t rx_head, rx_count;
    uint8_t tx[SERIAL_TX_RING];
    size_t tx_head, tx_count;
    uint32_t rx_overruns, tx_dropped;
    char path[512];
};

/* The termios speed constant of a baud rate; 0 when termios has none for it. */
speed_t serial_speed_for_baud(uint32_t baud);
/* Raw 8N1 at speed, no flow control, no echo, reads return what is there (VMIN 0, VTIME 0). */
void serial_termios_raw(struct termios *t, speed_t speed);

/* Open a tty/pty path (O_NOCTTY, non-blocking) and set it raw at baud. Returns 0, or -1
 * with a message naming the device and the errno text. */
int serial_port_open_path(struct serial_port *sp, const char *path, uint32_t baud, int fixed_baud,
                          char *err, size_t cap);
/* --serial -: stdin and stdout, left as they are. */
void serial_port_open_stdio(struct serial_port *sp, uint32_t baud);
void serial_port_close(struct serial_port *sp);

/* hal.h operations. set_baud returns HAL_OK or HAL_EINVAL (no such termios speed). */
int serial_port_read(struct serial_port *sp, uint8_t *buf, size_t cap);
int serial_port_write(struct serial_port *sp, const uint8_t *buf, size_t len);
int serial_port_set_baud(struct serial_port *sp, uint32_t baud);

/* Main loop: read what the descriptor has (after POLLIN); write what the ring holds (after
 * POLLOUT, or opportunistically), then apply a pending speed change once empty. Return -1 on
 * a write error that is not EAGAIN (message in err). */
int serial_port_fill(struct serial_port *sp);
int serial_port_flush(struct serial_port *sp, char *err, size_t cap);
/* Write everything still queued, waiting for the descriptor (shutdown); bounded by timeout_ms. */
void serial_port_drain(struct serial_port *sp, int timeout_ms);

#endif
