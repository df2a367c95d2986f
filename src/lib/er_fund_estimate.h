/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_fund_estimate.h - robust estimation of the fundamental matrix from
 * SIFT matches: checks, duplicate removal, ORSA (or RANSAC) with the 7-point
 * solver, normalized 8-point refit on the inliers, optional non-linear
 * refinement, detection of degenerate configurations.
 *
 * Convention: x1^T F x0 = 0 (see er_fundamental.h).
 */
#ifndef ER_FUND_ESTIMATE_H
#define ER_FUND_ESTIMATE_H

#include <stdint.h>

#include "er_error.h"
#include "er_lens.h"
#include "er_match.h"
#include "er_orsa.h"

/* A non-linear refinement of F on n matches (F in: estimate, out: refined);
 * reached through this pointer so that the library needs no solver. */
typedef int (*er_fund_refiner)(double *F, const er_match *m, int n, er_error *err);

/* Lens distortion estimated with F (er_lens.h: the division model, one
 * lambda shared by both images, centre at the image centre):
 *   ER_DISTORTION_NONE    pinhole cameras (the published pipeline);
 *   ER_DISTORTION_SHARED  lambda always estimated;
 *   ER_DISTORTION_EACH    one lambda per image (two cameras) always;
 *   ER_DISTORTION_AUTO    (suggested) none, shared or each, the simplest model
 *                         the data call for: see ER_LENS_MIN_GAIN. */
typedef enum {
    ER_DISTORTION_NONE,
    ER_DISTORTION_SHARED,
    ER_DISTORTION_EACH,     /* one lambda per image (two cameras) */
    ER_DISTORTION_AUTO      /* none, shared or each, by the NFA test */
} er_distortion;

/* The per-image search: from the shared lambda, ER_LENS_SWEEPS sweeps of a
 * 1-D search of each image's lambda over +-ER_LENS_EACH_SPAN (13 values,
 * then golden section). */
#define ER_LENS_SWEEPS 2
#define ER_LENS_EACH_SPAN 0.15

/* The search of lambda: a grid of ER_LENS_GRID + 1 values over [-MAX, MAX]
 * (lambda = -0.6 scales the corners' radius by 1 / (1 - 0.6) = 2.5, +0.6 by
 * 1 / 1.6: beyond real lenses short of fisheyes), walked from 0 outwards,
 * then golden section around the best.  Each lambda is judged by ORSA's
 * criterion, the NFA (er_orsa.h) over every undistorted match, of an F
 * locally optimised (er_fund_estimate.c, lens_nfa: the robust fit of
 * er_fund_robust.h, then ORSA's refits) from the matches within a few pixels
 * of the pinhole F and from the previous lambda's inliers (a continuation).
 * The lambda kept (one, or one per image) is then refined together with F
 * by the robust fit (er_fund_robust.h, lens_free), the NFA being nearly flat
 * over a range of lambdas where the matches leave part of the images bare. */
#define ER_LENS_LAMBDA_MAX 0.6
#define ER_LENS_GRID 24
/* The a contrario model choice: the lens is kept when log10 NFA(lambda) +
 * log10(lambdas tried) + ER_LENS_MIN_GAIN < log10 NFA(0): the search's own
 * tests counted (Moisan-Stival's NFA is a number of tests times a
 * probability), and a margin of orders of magnitude that pinhole pairs do
 * not reach.  Measured (sift_match's defaults, then --distortion auto;
 * 2026-12-20): the pinhole gt-warped pairs gain 7.0 and 4.0 orders, books
 * 1.6, carcassonne 6.0, the corridor 7.5, the undistorted chessboard pair
 * 01 2.4, OpenCV's aloe (Middlebury, rectified: 5,701 inliers) 20.0 at
 * lambda +0.012 (forced, it moves the rows error of its dense truth from
 * 0.102 to 0.150 px, quasi-Euclidean); the distorted gt-distorted pairs
 * 133 and 245; the nearly rectified raw rig 6-42 (01 6.5, 06 11.9), with a
 * lambda it determines poorly (rows along the baseline: the distortion's
 * vertical shifts nearly cancel) - where auto refuses it, the verdict says
 * that a lens is likely (demo/epirect/verdict.py).  Spurious pincushions
 * gain more (below). */
#define ER_LENS_MIN_GAIN 20.0
/* and only a lens within the range of real ones: lambda <= ER_LENS_AUTO_MAX,
 * a pincushion that brings the corners' radius to 1 / 1.25 of the pinhole's
 * at most (real pincushion lenses stay within a few percent); the
 * undistorted, nearly planar chessboard-calibrated pair 03 gains 13-26
 * orders with a spurious lambda of +0.44 to +0.62 (seeds 1-4, 42),
 * barrel lenses being negative (the raw rig: -0.17 to -0.14). */
