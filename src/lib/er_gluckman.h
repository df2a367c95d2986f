/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_gluckman.h - Gluckman & Nayar, "Rectifying transformations that minimize
 * resampling effects", CVPR 2001, doi:10.1109/CVPR.2001.990462 (seed 000
 * §7.2, eq. 53-62).
 * Returns (H0, H1) with F ~ H1^T [i]_x H0 exactly (er_rectify.h), before
 * orientation and framing.  Conventions: x1^T F x0 = 0, e0 = null(F) in
 * image 0, e1 = null(F^T) in image 1; seed 000 writes H, e for image 0 (its
 * "I", left) and H', e' for image 1.  Needs the epipoles outside the images
 * (er_rect_check_epipoles). */
#ifndef ER_GLUCKMAN_H
#define ER_GLUCKMAN_H

#include "er_rectify.h"

#ifdef __cplusplus
extern "C" {
#endif

int er_rectify_gluckman(double *H0, double *H1, const er_rect_input *in, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
