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

#include "er_cli.h"
#include "er_fund_estimate.h"
#include "er_fund_refine.h"
#include "er_fundamental.h"
#include "er_io.h"
#include "er_png.h"
#include "er_stage_cli.h"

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

static int run(char **pos, const er_fund_params *p, const char *lens, er_error *err)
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
    er_fund_print(&res, p, n, (const int[4]){w0, h0, w1, h1});
    r = ER_OK;
done:
    free(m);
    free(lines);
    free(inl);
    return r;
}

typedef struct {
    er_fund_opts f;
    const char *lens;
} opts_t;

static int body(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    er_fund_params p;
    (void)npos;
    er_fund_opts_params(&p, &o->f);
    p.refine = o->f.refine ? er_fund_refine_sampson : NULL;
    if (p.distortion != ER_DISTORTION_NONE && !o->lens)
        return er_fail(err, ER_ERR_USAGE, "--distortion %s needs --lens FILE (F relates the "
                       "undistorted points: the rectifiers and the warp take the lens with it)",
                       o->f.distortion);
    return run(pos, &p, o->lens, err);
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        ER_OPTS_FUND(o.f),
        {"lens", ER_OPT_STRING, &o.lens, NULL, 0, 0, NULL, "FILE",
         "write the lenses (two lines 'division lambda cx cy r0', lambda 0: pinhole)", 'o'},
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
        ER_KEYS_FUND};
    return er_cli_run(&cli, argc, argv, body, &o);
}
