/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_png.h - PNG reading and writing with libpng.
 *
 * Reading accepts every PNG: grey, grey+alpha, RGB, RGBA, palette, with or
 * without tRNS, bit depths 1, 2, 4, 8 and 16, interlaced or not.  Colour is
 * kept: grey files give a 1-channel image, colour and palette files a
 * 3-channel one; alpha and tRNS are dropped (the colour under a transparent
 * pixel is kept as it is).  Samples are on the 8-bit scale (see er_image.h):
 * low bit depths are scaled to [0, 255] (a 1-bit 1 is 255), 16-bit v gives
 * v / 257.  Images above ER_IMAGE_MAX_PIXELS are refused before any pixel
 * is decoded; an ancillary chunk (text, ICC profile...) may not ask for
 * more than ER_PNG_MAX_CHUNK bytes (libpng skips it with a warning).
 *
 * Writing produces an 8-bit grey (c = 1) or RGB (c = 3) PNG, samples rounded
 * to the nearest integer and clamped to [0, 255], written atomically.
 */
#ifndef ER_PNG_H
#define ER_PNG_H

#include <stdint.h>

#include "er_image.h"

#define ER_PNG_MAX_CHUNK (8L << 20)

/* Read path into a new image (*out, owned by the caller). */
int er_png_read(er_image **out, const char *path, er_error *err);

/* Read path as er_png_read does, then er_image_grey, without the colour
 * image: the same grey image (the same float operations), a third of the
 * memory. */
int er_png_read_grey(er_image **out, const char *path, er_error *err);

/* Read only the header: width and height (checked against the limit). */
int er_png_read_size(int *w, int *h, const char *path, er_error *err);

/* Write im (c = 1 or 3) to path.  level: zlib compression 0-9, -1 default. */
int er_png_write(const char *path, const er_image *im, int level, er_error *err);

/* Write w x h pixels of c (1 or 3) 8-bit samples, interleaved, row-major. */
int er_png_write8(const char *path, const unsigned char *data, int w, int h,
                  int c, int level, er_error *err);

/* The same with 16-bit samples (written big-endian, as PNG stores them). */
int er_png_write16(const char *path, const uint16_t *data, int w, int h, int c, int level,
                   er_error *err);

#endif
