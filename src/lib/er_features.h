/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_features.h - keypoints and their SIFT descriptors, as the matcher
 * (er_nn.h) takes them; computed by OpenCV behind glue/er_sift.h.
 * Keypoint coordinates follow the pixel-centre convention (er_match.h).
 * Owned by the caller: er_features_delete (accepts NULL). */
#ifndef ER_FEATURES_H
#define ER_FEATURES_H

#ifdef __cplusplus
extern "C" {
#endif

#define ER_SIFT_DIM 128


typedef struct {
    float x, y;     /* position, pixels */
    float scale;    /* OpenCV's keypoint size (diameter), pixels */
    float angle;    /* orientation, degrees */
} er_keypoint;

typedef struct {
    int n;
    er_keypoint *kp;    /* n keypoints */
    unsigned char *desc; /* n x 128 descriptors, row-major; OpenCV's SIFT
                            descriptors are integers in [0, 255] */
} er_features;

void er_features_delete(er_features *f);

#ifdef __cplusplus
}
#endif

#endif
