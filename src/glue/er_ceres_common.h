/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
// er_ceres_common.h - the solver options shared by the Ceres glue files.
#ifndef ER_CERES_COMMON_H
#define ER_CERES_COMMON_H

#include <ceres/ceres.h>

namespace er_ceres {

// The options of every solve here: Levenberg-Marquardt, dense QR (few
// parameters), silent (Ceres would print its report), one thread.
inline ceres::Solver::Options lm_options(int max_iterations)
{
    ceres::Solver::Options opt;
    opt.minimizer_type = ceres::TRUST_REGION;
    opt.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    opt.linear_solver_type = ceres::DENSE_QR;
    opt.max_num_iterations = max_iterations;
    opt.minimizer_progress_to_stdout = false;
    opt.logging_type = ceres::SILENT;
    opt.num_threads = 1;
    return opt;
}

} // namespace er_ceres

#endif
