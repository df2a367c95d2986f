/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_linalg - the numerical kernels on hard inputs: the one-sided Jacobi
 * SVD on tall, rank-deficient and badly scaled matrices (and the 8-point
 * systems of real matches, where a fixed eps tolerance cycled forever), the
 * cubic with a vanishing leading coefficient, and the 7-point solver, whose
 * solution F ~ F1 - F2 sits at a = infinity. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "er_fundamental.h"
#include "er_linalg.h"
#include "er_rng.h"
#include "synth.h"

/* A random m x n matrix U0 diag(s0) V0^T with orthonormal U0 (m x n), V0. */
static void make_matrix(double *A, int m, int n, const double *s0, er_rng *r, double *V0)
{
    double *G = malloc(sizeof *G * (size_t)m * n), *U0 = malloc(sizeof *U0 * (size_t)m * n);
    double *s = malloc(sizeof *s * n), *W = malloc(sizeof *W * (size_t)n * n);
    int i, j, k;
    for (i = 0; i < m * n; i++) /* orthonormal U0: left vectors of a Gaussian matrix */
        G[i] = er_rng_normal(r);
    er_svd(G, m, n, s, W, U0);
    for (i = 0; i < n * n; i++)
        G[i] = er_rng_normal(r);
    er_svd(G, n, n, s, W, V0);
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double a = 0;
            for (k = 0; k < n; k++)
                a += U0[n * i + k] * s0[k] * V0[n * j + k];
            A[n * i + j] = a;
        }
    free(G);
    free(U0);
    free(s);
    free(W);
}

/* max |A - U S V^T| / s_max, and max |V^T V - I|. */
static void residuals(const double *A, int m, int n, const double *U, const double *s,
                      const double *V, double *rec, double *orth)
{
    int i, j, k;
    *rec = *orth = 0;
    for (i = 0; i < m; i++)
        for (j = 0; j < n; j++) {
            double a = 0;
            for (k = 0; k < n; k++)
                a += U[n * i + k] * s[k] * V[n * j + k];
            *rec = fmax(*rec, fabs(a - A[n * i + j]) / s[0]);
        }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double a = 0;
            for (k = 0; k < n; k++)
                a += V[n * k + i] * V[n * k + j];
            *orth = fmax(*orth, fabs(a - (i == j)));
        }
}

static void svd_case(const char *name, int m, int n, const double *s0, er_rng *r)
{
    double *A = malloc(sizeof *A * (size_t)m * n), *B = malloc(sizeof *B * (size_t)m * n);
    double *U = malloc(sizeof *U * (size_t)m * n), *V = malloc(sizeof *V * (size_t)n * n);
    double *V0 = malloc(sizeof *V0 * (size_t)n * n), *s = malloc(sizeof *s * n), rec, orth;
    int j, ok;
    make_matrix(A, m, n, s0, r, V0);
    memcpy(B, A, sizeof *A * (size_t)m * n);
    ok = er_svd(B, m, n, s, V, U) == 0;
    check(ok, "%s: SVD did not converge", name);
    if (ok) {
        residuals(A, m, n, U, s, V, &rec, &orth);
        check(rec < 1e-12, "%s: reconstruction %g", name, rec);
        check(orth < 1e-12, "%s: V not orthogonal %g", name, orth);
        for (j = 0; j < n; j++)
            check(fabs(s[j] - s0[j]) <= 1e-12 * s0[0], "%s: s[%d] = %.17g, want %.17g", name,
                  j, s[j], s0[j]);
    }
    free(A);
    free(B);
    free(U);
    free(V);
    free(V0);
    free(s);
}

