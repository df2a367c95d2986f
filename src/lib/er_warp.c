/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_warp.c - see er_warp.h */
#define _POSIX_C_SOURCE 200809L
#include "er_warp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_linalg.h"
#include "er_parallel.h"

/* GCC and Clang: inline the specialised copies of the kernels (their
 * interpolation and channel count are constants there); elsewhere a plain
 * inline. */
#if defined(__GNUC__)
#define ER_SPECIALISE static inline __attribute__((always_inline))
#else
#define ER_SPECIALISE static inline
#endif

/* GCC's and Clang's vector extension: four floats, one per lane.  The
 * three-channel kernels below run their three sums in three lanes; each
 * lane does the scalar code's operations in the scalar code's order (ISO C
 * mode: no contraction into FMA), so the values are the same, bit for bit. */
#if defined(__GNUC__)
#define ER_WARP_V4 1
typedef float er_v4 __attribute__((vector_size(16)));
#else
#define ER_WARP_V4 0
#endif

/* B-spline prefilter (causal + anticausal recursions, for each pole z, with
 * mirror boundaries; Unser 1999, Box 2) of m lines of n samples side by
 * side: sample i of line j at p[i * stride + j].  A row of c channels is c
 * lines (stride c); m adjacent columns are m lines (stride: the row).
 * tmp: n * m doubles. */
static void spline_lines(float *p, int n, size_t stride, int m, double *tmp)
{
    static const double poles[2] = {-0.43057534709997379, -0.043096288203264653};
    double gain = 1;
    int i, j, k;
    if (n < 2)
        return;
    for (k = 0; k < 2; k++)
        gain *= (1 - poles[k]) * (1 - 1 / poles[k]);
    for (i = 0; i < n; i++)
        for (j = 0; j < m; j++)
            tmp[(size_t)i * m + j] = p[(size_t)i * stride + j] * gain;
    /* The boundary conditions of the half-sample symmetric extension
     * s(-1 - k) = s(k), the one the sampler reads (er_image_mirror()): Briand &
     * Monasse, "Theory and practice of image B-spline interpolation", IPOL
     * 2018, section 4: c+(0) = s(0) + z sum_{k >= 0} z^k s(k) (the sum over
     * the mirrored signal, truncated at a relative 1e-9), and
     * c-(n - 1) = z / (z - 1) c+(n - 1). */
    for (k = 0; k < 2; k++) {
        double z = poles[k], *last = tmp + (size_t)(n - 1) * m;
        int horizon = (int)ceil(log(1e-9) / log(fabs(z)));
        for (j = 0; j < m; j++) {
            double zn = 1, sum = 0;
            for (i = 0; i < horizon; i++) {
                sum += zn * tmp[(size_t)er_image_mirror(i, n) * m + j];
                zn *= z;
            }
            tmp[j] = tmp[j] + z * sum;
        }
        for (i = 1; i < n; i++) {
            double *t = tmp + (size_t)i * m;
            for (j = 0; j < m; j++)
                t[j] += z * t[j - m];
        }
        for (j = 0; j < m; j++)
            last[j] = z / (z - 1) * last[j];
        for (i = n - 2; i >= 0; i--) {
            double *t = tmp + (size_t)i * m;
            for (j = 0; j < m; j++)
                t[j] = z * (t[j + m] - t[j]);
        }
    }
    for (i = 0; i < n; i++)
        for (j = 0; j < m; j++)
            p[(size_t)i * stride + j] = (float)tmp[(size_t)i * m + j];
}

/* The prefilter's work for one thread: rows t, t + T, ... (pass 0), then
 * blocks of ER_SPLINE_BLOCK columns t, t + T, ... (pass 1). */
#define ER_SPLINE_BLOCK 64
typedef struct {
    er_image *in;
    int t, T, pass, fail;
} spline_job;

static void *spline_rows(void *arg)
{
    spline_job *j = arg;
    er_image *in = j->in;
    size_t rs = (size_t)in->c * in->w;
    int n = j->pass ? in->h : in->w, m = j->pass ? ER_SPLINE_BLOCK : in->c, b;
    int nb = j->pass ? (int)((rs + ER_SPLINE_BLOCK - 1) / ER_SPLINE_BLOCK) : in->h;
    double *tmp = malloc(sizeof *tmp * (size_t)n * m);
    if (!tmp) {
        j->fail = 1;
        return NULL;
    }
    for (b = j->t; b < nb; b += j->T)
        if (j->pass) {
            size_t j0 = (size_t)b * ER_SPLINE_BLOCK;
            spline_lines(in->data + j0, n, rs, rs - j0 < (size_t)m ? (int)(rs - j0) : m, tmp);
        } else {
            spline_lines(in->data + rs * b, n, (size_t)in->c, m, tmp);
        }
    free(tmp);
    return NULL;
}

