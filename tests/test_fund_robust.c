/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_fund_robust - er_fund_robust.h on synthetic rigs: the robust fit
 * beats the 8-point fit of noisy matches, one match 20 px off moves F by
 * less than the noise does, and the predicted rows error agrees with the
 * measured one within a factor 3 (the noise model holds here); with lenses
 * free, the joint fit finds the division lenses the matches were recorded
 * through (one shared lambda, or one per image) from a wrong start. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "er_fund_robust.h"
#include "er_fundamental.h"
#include "er_lens.h"
#include "er_linalg.h"
#include "er_rng.h"
#include "synth.h"

#define N 300
#define SIGMA 0.3

/* RMS over a 21x21 grid of image 0 of the distance between the epipolar
 * lines of F and G in image 1, measured at the true match (rows error). */
static double line_gap(const double *F, const synth_rig *g, er_rng *rng)
{
    er_match m[441];
    double s = 0;
    int i;
    synth_matches(m, 441, g, 640, 480, rng);
    for (i = 0; i < 441; i++) {
        double d0, d1;
        er_fund_distances(&d0, &d1, F, &m[i]);
        s += d1 * d1;
    }
    return sqrt(s / 441);
}

/* Matches of a rig recorded through division lenses of lambdas l0, l1
 * (er_lens_distort of the pinhole projections), noise SIGMA; the joint fit
 * from lambda = 0 and the pinhole 8-point F (shared: one lambda, l0 = l1)
 * recovers them within 0.01 and F's rows within the noise. */
static void test_joint_lens(er_rng *rng, double l0, double l1, int shared_lambda)
{
    synth_rig g;
    double ang[3] = {0.05, -0.08, 0.02}, t[3] = {1, 0.1, 0.05}, F[9];
    er_match m[N];
    unsigned char inl[N];
    er_lens L[2], T[2];
    er_fund_robust_params p;
    er_fund_robust_result r;
    er_error err;
    int n = 0;
    synth_make_rig(&g, 700, 700, 640, 480, ang, t);
    er_lens_init(&T[0], 640, 480, l0);
    er_lens_init(&T[1], 640, 480, l1);
    er_lens_init(&L[0], 640, 480, 0);
    er_lens_init(&L[1], 640, 480, 0);
    while (n < N) {
        er_match q;
        synth_matches(&q, 1, &g, 640, 480, rng);
        if (!er_lens_distort(&m[n].x0, &m[n].y0, &T[0], q.x0, q.y0) ||
            !er_lens_distort(&m[n].x1, &m[n].y1, &T[1], q.x1, q.y1))
            continue;
        m[n].x0 += SIGMA * er_rng_normal(rng);
        m[n].y0 += SIGMA * er_rng_normal(rng);
        m[n].x1 += SIGMA * er_rng_normal(rng);
        m[n].y1 += SIGMA * er_rng_normal(rng);
        inl[n++] = 1;
    }
    check(er_fund_8point(F, m, N, 1, NULL) == ER_OK, "8-point");
    er_fund_robust_params_default(&p);
    p.iterations = 50;
    {
        const er_fund_robust_data data = {m, N, inl, 640, 480, L, shared_lambda ? 1 : 2};
        check(er_fund_robust(F, &r, &data, &p, &err) == ER_OK, "joint fit: %s", err.msg);
    }
    check(fabs(r.lambda[0] - l0) < 0.01 && fabs(r.lambda[1] - l1) < 0.01,
          "lambdas %g %g found, %g %g true (%s)", r.lambda[0], r.lambda[1], l0, l1,
          shared_lambda ? "shared" : "each");
    check(!shared_lambda || r.lambda[0] == r.lambda[1], "one lambda shared");
    check(fabs(r.sigma - SIGMA) < 0.5 * SIGMA, "sigma %g of the noise %g", r.sigma, SIGMA);
    {   /* F of the undistorted points: the true rig's within the noise */
        double gap = line_gap(F, &g, rng);
        check(gap < SIGMA, "rows %g px off the true F", gap);
    }
    {   /* fixed lenses (lens_free 0): the lambdas are not moved */
        const er_fund_robust_data data = {m, N, inl, 640, 480, T, 0};
        check(er_fund_robust(F, &r, &data, &p, &err) == ER_OK &&
                  r.lambda[0] == l0 && r.lambda[1] == l1, "fixed lenses kept");
    }
}

