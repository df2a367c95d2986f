/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_reduce.h - an image reduced to a pixel budget, for matching large photos.
 *
 * Matching a 24-megapixel pair by SIFT costs about 0.4 GB and 2.5 s per
 * megapixel; the epipolar geometry needs far fewer pixels.  As IPOL demos do,
 * matches are found on a reduced copy and their coordinates taken back to the
 * full image.  The reduction is a Gaussian prefilter (IPOL's rule for a
 * zoom-out by s, sigma = 0.8 sqrt(s^2 - 1), the one of warp_epipolar's
 * anti-aliasing) then bilinear sampling at the centres of the reduced pixels.
 *
 * Pixel-centre convention (er_image.h): the reduced pixel (x', y') covers the
 * original point x = (x' + 0.5) sx - 0.5, y = (y' + 0.5) sy - 0.5, with
 * sx = w / w', sy = h / h' (er_reduce_to_full).
 */
#ifndef ER_REDUCE_H
#define ER_REDUCE_H

#include "er_error.h"
#include "er_image.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The reduced size of a w x h image for a budget of max_pixels (> 0): the
 * largest w' x h' with w' h' <= max_pixels at the aspect of the input, or
 * w x h itself when it fits. */
void er_reduce_size(int w, int h, double max_pixels, int *w_out, int *h_out);

/* A budget no image reaches (ER_IMAGE_MAX_PIXELS is 1e8): no reduction. */
#define ER_REDUCE_NO_LIMIT 1e18

/* A new image: im reduced to w_out x h_out (each at most im's size).  When the
 * size is im's own, an exact copy.  Owned by the caller. */
er_image *er_reduce(const er_image *im, int w_out, int h_out, er_error *err);

/* A coordinate of the reduced image taken back to the original one, for a
 * scale s = original size / reduced size along that axis. */
static inline double er_reduce_to_full(double x, double s)
{
    return (x + 0.5) * s - 0.5;
}

/* The same as a homography (row-major 3x3): S maps the pixels of a
 * w_red x h_red reduction back to those of its w x h original,
 * x = sx (x' + 1/2) - 1/2 with sx = w / w_red (and y likewise); its inverse
 * maps the original to the reduction. */
void er_reduce_matrix(double *S, int w, int h, int w_red, int h_red);

#ifdef __cplusplus
}
#endif

#endif
