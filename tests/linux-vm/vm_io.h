/*
 * vm_io.h — the program under test as a child process (its serial port on a pipe pair:
 * `--serial -`) and everything that comes back from it: serial lines and CAN frames,
 * with NMEA 2000 fast packets of PGN 126720 (the command channel) reassembled.
 */
#ifndef VM_IO_H
#define VM_IO_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#define VM_TESTER_ADDR 0x42u /* our CAN source address */
#define VM_DEVICE_ADDR 0x23u /* the device's default preferred address (ICD §6) */

struct vm_frame {
    double t_s;
    uint32_t id; /* 29 bits */
    uint8_t len;
    uint8_t data[8];
};

struct vm_dut {
    pid_t pid;
    int to_dut;   /* its stdin: serial input */
    int from_dut; /* its stdout: serial output */
};

/* Starts argv (argv[0] the program) with stdin/stdout on pipes, stderr to the console. */
int vm_dut_start(struct vm_dut *d, char *const argv[]);
/* Sends a signal and waits up to timeout_s; returns the wait status, or -1 on timeout. */
int vm_dut_stop(struct vm_dut *d, int sig, double timeout_s);
/* One command line on the serial port: "$<body>*hh\r\n". */
int vm_dut_send(const struct vm_dut *d, const char *body);

/* The capture: can_fd is a raw socket on the device's bus (opened before the device
 * starts, so the address claim is seen). */
void vm_io_attach(int can_fd, const struct vm_dut *d);
/* Reads whatever arrives within timeout_s (serial lines, CAN frames). */
void vm_io_pump(double timeout_s);

/* Serial lines so far (without CR LF), and the first one at or after *cursor starting with
 * prefix within timeout_s (NULL on timeout); *cursor moves past it. */
size_t vm_io_line_count(void);
const char *vm_io_line(size_t i);
const char *vm_io_wait_line(size_t *cursor, const char *prefix, double timeout_s);

/* CAN frames received so far. */
size_t vm_io_frame_count(void);
const struct vm_frame *vm_io_frame(size_t i);
uint64_t vm_io_frames_sent(void);

/* PGN 126720 fast-packet replies from the device to us, as text (manufacturer bytes
 * checked and stripped); wait as for lines. */
const char *vm_io_wait_reply(size_t *cursor, const char *prefix, double timeout_s);
/* One raw frame from us (counted in vm_io_frames_sent). */
struct can_frame;
int vm_io_can_send(const struct can_frame *cf);
/* One command to the device over CAN (PGN 126720, fast packet, addressed). */
int vm_io_can_command(const char *text);

/* NMEA checksum check of a "$body*hh" sentence: 1 good, 0 bad or absent. */
int vm_nmea_checksum_ok(const char *s);
/* Field n (0 = the talker/word after '$') of a sentence into out; 0 if absent. */
int vm_nmea_field(const char *s, int n, char *out, size_t cap);

/* PGN of a 29-bit identifier (PDU1: the destination byte is not part of it). */
uint32_t vm_n2k_pgn(uint32_t id);

#endif
