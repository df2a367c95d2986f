/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_stage_cli.h - the command line of the pipeline's first two stages,
 * declared once: the options and the printed figures of the matching
 * (sift_match) and of F (orsa_fundamental), which rectify_pair shares. */
#ifndef ER_STAGE_CLI_H
#define ER_STAGE_CLI_H

#include "er_cli.h"
#include "er_fund_estimate.h"
#include "er_matching.h"

/* The matching's options (sift_match's table; --guided is its own). */
typedef struct {
    double ratio, max_pixels, band;
    int mutual, max_features, checks;
    const char *matcher, *subpixel;
} er_match_opts;

#define ER_OPTS_MATCH(o) \
        {"ratio", ER_OPT_DOUBLE, &(o).ratio, "0.8", 1e-6, 1.0, NULL, "R", \
         "Lowe's ratio: keep a match when d1 < R d2", 0}, \
        {"mutual", ER_OPT_FLAG, &(o).mutual, NULL, 0, 0, NULL, NULL, \
         "keep only mutual nearest neighbours", 0}, \
        {"max-features", ER_OPT_INT, &(o).max_features, "0", 0, 1e9, NULL, "N", \
         "keep the N strongest keypoints per image (0 = all)", 0}, \
        {"matcher", ER_OPT_CHOICE, &(o).matcher, "auto", 0, 0, "auto|exact|flann", NULL, \
         "nearest neighbours: exhaustive, FLANN's kd-trees, or auto (FLANN above 5000 " \
         "keypoints in both images)", 0}, \
        {"flann-checks", ER_OPT_INT, &(o).checks, "64", 1, 100000, NULL, "C", \
         "leaves FLANN visits per query (more: closer to exhaustive)", 0}, \
        {"subpixel", ER_OPT_CHOICE, &(o).subpixel, "affine", 0, 0, "affine|none", NULL, \
         "x1 refined by affine patch alignment (Lucas-Kanade from the keypoints' scales and " \
         "orientations; the matches that do not converge removed), or left at SIFT's keypoint", \
         0}, \
        {"max-pixels", ER_OPT_DOUBLE, &(o).max_pixels, "0", 0, 1e9, NULL, "P", \
         "match on copies reduced to at most P pixels (Gaussian prefilter), the match " \
         "coordinates taken back to the full images (0 = full size, at most 7 Mpx per image: " \
         "SIFT's memory, ER_SIFT_MAX_PIXELS)", 0}

/* The parameters they give (detect and flann are the program's: glue). */
void er_match_opts_params(er_match_params *p, const er_match_opts *o);

/* What sift_match prints of its matches. */
#define ER_KEYS_MATCH                                                                    \
    "matcher keypoints0 keypoints1 matches matched_size0 matched_size1 "                \
    "refined rejected refined_median_move_px "
void er_match_print(const er_match_result *r, int subpixel);

/* F's options (orsa_fundamental's table, but --lens, its output). */
typedef struct {
    double precision, ransac;
    int iterations, seed, refine, allowdeg;
    const char *distortion, *fit, *schedule;
} er_fund_opts;

#define ER_OPTS_FUND(o) \
        {"precision", ER_OPT_DOUBLE, &(o).precision, "0", 0, 1e6, NULL, "P", \
         "cap on the inlier threshold, pixels (0 = automatic, the ORSA way)", 0}, \
        {"ransac", ER_OPT_DOUBLE, &(o).ransac, "0", 0, 1e6, NULL, "T", \
         "plain RANSAC with fixed threshold T pixels instead of ORSA (0 = off)", 0}, \
        {"schedule", ER_OPT_CHOICE, &(o).schedule, "continued", 0, 0, \
         "continued|ipol|exhaustive", NULL, \
         "how the samples are spent: ipol, the published IPOL schedule (10% held in reserve; " \
         "sampling moves to the inliers of the first meaningful model and stops after the " \
         "reserve); continued, the same, then escapes (a reserve over all the matches; when " \
         "one beats the best model, a reserve among its inliers and another escape); " \
         "exhaustive, 90% of the samples over all the matches, then the reserve", 0}, \
        {"iterations", ER_OPT_INT, &(o).iterations, "10000", 1, 1e8, NULL, "N", \
         "number of random samples", 0}, \
        {"seed", ER_OPT_INT, &(o).seed, "42", 0, 2147483647, NULL, "S", \
         "random seed (0 = from the clock)", 0}, \
        {"refine", ER_OPT_FLAG, &(o).refine, NULL, 0, 0, NULL, NULL, \
         "refine F by the Sampson error (Ceres) after the 8-point refit", 0}, \
        {"fit", ER_OPT_CHOICE, &(o).fit, "robust", 0, 0, "robust|8point", NULL, \
         "the final F: robust, the fit over every distinct match (Cauchy loss on the Sampson " \
         "residual, Levenberg-Marquardt on a rank-2 F, from the 8-point refit); 8point, the " \
         "normalized 8-point refit of ORSA's inliers (the published pipeline)", 0}, \
        {"distortion", ER_OPT_CHOICE, &(o).distortion, "none", 0, 0, "none|shared|each|auto", \
         NULL, "radial lens distortion estimated with F (division model, centre at the image " \
         "centre): none; shared (one lambda for both images); each (one per image); auto (the " \
         "simplest model whose NFA, its search's tests counted, beats the simpler one's by 20 " \
         "orders).  With a lens, F " \
         "relates the undistorted points: rectifiers, metrics and warp take --lens", 0}, \
        {"allow-degenerate", ER_OPT_FLAG, &(o).allowdeg, NULL, 0, 0, NULL, NULL, \
         "output F even when one homography explains the inliers", 0}

/* The parameters they give (refine is the program's: glue; a seed of 0
 * is taken from the clock). */
void er_fund_opts_params(er_fund_params *p, const er_fund_opts *o);

/* What orsa_fundamental prints of F (n matches of w0 x h0 and w1 x h1
 * images, sizes = w0 h0 w1 h1). */
#define ER_KEYS_FUND                                                                     \
    "matches distinct_matches ambiguous_matches inliers log10_nfa "                     \
    "precision_px rms_error_px max_error_px sampled_log10_nfa "                         \
    "final_log10_nfa final_inliers final_precision_px iterations "                      \
    "homography_fraction sigma_px rows_uncertainty_px "                                 \
    "rows_uncertainty_corner_px lens_search_lambda lens_min_gain lens_lambda "          \
    "lens_displacement_px lens_log10_nfa lens_tests lens_opencv0 lens_opencv0_error_px " \
    "lens_opencv1 lens_opencv1_error_px epipole0 epipole1 "
void er_fund_print(const er_fund_result *res, const er_fund_params *p, int n,
                   const int *sizes);

#endif
