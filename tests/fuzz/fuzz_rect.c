/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* fuzz_rect - F and inliers from any bytes through the library's one call
 * (er_rectify_pair) with each C rectifier (Hartley, Loop-Zhang,
 * Gluckman-Nayar; the quasi-Euclidean one needs Ceres) and each framing, and
 * through the fundamental-matrix pipeline (er_fund_estimate: ORSA, refit,
 * degeneracy tests) on the same matches: a result or one error, never a
 * crash or undefined behaviour.  Matches lie in a 64 x 48 pair (bytes / 4). */
#include "fuzz_common.h"

#include <string.h>

#include "er_fund_estimate.h"
#include "er_gluckman.h"
#include "er_hartley.h"
#include "er_loop_zhang.h"
#include "er_rectify_pair.h"

#define NMAX 64

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const er_rectifier methods[3] = {er_rectify_hartley, er_rectify_loop_zhang,
                                            er_rectify_gluckman};
    er_match m[NMAX];
    unsigned char inl[NMAX];
    double F[9];
    er_rect_input in;
    er_pair_params p;
    er_pair pr;
    er_error err;
    er_fund_params fp;
    er_fund_result fr;
    int n, i, k;
    if (size < sizeof F + 1)
        return 0;
    memcpy(F, data, sizeof F);
    data += sizeof F;
    size -= sizeof F;
    n = (int)(size / 4) < NMAX ? (int)(size / 4) : NMAX;
    for (i = 0; i < n; i++) {
        m[i].x0 = data[4 * i] / 4.0;
        m[i].y0 = (data[4 * i + 1] % 192) / 4.0;
        m[i].x1 = data[4 * i + 2] / 4.0;
        m[i].y1 = (data[4 * i + 3] % 192) / 4.0;
    }
    memset(&in, 0, sizeof in);
    in.m = m;
    in.n = n;
    in.w0 = in.w1 = 64;
    in.h0 = in.h1 = 48;
    if (er_rect_input_set_F(&in, F))
        for (k = 0; k < 9; k++) {
            er_pair_params_default(&p);
            p.frame.mode = k % 3 == 0 ? ER_FRAME_VALID : k % 3 == 1 ? ER_FRAME_FULL
                                                                    : ER_FRAME_INPUT;
            er_rectify_pair(&pr, methods[k / 3], &in, &p, &err);
        }
    er_fund_params_default(&fp);
    fp.seed = 1;
    fp.iterations = 2000;
    fp.distortion = n % 2 ? ER_DISTORTION_AUTO : ER_DISTORTION_NONE; /* the lens search too */
    er_fund_estimate(&fr, inl, &(er_fund_data){m, n, 64, 48, 64, 48}, &fp, &err);
    return 0;
}
