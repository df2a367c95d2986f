/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_lens.c - see er_lens.h (Fitzgibbon 2001, eq. 3). */
#include "er_lens.h"

#include <math.h>

void er_lens_init(er_lens *L, int w, int h, double lambda)
{
    L->lambda = lambda;
    L->cx = 0.5 * (w - 1);
    L->cy = 0.5 * (h - 1);
    L->r0 = 0.5 * hypot(w, h);
}

void er_lens_undistort(double *u, double *v, const er_lens *L, double x, double y)
{
    double dx = (x - L->cx) / L->r0, dy = (y - L->cy) / L->r0;
    double f = 1 / (1 + L->lambda * (dx * dx + dy * dy));
    *u = L->cx + (x - L->cx) * f;
    *v = L->cy + (y - L->cy) * f;
}

int er_lens_distort(double *x, double *y, const er_lens *L, double u, double v)
{
    double du = (u - L->cx) / L->r0, dv = (v - L->cy) / L->r0, s = hypot(du, dv), disc, r;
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
