/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_warp_lens.c - see er_warp.h: the resampling through a homography of
 * the undistorted image, for an image recorded through a lens (er_lens.h),
 * anti-aliased by the levels at the local scale of the whole map. */
#include "er_warp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_parallel.h"

/* The recorded pixel of output pixel (x, y): distort(H^-1 (x, y)); 0 when
 * H^-1 sends it to infinity or the lens cannot map it. */
static int lens_map(double *p, const double *Hi, const er_lens *L, double x, double y)
{
    double w = Hi[6] * x + Hi[7] * y + Hi[8];
    if (!(w > 0 || w < 0))
        return 0;
    return er_lens_distort(&p[0], &p[1], L, (Hi[0] * x + Hi[1] * y + Hi[2]) / w,
                           (Hi[3] * x + Hi[4] * y + Hi[5]) / w);
}

/* The largest singular value of the 2x2 matrix of columns a, b. */
static double largest_sv(const double *a, const double *b)
{
    double t = a[0] * a[0] + a[1] * a[1] + b[0] * b[0] + b[1] * b[1];
    double det = a[0] * b[1] - a[1] * b[0], q = 0.25 * t * t - det * det;
    return sqrt(0.5 * t + sqrt(q > 0 ? q : 0));
}

/* The local scale at (x, y) by central differences of half a pixel. */
static double lens_scale(const double *Hi, const er_lens *L, double x, double y)
{
    double px0[2], px1[2], py0[2], py1[2], a[2], b[2];
    if (!lens_map(px0, Hi, L, x - 0.5, y) || !lens_map(px1, Hi, L, x + 0.5, y) ||
        !lens_map(py0, Hi, L, x, y - 0.5) || !lens_map(py1, Hi, L, x, y + 0.5))
        return 0;
    a[0] = px1[0] - px0[0];
    a[1] = px1[1] - px0[1];
    b[0] = py1[0] - py0[0];
    b[1] = py1[1] - py0[1];
    return largest_sv(a, b);
}

void er_warp_lens_scale_range(const double *Hi, const er_lens *L, int W, int H, double *smin,
                              double *smax)
{
    int i, j;
    *smin = HUGE_VAL;
    *smax = 0;
    for (j = 0; j <= ER_WARP_SCALE_GRID; j++)
        for (i = 0; i <= ER_WARP_SCALE_GRID; i++) {
            double s = lens_scale(Hi, L, (W - 1) * i / (double)ER_WARP_SCALE_GRID,
                                  (H - 1) * j / (double)ER_WARP_SCALE_GRID);
            if (s > 0 && s < *smin)
                *smin = s;
            if (s > *smax)
                *smax = s;
        }
    if (*smin > *smax)
        *smin = *smax;
}

/* One thread's rows y0, y0 + step, ... */
typedef struct {
    const er_warp_target *t;
    const er_warp_levels *levels;
    const double *Hi;
    const er_lens *L;
    er_interp interp;
    int y0, step, fail;
    long valid;
} lens_job;

static void *lens_rows(void *arg)
{
    lens_job *j = arg;
    const er_warp_target *t = j->t;
    const int W = t->W, c = j->levels->level[0]->c, c_out = t->c_out;
    /* the map of rows y and y + 1 at x = 0 .. W: the differences give the
     * Jacobian (forward differences of one pixel) */
    double *m0 = malloc(sizeof *m0 * 2 * (size_t)(W + 1));
    double *m1 = malloc(sizeof *m1 * 2 * (size_t)(W + 1));
    unsigned char *ok0 = malloc((size_t)W + 1), *ok1 = malloc((size_t)W + 1);
    int x, y, k;
    if (!m0 || !m1 || !ok0 || !ok1) {
        j->fail = 1;
        goto done;
    }
    for (y = j->y0; y < t->H; y += j->step) {
        unsigned char *o = t->out + (size_t)y * W * c_out;
        for (x = 0; x <= W; x++) {
            ok0[x] = (unsigned char)lens_map(&m0[2 * x], j->Hi, j->L, x, y);
            ok1[x] = (unsigned char)lens_map(&m1[2 * x], j->Hi, j->L, x, y + 1);
        }
        for (x = 0; x < W; x++) {
            float v[3];
            double p[3], a[2], b[2];
            int in = 0;
            if (ok0[x]) {
                p[0] = m0[2 * x];
                p[1] = m0[2 * x + 1];
                p[2] = 0;
                if (ok0[x + 1] && ok1[x]) {
                    a[0] = m0[2 * x + 2] - p[0];
                    a[1] = m0[2 * x + 3] - p[1];
                    b[0] = m1[2 * x] - p[0];
                    b[1] = m1[2 * x + 1] - p[1];
                    p[2] = largest_sv(a, b);
                }
                in = er_warp_levels_sample(v, j->levels, p, j->interp, t->fill);
            }
            if (!in)
                for (k = 0; k < c; k++)
                    v[k] = t->fill;
            for (k = 0; k < c_out; k++) {
                float s = v[c == 1 ? 0 : k] + 0.5f;
                o[(size_t)x * c_out + k] = (unsigned char)(!(s > 0) ? 0 : s >= 255 ? 255 : (int)s);
            }
            if (t->mask)
                t->mask[(size_t)y * W + x] = in ? 255 : 0;
            j->valid += in;
        }
    }
done:
    free(m0);
    free(m1);
    free(ok0);
    free(ok1);
    return NULL;
}

long er_warp_lens_to_bytes(const er_warp_target *t, const er_warp_levels *levels,
                           const double *Hi, const er_lens *L, er_interp interp)
{
    lens_job jobs[ER_WARP_MAX_THREADS];
    const int c = levels->level[0]->c;
    int n = t->nthreads < 1 ? 1 : t->nthreads > ER_WARP_MAX_THREADS ? ER_WARP_MAX_THREADS
                                                                      : t->nthreads;
    int k;
    long valid = 0;
    if (!((c == 1 || c == 3) && (t->c_out == c || (c == 1 && t->c_out == 3))))
        return -1;
    memset(&jobs[0], 0, sizeof jobs[0]);
    jobs[0].t = t;
    jobs[0].levels = levels;
    jobs[0].Hi = Hi;
    jobs[0].L = L;
    jobs[0].interp = interp;
    jobs[0].step = n;
    for (k = 1; k < n; k++) {
        jobs[k] = jobs[0];
        jobs[k].y0 = k;
    }
    er_parallel(lens_rows, jobs, sizeof *jobs, n);
    for (k = 0; k < n; k++) {
        if (jobs[k].fail)
            return -1;
        valid += jobs[k].valid;
    }
    return valid;
}
