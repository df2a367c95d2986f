/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_disparity.c - see er_disparity.h */
#include "er_disparity.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_linalg.h"
#include "er_match.h"
#include "er_reduce.h"

uint16_t er_disparity_code(float d)
{
    double v;
    if (!isfinite(d))
        return 0;
    v = floor(16.0 * d + 0.5) + 32768;
    return (uint16_t)(v < 1 ? 1 : v > 65535 ? 65535 : v);
}

float er_disparity_decode(uint16_t v)
{
    return v == 0 ? NAN : (float)((v - 32768) / 16.0);
}

int er_disparity_search(int *dmin, int *dmax, const double *range, double s, int w,
                        er_error *err)
{
    const double lo = range[0], hi = range[1];
    double a = lo * s, b = hi * s;
    if (!(isfinite(a) && isfinite(b) && a <= b && s > 0))
        return er_fail(err, ER_ERR, "no disparity range: the rectification gave [%g, %g]",
                       lo, hi);
    *dmin = (int)floor(a) - 1;
    *dmax = (int)ceil(b) + 1;
    if ((double)*dmax - *dmin + 1 > w / 2.0)
        return er_fail(err, ER_ERR, "the disparity range [%d, %d] (%d px) is wider than half "
                       "the matched image (%d px): the pair is too far from a stereo pair "
                       "for a dense matcher", *dmin, *dmax, *dmax - *dmin + 1, w);
    return ER_OK;
}

double er_disparity_valid_fraction(const float *disp, long n)
{
    long i, k = 0;
    for (i = 0; i < n; i++)
        k += isfinite(disp[i]) != 0;
    return n > 0 ? (double)k / n : 0;
}

int er_disparity_legend_height(int W)
{
    int h = W / 24;
    return h < 12 ? 12 : h > 48 ? 48 : h;
}

double er_disparity_legend_step(double dmin, double dmax)
{
    /* 1, 2 or 5 times a power of ten, giving 3 to 10 ticks */
    double span = dmax - dmin, p, m[3] = {1, 2, 5};
    int k;
    if (!(span > 0))
        return 1;
    p = pow(10, floor(log10(span / 10)));
    for (k = 0; k < 3; k++)
        if (span / (m[k] * p) <= 10)
            return m[k] * p;
    return 10 * p;
}

/* A perceptual ramp, t in [0, 1]: dark blue, teal, green, yellow (a
 * piecewise-linear approximation of viridis, van der Walt & Smith 2015). */
static void ramp(unsigned char *c, double t)
{
    static const double k[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140},
                                   {94, 201, 98}, {253, 231, 37}};
    double u;
    int i, j;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    u = t * 4;
    i = (int)u;
    if (i > 3)
        i = 3;
    u -= i;
    for (j = 0; j < 3; j++)
        c[j] = (unsigned char)(k[i][j] + u * (k[i + 1][j] - k[i][j]) + 0.5);
}

void er_disparity_colour(unsigned char *rgb, const float *disp, int W, int H, double dmin,
                         double dmax)
{
    const int bar = er_disparity_legend_height(W);
    const double span = dmax > dmin ? dmax - dmin : 1, step = er_disparity_legend_step(dmin, dmax);
    long i;
    int x, y;
    for (i = 0; i < (long)W * H; i++) {
        unsigned char *c = rgb + 3 * i;
        if (isfinite(disp[i]))
            ramp(c, (disp[i] - dmin) / span);
        else
            c[0] = c[1] = c[2] = 0;
    }
    for (x = 0; x < W; x++) {
        double d0 = dmin + span * x / W, d1 = dmin + span * (x + 1) / W;
        /* a tick where a multiple of the step falls in this column */
        int tick = floor(d1 / step) > floor(d0 / step) || (x == 0 && fmod(dmin, step) == 0);
        for (y = 0; y < bar; y++) {
            unsigned char *c = rgb + 3 * ((long)(H + y) * W + x);
            if (tick && y < bar / 2)
                c[0] = c[1] = c[2] = 255;
            else
                ramp(c, (d0 - dmin) / span);
        }
    }
}

double er_disparity_sample(const float *d, int W, int H, double u, double v)
{
    int x = (int)floor(u), y = (int)floor(v), i, j;
    double fx = u - x, fy = v - y, s = 0, sw = 0;
    for (j = 0; j < 2; j++)
        for (i = 0; i < 2; i++) {
            int xx = x + i, yy = y + j;
            double w = (i ? fx : 1 - fx) * (j ? fy : 1 - fy);
            if (xx < 0 || yy < 0 || xx >= W || yy >= H || w <= 0)
                continue;
            if (isfinite(d[(long)yy * W + xx])) {
                s += w * d[(long)yy * W + xx];
                sw += w;
            }
        }
    return sw > 0.5 ? s / sw : NAN; /* at least half the weight valid */
}

