/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_png - PNG reader and writer: every colour type and bit depth round
 * trips to the same values; bad files give the documented error. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <png.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "check.h"
#include "er_png.h"

static char dir[256];

static const char *tmp(const char *name)
{
    static char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return p;
}

/* The test value of sample k of pixel (x, y) for a given bit depth. */
static unsigned val(int x, int y, int k, int depth)
{
    unsigned max = (1u << depth) - 1;
    return (unsigned)(x * 7 + y * 13 + k * 101 + x * y) % (max + 1);
}

/* Write a PNG with libpng directly (independent of er_png_write). */
static int write_raw(const char *path, int w, int h, int ctype, int depth,
                     int interlace, int trns)
{
    FILE *f = fopen(path, "wb");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    int nc = ctype == PNG_COLOR_TYPE_GRAY ? 1 : ctype == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
           : ctype == PNG_COLOR_TYPE_RGB ? 3 : ctype == PNG_COLOR_TYPE_RGBA ? 4 : 1;
    png_bytep *rows = malloc(h * sizeof *rows);
    int x, y, k;
    if (setjmp(png_jmpbuf(png)))
        return -1;
    png_init_io(png, f);
    png_set_IHDR(png, info, w, h, depth, ctype,
                 interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (ctype == PNG_COLOR_TYPE_PALETTE) {
        png_color pal[256];
        int n = 1 << depth;
        for (k = 0; k < n; k++) {
            pal[k].red = (png_byte)(k * 3);
            pal[k].green = (png_byte)(255 - k);
            pal[k].blue = (png_byte)(k * 7);
        }
        png_set_PLTE(png, info, pal, n);
        if (trns) {
            png_byte t[2] = {0, 128};
            png_set_tRNS(png, info, t, 2, NULL);
        }
    } else if (trns && ctype == PNG_COLOR_TYPE_GRAY) {
        png_color_16 c;
        memset(&c, 0, sizeof c);
        c.gray = 1;
        png_set_tRNS(png, info, NULL, 0, &c);
    }
    png_write_info(png, info);
    for (y = 0; y < h; y++) {
        size_t bytes = ((size_t)w * nc * depth + 7) / 8;
        png_bytep r = calloc(bytes, 1);
        for (x = 0; x < w; x++)
            for (k = 0; k < nc; k++) {
                unsigned v = val(x, y, k, depth);
                size_t s = (size_t)x * nc + k;
                if (depth == 16) {
                    r[2 * s] = (png_byte)(v >> 8);
                    r[2 * s + 1] = (png_byte)(v & 255);
                } else if (depth == 8) {
                    r[s] = (png_byte)v;
                } else {
                    size_t bit = s * depth;
                    r[bit / 8] |= (png_byte)(v << (8 - depth - bit % 8));
                }
            }
        rows[y] = r;
    }
    png_write_image(png, rows);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    fclose(f);
    for (y = 0; y < h; y++)
        free(rows[y]);
    free(rows);
    return 0;
}

/* The expected 8-bit-scale value of channel k after reading. */
static double expected(int x, int y, int k, int ctype, int depth)
{
    if (ctype == PNG_COLOR_TYPE_PALETTE) {
        unsigned i = val(x, y, 0, depth);
        return k == 0 ? (i * 3) & 255 : k == 1 ? 255 - i : (i * 7) & 255;
    }
    if (depth == 16)
        return val(x, y, k, 16) / 257.0;
    return val(x, y, k, depth) * 255.0 / ((1 << depth) - 1);
}

static void roundtrip(int ctype, int depth, int interlace, int trns)
{
    const int w = 37, h = 23;
    const char *p = tmp("t.png");
    er_image *im = NULL;
    er_error err;
    int x, y, k, bad = 0, c;
    check(write_raw(p, w, h, ctype, depth, interlace, trns) == 0, "write");
    check(er_png_read(&im, p, &err) == ER_OK, "read ctype %d depth %d: %s",
          ctype, depth, err.msg);
    if (!im)
        return;
    c = (ctype & PNG_COLOR_MASK_COLOR) ? 3 : 1;
    check(im->w == w && im->h == h && im->c == c, "size %dx%dx%d", im->w, im->h,
          im->c);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (k = 0; k < c; k++) {
                double e = expected(x, y, k, ctype, depth);
                if (fabs(im->data[k + c * (x + w * y)] - e) > 1e-3)
                    bad++;
            }
    check(bad == 0, "ctype %d depth %d interlace %d trns %d: %d wrong samples",
          ctype, depth, interlace, trns, bad);
    /* 16-bit values are recovered exactly by v * 257 */
    if (depth == 16 && ctype == PNG_COLOR_TYPE_GRAY) {
        unsigned v = (unsigned)lround(im->data[5] * 257.0);
        check(v == val(5, 0, 0, 16), "16-bit exact %u", v);
    }
    {   /* er_png_read_grey: er_image_grey of the image, bit for bit */
        er_image *g = er_image_grey(im, &err), *gr = NULL;
        check(er_png_read_grey(&gr, p, &err) == ER_OK, "read grey: %s", err.msg);
        check(g && gr && gr->w == w && gr->h == h && gr->c == 1 &&
                  memcmp(g->data, gr->data, sizeof *g->data * w * h) == 0,
              "ctype %d depth %d interlace %d: er_png_read_grey differs", ctype, depth,
              interlace);
        er_image_delete(g);
        er_image_delete(gr);
    }
    er_image_delete(im);
}

static void write_read(int c)
{
    er_image *im, *back = NULL;
    er_error err;
    int i, bad = 0, w = 50, h = 31, w2, h2;
    im = er_image_new(w, h, c, &err);
    for (i = 0; i < w * h * c; i++)
        im->data[i] = (float)((i * 37) % 256) + 0.3f; /* rounds down */
    im->data[0] = -20.f; /* clamped */
    im->data[1] = 300.f;
    check(er_png_write(tmp("w.png"), im, -1, &err) == ER_OK, "write: %s", err.msg);
    check(er_png_read(&back, tmp("w.png"), &err) == ER_OK, "read: %s", err.msg);
    check(er_png_read_size(&w2, &h2, tmp("w.png"), &err) == ER_OK && w2 == w && h2 == h,
          "read_size");
    if (!back)
        return;
    check(back->c == c, "channels %d", back->c);
    for (i = 2; i < w * h * c; i++)
        if (back->data[i] != (float)((i * 37) % 256))
            bad++;
    check(bad == 0, "%d wrong samples", bad);
    check(back->data[0] == 0.f && back->data[1] == 255.f, "clamping");
    er_image_delete(im);
    er_image_delete(back);
}

static void bad_file(const char *name, const void *bytes, size_t n,
                     const char *msg_part)
{
    er_image *im = NULL;
    er_error err;
    int r;
    const char *p = tmp(name);
    if (bytes) {
        FILE *f = fopen(p, "wb");
        fwrite(bytes, 1, n, f);
        fclose(f);
    }
    er_error_clear(&err);
    r = er_png_read(&im, p, &err);
    check(r != ER_OK && im == NULL, "%s must fail", name);
    check(strstr(err.msg, msg_part) != NULL, "%s: message '%s' lacks '%s'", name,
          err.msg, msg_part);
}

int main(void)
{
    static const int depths_grey[] = {1, 2, 4, 8, 16};
    size_t i;
    char *good;
    size_t glen;
    FILE *f;
    er_error err;
    er_image *big;
    if (check_tmpdir(dir, sizeof dir, "test_png") != 0)
        return 1;
    for (i = 0; i < 5; i++) {
        roundtrip(PNG_COLOR_TYPE_GRAY, depths_grey[i], 0, 0);
        roundtrip(PNG_COLOR_TYPE_GRAY, depths_grey[i], 1, 1);
        if (depths_grey[i] <= 8) {
            roundtrip(PNG_COLOR_TYPE_PALETTE, depths_grey[i], 0, 0);
            roundtrip(PNG_COLOR_TYPE_PALETTE, depths_grey[i], 1, 1);
        }
    }
    roundtrip(PNG_COLOR_TYPE_GRAY_ALPHA, 8, 0, 0);
    roundtrip(PNG_COLOR_TYPE_GRAY_ALPHA, 16, 1, 0);
    roundtrip(PNG_COLOR_TYPE_RGB, 8, 0, 0);
    roundtrip(PNG_COLOR_TYPE_RGB, 16, 1, 0);
    roundtrip(PNG_COLOR_TYPE_RGBA, 8, 1, 0);
    roundtrip(PNG_COLOR_TYPE_RGBA, 16, 0, 0);
    write_read(1);
    write_read(3);

    /* bad files */
    bad_file("missing.png", NULL, 0, "cannot open");
    bad_file("empty.png", "", 0, "not a PNG");
    bad_file("text.png", "hello world, not a png", 22, "not a PNG");
    write_raw(tmp("good.png"), 64, 64, PNG_COLOR_TYPE_RGB, 8, 0, 0);
    f = fopen(tmp("good.png"), "rb");
    good = malloc(100000);
    glen = fread(good, 1, 100000, f);
    fclose(f);
    bad_file("trunc.png", good, glen / 2, "truncated");
    bad_file("trunc2.png", good, 40, "truncated");
    /* a valid header declaring 200000 x 200000 pixels */
    {
        unsigned char hdr[33];
        memcpy(hdr, good, 33);
        hdr[16] = 0; hdr[17] = 3; hdr[18] = 0x0d; hdr[19] = 0x40; /* w = 200000 */
        hdr[20] = 0; hdr[21] = 3; hdr[22] = 0x0d; hdr[23] = 0x40; /* h = 200000 */
        {
            /* fix the IHDR CRC so that only the size is wrong */
            unsigned long crc = crc32(0L, hdr + 12, 17);
            hdr[29] = (unsigned char)(crc >> 24);
            hdr[30] = (unsigned char)(crc >> 16);
            hdr[31] = (unsigned char)(crc >> 8);
            hdr[32] = (unsigned char)crc;
        }
        memcpy(good, hdr, 33);
        bad_file("huge.png", good, glen, "too large");
    }
    free(good);
    /* zero-size and over-limit images are refused at creation */
    big = er_image_new(20000, 20000, 1, &err);
    check(big == NULL && strstr(err.msg, "too large"), "over-limit image: %s", err.msg);
    big = er_image_new(0, 10, 1, &err);
    check(big == NULL, "zero-size image");
    /* unwritable output: no file left behind */
    {
        er_image *im = er_image_new(4, 4, 1, &err);
        check(er_png_write("/nonexistent_dir/x.png", im, -1, &err) != ER_OK,
              "unwritable path must fail");
        check(strstr(err.msg, "cannot write") != NULL, "message: %s", err.msg);
        er_image_delete(im);
    }
    return check_report("test_png");
}
