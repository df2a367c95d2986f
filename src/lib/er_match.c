/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_match.c - see er_match.h */
#include "er_match.h"

#include <math.h>

int er_homog_apply(double *u, double *v, const double *H, double x, double y)
{
    double z = H[6] * x + H[7] * y + H[8];
    if (z == 0)
        return 0;
    *u = (H[0] * x + H[1] * y + H[2]) / z;
    *v = (H[3] * x + H[4] * y + H[5]) / z;
    return 1;
}

int er_matches_check(const er_match *m, int n, int w0, int h0, int w1, int h1)
{
    int i;
    for (i = 0; i < n; i++) {
        const er_match *a = &m[i];
        if (!isfinite(a->x0) || !isfinite(a->y0) || !isfinite(a->x1) ||
            !isfinite(a->y1) || a->x0 < -0.5 || a->x0 > w0 - 0.5 ||
            a->y0 < -0.5 || a->y0 > h0 - 0.5 || a->x1 < -0.5 ||
            a->x1 > w1 - 0.5 || a->y1 < -0.5 || a->y1 > h1 - 0.5)
            return i;
    }
    return -1;
}

void er_match_gather(er_match *dst, const er_match *m, const int *idx, int k)
{
    int i;
    for (i = 0; i < k; i++)
        dst[i] = m[idx[i]];
}
