/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_sift.h - SIFT keypoints and descriptors (Lowe 2004), computed by OpenCV.
 *
 * OpenCV 4 has no C API: this header is the C face of one C++ translation
 * unit (er_opencv.cpp), the only place of the project that sees OpenCV.
 * Keypoint coordinates follow the project's convention (pixel centre at
 * (x = column, y = row)), which is OpenCV's.  Keypoints are returned in a
 * deterministic order (by y, x, scale, angle), so that the same image always
 * gives the same list whatever OpenCV's threading.
 */
#ifndef ER_SIFT_H
#define ER_SIFT_H

#include "er_error.h"
#include "er_features.h"
#include "er_image.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Largest image SIFT is run on, in pixels: OpenCV's SIFT needs about 0.4 GB
 * per megapixel (its scale space in float), so 12 Mpx per image is about
 * 5 GB for a pair.  Larger images are matched on reduced copies
 * (sift_match --max-pixels, er_reduce.h). */
#define ER_SIFT_MAX_PIXELS 12000000L

/* Detect SIFT keypoints of a grey image (1 channel, values in [0, 255]) and
 * compute their descriptors.  max_features: 0 for all, else the strongest
 * max_features.  *out is owned by the caller (er_features_delete). */
int er_sift_detect(er_features **out, const er_image *grey, int max_features,
                   er_error *err);

/* The same for two images at once, computed concurrently (one thread per
 * image; both cores of a small machine are used).  On failure both outputs
 * are NULL and err names the image (0 or 1) that failed. */
int er_sift_detect_pair(er_features **out0, er_features **out1,
                        const er_image *grey0, const er_image *grey1,
                        int max_features, er_error *err);


#ifdef __cplusplus
}
#endif

#endif
