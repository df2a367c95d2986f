/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_sgbm.h - dense disparity of a rectified pair by OpenCV's semi-global
 * matcher (calib3d's StereoSGBM: H. Hirschmueller, "Stereo processing by
 * semiglobal matching and mutual information", PAMI 30(2), 2008,
 * doi:10.1109/TPAMI.2007.1166, with Birchfield-Tomasi costs on blocks).
 * Implemented in er_opencv_sgbm.cpp, the only place that sees calib3d.
 *
 * Disparity convention: the project's, d = x1 - x0 (image 1's column minus
 * image 0's, for the same row), the opposite of OpenCV's x_left - x_right;
 * searched over [dmin, dmax].  Left-right consistency: OpenCV's disp12MaxDiff
 * (a pixel whose match does not match it back within 1 px is invalid), and
 * its uniqueness ratio and speckle filter.  Invalid pixels are NAN.
 */
#ifndef ER_SGBM_H
#define ER_SGBM_H

#include "er_error.h"
#include "er_image.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int block;            /* matched block size, odd, px (5) */
    int lr_max_diff;      /* left-right check tolerance, px (1) */
    int uniqueness;       /* OpenCV's uniquenessRatio, % (10) */
    int speckle_window;   /* speckle filter window, px (100; 0: off) */
    int speckle_range;    /* its disparity range, px (2) */
} er_sgbm_params;

void er_sgbm_params_default(er_sgbm_params *p);

/* The disparity of every pixel of g0 (w x h floats, row-major, NAN when
 * invalid) against g1 (same size; both grey, 1 channel, [0, 255]) over
 * [dmin, dmax] (integers, dmin < dmax).  ER_ERR with a message on bad
 * arguments or an OpenCV failure. */
int er_sgbm(float *disp, const er_image *g0, const er_image *g1, int dmin, int dmax,
            const er_sgbm_params *p, er_error *err);

/* er_sgbm as the library's dense matcher (er_dense_fn of er_disparity.h):
 * ctx an er_sgbm_params. */
int er_sgbm_dense(float *disp, const er_image *g0, const er_image *g1, int dmin, int dmax,
                  const void *ctx, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
