/*
 * param_file.h — the parameter flash of compass-linux as a file: a 16 KiB image with the
 * geometry and NOR semantics of the STM32L431's parameter pages (8 pages of 2 KiB, erase to
 * 0xFF, programming 8-byte units that must be erased and only clears bits), so the
 * firmware's record store (firmware/param_store.c) runs on it unchanged. It is the same
 * byte image as compass-sim's --state file.
 *
 * Erase and program change the image in memory; param_file_sync() then replaces the whole
 * file atomically: the new image goes to "<path>.tmp" in the same directory, is fsync'ed,
 * renamed over <path>, and the directory is fsync'ed. compass-linux syncs after every pass
 * of the main loop, before the pass's serial output leaves, so a whole SAVE (erase, header,
 * payload, commit word) reaches the file as one replacement and its ACK is sent only once it
 * is on the disk. A crash (kill -9, power loss) at any moment leaves the file holding the
 * image before or after the save, never a mix; beneath that, the record store's two pages
 * keep the old record valid until the new one is complete.
 */
#ifndef PARAM_FILE_H
#define PARAM_FILE_H

#include <stddef.h>
#include <stdint.h>

#include "hal/hal.h"

#define PARAM_FILE_PAGE_SIZE 2048u
#define PARAM_FILE_PAGE_COUNT 8u
#define PARAM_FILE_PROG_SIZE 8u
#define PARAM_FILE_BYTES ((size_t)PARAM_FILE_PAGE_SIZE * PARAM_FILE_PAGE_COUNT)

struct param_file {
    char path[1024];
    char tmp_path[1040];
    char dir_path[1024];
    uint8_t img[PARAM_FILE_BYTES];
    int dirty;             /* the image differs from the file */
    uint32_t commits;      /* atomic file replacements done */
    uint32_t commit_errors;
    char last_error[1280]; /* why the last commit failed (holds a whole path) */
};

enum param_file_open_status {
    PARAM_FILE_LOADED = 0,   /* a 16 KiB image was read */
    PARAM_FILE_ABSENT = 1,   /* no file yet: erased flash; created at the first save */
    PARAM_FILE_BAD_SIZE = 2, /* wrong size: ignored (erased flash), replaced at the first save */
    PARAM_FILE_ERROR = -1,   /* cannot read it, or its directory is not writable */
};

/* Open (not create) the image at path. msg (cap bytes) says what happened for anything but
 * PARAM_FILE_LOADED / ABSENT. */
enum param_file_open_status param_file_open(struct param_file *pf, const char *path, char *msg,
                                            size_t cap);

/* The hal.h parameter flash operations (nv_read, nv_prog, nv_erase) over the image, with
 * the flash's return codes. */
int param_file_read(const struct param_file *pf, uint32_t addr, void *buf, size_t len);
int param_file_prog(struct param_file *pf, uint32_t addr, const void *buf, size_t len);
int param_file_erase(struct param_file *pf, uint32_t page);
/* The geometry for hal.nv. */
struct hal_nv_geometry param_file_geometry(void);

/* Write the image to the file if it changed. Returns 0, or -1 with pf->last_error set (the
 * image stays dirty; call again later). */
int param_file_sync(struct param_file *pf);

/* Replace the file with img atomically (temp file, fsync, rename, directory fsync).
 * Returns 0, or -1 with pf->last_error set. */
int param_file_commit(struct param_file *pf, const uint8_t *img);

#endif
