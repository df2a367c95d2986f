/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* rectify_loop_zhang - uncalibrated rectification of a pair from F and its inliers.
 * Loop-Zhang (1999): projective, similarity and shear parts of least distortion (seed 000 7.3).
 * The method is in er_loop_zhang.h; the command line in er_rect_cli.h. */
#include "er_rect_cli.h"
#include "er_loop_zhang.h"

int main(int argc, char **argv)
{
    return er_rect_cli_main(argc, argv, "rectify_loop_zhang",
                            "Loop-Zhang (1999): projective, similarity and shear parts of least distortion (seed 000 7.3).",
                            er_rectify_loop_zhang, 1, ER_KEYS_RECTIFIER);
}
