/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_compose - the side-by-side composite: a layout that fits never
 * reduces; one that does not is reduced by one factor to the budget or just
 * under it (the gap included), for many sizes; images are placed at their
 * columns, black between; an 8-bit canvas placed as the same float image
 * gives the same pixels, reduced or not; the lines cross both images. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "er_compose.h"
#include "er_rng.h"

int main(void)
{
    er_error err;
    er_compose_layout L;
    er_rng rng;
    int t, k, x, y;
    er_rng_seed(&rng, 3);
    er_compose_plan(&L, (const int[4]){30, 20, 25, 24}, 4, 5000);
    check(L.w[0] == 30 && L.h[1] == 24 && L.W == 59 && L.H == 24 && L.x0[1] == 34 &&
          L.sx[0] == 1 && L.sy[1] == 1, "fits: %d x %d", L.W, L.H);
    for (t = 0; t < 500; t++) {
        int w0 = 1 + (int)(5000 * er_rng_uniform(&rng)), h0 = 1 + (int)(4000 * er_rng_uniform(&rng));
        int w1 = 1 + (int)(5000 * er_rng_uniform(&rng)), h1 = 1 + (int)(4000 * er_rng_uniform(&rng));
        double P = 1e4 + 4e6 * er_rng_uniform(&rng), area;
        er_compose_plan(&L, (const int[4]){w0, h0, w1, h1}, 4, P);
        area = (double)L.W * L.H;
        check(area <= P, "%dx%d + %dx%d into %.0f: %d x %d", w0, h0, w1, h1, P, L.W, L.H);
        if ((double)(w0 + 4 + w1) * (h0 > h1 ? h0 : h1) > P && L.w[0] > 50 && L.w[1] > 50)
            check(area > 0.97 * P, "close to the budget: %.0f of %.0f", area, P);
        check(fabs(L.sx[0] * L.w[0] - w0) < 1e-6 && fabs(L.sy[1] * L.h[1] - h1) < 1e-6,
              "factors");
        check(fabs(log(L.sx[0] / L.sx[1])) < 0.05 || L.w[0] < 40 || L.w[1] < 40,
              "one factor for both: %g %g", L.sx[0], L.sx[1]);
    }
    /* placing: a canvas and the same float image, reduced and not */
    for (t = 0; t < 2; t++) {
        er_canvas *src = er_canvas_new(60, 40, &err), *a, *b;
        er_image *f = er_image_new(60, 40, 3, &err);
        size_t i;
        for (i = 0; i < 60 * 40 * 3; i++)
            f->data[i] = src->rgb[i] = (unsigned char)((i * 7919u) % 256);
        er_compose_plan(&L, (const int[4]){60, 40, 60, 40}, 4, t ? 2000 : 0);
        a = er_canvas_new(L.W, L.H, &err);
        b = er_canvas_new(L.W, L.H, &err);
        for (k = 0; k < 2; k++) {
            check(er_compose_place_canvas(a, &L, k, src, &err) == ER_OK, "%s", err.msg);
            check(er_compose_place(b, &L, k, f, &err) == ER_OK, "%s", err.msg);
        }
        check(memcmp(a->rgb, b->rgb, (size_t)L.W * L.H * 3) == 0, "canvas = float image (%s)",
              t ? "reduced" : "full size");
        for (y = 0; y < L.H; y++)
            for (x = L.w[0]; x < L.x0[1]; x++)
                check(a->rgb[3 * ((size_t)L.W * y + x)] == 0, "the gap is black");
        if (!t)
            check(a->rgb[3 * ((size_t)L.W * 5 + L.x0[1] + 7) + 1] == src->rgb[3 * (60 * 5 + 7) + 1],
                  "image 1 at its column");
        er_compose_lines(a, 3);
        {
            /* line 0 at y = H / 6 lights the gap's pixels (black before) */
            const unsigned char *g = a->rgb + 3 * ((size_t)L.W * (int)floor(L.H / 6.0) + L.w[0] + 1);
            const unsigned char *far = a->rgb + 3 * ((size_t)L.W * (L.H / 3) + L.w[0] + 1);
            check(g[0] + g[1] + g[2] > 0 && far[0] + far[1] + far[2] == 0,
                  "a line across the gap, none between lines");
        }
        er_canvas_delete(src);
        er_canvas_delete(a);
        er_canvas_delete(b);
        er_image_delete(f);
    }
    return check_report("test_compose");
}
