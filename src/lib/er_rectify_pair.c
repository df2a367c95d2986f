/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rectify_pair.c - see er_rectify_pair.h */
#include "er_rectify_pair.h"

#include <string.h>

#include "er_linalg.h"
#include "er_metrics.h"

void er_pair_params_default(er_pair_params *p)
{
    p->check_inliers = 1;
    p->margin = 0.02;
    p->exact = 1;
    p->frame.mode = ER_FRAME_VALID;
    p->frame.max_area_ratio = 4.0;
    p->frame.common_offset = 0;
}

/* Step 5: "image 0 ...; image 1 ..." or "". */
static void distortion_warning(er_pair *out, const er_rect_input *in)
{
    char w[2][256];
    int k;
    out->warning[0] = 0;
    for (k = 0; k < 2; k++) {
        er_metrics mt;
        w[k][0] = 0;
        if (er_metrics_compute(&mt, k ? out->H1 : out->H0, k ? in->w1 : in->w0,
                               k ? in->h1 : in->h0))
            er_metrics_distortion(w[k], sizeof w[k], &mt, k);
    }
    if (w[0][0] || w[1][0]) {
        strcpy(out->warning, w[0]);
        if (w[0][0] && w[1][0])
            strcat(out->warning, "; ");
        strcat(out->warning, w[1]);
    }
}

int er_rectify_pair(er_pair *out, er_rectifier method, const er_rect_input *in,
                    const er_pair_params *p, er_error *err)
{
    if ((p->check_inliers && er_rect_check_inliers(in->F, in->m, in->n, err) != ER_OK) ||
        er_rect_check_epipoles(in, p->margin, err) != ER_OK ||
        method(out->H0, out->H1, in, err) != ER_OK)
        return ER_ERR;
    out->condition = er_rect_condition(in->F, out->H0, out->H1);
    if (p->exact && !(out->condition < 1e-6))
        return er_fail(err, ER_ERR, "internal error: the homographies do not rectify F "
                       "(residual %.3g)", out->condition);
    if (er_rect_orient(out->H0, out->H1, in, err) != ER_OK ||
        er_rect_frame(out->H0, out->H1, &out->frame, in, &p->frame, err) != ER_OK)
        return ER_ERR;
    er_mat3_normalize(out->H0);
    er_mat3_normalize(out->H1);
    distortion_warning(out, in);
    return ER_OK;
}
