/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* orsa_fundamental - robust fundamental matrix of a pair from its matches.
 *
 * ORSA (Moisan & Stival 2004; Moisan, Moulon, Monasse, IPOL 2016,
 * doi:10.5201/ipol.2016.147) with the 7-point solver (seed 000, §4.2.1),
 * normalized 8-point refit on the inliers (seed 000, Algorithm 1), Sampson
 * refinement (Ceres).  Convention x1^T F x0 = 0, x0 in im0.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "er_cli.h"
#include "er_fund_estimate.h"
#include "er_fund_refine.h"
#include "er_fundamental.h"
#include "er_io.h"
#include "er_png.h"

#define PROG "orsa_fundamental"

/* Write the kept lines of the match file, verbatim, in their order. */
static int write_kept_lines(const char *out, const char *in, const int *lines,
                            const unsigned char *keep, int n, er_error *err)
{
    size_t len;
    char *text = er_read_file(in, &len, err), *line, *rest = text;
    er_atomic a;
    FILE *f;
    int ln = 0, k = 0;
    if (!text)
        return ER_ERR_IO;
    f = er_atomic_open(&a, out, err);
    if (!f) {
        free(text);
        return ER_ERR_IO;
    }
    while ((line = er_text_next_line(&rest, &ln)) != NULL) {
        while (k < n && lines[k] < ln)
            k++;
        if (k < n && lines[k] == ln && keep[k])
            fprintf(f, "%s\n", line);
    }
    free(text);
    return er_atomic_commit(&a, err);
}

static void print_epipole(const char *name, const double *e)
{
    char buf[128];
    er_epipole_format(buf, sizeof buf, e);
    printf("%s=%s\n", name, buf);
}

/* The inliers undistorted by the estimated lenses (x0 y0 x1 y1 per line),
 * what the rectifiers take with F when a lens was estimated. */
static int write_undistorted(const char *path, const er_match *m, const unsigned char *inl,
                             int n, const er_lens *L, er_error *err)
{
    er_match *u = malloc((size_t)(n ? n : 1) * sizeof *u);
    int i, k = 0, r;
    if (!u)
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    for (i = 0; i < n; i++)
        if (inl[i]) {
            er_lens_undistort(&u[k].x0, &u[k].y0, &L[0], m[i].x0, m[i].y0);
            er_lens_undistort(&u[k].x1, &u[k].y1, &L[1], m[i].x1, m[i].y1);
            k++;
        }
    r = er_matches_write(path, u, k, err);
    free(u);
    return r;
}

static int run(char **pos, const er_fund_params *p, const char *lens, const char *und,
               er_error *err)
{
    int w0, h0, w1, h1, n = 0, *lines = NULL, bad, r = ER_ERR;
    er_match *m = NULL;
    unsigned char *inl = NULL;
    er_fund_result res;
    if (er_png_read_size(&w0, &h0, pos[0], err) != ER_OK ||
        er_png_read_size(&w1, &h1, pos[1], err) != ER_OK)
        return ER_ERR;
    if (er_matches_read(&m, &lines, &n, pos[2], err) != ER_OK)
        return ER_ERR;
    bad = er_matches_check(m, n, w0, h0, w1, h1);
    if (bad >= 0) {
        er_fail(err, ER_ERR, "%s:%d: match outside the images (%dx%d, %dx%d)",
                pos[2], lines[bad], w0, h0, w1, h1);
        goto done;
    }
    inl = calloc((size_t)(n ? n : 1), 1);
    if (!inl) {
        er_fail(err, ER_ERR_ALLOC, "out of memory");
        goto done;
    }
    {
        const er_fund_data data = {m, n, w0, h0, w1, h1};
        if (er_fund_estimate(&res, inl, &data, p, err) != ER_OK)
            goto done;
    }
    if (er_matrix_write(pos[3], res.F, 3, 3, err) != ER_OK)
        goto done;
    if (write_kept_lines(pos[4], pos[2], lines, inl, n, err) != ER_OK)
        goto done;
    if (lens && er_lens_write(lens, res.lens, err) != ER_OK)
        goto done;
    if (und && write_undistorted(und, m, inl, n, res.lens, err) != ER_OK)
        goto done;
    printf("matches=%d\ndistinct_matches=%d\nambiguous_matches=%d\ninliers=%d\n", n,
           res.n_distinct, res.n_ambiguous, res.ninliers);
    printf("log10_nfa=%.4g\nprecision_px=%.6g\nrms_error_px=%.6g\nmax_error_px=%.6g\n",
           res.log10_nfa, res.precision, res.rms_error, res.max_error);
    printf("sampled_log10_nfa=%.4g\n", res.log10_nfa_sampled);
    printf("final_log10_nfa=%.4g\nfinal_inliers=%d\nfinal_precision_px=%.6g\n",
           res.final_log10_nfa, res.final_inliers, res.final_precision);
    printf("iterations=%d\nhomography_fraction=%.4g\n", res.iterations,
           res.homography_fraction);
    printf("sigma_px=%.6g\nrows_uncertainty_px=%.6g\nrows_uncertainty_corner_px=%.6g\n",
               res.sigma, res.rows_std_rms, res.rows_std_corner);
    if (p->distortion != ER_DISTORTION_NONE) {
        printf("lens_lambda=%.6g %.6g\nlens_displacement_px=%.4g %.4g\n"
               "lens_log10_nfa=%.4g %.4g\nlens_tests=%d\n", res.lens[0].lambda,
               res.lens[1].lambda,
               er_lens_max_displacement(&res.lens[0], w0, h0),
               er_lens_max_displacement(&res.lens[1], w1, h1), res.lens_log10_nfa[0],
               res.lens_log10_nfa[1], res.lens_tests);
        printf("lens_search_lambda=%.6g\nlens_min_gain=%.4g\n", res.lens_search_lambda,
               res.lens_min_gain);
    }
    if (p->distortion != ER_DISTORTION_NONE && (res.lens[0].lambda != 0 ||
                                                res.lens[1].lambda != 0)) {
        int k;
        for (k = 0; k < 2; k++) { /* the same lens in OpenCV's terms */
            er_lens cv;
            double e;
            if (er_lens_to_opencv(&cv, &e, &res.lens[k], k ? w1 : w0, k ? h1 : h0, NULL) ==
                ER_OK)
                printf("lens_opencv%d=%.9g %.9g %.9g %.9g %.9g %.9g 0 0 %.9g\n"
                       "lens_opencv%d_error_px=%.3g\n", k, cv.fx, cv.fy, cv.ocx, cv.ocy,
                       cv.k[0], cv.k[1], cv.k[4], k, e);
        }
    }
    print_epipole("epipole0", res.e0);
    print_epipole("epipole1", res.e1);
    r = ER_OK;
done:
    free(m);
    free(lines);
    free(inl);
    return r;
}

