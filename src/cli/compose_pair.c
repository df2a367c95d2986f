/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* compose_pair - side-by-side composite of a pair (left | right, same rows),
 * with horizontal epipolar lines drawn across both images: on a rectified
 * pair, corresponding points lie on the same line. */
#include <stdio.h>
#include <stdlib.h>

#include "er_cli.h"
#include "er_compose.h"
#include "er_io.h"
#include "er_png.h"
#include "er_rectfile.h"

#define PROG "compose_pair"

typedef struct {
    int lines, gap, level, size[2][2];
    double max_pixels;
    const char *matches, *inliers, *rect;
} opts_t;

/* With --rect: the images are its rectified pair (their sizes, or those of
 * --size0/1, are its canvases) and the matches, recorded pixels of the
 * originals, are drawn where the rectification takes them. */
static int apply_rect(const opts_t *o, char **pos, const int *w, const int *h, er_match *m,
                      int nm, er_match *inl, int ni, er_error *err)
{
    er_rectification rf;
    int k;
    if (!o->rect)
        return ER_OK;
    if (er_rectfile_read(&rf, o->rect, err) != ER_OK)
        return ER_ERR;
    for (k = 0; k < 2; k++) {
        int W = o->size[k][0] > 0 ? o->size[k][0] : w[k];
        int H = o->size[k][0] > 0 ? o->size[k][1] : h[k];
        if (W != rf.canvas[k][0] || H != rf.canvas[k][1])
            return er_fail(err, ER_ERR, "%s is %dx%d but the rectified image %d of %s is "
                           "%dx%d", o->size[k][0] > 0 ? (k ? "--size1" : "--size0") : pos[k],
                           W, H, k, o->rect, rf.canvas[k][0], rf.canvas[k][1]);
    }
    if (!rf.has_H && (m || inl))
        return er_fail(err, ER_ERR, "%s: the %s rectification has no homography to carry the "
                       "matches", o->rect, rf.method);
    er_rectification_map_matches(m, nm, &rf);
    er_rectification_map_matches(inl, ni, &rf);
    return ER_OK;
}

static int run(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    er_image *im[2] = {NULL, NULL};
    er_canvas *cv = NULL;
    er_match *m = NULL, *inl = NULL;
    er_compose_layout L;
    int k, w[2], h[2], nm = 0, ni = 0, r = ER_ERR;
    (void)npos;
    if ((o->matches && er_matches_read(&m, NULL, &nm, o->matches, err) != ER_OK) ||
        (o->inliers && er_matches_read(&inl, NULL, &ni, o->inliers, err) != ER_OK))
        goto done;
    for (k = 0; k < 2; k++)
        if (er_png_read_size(&w[k], &h[k], pos[k], err) != ER_OK)
            goto done;
    if (apply_rect(o, pos, w, h, m, nm, inl, ni, err) != ER_OK)
        goto done;
    er_compose_plan(&L, (const int[4]){w[0], h[0], w[1], h[1]}, o->gap, o->max_pixels);
    for (k = 0; k < 2; k++) /* reduced copies: their reductions compose (er_reduce.h) */
        if (o->size[k][0] > 0) {
            if (o->size[k][0] < w[k] || o->size[k][1] < h[k]) {
                er_fail(err, ER_ERR_USAGE, "--size%d %d %d is smaller than %s (%dx%d)", k,
                        o->size[k][0], o->size[k][1], pos[k], w[k], h[k]);
                goto done;
            }
            L.sx[k] *= (double)o->size[k][0] / w[k];
            L.sy[k] *= (double)o->size[k][1] / h[k];
        }
    cv = er_canvas_new(L.W, L.H, err);
    if (!cv)
        goto done;
    for (k = 0; k < 2; k++) { /* one decoded image at a time: memory */
        if (er_png_read(&im[k], pos[k], err) != ER_OK)
            goto done;
        if (im[k]->w != w[k] || im[k]->h != h[k]) {
            er_fail(err, ER_ERR, "%s changed while it was read", pos[k]);
            goto done;
        }
        if (er_compose_place(cv, &L, k, im[k], err) != ER_OK)
            goto done;
        er_image_delete(im[k]);
        im[k] = NULL;
    }
    er_compose_lines(cv, o->lines);
    er_compose_matches(cv, &L, m, nm, inl, ni);
    r = er_png_write8(pos[2], cv->rgb, L.W, L.H, 3, o->level, err);
    if (r == ER_OK)
        printf("output_size=%d %d\n", L.W, L.H);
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
        {"size0", ER_OPT_INT2, o.size[0], "0 0", 0, 1e6, NULL, "W H",
         "left.png is a reduced copy (to_png --max-pixels) of a W x H image: the matches' "
         "x0 y0 are in that image's pixels (0 0 = left.png is the image)", 0},
        {"size1", ER_OPT_INT2, o.size[1], "0 0", 0, 1e6, NULL, "W H",
         "the same for right.png and x1 y1", 0},
        {"rect", ER_OPT_STRING, &o.rect, NULL, 0, 0, NULL, "FILE",
         "the rectification file of the pair (a rectifier's --rect): the images' sizes "
         "checked against its canvases, --matches and --inliers in the original images' "
         "recorded pixels, drawn where it takes them", 'i'},
        {"max-pixels", ER_OPT_DOUBLE, &o.max_pixels, "0", 0, 1e9, NULL, "P",
         "reduce both images by one factor (Gaussian prefilter) so that the composite "
         "has at most P pixels (0 = full size)", 0},
    };
    const er_cli cli = {
        PROG, "left.png right.png out.png",
        "Side-by-side composite of a pair, with horizontal lines across both.",
        "  left.png, right.png  the pair (rows aligned at the top)\n"
        "  out.png              output RGB composite\n",
        opts, (int)(sizeof opts / sizeof *opts), 3, 3, "iio", "output_size"};
    return er_cli_run(&cli, argc, argv, run, &o);
}
