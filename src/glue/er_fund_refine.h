/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_fund_refine.h - non-linear refinement of F (Ceres, Levenberg-Marquardt).
 *
 * Minimises the sum of squared Sampson distances of the matches,
 *     r_i = x1^T F x0 / sqrt((F x0)_1^2 + (F x0)_2^2 + (F^T x1)_1^2 + (F^T x1)_2^2),
 * over rank-2 matrices in the orthonormal representation of Bartoli & Sturm
 * ("Non-linear estimation of the fundamental matrix with minimal parameters",
 * IEEE PAMI 26(4), 2004): F = U diag(1, sigma, 0) V^T, U and V rotations
 * updated by angle-axis increments, 7 parameters in all.  Coordinates are
 * normalized as in Hartley's 8-point algorithm for conditioning; residuals
 * are in pixels.  The implementation is C++ glue to Ceres (er_ceres_refine.cpp).
 */
#ifndef ER_FUND_REFINE_H
#define ER_FUND_REFINE_H

#include "er_error.h"
#include "er_match.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Refine F (in: initial estimate; out: refined, unit norm) on n >= 8
 * matches.  F is left unchanged when the refinement does not lower the
 * cost.  ER_OK, or ER_ERR with a message. */
int er_fund_refine_sampson(double *F, const er_match *m, int n, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