int er_warp_prepare(er_image *in, er_interp interp, int nthreads, er_error *err)
{
    spline_job jobs[ER_WARP_MAX_THREADS];
    int pass, t;
    if (interp != ER_INTERP_SPLINE)
        return ER_OK;
    nthreads = nthreads < 1 ? 1 : nthreads > ER_WARP_MAX_THREADS ? ER_WARP_MAX_THREADS : nthreads;
    for (pass = 0; pass < 2; pass++) { /* the rows, then the columns */
        for (t = 0; t < nthreads; t++) {
            jobs[t].in = in;
            jobs[t].t = t;
            jobs[t].T = nthreads;
            jobs[t].pass = pass;
            jobs[t].fail = 0;
        }
        er_parallel(spline_rows, jobs, sizeof *jobs, nthreads);
        for (t = 0; t < nthreads; t++)
            if (jobs[t].fail)
                return er_fail(err, ER_ERR_ALLOC, "out of memory");
    }
    return ER_OK;
}

/* Interpolation weights of the taps i0 .. i0+n-1 around t. */
ER_SPECIALISE void keys_weights(float *w, double t) /* t in [0,1): taps -1..2 */
{
    const double a = -0.5;
    double t2 = t * t, t3 = t2 * t;
    w[0] = (float)(a * (t3 - 2 * t2 + t));
    w[1] = (float)((a + 2) * t3 - (a + 3) * t2 + 1);
    w[2] = (float)(-(a + 2) * t3 + (2 * a + 3) * t2 - a * t);
    w[3] = (float)(a * (t2 - t3));
}

static double bspline5(double x)
{
    x = fabs(x);
    if (x < 1) {
        double x2 = x * x, x4 = x2 * x2;
        return (66 - 60 * x2 + 30 * x4 - 10 * x4 * x) / 120;
    }
    if (x < 2) {
        double y = 2 - x, y2 = y * y;
        double z = 3 - x, z2 = z * z;
        return (z2 * z2 * z - 6 * y2 * y2 * y) / 120;
    }
    if (x < 3) {
        double z = 3 - x, z2 = z * z;
        return z2 * z2 * z / 120;
    }
    return 0;
}

static void spline_weights(float *w, double t) /* taps -2..3 */
{
    int i;
    for (i = 0; i < 6; i++)
        w[i] = (float)bspline5(t - (i - 2));
}

/* The interpolated value of the (prepared) input at (u, v), inside the
 * domain, into o[c]. */
static inline void sample(float *o, const er_image *in, double u, double v,
                          er_interp interp)
{
    const int c = in->c, w = in->w, h = in->h;
    const size_t rs = (size_t)c * w;
    int iu = (int)floor(u), iv = (int)floor(v), n, off, i, j, k;
    double tu = u - iu, tv = v - iv;
    float wu[6], wv[6], acc[4] = {0, 0, 0, 0};
    if (interp == ER_INTERP_BILINEAR) {
        n = 2; off = 0;
        wu[0] = (float)(1 - tu); wu[1] = (float)tu;
        wv[0] = (float)(1 - tv); wv[1] = (float)tv;
    } else if (interp == ER_INTERP_BICUBIC) {
        n = 4; off = -1;
        keys_weights(wu, tu);
        keys_weights(wv, tv);
    } else {
        n = 6; off = -2;
        spline_weights(wu, tu);
        spline_weights(wv, tv);
    }
    if (iu + off >= 0 && iu + off + n <= w && iv + off >= 0 && iv + off + n <= h) {
        const float *p = in->data + (size_t)(iv + off) * rs + (size_t)c * (iu + off);
        /* separable: each row interpolated horizontally, then the rows;
         * constant channel counts let the compiler unroll */
        if (c == 3) {
            for (j = 0; j < n; j++, p += rs) {
                float r0 = 0, r1 = 0, r2 = 0;
                for (i = 0; i < n; i++) {
                    r0 += wu[i] * p[3 * i];
                    r1 += wu[i] * p[3 * i + 1];
                    r2 += wu[i] * p[3 * i + 2];
                }
                acc[0] += wv[j] * r0;
                acc[1] += wv[j] * r1;
                acc[2] += wv[j] * r2;
            }
        } else if (c == 1) {
            for (j = 0; j < n; j++, p += rs) {
                float r0 = 0;
                for (i = 0; i < n; i++)
                    r0 += wu[i] * p[i];
                acc[0] += wv[j] * r0;
            }
        } else {
            for (j = 0; j < n; j++, p += rs)
                for (i = 0; i < n; i++) {
                    float ww = wu[i] * wv[j];
                    for (k = 0; k < c; k++)
                        acc[k] += ww * p[c * i + k];
                }
        }
    } else {
        int xs[6], ys[6];
        for (i = 0; i < n; i++) {
            xs[i] = er_image_mirror(iu + off + i, w);
            ys[i] = er_image_mirror(iv + off + i, h);
        }
        for (j = 0; j < n; j++)
            for (i = 0; i < n; i++) {
                const float *p = in->data + (size_t)ys[j] * rs + (size_t)c * xs[i];
                float ww = wu[i] * wv[j];
                for (k = 0; k < c; k++)
                    acc[k] += ww * p[k];
            }
    }
    for (k = 0; k < c; k++)
        o[k] = acc[k];
}

