#include "param_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void set_msg(char *msg, size_t cap, const char *fmt, const char *a, const char *b)
{
    if (msg && cap > 0) {
        snprintf(msg, cap, fmt, a, b);
    }
}

static int split_dir(struct param_file *pf, const char *path)
{
    size_t n = strlen(path);
    if (n == 0 || n >= sizeof pf->path) {
        return -1;
    }
    memcpy(pf->path, path, n + 1);
    snprintf(pf->tmp_path, sizeof pf->tmp_path, "%s.tmp", path);
    const char *slash = strrchr(path, '/');
    if (!slash) {
        memcpy(pf->dir_path, ".", 2);
    } else if (slash == path) {
        memcpy(pf->dir_path, "/", 2);
    } else {
        size_t d = (size_t)(slash - path);
        memcpy(pf->dir_path, path, d);
        pf->dir_path[d] = '\0';
    }
    return 0;
}

enum param_file_open_status param_file_open(struct param_file *pf, const char *path, char *msg,
                                            size_t cap)
{
    memset(pf, 0, sizeof *pf);
    memset(pf->img, 0xFF, sizeof pf->img);
    if (split_dir(pf, path) != 0) {
        set_msg(msg, cap, "parameter file path '%s' is empty or too long%s", path, "");
        return PARAM_FILE_ERROR;
    }
    if (access(pf->dir_path, W_OK | X_OK) != 0) {
        set_msg(msg, cap, "parameter file directory '%s' is not writable: %s", pf->dir_path, strerror(errno));
        return PARAM_FILE_ERROR;
    }
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOENT) {
            return PARAM_FILE_ABSENT;
        }
        set_msg(msg, cap, "cannot open parameter file '%s': %s", path, strerror(errno));
        return PARAM_FILE_ERROR;
    }
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        set_msg(msg, cap, "parameter file '%s' is not a regular file%s", path, "");
        return PARAM_FILE_ERROR;
    }
    if (st.st_size != (off_t)PARAM_FILE_BYTES) {
        close(fd);
        char size[32];
        snprintf(size, sizeof size, "%lld", (long long)st.st_size);
        set_msg(msg, cap, "parameter file '%s' has %s bytes, not 16384: ignored (erased flash), "
                "replaced at the next save", path, size);
        return PARAM_FILE_BAD_SIZE;
    }
    size_t got = 0;
    while (got < sizeof pf->img) {
        ssize_t n = read(fd, pf->img + got, sizeof pf->img - got);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            int e = n < 0 ? errno : EIO;
            close(fd);
            memset(pf->img, 0xFF, sizeof pf->img);
            set_msg(msg, cap, "cannot read parameter file '%s': %s", path, strerror(e));
            return PARAM_FILE_ERROR;
        }
        got += (size_t)n;
    }
    close(fd);
    return PARAM_FILE_LOADED;
}

static int fail(struct param_file *pf, const char *what, const char *path, int fd)
{
    int e = errno;
    if (fd >= 0) {
        close(fd);
    }
    snprintf(pf->last_error, sizeof pf->last_error, "%s '%s': %s", what, path, strerror(e));
    pf->commit_errors++;
    return -1;
}

int param_file_commit(struct param_file *pf, const uint8_t *img)
{
    int fd = open(pf->tmp_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        return fail(pf, "create", pf->tmp_path, -1);
    }
    size_t done = 0;
    while (done < PARAM_FILE_BYTES) {
        ssize_t n = write(fd, img + done, PARAM_FILE_BYTES - done);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            if (n == 0) {
                errno = ENOSPC;
            }
            (void)unlink(pf->tmp_path);
            return fail(pf, "write", pf->tmp_path, fd);
        }
        done += (size_t)n;
    }
    /* The data must be on the disk before the rename makes it the file. */
    if (fsync(fd) != 0) {
        (void)unlink(pf->tmp_path);
        return fail(pf, "fsync", pf->tmp_path, fd);
    }
    if (close(fd) != 0) {
        (void)unlink(pf->tmp_path);
        return fail(pf, "close", pf->tmp_path, -1);
    }
    if (rename(pf->tmp_path, pf->path) != 0) {
        (void)unlink(pf->tmp_path);
        return fail(pf, "rename to", pf->path, -1);
    }
    /* And the rename itself must be on the disk before we report the save done. */
    int dfd = open(pf->dir_path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) {
        return fail(pf, "open directory", pf->dir_path, -1);
    }
    if (fsync(dfd) != 0) {
        return fail(pf, "fsync directory", pf->dir_path, dfd);
    }
    close(dfd);
    pf->commits++;
    return 0;
}

static int in_range(uint32_t addr, size_t len)
{
    return addr <= PARAM_FILE_BYTES && len <= PARAM_FILE_BYTES - addr;
}

int param_file_read(const struct param_file *pf, uint32_t addr, void *buf, size_t len)
{
    if (!in_range(addr, len)) {
        return HAL_EINVAL;
    }
    memcpy(buf, pf->img + addr, len);
    return HAL_OK;
}

int param_file_sync(struct param_file *pf)
{
    if (!pf->dirty) {
        return 0;
    }
    if (param_file_commit(pf, pf->img) != 0) {
        return -1;
    }
    pf->dirty = 0;
    return 0;
}

int param_file_prog(struct param_file *pf, uint32_t addr, const void *buf, size_t len)
{
    if (!in_range(addr, len) || addr % PARAM_FILE_PROG_SIZE || len % PARAM_FILE_PROG_SIZE) {
        return HAL_EINVAL;
    }
    /* NOR: only erased bytes may be programmed (as the STM32L4 refuses otherwise). */
    for (size_t i = 0; i < len; i++) {
        if (pf->img[addr + i] != 0xFFu) {
            return HAL_EPROG;
        }
    }
    memcpy(pf->img + addr, buf, len);
    pf->dirty = 1;
    return HAL_OK;
}

int param_file_erase(struct param_file *pf, uint32_t page)
{
    if (page >= PARAM_FILE_PAGE_COUNT) {
        return HAL_EINVAL;
    }
    memset(pf->img + (size_t)page * PARAM_FILE_PAGE_SIZE, 0xFF, PARAM_FILE_PAGE_SIZE);
    pf->dirty = 1;
    return HAL_OK;
}

struct hal_nv_geometry param_file_geometry(void)
{
    struct hal_nv_geometry g = {PARAM_FILE_PAGE_SIZE, PARAM_FILE_PAGE_COUNT, PARAM_FILE_PROG_SIZE};
    return g;
}
