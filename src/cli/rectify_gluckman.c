/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* rectify_gluckman - uncalibrated rectification of a pair from F and its inliers.
 * Gluckman-Nayar (2001): least change of local area (seed 000 7.2).
 * The method is in er_gluckman.h; the command line in er_rect_cli.h. */
#include "er_rect_cli.h"
#include "er_gluckman.h"

int main(int argc, char **argv)
{
    return er_rect_cli_main(argc, argv, "rectify_gluckman",
                            "Gluckman-Nayar (2001): least change of local area (seed 000 7.2).",
                            er_rectify_gluckman, 1, ER_KEYS_RECTIFIER);
}
