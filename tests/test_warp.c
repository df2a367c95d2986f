/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_warp - resampling: an integer translation reproduces the image
 * exactly (every interpolation); the mask marks what maps inside; outside
 * gets the fill; a smooth image shifted by half a pixel matches the analytic
 * value within 0.5 grey levels (bicubic, spline); a fine pattern shrunk by 3
 * comes out grey with anti-aliasing and aliased without. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "er_warp.h"

#define W 64
#define H 48

static double smooth(double x, double y)
{
    return 128 + 60 * sin(0.2 * x) * cos(0.15 * y);
}

int main(void)
{
    er_error err;
    er_interp it[3] = {ER_INTERP_BILINEAR, ER_INTERP_BICUBIC, ER_INTERP_SPLINE};
    int k, x, y;
    for (k = 0; k < 3; k++) {
        er_image *im = er_image_new(W, H, 1, &err);
        unsigned char out[W * H], mask[W * H];
        double Hinv[9] = {1, 0, -3, 0, 1, 2, 0, 0, 1}; /* out(x, y) = in(x - 3, y + 2) */
        long valid;
        int bad = 0, worst = 0;
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++)
                im->data[x + W * y] = (float)((x * 7 + y * 13) % 256);
        er_image *ref = er_image_new(W, H, 1, &err);
        for (x = 0; x < W * H; x++)
            ref->data[x] = im->data[x];
        check(er_warp_prepare(im, it[k], &err) == ER_OK, "%s", err.msg);
        valid = er_warp_to_bytes(out, 1, mask, W, H, im, Hinv, it[k], 7, 1, 2, NULL);
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++) {
                int in = x - 3 >= 0 && y + 2 < H;
                /* exact, the spline too (its prefilter matches the mirror) */
                if (in && abs(out[x + W * y] - (int)ref->data[(x - 3) + W * (y + 2)]) >
                              0)
                    bad++;
                if (!in && out[x + W * y] != 7)
                    bad++;
                if ((mask[x + W * y] == 255) != in)
                    bad++;
            }
        check(bad == 0 && valid == (long)(W - 3) * (H - 2), "interp %d: %d wrong pixels, %ld "
              "valid", k, bad, valid);
        /* half-pixel shift of a smooth image */
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++)
                ref->data[x + W * y] = (float)smooth(x, y);
        er_warp_prepare(ref, it[k], &err);
        {
            double Hs[9] = {1, 0, 0.5, 0, 1, 0.25, 0, 0, 1};
            er_warp_to_bytes(out, 1, NULL, W, H, ref, Hs, it[k], 0, 1, 1, NULL);
            for (y = 4; y < H - 4; y++)
                for (x = 4; x < W - 4; x++) {
                    int d = abs(out[x + W * y] - (int)lround(smooth(x + 0.5, y + 0.25)));
                    worst = d > worst ? d : worst;
                }
            check(worst <= (k == 0 ? 2 : 1), "interp %d: half-pixel shift off by %d levels", k,
                  worst);
        }
        er_image_delete(im);
        er_image_delete(ref);
    }
    {   /* stripes of period 2 shrunk by 3 */
        er_image *im = er_image_new(3 * W, H, 1, &err);
        unsigned char out[W * H];
        double Hinv[9] = {3, 0, 1, 0, 1, 0, 0, 0, 1};
        int mn[2] = {255, 255}, mx[2] = {0, 0}, aa;
        for (y = 0; y < H; y++)
            for (x = 0; x < 3 * W; x++)
                im->data[x + 3 * W * y] = x % 2 ? 255.0f : 0.0f;
        for (aa = 0; aa < 2; aa++) {
            er_warp_to_bytes(out, 1, NULL, W, H, im, Hinv, ER_INTERP_BILINEAR, 0, aa, 1, NULL);
            for (x = 4; x < W - 4; x++) {
                mn[aa] = out[x + W * 20] < mn[aa] ? out[x + W * 20] : mn[aa];
                mx[aa] = out[x + W * 20] > mx[aa] ? out[x + W * 20] : mx[aa];
            }
        }
        check(mx[1] - mn[1] < 40, "anti-aliased stripes range %d..%d", mn[1], mx[1]);
        check(mx[0] - mn[0] > 200, "without anti-aliasing the stripes alias: %d..%d", mn[0],
              mx[0]);
        er_image_delete(im);
    }
    return check_report("test_warp");
}
