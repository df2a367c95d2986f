/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* warp_epipolar - resample an image through a rectifying homography and draw
 * epipolar lines and matches on the result (and on the original).
 *
 * Lines: N rows y_k = (k + 1/2) H_out / N of the rectified image, the same
 * rows in both images of a rectified pair; mapped back to the original image
 * as the lines l = H^T (0, 1, -y_k)^T (a point x of the original is on it iff
 * H x has ordinate y_k).  Seed 000, Fig. 6; seed 001, Figs. 4-7.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_cli.h"
#include "er_draw.h"
#include "er_io.h"
#include "er_linalg.h"
#include "er_png.h"
#include "er_warp.h"

#define PROG "warp_epipolar"

typedef struct {
    int size[2], lines, side, noaa, supersample, level, threads;
    double fill;
    const char *interp, *mask, *matches, *inliers, *original;
} opts_t;

/* Crosses at the points of side 'side' of matches mapped by H (NULL: as is);
 * those also in 'inl' (or all when only one list is given) in green. */
static void draw_matches(er_canvas *cv, const double *H, const er_match *m, int nm,
                         const er_match *inl, int ni, int side)
{
    int i, j, r = cv->w > 1200 || cv->h > 1200 ? 6 : 4;
    for (i = 0; i < nm; i++) {
        double x = side ? m[i].x1 : m[i].x0, y = side ? m[i].y1 : m[i].y0, u = x, v = y;
        int is_in = inl == NULL;
        for (j = 0; j < ni && !is_in; j++)
            is_in = memcmp(&inl[j], &m[i], sizeof *m) == 0;
        if (H && !er_homog_apply(&u, &v, H, x, y))
            continue;
        er_canvas_cross(cv, u, v, r, is_in ? ER_INLIER_COLOUR : ER_OUTLIER_COLOUR);
    }
}