#define ER_LENS_AUTO_MAX 0.25

/* The most matches er_fund_estimate takes: ORSA's cost grows with their
 * number times its iterations (20,000 random matches: 8 s; 100,000: 100 s),
 * and a SIFT pair at the demo's 3 Mpx and ratio 0.8 gives a few thousand.
 * More is refused with that explanation. */
#define ER_FUND_MAX_MATCHES 20000

typedef struct {
    int iterations;          /* ORSA samples at most, 10000 suggested */
    er_orsa_schedule schedule; /* ER_ORSA_CONTINUED suggested (er_orsa.h) */
    double precision;        /* cap on the ORSA threshold, px; 0 = automatic */
    double ransac_threshold; /* > 0: plain RANSAC with this threshold, px */
    uint64_t seed;           /* random seed */
    er_fund_refiner refine;  /* after the 8-point refit, e.g. the Sampson
                                refinement of glue/er_fund_refine.h (Ceres);
                                NULL suggested (no gain measured, src/README.txt) */
    int check_degenerate;    /* 1: refuse planar / pure-rotation configurations */
    double degenerate_fraction; /* fraction of inliers explained by one
                                   homography above which F is refused (0.9) */
    int robust;              /* 1 (suggested, measured closer to gt-warped's
                                corrected truth): the final F is the robust
                                fit of er_fund_robust.h over every distinct
                                match (Cauchy loss on the Sampson residual);
                                0: the 8-point refit of the inliers (the
                                published pipeline).  The uncertainty of the
                                final F is computed either way. */
    er_distortion distortion; /* ER_DISTORTION_NONE here (today's results);
                                 orsa_fundamental chooses its own default */
} er_fund_params;

/* Suggested values. */
void er_fund_params_default(er_fund_params *p);

typedef struct {
    double F[9];            /* unit Frobenius norm */
    int n_distinct;         /* matches after removal of duplicates */
    int n_ambiguous;        /* set aside: a point matched to several points */
    int ninliers;
    double log10_nfa, precision;
    double log10_nfa_sampled; /* ORSA's best when its sampling ended, before
                                 the final local optimisation */
    double rms_error, max_error; /* of the inliers, max of the two distances */
    int iterations;
    double homography_fraction;  /* inliers explained by one homography */
    double e0[3], e1[3];    /* epipoles (homogeneous, unit) */
    /* the output F judged as IPOL's reference judges its model: the NFA over
     * every distinct match (the ambiguous ones included), with the number of
     * matches and the threshold of its best cut */
    double final_log10_nfa, final_precision;
    int final_inliers;
    /* the noise of the Sampson residual (MAD),
     * the predicted rows error (std of the epipolar line's position in image
     * 1) over a 5x5 grid of image 0 (RMS) and its largest at the corners */
    double sigma, rows_std_rms, rows_std_corner;
    /* the lenses of images 0 and 1 (lambda 0: pinhole); when lambda != 0, F
     * relates the undistorted points, and the inliers' errors, NFA and
     * precision are those of the undistorted matches */
    er_lens lens[2];
    int lens_tests;              /* lambdas evaluated by the search */
    double lens_log10_nfa[2];    /* of lambda = 0 and of the best lambda */
    double lens_search_lambda;   /* the shared search's best lambda, kept or
                                    not (a candidate the model test refused) */
    double lens_min_gain;        /* the orders the model test asked of it:
                                    ER_LENS_MIN_GAIN + log10(its lambdas) */
} er_fund_result;

/* Estimate F from n matches between images of sizes (w0, h0) and (w1, h1).
 * inlier (n flags, given by the caller) marks the inliers among the input
 * matches (a duplicated match counts once: its first occurrence).  Matches
 * that pair one point with several distinct points of the other image are
 * ambiguous and set aside (at most one of them is right, and a model whose
 * epipole falls on the point would fit them all exactly).
 * Errors (ER_ERR, message in err): fewer than 8 distinct matches, matches on
 * a line, no meaningful model, degenerate configuration. */
typedef struct {
    const er_match *m;      /* the matches, x0 in image 0, x1 in image 1 */
    int n;
    int w0, h0, w1, h1;     /* the images' sizes */
} er_fund_data;

int er_fund_estimate(er_fund_result *res, unsigned char *inlier, const er_fund_data *d,
                     const er_fund_params *p, er_error *err);

#endif
