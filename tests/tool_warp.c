/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* tool_warp - test helper: warp a PNG by a homography (bilinear, inverse
 * mapping), to make synthetic pairs with a known ground truth.
 * usage: tool_warp in.png out.png W H h11 h12 h13 h21 h22 h23 h31 h32 h33
 * (H maps input pixel coordinates to output pixel coordinates). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "er_linalg.h"
#include "er_png.h"

int main(int argc, char **argv)
{
    er_image *in = NULL, *out;
    er_error err;
    double H[9], Hi[9];
    int i, w, h, x, y, k;
    if (argc != 14) {
        fprintf(stderr, "usage: tool_warp in.png out.png W H h11 ... h33\n");
        return 2;
    }
    if (er_png_read(&in, argv[1], &err) != ER_OK) {
        fprintf(stderr, "tool_warp: %s\n", err.msg);
        return 1;
    }
    w = atoi(argv[3]);
    h = atoi(argv[4]);
    for (i = 0; i < 9; i++)
        H[i] = atof(argv[5 + i]);
    if (!er_mat3_inverse(Hi, H))
        return 1;
    out = er_image_new(w, h, in->c, &err);
    if (!out)
        return 1;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double z = Hi[6] * x + Hi[7] * y + Hi[8];
            double u = (Hi[0] * x + Hi[1] * y + Hi[2]) / z;
            double v = (Hi[3] * x + Hi[4] * y + Hi[5]) / z;
            int u0 = (int)floor(u), v0 = (int)floor(v);
            double a = u - u0, b = v - v0;
            if (u0 < 0 || v0 < 0 || u0 + 1 >= in->w || v0 + 1 >= in->h)
                continue;
            for (k = 0; k < in->c; k++) {
                const float *p = in->data + k + in->c * (u0 + (size_t)in->w * v0);
                size_t dx = (size_t)in->c, dy = (size_t)in->c * in->w;
                out->data[k + out->c * (x + (size_t)w * y)] =
                    (float)((1 - a) * (1 - b) * p[0] + a * (1 - b) * p[dx] +
                            (1 - a) * b * p[dy] + a * b * p[dx + dy]);
            }
        }
    if (er_png_write(argv[2], out, -1, &err) != ER_OK) {
        fprintf(stderr, "tool_warp: %s\n", err.msg);
        return 1;
    }
    er_image_delete(in);
    er_image_delete(out);
    return 0;
}
