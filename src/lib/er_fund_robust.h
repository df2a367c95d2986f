/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_fund_robust.h - the final fit of F: every match, a robust loss on the
 * Sampson residual, and the uncertainty of the result.
 *
 * The fundamental matrix of ORSA is the normalized 8-point fit of a hard
 * inlier set: an algebraic error (seed 000, eq. 22), and a set whose edge
 * is decided by one threshold.  Here F minimises
 *     sum_i rho(r_i),   rho(r) = c^2/2 log(1 + (r/c)^2)   (Cauchy)
 * over all n matches, r_i the Sampson residual of seed 000 eq. 36 (the
 * first-order geometric distance of the match to the epipolar variety),
 * by iteratively reweighted Levenberg-Marquardt with the weights
 * w_i = 1 / (1 + (r_i/c)^2) (Huber, "Robust statistics", 1981, ch. 7;
 * Zhang, "Determining the epipolar geometry and its uncertainty: a review",
 * IJCV 27(2), 1998, doi:10.1023/A:1007941100561, sections 3.5 and 5).
 * c = 2.385 sigma, the 95%-efficiency constant of the Cauchy loss, sigma =
 * 1.4826 x the median |r| of the starting inliers (the MAD).
 *
 * F is kept of rank 2 by its orthonormal representation (Bartoli, Sturm,
 * "Nonlinear estimation of the fundamental matrix with minimal
 * parameters", PAMI 26(3), 2004, doi:10.1109/TPAMI.2004.1262322):
 *     F = U diag(1, s, 0) V^T,
 * updated by U <- U R(a), V <- V R(b), s <- s + ds: 7 parameters.
 *
 * Uncertainty (Zhang 1998, section 5; Hartley-Zisserman 5.2.3): the
 * covariance of the 7 parameters is sigma^2 (J^T W J)^-1; a point pair
 * (x0, x1) has a distance d1 = x1^T F x0 / |(F x0)_12| to its epipolar line
 * in image 1, whose standard deviation under that covariance is
 *     std(d1) = sqrt(g^T Cov g),  g = d(d1)/dp.
 * For a rectification, d1 is (to the scale of H1) the rows error of the
 * pair.  It is predicted over a 5 x 5 grid of image 0 (x1 carried from the
 * nearest inlier's disparity, then put on its epipolar line) and at the 4
 * corners.
 */
#ifndef ER_FUND_ROBUST_H
#define ER_FUND_ROBUST_H

#include "er_error.h"
#include "er_lens.h"
#include "er_match.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int iterations;     /* reweighting rounds at most (20) */
    double cauchy_k;    /* c = cauchy_k x sigma (2.385) */
} er_fund_robust_params;

void er_fund_robust_params_default(er_fund_robust_params *p);

typedef struct {
    double sigma;          /* noise of the Sampson residual, px (MAD) */
    double cost0, cost;    /* robust cost, before and after */
    int iterations;
    double rows_std_rms;   /* predicted rows error over image 0's 5x5 grid, RMS, px */
    double rows_std_corner;/* the largest of it at the 4 corners, px */
    double lambda[2];      /* with lenses: their lambdas after the fit */
} er_fund_robust_result;

/* The matches of a fit: n matches m; inlier[i] (n flags) marks the
 * starting inliers (sigma and the prediction's disparities); w0 x h0 the
 * size of image 0 (the prediction's grid). */
typedef struct {
    const er_match *m;
    int n;
    const unsigned char *inlier;
    int w0, h0;
    /* lens (may be NULL: pinhole): two division lenses (er_lens.h), the
     * matches recorded through lens[0] and lens[1], F of the undistorted
     * points; lens_free: 0 the lenses fixed, 1 one lambda shared by both
     * images fitted with F (from lens[0]'s), 2 one per image.  The joint
     * fit minimises the same cost over F and the lambdas: the Sampson
     * residuals of the matches undistorted (er_fund_estimate.h's model). */
    const er_lens *lens;
    int lens_free;
} er_fund_robust_data;

/* Refine F (in: a rank-2 estimate, e.g. the 8-point fit of the inliers;
 * out: the robust fit, unit Frobenius norm) on the matches of d.  ER_ERR
 * with a message for fewer than 8 inliers or a failed SVD. */
int er_fund_robust(double *F, er_fund_robust_result *res, const er_fund_robust_data *d,
                   const er_fund_robust_params *p, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
