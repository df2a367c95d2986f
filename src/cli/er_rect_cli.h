/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rect_cli.h - the command line shared by the uncalibrated rectifiers:
 *   rectify_X [options] im0.png im1.png F.txt inliers.txt H0.txt H1.txt
 * so that the demo and users can swap them.  Each executable's main is one
 * call to er_rect_cli_main with its method. */
#ifndef ER_RECT_CLI_H
#define ER_RECT_CLI_H

#include "er_cli.h"
#include "er_rectify.h"
#include "er_rectification.h"
#include "er_rectify_pair.h"

/* Parse, read, rectify (check epipoles, method, orientation, framing), write
 * H0 and H1, print the figures.  exact: the method rectifies F exactly (the
 * condition F ~ H1^T [i]_x H0 is then checked); 0 for a method that fits
 * the inliers (quasi-Euclidean), whose condition residual is only printed.
 * Returns the exit status. */
/* ER_OK when F (normalised) is a fundamental matrix: rank 2, its second
 * singular value not negligible; else the message names the file. */
int er_rect_cli_check_F(const double *F, const char *name, er_error *err);

int er_rect_cli_main(int argc, char **argv, const char *prog, const char *purpose,
                     er_rectifier method, int exact, const char *keys);

/* The rectification file rf written to rect (NULL: not) and in OpenCV's
 * form to opencv (NULL: not). */
int er_rect_cli_write(const char *rect, const char *opencv, const er_rectification *rf,
                      er_error *err);

/* One image's rectification read by the tools downstream (warp_epipolar,
 * rectify_points): path is a rectification file (er_rectfile.h) - then
 * side_name (--side, "0" or "1") must say which of its images, and the
 * lens comes from it (lens_path, --lens, must then be NULL) - or a bare 3x3
 * homography, with its lens from lens_path's line `side` (side_name, 0 when
 * NULL) or none.  H is normalised; is_rect says which. */
typedef struct {
    int side, is_rect, have_lens; /* have_lens: a lens that is not a pinhole */
    double H[9];
    er_lens L;
    er_rectification rf;          /* the whole file when is_rect */
} er_rect_cli_image;

int er_rect_cli_image_read(er_rect_cli_image *im, const char *path, const char *side_name,
                           const char *lens_path, er_error *err);

#define ER_OPT_SIDE(name, what)                                                          \
    {"side", ER_OPT_CHOICE, (name), NULL, 0, 0, "0|1", NULL,                            \
     "which image of the pair: its homography, lens and canvas in a rectification file " \
     "(needed with one); " what " (0 when not given)", 0}

/* The keys every rectifier prints (er_rect_cli_main), for its declaration;
 * a method adds its own (the quasi-Euclidean model's). */
#define ER_KEYS_RECTIFIER                                                                \
    ER_KEYS_FRAME ER_KEYS_RECT_ERRORS ER_KEYS_DISPARITY                                   \
    "condition_residual epipole0 epipole1 warning "

/* The keys of the quasi-Euclidean method's report (er_qe_solve.h). */
#define ER_KEYS_QUASI_EUCLIDEAN                                                          \
    "initial_error_px final_error_px iterations solver_stop model "                     \
    "focal_px focals_px one_focal_error_px two_focals_error_px "                        \
    "model_test_F model_test_threshold beta_sigma focal_prior inliers_used "

/* The frame mode named by --frame (full | valid | input). */
#define ER_OPT_FRAME(name)                                                              \
    {"frame", ER_OPT_CHOICE, (name), "valid", 0, 0, "full|valid|input", NULL,           \
     "output framing: valid, the largest rectangle inside both images holding every "   \
     "inlier, at their native resolution; full, both images whole; input, image 0's "   \
     "size", 0}
#define ER_OPT_RECT(file)                                                               \
    {"rect", ER_OPT_STRING, (file), NULL, 0, 0, NULL, "FILE",                           \
     "also write the rectification file (method, F, each image's size, lens, H and "     \
     "canvas: src/io/er_rectfile.h), what warp_epipolar, compose_pair, rectify_points, " \
     "disparity and rectify_metrics read", 'o'}
#define ER_OPT_OPENCV(file)                                                             \
    {"opencv", ER_OPT_STRING, (file), NULL, 0, 0, NULL, "FILE",                         \
     "also write the rectification in OpenCV's terms (cv::FileStorage YAML: H0, H1, "    \
     "canvas, K, D, P = H K for cv2.initUndistortRectifyMap)", 'o'}
er_frame er_rect_cli_frame(const char *name);

/* key=value lines of a framing and of the errors (e may be NULL: no
 * matches; er_rect_errors_compute, before the outputs are written):
 * output_size=, frame_shift_px=, frame_scale=, inliers_outside=,
 * valid_fraction=, rect_error_*, disparity_min/max (robust),
 * disparity_raw_min/max, disparity_inside_fraction=. */
void er_rect_cli_print(const er_frame_result *f, const er_rect_errors *e);

/* What a rectifier prints of its result (after the frame and errors: the
 * condition residual, the epipoles, the method's report, the warning). */
void er_rect_cli_print_rectified(const er_rectified *rd);

/* The disparity lines alone. */
void er_rect_cli_print_disparity(const er_disparity *d);

#endif
