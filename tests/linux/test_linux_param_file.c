/*
 * The parameter file: NOR rules (erase to 0xFF, program only erased 8-byte units), the
 * firmware's record store on top of it surviving a restart (a new process reading the
 * file), the atomic replacement (nothing reaches the file before a sync, no temporary left,
 * a failed write leaves the file as it was and is retried), and what is read being
 * validated (size; records through the store's CRCs).
 */
#include <errno.h>
#include <fcntl.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "firmware/param_store.h"
#include "param_file.h"

static char g_dir[256];
static char g_path[300];
static struct param_file g_pf;

static int nv_read(void *ctx, uint32_t a, void *b, size_t n) { return param_file_read(ctx, a, b, n); }
static int nv_prog(void *ctx, uint32_t a, const void *b, size_t n) { return param_file_prog(ctx, a, b, n); }
static int nv_erase(void *ctx, uint32_t p) { return param_file_erase(ctx, p); }

static struct hal hal_over(struct param_file *pf)
{
    struct hal h;
    memset(&h, 0, sizeof h);
    h.ctx = pf;
    h.nv = param_file_geometry();
    h.nv_read = nv_read;
    h.nv_prog = nv_prog;
    h.nv_erase = nv_erase;
    return h;
}

static int setup(void **state)
{
    (void)state;
    snprintf(g_dir, sizeof g_dir, "/tmp/test_param_file.XXXXXX");
    assert_non_null(mkdtemp(g_dir));
    snprintf(g_path, sizeof g_path, "%s/params.bin", g_dir);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
    return system(cmd) == 0 ? 0 : -1;
}

static long file_size(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 ? (long)st.st_size : -1;
}

static void absent_file_is_erased_flash_and_not_created(void **state)
{
    (void)state;
    char msg[300];
    assert_int_equal(param_file_open(&g_pf, g_path, msg, sizeof msg), PARAM_FILE_ABSENT);
    for (size_t i = 0; i < PARAM_FILE_BYTES; i++) {
        assert_int_equal(g_pf.img[i], 0xFF);
    }
    assert_int_equal(file_size(g_path), -1);
    struct hal h = hal_over(&g_pf);
    uint8_t payload[40];
    assert_int_equal(param_store_load(&h, PARAM_AREA_CONFIG, 7, 1, payload, sizeof payload), PARAM_BLANK);
}

static void nor_rules(void **state)
{
    (void)state;
    char msg[300];
    param_file_open(&g_pf, g_path, msg, sizeof msg);
    uint8_t a[8] = {0x12, 0x34, 0x56, 0x78, 0x9A, 0xBC, 0xDE, 0xF0};
    assert_int_equal(param_file_prog(&g_pf, 16, a, 8), HAL_OK);
    assert_int_equal(file_size(g_path), -1); /* nothing on disk before the sync */
    assert_int_equal(param_file_sync(&g_pf), 0);
    assert_int_equal(file_size(g_path), (long)PARAM_FILE_BYTES);
    assert_int_equal(g_pf.commits, 1);
    assert_int_equal(param_file_sync(&g_pf), 0); /* clean: no rewrite */
    assert_int_equal(g_pf.commits, 1);
    /* A programmed unit cannot be programmed again, even to clear more bits. */
    uint8_t zero[8] = {0};
    assert_int_equal(param_file_prog(&g_pf, 16, zero, 8), HAL_EPROG);
    assert_int_equal(param_file_prog(&g_pf, 12, a, 8), HAL_EINVAL); /* misaligned */
    assert_int_equal(param_file_prog(&g_pf, 16, a, 4), HAL_EINVAL);
    assert_int_equal(param_file_prog(&g_pf, PARAM_FILE_BYTES - 8u, a, 16), HAL_EINVAL);
    assert_int_equal(param_file_erase(&g_pf, PARAM_FILE_PAGE_COUNT), HAL_EINVAL);
    uint8_t back[8];
    assert_int_equal(param_file_read(&g_pf, 16, back, 8), HAL_OK);
    assert_memory_equal(back, a, 8);
    /* Erase gives 0xFF over exactly one page. */
    assert_int_equal(param_file_prog(&g_pf, PARAM_FILE_PAGE_SIZE, a, 8), HAL_OK);
    assert_int_equal(param_file_erase(&g_pf, 0), HAL_OK);
    assert_int_equal(param_file_read(&g_pf, 16, back, 8), HAL_OK);
    for (int i = 0; i < 8; i++) {
        assert_int_equal(back[i], 0xFF);
    }
    assert_int_equal(param_file_read(&g_pf, PARAM_FILE_PAGE_SIZE, back, 8), HAL_OK);
    assert_memory_equal(back, a, 8);
    char tmp[320];
    snprintf(tmp, sizeof tmp, "%s.tmp", g_path);
    assert_int_equal(file_size(tmp), -1); /* renamed away every time */
}

