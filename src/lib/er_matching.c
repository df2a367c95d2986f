/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_matching.c - see er_matching.h */
#include "er_matching.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_linalg.h"
#include "er_nn.h"
#include "er_reduce.h"
#include "er_subpixel.h"

void er_match_params_default(er_match_params *p)
{
    memset(p, 0, sizeof *p);
    p->ratio = 0.8;
    p->search = ER_NN_AUTO;
    p->flann_checks = 64;
    p->subpixel = 1;
    p->band = 3;
}

void er_match_result_free(er_match_result *r)
{
    if (r) {
        free(r->m);
        r->m = NULL;
        r->n = 0;
    }
}

static double round_digits(double v)
{
    char buf[40];
    snprintf(buf, sizeof buf, "%.*g", ER_MATCH_DIGITS, v);
    return strtod(buf, NULL);
}

void er_match_round(er_match *m, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        m[i].x0 = round_digits(m[i].x0);
        m[i].y0 = round_digits(m[i].y0);
        m[i].x1 = round_digits(m[i].x1);
        m[i].y1 = round_digits(m[i].y1);
    }
}

/* The grey copy of im reduced to max_pixels (0: its own size), or im itself
 * (*own 0); sx, sy take the copy's coordinates back to im's (er_reduce.h). */
static const er_image *matched_copy(const er_image *im, double max_pixels, double *sx,
                                    double *sy, er_image **own, er_error *err)
{
    er_image *g = NULL, *r;
    int w, h;
    *own = NULL;
    er_reduce_size(im->w, im->h, max_pixels, &w, &h);
    *sx = (double)im->w / w;
    *sy = (double)im->h / h;
    if (im->c != 1 && !(g = er_image_grey(im, err)))
        return NULL;
    if (w == im->w && h == im->h) {
        *own = g;
        return g ? g : im;
    }
    r = er_reduce(g ? g : im, w, h, err);
    er_image_delete(g);
    return *own = r;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The matches' x1 refined to sub-pixel accuracy (er_subpixel.h), those
 * whose refinement fails removed; the counts and the median move in out. */
static int refine(er_match_result *out, const er_features *const *f, const er_image *g0,
                  const er_image *g1, er_error *err)
{
    er_subpixel_params p;
    int n = out->n, i, j, nk, nd = 0, r = ER_ERR;
    er_keypoint *k0 = malloc((size_t)(n ? n : 1) * sizeof *k0);
    er_keypoint *k1 = malloc((size_t)(n ? n : 1) * sizeof *k1);
    unsigned char *kept = malloc((size_t)(n ? n : 1));
    er_match *before = malloc((size_t)(n ? n : 1) * sizeof *before);
    double *d = malloc((size_t)(n ? n : 1) * sizeof *d);
    er_match *m = out->m;
    if (!k0 || !k1 || !kept || !before || !d) {
        er_fail(err, ER_ERR_ALLOC, "out of memory refining the matches");
        goto done;
    }
    er_subpixel_params_default(&p);
    if (n > 0) /* (m is NULL without matches: memcpy must not see it) */
        memcpy(before, m, (size_t)n * sizeof *m);
    {
        const er_subpixel_views v = {g0, g1, k0, k1};
        if (er_subpixel_frames(k0, k1, m, n, f, err) != ER_OK)
            goto done;
        if ((nk = er_subpixel_refine(m, kept, n, &v, &p, err)) < 0)
            goto done;
    }
    for (i = 0; i < n; i++) /* the median move, in the matched images' pixels */
        if (kept[i])
            d[nd++] = hypot(m[i].x1 - before[i].x1, m[i].y1 - before[i].y1);
    qsort(d, (size_t)nd, sizeof *d, cmp_double);
    out->refined = nk;
    out->rejected = n - nk;
    out->median_move = nd ? d[nd / 2] : 0.0;
    for (i = j = 0; i < n; i++)
        if (kept[i])
            m[j++] = m[i];
    out->n = j;
    r = ER_OK;
done:
    free(k0);
    free(k1);
    free(kept);
    free(before);
    free(d);
    return r;
}

/* Guided matching along the lines of F, in the matched copies' pixels:
 * x_full = s (x + 1/2) - 1/2 (er_reduce_to_full), S_k, Fr = S1^T F S0. */
static int guided(er_match_result *out, const er_features *const *f, const double *sx,
                  const double *sy, const er_match_params *p, er_error *err)
{
    double S[2][9] = {{0}}, S1t[9], Fr[9];
    er_nn_guided_params gp;
    int k;
    for (k = 0; k < 2; k++) {
        S[k][0] = sx[k];
        S[k][2] = 0.5 * sx[k] - 0.5;
        S[k][4] = sy[k];
        S[k][5] = 0.5 * sy[k] - 0.5;
        S[k][8] = 1;
    }
    er_mat3_transpose(S1t, S[1]);
    er_mat3_mul3(Fr, S1t, p->guided, S[0]);
    gp.band = p->band / (0.5 * (sx[1] + sy[1]));
    gp.ratio = p->ratio;
    out->search = "guided";
    return er_nn_match_guided(&out->m, &out->n, f, Fr, &gp, err);
}

/* er_match_images, and with rel (not NULL) er_match_images_release. */
static int match(er_match_result *out, const er_image *const *in, er_image **rel,
                 const er_match_params *p, er_error *err)
{
    double sx[2] = {1, 1}, sy[2] = {1, 1};
    const er_image *g[2] = {NULL, NULL};
    er_image *own[2] = {NULL, NULL};
    er_features *f[2] = {NULL, NULL};
    int k, i, r = ER_ERR;
    memset(out, 0, sizeof *out);
    if (!p->detect) {
        er_fail(err, ER_ERR, "er_match_images: no keypoint detector (p->detect)");
        goto done;
    }
    if (!(p->ratio > 0 && p->ratio <= 1)) {
        er_fail(err, ER_ERR, "er_match_images: 'ratio' must be in (0, 1]");
        goto done;
    }
    for (k = 0; k < 2; k++) {
        if (!(g[k] = matched_copy(in[k], p->max_pixels, &sx[k], &sy[k], &own[k], err)))
            goto done;
        if (rel && g[k] == rel[k]) { /* the image itself: kept to the end */
            own[k] = rel[k];
            rel[k] = NULL;
        } else if (rel) { /* its copy made: the image is no longer needed */
            er_image_delete(rel[k]);
            rel[k] = NULL;
        }
    }
    if (p->detect(&f[0], &f[1], g[0], g[1], p->max_features, err) != ER_OK)
        goto done;
    {
        const er_features *const fc[2] = {f[0], f[1]};
        if (p->guided) {
            if (guided(out, fc, sx, sy, p, err) != ER_OK)
                goto done;
        } else {
            int flann = p->flann && (p->search == ER_NN_FLANN ||
                                     (p->search == ER_NN_AUTO && f[0]->n > ER_NN_AUTO_EXACT_MAX &&
                                      f[1]->n > ER_NN_AUTO_EXACT_MAX));
            if ((flann ? p->flann(&out->m, &out->n, f[0], f[1], p->ratio, p->mutual,
                                  ER_NN_FLANN_TREES, p->flann_checks, err)
                       : er_nn_match(&out->m, &out->n, fc, p->ratio, p->mutual, err)) != ER_OK)
                goto done;
            out->search = flann ? "flann" : "exact";
        }
        if (p->subpixel && refine(out, fc, g[0], g[1], err) != ER_OK)
            goto done;
    }
    /* the coordinates of the images SIFT ran on, taken back to the full
     * ones (x0 at SIFT's single precision, x1 refined or not) */
    for (i = 0; i < out->n; i++) {
        er_match *m = &out->m[i];
        m->x0 = (float)er_reduce_to_full(m->x0, sx[0]);
        m->y0 = (float)er_reduce_to_full(m->y0, sy[0]);
        m->x1 = p->subpixel ? er_reduce_to_full(m->x1, sx[1])
                            : (float)er_reduce_to_full(m->x1, sx[1]);
        m->y1 = p->subpixel ? er_reduce_to_full(m->y1, sy[1])
                            : (float)er_reduce_to_full(m->y1, sy[1]);
    }
    er_match_round(out->m, out->n);
    for (k = 0; k < 2; k++) {
        out->keypoints[k] = f[k]->n;
        out->matched_size[k][0] = g[k]->w;
        out->matched_size[k][1] = g[k]->h;
    }
    r = ER_OK;
done:
    for (k = 0; k < 2; k++) {
        er_image_delete(own[k]);
        er_features_delete(f[k]);
        if (rel) {
            er_image_delete(rel[k]);
            rel[k] = NULL;
        }
    }
    if (r != ER_OK)
        er_match_result_free(out);
    return r;
}

int er_match_images(er_match_result *out, const er_image *im0, const er_image *im1,
                    const er_match_params *p, er_error *err)
{
    const er_image *in[2] = {im0, im1};
    return match(out, in, NULL, p, err);
}

int er_match_images_release(er_match_result *out, er_image **im0, er_image **im1,
                            const er_match_params *p, er_error *err)
{
    const er_image *in[2] = {*im0, *im1};
    er_image *rel[2] = {*im0, *im1};
    int r = match(out, in, rel, p, err);
    *im0 = *im1 = NULL;
    return r;
}