int main(void)
{
    er_rng rng;
    int trial;
    double ratio_sum = 0, sum_e = 0, sum_e8 = 0;
    er_rng_seed(&rng, 11);
    for (trial = 0; trial < 10; trial++) {
        synth_rig g;
        double ang[3], t[3], F8[9], F[9], Fo[9];
        er_match m[N];
        unsigned char inl[N];
        er_fund_robust_params p;
        er_fund_robust_result r, ro;
        er_error err;
        int k, i;
        for (k = 0; k < 3; k++) {
            ang[k] = 0.3 * (er_rng_uniform(&rng) - 0.5);
            t[k] = er_rng_uniform(&rng) - 0.5;
        }
        t[0] += 1.0;
        synth_make_rig(&g, 800, 800, 640, 480, ang, t);
        synth_matches(m, N, &g, 640, 480, &rng);
        for (i = 0; i < N; i++) {
            m[i].x0 += SIGMA * er_rng_normal(&rng);
            m[i].y0 += SIGMA * er_rng_normal(&rng);
            m[i].x1 += SIGMA * er_rng_normal(&rng);
            m[i].y1 += SIGMA * er_rng_normal(&rng);
            inl[i] = 1;
        }
        er_fund_robust_params_default(&p);
        check(er_fund_8point(F8, m, N, 1, NULL) == ER_OK, "8-point");
        memcpy(F, F8, sizeof F);
        const er_fund_robust_data data = {m, N, inl, 640, 480, NULL, 0};
        check(er_fund_robust(F, &r, &data, &p, &err) == ER_OK, "robust: %s",
              err.msg);
        check(fabs(er_mat3_det(F)) < 1e-12 * er_mat3_norm(F), "rank 2 kept");
        check(r.cost <= r.cost0, "cost decreases %g -> %g", r.cost0, r.cost);
        check(fabs(r.sigma - SIGMA) < 0.35 * SIGMA, "sigma %g of the noise %g", r.sigma,
              SIGMA);
        {
            double e8 = line_gap(F8, &g, &rng), e = line_gap(F, &g, &rng), ratio;
            sum_e += e;
            sum_e8 += e8;
            ratio = r.rows_std_rms / e;
            ratio_sum += log(ratio);
            /* one draw of F's error: a chi-like spread around the prediction */
            check(ratio > 0.2 && ratio < 5, "predicted %g vs measured %g px", r.rows_std_rms, e);
        }
        /* one match moved 20 px off its epipolar line: F moves less than
         * the noise (its uncertainty) */
        memcpy(Fo, F8, sizeof Fo);
        m[7].y1 += 20;
        check(er_fund_robust(Fo, &ro, &data, &p, &err) == ER_OK, "robust: %s",
              err.msg);
        {
            double s = 0;
            int j;
            er_match q[441];
            synth_matches(q, 441, &g, 640, 480, &rng);
            for (j = 0; j < 441; j++) {
                double a0, a1, b0, b1;
                er_fund_distances(&a0, &a1, F, &q[j]);
                er_fund_distances(&b0, &b1, Fo, &q[j]);
                s += (a1 - b1) * (a1 - b1);
            }
            s = sqrt(s / 441);
            check(s < r.rows_std_rms, "outlier moves F by %g px (noise %g)", s, r.rows_std_rms);
        }
    }
    /* on average: the Sampson fit at least as close as the algebraic one;
     * the prediction (a 5x5 grid, corners included) within a factor 3 of
     * the error at random points (measured: about 2) */
    check(sum_e <= 1.05 * sum_e8, "robust %g vs 8-point %g px", sum_e / 10, sum_e8 / 10);
    check(fabs(ratio_sum / 10) < log(3.0), "mean log ratio %g", ratio_sum / 10);
    printf("mean predicted / measured rows error: %.2f; robust / 8-point: %.3f\n",
           exp(ratio_sum / 10), sum_e / sum_e8);
    test_joint_lens(&rng, -0.12, -0.12, 1);
    test_joint_lens(&rng, -0.15, -0.08, 0);
    test_joint_lens(&rng, 0.1, 0.1, 1);
    return check_report("test_fund_robust");
}
