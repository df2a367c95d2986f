/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_reduce.c - see er_reduce.h */
#include "er_reduce.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_constants.h"

void er_reduce_size(int w, int h, double max_pixels, int *w_out, int *h_out)
{
    double s;
    *w_out = w;
    *h_out = h;
    if (!(max_pixels > 0) || (double)w * h <= max_pixels)
        return;
    s = sqrt((double)w * h / max_pixels);
    *w_out = (int)floor(w / s);
    *h_out = (int)floor(h / s);
    if (*w_out < 1)
        *w_out = 1;
    if (*h_out < 1)
        *h_out = 1;
    /* a side clamped to 1 pixel: the other takes the whole budget */
    if ((double)*w_out * *h_out > max_pixels) {
        if (*h_out == 1)
            *w_out = (int)fmax(1, floor(max_pixels));
        else if (*w_out == 1)
            *h_out = (int)fmax(1, floor(max_pixels));
    }
    while ((double)*w_out * *h_out > max_pixels && (*w_out > 1 || *h_out > 1)) /* rounding */
        (*w_out > *h_out ? (*w_out)-- : (*h_out)--);
}

/* The taps of one 1-D pass: output sample i (of n_out) is taken at
 * u = (i + 0.5) s - 0.5 after a Gaussian of standard deviation sigma (0:
 * linear interpolation only), sampled at the input's integer positions
 * j0[i] .. j0[i] + taps - 1 with normalised weights wt[i * taps + k]. */
typedef struct {
    int n_out, taps, *j0;
    float *wt;
} taps_t;

static int make_taps(taps_t *t, int n_out, double s, double sigma)
{
    int i, k, r = sigma > 0 ? (int)ceil(3.0 * sigma) + 1 : 1;
    t->n_out = n_out;
    t->taps = 2 * r;
    t->j0 = malloc(sizeof *t->j0 * (size_t)n_out);
    t->wt = malloc(sizeof *t->wt * (size_t)n_out * t->taps);
    if (!t->j0 || !t->wt)
        return ER_ERR_ALLOC;
    for (i = 0; i < n_out; i++) {
        double u = er_reduce_to_full(i, s), sum = 0;
        float *w = t->wt + (size_t)i * t->taps;
        t->j0[i] = (int)floor(u) - r + 1;
        for (k = 0; k < t->taps; k++) {
            double d = t->j0[i] + k - u;
            double v = sigma > 0 ? exp(-0.5 * d * d / (sigma * sigma))
                                 : (fabs(d) < 1 ? 1 - fabs(d) : 0);
            w[k] = (float)v;
            sum += v;
        }
        for (k = 0; k < t->taps; k++)
            w[k] = (float)(w[k] / sum);
    }
    return ER_OK;
}

/* out[i * os] = sum_k wt[i, k] p[mirror(j0[i] + k) * ps], for every i. */
static void apply_taps(float *out, long os, const float *p, long ps, int n, const taps_t *t)
{
    int i, k;
    for (i = 0; i < t->n_out; i++) {
        const float *w = t->wt + (size_t)i * t->taps;
        double acc = 0;
        int j = t->j0[i];
        if (j >= 0 && j + t->taps <= n)
            for (k = 0; k < t->taps; k++)
                acc += w[k] * p[(j + k) * ps];
        else
            for (k = 0; k < t->taps; k++)
                acc += w[k] * p[er_image_mirror(j + k, n) * ps];
        out[i * os] = (float)acc;
    }
}

er_image *er_reduce(const er_image *im, int w_out, int h_out, er_error *err)
{
    double sx = (double)im->w / w_out, sy = (double)im->h / h_out;
    double gx = sx > 1 ? ER_PREFILTER_SIGMA * sqrt(sx * sx - 1) : 0,
           gy = sy > 1 ? ER_PREFILTER_SIGMA * sqrt(sy * sy - 1) : 0;
    taps_t tx = {0, 0, NULL, NULL}, ty = {0, 0, NULL, NULL};
    er_image *tmp = NULL, *out;
    int y, k, c = im->c, ok;
    if (w_out < 1 || h_out < 1 || w_out > im->w || h_out > im->h) {
        er_fail(err, ER_ERR, "er_reduce: invalid reduced size %dx%d for a %dx%d image",
                w_out, h_out, im->w, im->h);
        return NULL;
    }
    out = er_image_new(w_out, h_out, c, err);
    if (!out)
        return NULL;
    if (w_out == im->w && h_out == im->h) {
        memcpy(out->data, im->data, sizeof(float) * (size_t)im->w * im->h * c);
        return out;
    }
    tmp = er_image_new(w_out, im->h, c, err); /* rows reduced first */
    ok = tmp && make_taps(&tx, w_out, sx, gx) == ER_OK && make_taps(&ty, h_out, sy, gy) == ER_OK;
    if (ok) {
        for (y = 0; y < im->h; y++)
            for (k = 0; k < c; k++)
                apply_taps(tmp->data + k + (size_t)c * w_out * y, c,
                           im->data + k + (size_t)c * im->w * y, c, im->w, &tx);
        for (y = 0; y < h_out; y++) { /* columns: whole rows at a time (cache) */
            float *o = out->data + (size_t)c * w_out * y;
            size_t n = (size_t)c * w_out, i;
            for (k = 0; k < ty.taps; k++) {
                const float *row = tmp->data + n * er_image_mirror(ty.j0[y] + k, im->h);
                float w = ty.wt[(size_t)y * ty.taps + k];
                for (i = 0; i < n; i++)
                    o[i] += w * row[i];
            }
        }
    } else {
        if (tmp)
            er_fail(err, ER_ERR_ALLOC, "out of memory reducing a %dx%d image", im->w, im->h);
        er_image_delete(out);
        out = NULL;
    }
    er_image_delete(tmp);
    free(tx.j0);
    free(tx.wt);
    free(ty.j0);
    free(ty.wt);
    return out;
}

void er_reduce_matrix(double *S, int w, int h, int w_red, int h_red)
{
    const double sx = (double)w / w_red, sy = (double)h / h_red;
    int k;
    for (k = 0; k < 9; k++)
        S[k] = 0;
    S[0] = sx;
    S[2] = 0.5 * sx - 0.5;
    S[4] = sy;
    S[5] = 0.5 * sy - 0.5;
    S[8] = 1;
}
