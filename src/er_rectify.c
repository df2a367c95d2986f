/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rectify.c - see er_rectify.h */
#include "er_rectify.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_fundamental.h"
#include "er_linalg.h"

double er_rect_condition(const double *F, const double *H0, const double *H1)
{
    double G[9], Fn[9], dp = 0, dm = 0, nf = er_mat3_norm(F), ng;
    int i, j;
    /* G = w1 v0^T - v1 w0^T (rows v = 2nd, w = 3rd of each H) */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            G[3 * i + j] = H1[6 + i] * H0[3 + j] - H1[3 + i] * H0[6 + j];
    ng = er_mat3_norm(G);
    if (!(ng > 0) || !(nf > 0))
        return HUGE_VAL;
    for (i = 0; i < 9; i++) {
        Fn[i] = F[i] / nf;
        dp = fmax(dp, fabs(G[i] / ng - Fn[i]));
        dm = fmax(dm, fabs(G[i] / ng + Fn[i]));
    }
    return fmin(dp, dm);
}

int er_rect_check_epipoles(const double *F, int w0, int h0, int w1, int h1,
                           double margin, er_error *err)
{
    double e[2][3];
    int k;
    if (!er_fund_epipoles(e[0], e[1], F))
        return er_fail(err, ER_ERR, "cannot compute the epipoles of F");
    for (k = 0; k < 2; k++) {
        int w = k ? w1 : w0, h = k ? h1 : h0;
        double m = margin * hypot(w, h), x, y, n = hypot(e[k][0], e[k][1]);
        if (fabs(e[k][2]) <= 1e-12 * n)
            continue; /* at infinity */
        x = e[k][0] / e[k][2];
        y = e[k][1] / e[k][2];
        if (x >= -0.5 - m && x <= w - 0.5 + m && y >= -0.5 - m && y <= h - 0.5 + m)
            return er_fail(err, ER_ERR, "epipole %s image %d at (%.1f, %.1f): this "
                           "pair cannot be rectified by a homography",
                           x >= -0.5 && x <= w - 0.5 && y >= -0.5 && y <= h - 0.5
                               ? "inside" : "too close to",
                           k, x, y);
    }
    return ER_OK;
}

/* Homogeneous weight of (x, y) under H. */
static double weight(const double *H, double x, double y)
{
    return H[6] * x + H[7] * y + H[8];
}

int er_rect_orient(double *H0, double *H1, const er_rect_input *in, er_error *err)
{
    double *H[2] = {H0, H1};
    int k, i;
    for (k = 0; k < 2; k++) {
        int w = k ? in->w1 : in->w0, h = k ? in->h1 : in->h0, pos = 0, neg = 0, c;
        double cx[4] = {-0.5, w - 0.5, w - 0.5, -0.5}, cy[4] = {-0.5, -0.5, h - 0.5, h - 0.5};
        for (c = 0; c < 4; c++) {
            double z = weight(H[k], cx[c], cy[c]);
            pos += z > 0;
            neg += z < 0;
        }
        if (pos && neg)
            return er_fail(err, ER_ERR, "the rectifying homography of image %d sends a "
                           "line crossing the image to infinity (epipole too close)", k);
        if (neg)
            for (i = 0; i < 9; i++)
                H[k][i] = -H[k][i];
    }
    {
        /* d y'/dy at the centre of image 0, y' = (v.x)/(w.x) */
        double x = 0.5 * (in->w0 - 1), y = 0.5 * (in->h0 - 1);
        double z = weight(H0, x, y), v = H0[3] * x + H0[4] * y + H0[5];
        double dy = (H0[4] * z - v * H0[7]) / (z * z);
        if (dy < 0)
            for (k = 0; k < 2; k++)
                for (i = 3; i < 6; i++)
                    H[k][i] = -H[k][i];
    }
    for (k = 0; k < 2; k++)
        if (er_mat3_det(H[k]) < 0) /* det J = det H / z^3, z > 0 */
            for (i = 0; i < 3; i++)
                H[k][i] = -H[k][i];
    return ER_OK;
}

#define NB 64 /* border samples per edge */

