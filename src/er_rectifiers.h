/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rectifiers.h - the uncalibrated rectifiers of seed 000, section 7.
 *
 * Each returns (H0, H1) with F ~ H1^T [i]_x H0 exactly (er_rectify.h), before
 * orientation and framing.  Conventions: x1^T F x0 = 0, e0 = null(F) in
 * image 0, e1 = null(F^T) in image 1; seed 000 writes H, e for image 0 (its
 * "I", left) and H', e' for image 1.  All three need the epipoles outside
 * the images (er_rect_check_epipoles).
 */
#ifndef ER_RECTIFIERS_H
#define ER_RECTIFIERS_H

#include "er_rectify.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Hartley, "Theory and practice of projective rectification", IJCV 35(2),
 * 1999, doi:10.1023/A:1008115206617 (seed 000 §7.1, eq. 44-52). */
int er_rectify_hartley(double *H0, double *H1, const er_rect_input *in, er_error *err);

/* Loop & Zhang, "Computing rectifying homographies for stereo vision",
 * CVPR 1999, doi:10.1109/CVPR.1999.786928 (seed 000 §7.3, eq. 63-80). */
int er_rectify_loop_zhang(double *H0, double *H1, const er_rect_input *in, er_error *err);

/* Gluckman & Nayar, "Rectifying transformations that minimize resampling
 * effects", CVPR 2001, doi:10.1109/CVPR.2001.990462 (seed 000 §7.2,
 * eq. 53-62). */
int er_rectify_gluckman(double *H0, double *H1, const er_rect_input *in, er_error *err);

/* The area term of Gluckman & Nayar (eq. 57) of a homography over a w x h
 * image: the mean over the image of (det J(x, y) - 1)^2 (Gauss-Legendre
 * quadrature, 16 x 16 nodes); J the Jacobian of x -> H x. */
double er_rect_area_term(const double *H, int w, int h);

#ifdef __cplusplus
}
#endif

#endif
