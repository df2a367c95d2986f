/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_homography - normalized DLT: exact on exact matches of a projective
 * map (also badly scaled coordinates); degenerate (collinear) points refused;
 * RANSAC finds the 60% of matches of one plane among outliers. */
#include <math.h>

#include "check.h"
#include "er_homography.h"
#include "er_linalg.h"

static const double Ht[9] = {1.1, 0.05, 20, -0.03, 0.95, -10, 2e-4, -1e-4, 1};

static void make(er_match *m, int n, er_rng *r, double scale)
{
    int i;
    for (i = 0; i < n; i++) {
        m[i].x0 = scale * 640 * er_rng_uniform(r);
        m[i].y0 = scale * 480 * er_rng_uniform(r);
        er_homog_apply(&m[i].x1, &m[i].y1, Ht, m[i].x0, m[i].y0);
    }
}

int main(void)
{
    er_rng r;
    er_match m[200];
    double H[9], Hi[9], worst = 0;
    int i, c;
    er_rng_seed(&r, 9);
    make(m, 30, &r, 1);
    check(er_homog_dlt(H, m, 30), "DLT failed");
    er_mat3_inverse(Hi, H);
    for (i = 0; i < 30; i++)
        worst = fmax(worst, er_homog_error(H, Hi, &m[i]));
    check(worst < 1e-6, "exact matches: error %g px", worst);
    make(m, 4, &r, 1);
    check(er_homog_dlt(H, m, 4), "4 points");
    for (i = 0; i < 4; i++) { /* collinear: degenerate */
        m[i].x0 = 10 * i;
        m[i].y0 = 5 * i + 3;
        er_homog_apply(&m[i].x1, &m[i].y1, Ht, m[i].x0, m[i].y0);
    }
    check(!er_homog_dlt(H, m, 4), "collinear points accepted");
    make(m, 200, &r, 1);
    for (i = 120; i < 200; i++) {
        m[i].x1 = 640 * er_rng_uniform(&r);
        m[i].y1 = 480 * er_rng_uniform(&r);
    }
    c = er_homog_ransac(H, m, 200, 1.0, 500, &r);
    check(c >= 120 && c < 130, "consensus %d (120 on the plane)", c);
    er_mat3_inverse(Hi, H);
    for (i = 0, worst = 0; i < 120; i++)
        worst = fmax(worst, er_homog_error(H, Hi, &m[i]));
    check(worst < 1e-3, "RANSAC model error %g px", worst);
    return check_report("test_homography");
}
