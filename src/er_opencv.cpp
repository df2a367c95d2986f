/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
// er_opencv.cpp - the OpenCV shim behind er_sift.h and er_decode.h, the only
// source file that sees OpenCV (and the only C++ of the project besides the
// Ceres glue).  Exceptions never cross the extern "C" boundary.  Built twice:
// whole for to_png, with -DER_OPENCV_SIFT_ONLY for sift_match.
#include "er_decode.h"
#include "er_sift.h"

#include <algorithm>
#include <string>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#ifndef ER_OPENCV_SIFT_ONLY
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#endif
#include <cerrno>
#include <fcntl.h>
#include <unistd.h>
#include <cstdio>

extern "C" void er_features_delete(er_features *f)
{
    if (f) {
        std::free(f->kp);
        std::free(f->desc);
        std::free(f);
    }
}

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
        cv::Ptr<cv::SIFT> sift = cv::SIFT::create(max_features);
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
            f->kp[i].x = p.pt.x;
            f->kp[i].y = p.pt.y;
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
        std::thread t([&] { r1 = er_sift_detect(out1, grey1, max_features, &e1); });
        r0 = er_sift_detect(out0, grey0, max_features, &e0);
        t.join();
    } catch (...) {
        // no thread available: sequentially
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

#ifndef ER_OPENCV_SIFT_ONLY
// Compiled out for the executables that need SIFT alone (-DER_OPENCV_SIFT_ONLY):
// imgcodecs brings some 100 shared libraries (GDAL, codecs) whose loading
// costs about 80 ms at every start of sift_match.
extern "C" int er_decode_image(er_image **out, const char *path, er_error *err)
{
    *out = nullptr;
    std::FILE *f = std::fopen(path, "rb");
    if (!f)
        return er_fail(err, ER_ERR_IO, "cannot open %s: %s", path, std::strerror(errno));
    std::fclose(f);
    try {
        // OpenCV would print its own warnings on stderr, and so would the
        // libraries it decodes with (libpng's, libjpeg's): they are caught in
        // a temporary file while it decodes, so that the program prints one
        // line; a warning that the data are truncated or corrupt (libjpeg
        // then fills the rest with grey) makes the decoding fail.  The
        // decoders refuse images above our limit before allocating them.
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        char limit[32], said[512] = "";
        std::snprintf(limit, sizeof limit, "%ld", (long)ER_IMAGE_MAX_PIXELS);
        setenv("OPENCV_IO_MAX_IMAGE_PIXELS", limit, 1);
        std::fflush(stderr);
        std::FILE *cap = std::tmpfile();
        int saved = dup(2);
        if (cap && saved >= 0)
            dup2(fileno(cap), 2);
        cv::Mat m;
        try {
            m = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
        } catch (...) {
            m = cv::Mat();
        }
        std::fflush(stderr);
        if (saved >= 0) {
            dup2(saved, 2);
            close(saved);
        }
        if (cap) {
            std::rewind(cap);
            size_t n = std::fread(said, 1, sizeof said - 1, cap);
            said[n] = 0;
            std::fclose(cap);
            for (char *q = said; *q; q++)
                if (*q == '\n' || *q == '\r')
                    *q = ' ';
        }
        {
            std::string low(said);
            std::transform(low.begin(), low.end(), low.begin(), ::tolower);
            if (low.find("premature") != std::string::npos ||
                low.find("corrupt") != std::string::npos ||
                low.find("truncat") != std::string::npos)
                return er_fail(err, ER_ERR, "%s: corrupt or truncated image (decoder: %.200s)",
                               path, said);
        }
        if (m.empty())
            return er_fail(err, ER_ERR, "%s: cannot read this image (missing, or not "
                           "a format OpenCV decodes)", path);
        if (er_image_check_size(m.cols, m.rows, err) != ER_OK)
            return ER_ERR;
        const int cin = m.channels();
        const int c = cin >= 3 ? 3 : 1;
        const double scale = m.depth() == CV_16U ? 1.0 / 257.0 : m.depth() == CV_8U ? 1.0 : -1;
        if (scale < 0)
            return er_fail(err, ER_ERR, "%s: unsupported sample type", path);
        er_image *im = er_image_new(m.cols, m.rows, c, err);
        if (!im)
            return ER_ERR;
        for (int y = 0; y < m.rows; y++)
            for (int x = 0; x < m.cols; x++) {
                float *d = im->data + (size_t)c * ((size_t)y * m.cols + x);
                for (int k = 0; k < c; k++) {
                    // OpenCV stores BGR(A): channel 2 - k gives RGB
                    int ks = c == 3 ? 2 - k : 0;
                    double v = m.depth() == CV_16U ? m.ptr<unsigned short>(y)[cin * x + ks]
                                                   : m.ptr<unsigned char>(y)[cin * x + ks];
                    d[k] = (float)(v * scale);
                }
            }
        *out = im;
        return ER_OK;
    } catch (const std::exception &e) {
        return er_fail(err, ER_ERR, "%s: OpenCV could not decode it: %s", path, e.what());
    }
}
#endif
