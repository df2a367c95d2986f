/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* sift_match - SIFT keypoints of two images matched by Lowe's ratio test.
 *
 * Lowe, "Distinctive image features from scale-invariant keypoints",
 * IJCV 60(2), 2004, doi:10.1023/B:VISI.0000029664.99615.94.
 * Keypoints and descriptors by OpenCV (er_sift.h); matching here (er_nn.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_cli.h"
#include "er_image.h"
#include "er_io.h"
#include "er_linalg.h"
#include "er_nn.h"
#include "er_flann.h"
#include "er_png.h"
#include "er_reduce.h"
#include "er_sift.h"
#include "er_subpixel.h"

#define PROG "sift_match"

/* The grey image of a file, reduced to max_pixels (0: as it is); sx, sy
 * take the reduced coordinates back to the file's (er_reduce.h). */
static er_image *load_grey(const char *path, double max_pixels, double *sx, double *sy,
                           er_error *err)
{
    er_image *g = NULL, *r;
    int w, h;
    if (er_png_read_grey(&g, path, err) != ER_OK)
        return NULL;
    er_reduce_size(g->w, g->h, max_pixels, &w, &h);
    *sx = (double)g->w / w;
    *sy = (double)g->h / h;
    if (w == g->w && h == g->h)
        return g;
    r = er_reduce(g, w, h, err);
    er_image_delete(g);
    return r;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Exhaustive search up to this many keypoints in both images, FLANN above
 * ('auto'): 5000 x 5000 exhaustive pairs take about 0.2 s. */
#define AUTO_EXACT_MAX 5000

/* The matches' x1 refined to sub-pixel accuracy (er_subpixel.h); the
 * matches whose refinement fails are removed.  Prints refined=, rejected=
 * and the median move of x1. */
static int refine_matches(er_match *m, int *n, const er_features *f0, const er_features *f1,
                          const er_image *g0, const er_image *g1, er_error *err)
{
    er_subpixel_params p;
    er_keypoint *k0 = malloc((size_t)(*n ? *n : 1) * sizeof *k0);
    er_keypoint *k1 = malloc((size_t)(*n ? *n : 1) * sizeof *k1);
    unsigned char *kept = malloc((size_t)(*n ? *n : 1));
    er_match *before = malloc((size_t)(*n ? *n : 1) * sizeof *before);
    int i, j, nk, r = ER_ERR;
    if (!k0 || !k1 || !kept || !before) {
        er_fail(err, ER_ERR_ALLOC, "out of memory refining the matches");
        goto done;
    }
    er_subpixel_params_default(&p);
    if (*n > 0) /* (m is NULL without matches: memcpy must not see it) */
        memcpy(before, m, (size_t)*n * sizeof *m);
    {
        const er_features *const f[2] = {f0, f1};
        const er_subpixel_views v = {g0, g1, k0, k1};
        if (er_subpixel_frames(k0, k1, m, *n, f, err) != ER_OK)
            goto done;
        if ((nk = er_subpixel_refine(m, kept, *n, &v, &p, err)) < 0)
            goto done;
    }
    {
        /* the median move, in the matched images' pixels */
        double *d = malloc((size_t)(*n ? *n : 1) * sizeof *d);
        int nd = 0;
        if (!d) {
            er_fail(err, ER_ERR_ALLOC, "out of memory refining the matches");
            goto done;
        }
        for (i = 0; i < *n; i++)
            if (kept[i])
                d[nd++] = hypot(m[i].x1 - before[i].x1, m[i].y1 - before[i].y1);
        qsort(d, (size_t)nd, sizeof *d, cmp_double);
        printf("refined=%d\nrejected=%d\nrefined_median_move_px=%.4f\n", nk, *n - nk,
               nd ? d[nd / 2] : 0.0);
        free(d);
    }
    for (i = j = 0; i < *n; i++)
        if (kept[i])
            m[j++] = m[i];
    *n = j;
    r = ER_OK;
done:
    free(k0);
    free(k1);
    free(kept);
    free(before);
    return r;
}

static int run(const char *in0, const char *in1, const char *out, double ratio,
               int mutual, int max_features, double max_pixels, const char *matcher,
               int checks, int subpixel, const char *guided, double band, er_error *err)
{
    double sx[2] = {1, 1}, sy[2] = {1, 1};
    const char *in[2] = {in0, in1};
    er_features *f[2] = {NULL, NULL};
    const er_features *fc[2] = {NULL, NULL}; /* the same, read only */
    er_image *g[2] = {NULL, NULL};
    er_match *m = NULL;
    int k, i, n = 0, r = ER_ERR;
    for (k = 0; k < 2; k++) { /* the memory limit, before decoding */
        int w, h, wr, hr;
        if (er_png_read_size(&w, &h, in[k], err) != ER_OK)
            return ER_ERR;
        er_reduce_size(w, h, max_pixels, &wr, &hr);
        if ((double)wr * hr > ER_SIFT_MAX_PIXELS)
            return er_fail(err, ER_ERR, "%s: %dx%d is %.1f Mpx; SIFT runs on at most %.0f Mpx "
                           "per image (its scale space takes 0.25 GB per Mpx): use "
                           "--max-pixels", in[k], wr, hr, (double)wr * hr / 1e6,
                           ER_SIFT_MAX_PIXELS / 1e6);
    }
    for (k = 0; k < 2; k++)
        if (!(g[k] = load_grey(in[k], max_pixels, &sx[k], &sy[k], err)))
            goto done;
    if (er_sift_detect_pair(&f[0], &f[1], g[0], g[1], max_features, err) != ER_OK)
        goto done;
    fc[0] = f[0];
    fc[1] = f[1];
    if (guided) { /* along the epipolar lines of F, in the matched images' pixels */
        double F[9], S0[9] = {0}, S1[9] = {0}, S1t[9], Fr[9];
        er_nn_guided_params gp;
        if (er_matrix_read(F, 3, 3, guided, err) != ER_OK)
            goto done;
        /* x_full = s (x + 1/2) - 1/2 (er_reduce_to_full): S_k, then Fr = S1^T F S0 */
        S0[0] = sx[0];
        S0[2] = 0.5 * sx[0] - 0.5;
        S0[4] = sy[0];
        S0[5] = 0.5 * sy[0] - 0.5;
        S0[8] = 1;
        S1[0] = sx[1];
        S1[2] = 0.5 * sx[1] - 0.5;
        S1[4] = sy[1];
        S1[5] = 0.5 * sy[1] - 0.5;
        S1[8] = 1;
        er_mat3_transpose(S1t, S1);
        er_mat3_mul3(Fr, S1t, F, S0);
        gp.band = band / (0.5 * (sx[1] + sy[1]));
        gp.ratio = ratio;
        if (er_nn_match_guided(&m, &n, fc, Fr, &gp, err) != ER_OK)
            goto done;
        printf("matcher=guided\n");
    } else {
        int flann = strcmp(matcher, "flann") == 0 ||
                    (strcmp(matcher, "auto") == 0 && f[0]->n > AUTO_EXACT_MAX &&
                     f[1]->n > AUTO_EXACT_MAX);
        if ((flann ? er_flann_match(&m, &n, f[0], f[1], ratio, mutual, 4, checks, err)
                   : er_nn_match(&m, &n, fc, ratio, mutual, err)) != ER_OK)
            goto done;
        printf("matcher=%s\n", flann ? "flann" : "exact");
    }
    if (subpixel && refine_matches(m, &n, f[0], f[1], g[0], g[1], err) != ER_OK)
        goto done;
    /* the coordinates of the images SIFT ran on, taken back to the files' */
    for (i = 0; i < n; i++) {
        m[i].x0 = (float)er_reduce_to_full(m[i].x0, sx[0]);
        m[i].y0 = (float)er_reduce_to_full(m[i].y0, sy[0]);
        m[i].x1 = subpixel ? er_reduce_to_full(m[i].x1, sx[1])
                           : (float)er_reduce_to_full(m[i].x1, sx[1]);
        m[i].y1 = subpixel ? er_reduce_to_full(m[i].y1, sy[1])
                           : (float)er_reduce_to_full(m[i].y1, sy[1]);
    }
    if (er_matches_write(out, m, n, err) != ER_OK)
        goto done;
    printf("keypoints0=%d\nkeypoints1=%d\nmatches=%d\n", f[0]->n, f[1]->n, n);
    printf("matched_size0=%d %d\nmatched_size1=%d %d\n", g[0]->w, g[0]->h, g[1]->w, g[1]->h);
    r = ER_OK;
done:
    er_image_delete(g[0]);
    er_image_delete(g[1]);
    er_features_delete(f[0]);
    er_features_delete(f[1]);
    free(m);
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
    (void)npos;
    return run(pos[0], pos[1], pos[2], o->ratio, o->mutual, o->max_features, o->max_pixels,
               o->matcher, o->checks, strcmp(o->subpixel, "affine") == 0, o->guided, o->band, err);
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
