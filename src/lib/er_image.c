/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_image.c - see er_image.h */
#include "er_image.h"

#include <stdlib.h>

int er_image_check_size(long w, long h, er_error *err)
{
    if (w <= 0 || h <= 0)
        return er_fail(err, ER_ERR, "invalid image size %ldx%ld", w, h);
    if (w > ER_IMAGE_MAX_PIXELS / h)
        return er_fail(err, ER_ERR,
                       "image too large: %ldx%ld exceeds the limit of %ld pixels",
                       w, h, ER_IMAGE_MAX_PIXELS);
    return ER_OK;
}

er_image *er_image_new(int w, int h, int c, er_error *err)
{
    er_image *im;
    size_t n;
    if (c < 1 || c > 4) {
        er_fail(err, ER_ERR, "er_image_new: 'c' must be in [1, 4], got %d", c);
        return NULL;
    }
    if (er_image_check_size(w, h, err) != ER_OK)
        return NULL;
    n = er_size_mul3((size_t)w, (size_t)h, (size_t)c);
    im = malloc(sizeof *im);
    if (!im || n == 0 || n > (size_t)-1 / sizeof(float)) {
        free(im);
        er_fail(err, ER_ERR_ALLOC, "out of memory for a %dx%d image", w, h);
        return NULL;
    }
    im->data = calloc(n, sizeof(float));
    if (!im->data) {
        free(im);
        er_fail(err, ER_ERR_ALLOC, "out of memory for a %dx%d image", w, h);
        return NULL;
    }
    im->w = w;
    im->h = h;
    im->c = c;
    return im;
}

void er_image_delete(er_image *im)
{
    if (im) {
        free(im->data);
        free(im);
    }
}

er_image *er_image_grey(const er_image *im, er_error *err)
{
    er_image *g = er_image_new(im->w, im->h, 1, err);
    size_t i, n;
    if (!g)
        return NULL;
    n = (size_t)im->w * (size_t)im->h;
    for (i = 0; i < n; i++) {
        const float *p = im->data + i * (size_t)im->c;
        g->data[i] = im->c >= 3 ? 0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2]
                                : p[0];
    }
    return g;
}
