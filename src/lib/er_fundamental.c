/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_fundamental.c - see er_fundamental.h
 *
 * References: seed 000, §4.2 (eq. 22-23, Algorithm 1); R. Hartley, "In defense
 * of the eight-point algorithm", IEEE PAMI 19(6), 1997, doi:10.1109/34.601246.
 */
#include "er_fundamental.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_linalg.h"

int er_fund_normalization(double *T, const double *x, int stride, int n)
{
    double cx = 0, cy = 0, d = 0, s;
    int i;
    for (i = 0; i < n; i++) {
        cx += x[stride * i];
        cy += x[stride * i + 1];
    }
    cx /= n;
    cy /= n;
    for (i = 0; i < n; i++)
        d += hypot(x[stride * i] - cx, x[stride * i + 1] - cy);
    d /= n;
    if (!(d > 0))
        return 0;
    s = sqrt(2.0) / d; /* 1/alpha of Algorithm 1 */
    T[0] = s; T[1] = 0; T[2] = -s * cx;
    T[3] = 0; T[4] = s; T[5] = -s * cy;
    T[6] = 0; T[7] = 0; T[8] = 1;
    return 1;
}

/* One row of A (eq. 22) for x = (x, y, 1) in image 0 and x' = (x', y', 1) in
 * image 1: x'^T F x = sum F_ij x'_i x_j, with f = F in row-major order:
 * (x'x, x'y, x', y'x, y'y, y', x, y, 1).  (Eq. 22 of seed 000 misses the y'y
 * term; the test on exact synthetic data would fail without it.) */
static void epipolar_row(double *a, double x, double y, double xp, double yp)
{
    a[0] = xp * x; a[1] = xp * y; a[2] = xp;
    a[3] = yp * x; a[4] = yp * y; a[5] = yp;
    a[6] = x;      a[7] = y;      a[8] = 1;
}

int er_fund_rank2(double *F)
{
    double U[9], s[3], V[9], S[9] = {0}, T[9];
    if (er_svd3(U, s, V, F) != 0)
        return 0;
    S[0] = s[0];
    S[4] = s[1];
    er_mat3_mul(T, U, S);
    er_mat3_transpose(V, V);
    er_mat3_mul(F, T, V);
    er_mat3_normalize(F);
    return er_mat3_norm(F) > 0;
}

