/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_fundamental - 7- and 8-point solvers on exact synthetic data (seed 000
 * §4.2), linear algebra helpers, epipoles. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "er_fund_refine.h"
#include "er_fundamental.h"
#include "er_linalg.h"
#include "synth.h"

static void test_svd(er_rng *rng)
{
    double A[12 * 5], B[12 * 5], s[5], V[25], U[60];
    int i, j, k;
    for (i = 0; i < 60; i++)
        A[i] = B[i] = er_rng_normal(rng);
    check(er_svd(A, 12, 5, s, V, U) == 0, "svd");
    for (i = 0; i < 4; i++)
        check(s[i] >= s[i + 1], "sorted");
    /* B = U S V^T */
    for (i = 0; i < 12; i++)
        for (j = 0; j < 5; j++) {
            double v = 0;
            for (k = 0; k < 5; k++)
                v += U[5 * i + k] * s[k] * V[5 * j + k];
            check(fabs(v - B[5 * i + j]) < 1e-12, "reconstruction %g", v - B[5 * i + j]);
        }
}

static void test_cubic(void)
{
    double r[3];
    int n = er_cubic_roots(r, 2, -12, 22, -12); /* 2 (x-1)(x-2)(x-3) */
    check(n == 3 && fabs(r[0] - 1) < 1e-12 && fabs(r[1] - 2) < 1e-12 &&
          fabs(r[2] - 3) < 1e-12, "three roots %d", n);
    n = er_cubic_roots(r, 1, 0, 1, -2); /* (x-1)(x^2+x+2) */
    check(n == 1 && fabs(r[0] - 1) < 1e-12, "one root");
    n = er_cubic_roots(r, 0, 1, -3, 2);
    check(n == 2 && fabs(r[0] - 1) < 1e-12 && fabs(r[1] - 2) < 1e-12, "quadratic");
}

/* er_fund_sampson: r^2 is the Sampson error, 1/r^2 = 1/d0^2 + 1/d1^2 with
 * the two point-line distances, and its gradient in F is the derivative. */
static void test_sampson(er_rng *rng)
{
    int t, k;
    for (t = 0; t < 20; t++) {
        double F[9], g[9], r, d0, d1;
        er_match m;
        m.x0 = 640 * er_rng_uniform(rng);
        m.y0 = 480 * er_rng_uniform(rng);
        m.x1 = 640 * er_rng_uniform(rng);
        m.y1 = 480 * er_rng_uniform(rng);
        for (k = 0; k < 9; k++)
            F[k] = er_rng_normal(rng) * (k == 8 ? 100.0 : k % 3 == 2 || k > 5 ? 0.1 : 1e-3);
        check(er_fund_sampson(&r, g, F, &m), "Sampson residual defined");
        check(fabs(r * r - er_fund_sampson2(F, &m)) <= 1e-12 * r * r, "r^2 = Sampson error");
        er_fund_distances(&d0, &d1, F, &m);
        check(fabs(1 / (r * r) - (1 / (d0 * d0) + 1 / (d1 * d1))) <= 1e-9 / (r * r),
              "1/r^2 = 1/d0^2 + 1/d1^2");
        for (k = 0; k < 9; k++) {
            double Fp[9], Fm[9], rp, rm, h = 1e-6 * fmax(fabs(F[k]), 1e-6), fd;
            memcpy(Fp, F, sizeof Fp);
            memcpy(Fm, F, sizeof Fm);
            Fp[k] += h;
            Fm[k] -= h;
            er_fund_sampson(&rp, NULL, Fp, &m);
            er_fund_sampson(&rm, NULL, Fm, &m);
            fd = (rp - rm) / (2 * h);
            check(fabs(fd - g[k]) <= 1e-5 * (fabs(g[k]) + fabs(fd)) + 1e-9 * fabs(r / h),
                  "dr/dF[%d]: %g vs finite difference %g", k, g[k], fd);
        }
    }
    {
        double Z[9] = {0}, g[9], r;
        er_match m = {1, 2, 3, 4};
        check(!er_fund_sampson(&r, g, Z, &m) && r == 0 && g[4] == 0, "undefined residual");
    }
}