/* Input pixels per output pixel at (x, y), squared (local_scale2), and
 * itself: the largest singular value of the Jacobian of (u, v) = H^-1 (x, y). */
static double local_scale2(const double *Hi, double x, double y)
{
    double z = Hi[6] * x + Hi[7] * y + Hi[8], iz = 1 / z;
    double u = (Hi[0] * x + Hi[1] * y + Hi[2]) * iz, v = (Hi[3] * x + Hi[4] * y + Hi[5]) * iz;
    double a = (Hi[0] - u * Hi[6]) * iz, b = (Hi[1] - u * Hi[7]) * iz;
    double c = (Hi[3] - v * Hi[6]) * iz, d = (Hi[4] - v * Hi[7]) * iz;
    double t = a * a + b * b + c * c + d * d, det = a * d - b * c, q = 0.25 * t * t - det * det;
    return 0.5 * t + sqrt(q > 0 ? q : 0); /* fmax(0, q), inlined: the loop vectorises */
}

static double local_scale(const double *Hi, double x, double y)
{
    return sqrt(local_scale2(Hi, x, y));
}

/* H^-1 of (x, y); 0 when outside the input domain. */
static inline int inverse_map(double *u, double *v, const double *Hi, double x, double y,
                       int w, int h)
{
    double z = Hi[6] * x + Hi[7] * y + Hi[8];
    if (!(z > 0 || z < 0))
        return 0;
    *u = (Hi[0] * x + Hi[1] * y + Hi[2]) / z;
    *v = (Hi[3] * x + Hi[4] * y + Hi[5]) / z;
    return *u >= -0.5 && *u <= w - 0.5 && *v >= -0.5 && *v <= h - 0.5;
}

/* The level of a pixel of local scale ls: t = 2 log2(ls), level floor(t)
 * blended with the next by the weight *w = t - floor(t) (0 at the last). */
/* 2^-o: the coordinates of octave o are those of the input times this. */
static const double octave_scale[ER_WARP_LEVELS / 2 + 1] = {
    1, 0.5, 0.25, 0.125, 0.0625, 0.03125, 0.015625, 0.0078125, 0.00390625};

/* The same from t = 2 log2(ls) = log2(ls^2). */
static int level_at(const er_warp_levels *L, double t, double *w)
{
    int k;
    if (!(t < L->n - 1)) { /* beyond the last level (or not finite): the last */
        *w = 0;
        return L->n - 1;
    }
    if (!(t > 0)) { /* no shrink: level 0 alone */
        *w = 0;
        return 0;
    }
    k = (int)t; /* floor, t > 0 (floor() is a call without SSE4.1) */
    *w = t - k;
    return k;
}

static int level_of(const er_warp_levels *L, double ls, double *w)
{
    return level_at(L, 2 * log2(ls), w);
}

/* The value at (u, v) of the input seen at the local scale ls, from the
 * prefiltered levels: level t = 2 log2(ls), blended between its two
 * neighbours (coordinates of octave o: u / 2^o, v / 2^o). */
static void sample_levels(float *o, const er_warp_levels *L, double u, double v, double ls,
                          er_interp interp)
{
    double w;
    int k = level_of(L, ls, &w), c = L->level[0]->c, i;
    float o2[4];
    if (L->sigma1 > 0) {
        sample(o, L->level[1], u * octave_scale[L->octave1], v * octave_scale[L->octave1],
               interp);
        return;
    }
    {
        double f = ldexp(1.0, -(k / 2));
        sample(o, L->level[k], u * f, v * f, interp);
    }
    if (w > 0) {
        double f = ldexp(1.0, -((k + 1) / 2));
        sample(o2, L->level[k + 1], u * f, v * f, interp);
        for (i = 0; i < c; i++)
            o[i] = (float)((1 - w) * o[i] + w * o2[i]);
    }
}

static int row_impl(float *row, unsigned char *mask, int W, int y, const er_image *in,
                    const er_warp_levels *L, const double *Hi, er_interp interp, float fill,
                    int antialias, int *max_samples);

