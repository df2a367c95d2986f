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

/* Largest image SIFT is run on, in pixels: OpenCV's SIFT takes about 0.25
 * GB per megapixel (its scale space in float, from the doubled image; the
 * two images detected one after the other), so that sift_match stays under
 * 2 GB for any input at this size (measured: 1.82 GB at 7 Mpx, 2.93 GB at
 * 12).  Larger images are matched on reduced copies (sift_match
 * --max-pixels, er_reduce.h). */
#define ER_SIFT_MAX_PIXELS 7000000L

/* Detect SIFT keypoints of a grey image (1 channel, values in [0, 255]) and
 * compute their descriptors.  max_features: 0 for all, else the strongest
 * max_features.  *out is owned by the caller (er_features_delete). */
int er_sift_detect(er_features **out, const er_image *grey, int max_features,
                   er_error *err);

/* Above this many pixels in either image, er_sift_detect_pair detects one
 * image after the other: OpenCV's SIFT already runs its own loops on both
 * cores, and two scale spaces at once double the peak memory (12 Mpx pair:
 * 5.0 GB concurrently against 2.9 GB one after the other, and no faster;
 * scripts/bench_sift.py).  Below, two threads win a little wall time. */
#define ER_SIFT_PARALLEL_MAX_PIXELS 500000L

/* The same for two images, concurrently (one thread per image) when both
 * are at most ER_SIFT_PARALLEL_MAX_PIXELS, else one after the other.  On
 * failure both outputs are NULL and err names the image (0 or 1) that
 * failed. */
int er_sift_detect_pair(er_features **out0, er_features **out1,
                        const er_image *grey0, const er_image *grey1,
                        int max_features, er_error *err);

/* Ask the C library to keep freed memory for the next allocation instead of
 * returning it to the system (glibc's mallopt; nothing elsewhere).  OpenCV's
 * SIFT allocates and frees its scale space at every image and octave, and
 * each fresh mapping is paid again in page faults: on a 12 Mpx pair this
 * halves them (1.6 M to 0.84 M) and the system time with them.  A process
 * setting, for the main of a program that detects (sift_match). */
void er_sift_keep_memory(void);

/* ER_OK when SIFT may run on the PNG file path reduced to max_pixels (0:
 * its own size): its copy at most ER_SIFT_MAX_PIXELS; else ER_ERR "path: WxH
 * is N Mpx; ... use --max-pixels".  Read before decoding (its header only):
 * the memory limit of sift_match and rectify_pair. */
int er_sift_check_file(const char *path, double max_pixels, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
