/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_stage_cli.c - see er_stage_cli.h */
#include "er_stage_cli.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

#include "er_fundamental.h"

void er_match_opts_params(er_match_params *p, const er_match_opts *o)
{
    er_match_params_default(p);
    p->ratio = o->ratio;
    p->mutual = o->mutual;
    p->max_features = o->max_features;
    p->max_pixels = o->max_pixels;
    p->search = strcmp(o->matcher, "flann") == 0   ? ER_NN_FLANN
                : strcmp(o->matcher, "exact") == 0 ? ER_NN_EXACT : ER_NN_AUTO;
    p->flann_checks = o->checks;
    p->subpixel = strcmp(o->subpixel, "affine") == 0;
}

void er_match_print(const er_match_result *r, int subpixel)
{
    printf("matcher=%s\n", r->search);
    if (subpixel)
        printf("refined=%d\nrejected=%d\nrefined_median_move_px=%.4f\n", r->refined,
               r->rejected, r->median_move);
    printf("keypoints0=%d\nkeypoints1=%d\nmatches=%d\n", r->keypoints[0], r->keypoints[1],
           r->n);
    printf("matched_size0=%d %d\nmatched_size1=%d %d\n", r->matched_size[0][0],
           r->matched_size[0][1], r->matched_size[1][0], r->matched_size[1][1]);
}

void er_fund_opts_params(er_fund_params *p, const er_fund_opts *o)
{
    er_fund_params_default(p);
    p->precision = o->precision;
    p->ransac_threshold = o->ransac;
    p->iterations = o->iterations;
    p->schedule = strcmp(o->schedule, "ipol") == 0         ? ER_ORSA_IPOL
                  : strcmp(o->schedule, "exhaustive") == 0 ? ER_ORSA_EXHAUSTIVE
                                                           : ER_ORSA_CONTINUED;
    p->seed = o->seed ? (unsigned)o->seed : (unsigned)time(NULL);
    p->check_degenerate = !o->allowdeg;
    p->robust = strcmp(o->fit, "robust") == 0;
    p->distortion = strcmp(o->distortion, "auto") == 0     ? ER_DISTORTION_AUTO
                    : strcmp(o->distortion, "shared") == 0 ? ER_DISTORTION_SHARED
                    : strcmp(o->distortion, "each") == 0   ? ER_DISTORTION_EACH
                                                           : ER_DISTORTION_NONE;
}

static void print_epipole(const char *name, const double *e)
{
    char buf[128];
    er_epipole_format(buf, sizeof buf, e);
    printf("%s=%s\n", name, buf);
}

void er_fund_print(const er_fund_result *res, const er_fund_params *p, int n,
                   const int *sizes)
{
    printf("matches=%d\ndistinct_matches=%d\nambiguous_matches=%d\ninliers=%d\n", n,
           res->n_distinct, res->n_ambiguous, res->ninliers);
    printf("log10_nfa=%.4g\nprecision_px=%.6g\nrms_error_px=%.6g\nmax_error_px=%.6g\n",
           res->log10_nfa, res->precision, res->rms_error, res->max_error);
    printf("sampled_log10_nfa=%.4g\n", res->log10_nfa_sampled);
    printf("final_log10_nfa=%.4g\nfinal_inliers=%d\nfinal_precision_px=%.6g\n",
           res->final_log10_nfa, res->final_inliers, res->final_precision);
    printf("iterations=%d\nhomography_fraction=%.4g\n", res->iterations,
           res->homography_fraction);
    printf("sigma_px=%.6g\nrows_uncertainty_px=%.6g\nrows_uncertainty_corner_px=%.6g\n",
           res->sigma, res->rows_std_rms, res->rows_std_corner);
    if (p->distortion != ER_DISTORTION_NONE) {
        printf("lens_lambda=%.6g %.6g\nlens_displacement_px=%.4g %.4g\n"
               "lens_log10_nfa=%.4g %.4g\nlens_tests=%d\n", res->lens[0].lambda,
               res->lens[1].lambda, er_lens_max_displacement(&res->lens[0], sizes[0], sizes[1]),
               er_lens_max_displacement(&res->lens[1], sizes[2], sizes[3]),
               res->lens_log10_nfa[0], res->lens_log10_nfa[1], res->lens_tests);
        printf("lens_search_lambda=%.6g\nlens_min_gain=%.4g\n", res->lens_search_lambda,
               res->lens_min_gain);
    }
    if (p->distortion != ER_DISTORTION_NONE && (res->lens[0].lambda != 0 ||
                                                res->lens[1].lambda != 0)) {
        int k;
        for (k = 0; k < 2; k++) { /* the same lens in OpenCV's terms */
            er_lens cv;
            double e;
            if (er_lens_to_opencv(&cv, &e, &res->lens[k], sizes[2 * k], sizes[2 * k + 1],
                                  NULL) == ER_OK)
                printf("lens_opencv%d=%.9g %.9g %.9g %.9g %.9g %.9g 0 0 %.9g\n"
                       "lens_opencv%d_error_px=%.3g\n", k, cv.fx, cv.fy, cv.ocx, cv.ocy,
                       cv.k[0], cv.k[1], cv.k[4], k, e);
        }
    }
    print_epipole("epipole0", res->e0);
    print_epipole("epipole1", res->e1);
}