static int row_impl(float *row, unsigned char *mask, int W, int y, const er_image *in,
                    const er_warp_levels *L, const double *Hi, er_interp interp, float fill,
                    int antialias, int *max_samples)
{
    const int c = in->c;
    int x, k, valid = 0;
    for (x = 0; x < W; x++) {
        double u, v;
        float *o = row + (size_t)c * x;
        int n = 1;
        double r = 0;
        if (!inverse_map(&u, &v, Hi, x, y, in->w, in->h)) {
            for (k = 0; k < c; k++)
                o[k] = fill;
            if (mask)
                mask[x] = 0;
            continue;
        }
        valid++;
        if (mask)
            mask[x] = 255;
        if (antialias && L) {
            double ls = local_scale(Hi, x, y);
            if (ls > ER_WARP_AA_SCALE && L->n > 1) { /* sigma >= 0.3 px: see below */
                sample_levels(o, L, u, v, ls, interp);
                if (max_samples && L->sigma1 <= 0 && 2 > *max_samples)
                    *max_samples = 2;
                continue;
            }
        } else if (antialias) {
            /* s input pixels per output pixel; the blur an alias-free
             * sampling needs is a Gaussian of sigma 0.8 sqrt(s^2 - 1) input
             * pixels (IPOL's homography tool), here a tent of the same
             * variance, half-width r = sqrt(6) sigma */
            double ls = local_scale(Hi, x, y);
            r = ls > 1 ? 1.96 * sqrt(ls * ls - 1) : 0;
            if (r >= 0.735) { /* sigma >= 0.3 px; below, the Gaussian's side
                                 weights are under 0.4%: invisible in 8 bits */
                n = r >= 8 ? 16 : (int)ceil(2 * r); /* (r may be inf: no cast of it) */
                n = n < 2 ? 2 : n > 16 ? 16 : n;
                r /= ls; /* in output pixels */
            }
        }
        if (n == 1) {
            sample(o, in, u, v, interp);
        } else {
            /* n x n samples over [-r, r]^2 output pixels around (x, y),
             * tent weights */
            double acc[4] = {0, 0, 0, 0}, wsum = 0;
            float sm[4];
            int i, j;
            for (j = 0; j < n; j++)
                for (i = 0; i < n; i++) {
                    double tx = (i + 0.5) * 2.0 / n - 1, ty = (j + 0.5) * 2.0 / n - 1;
                    double wt = (1 - fabs(tx)) * (1 - fabs(ty)), su, sv;
                    if (!inverse_map(&su, &sv, Hi, x + r * tx, y + r * ty, in->w, in->h))
                        continue;
                    sample(sm, in, su, sv, interp);
                    for (k = 0; k < c; k++)
                        acc[k] += wt * sm[k];
                    wsum += wt;
                }
            for (k = 0; k < c; k++)
                o[k] = (float)(acc[k] / wsum);
        }
        if (max_samples && n > *max_samples)
            *max_samples = n;
    }
    return valid;
}

/* Rows are given to the threads in bands of ER_BAND rows, and the rows of
 * a band that need no anti-aliasing are resampled in tiles of ER_TILE
 * columns: a tile reads a small part of the input (a row by row order
 * reads one input row per 50 output columns for a rotation of 1 degree,
 * which leaves the cache). */
#define ER_BAND 32
#define ER_TILE 256

static inline unsigned char to_byte(float v)
{
    v = v > 0.0f ? v : 0.0f; /* NaN -> 0 */
    v = v < 255.0f ? v : 255.0f;
    return (unsigned char)(int)(v + 0.5f);
}

/* The largest local scale along output row y (33 points, as
 * er_warp_max_scale does over the image). */
static double row_max_scale(const double *Hi, int W, int y)
{
    double smax = 0;
    int i;
    for (i = 0; i <= ER_WARP_SCALE_GRID; i++) {
        double ls = local_scale(Hi, (W - 1) * (double)i / ER_WARP_SCALE_GRID, y);
        smax = isfinite(ls) ? fmax(smax, ls) : HUGE_VAL;
    }
    return smax;
}

/* sample() for a constant interpolation and channel count (c = 1 or 3):
 * the value at (u, v), inside the domain, into a[0 .. 2]. */
/* The taps' weights of sample() at the fractions (tu, tv) (bicubic and
 * spline; bilinear uses the fractions themselves). */
ER_SPECIALISE void tap_weights(float *wu, float *wv, double tu, double tv,
                               const er_interp interp)
{
    if (interp == ER_INTERP_BICUBIC) {
        keys_weights(wu, tu);
        keys_weights(wv, tv);
    } else if (interp == ER_INTERP_SPLINE) {
        spline_weights(wu, tu);
        spline_weights(wv, tv);
    }
}

/* The interpolated value from the taps at p (rows rs apart) into a[0 .. 2].
 * lane_safe: one float may be read past the last tap (not the image's
 * last sample). */
