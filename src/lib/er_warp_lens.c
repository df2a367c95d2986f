/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_warp_lens.c - see er_warp.h: the resampling through a homography of
 * the undistorted image, for an image recorded through a lens (er_lens.h). */
#include "er_warp.h"

#include <math.h>
#include <string.h>

long er_warp_lens_to_bytes(const er_warp_target *t, const er_image *prepared, const double *Hi,
                           const er_lens *L, er_interp interp)
{
    unsigned char *out = t->out, *mask = t->mask;
    const int c_out = t->c_out, W = t->W, H = t->H;
    const float fill = t->fill;
    const int c = prepared->c;
    long valid = 0;
    int x, y, k;
    float v[3];
    if (!((c == 1 || c == 3) && (c_out == c || (c == 1 && c_out == 3))))
        return -1;
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            /* output pixel -> undistorted pixel (H^-1) -> recorded pixel */
            double w = Hi[6] * x + Hi[7] * y + Hi[8], u, t, px, py;
            unsigned char *o = out + ((size_t)y * W + x) * c_out;
            int in = 0;
            if (w != 0) {
                u = (Hi[0] * x + Hi[1] * y + Hi[2]) / w;
                t = (Hi[3] * x + Hi[4] * y + Hi[5]) / w;
                in = er_lens_distort(&px, &py, L, u, t) &&
                     er_warp_sample(v, prepared, px, py, interp, fill);
            }
            if (!in)
                for (k = 0; k < c; k++)
                    v[k] = fill;
            for (k = 0; k < c_out; k++) {
                float s = v[c == 1 ? 0 : k] + 0.5f;
                o[k] = (unsigned char)(!(s > 0) ? 0 : s >= 255 ? 255 : (int)s);
            }
            if (mask)
                mask[(size_t)y * W + x] = in ? 255 : 0;
            valid += in;
        }
    return valid;
}
