/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_quasi_euclidean.h - quasi-Euclidean rectification (Fusiello & Irsara,
 * "Quasi-Euclidean uncalibrated epipolar rectification", ICPR 2008,
 * doi:10.1109/ICPR.2008.4761561; seed 000 §6).
 *
 * H0 = Kn R0 K0^-1, H1 = Kn R1 K1^-1 (eq. 31-32; Kn = K0 for both, whose
 * second rows must be equal), with
 * K_k = [alpha 0 cx_k; 0 alpha cy_k; 0 0 1] (eq. 34; (cx_k, cy_k) the centre
 * of image k, ((w-1)/2, (h-1)/2) in the pixel-centre convention; the seed
 * writes w/2), R = Rz Ry Rx, R0 without rotation about x (the common
 * rotation about the baseline is free, eq. 33), and
 * alpha = (w0 + h0) 3^beta (§6.2).  Parameters p = (y0, z0, x1, y1, z1, beta0,
 * beta1): the angles of R0 (about y, z) and R1 (about x, y, z), and one beta
 * per camera: the seed's model has beta0 = beta1 (6 parameters); two focals
 * (7 parameters, F's degrees of freedom) fit pairs taken at two zoom
 * settings.
 * In the project's convention (x1^T F x0 = 0, image 0 on the left) the model
 * is F(p) = K1^-T R1^T [i]_x R0 K0^-1 (the transpose of seed 000's eq. 33,
 * which writes x_l^T F x_r = 0), and the residual of eq. 36 is the Sampson
 * distance of a match under F(p):
 *     E = N / D,  N = x1^T F x0,  D = sqrt(|(F x0)_12|^2 + |(F^T x1)_12|^2),
 * with the analytic derivative of eq. 37:
 *     dE/dp = x1^T F' x0 / D - N ((F x0)_12 . (F' x0)_12 + (F^T x1)_12 . (F'^T x1)_12) / D^3,
 * F' = dF/dp: an angle appears in one factor (eq. 40), beta_k in K_k^-1
 * (eq. 41-43, dK^-1/dbeta = -ln 3 [1/a 0 -cx/a; 0 1/a -cy/a; 0 0 0]; eq. 41,
 * for one focal, is the sum of the two).
 *
 * The solve (glue/er_qe_solve.h, Ceres): Levenberg-Marquardt with beta bounded to [-1, 1]
 * (the seed's range, alpha in [(w+h)/3, 3(w+h)]), started from beta = -1,
 * -0.5, 0, 0.5, 1 (the best kept).  A nearly rectified pair leaves the focal
 * almost free (a flat valley along which rotations and focal compensate):
 * when the Gauss-Newton standard deviation of beta, sigma^2 [(J^T J)^-1]_bb,
 * exceeds 0.1 (the focal known to worse than 11%), the fit is redone with a
 * weak prior, the residual 0.1 px sqrt(n) beta per camera, which holds beta
 * near 0 (alpha near w + h) at a cost of 0.01 beta^2 px^2 per match; data
 * that determine beta are fitted without it.  Both models are fitted; the two-focal one
 * is kept when an F-test on the inlier residuals says that its seventh
 * parameter lowers the error by more than chance (F = (RSS1 - RSS2) /
 * (RSS2 / (n - 7)) above the 99% quantile of F(1, n - 7)).
 */
#ifndef ER_QUASI_EUCLIDEAN_H
#define ER_QUASI_EUCLIDEAN_H

#include "er_rectify.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int w0, h0, w1, h1;
} er_qe_sizes;

#define ER_QE_NPARAM 7

/* The solve uses at most this many inliers, an evenly strided subset of a
 * longer list (every (n / ER_QE_MAX_INLIERS)-th, deterministic): its 8
 * parameters are then known to sigma / 45 already (sigma: the inliers'
 * noise), far below what the rectification can show, while the solve's
 * cost grows with the inliers (0.85 ms each, 12 Mpx carcassonne). */
#define ER_QE_MAX_INLIERS 2000

/* The focal of a beta: (w0 + h0) 3^beta. */
double er_qe_focal(double beta, const er_qe_sizes *s);

/* F(p), and optionally its 7 derivatives dF[9 * j] (may be NULL). */
void er_qe_model(double *F, double *dF, const double *p, const er_qe_sizes *s);

/* Residual E of one match and its gradient J[7] (may be NULL). */
double er_qe_residual(double *J, const double *p, const er_qe_sizes *s, const er_match *m);

/* H0, H1 and the focals alpha[2] from p (Kn of focal sqrt(alpha0 alpha1)). */
void er_qe_homographies(double *H0, double *H1, double *alpha, const double *p,
                        const er_qe_sizes *s);

#ifdef __cplusplus
}
#endif

#endif
