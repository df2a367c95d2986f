/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_linalg.h - small dense linear algebra: 3x3 matrices, SVD, null spaces.
 *
 * Matrices are arrays of doubles in row-major order: M[3 * i + j] is the
 * entry of row i, column j of a 3x3 matrix.  Outputs come first; an output
 * may not alias an input unless said.
 */
#ifndef ER_LINALG_H
#define ER_LINALG_H

#include "er_match.h" /* er_homog_apply */

#ifdef __cplusplus
extern "C" {
#endif

/* C = A B (3x3). */
void er_mat3_mul(double *C, const double *A, const double *B);
/* D = A B C (D may be any of them). */
void er_mat3_mul3(double *D, const double *A, const double *B, const double *C);
/* B = A^T. */
void er_mat3_transpose(double *B, const double *A);
/* y = A x (3x3 times 3-vector). */
void er_mat3_apply(double *y, const double *A, const double *x);
double er_mat3_det(const double *A);
/* B = A^-1; returns 0 when A is singular (|det A| <= 1e-14 times the product
 * of its row norms) or not finite. */
int er_mat3_inverse(double *B, const double *A);
/* [a]_x, the cross-product matrix: [a]_x b = a x b (seed 000, eq. 81). */
void er_mat3_cross(double *C, const double *a);
/* Frobenius norm, and scaling to unit Frobenius norm (sign: largest
 * absolute entry positive, so that equal matrices up to scale compare). */
double er_mat3_norm(const double *A);
void er_mat3_normalize(double *A);
/* c = a x b. */
void er_vec3_cross(double *c, const double *a, const double *b);

/* Thin SVD A = U diag(s) V^T of an m x n matrix (row-major), by one-sided
 * Jacobi rotations (Hestenes), accurate to machine precision.
 * A (m x n) is overwritten by U s (columns orthogonal, norms s);
 * s (n) receives the singular values sorted in decreasing order;
 * V (n x n, row-major, columns are the right singular vectors), same order;
 * U may be NULL; otherwise it receives the m x n matrix of left singular
 * vectors (0 columns where s = 0).  Works for m < n as well.
 * Returns 0 on success, -1 on allocation failure or no convergence. */
int er_svd(double *A, int m, int n, double *s, double *V, double *U);

/* SVD of a 3x3 matrix: A = U diag(s) V^T, U and V rotations (det +1) times
 * possibly a sign on s[2] (s[2] may be negative so that det U = det V = 1). */
int er_svd3(double *U, double *s, double *V, const double *A);

/* Real roots of a x^3 + b x^2 + c x + d (a != 0, else lower degree).
 * Returns their number (0 to 3) in roots (increasing). */
int er_cubic_roots(double *roots, double a, double b, double c, double d);

/* A function of one variable, with its context. */
typedef double (*er_fn1)(double x, void *ctx);

/* The search of er_minimize_1d: the start x0, the interval [lo, hi], a grid
 * of n steps (n + 1 points; n points when 'open', for a periodic f), then
 * 'iters' golden-section steps. */
typedef struct {
    double x0, lo, hi;
    int n, open, iters;
} er_minimize_search;

/* The minimum of f on [lo, hi], for the 1-D problems of the rectifiers and
 * of the lens: the best of x0 and the points lo + k (hi - lo) / n, refined
 * by golden section in the bracket of one step around it.  Returns x; *fx
 * (may be NULL) its value.  Non-finite values never win. */
double er_minimize_1d(er_fn1 f, void *ctx, const er_minimize_search *s, double *fx);

/* Solve the n x n linear system A x = b (row-major A, destroyed; b replaced
 * by x) by Gaussian elimination with partial pivoting; 0 when singular. */
int er_solve(double *A, double *b, int n);

#ifdef __cplusplus
}
#endif

#endif