/* The border of the w x h pixel domain mapped by H: 4 NB points. */
static int border(double *px, double *py, const double *H, int w, int h)
{
    int e, i, k = 0;
    for (e = 0; e < 4; e++)
        for (i = 0; i < NB; i++) {
            double t = (double)i / NB, x, y;
            switch (e) {
            case 0: x = -0.5 + t * w; y = -0.5; break;
            case 1: x = w - 0.5; y = -0.5 + t * h; break;
            case 2: x = w - 0.5 - t * w; y = h - 0.5; break;
            default: x = -0.5; y = h - 0.5 - t * h; break;
            }
            if (!er_homog_apply(&px[k], &py[k], H, x, y))
                return 0;
            k++;
        }
    return 1;
}

static double poly_area(const double *x, const double *y, int n)
{
    double a = 0;
    int i;
    for (i = 0; i < n; i++) {
        int j = (i + 1) % n;
        a += x[i] * y[j] - x[j] * y[i];
    }
    return 0.5 * fabs(a);
}

/* Left and right ends of the row y in a convex polygon; 0 if it misses. */
static int row_span(double *L, double *R, const double *x, const double *y, int n,
                    double yy)
{
    int i, hit = 0;
    *L = HUGE_VAL;
    *R = -HUGE_VAL;
    for (i = 0; i < n; i++) {
        int j = (i + 1) % n;
        double ya = y[i], yb = y[j];
        if ((ya <= yy && yy <= yb) || (yb <= yy && yy <= ya)) {
            double xx = ya == yb ? x[i] : x[i] + (yy - ya) * (x[j] - x[i]) / (yb - ya);
            *L = fmin(*L, xx);
            *R = fmax(*R, xx);
            if (ya == yb) {
                *L = fmin(*L, x[j]);
                *R = fmax(*R, x[j]);
            }
            hit = 1;
        }
    }
    return hit;
}

static void premul(double *H, double s, double tx, double ty)
{
    /* H <- [s 0 tx; 0 s ty; 0 0 1] H */
    int j;
    for (j = 0; j < 3; j++) {
        H[j] = s * H[j] + tx * H[6 + j];
        H[3 + j] = s * H[3 + j] + ty * H[6 + j];
    }
}

