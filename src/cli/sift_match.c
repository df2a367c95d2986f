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
#include "er_sift.h"
#include "er_stage_cli.h"

#define PROG "sift_match"

static int run(char **pos, const er_match_params *p, const char *guided, er_error *err)
{
    er_image *g[2] = {NULL, NULL};
    er_match_result res;
    double F[9];
    er_match_params q = *p;
    int k, r = ER_ERR;
    memset(&res, 0, sizeof res);
    for (k = 0; k < 2; k++)
        if (er_sift_check_file(pos[k], p->max_pixels, err) != ER_OK)
            return ER_ERR;
    if (guided) {
        if (er_matrix_read(F, 3, 3, guided, err) != ER_OK)
            return ER_ERR;
        q.guided = F;
    }
    for (k = 0; k < 2; k++)
        if (er_png_read_grey(&g[k], pos[k], err) != ER_OK)
            goto done;
    /* the images released once SIFT's copies exist (its peak) */
    if (er_match_images_release(&res, &g[0], &g[1], &q, err) != ER_OK ||
        er_matches_write(pos[2], res.m, res.n, err) != ER_OK)
        goto done;
    er_match_print(&res, q.subpixel);
    r = ER_OK;
done:
    er_image_delete(g[0]);
    er_image_delete(g[1]);
    er_match_result_free(&res);
    return r;
}

typedef struct {
    er_match_opts m;
    const char *guided;
} opts_t;

static int body(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    er_match_params p;
    (void)npos;
    er_match_opts_params(&p, &o->m);
    p.detect = er_sift_detect_pair;
    p.flann = er_flann_match;
    p.band = o->m.band;
    return run(pos, &p, o->guided, err);
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        ER_OPTS_MATCH(o.m),
        {"guided", ER_OPT_STRING, &o.guided, NULL, 0, 0, NULL, "F.txt",
         "guided matching: each keypoint of image 0 matched among the keypoints of image 1 "
         "near its epipolar line of F (x1^T F x0 = 0, e.g. orsa_fundamental's), by the ratio "
         "test among them (--ratio)", 'i'},
        {"band", ER_OPT_DOUBLE, &o.m.band, "3", 0.01, 1000, NULL, "T",
         "with --guided: the band around the epipolar line, pixels", 0},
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
        ER_KEYS_MATCH};
    er_sift_keep_memory();
    return er_cli_run(&cli, argc, argv, body, &o);
}
