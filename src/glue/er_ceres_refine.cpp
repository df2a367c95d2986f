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

