/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_draw.c - see er_draw.h */
#include "er_draw.h"

#include <math.h>
#include <stdlib.h>

const unsigned char ER_LINE_COLOURS[ER_NLINE_COLOURS][3] = {
    {0, 255, 255}, {255, 0, 255}, {255, 255, 0},
    {255, 128, 0}, {64, 160, 255}, {255, 128, 192}};
const unsigned char ER_INLIER_COLOUR[3] = {0, 255, 0};
const unsigned char ER_OUTLIER_COLOUR[3] = {255, 0, 0};

er_canvas *er_canvas_new(int w, int h, er_error *err)
{
    er_canvas *cv;
    size_t n;
    if (er_image_check_size(w, h, err) != ER_OK)
        return NULL;
    n = er_size_mul3((size_t)w, (size_t)h, 3);
    cv = malloc(sizeof *cv);
    if (cv)
        cv->rgb = calloc(n, 1);
    if (!cv || !cv->rgb) {
        free(cv);
        er_fail(err, ER_ERR_ALLOC, "out of memory for a %dx%d image", w, h);
        return NULL;
    }
    cv->w = w;
    cv->h = h;
    return cv;
}

void er_canvas_delete(er_canvas *cv)
{
    if (cv) {
        free(cv->rgb);
        free(cv);
    }
}

static unsigned char to8(float v)
{
    v += 0.5f;
    return (unsigned char)(!(v > 0.0f) ? 0 : v >= 255.0f ? 255 : (int)v);
}

void er_canvas_set_row(er_canvas *cv, int y, const float *row, int c)
{
    unsigned char *d = cv->rgb + (size_t)3 * cv->w * y;
    int x;
    for (x = 0; x < cv->w; x++) {
        if (c == 1) {
            d[3 * x] = d[3 * x + 1] = d[3 * x + 2] = to8(row[x]);
        } else {
            d[3 * x] = to8(row[3 * x]);
            d[3 * x + 1] = to8(row[3 * x + 1]);
            d[3 * x + 2] = to8(row[3 * x + 2]);
        }
    }
}

/* Blend colour into pixel (x, y) with weight a in [0, 1]. */
static void plot(er_canvas *cv, int x, int y, double a, const unsigned char *col)
{
    unsigned char *p;
    int k;
    if (x < 0 || y < 0 || x >= cv->w || y >= cv->h || a <= 0)
        return;
    if (a > 1)
        a = 1;
    p = cv->rgb + 3 * ((size_t)x + (size_t)cv->w * y);
    for (k = 0; k < 3; k++)
        p[k] = (unsigned char)(p[k] + a * (col[k] - p[k]) + 0.5);
}

/* Liang-Barsky clipping of the segment to [-1, w] x [-1, h]; 0 if outside. */
static int clip(double *x0, double *y0, double *x1, double *y1, int w, int h)
{
    double t0 = 0, t1 = 1, dx = *x1 - *x0, dy = *y1 - *y0;
    double p[4] = {-dx, dx, -dy, dy};
    double q[4] = {*x0 + 1, w - *x0, *y0 + 1, h - *y0};
    int i;
    for (i = 0; i < 4; i++) {
        if (p[i] == 0) {
            if (q[i] < 0)
                return 0;
        } else {
            double t = q[i] / p[i];
            if (p[i] < 0) {
                if (t > t1)
                    return 0;
                if (t > t0)
                    t0 = t;
            } else {
                if (t < t0)
                    return 0;
                if (t < t1)
                    t1 = t;
            }
        }
    }
    *x1 = *x0 + t1 * dx;
    *y1 = *y0 + t1 * dy;
    *x0 = *x0 + t0 * dx;
    *y0 = *y0 + t0 * dy;
    return 1;
}

void er_canvas_line(er_canvas *cv, double x0, double y0, double x1, double y1,
                    const unsigned char *col)
{
    int steep, i, i0, i1;
    double g;
    if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1))
        return;
    if (!clip(&x0, &y0, &x1, &y1, cv->w, cv->h))
        return;
    steep = fabs(y1 - y0) > fabs(x1 - x0);
    if (steep) { /* iterate over y */
        double t;
        t = x0; x0 = y0; y0 = t;
        t = x1; x1 = y1; y1 = t;
    }
    if (x0 > x1) {
        double t;
        t = x0; x0 = x1; x1 = t;
        t = y0; y0 = y1; y1 = t;
    }
    g = x1 > x0 ? (y1 - y0) / (x1 - x0) : 0;
    i0 = (int)ceil(x0);
    i1 = (int)floor(x1);
    for (i = i0; i <= i1; i++) {
        double yy = y0 + g * (i - x0);
        int j = (int)floor(yy);
        double f = yy - j;
        if (steep) {
            plot(cv, j, i, 1 - f, col);
            plot(cv, j + 1, i, f, col);
        } else {
            plot(cv, i, j, 1 - f, col);
            plot(cv, i, j + 1, f, col);
        }
    }
}

void er_canvas_hline(er_canvas *cv, double a, double b, double c,
                     const unsigned char *col)
{
    /* two far points of the line, then clipping */
    double n = hypot(a, b), px, py, L;
    if (!(n > 0))
        return;
    px = -a * c / (n * n);
    py = -b * c / (n * n);
    L = 4.0 * (cv->w + cv->h);
    er_canvas_line(cv, px - L * b / n, py + L * a / n, px + L * b / n,
                   py - L * a / n, col);
}

void er_canvas_cross(er_canvas *cv, double x, double y, int r,
                     const unsigned char *col)
{
    static const unsigned char black[3] = {0, 0, 0};
    er_canvas_line(cv, x - r, y - 1, x + r, y - 1, black);
    er_canvas_line(cv, x - r, y + 1, x + r, y + 1, black);
    er_canvas_line(cv, x - 1, y - r, x - 1, y + r, black);
    er_canvas_line(cv, x + 1, y - r, x + 1, y + r, black);
    er_canvas_line(cv, x - r, y, x + r, y, col);
    er_canvas_line(cv, x, y - r, x, y + r, col);
}

static int same(const er_match *a, const er_match *b)
{
    return a->x0 == b->x0 && a->y0 == b->y0 && a->x1 == b->x1 && a->y1 == b->y1;
}

void er_canvas_matches(er_canvas *cv, const double *H, const er_match_list *all,
                       const er_match_list *in_list, int side, int r)
{
    const er_match *m = all->m, *inl = in_list ? in_list->m : NULL;
    const int nm = all->n, ni = inl ? in_list->n : 0;
    int i, j;
    for (i = 0; i < nm; i++) {
        double x = side ? m[i].x1 : m[i].x0, y = side ? m[i].y1 : m[i].y0, u = x, v = y;
        int is_in = inl == NULL;
        for (j = 0; j < ni && !is_in; j++)
            is_in = same(&inl[j], &m[i]);
        if ((H && !er_homog_apply(&u, &v, H, x, y)) || !isfinite(u) || !isfinite(v))
            continue; /* at infinity, or not mapped (NaN) */
        er_canvas_cross(cv, u, v, r, is_in ? ER_INLIER_COLOUR : ER_OUTLIER_COLOUR);
    }
}

int er_canvas_cross_size(int w, int h)
{
    return w > ER_DRAW_LARGE_PX || h > ER_DRAW_LARGE_PX ? 6 : 4;
}
