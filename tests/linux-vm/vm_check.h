/*
 * vm_check.h — the test driver that runs inside the VM: the environment /init made, the
 * check reporting and the parts (kernel smoke checks, compass-linux checks).
 */
#ifndef VM_CHECK_H
#define VM_CHECK_H

#include <stdint.h>

struct vm_env {
    const char *can_if;        /* vcan0 */
    const char *gpiochip;      /* /dev/gpiochipN of the gpio-sim chip */
    const char *gpio_sysfs;    /* /sys/devices/platform/gpio-sim.N/gpiochipN (sim_gpioX/pull) */
    const char *i2c_dev;       /* /dev/i2c-N of i2c-stub */
    const char *compass_linux; /* the program under test, NULL if not in the image */
};

/* GPIO lines of the sim chip and I2C addresses of the stub chips (as /init made them). */
#define VM_MAG_DRDY_LINE 0u
#define VM_ACC_DRDY_LINE 1u
#define VM_MAG_ADDR 0x30u
#define VM_ACC_ADDR 0x1du

/* One check's outcome, printed as "VMTEST ok|FAIL <name>: <detail>" and counted. */
void vm_report(int ok, const char *name, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
int vm_failures(void);

/* Kernel pieces on their own: a CAN frame through vcan, gpio-sim edges through the GPIO
 * character device, an i2c-stub register through i2c-dev. */
void vm_smoke(const struct vm_env *env);

/* compass-linux against those devices (vm_compass.c). */
void vm_compass(const struct vm_env *env);

/* Small helpers shared by the parts. */
int vm_sim_pull(const struct vm_env *env, unsigned line, int high);
double vm_now_s(void);
int vm_can_open(const char *ifname); /* raw CAN socket bound to ifname, or -1 */

#endif
