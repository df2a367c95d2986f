/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_reduce - er_reduce: sizes within the budget, the pixel-centre mapping
 * x = (x' + 0.5) s - 0.5 (a linear ramp comes out as the ramp at the mapped
 * points, away from the mirrored borders), constant images stay constant, a
 * fine stripe pattern is averaged (no aliasing), identity when it fits. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "er_reduce.h"

static void test_sizes(void)
{
    int w, h;
    er_reduce_size(6000, 4000, 3e6, &w, &h);
    check((double)w * h <= 3e6 && w * h > 2.99e6, "%dx%d", w, h);
    check(fabs((double)w / h - 1.5) < 0.01, "aspect %dx%d", w, h);
    er_reduce_size(612, 459, 3e6, &w, &h);
    check(w == 612 && h == 459, "fits: %dx%d", w, h);
    er_reduce_size(100000, 1, 10, &w, &h);
    check(w >= 1 && h == 1 && w <= 10, "strip: %dx%d", w, h);
}

static void test_ramp(void)
{
    er_error err;
    er_image *im = er_image_new(300, 200, 1, &err), *r;
    int x, y;
    double worst = 0;
    for (y = 0; y < 200; y++)
        for (x = 0; x < 300; x++)
            im->data[x + 300 * y] = (float)(0.5 * x + 0.25 * y);
    r = er_reduce(im, 70, 45, &err);  /* non-integer factors 4.29, 4.44 */
    check(r != NULL, "%s", err.msg);
    for (y = 3; y < 42; y++)
        for (x = 3; x < 67; x++) {
            double u = er_reduce_to_full(x, 300.0 / 70), v = er_reduce_to_full(y, 200.0 / 45);
            worst = fmax(worst, fabs(r->data[x + 70 * y] - (0.5 * u + 0.25 * v)));
        }
    /* 0.005 grey levels = 0.01 px of the ramp (a half-pixel slip: 0.25) */
    check(worst < 5e-3, "ramp off by %g (pixel-centre mapping)", worst);
    er_image_delete(r);
    er_image_delete(im);
}

static void test_stripes_and_constant(void)
{
    er_error err;
    er_image *im = er_image_new(400, 40, 3, &err), *r;
    int x, y, k;
    double mn = 1e9, mx = -1e9;
    for (y = 0; y < 40; y++)
        for (x = 0; x < 400; x++)
            for (k = 0; k < 3; k++)
                im->data[k + 3 * (x + 400 * y)] = k == 1 ? 100.0f : (x % 2 ? 255.0f : 0.0f);
    r = er_reduce(im, 73, 7, &err);
    check(r != NULL, "%s", err.msg);
    for (y = 0; y < 7; y++)
        for (x = 0; x < 73; x++) {
            if (x >= 3 && x < 70) { /* the mirrored borders break the pattern */
                mn = fmin(mn, r->data[3 * (x + 73 * y)]);
                mx = fmax(mx, r->data[3 * (x + 73 * y)]);
            }
            check(fabs(r->data[1 + 3 * (x + 73 * y)] - 100) < 1e-3, "constant channel moved");
        }
    check(mx - mn < 8 && fabs(0.5 * (mx + mn) - 127.5) < 4, "stripes aliased: %g..%g", mn, mx);
    er_image_delete(r);
    r = er_reduce(im, 400, 40, &err);
    check(r && r->data[3] == 255 && r->data[0] == 0, "identity changed the image");
    er_image_delete(r);
    check(er_reduce(im, 401, 40, &err) == NULL, "a larger size accepted");
    er_image_delete(im);
}

int main(void)
{
    test_sizes();
    test_ramp();
    test_stripes_and_constant();
    return check_report("test_reduce");
}
