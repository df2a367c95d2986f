/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_nn.h - matching of SIFT descriptors by nearest neighbour.
 *
 * Exhaustive search in L2 distance, with Lowe's ratio test (Lowe 2004,
 * section 7.1): a keypoint of image 0 is matched to its nearest neighbour in
 * image 1 when d1 < ratio * d2 (d1, d2 the distances to the nearest and the
 * second nearest).  With 'mutual', the match is also kept only when the
 * keypoint of image 0 is the nearest neighbour of its match.  Matches whose
 * four coordinates repeat an earlier match (keypoints detected twice with two
 * orientations) are kept once.  Order: that of the keypoints of image 0.
 */
#ifndef ER_NN_H
#define ER_NN_H

#include "er_match.h"
#include "er_error.h"
#include "er_features.h"

#ifdef __cplusplus
extern "C" {
#endif

/* *out (owned by the caller, free()) receives *n matches between the
 * features f[0] of image 0 and f[1] of image 1. */
int er_nn_match(er_match **out, int *n, const er_features *const f[2], double ratio,
                int mutual, er_error *err);

/* Nearest neighbours found by any search (exhaustive above, approximate in
 * glue/er_flann.h): best1[i] the nearest keypoint of image 1 to keypoint i
 * of image 0 (-1: none), rat2[i] the ratio of the squared distances to the
 * nearest and the second nearest, back[j] (NULL: no mutual test) the
 * nearest keypoint of image 0 to keypoint j. */
typedef struct {
    const int *best1;
    const double *rat2;
    const int *back;
} er_nn_candidates;

/* The matches of the candidates c: the ratio test, the mutual test and the
 * removal of repeats of er_nn_match. */
int er_nn_select(er_match **out, int *n, const er_features *const f[2],
                 const er_nn_candidates *c, double ratio, er_error *err);

/* Guided matching (Hartley-Zisserman, "Multiple view geometry", 11.6):
 * with a fundamental matrix F (x1^T F x0 = 0, in the keypoints'
 * coordinates), keypoint i of image 0 is matched among the keypoints of
 * image 1 within 'band' pixels of its epipolar line F x0 only, by the
 * ratio test among those candidates ('ratio', relaxed: the band already
 * removes most wrong candidates); a lone candidate in the band is refused
 * (no second one to compare it with). */
typedef struct {
    double band;   /* pixels (3: a few times ORSA's precision) */
    double ratio;  /* (0.9) */
} er_nn_guided_params;

int er_nn_match_guided(er_match **out, int *n, const er_features *const f[2], const double *F,
                       const er_nn_guided_params *p, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
