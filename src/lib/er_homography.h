/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_homography.h - plane homographies estimated from matches (normalized
 * DLT, Hartley & Zisserman, "Multiple View Geometry", 2nd ed., Alg. 4.2).
 * Used to detect configurations where F is not determined (a planar scene,
 * a pure rotation): then one homography explains all the matches. */
#ifndef ER_HOMOGRAPHY_H
#define ER_HOMOGRAPHY_H

#include "er_match.h"
#include "er_rng.h"

/* H with x1 ~ H x0 from n >= 4 matches (least squares, normalized DLT).
 * Returns 0 when degenerate. */
int er_homog_dlt(double *H, const er_match *m, int n);

/* Symmetric transfer error: max(|H x0 - x1|, |H^-1 x1 - x0|), pixels. */
double er_homog_error(const double *H, const double *Hinv, const er_match *m);

/* RANSAC for a homography among n >= 5 matches: the largest set of matches
 * with error <= threshold (the plain RANSAC of er_orsa.h: at most iters
 * samples of 4, adaptive stop at 99% confidence), then a least-squares refit
 * on the consensus.  Returns the consensus size; H receives the model. */
int er_homog_ransac(double *H, const er_match *m, int n, double threshold,
                    int iters, er_rng *rng);

#endif
