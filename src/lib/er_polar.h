/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_polar.h - polar rectification for any epipolar geometry (Pollefeys,
 * Koch, Van Gool, "A simple and efficient rectification method for general
 * motion", ICCV 1999, doi:10.1109/ICCV.1999.791199).
 *
 * Each output row is one pair of corresponding epipolar half-lines: the
 * half-line of image 0 from the epipole e0 at angle theta0, and that of
 * image 1 from e1 along l1 = F u(theta0), u = (cos, sin, 0) (F e0 = 0, so
 * F maps the pencil through e0 onto the pencil through e1: l1 is the line of
 * every point e0 + r u).  Its direction in image 1 is sign * (l1_2, -l1_1),
 * one sign for the whole pencil (F u(theta + pi) = -F u(theta)), chosen by
 * the inliers so that corresponding points lie on corresponding half-lines
 * (oriented epipolar geometry).  Column j of row i is the point at radius
 * r0_k[i] + j from e_k on its half-line (r0_k[i] the nearest point of the
 * image on it): 1 pixel per column along the radius.
 *
 * The angles: all of them (2 pi) when e0 is inside image 0, else the wedge
 * of the half-lines that meet it; rows are kept where both half-lines meet
 * their images (the common region of the two bundles).  The step from one
 * row to the next is dtheta0 = 1 / max(R0, R1 |dtheta1 / dtheta0|), R_k
 * the radius of the farthest point of image k on the row: consecutive rows
 * are at most one pixel apart everywhere in both images, so that no pixel is
 * compressed (the local scale, output over input pixels, is >= 1).
 *
 * Works for epipoles inside, near and far from the images; an epipole at
 * infinity (the pair is already rectified along that direction: the
 * homography methods are the tool) is refused.
 */
#ifndef ER_POLAR_H
#define ER_POLAR_H

#include "er_error.h"
#include "er_match.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double e[2][2];    /* the epipoles, pixels */
    int sign;          /* orientation of the half-lines of image 1 */
    int oriented_by;   /* inliers that voted for the sign (0: none, sign +1) */
    int rows;
    double *theta[2];  /* per row, the angle of the half-line in each image
                          (unwrapped: monotone over the rows) */
    double *r0[2];     /* per row, the radius of column 0 in each image */
    int dir[2];        /* column j of image k lies at radius r0 + dir[k] j */
    int width[2];      /* columns of each output image */
    double min_scale;  /* over both images, min of 1 / (R dtheta): >= 1 */
    int full;          /* the rows go all around e0 (row 0 follows the last) */
} er_polar;

/* The problem: a w0 x h0, w1 x h1 pair with x1^T F x0 = 0, inliers m (they
 * orient the half-lines; n may be 0), max_rows bounding the output height
 * (rectify_polar: 40000). */
typedef struct {
    const double *F;
    const er_match *m;
    int n;
    int w0, h0, w1, h1;
    int max_rows;
} er_polar_input;

/* Build the rows of the polar rectification of in.  Owned by the caller:
 * er_polar_free. */
int er_polar_build(er_polar *p, const er_polar_input *in, er_error *err);
void er_polar_free(er_polar *p);

/* The point of image k at output row i, column j: e_k + (r0_k(i) +
 * dir_k j) (cos theta_k(i), sin theta_k(i)). */
void er_polar_point(const er_polar *p, int k, int i, double j, double *x, double *y);

/* The (fractional) output row and column of the point (x, y) of image k;
 * 0 when it lies outside the rows (or on the epipole). */
int er_polar_locate(const er_polar *p, int k, double x, double y, double *row, double *col);

#ifdef __cplusplus
}
#endif

#endif
