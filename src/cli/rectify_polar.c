/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* rectify_polar - polar rectification of a pair (Pollefeys, Koch, Van Gool,
 * ICCV 1999): one output row per pair of corresponding epipolar half-lines,
 * for any geometry, epipoles inside the images included (er_polar.h).
 * Resampling as warp_epipolar's (no pixel is compressed: no anti-aliasing
 * needed), every N-th row drawn and the inliers marked; the map of each
 * output image back to its original written on request.  With a lens
 * (--lens), the rows are the epipolar half-lines of the undistorted images
 * (F relates undistorted pixels), each sample taken at its recorded pixel,
 * distort(u): curves in the recorded images. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "er_constants.h"
#include "er_cli.h"
#include "er_compose.h"
#include "er_disparity.h"
#include "er_draw.h"
#include "er_linalg.h"
#include "er_io.h"
#include "er_lens.h"
#include "er_rectfile.h"
#include "er_png.h"
#include "er_sgbm.h"
#include "er_polar.h"
#include "er_polar_warp.h"
#include "er_rect_cli.h"
#include "er_rectify.h"
#include "er_reduce.h"
#include "er_warp.h"

#define PROG "rectify_polar"

typedef struct {
    int lines, level, max_rows, threads, source_size[2][2];
    double composite_max, disparity_max;
    const char *interp, *composite, *disparity, *disparity_preview, *disparity_flow, *lens;
    const char *rect;
} opts_t;

/* The resampled image k, with its overlays, into *out (the caller deletes
 * it). */
static int resample(er_canvas **out, er_image **plain, er_image *in, const er_polar *p,
                    const er_polar_frame *f, int k, const er_match *m, int n, const opts_t *o,
                    er_interp interp, double *valid, er_error *err)
{
    int W = p->width[k], H = p->rows, i;
    er_canvas *cv = er_canvas_new(W, H, err);
    const er_polar_warp_params q = {k, interp, o->threads};
    if (!cv)
        return ER_ERR;
    if ((*valid = er_polar_resample(cv, in, p, f, &q, err)) < 0) {
        er_canvas_delete(cv);
        return ER_ERR;
    }
    if (plain) { /* the matcher's grey copy, before the overlays */
        long q;
        if (!(*plain = er_image_new(W, H, 1, err))) {
            er_canvas_delete(cv);
            return ER_ERR;
        }
        for (q = 0; q < (long)W * H; q++) {
            const unsigned char *c = cv->rgb + 3 * q;
            (*plain)->data[q] = 0.299f * c[0] + 0.587f * c[1] + 0.114f * c[2];
        }
    }
    for (i = 0; i < o->lines; i++) {
        double y = (i + 0.5) * H / o->lines;
        er_canvas_line(cv, -1, y, W, y, ER_LINE_COLOURS[i % ER_NLINE_COLOURS]);
    }
    for (i = 0; i < n; i++) {
        double rr, cc;
        if (er_polar_locate(p, k, k ? m[i].x1 : m[i].x0, k ? m[i].y1 : m[i].y0, &rr, &cc))
            er_canvas_cross(cv, cc, rr, 4, ER_INLIER_COLOUR);
    }
    *out = cv;
    return ER_OK;
}

/* The side-by-side composite of the two outputs (as compose_pair's: gap 4,
 * the same --lines across both), reduced to at most max_pixels. */
static int write_composite(const char *path, er_canvas *const *cv, const opts_t *o,
                           er_error *err)
{
    er_compose_layout L;
    er_canvas *c;
    int k, r = ER_ERR;
    er_compose_plan(&L, (const int[4]){cv[0]->w, cv[0]->h, cv[1]->w, cv[1]->h}, 4,
                    o->composite_max);
    c = er_canvas_new(L.W, L.H, err);
    if (!c)
        return ER_ERR;
    for (k = 0; k < 2; k++)
        if (er_compose_place_canvas(c, &L, k, cv[k], err) != ER_OK)
            goto done;
    er_compose_lines(c, o->lines);
    r = er_png_write8(path, c->rgb, L.W, L.H, 3, o->level, err);
    if (r == ER_OK)
        printf("composite_size=%d %d\n", L.W, L.H);
done:
    er_canvas_delete(c);
    return r;
}

