/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
// er_opencv_calib.cpp - OpenCV's calibration files by cv::FileStorage behind
// er_calib_file.h.  Exceptions never cross the extern "C" boundary.
#include "er_calib_file.h"
extern "C" {
#include "er_io.h" /* (no C++ guard in the io layer) */
}

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <string>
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

/* The deepest nesting of a calibration file's text: flow collections ([ {)
 * outside quoted strings, XML elements, YAML sequences opened on one line
 * ("- - - x") - what OpenCV's recursive parsers would descend into. */
static long nesting(const char *s)
{
    long depth = 0, best = 0, dashes = 0;
    char quote = 0;
    int line_start = 1;
    for (const char *p = s; *p; p++) {
        char c = *p;
        if (c == '\n') { /* (a quote ends with its line: a comment's apostrophe) */
            line_start = 1;
            dashes = 0;
            quote = 0;
            continue;
        }
        if (quote) {
            if (c == '\\' && p[1] && p[1] != '\n')
                p++;
            else if (c == quote)
                quote = 0;
            continue;
        }
        if (c == '#') { /* a YAML comment, to the end of its line */
            while (p[1] && p[1] != '\n')
                p++;
            continue;
        }
        if (line_start && c == '-' && (p[1] == ' ' || p[1] == '\t')) {
            best = std::max(best, ++dashes);
            p++;
            continue;
        }
        if (c != ' ' && c != '\t')
            line_start = 0;
        if (c == '"' || c == '\'')
            quote = c;
        else if (c == '[' || c == '{')
            best = std::max(best, ++depth);
        else if (c == ']' || c == '}')
            depth = depth > 0 ? depth - 1 : 0;
        else if (c == '<' && p[1] == '/')
            depth = depth > 0 ? depth - 1 : 0;
        else if (c == '<' && p[1] != '?' && p[1] != '!')
            best = std::max(best, ++depth);
        else if (c == '/' && p[1] == '>')
            depth = depth > 0 ? depth - 1 : 0;
    }
    return best;
}

/* A calibration file read whole (a regular text file of at most
 * ER_CALIB_MAX_BYTES, not compressed, nested at most ER_CALIB_MAX_NESTING
 * deep), then given to cv::FileStorage from memory: OpenCV's parsers recurse
 * without a bound (a 100 KB file of nested '[' overflows the stack) and
 * inflate .gz without one. */
static int open_fs(cv::FileStorage &fs, const char *path, er_error *err)
{
    size_t n = std::strlen(path), len = 0;
    if (n > 3 && std::strcmp(path + n - 3, ".gz") == 0)
        return er_fail(err, ER_ERR, "%s: compressed calibration files are not read "
                       "(decompress it first)", path);
    char *text = er_read_file(path, &len, err);
    if (!text)
        return err ? err->code : ER_ERR_IO;
    int r = ER_OK;
    if (len > ER_CALIB_MAX_BYTES)
        r = er_fail(err, ER_ERR, "%s: %lu bytes, more than a calibration file (at most %ld)",
                    path, (unsigned long)len, (long)ER_CALIB_MAX_BYTES);
    else if (nesting(text) > ER_CALIB_MAX_NESTING)
        r = er_fail(err, ER_ERR, "%s: nested more than %d levels deep: not a calibration file",
                    path, ER_CALIB_MAX_NESTING);
    else if (!fs.open(std::string(text, len), cv::FileStorage::READ | cv::FileStorage::MEMORY))
        r = er_fail(err, ER_ERR, "%s: not an OpenCV calibration file (YAML or XML)", path);
    std::free(text);
    return r;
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