int main(void)
{
    er_rng rng;
    int trial;
    er_rng_seed(&rng, 7);
    test_svd(&rng);
    test_cubic();
    for (trial = 0; trial < 20; trial++) {
        synth_rig g;
        double ang[3], t[3], F[9], F7[27], e0[3], e1[3], v[3];
        er_match m[60];
        int k, i, nsol, found = 0;
        for (k = 0; k < 3; k++) {
            ang[k] = 0.3 * (er_rng_uniform(&rng) - 0.5);
            t[k] = er_rng_uniform(&rng) - 0.5;
        }
        t[0] += 1.0;
        synth_make_rig(&g, 700 + 200 * er_rng_uniform(&rng), 800, 640, 480, ang, t);
        synth_matches(m, 60, &g, 640, 480, &rng);
        /* exact matches satisfy the true F */
        for (i = 0; i < 60; i++) {
            double d0, d1;
            er_fund_distances(&d0, &d1, g.F, &m[i]);
            check(d0 < 1e-8 && d1 < 1e-8, "synthetic data consistent %g", d1);
        }
        check(er_fund_8point(F, m, 60, 1, NULL) == ER_OK, "8-point");
        check(synth_mat_diff(F, g.F) < 1e-9, "8-point recovers F: %g", synth_mat_diff(F, g.F));
        check(er_fund_8point(F, m, 8, 1, NULL) == ER_OK &&
              synth_mat_diff(F, g.F) < 1e-9, "8-point on 8 matches: %g",
              synth_mat_diff(F, g.F));
        check(fabs(er_mat3_det(F)) < 1e-12, "rank 2");
        nsol = er_fund_7point(F7, m + trial);
        check(nsol == 1 || nsol == 3, "7-point: %d solutions", nsol);
        for (k = 0; k < nsol; k++) {
            const double *Fk = F7 + 9 * k;
            check(fabs(er_mat3_det(Fk)) < 1e-12, "det F = 0: %g", er_mat3_det(Fk));
            for (i = 0; i < 7; i++) {
                const er_match *a = &m[trial + i];
                double x0[3] = {a->x0, a->y0, 1}, l[3];
                er_mat3_apply(l, Fk, x0);
                /* algebraic residual relative to the scale of the terms */
                check(fabs(a->x1 * l[0] + a->y1 * l[1] + l[2]) <
                          1e-9 * (fabs(a->x1 * l[0]) + fabs(a->y1 * l[1]) + fabs(l[2])),
                      "constraint %d of solution %d: %g", i, k, fabs(a->x1 * l[0] + a->y1 * l[1] + l[2]) / (fabs(a->x1 * l[0]) + fabs(a->y1 * l[1]) + fabs(l[2])));
            }
            if (synth_mat_diff(Fk, g.F) < 1e-7)
                found = 1;
        }
        check(found, "the true F is among the 7-point solutions");
        /* epipoles: F e0 = 0, F^T e1 = 0, and e0 is the image of C1 */
        check(er_fund_epipoles(e0, e1, g.F), "epipoles");
        er_mat3_apply(v, g.F, e0);
        check(fabs(v[0]) + fabs(v[1]) + fabs(v[2]) < 1e-12, "F e0 = 0");
        {
            double Ft[9];
            er_mat3_transpose(Ft, g.F);
            er_mat3_apply(v, Ft, e1);
            check(fabs(v[0]) + fabs(v[1]) + fabs(v[2]) < 1e-12, "F^T e1 = 0");
        }
    }
    /* without normalization, on exact data, still recovers F (worse with noise:
     * see the figure of seed 000 §4.2.2) */
    {
        synth_rig g;
        double ang[3] = {0.05, -0.1, 0.02}, t[3] = {1, 0.1, 0.05}, F[9];
        er_match m[40];
        synth_make_rig(&g, 800, 800, 640, 480, ang, t);
        synth_matches(m, 40, &g, 640, 480, &rng);
        check(er_fund_8point(F, m, 40, 0, NULL) == ER_OK &&
              synth_mat_diff(F, g.F) < 1e-6, "unnormalized: %g", synth_mat_diff(F, g.F));
        check(er_fund_8point(F, m, 7, 1, NULL) != ER_OK, "8-point needs 8");
        for (int i = 0; i < 40; i++) { m[i].x1 = m[i].x0; m[i].y1 = 2 * m[i].x0; m[i].y0 = 3 * m[i].x0; }
        check(er_fund_8point(F, m, 40, 1, NULL) != ER_OK, "collinear points rejected");
    }
    /* Sampson refinement (Ceres): lowers the cost, keeps rank 2 */
    {
        synth_rig g;
        double ang[3] = {0.1, 0.3, -0.05}, t[3] = {1, 0.2, 0.1}, F[9], c8 = 0, cr = 0;
        er_match m[200];
        er_error err;
        int i;
        synth_make_rig(&g, 700, 720, 640, 480, ang, t);
        synth_matches(m, 200, &g, 640, 480, &rng);
        for (i = 0; i < 200; i++) {
            m[i].x0 += 1.0 * er_rng_normal(&rng);
            m[i].y1 += 1.0 * er_rng_normal(&rng);
        }
        check(er_fund_8point(F, m, 200, 1, NULL) == ER_OK, "8-point on noisy data");
        for (i = 0; i < 200; i++)
            c8 += er_fund_sampson2(F, &m[i]);
        check(er_fund_refine_sampson(F, m, 200, &err) == ER_OK, "refine: %s", err.msg);
        for (i = 0; i < 200; i++)
            cr += er_fund_sampson2(F, &m[i]);
        check(cr < c8, "Sampson cost %g -> %g", c8, cr);
        check(fabs(er_mat3_det(F)) < 1e-12 && fabs(er_mat3_norm(F) - 1) < 1e-12, "rank 2, unit norm");
        printf("Sampson refinement: cost %.6g -> %.6g\n", c8, cr);
    }
    test_sampson(&rng);
    return check_report("test_fundamental");
}
