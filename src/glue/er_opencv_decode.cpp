/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
// er_opencv_decode.cpp - image decoding by OpenCV's imgcodecs behind
// er_decode.h (JPEG, TIFF, BMP...).  Exceptions never cross the extern "C"
// boundary.
#include "er_decode.h"
extern "C" {
#include "er_io.h" /* (no C++ guard in the io layer) */
}

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

extern "C" int er_decode_image(er_image **out, const char *path, er_error *err)
{
    *out = nullptr;
    std::FILE *f = er_open_regular(path, err); // a FIFO or a device: refused, not waited on
    if (!f)
        return err ? err->code : ER_ERR_IO;
    std::fclose(f);
    try {
        // OpenCV would print its own warnings on stderr, and so would the
        // libraries it decodes with (libpng's, libjpeg's): they are caught in
        // a temporary file while it decodes, so that the program prints one
        // line; a warning that the data are truncated or corrupt (libjpeg
        // then fills the rest with grey) makes the decoding fail.  The
        // decoders refuse images above $OPENCV_IO_MAX_IMAGE_PIXELS before
        // allocating them: imgcodecs reads it when it is loaded, so the
        // program sets it before (to_png starts again with it); the size is
        // checked here again after decoding.
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        char said[512] = "";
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
        if (m.empty()) {
            bool known = false;
            try {
                known = cv::haveImageReader(path);
            } catch (...) {
                known = false;
            }
            if (known) // a decoder took the signature, then gave up
                return er_fail(err, ER_ERR, "%s: cannot decode this image: its header is "
                               "damaged or declares more than %.0f Mpx", path,
                               ER_IMAGE_MAX_PIXELS / 1e6);
            return er_fail(err, ER_ERR, "%s: cannot read this image (not a format OpenCV "
                           "decodes)", path);
        }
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
