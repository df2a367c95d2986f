/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_image.h - images of float samples.
 *
 * Layout: interleaved channels, row-major, data[k + c * (x + w * y)] for the
 * sample of channel k (0 <= k < c) of the pixel at column x, row y.  The
 * pixel (row i, column j) has its centre at (x = j, y = i), as in OpenCV.
 * Sample values are on the 8-bit scale [0, 255] whatever the file's bit
 * depth (a 16-bit sample v is stored as v / 257, exactly invertible).
 * c is 1 (grey) or 3 (RGB).
 *
 * Ownership: er_image_new hands over an image that the caller frees with
 * er_image_delete (which accepts NULL).
 */
#ifndef ER_IMAGE_H
#define ER_IMAGE_H

#include "er_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest image accepted anywhere in the project, in pixels (w * h). */
#define ER_IMAGE_MAX_PIXELS 100000000L

typedef struct {
    int w, h, c;
    float *data;
} er_image;

/* A new w x h image of c channels, filled with 0.  NULL and err set when the
 * size is not positive, above ER_IMAGE_MAX_PIXELS, or memory is short. */
er_image *er_image_new(int w, int h, int c, er_error *err);
void er_image_delete(er_image *im);

/* Check a size against the limits; ER_OK or ER_ERR with a message. */
int er_image_check_size(long w, long h, er_error *err);

/* A new 1-channel image: the grey level of im, Y = 0.299 R + 0.587 G + 0.114 B
 * (ITU-R BT.601, the weights of OpenCV's cvtColor); a copy when im is grey. */
er_image *er_image_grey(const er_image *im, er_error *err);

/* The half-sample symmetric extension of n samples: the index of sample i
 * (any integer) among 0 .. n - 1, s(-1 - k) = s(k), s(n + k) = s(n - 1 - k);
 * the boundary of every filter and interpolation here. */
static inline int er_image_mirror(int i, int n)
{
    if (n == 1)
        return 0;
    while (i < 0 || i >= n)
        i = i < 0 ? -1 - i : 2 * n - 1 - i;
    return i;
}

#ifdef __cplusplus
}
#endif

#endif