static int run(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    er_image *in = NULL;
    er_canvas *cv = NULL, *orig = NULL;
    unsigned char *grey = NULL, *mask = NULL;
    er_match *m = NULL, *inl = NULL, *pts;
    double H[9], Hi[9];
    int nsamples = 1;
    int W, Hh, y, nm = 0, ni = 0, npts, k, r = ER_ERR, overlay;
    long valid;
    er_warp_levels levels = {0, {NULL}};
    er_interp interp;
    (void)npos;
    interp = er_interp_named(o->interp);
    if (er_matrix_read(H, 3, 3, pos[1], err) != ER_OK)
        return ER_ERR;
    er_mat3_normalize(H); /* any scale: 1e300 H is H */
    if (!er_mat3_inverse(Hi, H))
        return er_fail(err, ER_ERR, "%s: the homography is singular", pos[1]);
    if (o->matches && er_matches_read(&m, NULL, &nm, o->matches, err) != ER_OK)
        goto done;
    if (o->inliers && er_matches_read(&inl, NULL, &ni, o->inliers, err) != ER_OK)
        goto done;
    if (er_png_read(&in, pos[0], err) != ER_OK)
        goto done;
    W = o->size[0] > 0 ? o->size[0] : in->w;
    Hh = o->size[1] > 0 ? o->size[1] : in->h;
    if (er_image_check_size(W, Hh, err) != ER_OK)
        goto done;
    overlay = o->lines > 0 || m || inl;
    /* the list drawn: all matches (outliers red) or the inliers alone */
    pts = m ? m : inl;
    npts = m ? nm : ni;
    if (o->original) {
        orig = er_canvas_new(in->w, in->h, err);
        if (!orig)
            goto done;
        for (y = 0; y < in->h; y++)
            er_canvas_set_row(orig, y, in->data + (size_t)y * in->w * in->c, in->c);
    }
    /* the prefiltered levels (before the input is prepared: they are made
     * from its samples, not from its spline coefficients) */
    if (!o->noaa && !o->supersample &&
        er_warp_levels_build(&levels, in, interp, er_warp_max_scale(Hi, W, Hh), err) != ER_OK)
        goto done;
    if (er_warp_prepare(in, interp, err) != ER_OK)
        goto done;
    if (o->mask)
        mask = malloc((size_t)W * Hh);
    if (overlay || in->c == 3)
        cv = er_canvas_new(W, Hh, err);
    else
        grey = malloc((size_t)W * Hh);
    if ((o->mask && !mask) || (!cv && !grey)) {
        er_fail(err, ER_ERR_ALLOC, "out of memory for a %dx%d output", W, Hh);
        goto done;
    }
    if (!o->noaa && !o->supersample)
        valid = er_warp_levels_to_bytes(cv ? cv->rgb : grey, cv ? 3 : 1, mask, W, Hh, &levels,
                                        Hi, interp, (float)o->fill, o->threads, &nsamples);
    else
        valid = er_warp_to_bytes(cv ? cv->rgb : grey, cv ? 3 : 1, mask, W, Hh, in, Hi, interp,
                                 (float)o->fill, !o->noaa, o->threads, &nsamples);
    if (valid < 0) {
        er_fail(err, ER_ERR_ALLOC, "out of memory");
        goto done;
    }
    if (valid == 0) {
        er_fail(err, ER_ERR, "%s: the homography sends the whole image outside the "
                "%dx%d output", pos[1], W, Hh);
        goto done;
    }
    for (k = 0; k < o->lines; k++) {
        double yk = (k + 0.5) * Hh / o->lines;
        const unsigned char *col = ER_LINE_COLOURS[k % ER_NLINE_COLOURS];
        if (cv)
            er_canvas_line(cv, -1, yk, W, yk, col);
        if (orig) /* l = H^T (0, 1, -y)^T */
            er_canvas_hline(orig, H[3] - yk * H[6], H[4] - yk * H[7], H[5] - yk * H[8], col);
    }
    if (pts) {
        draw_matches(cv, H, pts, npts, m ? inl : NULL, m ? ni : 0, o->side);
        if (orig)
            draw_matches(orig, NULL, pts, npts, m ? inl : NULL, m ? ni : 0, o->side);
    }
    if (cv)
        r = er_png_write8(pos[2], cv->rgb, W, Hh, 3, o->level, err);
    else
        r = er_png_write8(pos[2], grey, W, Hh, 1, o->level, err);
    if (r == ER_OK && mask && er_png_write8(o->mask, mask, W, Hh, 1, o->level, err) != ER_OK)
        r = ER_ERR;
    if (r == ER_OK && orig &&
        er_png_write8(o->original, orig->rgb, orig->w, orig->h, 3, o->level, err) != ER_OK)
        r = ER_ERR;
    if (r != ER_OK) /* er_cli_run removes the whole set */
        goto done;
    printf("output_size=%d %d\nvalid_fraction=%.6g\nantialias_samples=%d\n", W, Hh,
           (double)valid / ((double)W * Hh), nsamples);
done:
    er_warp_levels_free(&levels);
    er_image_delete(in);
    er_canvas_delete(cv);
    er_canvas_delete(orig);
    free(grey);
    free(mask);
    free(m);
    free(inl);
    return r;
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        {"size", ER_OPT_INT2, o.size, "0 0", 0, 1e6, NULL, "W H",
         "output size (0 0 = the input size)", 0},
        {"interp", ER_OPT_CHOICE, &o.interp, "bicubic", 0, 0,
         "bilinear|bicubic|spline", NULL,
         "interpolation: bilinear, Keys bicubic (a=-0.5), quintic B-spline", 0},
        {"fill", ER_OPT_DOUBLE, &o.fill, "0", 0, 255, NULL, "V",
         "value of the pixels that map outside the input", 0},
        {"mask", ER_OPT_STRING, &o.mask, NULL, 0, 0, NULL, "FILE",
         "also write the validity mask (255 inside the input, 0 outside)", 'o'},
        {"supersample", ER_OPT_FLAG, &o.supersample, NULL, 0, 0, NULL, NULL,
         "anti-aliasing by n x n supersampling (the reference; default: prefiltered "
         "levels, two samples per pixel)", 0},
        {"no-antialias", ER_OPT_FLAG, &o.noaa, NULL, 0, 0, NULL, NULL,
         "no anti-aliasing where H shrinks the image (one sample per pixel)", 0},
        {"lines", ER_OPT_INT, &o.lines, "0", 0, 10000, NULL, "N",
         "draw N evenly spaced horizontal epipolar lines", 0},
        {"matches", ER_OPT_STRING, &o.matches, NULL, 0, 0, NULL, "FILE",
         "draw these matches as crosses (x0 y0 x1 y1 per line)", 'i'},
        {"inliers", ER_OPT_STRING, &o.inliers, NULL, 0, 0, NULL, "FILE",
         "inliers: green crosses; with --matches the others are red", 'i'},
        {"side", ER_OPT_INT, &o.side, "0", 0, 1, NULL, "0|1",
         "which point of each match this image shows (x0 y0 or x1 y1)", 0},
        {"original", ER_OPT_STRING, &o.original, NULL, 0, 0, NULL, "FILE",
         "also write the original image with the lines mapped back and the crosses", 'o'},
        {"compression", ER_OPT_INT, &o.level, "1", 0, 9, NULL, "L",
         "PNG (zlib) compression level", 0},
        {"threads", ER_OPT_INT, &o.threads, "2", 1, 16, NULL, "T",
         "number of threads of the resampling", 0},
    };
    const er_cli cli = {
        PROG, "im.png H.txt out.png",
        "Warp an image by a homography (inverse mapping) and draw epipolar overlays.",
        "  im.png   input image (any PNG; colour kept)\n"
        "  H.txt    3x3 homography, original pixel coordinates -> output pixel coordinates\n"
        "  out.png  output image (8-bit; RGB when overlays are drawn)\n"
        "stdout: output_size=W H, valid_fraction=, antialias_samples= (largest n of\n"
        "  the n x n anti-aliasing samples; 1: the image is nowhere shrunk)\n",
        opts, (int)(sizeof opts / sizeof *opts), 3, 3, "iio"};
    return er_cli_run(&cli, argc, argv, run, &o);
}
