/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_lens.h - radial lens distortion by the division model.
 *
 * A. W. Fitzgibbon, "Simultaneous linear estimation of multiple view geometry
 * and lens distortion", CVPR 2001, doi:10.1109/CVPR.2001.990465, eq. 3: the
 * undistorted point u of a recorded (distorted) pixel x is
 *     u = c + (x - c) / (1 + lambda r^2),   r = |x - c| / r0,
 * c the distortion centre (here the image centre, ((w-1)/2, (h-1)/2) in the
 * pixel-centre convention of er_match.h) and r0 the half diagonal
 * hypot(w, h) / 2, so that lambda has no unit: lambda < 0 for barrel
 * distortion (the periphery pushed outwards by the undistortion).  One
 * parameter models most real lenses to a fraction of a pixel (Fitzgibbon,
 * section 2), and its inverse has a closed form (er_lens_distort):
 *     with s = |u - c| / r0, the radius r of x solves lambda s r^2 - r + s = 0,
 *     r = 2 s / (1 + sqrt(1 - 4 lambda s^2))   (the root that tends to s).
 * lambda = 0 is the pinhole camera: every function is then the identity.
 *
 * File (er_lens_write / er_lens_read, io layer): one line per image,
 *     division <lambda> <cx> <cy> <r0>
 * (image 0's line first), e.g. written by orsa_fundamental --lens and read by
 * warp_epipolar --lens, rectify_points --lens.
 */
#ifndef ER_LENS_H
#define ER_LENS_H

#include "er_match.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double lambda, cx, cy, r0;
} er_lens;

/* The pinhole lens of a w x h image: lambda 0, centre and radius as above. */
void er_lens_init(er_lens *L, int w, int h, double lambda);

/* u = undistort(x) (eq. 3). */
void er_lens_undistort(double *u, double *v, const er_lens *L, double x, double y);

/* x = distort(u), the inverse; 0 when u lies beyond the model's range
 * (1 - 4 lambda s^2 < 0, for lambda > 0: no recorded pixel maps there). */
int er_lens_distort(double *x, double *y, const er_lens *L, double u, double v);

/* Both points of n matches undistorted in place, by L[0] and L[1]. */
void er_lens_undistort_matches(er_match *m, int n, const er_lens *L);

/* The largest |undistort(x) - x| over the w x h image (at its corners, the
 * farthest points from the centre), pixels. */
double er_lens_max_displacement(const er_lens *L, int w, int h);

#ifdef __cplusplus
}
#endif

#endif
