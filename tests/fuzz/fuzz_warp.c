/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* fuzz_warp - the warp on any homography and output size: the bytes give
 * H^-1 (9 doubles, as they are: NaN, infinities and huge values included),
 * the output size (1 to 64 x 1 to 64), the interpolation and the channel
 * count; a 40 x 30 test image is resampled with the prefiltered levels (the
 * demo's default, where a hang once was), without anti-aliasing and by
 * supersampling.  Never a crash, a hang or undefined behaviour, and the
 * valid count never above the output's pixels. */
#include "fuzz_common.h"

#include <string.h>

#include "er_image.h"
#include "er_warp.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    double Hi[9];
    unsigned char out[64 * 64 * 3], mask[64 * 64];
    er_image *im;
    er_error err;
    er_warp_levels L;
    int W, H, c, k, ns;
    er_interp interp;
    long v;
    double smin, smax;
    if (size < 9 * sizeof(double) + 4)
        return 0;
    memcpy(Hi, data, sizeof Hi);
    W = 1 + data[72] % 64;
    H = 1 + data[73] % 64;
    interp = data[74] % 3 == 0 ? ER_INTERP_BILINEAR : data[74] % 3 == 1 ? ER_INTERP_BICUBIC
                                                                        : ER_INTERP_SPLINE;
    c = data[75] % 2 ? 3 : 1;
    im = er_image_new(40, 30, c, &err);
    if (!im)
        return 0;
    for (k = 0; k < 40 * 30 * c; k++)
        im->data[k] = (float)((k * 37) % 256);
    memset(&L, 0, sizeof L);
    er_warp_scale_range(Hi, W, H, &smin, &smax);
    if (er_warp_levels_build(&L, im, interp, (const double[2]){smin, smax}, 1, &err) == ER_OK) {
        v = er_warp_levels_to_bytes(&(er_warp_target){out, 3, mask, W, H, 0, 1},
                                    &L, Hi, interp, &ns);
        if (v > (long)W * H)
            abort();
    }
    er_warp_levels_free(&L);
    if (er_warp_prepare(im, interp, 1, &err) == ER_OK) {
        for (k = 0; k < 2; k++) { /* none, then the supersampling */
            v = er_warp_to_bytes(&(er_warp_target){out, c, mask, W, H, 0, 1},
                                 im, Hi, interp, k, &ns);
            if (v > (long)W * H)
                abort();
        }
    }
    er_image_delete(im);
    return 0;
}
