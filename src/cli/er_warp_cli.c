/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_warp_cli.c - see er_warp_cli.h */
#define _POSIX_C_SOURCE 200809L /* clock_gettime (--timing) */
#include "er_warp_cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "er_draw.h"
#include "er_linalg.h"
#include "er_png.h"
#include "er_reduce.h"
#include "er_warp.h"

/* Larger crosses on large images. */
static int cross_size(const er_canvas *cv)
{
    return er_canvas_cross_size(cv->w, cv->h);
}

/* What one run holds, stage to stage. */
typedef struct {
    const er_warp_opts *o;
    const char *iname, *hname, *out; /* the image's, the homography's, the output's */
    er_image *in;
    er_canvas *cv, *orig;
    unsigned char *grey, *mask;
    er_match *m, *inl;
    int nm, ni, W, Hh, nsamples;
    double H[9], Hi[9], seconds;
    double Ro[9];   /* input pixels -> --original's pixels (a reduction) */
    long valid;
    er_warp_levels levels;
    er_interp interp;
    er_lens L;      /* the lens of this image (--lens, --side) */
    int have_lens;  /* its lambda is not 0 */
} warp_run;

/* The points of image `side` of n matches through the homography A. */
static void map_matches(er_match *m, int n, int side, const double *A)
{
    int i;
    for (i = 0; i < n; i++) {
        double *x = side ? &m[i].x1 : &m[i].x0, *y = side ? &m[i].y1 : &m[i].y0;
        er_homog_apply(x, y, A, *x, *y);
    }
}

/* The reductions (er_reduce.h), folded into r->H so that it maps the
 * input file's pixels to the output file's: with --source-size the input is
 * a reduced copy, H R (R: the copy's pixels to the full image's), and the
 * matches are taken to the copy by R^-1; with --max-pixels the output is
 * reduced, S^-1 H (S: the reduced output's pixels to the full output's). */
