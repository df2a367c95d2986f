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
#include "er_io.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { ER_FRAME_FULL, ER_FRAME_VALID, ER_FRAME_INPUT } er_frame;

/* The problem every rectifier receives. */
typedef struct {
    double F[9];            /* x1^T F x0 = 0 */
    const er_match *m;      /* inliers */
    int n;
    int w0, h0, w1, h1;     /* image sizes */
    char *report;           /* NULL, or ER_REPORT_SIZE chars where a method
                               may write extra key=value lines */
    int common_offset;      /* framing: 1 = the same horizontal offset for both
                               images (new cameras differing only in their
                               centres, calibrated case); 0 = one per image */
} er_rect_input;

#define ER_REPORT_SIZE 1024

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
int er_rect_check_epipoles(const double *F, int w0, int h0, int w1, int h1,
                           double margin, er_error *err);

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

/* Framing (shared by all rectifiers): a common uniform scale s chosen so that
 * the rectified images have the total area of the originals, the same
 * vertical offset for both, one horizontal offset per image.
 *   full:  both warped images entirely, height of their union;
 *   valid: the largest rectangle valid in both (no border);
 *   input: the size of image 0, the union centred in it.
 * Refuses outputs of more than max_area_ratio (4) times the larger input
 * area.  H0, H1 are updated; *W, *H receive the output size. */
int er_rect_frame(double *H0, double *H1, int *W, int *H, const er_rect_input *in,
                  er_frame mode, double max_area_ratio, er_error *err);

/* Figures of a rectification on the inliers: |y0' - y1'| (mean, RMS, max),
 * and the range of the disparity x1' - x0'. */
typedef struct {
    double err_mean, err_rms, err_max, disp_min, disp_max;
} er_rect_errors;

void er_rect_errors_compute(er_rect_errors *e, const double *H0, const double *H1,
                            const er_match *m, int n);

#ifdef __cplusplus
}
#endif

#endif
