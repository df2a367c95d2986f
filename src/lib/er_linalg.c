/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_linalg.c - see er_linalg.h */
#include "er_linalg.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_constants.h"

void er_mat3_mul(double *C, const double *A, const double *B)
{
    double T[9];
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            T[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] +
                           A[3 * i + 2] * B[6 + j];
    memcpy(C, T, sizeof T);
}

void er_mat3_transpose(double *B, const double *A)
{
    int i, j;
    if (B != A)
        memcpy(B, A, 9 * sizeof *B);
    for (i = 0; i < 3; i++)
        for (j = i + 1; j < 3; j++) { /* swap B_ij and B_ji */
            double t = B[3 * i + j];
            B[3 * i + j] = B[3 * j + i];
            B[3 * j + i] = t;
        }
}

void er_mat3_apply(double *y, const double *A, const double *x)
{
    double t[3];
    int i;
    for (i = 0; i < 3; i++)
        t[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
    memcpy(y, t, sizeof t);
}

/* The cofactor matrix, row by row: r1 x r2, r2 x r0, r0 x r1 for the rows
 * r0, r1, r2 of A; its transpose over det A is the inverse. */
static void cofactors(double *C, const double *A)
{
    int i;
    for (i = 0; i < 3; i++)
        er_vec3_cross(C + 3 * i, A + 3 * ((i + 1) % 3), A + 3 * ((i + 2) % 3));
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

double er_mat3_det(const double *A)
{
    double C[9];
    cofactors(C, A);
    return dot3(A, C);
}

int er_mat3_inverse(double *B, const double *A)
{
    double C[9], det, rows = 1;
    int i, j;
    /* Hadamard: |det A| <= product of the row norms; a ratio below 1e-14 is
     * numerically singular (scale-invariant row by row) */
    for (i = 0; i < 3; i++)
        rows *= sqrt(dot3(A + 3 * i, A + 3 * i));
    cofactors(C, A);
    det = dot3(A, C);
    if (!(fabs(det) > 1e-14 * rows) || !isfinite(det))
        return 0;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            B[3 * i + j] = C[3 * j + i] / det;
    return 1;
}

void er_mat3_mul3(double *D, const double *A, const double *B, const double *C)
{
    double T[9];
    er_mat3_mul(T, A, B);
    er_mat3_mul(D, T, C);
}

void er_mat3_cross(double *C, const double *a)
{
    C[0] = 0;     C[1] = -a[2]; C[2] = a[1];
    C[3] = a[2];  C[4] = 0;     C[5] = -a[0];
    C[6] = -a[1]; C[7] = a[0];  C[8] = 0;
}

double er_mat3_norm(const double *A)
{
    /* scaled by the largest entry: no overflow for entries near 1e300, no
     * underflow near 1e-300 */
    double s = 0, big = 0;
    int i;
    for (i = 0; i < 9; i++)
        big = fmax(big, fabs(A[i]));
    if (!(big > 0) || !isfinite(big))
        return big;
    for (i = 0; i < 9; i++)
        s += (A[i] / big) * (A[i] / big);
    return big * sqrt(s);
}

void er_mat3_normalize(double *A)
{
    double n = er_mat3_norm(A), big = 0;
    int i, k = 0;
    if (n == 0)
        return;
    for (i = 0; i < 9; i++)
        if (fabs(A[i]) > big) {
            big = fabs(A[i]);
            k = i;
        }
    if (!isfinite(n))
        return;
    if (A[k] < 0)
        n = -n;
    for (i = 0; i < 9; i++)
        A[i] = (A[i] / big) / (n / big); /* n / big in [1, 3]: no overflow */
}

void er_vec3_cross(double *c, const double *a, const double *b)
{
    double t[3];
    t[0] = a[1] * b[2] - a[2] * b[1];
    t[1] = a[2] * b[0] - a[0] * b[2];
    t[2] = a[0] * b[1] - a[1] * b[0];
    memcpy(c, t, sizeof t);
}


/* Columns p and q of the rows x n matrix M rotated by (c, s): the Jacobi
 * step, applied to A and accumulated in V. */
static void rotate_columns(double *M, int rows, int n, int p, int q, double c, double s)
{
    int k;
    for (k = 0; k < rows; k++) {
        double mp = M[n * k + p], mq = M[n * k + q];
        M[n * k + p] = c * mp - s * mq;
        M[n * k + q] = s * mp + c * mq;
    }
}

int er_svd(double *A, int m, int n, double *s, double *V, double *U)
{
    int i, j, k, sweep, *order;
    double *tmp, norm2 = 0, tiny;
    /* Two columns count as orthogonal when |gamma| <= tol sqrt(alpha beta):
     * gamma is a sum of m products whose rounding error grows like sqrt(m)
     * eps, so a fixed eps would rotate a converged pair forever by rounding
     * noise (a limit cycle); LAPACK's dgesvj uses the same sqrt(m) eps. */
    const double tol = sqrt((double)m) * DBL_EPSILON;
    for (i = 0; i < m * n; i++)
        norm2 += A[i] * A[i];
    /* columns below this squared norm are numerically zero (rank deficiency):
     * rotating them would never converge */
    tiny = 1e-30 * norm2;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            V[n * i + j] = i == j;
    /* One-sided Jacobi: rotate pairs of columns (p, q) of A until all are
     * orthogonal; the same rotations accumulated in V give A V = U S. */
    for (sweep = 0; sweep < 60; sweep++) {
        double off = 0;
        int p, q;
        for (p = 0; p < n - 1; p++)
            for (q = p + 1; q < n; q++) {
                double alpha = 0, beta = 0, gamma = 0, zeta, t, c, sn;
                for (k = 0; k < m; k++) {
                    double ap = A[n * k + p], aq = A[n * k + q];
                    alpha += ap * ap;
                    beta += aq * aq;
                    gamma += ap * aq;
                }
                if (gamma == 0 || alpha <= tiny || beta <= tiny ||
                    fabs(gamma) <= tol * sqrt(alpha * beta))
                    continue;
                off = fmax(off, fabs(gamma) / sqrt(alpha * beta));
                zeta = (beta - alpha) / (2 * gamma);
                t = (zeta >= 0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1 + zeta * zeta));
                c = 1 / sqrt(1 + t * t);
                sn = c * t;
                rotate_columns(A, m, n, p, q, c, sn);
                rotate_columns(V, n, n, p, q, c, sn);
            }
        if (off == 0)
            break;
    }
    if (sweep == 60)
        return -1;
    order = malloc((size_t)n * sizeof *order);
    tmp = malloc((size_t)n * (size_t)(n > m ? n : m) * sizeof *tmp);
    if (!order || !tmp) {
        free(order);
        free(tmp);
        return -1;
    }
    for (j = 0; j < n; j++) {
        double sq = 0;
        for (k = 0; k < m; k++)
            sq += A[n * k + j] * A[n * k + j];
        s[j] = sqrt(sq);
        order[j] = j;
    }
    /* sort by decreasing singular value (insertion sort, n is small) */
    for (i = 1; i < n; i++) {
        int o = order[i];
        for (j = i; j > 0 && s[order[j - 1]] < s[o]; j--)
            order[j] = order[j - 1];
        order[j] = o;
    }
    memcpy(tmp, V, (size_t)n * n * sizeof *tmp);
    for (k = 0; k < n; k++)
        for (j = 0; j < n; j++)
            V[n * k + j] = tmp[n * k + order[j]];
    if (U) {
        for (k = 0; k < m; k++)
            for (j = 0; j < n; j++) {
                double sj = s[order[j]];
                U[n * k + j] = sj > 0 ? A[n * k + order[j]] / sj : 0;
            }
    }
    for (j = 0; j < n; j++)
        tmp[j] = s[order[j]];
    memcpy(s, tmp, (size_t)n * sizeof *s);
    free(order);
    free(tmp);
    return 0;
}

int er_svd3(double *U, double *s, double *V, const double *A)
{
    double B[9], u0[3], u1[3], u2[3], Av[3], v2[3];
    int i;
    memcpy(B, A, sizeof B);
    if (er_svd(B, 3, 3, s, V, U) != 0 || !(s[1] > 0))
        return -1;
    /* the third left vector from the first two (accurate even when s[2] is
     * tiny, e.g. for a rank-2 F), det U = +1; its signed singular value */
    for (i = 0; i < 3; i++) {
        u0[i] = U[3 * i];
        u1[i] = U[3 * i + 1];
        v2[i] = V[3 * i + 2];
    }
    er_vec3_cross(u2, u0, u1);
    for (i = 0; i < 3; i++)
        U[3 * i + 2] = u2[i];
    er_mat3_apply(Av, A, v2);
    s[2] = u2[0] * Av[0] + u2[1] * Av[1] + u2[2] * Av[2];
    if (er_mat3_det(V) < 0) {
        for (i = 0; i < 3; i++)
            V[3 * i + 2] = -V[3 * i + 2];
        s[2] = -s[2];
    }
    return 0;
}

int er_cubic_roots(double *roots, double a, double b, double c, double d)
{
    double scale = fmax(fmax(fabs(a), fabs(b)), fmax(fabs(c), fabs(d)));
    int n, i, it;
    if (scale == 0)
        return 0;
    if (fabs(a) <= 1e-12 * scale) { /* degree <= 2 */
        if (fabs(b) <= 1e-12 * scale) {
            if (c == 0)
                return 0;
            roots[0] = -d / c;
            return 1;
        } else {
            double disc = c * c - 4 * b * d, q;
            if (disc < 0)
                return 0;
            q = -0.5 * (c + (c >= 0 ? 1 : -1) * sqrt(disc));
            roots[0] = q / b;
            if (q == 0)
                return 1;
            roots[1] = d / q;
            if (roots[0] > roots[1]) {
                double t = roots[0];
                roots[0] = roots[1];
                roots[1] = t;
            }
            return 2;
        }
    } else {
        /* x^3 + A x^2 + B x + C, trigonometric / Cardano solution */
        double A = b / a, B = c / a, C = d / a;
        double Q = (A * A - 3 * B) / 9, R = (2 * A * A * A - 9 * A * B + 27 * C) / 54;
        if (R * R < Q * Q * Q) {
            double th = acos(R / sqrt(Q * Q * Q)), sq = -2 * sqrt(Q);
            roots[0] = sq * cos(th / 3) - A / 3;
            roots[1] = sq * cos((th + 2 * ER_PI) / 3) - A / 3;
            roots[2] = sq * cos((th - 2 * ER_PI) / 3) - A / 3;
            n = 3;
        } else {
            double Aa = -(R >= 0 ? 1 : -1) * cbrt(fabs(R) + sqrt(R * R - Q * Q * Q));
            double Bb = Aa != 0 ? Q / Aa : 0;
            roots[0] = Aa + Bb - A / 3;
            n = 1;
        }
        /* polish each root by Newton's method on the original cubic */
        for (i = 0; i < n; i++)
            for (it = 0; it < 3; it++) {
                double x = roots[i];
                double f = ((a * x + b) * x + c) * x + d;
                double fp = (3 * a * x + 2 * b) * x + c;
                if (fp == 0)
                    break;
                roots[i] = x - f / fp;
            }
        for (i = 1; i < n; i++) { /* sort */
            double r = roots[i];
            int j;
            for (j = i; j > 0 && roots[j - 1] > r; j--)
                roots[j] = roots[j - 1];
            roots[j] = r;
        }
        return n;
    }
}

int er_solve(double *A, double *b, int n)
{
    int i, j, k;
    for (k = 0; k < n; k++) {
        int p = k;
        double big = fabs(A[n * k + k]);
        for (i = k + 1; i < n; i++)
            if (fabs(A[n * i + k]) > big) {
                big = fabs(A[n * i + k]);
                p = i;
            }
        if (!(big > 0))
            return 0;
        if (p != k) {
            for (j = 0; j < n; j++) {
                double t = A[n * k + j];
                A[n * k + j] = A[n * p + j];
                A[n * p + j] = t;
            }
            {
                double t = b[k];
                b[k] = b[p];
                b[p] = t;
            }
        }
        for (i = k + 1; i < n; i++) {
            double f = A[n * i + k] / A[n * k + k];
            for (j = k; j < n; j++)
                A[n * i + j] -= f * A[n * k + j];
            b[i] -= f * b[k];
        }
    }
    for (k = n - 1; k >= 0; k--) {
        double sum = b[k];
        for (j = k + 1; j < n; j++)
            sum -= A[n * k + j] * b[j];
        b[k] = sum / A[n * k + k];
    }
    return 1;
}

double er_minimize_1d(er_fn1 f, void *ctx, const er_minimize_search *s, double *fx)
{
    const double x0 = s->x0, lo = s->lo, hi = s->hi;
    const int n = s->n, open = s->open, iters = s->iters;
    const double g = 0.6180339887498949, step = (hi - lo) / n;
    double best = f(x0, ctx), x = x0, a, b;
    int k;
    for (k = 0; k <= n - (open ? 1 : 0); k++) {
        double t = lo + k * step, v = f(t, ctx);
        if (v < best || (!isfinite(best) && isfinite(v))) {
            best = v;
            x = t;
        }
    }
    a = x - step;
    b = x + step;
    for (k = 0; k < iters; k++) { /* golden section */
        double u = b - g * (b - a), v = a + g * (b - a);
        if (f(u, ctx) < f(v, ctx))
            b = v;
        else
            a = u;
    }
    {
        double mid = 0.5 * (a + b), vm = f(mid, ctx);
        if (vm <= best) {
            x = mid;
            best = vm;
        }
    }
    if (fx)
        *fx = best;
    return x;
}