int er_fund_8point(double *F, const er_match *m, int n, int normalize,
                   er_error *err)
{
    double T0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, T1[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double *A, s[9], V[81], Fh[9], tmp[9];
    int i;
    if (n < 8)
        return er_fail(err, ER_ERR, "8-point algorithm: %d matches, at least 8 needed", n);
    if (normalize &&
        (!er_fund_normalization(T0, &m[0].x0, 4, n) ||
         !er_fund_normalization(T1, &m[0].x1, 4, n)))
        return er_fail(err, ER_ERR, "8-point algorithm: all points coincide");
    A = malloc((size_t)n * 9 * sizeof *A);
    if (!A)
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    for (i = 0; i < n; i++) {
        double x0 = T0[0] * m[i].x0 + T0[2], y0 = T0[4] * m[i].y0 + T0[5];
        double x1 = T1[0] * m[i].x1 + T1[2], y1 = T1[4] * m[i].y1 + T1[5];
        epipolar_row(A + 9 * i, x0, y0, x1, y1);
    }
    if (er_svd(A, n, 9, s, V, NULL) != 0) {
        free(A);
        return er_fail(err, ER_ERR, "8-point algorithm: SVD did not converge");
    }
    /* least-squares solution: right singular vector of the smallest value */
    for (i = 0; i < 9; i++)
        Fh[i] = V[9 * i + 8];
    free(A);
    if (s[7] <= 1e-12 * s[0])
        return er_fail(err, ER_ERR, "8-point algorithm: degenerate configuration "
                                    "(the matches do not determine F)");
    if (!er_fund_rank2(Fh)) /* Algorithm 1, step 2(b) */
        return er_fail(err, ER_ERR, "8-point algorithm: rank-2 enforcement failed");
    /* step 3: F = T1^T F^ T0 */
    er_mat3_transpose(tmp, T1);
    er_mat3_mul3(F, tmp, Fh, T0);
    er_mat3_normalize(F);
    return ER_OK;
}

/* A basis (f1, f2) of the null space of the 7 x 9 matrix A (destroyed), by
 * Gauss-Jordan elimination with full pivoting; 0 when the rank is below 7
 * (degenerate sample).  Cheaper than an SVD inside the ORSA loop, and exact
 * enough on normalized coordinates. */
static int null_space_7x9(double *f1, double *f2, double *A)
{
    int col[9], r, i, j;
    double amax = 0;
    for (j = 0; j < 9; j++)
        col[j] = j;
    for (i = 0; i < 63; i++)
        amax = fmax(amax, fabs(A[i]));
    for (r = 0; r < 7; r++) {
        int pi = r, pj = r;
        double big = 0;
        for (i = r; i < 7; i++)
            for (j = r; j < 9; j++)
                if (fabs(A[9 * i + col[j]]) > big) {
                    big = fabs(A[9 * i + col[j]]);
                    pi = i;
                    pj = j;
                }
        if (!(big > 1e-10 * amax))
            return 0;
        if (pi != r)
            for (j = 0; j < 9; j++) {
                double t = A[9 * r + j];
                A[9 * r + j] = A[9 * pi + j];
                A[9 * pi + j] = t;
            }
        {
            int t = col[r];
            col[r] = col[pj];
            col[pj] = t;
        }
        {
            double piv = A[9 * r + col[r]];
            for (j = 0; j < 9; j++)
                A[9 * r + j] /= piv;
            for (i = 0; i < 7; i++)
                if (i != r) {
                    double f = A[9 * i + col[r]];
                    if (f != 0)
                        for (j = 0; j < 9; j++)
                            A[9 * i + j] -= f * A[9 * r + j];
                }
        }
    }
    /* x_col[r] = -A[r][col[7]] x_col[7] - A[r][col[8]] x_col[8] */
    for (j = 0; j < 9; j++)
        f1[j] = f2[j] = 0;
    f1[col[7]] = 1;
    f2[col[8]] = 1;
    for (r = 0; r < 7; r++) {
        f1[col[r]] = -A[9 * r + col[7]];
        f2[col[r]] = -A[9 * r + col[8]];
    }
    return 1;
}

int er_fund_7point(double *F, const er_match *m)
{
    double A[63], F1[9], F2[9], G[9], H[9], roots[3];
    double T0[9], T1[9], T1t[9];
    double c0, c1, c2, c3, dp, dm;
    int i, k, nr, inv, nsol = 0;
    /* Hartley's normalization of the sample, for conditioning */
    if (!er_fund_normalization(T0, &m[0].x0, 4, 7) ||
        !er_fund_normalization(T1, &m[0].x1, 4, 7))
        return 0;
    er_mat3_transpose(T1t, T1);
    for (i = 0; i < 7; i++)
        epipolar_row(A + 9 * i, T0[0] * m[i].x0 + T0[2], T0[4] * m[i].y0 + T0[5],
                     T1[0] * m[i].x1 + T1[2], T1[4] * m[i].y1 + T1[5]);
    if (!null_space_7x9(F1, F2, A))
        return 0;
    for (i = 0; i < 9; i++)
        G[i] = F1[i] - F2[i];
    /* det(F2 + a G) = c0 + c1 a + c2 a^2 + c3 a^3, a polynomial of degree 3
     * whose coefficients follow from its values at a = 0, 1, -1. */
    c0 = er_mat3_det(F2);
    c3 = er_mat3_det(G);
    dp = er_mat3_det(F1);
    for (i = 0; i < 9; i++)
        H[i] = F2[i] - G[i];
    dm = er_mat3_det(H);
    c2 = 0.5 * (dp + dm) - c0;
    c1 = 0.5 * (dp - dm) - c3;
    /* The roots in the better-conditioned variable: a, or t = 1/a when
     * |c3| < |c0| (det(t F2 + G) = c0 t^3 + c1 t^2 + c2 t + c3), so that the
     * solution F ~ G (a at infinity, c3 ~ 0) is never lost by a degree drop. */
    inv = fabs(c3) < fabs(c0);
    nr = inv ? er_cubic_roots(roots, c0, c1, c2, c3) : er_cubic_roots(roots, c3, c2, c1, c0);
    for (k = 0; k < nr; k++) {
        double *Fk = F + 9 * nsol;
        for (i = 0; i < 9; i++)
            Fk[i] = inv ? roots[k] * F2[i] + G[i] : F2[i] + roots[k] * G[i];
        if (er_mat3_norm(Fk) == 0)
            continue;
        er_mat3_mul(Fk, T1t, Fk); /* denormalize: F = T1^T Fn T0 */
        er_mat3_mul(Fk, Fk, T0);
        er_mat3_normalize(Fk);
        nsol++;
    }
    return nsol;
}

void er_fund_distances(double *d0, double *d1, const double *F, const er_match *m)
{
    double l1[3], l0[2], r = fabs(er_fund_lines(l1, l0, F, m)); /* |x1^T F x0| */
    double n1 = sqrt(l1[0] * l1[0] + l1[1] * l1[1]), n0 = sqrt(l0[0] * l0[0] + l0[1] * l0[1]);
    *d1 = n1 > 0 ? r / n1 : HUGE_VAL;
    *d0 = n0 > 0 ? r / n0 : HUGE_VAL;
}

int er_fund_sampson(double *r, double *dF, const double *F, const er_match *m)
{
    double l1[3], l0[2], N = er_fund_lines(l1, l0, F, m);
    double D2 = l1[0] * l1[0] + l1[1] * l1[1] + l0[0] * l0[0] + l0[1] * l0[1], D = sqrt(D2);
    double x0[3] = {m->x0, m->y0, 1}, x1[3] = {m->x1, m->y1, 1};
    int a, b, ok = D > 0 && isfinite(N / D);
    *r = ok ? N / D : 0;
    if (dF)
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) {
                /* dN/dF_ab = x1_a x0_b; dD2/dF_ab = 2 (l1_a x0_b [a < 2] + l0_b x1_a [b < 2]) */
                double dD2 = (a < 2 ? l1[a] * x0[b] : 0) + (b < 2 ? l0[b] * x1[a] : 0);
                dF[3 * a + b] = ok ? x1[a] * x0[b] / D - N * dD2 / (D * D2) : 0;
            }
    return ok;
}

