/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_metrics.h - distortion figures of a rectifying homography.
 *
 * For H over a w x h image (pixel centres 0..w-1, 0..h-1):
 *   orthogonality  angle in degrees between the images of the two midlines
 *                  (b - d and c - a, a, b, c, d the midpoints of the top,
 *                  right, bottom, left edges); ideal 90.  Mallon & Whelan,
 *                  "Projective rectification from the fundamental matrix",
 *                  Image and Vision Computing 23(7), 2005.
 *   aspect ratio   ratio of the lengths of the images of the two diagonals
 *                  (top-left to bottom-right over top-right to bottom-left);
 *                  ideal 1 (Mallon & Whelan 2005).
 *   area ratio     area of the image of the image rectangle over its area
 *                  (1: no global change of scale).
 *   projective     Loop & Zhang's variation of the weights over the pixel
 *                  grid, mean of ((w_i - w_c) / w_c)^2 with w_i the third
 *                  homogeneous coordinate of H p_i (seed 000, eq. 68); 0 for
 *                  an affine H.
 *   area term      Gluckman & Nayar's mean of (det J - 1)^2 (eq. 57).
 *   midline length ratio  |H(b) - H(d)| / |H(c) - H(a)| (the images of the
 *                  horizontal and vertical midlines) divided by the same
 *                  ratio in the input, (w - 1) / (h - 1); ideal 1.  It catches
 *                  a uniform squash, which keeps the diagonals equal (aspect
 *                  ratio 1) and the midlines orthogonal.
 */
#ifndef ER_METRICS_H
#define ER_METRICS_H

#include <stddef.h>

typedef struct {
    double orthogonality_deg, aspect_ratio, area_ratio, projective, area_term;
    double midline_length_ratio;
} er_metrics;

/* Returns 0 when H sends a point of the image to infinity (the weights of
 * the corners differ in sign, or one is 0). */
int er_metrics_compute(er_metrics *m, const double *H, int w, int h);

/* The area term of Gluckman & Nayar (eq. 57) of a homography over a w x h
 * image: the mean over the image of (det J(x, y) - 1)^2 (Gauss-Legendre
 * quadrature, 16 x 16 nodes); J the Jacobian of x -> H x. */
double er_rect_area_term(const double *H, int w, int h);

/* Limits beyond which a rectified image is reported as distorted. */
#define ER_DISTORTION_MAX_SKEW_DEG 5.0     /* |orthogonality - 90| */
#define ER_DISTORTION_MAX_SQUASH 0.05      /* |midline length ratio - 1| */

/* A sentence naming the distortions of m beyond the limits (into msg of
 * size n), or "" when there is none; returns the number found. */
int er_metrics_distortion(char *msg, size_t n, const er_metrics *m, int image);

#endif