static void records_survive_a_restart(void **state)
{
    (void)state;
    char msg[300];
    param_file_open(&g_pf, g_path, msg, sizeof msg);
    struct hal h = hal_over(&g_pf);
    uint8_t rec1[40], rec2[40], got[40];
    for (int i = 0; i < 40; i++) {
        rec1[i] = (uint8_t)i;
        rec2[i] = (uint8_t)(200 - i);
    }
    assert_int_equal(param_store_save(&h, PARAM_AREA_CONFIG, 7, 1, rec1, sizeof rec1), HAL_OK);
    assert_int_equal(param_store_save(&h, PARAM_AREA_CONFIG, 7, 1, rec2, sizeof rec2), HAL_OK);
    assert_int_equal(param_file_sync(&g_pf), 0);

    static struct param_file fresh; /* another process, later */
    assert_int_equal(param_file_open(&fresh, g_path, msg, sizeof msg), PARAM_FILE_LOADED);
    struct hal h2 = hal_over(&fresh);
    assert_int_equal(param_store_load(&h2, PARAM_AREA_CONFIG, 7, 1, got, sizeof got), PARAM_LOADED);
    assert_memory_equal(got, rec2, sizeof rec2);
    /* Another area is untouched. */
    assert_int_equal(param_store_load(&h2, PARAM_AREA_ONSITE, 7, 1, got, sizeof got), PARAM_BLANK);

    /* A flipped bit in the newest record's payload: its CRC fails and the older one loads. */
    uint8_t *hit = memmem(fresh.img, PARAM_FILE_BYTES, rec2, sizeof rec2);
    assert_non_null(hit);
    long off = (long)(hit - fresh.img) + 5;
    int fd = open(g_path, O_RDWR);
    uint8_t b = (uint8_t)(rec2[5] ^ 0x10u);
    assert_true(pwrite(fd, &b, 1, off) == 1);
    close(fd);
    static struct param_file third;
    assert_int_equal(param_file_open(&third, g_path, msg, sizeof msg), PARAM_FILE_LOADED);
    struct hal h3 = hal_over(&third);
    assert_int_equal(param_store_load(&h3, PARAM_AREA_CONFIG, 7, 1, got, sizeof got), PARAM_LOADED);
    assert_memory_equal(got, rec1, sizeof rec1);
}

static void bad_size_is_ignored_until_the_next_save(void **state)
{
    (void)state;
    FILE *f = fopen(g_path, "wb");
    fputs("not a flash image", f);
    fclose(f);
    char msg[300];
    assert_int_equal(param_file_open(&g_pf, g_path, msg, sizeof msg), PARAM_FILE_BAD_SIZE);
    assert_non_null(strstr(msg, "17 bytes"));
    assert_int_equal(file_size(g_path), 17); /* left for inspection */
    struct hal h = hal_over(&g_pf);
    uint8_t rec[24] = {1, 2, 3};
    assert_int_equal(param_store_save(&h, PARAM_AREA_ONSITE, 3, 2, rec, sizeof rec), HAL_OK);
    assert_int_equal(file_size(g_path), 17);
    assert_int_equal(param_file_sync(&g_pf), 0);
    assert_int_equal(file_size(g_path), (long)PARAM_FILE_BYTES);
}

static void failed_write_keeps_the_old_file_and_retries(void **state)
{
    (void)state;
    char msg[300];
    param_file_open(&g_pf, g_path, msg, sizeof msg);
    uint8_t a[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    assert_int_equal(param_file_prog(&g_pf, 0, a, 8), HAL_OK);
    assert_int_equal(param_file_sync(&g_pf), 0);
    static uint8_t before[PARAM_FILE_BYTES];
    memcpy(before, g_pf.img, sizeof before);
    /* The temporary cannot be created (a directory is in its way). */
    char tmp[320];
    snprintf(tmp, sizeof tmp, "%s.tmp", g_path);
    assert_int_equal(mkdir(tmp, 0700), 0);
    assert_int_equal(param_file_prog(&g_pf, 8, a, 8), HAL_OK);
    assert_int_equal(param_file_sync(&g_pf), -1);
    assert_non_null(strstr(g_pf.last_error, ".tmp"));
    assert_int_equal(g_pf.dirty, 1);
    static struct param_file fresh;
    assert_int_equal(param_file_open(&fresh, g_path, msg, sizeof msg), PARAM_FILE_LOADED);
    assert_memory_equal(fresh.img, before, PARAM_FILE_BYTES); /* the old file, whole */
    rmdir(tmp);
    assert_int_equal(param_file_sync(&g_pf), 0);
    assert_int_equal(g_pf.dirty, 0);
    assert_int_equal(param_file_open(&fresh, g_path, msg, sizeof msg), PARAM_FILE_LOADED);
    assert_memory_equal(fresh.img, g_pf.img, PARAM_FILE_BYTES);
}

static void unusable_directory_is_refused_at_open(void **state)
{
    (void)state;
    char msg[300];
    assert_int_equal(param_file_open(&g_pf, "/nonexistent-dir-9/params.bin", msg, sizeof msg), PARAM_FILE_ERROR);
    assert_non_null(strstr(msg, "/nonexistent-dir-9"));
    assert_int_equal(param_file_open(&g_pf, g_dir, msg, sizeof msg), PARAM_FILE_ERROR); /* a directory */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(absent_file_is_erased_flash_and_not_created, setup, teardown),
        cmocka_unit_test_setup_teardown(nor_rules, setup, teardown),
        cmocka_unit_test_setup_teardown(records_survive_a_restart, setup, teardown),
        cmocka_unit_test_setup_teardown(bad_size_is_ignored_until_the_next_save, setup, teardown),
        cmocka_unit_test_setup_teardown(failed_write_keeps_the_old_file_and_retries, setup, teardown),
        cmocka_unit_test_setup_teardown(unusable_directory_is_refused_at_open, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
