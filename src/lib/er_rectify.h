/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rectify.h - what all rectifiers share: the rectification condition, the
 * epipole check, orientation, framing of the output, and the figures.
 *
 * A pair of homographies (H0, H1), mapping original pixel coordinates of
 * image 0 and image 1 to rectified pixel coordinates, rectifies F when
 *     F ~ H1^T [i]_x H0,   i = (1, 0, 0)^T                     (seed 000, eq. 30)
 * (x1^T F x0 = 0  <=>  (H1 x1)^T [i]_x (H0 x0) = 0  <=>  equal rows).
 * Writing u_k, v_k, w_k for the rows of H_k, [i]_x = e3 e2^T - e2 e3^T gives
 *     H1^T [i]_x H0 = w1 v0^T - v1 w0^T,
 * so only the second and third rows matter: the first row of each H_k is
 * free (horizontal shear, scale, offset, per image), and any common
 * transformation of the rows (v, w) -> (s v + t w, w) keeps the pair rectified
 * (same vertical scale and offset for both images).
 */
#ifndef ER_RECTIFY_H
#define ER_RECTIFY_H

#include "er_error.h"
#include "er_lens.h"
#include "er_match.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { ER_FRAME_FULL, ER_FRAME_VALID, ER_FRAME_INPUT } er_frame;

/* The frames' names ("full", "valid", "input"), and back (-1: unknown). */
const char *er_frame_name(er_frame f);
int er_frame_parse(const char *name);

/* The problem every rectifier receives. */
typedef struct {
    double F[9];            /* x1^T F x0 = 0 */
    double e0[3], e1[3];    /* its epipoles (F e0 = 0, F^T e1 = 0), computed once
                               by er_rect_input_set_F and handed on */
    const er_match *m;      /* inliers */
    int n;
    int w0, h0, w1, h1;     /* image sizes */
    const er_lens *lens;    /* NULL (pinhole), or the lenses of images 0 and 1
                               (er_lens.h): F and the inliers m are then in
                               undistorted coordinates, and the images' borders
                               are undistorted for the framing */
    char *report;           /* NULL, or ER_REPORT_SIZE chars where a method
                               may write extra key=value lines */
    const void *data;       /* NULL, or what a method needs besides F and the
                               inliers (er_rectify_calibrated: the cameras,
                               an er_calib_cameras of er_calibrated.h) */
} er_rect_input;

#define ER_REPORT_SIZE 1024

/* ER_OK when F (normalised) is a fundamental matrix: not zero, rank 2, its
 * second singular value not negligible (1e-9 of the first; the third at
 * most 1e-6 of it); else ER_ERR "not a fundamental matrix (...)". */
int er_rect_check_F(const double *F, er_error *err);

/* Set in->F (copied) and its epipoles; 0 when F has none (not rank 2). */
int er_rect_input_set_F(er_rect_input *in, const double *F);

/* A rectifier: (H0, H1) with F ~ H1^T [i]_x H0 exactly, before framing. */
typedef int (*er_rectifier)(double *H0, double *H1, const er_rect_input *in,
                            er_error *err);

/* Residual of the rectification condition: the largest entry of
 * H1^T [i]_x H0 - s F (both at unit norm, best sign s); 0 when exact. */
double er_rect_condition(const double *F, const double *H0, const double *H1);

/* Refuse a pair whose epipole is inside an image or within 'margin' times
 * the diagonal of its border: no homography can rectify it (the line at
 * infinity would cross the image).  Message: "epipole inside image k at
 * (x, y): this pair cannot be rectified by a homography". */
int er_rect_check_epipoles(const er_rect_input *in, double margin, er_error *err);

/* Make (H0, H1) keep the orientation of the originals, without breaking the
 * rectification: the third rows are signed so that the homogeneous weight
 * is positive over each image (an error if it changes sign: the image
 * would be torn at infinity), the common second rows so that image 0 keeps
 * its y axis, and each first row so that no image is mirrored (positive
 * Jacobian).  A camera rolled by 180 degrees relative to the other thus
 * gets its image rotated by 180 degrees (upright with the other). */
int er_rect_orient(double *H0, double *H1, const er_rect_input *in, er_error *err);

/* The inliers against F, before rectifying: at least 8 distinct matches (a
 * match repeated counts once), and F must fit them (median of the larger of
 * a match's two distances to its epipolar lines at most 5 px); when F^T
 * fits them instead, the message says that F is probably that of the images
 * in the other order. */
