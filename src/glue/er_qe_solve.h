/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_qe_solve.h - the solve of the quasi-Euclidean model (lib/er_quasi_euclidean.h,
 * which describes it) by Ceres, and the rectifier built on it.  Implemented
 * in er_ceres_qe.cpp. */
#ifndef ER_QE_SOLVE_H
#define ER_QE_SOLVE_H

#include "er_quasi_euclidean.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double initial_rms, final_rms; /* RMS of E over the inliers, pixels */
    int iterations;                /* Levenberg-Marquardt iterations */
    char stop[32];                 /* why the solver stopped: "converged",
                                      "iteration_limit" or "failure" */
    int two_focals;                /* the model kept */
    double rms_one, rms_two;       /* RMS of both models */
    double f_stat, f_threshold;    /* the model-selection test */
    double beta_sigma;             /* standard deviation of beta (one focal) */
    int prior_used;                /* the weak prior was needed */
    double p[ER_QE_NPARAM];        /* beta0 = beta1 for one focal */
} er_qe_result;

/* Minimise sum E_i^2 over the inliers (the solve described above).
 * Implemented in er_ceres_qe.cpp. */
int er_qe_solve(er_qe_result *res, const er_match *m, int n, const er_qe_sizes *s,
                er_error *err);

/* The rectifier interface of er_rectify.h (uses only the inliers); writes
 * its figures as key=value lines into in->report (initial_error_px=, ...). */
int er_rectify_quasi_euclidean(double *H0, double *H1, const er_rect_input *in,
                               er_error *err);

#ifdef __cplusplus
}
#endif

#endif