typedef struct {
    double precision, ransac;
    int iterations, seed, refine, allowdeg;
    const char *distortion, *lens, *undistorted, *fit, *schedule;
} opts_t;

static int body(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    er_fund_params p;
    (void)npos;
    er_fund_params_default(&p);
    p.precision = o->precision;
    p.ransac_threshold = o->ransac;
    p.iterations = o->iterations;
    p.schedule = strcmp(o->schedule, "ipol") == 0         ? ER_ORSA_IPOL
                 : strcmp(o->schedule, "exhaustive") == 0 ? ER_ORSA_EXHAUSTIVE
                                                          : ER_ORSA_CONTINUED;
    p.seed = o->seed ? (unsigned)o->seed : (unsigned)time(NULL);
    p.refine = o->refine ? er_fund_refine_sampson : NULL;
    p.check_degenerate = !o->allowdeg;
    p.robust = strcmp(o->fit, "robust") == 0;
    p.distortion = strcmp(o->distortion, "auto") == 0     ? ER_DISTORTION_AUTO
                   : strcmp(o->distortion, "shared") == 0 ? ER_DISTORTION_SHARED
                   : strcmp(o->distortion, "each") == 0   ? ER_DISTORTION_EACH
                                                          : ER_DISTORTION_NONE;
    if (p.distortion != ER_DISTORTION_NONE && !o->lens)
        return er_fail(err, ER_ERR_USAGE, "--distortion %s needs --lens FILE (F relates the "
                       "undistorted points: the rectifiers and the warp take the lens with it)",
                       o->distortion);
    return run(pos, &p, o->lens, o->undistorted, err);
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        {"precision", ER_OPT_DOUBLE, &o.precision, "0", 0, 1e6, NULL, "P",
         "cap on the inlier threshold, pixels (0 = automatic, the ORSA way)", 0},
        {"ransac", ER_OPT_DOUBLE, &o.ransac, "0", 0, 1e6, NULL, "T",
         "plain RANSAC with fixed threshold T pixels instead of ORSA (0 = off)", 0},
        {"schedule", ER_OPT_CHOICE, &o.schedule, "continued", 0, 0,
         "continued|ipol|exhaustive", NULL,
         "how the samples are spent: ipol, the published IPOL schedule (10% held in reserve; "
         "sampling moves to the inliers of the first meaningful model and stops after the "
         "reserve); continued, the same, then escapes (a reserve over all the matches; when "
         "one beats the best model, a reserve among its inliers and another escape); "
         "exhaustive, 90% of the samples over all the matches, then the reserve", 0},
        {"iterations", ER_OPT_INT, &o.iterations, "10000", 1, 1e8, NULL, "N",
         "number of random samples", 0},
        {"seed", ER_OPT_INT, &o.seed, "42", 0, 2147483647, NULL, "S",
         "random seed (0 = from the clock)", 0},
        {"refine", ER_OPT_FLAG, &o.refine, NULL, 0, 0, NULL, NULL,
         "refine F by the Sampson error (Ceres) after the 8-point refit", 0},
        {"fit", ER_OPT_CHOICE, &o.fit, "robust", 0, 0, "robust|8point", NULL,
         "the final F: robust, the fit over every distinct match (Cauchy loss on the Sampson "
         "residual, Levenberg-Marquardt on a rank-2 F, from the 8-point refit); 8point, the "
         "normalized 8-point refit of ORSA's inliers (the published pipeline)", 0},
        {"distortion", ER_OPT_CHOICE, &o.distortion, "none", 0, 0, "none|shared|each|auto",
         NULL, "radial lens distortion estimated with F (division model, centre at the image "
         "centre): none; shared (one lambda for both images); each (one per image); auto (the "
         "simplest model whose NFA, its search's tests counted, beats the simpler one's by 20 "
         "orders).  With a lens, F "
         "relates the undistorted points: rectifiers, metrics and warp take --lens", 0},
        {"lens", ER_OPT_STRING, &o.lens, NULL, 0, 0, NULL, "FILE",
         "write the lenses (two lines 'division lambda cx cy r0', lambda 0: pinhole)", 'o'},
        {"undistorted", ER_OPT_STRING, &o.undistorted, NULL, 0, 0, NULL, "FILE",
         "write the inliers undistorted (x0 y0 x1 y1), the rectifiers' input with F", 'o'},
        {"allow-degenerate", ER_OPT_FLAG, &o.allowdeg, NULL, 0, 0, NULL, NULL,
         "output F even when one homography explains the inliers", 0},
    };
    const er_cli cli = {
        PROG, "im0.png im1.png matches.txt F.txt inliers.txt",
        "Fundamental matrix by ORSA (a contrario RANSAC), x1^T F x0 = 0.",
        "  im0.png, im1.png  the images (only their sizes are read)\n"
        "  matches.txt       input matches, one per line: x0 y0 x1 y1\n"
        "  F.txt             output F, 3 lines of 3 numbers, unit Frobenius norm\n"
        "  inliers.txt       output, the kept lines of matches.txt, in order\n"
        "stdout: matches=, inliers=, log10_nfa=, precision_px=, rms_error_px=,\n"
        "  max_error_px=, iterations=, epipole0=, epipole1= (x y, or at_infinity dx dy),\n"
        "  sampled_log10_nfa= (ORSA's best when its sampling ended; log10_nfa= is after\n"
        "  the final local optimisation, never worse),\n"
        "  final_log10_nfa=, final_inliers=, final_precision_px= (the output F judged over\n"
        "  every distinct match, ambiguous ones included, as IPOL's reference counts);\n"
        "  sigma_px= (noise of the inliers' Sampson residual, MAD),\n"
        "  rows_uncertainty_px= (predicted rows error over a 5x5 grid of im0, RMS, px),\n"
        "  rows_uncertainty_corner_px= (its largest at im0's corners); with --distortion\n"
        "  shared|each|auto: lens_lambda= (of each image), lens_displacement_px= (largest\n"
        "  in each image),\n"
        "  lens_log10_nfa= (pinhole, best lambda), lens_tests=, lens_search_lambda= (the\n"
        "  shared search's best, kept or refused), lens_min_gain= (the orders auto's test\n"
        "  asks of it); with a lens found,\n"
        "  lens_opencv0=, lens_opencv1= (fx fy cx cy k1 k2 p1 p2 k3: the lens in OpenCV's\n"
        "  terms, for cv2.undistort) and lens_opencv0_error_px=, lens_opencv1_error_px=\n",
        opts, (int)(sizeof opts / sizeof *opts), 5, 5, "iiioo",
        "matches distinct_matches ambiguous_matches inliers log10_nfa "
        "precision_px rms_error_px max_error_px sampled_log10_nfa "
        "final_log10_nfa final_inliers final_precision_px iterations "
        "homography_fraction sigma_px rows_uncertainty_px "
        "rows_uncertainty_corner_px lens_search_lambda lens_min_gain lens_lambda lens_displacement_px "
        "lens_log10_nfa lens_tests lens_opencv0 lens_opencv0_error_px "
        "lens_opencv1 lens_opencv1_error_px epipole0 epipole1"};
    return er_cli_run(&cli, argc, argv, body, &o);
}
