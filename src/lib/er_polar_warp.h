/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_polar_warp.h - the images of a polar rectification (er_polar.h) and
 * its figures: each output row resampled along its epipolar half-line (as
 * er_warp.h's lines: no pixel is compressed, so no anti-aliasing), through
 * a lens when one is given, on threads; the rectification error and the
 * disparity range of the inliers.
 *
 * With a lens (er_lens.h) the rows are built in the frame of the
 * undistorted images: for image k the undistorted pixel u minus the offset
 * o[k] that puts the box of the undistorted image at [-0.5, w[k] - 0.5] x
 * [-0.5, h[k] - 0.5] (er_polar.h's domain); the recorded pixel of a frame
 * point q is distort(q + o[k]).  Without one the frame is the image.
 *
 *     er_polar_frame f;
 *     er_polar_frame_set(&f, lens_or_NULL, size, F, m, n);  (F, m into the frame)
 *     er_polar_build(&p, &(er_polar_input){F, m, n, f.w[0], f.h[0], f.w[1], f.h[1], R}, &err);
 *     valid = er_polar_resample(cv, im, &p, &f, &(er_polar_warp_params){k, interp, 2}, &err);
 */
#ifndef ER_POLAR_WARP_H
#define ER_POLAR_WARP_H

#include "er_draw.h"
#include "er_error.h"
#include "er_image.h"
#include "er_lens.h"
#include "er_match.h"
#include "er_polar.h"
#include "er_rectify.h"
#include "er_warp.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int on;           /* a lens is given (not both pinhole) */
    er_lens L[2];
    double o[2][2];   /* the offsets of the frames */
    int w[2], h[2];   /* the frames' domains; without a lens, the images' sizes */
    int rw[2], rh[2]; /* the recorded images' sizes */
} er_polar_frame;

/* The frame of a pair of recorded images of sizes size[k] = {w, h}, with
 * lenses L (NULL, or two: pinhole ones give no frame change), and F (x1^T F
 * x0 = 0 in undistorted pixels with a lens) and the n inliers m taken into
 * it: F' = T1^T F T0 (u = T q, F' at unit norm), m undistorted and offset. */
void er_polar_frame_set(er_polar_frame *f, const er_lens *L, const int (*size)[2], double *F,
                        er_match *m, int n);

/* The recorded pixel (x, y) of the frame point (qx, qy) of image k; 0 when
 * it lies outside the recorded image. */
int er_polar_frame_to_image(const er_polar_frame *f, int k, double qx, double qy, double *x,
                            double *y);

/* The frame point of the recorded pixel (x, y) of image k. */
void er_polar_image_to_frame(const er_polar_frame *f, int k, double x, double y, double *qx,
                             double *qy);

typedef struct {
    int k;            /* which image: 0 or 1 */
    er_interp interp; /* the warp's kernels (er_warp.h); in prepared for it */
    int threads;      /* rows shared among this many threads, 1 to 16 (rectify_polar: 2) */
} er_polar_warp_params;

/* Output image q->k of p (p->width[k] x p->rows, RGB bytes, cv of that size)
 * from the recorded image in (grey or RGB, er_warp_prepare'd for
 * q->interp): the fraction of its samples inside the image, or -1 (err
 * set: out of memory, a canvas of another size). */
double er_polar_resample(er_canvas *cv, const er_image *in, const er_polar *p,
                         const er_polar_frame *f, const er_polar_warp_params *q, er_error *err);

/* The inliers in both outputs.  The rectification error of an inlier: the
 * angle between the half-line of x0 and the line paired with that of x1,
 * taken modulo pi (a point within a few pixels of an epipole can fall on
 * the opposite half-line: counted as an orientation conflict), in output
 * rows at x0's row, and in pixels of image 0 at x0's radius; the disparity:
 * column of image 1 minus column of image 0. */
typedef struct {
    int located, conflicts;   /* inliers inside both outputs; on opposite half-lines */
    double rms_rows, max_rows; /* rectification error, output rows */
    double input_rms_px;      /* the same in pixels of image 0, times scale0 */
    int has_disparity;        /* disparity is set (located > 0) */
    er_disparity disparity;   /* the robust range of the columns' differences */
} er_polar_figures;

/* The figures of the n inliers m (in the frame) of p; scale0: the size of
 * a pixel of image 0 in the pixels its figures are wanted in (1: its own). */
int er_polar_figures_compute(er_polar_figures *out, const er_polar *p, const er_match *m,
                             int n, double scale0, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
