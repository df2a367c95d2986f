/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_warp.c - see er_warp.h */
#define _POSIX_C_SOURCE 200809L
#include "er_warp.h"

#include <pthread.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_linalg.h"

/* Half-sample symmetric index. */
static int mirror(int i, int n)
{
    if (n == 1)
        return 0;
    while (i < 0 || i >= n) {
        if (i < 0)
            i = -1 - i;
        if (i >= n)
            i = 2 * n - 1 - i;
    }
    return i;
}

/* B-spline prefilter of one line (causal + anticausal recursions, for each
 * pole z, with mirror boundaries), Unser 1999, Box 2. */
static void spline_line(float *p, int n, int s, double *tmp)
{
    static const double poles[2] = {-0.43057534709997379, -0.043096288203264653};
    double gain = 1;
    int i, k;
    if (n < 2)
        return;
    for (k = 0; k < 2; k++)
        gain *= (1 - poles[k]) * (1 - 1 / poles[k]);
    for (i = 0; i < n; i++)
        tmp[i] = p[(size_t)i * s] * gain;
    /* The boundary conditions of the half-sample symmetric extension
     * s(-1 - k) = s(k), the one the sampler reads (mirror()): Briand &
     * Monasse, "Theory and practice of image B-spline interpolation", IPOL
     * 2018, section 4: c+(0) = s(0) + z sum_{k >= 0} z^k s(k) (the sum over
     * the mirrored signal, truncated at a relative 1e-9), and
     * c-(n - 1) = z / (z - 1) c+(n - 1). */
    for (k = 0; k < 2; k++) {
        double z = poles[k], zn = 1, sum = 0;
        int horizon = (int)ceil(log(1e-9) / log(fabs(z)));
        for (i = 0; i < horizon; i++) {
            sum += zn * tmp[mirror(i, n)];
            zn *= z;
        }
        tmp[0] = tmp[0] + z * sum;
        for (i = 1; i < n; i++)
            tmp[i] += z * tmp[i - 1];
        tmp[n - 1] = z / (z - 1) * tmp[n - 1];
        for (i = n - 2; i >= 0; i--)
            tmp[i] = z * (tmp[i + 1] - tmp[i]);
    }
    for (i = 0; i < n; i++)
        p[(size_t)i * s] = (float)tmp[i];
}

int er_warp_prepare(er_image *in, er_interp interp, er_error *err)
{
    int n = in->w > in->h ? in->w : in->h, x, y, k;
    double *tmp;
    if (interp != ER_INTERP_SPLINE)
        return ER_OK;
    tmp = malloc((size_t)n * sizeof *tmp);
    if (!tmp)
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    for (k = 0; k < in->c; k++) {
        for (y = 0; y < in->h; y++)
            spline_line(in->data + k + (size_t)in->c * in->w * y, in->w, in->c, tmp);
        for (x = 0; x < in->w; x++)
            spline_line(in->data + k + (size_t)in->c * x, in->h, in->c * in->w, tmp);
    }
    free(tmp);
    return ER_OK;
}

/* Interpolation weights of the taps i0 .. i0+n-1 around t. */
static void keys_weights(float *w, double t) /* t in [0,1): taps -1..2 */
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
            xs[i] = mirror(iu + off + i, w);
            ys[i] = mirror(iv + off + i, h);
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

/* Input pixels per output pixel at (x, y): the largest singular value of the
 * Jacobian of (u, v) = H^-1 (x, y). */
