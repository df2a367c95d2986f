/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* fuzz_png - the PNG reader on any bytes (their chunks' CRCs made right):
 * an image or one error, never a crash, a leak or undefined behaviour. */
#include "fuzz_common.h"

#include <string.h>
#include <zlib.h>

#include "er_png.h"

/* The CRC of every whole chunk made right (of a copy), so that mutations of
 * a chunk's contents reach the decoder instead of stopping at libpng's CRC
 * check; chunk boundaries as the lengths say, the signature untouched. */
static uint8_t *fix_crcs(const uint8_t *data, size_t size)
{
    uint8_t *d = malloc(size ? size : 1);
    size_t at = 8;
    if (!d)
        abort();
    memcpy(d, data, size);
    while (at + 12 <= size) {
        const uint32_t len = (uint32_t)d[at] << 24 | (uint32_t)d[at + 1] << 16 |
                             (uint32_t)d[at + 2] << 8 | d[at + 3];
        uLong crc;
        if (len > size - at - 12)
            break;
        crc = crc32(0L, d + at + 4, (uInt)(len + 4));
        d[at + 8 + len] = (uint8_t)(crc >> 24);
        d[at + 9 + len] = (uint8_t)(crc >> 16);
        d[at + 10 + len] = (uint8_t)(crc >> 8);
        d[at + 11 + len] = (uint8_t)crc;
        at += 12 + (size_t)len;
    }
    return d;
}

/* 1 when a chunk declares more than ER_PNG_MAX_CHUNK bytes (walking the
 * chunks as the lengths say, up to the first that runs past the end).  The
 * fuzz build's libpng is upstream 1.6.39, without Debian's security patches:
 * it allocates such a chunk in full (1.9 GB for an sCAL of 84 bytes) where
 * the system's libpng, which the programs link, refuses it; those files are
 * left to tests/test_robustness.py, which gives them to the programs. */
static int declares_a_huge_chunk(const uint8_t *d, size_t size)
{
    size_t at = 8;
    while (at + 8 <= size) {
        const uint32_t len = (uint32_t)d[at] << 24 | (uint32_t)d[at + 1] << 16 |
                             (uint32_t)d[at + 2] << 8 | d[at + 3];
        if (len > ER_PNG_MAX_CHUNK)
            return 1;
        if (len > size - at - 8)
            return 0;
        at += 12 + (size_t)len;
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    er_image *im = NULL;
    er_error err;
    int w, h;
    uint8_t *fixed;
    const char *p;
    if (declares_a_huge_chunk(data, size))
        return 0;
    fixed = fix_crcs(data, size);
    p = fuzz_file(fixed, size);
    free(fixed);
    /* a valid header of a huge image: decoding one costs seconds, not new
     * paths (its rows are the small ones' rows); up to 25 Mpx is decoded */
    if (er_png_read_size(&w, &h, p, &err) == ER_OK && (double)w * h > 25e6)
        return 0;
    if (er_png_read(&im, p, &err) == ER_OK) {
        if (!im || im->w < 1 || im->h < 1 || (im->c != 1 && im->c != 3))
            abort();
        er_image_delete(im);
    }
    return 0;
}
