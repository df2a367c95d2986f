/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_pipeline.c - see er_pipeline.h */
#include "er_pipeline.h"

#include <stdlib.h>
#include <string.h>

#include "er_loop_zhang.h"

void er_pipeline_params_default(er_pipeline_params *p)
{
    er_match_params_default(&p->match);
    er_fund_params_default(&p->fund);
    er_pair_params_default(&p->pair);
    p->method = er_rectify_loop_zhang;
    p->method_name = "loop_zhang";
}

void er_pipeline_result_free(er_pipeline_result *r)
{
    if (!r)
        return;
    er_match_result_free(&r->match);
    free(r->inlier);
    free(r->inliers);
    r->inlier = NULL;
    r->inliers = NULL;
    r->ninliers = 0;
}

/* Stage 2: F and its inliers, as orsa_fundamental (its inliers: the kept
 * matches in their order). */
static int fit(er_pipeline_result *out, const er_fund_params *fp, er_error *err)
{
    const er_match *m = out->match.m;
    int n = out->match.n, i, k = 0;
    const er_fund_data data = {m, n, out->size[0][0], out->size[0][1], out->size[1][0],
                               out->size[1][1]};
    if (!(out->inlier = calloc((size_t)(n ? n : 1), 1)))
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    if (er_fund_estimate(&out->fund, out->inlier, &data, fp, err) != ER_OK)
        return ER_ERR;
    if (!(out->inliers = malloc((size_t)(n ? n : 1) * sizeof *out->inliers)))
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    for (i = 0; i < n; i++)
        if (out->inlier[i])
            out->inliers[k++] = m[i];
    out->ninliers = k;
    /* a lens passed on only when there is one (a pinhole's undistortion
     * would still round) */
    out->lens = er_lens_is_pinhole(&out->fund.lens[0]) && er_lens_is_pinhole(&out->fund.lens[1])
                ? NULL : out->fund.lens;
    return ER_OK;
}

int er_pipeline_rectify(er_rectified *out, const er_pipeline_result *r, er_rectifier method,
                        const char *name, const er_pair_params *pp, er_error *err)
{
    er_rect_input in;
    memset(&in, 0, sizeof in);
    memcpy(in.F, r->fund.F, sizeof in.F);
    in.m = r->inliers;
    in.n = r->ninliers;
    in.w0 = r->size[0][0];
    in.h0 = r->size[0][1];
    in.w1 = r->size[1][0];
    in.h1 = r->size[1][1];
    in.lens = r->lens;
    return er_rectify_recorded(out, method, name, &in, pp, err);
}

static void set_sizes(er_pipeline_result *out, const er_image *im0, const er_image *im1)
{
    memset(out, 0, sizeof *out);
    out->size[0][0] = im0->w;
    out->size[0][1] = im0->h;
    out->size[1][0] = im1->w;
    out->size[1][1] = im1->h;
}

int er_pipeline_fit(er_pipeline_result *out, const er_image *im0, const er_image *im1,
                    const er_pipeline_params *p, er_error *err)
{
    set_sizes(out, im0, im1);
    if (er_match_images(&out->match, im0, im1, &p->match, err) != ER_OK)
        return ER_ERR;
    return fit(out, &p->fund, err);
}

int er_pipeline_fit_release(er_pipeline_result *out, er_image **im0, er_image **im1,
                            const er_pipeline_params *p, er_error *err)
{
    set_sizes(out, *im0, *im1);
    if (er_match_images_release(&out->match, im0, im1, &p->match, err) != ER_OK)
        return ER_ERR;
    return fit(out, &p->fund, err);
}

int er_rectify_images(er_pipeline_result *out, const er_image *im0, const er_image *im1,
                      const er_pipeline_params *p, er_error *err)
{
    if (!p->method) {
        set_sizes(out, im0, im1);
        return er_fail(err, ER_ERR, "er_rectify_images: no method (p->method)");
    }
    if (er_pipeline_fit(out, im0, im1, p, err) != ER_OK ||
        er_pipeline_rectify(&out->rect, out, p->method, p->method_name, &p->pair, err) != ER_OK)
        return ER_ERR;
    out->rectified = 1;
    return ER_OK;
}
