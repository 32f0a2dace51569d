/*
 * vm_check — the test driver inside the VM (started by /init). Runs the kernel smoke checks,
 * then, when the image holds it, the compass-linux checks; prints one line per check and
 * the result line the host's boot script reads:
 *   VMTEST-RESULT: PASS checks=<n> compass-linux=<ran|absent>
 *   VMTEST-RESULT: FAIL failed=<k> checks=<n> ...
 */
#include "vm_check.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static int checks;
static int failures;

void vm_report(int ok, const char *name, const char *fmt, ...)
{
    checks++;
    if (!ok) {
        failures++;
    }
    printf("VMTEST %s %s: ", ok ? "ok" : "FAIL", name);
    va_list ap;
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
    fflush(stdout);
}

int vm_failures(void)
{
    return failures;
}

double vm_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

int vm_sim_pull(const struct vm_env *env, unsigned line, int high)
{
    char path[256];
    snprintf(path, sizeof path, "%s/sim_gpio%u/pull", env->gpio_sysfs, line);
    FILE *f = fopen(path, "w");
    if (!f) {
        return -1;
    }
    int rc = fputs(high ? "pull-up" : "pull-down", f) < 0 ? -1 : 0;
    if (fclose(f) != 0) {
        rc = -1;
    }
    return rc;
}

static void usage(void)
{
    fprintf(stderr, "usage: vm_check --can IF --gpiochip DEV --gpio-sysfs DIR --i2c DEV "
                    "[--compass-linux PATH] [--require-compass-linux]\n");
}

int main(int argc, char **argv)
{
    struct vm_env env = {0};
    int require_compass = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--require-compass-linux") == 0) {
            require_compass = 1;
            continue;
        }
        if (!v) {
            usage();
            printf("VMTEST-RESULT: FAIL bad arguments\n");
            return 2;
        }
        if (strcmp(a, "--can") == 0) {
            env.can_if = v;
        } else if (strcmp(a, "--gpiochip") == 0) {
            env.gpiochip = v;
        } else if (strcmp(a, "--gpio-sysfs") == 0) {
            env.gpio_sysfs = v;
        } else if (strcmp(a, "--i2c") == 0) {
            env.i2c_dev = v;
        } else if (strcmp(a, "--compass-linux") == 0) {
            env.compass_linux = v;
        } else {
            usage();
            printf("VMTEST-RESULT: FAIL bad argument %s\n", a);
            return 2;
        }
        i++;
    }
    if (!env.can_if || !env.gpiochip || !env.gpio_sysfs || !env.i2c_dev) {
        usage();
        printf("VMTEST-RESULT: FAIL missing arguments\n");
        return 2;
    }
    setvbuf(stdout, NULL, _IOLBF, 0);
    printf("\n"); /* SeaBIOS's escape codes end the console's first line */
    vm_smoke(&env);
    if (env.compass_linux) {
        vm_compass(&env);
    } else if (require_compass) {
        vm_report(0, "compass-linux", "required but not in the image");
    }
    printf("VMTEST-RESULT: %s failed=%d checks=%d compass-linux=%s\n", failures ? "FAIL" : "PASS", failures,
           checks, env.compass_linux ? "ran" : "absent");
    return failures ? 1 : 0;
}
