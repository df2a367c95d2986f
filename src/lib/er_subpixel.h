/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_subpixel.h - sub-pixel refinement of matches by affine patch alignment.
 *
 * B. D. Lucas, T. Kanade, "An iterative image registration technique with an
 * application to stereo vision", IJCAI 1981; S. Baker, I. Matthews,
 * "Lucas-Kanade 20 years on: a unifying framework", IJCV 56(3), 2004,
 * doi:10.1023/B:VISI.0000011205.11775.fd (the forward additive algorithm,
 * section 2, with the affine warp of its eq. 2 and a gain and bias).
 *
 * A SIFT keypoint is localised to a few tenths of a pixel (a quadratic fit
 * of the difference of Gaussians, at the resolution of its octave); F
 * estimated from such matches carries that noise.  Here the point x0 of
 * image 0 is kept and x1 is moved so that the patch of image 1 around it
 * best matches the patch of image 0 around x0:
 *     minimise  sum_p w(p) (I1(x1 + A p) - (alpha I0(x0 + p) + beta))^2
 * over x1 (2), the affine A (4), alpha and beta (photometric gain and bias),
 * p on the integer grid of a (2r+1)^2 patch, w a Gaussian of standard
 * deviation r/2.  A starts from the similarity that the two keypoints'
 * scales and orientations give (s1/s0 and the difference of angles); the
 * images are sampled by Keys' bicubic convolution with its exact gradient.
 *
 * A match is rejected (kept[i] = 0) when the iteration does not converge,
 * x1 moves more than max_shift, the patch leaves an image, the system is
 * ill-conditioned (a flat patch), the affine shrinks or stretches by more
 * than a factor 2 from its start, or the final normalised correlation of the
 * patches is below min_zncc.
 */
#ifndef ER_SUBPIXEL_H
#define ER_SUBPIXEL_H

#include "er_error.h"
#include "er_features.h"
#include "er_image.h"
#include "er_match.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int radius_min, radius_max; /* patch half-size bounds, px (5, 10) */
    double radius_per_size;     /* half-size = this x the keypoint size of
                                   image 0 (OpenCV's diameter), clamped (1.5) */
    int max_iterations;         /* Gauss-Newton steps (60) */
    double tolerance;           /* stop when the step moves x1 less, px (1e-3) */
    double max_shift;           /* most x1 may move, px (2) */
    double min_zncc;            /* least final correlation (0.8) */
    int threads;                /* matches refined on this many threads (2) */
} er_subpixel_params;

/* Suggested values (above). */
void er_subpixel_params_default(er_subpixel_params *p);

/* The keypoints of each match: k0[i], k1[i] those of f[0], f[1] at the
 * coordinates of m[i] (the matcher copies them); among keypoints sharing a
 * position (one per orientation) the pair of closest descriptors.  ER_ERR
 * when a match has no keypoint at its coordinates. */
int er_subpixel_frames(er_keypoint *k0, er_keypoint *k1, const er_match *m, int n,
                       const er_features *const f[2], er_error *err);

/* What the refinement looks at: the grey images g0, g1 (1 channel) and the
 * keypoints' frames k0, k1 of the matches (er_subpixel_frames). */
typedef struct {
    const er_image *g0, *g1;
    const er_keypoint *k0, *k1;
} er_subpixel_views;

/* Refine x1 of the n matches m (in place) in the views v; kept[i] = 1 for a
 * refined match, 0 for a rejected one (its coordinates unchanged).  Returns
 * the number kept, or a negative code (err set) on bad arguments or memory. */
int er_subpixel_refine(er_match *m, unsigned char *kept, int n, const er_subpixel_views *v,
                       const er_subpixel_params *p, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
