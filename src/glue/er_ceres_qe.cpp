/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
// er_ceres_qe.cpp - the quasi-Euclidean solve (er_qe_solve.h) by Ceres
// Solver, and the rectifier built on it.  Exceptions never cross the C
// interface.
#include "er_qe_solve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <ceres/ceres.h>

#include "er_ceres_common.h"
#include "er_linalg.h"

using er_ceres::lm_options;

namespace {

// One match: the residual of eq. 36 with the analytic Jacobian of eq. 37,
// over 7 parameters (two focals) or 6 (one focal: beta0 = beta1, the two
// beta columns of the Jacobian summed).
class QeCost : public ceres::CostFunction {
public:
    QeCost(const er_match &m, const er_qe_sizes &s, int np) : m_(m), s_(s), np_(np)
    {
        set_num_residuals(1);
        mutable_parameter_block_sizes()->push_back(np);
    }
    bool Evaluate(double const *const *p, double *r, double **J) const override
    {
        double q[ER_QE_NPARAM], g[ER_QE_NPARAM];
        std::memcpy(q, p[0], sizeof(double) * 6);
        q[6] = np_ == 7 ? p[0][6] : p[0][5];
        r[0] = er_qe_residual(J && J[0] ? g : nullptr, q, &s_, &m_);
        if (J && J[0]) {
            for (int j = 0; j < 6; j++)
                J[0][j] = g[j];
            if (np_ == 7)
                J[0][6] = g[6];
            else
                J[0][5] += g[6];
        }
        return std::isfinite(r[0]);
    }

private:
    er_match m_;
    er_qe_sizes s_;
    int np_;
};

// The weak prior of er_quasi_euclidean.h on the betas: weight * beta_k.
class BetaPrior : public ceres::CostFunction {
public:
    BetaPrior(double weight, int np) : w_(weight), np_(np)
    {
        set_num_residuals(np - 5);
        mutable_parameter_block_sizes()->push_back(np);
    }
    bool Evaluate(double const *const *p, double *r, double **J) const override
    {
        for (int k = 0; k < np_ - 5; k++)
            r[k] = w_ * p[0][5 + k];
        if (J && J[0])
            for (int k = 0; k < np_ - 5; k++)
                for (int j = 0; j < np_; j++)
                    J[0][k * np_ + j] = j == 5 + k ? w_ : 0;
        return true;
    }

private:
    double w_;
    int np_;
};

void full_params(double *q, const double *p, int np)
{
    std::memcpy(q, p, sizeof(double) * 6);
    q[6] = np == 7 ? p[6] : p[5];
}

double qe_rms(const double *p, const er_match *m, int n, const er_qe_sizes *s)
{
    double c = 0;
    for (int i = 0; i < n; i++) {
        double e = er_qe_residual(nullptr, p, s, &m[i]);
        c += e * e;
    }
    return std::sqrt(c / n);
}

struct QeFit {
    double p[ER_QE_NPARAM], rms, initial;
    int iterations;
    const char *stop;
};

// One model (np = 6 or 7) from the five starts of beta; the lowest
// objective kept.  prior: with the weak prior on beta, or without.
bool qe_fit(QeFit *best, const er_match *m, int n, const er_qe_sizes *s, int np, bool with_prior)
{
    static const double starts[5] = {0, -1, -0.5, 0.5, 1};
    const double prior = with_prior ? 0.1 * std::sqrt((double)n) : 0.0;
    bool have = false;
    for (int k = 0; k < 5; k++) {
        double p[ER_QE_NPARAM] = {0, 0, 0, 0, 0, starts[k], starts[k]}, q[ER_QE_NPARAM];
        ceres::Problem problem;
        for (int i = 0; i < n; i++)
            problem.AddResidualBlock(new QeCost(m[i], *s, np), nullptr, p);
        if (with_prior)
            problem.AddResidualBlock(new BetaPrior(prior, np), nullptr, p);
        for (int j = 5; j < np; j++) {
            problem.SetParameterLowerBound(p, j, -1.0);
            problem.SetParameterUpperBound(p, j, 1.0);
        }
        full_params(q, p, np);
        double r0 = qe_rms(q, m, n, s);
        ceres::Solver::Summary sum;
        ceres::Solve(lm_options(500), &problem, &sum);
        full_params(q, p, np);
        double r1 = qe_rms(q, m, n, s);
        if (!std::isfinite(r1))
            continue;
        // the objective includes the prior: compare starts by it
        double obj = r1 * r1 + prior * prior / n * (p[5] * p[5] + (np == 7 ? p[6] * p[6] : p[5] * p[5]));
        double best_obj = have ? best->rms * best->rms + prior * prior / n *
                                     (best->p[5] * best->p[5] + best->p[6] * best->p[6])
                               : 0;
        if (!have || obj < best_obj) {
            have = true;
            std::memcpy(best->p, q, sizeof q);
            best->rms = r1;
            best->initial = r0;
            best->iterations = (int)sum.iterations.size() - 1;
            best->stop = sum.termination_type == ceres::CONVERGENCE ? "converged"
                         : sum.termination_type == ceres::NO_CONVERGENCE ? "iteration_limit"
                                                                         : "failure";
        }
    }
    return have;
}

// The standard deviation of the betas at a fit (the largest of the model's):
// sigma^2 [(J^T J)^-1]_bb with sigma^2 = RSS / (n - np), J the Jacobian of
// the residuals (Gauss-Newton).  Large when the data leave the focal free.
double beta_sigma(const QeFit &f, const er_match *m, int n, const er_qe_sizes *s, int np)
{
    double JtJ[49] = {0}, worst = 0;
    for (int i = 0; i < n; i++) {
        double g[ER_QE_NPARAM], J[7];
        er_qe_residual(g, f.p, s, &m[i]);
        for (int j = 0; j < 6; j++)
            J[j] = g[j];
        if (np == 7)
            J[6] = g[6];
        else
            J[5] += g[6];
        for (int a = 0; a < np; a++)
            for (int b = 0; b < np; b++)
                JtJ[a * np + b] += J[a] * J[b];
    }
    double s2 = f.rms * f.rms * n / std::max(1, n - np);
    for (int k = 5; k < np; k++) {
        double A[49], e[7] = {0};
        std::memcpy(A, JtJ, sizeof A);
        e[k] = 1;
        if (!er_solve(A, e, np))
            return HUGE_VAL;
        worst = std::max(worst, std::sqrt(std::fabs(s2 * e[k])));
    }
    return worst;
}

// The 99% quantile of F(1, d) = t(d)_{0.995}^2, by the Cornish-Fisher
// expansion of Student's t (exact to 1e-3 for d >= 5).
double f1_quantile99(double d)
{
    const double z = 2.5758293035489;
    double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
    double t = z + (z3 + z) / (4 * d) + (5 * z5 + 16 * z3 + 3 * z) / (96 * d * d) +
               (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * d * d * d);
    return t * t;
}

} // namespace

