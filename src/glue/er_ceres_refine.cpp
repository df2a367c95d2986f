/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
// er_ceres_refine.cpp - the Sampson refinement of F (er_fund_refine.h) by
// Ceres Solver.  Exceptions never cross the C interface.
#include "er_fund_refine.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <ceres/ceres.h>

#include "er_ceres_common.h"
#include <ceres/rotation.h>

#include "er_fundamental.h"
#include "er_linalg.h"

#include <algorithm>

namespace {

using er_ceres::lm_options;

// The fixed part of the parametrisation: F = T1^T U0 R(wu) diag(1, sigma, 0)
// (V0 R(wv))^T T0, with T0, T1 the normalisations of the 8-point algorithm.
struct Basis {
    double U0[9], V0[9], T0[9], T1t[9];
};

// C = A B for 3x3 matrices of any scalar types (doubles, Jets).
template <typename A, typename B, typename C>
void mul(C *c, const A *a, const B *b)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

// F in pixels from the 7 parameters (the only templated numerics here: the
// residual and its gradient are er_fund_sampson's).
template <typename T>
void f_of_params(T *F, const Basis &b, const T *wu, const T *wv, const T *sigma)
{
    T Ru[9], Rv[9], U[9], V[9], Fn[9], A[9];
    ceres::AngleAxisToRotationMatrix(wu, ceres::RowMajorAdapter3x3(Ru));
    ceres::AngleAxisToRotationMatrix(wv, ceres::RowMajorAdapter3x3(Rv));
    mul(U, b.U0, Ru);
    mul(V, b.V0, Rv);
    for (int i = 0; i < 3; i++) // Fn = U diag(1, sigma, 0) V^T
        for (int j = 0; j < 3; j++)
            Fn[3 * i + j] = U[3 * i] * V[3 * j] + sigma[0] * U[3 * i + 1] * V[3 * j + 1];
    mul(A, Fn, b.T0);
    mul(F, b.T1t, A);
}

// One match: its Sampson residual (er_fund_sampson, with its gradient in F)
// times the derivatives of F in the parameters (forward-mode Jets).
class SampsonCost : public ceres::SizedCostFunction<1, 3, 3, 1> {
  public:
    SampsonCost(const er_match &m, const Basis &b) : m_(m), b_(b) {}

    bool Evaluate(double const *const *p, double *r, double **J) const override
    {
        typedef ceres::Jet<double, 7> Jet;
        static const int size[3] = {3, 3, 1}, off[3] = {0, 3, 6};
        Jet wu[3], wv[3], sigma(p[2][0], 6), F[9];
        double Fd[9], g[9];
        for (int k = 0; k < 3; k++) {
            wu[k] = Jet(p[0][k], k);
            wv[k] = Jet(p[1][k], 3 + k);
        }
        f_of_params(F, b_, wu, wv, &sigma);
        for (int i = 0; i < 9; i++)
            Fd[i] = F[i].a;
        er_fund_sampson(r, g, Fd, &m_);
        for (int blk = 0; J && blk < 3; blk++)
            for (int k = 0; J[blk] && k < size[blk]; k++) {
                J[blk][k] = 0;
                for (int i = 0; i < 9; i++)
                    J[blk][k] += g[i] * F[i].v[off[blk] + k];
            }
        return true;
    }

  private:
    er_match m_;
    Basis b_;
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
        Basis b;
        double T1[9], T0i[9], T1i[9], T1it[9], Fn[9], s[3];
        if (!er_fund_normalization(b.T0, &m[0].x0, 4, n) ||
            !er_fund_normalization(T1, &m[0].x1, 4, n))
            return er_fail(err, ER_ERR, "refinement of F: all points coincide");
        er_mat3_transpose(b.T1t, T1);
        er_mat3_inverse(T0i, b.T0);
        er_mat3_inverse(T1i, T1);
        er_mat3_transpose(T1it, T1i);
        er_mat3_mul3(Fn, T1it, F, T0i); // Fn = T1^-T F T0^-1 = U0 diag(s) V0^T
        if (er_svd3(b.U0, s, b.V0, Fn) != 0 || !(s[0] > 0))
            return er_fail(err, ER_ERR, "refinement of F: SVD failed");
        double wu[3] = {0, 0, 0}, wv[3] = {0, 0, 0}, sigma = s[1] / s[0], G[9];
        ceres::Problem problem;
        for (int i = 0; i < n; i++)
            problem.AddResidualBlock(new SampsonCost(m[i], b), nullptr, wu, wv, &sigma);
        ceres::Solver::Summary sum;
        ceres::Solve(lm_options(100), &problem, &sum);
        f_of_params(G, b, wu, wv, &sigma);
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
