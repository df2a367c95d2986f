/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_polar_warp.c - see er_polar_warp.h */
#include "er_polar_warp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_constants.h"
#include "er_linalg.h"
#include "er_parallel.h"

/* The box of image k's undistorted border (256 points a side). */
static void frame_box(er_polar_frame *f, int k, int w, int h)
{
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    int i, s;
    for (s = 0; s < 4; s++)
        for (i = 0; i <= 256; i++) {
            double t = i / 256.0, x, y, u, v;
            x = s == 0 ? -0.5 + t * w : s == 1 ? w - 0.5 : s == 2 ? -0.5 + t * w : -0.5;
            y = s == 0 ? -0.5 : s == 1 ? -0.5 + t * h : s == 2 ? h - 0.5 : -0.5 + t * h;
            er_lens_undistort(&u, &v, &f->L[k], x, y);
            x0 = fmin(x0, u);
            y0 = fmin(y0, v);
            x1 = fmax(x1, u);
            y1 = fmax(y1, v);
        }
    f->o[k][0] = x0 + 0.5;
    f->o[k][1] = y0 + 0.5;
    f->w[k] = (int)ceil(x1 - x0);
    f->h[k] = (int)ceil(y1 - y0);
}

int er_polar_frame_to_image(const er_polar_frame *f, int k, double qx, double qy, double *x,
                            double *y)
{
    *x = qx;
    *y = qy;
    if (f->on && !er_lens_distort(x, y, &f->L[k], qx + f->o[k][0], qy + f->o[k][1]))
        return 0;
    return *x >= -0.5 && *y >= -0.5 && *x <= f->rw[k] - 0.5 && *y <= f->rh[k] - 0.5;
}

void er_polar_image_to_frame(const er_polar_frame *f, int k, double x, double y, double *qx,
                             double *qy)
{
    *qx = x;
    *qy = y;
    if (f->on) {
        er_lens_undistort(qx, qy, &f->L[k], x, y);
        *qx -= f->o[k][0];
        *qy -= f->o[k][1];
    }
}

void er_polar_frame_set(er_polar_frame *f, const er_lens *L, const int (*size)[2], double *F,
                        er_match *m, int n)
{
    int k, i;
    memset(f, 0, sizeof *f);
    if (L) {
        f->L[0] = L[0];
        f->L[1] = L[1];
        f->on = !er_lens_is_pinhole(&L[0]) || !er_lens_is_pinhole(&L[1]);
    }
    for (k = 0; k < 2; k++) {
        f->rw[k] = f->w[k] = size[k][0];
        f->rh[k] = f->h[k] = size[k][1];
    }
    if (!f->on)
        return;
    for (k = 0; k < 2; k++)
        frame_box(f, k, size[k][0], size[k][1]);
    for (i = 0; i < n; i++) {
        er_polar_image_to_frame(f, 0, m[i].x0, m[i].y0, &m[i].x0, &m[i].y0);
        er_polar_image_to_frame(f, 1, m[i].x1, m[i].y1, &m[i].x1, &m[i].y1);
    }
    {
        double T0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, T1[9], T1t[9], G[9];
        memcpy(T1, T0, sizeof T1);
        T0[2] = f->o[0][0];
        T0[5] = f->o[0][1];
        T1[2] = f->o[1][0];
        T1[5] = f->o[1][1];
        er_mat3_transpose(T1t, T1);
        er_mat3_mul3(G, T1t, F, T0);
        memcpy(F, G, sizeof G);
        er_mat3_normalize(F);
    }
}

/* Rows t, t + nt, ... of output image k (one thread's share). */
typedef struct {
    const er_polar *p;
    const er_polar_frame *f;
    const er_image *in;
    er_canvas *cv;
    er_interp interp;
    int k, t, nt;
    long inside;
    int fail;
} rows_job;

/* A row through the lens: sample x of the row at distort(A x + o). */
static long lens_row(const er_warp_target *t, const rows_job *j, const double *A)
{
    er_warp_levels one;
    long inside = 0;
    int x, c;
    memset(&one, 0, sizeof one);
    one.n = 1;
    one.level[0] = (er_image *)j->in; /* read only: one level, no anti-aliasing */
    for (x = 0; x < t->W; x++) {
        double p[3] = {0, 0, 1};
        float v[3] = {0, 0, 0};
        unsigned char *o = t->out + (size_t)3 * x;
        int in = er_polar_frame_to_image(j->f, j->k, A[0] * x + A[1], A[2] * x + A[3], &p[0],
                                         &p[1]) &&
                 er_warp_levels_sample(v, &one, p, j->interp, t->fill);
        for (c = 0; c < 3; c++) {
            float s = (in ? v[j->in->c == 1 ? 0 : c] : t->fill) + 0.5f;
            o[c] = (unsigned char)(!(s > 0) ? 0 : s >= 255 ? 255 : (int)s);
        }
        inside += in;
    }
    return inside;
}

