/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_polar.c - see er_polar.h */
#include "er_polar.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_fundamental.h"

#include "er_constants.h"

/* The radii [a, b] (a >= 0) where the half-line e + r (c, s) meets the
 * image domain [-0.5, w - 0.5] x [-0.5, h - 0.5]; 0 when it misses it. */
static int ray_range(double *a, double *b, const double *e, double c, double s, int w, int h)
{
    double lo = 0, hi = HUGE_VAL, lim[2][2] = {{-0.5, w - 0.5}, {-0.5, h - 0.5}};
    double o[2] = {e[0], e[1]}, d[2] = {c, s};
    int k;
    for (k = 0; k < 2; k++) {
        if (fabs(d[k]) < 1e-15) {
            if (o[k] < lim[k][0] || o[k] > lim[k][1])
                return 0;
            continue;
        }
        {
            double t0 = (lim[k][0] - o[k]) / d[k], t1 = (lim[k][1] - o[k]) / d[k];
            if (t0 > t1) {
                double t = t0;
                t0 = t1;
                t1 = t;
            }
            lo = fmax(lo, t0);
            hi = fmin(hi, t1);
        }
    }
    if (!(hi > lo))
        return 0;
    *a = lo;
    *b = hi;
    return 1;
}

/* The direction (angle) of the half-line of image 1 paired with theta0. */
static double angle1(const double *F, int sign, double th0)
{
    double u[3] = {cos(th0), sin(th0), 0}, l[3];
    int i;
    for (i = 0; i < 3; i++)
        l[i] = F[3 * i] * u[0] + F[3 * i + 1] * u[1] + F[3 * i + 2] * u[2];
    return atan2(-sign * l[0], sign * l[1]);
}

static double unwrap(double a, double ref)
{
    while (a - ref > ER_PI)
        a -= 2 * ER_PI;
    while (a - ref < -ER_PI)
        a += 2 * ER_PI;
    return a;
}

static int inside(const double *e, int w, int h)
{
    return e[0] >= -0.5 && e[0] <= w - 0.5 && e[1] >= -0.5 && e[1] <= h - 0.5;
}

/* The angular range [a, b] of the half-lines from e that meet the image. */
static void wedge(double *a, double *b, const double *e, int w, int h)
{
    double cx = 0.5 * (w - 1) - e[0], cy = 0.5 * (h - 1) - e[1], ref = atan2(cy, cx);
    double X[4] = {-0.5, w - 0.5, w - 0.5, -0.5}, Y[4] = {-0.5, -0.5, h - 0.5, h - 0.5};
    int k;
    if (inside(e, w, h)) {
        *a = ref - ER_PI;
        *b = ref + ER_PI;
        return;
    }
    *a = HUGE_VAL;
    *b = -HUGE_VAL;
    for (k = 0; k < 4; k++) {
        double t = unwrap(atan2(Y[k] - e[1], X[k] - e[0]), ref);
        *a = fmin(*a, t);
        *b = fmax(*b, t);
    }
}

/* The distance from e to the farthest corner of a w x h image. */
static double farthest(const double *e, int w, int h)
{
    double X[2] = {-0.5, w - 0.5}, Y[2] = {-0.5, h - 0.5}, r = 0;
    int i, j;
    for (i = 0; i < 2; i++)
        for (j = 0; j < 2; j++)
            r = fmax(r, hypot(X[i] - e[0], Y[j] - e[1]));
    return r;
}

/* The orientation of the half-lines of image 1, by the inliers' vote. */
static int orientation(int *votes, const double *F, const double *e0, const double *e1,
                       const er_match *m, int n)
{
    int i, plus = 0, minus = 0;
    for (i = 0; i < n; i++) {
        double th = atan2(m[i].y0 - e0[1], m[i].x0 - e0[0]), a = angle1(F, 1, th);
        double d = cos(a) * (m[i].x1 - e1[0]) + sin(a) * (m[i].y1 - e1[1]);
        if (hypot(m[i].x0 - e0[0], m[i].y0 - e0[1]) < 1e-9)
            continue;
        plus += d > 0;
        minus += d < 0;
    }
    *votes = plus + minus;
    return minus > plus ? -1 : 1;
}

