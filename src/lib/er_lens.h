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

#include "er_error.h"
#include "er_match.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The models: Fitzgibbon's division model (above), estimated with F by
 * orsa_fundamental; and OpenCV's (the calibrated case: its calibration files
 * carry it), for a camera matrix K and n = 4, 5, 8, 12 or 14 coefficients
 * k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]] (OpenCV's
 * calib3d documentation, "Camera calibration and 3D reconstruction"): the
 * undistorted pixel u = K (x', y', 1) and the recorded pixel x = K (x'', y'', 1)
 * with r^2 = x'^2 + y'^2 and
 *   x'' = x' (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6)
 *         + 2 p1 x' y' + p2 (r^2 + 2 x'^2) + s1 r^2 + s2 r^4,
 *   y'' = y' (same ratio) + p1 (r^2 + 2 y'^2) + 2 p2 x' y' + s3 r^2 + s4 r^4;
 * the tilt (tx, ty) must be 0 here (a tilted sensor is refused when read).
 * distort is this closed form; undistort inverts it by fixed-point
 * iteration, as OpenCV's undistortPoints does (to 1e-12 of the normalised
 * coordinates, at most 200 steps).  File line: opencv fx fy cx cy n k1 ... kn. */
typedef enum { ER_LENS_DIVISION, ER_LENS_OPENCV } er_lens_kind;

#define ER_LENS_MAX_COEFFS 14

typedef struct {
    er_lens_kind kind;
    double lambda, cx, cy, r0;     /* division */
    double fx, fy, ocx, ocy;       /* opencv: K = [fx 0 ocx; 0 fy ocy; 0 0 1] */
    double k[ER_LENS_MAX_COEFFS];  /* opencv: its coefficients (unused ones 0) */
    int nk;                        /* opencv: 4, 5, 8, 12 or 14 */
} er_lens;

/* An OpenCV lens from its camera matrix K (row-major 3x3: fx 0 cx 0 fy cy
 * 0 0 1) and n coefficients; ER_ERR with a message for another n, a skewed
 * or non-finite K, or a tilt. */
int er_lens_opencv(er_lens *L, const double *K, const double *coeffs, int n, er_error *err);

/* The division lens of a w x h image (lambda 0: pinhole), centre and
 * radius as above. */
void er_lens_init(er_lens *L, int w, int h, double lambda);

/* The same lens in the pixels of a scaled copy of its image, x' = sx x + tx,
 * y' = sy y + ty (a reduction, er_reduce.h): exact for OpenCV's model (its
 * K scales); for the division model exact when sx = sy, its radius scaled
 * by sqrt(sx sy) otherwise (the reductions of the project differ by less
 * than 1e-3 between the axes). */
void er_lens_scale(er_lens *L, double sx, double sy, double tx, double ty);

/* u = undistort(x) (eq. 3). */
void er_lens_undistort(double *u, double *v, const er_lens *L, double x, double y);

/* x = distort(u), the inverse; 0 when u lies beyond the model's range
 * (1 - 4 lambda s^2 < 0, for lambda > 0: no recorded pixel maps there). */
int er_lens_distort(double *x, double *y, const er_lens *L, double u, double v);

/* 1 for a pinhole lens (a division lens of lambda 0): every function above
 * is then the identity. */
int er_lens_is_pinhole(const er_lens *L);

/* Both points of n matches undistorted in place, by L[0] and L[1]. */
void er_lens_undistort_matches(er_match *m, int n, const er_lens *L);

/* The division lens D of a w x h image in OpenCV's terms (for
 * cv2.undistort): K with fx = fy = r0 and the centre of D, and the radial
 * k1 k2 k3 (p1 = p2 = 0) fitted by least squares to D over the image's
 * radii (the recorded radius r of the undistorted radius s = r / (1 +
 * lambda r^2) is s (1 + k1 s^2 + k2 s^4 + k3 s^6), 256 radii up to the
 * corners); *err the largest distance between the two models' recorded
 * points over those radii, pixels.  ER_ERR for another kind of lens. */
int er_lens_to_opencv(er_lens *out, double *err_px, const er_lens *D, int w, int h,
                      er_error *err);

/* The largest |undistort(x) - x| over the w x h image (at its corners, the
 * farthest points from the centre), pixels. */
double er_lens_max_displacement(const er_lens *L, int w, int h);

#ifdef __cplusplus
}
#endif

#endif
