/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rectification.h - the result of rectifying a pair, in one record: the
 * method, F, and for each image its size, its lens, its rectifying
 * homography and the canvas it is resampled on.  Every rectifier writes it
 * (the rectification file, er_rectfile.h) and every tool downstream reads
 * its geometry from it: the warp's output size, the lens to sample
 * through, the borders of the disparity.
 *
 * Conventions (README.txt): x1^T F x0 = 0; H[k] maps the UNDISTORTED pixels
 * of image k (er_lens_undistort of its recorded pixels; the identity for a
 * pinhole lens) to the pixels of its canvas; the rectified image k samples
 * the recording at distort(H[k]^-1 q).  A homography rectification has one
 * canvas for both images (canvas[0] = canvas[1]) and F ~ H1^T [i]_x H0
 * (er_rectify.h).  The polar rectification has no homography (has_H = 0):
 * its record carries F, the lenses and its two canvases, its geometry is in
 * rectify_polar's map files.
 */
#ifndef ER_RECTIFICATION_H
#define ER_RECTIFICATION_H

#include "er_error.h"
#include "er_lens.h"
#include "er_match.h"
#include "er_rectify.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ER_RECTIFICATION_VERSION 1
#define ER_RECTIFICATION_NAME 32

typedef struct {
    char method[ER_RECTIFICATION_NAME]; /* hartley, loop_zhang, gluckman,
                                           quasi_euclidean, calibrated, polar */
    char framing[ER_RECTIFICATION_NAME]; /* full, valid, input; polar: polar */
    double F[9];                 /* x1^T F x0 = 0, undistorted pixels */
    int size[2][2];              /* the original images, w h */
    er_lens lens[2];             /* their lenses (a division lens of lambda 0:
                                    pinhole) */
    int has_H;                   /* 1: H is the geometry; 0 (polar): none */
    double H[2][9];              /* undistorted pixels of image k -> canvas k */
    int canvas[2][2];            /* the rectified images, W H */
} er_rectification;

/* A record of a w0 x h0 and a w1 x h1 image (sizes: w0 h0 w1 h1) with F
 * and the lenses L (NULL: pinhole), without homography (has_H 0) and with
 * empty canvases; names copied (cut to ER_RECTIFICATION_NAME - 1). */
void er_rectification_init(er_rectification *r, const char *method, const char *framing,
                           const double *F, const int *sizes, const er_lens *L);

/* Its homographies H0, H1 on one W x H canvas (has_H 1). */
void er_rectification_set_H(er_rectification *r, const double *H0, const double *H1, int W,
                            int H);

/* The record's consistency: known version fields, positive sizes (at most
 * ER_IMAGE_MAX_SIDE), finite F of unit scale not zero, finite invertible
 * H, lenses valid, one canvas for a homography rectification.  ER_ERR
 * with "what is wrong" (the caller adds the file's name). */
int er_rectification_check(const er_rectification *r, er_error *err);

/* Recorded pixel (x, y) of image k -> its pixel on canvas k: H[k]
 * undistort(x).  0 when it goes to infinity (or has_H is 0). */
int er_rectification_map(double *qx, double *qy, const er_rectification *r, int k,
                         double x, double y);

/* n matches of recorded pixels carried to the canvases in place (point 0 by
 * image 0's lens and H, point 1 by image 1's); a match sent to infinity
 * gets NaN coordinates.  Nothing done when has_H is 0. */
void er_rectification_map_matches(er_match *m, int n, const er_rectification *r);

#ifdef __cplusplus
}
#endif

#endif