int er_rect_frame(double *H0, double *H1, int *W, int *H, const er_rect_input *in,
                  er_frame mode, double max_area_ratio, er_error *err)
{
    double px[2][4 * NB], py[2][4 * NB], xmin[2], xmax[2], ymin[2], ymax[2], s;
    double *Hk[2] = {H0, H1};
    int k, i, ws[2] = {in->w0, in->w1}, hs[2] = {in->h0, in->h1};
    double big = fmax((double)in->w0 * in->h0, (double)in->w1 * in->h1);
    for (k = 0; k < 2; k++)
        if (!border(px[k], py[k], Hk[k], ws[k], hs[k]))
            return er_fail(err, ER_ERR, "image %d is sent to infinity", k);
    s = sqrt(((double)in->w0 * in->h0 + (double)in->w1 * in->h1) /
             (poly_area(px[0], py[0], 4 * NB) + poly_area(px[1], py[1], 4 * NB)));
    if (!isfinite(s) || !(s > 0))
        return er_fail(err, ER_ERR, "degenerate rectified images");
    for (k = 0; k < 2; k++) {
        premul(Hk[k], s, 0, 0);
        xmin[k] = ymin[k] = HUGE_VAL;
        xmax[k] = ymax[k] = -HUGE_VAL;
        for (i = 0; i < 4 * NB; i++) {
            px[k][i] *= s;
            py[k][i] *= s;
            xmin[k] = fmin(xmin[k], px[k][i]);
            xmax[k] = fmax(xmax[k], px[k][i]);
            ymin[k] = fmin(ymin[k], py[k][i]);
            ymax[k] = fmax(ymax[k], py[k][i]);
        }
    }
    if (in->common_offset) { /* one horizontal range for both */
        xmin[0] = xmin[1] = fmin(xmin[0], xmin[1]);
        xmax[0] = xmax[1] = fmax(xmax[0], xmax[1]);
    }
    if (mode == ER_FRAME_FULL || mode == ER_FRAME_INPUT) {
        double y0 = fmin(ymin[0], ymin[1]), y1 = fmax(ymax[0], ymax[1]);
        double wf = fmax(xmax[0] - xmin[0], xmax[1] - xmin[1]);
        if (mode == ER_FRAME_FULL) {
            if (wf * (y1 - y0) > max_area_ratio * big)
                return er_fail(err, ER_ERR, "the rectified images would cover %.0fx%.0f "
                               "pixels, more than %g times the input area: an epipole is "
                               "too close to the images", wf, y1 - y0, max_area_ratio);
            *W = (int)ceil(wf - 1e-9);
            *H = (int)ceil(y1 - y0 - 1e-9);
            for (k = 0; k < 2; k++)
                premul(Hk[k], 1, -0.5 - xmin[k], -0.5 - y0);
        } else {
            *W = in->w0;
            *H = in->h0;
            for (k = 0; k < 2; k++)
                premul(Hk[k], 1, 0.5 * (*W - 1) - 0.5 * (xmin[k] + xmax[k]),
                       0.5 * (*H - 1) - 0.5 * (y0 + y1));
        }
    } else {
        /* valid: rows sampled over the common vertical extent */
        enum { R = 200 };
        double ya = fmax(ymin[0], ymin[1]), yb = fmin(ymax[0], ymax[1]);
        double L[2][R + 1], Rr[2][R + 1], best = 0, bx[2] = {0, 0}, by = 0, bw = 0, bh = 0;
        double br[2] = {0, 0};
        int a, b;
        if (!(yb > ya))
            return er_fail(err, ER_ERR, "the rectified images have no row in common");
        for (i = 0; i <= R; i++) {
            double yy = ya + (yb - ya) * i / R;
            for (k = 0; k < 2; k++)
                if (!row_span(&L[k][i], &Rr[k][i], px[k], py[k], 4 * NB, yy)) {
                    L[k][i] = HUGE_VAL;
                    Rr[k][i] = -HUGE_VAL;
                }
        }
        /* left ends are convex and right ends concave in y (convex images):
         * over rows a..b the valid span of image k is given by rows a and b */
        for (a = 0; a <= R; a++)
            for (b = a + 1; b <= R; b++) {
                double hgt = (yb - ya) * (b - a) / R, wid = HUGE_VAL, lk[2];
                for (k = 0; k < 2; k++) {
                    lk[k] = fmax(L[k][a], L[k][b]);
                    wid = fmin(wid, fmin(Rr[k][a], Rr[k][b]) - lk[k]);
                }
                if (in->common_offset) { /* the intersection of both spans */
                    double l = fmax(lk[0], lk[1]);
                    wid = fmin(fmin(Rr[0][a], Rr[0][b]), fmin(Rr[1][a], Rr[1][b])) - l;
                    lk[0] = lk[1] = l;
                }
                if (wid > 0 && wid * hgt > best) {
                    best = wid * hgt;
                    bw = wid;
                    bh = hgt;
                    by = ya + (yb - ya) * a / R;
                    for (k = 0; k < 2; k++) {
                        bx[k] = lk[k];
                        br[k] = in->common_offset ? lk[k] + wid : fmin(Rr[k][a], Rr[k][b]);
                    }
                }
            }
        if (best < 1)
            return er_fail(err, ER_ERR, "the rectified images have no valid region in common");
        /* an image whose valid span is wider than the window: the window
         * goes where its matches are (centred on their mean abscissa) */
        for (k = 0; k < 2 && in->n > 0; k++)
            if (br[k] - bx[k] > bw + 1) {
                double mx = 0, u, v;
                int c = 0;
                for (i = 0; i < in->n; i++) {
                    double x = k ? in->m[i].x1 : in->m[i].x0, y = k ? in->m[i].y1 : in->m[i].y0;
                    if (er_homog_apply(&u, &v, Hk[k], x, y)) {
                        mx += u;
                        c++;
                    }
                }
                if (c > 0)
                    bx[k] = fmin(fmax(mx / c - 0.5 * bw, bx[k]), br[k] - bw);
            }
        /* stay half a pixel inside the valid region */
        *W = (int)floor(bw - 1);
        *H = (int)floor(bh - 1);
        if (*W < 1 || *H < 1)
            return er_fail(err, ER_ERR, "the rectified images have no valid region in common");
        for (k = 0; k < 2; k++)
            /* the output domain [-0.5, W - 0.5] centred in [bx, bx + bw] */
            premul(Hk[k], 1, -0.5 - bx[k] - 0.5 * (bw - *W), -0.5 - by - 0.5 * (bh - *H));
    }
    return ER_OK;
}

