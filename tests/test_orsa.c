/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_orsa - ORSA on synthetic scenes with Gaussian noise (sigma 0.5 px) and
 * 0%, 30%, 60%, 80% uniformly random outliers: recall of the true inliers,
 * rejection of the outliers, accuracy of F; plain RANSAC; failures. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "er_fund_estimate.h"
#include "er_fundamental.h"
#include "synth.h"

/* One scene; returns the recall of the true inliers (checked >= 90% here,
 * its mean over seeds >= 95% by the caller). */
static double scene(double outlier_ratio, int ninl, unsigned seed, int ransac, int iterations)
{
    const double w = 640, h = 480, sigma = 0.5;
    int nout = (int)lround(ninl * outlier_ratio / (1 - outlier_ratio));
    int n = ninl + nout, i, kept_in = 0, kept_out = 0;
    er_match *m = malloc((size_t)n * sizeof *m), *clean = malloc((size_t)ninl * sizeof *clean);
    unsigned char *inl = malloc((size_t)n), *truth = malloc((size_t)n);
    double ang[3] = {0.05, 0.25, -0.03}, t[3] = {1, 0.1, 0.2}, s2 = 0;
    synth_rig g;
    er_rng rng;
    er_fund_params p;
    er_fund_result res;
    er_error err;
    er_rng_seed(&rng, seed);
    synth_make_rig(&g, 700, 750, w, h, ang, t);
    synth_matches(clean, ninl, &g, w, h, &rng);
    /* shuffle inliers and outliers together */
    for (i = 0; i < n; i++)
        truth[i] = i < ninl;
    for (i = n - 1; i > 0; i--) {
        int j = (int)er_rng_below(&rng, (uint32_t)(i + 1));
        unsigned char tt = truth[i];
        truth[i] = truth[j];
        truth[j] = tt;
    }
    {
        int ci = 0;
        for (i = 0; i < n; i++) {
            if (truth[i]) {
                m[i] = clean[ci];
                m[i].x0 += sigma * er_rng_normal(&rng);
                m[i].y0 += sigma * er_rng_normal(&rng);
                m[i].x1 += sigma * er_rng_normal(&rng);
                m[i].y1 += sigma * er_rng_normal(&rng);
                clean[ci] = clean[ci]; /* keep noise-free copy */
                ci++;
            } else {
                m[i].x0 = er_rng_uniform(&rng) * (w - 1);
                m[i].y0 = er_rng_uniform(&rng) * (h - 1);
                m[i].x1 = er_rng_uniform(&rng) * (w - 1);
                m[i].y1 = er_rng_uniform(&rng) * (h - 1);
            }
            /* clamp noisy points into the image */
            m[i].x0 = fmin(fmax(m[i].x0, 0), w - 1);
            m[i].x1 = fmin(fmax(m[i].x1, 0), w - 1);
            m[i].y0 = fmin(fmax(m[i].y0, 0), h - 1);
            m[i].y1 = fmin(fmax(m[i].y1, 0), h - 1);
        }
    }
    er_fund_params_default(&p);
    p.seed = seed;
    p.iterations = iterations;
    if (ransac)
        p.ransac_threshold = 2.5;
    check(er_fund_estimate(&res, inl, &(er_fund_data){m, n, (int)w, (int)h, (int)w, (int)h},
                           &p, &err) == ER_OK,
          "estimate (outliers %.0f%%): %s", 100 * outlier_ratio, err.msg);
    for (i = 0; i < n; i++) {
        kept_in += truth[i] && inl[i];
        kept_out += !truth[i] && inl[i];
    }
    check(kept_in >= 0.9 * ninl, "outliers %.0f%%%s: kept %d of %d inliers",
          100 * outlier_ratio, ransac ? " (RANSAC)" : "", kept_in, ninl);
    /* 2%, and one more: a uniform outlier falls within the threshold (about
     * 1.5 px) of its epipolar line with probability 2 t L / A, about 0.8%
     * here, and the final local optimisation's larger consensus takes such
     * chance-consistent outliers with it (2 of 51, 4 of 180 measured) */
    check(kept_out <= 0.02 * nout + (nout ? 1 : 0), "outliers %.0f%%: kept %d of %d outliers",
          100 * outlier_ratio, kept_out, nout);
    /* symmetric epipolar distance of the noise-free points */
    for (i = 0; i < ninl; i++) {
        double d0, d1;
        er_fund_distances(&d0, &d1, res.F, &clean[i]);
        s2 += 0.5 * (d0 * d0 + d1 * d1);
    }
    check(sqrt(s2 / ninl) < 0.5, "outliers %.0f%%: RMS epipolar error %.3f px",
          100 * outlier_ratio, sqrt(s2 / ninl));
    if (!ransac) { /* the final NFA by its definition (Moisan, Moulon, Monasse, IPOL 2016):
                    * min_k 3 (n - 7) C(n, k) C(k, 7) (alpha0 e_k)^(k - 7), in log10 */
        double *e = malloc(sizeof *e * (size_t)n), best = HUGE_VAL, la0 = log10(2 * hypot(w, h) / (w * h));
        int j, k;
        for (i = 0; i < n; i++) {
            double d0, d1;
            er_fund_distances(&d0, &d1, res.F, &m[i]);
            e[i] = fmax(fmax(d0, d1), 0.01);
        }
        for (i = 1; i < n; i++) /* insertion sort: n is small */
            for (j = i; j > 0 && e[j - 1] > e[j]; j--) {
                double t = e[j];
                e[j] = e[j - 1];
                e[j - 1] = t;
            }
        for (k = 8; k <= n; k++) {
            double lc = 0, v;
            for (j = 0; j < k; j++) /* log10 C(n, k) + log10 C(k, 7) */
                lc += log10((double)(n - j) / (j + 1));
            for (j = 0; j < 7; j++)
                lc += log10((double)(k - j) / (j + 1));
            v = log10(3.0 * (n - 7)) + lc + (k - 7) * (la0 + log10(e[k - 1]));
            best = fmin(best, v);
        }
        check(fabs(best - res.final_log10_nfa) < 1e-5 * fabs(best) + 1e-3, /* float logs */
              "final NFA %.3f, by the definition %.3f", res.final_log10_nfa, best);
        free(e);
    }
    if (!ransac)
        printf("outliers %2.0f%%: %d/%d inliers kept, %d/%d outliers kept, RMS %.3f px, "
               "precision %.2f px\n", 100 * outlier_ratio, kept_in, ninl, kept_out, nout,
               sqrt(s2 / ninl), res.precision);
    free(m);
    free(clean);
    free(inl);
    free(truth);
    return (double)kept_in / ninl;
}

