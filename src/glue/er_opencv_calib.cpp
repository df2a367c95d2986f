/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
// er_opencv_calib.cpp - OpenCV's calibration files by cv::FileStorage behind
// er_calib_file.h.  Exceptions never cross the extern "C" boundary.
#include "er_calib_file.h"
extern "C" {
#include "er_io.h" /* (no C++ guard in the io layer) */
}

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>

// A matrix of the file: rows x cols (cols = 0: a vector of any length into
// *n), doubles into out; an error names the file and the key.
static int read_mat(double *out, int *n, const cv::FileStorage &fs, const char *key, int rows,
                    int cols, const char *path, er_error *err)
{
    cv::FileNode node = fs[key];
    if (node.empty())
        return er_fail(err, ER_ERR, "%s: no '%s'", path, key);
    cv::Mat m;
    node >> m;
    if (m.empty())
        return er_fail(err, ER_ERR, "%s: '%s' is not a matrix", path, key);
    m.convertTo(m, CV_64F);
    if (cols == 0) { // a distortion vector: 1 x n or n x 1
        int len = (int)m.total();
        if ((m.rows != 1 && m.cols != 1) ||
            (len != 4 && len != 5 && len != 8 && len != 12 && len != 14))
            return er_fail(err, ER_ERR, "%s: '%s' has %d coefficients (%dx%d): OpenCV's "
                           "distortion models have 4, 5, 8, 12 or 14", path, key, len, m.rows,
                           m.cols);
        *n = len;
    } else if (cols == 1 && (m.rows == 1 || m.cols == 1) && (int)m.total() == rows) {
        // a vector: 3x1 or 1x3 alike
    } else if (m.rows != rows || m.cols != cols) {
        return er_fail(err, ER_ERR, "%s: '%s' is %dx%d, %dx%d expected", path, key, m.rows,
                       m.cols, rows, cols);
    }
    const double *d = m.ptr<double>(0);
    for (size_t i = 0; i < m.total(); i++) {
        if (!std::isfinite(d[i]))
            return er_fail(err, ER_ERR, "%s: '%s' holds a non-finite value", path, key);
        out[i] = d[i];
    }
    return ER_OK;
}

static void read_size(int *size, const cv::FileStorage &fs)
{
    cv::FileNode w = fs["image_width"], h = fs["image_height"];
    if (!w.empty() && !h.empty() && w.isInt() && h.isInt()) {
        size[0] = (int)w;
        size[1] = (int)h;
        return;
    }
    const char *keys[2] = {"imageSize", "image_size"};
    for (const char *k : keys) {
        cv::FileNode s = fs[k];
        if (!s.empty() && s.isSeq() && s.size() == 2) {
            size[0] = (int)s[0];
            size[1] = (int)s[1];
            return;
        }
    }
}

static int open_fs(cv::FileStorage &fs, const char *path, er_error *err)
{
    std::FILE *f = er_open_regular(path, err); // a FIFO or a device: refused, not waited on
    if (!f)
        return err ? err->code : ER_ERR_IO;
    std::fclose(f);
    if (!fs.open(path, cv::FileStorage::READ))
        return er_fail(err, ER_ERR, "%s: not an OpenCV calibration file (YAML or XML)", path);
    return ER_OK;
}

extern "C" int er_calib_read(er_stereo_calib *c, const char *intrinsics,
                             const char *extrinsics, er_error *err)
{
    std::memset(c, 0, sizeof *c);
    try {
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        cv::FileStorage fi, fe;
        int dummy;
        if (open_fs(fi, intrinsics, err) != ER_OK ||
            read_mat(c->M[0], &dummy, fi, "M1", 3, 3, intrinsics, err) != ER_OK ||
            read_mat(c->D[0], &c->nd[0], fi, "D1", 1, 0, intrinsics, err) != ER_OK ||
            read_mat(c->M[1], &dummy, fi, "M2", 3, 3, intrinsics, err) != ER_OK ||
            read_mat(c->D[1], &c->nd[1], fi, "D2", 1, 0, intrinsics, err) != ER_OK)
            return ER_ERR;
        read_size(c->size, fi);
        if (open_fs(fe, extrinsics, err) != ER_OK ||
            read_mat(c->R, &dummy, fe, "R", 3, 3, extrinsics, err) != ER_OK ||
            read_mat(c->T, &dummy, fe, "T", 3, 1, extrinsics, err) != ER_OK)
            return ER_ERR;
        if (!c->size[0])
            read_size(c->size, fe);
    } catch (const std::exception &e) {
        return er_fail(err, ER_ERR, "%s, %s: OpenCV could not read them: %s", intrinsics,
                       extrinsics, e.what());
    } catch (...) {
        return er_fail(err, ER_ERR, "%s, %s: OpenCV could not read them", intrinsics,
                       extrinsics);
    }
    return ER_OK;
}
