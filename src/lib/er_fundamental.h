/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_fundamental.h - the fundamental matrix: 7-point and normalized 8-point
 * solvers, epipolar errors, epipoles.
 *
 * Convention everywhere: x1^T F x0 = 0, x0 = (x0, y0, 1) in image 0 (left),
 * x1 = (x1, y1, 1) in image 1 (right); F x0 is the epipolar line of x0 in
 * image 1, F^T x1 that of x1 in image 0; F e0 = 0 and F^T e1 = 0 define the
 * epipoles e0 (image 0) and e1 (image 1).  Seed 000 (Monasse, Morel, Tang,
 * "Epipolar rectification") writes x'^T F x = 0 (eq. 12) with x in the left
 * image: the same convention, x = x0, x' = x1.
 */
#ifndef ER_FUNDAMENTAL_H
#define ER_FUNDAMENTAL_H

#include <stddef.h>

#include "er_error.h"
#include "er_match.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Hartley's normalization (seed 000, Algorithm 1, step 1): T translates the
 * centroid of the n points (x[2i], x[2i+1]) (stride 'stride' doubles between
 * points) to the origin and scales their mean distance to it to sqrt(2).
 * Returns 0 when all points coincide. */
int er_fund_normalization(double *T, const double *x, int stride, int n);

/* Normalized 8-point algorithm (seed 000, Algorithm 1) on n >= 8 matches:
 * least-squares solution of A f = 0 (eq. 22-23) by SVD, rank 2 enforced by
 * zeroing the smallest singular value, F = T1^T F^ T0.  With normalize = 0
 * the normalization step is skipped (for the comparison of seed 000 §4.2.2).
 * F has unit Frobenius norm. */
int er_fund_8point(double *F, const er_match *m, int n, int normalize,
                   er_error *err);

/* 7-point algorithm (seed 000, §4.2.1) on exactly 7 matches: the 2-D null
 * space {a F1 + (1 - a) F2} of A, and the real roots of the cubic
 * det(a F1 + (1 - a) F2) = 0.  F receives 1 to 3 solutions (9 doubles each,
 * unit norm); returns their number, 0 when the sample is degenerate. */
int er_fund_7point(double *F, const er_match *m);

/* The epipolar lines of a match: l1 = F x0 (in image 1, 3 coordinates) and
 * the first two coordinates of l0 = F^T x1 (in image 0); returns the
 * residual x1^T F x0.  Inline: the inner loop of ORSA. */
static inline double er_fund_lines(double *l1, double *l0, const double *F,
                                   const er_match *m)
{
    l1[0] = F[0] * m->x0 + F[1] * m->y0 + F[2];
    l1[1] = F[3] * m->x0 + F[4] * m->y0 + F[5];
    l1[2] = F[6] * m->x0 + F[7] * m->y0 + F[8];
    l0[0] = F[0] * m->x1 + F[3] * m->y1 + F[6];
    l0[1] = F[1] * m->x1 + F[4] * m->y1 + F[7];
    return m->x1 * l1[0] + m->y1 * l1[1] + l1[2];
}

/* Distances of a match to its epipolar lines: d1 in image 1 (x1 to F x0),
 * d0 in image 0 (x0 to F^T x1).  Infinite when a line is undefined. */
void er_fund_distances(double *d0, double *d1, const double *F, const er_match *m);

/* Sampson error (first-order geometric error) of a match, pixels:
 * (x1^T F x0)^2 / ((F x0)_1^2 + (F x0)_2^2 + (F^T x1)_1^2 + (F^T x1)_2^2). */
double er_fund_sampson2(const double *F, const er_match *m);

/* The signed Sampson residual r = x1^T F x0 / sqrt((F x0)_1^2 + (F x0)_2^2 +
 * (F^T x1)_1^2 + (F^T x1)_2^2) (seed 000, eq. 36) and, when dF is not NULL,
 * its gradient dr/dF (9 entries, row-major: the chain rule of eq. 37 is
 * dr/dp = sum dr/dF_ab dF_ab/dp).  Returns 0 (r = 0, dF = 0) when the
 * residual is undefined (both lines degenerate). */
int er_fund_sampson(double *r, double *dF, const double *F, const er_match *m);

/* Epipoles: e0 with F e0 = 0, e1 with F^T e1 = 0 (unit homogeneous 3-vectors,
 * sign so that the third coordinate is >= 0). */
int er_fund_epipoles(double *e0, double *e1, const double *F);

/* 1 when the homogeneous point e is finite: |e_3| > 1e-12 |(e_1, e_2)| (below,
 * its coordinates would exceed 1e12 pixels: at infinity for every use here). */
int er_epipole_is_finite(const double *e);

/* An epipole as text: "x y" (its inhomogeneous coordinates), or
 * "at_infinity dx dy" (the unit direction) when it is at infinity. */
void er_epipole_format(char *buf, size_t size, const double *e);

/* Enforce rank 2 (closest rank-2 matrix in Frobenius norm) and unit norm. */
int er_fund_rank2(double *F);

#ifdef __cplusplus
}
#endif

#endif
