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
 * alpha = (w0 + h0) 3^beta (§6.2).  Parameters p = (y0, z0, x1, y1, z1, beta):
 * the angles of R0 (about y, z) and R1 (about x, y, z), and beta.
 * In the project's convention (x1^T F x0 = 0, image 0 on the left) the model
 * is F(p) = K1^-T R1^T [i]_x R0 K0^-1 (the transpose of seed 000's eq. 33,
 * which writes x_l^T F x_r = 0), and the residual of eq. 36 is the Sampson
 * distance of a match under F(p):
 *     E = N / D,  N = x1^T F x0,  D = sqrt(|(F x0)_12|^2 + |(F^T x1)_12|^2),
 * with the analytic derivative of eq. 37:
 *     dE/dp = x1^T F' x0 / D - N ((F x0)_12 . (F' x0)_12 + (F^T x1)_12 . (F'^T x1)_12) / D^3,
 * F' = dF/dp: an angle appears in one factor (eq. 40), beta in K0^-1 and
 * K1^-1 (eq. 41-43, dK^-1/dbeta = -ln 3 [1/a 0 -cx/a; 0 1/a -cy/a; 0 0 0]).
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

/* F(p), and optionally its 6 derivatives dF[9 * j] (may be NULL). */
void er_qe_model(double *F, double *dF, const double *p, const er_qe_sizes *s);

/* Residual E of one match and its gradient J[6] (may be NULL). */
double er_qe_residual(double *J, const double *p, const er_qe_sizes *s, const er_match *m);

/* H0, H1 and the focal alpha from p. */
void er_qe_homographies(double *H0, double *H1, double *alpha, const double *p,
                        const er_qe_sizes *s);

typedef struct {
    double initial_rms, final_rms; /* RMS of E over the inliers, pixels */
    int iterations;                /* Levenberg-Marquardt iterations */
    double alpha;                  /* focal length found, pixels */
    double p[6];
} er_qe_result;

/* Minimise sum E_i^2 over the inliers with Ceres (Levenberg-Marquardt, the
 * analytic Jacobian above), from p = 0; when the result is poor (final RMS
 * above 1 px), also from beta = -1, -0.5, 0.5, 1, keeping the best.
 * Implemented in er_ceres.cpp. */
int er_qe_solve(er_qe_result *res, const er_match *m, int n, const er_qe_sizes *s,
                er_error *err);

/* The rectifier interface of er_rectify.h (uses only the inliers). */
int er_rectify_quasi_euclidean(double *H0, double *H1, const er_rect_input *in,
                               er_error *err);

#ifdef __cplusplus
}
#endif

#endif
