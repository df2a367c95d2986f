/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* rectify_points - points of an original image carried to its rectified
 * image, or back, through its rectification: the homography H (original ->
 * rectified pixels) and, for a lens (er_lens.h), the undistortion before it:
 *     forward   q = H undistort(x),    inverse   x = distort(H^-1 q).
 * For annotations drawn on one image and wanted on the other, and for the
 * tests and benchmarks that measure a rectification at known points.
 */
#include <stdio.h>
#include <stdlib.h>

#include "er_cli.h"
#include "er_rect_cli.h"
#include "er_io.h"
#include "er_lens.h"
#include "er_linalg.h"

#define PROG "rectify_points"

typedef struct {
    const char *lens, *side;
    int inverse;
} opts_t;

static int run(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    double Hi[9], *xy = NULL;
    er_rect_cli_image im;
    int n = 0, *lines = NULL, i, r = ER_ERR;
    (void)npos;
    if (er_rect_cli_image_read(&im, pos[0], o->side, o->lens, err) != ER_OK)
        return ER_ERR;
    if (!er_mat3_inverse(Hi, im.H))
        return er_fail(err, ER_ERR, "%s: the homography is singular", pos[0]);
    if (er_points_read(&xy, &lines, &n, pos[1], err) != ER_OK)
        return ER_ERR;
    for (i = 0; i < n; i++) {
        double *p = xy + 2 * i, u = p[0], v = p[1];
        int ok;
        if (!o->inverse) {
            er_lens_undistort(&u, &v, &im.L, u, v);
            ok = er_homog_apply(&p[0], &p[1], im.H, u, v);
        } else {
            ok = er_homog_apply(&u, &v, Hi, u, v) && er_lens_distort(&u, &v, &im.L, u, v);
            p[0] = u;
            p[1] = v;
        }
        if (!ok) {
            er_fail(err, ER_ERR, "%s:%d: the point (%g, %g) has no image (%s)", pos[1],
                    lines[i], xy[2 * i], xy[2 * i + 1],
                    o->inverse ? "beyond the lens's range or at infinity" : "sent to infinity");
            goto done;
        }
    }
    if (er_points_write(pos[2], xy, n, err) != ER_OK)
        goto done;
    printf("points=%d\n", n);
    r = ER_OK;
done:
    free(xy);
    free(lines);
    return r;
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        ER_OPT_LENS(&o.lens),
        ER_OPT_SIDE(&o.side, "its lens of the --lens file"),
        {"inverse", ER_OPT_FLAG, &o.inverse, NULL, 0, 0, NULL, NULL,
         "from the rectified image back to the original one", 0},
    };
    const er_cli cli = {
        PROG, "rect.txt|H.txt points.txt out.txt",
        "Points of an original image carried through its rectification (or back).",
        "  rect.txt    a rectification file (a rectifier's --rect): image --side's H, lens\n"
        "  H.txt       or the image's rectifying homography (original -> rectified pixels)\n"
        "  points.txt  input points, one per line: x y\n"
        "  out.txt     output points, same order: x y\n"
        "stdout: points=\n",
        opts, (int)(sizeof opts / sizeof *opts), 3, 3, "iio", "points"};
    return er_cli_run(&cli, argc, argv, run, &o);
}
