/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rectify.c - see er_rectify.h */
#include "er_rectify.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_fundamental.h"
#include "er_image.h"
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

int er_rect_input_set_F(er_rect_input *in, const double *F)
{
    memcpy(in->F, F, sizeof in->F);
    return er_fund_epipoles(in->e0, in->e1, in->F);
}

int er_rect_check_epipoles(const er_rect_input *in, double margin, er_error *err)
{
    const double *e[2] = {in->e0, in->e1};
    int k;
    for (k = 0; k < 2; k++) {
        int w = k ? in->w1 : in->w0, h = k ? in->h1 : in->h0;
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

/* The border of the w x h pixel domain (undistorted by L when not NULL)
 * mapped by H: 4 NB points. */
static int border(double *px, double *py, const double *H, int w, int h, const er_lens *L)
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
            if (L)
                er_lens_undistort(&x, &y, L, x, y);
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

/* The widest interval of the row y inside a polygon (even-odd rule, a
 * vertex on the row counted on the side of its edges below it): the left and
 * right ends, 0 if the row misses it.  For a convex polygon, the whole row
 * inside it; an image undistorted by a lens has curved, maybe concave,
 * sides, where a row near a corner may cross it twice. */
static int row_span(double *L, double *R, const double *x, const double *y, int n,
                    double yy)
{
    double c[4 * NB];
    int i, k = 0, hit = 0;
    *L = HUGE_VAL;
    *R = -HUGE_VAL;
    for (i = 0; i < n && k < 4 * NB; i++) {
        int j = (i + 1) % n;
        double ya = y[i], yb = y[j];
        if ((ya > yy) != (yb > yy))
            c[k++] = x[i] + (yy - ya) * (x[j] - x[i]) / (yb - ya);
        else if (ya == yy && yb == yy) { /* an edge along the row: its ends */
            c[k++] = fmin(x[i], x[j]);
            if (k < 4 * NB)
                c[k++] = fmax(x[i], x[j]);
        }
    }
    if (k == 1)
        c[k++] = c[0];
    for (i = 1; i < k; i++) { /* insertion sort: a few crossings */
        double v = c[i];
        int m = i;
        while (m > 0 && c[m - 1] > v) {
            c[m] = c[m - 1];
            m--;
        }
        c[m] = v;
    }
    for (i = 0; i + 1 < k; i += 2)
        if (!hit || c[i + 1] - c[i] > *R - *L) {
            *L = c[i];
            *R = c[i + 1];
            hit = 1;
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

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The q-quantile of sorted v[0..n), linear between ranks. */
static double quantile(const double *v, int n, double q)
{
    double r = q * (n - 1);
    int i = (int)floor(r);
    if (i >= n - 1)
        return v[n - 1];
    return v[i] + (r - i) * (v[i + 1] - v[i]);
}

void er_disparity_of_values(er_disparity *d, double *v, int k)
{
    double lo, hi, margin;
    int i, inside = 0;
    memset(d, 0, sizeof *d);
    if (k <= 0)
        return;
    qsort(v, (size_t)k, sizeof *v, cmp_double);
    d->raw_min = v[0];
    d->raw_max = v[k - 1];
    {
        /* Tukey's far-out fences first: a few false inliers far along
         * their epipolar lines must not stretch the percentiles */
        double q1 = quantile(v, k, 0.25), q3 = quantile(v, k, 0.75);
        double f0 = q1 - ER_DISPARITY_FENCE * (q3 - q1), f1 = q3 + ER_DISPARITY_FENCE * (q3 - q1);
        int a = 0, b = k;
        while (a < b && v[a] < f0)
            a++;
        while (b > a && v[b - 1] > f1)
            b--;
        lo = quantile(v + a, b - a, ER_DISPARITY_QUANTILE);
        hi = quantile(v + a, b - a, 1 - ER_DISPARITY_QUANTILE);
    }
    margin = ER_DISPARITY_MARGIN * (hi - lo) + ER_DISPARITY_MARGIN_PX;
    d->min = lo - margin;
    d->max = hi + margin;
    for (i = 0; i < k; i++)
        inside += v[i] >= d->min && v[i] <= d->max;
    d->inside_fraction = (double)inside / k;
    d->centre = 0.5 * (lo + hi);
}

int er_disparity_range(er_disparity *d, const double *H0, const double *H1,
                       const er_match *m, int n, er_error *err)
{
    double *v;
    int i, k = 0;
    memset(d, 0, sizeof *d);
    if (n <= 0)
        return ER_OK;
    v = malloc(sizeof *v * (size_t)n);
    if (!v)
        return er_fail(err, ER_ERR_ALLOC, "out of memory (the disparities of %d inliers)", n);
    for (i = 0; i < n; i++) {
        double u0, v0, u1, v1;
        if (er_homog_apply(&u0, &v0, H0, m[i].x0, m[i].y0) &&
            er_homog_apply(&u1, &v1, H1, m[i].x1, m[i].y1))
            v[k++] = u1 - u0;
    }
    er_disparity_of_values(d, v, k);
    free(v);
    return ER_OK;
}

/* ---- framing, in stages: scale, placement, window, figures ---- */

typedef struct {
    double px[2][4 * NB], py[2][4 * NB]; /* borders of both images */
    double bx0, by0, bx1, by1;           /* bounding box of the inliers (both images) */
    int have_inliers;
} frame_geom;

static int geometry(frame_geom *g, double *const *Hk, const er_rect_input *in)
{
    int k, i, ws[2] = {in->w0, in->w1}, hs[2] = {in->h0, in->h1};
    for (k = 0; k < 2; k++)
        if (!border(g->px[k], g->py[k], Hk[k], ws[k], hs[k], in->lens ? &in->lens[k] : NULL))
            return 0;
    g->bx0 = g->by0 = HUGE_VAL;
    g->bx1 = g->by1 = -HUGE_VAL;
    g->have_inliers = 0;
    for (i = 0; i < in->n; i++)
        for (k = 0; k < 2; k++) {
            double u, v, x = k ? in->m[i].x1 : in->m[i].x0, y = k ? in->m[i].y1 : in->m[i].y0;
            if (!er_homog_apply(&u, &v, Hk[k], x, y))
                continue;
            g->bx0 = fmin(g->bx0, u);
            g->bx1 = fmax(g->bx1, u);
            g->by0 = fmin(g->by0, v);
            g->by1 = fmax(g->by1, v);
            g->have_inliers = 1;
        }
    return 1;
}

static void extent(const frame_geom *g, double *x0, double *y0, double *x1, double *y1)
{
    int k, i;
    *x0 = *y0 = HUGE_VAL;
    *x1 = *y1 = -HUGE_VAL;
    for (k = 0; k < 2; k++)
        for (i = 0; i < 4 * NB; i++) {
            *x0 = fmin(*x0, g->px[k][i]);
            *x1 = fmax(*x1, g->px[k][i]);
            *y0 = fmin(*y0, g->py[k][i]);
            *y1 = fmax(*y1, g->py[k][i]);
        }
}

/* Stage 1: one uniform scale, the total area of the originals. */
static int frame_scale(double *const *Hk, const er_rect_input *in, er_error *err)
{
    frame_geom g;
    double s;
    if (!geometry(&g, Hk, in))
        return er_fail(err, ER_ERR, "an image is sent to infinity");
    s = sqrt(((double)in->w0 * in->h0 + (double)in->w1 * in->h1) /
             (poly_area(g.px[0], g.py[0], 4 * NB) + poly_area(g.px[1], g.py[1], 4 * NB)));
    if (!isfinite(s) || !(s > 0))
        return er_fail(err, ER_ERR, "degenerate rectified images");
    premul(Hk[0], s, 0, 0);
    premul(Hk[1], s, 0, 0);
    return ER_OK;
}

/* Stage 2: image 1 placed so that the robust disparity range of the
 * inliers is centred on 0 (common_offset: no relative move). */
static int frame_place(double *shift, double *const *Hk, const er_rect_input *in,
                       const er_frame_options *o, er_error *err)
{
    er_disparity d;
    *shift = 0;
    if (o->common_offset || in->n == 0)
        return ER_OK;
    if (er_disparity_range(&d, Hk[0], Hk[1], in->m, in->n, err) != ER_OK)
        return ER_ERR;
    premul(Hk[1], 1, -d.centre, 0);
    *shift = -d.centre;
    return ER_OK;
}

/* The largest rectangle inside both images (convex) containing the box
 * [bx0, bx1] x [by0, by1] (none when bx0 > bx1); 0 when there is none. */
static int largest_valid(double *rx0, double *ry0, double *rx1, double *ry1,
                         const frame_geom *g, double bx0, double by0, double bx1, double by1)
{
    enum { R = 160 };
    double ya = -HUGE_VAL, yb = HUGE_VAL, L[R + 1], Rr[R + 1], best = 0;
    int k, i, a, b, i0 = R, i1 = R; /* no box: any top row a, any bottom row b > a */
    for (k = 0; k < 2; k++) {
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (i = 0; i < 4 * NB; i++) {
            lo = fmin(lo, g->py[k][i]);
            hi = fmax(hi, g->py[k][i]);
        }
        ya = fmax(ya, lo);
        yb = fmin(yb, hi);
    }
    if (!(yb > ya))
        return 0;
    for (i = 0; i <= R; i++) {
        double yy = ya + (yb - ya) * i / R, l, r;
        L[i] = -HUGE_VAL;
        Rr[i] = HUGE_VAL;
        for (k = 0; k < 2; k++) {
            if (!row_span(&l, &r, g->px[k], g->py[k], 4 * NB, yy))
                l = HUGE_VAL, r = -HUGE_VAL;
            L[i] = fmax(L[i], l);
            Rr[i] = fmin(Rr[i], r);
        }
    }
    if (bx0 <= bx1) { /* rows that can hold the box: a above it, b below */
        if (by0 < ya || by1 > yb)
            return 0;
        i0 = (int)floor((by0 - ya) / (yb - ya) * R);
        i1 = (int)ceil((by1 - ya) / (yb - ya) * R);
    }
    /* over rows a..b the valid span is the narrowest of theirs (for a
     * convex region, that of rows a and b; the sides of an undistorted image
     * may bow inwards) */
    for (a = 0; a <= i0; a++) {
        double l = L[a], r = Rr[a];
        for (b = a + 1; b <= R; b++) {
            double hgt = (yb - ya) * (b - a) / R;
            l = fmax(l, L[b]);
            r = fmin(r, Rr[b]);
            if (!(r > l))
                break; /* narrower still below */
            if ((bx0 <= bx1 && (b < i1 || l > bx0 || r < bx1)))
                continue;
            if ((r - l) * hgt > best) {
                best = (r - l) * hgt;
                *rx0 = l;
                *rx1 = r;
                *ry0 = ya + (yb - ya) * a / R;
                *ry1 = ya + (yb - ya) * b / R;
            }
        }
    }
    return best > 0;
}

/* The fraction of the rectangle [x0, x1] x [y0, y1] that both images
 * cover (the smaller of the two), over 64 rows. */
static double box_coverage(const frame_geom *g, double x0, double y0, double x1, double y1)
{
    enum { NR = 64 };
    double acc[2] = {0, 0};
    int i, k;
    if (!(x1 > x0 && y1 > y0))
        return 0;
    for (i = 0; i < NR; i++) {
        double yy = y0 + (y1 - y0) * (i + 0.5) / NR, l, r;
        for (k = 0; k < 2; k++)
            if (row_span(&l, &r, g->px[k], g->py[k], 4 * NB, yy))
                acc[k] += fmax(0, fmin(r, x1) - fmax(l, x0));
    }
    return fmin(acc[0], acc[1]) / (NR * (x1 - x0));
}

/* The zoom that gives the inliers' neighbourhoods their native resolution:
 * 1 / sqrt of the mean area scale det(H) / w^3 of H at the inliers (w the
 * third homogeneous coordinate), both images. */
static double window_zoom(double *const *Hk, const er_rect_input *in)
{
    double acc = 0;
    int i, k, c = 0;
    for (k = 0; k < 2; k++) {
        double d = er_mat3_det(Hk[k]);
        for (i = 0; i < in->n; i++) {
            double x = k ? in->m[i].x1 : in->m[i].x0, y = k ? in->m[i].y1 : in->m[i].y0;
            double w = Hk[k][6] * x + Hk[k][7] * y + Hk[k][8];
            if (w != 0) {
                acc += fabs(d / (w * w * w));
                c++;
            }
        }
    }
    return c && acc > 0 ? 1 / sqrt(acc / c) : 1;
}

/* Stage 3: the window of each mode, as [x0, x1] x [y0, y1] in the common
 * frame, and the size W x H; the valid and input modes may scale both
 * images (*t). */
static int frame_window(double *const *Hk, int *W, int *H, double *t, const er_rect_input *in,
                        const er_frame_options *o, er_error *err)
{
    frame_geom g;
    double x0, y0, x1, y1, big = fmax((double)in->w0 * in->h0, (double)in->w1 * in->h1);
    int k;
    *t = 1;
    if (!geometry(&g, Hk, in))
        return er_fail(err, ER_ERR, "an image is sent to infinity");
    extent(&g, &x0, &y0, &x1, &y1);
    if (o->mode == ER_FRAME_VALID) {
        /* inside both images and holding every inlier; if no such rectangle
         * exists, the smallest one holding the inliers (black borders) -
         * unless the images would cover less than ER_FRAME_MIN_COVERAGE of
         * it (the curved borders of lenses, inliers in the corners): then the
         * largest rectangle inside both (inliers_outside counts those cut) */
        double rx0 = 0, ry0 = 0, rx1 = 0, ry1 = 0;
        double bx0 = g.have_inliers ? g.bx0 : 1, bx1 = g.have_inliers ? g.bx1 : 0;
        int holds = largest_valid(&rx0, &ry0, &rx1, &ry1, &g, bx0, g.by0, bx1, g.by1);
        if (holds || (g.have_inliers && box_coverage(&g, g.bx0 - 2, g.by0 - 2, g.bx1 + 2,
                                                     g.by1 + 2) < ER_FRAME_MIN_COVERAGE &&
                      largest_valid(&rx0, &ry0, &rx1, &ry1, &g, 1, 0, 0, 0))) {
            x0 = rx0 + 0.5;  /* stay half a pixel inside, */
            x1 = rx1 - 0.5;
            y0 = ry0 + 0.5;
            y1 = ry1 - 0.5;
            if (holds) { /* but never cut an inlier off */
                x0 = fmin(x0, g.bx0);
                x1 = fmax(x1, g.bx1);
                y0 = fmin(y0, g.by0);
                y1 = fmax(y1, g.by1);
            }
        } else if (g.have_inliers) {
            x0 = g.bx0 - 2;
            x1 = g.bx1 + 2;
            y0 = g.by0 - 2;
            y1 = g.by1 + 2;
        } else {
            return er_fail(err, ER_ERR, "the rectified images have no valid region in common");
        }
        if (x1 - x0 < 1 || y1 - y0 < 1)
            return er_fail(err, ER_ERR, "the rectified images have no valid region in common");
        /* the window at the resolution of its content: the area-preserving
         * scale of stage 1 is an average over the whole images, far from
         * what the matched part gets when an epipole is near */
        if (g.have_inliers) {
            double z = window_zoom(Hk, in), lim = sqrt(o->max_area_ratio * big /
                                                       ((x1 - x0) * (y1 - y0)));
            z = fmin(z, lim);
            if (z > 0 && isfinite(z)) {
                for (k = 0; k < 2; k++)
                    premul(Hk[k], z, 0, 0);
                x0 *= z;
                x1 *= z;
                y0 *= z;
                y1 *= z;
                *t = z;
            }
        }
    } else if (o->mode == ER_FRAME_INPUT) {
        /* the input's size; both images scaled by one factor (at most 1) so
         * that every inlier (or, without inliers, both images) fits */
        double cx0 = g.have_inliers ? g.bx0 : x0, cx1 = g.have_inliers ? g.bx1 : x1;
        double cy0 = g.have_inliers ? g.by0 : y0, cy1 = g.have_inliers ? g.by1 : y1;
        double mw = 0.05 * (cx1 - cx0) + 2, mh = 0.05 * (cy1 - cy0) + 2;
        *W = in->w0;
        *H = in->h0;
        *t = fmin(1.0, fmin((*W - 1) / (cx1 - cx0 + 2 * mw), (*H - 1) / (cy1 - cy0 + 2 * mh)));
        for (k = 0; k < 2; k++)
            premul(Hk[k], *t, 0.5 * (*W - 1) - *t * 0.5 * (cx0 + cx1),
                   0.5 * (*H - 1) - *t * 0.5 * (cy0 + cy1));
        return ER_OK;
    }
    if ((x1 - x0) * (y1 - y0) > o->max_area_ratio * big ||
        !(x1 - x0 <= ER_IMAGE_MAX_PIXELS && y1 - y0 <= ER_IMAGE_MAX_PIXELS)) /* a thin one too */
        return er_fail(err, ER_ERR, "the rectified images would cover %.0fx%.0f pixels, more "
                       "than %g times the input area: an epipole is too close to the images",
                       x1 - x0, y1 - y0, o->max_area_ratio);
    *W = (int)ceil(x1 - x0 - 1e-9);
    *H = (int)ceil(y1 - y0 - 1e-9);
    if (*W < 1 || *H < 1)
        return er_fail(err, ER_ERR, "the rectified images have no valid region in common");
    for (k = 0; k < 2; k++) /* the output domain [-0.5, W - 0.5] centred on the window */
        premul(Hk[k], 1, -0.5 - x0 - 0.5 * ((x1 - x0) - *W), -0.5 - y0 - 0.5 * ((y1 - y0) - *H));
    return ER_OK;
}

/* Area of the convex polygon (x, y) clipped to [-0.5, W - 0.5] x [-0.5, H - 0.5]
 * (Sutherland-Hodgman). */
static double clipped_area(const double *x, const double *y, int n, int W, int H)
{
    double ax[4 * NB + 8], ay[4 * NB + 8], bx[4 * NB + 8], by[4 * NB + 8];
    double lim[4] = {-0.5, W - 0.5, -0.5, H - 0.5};
    int e, i, m = n;
    memcpy(ax, x, sizeof *x * (size_t)n);
    memcpy(ay, y, sizeof *y * (size_t)n);
    for (e = 0; e < 4 && m > 0; e++) {
        int k = 0;
        for (i = 0; i < m; i++) {
            int j = (i + 1) % m;
            double pi = e < 2 ? ax[i] : ay[i], pj = e < 2 ? ax[j] : ay[j];
            double si = e % 2 ? lim[e] - pi : pi - lim[e], sj = e % 2 ? lim[e] - pj : pj - lim[e];
            if (si >= 0 && k < 4 * NB + 8) {
                bx[k] = ax[i];
                by[k++] = ay[i];
            }
            if ((si >= 0) != (sj >= 0) && k < 4 * NB + 8) {
                double f = si / (si - sj);
                bx[k] = ax[i] + f * (ax[j] - ax[i]);
                by[k++] = ay[i] + f * (ay[j] - ay[i]);
            }
        }
        m = k;
        memcpy(ax, bx, sizeof *ax * (size_t)m);
        memcpy(ay, by, sizeof *ay * (size_t)m);
    }
    return m >= 3 ? poly_area(ax, ay, m) : 0;
}

/* Stage 4: what the canvas shows. */
static void frame_figures(er_frame_result *r, double *const *Hk, const er_rect_input *in)
{
    frame_geom g;
    int i, k;
    r->inliers_outside = 0;
    r->valid_fraction[0] = r->valid_fraction[1] = 0;
    if (!geometry(&g, Hk, in))
        return;
    for (k = 0; k < 2; k++)
        r->valid_fraction[k] = clipped_area(g.px[k], g.py[k], 4 * NB, r->W, r->H) /
                               ((double)r->W * r->H);
    for (i = 0; i < in->n; i++) {
        int out = 0;
        for (k = 0; k < 2; k++) {
            double u, v, x = k ? in->m[i].x1 : in->m[i].x0, y = k ? in->m[i].y1 : in->m[i].y0;
            out |= !er_homog_apply(&u, &v, Hk[k], x, y) || u < -0.5 || u > r->W - 0.5 ||
                   v < -0.5 || v > r->H - 0.5;
        }
        r->inliers_outside += out;
    }
}

int er_rect_frame(double *H0, double *H1, er_frame_result *res, const er_rect_input *in,
                  const er_frame_options *opt, er_error *err)
{
    double *Hk[2] = {H0, H1};
    memset(res, 0, sizeof *res);
    if (frame_scale(Hk, in, err) != ER_OK)
        return ER_ERR;
    if (frame_place(&res->shift, Hk, in, opt, err) != ER_OK)
        return ER_ERR;
    if (frame_window(Hk, &res->W, &res->H, &res->scale, in, opt, err) != ER_OK)
        return ER_ERR;
    frame_figures(res, Hk, in);
    return ER_OK;
}

int er_rect_errors_compute(er_rect_errors *e, const double *H0, const double *H1,
                           const er_match *m, int n, er_error *err)
{
    int i;
    double s = 0, s2 = 0;
    memset(e, 0, sizeof *e);
    for (i = 0; i < n; i++) {
        double u0, v0, u1, v1, d;
        if (!er_homog_apply(&u0, &v0, H0, m[i].x0, m[i].y0) ||
            !er_homog_apply(&u1, &v1, H1, m[i].x1, m[i].y1))
            continue;
        d = fabs(v0 - v1);
        s += d;
        s2 += d * d;
        e->err_max = fmax(e->err_max, d);
    }
    if (n > 0) {
        e->err_mean = s / n;
        e->err_rms = sqrt(s2 / n);
    }
    return er_disparity_range(&e->disp, H0, H1, m, n, err);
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

const char *er_frame_name(er_frame f)
{
    return f == ER_FRAME_VALID ? "valid" : f == ER_FRAME_INPUT ? "input" : "full";
}

int er_frame_parse(const char *name)
{
    return strcmp(name, "valid") == 0 ? (int)ER_FRAME_VALID
         : strcmp(name, "input") == 0 ? (int)ER_FRAME_INPUT
         : strcmp(name, "full") == 0 ? (int)ER_FRAME_FULL : -1;
}

int er_rect_check_F(const double *F, er_error *err)
{
    double U[9], sv[3], V[9];
    if (!(er_mat3_norm(F) > 0))
        return er_fail(err, ER_ERR, "not a fundamental matrix (zero)");
    er_svd3(U, sv, V, F);
    if (fabs(sv[2]) > 1e-6 * sv[0] || !(sv[1] > 1e-9 * sv[0]))
        return er_fail(err, ER_ERR, "not a fundamental matrix (rank %d, singular values "
                       "%.3g %.3g %.3g)", fabs(sv[2]) > 1e-6 * sv[0] ? 3 : 1, sv[0], sv[1],
                       fabs(sv[2]));
    return ER_OK;
}