int main(void)
{
    static const double ratios[] = {0.0, 0.3, 0.6, 0.8};
    int k, j;
    for (k = 0; k < 3; k++) { /* the recall, on average over 6 scenes */
        double mean = 0;
        for (j = 0; j < 3; j++) {
            mean += scene(ratios[k], 200, 11 + k + 17 * j, 0, 10000) / 6;
            mean += scene(ratios[k], 120, 101 + k + 17 * j, 0, 10000) / 6;
        }
        check(mean >= 0.95, "outliers %.0f%%: mean recall %.3f", 100 * ratios[k], mean);
        printf("outliers %2.0f%%: mean recall %.3f over 6 scenes\n", 100 * ratios[k], mean);
    }
    /* 80% outliers: a sample of 7 is clean with probability 0.2^7 = 1.3e-5, so
     * that 10000 samples find the model only 12% of the time; 360000 samples
     * (the RANSAC count for 99% confidence) are used. */
    scene(ratios[3], 60, 14, 0, 360000);
    scene(0.3, 200, 5, 1, 10000);
    /* pure noise: no meaningful model */
    {
        er_match m[100];
        unsigned char inl[100];
        er_fund_params p;
        er_fund_result res;
        er_error err;
        er_rng rng;
        int i;
        er_rng_seed(&rng, 3);
        for (i = 0; i < 100; i++) {
            m[i].x0 = er_rng_uniform(&rng) * 639;
            m[i].y0 = er_rng_uniform(&rng) * 479;
            m[i].x1 = er_rng_uniform(&rng) * 639;
            m[i].y1 = er_rng_uniform(&rng) * 479;
        }
        er_fund_params_default(&p);
        check(er_fund_estimate(&res, inl, &(er_fund_data){m, 100, 640, 480, 640, 480}, &p,
                               &err) != ER_OK &&
              strstr(err.msg, "no meaningful"), "random matches: %s", err.msg);
    }
    return check_report("test_orsa");
}