static int write_map(const char *path, const er_polar *p, const er_polar_frame *fr, int k,
                     er_error *err)
{
    er_atomic a;
    FILE *f = er_atomic_open(&a, path, err);
    int i;
    if (!f)
        return ER_ERR;
    fprintf(f, "# polar rectification map of image %d (rectify_polar)\n"
               "# output pixel (row i, column j) <- the point e + (r0_i + j) (cos theta_i, "
               "sin theta_i) of image %d%s\n", k, k,
            fr->on ? ", in its undistorted pixels (--lens: the recorded pixel is distort())"
                   : "");
    fprintf(f, "epipole %.17g %.17g\nrows %d\ncolumns %d\n# theta_i r0_i\n",
            p->e[k][0] + fr->o[k][0], p->e[k][1] + fr->o[k][1], p->rows, p->width[k]);
    for (i = 0; i < p->rows; i++)
        if (p->dir[k] > 0)
            fprintf(f, "%.17g %.17g\n", p->theta[k][i], p->r0[k][i]);
        else /* e + (r0 - j) u = e + (-r0 + j) (-u): the same formula */
            fprintf(f, "%.17g %.17g\n", p->theta[k][i] + ER_PI, -p->r0[k][i]);
    return er_atomic_commit(&a, err);
}

/* The figures of the inliers (er_polar_figures_compute). */
static int figures(const er_polar *p, const er_match *m, int n, double scale0, er_error *err)
{
    er_polar_figures g;
    if (er_polar_figures_compute(&g, p, m, n, scale0, err) != ER_OK)
        return ER_ERR;
    printf("inliers_located=%d\norientation_conflicts=%d\n", g.located, g.conflicts);
    printf("rect_error_rms_px=%.6g\nrect_error_max_px=%.6g\n", g.rms_rows, g.max_rows);
    printf("rect_error_input_rms_px=%.6g\n", g.input_rms_px);
    if (g.has_disparity)
        er_rect_cli_print_disparity(&g.disparity);
    return ER_OK;
}

/* Reduced copies (--source-size0/1, er_reduce.h): F and the inliers, given
 * in the full images' pixels, taken to the copies' (x = S x', S the copy's
 * pixels to the full image's: F' = S1^T F S0, x' = S^-1 x); *scale0: the
 * size of a pixel of copy 0 in pixels of its image (1 without a copy). */
static int to_copies(double *F, er_match *m, int n, er_image *const *im, const opts_t *o,
                     double *scale0, er_lens *L, er_error *err)
{
    double S[2][9], Si[9], T[9], U[9];
    int k, i;
    *scale0 = 1;
    for (k = 0; k < 2; k++) {
        const int *sz = o->source_size[k];
        if (sz[0] <= 0) {
            er_reduce_matrix(S[k], im[k]->w, im[k]->h, im[k]->w, im[k]->h);
            continue;
        }
        if (sz[0] < im[k]->w || sz[1] < im[k]->h)
            return er_fail(err, ER_ERR_USAGE, "--source-size%d %d %d is smaller than image %d "
                           "(%dx%d)", k, sz[0], sz[1], k, im[k]->w, im[k]->h);
        er_reduce_matrix(S[k], sz[0], sz[1], im[k]->w, im[k]->h);
        er_mat3_inverse(Si, S[k]);
        if (L) /* the full image's lens in the copy's pixels */
            er_lens_scale(&L[k], Si[0], Si[4], Si[2], Si[5]);
        for (i = 0; i < n; i++) {
            double *x = k ? &m[i].x1 : &m[i].x0, *y = k ? &m[i].y1 : &m[i].y0;
            er_homog_apply(x, y, Si, *x, *y);
        }
        if (k == 0)
            *scale0 = sqrt(S[0][0] * S[0][4]);
    }
    er_mat3_transpose(T, S[1]);
    er_mat3_mul3(U, T, F, S[0]);
    memcpy(F, U, sizeof U);
    er_mat3_normalize(F);
    return ER_OK;
}

/* The semi-global matcher along the polar rows (glue/er_sgbm.h): the two
 * outputs padded to one width (and reduced to --disparity-max-pixels, the
 * Gaussian prefilter of er_reduce.h), the range from the inliers' columns
 * (col1 - col0, er_disparity_of_values), the pixels whose point or match
 * lies outside its image invalid; d = col1 - col0 in output columns
 * (pixels along the radius), on the matched grid.  Written as disparity's
 * files (lib/er_disparity.h); with --disparity-flow, the flow of original
 * image 0's pixels. */
