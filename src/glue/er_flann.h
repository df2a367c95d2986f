/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_flann.h - approximate nearest neighbours of SIFT descriptors by
 * OpenCV's FLANN (randomized kd-trees: Muja & Lowe, "Fast approximate
 * nearest neighbors with automatic algorithm configuration", VISAPP 2009),
 * then the same ratio test, mutual test and removal of repeats as the
 * exhaustive matcher (er_nn_select, lib/er_nn.h).  Implemented in
 * er_opencv_sift.cpp. */
#ifndef ER_FLANN_H
#define ER_FLANN_H

#include "er_error.h"
#include "er_features.h"
#include "er_match.h"

#ifdef __cplusplus
extern "C" {
#endif

/* trees kd-trees, 'checks' leaves visited per query (more: closer to the
 * exhaustive search, slower). */
int er_flann_match(er_match **out, int *n, const er_features *f0, const er_features *f1,
                   double ratio, int mutual, int trees, int checks, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
