/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_png.c - see er_png.h */
#define _POSIX_C_SOURCE 200809L
#include "er_png.h"

#include <errno.h>
#include <png.h>
#include <stdlib.h>
#include <string.h>

#include "er_io.h"

/* libpng reports errors through a longjmp; the message is kept here. */
typedef struct {
    char msg[256];
} png_ctx;

static void on_error(png_structp png, png_const_charp msg)
{
    png_ctx *ctx = png_get_error_ptr(png);
    strncpy(ctx->msg, msg, sizeof ctx->msg - 1);
    ctx->msg[sizeof ctx->msg - 1] = '\0';
    png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

static FILE *open_png(const char *path, er_error *err)
{
    unsigned char sig[8];
    FILE *f = er_open_regular(path, err);
    if (!f)
        return NULL;
    if (fread(sig, 1, 8, f) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
        fclose(f);
        er_fail(err, ER_ERR, "%s: not a PNG file", path);
        return NULL;
    }
    return f;
}

/* Read up to the header.  Returns the libpng structures or NULL. */
static int begin_read(FILE *f, png_structp *png, png_infop *info, png_ctx *ctx,
                      const char *path, er_error *err)
{
    ctx->msg[0] = '\0';
    *png = png_create_read_struct(PNG_LIBPNG_VER_STRING, ctx, on_error, on_warning);
    *info = *png ? png_create_info_struct(*png) : NULL;
    if (!*png || !*info) {
        png_destroy_read_struct(png, info, NULL);
        return er_fail(err, ER_ERR_ALLOC, "%s: out of memory", path);
    }
    /* Our own limit is checked below; lift libpng's (1e6 columns). */
    png_set_user_limits(*png, 0x7fffffff, 0x7fffffff);
    /* but cap what an ancillary chunk may allocate (libpng's default is no
     * limit: an 84-byte file declaring a 1.9 GB iTXt chunk allocated 1.9 GB),
     * and the number of such chunks */
    png_set_chunk_malloc_max(*png, (png_alloc_size_t)ER_PNG_MAX_CHUNK);
    png_set_chunk_cache_max(*png, 1000);
    {   /* text, profiles and palettes we never use are skipped unread: not
         * decompressed (a thousand compressed 8 MB zTXt chunks took 54 s) */
        static const png_byte skip[] = "iCCP\0iTXt\0tEXt\0zTXt\0sPLT\0eXIf\0";
        png_set_keep_unknown_chunks(*png, PNG_HANDLE_CHUNK_NEVER, skip, 6);
    }
    png_init_io(*png, f);
    png_set_sig_bytes(*png, 8);
    return ER_OK;
}

/* open_png, then begin_read: the file and libpng's structures, or NULL. */
static FILE *open_read(png_structp *png, png_infop *info, png_ctx *ctx, const char *path,
                       er_error *err)
{
    FILE *f = open_png(path, err);
    if (f && begin_read(f, png, info, ctx, path, err) != ER_OK) {
        fclose(f);
        return NULL;
    }
    return f;
}

static void end_read(png_structp *png, png_infop *info, FILE *f)
{
    png_destroy_read_struct(png, info, NULL);
    fclose(f);
}

static int check_size(png_uint_32 w, png_uint_32 h, const char *path, er_error *err)
{
    if (w > 0x7fffffffu || h > 0x7fffffffu ||
        er_image_check_size((long)w, (long)h, NULL) != ER_OK)
        return er_fail(err, ER_ERR, "%s: image too large or empty (%lux%lu; limit %ld pixels)",
                       path, (unsigned long)w, (unsigned long)h, ER_IMAGE_MAX_PIXELS);
    return ER_OK;
}

int er_png_read_size(int *w, int *h, const char *path, er_error *err)
{
    png_structp png;
    png_infop info;
    png_ctx ctx;
    png_uint_32 pw, ph;
    FILE *f = open_read(&png, &info, &ctx, path, err);
    if (!f)
        return err ? err->code : ER_ERR;
    if (setjmp(png_jmpbuf(png))) {
        end_read(&png, &info, f);
        return er_fail(err, ER_ERR, "%s: invalid PNG (%s)", path, ctx.msg);
    }
    png_read_info(png, info);
    pw = png_get_image_width(png, info);
    ph = png_get_image_height(png, info);
    end_read(&png, &info, f);
    if (check_size(pw, ph, path, err) != ER_OK)
        return ER_ERR;
    *w = (int)pw;
    *h = (int)ph;
    return ER_OK;
}

/* One decoded row r (depth 8 or 16, c samples per pixel) into d: the
 * samples on the 8-bit scale, or with grey their grey level as
 * er_image_grey computes it (the same float operations). */
static void convert_row(float *d, const png_byte *r, png_uint_32 w, int c, int depth, int grey)
{
    png_uint_32 x, n = w * (png_uint_32)c;
    if (grey && c == 3) {
        for (x = 0; x < w; x++, r += 3 * (depth / 8)) {
            float p0, p1, p2;
            if (depth == 8) {
                p0 = (float)r[0];
                p1 = (float)r[1];
                p2 = (float)r[2];
            } else {
                p0 = (float)((r[0] << 8) | r[1]) / 257.0f;
                p1 = (float)((r[2] << 8) | r[3]) / 257.0f;
                p2 = (float)((r[4] << 8) | r[5]) / 257.0f;
            }
            d[x] = 0.299f * p0 + 0.587f * p1 + 0.114f * p2;
        }
    } else if (depth == 8) {
        for (x = 0; x < n; x++)
            d[x] = (float)r[x];
    } else {
        for (x = 0; x < n; x++)
            d[x] = (float)((r[2 * x] << 8) | r[2 * x + 1]) / 257.0f;
    }
}

/* er_png_read and er_png_read_grey.  A progressive (non-interlaced) file
 * is decoded row by row into the image, without a copy of the whole file's
 * samples; an interlaced one needs them all (its passes). */
static int read_png(er_image **out, const char *path, int grey, er_error *err)
{
    png_structp png;
    png_infop info;
    png_ctx ctx;
    /* volatile: modified between setjmp and a possible longjmp */
    png_bytep *volatile rows = NULL;
    png_bytep volatile pix = NULL;
    er_image *volatile im = NULL;
    FILE *f;
    png_uint_32 w, h, y;
    int depth, ctype, nc, c, interlaced;
    size_t rowbytes;

    *out = NULL;
    f = open_read(&png, &info, &ctx, path, err);
    if (!f)
        return err ? err->code : ER_ERR;
    if (setjmp(png_jmpbuf(png))) {
        end_read(&png, &info, f);
        free(rows);
        free(pix);
        er_image_delete(im);
        return er_fail(err, ER_ERR, "%s: invalid or truncated PNG (%s)", path,
                       ctx.msg);
    }
    png_read_info(png, info);
    w = png_get_image_width(png, info);
    h = png_get_image_height(png, info);
    if (check_size(w, h, path, err) != ER_OK) {
        end_read(&png, &info, f);
        return ER_ERR;
    }
    /* Normalise to 8 or 16 bits, grey or RGB, without alpha. */
    png_set_expand(png); /* palette -> RGB, grey < 8 bits -> 8, tRNS -> alpha */
    png_set_strip_alpha(png);
    interlaced = png_set_interlace_handling(png) > 1;
    png_read_update_info(png, info);
    depth = png_get_bit_depth(png, info);
    ctype = png_get_color_type(png, info);
    nc = png_get_channels(png, info);
    c = (ctype & PNG_COLOR_MASK_COLOR) ? 3 : 1;
    if (nc != c || (depth != 8 && depth != 16)) {
        end_read(&png, &info, f);
        return er_fail(err, ER_ERR, "%s: unsupported PNG layout", path);
    }
    im = er_image_new((int)w, (int)h, grey ? 1 : c, err);
    rowbytes = png_get_rowbytes(png, info);
    if (im) {
        pix = malloc(rowbytes * (interlaced ? h : 1));
        rows = malloc((interlaced ? h : 1) * sizeof *rows);
    }
    if (!im || !pix || !rows) {
        end_read(&png, &info, f);
        free(rows);
        free(pix);
        er_image_delete(im);
        return er_fail(err, ER_ERR_ALLOC, "%s: out of memory", path);
    }
    if (interlaced) {
        for (y = 0; y < h; y++)
            rows[y] = pix + y * rowbytes;
        png_read_image(png, rows);
    }
    for (y = 0; y < h; y++) {
        if (!interlaced)
            png_read_row(png, pix, NULL);
        convert_row(im->data + (size_t)y * w * im->c, interlaced ? rows[y] : pix, w, c,
                    depth, grey);
    }
    png_read_end(png, NULL);
    end_read(&png, &info, f);
    free(rows);
    free(pix);
    *out = im;
    return ER_OK;
}

int er_png_read(er_image **out, const char *path, er_error *err)
{
    return read_png(out, path, 0, err);
}

int er_png_read_grey(er_image **out, const char *path, er_error *err)
{
    return read_png(out, path, 1, err);
}

/* Write w x h x c (1 or 3) samples of 'depth' bits (8 or 16, then
 * big-endian as PNG stores them) given row by row by get_row. */
typedef void (*row_fn)(const void *ctx, int y, unsigned char *row);

static int write_rows(const char *path, int w, int h, int c, int depth, int level,
                      row_fn get_row, const void *ctx, er_error *err)
{
    er_atomic a;
    png_structp png;
    png_infop info;
    png_ctx pctx;
    png_bytep volatile row = NULL;
    FILE *f;
    int y;

    if (c != 1 && c != 3)
        return er_fail(err, ER_ERR, "er_png_write: image must have 1 or 3 channels");
    f = er_atomic_open(&a, path, err);
    if (!f)
        return ER_ERR_IO;
    pctx.msg[0] = '\0';
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &pctx, on_error, on_warning);
    info = png ? png_create_info_struct(png) : NULL;
    row = malloc((size_t)w * c * (depth / 8));
    if (!png || !info || !row) {
        png_destroy_write_struct(&png, &info);
        free(row);
        er_atomic_abort(&a);
        return er_fail(err, ER_ERR_ALLOC, "%s: out of memory", path);
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(row);
        er_atomic_abort(&a);
        return er_fail(err, ER_ERR_IO, "cannot write %s (%s)", path, pctx.msg);
    }
    png_init_io(png, f);
    if (level >= 0 && level <= 9)
        png_set_compression_level(png, level);
    /* at fast levels, one cheap filter instead of libpng's adaptive choice
     * among five per row (7 times slower for 20% smaller files at level 6):
     * Up, 10-13% smaller than Sub and as fast at level 1 on photos from
     * 0.3 to 24 Mpx (12 Mpx: 0.44 s, 10.1 MB against 11.5 MB) */
    if (level >= 0 && level <= 3)
        png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, depth,
                 c == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (y = 0; y < h; y++) {
        get_row(ctx, y, row);
        png_write_row(png, row);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(row);
    return er_atomic_commit(&a, err);
}

static void float_row(const void *ctx, int y, unsigned char *row)
{
    const er_image *im = ctx;
    const float *s = im->data + (size_t)y * im->w * im->c;
    size_t x, n = (size_t)im->w * im->c;
    for (x = 0; x < n; x++) {
        float v = s[x] + 0.5f;
        row[x] = (unsigned char)(!(v > 0.0f) ? 0 : v >= 255.0f ? 255 : (int)v);
    }
}

typedef struct {
    const unsigned char *data;
    size_t rowbytes;
} bytes_ctx;

static void byte_row(const void *ctx, int y, unsigned char *row)
{
    const bytes_ctx *b = ctx;
    memcpy(row, b->data + (size_t)y * b->rowbytes, b->rowbytes);
}

int er_png_write(const char *path, const er_image *im, int level, er_error *err)
{
    if (!im)
        return er_fail(err, ER_ERR, "er_png_write: no image");
    return write_rows(path, im->w, im->h, im->c, 8, level, float_row, im, err);
}

int er_png_write8(const char *path, const unsigned char *data, int w, int h,
                  int c, int level, er_error *err)
{
    bytes_ctx b;
    b.data = data;
    b.rowbytes = (size_t)w * c;
    return write_rows(path, w, h, c, 8, level, byte_row, &b, err);
}

typedef struct {
    const uint16_t *data;
    size_t n; /* samples per row */
} u16_ctx;

static void u16_row(const void *ctx, int y, unsigned char *row)
{
    const u16_ctx *b = ctx;
    const uint16_t *s = b->data + (size_t)y * b->n;
    size_t x;
    for (x = 0; x < b->n; x++) {
        row[2 * x] = (unsigned char)(s[x] >> 8);
        row[2 * x + 1] = (unsigned char)(s[x] & 0xff);
    }
}

int er_png_write16(const char *path, const uint16_t *data, int w, int h, int c, int level,
                   er_error *err)
{
    u16_ctx b;
    b.data = data;
    b.n = (size_t)w * c;
    return write_rows(path, w, h, c, 16, level, u16_row, &b, err);
}
