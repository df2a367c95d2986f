/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* disparity - what a dense stereo matcher makes of a rectified pair.
 *
 * OpenCV's semi-global matcher (glue/er_sgbm.h) on the rectified images,
 * with its search range taken from the rectification itself: the robust
 * disparity range of the inliers through H0 and H1 (er_disparity_range,
 * lib/er_rectify.h, the figure the rectifiers print), never typed by hand.
 * Outputs (lib/er_disparity.h): the disparity as a 16-bit PNG, a colour
 * preview with its legend, and the flow of the original image 0's pixels
 * to their matches in original image 1 (KITTI's flow PNG).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_cli.h"
#include "er_disparity.h"
#include "er_image.h"
#include "er_io.h"
#include "er_png.h"
#include "er_rectify.h"
#include "er_rectfile.h"
#include "er_reduce.h"
#include "er_sgbm.h"

#define PROG "disparity"

typedef struct {
    const char *preview, *flow, *lens;
    int size0[2], size1[2], rect_size[2], block, level;
    double max_pixels;
} opts_t;

/* The grey image of a PNG. */
static er_image *load_grey(const char *path, er_error *err)
{
    er_image *im = NULL, *g;
    if (er_png_read(&im, path, err) != ER_OK)
        return NULL;
    g = er_image_grey(im, err);
    er_image_delete(im);
    return g;
}

static int write_flow(const char *path, const float *uv, int w, int h, int level,
                      er_error *err)
{
    uint16_t *px = malloc((size_t)w * h * 3 * sizeof *px);
    int r;
    if (!px)
        return er_fail(err, ER_ERR_ALLOC, "out of memory writing the flow");
    er_disparity_flow_code(px, uv, (long)w * h);
    r = er_png_write16(path, px, w, h, 3, level, err);
    free(px);
    return r;
}

static int run(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    er_image *g[2] = {NULL, NULL};
    er_match *inl = NULL;
    er_disparity range;
    er_sgbm_params sp;
    er_dense dense;
    double H0[9], H1[9], s;
    er_disparity_geometry geo;
    er_lens L[2];
    float *disp = NULL, *uv = NULL;
    uint16_t *code = NULL;
    unsigned char *rgb = NULL;
    int k, n = 0, w, h, dmin, dmax, r = ER_ERR;
    const int *rect_size = o->rect_size;
    int canvas[2] = {0, 0}; /* the rectification file's, when it gives the size */
    memset(&dense, 0, sizeof dense);
    long i;
    int size0[2], size1[2], have_lens = o->lens != NULL;
    const char *inliers = pos[npos - 2], *out = pos[npos - 1];
    memcpy(size0, o->size0, sizeof size0);
    memcpy(size1, o->size1, sizeof size1);
    if (npos == 5) { /* the rectification file: H0, H1, the lenses, the sizes */
        er_rectification rf;
        if (o->lens) {
            er_fail(err, ER_ERR_USAGE, "--lens with a rectification file, which holds the "
                    "lenses (%s)", pos[2]);
            goto done;
        }
        if (er_rectfile_read(&rf, pos[2], err) != ER_OK)
            goto done;
        if (!rf.has_H) {
            er_fail(err, ER_ERR, "%s: the %s rectification has no homography (rectify_polar "
                    "--disparity matches its outputs)", pos[2], rf.method);
            goto done;
        }
        memcpy(H0, rf.H[0], sizeof H0);
        memcpy(H1, rf.H[1], sizeof H1);
        memcpy(L, rf.lens, sizeof L);
        have_lens = !er_lens_is_pinhole(&L[0]) || !er_lens_is_pinhole(&L[1]);
        if (size0[0] == 0)
            memcpy(size0, rf.size[0], sizeof size0);
        if (size1[0] == 0)
            memcpy(size1, rf.size[1], sizeof size1);
        if (o->rect_size[0] == 0) { /* (copied: rf ends with this block) */
            canvas[0] = rf.canvas[0][0];
            canvas[1] = rf.canvas[0][1];
            rect_size = canvas;
        }
    } else if (er_matrix_read(H0, 3, 3, pos[2], err) != ER_OK ||
               er_matrix_read(H1, 3, 3, pos[3], err) != ER_OK ||
               (o->lens && er_lens_read(L, o->lens, err) != ER_OK))
        goto done;
    if (er_matches_read(&inl, NULL, &n, inliers, err) != ER_OK)
        goto done;
    if (n < 1) {
        er_fail(err, ER_ERR, "%s: no inliers, no disparity range", inliers);
        goto done;
    }
    if (have_lens) /* H0, H1 map undistorted pixels: so do the inliers */
        er_lens_undistort_matches(inl, n, L);
    if (er_disparity_range(&range, H0, H1, inl, n, err) != ER_OK) {
        r = ER_ERR;
        goto done;
    }
    r = ER_ERR;
    for (k = 0; k < 2; k++)
        if (!(g[k] = load_grey(pos[k], err)))
            goto done;
    if (npos == 5 && rect_size != o->rect_size && (g[0]->w != rect_size[0] ||
                                                   g[0]->h != rect_size[1])) {
        er_fail(err, ER_ERR, "%s is %dx%d but the canvas of %s is %dx%d (a reduced copy: "
                "--rectified-size)", pos[0], g[0]->w, g[0]->h, pos[2], rect_size[0],
                rect_size[1]);
        goto done;
    }
    er_sgbm_params_default(&sp);
    sp.block = o->block;
    {   /* the files may be reduced copies of the rectified images (--rectified-size) */
        const er_dense_params dp = {er_sgbm_dense, &sp, o->max_pixels,
                                    rect_size[0] > 0 ? rect_size[0] : 0};
        if (er_dense_disparity(&dense, &g[0], &g[1], (const double[2]){range.min, range.max},
                               &dp, err) != ER_OK)
            goto done;
    }
    disp = dense.d;
    w = dense.w;
    h = dense.h;
    s = dense.s;
    dmin = dense.dmin;
    dmax = dense.dmax;
    if (!(code = malloc((size_t)w * h * sizeof *code))) {
        er_fail(err, ER_ERR_ALLOC, "out of memory (%dx%d disparities)", w, h);
        goto done;
    }
    for (i = 0; i < (long)w * h; i++) /* in rectified pixels */
        disp[i] = (float)(disp[i] / s);
    geo.H0 = H0;
    geo.H1 = H1;
    geo.lens = have_lens ? L : NULL;
    geo.s = 1 / s;
    memcpy(geo.size0, size0, sizeof geo.size0);
    memcpy(geo.size1, size1, sizeof geo.size1);
    if (size0[0] > 0 && size1[0] > 0 && er_disparity_mask(disp, w, h, &geo, err) < 0)
        goto done;
    for (i = 0; i < (long)w * h; i++)
        code[i] = er_disparity_code(disp[i]);
    if (er_png_write16(out, code, w, h, 1, o->level, err) != ER_OK)
        goto done;
    if (o->preview) {
        const int bar = er_disparity_legend_height(w);
        rgb = malloc((size_t)w * (h + bar) * 3);
        if (!rgb) {
            er_fail(err, ER_ERR_ALLOC, "out of memory for the preview");
            goto done;
        }
        er_disparity_colour(rgb, disp, w, h, dmin / s, dmax / s);
        if (er_png_write8(o->preview, rgb, w, h + bar, 3, o->level, err) != ER_OK)
            goto done;
    }
    if (o->flow) {
        long nf;
        if (size0[0] < 1 || size0[1] < 1) {
            er_fail(err, ER_ERR_USAGE, "--flow needs --size0 W H (original image 0's size) or "
                    "a rectification file");
            goto done;
        }
        if (er_image_check_size(size0[0], size0[1], err) != ER_OK)
            goto done;
        uv = malloc((size_t)size0[0] * size0[1] * 2 * sizeof *uv);
        if (!uv) {
            er_fail(err, ER_ERR_ALLOC, "out of memory for the flow");
            goto done;
        }
        nf = er_disparity_flow(uv, disp, w, h, &geo, err);
        if (nf < 0 || write_flow(o->flow, uv, size0[0], size0[1], o->level, err))
            goto done;
        printf("flow_fraction=%.4f\n", (double)nf / ((double)size0[0] * size0[1]));
    }
    printf("search_range=%d %d\nmatched_size=%d %d\nscale=%.6g\n", dmin, dmax, w, h, 1 / s);
    printf("valid_fraction=%.4f\n", er_disparity_valid_fraction(disp, (long)w * h));
    printf("legend=%.6g %.6g %.6g\n", dmin / s, dmax / s,
           er_disparity_legend_step(dmin / s, dmax / s));
    r = ER_OK;
done:
    er_image_delete(g[0]);
    er_image_delete(g[1]);
    free(inl);
    free(disp);
    free(code);
    free(rgb);
    free(uv);
    return r;
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        {"preview", ER_OPT_STRING, &o.preview, NULL, 0, 0, NULL, "FILE",
         "also write a colour preview (dark blue: smallest disparity, yellow: largest, black: "
         "invalid) with its legend below it (ticks at the multiples of legend's step)", 'o'},
        {"flow", ER_OPT_STRING, &o.flow, NULL, 0, 0, NULL, "FILE",
         "also write, for each pixel of original image 0, its match in original image 1 as "
         "KITTI's flow PNG (needs --size0)", 'o'},
        {"size0", ER_OPT_INT2, o.size0, "0 0", 0, 1e9, NULL, "W H",
         "the size of original image 0 (for --flow, and with --size1 the borders)", 0},
        {"size1", ER_OPT_INT2, o.size1, "0 0", 0, 1e9, NULL, "W H",
         "the size of original image 1: with --size0, disparities whose pixel or match lies "
         "outside the original images (the black borders) are invalid", 0},
        {"rectified-size", ER_OPT_INT2, o.rect_size, "0 0", 0, 1e9, NULL, "W H",
         "the size of the rectified images when rect0.png, rect1.png are reduced copies of "
         "them (warp_epipolar --plain-max-pixels; 0 0: their own size)", 0},
        {"block", ER_OPT_INT, &o.block, "5", 1, 31, NULL, "B",
         "the matcher's block size, odd (OpenCV's blockSize)", 0},
        {"max-pixels", ER_OPT_DOUBLE, &o.max_pixels, "2000000", 1e4, 1e9, NULL, "P",
         "match copies reduced to at most P pixels (the semi-global matcher's memory grows with "
         "pixels x disparities: 2 Mpx x 256 disparities is about 1 GB)", 0},
        ER_OPT_LENS(&o.lens),
        ER_OPT_COMPRESSION(&o.level),
    };
    const er_cli cli = {
        PROG, "rect0.png rect1.png rect.txt|H0.txt H1.txt inliers.txt disp.png",
        "Dense disparity of a rectified pair (OpenCV's StereoSGBM, left-right checked), its "
        "search range from the rectification.",
        "  rect0.png, rect1.png  the rectified images (warp_epipolar by H0, H1), one size\n"
        "  rect.txt              the rectification file (a rectifier's --rect): H0, H1, the\n"
        "                        lenses, the original sizes (--size0, --size1) and the\n"
        "                        canvas (--rectified-size) all from it; or\n"
        "  H0.txt, H1.txt        the rectifying homographies (the rectifier's output)\n"
        "  inliers.txt           the inliers (x0 y0 x1 y1): their disparities through H0,\n"
        "                        H1 give the search range (0.5-99.5th percentiles with the\n"
        "                        rectifiers' margin, then 1 px more on each side)\n"
        "  disp.png              output: 16-bit grey PNG of d = x1' - x0' (rectified pixels),\n"
        "                        d = (v - 32768) / 16, v = 0 invalid, at the matched size\n"
        "stdout: search_range= (matched pixels), matched_size=, scale= (rectified / matched),\n"
        "  valid_fraction=, legend= (min max step, rectified pixels); with --flow also\n"
        "  flow_fraction= (the original pixels given a match)\n",
        opts, (int)(sizeof opts / sizeof *opts), 5, 6, "iiiiio|iiiio",
        "search_range matched_size scale valid_fraction legend flow_fraction"};
    return er_cli_run(&cli, argc, argv, run, &o);
}