extern "C" int er_qe_solve(er_qe_result *res, const er_match *m, int n,
                           const er_qe_sizes *s, er_error *err)
{
    if (n < 8)
        return er_fail(err, ER_ERR, "quasi-Euclidean: %d inliers, at least 8 needed", n);
    try {
        // each model fitted by the data alone; refitted with the weak prior
        // when its beta is not determined to +-0.1 (+-11% of the focal)
        QeFit one, two;
        if (!qe_fit(&one, m, n, s, 6, false))
            return er_fail(err, ER_ERR, "quasi-Euclidean: no convergence");
        res->beta_sigma = beta_sigma(one, m, n, s, 6);
        res->prior_used = res->beta_sigma > 0.1;
        if (res->prior_used && !qe_fit(&one, m, n, s, 6, true))
            return er_fail(err, ER_ERR, "quasi-Euclidean: no convergence");
        bool have_two = qe_fit(&two, m, n, s, 7, false);
        if (have_two && (res->prior_used || beta_sigma(two, m, n, s, 7) > 0.1))
            have_two = qe_fit(&two, m, n, s, 7, true);
        double rss1 = one.rms * one.rms * n, rss2 = have_two ? two.rms * two.rms * n : rss1;
        res->rms_one = one.rms;
        res->rms_two = have_two ? two.rms : NAN;
        res->f_threshold = f1_quantile99(n - 7.0);
        res->f_stat = have_two && rss2 > 0 ? (rss1 - rss2) / (rss2 / (n - 7.0)) : 0;
        res->two_focals = have_two && res->f_stat > res->f_threshold;
        const QeFit &f = res->two_focals ? two : one;
        std::memcpy(res->p, f.p, sizeof f.p);
        res->initial_rms = f.initial;
        res->final_rms = f.rms;
        res->iterations = f.iterations;
        std::snprintf(res->stop, sizeof res->stop, "%s", f.stop);
        return ER_OK;
    } catch (const std::exception &e) {
        return er_fail(err, ER_ERR, "Ceres failed: %s", e.what());
    }
}

extern "C" int er_rectify_quasi_euclidean(double *H0, double *H1, const er_rect_input *in,
                               er_error *err)
{
    er_qe_result r;
    er_qe_sizes s = {in->w0, in->h0, in->w1, in->h1};
    double alpha[2];
    const int n = in->n > ER_QE_MAX_INLIERS ? ER_QE_MAX_INLIERS : in->n;
    std::vector<er_match> sub;
    try {
        for (int i = 0; n < in->n && i < n; i++) /* evenly strided */
            sub.push_back(in->m[(long)i * in->n / n]);
    } catch (...) {
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    }
    if (er_qe_solve(&r, n < in->n ? sub.data() : in->m, n, &s, err) != ER_OK)
        return ER_ERR;
    er_qe_homographies(H0, H1, alpha, r.p, &s);
    if (in->report)
        snprintf(in->report, ER_REPORT_SIZE,
                 "initial_error_px=%.6g\nfinal_error_px=%.6g\niterations=%d\n"
                 "solver_stop=%s\nmodel=%s\nfocal_px=%.6g\nfocals_px=%.6g %.6g\n"
                 "one_focal_error_px=%.6g\ntwo_focals_error_px=%.6g\n"
                 "model_test_F=%.4g\nmodel_test_threshold=%.4g\nbeta_sigma=%.3g\n"
                 "focal_prior=%s\ninliers_used=%d\n%s",
                 r.initial_rms, r.final_rms, r.iterations, r.stop,
                 r.two_focals ? "two_focals" : "one_focal", sqrt(alpha[0] * alpha[1]),
                 alpha[0], alpha[1], r.rms_one, r.rms_two, r.f_stat, r.f_threshold,
                 r.beta_sigma, r.prior_used ? "on" : "off", n,
                 strcmp(r.stop, "iteration_limit") == 0
                     ? "warning=the quasi-Euclidean solver stopped at its iteration limit\n"
                     : "");
    return ER_OK;
}