ER_SPECIALISE void accumulate(float *a, const float *p, size_t rs, const float *wu,
                              const float *wv, double tu, double tv, const er_interp interp,
                              const int c, int lane_safe)
{
    const int n = interp == ER_INTERP_BILINEAR ? 2 : interp == ER_INTERP_BICUBIC ? 4 : 6;
    float a0 = 0, a1 = 0, a2 = 0;
    int i, j;
    if (interp == ER_INTERP_BILINEAR) {
        const float fu = (float)tu, fv = (float)tv;
        const float *q = p + rs;
        float t0 = p[0] + fu * (p[c] - p[0]), b0 = q[0] + fu * (q[c] - q[0]);
        a0 = t0 + fv * (b0 - t0); /* three linear interpolations */
        if (c == 3) {
            float t1 = p[1] + fu * (p[4] - p[1]), b1 = q[1] + fu * (q[4] - q[1]);
            float t2 = p[2] + fu * (p[5] - p[2]), b2 = q[2] + fu * (q[5] - q[2]);
            a1 = t1 + fv * (b1 - t1);
            a2 = t2 + fv * (b2 - t2);
        }
    } else if (ER_WARP_V4 && c == 3 && lane_safe) {
#if ER_WARP_V4
        er_v4 acc = {0, 0, 0, 0};
        for (j = 0; j < n; j++, p += rs) {
            er_v4 r = {0, 0, 0, 0}, q;
            for (i = 0; i < n; i++) {
                memcpy(&q, p + 3 * i, sizeof q); /* lane 3: the next sample, unused */
                r += wu[i] * q;
            }
            acc += wv[j] * r;
        }
        a0 = acc[0];
        a1 = acc[1];
        a2 = acc[2];
#endif
    } else {
        for (j = 0; j < n; j++, p += rs) {
            float r0 = 0, r1 = 0, r2 = 0;
            if (c == 3)
                for (i = 0; i < n; i++) {
                    r0 += wu[i] * p[3 * i];
                    r1 += wu[i] * p[3 * i + 1];
                    r2 += wu[i] * p[3 * i + 2];
                }
            else
                for (i = 0; i < n; i++)
                    r0 += wu[i] * p[i];
            a0 += wv[j] * r0;
            a1 += wv[j] * r1;
            a2 += wv[j] * r2;
        }
    }
    a[0] = a0;
    if (c == 3) {
        a[1] = a1;
        a[2] = a2;
    }
}

/* Whether the taps of (iu, iv) all lie inside a w x h image. */
ER_SPECIALISE int taps_inside(int iu, int iv, int w, int h, const er_interp interp)
{
    const int n = interp == ER_INTERP_BILINEAR ? 2 : interp == ER_INTERP_BICUBIC ? 4 : 6;
    const int off = interp == ER_INTERP_BILINEAR ? 0 : interp == ER_INTERP_BICUBIC ? -1 : -2;
    return iu + off >= 0 && iu + off + n <= w && iv + off >= 0 && iv + off + n <= h;
}

/* Whether the last tap of (iu, iv) (inside) is not the image's last pixel:
 * then a read of one float past its last sample stays in the image. */
ER_SPECIALISE int taps_not_last(int iu, int iv, int w, int h, const er_interp interp)
{
    const int n = interp == ER_INTERP_BILINEAR ? 2 : interp == ER_INTERP_BICUBIC ? 4 : 6;
    const int off = interp == ER_INTERP_BILINEAR ? 0 : interp == ER_INTERP_BICUBIC ? -1 : -2;
    return iu + off + n < w || iv + off + n < h;
}

/* The first tap of (iu, iv) in an image of c channels. */
ER_SPECIALISE const float *first_tap(const er_image *in, int iu, int iv,
                                     const er_interp interp, const int c)
{
    const int off = interp == ER_INTERP_BILINEAR ? 0 : interp == ER_INTERP_BICUBIC ? -1 : -2;
    return in->data + (size_t)(iv + off) * c * in->w + (size_t)c * (iu + off);
}

/* sample() for a constant interpolation and channel count (c = 1 or 3):
 * the value at (u, v), inside the domain, into a[0 .. 2]; (iu, iv) its
 * floor, (tu, tv) the fractions. */
ER_SPECIALISE void kernel_at(float *a, const er_image *in, double u, double v, int iu,
                             int iv, double tu, double tv, const er_interp interp, const int c)
{
    float wu[6], wv[6];
    if (!taps_inside(iu, iv, in->w, in->h, interp)) {
        sample(a, in, u, v, interp); /* near the border: mirrored taps */
        return;
    }
    tap_weights(wu, wv, tu, tv, interp);
    accumulate(a, first_tap(in, iu, iv, interp, c), (size_t)c * in->w, wu, wv, tu, tv, interp,
               c, taps_not_last(iu, iv, in->w, in->h, interp));
}

ER_SPECIALISE void kernel(float *a, const er_image *in, double u, double v,
                          const er_interp interp, const int c)
{
    int iu = (int)(u + 1) - 1, iv = (int)(v + 1) - 1; /* floor: u, v > -1 */
    kernel_at(a, in, u, v, iu, iv, u - iu, v - iv, interp, c);
}