void er_rect_errors_compute(er_rect_errors *e, const double *H0, const double *H1,
                            const er_match *m, int n)
{
    int i;
    double s = 0, s2 = 0;
    memset(e, 0, sizeof *e);
    e->disp_min = HUGE_VAL;
    e->disp_max = -HUGE_VAL;
    for (i = 0; i < n; i++) {
        double u0, v0, u1, v1, d;
        if (!er_homog_apply(&u0, &v0, H0, m[i].x0, m[i].y0) ||
            !er_homog_apply(&u1, &v1, H1, m[i].x1, m[i].y1))
            continue;
        d = fabs(v0 - v1);
        s += d;
        s2 += d * d;
        e->err_max = fmax(e->err_max, d);
        e->disp_min = fmin(e->disp_min, u1 - u0);
        e->disp_max = fmax(e->disp_max, u1 - u0);
    }
    if (n > 0) {
        e->err_mean = s / n;
        e->err_rms = sqrt(s2 / n);
    } else {
        e->disp_min = e->disp_max = 0;
    }
}

static int cmp_match(const void *a, const void *b)
{
    const er_match *p = a, *q = b;
    double d[4] = {p->x0 - q->x0, p->y0 - q->y0, p->x1 - q->x1, p->y1 - q->y1};
    int k;
    for (k = 0; k < 4; k++)
        if (d[k] != 0)
            return d[k] < 0 ? -1 : 1;
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Median over the matches of max(d0, d1) under F. */
static double median_distance(const double *F, const er_match *m, int n, double *tmp)
{
    int i;
    for (i = 0; i < n; i++) {
        double d0, d1;
        er_fund_distances(&d0, &d1, F, &m[i]);
        tmp[i] = fmax(d0, d1);
    }
    qsort(tmp, (size_t)n, sizeof *tmp, cmp_double);
    return n % 2 ? tmp[n / 2] : 0.5 * (tmp[n / 2 - 1] + tmp[n / 2]);
}

int er_rect_check_inliers(const double *F, const er_match *m, int n, er_error *err)
{
    er_match *s;
    double *tmp, med, medt, Ft[9];
    int i, distinct = n > 0;
    if (n < 8)
        return er_fail(err, ER_ERR, "%d inliers, at least 8 are needed", n);
    s = malloc(sizeof *s * (size_t)n);
    tmp = malloc(sizeof *tmp * (size_t)n);
    if (!s || !tmp) {
        free(s);
        free(tmp);
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    }
    memcpy(s, m, sizeof *s * (size_t)n);
    qsort(s, (size_t)n, sizeof *s, cmp_match);
    for (i = 1; i < n; i++)
        distinct += cmp_match(&s[i - 1], &s[i]) != 0;
    free(s);
    if (distinct < 8) {
        free(tmp);
        return er_fail(err, ER_ERR, "%d distinct inliers (of %d), at least 8 are needed",
                       distinct, n);
    }
    med = median_distance(F, m, n, tmp);
    if (med <= ER_RECT_MAX_MEDIAN_PX) {
        free(tmp);
        return ER_OK;
    }
    er_mat3_transpose(Ft, F);
    medt = median_distance(Ft, m, n, tmp);
    free(tmp);
    if (medt <= ER_RECT_MAX_MEDIAN_PX)
        return er_fail(err, ER_ERR, "F does not fit the inliers (median epipolar distance "
                       "%.3g px) but its transpose does (%.3g px): F is probably that of the "
                       "images in the other order (the convention is x1^T F x0 = 0, x0 in "
                       "image 0)", med, medt);
    return er_fail(err, ER_ERR, "F does not fit the inliers: median epipolar distance %.3g px "
                   "(at most %.0f px expected)", med, ER_RECT_MAX_MEDIAN_PX);
}