static int stage_scales(warp_run *r, er_error *err)
{
    const er_warp_opts *o = r->o;
    double S[9], Si[9], T[9];
    int w, h;
    if (o->source_size[0] > 0) {
        if (o->source_size[0] < r->in->w || o->source_size[1] < r->in->h)
            return er_fail(err, ER_ERR_USAGE, "--source-size %d %d is smaller than %s (%dx%d)",
                           o->source_size[0], o->source_size[1], r->iname, r->in->w,
                           r->in->h);
        er_reduce_matrix(S, o->source_size[0], o->source_size[1], r->in->w, r->in->h);
        er_mat3_inverse(Si, S);
        er_mat3_mul(T, r->H, S);
        memcpy(r->H, T, sizeof T);
        map_matches(r->m, r->nm, o->side, Si);
        map_matches(r->inl, r->ni, o->side, Si);
        if (r->have_lens) /* the full image's lens in the copy's pixels */
            er_lens_scale(&r->L, Si[0], Si[4], Si[2], Si[5]);
    }
    if (o->max_pixels > 0) {
        er_reduce_size(r->W, r->Hh, o->max_pixels, &w, &h);
        er_reduce_matrix(S, r->W, r->Hh, w, h);
        er_mat3_inverse(Si, S);
        er_mat3_mul(T, Si, r->H);
        memcpy(r->H, T, sizeof T);
        r->W = w;
        r->Hh = h;
    }
    er_mat3_normalize(r->H);
    return ER_OK;
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The resampling, with the anti-aliasing chosen (er_warp.h); r->seconds:
 * the wall time from the levels to the output samples (--timing). */
static int stage_warp(warp_run *r, er_error *err)
{
    const er_warp_opts *o = r->o;
    int y, levels = !o->noaa && !o->supersample;
    double t0;
    er_warp_target t;
    if (o->original) { /* the original, for its overlays, before preparing */
        int w, h;
        er_image *red = NULL;
        const er_image *src = r->in;
        double S[9];
        er_reduce_size(r->in->w, r->in->h, o->original_max_pixels > 0 ? o->original_max_pixels
                       : ER_REDUCE_NO_LIMIT, &w, &h);
        er_reduce_matrix(S, r->in->w, r->in->h, w, h);
        er_mat3_inverse(r->Ro, S);
        if ((w != r->in->w || h != r->in->h) && !(src = red = er_reduce(r->in, w, h, err)))
            return ER_ERR;
        r->orig = er_canvas_new(w, h, err);
        for (y = 0; r->orig && y < h; y++)
            er_canvas_set_row(r->orig, y, src->data + (size_t)y * w * src->c, src->c);
        er_image_delete(red);
        if (!r->orig)
            return ER_ERR;
    }
    t0 = now();
    /* the prefiltered levels (before the input is prepared: they are made
     * from its samples, not from its spline coefficients) */
    if (levels || r->have_lens) {
        double smin = 1, smax = 1; /* a lens without anti-aliasing: level 0 alone */
        if (levels && r->have_lens)
            er_warp_lens_scale_range(r->Hi, &r->L, r->W, r->Hh, &smin, &smax);
        else if (levels)
            er_warp_scale_range(r->Hi, r->W, r->Hh, &smin, &smax);
        const double range[2] = {smin, smax};
        if (er_warp_levels_build(&r->levels, r->in, r->interp, range, o->threads, err) != ER_OK)
            return ER_ERR;
    }
    if (er_warp_prepare(r->in, r->interp, o->threads, err) != ER_OK)
        return ER_ERR;
    if (o->mask)
        r->mask = malloc((size_t)r->W * r->Hh);
    if (o->lines > 0 || r->m || r->inl || r->in->c == 3)
        r->cv = er_canvas_new(r->W, r->Hh, err);
    else
        r->grey = malloc((size_t)r->W * r->Hh);
    if ((o->mask && !r->mask) || (!r->cv && !r->grey))
        return er_fail(err, ER_ERR_ALLOC, "out of memory for a %dx%d output", r->W, r->Hh);
    t.out = r->cv ? r->cv->rgb : r->grey;
    t.c_out = r->cv ? 3 : 1;
    t.mask = r->mask;
    t.W = r->W;
    t.H = r->Hh;
    t.fill = (float)o->fill;
    t.nthreads = o->threads;
    r->valid = r->have_lens ? er_warp_lens_to_bytes(&t, &r->levels, r->Hi, &r->L, r->interp)
               : levels ? er_warp_levels_to_bytes(&t, &r->levels, r->Hi, r->interp, &r->nsamples)
                        : er_warp_to_bytes(&t, r->in, r->Hi, r->interp, !o->noaa, &r->nsamples);
    r->seconds = now() - t0;
    if (r->valid < 0)
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    if (r->valid == 0)
        return er_fail(err, ER_ERR, "%s: the homography sends the whole image outside the "
                       "%dx%d output", r->hname, r->W, r->Hh);
    return ER_OK;
}

/* The output before its overlays (--plain: the input of a stereo matcher). */
static int stage_plain(warp_run *r, er_error *err)
{
    const er_warp_opts *o = r->o;
    int w, h, rc;
    er_image *g, *red;
    long i, n = (long)r->W * r->Hh;
    if (!o->plain)
        return ER_OK;
    er_reduce_size(r->W, r->Hh, o->plain_max_pixels > 0 ? o->plain_max_pixels : ER_REDUCE_NO_LIMIT, &w, &h);
    if (w == r->W && h == r->Hh)
        return r->cv ? er_png_write8(o->plain, r->cv->rgb, r->W, r->Hh, 3, o->level, err)
                     : er_png_write8(o->plain, r->grey, r->W, r->Hh, 1, o->level, err);
    /* a matcher's copy: grey, reduced (er_reduce.h: Gaussian prefilter) */
    if (!(g = er_image_new(r->W, r->Hh, 1, err)))
        return ER_ERR;
    for (i = 0; i < n; i++) {
        const unsigned char *p = r->cv ? r->cv->rgb + 3 * i : r->grey + i;
        g->data[i] = r->cv ? 0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2] : p[0];
    }
    red = er_reduce(g, w, h, err);
    er_image_delete(g);
    if (!red)
        return ER_ERR;
    rc = er_png_write(o->plain, red, o->level, err);
    er_image_delete(red);
    return rc;
}