double er_fund_sampson2(const double *F, const er_match *m)
{
    double r;
    return er_fund_sampson(&r, NULL, F, m) ? r * r : HUGE_VAL;
}

int er_fund_epipoles(double *e0, double *e1, const double *F)
{
    double U[9], s[3], V[9];
    int i;
    if (er_svd3(U, s, V, F) != 0)
        return 0;
    for (i = 0; i < 3; i++) {
        e0[i] = V[3 * i + 2]; /* F e0 = 0: right singular vector */
        e1[i] = U[3 * i + 2]; /* F^T e1 = 0: left singular vector */
    }
    if (e0[2] < 0)
        for (i = 0; i < 3; i++)
            e0[i] = -e0[i];
    if (e1[2] < 0)
        for (i = 0; i < 3; i++)
            e1[i] = -e1[i];
    return 1;
}

int er_epipole_is_finite(const double *e)
{
    return fabs(e[2]) > 1e-12 * hypot(e[0], e[1]);
}

void er_epipole_format(char *buf, size_t size, const double *e)
{
    double n = hypot(e[0], e[1]);
    if (!er_epipole_is_finite(e))
        snprintf(buf, size, "at_infinity %.9g %.9g", e[0] / n, e[1] / n);
    else
        snprintf(buf, size, "%.9g %.9g", e[0] / e[2], e[1] / e[2]);
}
