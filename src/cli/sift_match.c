/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* sift_match - SIFT keypoints of two images matched by Lowe's ratio test.
 *
 * Lowe, "Distinctive image features from scale-invariant keypoints",
 * IJCV 60(2), 2004, doi:10.1023/B:VISI.0000029664.99615.94.
 * Keypoints and descriptors by OpenCV (er_sift.h), FLANN (er_flann.h);
 * the matching itself in the library (er_matching.h).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_cli.h"
#include "er_flann.h"
#include "er_image.h"
#include "er_io.h"
#include "er_matching.h"
#include "er_png.h"
#include "er_reduce.h"
#include "er_sift.h"

#define PROG "sift_match"

/* The memory limit of SIFT, before decoding: the copy it runs on. */
static int check_size(const char *path, double max_pixels, er_error *err)
{
    int w, h, wr, hr;
    if (er_png_read_size(&w, &h, path, err) != ER_OK)
        return ER_ERR;
    er_reduce_size(w, h, max_pixels, &wr, &hr);
    return er_sift_check_size(wr, hr, path, err);
}

static int run(char **pos, const er_match_params *p, const char *guided, er_error *err)
{
    er_image *g[2] = {NULL, NULL};
    er_match_result res;
    double F[9];
    er_match_params q = *p;
    int k, r = ER_ERR;
    memset(&res, 0, sizeof res);
    for (k = 0; k < 2; k++)
        if (check_size(pos[k], p->max_pixels, err) != ER_OK)
            return ER_ERR;
    if (guided) {
        if (er_matrix_read(F, 3, 3, guided, err) != ER_OK)
            return ER_ERR;
        q.guided = F;
    }
    for (k = 0; k < 2; k++)
        if (er_png_read_grey(&g[k], pos[k], err) != ER_OK)
            goto done;
    if (er_match_images(&res, g[0], g[1], &q, err) != ER_OK ||
        er_matches_write(pos[2], res.m, res.n, err) != ER_OK)
        goto done;
    printf("matcher=%s\n", res.search);
    if (q.subpixel)
        printf("refined=%d\nrejected=%d\nrefined_median_move_px=%.4f\n", res.refined,
               res.rejected, res.median_move);
    printf("keypoints0=%d\nkeypoints1=%d\nmatches=%d\n", res.keypoints[0], res.keypoints[1],
           res.n);
    printf("matched_size0=%d %d\nmatched_size1=%d %d\n", res.matched_size[0][0],
           res.matched_size[0][1], res.matched_size[1][0], res.matched_size[1][1]);
    r = ER_OK;
done:
    er_image_delete(g[0]);
    er_image_delete(g[1]);
    er_match_result_free(&res);
    return r;
}

typedef struct {
    double ratio;
    int mutual, max_features, checks;
    double max_pixels;
    const char *matcher, *subpixel, *guided;
    double band;
} opts_t;

static int body(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    er_match_params p;
    (void)npos;
    er_match_params_default(&p);
    p.detect = er_sift_detect_pair;
    p.flann = er_flann_match;
    p.ratio = o->ratio;
    p.mutual = o->mutual;
    p.max_features = o->max_features;
    p.max_pixels = o->max_pixels;
    p.search = strcmp(o->matcher, "flann") == 0   ? ER_NN_FLANN
               : strcmp(o->matcher, "exact") == 0 ? ER_NN_EXACT : ER_NN_AUTO;
    p.flann_checks = o->checks;
    p.subpixel = strcmp(o->subpixel, "affine") == 0;
    p.band = o->band;
    return run(pos, &p, o->guided, err);
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        {"ratio", ER_OPT_DOUBLE, &o.ratio, "0.8", 1e-6, 1.0, NULL, "R",
         "Lowe's ratio: keep a match when d1 < R d2", 0},
        {"mutual", ER_OPT_FLAG, &o.mutual, NULL, 0, 0, NULL, NULL,
         "keep only mutual nearest neighbours", 0},
        {"max-features", ER_OPT_INT, &o.max_features, "0", 0, 1e9, NULL, "N",
         "keep the N strongest keypoints per image (0 = all)", 0},
        {"matcher", ER_OPT_CHOICE, &o.matcher, "auto", 0, 0, "auto|exact|flann", NULL,
         "nearest neighbours: exhaustive, FLANN's kd-trees, or auto (FLANN above 5000 "
         "keypoints in both images)", 0},
        {"flann-checks", ER_OPT_INT, &o.checks, "64", 1, 100000, NULL, "C",
         "leaves FLANN visits per query (more: closer to exhaustive)", 0},
        {"subpixel", ER_OPT_CHOICE, &o.subpixel, "affine", 0, 0, "affine|none", NULL,
         "x1 refined by affine patch alignment (Lucas-Kanade from the keypoints' scales and "
         "orientations; the matches that do not converge removed), or left at SIFT's keypoint",
         0},
        {"guided", ER_OPT_STRING, &o.guided, NULL, 0, 0, NULL, "F.txt",
         "guided matching: each keypoint of image 0 matched among the keypoints of image 1 "
         "near its epipolar line of F (x1^T F x0 = 0, e.g. orsa_fundamental's), by the ratio "
         "test among them (--ratio)", 'i'},
        {"band", ER_OPT_DOUBLE, &o.band, "3", 0.01, 1000, NULL, "T",
         "with --guided: the band around the epipolar line, pixels", 0},
        {"max-pixels", ER_OPT_DOUBLE, &o.max_pixels, "0", 0, 1e9, NULL, "P",
         "match on copies reduced to at most P pixels (Gaussian prefilter), the match "
         "coordinates taken back to the full images (0 = full size, at most 7 Mpx per image: "
         "SIFT's memory, ER_SIFT_MAX_PIXELS)", 0},
    };
    const er_cli cli = {
        PROG, "im0.png im1.png matches.txt",
        "SIFT keypoints of both images (OpenCV), matched by nearest neighbour and ratio test.",
        "  im0.png, im1.png  input images (any PNG; colour is converted to grey)\n"
        "  matches.txt       output, one match per line: x0 y0 x1 y1\n"
        "stdout: keypoints0=, keypoints1=, matches=, matched_size0=, matched_size1= lines;\n"
        "  with --subpixel affine also refined=, rejected= (matches removed) and\n"
        "  refined_median_move_px= (median move of x1, matched images' pixels)\n"
        "(matched_size: the size SIFT ran at, the image's own unless --max-pixels)\n",
        opts, (int)(sizeof opts / sizeof *opts), 3, 3, "iio",
        "matcher keypoints0 keypoints1 matches matched_size0 matched_size1 "
        "refined rejected refined_median_move_px"};
    er_sift_keep_memory();
    return er_cli_run(&cli, argc, argv, body, &o);
}