/* The row yk of the output on the original image recorded through the
 * lens: the curve distort(H^-1 (x, yk)), as a polyline of 128 segments. */
static void lens_curve(warp_run *r, double yk, const unsigned char *col)
{
    double px = 0, py = 0;
    int i, have = 0;
    for (i = 0; i <= 128; i++) {
        double x = -0.5 + (r->W) * i / 128.0, w = r->Hi[6] * x + r->Hi[7] * yk + r->Hi[8];
        double u, v, qx, qy;
        int ok = w != 0;
        if (ok) {
            u = (r->Hi[0] * x + r->Hi[1] * yk + r->Hi[2]) / w;
            v = (r->Hi[3] * x + r->Hi[4] * yk + r->Hi[5]) / w;
            ok = er_lens_distort(&qx, &qy, &r->L, u, v);
        }
        if (ok)
            er_homog_apply(&qx, &qy, r->Ro, qx, qy); /* to --original's pixels */
        if (ok && have)
            er_canvas_line(r->orig, px, py, qx, qy, col);
        if (ok) {
            px = qx;
            py = qy;
        }
        have = ok;
    }
}

/* The crosses of the rectified image for a lens: at H undistort(x), from
 * undistorted copies of the matches (the original keeps the recorded ones). */
static void lens_matches(warp_run *r, const er_match *pts, int npts, const er_match *inl,
                         int ni)
{
    er_lens L2[2];
    er_match *a = malloc((size_t)(npts ? npts : 1) * sizeof *a);
    er_match *b = inl ? malloc((size_t)(ni ? ni : 1) * sizeof *b) : NULL;
    if (a && (!inl || b)) {
        L2[0] = L2[1] = r->L;
        memcpy(a, pts, (size_t)npts * sizeof *a);
        er_lens_undistort_matches(a, npts, L2);
        if (b) {
            memcpy(b, inl, (size_t)ni * sizeof *b);
            er_lens_undistort_matches(b, ni, L2);
        }
        er_canvas_matches(r->cv, r->H, &(const er_match_list){a, npts},
                          &(const er_match_list){b, ni}, r->o->side, cross_size(r->cv));
    }
    free(a);
    free(b);
}

/* The lines (rows y_k of the output, l = H^T (0, 1, -y_k)^T on the original)
 * and the crosses: all matches (outliers red) or the inliers alone. */
static void stage_overlays(warp_run *r)
{
    const er_warp_opts *o = r->o;
    er_match *pts = r->m ? r->m : r->inl;
    int k, npts = r->m ? r->nm : r->ni;
    double S[9] = {0}; /* --original's pixels -> the input's: lines map by S^T */
    if (r->orig)
        er_mat3_inverse(S, r->Ro);
    for (k = 0; k < o->lines; k++) {
        double yk = (k + 0.5) * r->Hh / o->lines;
        const unsigned char *col = ER_LINE_COLOURS[k % ER_NLINE_COLOURS];
        const double *H = r->H;
        if (r->cv)
            er_canvas_line(r->cv, -1, yk, r->W, yk, col);
        if (r->orig && !r->have_lens) { /* l = H^T (0, 1, -yk), then Ro^-T l */
            const double l[3] = {H[3] - yk * H[6], H[4] - yk * H[7], H[5] - yk * H[8]};
            double lr[3];
            lr[0] = S[0] * l[0] + S[3] * l[1] + S[6] * l[2];
            lr[1] = S[1] * l[0] + S[4] * l[1] + S[7] * l[2];
            lr[2] = S[2] * l[0] + S[5] * l[1] + S[8] * l[2];
            er_canvas_hline(r->orig, lr[0], lr[1], lr[2], col);
        }
        else if (r->orig)
            lens_curve(r, yk, col);
    }
    if (pts) { /* all matches (outliers red) or the inliers alone */
        const er_match *inl = r->m ? r->inl : NULL;
        int ni = r->m ? r->ni : 0;
        const er_match_list all = {pts, npts}, in = {inl, ni};
        if (r->have_lens) /* the rectified image shows the undistorted points */
            lens_matches(r, pts, npts, inl, ni);
        else
            er_canvas_matches(r->cv, r->H, &all, &in, o->side, cross_size(r->cv));
        if (r->orig)
            er_canvas_matches(r->orig, r->Ro, &all, &in, o->side, cross_size(r->orig));
    }
}

