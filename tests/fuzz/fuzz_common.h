/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* fuzz_common.h - the file API under libFuzzer: the input written to one
 * temporary file of the fuzzer's own, removed at exit. */
#ifndef FUZZ_COMMON_H
#define FUZZ_COMMON_H

#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

static char fuzz_path_[4096];

static void fuzz_cleanup_(void)
{
    if (fuzz_path_[0])
        unlink(fuzz_path_);
}

/* The path of a file holding data[0..size). */
static const char *fuzz_file(const uint8_t *data, size_t size)
{
    FILE *f;
    if (!fuzz_path_[0]) {
        int fd;
        const char *t = getenv("TMPDIR");
        snprintf(fuzz_path_, sizeof fuzz_path_, "%s/er_fuzz_XXXXXX", t && *t ? t : "/tmp");
        fd = mkstemp(fuzz_path_);
        if (fd < 0)
            abort();
        close(fd);
        atexit(fuzz_cleanup_);
    }
    f = fopen(fuzz_path_, "wb");
    if (!f)
        abort();
    if (size && fwrite(data, 1, size, f) != size)
        abort();
    fclose(f);
    return fuzz_path_;
}

#endif
