/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rectify_pair.h - the rectification of a pair in one call: from F, the
 * inliers and the image sizes (er_rect_input) to the two framed homographies
 * of a method (er_rectifier: er_rectify_hartley, er_rectify_loop_zhang,
 * er_rectify_gluckman, er_rectify_quasi_euclidean, er_rectify_calibrated -
 * the cameras in in->data -, or any other), with the
 * checks every rectifier program makes:
 *   1. the inliers fit F (er_rect_check_inliers), unless check_inliers is 0;
 *   2. no epipole inside an image or within margin diagonals of it
 *      (er_rect_check_epipoles);
 *   3. the method; when it is exact, its homographies must rectify F
 *      (F ~ H1^T [i]_x H0, er_rect_condition < 1e-6), else an internal error;
 *   4. the orientation of the originals kept (er_rect_orient), the framing
 *      (er_rect_frame), both homographies at unit norm;
 *   5. the strong distortions of either image said (er_metrics_distortion).
 *
 *     er_pair_params p;
 *     er_pair pr;
 *     er_pair_params_default(&p);
 *     if (er_rectify_pair(&pr, er_rectify_loop_zhang, &in, &p, &err) == ER_OK)
 *         ... pr.H0, pr.H1, pr.frame.W x pr.frame.H ...
 */
#ifndef ER_RECTIFY_PAIR_H
#define ER_RECTIFY_PAIR_H

#include "er_error.h"
#include "er_rectification.h"
#include "er_rectify.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int check_inliers;      /* step 1 (1); 0 for a method that does not use
                               them (er_rectify_calibrated: its matches are
                               only measured) */
    double margin;          /* epipoles refused within margin diagonals (0.02) */
    int exact;              /* the method rectifies F exactly: checked (1) */
    er_frame_options frame; /* the framing (valid, area ratio 4, offset free) */
} er_pair_params;

void er_pair_params_default(er_pair_params *p);

typedef struct {
    double H0[9], H1[9];    /* original pixels -> rectified pixels, unit norm */
    er_frame_result frame;  /* the canvas and its figures */
    double condition;       /* er_rect_condition(F, H0, H1) */
    char warning[600];      /* the distortions beyond the limits, or "" */
} er_pair;

/* The rectification of in by method under p (steps above).  On failure err
 * says which step refused and why; *out is then undefined. */
int er_rectify_pair(er_pair *out, er_rectifier method, const er_rect_input *in,
                    const er_pair_params *p, er_error *err);

/* The whole of a rectifier program's work on recorded matches, shared by
 * the rectifier programs and the pipeline (er_pipeline.h), so that both give
 * the same numbers: in->F at any scale (normalised here; refused when not of
 * rank 2, er_rect_check_F), its epipoles set here, in->m the inliers in
 * recorded pixels (refused outside the images; undistorted here by
 * in->lens when it is not NULL), then er_rectify_pair by method under p, the
 * errors of the (undistorted) inliers, and the record of the rectification
 * file (method `name`, p's framing).  On failure, culprit says which input
 * was refused: 'F', 'm' (the inliers: outside the images, or not fitting
 * F), or 0 (the method, the framing).  The method's report goes to
 * out->report (in->report is not used). */
typedef struct {
    er_pair pair;
    er_rect_errors errors;   /* when have_errors (in->n > 0) */
    int have_errors;
    double e0[3], e1[3];     /* the epipoles of F */
    er_rectification rect;   /* the record of the rectification file */
    char report[ER_REPORT_SIZE]; /* the method's own key=value lines */
    char culprit;
} er_rectified;

int er_rectify_recorded(er_rectified *out, er_rectifier method, const char *name,
                        const er_rect_input *in, const er_pair_params *p, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
