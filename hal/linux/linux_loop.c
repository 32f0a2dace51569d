#include "linux_loop.h"

#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <unistd.h>

/* Even with data-ready lines or a replay, wake at least this often: the sensor board's
 * missing-edge detection, CAN reconnects and the node's timers run from app_poll. */
#define HOUSEKEEPING_US 10000u

/* A parameter file that could not be written is retried this often. */
#define PARAM_RETRY_US 1000000u

struct loop {
    int sig_fd, timer_fd;
    uint64_t param_retry_us;
    uint64_t serial_retry_us; /* a tty/pty that hung up is read again from then on */
    uint64_t period_us; /* polling tick (chips without data-ready) */
    uint64_t next_tick_us;
    uint64_t last_row_us;  /* replay: device time of the last row delivered */
    int job_at_row;        /* replay: a solve job was running after that row's pass */
};

/* A solve job (CAL,END, FACTORY,END) is stepped once per main-loop pass. The board's loop
 * also wakes every millisecond (SysTick); compass-sim gives a job that was running at the
 * last row one pass per millisecond of the gap before the next (at least one). A replay
 * here does the same, so its sentences stay those of compass-sim. */
#define JOB_PASS_US 1000u
static void job_passes_before_row(struct app *app, struct linux_hal *lh, const struct loop *l, uint64_t row_us)
{
    if (!l->job_at_row) {
        return;
    }
    uint64_t gap = row_us > l->last_row_us ? row_us - l->last_row_us : 0u;
    uint64_t passes = gap / JOB_PASS_US;
    for (uint64_t k = 0; (k < passes || k == 0u) && app_solve_busy(app); k++) {
        lh->replay_budget = 0; /* a pass without a sample */
        app_poll(app);
    }
}

static int setup_signals(struct loop *l)
{
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    if (sigprocmask(SIG_BLOCK, &set, NULL) != 0) {
        return -1;
    }
    signal(SIGPIPE, SIG_IGN); /* a closed stdout is a write error, not a silent death */
    l->sig_fd = signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
    return l->sig_fd < 0 ? -1 : 0;
}

/* Arm the timer for device time t_us (absolute CLOCK_MONOTONIC). */
static void arm_at(struct loop *l, const struct linux_hal *lh, uint64_t t_us)
{
    struct itimerspec its;
    memset(&its, 0, sizeof its);
    its.it_value = linux_clock_wall_at(&lh->clock, t_us);
    if (its.it_value.tv_sec == 0 && its.it_value.tv_nsec == 0) {
        its.it_value.tv_nsec = 1;
    }
    (void)timerfd_settime(l->timer_fd, TFD_TIMER_ABSTIME, &its, NULL);
}

static uint64_t next_wake_us(struct loop *l, struct linux_hal *lh, uint64_t now)
{
    uint64_t wake = now + HOUSEKEEPING_US;
    if (lh->replay_on && replay_source_pending(&lh->replay)) {
        uint64_t due = replay_source_due_us(&lh->replay);
        if (due < wake) {
            wake = due;
        }
    }
    if (l->period_us && l->next_tick_us < wake) {
        wake = l->next_tick_us;
    }
    return wake;
}