long er_disparity_flow(float *uv, const float *disp, int W, int H,
                       const er_disparity_geometry *g, er_error *err)
{
    const int w0 = g->size0[0], h0 = g->size0[1];
    const double s = g->s, *H0 = g->H0, *H1 = g->H1;
    const er_lens *lens = g->lens;
    double H1i[9];
    long n = 0;
    int x, y;
    if (!er_mat3_inverse(H1i, H1))
        return er_fail(err, ER_ERR, "er_disparity_flow: H1 is singular");
    if (!(s > 0))
        return er_fail(err, ER_ERR, "er_disparity_flow: 's' must be positive");
    for (y = 0; y < h0; y++)
        for (x = 0; x < w0; x++) {
            float *o = uv + 2 * ((long)y * w0 + x);
            double u0, v0, u1, v1, d;
            o[0] = o[1] = NAN;
            double xu = x, yu = y;
            if (lens)
                er_lens_undistort(&xu, &yu, &lens[0], x, y);
            if (!er_homog_apply(&u0, &v0, H0, xu, yu))
                continue;
            d = er_disparity_sample(disp, W, H, (u0 + 0.5) / s - 0.5, (v0 + 0.5) / s - 0.5);
            if (!isfinite(d) || !er_homog_apply(&u1, &v1, H1i, u0 + d, v0))
                continue;
            if (lens && !er_lens_distort(&u1, &v1, &lens[1], u1, v1))
                continue;
            o[0] = (float)(u1 - x);
            o[1] = (float)(v1 - y);
            n++;
        }
    return n;
}

/* 1 when H^-1 (u, v) (distorted by L when not NULL) lies in the w x h image. */
static int inside(const double *Hi, double u, double v, const er_lens *L, const int *size)
{
    double x, y;
    return er_homog_apply(&x, &y, Hi, u, v) && (!L || er_lens_distort(&x, &y, L, x, y)) &&
           x >= -0.5 && y >= -0.5 && x <= size[0] - 0.5 && y <= size[1] - 0.5;
}

long er_disparity_mask(float *disp, int W, int H, const er_disparity_geometry *g,
                       er_error *err)
{
    const double s = g->s, *H0 = g->H0, *H1 = g->H1;
    const er_lens *lens = g->lens;
    const int *size0 = g->size0, *size1 = g->size1;
    double H0i[9], H1i[9];
    long n = 0;
    int x, y;
    if (!er_mat3_inverse(H0i, H0) || !er_mat3_inverse(H1i, H1))
        return er_fail(err, ER_ERR, "er_disparity_mask: a homography is singular");
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            float *d = &disp[(long)y * W + x];
            double u = (x + 0.5) * s - 0.5, v = (y + 0.5) * s - 0.5;
            if (!isfinite(*d))
                continue;
            if (!inside(H0i, u, v, lens ? &lens[0] : NULL, size0) ||
                !inside(H1i, u + *d, v, lens ? &lens[1] : NULL, size1)) {
                *d = NAN;
                n++;
            }
        }
    return n;
}

long er_disparity_flow_code(uint16_t *px, const float *uv, long n)
{
    long i, k = 0;
    for (i = 0; i < n; i++) {
        int ok = isfinite(uv[2 * i]) && isfinite(uv[2 * i + 1]) && fabs(uv[2 * i]) < 511 &&
                 fabs(uv[2 * i + 1]) < 511;
        px[3 * i] = ok ? (uint16_t)floor(64.0 * uv[2 * i] + 32768.5) : 0;
        px[3 * i + 1] = ok ? (uint16_t)floor(64.0 * uv[2 * i + 1] + 32768.5) : 0;
        px[3 * i + 2] = (uint16_t)ok;
        k += ok;
    }
    return k;
}

int er_dense_disparity(er_dense *out, er_image **g0, er_image **g1, const double *range,
                       const er_dense_params *p, er_error *err)
{
    er_image **g[2] = {g0, g1};
    int k, w, h;
    memset(out, 0, sizeof *out);
    if ((*g0)->w != (*g1)->w || (*g0)->h != (*g1)->h)
        return er_fail(err, ER_ERR, "the rectified images differ in size (%dx%d, %dx%d)",
                       (*g0)->w, (*g0)->h, (*g1)->w, (*g1)->h);
    /* the matcher's memory grows with pixels x disparities: reduced copies */
    er_reduce_size((*g0)->w, (*g0)->h, p->max_pixels > 0 ? p->max_pixels : ER_REDUCE_NO_LIMIT,
                   &w, &h);
    out->s = (double)w / (p->rect_width > 0 ? p->rect_width : (*g0)->w);
    for (k = 0; k < 2 && (w != (*g[1])->w || h != (*g[1])->h); k++) { /* both, or neither */
        er_image *red = er_reduce(*g[k], w, h, err);
        if (!red)
            return ER_ERR;
        er_image_delete(*g[k]);
        *g[k] = red;
    }
    if (er_disparity_search(&out->dmin, &out->dmax, range, out->s, w, err) != ER_OK)
        return ER_ERR;
    if ((double)w * (out->dmax - out->dmin + 1) > ER_DENSE_MAX_COST)
        return er_fail(err, ER_ERR, "a dense matcher on %dx%d pixels over %d disparities would "
                       "need about %.1f GB (its cost grows with width x disparities): reduce "
                       "the images (--max-pixels)", w, h, out->dmax - out->dmin + 1,
                       (double)w * (out->dmax - out->dmin + 1) * ER_DENSE_BYTES_PER_COST / 1e9);
    if (!(out->d = malloc((size_t)w * h * sizeof *out->d)))
        return er_fail(err, ER_ERR_ALLOC, "out of memory (%dx%d disparities)", w, h);
    out->w = w;
    out->h = h;
    if (p->match(out->d, *g0, *g1, out->dmin, out->dmax, p->ctx, err) != ER_OK) {
        free(out->d);
        out->d = NULL;
        return ER_ERR;
    }
    return ER_OK;
}
