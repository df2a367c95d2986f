/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rectify_pair.c - see er_rectify_pair.h */
#include "er_rectify_pair.h"

#include <stdlib.h>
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

int er_rectify_recorded(er_rectified *out, er_rectifier method, const char *name,
                        const er_rect_input *in, const er_pair_params *p, er_error *err)
{
    er_rect_input u = *in;
    er_match *m = NULL;
    int bad, r = ER_ERR;
    memset(out, 0, sizeof *out);
    er_mat3_normalize(u.F); /* any scale: 1e300 F is F */
    out->culprit = 'F';
    if (er_rect_check_F(u.F, err) != ER_OK)
        return ER_ERR;
    if (!er_rect_input_set_F(&u, u.F))
        return er_fail(err, ER_ERR, "not a fundamental matrix");
    memcpy(out->e0, u.e0, sizeof out->e0);
    memcpy(out->e1, u.e1, sizeof out->e1);
    out->culprit = 'm';
    bad = er_matches_check(in->m, in->n, in->w0, in->h0, in->w1, in->h1);
    if (bad >= 0)
        return er_fail(err, ER_ERR, "match %d is outside the images", bad + 1);
    if (!(m = malloc((size_t)(in->n > 0 ? in->n : 1) * sizeof *m)))
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    if (in->n > 0)
        memcpy(m, in->m, (size_t)in->n * sizeof *m);
    if (in->lens) /* F relates the undistorted points: so do the inliers */
        er_lens_undistort_matches(m, in->n, in->lens);
    u.m = m;
    u.report = out->report;
    if (p->check_inliers && er_rect_check_inliers(u.F, m, u.n, err) != ER_OK)
        goto done;
    out->culprit = 0;
    if (er_rectify_pair(&out->pair, method, &u, p, err) != ER_OK)
        goto done;
    out->have_errors = u.n > 0;
    if (u.n > 0 && er_rect_errors_compute(&out->errors, out->pair.H0, out->pair.H1, m, u.n,
                                          err) != ER_OK)
        goto done;
    {
        const int sizes[4] = {u.w0, u.h0, u.w1, u.h1};
        er_rectification_init(&out->rect, name, er_frame_name(p->frame.mode), u.F, sizes,
                              u.lens);
        er_rectification_set_H(&out->rect, out->pair.H0, out->pair.H1, out->pair.frame.W,
                               out->pair.frame.H);
    }
    r = ER_OK;
done:
    free(m);
    return r;
}