/* kernel() at the same point of two images of the same size (two levels
 * of one octave): the weights computed once, the same values as two calls. */
ER_SPECIALISE void kernel_pair(float *a, float *b, const er_image *in0, const er_image *in1,
                               double u, double v, const er_interp interp, const int c)
{
    int iu = (int)(u + 1) - 1, iv = (int)(v + 1) - 1;
    double tu = u - iu, tv = v - iv;
    float wu[6], wv[6];
    if (!taps_inside(iu, iv, in0->w, in0->h, interp)) {
        sample(a, in0, u, v, interp);
        sample(b, in1, u, v, interp);
        return;
    }
    tap_weights(wu, wv, tu, tv, interp);
    accumulate(a, first_tap(in0, iu, iv, interp, c), (size_t)c * in0->w, wu, wv, tu, tv, interp,
               c, taps_not_last(iu, iv, in0->w, in0->h, interp));
    accumulate(b, first_tap(in1, iu, iv, interp, c), (size_t)c * in1->w, wu, wv, tu, tv, interp,
               c, taps_not_last(iu, iv, in1->w, in1->h, interp));
}

/* Output pixels x0 .. x1 - 1 of row y (x1 - x0 <= ER_TILE), straight to
 * bytes (o and mask point at pixel x0), for a constant interpolation and
 * channel count (c = 1 or 3), one division per pixel.  Without levels: the
 * samples of row_impl with n = 1 (no anti-aliasing); with them: those
 * of the levels' anti-aliasing (sample_levels, the local scale pixel by
 * pixel).  Returns the number of pixels inside the input. */
ER_SPECIALISE long fast_row(unsigned char *o, int c_out, unsigned char *mask, int x0, int x1,
                            int y, const er_image *in, const er_warp_levels *L,
                            const double *Hi, const er_interp interp, const int c,
                            unsigned char fill, int *used_levels)
{
    const int w = in->w, h = in->h;
    const double nu = Hi[1] * y + Hi[2], nv = Hi[4] * y + Hi[5], nz = Hi[7] * y + Hi[8];
    double us[ER_TILE], vs[ER_TILE], ls2s[ER_TILE];
    int ius[ER_TILE], ivs[ER_TILE];
    long valid = 0;
    int x, k;
    /* the coordinates first, and their floors: a loop the compiler
     * vectorises (divisions, conversions; clamped first, so that no
     * conversion overflows, NaN included) */
    for (x = x0; x < x1; x++) {
        double z = Hi[6] * x + nz, u = (Hi[0] * x + nu) / z, v = (Hi[3] * x + nv) / z;
        double uc = u >= -1 ? u : -1, vc = v >= -1 ? v : -1;
        uc = uc <= w ? uc : w;
        vc = vc <= h ? vc : h;
        us[x - x0] = u;
        vs[x - x0] = v;
        ius[x - x0] = (int)(uc + 1) - 1;
        ivs[x - x0] = (int)(vc + 1) - 1;
    }
    if (L) /* the local scales, in a loop of their own (vectorised) */
        for (x = x0; x < x1; x++)
            ls2s[x - x0] = local_scale2(Hi, x, y);
    for (x = x0; x < x1; x++, o += c_out) {
        double u = us[x - x0], v = vs[x - x0], ls2;
        float a[3], b[3];
        int in_dom = u >= -0.5 && u <= w - 0.5 && v >= -0.5 && v <= h - 0.5;
        if (mask)
            mask[x - x0] = in_dom ? 255 : 0;
        if (!in_dom) {
            for (k = 0; k < c_out; k++)
                o[k] = fill;
            continue;
        }
        valid++;
        if (!L || (ls2 = ls2s[x - x0]) <= ER_WARP_AA_SCALE * ER_WARP_AA_SCALE || L->n < 2) {
            int iu = ius[x - x0], iv = ivs[x - x0];
            kernel_at(a, in, u, v, iu, iv, u - iu, v - iv, interp, c);
        } else if (L->sigma1 > 0) { /* one level for all the shrunk pixels */
            const double f1 = octave_scale[L->octave1];
            kernel(a, L->level[1], u * f1, v * f1, interp, c);
        } else { /* sample_levels */
            double wt, f;
            int lv = level_at(L, log2(ls2), &wt);
            *used_levels = 1;
            f = octave_scale[lv / 2]; /* the coordinates of octave lv / 2 */
            if (wt > 0 && lv % 2 == 0) { /* levels lv, lv + 1 share the octave */
                kernel_pair(a, b, L->level[lv], L->level[lv + 1], u * f, v * f, interp, c);
            } else {
                kernel(a, L->level[lv], u * f, v * f, interp, c);
                if (wt > 0)
                    kernel(b, L->level[lv + 1], u * f * 0.5, v * f * 0.5, interp, c);
            }
            if (wt > 0)
                for (k = 0; k < c; k++)
                    a[k] = (float)((1 - wt) * a[k] + wt * b[k]);
        }
        o[0] = to_byte(a[0]);
        if (c_out == 3) {
            o[1] = to_byte(a[c == 3 ? 1 : 0]);
            o[2] = to_byte(a[c == 3 ? 2 : 0]);
        }
    }
    return valid;
}