static void test_svd(void)
{
    er_rng r;
    double s9[9] = {9, 8, 7, 6, 5, 4, 3, 2, 1}, rank8[9] = {5, 4, 4, 3, 2, 1, 1, 0.5, 0};
    double scaled[9] = {1e8, 1e6, 1e4, 1e2, 1, 1e-2, 1e-4, 1e-6, 1e-8};
    double eq[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
    er_rng_seed(&r, 7);
    svd_case("square 9x9", 9, 9, s9, &r);
    svd_case("tall 5000x9", 5000, 9, s9, &r);
    svd_case("rank 8, 3000x9", 3000, 9, rank8, &r);
    svd_case("scaled 1e8..1e-8, 400x9", 400, 9, scaled, &r);
    svd_case("equal singular values, 1000x9", 1000, 9, eq, &r);
}

/* The 8-point systems of real data: 100 random subsets of SIFT-like
 * matches of a synthetic rig, with 3000 rows: every SVD converges. */
static void test_svd_many_tall(void)
{
    er_rng r;
    int t, bad = 0;
    er_rng_seed(&r, 11);
    for (t = 0; t < 100; t++) {
        int m = 500 + (int)er_rng_below(&r, 2500), i, j;
        double *A = malloc(sizeof *A * (size_t)m * 9), s[9], V[81];
        for (i = 0; i < m; i++) {
            double x0 = er_rng_uniform(&r) * 2 - 1, y0 = er_rng_uniform(&r) * 2 - 1;
            double x1 = x0 + 0.01 * er_rng_normal(&r), y1 = y0 + 0.001 * er_rng_normal(&r);
            double row[9] = {x1 * x0, x1 * y0, x1, y1 * x0, y1 * y0, y1, x0, y0, 1};
            for (j = 0; j < 9; j++)
                A[9 * i + j] = row[j];
        }
        bad += er_svd(A, m, 9, s, V, NULL) != 0;
        free(A);
    }
    check(bad == 0, "%d of 100 tall 8-point systems did not converge", bad);
}

static void test_cubic(void)
{
    double r[3];
    int n;
    /* (x - 1)(x - 2)(x - 3) */
    n = er_cubic_roots(r, 1, -6, 11, -6);
    check(n == 3 && fabs(r[0] - 1) < 1e-12 && fabs(r[1] - 2) < 1e-12 && fabs(r[2] - 3) < 1e-12,
          "n=%d %g %g %g", n, r[0], r[1], r[2]);
    /* a triple root */
    n = er_cubic_roots(r, 1, -3, 3, -1);
    check(n >= 1 && fabs(r[0] - 1) < 1e-4, "triple root: n=%d %g", n, r[0]);
    /* leading coefficient exactly 0: the quadratic's roots */
    n = er_cubic_roots(r, 0, 1, -3, 2);
    check(n == 2 && fabs(r[0] - 1) < 1e-12 && fabs(r[1] - 2) < 1e-12, "n=%d", n);
    /* huge dynamic range, 1e-9 x^3 - x + 1: roots near 1, ~ +-31622 */
    n = er_cubic_roots(r, 1e-9, 0, -1, 1);
    check(n == 3, "1e-9 x^3 - x + 1: %d roots", n);
}

/* 7 exact matches of random rigs: the true F is among the 7-point solutions;
 * and the solution at a = infinity (F ~ F1 - F2, det(F1 - F2) = c3 = 0) is
 * found through the reversed cubic. */
static void test_7point(void)
{
    er_rng r;
    int t, miss = 0;
    er_rng_seed(&r, 3);
    for (t = 0; t < 2000; t++) {
        synth_rig g;
        er_match m[7];
        double F[27], best = 1;
        double ang[3], tr[3];
        int k, n;
        for (k = 0; k < 3; k++) {
            ang[k] = 0.3 * (er_rng_uniform(&r) - 0.5);
            tr[k] = er_rng_uniform(&r) - 0.5;
        }
        tr[0] += 1.0;
        synth_make_rig(&g, 700 + 200 * er_rng_uniform(&r), 800, 640, 480, ang, tr);
        synth_matches(m, 7, &g, 640, 480, &r);
        n = er_fund_7point(F, m);
        for (k = 0; k < n; k++) {
            double d = synth_mat_diff(F + 9 * k, g.F), F2[9];
            for (int i = 0; i < 9; i++)
                F2[i] = -F[9 * k + i];
            d = fmin(d, synth_mat_diff(F2, g.F));
            best = fmin(best, d);
        }
        miss += !(best < 1e-6);
    }
    check(miss == 0, "the true F missing from the 7-point solutions in %d of 2000 samples",
          miss);
}

static double parabola(double x, void *ctx)
{
    const double c = *(const double *)ctx;
    return (x - c) * (x - c);
}

static double periodic(double x, void *ctx)
{
    (void)ctx;
    return -cos(2 * (x - 0.4)); /* period pi: its minimum at 0.4 (mod pi) */
}

/* er_minimize_1d: the grid, then golden section; a periodic function on an
 * open grid; x0 kept when it is the best; NaN never wins. */
static void test_minimize_1d(void)
{
    double c = 0.3, fx;
    const er_minimize_search s = {-1, -1, 1, 20, 0, 60};
    const er_minimize_search sp = {0, 0, 3.141592653589793, 36, 1, 60};
    const er_minimize_search s0 = {0.3, -1, 1, 3, 0, 0};
    double x = er_minimize_1d(parabola, &c, &s, &fx);
    check(fabs(x - 0.3) < 1e-7 && fx < 1e-13, "parabola: x %.9g f %.3g", x, fx);
    x = er_minimize_1d(periodic, NULL, &sp, &fx);
    check(fabs(x - 0.4) < 1e-7, "periodic: x %.9g", x);
    x = er_minimize_1d(parabola, &c, &s0, &fx);
    check(x == 0.3, "x0 the best of a coarse grid is kept: %.9g", x);
    c = NAN;
    x = er_minimize_1d(parabola, &c, &s, &fx);
    check(!isfinite(fx), "all NaN: no finite value found (%g)", fx);
}

int main(void)
{
    test_minimize_1d();
    test_svd();
    test_svd_many_tall();
    test_cubic();
    test_7point();
    return check_report("test_linalg");
}
