/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_pipeline.h - from two decoded images to a rectification, in one call:
 * the chain of sift_match, orsa_fundamental and a rectifier, as the
 * library's three stages, with the same numbers as the programs (each stage
 * is the function the program calls: er_match_images, er_fund_estimate,
 * er_rectify_recorded):
 *   1. matches: SIFT, ratio test, sub-pixel refinement (er_matching.h);
 *   2. F by ORSA and its inliers, a lens when asked (er_fund_estimate.h);
 *   3. the rectification of the inliers by one method (er_rectify_pair.h),
 *      and its record (er_rectification.h, the rectification file).
 *
 *     er_pipeline_params p;
 *     er_pipeline_result r;
 *     er_pipeline_params_default(&p);
 *     p.match.detect = er_sift_detect_pair;          (glue: OpenCV's SIFT)
 *     p.match.flann = er_flann_match;                (glue, or NULL)
 *     if (er_rectify_images(&r, &im0, &im1, &p, &err) == ER_OK)
 *         ... r.rect.rect (the record), r.rect.pair.H0 ...
 *     er_pipeline_result_free(&r);
 *
 * Another method on the same F: er_pipeline_rectify(&rd, &r, method, ...).
 */
#ifndef ER_PIPELINE_H
#define ER_PIPELINE_H

#include "er_error.h"
#include "er_fund_estimate.h"
#include "er_image.h"
#include "er_matching.h"
#include "er_rectify_pair.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    er_match_params match;   /* er_match_params_default; detect must be set */
    er_fund_params fund;     /* er_fund_params_default (no lens: distortion none) */
    er_pair_params pair;     /* er_pair_params_default (valid framing) */
    er_rectifier method;     /* er_rectify_loop_zhang suggested (the default) */
    const char *method_name; /* its name in the record ("loop_zhang") */
} er_pipeline_params;

/* The defaults of the programs: sift_match's, orsa_fundamental's (its seed
 * 42, no lens), the rectifiers' (valid framing, margin 0.02), Loop-Zhang. */
void er_pipeline_params_default(er_pipeline_params *p);

typedef struct {
    int size[2][2];          /* the images, w h */
    er_match_result match;   /* stage 1 */
    er_fund_result fund;     /* stage 2 */
    unsigned char *inlier;   /* match.n flags: the inliers of F */
    er_match *inliers;       /* the ninliers inliers, recorded pixels, in order */
    int ninliers;
    const er_lens *lens;     /* fund.lens when a lens was found, else NULL */
    er_rectified rect;       /* stage 3 */
    int rectified;           /* stage 3 done */
} er_pipeline_result;

/* Stages 1 to 3 on im0, im1 (grey or colour, unchanged).  On failure err
 * says which stage refused; the stages done stay in *out (free it either
 * way). */
int er_rectify_images(er_pipeline_result *out, const er_image *im0, const er_image *im1,
                      const er_pipeline_params *p, er_error *err);

/* Stages 1 and 2 alone (p->method unused): the matches, F and its inliers,
 * for er_pipeline_rectify by one method or several. */
int er_pipeline_fit(er_pipeline_result *out, const er_image *im0, const er_image *im1,
                    const er_pipeline_params *p, er_error *err);

/* The same, taking the images over (er_match_images_release): *im0, *im1
 * deleted and NULL on return. */
int er_pipeline_fit_release(er_pipeline_result *out, er_image **im0, er_image **im1,
                            const er_pipeline_params *p, er_error *err);

/* Stage 3 again, by another method (name) under pp, on the F and inliers of
 * a result of stages 1 and 2. */
int er_pipeline_rectify(er_rectified *out, const er_pipeline_result *r, er_rectifier method,
                        const char *name, const er_pair_params *pp, er_error *err);

void er_pipeline_result_free(er_pipeline_result *r);

#ifdef __cplusplus
}
#endif

#endif
