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
#include "er_io.h"
#include "er_lens.h"
#include "er_linalg.h"

#define PROG "rectify_points"

typedef struct {
    const char *lens;
    int side, inverse;
} opts_t;

static int run(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    double H[9], Hi[9], *xy = NULL;
    er_lens L[2];
    int n = 0, *lines = NULL, i, r = ER_ERR;
    (void)npos;
    if (er_matrix_read(H, 3, 3, pos[0], err) != ER_OK)
        return ER_ERR;
    er_mat3_normalize(H);
    if (!er_mat3_inverse(Hi, H))
        return er_fail(err, ER_ERR, "%s: the homography is singular", pos[0]);
    if (o->lens && er_lens_read(L, o->lens, err) != ER_OK)
        return ER_ERR;
    if (er_points_read(&xy, &lines, &n, pos[1], err) != ER_OK)
        return ER_ERR;
    for (i = 0; i < n; i++) {
        double *p = xy + 2 * i, u = p[0], v = p[1];
        int ok;
        if (!o->inverse) {
            if (o->lens)
                er_lens_undistort(&u, &v, &L[o->side], u, v);
            ok = er_homog_apply(&p[0], &p[1], H, u, v);
        } else {
            ok = er_homog_apply(&u, &v, Hi, u, v) &&
                 (!o->lens || er_lens_distort(&u, &v, &L[o->side], u, v));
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
        {"side", ER_OPT_INT, &o.side, "0", 0, 1, NULL, "K",
         "which image's lens of the --lens file (0 or 1)", 0},
        {"inverse", ER_OPT_FLAG, &o.inverse, NULL, 0, 0, NULL, NULL,
         "from the rectified image back to the original one", 0},
    };
    const er_cli cli = {
        PROG, "H.txt points.txt out.txt",
        "Points of an original image carried through its rectification (or back).",
        "  H.txt       the image's rectifying homography (original -> rectified pixels)\n"
        "  points.txt  input points, one per line: x y\n"
        "  out.txt     output points, same order: x y\n"
        "stdout: points=\n",
        opts, (int)(sizeof opts / sizeof *opts), 3, 3, "iio", "points"};
    return er_cli_run(&cli, argc, argv, run, &o);
}
