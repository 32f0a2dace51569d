/*
 * vcan_add IFNAME — creates a virtual CAN interface over rtnetlink (RTM_NEWLINK with link
 * kind "vcan"), what `ip link add IFNAME type vcan` does; busybox's ip has no link kinds.
 * Static, for the test VM's /init.
 */
#include <errno.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

struct request {
    struct nlmsghdr nh;
    struct ifinfomsg ifi;
    char attrs[256];
};

/* Appends one attribute at the end of the message; returns it (for nesting). */
static struct rtattr *put_attr(struct nlmsghdr *nh, size_t cap, unsigned short type, const void *data,
                               size_t len)
{
    size_t at = NLMSG_ALIGN(nh->nlmsg_len);
    size_t need = RTA_LENGTH(len);
    if (at + RTA_ALIGN(need) > cap) {
        return NULL;
    }
    struct rtattr *rta = (struct rtattr *)((char *)nh + at);
    rta->rta_type = type;
    rta->rta_len = (unsigned short)need;
    if (len > 0) {
        memcpy(RTA_DATA(rta), data, len);
    }
    nh->nlmsg_len = (unsigned)(at + RTA_ALIGN(need));
    return rta;
}

int main(int argc, char **argv)
{
    if (argc != 2 || strlen(argv[1]) == 0 || strlen(argv[1]) >= 16) {
        fprintf(stderr, "usage: vcan_add IFNAME\n");
        return 2;
    }
    struct request req;
    memset(&req, 0, sizeof req);
    req.nh.nlmsg_len = NLMSG_LENGTH(sizeof req.ifi);
    req.nh.nlmsg_type = RTM_NEWLINK;
    req.nh.nlmsg_flags = NLM_F_REQUEST | NLM_F_CREATE | NLM_F_EXCL | NLM_F_ACK;
    req.nh.nlmsg_seq = 1;
    req.ifi.ifi_family = AF_UNSPEC;
    const char kind[] = "vcan";
    struct rtattr *linkinfo;
    if (!put_attr(&req.nh, sizeof req, IFLA_IFNAME, argv[1], strlen(argv[1]) + 1) ||
        !(linkinfo = put_attr(&req.nh, sizeof req, IFLA_LINKINFO, NULL, 0)) ||
        !put_attr(&req.nh, sizeof req, IFLA_INFO_KIND, kind, sizeof kind - 1)) {
        fprintf(stderr, "vcan_add: request too long\n");
        return 1;
    }
    linkinfo->rta_len = (unsigned short)((char *)&req + req.nh.nlmsg_len - (char *)linkinfo);

    int fd = socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
    if (fd < 0) {
        perror("vcan_add: socket");
        return 1;
    }
    struct sockaddr_nl kernel = {.nl_family = AF_NETLINK};
    if (sendto(fd, &req, req.nh.nlmsg_len, 0, (struct sockaddr *)&kernel, sizeof kernel) < 0) {
        perror("vcan_add: sendto");
        return 1;
    }
    char buf[4096];
    ssize_t n = recv(fd, buf, sizeof buf, 0);
    close(fd);
    if (n < (ssize_t)NLMSG_LENGTH(sizeof(struct nlmsgerr))) {
        fprintf(stderr, "vcan_add: short netlink answer\n");
        return 1;
    }
    struct nlmsghdr *ans = (struct nlmsghdr *)buf;
    if (ans->nlmsg_type != NLMSG_ERROR) {
        fprintf(stderr, "vcan_add: unexpected netlink answer %u\n", ans->nlmsg_type);
        return 1;
    }
    const struct nlmsgerr *err = NLMSG_DATA(ans);
    if (err->error != 0) {
        fprintf(stderr, "vcan_add: %s: %s\n", argv[1], strerror(-err->error));
        return 1;
    }
    return 0;
}
