/* er_warp.c - see er_warp.h */
#define _POSIX_C_SOURCE 200809L
#include "er_warp.h"

#include <pthread.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_linalg.h"

double er_warp_min_scale(const double *H, int w, int h)
{
    double smin = HUGE_VAL;
    int i, j;
    for (i = 0; i <= 8; i++)
        for (j = 0; j <= 8; j++) {
            double x = (w - 1) * i / 8.0, y = (h - 1) * j / 8.0;
            double z = H[6] * x + H[7] * y + H[8];
            double u = H[0] * x + H[1] * y + H[2], v = H[3] * x + H[4] * y + H[5];
            double a, b, c, d, t, q, s2;
            if (z == 0)
                return HUGE_VAL;
            /* Jacobian of (u/z, v/z) */
            a = (H[0] * z - u * H[6]) / (z * z);
            b = (H[1] * z - u * H[7]) / (z * z);
            c = (H[3] * z - v * H[6]) / (z * z);
            d = (H[4] * z - v * H[7]) / (z * z);
            /* smallest singular value of [a b; c d] */
            t = a * a + b * b + c * c + d * d;
            q = sqrt(fmax(0, t * t / 4 - (a * d - b * c) * (a * d - b * c)));
            s2 = t / 2 - q;
            smin = fmin(smin, sqrt(fmax(0, s2)));
        }
    return smin;
}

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

/* Separable Gaussian blur of one line of n samples (stride s) in place. */
static void blur_line(float *p, int n, int s, const float *k, int r, float *tmp)
{
    int i, j;
    for (i = 0; i < n; i++)
        tmp[i] = p[(size_t)i * s];
    for (i = 0; i < n; i++) {
        double acc = k[0] * tmp[i];
        for (j = 1; j <= r; j++)
            acc += k[j] * (tmp[mirror(i - j, n)] + tmp[mirror(i + j, n)]);
        p[(size_t)i * s] = (float)acc;
    }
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
    for (k = 0; k < 2; k++) {
        double z = poles[k], zn = z, sum = tmp[0];
        int horizon = (int)ceil(log(1e-9) / log(fabs(z)));
        /* initial causal coefficient (mirror boundary, truncated sum) */
        for (i = 1; i < n && i < horizon; i++) {
            sum += zn * tmp[i];
            zn *= z;
        }
        tmp[0] = sum;
        for (i = 1; i < n; i++)
            tmp[i] += z * tmp[i - 1];
        /* initial anticausal coefficient */
        tmp[n - 1] = (z / (z * z - 1)) * (z * tmp[n - 2] + tmp[n - 1]);
        for (i = n - 2; i >= 0; i--)
            tmp[i] = z * (tmp[i + 1] - tmp[i]);
    }
    for (i = 0; i < n; i++)
        p[(size_t)i * s] = (float)tmp[i];
}