#define ER_RECT_MAX_MEDIAN_PX 5.0
int er_rect_check_inliers(const double *F, const er_match *m, int n, er_error *err);

/* The disparity d = x1' - x0' of the inliers after rectification:
 * raw min and max, and a robust range [min, max]: the 0.5th to 99.5th
 * percentiles of those inside Tukey's far-out fences (Q1 - 3 IQR, Q3 + 3
 * IQR: Tukey, "Exploratory data analysis", 1977, 2.5) widened on each
 * side by ER_DISPARITY_MARGIN times their width
 * plus ER_DISPARITY_MARGIN_PX pixels (false inliers lying on their epipolar
 * lines inflate the raw range), with the fraction of the inliers inside it
 * and the centre of the percentiles.  On the gt-warped pairs it holds >= 99.1%
 * of the true disparities and is at most 1.31 times as wide as their 1st-99th
 * percentiles (scripts/bench_framing.py). */
#define ER_DISPARITY_QUANTILE 0.005
#define ER_DISPARITY_MARGIN 0.035
#define ER_DISPARITY_FENCE 3.0
#define ER_DISPARITY_MARGIN_PX 2.0
typedef struct {
    double raw_min, raw_max, min, max, inside_fraction, centre;
} er_disparity;

/* The same robust range of any k disparities v (sorted in place): the
 * polar rectification's, whose disparities are not a homography's. */
void er_disparity_of_values(er_disparity *d, double *v, int k);

/* The robust range of the n inliers' disparities u1' - u0' through H0, H1
 * (an inlier that a homography sends to infinity is left out; n = 0: all
 * zero).  ER_ERR_ALLOC, err set, when out of memory. */
int er_disparity_range(er_disparity *d, const double *H0, const double *H1,
                       const er_match *m, int n, er_error *err);

/* Framing (shared by all rectifiers), in four stages:
 *   1. scale: one uniform scale for both, the total area of the originals;
 *   2. placement: image 1 moved horizontally (by 'shift') so that the robust
 *      disparity range of the inliers is centred on 0 - corresponding
 *      points at the same place in both canvases, and the smallest symmetric
 *      search [-D, D] for a stereo matcher (one that wants d >= 0 subtracts
 *      disparity_min); not with common_offset (calibrated: the new cameras
 *      must keep one principal point);
 *   3. one window, the same for both images (both canvases W x H):
 *        full:  both warped images whole (their union);
 *        valid: the largest rectangle inside both images that holds every
 *               inlier of both; when none exists, the smallest rectangle
 *               holding them (black borders) if the images cover at least
 *               ER_FRAME_MIN_COVERAGE of it, else the largest rectangle
 *               inside both (the inliers beyond it cut off: the corners of
 *               images undistorted by a lens); then both images scaled
 *               ('scale') so that the inliers keep on average their native
 *               resolution (mean area scale 1 at the inliers), within the
 *               max_area_ratio bound;
 *        input: the size of image 0, both images scaled by one factor
 *               ('scale', at most 1) so that every inlier is on the canvas;
 *   4. figures: inliers outside the canvas (0 but in the valid mode's
 *      last case), the
 *      fraction of each canvas covered by its image.
 * Refuses a full window of more than max_area_ratio times the larger input
 * area.  H0, H1 are updated. */
#define ER_FRAME_MIN_COVERAGE 0.99
typedef struct {
    er_frame mode;
    double max_area_ratio; /* 4 */
    int common_offset;     /* 1: no relative placement (calibrated pairs) */
} er_frame_options;

typedef struct {
    int W, H;                 /* size of both canvases */
    double shift;             /* horizontal move of image 1 (stage 2), pixels */
    double scale;             /* the valid or input mode's extra scale (1: none) */
    int inliers_outside;      /* inliers with a point off the canvas */
    double valid_fraction[2]; /* canvas fraction covered by each image */
} er_frame_result;

int er_rect_frame(double *H0, double *H1, er_frame_result *res, const er_rect_input *in,
                  const er_frame_options *opt, er_error *err);

/* Figures of a rectification on the inliers: |y0' - y1'| (mean, RMS, max),
 * and the disparity. */
typedef struct {
    double err_mean, err_rms, err_max;
    er_disparity disp;
} er_rect_errors;

int er_rect_errors_compute(er_rect_errors *e, const double *H0, const double *H1,
                           const er_match *m, int n, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