/* fast_row's specialised copies (L NULL: no anti-aliasing). */
static long fast_row_any(unsigned char *o, int c_out, unsigned char *mask, int x0, int x1,
                         int y, const er_image *in, const er_warp_levels *L, const double *Hi,
                         er_interp interp, unsigned char fill, int *used_levels)
{
#define ER_FAST(I, C) fast_row(o, c_out, mask, x0, x1, y, in, L, Hi, I, C, fill, used_levels)
    if (in->c == 3)
        return interp == ER_INTERP_BILINEAR  ? ER_FAST(ER_INTERP_BILINEAR, 3)
               : interp == ER_INTERP_BICUBIC ? ER_FAST(ER_INTERP_BICUBIC, 3)
                                             : ER_FAST(ER_INTERP_SPLINE, 3);
    return interp == ER_INTERP_BILINEAR  ? ER_FAST(ER_INTERP_BILINEAR, 1)
           : interp == ER_INTERP_BICUBIC ? ER_FAST(ER_INTERP_BICUBIC, 1)
                                         : ER_FAST(ER_INTERP_SPLINE, 1);
#undef ER_FAST
}

long er_warp_line_to_bytes(const er_warp_target *t, const er_image *prepared,
                           const double *A, er_interp interp)
{
    unsigned char *out = t->out;
    const int c_out = t->c_out, W = t->W;
    /* the map as a homography whose output row does not matter: u = A0 x +
     * A1, v = A2 x + A3 (z = 1) */
    const double Hi[9] = {A[0], 0, A[1], A[2], 0, A[3], 0, 0, 1};
    long valid = 0;
    int xb, used = 0;
    if (prepared->c != 1 && prepared->c != 3)
        return -1;
    for (xb = 0; xb < W; xb += ER_TILE)
        valid += fast_row_any(out + (size_t)c_out * xb, c_out, NULL, xb,
                              xb + ER_TILE < W ? xb + ER_TILE : W, 0, prepared, NULL, Hi,
                              interp, to_byte(t->fill), &used);
    return valid;
}

typedef struct {
    unsigned char *out, *mask;
    int c_out, W, H, y0, step, antialias, max_samples;
    const er_image *in;
    const er_warp_levels *levels;
    const double *Hi;
    er_interp interp;
    float fill;
    long valid;
    int fail;
} warp_job;

static void *warp_rows(void *arg)
{
    warp_job *j = arg;
    const int c = j->in->c;
    float *row = malloc((size_t)j->W * c * sizeof *row);
    int yb, y, x, k;
    if (!row) {
        j->fail = 1;
        return NULL;
    }
    for (yb = j->y0 * ER_BAND; yb < j->H; yb += j->step * ER_BAND) {
        int ye = yb + ER_BAND < j->H ? yb + ER_BAND : j->H, xb, used = 0;
        unsigned char fast[ER_BAND]; /* 0: row_impl, 1: no anti-aliasing, 2: levels */
        /* rows that need no anti-aliasing (all of them without it) and rows
         * anti-aliased by the levels: the specialised path, tile by tile */
        for (y = yb; y < ye; y++)
            fast[y - yb] = !(c == 1 || c == 3) ? 0
                           : !j->antialias || row_max_scale(j->Hi, j->W, y) < ER_WARP_AA_SKIP_SCALE ? 1
                           : j->levels ? 2 : 0;
        for (xb = 0; xb < j->W; xb += ER_TILE) {
            int xe = xb + ER_TILE < j->W ? xb + ER_TILE : j->W;
            for (y = yb; y < ye; y++)
                if (fast[y - yb])
                    j->valid += fast_row_any(
                        j->out + ((size_t)j->W * y + xb) * j->c_out, j->c_out,
                        j->mask ? j->mask + (size_t)j->W * y + xb : NULL, xb, xe, y, j->in,
                        fast[y - yb] == 2 ? j->levels : NULL, j->Hi, j->interp,
                        to_byte(j->fill), &used);
        }
        if (used && j->max_samples < 2)
            j->max_samples = 2; /* two levels blended */
        for (y = yb; y < ye; y++) {
            unsigned char *o = j->out + (size_t)j->W * j->c_out * y;
            if (fast[y - yb])
                continue;
            j->valid += row_impl(row, j->mask ? j->mask + (size_t)j->W * y : NULL, j->W, y,
                                 j->in, j->levels, j->Hi, j->interp, j->fill, j->antialias,
                                 &j->max_samples);
            for (x = 0; x < j->W; x++)
                for (k = 0; k < j->c_out; k++)
                    o[(size_t)j->c_out * x + k] = to_byte(row[(size_t)c * x + (c == 1 ? 0 : k)]);
        }
    }
    free(row);
    return NULL;
}

