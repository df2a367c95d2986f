/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_flat.h - the library's rectification of matches in flat types, for a
 * foreign caller (Python's ctypes: demo/epirect/capi.py): one struct of
 * numbers and arrays in, the same struct out, no other type to mirror.
 * What it computes is what the programs compute (tested byte for byte):
 *   F (when not given): orsa_fundamental's er_fund_estimate with its
 *     defaults (seed, lens model by `distortion`);
 *   the rectification: the rectifier programs' er_rectify_recorded
 *     (rectify_hartley, _loop_zhang, _gluckman; valid framing by default).
 * Built into build/liber.so (make), the library's shared form. */
#ifndef ER_FLAT_H
#define ER_FLAT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ER_FLAT_MSG 512

typedef struct {
    /* in */
    const double *matches;  /* n x 4, x0 y0 x1 y1 per row (recorded pixels) */
    int n;
    int w0, h0, w1, h1;     /* the images' sizes */
    int method;             /* 0 hartley, 1 loop_zhang, 2 gluckman */
    int frame;              /* er_frame: 0 full, 1 valid, 2 input */
    int have_F;             /* 1: F below is the fundamental matrix (x1^T F x0 = 0) */
    double F[9];            /* in with have_F, else out (unit norm) */
    uint64_t seed;          /* ORSA's (42 the programs' default) */
    int distortion;         /* er_distortion: 0 none, 1 shared, 2 each, 3 auto */
    /* out */
    unsigned char *inlier;  /* NULL, or n flags to fill: F's inliers */
    int ninliers;
    double lens_lambda[2];  /* the division lenses (0: pinhole) */
    double H0[9], H1[9];    /* recorded (undistorted) pixels -> canvas, unit norm */
    int W, H;               /* the canvas */
    double rows_rms, rows_max; /* |y0' - y1'| of the inliers */
    double valid_fraction[2];
    char msg[ER_FLAT_MSG];  /* the failure's message, "" when ER_OK */
} er_flat_rectify;

/* F (unless have_F), its inliers and the rectification: ER_OK, or the
 * error code with msg set. */
int er_flat_rectify_matches(er_flat_rectify *r);

#ifdef __cplusplus
}
#endif

#endif
