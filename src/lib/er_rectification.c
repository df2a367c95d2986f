/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rectification.c - see er_rectification.h */
#include "er_rectification.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "er_image.h"
#include "er_linalg.h"

static void copy_name(char *dst, const char *src)
{
    snprintf(dst, ER_RECTIFICATION_NAME, "%s", src ? src : "");
}

void er_rectification_init(er_rectification *r, const char *method, const char *framing,
                           const double *F, const int *sizes, const er_lens *L)
{
    int k;
    memset(r, 0, sizeof *r);
    copy_name(r->method, method);
    copy_name(r->framing, framing);
    memcpy(r->F, F, sizeof r->F);
    for (k = 0; k < 2; k++) {
        r->size[k][0] = sizes[2 * k];
        r->size[k][1] = sizes[2 * k + 1];
        if (L)
            r->lens[k] = L[k];
        else
            er_lens_init(&r->lens[k], r->size[k][0], r->size[k][1], 0);
    }
}

void er_rectification_set_H(er_rectification *r, const double *H0, const double *H1, int W,
                            int H)
{
    int k;
    r->has_H = 1;
    memcpy(r->H[0], H0, sizeof r->H[0]);
    memcpy(r->H[1], H1, sizeof r->H[1]);
    for (k = 0; k < 2; k++) {
        r->canvas[k][0] = W;
        r->canvas[k][1] = H;
    }
}

static int finite_n(const double *v, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static int lens_ok(const er_lens *L)
{
    if (L->kind == ER_LENS_DIVISION)
        return isfinite(L->lambda) && fabs(L->lambda) < 10 && isfinite(L->cx) &&
               isfinite(L->cy) && isfinite(L->r0) && L->r0 > 0;
    return L->kind == ER_LENS_OPENCV && isfinite(L->fx) && L->fx > 0 && isfinite(L->fy) &&
           L->fy > 0 && isfinite(L->ocx) && isfinite(L->ocy) && L->nk >= 0 &&
           L->nk <= ER_LENS_MAX_COEFFS && finite_n(L->k, L->nk);
}

int er_rectification_check(const er_rectification *r, er_error *err)
{
    int k;
    double Hi[9];
    static const char *what[2] = {"image0", "image1"};
    if (!r->method[0])
        return er_fail(err, ER_ERR, "no method");
    if (!finite_n(r->F, 9) || !(er_mat3_norm(r->F) > 0))
        return er_fail(err, ER_ERR, "F is not a finite non-zero matrix");
    for (k = 0; k < 2; k++) {
        er_error e2;
        if (er_image_check_size(r->size[k][0], r->size[k][1], &e2) != ER_OK)
            return er_fail(err, ER_ERR, "%s_size: %s", what[k], e2.msg);
        if (er_image_check_size(r->canvas[k][0], r->canvas[k][1], &e2) != ER_OK)
            return er_fail(err, ER_ERR, "%s_canvas: %s", what[k], e2.msg);
        if (!lens_ok(&r->lens[k]))
            return er_fail(err, ER_ERR, "%s_lens is not a valid lens", what[k]);
        if (r->has_H && (!finite_n(r->H[k], 9) || !er_mat3_inverse(Hi, r->H[k])))
            return er_fail(err, ER_ERR, "%s_H is not a finite invertible homography",
                           what[k]);
    }
    if (r->has_H && (r->canvas[0][0] != r->canvas[1][0] || r->canvas[0][1] != r->canvas[1][1]))
        return er_fail(err, ER_ERR, "a homography rectification has one canvas for both "
                       "images (%dx%d and %dx%d)", r->canvas[0][0], r->canvas[0][1],
                       r->canvas[1][0], r->canvas[1][1]);
    return ER_OK;
}

int er_rectification_map(double *qx, double *qy, const er_rectification *r, int k,
                         double x, double y)
{
    double u, v;
    if (!r->has_H)
        return 0;
    er_lens_undistort(&u, &v, &r->lens[k], x, y);
    return er_homog_apply(qx, qy, r->H[k], u, v);
}

void er_rectification_map_matches(er_match *m, int n, const er_rectification *r)
{
    int i;
    if (!r->has_H)
        return;
    for (i = 0; i < n; i++) {
        if (!er_rectification_map(&m[i].x0, &m[i].y0, r, 0, m[i].x0, m[i].y0))
            m[i].x0 = m[i].y0 = NAN;
        if (!er_rectification_map(&m[i].x1, &m[i].y1, r, 1, m[i].x1, m[i].y1))
            m[i].x1 = m[i].y1 = NAN;
    }
}
