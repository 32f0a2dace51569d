/*
 * vm_io.c — child process, serial line capture, CAN capture and the NMEA 2000 fast-packet
 * framing of the command channel (written from the NMEA 2000 / ISO 11783 layout: frame 0
 * carries sequence<<5 | 0, the total length and 6 bytes; frame n carries sequence<<5 | n
 * and 7 bytes; unused bytes 0xFF).
 */
#include "vm_io.h"

#include "vm_check.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#define MAX_LINES 8192
#define LINE_CAP 128
#define MAX_FRAMES 16384
#define MAX_REPLIES 512
#define MFR_BYTES_LO 0xFEu /* 2046 | reserved 11b << 11 | industry 4 << 13 = 0x9FFE, little-endian */
#define MFR_BYTES_HI 0x9Fu
#define PGN_COMMAND 126720u

static struct {
    int can_fd;
    int serial_fd;
    char partial[LINE_CAP];
    size_t partial_len;
    char (*lines)[LINE_CAP];
    size_t nlines;
    struct vm_frame *frames;
    size_t nframes;
    uint64_t sent;
    char (*replies)[256];
    size_t nreplies;
    /* the one fast packet being received from the device */
    uint8_t fp_buf[223];
    unsigned fp_len, fp_have, fp_next;
    int fp_seq;
    uint8_t tx_seq;
} io = {.can_fd = -1, .serial_fd = -1, .fp_seq = -1};

int vm_dut_start(struct vm_dut *d, char *const argv[])
{
    int in[2], out[2];
    if (pipe(in) != 0 || pipe(out) != 0) {
        return -1;
    }
    pid_t pid = fork();
    if (pid < 0) {
        return -1;
    }
    if (pid == 0) {
        dup2(in[0], 0);
        dup2(out[1], 1);
        close(in[0]);
        close(in[1]);
        close(out[0]);
        close(out[1]);
        execv(argv[0], argv);
        _exit(127);
    }
    close(in[0]);
    close(out[1]);
    fcntl(out[0], F_SETFL, O_NONBLOCK);
    fcntl(in[1], F_SETFD, FD_CLOEXEC);
    fcntl(out[0], F_SETFD, FD_CLOEXEC);
    d->pid = pid;
    d->to_dut = in[1];
    d->from_dut = out[0];
    return 0;
}

int vm_dut_stop(struct vm_dut *d, int sig, double timeout_s)
{
    if (d->pid <= 0) {
        return -1;
    }
    if (sig) {
        kill(d->pid, sig);
    }
    double end = vm_now_s() + timeout_s;
    int status = -1;
    for (;;) {
        pid_t r = waitpid(d->pid, &status, WNOHANG);
        if (r == d->pid) {
            break;
        }
        if (vm_now_s() > end) {
            kill(d->pid, SIGKILL);
            waitpid(d->pid, &status, 0);
            status = -1;
            break;
        }
        vm_io_pump(0.01);
    }
    vm_io_pump(0.01); /* the last output */
    close(d->to_dut);
    close(d->from_dut);
    if (io.serial_fd == d->from_dut) {
        io.serial_fd = -1;
    }
    d->pid = 0;
    return status;
}

static uint8_t nmea_xor(const char *body, size_t n)
{
    uint8_t x = 0;
    for (size_t i = 0; i < n; i++) {
        x ^= (uint8_t)body[i];
    }
    return x;
}

int vm_dut_send(const struct vm_dut *d, const char *body)
{
    char line[128];
    int n = snprintf(line, sizeof line, "$%s*%02X\r\n", body, nmea_xor(body, strlen(body)));
    if (n <= 0 || (size_t)n >= sizeof line) {
        return -1;
    }
    return write(d->to_dut, line, (size_t)n) == (ssize_t)n ? 0 : -1;
}

int vm_nmea_checksum_ok(const char *s)
{
    if (s[0] != '$') {
        return 0;
    }
    const char *star = strrchr(s, '*');
    if (!star || strlen(star) != 3) {
        return 0;
    }
    unsigned v;
    if (sscanf(star + 1, "%2X", &v) != 1) {
        return 0;
    }
    return nmea_xor(s + 1, (size_t)(star - s - 1)) == v;
}

