/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* rectify_hartley - uncalibrated rectification of a pair from F and its inliers.
 * Hartley (1999): H1 sends e1 to infinity, H0 matched by least squares (seed 000 7.1).
 * The method is in er_hartley.h; the command line in er_rect_cli.h. */
#include "er_rect_cli.h"
#include "er_hartley.h"

int main(int argc, char **argv)
{
    return er_rect_cli_main(argc, argv, "rectify_hartley",
                            "Hartley (1999): H1 sends e1 to infinity, H0 matched by least squares (seed 000 7.1).",
                            er_rectify_hartley, 1, ER_KEYS_RECTIFIER);
}
