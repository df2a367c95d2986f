/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_flat.c - see er_flat.h */
#include "er_flat.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_error.h"
#include "er_fund_estimate.h"
#include "er_gluckman.h"
#include "er_hartley.h"
#include "er_loop_zhang.h"
#include "er_rectify_pair.h"

static int fail(er_flat_rectify *r, const er_error *err, int code)
{
    snprintf(r->msg, sizeof r->msg, "%s", err->msg);
    return code ? code : ER_ERR;
}

int er_flat_rectify_matches(er_flat_rectify *r)
{
    static const er_rectifier methods[3] = {er_rectify_hartley, er_rectify_loop_zhang,
                                            er_rectify_gluckman};
    static const char *const names[3] = {"hartley", "loop_zhang", "gluckman"};
    er_error err;
    er_match *m = NULL, *inl = NULL;
    unsigned char *flags = NULL;
    er_lens L[2];
    const er_lens *lens = NULL;
    int i, k = 0, code = ER_ERR;
    er_error_clear(&err);
    r->msg[0] = '\0';
    if (r->method < 0 || r->method > 2 || r->frame < 0 || r->frame > 2 || r->n < 0 ||
        (r->n > 0 && !r->matches) || r->distortion < 0 || r->distortion > 3) {
        er_fail(&err, ER_ERR, "er_flat_rectify_matches: method 0-2, frame 0-2, distortion 0-3 "
                "and n matches expected");
        return fail(r, &err, ER_ERR);
    }
    m = malloc((size_t)(r->n ? r->n : 1) * sizeof *m);
    flags = calloc((size_t)(r->n ? r->n : 1), 1);
    inl = malloc((size_t)(r->n ? r->n : 1) * sizeof *inl);
    if (!m || !flags || !inl) {
        code = er_fail(&err, ER_ERR_ALLOC, "out of memory");
        goto done;
    }
    for (i = 0; i < r->n; i++) {
        m[i].x0 = r->matches[4 * i];
        m[i].y0 = r->matches[4 * i + 1];
        m[i].x1 = r->matches[4 * i + 2];
        m[i].y1 = r->matches[4 * i + 3];
    }
    er_lens_init(&L[0], r->w0, r->h0, 0);
    er_lens_init(&L[1], r->w1, r->h1, 0);
    if (!r->have_F) { /* orsa_fundamental's */
        er_fund_params p;
        er_fund_result res;
        const er_fund_data data = {m, r->n, r->w0, r->h0, r->w1, r->h1};
        er_fund_params_default(&p);
        p.seed = r->seed;
        p.distortion = (er_distortion)r->distortion;
        if ((code = er_fund_estimate(&res, flags, &data, &p, &err)) != ER_OK)
            goto done;
        memcpy(r->F, res.F, sizeof r->F);
        L[0] = res.lens[0];
        L[1] = res.lens[1];
        if (!er_lens_is_pinhole(&L[0]) || !er_lens_is_pinhole(&L[1]))
            lens = L;
        for (i = 0; i < r->n; i++)
            if (flags[i])
                inl[k++] = m[i];
    } else { /* every match is an inlier */
        memcpy(inl, m, (size_t)r->n * sizeof *m);
        memset(flags, 1, (size_t)r->n);
        k = r->n;
    }
    r->ninliers = k;
    r->lens_lambda[0] = L[0].lambda;
    r->lens_lambda[1] = L[1].lambda;
    if (r->inlier)
        memcpy(r->inlier, flags, (size_t)r->n);
    {   /* the rectifier programs' */
        er_rect_input in;
        er_pair_params pp;
        er_rectified rd;
        memset(&in, 0, sizeof in);
        memcpy(in.F, r->F, sizeof in.F);
        in.m = inl;
        in.n = k;
        in.w0 = r->w0;
        in.h0 = r->h0;
        in.w1 = r->w1;
        in.h1 = r->h1;
        in.lens = lens;
        er_pair_params_default(&pp);
        pp.frame.mode = (er_frame)r->frame;
        if ((code = er_rectify_recorded(&rd, methods[r->method], names[r->method], &in, &pp,
                                        &err)) != ER_OK)
            goto done;
        memcpy(r->H0, rd.pair.H0, sizeof r->H0);
        memcpy(r->H1, rd.pair.H1, sizeof r->H1);
        r->W = rd.pair.frame.W;
        r->H = rd.pair.frame.H;
        r->valid_fraction[0] = rd.pair.frame.valid_fraction[0];
        r->valid_fraction[1] = rd.pair.frame.valid_fraction[1];
        r->rows_rms = rd.have_errors ? rd.errors.err_rms : 0;
        r->rows_max = rd.have_errors ? rd.errors.err_max : 0;
    }
done:
    free(m);
    free(flags);
    free(inl);
    return code == ER_OK ? ER_OK : fail(r, &err, code);
}