/* The presentation of the rows, which the geometry leaves free: image 1's
 * columns in the order of image 0's (points farther from e0 are farther
 * from e1, or nearer: the sign of the covariance of the inliers' two radii;
 * with epipoles on opposite sides of the pair, the radii run opposite
 * ways), image 0's columns along +x on average (unless e0 is inside it),
 * and the rows in the order that keeps image 0's handedness (no mirror
 * image): the output looks like the input, turned at most by a little. */
static void present(er_polar *p, const er_match *m, int n)
{
    double a0 = 0, a1 = 0, cov = 0, cx = 0, rising;
    int i, k;
    p->dir[0] = p->dir[1] = 1;
    for (i = 0; i < n; i++) {
        a0 += hypot(m[i].x0 - p->e[0][0], m[i].y0 - p->e[0][1]) / n;
        a1 += hypot(m[i].x1 - p->e[1][0], m[i].y1 - p->e[1][1]) / n;
    }
    for (i = 0; i < n; i++)
        cov += (hypot(m[i].x0 - p->e[0][0], m[i].y0 - p->e[0][1]) - a0) *
               (hypot(m[i].x1 - p->e[1][0], m[i].y1 - p->e[1][1]) - a1);
    if (cov < 0)
        p->dir[1] = -1;
    for (i = 0; i < p->rows && !p->full; i++)
        cx += cos(p->theta[0][i]);
    if (cx < 0) {
        p->dir[0] = -p->dir[0];
        p->dir[1] = -p->dir[1];
    }
    /* image 0's column direction dir0 (cos, sin) and row direction s (-sin,
     * cos), s the sign of dtheta per row: det = dir0 s, > 0 unmirrored */
    rising = p->theta[0][p->rows - 1] > p->theta[0][0] ? 1 : -1;
    if (p->dir[0] * rising < 0)
        for (k = 0; k < 2; k++)
            for (i = 0; i < p->rows / 2; i++) {
                int j = p->rows - 1 - i;
                double t = p->theta[k][i], r = p->r0[k][i];
                p->theta[k][i] = p->theta[k][j];
                p->r0[k][i] = p->r0[k][j];
                p->theta[k][j] = t;
                p->r0[k][j] = r;
            }
    for (k = 0; k < 2; k++) /* column 0 at the far end when they run inwards */
        if (p->dir[k] < 0)
            for (i = 0; i < p->rows; i++)
                p->r0[k][i] += p->width[k] - 1;
}

static int grow(er_polar *p, int *cap)
{
    int k;
    *cap = *cap ? 2 * *cap : 1024;
    for (k = 0; k < 2; k++) {
        double *t = realloc(p->theta[k], sizeof *t * (size_t)*cap);
        double *r = t ? realloc(p->r0[k], sizeof *r * (size_t)*cap) : NULL;
        if (t)
            p->theta[k] = t;
        if (r)
            p->r0[k] = r;
        if (!t || !r)
            return 0;
    }
    return 1;
}

