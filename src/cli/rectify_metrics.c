/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* rectify_metrics - figures of any pair of rectifying homographies (ours or
 * OpenCV's): rectification error on the inliers, orthogonality, aspect ratio,
 * area ratio, projective distortion, area term, disparity range.
 * Definitions in er_metrics.h and src/README.txt. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_cli.h"
#include "er_io.h"
#include "er_linalg.h"
#include "er_metrics.h"
#include "er_png.h"
#include "er_rect_cli.h"
#include "er_rectfile.h"
#include "er_rectify.h"

#define PROG "rectify_metrics"

typedef struct {
    const char *lens;
} opts_t;

static int run(char **pos, int npos, void *ctx, er_error *err)
{
    int w[2], h[2], n = 0, k;
    double H[2][9];
    er_match *m = NULL;
    er_rect_errors e;
    er_metrics mt[2];
    const opts_t *o = ctx;
    er_lens L[2];
    int have_lens = o->lens != NULL;
    const char *Hname[2], *inliers = pos[npos - 1];
    if (npos != 2 && npos != 5)
        return er_fail(err, ER_ERR_USAGE, "expected 2 file arguments (rect.txt inliers.txt) "
                       "or 5, got %d", npos);
    if (npos == 2) { /* the rectification file: sizes, H0, H1, lenses */
        er_rectification rf;
        if (o->lens)
            return er_fail(err, ER_ERR_USAGE, "--lens with a rectification file, which holds "
                           "the lenses (%s)", pos[0]);
        if (er_rectfile_read(&rf, pos[0], err) != ER_OK)
            return ER_ERR;
        if (!rf.has_H)
            return er_fail(err, ER_ERR, "%s: the %s rectification has no homography to measure",
                           pos[0], rf.method);
        for (k = 0; k < 2; k++) {
            w[k] = rf.size[k][0];
            h[k] = rf.size[k][1];
            memcpy(H[k], rf.H[k], sizeof H[k]);
            L[k] = rf.lens[k];
            Hname[k] = pos[0];
            have_lens |= !er_lens_is_pinhole(&L[k]);
        }
    } else {
        for (k = 0; k < 2; k++) {
            Hname[k] = pos[2 + k];
            if (er_png_read_size(&w[k], &h[k], pos[k], err) != ER_OK ||
                er_matrix_read(H[k], 3, 3, pos[2 + k], err) != ER_OK)
                return ER_ERR;
        }
        if (o->lens && er_lens_read(L, o->lens, err) != ER_OK)
            return ER_ERR;
    }
    for (k = 0; k < 2; k++) {
        double Hi[9];
        er_mat3_normalize(H[k]); /* any scale: 1e300 H is H */
        if (w[k] < 2 || h[k] < 2)
            return er_fail(err, ER_ERR, "image %d: %dx%d: the distortion figures need at "
                           "least 2x2 pixels", k, w[k], h[k]);
        if (!er_mat3_inverse(Hi, H[k]))
            return er_fail(err, ER_ERR, "%s: the homography is singular", Hname[k]);
        if (!er_metrics_compute(&mt[k], H[k], w[k], h[k]))
            return er_fail(err, ER_ERR, "%s: a corner of image %d is sent to infinity",
                           Hname[k], k);
    }
    if (er_matches_read(&m, NULL, &n, inliers, err) != ER_OK)
        return ER_ERR;
    if (n == 0) {
        free(m);
        return er_fail(err, ER_ERR, "%s: no inliers: no rectification error to measure",
                       inliers);
    }
    if ((k = er_matches_check(m, n, w[0], h[0], w[1], h[1])) >= 0) {
        free(m);
        return er_fail(err, ER_ERR, "%s: match %d is outside the images", inliers, k + 1);
    }
    if (have_lens)
        er_lens_undistort_matches(m, n, L);
    if (er_rect_errors_compute(&e, H[0], H[1], m, n, err) != ER_OK) {
        free(m);
        return ER_ERR;
    }
    free(m);
    printf("inliers=%d\n", n);
    printf("rect_error_mean_px=%.6g\nrect_error_rms_px=%.6g\nrect_error_max_px=%.6g\n",
           e.err_mean, e.err_rms, e.err_max);
    er_rect_cli_print_disparity(&e.disp);
    printf("orthogonality_deg=%.6g %.6g\n", mt[0].orthogonality_deg, mt[1].orthogonality_deg);
    printf("aspect_ratio=%.6g %.6g\n", mt[0].aspect_ratio, mt[1].aspect_ratio);
    printf("area_ratio=%.6g %.6g\n", mt[0].area_ratio, mt[1].area_ratio);
    printf("projective_distortion=%.6g %.6g\n", mt[0].projective, mt[1].projective);
    printf("area_term=%.6g %.6g\n", mt[0].area_term, mt[1].area_term);
    printf("midline_length_ratio=%.6g %.6g\n", mt[0].midline_length_ratio,
           mt[1].midline_length_ratio);
    return ER_OK;
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {ER_OPT_LENS(&o.lens)};
    const er_cli cli = {
        PROG, "rect.txt inliers.txt | im0.png im1.png H0.txt H1.txt inliers.txt",
        "Figures of a pair of rectifying homographies.",
        "  rect.txt          the rectification file (a rectifier's --rect): the sizes, H0,\n"
        "                    H1 and the lenses; or\n"
        "  im0.png, im1.png  the original images (only their sizes are read)\n"
        "  H0.txt, H1.txt    homographies, original -> rectified pixel coordinates\n"
        "  inliers.txt       matches x0 y0 x1 y1 (recorded pixels; undistorted with --lens)\n"
        "stdout: rect_error_{mean,rms,max}_px=, disparity_min=, disparity_max=, and\n"
        "  for image 0 then image 1: orthogonality_deg=, aspect_ratio=, area_ratio=,\n"
        "  projective_distortion=, area_term=\n",
        opts, 1, 2, 5, "iiiii",
        "inliers  "
        ER_KEYS_RECT_ERRORS
        ER_KEYS_DISPARITY
        "orthogonality_deg aspect_ratio area_ratio projective_distortion "
        "area_term midline_length_ratio"};
    return er_cli_run(&cli, argc, argv, run, &o);
}
