/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
// er_opencv_sgbm.cpp - OpenCV's StereoSGBM behind er_sgbm.h.  Exceptions
// never cross the extern "C" boundary.
#include "er_sgbm.h"

#include <cmath>
#include <exception>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

extern "C" void er_sgbm_params_default(er_sgbm_params *p)
{
    p->block = 5;
    p->lr_max_diff = 1;
    p->uniqueness = 10;
    p->speckle_window = 100;
    p->speckle_range = 2;
}

// An 8-bit copy of a grey image (rounded, clamped).
static cv::Mat to8(const er_image *g)
{
    cv::Mat m(g->h, g->w, CV_8UC1);
    for (int y = 0; y < g->h; y++) {
        unsigned char *row = m.ptr<unsigned char>(y);
        const float *s = g->data + (size_t)y * g->w;
        for (int x = 0; x < g->w; x++) {
            float v = s[x] + 0.5f;
            row[x] = (unsigned char)(!(v > 0) ? 0 : v >= 255 ? 255 : (int)v);
        }
    }
    return m;
}

extern "C" int er_sgbm(float *disp, const er_image *g0, const er_image *g1, int dmin, int dmax,
                       const er_sgbm_params *p, er_error *err)
{
    if (!g0 || !g1 || g0->c != 1 || g1->c != 1)
        return er_fail(err, ER_ERR, "er_sgbm: the images must be grey (1 channel)");
    if (g0->w != g1->w || g0->h != g1->h)
        return er_fail(err, ER_ERR, "er_sgbm: the rectified images differ in size (%dx%d, "
                       "%dx%d)", g0->w, g0->h, g1->w, g1->h);
    if (!(dmin < dmax))
        return er_fail(err, ER_ERR, "er_sgbm: empty disparity range [%d, %d]", dmin, dmax);
    if (p->block < 1 || p->block % 2 == 0 || p->block > 31)
        return er_fail(err, ER_ERR, "er_sgbm: 'block' must be odd, in 1..31");
    try {
        // OpenCV's disparity is x0 - x1 = -d: its range is [-dmax, -dmin],
        // numDisparities a multiple of 16
        const int mind = -dmax, num = ((dmax - dmin + 1) + 15) / 16 * 16;
        const int b = p->block;
        cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
            mind, num, b, 8 * b * b, 32 * b * b, p->lr_max_diff, 0, p->uniqueness,
            p->speckle_window, p->speckle_range, cv::StereoSGBM::MODE_SGBM);
        cv::Mat out;
        sgbm->compute(to8(g0), to8(g1), out); // CV_16S, 4 fractional bits
        const short invalid = (short)((mind - 1) * 16);
        for (int y = 0; y < g0->h; y++) {
            const short *r = out.ptr<short>(y);
            float *d = disp + (size_t)y * g0->w;
            for (int x = 0; x < g0->w; x++) {
                float v = -r[x] / 16.0f;
                d[x] = r[x] <= invalid || v < dmin || v > dmax ? NAN : v;
            }
        }
    } catch (const std::exception &e) {
        return er_fail(err, ER_ERR, "OpenCV's StereoSGBM failed: %s", e.what());
    } catch (...) {
        return er_fail(err, ER_ERR, "OpenCV's StereoSGBM failed");
    }
    return ER_OK;
}

extern "C" int er_sgbm_dense(float *disp, const er_image *g0, const er_image *g1, int dmin,
                             int dmax, const void *ctx, er_error *err)
{
    return er_sgbm(disp, g0, g1, dmin, dmax, static_cast<const er_sgbm_params *>(ctx), err);
}
