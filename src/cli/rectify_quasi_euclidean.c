/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* rectify_quasi_euclidean - uncalibrated rectification by the quasi-Euclidean
 * method of Fusiello & Irsara (2008), seed 000 section 6: two rotations and a
 * focal length fitted to the inliers with Ceres (Levenberg-Marquardt,
 * analytic Jacobian).  F is used only for the epipole check and the report;
 * the method is in er_quasi_euclidean.h, the command line in er_rect_cli.h.
 * Prints also initial_error_px=, final_error_px= (RMS of the residual of
 * eq. 36 before and after), iterations=, focal_px=, inliers_used= (at most
 * ER_QE_MAX_INLIERS: an evenly strided subset of more). */
#include "er_qe_solve.h"
#include "er_rect_cli.h"

int main(int argc, char **argv)
{
    return er_rect_cli_main(argc, argv, "rectify_quasi_euclidean",
                            "Quasi-Euclidean (Fusiello-Irsara 2008): H = K R K^-1 fitted "
                            "to the inliers (seed 000 6).",
                            er_rectify_quasi_euclidean, 0,
                            ER_KEYS_RECTIFIER ER_KEYS_QUASI_EUCLIDEAN);
}
