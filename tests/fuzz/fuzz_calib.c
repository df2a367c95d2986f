/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* fuzz_calib - the calibrated path from any bytes: two 3x4 cameras (any
 * doubles, NaN and infinities included) through the compact rectification
 * of seed 001 (er_calib_rectify, the paper's code and its typo), the
 * optical centres and F of the cameras, the whole rectification of
 * rectify_calibrated (er_rectify_pair with er_rectify_calibrated: checks,
 * orientation, framing of a 64 x 48 pair); then OpenCV's distortion model
 * (er_lens_opencv: K and 4 to 14 coefficients from the bytes) through
 * distort and the iterative undistort at points of a 64 x 48 image: a
 * result or one error, never a crash, a hang or undefined behaviour. */
#include "fuzz_common.h"

#include <string.h>

#include "er_calibrated.h"
#include "er_lens.h"
#include "er_rectify_pair.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const int ncoef[5] = {4, 5, 8, 12, 14};
    double P[2][12], F[9], c[3], K[9] = {0}, k[14] = {0};
    er_calib_rectification r;
    er_calib_options opt;
    er_lens L;
    er_error err;
    int i, n;
    if (size < sizeof P + 1)
        return 0;
    memcpy(P, data, sizeof P);
    data += sizeof P;
    size -= sizeof P;
    opt.paper_typo = data[0] & 1;
    opt.du0 = (data[0] & 2) ? 160 : 0;
    er_calib_rectify(&r, P[0], P[1], &opt, &err);
    for (i = 0; i < 2; i++)
        er_calib_centre(c, P[i]);
    er_calib_fundamental(F, P[0], P[1]);
    {
        er_rect_input in;
        er_calib_cameras cams;
        er_pair_params pp;
        er_pair pr;
        memset(&in, 0, sizeof in);
        in.w0 = in.w1 = 64;
        in.h0 = in.h1 = 48;
        cams.P0 = P[0];
        cams.P1 = P[1];
        cams.opt = opt;
        in.data = &cams;
        er_pair_params_default(&pp);
        pp.check_inliers = 0;
        pp.frame.common_offset = 1;
        pp.frame.mode = (er_frame)((data[0] >> 2) % 3);
        if (er_rect_input_set_F(&in, F))
            er_rectify_pair(&pr, er_rectify_calibrated, &in, &pp, &err);
    }
    /* the lens: fx fy cx cy, then the coefficients, as floats of the bytes */
    n = ncoef[data[0] % 5];
    data++;
    size--;
    if (size < (4 + (size_t)n) * sizeof(float))
        return 0;
    {
        float v[18];
        memcpy(v, data, (4 + (size_t)n) * sizeof(float));
        K[0] = v[0];
        K[4] = v[1];
        K[2] = v[2];
        K[5] = v[3];
        K[8] = 1;
        for (i = 0; i < n; i++)
            k[i] = v[4 + i];
    }
    if (er_lens_opencv(&L, K, k, n, &err) == ER_OK) {
        int x, y;
        for (y = 0; y < 48; y += 7)
            for (x = 0; x < 64; x += 9) {
                double u, w, a, b;
                er_lens_undistort(&u, &w, &L, x, y);
                er_lens_distort(&a, &b, &L, u, w);
            }
    }
    return 0;
}