int vm_nmea_field(const char *s, int n, char *out, size_t cap)
{
    const char *p = s[0] == '$' ? s + 1 : s;
    for (int i = 0; i < n; i++) {
        p = strchr(p, ',');
        if (!p) {
            return 0;
        }
        p++;
    }
    size_t len = strcspn(p, ",*");
    if (len >= cap) {
        return 0;
    }
    memcpy(out, p, len);
    out[len] = '\0';
    return 1;
}

uint32_t vm_n2k_pgn(uint32_t id)
{
    uint32_t pgn = (id >> 8) & 0x3FFFFu;
    if (((pgn >> 8) & 0xFFu) < 240u) {
        pgn &= 0x3FF00u;
    }
    return pgn;
}

void vm_io_attach(int can_fd, const struct vm_dut *d)
{
    if (!io.lines) {
        io.lines = calloc(MAX_LINES, LINE_CAP);
        io.frames = calloc(MAX_FRAMES, sizeof *io.frames);
        io.replies = calloc(MAX_REPLIES, 256);
    }
    io.can_fd = can_fd;
    io.serial_fd = d ? d->from_dut : -1;
    io.partial_len = 0;
}

static void add_line(const char *s, size_t n)
{
    if (io.nlines < MAX_LINES) {
        memcpy(io.lines[io.nlines], s, n);
        io.lines[io.nlines][n] = '\0';
        io.nlines++;
    }
}

static void serial_bytes(const char *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        char c = b[i];
        if (c == '\n' || c == '\r') {
            if (io.partial_len) {
                add_line(io.partial, io.partial_len);
            }
            io.partial_len = 0;
        } else if (io.partial_len < LINE_CAP - 1) {
            io.partial[io.partial_len++] = c;
        }
    }
}

/* Fast packet of PGN 126720 from the device to us. */
static void fast_packet(const struct vm_frame *f)
{
    int seq = f->data[0] >> 5;
    unsigned n = f->data[0] & 0x1Fu;
    if (n == 0) {
        io.fp_seq = seq;
        io.fp_len = f->data[1];
        io.fp_have = 0;
        io.fp_next = 1;
        for (unsigned i = 2; i < f->len && io.fp_have < io.fp_len; i++) {
            io.fp_buf[io.fp_have++] = f->data[i];
        }
    } else if (seq == io.fp_seq && n == io.fp_next) {
        io.fp_next++;
        for (unsigned i = 1; i < f->len && io.fp_have < io.fp_len; i++) {
            io.fp_buf[io.fp_have++] = f->data[i];
        }
    } else {
        io.fp_seq = -1; /* out of order: dropped */
        return;
    }
    if (io.fp_seq >= 0 && io.fp_have == io.fp_len) {
        io.fp_seq = -1;
        if (io.fp_len >= 2 && io.fp_buf[0] == MFR_BYTES_LO && io.fp_buf[1] == MFR_BYTES_HI &&
            io.nreplies < MAX_REPLIES) {
            size_t tl = io.fp_len - 2u < 255u ? io.fp_len - 2u : 255u;
            memcpy(io.replies[io.nreplies], io.fp_buf + 2, tl);
            io.replies[io.nreplies][tl] = '\0';
            io.nreplies++;
        }
    }
}

static void can_frame_in(const struct can_frame *cf)
{
    if (!(cf->can_id & CAN_EFF_FLAG) || (cf->can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) || cf->len > 8) {
        return;
    }
    if (io.nframes >= MAX_FRAMES) {
        return;
    }
    struct vm_frame *f = &io.frames[io.nframes++];
    f->t_s = vm_now_s();
    f->id = cf->can_id & CAN_EFF_MASK;
    f->len = cf->len;
    memcpy(f->data, cf->data, 8);
    if (vm_n2k_pgn(f->id) == PGN_COMMAND && ((f->id >> 8) & 0xFFu) == VM_TESTER_ADDR) {
        fast_packet(f);
    }
}

