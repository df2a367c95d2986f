/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_lens.c - see er_lens.h (Fitzgibbon 2001, eq. 3). */
#include "er_lens.h"

#include <math.h>
#include <string.h>

void er_lens_init(er_lens *L, int w, int h, double lambda)
{
    memset(L, 0, sizeof *L);
    L->kind = ER_LENS_DIVISION;
    L->lambda = lambda;
    L->cx = 0.5 * (w - 1);
    L->cy = 0.5 * (h - 1);
    L->r0 = 0.5 * hypot(w, h);
}

/* OpenCV's model on normalised coordinates: (x', y') -> (x'', y''). */
static void cv_forward(double *xd, double *yd, const er_lens *L, double x, double y)
{
    const double *k = L->k;
    double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    double rad = (1 + k[0] * r2 + k[1] * r4 + k[4] * r6) / (1 + k[5] * r2 + k[6] * r4 + k[7] * r6);
    *xd = x * rad + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x) + k[8] * r2 + k[9] * r4;
    *yd = y * rad + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y + k[10] * r2 + k[11] * r4;
}

int er_lens_opencv(er_lens *L, const double *K, const double *coeffs, int n, er_error *err)
{
    int i;
    memset(L, 0, sizeof *L);
    if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
        return er_fail(err, ER_ERR, "%d distortion coefficients: OpenCV's models have 4, 5, "
                       "8, 12 or 14", n);
    for (i = 0; i < 9; i++)
        if (!isfinite(K[i]))
            return er_fail(err, ER_ERR, "the camera matrix is not finite");
    for (i = 0; i < n; i++)
        if (!isfinite(coeffs[i]))
            return er_fail(err, ER_ERR, "distortion coefficient %d is not finite", i + 1);
    if (!(K[0] > 0 && K[4] > 0) || K[1] != 0 || K[3] != 0 || K[6] != 0 || K[7] != 0 ||
        K[8] != 1)
        return er_fail(err, ER_ERR, "the camera matrix is not of the form [fx 0 cx; 0 fy cy; "
                       "0 0 1] with fx, fy > 0");
    if (n == 14 && (coeffs[12] != 0 || coeffs[13] != 0))
        return er_fail(err, ER_ERR, "a tilted sensor (tx, ty = %g, %g) is not supported",
                       coeffs[12], coeffs[13]);
    L->kind = ER_LENS_OPENCV;
    L->fx = K[0];
    L->fy = K[4];
    L->ocx = K[2];
    L->ocy = K[5];
    L->nk = n;
    for (i = 0; i < n; i++)
        L->k[i] = coeffs[i];
    L->r0 = 1; /* unused */
    return ER_OK;
}

void er_lens_undistort(double *u, double *v, const er_lens *L, double x, double y)
{
    if (L->kind == ER_LENS_OPENCV) {
        /* fixed point x' = (x'' - tangential(x')) / radial(x'), OpenCV's */
        double xd = (x - L->ocx) / L->fx, yd = (y - L->ocy) / L->fy, xu = xd, yu = yd;
        int it;
        for (it = 0; it < 200; it++) {
            double fx, fy, ex, ey;
            cv_forward(&fx, &fy, L, xu, yu);
            ex = fx - xd;
            ey = fy - yd;
            xu -= ex;
            yu -= ey;
            if (fabs(ex) + fabs(ey) < 1e-12)
                break;
        }
        *u = L->ocx + L->fx * xu;
        *v = L->ocy + L->fy * yu;
        return;
    }
    {
    double dx = (x - L->cx) / L->r0, dy = (y - L->cy) / L->r0;
    double f = 1 / (1 + L->lambda * (dx * dx + dy * dy));
    *u = L->cx + (x - L->cx) * f;
    *v = L->cy + (y - L->cy) * f;
    }
}

int er_lens_distort(double *x, double *y, const er_lens *L, double u, double v)
{
    double du, dv, s, disc, r;
    if (L->kind == ER_LENS_OPENCV) {
        double xd, yd;
        cv_forward(&xd, &yd, L, (u - L->ocx) / L->fx, (v - L->ocy) / L->fy);
        *x = L->ocx + L->fx * xd;
        *y = L->ocy + L->fy * yd;
        return isfinite(*x) && isfinite(*y);
    }
    du = (u - L->cx) / L->r0;
    dv = (v - L->cy) / L->r0;
    s = hypot(du, dv);
    if (L->lambda == 0 || s == 0) {
        *x = u;
        *y = v;
        return 1;
    }
    disc = 1 - 4 * L->lambda * s * s;
    if (disc < 0)
        return 0;
    r = 2 * s / (1 + sqrt(disc)); /* the root of lambda s r^2 - r + s = 0 near s */
    *x = L->cx + (u - L->cx) * r / s;
    *y = L->cy + (v - L->cy) * r / s;
    return 1;
}

double er_lens_max_displacement(const er_lens *L, int w, int h)
{
    const double cx[4] = {-0.5, w - 0.5, -0.5, w - 0.5}, cy[4] = {-0.5, -0.5, h - 0.5, h - 0.5};
    double best = 0, u, v;
    int k;
    for (k = 0; k < 4; k++) {
        er_lens_undistort(&u, &v, L, cx[k], cy[k]);
        best = fmax(best, hypot(u - cx[k], v - cy[k]));
    }
    return best;
}

void er_lens_undistort_matches(er_match *m, int n, const er_lens *L)
{
    int i;
    for (i = 0; i < n; i++) {
        er_lens_undistort(&m[i].x0, &m[i].y0, &L[0], m[i].x0, m[i].y0);
        er_lens_undistort(&m[i].x1, &m[i].y1, &L[1], m[i].x1, m[i].y1);
    }
}
