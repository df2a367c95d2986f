/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
// er_opencv_sift.cpp - SIFT by OpenCV behind er_sift.h (features2d only:
// sift_match does not load imgcodecs and its hundred libraries, about 80 ms
// at every start).  Exceptions never cross the extern "C" boundary.
#include "er_sift.h"
#include "er_flann.h"
#include "er_nn.h"
#include "er_reduce.h"
extern "C" {
#include "er_png.h" /* (the io layer's headers have no C++ guard) */
}

#include <algorithm>
#include <cstdlib>
#include <cstring>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <numeric>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>

// OpenCV's SIFT doubles the image first (octave -1).  Before 4.8 it does so
// by resize(INTER_LINEAR), whose output pixel u samples the input at
// u/2 - 1/4, and reports u/2: every keypoint 0.25 px right of and below the
// point it describes (measured: 0.245 px, tests/test_sift_match.py).  From
// 4.8 on, enable_precise_upscale doubles about pixel centres.
#if CV_VERSION_MAJOR > 4 || (CV_VERSION_MAJOR == 4 && CV_VERSION_MINOR >= 8)
#define ER_SIFT_CREATE(n) cv::SIFT::create((n), 3, 0.04, 10, 1.6, true)
#define ER_SIFT_UPSCALE_SHIFT 0.0f
#else
#define ER_SIFT_CREATE(n) cv::SIFT::create((n))
#define ER_SIFT_UPSCALE_SHIFT 0.25f
#endif

extern "C" int er_sift_detect(er_features **out, const er_image *grey,
                              int max_features, er_error *err)
{
    *out = nullptr;
    if (!grey || grey->c != 1)
        return er_fail(err, ER_ERR, "er_sift_detect: 'grey' must be a 1-channel image");
    if (max_features < 0)
        return er_fail(err, ER_ERR, "er_sift_detect: 'max_features' must be >= 0");
    try {
        cv::Mat im(grey->h, grey->w, CV_8UC1);
        for (int y = 0; y < grey->h; y++) {
            const float *s = grey->data + (size_t)y * grey->w;
            unsigned char *d = im.ptr<unsigned char>(y);
            for (int x = 0; x < grey->w; x++) {
                float v = s[x] + 0.5f;
                d[x] = (unsigned char)(!(v > 0.f) ? 0 : v >= 255.f ? 255 : (int)v);
            }
        }
        cv::Ptr<cv::SIFT> sift = ER_SIFT_CREATE(max_features);
        std::vector<cv::KeyPoint> kps;
        cv::Mat desc;
        sift->detectAndCompute(im, cv::noArray(), kps, desc);
        const int n = (int)kps.size();
        if (n > 0 && (desc.rows != n || desc.cols != ER_SIFT_DIM || desc.type() != CV_32F))
            return er_fail(err, ER_ERR, "unexpected SIFT descriptor layout");
        // Deterministic order, independent of OpenCV's parallel loops.
        std::vector<int> order(n);
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](int a, int b) {
            const cv::KeyPoint &p = kps[a], &q = kps[b];
            if (p.pt.y != q.pt.y) return p.pt.y < q.pt.y;
            if (p.pt.x != q.pt.x) return p.pt.x < q.pt.x;
            if (p.size != q.size) return p.size < q.size;
            if (p.angle != q.angle) return p.angle < q.angle;
            return std::memcmp(desc.ptr<float>(a), desc.ptr<float>(b),
                               ER_SIFT_DIM * sizeof(float)) < 0;
        });
        er_features *f = (er_features *)std::calloc(1, sizeof *f);
        if (!f)
            return er_fail(err, ER_ERR_ALLOC, "out of memory");
        f->n = n;
        f->kp = (er_keypoint *)std::malloc((size_t)(n ? n : 1) * sizeof *f->kp);
        f->desc = (unsigned char *)std::malloc((size_t)(n ? n : 1) * ER_SIFT_DIM);
        if (!f->kp || !f->desc) {
            er_features_delete(f);
            return er_fail(err, ER_ERR_ALLOC, "out of memory");
        }
        for (int i = 0; i < n; i++) {
            const cv::KeyPoint &p = kps[order[i]];
            f->kp[i].x = p.pt.x - ER_SIFT_UPSCALE_SHIFT; // about pixel centres
            f->kp[i].y = p.pt.y - ER_SIFT_UPSCALE_SHIFT;
            f->kp[i].scale = p.size;
            f->kp[i].angle = p.angle;
            const float *s = desc.ptr<float>(order[i]);
            for (int k = 0; k < ER_SIFT_DIM; k++) {
                float v = s[k] + 0.5f;
                f->desc[(size_t)i * ER_SIFT_DIM + k] =
                    (unsigned char)(!(v > 0.f) ? 0 : v >= 255.f ? 255 : (int)v);
            }
        }
        *out = f;
        return ER_OK;
    } catch (const std::exception &e) {
        return er_fail(err, ER_ERR, "OpenCV SIFT failed: %s", e.what());
    } catch (...) {
        return er_fail(err, ER_ERR, "OpenCV SIFT failed");
    }
}

