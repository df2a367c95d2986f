/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_warp_levels.c - the prefiltered levels of er_warp.h (their
 * construction; the warp samples them): Gaussian blurs of IPOL's rule,
 * decimated by octaves, or one level for a nearly uniform zoom-out. */
#include "er_warp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_constants.h"
#include "er_parallel.h"

/* One thread's part of next_level(): output rows [y0, y1). */
typedef struct {
    const er_image *src;
    er_image *dst;
    const float *g;
    int r, step, y0, y1, fail;
} blur_job;

/* Source row y filtered along x at the kept columns, into o (dst->w pixels). */
static void filter_row(float *o, const blur_job *j, int y)
{
    const int r = j->r, c = j->src->c, w = j->src->w, step = j->step, wo = j->dst->w;
    const float *p = j->src->data + (size_t)c * w * y, *g = j->g;
    int x, i, k;
    for (x = 0; x < wo; x++) {
        int xs = step * x;
        if (step == 1 && xs - r >= 0 && xs + r < w) {
            /* the interior without decimation, one run: sample q of the row
             * from q + c i (a loop the compiler vectorises) */
            int xe = w - r, q, nq = c * (xe - xs);
            float *oq = o + (size_t)c * x;
            const float *pq = p + (size_t)c * (xs - r);
            for (q = 0; q < nq; q++)
                oq[q] = 0;
            for (i = 0; i <= 2 * r; i++) {
                const float gi = g[i], *pi = pq + c * i;
                for (q = 0; q < nq; q++)
                    oq[q] += gi * pi[q];
            }
            x = xe - 1;
            continue;
        }
        for (k = 0; k < c; k++) {
            float a = 0;
            if (xs - r >= 0 && xs + r < w)
                for (i = -r; i <= r; i++)
                    a += g[i + r] * p[(size_t)c * (xs + i) + k];
            else
                for (i = -r; i <= r; i++)
                    a += g[i + r] * p[(size_t)c * er_image_mirror(xs + i, w) + k];
            o[(size_t)c * x + k] = a;
        }
    }
}

/* Output row y from source rows step y - r .. step y + r (mirrored), each
 * filtered along x once into a ring of R = 2 r + 1 + step rows (the source
 * rows one output row needs span at most 2 r + 1 consecutive rows, so that
 * they never share a slot): the blur stays in the cache, no whole
 * intermediate image. */
static void *blur_rows(void *arg)
{
    blur_job *j = arg;
    const int r = j->r, h = j->src->h, step = j->step, R = 2 * r + 1 + step;
    const size_t ro = (size_t)j->src->c * j->dst->w;
    float *ring = malloc(sizeof *ring * ro * (size_t)R);
    int *tag = malloc(sizeof *tag * (size_t)R), y, i, slot;
    if (!ring || !tag) {
        free(ring);
        free(tag);
        j->fail = 1;
        return NULL;
    }
    for (slot = 0; slot < R; slot++)
        tag[slot] = -1;
    for (y = j->y0; y < j->y1; y++) {
        float *acc = j->dst->data + ro * y;
        size_t q;
        memset(acc, 0, sizeof *acc * ro);
        for (i = -r; i <= r; i++) {
            int row = er_image_mirror(step * y + i, h);
            const float *src;
            float gi = j->g[i + r];
            slot = row % R;
            if (tag[slot] != row) {
                filter_row(ring + ro * slot, j, row);
                tag[slot] = row;
            }
            src = ring + ro * slot;
            for (q = 0; q < ro; q++)
                acc[q] += gi * src[q];
        }
    }
    free(ring);
    free(tag);
    return NULL;
}

/* The next level: src blurred by a Gaussian of standard deviation sigma
 * pixels (separable, mirrored borders, radius 3 sigma; none when sigma is
 * 0), then every step-th sample kept (step 1, 2, 4, ...: the kept rows
 * and columns computed alone).  Rows then columns (blur_rows); the output rows
 * shared among nthreads threads in contiguous blocks. */
static er_image *next_level(const er_image *src, double sigma, int step, int nthreads,
                            er_error *err)
{
    blur_job jobs[ER_WARP_MAX_THREADS];
    int r, i, t, fail = 0;
    /* a blur wider than the image: its mirrored extension is periodic (period
     * 2n), and a Gaussian of sigma = n already flattens it to within 1%
     * (ripple exp(-pi^2 / 2)): the work stays bounded by the image's size
     * whatever the shrink (H = diag(1e-6, 1e-6, 1) asked sigma = 8e5) */
    sigma = fmin(sigma, (double)(src->w > src->h ? src->w : src->h));
    r = sigma > 0 ? (int)ceil(3 * sigma) : 0;
    er_image *dst = er_image_new((src->w + step - 1) / step, (src->h + step - 1) / step,
                                 src->c, err);
    float *g = malloc(sizeof *g * (size_t)(2 * r + 1));
    double sum = 0;
    if (!dst || !g) {
        if (dst)
            er_fail(err, ER_ERR_ALLOC, "out of memory");
        er_image_delete(dst);
        free(g);
        return NULL;
    }
    for (i = -r; i <= r; i++)
        sum += r ? exp(-0.5 * i * i / (sigma * sigma)) : 1;
    for (i = -r; i <= r; i++)
        g[i + r] = (float)((r ? exp(-0.5 * i * i / (sigma * sigma)) : 1) / sum);
    for (t = 0; t < nthreads; t++) {
        blur_job j0 = {NULL, NULL, NULL, 0, 0, 0, 0, 0};
        j0.src = src;
        j0.dst = dst;
        j0.g = g;
        j0.r = r;
        j0.step = step;
        j0.y0 = (int)((long)dst->h * t / nthreads);
        j0.y1 = (int)((long)dst->h * (t + 1) / nthreads);
        jobs[t] = j0;
    }
    er_parallel(blur_rows, jobs, sizeof *jobs, nthreads);
    for (t = 0; t < nthreads; t++)
        fail |= jobs[t].fail;
    free(g);
    if (fail) {
        er_image_delete(dst);
        er_fail(err, ER_ERR_ALLOC, "out of memory");
        return NULL;
    }
    return dst;
}