int er_warp_prepare(er_image *in, const double *H, er_interp interp,
                    int antialias, double *sigma, er_error *err)
{
    int n = in->w > in->h ? in->w : in->h, x, y, k;
    double *dtmp = malloc((size_t)n * sizeof *dtmp);
    float *ftmp = malloc((size_t)n * sizeof *ftmp);
    *sigma = 0;
    if (!dtmp || !ftmp) {
        free(dtmp);
        free(ftmp);
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    }
    if (antialias) {
        double s = er_warp_min_scale(H, in->w, in->h);
        double sg = s < 1 && s > 0 ? 0.8 * sqrt(1 / (s * s) - 1) : 0;
        /* below 0.3 px the side weights of the Gaussian, exp(-1/(2 sg^2)),
         * are under 0.4%: no visible effect on 8-bit samples */
        if (sg >= 0.3) {
            int r = (int)ceil(3 * sg), j;
            float *kern = malloc((size_t)(r + 1) * sizeof *kern);
            double tot = 0;
            if (!kern || r > 1000) {
                free(kern);
                free(dtmp);
                free(ftmp);
                return er_fail(err, ER_ERR, "the homography shrinks the image by a "
                               "factor %.3g: too much", 1 / s);
            }
            for (j = 0; j <= r; j++) {
                kern[j] = (float)exp(-0.5 * j * j / (sg * sg));
                tot += j ? 2 * kern[j] : kern[j];
            }
            for (j = 0; j <= r; j++)
                kern[j] = (float)(kern[j] / tot);
            for (k = 0; k < in->c; k++) {
                for (y = 0; y < in->h; y++)
                    blur_line(in->data + k + (size_t)in->c * in->w * y, in->w, in->c,
                              kern, r, ftmp);
                for (x = 0; x < in->w; x++)
                    blur_line(in->data + k + (size_t)in->c * x, in->h,
                              in->c * in->w, kern, r, ftmp);
            }
            free(kern);
            *sigma = sg;
        }
    }
    if (interp == ER_INTERP_SPLINE)
        for (k = 0; k < in->c; k++) {
            for (y = 0; y < in->h; y++)
                spline_line(in->data + k + (size_t)in->c * in->w * y, in->w, in->c, dtmp);
            for (x = 0; x < in->w; x++)
                spline_line(in->data + k + (size_t)in->c * x, in->h, in->c * in->w, dtmp);
        }
    free(dtmp);
    free(ftmp);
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

int er_warp_row(float *row, unsigned char *mask, int W, int y,
                const er_image *in, const double *Hi, er_interp interp, float fill)
{
    const int c = in->c, w = in->w, h = in->h;
    const size_t rs = (size_t)c * w;
    int x, k, valid = 0;
    for (x = 0; x < W; x++) {
        double z = Hi[6] * x + Hi[7] * y + Hi[8];
        double u = (Hi[0] * x + Hi[1] * y + Hi[2]) / z;
        double v = (Hi[3] * x + Hi[4] * y + Hi[5]) / z;
        float *o = row + (size_t)c * x;
        if (!(z > 0 || z < 0) || !(u >= -0.5 && u <= w - 0.5 && v >= -0.5 && v <= h - 0.5)) {
            for (k = 0; k < c; k++)
                o[k] = fill;
            if (mask)
                mask[x] = 0;
            continue;
        }
        valid++;
        if (mask)
            mask[x] = 255;
        {
            int iu = (int)floor(u), iv = (int)floor(v), n, off, i, j;
            double tu = u - iu, tv = v - iv;
            float wu[6], wv[6], acc[4] = {0, 0, 0, 0};
            int xs[6], ys[6];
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
                for (j = 0; j < n; j++, p += rs)
                    for (i = 0; i < n; i++) {
                        float ww = wu[i] * wv[j];
                        for (k = 0; k < c; k++)
                            acc[k] += ww * p[c * i + k];
                    }
            } else {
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
    }
    return valid;
}

typedef struct {
    unsigned char *out, *mask;
    int c_out, W, H, y0, step;
    const er_image *in;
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
        j->valid += er_warp_row(row, j->mask ? j->mask + (size_t)j->W * y : NULL,
                                j->W, y, j->in, j->Hi, j->interp, j->fill);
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

long er_warp_to_bytes(unsigned char *out, int c_out, unsigned char *mask, int W,
                      int H, const er_image *in, const double *Hi,
                      er_interp interp, float fill, int nthreads)
{
    warp_job jobs[16];
    pthread_t th[16];
    int t, started = 0;
    long valid = 0;
    if (nthreads < 1)
        nthreads = 1;
    if (nthreads > 16)
        nthreads = 16;
    for (t = 0; t < nthreads; t++) {
        warp_job *j = &jobs[t];
        j->out = out;
        j->mask = mask;
        j->c_out = c_out;
        j->W = W;
        j->H = H;
        j->y0 = t;
        j->step = nthreads;
        j->in = in;
        j->Hi = Hi;
        j->interp = interp;
        j->fill = fill;
        j->valid = 0;
        j->fail = 0;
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
    for (t = 0; t < nthreads; t++) {
        if (jobs[t].fail)
            return -1;
        valid += jobs[t].valid;
    }
    return valid;
}