int er_polar_build(er_polar *p, const er_polar_input *in, er_error *err)
{
    const double *F = in->F;
    const er_match *m = in->m;
    const int n = in->n, w0 = in->w0, h0 = in->h0, w1 = in->w1, h1 = in->h1;
    const int max_rows = in->max_rows;
    double E0[3], E1[3], a, b, th, th1_prev = 0, width[2] = {0, 0}, far[2];
    int cap = 0, k, first = 1;
    memset(p, 0, sizeof *p);
    if (!er_fund_epipoles(E0, E1, F))
        return er_fail(err, ER_ERR, "not a fundamental matrix (no epipoles)");
    for (k = 0; k < 2; k++) {
        const double *E = k ? E1 : E0;
        double s = fmax(fabs(E[0]), fabs(E[1]));
        if (!(fabs(E[2]) > 1e-9 * s))
            return er_fail(err, ER_ERR, "epipole %d at infinity: the pair is already "
                           "rectified along its direction (use a homography method)", k);
        p->e[k][0] = E[0] / E[2];
        p->e[k][1] = E[1] / E[2];
    }
    p->sign = orientation(&p->oriented_by, F, p->e[0], p->e[1], m, n);
    far[0] = farthest(p->e[0], w0, h0);
    far[1] = farthest(p->e[1], w1, h1);
    wedge(&a, &b, p->e[0], w0, h0);
    p->full = inside(p->e[0], w0, h0);
    p->min_scale = HUGE_VAL;
    for (th = a; th < b;) {
        double c0 = cos(th), s0 = sin(th), t1 = angle1(F, p->sign, th);
        double ra0, rb0, ra1, rb1, d1, step;
        int hit0, hit1;
        t1 = first ? t1 : unwrap(t1, th1_prev);
        hit0 = ray_range(&ra0, &rb0, p->e[0], c0, s0, w0, h0);
        hit1 = ray_range(&ra1, &rb1, p->e[1], cos(t1), sin(t1), w1, h1);
        d1 = fabs(unwrap(angle1(F, p->sign, th + 1e-7), t1) - t1) / 1e-7;
        /* rows at most one pixel apart at the far end of both half-lines;
         * where a half-line misses its image (outside the common region, or
         * grazing a corner, as at the first angle of the wedge), the same
         * rule with the image's farthest corner: never a step that could
         * jump over the region */
        step = 1.0 / fmax(1.0, fmax(hit0 ? rb0 : far[0], (hit1 ? rb1 : far[1]) * d1));
        if (hit0 && hit1) {
            if (p->rows >= max_rows) {
                er_polar_free(p);
                return er_fail(err, ER_ERR, "polar rectification: more than %d rows",
                               max_rows);
            }
            if (p->rows >= cap && !grow(p, &cap)) {
                er_polar_free(p);
                return er_fail(err, ER_ERR_ALLOC, "out of memory");
            }
            p->theta[0][p->rows] = th;
            p->theta[1][p->rows] = t1;
            p->r0[0][p->rows] = floor(ra0);
            p->r0[1][p->rows] = floor(ra1);
            width[0] = fmax(width[0], rb0 - floor(ra0));
            width[1] = fmax(width[1], rb1 - floor(ra1));
            p->min_scale = fmin(p->min_scale, 1 / (step * fmax(rb0, rb1 * d1)));
            p->rows++;
        }
        th1_prev = t1;
        first = 0;
        th += step;
    }
    if (p->rows < 2) {
        er_polar_free(p);
        return er_fail(err, ER_ERR, "the epipolar line bundles of the two images have no "
                       "common region");
    }
    for (k = 0; k < 2; k++)
        p->width[k] = (int)ceil(width[k]) + 1;
    present(p, m, n);
    return ER_OK;
}

void er_polar_free(er_polar *p)
{
    int k;
    for (k = 0; k < 2; k++) {
        free(p->theta[k]);
        free(p->r0[k]);
        p->theta[k] = p->r0[k] = NULL;
    }
    p->rows = 0;
}

void er_polar_point(const er_polar *p, int k, int i, double j, double *x, double *y)
{
    double r = p->r0[k][i] + p->dir[k] * j, t = p->theta[k][i];
    *x = p->e[k][0] + r * cos(t);
    *y = p->e[k][1] + r * sin(t);
}

int er_polar_locate(const er_polar *p, int k, double x, double y, double *row, double *col)
{
    const double *t = p->theta[k];
    double dx = x - p->e[k][0], dy = y - p->e[k][1], a, lo, hi;
    int n = p->rows, i0 = 0, i1 = n - 1, up = t[n - 1] > t[0];
    if (hypot(dx, dy) < 1e-9)
        return 0;
    lo = fmin(t[0], t[n - 1]);
    hi = fmax(t[0], t[n - 1]);
    a = unwrap(atan2(dy, dx), 0.5 * (lo + hi));
    if (a < lo || a > hi)
        return 0;
    while (i1 - i0 > 1) { /* t is monotone: bisection */
        int mid = (i0 + i1) / 2;
        if ((t[mid] <= a) == up)
            i0 = mid;
        else
            i1 = mid;
    }
    {
        double f = t[i1] != t[i0] ? (a - t[i0]) / (t[i1] - t[i0]) : 0;
        double r0 = p->r0[k][i0] + f * (p->r0[k][i1] - p->r0[k][i0]);
        *row = i0 + f;
        *col = p->dir[k] * (hypot(dx, dy) - r0);
    }
    return 1;
}
