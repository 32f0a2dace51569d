#include "serial_port.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "hal/hal.h"

speed_t serial_speed_for_baud(uint32_t baud)
{
    static const struct {
        uint32_t baud;
        speed_t speed;
    } table[] = {
        {1200, B1200},     {2400, B2400},     {4800, B4800},     {9600, B9600},
        {19200, B19200},   {38400, B38400},   {57600, B57600},   {115200, B115200},
        {230400, B230400}, {460800, B460800}, {921600, B921600},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        if (table[i].baud == baud) {
            return table[i].speed;
        }
    }
    return 0;
}

void serial_termios_raw(struct termios *t, speed_t speed)
{
    /* What cfmakeraw does, spelled out: no input processing (no CR/LF mapping, no
     * XON/XOFF), no output processing, no echo or signals, 8 data bits, no parity. */
    t->c_iflag &= ~(tcflag_t)(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL | IXON |
                              IXOFF | IXANY | INPCK);
    t->c_oflag &= ~(tcflag_t)OPOST;
    t->c_lflag &= ~(tcflag_t)(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
    t->c_cflag &= ~(tcflag_t)(CSIZE | PARENB | CSTOPB | CRTSCTS);
    t->c_cflag |= CS8 | CREAD | CLOCAL; /* one stop bit; ignore modem lines */
    t->c_cc[VMIN] = 0;
    t->c_cc[VTIME] = 0;
    cfsetispeed(t, speed);
    cfsetospeed(t, speed);
}

static int apply_speed(struct serial_port *sp, uint32_t baud, int when)
{
    speed_t s = serial_speed_for_baud(baud);
    if (s == 0) {
        return -1;
    }
    struct termios t;
    if (tcgetattr(sp->tx_fd, &t) != 0) {
        return -1;
    }
    serial_termios_raw(&t, s);
    if (tcsetattr(sp->tx_fd, when, &t) != 0) {
        return -1;
    }
    sp->baud = baud;
    return 0;
}

static void init_common(struct serial_port *sp, uint32_t baud)
{
    memset(sp, 0, sizeof *sp);
    sp->rx_fd = sp->tx_fd = -1;
    sp->baud = baud;
}

int serial_port_open_path(struct serial_port *sp, const char *path, uint32_t baud, int fixed_baud,
                          char *err, size_t cap)
{
    init_common(sp, baud);
    snprintf(sp->path, sizeof sp->path, "%s", path);
    sp->fixed_baud = fixed_baud;
    if (serial_speed_for_baud(baud) == 0) {
        snprintf(err, cap, "serial %s: %u baud is not a termios speed", path, (unsigned)baud);
        return -1;
    }
    int fd = open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        snprintf(err, cap, "cannot open serial port %s: %s", path, strerror(errno));
        return -1;
    }
    sp->rx_fd = sp->tx_fd = fd;
    sp->owns_fd = 1;
    sp->is_tty = isatty(fd);
    if (sp->is_tty && apply_speed(sp, baud, TCSANOW) != 0) {
        snprintf(err, cap, "cannot set serial port %s to raw 8N1 at %u baud: %s", path, (unsigned)baud,
                 strerror(errno));
        close(fd);
        sp->rx_fd = sp->tx_fd = -1;
        return -1;
    }
    return 0;
}

void serial_port_open_stdio(struct serial_port *sp, uint32_t baud)
{
    init_common(sp, baud);
    snprintf(sp->path, sizeof sp->path, "-");
    sp->rx_fd = STDIN_FILENO;
    sp->tx_fd = STDOUT_FILENO;
}

void serial_port_close(struct serial_port *sp)
{
    if (sp->owns_fd && sp->rx_fd >= 0) {
        close(sp->rx_fd);
    }
    sp->rx_fd = sp->tx_fd = -1;
}

int serial_port_read(struct serial_port *sp, uint8_t *buf, size_t cap)
{
    size_t n = 0;
    while (n < cap && sp->rx_count > 0) {
        buf[n++] = sp->rx[sp->rx_head];
        sp->rx_head = (sp->rx_head + 1u) % SERIAL_RX_RING;
        sp->rx_count--;
    }
    return (int)n;
}