int linux_loop_run(struct app *app, struct linux_hal *lh, const struct linux_options *o)
{
    struct loop l;
    memset(&l, 0, sizeof l);
    if (setup_signals(&l) != 0) {
        fprintf(stderr, "compass-linux: signalfd: %s\n", strerror(errno));
        return LINUX_EXIT_RUNTIME;
    }
    l.timer_fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    if (l.timer_fd < 0) {
        fprintf(stderr, "compass-linux: timerfd: %s\n", strerror(errno));
        close(l.sig_fd);
        return LINUX_EXIT_RUNTIME;
    }
    if (!lh->replay_on && (lh->poll_mag || lh->poll_acc)) {
        l.period_us = (uint64_t)(1e6 / o->rate_hz);
        l.next_tick_us = linux_clock_now_us(&lh->clock);
    }

    int status = LINUX_EXIT_OK;
    char err[300];
    for (;;) {
        uint64_t now = linux_clock_now_us(&lh->clock);
        if (l.period_us && now >= l.next_tick_us) {
            linux_hal_poll_tick(lh);
            l.next_tick_us += l.period_us;
            if (l.next_tick_us <= now) {
                l.next_tick_us = now + l.period_us; /* late: no burst of ticks */
            }
        }
        if (lh->can_on) {
            socketcan_maintain(&lh->can, now);
        }
        /* A pty whose other side went away (EIO) may get a new one: look again every
         * second. stdin at end of file stays closed. */
        if (lh->serial.rx_closed && lh->serial.owns_fd) {
            if (l.serial_retry_us == 0) {
                l.serial_retry_us = now + 1000000u;
            } else if (now >= l.serial_retry_us) {
                lh->serial.rx_closed = 0;
                l.serial_retry_us = 0;
            }
        }
        /* One pass per due replay row, with the serial input read before each: a row meets
         * the commands that came before it, as compass-sim delivers script lines between
         * samples (a late wake-up still cannot tell which came first). */
        do {
            int row_due = lh->replay_on && replay_source_pending(&lh->replay) &&
                          replay_source_due_us(&lh->replay) <= linux_clock_now_us(&lh->clock);
            uint64_t row_us = row_due ? replay_source_due_us(&lh->replay) : 0u;
            if (row_due) {
                job_passes_before_row(app, lh, &l, row_us);
            }
            lh->replay_budget = 1;
            app_poll(app);
            if (row_due) {
                l.last_row_us = row_us;
                l.job_at_row = app_solve_busy(app);
            }
            if (lh->replay_on) {
                (void)serial_port_fill(&lh->serial);
            }
        } while (lh->replay_on && replay_source_pending(&lh->replay) &&
                 replay_source_due_us(&lh->replay) <= linux_clock_now_us(&lh->clock));
        /* The pass's parameter writes (a whole SAVE) go to the file as one atomic
         * replacement, before its ACK leaves on the serial port. */
        if (lh->params.dirty && linux_clock_now_us(&lh->clock) >= l.param_retry_us &&
            param_file_sync(&lh->params) != 0) {
            fprintf(stderr, "compass-linux: parameter file not written (retrying every second): %s\n",
                    lh->params.last_error);
            l.param_retry_us = linux_clock_now_us(&lh->clock) + PARAM_RETRY_US;
        }
        if (serial_port_flush(&lh->serial, err, sizeof err) != 0) {
            fprintf(stderr, "compass-linux: %s\n", err);
            status = LINUX_EXIT_RUNTIME;
            break;
        }
        if (lh->replay_on && !replay_source_pending(&lh->replay)) {
            break; /* end of the log: the run is over, as compass-sim's */
        }

        struct pollfd p[6];
        int n = 0;
        p[n++] = (struct pollfd){.fd = l.sig_fd, .events = POLLIN};
        p[n++] = (struct pollfd){.fd = l.timer_fd, .events = POLLIN};
        int serial_rx = -1, serial_tx = -1, can_i = -1, gpio_i = -1;
        short tx_events = lh->serial.tx_count > 0 ? POLLOUT : 0;
        if (!lh->serial.rx_closed && lh->serial.rx_count < SERIAL_RX_RING) {
            serial_rx = n;
            p[n++] = (struct pollfd){.fd = lh->serial.rx_fd,
                                     .events = (short)(POLLIN | (lh->serial.rx_fd == lh->serial.tx_fd ? tx_events : 0))};
        }
        if (tx_events && (serial_rx < 0 || lh->serial.tx_fd != lh->serial.rx_fd)) {
            serial_tx = n;
            p[n++] = (struct pollfd){.fd = lh->serial.tx_fd, .events = POLLOUT};
        }
        if (lh->can_on && socketcan_fd(&lh->can) >= 0) {
            can_i = n;
            p[n++] = (struct pollfd){.fd = socketcan_fd(&lh->can), .events = POLLIN};
        }
        if (gpio_drdy_fd(&lh->gpio) >= 0) {
            gpio_i = n;
            p[n++] = (struct pollfd){.fd = gpio_drdy_fd(&lh->gpio), .events = POLLIN};
        }
        uint64_t wake = next_wake_us(&l, lh, linux_clock_now_us(&lh->clock));
        if (!lh->replay_on && app_solve_busy(app)) {
            /* Live: a running job gets the board's millisecond passes. */
            uint64_t soon = linux_clock_now_us(&lh->clock) + JOB_PASS_US;
            wake = soon < wake ? soon : wake;
        }
        arm_at(&l, lh, wake);
        if (poll(p, (nfds_t)n, -1) < 0) {
            if (errno == EINTR) {
                continue;
            }
            fprintf(stderr, "compass-linux: poll: %s\n", strerror(errno));
            status = LINUX_EXIT_RUNTIME;
            break;
        }
        if (p[0].revents & POLLIN) {
            struct signalfd_siginfo si;
            if (read(l.sig_fd, &si, sizeof si) == (ssize_t)sizeof si) {
                fprintf(stderr, "compass-linux: %s: stopping\n", strsignal((int)si.ssi_signo));
                break;
            }
        }
        if (p[1].revents & POLLIN) {
            uint64_t expirations;
            (void)!read(l.timer_fd, &expirations, sizeof expirations);
        }
        if (serial_rx >= 0 && (p[serial_rx].revents & (POLLIN | POLLHUP | POLLERR))) {
            (void)serial_port_fill(&lh->serial);
        }
        (void)serial_tx;
        (void)can_i; /* frames are read by the node in app_poll (hal.can_recv) */
        if (gpio_i >= 0 && (p[gpio_i].revents & POLLIN)) {
            linux_hal_gpio_events(lh);
        }
    }
    if (param_file_sync(&lh->params) != 0) {
        fprintf(stderr, "compass-linux: parameter file not written at exit: %s\n", lh->params.last_error);
        status = status == LINUX_EXIT_OK ? LINUX_EXIT_RUNTIME : status;
    }
    serial_port_drain(&lh->serial, 1000);
    close(l.timer_fd);
    close(l.sig_fd);
    return status;
}