void vm_io_pump(double timeout_s)
{
    double end = vm_now_s() + timeout_s;
    do {
        struct pollfd p[2] = {{.fd = io.can_fd, .events = POLLIN}, {.fd = io.serial_fd, .events = POLLIN}};
        double left = end - vm_now_s();
        int ms = left > 0 ? (int)(left * 1000.0) + 1 : 0;
        if (poll(p, 2, ms) <= 0) {
            continue;
        }
        if (p[0].revents & (POLLIN | POLLERR)) {
            /* A pending socket error (ENETDOWN while the interface is down) is cleared by
             * the recv that reports it; left alone, poll would return at once forever. */
            struct can_frame cf;
            while (recv(io.can_fd, &cf, sizeof cf, MSG_DONTWAIT) == (ssize_t)sizeof cf) {
                can_frame_in(&cf);
            }
        }
        if (p[1].revents & (POLLIN | POLLHUP)) {
            char b[512];
            ssize_t n;
            while ((n = read(io.serial_fd, b, sizeof b)) > 0) {
                serial_bytes(b, (size_t)n);
            }
            if (n == 0) {
                io.serial_fd = -1; /* end of file: the program exited */
            }
        }
    } while (vm_now_s() < end);
}

size_t vm_io_line_count(void)
{
    return io.nlines;
}

const char *vm_io_line(size_t i)
{
    return i < io.nlines ? io.lines[i] : NULL;
}

const char *vm_io_wait_line(size_t *cursor, const char *prefix, double timeout_s)
{
    double end = vm_now_s() + timeout_s;
    size_t plen = strlen(prefix);
    for (;;) {
        for (; *cursor < io.nlines; (*cursor)++) {
            if (strncmp(io.lines[*cursor], prefix, plen) == 0) {
                return io.lines[(*cursor)++];
            }
        }
        if (vm_now_s() > end) {
            return NULL;
        }
        vm_io_pump(0.02);
    }
}

size_t vm_io_frame_count(void)
{
    return io.nframes;
}

const struct vm_frame *vm_io_frame(size_t i)
{
    return i < io.nframes ? &io.frames[i] : NULL;
}

uint64_t vm_io_frames_sent(void)
{
    return io.sent;
}

const char *vm_io_wait_reply(size_t *cursor, const char *prefix, double timeout_s)
{
    double end = vm_now_s() + timeout_s;
    size_t plen = strlen(prefix);
    for (;;) {
        for (; *cursor < io.nreplies; (*cursor)++) {
            if (strncmp(io.replies[*cursor], prefix, plen) == 0) {
                return io.replies[(*cursor)++];
            }
        }
        if (vm_now_s() > end) {
            return NULL;
        }
        vm_io_pump(0.02);
    }
}

int vm_io_can_send(const struct can_frame *cf)
{
    if (write(io.can_fd, cf, sizeof *cf) != (ssize_t)sizeof *cf) {
        return -1;
    }
    io.sent++;
    return 0;
}

int vm_io_can_command(const char *text)
{
    uint8_t msg[223];
    size_t tl = strlen(text);
    if (tl + 2 > sizeof msg) {
        return -1;
    }
    msg[0] = MFR_BYTES_LO;
    msg[1] = MFR_BYTES_HI;
    memcpy(msg + 2, text, tl);
    size_t len = tl + 2;
    uint8_t seq = (uint8_t)(io.tx_seq++ & 7u);
    /* priority 3, PGN 126720 (PDU1: destination in the low byte), our source */
    uint32_t id = CAN_EFF_FLAG | (3u << 26) | ((PGN_COMMAND | VM_DEVICE_ADDR) << 8) | VM_TESTER_ADDR;
    size_t at = 0;
    for (uint8_t n = 0; at < len || n == 0; n++) {
        struct can_frame cf = {.can_id = id, .len = 8};
        memset(cf.data, 0xFF, 8);
        cf.data[0] = (uint8_t)((seq << 5) | n);
        unsigned first = 1;
        if (n == 0) {
            cf.data[1] = (uint8_t)len;
            first = 2;
        }
        for (unsigned i = first; i < 8 && at < len; i++) {
            cf.data[i] = msg[at++];
        }
        if (vm_io_can_send(&cf) != 0) {
            return -1;
        }
    }
    return 0;
}
