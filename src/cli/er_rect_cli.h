/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rect_cli.h - the command line shared by the uncalibrated rectifiers:
 *   rectify_X [options] im0.png im1.png F.txt inliers.txt H0.txt H1.txt
 * so that the demo and users can swap them.  Each executable's main is one
 * call to er_rect_cli_main with its method. */
#ifndef ER_RECT_CLI_H
#define ER_RECT_CLI_H

#include "er_cli.h"
#include "er_rectify.h"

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

/* The keys every rectifier prints (er_rect_cli_main), for its declaration;
 * a method adds its own (the quasi-Euclidean model's). */
#define ER_KEYS_RECTIFIER                                                                \
    ER_KEYS_FRAME ER_KEYS_RECT_ERRORS ER_KEYS_DISPARITY                                   \
    "condition_residual epipole0 epipole1 warning "

/* The frame mode named by --frame (full | valid | input). */
er_frame er_rect_cli_frame(const char *name);

/* key=value lines of a framing and of the errors (e may be NULL: no
 * matches; er_rect_errors_compute, before the outputs are written):
 * output_size=, frame_shift_px=, frame_scale=, inliers_outside=,
 * valid_fraction=, rect_error_*, disparity_min/max (robust),
 * disparity_raw_min/max, disparity_inside_fraction=. */
void er_rect_cli_print(const er_frame_result *f, const er_rect_errors *e);

/* The disparity lines alone. */
void er_rect_cli_print_disparity(const er_disparity *d);

#endif