static double local_scale(const double *Hi, double x, double y)
{
    double z = Hi[6] * x + Hi[7] * y + Hi[8], iz = 1 / z;
    double u = (Hi[0] * x + Hi[1] * y + Hi[2]) * iz, v = (Hi[3] * x + Hi[4] * y + Hi[5]) * iz;
    double a = (Hi[0] - u * Hi[6]) * iz, b = (Hi[1] - u * Hi[7]) * iz;
    double c = (Hi[3] - v * Hi[6]) * iz, d = (Hi[4] - v * Hi[7]) * iz;
    double t = a * a + b * b + c * c + d * d, det = a * d - b * c;
    return sqrt(0.5 * t + sqrt(fmax(0, 0.25 * t * t - det * det)));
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

/* The value at (u, v) of the input seen at the local scale ls, from the
 * prefiltered levels: level t = 2 log2(ls), blended between its two
 * neighbours (coordinates of octave o: u / 2^o, v / 2^o). */
static void sample_levels(float *o, const er_warp_levels *L, double u, double v, double ls,
                          er_interp interp)
{
    double t = 2 * log2(ls), w;
    int k = (int)floor(t), c = L->level[0]->c, i;
    float o2[4];
    if (k >= L->n - 1) {
        k = L->n - 1;
        w = 0;
    } else {
        w = t - k;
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

int er_warp_row(float *row, unsigned char *mask, int W, int y, const er_image *in,
                const double *Hi, er_interp interp, float fill, int antialias,
                int *max_samples)
{
    return row_impl(row, mask, W, y, in, NULL, Hi, interp, fill, antialias, max_samples);
}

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
            if (ls > 1.068 && L->n > 1) { /* sigma >= 0.3 px: see below */
                sample_levels(o, L, u, v, ls, interp);
                if (max_samples && 2 > *max_samples)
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
                n = (int)ceil(2 * r);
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
    int y, x, k;
    if (!row) {
        j->fail = 1;
        return NULL;
    }
    for (y = j->y0; y < j->H; y += j->step) {
        unsigned char *o = j->out + (size_t)j->W * j->c_out * y;
        j->valid += row_impl(row, j->mask ? j->mask + (size_t)j->W * y : NULL,
                             j->W, y, j->in, j->levels, j->Hi, j->interp, j->fill,
                             j->antialias, &j->max_samples);
        for (x = 0; x < j->W; x++)
            for (k = 0; k < j->c_out; k++) {
                float v = row[(size_t)c * x + (c == 1 ? 0 : k)] + 0.5f;
                o[(size_t)j->c_out * x + k] =
                    (unsigned char)(!(v > 0.0f) ? 0 : v >= 255.0f ? 255 : (int)v);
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
    warp_job jobs[16];
    pthread_t th[16];
    int t, started = 0;
    long valid = 0;
    if (nthreads < 1)
        nthreads = 1;
    if (nthreads > 16)
        nthreads = 16;
    /* the local scale of a homography varies smoothly: when it stays below
     * 1.06 on a 33 x 33 grid of the output (no filter is used below 1.068),
     * no pixel needs anti-aliasing: skip the test */
    if (antialias && er_warp_max_scale(Hi, W, H) < 1.06)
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
    /* job 0 runs in this thread, the others in their own */
    for (t = 1; t < nthreads; t++) {
        if (pthread_create(&th[t], NULL, warp_rows, &jobs[t]) != 0)
            break;
        started = t;
    }
    /* rows of jobs that could not start are done here */
    for (t = started + 1; t < nthreads; t++)
        warp_rows(&jobs[t]);
    warp_rows(&jobs[0]);
    for (t = 1; t <= started; t++)
        pthread_join(th[t], NULL);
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

long er_warp_to_bytes(unsigned char *out, int c_out, unsigned char *mask, int W,
                      int H, const er_image *in, const double *Hi,
                      er_interp interp, float fill, int antialias, int nthreads,
                      int *max_samples)
{
    return to_bytes(out, c_out, mask, W, H, in, NULL, Hi, interp, fill, antialias, nthreads,
                    max_samples);
}

long er_warp_levels_to_bytes(unsigned char *out, int c_out, unsigned char *mask, int W, int H,
                             const er_warp_levels *levels, const double *Hi, er_interp interp,
                             float fill, int nthreads, int *max_samples)
{
    return to_bytes(out, c_out, mask, W, H, levels->level[0], levels, Hi, interp, fill, 1,
                    nthreads, max_samples);
}

double er_warp_max_scale(const double *Hi, int W, int H)
{
    double smax = 0;
    int i, j;
    for (j = 0; j <= 32; j++)
        for (i = 0; i <= 32; i++) {
            double ls = local_scale(Hi, (W - 1) * i / 32.0, (H - 1) * j / 32.0);
            smax = isfinite(ls) ? fmax(smax, ls) : HUGE_VAL;
        }
    return smax;
}


int er_warp_sample(float *out, const er_image *prepared, double u, double v, er_interp interp,
                   float fill)
{
    int k;
    if (!(u >= -0.5 && u <= prepared->w - 0.5 && v >= -0.5 && v <= prepared->h - 0.5)) {
        for (k = 0; k < prepared->c; k++)
            out[k] = fill;
        return 0;
    }
    sample(out, prepared, u, v, interp);
    return 1;
}

er_interp er_interp_named(const char *name)
{
    return strcmp(name, "bilinear") == 0  ? ER_INTERP_BILINEAR
           : strcmp(name, "bicubic") == 0 ? ER_INTERP_BICUBIC
                                          : ER_INTERP_SPLINE;
}

/* In place: a separable Gaussian blur of standard deviation sigma pixels
 * (mirrored borders, radius 3 sigma); rows then columns, the columns as
 * whole rows at a time (cache), the interior without mirror tests. */
static int blur(er_image *im, double sigma)
{
    int r = (int)ceil(3 * sigma), c = im->c, w = im->w, h = im->h, x, y, i;
    size_t rs = (size_t)c * w;
    float *g = malloc(sizeof *g * (size_t)(2 * r + 1));
    float *acc = malloc(sizeof *acc * rs), *tmp = malloc(sizeof *tmp * rs * (size_t)h);
    double sum = 0;
    int ok = g && acc && tmp;
    if (!ok)
        goto done;
    for (i = -r; i <= r; i++)
        sum += exp(-0.5 * i * i / (sigma * sigma));
    for (i = -r; i <= r; i++)
        g[i + r] = (float)(exp(-0.5 * i * i / (sigma * sigma)) / sum);
    for (y = 0; y < h; y++) { /* rows, into tmp */
        const float *p = im->data + rs * y;
        float *o = tmp + rs * y;
        int k;
        for (x = 0; x < w; x++)
            for (k = 0; k < c; k++) {
                float a = 0;
                if (x - r >= 0 && x + r < w)
                    for (i = -r; i <= r; i++)
                        a += g[i + r] * p[(size_t)c * (x + i) + k];
                else
                    for (i = -r; i <= r; i++)
                        a += g[i + r] * p[(size_t)c * mirror(x + i, w) + k];
                o[(size_t)c * x + k] = a;
            }
    }
    for (y = 0; y < h; y++) { /* columns: output row y from rows y - r .. y + r */
        float *o = im->data + rs * y;
        size_t j;
        memset(acc, 0, sizeof *acc * rs);
        for (i = -r; i <= r; i++) {
            const float *q = tmp + rs * (size_t)mirror(y + i, h);
            float gi = g[i + r];
            for (j = 0; j < rs; j++)
                acc[j] += gi * q[j];
        }
        memcpy(o, acc, sizeof *acc * rs);
    }
done:
    free(g);
    free(acc);
    free(tmp);
    return ok;
}

/* A new image of half the size: every other pixel of im (already blurred
 * for it), pixel x' of the result at x = 2 x' of im. */
static er_image *halve(const er_image *im, er_error *err)
{
    int w = (im->w + 1) / 2, h = (im->h + 1) / 2, c = im->c, x, y, k;
    er_image *o = er_image_new(w, h, c, err);
    if (!o)
        return NULL;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (k = 0; k < c; k++)
                o->data[k + (size_t)c * (x + (size_t)w * y)] =
                    im->data[k + (size_t)c * (2 * x + (size_t)im->w * 2 * y)];
    return o;
}

int er_warp_levels_build(er_warp_levels *L, er_image *in, er_interp interp, double max_scale,
                         er_error *err)
{
    double prev = 0; /* the blur of the previous level, input pixels */
    int k, n = 1;
    memset(L, 0, sizeof *L);
    L->level[0] = in;
    L->n = 1;
    if (max_scale > 1.068 && isfinite(max_scale))
        n = (int)ceil(2 * log2(max_scale)) + 2;
    if (n > ER_WARP_LEVELS)
        n = ER_WARP_LEVELS;
    for (k = 1; k < n; k++) {
        const er_image *src = L->level[k - 1];
        double s = pow(2.0, 0.5 * k), want = 0.8 * sqrt(s * s - 1), f = ldexp(1.0, (k - 1) / 2);
        double add2 = want * want - prev * prev;
        int decimate = k / 2 > (k - 1) / 2;
        er_image *im;
        im = er_image_new(src->w, src->h, src->c, err);
        if (!im)
            goto fail;
        memcpy(im->data, src->data, sizeof(float) * (size_t)src->w * src->h * src->c);
        if (add2 > 0 && !blur(im, sqrt(add2) / f)) {
            er_image_delete(im);
            er_fail(err, ER_ERR_ALLOC, "out of memory");
            goto fail;
        }
        if (decimate) {
            er_image *h = halve(im, err);
            er_image_delete(im);
            if (!h)
                goto fail;
            im = h;
        }
        L->level[k] = im;
        L->n = k + 1;
        prev = want;
    }
    /* the spline's coefficients of every level but 0 (the caller's) */
    for (k = 1; k < L->n; k++)
        if (er_warp_prepare(L->level[k], interp, err) != ER_OK)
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
