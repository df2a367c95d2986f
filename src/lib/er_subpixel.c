/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_subpixel.c - see er_subpixel.h (Lucas-Kanade, Baker-Matthews 2004,
 * the forward additive algorithm of section 2.2 with an affine warp and a
 * linear photometric model). */
#include "er_subpixel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_constants.h"
#include "er_linalg.h"
#include "er_parallel.h"

void er_subpixel_params_default(er_subpixel_params *p)
{
    p->radius_min = 5;
    p->radius_max = 10;
    p->radius_per_size = 1.5;
    p->max_iterations = 60;
    p->tolerance = 1e-3;
    p->max_shift = 2;
    p->min_zncc = 0.8;
    p->threads = 2;
}

/* ---- keypoints of the matches ---------------------------------------- */

/* First index of a keypoint at or after (x, y) in the (y, x) order of the
 * features (er_sift.h), by bisection. */
static int first_at(const er_features *f, double x, double y)
{
    int lo = 0, hi = f->n;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        const er_keypoint *k = &f->kp[mid];
        if (k->y < y || (k->y == y && k->x < x))
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

static long desc_dist2(const unsigned char *a, const unsigned char *b)
{
    long d = 0;
    int i;
    for (i = 0; i < ER_SIFT_DIM; i++)
        d += (long)(a[i] - b[i]) * (a[i] - b[i]);
    return d;
}

int er_subpixel_frames(er_keypoint *k0, er_keypoint *k1, const er_match *m, int n,
                       const er_features *const f[2], er_error *err)
{
    const er_features *f0 = f[0], *f1 = f[1];
    int i;
    for (i = 0; i < n; i++) {
        int a0 = first_at(f0, m[i].x0, m[i].y0), b0 = first_at(f1, m[i].x1, m[i].y1);
        int a, b, best_a = -1, best_b = -1;
        long best = -1;
        for (a = a0; a < f0->n && f0->kp[a].x == (float)m[i].x0 && f0->kp[a].y == (float)m[i].y0;
             a++)
            for (b = b0;
                 b < f1->n && f1->kp[b].x == (float)m[i].x1 && f1->kp[b].y == (float)m[i].y1;
                 b++) {
                long d = desc_dist2(f0->desc + (size_t)a * ER_SIFT_DIM,
                                    f1->desc + (size_t)b * ER_SIFT_DIM);
                if (best < 0 || d < best) {
                    best = d;
                    best_a = a;
                    best_b = b;
                }
            }
        if (best < 0)
            return er_fail(err, ER_ERR, "er_subpixel_frames: match %d has no keypoint at its "
                           "coordinates", i);
        k0[i] = f0->kp[best_a];
        k1[i] = f1->kp[best_b];
    }
    return ER_OK;
}

/* ---- bicubic sampling with its gradient ------------------------------- */

/* Keys' cubic convolution kernel, a = -0.5 (R. Keys, IEEE TASSP 29(6),
 * 1981): the weights of the taps -1, 0, 1, 2 at the fraction t in [0, 1),
 * and their derivatives in t.  The taps lie at distances t + 1, t, 1 - t and
 * 2 - t: the outer piece (1 <= |s| < 2) for the first and last, the inner
 * one (|s| <= 1) for the middle two, the derivative's sign that of s. */
static inline void keys(double *w, double *dw, double t)
{
    const double a = -0.5;
    const double s[4] = {t + 1, t, 1 - t, 2 - t};
    int k;
    for (k = 0; k < 4; k += 3) { /* outer: ((a s - 5 a) s + 8 a) s - 4 a */
        w[k] = ((a * s[k] - 5 * a) * s[k] + 8 * a) * s[k] - 4 * a;
        dw[k] = (k ? -1 : 1) * ((3 * a * s[k] - 10 * a) * s[k] + 8 * a);
    }
    for (k = 1; k < 3; k++) { /* inner: ((a + 2) s - (a + 3)) s^2 + 1 */
        w[k] = ((a + 2) * s[k] - (a + 3)) * s[k] * s[k] + 1;
        dw[k] = (k == 1 ? 1 : -1) * (3 * (a + 2) * s[k] - 2 * (a + 3)) * s[k];
    }
}

/* The value of a grey image at (u, v) and its gradient (gu, gv). */
static inline int ifloor(double u) /* floor, |u| < 2^31; no libm call */
{
    int i = (int)u;
    return i - (u < i);
}

static inline double sample(const er_image *im, double u, double v, double *gu, double *gv)
{
    int iu = ifloor(u), iv = ifloor(v), i, j;
    double wu[4], dwu[4], wv[4], dwv[4], val = 0, du = 0, dv = 0;
    const int inside = iu >= 1 && iv >= 1 && iu + 2 < im->w && iv + 2 < im->h;
    keys(wu, dwu, u - iu);
    keys(wv, dwv, v - iv);
    for (j = 0; j < 4; j++) {
        const float *row = im->data + (size_t)im->w * (inside ? iv - 1 + j :
                                                       er_image_mirror(iv - 1 + j, im->h));
        double r = 0, dr = 0;
        for (i = 0; i < 4; i++) { /* the same sums, without the mirror inside */
            double s = inside ? row[iu - 1 + i] : row[er_image_mirror(iu - 1 + i, im->w)];
            r += wu[i] * s;
            dr += dwu[i] * s;
        }
        val += wv[j] * r;
        du += wv[j] * dr;
        dv += dwv[j] * r;
    }
    *gu = du;
    *gv = dv;
    return val;
}

/* ---- one match --------------------------------------------------------- */

#define NP 8 /* tx ty a11 a12 a21 a22 alpha beta */

/* Singular values of a 2x2 matrix M (row-major), closed form. */
static void sv2(double *smax, double *smin, const double *M)
{
    double e = (M[0] + M[3]) / 2, f = (M[0] - M[3]) / 2, g = (M[2] + M[1]) / 2,
           h = (M[2] - M[1]) / 2, q = hypot(e, h), r = hypot(f, g);
    *smax = q + r;
    *smin = fabs(q - r);
}

/* Refine one match; 1 when kept. T, wgt, px, py: buffers of (2r+1)^2. */
static int refine_one(er_match *mt, const er_keypoint *k0, const er_keypoint *k1,
                      const er_image *g0, const er_image *g1, const er_subpixel_params *p,
                      double *T, double *wgt, int *px, int *py)
{
    int r, np, i, it, conv = 0;
    double A[4], A0[4], x1 = mt->x1, y1 = mt->y1, alpha = 1, beta = 0, s, c, sn, sw = 0;
    double s0, s1;
    r = (int)lround(p->radius_per_size * k0->scale);
    r = r < p->radius_min ? p->radius_min : r > p->radius_max ? p->radius_max : r;
    /* the patch of image 0 must lie inside it (no extension in the template) */
    if (mt->x0 - r < 0 || mt->y0 - r < 0 || mt->x0 + r > g0->w - 1 || mt->y0 + r > g0->h - 1)
        return 0;
    /* the similarity of the keypoints' frames: OpenCV's angle is that of the
     * dominant gradient in the (x right, y down) frame, so that image 1 is
     * image 0 turned by angle1 - angle0 and scaled by size1 / size0 */
    s = k0->scale > 0 ? k1->scale / k0->scale : 1;
    c = cos((k1->angle - k0->angle) * ER_PI / 180);
    sn = sin((k1->angle - k0->angle) * ER_PI / 180);
    A[0] = s * c;
    A[1] = -s * sn;
    A[2] = s * sn;
    A[3] = s * c;
    memcpy(A0, A, sizeof A);
    np = 0;
    {
        const double sig = r / 2.0;
        int dx, dy;
        double g_, h_;
        for (dy = -r; dy <= r; dy++)
            for (dx = -r; dx <= r; dx++) {
                px[np] = dx;
                py[np] = dy;
                wgt[np] = exp(-(dx * dx + dy * dy) / (2 * sig * sig));
                T[np] = sample(g0, mt->x0 + dx, mt->y0 + dy, &g_, &h_);
                sw += wgt[np];
                np++;
            }
    }
    for (it = 0; it < p->max_iterations; it++) {
        double H[NP * NP], g[NP], J[NP];
        int a, b;
        memset(H, 0, sizeof H);
        memset(g, 0, sizeof g);
        for (i = 0; i < np; i++) {
            double u = x1 + A[0] * px[i] + A[1] * py[i], v = y1 + A[2] * px[i] + A[3] * py[i];
            double gu, gv, res;
            if (!(u >= 0 && v >= 0 && u <= g1->w - 1 && v <= g1->h - 1))
                return 0;
            res = sample(g1, u, v, &gu, &gv) - alpha * T[i] - beta;
            J[0] = gu;
            J[1] = gv;
            J[2] = gu * px[i];
            J[3] = gu * py[i];
            J[4] = gv * px[i];
            J[5] = gv * py[i];
            J[6] = -T[i];
            J[7] = -1;
            for (a = 0; a < NP; a++) {
                double wa = wgt[i] * J[a];
                g[a] += wa * res;
                for (b = a; b < NP; b++)
                    H[a * NP + b] += wa * J[b];
            }
        }
        for (a = 0; a < NP; a++)
            for (b = 0; b < a; b++)
                H[a * NP + b] = H[b * NP + a];
        if (!er_solve(H, g, NP))
            return 0;
        x1 -= g[0];
        y1 -= g[1];
        A[0] -= g[2];
        A[1] -= g[3];
        A[2] -= g[4];
        A[3] -= g[5];
        alpha -= g[6];
        beta -= g[7];
        if (!(isfinite(x1) && isfinite(y1)) || hypot(x1 - mt->x1, y1 - mt->y1) > p->max_shift)
            return 0;
        if (hypot(g[0], g[1]) + r * (fabs(g[2]) + fabs(g[3]) + fabs(g[4]) + fabs(g[5])) <
            p->tolerance) {
            conv = 1;
            break;
        }
    }
    if (!conv)
        return 0;
    {
        /* the affine stays near the keypoints' similarity: M = A A0^-1 */
        double det0 = A0[0] * A0[3] - A0[1] * A0[2], M[4];
        M[0] = (A[0] * A0[3] - A[1] * A0[2]) / det0;
        M[1] = (-A[0] * A0[1] + A[1] * A0[0]) / det0;
        M[2] = (A[2] * A0[3] - A[3] * A0[2]) / det0;
        M[3] = (-A[2] * A0[1] + A[3] * A0[0]) / det0;
        sv2(&s0, &s1, M);
        if (!(s0 <= 2 && s1 >= 0.5))
            return 0;
    }
    {
        /* weighted normalised correlation of the aligned patches */
        double m0 = 0, m1 = 0, v0 = 0, v1 = 0, cv = 0, gu, gv;
        double *I = malloc((size_t)np * sizeof *I);
        if (!I)
            return 0;
        for (i = 0; i < np; i++) {
            I[i] = sample(g1, x1 + A[0] * px[i] + A[1] * py[i], y1 + A[2] * px[i] + A[3] * py[i],
                          &gu, &gv);
            m0 += wgt[i] * T[i];
            m1 += wgt[i] * I[i];
        }
        m0 /= sw;
        m1 /= sw;
        for (i = 0; i < np; i++) {
            v0 += wgt[i] * (T[i] - m0) * (T[i] - m0);
            v1 += wgt[i] * (I[i] - m1) * (I[i] - m1);
            cv += wgt[i] * (T[i] - m0) * (I[i] - m1);
        }
        free(I);
        if (!(v0 > 0 && v1 > 0 && cv / sqrt(v0 * v1) >= p->min_zncc))
            return 0;
    }
    mt->x1 = x1;
    mt->y1 = y1;
    return 1;
}

/* ---- all the matches, on threads -------------------------------------- */

typedef struct {
    er_match *m;
    unsigned char *kept;
    const er_keypoint *k0, *k1;
    const er_image *g0, *g1;
    const er_subpixel_params *p;
    int begin, end, nkept, ok;
} job_t;

static void *run_job(void *arg)
{
    job_t *j = arg;
    const int side = 2 * j->p->radius_max + 1;
    const size_t np = (size_t)side * side;
    double *T = malloc(np * sizeof *T), *w = malloc(np * sizeof *w);
    int *px = malloc(np * sizeof *px), *py = malloc(np * sizeof *py), i;
    j->ok = T && w && px && py;
    j->nkept = 0;
    for (i = j->begin; j->ok && i < j->end; i++) {
        er_match mt = j->m[i];
        j->kept[i] = (unsigned char)refine_one(&mt, &j->k0[i], &j->k1[i], j->g0, j->g1, j->p,
                                               T, w, px, py);
        if (j->kept[i])
            j->m[i] = mt;
        j->nkept += j->kept[i];
    }
    free(T);
    free(w);
    free(px);
    free(py);
    return NULL;
}

int er_subpixel_refine(er_match *m, unsigned char *kept, int n, const er_subpixel_views *v,
                       const er_subpixel_params *p, er_error *err)
{
    const er_keypoint *k0 = v->k0, *k1 = v->k1;
    const er_image *g0 = v->g0, *g1 = v->g1;
    job_t jobs[ER_MAX_THREADS];
    int nt, k, total = 0;
    /* check parameters */
    if (n < 0)
        return er_fail(err, ER_ERR, "er_subpixel_refine: 'n' must be >= 0");
    if (!g0 || !g1 || g0->c != 1 || g1->c != 1)
        return er_fail(err, ER_ERR, "er_subpixel_refine: the images must be grey (1 channel)");
    if (p->radius_min < 1 || p->radius_max < p->radius_min || p->radius_max > 64)
        return er_fail(err, ER_ERR, "er_subpixel_refine: radii must satisfy 1 <= radius_min "
                       "<= radius_max <= 64");
    if (p->max_iterations < 1 || !(p->tolerance > 0) || !(p->max_shift > 0))
        return er_fail(err, ER_ERR, "er_subpixel_refine: 'max_iterations', 'tolerance' and "
                       "'max_shift' must be positive");
    nt = p->threads < 1 ? 1 : p->threads > ER_MAX_THREADS ? ER_MAX_THREADS : p->threads;
    if (nt > n)
        nt = n > 0 ? n : 1;
    for (k = 0; k < nt; k++) {
        jobs[k].m = m;
        jobs[k].kept = kept;
        jobs[k].k0 = k0;
        jobs[k].k1 = k1;
        jobs[k].g0 = g0;
        jobs[k].g1 = g1;
        jobs[k].p = p;
        jobs[k].begin = (int)((long)n * k / nt);
        jobs[k].end = (int)((long)n * (k + 1) / nt);
    }
    er_parallel(run_job, jobs, sizeof *jobs, nt);
    for (k = 0; k < nt; k++) {
        if (!jobs[k].ok)
            return er_fail(err, ER_ERR_ALLOC, "er_subpixel_refine: out of memory");
        total += jobs[k].nkept;
    }
    return total;
}
