/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
// er_ceres.cpp - glue between the C library and Ceres Solver (the only C++
// of the project besides the OpenCV shim).  Each function sets the solver's
// options (Levenberg-Marquardt, silent) and returns its result through the
// plain C interface of its header; exceptions never cross it.
#include "er_fund_refine.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "er_fundamental.h"
#include "er_linalg.h"

#include <algorithm>

namespace {

// The options of every solve here: Levenberg-Marquardt, dense QR (few
// parameters), silent (Ceres would print its report), one thread.
ceres::Solver::Options lm_options(int max_iterations)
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

// Sampson distance of one match under F = T1^T (U diag(1, sigma, 0) V^T) T0,
// with U = U0 R(wu), V = V0 R(wv).
struct SampsonCost {
    SampsonCost(const er_match &m, const double *U0, const double *V0,
                const double *T0, const double *T1)
        : m_(m)
    {
        std::memcpy(U0_, U0, sizeof U0_);
        std::memcpy(V0_, V0, sizeof V0_);
        std::memcpy(T0_, T0, sizeof T0_);
        std::memcpy(T1_, T1, sizeof T1_);
    }

    template <typename T>
    bool operator()(const T *wu, const T *wv, const T *sigma, T *r) const
    {
        T Ru[9], Rv[9], U[9], V[9], Fn[9], F[9];
        ceres::AngleAxisToRotationMatrix(wu, ceres::RowMajorAdapter3x3(Ru));
        ceres::AngleAxisToRotationMatrix(wv, ceres::RowMajorAdapter3x3(Rv));
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                U[3 * i + j] = T(0);
                V[3 * i + j] = T(0);
                for (int k = 0; k < 3; k++) {
                    U[3 * i + j] += T(U0_[3 * i + k]) * Ru[3 * k + j];
                    V[3 * i + j] += T(V0_[3 * i + k]) * Rv[3 * k + j];
                }
            }
        // Fn = U diag(1, sigma, 0) V^T
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                Fn[3 * i + j] = U[3 * i] * V[3 * j] + sigma[0] * U[3 * i + 1] * V[3 * j + 1];
        // F = T1^T Fn T0 (T diagonal scale s and translation): pixels
        const double s0 = T0_[0], s1 = T1_[0];
        T A[9];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                T v = Fn[3 * i + j] * T(s0);
                if (j == 2) v = Fn[3 * i] * T(T0_[2]) + Fn[3 * i + 1] * T(T0_[5]) + Fn[3 * i + 2];
                A[3 * i + j] = v; // A = Fn T0
            }
        for (int j = 0; j < 3; j++) {
            F[j] = T(s1) * A[j];
            F[3 + j] = T(s1) * A[3 + j];
            F[6 + j] = T(T1_[2]) * A[j] + T(T1_[5]) * A[3 + j] + A[6 + j];
        }
        const double x0 = m_.x0, y0 = m_.y0, x1 = m_.x1, y1 = m_.y1;
        T l1a = F[0] * x0 + F[1] * y0 + F[2];
        T l1b = F[3] * x0 + F[4] * y0 + F[5];
        T l1c = F[6] * x0 + F[7] * y0 + F[8];
        T l0a = F[0] * x1 + F[3] * y1 + F[6];
        T l0b = F[1] * x1 + F[4] * y1 + F[7];
        T num = x1 * l1a + y1 * l1b + l1c;
        T den = sqrt(l1a * l1a + l1b * l1b + l0a * l0a + l0b * l0b);
        r[0] = num / den;
        return true;
    }

    er_match m_;
    double U0_[9], V0_[9], T0_[9], T1_[9];
};

double sampson_cost(const double *F, const er_match *m, int n)
{
    double c = 0;
    for (int i = 0; i < n; i++)
        c += er_fund_sampson2(F, &m[i]);
    return c;
}

} // namespace

extern "C" int er_fund_refine_sampson(double *F, const er_match *m, int n,
                                      er_error *err)
{
    if (n < 8)
        return er_fail(err, ER_ERR, "refinement of F: %d matches, at least 8 needed", n);
    try {
        double T0[9], T1[9], T0i[9], T1i[9], T1it[9], Fn[9], U0[9], V0[9], s[3];
        if (!er_fund_normalization(T0, &m[0].x0, 4, n) ||
            !er_fund_normalization(T1, &m[0].x1, 4, n))
            return er_fail(err, ER_ERR, "refinement of F: all points coincide");
        er_mat3_inverse(T0i, T0);
        er_mat3_inverse(T1i, T1);
        er_mat3_transpose(T1it, T1i);
        // Fn = T1^-T F T0^-1
        er_mat3_mul(Fn, T1it, F);
        er_mat3_mul(Fn, Fn, T0i);
        if (er_svd3(U0, s, V0, Fn) != 0 || !(s[0] > 0))
            return er_fail(err, ER_ERR, "refinement of F: SVD failed");
        double wu[3] = {0, 0, 0}, wv[3] = {0, 0, 0}, sigma = s[1] / s[0];
        ceres::Problem problem;
        for (int i = 0; i < n; i++)
            problem.AddResidualBlock(
                new ceres::AutoDiffCostFunction<SampsonCost, 1, 3, 3, 1>(
                    new SampsonCost(m[i], U0, V0, T0, T1)),
                nullptr, wu, wv, &sigma);
        ceres::Solver::Summary sum;
        ceres::Solve(lm_options(100), &problem, &sum);
        // rebuild F
        double Ru[9], Rv[9], U[9], V[9], S[9] = {1, 0, 0, 0, sigma, 0, 0, 0, 0}, G[9];
        ceres::AngleAxisToRotationMatrix(wu, ceres::RowMajorAdapter3x3(Ru));
        ceres::AngleAxisToRotationMatrix(wv, ceres::RowMajorAdapter3x3(Rv));
        er_mat3_mul(U, U0, Ru);
        er_mat3_mul(V, V0, Rv);
        er_mat3_transpose(V, V);
        er_mat3_mul(G, U, S);
        er_mat3_mul(G, G, V);
        // F = T1^T G T0
        double T1t[9];
        er_mat3_transpose(T1t, T1);
        er_mat3_mul(G, T1t, G);
        er_mat3_mul(G, G, T0);
        er_mat3_normalize(G);
        for (int i = 0; i < 9; i++)
            if (!std::isfinite(G[i]))
                return ER_OK; // keep the linear estimate
        if (sampson_cost(G, m, n) < sampson_cost(F, m, n))
            std::memcpy(F, G, sizeof G);
        return ER_OK;
    } catch (const std::exception &e) {
        return er_fail(err, ER_ERR, "Ceres failed: %s", e.what());
    } catch (...) {
        return er_fail(err, ER_ERR, "Ceres failed");
    }
}

// ---- quasi-Euclidean rectification (er_quasi_euclidean.h) ----
#include "er_quasi_euclidean.h"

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
