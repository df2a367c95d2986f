/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* warp_epipolar - resample an image through a rectifying homography and draw
 * epipolar lines and matches on the result (and on the original).
 *
 * Lines: N rows y_k = (k + 1/2) H_out / N of the rectified image, the same
 * rows in both images of a rectified pair; mapped back to the original image
 * as the lines l = H^T (0, 1, -y_k)^T (a point x of the original is on it iff
 * H x has ordinate y_k).  Seed 000, Fig. 6; seed 001, Figs. 4-7.
 * The work is in er_warp_cli.h (shared with rectify_pair); here the files.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_cli.h"
#include "er_io.h"
#include "er_png.h"
#include "er_rect_cli.h"
#include "er_rectfile.h"
#include "er_warp_cli.h"

#define PROG "warp_epipolar"

/* The homography (or rectification file), the overlay files, the image,
 * the output size; then the warp. */
static int run(char **pos, int npos, void *ctx, er_error *err)
{
    er_warp_opts *o = ctx;
    er_rect_cli_image im;
    er_warp_job job;
    er_image *in = NULL;
    (void)npos;
    memset(&job, 0, sizeof job);
    o->side = o->side_name ? atoi(o->side_name) : 0;
    job.image = pos[0];
    job.homography = pos[1];
    job.out = pos[2];
    if (er_rect_cli_image_read(&im, pos[1], o->side_name, o->lens, err) != ER_OK)
        return ER_ERR;
    memcpy(job.H, im.H, sizeof job.H);
    job.L = im.L;
    job.have_lens = im.have_lens;
    if ((o->matches && er_matches_read(&job.m, NULL, &job.nm, o->matches, err) != ER_OK) ||
        (o->inliers && er_matches_read(&job.inl, NULL, &job.ni, o->inliers, err) != ER_OK) ||
        er_png_read(&in, pos[0], err) != ER_OK)
        goto fail;
    if (im.is_rect) { /* the image of the file, its canvas */
        const int *sz = o->source_size[0] > 0 ? o->source_size : NULL;
        if (er_rectfile_check_image(&im.rf, im.side, sz ? sz[0] : in->w, sz ? sz[1] : in->h,
                                    sz ? "--source-size" : pos[0], pos[1], err) != ER_OK)
            goto fail;
        job.W = o->size[0] > 0 ? o->size[0] : im.rf.canvas[im.side][0];
        job.H_out = o->size[1] > 0 ? o->size[1] : im.rf.canvas[im.side][1];
    } else {
        job.W = o->size[0] > 0 ? o->size[0] : o->source_size[0] > 0 ? o->source_size[0] : in->w;
        job.H_out = o->size[1] > 0 ? o->size[1] : o->source_size[1] > 0 ? o->source_size[1]
                                                                        : in->h;
    }
    return er_warp_cli_run(&job, in, o, err);
fail:
    er_image_delete(in);
    free(job.m);
    free(job.inl);
    return ER_ERR;
}

int main(int argc, char **argv)
{
    er_warp_opts o;
    const er_opt opts[] = {
        {"size", ER_OPT_INT2, o.size, "0 0", 0, 1e6, NULL, "W H",
         "output size (0 0 = the rectification file's canvas, or with a bare homography the "
         "input size)", 0},
        {"interp", ER_OPT_CHOICE, &o.interp, "bicubic", 0, 0,
         "bilinear|bicubic|spline", NULL,
         "interpolation: bilinear, Keys bicubic (a=-0.5), quintic B-spline", 0},
        {"fill", ER_OPT_DOUBLE, &o.fill, "0", 0, 255, NULL, "V",
         "value of the pixels that map outside the input", 0},
        {"max-pixels", ER_OPT_DOUBLE, &o.max_pixels, "0", 0, 1e9, NULL, "P",
         "write the output reduced to at most P pixels (a preview): resampled once at that "
         "size through S^-1 H, S the reduction (pixel centres, er_reduce.h); lines and "
         "crosses drawn at that size (0 = the full output)", 0},
        {"source-size", ER_OPT_INT2, o.source_size, "0 0", 0, 1e6, NULL, "W H",
         "im.png is a reduced copy (to_png --max-pixels) of a W x H image: H.txt, --matches, "
         "--inliers and --lens are the full image's, --size is the full output's "
         "(0 0 = im.png is the image itself)", 0},
        {"plain-max-pixels", ER_OPT_DOUBLE, &o.plain_max_pixels, "0", 0, 1e9, NULL, "P",
         "--plain at most P pixels: a larger output is written grey and reduced (Gaussian "
         "prefilter), a matcher's copy (0 = the output itself)", 0},
        {"lens", ER_OPT_STRING, &o.lens, NULL, 0, 0, NULL, "FILE",
         "the image was recorded through the lens of --side in FILE (orsa_fundamental "
         "--lens): H maps its undistorted pixels, the output samples distort(H^-1 q), "
         "anti-aliased at that map's local scale, lines on the original are curves", 'i'},
        {"plain", ER_OPT_STRING, &o.plain, NULL, 0, 0, NULL, "FILE",
         "also write the output without its overlays (lines, crosses): what a stereo "
         "matcher reads", 'o'},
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
        ER_OPT_INLIERS(&o.inliers),
        ER_OPT_SIDE(&o.side_name, "its point of each match (x0 y0 or x1 y1)"),
        {"original-max-pixels", ER_OPT_DOUBLE, &o.original_max_pixels, "0", 0, 1e9, NULL, "P",
         "--original reduced to at most P pixels (Gaussian prefilter, er_reduce.h), its "
         "lines and crosses drawn at that size (0 = the input's size)", 0},
        {"original", ER_OPT_STRING, &o.original, NULL, 0, 0, NULL, "FILE",
         "also write the original image with the lines mapped back and the crosses", 'o'},
        ER_OPT_COMPRESSION(&o.level),
        {"threads", ER_OPT_INT, &o.threads, "2", 1, 16, NULL, "T",
         "number of threads of the resampling", 0},
        {"timing", ER_OPT_FLAG, &o.timing, NULL, 0, 0, NULL, NULL,
         "also print resample_seconds= (wall time of the resampling alone)", 0},
    };
    const er_cli cli = {
        PROG, "im.png rect.txt|H.txt out.png",
        "Warp an image by a homography (inverse mapping) and draw epipolar overlays.",
        "  im.png   input image (any PNG; colour kept)\n"
        "  rect.txt the rectification file of a rectifier (--rect): image --side's H, lens\n"
        "           and canvas (the output's size); or\n"
        "  H.txt    3x3 homography, original pixel coordinates -> output pixel coordinates\n"
        "  out.png  output image (8-bit; RGB when overlays are drawn)\n"
        "stdout: output_size=W H, valid_fraction=, antialias_samples= (largest n of\n"
        "  the n x n anti-aliasing samples; 1: the image is nowhere shrunk);\n"
        "  with --timing, resample_seconds=\n",
        opts, (int)(sizeof opts / sizeof *opts), 3, 3, "iio",
        "output_size valid_fraction antialias_samples resample_seconds"};
    return er_cli_run(&cli, argc, argv, run, &o);
}