/* The output, the mask, the original (er_cli_run commits them together). */
static int stage_write(warp_run *r, er_error *err)
{
    const er_warp_opts *o = r->o;
    if ((r->cv ? er_png_write8(r->out, r->cv->rgb, r->W, r->Hh, 3, o->level, err)
               : er_png_write8(r->out, r->grey, r->W, r->Hh, 1, o->level, err)) != ER_OK)
        return ER_ERR;
    if (r->mask && er_png_write8(o->mask, r->mask, r->W, r->Hh, 1, o->level, err) != ER_OK)
        return ER_ERR;
    if (r->orig && er_png_write8(o->original, r->orig->rgb, r->orig->w, r->orig->h, 3, o->level,
                                 err) != ER_OK)
        return ER_ERR;
    return ER_OK;
}

/* The output as an image, its samples as written. */
static int keep_output(er_warp_job *job, const warp_run *r, er_error *err)
{
    const int c = r->cv ? 3 : 1;
    const unsigned char *px = r->cv ? r->cv->rgb : r->grey;
    size_t i, n = (size_t)r->W * r->Hh * c;
    if (!(job->result = er_image_new(r->W, r->Hh, c, err)))
        return ER_ERR;
    for (i = 0; i < n; i++)
        job->result->data[i] = px[i];
    return ER_OK;
}

int er_warp_cli_run(er_warp_job *job, er_image *in, const er_warp_opts *o, er_error *err)
{
    warp_run r;
    int code = ER_ERR;
    memset(&r, 0, sizeof r);
    r.o = o;
    r.iname = job->image;
    r.hname = job->homography;
    r.out = job->out;
    r.in = in;
    r.nsamples = 1;
    r.interp = er_interp_named(o->interp);
    memcpy(r.H, job->H, sizeof r.H);
    r.L = job->L;
    r.have_lens = job->have_lens;
    r.W = job->W;
    r.Hh = job->H_out;
    r.m = job->m;
    r.nm = job->nm;
    r.inl = job->inl;
    r.ni = job->ni;
    job->m = job->inl = NULL; /* the run's now */
    if (er_image_check_size(r.W, r.Hh, err) == ER_OK && stage_scales(&r, err) == ER_OK &&
        (er_mat3_inverse(r.Hi, r.H) ||
         er_fail(err, ER_ERR, "%s: the homography is singular", r.hname) == ER_OK) &&
        stage_warp(&r, err) == ER_OK && stage_plain(&r, err) == ER_OK) {
        stage_overlays(&r);
        code = stage_write(&r, err);
    }
    if (code == ER_OK)
        job->valid_fraction = (double)r.valid / ((double)r.W * r.Hh);
    if (code == ER_OK && job->keep)
        code = keep_output(job, &r, err);
    if (code == ER_OK && !job->quiet)
        printf("output_size=%d %d\nvalid_fraction=%.6g\nantialias_samples=%d\n", r.W, r.Hh,
               job->valid_fraction, r.nsamples);
    if (code == ER_OK && o->timing && !job->quiet)
        printf("resample_seconds=%.6f\n", r.seconds);
    er_warp_levels_free(&r.levels);
    er_image_delete(r.in);
    er_canvas_delete(r.cv);
    er_canvas_delete(r.orig);
    free(r.grey);
    free(r.mask);
    free(r.m);
    free(r.inl);
    return code;
}