#define POLAR_DISPARITY_MAX_PIXELS 8000000L
static int polar_disparity(const er_polar *p, er_image *const *plain, const er_match *m,
                           int n, const er_polar_frame *fr, const opts_t *o, er_error *err)
{
    const int Wc = p->width[0] > p->width[1] ? p->width[0] : p->width[1], H = p->rows;
    er_image *g[2] = {NULL, NULL};
    er_disparity range;
    er_sgbm_params sp;
    double *v = malloc((size_t)(n ? n : 1) * sizeof *v), sx, sy;
    float *d = NULL, *uv = NULL;
    uint16_t *code = NULL;
    unsigned char *rgb = NULL;
    int i, j, k, nv = 0, dmin, dmax, r = ER_ERR, Wm = Wc, Hm = H;
    long q, valid = 0;
    if (!v)
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    for (i = 0; i < n; i++) {
        double r0, c0, r1, c1;
        if (er_polar_locate(p, 0, m[i].x0, m[i].y0, &r0, &c0) &&
            er_polar_locate(p, 1, m[i].x1, m[i].y1, &r1, &c1) && fabs(r0 - r1) < 2)
            v[nv++] = c1 - c0;
    }
    er_disparity_of_values(&range, v, nv);
    free(v);
    if (nv == 0) {
        er_fail(err, ER_ERR, "no inlier lies on the polar rows: no disparity range");
        goto done;
    }
    if (o->disparity_max > 0)
        er_reduce_size(Wc, H, o->disparity_max, &Wm, &Hm);
    if ((double)Wm * Hm > POLAR_DISPARITY_MAX_PIXELS) {
        er_fail(err, ER_ERR, "the polar outputs are %dx%d: too large for the matcher (at most "
                "%.0f Mpx; --disparity-max-pixels reduces them)", Wc, H,
                POLAR_DISPARITY_MAX_PIXELS / 1e6);
        goto done;
    }
    sx = (double)Wc / Wm;
    sy = (double)H / Hm;
    for (k = 0; k < 2; k++) { /* both rows padded to the wider output */
        if (!(g[k] = er_image_new(Wc, H, 1, err)))
            goto done;
        for (i = 0; i < H; i++)
            memcpy(g[k]->data + (size_t)i * Wc, plain[k]->data + (size_t)i * plain[k]->w,
                   (size_t)plain[k]->w * sizeof(float));
    }
    er_sgbm_params_default(&sp);
    {
        const er_dense_params dp = {er_sgbm_dense, &sp, o->disparity_max, Wc};
        er_dense dense;
        if (er_dense_disparity(&dense, &g[0], &g[1], (const double[2]){range.min, range.max},
                               &dp, err) != ER_OK)
            goto done;
        d = dense.d;
        dmin = dense.dmin;
        dmax = dense.dmax;
    }
    if (!(code = malloc((size_t)Wm * Hm * sizeof *code))) {
        er_fail(err, ER_ERR_ALLOC, "out of memory");
        goto done;
    }
    for (i = 0; i < Hm; i++)
        for (j = 0; j < Wm; j++) {
            float *dd = &d[(size_t)i * Wm + j];
            const double jf = er_reduce_to_full(j, sx);
            int row = (int)floor(er_reduce_to_full(i, sy) + 0.5), in = isfinite(*dd);
            double x, y;
            row = row < 0 ? 0 : row >= H ? H - 1 : row;
            if (in) {
                *dd = (float)(*dd * sx); /* output columns */
                er_polar_point(p, 0, row, jf, &x, &y);
                in = er_polar_frame_to_image(fr, 0, x, y, &x, &y);
            }
            if (in) {
                er_polar_point(p, 1, row, jf + *dd, &x, &y);
                in = er_polar_frame_to_image(fr, 1, x, y, &x, &y);
            }
            if (!in)
                *dd = NAN;
            valid += in;
        }
    for (q = 0; q < (long)Wm * Hm; q++)
        code[q] = er_disparity_code(d[q]);
    if (er_png_write16(o->disparity, code, Wm, Hm, 1, o->level, err) != ER_OK)
        goto done;
    if (o->disparity_preview) {
        const int bar = er_disparity_legend_height(Wm);
        if (!(rgb = malloc((size_t)Wm * (Hm + bar) * 3))) {
            er_fail(err, ER_ERR_ALLOC, "out of memory");
            goto done;
        }
        er_disparity_colour(rgb, d, Wm, Hm, dmin * sx, dmax * sx);
        if (er_png_write8(o->disparity_preview, rgb, Wm, Hm + bar, 3, o->level, err) != ER_OK)
            goto done;
    }
    if (o->disparity_flow) {
        const int sizes[2] = {fr->rw[0], fr->rh[0]};
        const long np = (long)sizes[0] * sizes[1];
        long nf;
        uint16_t *px;
        uv = malloc((size_t)np * 2 * sizeof *uv);
        px = malloc((size_t)np * 3 * sizeof *px);
        if (!uv || !px) {
            free(px);
            er_fail(err, ER_ERR_ALLOC, "out of memory");
            goto done;
        }
        for (i = 0; i < sizes[1]; i++)
            for (j = 0; j < sizes[0]; j++) {
                float *f = uv + 2 * ((size_t)i * sizes[0] + j);
                double row, col, dv = NAN, x1, y1, qx, qy;
                f[0] = f[1] = NAN;
                er_polar_image_to_frame(fr, 0, j, i, &qx, &qy);
                if (er_polar_locate(p, 0, qx, qy, &row, &col) && row >= 0 && row <= H - 1)
                    dv = er_disparity_sample(d, Wm, Hm, (col + 0.5) / sx - 0.5,
                                             (row + 0.5) / sy - 0.5);
                if (!isfinite(dv))
                    continue;
                er_polar_point(p, 1, (int)floor(row + 0.5), col + dv, &x1, &y1);
                if (!er_polar_frame_to_image(fr, 1, x1, y1, &x1, &y1) && fr->on)
                    continue; /* (without a lens, as before: the flow as it points) */
                f[0] = (float)(x1 - j);
                f[1] = (float)(y1 - i);
            }
        nf = er_disparity_flow_code(px, uv, np);
        r = er_png_write16(o->disparity_flow, px, sizes[0], sizes[1], 3, o->level, err);
        free(px);
        if (r != ER_OK) {
            r = ER_ERR;
            goto done;
        }
        r = ER_ERR;
        printf("disparity_flow_fraction=%.4f\n", (double)nf / ((double)sizes[0] * sizes[1]));
    }
    printf("disparity_search_range=%d %d\ndisparity_valid_fraction=%.4f\n", dmin, dmax,
           (double)valid / ((double)Wm * Hm));
    printf("disparity_legend=%.6g %.6g %.6g\ndisparity_size=%d %d\n", dmin * sx, dmax * sx,
           er_disparity_legend_step(dmin * sx, dmax * sx), Wm, Hm);
    r = ER_OK;
done:
    er_image_delete(g[0]);
    er_image_delete(g[1]);
    free(d);
    free(code);
    free(rgb);
    free(uv);
    return r;
}

