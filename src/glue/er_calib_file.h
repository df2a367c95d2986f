/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_calib_file.h - a stereo calibration as OpenCV writes it, read by
 * OpenCV's own cv::FileStorage (YAML or XML, not compressed): the files of
 * its stereo_calib sample, intrinsics.yml (M1 D1 M2 D2: camera matrices and
 * distortion coefficients) and extrinsics.yml (R T: the pose of camera 1 in
 * camera 0's frame, X1 = R X0 + T; the rest, R1 R2 P1 P2 Q, optional and
 * ignored).  An image size is read when the files give one (image_width and
 * image_height, or imageSize / image_size as [w, h]).  Implemented in
 * er_opencv_calib.cpp, the only place that sees cv::FileStorage. */
#ifndef ER_CALIB_FILE_H
#define ER_CALIB_FILE_H

#include "er_error.h"
#include "er_lens.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The bounds on a calibration file, checked before OpenCV parses it (its
 * parsers recurse without a bound): OpenCV's stereo_calib writes about 1 KB
 * nested 2 deep. */
#define ER_CALIB_MAX_BYTES (1L << 20)
#define ER_CALIB_MAX_NESTING 64

typedef struct {
    double M[2][9];                  /* camera matrices, row-major */
    double D[2][ER_LENS_MAX_COEFFS]; /* distortion coefficients (OpenCV's order) */
    int nd[2];                       /* their number (4, 5, 8, 12 or 14) */
    double R[9], T[3];
    int size[2];                     /* the calibration's image size; 0 0: not given */
} er_stereo_calib;

/* ER_ERR with a message naming the file and the key: a missing file or key,
 * a matrix of the wrong shape, a distortion vector of another length, NaN. */
int er_calib_read(er_stereo_calib *c, const char *intrinsics, const char *extrinsics,
                  er_error *err);

#ifdef __cplusplus
}
#endif

#endif