static void *resample_rows(void *arg)
{
    rows_job *j = arg;
    const er_polar *p = j->p;
    int W = p->width[j->k], i;
    for (i = j->t; i < p->rows; i += j->nt) {
        /* row i: the half-line e + (r0_i + x) (cos theta_i, sin theta_i) */
        double c = cos(p->theta[j->k][i]), s = sin(p->theta[j->k][i]), r0 = p->r0[j->k][i];
        int dir = p->dir[j->k];
        const double A[4] = {dir * c, p->e[j->k][0] + r0 * c, dir * s, p->e[j->k][1] + r0 * s};
        const er_warp_target row = {j->cv->rgb + (size_t)3 * W * i, 3, NULL, W, 1, 0, 1};
        long v = j->f->on ? lens_row(&row, j, A) : er_warp_line_to_bytes(&row, j->in, A,
                                                                         j->interp);
        if (v < 0)
            j->fail = 1;
        else
            j->inside += v;
    }
    return NULL;
}

double er_polar_resample(er_canvas *cv, const er_image *in, const er_polar *p,
                         const er_polar_frame *f, const er_polar_warp_params *q, er_error *err)
{
    const int k = q->k, nt = q->threads < 1 ? 1 : q->threads > 16 ? 16 : q->threads;
    rows_job *jobs;
    long inside = 0;
    int t, fail = 0;
    if (k < 0 || k > 1 || cv->w != p->width[k] || cv->h != p->rows) {
        er_fail(err, ER_ERR_USAGE, "er_polar_resample: a canvas of %dx%d for image %d",
                cv->w, cv->h, k);
        return -1;
    }
    jobs = calloc((size_t)nt, sizeof *jobs);
    if (!jobs) {
        er_fail(err, ER_ERR_ALLOC, "out of memory");
        return -1;
    }
    for (t = 0; t < nt; t++) { /* thread t: rows t, t + nt, ... */
        jobs[t].p = p;
        jobs[t].f = f;
        jobs[t].in = in;
        jobs[t].cv = cv;
        jobs[t].interp = q->interp;
        jobs[t].k = k;
        jobs[t].t = t;
        jobs[t].nt = nt;
    }
    er_parallel(resample_rows, jobs, sizeof *jobs, nt);
    for (t = 0; t < nt; t++) {
        inside += jobs[t].inside;
        fail |= jobs[t].fail;
    }
    free(jobs);
    if (fail) {
        er_fail(err, ER_ERR_ALLOC, "out of memory");
        return -1;
    }
    return (double)inside / ((double)cv->w * cv->h);
}

/* The angle of image 0 at a fractional row. */
static double theta_at(const er_polar *p, double row)
{
    int i = (int)floor(row);
    if (i < 0)
        i = 0;
    if (i >= p->rows - 1)
        i = p->rows - 2;
    return p->theta[0][i] + (row - i) * (p->theta[0][i + 1] - p->theta[0][i]);
}

int er_polar_figures_compute(er_polar_figures *out, const er_polar *p, const er_match *m,
                             int n, double scale0, er_error *err)
{
    double s = 0, si = 0;
    er_match *cols = malloc(sizeof *cols * (size_t)(n ? n : 1));
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    int i, k = 0;
    memset(out, 0, sizeof *out);
    if (!cols)
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    for (i = 0; i < n; i++) {
        double r0, c0, r1, c1, a0, dt, step, rows, rad;
        int i0;
        if (!er_polar_locate(p, 0, m[i].x0, m[i].y0, &r0, &c0) ||
            !er_polar_locate(p, 1, m[i].x1, m[i].y1, &r1, &c1))
            continue;
        a0 = theta_at(p, r0);
        dt = remainder(a0 - theta_at(p, r1), 2 * ER_PI);
        if (fabs(dt) > 0.5 * ER_PI) {
            out->conflicts++;
            dt = remainder(dt, ER_PI);
        }
        i0 = (int)floor(r0) < p->rows - 1 ? (int)floor(r0) : p->rows - 2;
        step = fabs(p->theta[0][i0 + 1] - p->theta[0][i0]);
        rows = step > 0 ? fabs(dt) / step : 0;
        rad = hypot(m[i].x0 - p->e[0][0], m[i].y0 - p->e[0][1]);
        s += rows * rows;
        out->max_rows = fmax(out->max_rows, rows);
        si += (sin(dt) * rad) * (sin(dt) * rad);
        cols[k].x0 = c0;
        cols[k].y0 = r0;
        cols[k].x1 = c1;
        cols[k].y1 = r1;
        k++;
    }
    out->located = k;
    out->rms_rows = k ? sqrt(s / k) : 0;
    out->input_rms_px = k ? scale0 * sqrt(si / k) : 0;
    out->has_disparity = k > 0;
    i = k ? er_disparity_range(&out->disparity, I, I, cols, k, err) : ER_OK;
    free(cols);
    return i == ER_OK ? ER_OK : ER_ERR;
}
