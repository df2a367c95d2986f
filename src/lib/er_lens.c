/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_lens.c - see er_lens.h (Fitzgibbon 2001, eq. 3). */
#include "er_lens.h"

#include <math.h>
#include <string.h>

#include "er_linalg.h"

void er_lens_init(er_lens *L, int w, int h, double lambda)
{
    memset(L, 0, sizeof *L);
    L->kind = ER_LENS_DIVISION;
    L->lambda = lambda;
    L->cx = 0.5 * (w - 1);
    L->cy = 0.5 * (h - 1);
    L->r0 = 0.5 * hypot(w, h);
}

void er_lens_scale(er_lens *L, double sx, double sy, double tx, double ty)
{
    if (L->kind == ER_LENS_DIVISION) {
        L->cx = sx * L->cx + tx;
        L->cy = sy * L->cy + ty;
        L->r0 *= sqrt(sx * sy);
    } else {
        L->fx *= sx;
        L->fy *= sy;
        L->ocx = sx * L->ocx + tx;
        L->ocy = sy * L->ocy + ty;
    }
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

int er_lens_to_opencv(er_lens *out, double *err_px, const er_lens *D, int w, int h,
                      er_error *err)
{
    double N[9] = {0}, b[3] = {0}, K[9] = {0}, c[5] = {0}, rmax, worst = 0;
    int i, j, k;
    const int n = 256;
    if (D->kind != ER_LENS_DIVISION)
        return er_fail(err, ER_ERR, "er_lens_to_opencv: a division lens is needed");
    /* the farthest recorded radius: a corner of the image, in units of r0 */
    rmax = 0;
    for (k = 0; k < 4; k++) {
        double x = k & 1 ? w - 0.5 : -0.5, y = k & 2 ? h - 0.5 : -0.5;
        rmax = fmax(rmax, hypot(x - D->cx, y - D->cy) / D->r0);
    }
    for (i = 1; i <= n; i++) {
        double r = rmax * i / n, s = r / (1 + D->lambda * r * r), g[3], t;
        g[0] = s * s * s;
        g[1] = g[0] * s * s;
        g[2] = g[1] * s * s;
        t = r - s; /* = s (k1 s^2 + k2 s^4 + k3 s^6) */
        for (j = 0; j < 3; j++) {
            b[j] += g[j] * t;
            for (k = 0; k < 3; k++)
                N[3 * j + k] += g[j] * g[k];
        }
    }
    if (!er_solve(N, b, 3))
        return er_fail(err, ER_ERR, "er_lens_to_opencv: the fit is singular");
    c[0] = b[0];
    c[1] = b[1];
    c[4] = b[2];
    for (i = 1; i <= n; i++) {
        double r = rmax * i / n, s = r / (1 + D->lambda * r * r), s2 = s * s;
        double rf = s * (1 + c[0] * s2 + c[1] * s2 * s2 + c[4] * s2 * s2 * s2);
        worst = fmax(worst, fabs(rf - r) * D->r0);
    }
    K[0] = K[4] = D->r0;
    K[2] = D->cx;
    K[5] = D->cy;
    K[8] = 1;
    *err_px = worst;
    return er_lens_opencv(out, K, c, 5, err);
}

int er_lens_is_pinhole(const er_lens *L)
{
    return L->kind == ER_LENS_DIVISION && L->lambda == 0;
}
