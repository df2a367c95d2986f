/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_match.h - the lowest floor of the library: a correspondence, and the
 * project's conventions on pixels and homographies.
 *
 * Pixels: the pixel at row i, column j has its centre at (x = j, y = i), as
 * in OpenCV; an image of w x h pixels covers [-0.5, w - 0.5] x [-0.5, h - 0.5].
 * A match (x0, y0, x1, y1) pairs a point of image 0 (left) with one of image
 * 1 (right); a fundamental matrix satisfies x1^T F x0 = 0.  Homographies map
 * original pixel coordinates to output pixel coordinates.
 */
#ifndef ER_MATCH_H
#define ER_MATCH_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double x0, y0, x1, y1;
} er_match;

/* n matches (read only). */
typedef struct {
    const er_match *m;
    int n;
} er_match_list;

/* (u, v) = H (x, y) in homogeneous coordinates; 0 when the point goes to
 * infinity (its third coordinate is 0). */
int er_homog_apply(double *u, double *v, const double *H, double x, double y);

/* dst[i] = m[idx[i]] for i < k (a sample, by its indices). */
void er_match_gather(er_match *dst, const er_match *m, const int *idx, int k);

/* First match outside its image (x in [-0.5, w - 0.5], y likewise) or with a
 * non-finite coordinate; -1 if none. */
int er_matches_check(const er_match *m, int n, int w0, int h0, int w1, int h1);

#ifdef __cplusplus
}
#endif

#endif