static long to_bytes(unsigned char *out, int c_out, unsigned char *mask, int W, int H,
                     const er_image *in, const er_warp_levels *levels, const double *Hi,
                     er_interp interp, float fill, int antialias, int nthreads,
                     int *max_samples)
{
    warp_job jobs[ER_WARP_MAX_THREADS];
    int t;
    long valid = 0;
    if (nthreads < 1)
        nthreads = 1;
    if (nthreads > ER_WARP_MAX_THREADS)
        nthreads = ER_WARP_MAX_THREADS;
    /* the local scale of a homography varies smoothly: when it stays below
     * ER_WARP_AA_SKIP_SCALE on a 33 x 33 grid of the output (no filter is
     * used below ER_WARP_AA_SCALE),
     * no pixel needs anti-aliasing: skip the test */
    if (antialias && er_warp_max_scale(Hi, W, H) < ER_WARP_AA_SKIP_SCALE)
        antialias = 0;
    /* one job per thread: the same task, rows t, t + nthreads, ... */
    memset(&jobs[0], 0, sizeof jobs[0]);
    jobs[0].out = out;
    jobs[0].mask = mask;
    jobs[0].c_out = c_out;
    jobs[0].W = W;
    jobs[0].H = H;
    jobs[0].step = nthreads;
    jobs[0].in = in;
    jobs[0].levels = levels;
    jobs[0].Hi = Hi;
    jobs[0].interp = interp;
    jobs[0].fill = fill;
    jobs[0].antialias = antialias;
    jobs[0].max_samples = 1;
    for (t = 1; t < nthreads; t++) {
        jobs[t] = jobs[0];
        jobs[t].y0 = t;
    }
    er_parallel(warp_rows, jobs, sizeof *jobs, nthreads);
    if (max_samples)
        *max_samples = 1;
    for (t = 0; t < nthreads; t++) {
        if (jobs[t].fail)
            return -1;
        valid += jobs[t].valid;
        if (max_samples && jobs[t].max_samples > *max_samples)
            *max_samples = jobs[t].max_samples;
    }
    return valid;
}

long er_warp_to_bytes(const er_warp_target *t, const er_image *in, const double *Hi,
                      er_interp interp, int antialias, int *max_samples)
{
    return to_bytes(t->out, t->c_out, t->mask, t->W, t->H, in, NULL, Hi, interp, t->fill,
                    antialias, t->nthreads, max_samples);
}

long er_warp_levels_to_bytes(const er_warp_target *t, const er_warp_levels *levels,
                             const double *Hi, er_interp interp, int *max_samples)
{
    return to_bytes(t->out, t->c_out, t->mask, t->W, t->H, levels->level[0], levels, Hi, interp,
                    t->fill, 1, t->nthreads, max_samples);
}

void er_warp_scale_range(const double *Hi, int W, int H, double *smin, double *smax)
{
    int i, j;
    *smin = HUGE_VAL;
    *smax = 0;
    for (j = 0; j <= ER_WARP_SCALE_GRID; j++)
        for (i = 0; i <= ER_WARP_SCALE_GRID; i++) {
            double ls = local_scale(Hi, (W - 1) * (double)i / ER_WARP_SCALE_GRID,
                                    (H - 1) * (double)j / ER_WARP_SCALE_GRID);
            *smax = isfinite(ls) ? fmax(*smax, ls) : HUGE_VAL;
            *smin = isfinite(ls) ? fmin(*smin, ls) : *smin;
        }
}

double er_warp_max_scale(const double *Hi, int W, int H)
{
    double smin, smax;
    er_warp_scale_range(Hi, W, H, &smin, &smax);
    return smax;
}


int er_warp_levels_sample(float *out, const er_warp_levels *L, const double *p,
                          er_interp interp, float fill)
{
    const er_image *in = L->level[0];
    int k;
    if (!(p[0] >= -0.5 && p[0] <= in->w - 0.5 && p[1] >= -0.5 && p[1] <= in->h - 0.5)) {
        for (k = 0; k < in->c; k++)
            out[k] = fill;
        return 0;
    }
    if (L->n > 1 && p[2] > ER_WARP_AA_SCALE) /* no filter below (er_warp.h) */
        sample_levels(out, L, p[0], p[1], p[2], interp);
    else
        sample(out, in, p[0], p[1], interp);
    return 1;
}

er_interp er_interp_named(const char *name)
{
    return strcmp(name, "bilinear") == 0  ? ER_INTERP_BILINEAR
           : strcmp(name, "bicubic") == 0 ? ER_INTERP_BICUBIC
                                          : ER_INTERP_SPLINE;
}

