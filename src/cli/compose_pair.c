/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* compose_pair - side-by-side composite of a pair (left | right, same rows),
 * with horizontal epipolar lines drawn across both images: on a rectified
 * pair, corresponding points lie on the same line. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "er_cli.h"
#include "er_draw.h"
#include "er_io.h"
#include "er_png.h"
#include "er_reduce.h"

#define PROG "compose_pair"

typedef struct {
    int lines, gap, level;
    double max_pixels;
    const char *matches, *inliers;
} opts_t;

/* Crosses at both points of the matches (the inliers green, the others red;
 * all green with one list): point k of a match is drawn through the
 * homography taking image k's original pixels to the composite's (the
 * reduction by sx[k], sy[k] about pixel centres, then the shift x0[k]). */
static void draw_pairs(er_canvas *cv, const er_match *m, int nm, const er_match *inl, int ni,
                       const double *sx, const double *sy, const int *x0)
{
    int k, r = cv->w > 2400 || cv->h > 1200 ? 6 : 4;
    for (k = 0; k < 2; k++) {
        const double H[9] = {1 / sx[k], 0, x0[k] + 0.5 / sx[k] - 0.5,
                             0, 1 / sy[k], 0.5 / sy[k] - 0.5, 0, 0, 1};
        if (m)
            er_canvas_matches(cv, H, m, nm, inl, ni, k, r);
        else
            er_canvas_matches(cv, H, inl, ni, NULL, 0, k, r);
    }
}

/* Both images reduced by one factor (rows stay aligned) so that the
 * composite fits max_pixels (0: no limit). */
static int fit(er_image **im, int gap, double max_pixels, er_error *err)
{
    double W = im[0]->w + gap + im[1]->w, H = im[0]->h > im[1]->h ? im[0]->h : im[1]->h, s;
    int k;
    if (!(max_pixels > 0) || W * H <= max_pixels)
        return ER_OK;
    s = sqrt(W * H / max_pixels);
    for (k = 0; k < 2; k++) {
        int w = (int)floor(im[k]->w / s), h = (int)floor(im[k]->h / s);
        er_image *r = er_reduce(im[k], w < 1 ? 1 : w, h < 1 ? 1 : h, err);
        if (!r)
            return ER_ERR;
        er_image_delete(im[k]);
        im[k] = r;
    }
    return ER_OK;
}

static int run(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    er_image *im[2] = {NULL, NULL};
    er_canvas *cv = NULL;
    er_match *m = NULL, *inl = NULL;
    int k, y, W, H, x0[2], w0[2], h0[2], nm = 0, ni = 0, r = ER_ERR;
    double sx[2], sy[2];
    if ((o->matches && er_matches_read(&m, NULL, &nm, o->matches, err) != ER_OK) ||
        (o->inliers && er_matches_read(&inl, NULL, &ni, o->inliers, err) != ER_OK))
        goto done;
    for (k = 0; k < 2; k++) {
        if (er_png_read(&im[k], pos[k], err) != ER_OK)
            goto done;
        w0[k] = im[k]->w;
        h0[k] = im[k]->h;
    }
    if (fit(im, o->gap, o->max_pixels, err) != ER_OK)
        goto done;
    for (k = 0; k < 2; k++) {
        sx[k] = (double)w0[k] / im[k]->w;
        sy[k] = (double)h0[k] / im[k]->h;
    }
    W = im[0]->w + o->gap + im[1]->w;
    H = im[0]->h > im[1]->h ? im[0]->h : im[1]->h;
    cv = er_canvas_new(W, H, err);
    if (!cv)
        goto done;
    x0[0] = 0;
    x0[1] = im[0]->w + o->gap;
    for (k = 0; k < 2; k++) {
        er_canvas strip = *cv;
        for (y = 0; y < im[k]->h; y++) {
            /* write row y of image k at column x0[k] */
            strip.rgb = cv->rgb + 3 * ((size_t)W * y + x0[k]);
            strip.w = im[k]->w;
            er_canvas_set_row(&strip, 0, im[k]->data + (size_t)y * im[k]->w * im[k]->c,
                              im[k]->c);
        }
    }
    for (k = 0; k < o->lines; k++) {
        double yk = (k + 0.5) * H / o->lines;
        er_canvas_line(cv, -1, yk, W, yk, ER_LINE_COLOURS[k % ER_NLINE_COLOURS]);
    }
    if (m || inl)
        draw_pairs(cv, m, nm, inl, ni, sx, sy, x0);
    (void)npos;
    r = er_png_write8(pos[2], cv->rgb, W, H, 3, o->level, err);
    if (r == ER_OK)
        printf("output_size=%d %d\n", W, H);
done:
    er_image_delete(im[0]);
    er_image_delete(im[1]);
    er_canvas_delete(cv);
    free(m);
    free(inl);
    return r;
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        {"lines", ER_OPT_INT, &o.lines, "0", 0, 10000, NULL, "N",
         "draw N evenly spaced horizontal lines across both images", 0},
        {"gap", ER_OPT_INT, &o.gap, "4", 0, 10000, NULL, "G",
         "black columns between the images", 0},
        ER_OPT_COMPRESSION(&o.level),
        {"matches", ER_OPT_STRING, &o.matches, NULL, 0, 0, NULL, "FILE",
         "crosses at both points of these matches (x0 y0 x1 y1 of the two images)", 'i'},
        ER_OPT_INLIERS(&o.inliers),
        {"max-pixels", ER_OPT_DOUBLE, &o.max_pixels, "0", 0, 1e9, NULL, "P",
         "reduce both images by one factor (Gaussian prefilter) so that the composite "
         "has at most P pixels (0 = full size)", 0},
    };
    const er_cli cli = {
        PROG, "left.png right.png out.png",
        "Side-by-side composite of a pair, with horizontal lines across both.",
        "  left.png, right.png  the pair (rows aligned at the top)\n"
        "  out.png              output RGB composite\n",
        opts, (int)(sizeof opts / sizeof *opts), 3, 3, "iio"};
    return er_cli_run(&cli, argc, argv, run, &o);
}