int serial_port_write(struct serial_port *sp, const uint8_t *buf, size_t len)
{
    size_t n = 0;
    while (n < len && sp->tx_count < SERIAL_TX_RING) {
        sp->tx[(sp->tx_head + sp->tx_count) % SERIAL_TX_RING] = buf[n++];
        sp->tx_count++;
    }
    sp->tx_dropped += (uint32_t)(len - n);
    return (int)n;
}

int serial_port_set_baud(struct serial_port *sp, uint32_t baud)
{
    if (serial_speed_for_baud(baud) == 0) {
        return HAL_EINVAL;
    }
    if (sp->fixed_baud || !sp->is_tty) {
        return HAL_OK; /* --baud fixes the line; stdin/stdout and pipes have no speed */
    }
    sp->pending_baud = baud; /* after the queued output (the ACK at the old speed) */
    return HAL_OK;
}

int serial_port_fill(struct serial_port *sp)
{
    if (sp->rx_closed || sp->rx_fd < 0) {
        return 0;
    }
    uint8_t buf[512];
    size_t room = SERIAL_RX_RING - sp->rx_count;
    size_t want = room < sizeof buf ? room : sizeof buf;
    if (want == 0) {
        return 0; /* the firmware drains the ring every pass; wait for it */
    }
    /* stdin is left blocking (it is shared with whoever started us): read only what is there. */
    struct pollfd pf = {.fd = sp->rx_fd, .events = POLLIN};
    if (poll(&pf, 1, 0) <= 0) {
        return 0;
    }
    ssize_t n = read(sp->rx_fd, buf, want);
    if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) {
            return 0;
        }
        /* EIO: the other side of a pty went away. Keep the port for output, stop reading
         * (a new client of a pty slave makes it readable again only after reopening). */
        sp->rx_closed = 1;
        return 0;
    }
    if (n == 0) {
        sp->rx_closed = 1;
        return 0;
    }
    for (ssize_t i = 0; i < n; i++) {
        sp->rx[(sp->rx_head + sp->rx_count) % SERIAL_RX_RING] = buf[i];
        sp->rx_count++;
    }
    return (int)n;
}

int serial_port_flush(struct serial_port *sp, char *err, size_t cap)
{
    while (sp->tx_count > 0) {
        size_t chunk = SERIAL_TX_RING - sp->tx_head;
        if (chunk > sp->tx_count) {
            chunk = sp->tx_count;
        }
        if (chunk > 4096u) {
            chunk = 4096u; /* a pipe that poll()ed writable takes this much without blocking */
        }
        ssize_t n = write(sp->tx_fd, sp->tx + sp->tx_head, chunk);
        if (n < 0) {
            if (errno == EAGAIN || errno == EINTR) {
                return 0;
            }
            if (errno == EIO) {
                /* pty without a reader: output is lost, as on an unplugged line */
                sp->tx_dropped += (uint32_t)sp->tx_count;
                sp->tx_head = sp->tx_count = 0;
                break;
            }
            snprintf(err, cap, "serial %s: write: %s", sp->path, strerror(errno));
            return -1;
        }
        sp->tx_head = (sp->tx_head + (size_t)n) % SERIAL_TX_RING;
        sp->tx_count -= (size_t)n;
    }
    if (sp->pending_baud != 0) {
        uint32_t b = sp->pending_baud;
        sp->pending_baud = 0;
        /* TCSADRAIN: the kernel's own output queue goes out at the old speed first. */
        if (apply_speed(sp, b, TCSADRAIN) != 0) {
            snprintf(err, cap, "serial %s: cannot switch to %u baud: %s", sp->path, (unsigned)b,
                     strerror(errno));
            return -1;
        }
    }
    return 0;
}

void serial_port_drain(struct serial_port *sp, int timeout_ms)
{
    char err[128];
    while (sp->tx_count > 0 && timeout_ms > 0) {
        struct pollfd p = {.fd = sp->tx_fd, .events = POLLOUT};
        if (poll(&p, 1, 50) < 0 && errno != EINTR) {
            return;
        }
        timeout_ms -= 50;
        if (serial_port_flush(sp, err, sizeof err) != 0) {
            return;
        }
    }
}