/* Level k of the pyramid from level k - 1 (src): the blur added to reach
 * sigma_k = 0.8 sqrt(2^k - 1) input pixels from *prev (updated), in pixels
 * of src's octave, then every other pixel kept when k starts an octave. */
static er_image *pyramid_level(const er_image *src, int k, double *prev, int nthreads,
                               er_error *err)
{
    double s = pow(2.0, 0.5 * k), want = ER_PREFILTER_SIGMA * sqrt(s * s - 1), f = ldexp(1.0, (k - 1) / 2);
    double add2 = want * want - *prev * *prev;
    int decimate = k / 2 > (k - 1) / 2;
    *prev = want;
    return next_level(src, add2 > 0 ? sqrt(add2) / f : 0, decimate ? 2 : 1, nthreads, err);
}

/* One level for every shrunk pixel: the input blurred by sigma (input
 * pixels) and kept at the resolution of octave o (2^o <= the smallest
 * scale), in one pass (next_level computes the kept samples alone). */
static int single_level(er_warp_levels *L, er_image *in, double sigma, int o, int nthreads,
                        er_error *err)
{
    L->level[1] = next_level(in, sigma, 1 << o, nthreads, err);
    if (!L->level[1])
        return ER_ERR;
    L->n = 2;
    L->sigma1 = sigma;
    L->octave1 = o;
    return ER_OK;
}

int er_warp_levels_build(er_warp_levels *L, er_image *in, er_interp interp,
                         const double *scales, int nthreads, er_error *err)
{
    const double min_scale = scales[0], max_scale = scales[1];
    double prev = 0; /* the blur of the previous level, input pixels */
    int k, n = 1;
    nthreads = nthreads < 1 ? 1 : nthreads > ER_WARP_MAX_THREADS ? ER_WARP_MAX_THREADS : nthreads;
    memset(L, 0, sizeof *L);
    L->level[0] = in;
    L->n = 1;
    if (max_scale > ER_WARP_AA_SCALE && isfinite(max_scale)) {
        /* the blur of IPOL's rule over the shrunk pixels: nearly uniform
         * (within 0.1 px of octave o's pixels)? */
        double lo = fmax(min_scale, ER_WARP_AA_SCALE), s_lo = ER_PREFILTER_SIGMA * sqrt(lo * lo - 1);
        double s_hi = 0.8 * sqrt(max_scale * max_scale - 1);
        int o = (int)floor(log2(lo));
        o = o < 0 ? 0 : o > ER_WARP_LEVELS / 2 - 1 ? ER_WARP_LEVELS / 2 - 1 : o;
        if (s_hi - s_lo <= 0.1 * ldexp(1.0, o)) {
            if (single_level(L, in, 0.5 * (s_lo + s_hi), o, nthreads, err) != ER_OK ||
                er_warp_prepare(L->level[1], interp, nthreads, err) != ER_OK) {
                er_warp_levels_free(L);
                return ER_ERR;
            }
            return ER_OK;
        }
    }
    /* a pixel of scale s reads levels floor(t) and floor(t) + 1, t = 2 log2 s
     * (sample_levels): up to ceil(t_max); beyond, the last level alone */
    if (max_scale > ER_WARP_AA_SCALE && isfinite(max_scale))
        n = (int)ceil(2 * log2(max_scale)) + 1;
    if (n > ER_WARP_LEVELS)
        n = ER_WARP_LEVELS;
    for (k = 1; k < n; k++) {
        er_image *im = pyramid_level(L->level[k - 1], k, &prev, nthreads, err);
        if (!im)
            goto fail;
        L->level[k] = im;
        L->n = k + 1;
    }
    /* the spline's coefficients of every level but 0 (the caller's) */
    for (k = 1; k < L->n; k++)
        if (er_warp_prepare(L->level[k], interp, nthreads, err) != ER_OK)
            goto fail;
    return ER_OK;
fail:
    er_warp_levels_free(L);
    return ER_ERR;
}

void er_warp_levels_free(er_warp_levels *L)
{
    int k;
    for (k = 1; k < L->n; k++)
        er_image_delete(L->level[k]);
    L->n = 0;
}