extern "C" int er_sift_detect_pair(er_features **out0, er_features **out1,
                                   const er_image *grey0, const er_image *grey1,
                                   int max_features, er_error *err)
{
    er_error e0, e1;
    int r0 = ER_ERR, r1 = ER_ERR;
    *out0 = *out1 = nullptr;
    er_error_clear(&e0);
    er_error_clear(&e1);
    try {
        if ((long)grey0->w * grey0->h > ER_SIFT_PARALLEL_MAX_PIXELS ||
            (long)grey1->w * grey1->h > ER_SIFT_PARALLEL_MAX_PIXELS)
            throw 0; /* one after the other */
        std::thread t([&] { r1 = er_sift_detect(out1, grey1, max_features, &e1); });
        r0 = er_sift_detect(out0, grey0, max_features, &e0);
        t.join();
    } catch (...) {
        // large images, or no thread available: sequentially
        if (!*out0) r0 = er_sift_detect(out0, grey0, max_features, &e0);
        if (!*out1) r1 = er_sift_detect(out1, grey1, max_features, &e1);
    }
    if (r0 != ER_OK || r1 != ER_OK) {
        er_features_delete(*out0);
        er_features_delete(*out1);
        *out0 = *out1 = nullptr;
        return er_fail(err, ER_ERR, "SIFT of image %d: %s", r0 != ER_OK ? 0 : 1,
                       r0 != ER_OK ? e0.msg : e1.msg);
    }
    return ER_OK;
}

extern "C" int er_sift_check_file(const char *path, double max_pixels, er_error *err)
{
    int w0, h0, w, h;
    if (er_png_read_size(&w0, &h0, path, err) != ER_OK)
        return ER_ERR;
    er_reduce_size(w0, h0, max_pixels, &w, &h);
    if ((double)w * h > ER_SIFT_MAX_PIXELS)
        return er_fail(err, ER_ERR, "%s: %dx%d is %.1f Mpx; SIFT runs on at most %.0f Mpx "
                       "per image (its scale space takes 0.25 GB per Mpx): use --max-pixels",
                       path, w, h, (double)w * h / 1e6, ER_SIFT_MAX_PIXELS / 1e6);
    return ER_OK;
}

extern "C" void er_sift_keep_memory(void)
{
#ifdef __GLIBC__
    // Allocations of any size from the heap, and the heap never trimmed
    // (both thresholds at 1 GB: glibc's maximum for the mmap one on 64 bits
    // is larger, and beyond the images this program accepts).
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

// ---- approximate matching (er_flann.h) ----

namespace {

cv::Mat as_float(const er_features *f)
{
    cv::Mat m(f->n, ER_SIFT_DIM, CV_32F);
    for (int i = 0; i < f->n; i++) {
        float *d = m.ptr<float>(i);
        const unsigned char *s = f->desc + (size_t)i * ER_SIFT_DIM;
        for (int k = 0; k < ER_SIFT_DIM; k++)
            d[k] = s[k];
    }
    return m;
}

// The queries in two halves, one thread each (the index is only read).
void knn_two_threads(cv::flann::Index &index, const cv::Mat &q, cv::Mat &idx, cv::Mat &dist,
                     int k, int checks)
{
    const int half = q.rows / 2;
    idx.create(q.rows, k, CV_32S);
    dist.create(q.rows, k, CV_32F);
    if (half < 1000) {
        index.knnSearch(q, idx, dist, k, cv::flann::SearchParams(checks));
        return;
    }
    cv::Mat i0 = idx.rowRange(0, half), i1 = idx.rowRange(half, q.rows);
    cv::Mat d0 = dist.rowRange(0, half), d1 = dist.rowRange(half, q.rows);
    cv::Mat r0, r1, s0, s1;
    std::thread t([&] {
        index.knnSearch(q.rowRange(0, half), r0, s0, k, cv::flann::SearchParams(checks));
    });
    index.knnSearch(q.rowRange(half, q.rows), r1, s1, k, cv::flann::SearchParams(checks));
    t.join();
    r0.copyTo(i0);
    s0.copyTo(d0);
    r1.copyTo(i1);
    s1.copyTo(d1);
}

} // namespace

extern "C" int er_flann_match(er_match **out, int *n, const er_features *f0,
                              const er_features *f1, double ratio, int mutual, int trees,
                              int checks, er_error *err)
{
    *out = nullptr;
    *n = 0;
    if (!(ratio > 0.0 && ratio <= 1.0))
        return er_fail(err, ER_ERR, "er_flann_match: 'ratio' must be in (0, 1]");
    if (f0->n == 0 || f1->n < 2)
        return ER_OK;
    try {
        cv::Mat d0 = as_float(f0), d1 = as_float(f1), idx, dist;
        cv::flann::Index index(d1, cv::flann::KDTreeIndexParams(trees));
        knn_two_threads(index, d0, idx, dist, 2, checks);
        std::vector<int> best(f0->n), back;
        std::vector<double> rat(f0->n);
        for (int i = 0; i < f0->n; i++) {
            float a = dist.at<float>(i, 0), b = dist.at<float>(i, 1); // squared L2
            best[i] = idx.at<int>(i, 0);
            rat[i] = b > 0 ? a / b : 1.0;
        }
        if (mutual) {
            cv::Mat ridx, rdist;
            cv::flann::Index rindex(d0, cv::flann::KDTreeIndexParams(trees));
            knn_two_threads(rindex, d1, ridx, rdist, 1, checks);
            back.resize(f1->n);
            for (int j = 0; j < f1->n; j++)
                back[j] = ridx.at<int>(j, 0);
        }
        const er_features *const f[2] = {f0, f1};
        const er_nn_candidates cand = {best.data(), rat.data(), mutual ? back.data() : nullptr};
        return er_nn_select(out, n, f, &cand, ratio, err);
    } catch (const std::exception &e) {
        return er_fail(err, ER_ERR, "FLANN failed: %s", e.what());
    }
}
