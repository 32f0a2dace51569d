#include "socketcan.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

/* The EDP, DP and PF bits (identifier bits 25..16) of a 29-bit NMEA 2000 id. */
#define N2K_PF_MASK (0x3FFu << 16)

static const struct can_filter node_filters[] = {
    {CAN_EFF_FLAG | (0x0EEu << 16), CAN_EFF_FLAG | CAN_RTR_FLAG | N2K_PF_MASK}, /* 60928 claim */
    {CAN_EFF_FLAG | (0x0EAu << 16), CAN_EFF_FLAG | CAN_RTR_FLAG | N2K_PF_MASK}, /* 59904 request */
    {CAN_EFF_FLAG | (0x1EFu << 16), CAN_EFF_FLAG | CAN_RTR_FLAG | N2K_PF_MASK}, /* 126720 command */
};

static int interface_up(int fd, const char *ifname)
{
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    memcpy(ifr.ifr_name, ifname, strnlen(ifname, sizeof ifr.ifr_name - 1u));
    if (ioctl(fd, SIOCGIFFLAGS, &ifr) != 0) {
        return -1;
    }
    return (ifr.ifr_flags & IFF_UP) ? 1 : 0;
}

static int open_socket(struct socketcan *c, char *err, size_t cap)
{
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        snprintf(err, cap, "CAN %s: socket(PF_CAN, CAN_RAW): %s%s", c->ifname, strerror(errno),
                 errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT ? " (kernel without can/can-raw)" : "");
        return -1;
    }
    unsigned idx = if_nametoindex(c->ifname);
    if (idx == 0) {
        snprintf(err, cap, "CAN interface %s: %s", c->ifname, strerror(errno));
        close(fd);
        return -1;
    }
    can_err_mask_t err_mask = CAN_ERR_MASK; /* every class: the status needs bus-off, restart,
                                             * controller state and counters */
    int one = 1;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, node_filters, sizeof node_filters) != 0 ||
        setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0 ||
        setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) {
        snprintf(err, cap, "CAN %s: socket options: %s", c->ifname, strerror(errno));
        close(fd);
        return -1;
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        snprintf(err, cap, "CAN %s: bind: %s", c->ifname, strerror(errno));
        close(fd);
        return -1;
    }
    if (interface_up(fd, c->ifname) == 0) {
        snprintf(err, cap, "CAN interface %s is down (ip link set %s up)", c->ifname, c->ifname);
        close(fd);
        errno = ENETDOWN;
        return -1;
    }
    c->fd = fd;
    c->ovfl_socket = 0;
    return 0;
}

int socketcan_open(struct socketcan *c, const char *ifname, char *err, size_t cap)
{
    memset(c, 0, sizeof *c);
    c->fd = -1;
    if (strlen(ifname) >= IFNAMSIZ || strlen(ifname) >= sizeof c->ifname) {
        snprintf(err, cap, "CAN interface name '%s' is too long", ifname);
        return -1;
    }
    snprintf(c->ifname, sizeof c->ifname, "%s", ifname);
    if (open_socket(c, err, cap) != 0) {
        if (errno != ENETDOWN) {
            return -1;
        }
        /* The interface exists but is down: come up with it later. */
        fprintf(stderr, "compass-linux: %s; retrying every second\n", err);
        c->next_retry_us = 0;
    }
    return 0;
}

void socketcan_close(struct socketcan *c)
{
    if (c->fd >= 0) {
        close(c->fd);
    }
    c->fd = -1;
}

int socketcan_fd(const struct socketcan *c)
{
    return c->fd;
}

static void go_down(struct socketcan *c, uint64_t now_us)
{
    c->ovfl_base += c->ovfl_socket;
    c->ovfl_socket = 0;
    socketcan_close(c);
    c->down_events++;
    c->next_retry_us = now_us + SOCKETCAN_RETRY_US;
}

void socketcan_maintain(struct socketcan *c, uint64_t now_us)
{
    if (c->fd >= 0 || now_us < c->next_retry_us) {
        return;
    }
    char err[160];
    if (open_socket(c, err, sizeof err) == 0) {
        c->reconnects++;
        fprintf(stderr, "compass-linux: CAN %s: reconnected\n", c->ifname);
    } else {
        c->next_retry_us = now_us + SOCKETCAN_RETRY_US;
    }
}

