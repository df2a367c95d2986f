/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_calibrated.h - rectification of a calibrated pair from its two camera
 * matrices: Fusiello, Trucco, Verri, "A compact algorithm for rectification
 * of stereo pairs", Machine Vision and Applications 12(1), 2000,
 * doi:10.1007/s001380050003 (seed 001).
 *
 * The new cameras keep the optical centres c_k = -Q_k^-1 q_k (eq. 6) and
 * share one orientation R and one intrinsic matrix A (eq. 9):
 *     Pn_k = A [R | -R c_k],
 * R's rows: r1 = (c1 - c2) / |c1 - c2| (the baseline), r2 = k x r1 with k the
 * old left z axis, r3 = r1 x r2 (§3); A = the mean of the old intrinsics,
 * without skew (§5); the rectifying transformations are
 *     T_k = Q_nk Q_ok^-1   (§4, eq. 11-13; seed 001 prints Q_n1 Q_n1^-1 in
 *                           eq. 13, a typo for Q_n1 Q_o1^-1).
 * The factorisation P = A [R | t] is the paper's MATLAB function art: the QR
 * decomposition of Q^-1 (Householder, LAPACK's sign convention as MATLAB's
 * qr), A = inverse of the triangular factor scaled so that A_33 = 1; it keeps
 * the signs of the calibration, so that cameras given with negative focal
 * lengths (the paper's model, §2.1: alpha_u = -f k_u) stay so.
 * The printed code computes [A2, R2, t2] = art(Po1), a typo for art(Po2):
 * with it A = A1, the intrinsics of the left camera alone.
 * QR fixes A only up to the signs of its columns: before the mean, the columns
 * of A2 get the signs of those of A1 (else a camera rotated from the other
 * can give a mean focal length near 0; consistent cameras are unchanged).
 * Note that r1 = (c1 - c2)/|c1 - c2| points from the right camera to the
 * left one: with positive focal lengths the rectified images come out
 * mirrored, which the orientation step of er_rectify.h sets right.
 */
#ifndef ER_CALIBRATED_H
#define ER_CALIBRATED_H

#include "er_error.h"
#include "er_rectify.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The MATLAB function art: P (3x4, row-major) = A [R | t] up to scale. */
int er_calib_art(double *A, double *R, double *t, const double *P);

/* The optical centre c = -Q^-1 q (eq. 6). */
int er_calib_centre(double *c, const double *P);

/* F of two finite cameras, x1^T F x0 = 0: F = [e1]_x Q1 Q0^-1, e1 = P1 c0 the
 * image of the centre of camera 0 (Hartley & Zisserman, eq. 9.1). */
void er_calib_fundamental(double *F, const double *P0, const double *P1);

typedef struct {
    int paper_typo;   /* 1: [A2,R2,t2] = art(Po1) as printed (A = A1) */
    double du0;       /* added to A(1,3) ("A(1,3) = A(1,3) + 160" in §6.1) */
} er_calib_options;

/* What the paper's rectify function returns: [T1,T2,Pn1,Pn2]. */
typedef struct {
    double T1[9], T2[9];     /* 3x3, row-major */
    double Pn1[12], Pn2[12]; /* 3x4, row-major */
} er_calib_rectification;

/* r from Po1, Po2 (3x4), exactly as the paper's rectify function.  Errors:
 * singular Q, coincident optical centres, baseline parallel to the old
 * optical axis. */
int er_calib_rectify(er_calib_rectification *r, const double *Po1, const double *Po2,
                     const er_calib_options *opt, er_error *err);

/* The cameras of a pair, for er_rectify_calibrated (in->data). */
typedef struct {
    const double *P0, *P1;   /* 3x4, row-major, of the (undistorted) images */
    er_calib_options opt;
} er_calib_cameras;

/* An er_rectifier (er_rectify.h): (H0, H1) = (T1, T2) of er_calib_rectify
 * for the cameras in->data (an er_calib_cameras); in->F should be their F
 * (er_calib_fundamental), which these homographies rectify exactly.  With
 * er_rectify_pair (check_inliers 0), the calibrated pair gets the checks,
 * orientation and framing of every method. */
int er_rectify_calibrated(double *H0, double *H1, const er_rect_input *in, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