static int run(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    er_polar_frame fr;
    er_lens L[2];
    int lens_on = 0;
    er_image *im[2] = {NULL, NULL}, *plain[2] = {NULL, NULL};
    er_match *m = NULL;
    er_canvas *cv[2] = {NULL, NULL};
    er_polar p;
    double F[9], valid[2], scale0 = 1;
    int n = 0, k, r = ER_ERR, sizes[4];
    er_interp interp = er_interp_named(o->interp);
    memset(&p, 0, sizeof p);
    memset(&fr, 0, sizeof fr);
    if (o->lens) {
        if (er_lens_read(L, o->lens, err) != ER_OK)
            goto done;
        lens_on = !er_lens_is_pinhole(&L[0]) || !er_lens_is_pinhole(&L[1]);
    }
    for (k = 0; k < 2; k++)
        if (er_png_read(&im[k], pos[k], err) != ER_OK)
            goto done;
    if (er_matrix_read(F, 3, 3, pos[2], err) != ER_OK ||
        er_matches_read(&m, NULL, &n, pos[3], err) != ER_OK)
        goto done;
    er_mat3_normalize(F);
    if (er_rect_cli_check_F(F, pos[2], err) != ER_OK ||
        to_copies(F, m, n, im, o, &scale0, lens_on ? L : NULL, err) != ER_OK)
        goto done;
    if ((k = er_matches_check(m, n, im[0]->w, im[0]->h, im[1]->w, im[1]->h)) >= 0) {
        er_fail(err, ER_ERR, "%s: match %d is outside the images", pos[3], k + 1);
        goto done;
    }
    {
        const int size[2][2] = {{im[0]->w, im[0]->h}, {im[1]->w, im[1]->h}};
        er_polar_frame_set(&fr, lens_on ? L : NULL, size, F, m, n);
        for (k = 0; k < 4; k++)
            sizes[k] = size[k / 2][k % 2];
    }
    if (n > 0 && er_rect_check_inliers(F, m, n, err) != ER_OK)
        goto done;
    {
        const er_polar_input pin = {F, m, n, fr.w[0], fr.h[0], fr.w[1], fr.h[1], o->max_rows};
        if (er_polar_build(&p, &pin, err) != ER_OK)
            goto done;
    }
    for (k = 0; k < 2; k++) {
        if (er_warp_prepare(im[k], interp, o->threads, err) != ER_OK ||
            resample(&cv[k], o->disparity ? &plain[k] : NULL, im[k], &p, &fr, k, m, n, o,
                     interp, &valid[k], err) != ER_OK ||
            er_png_write8(pos[4 + k], cv[k]->rgb, cv[k]->w, cv[k]->h, 3, o->level, err) !=
                ER_OK)
            goto done;
        er_image_delete(im[k]); /* memory: the input is no longer needed */
        im[k] = NULL;
        if (!o->composite) {
            er_canvas_delete(cv[k]);
            cv[k] = NULL;
        }
    }
    if (o->composite && write_composite(o->composite, cv, o, err) != ER_OK)
        goto done;
    if (o->disparity && polar_disparity(&p, plain, m, n, &fr, o, err) != ER_OK) {
        /* the rectification stands without it: said, its files not written */
        printf("disparity_error=%s\n", err->msg);
        er_error_clear(err);
    }
    if (npos == 8 && (write_map(pos[6], &p, &fr, 0, err) != ER_OK ||
                      write_map(pos[7], &p, &fr, 1, err) != ER_OK))
        goto done;
    if (o->rect) { /* no homography: F, the lenses, the two canvases */
        er_rectification rf;
        er_rectification_init(&rf, "polar", "polar", F, sizes, lens_on ? L : NULL);
        for (k = 0; k < 2; k++) {
            rf.canvas[k][0] = p.width[k];
            rf.canvas[k][1] = p.rows;
        }
        if (er_rectfile_write(o->rect, &rf, err) != ER_OK)
            goto done;
    }
    printf("output_size0=%d %d\noutput_size1=%d %d\nrows=%d\n", p.width[0], p.rows,
           p.width[1], p.rows, p.rows);
    printf("min_local_scale=%.6g\nvalid_fraction=%.4f %.4f\n", p.min_scale, valid[0],
           valid[1]);
    printf("epipole0=%.6g %.6g\nepipole1=%.6g %.6g\n", p.e[0][0] + fr.o[0][0],
           p.e[0][1] + fr.o[0][1], p.e[1][0] + fr.o[1][0], p.e[1][1] + fr.o[1][1]);
    printf("orientation=%d\norientation_votes=%d\n", p.sign, p.oriented_by);
    if (figures(&p, m, n, scale0, err) != ER_OK)
        goto done;
    r = ER_OK;
done:
    er_polar_free(&p);
    er_image_delete(im[0]);
    er_image_delete(im[1]);
    er_image_delete(plain[0]);
    er_image_delete(plain[1]);
    er_canvas_delete(cv[0]);
    er_canvas_delete(cv[1]);
    free(m);
    return r;
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        {"interp", ER_OPT_CHOICE, &o.interp, "bicubic", 0, 0, "bilinear|bicubic|spline", NULL,
         "interpolation (as warp_epipolar)", 0},
        {"lines", ER_OPT_INT, &o.lines, "12", 0, 10000, NULL, "N",
         "draw N evenly spaced rows (corresponding epipolar lines)", 0},
        {"max-rows", ER_OPT_INT, &o.max_rows, "40000", 2, 1e7, NULL, "R",
         "refuse an output of more than R rows", 0},
        {"threads", ER_OPT_INT, &o.threads, "2", 1, 16, NULL, "T",
         "number of threads of the resampling", 0},
        ER_OPT_COMPRESSION(&o.level),
        {"composite", ER_OPT_STRING, &o.composite, NULL, 0, 0, NULL, "FILE",
         "also write the side-by-side composite of the outputs (compose_pair's, from the "
         "images in memory)", 'o'},
        {"disparity", ER_OPT_STRING, &o.disparity, NULL, 0, 0, NULL, "FILE",
         "also the dense disparity along the rows (OpenCV's semi-global matcher, left-right "
         "checked; d = column of image 1 - column of image 0, range from the inliers), as "
         "disparity's 16-bit PNG: d = (v - 32768) / 16, 0 invalid; printed: "
         "disparity_search_range=, disparity_valid_fraction=, disparity_legend=, "
         "disparity_size=, or disparity_error= (the rectification still written)", 'o'},
        {"disparity-max-pixels", ER_OPT_DOUBLE, &o.disparity_max, "0", 0, 1e9, NULL, "P",
         "with --disparity: match copies of the outputs reduced to at most P pixels (Gaussian "
         "prefilter; d still in output columns; 0 = the outputs, at most 8 Mpx)", 0},
        {"disparity-preview", ER_OPT_STRING, &o.disparity_preview, NULL, 0, 0, NULL, "FILE",
         "with --disparity: its colour preview with a legend (as disparity's)", 'o'},
        {"disparity-flow", ER_OPT_STRING, &o.disparity_flow, NULL, 0, 0, NULL, "FILE",
         "with --disparity: each pixel of original image 0 to its match in image 1, KITTI's "
         "flow PNG", 'o'},
        {"source-size0", ER_OPT_INT2, o.source_size[0], "0 0", 0, 1e6, NULL, "W H",
         "im0.png is a reduced copy (to_png --max-pixels) of a W x H image, F.txt and "
         "inliers.txt in that image's pixels: the rectification of the copies (a preview; "
         "maps in the copies' pixels; rect_error_input_rms_px in the full image's)", 0},
        {"source-size1", ER_OPT_INT2, o.source_size[1], "0 0", 0, 1e6, NULL, "W H",
         "the same for im1.png", 0},
        {"composite-max-pixels", ER_OPT_DOUBLE, &o.composite_max, "0", 0, 1e9, NULL, "P",
         "reduce the composite's two images by one factor to at most P pixels (0 = full "
         "size)", 0},
        {"rect", ER_OPT_STRING, &o.rect, NULL, 0, 0, NULL, "FILE",
         "also write the rectification file (src/io/er_rectfile.h): method and framing polar, "
         "F, the sizes (of the copies with --source-size), the lenses and the two canvases; "
         "no homography (image0_H=none): the geometry is in map0.txt, map1.txt", 'o'},
        {"lens", ER_OPT_STRING, &o.lens, NULL, 0, 0, NULL, "FILE",
         "the lenses of both images (orsa_fundamental --lens): F relates the undistorted "
         "pixels, inliers.txt holds the recorded ones; the rows are the undistorted images' epipolar "
         "half-lines, each sample taken at its recorded pixel (curves in the originals); "
         "epipoles and maps in undistorted pixels", 'i'},
    };
    const er_cli cli = {
        PROG, "im0.png im1.png F.txt inliers.txt out0.png out1.png [map0.txt map1.txt]",
        "Polar rectification (Pollefeys, Koch, Van Gool 1999): any epipolar geometry, "
        "epipoles inside the images included.",
        "  im0.png, im1.png   the pair; F.txt with x1^T F x0 = 0\n"
        "  inliers.txt        x0 y0 x1 y1 per line: orient the half-lines, drawn as crosses\n"
        "  out0.png, out1.png the rectified images: row i of both is one pair of\n"
        "                     corresponding epipolar half-lines, column j the radius\n"
        "  map0.txt, map1.txt optional: the map back to the originals (format in\n"
        "                     src/README.txt: epipole, then theta_i r0_i per row; output\n"
        "                     pixel (i, j) <- e + (r0_i + j) (cos theta_i, sin theta_i))\n"
        "stdout: output_size0=, output_size1=, rows=, min_local_scale= (>= 1: no pixel\n"
        "  compressed), valid_fraction= (of each canvas covered by its image), epipole0=, epipole1=, orientation=, orientation_votes=,\n"
        "  inliers_located=, orientation_conflicts=, rect_error_rms_px=, rect_error_max_px=\n"
        "  (the inliers' row difference, output rows), rect_error_input_rms_px= (the same in\n"
        "  pixels of image 0), disparity_min=, disparity_max= (column of image 1 minus image 0),\n"
        "  composite_size= (with --composite)\n",
        opts, (int)(sizeof opts / sizeof *opts), 6, 8, "iiiioooo",
        "output_size0 output_size1 rows min_local_scale valid_fraction "
        "epipole0 epipole1 orientation orientation_votes inliers_located "
        "orientation_conflicts rect_error_rms_px rect_error_max_px "
        "rect_error_input_rms_px  "
        ER_KEYS_DISPARITY
        "composite_size disparity_search_range disparity_valid_fraction "
        "disparity_legend disparity_size disparity_flow_fraction "
        "disparity_error"};
    return er_cli_run(&cli, argc, argv, run, &o);
}