void socketcan_apply_error(struct hal_can_status *st, uint32_t can_id, const uint8_t data[8])
{
    if (can_id & CAN_ERR_BUSOFF) {
        if (!st->bus_off) {
            st->bus_off_events++;
        }
        st->bus_off = 1;
    }
    if (can_id & CAN_ERR_RESTARTED) {
        st->bus_off = 0;
        st->error_passive = 0;
    }
    if (can_id & CAN_ERR_CRTL) {
        if (data[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
            st->error_passive = 1;
        }
        if (data[1] & CAN_ERR_CRTL_ACTIVE) {
            st->error_passive = 0;
        }
        if (data[1] & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) {
            st->rx_overruns++;
        }
    }
    if (can_id & CAN_ERR_CNT) {
        st->tx_errors = data[6];
        st->rx_errors = data[7];
    }
}

static int fatal_errno(int e)
{
    return e == ENETDOWN || e == ENODEV || e == ENXIO;
}

int socketcan_recv(struct socketcan *c, struct hal_can_frame *out, uint64_t now_us)
{
    while (c->fd >= 0) {
        struct can_frame cf;
        struct iovec iov = {.iov_base = &cf, .iov_len = sizeof cf};
        union {
            char buf[CMSG_SPACE(sizeof(uint32_t))];
            struct cmsghdr align;
        } ctl;
        struct msghdr msg;
        memset(&msg, 0, sizeof msg);
        msg.msg_iov = &iov;
        msg.msg_iovlen = 1;
        msg.msg_control = ctl.buf;
        msg.msg_controllen = sizeof ctl.buf;
        ssize_t n = recvmsg(c->fd, &msg, 0);
        if (n < 0) {
            if (errno == EAGAIN || errno == EINTR) {
                return 0;
            }
            if (fatal_errno(errno)) {
                fprintf(stderr, "compass-linux: CAN %s: %s; reconnecting\n", c->ifname, strerror(errno));
                go_down(c, now_us);
            }
            return 0;
        }
        for (struct cmsghdr *cm = CMSG_FIRSTHDR(&msg); cm; cm = CMSG_NXTHDR(&msg, cm)) {
            if (cm->cmsg_level == SOL_SOCKET && cm->cmsg_type == SO_RXQ_OVFL) {
                memcpy(&c->ovfl_socket, CMSG_DATA(cm), sizeof c->ovfl_socket);
            }
        }
        if ((size_t)n != sizeof cf) {
            continue; /* not a classic frame */
        }
        if (cf.can_id & CAN_ERR_FLAG) {
            c->error_frames++;
            uint8_t d[8] = {0};
            memcpy(d, cf.data, cf.len < 8 ? cf.len : 8);
            socketcan_apply_error(&c->st, cf.can_id, d);
            continue;
        }
        if ((cf.can_id & CAN_RTR_FLAG) || !(cf.can_id & CAN_EFF_FLAG) || cf.len > 8) {
            continue; /* the filters pass none of these; keep the node's input clean anyway */
        }
        out->id = cf.can_id & CAN_EFF_MASK;
        out->extended = 1;
        out->len = cf.len;
        memcpy(out->data, cf.data, cf.len);
        return 1;
    }
    return 0;
}

int socketcan_send(struct socketcan *c, const struct hal_can_frame *f, uint64_t now_us)
{
    if (f->len > 8) {
        return HAL_EINVAL;
    }
    if (c->fd < 0) {
        c->st.tx_queue_full++;
        return HAL_EAGAIN;
    }
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->extended ? (f->id & CAN_EFF_MASK) | CAN_EFF_FLAG : f->id & CAN_SFF_MASK;
    cf.len = f->len;
    memcpy(cf.data, f->data, f->len);
    ssize_t n = write(c->fd, &cf, sizeof cf);
    if (n == (ssize_t)sizeof cf) {
        return HAL_OK;
    }
    if (n < 0 && fatal_errno(errno)) {
        fprintf(stderr, "compass-linux: CAN %s: %s; reconnecting\n", c->ifname, strerror(errno));
        go_down(c, now_us);
    }
    /* ENOBUFS: the interface's transmit queue is full (txqueuelen), or EAGAIN. */
    c->st.tx_queue_full++;
    return HAL_EAGAIN;
}

void socketcan_status(const struct socketcan *c, struct hal_can_status *out)
{
    *out = c->st;
    out->rx_overruns += c->ovfl_base + c->ovfl_socket;
    if (c->fd < 0) {
        out->bus_off = 1; /* interface down: as good as off the bus */
    }
}
