/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_compose.c - see er_compose.h */
#include "er_compose.h"

#include <math.h>
#include <string.h>

#include "er_reduce.h"

/* The sizes for a factor s (s <= 1: none). */
static void sizes(er_compose_layout *L, int w0, int h0, int w1, int h1, int gap, double s)
{
    int k;
    for (k = 0; k < 2; k++) {
        int w = k ? w1 : w0, h = k ? h1 : h0;
        L->w[k] = s > 1 ? (int)floor(w / s) : w;
        L->h[k] = s > 1 ? (int)floor(h / s) : h;
        L->w[k] = L->w[k] < 1 ? 1 : L->w[k];
        L->h[k] = L->h[k] < 1 ? 1 : L->h[k];
        L->sx[k] = (double)w / L->w[k];
        L->sy[k] = (double)h / L->h[k];
    }
    L->x0[0] = 0;
    L->x0[1] = L->w[0] + gap;
    L->W = L->w[0] + gap + L->w[1];
    L->H = L->h[0] > L->h[1] ? L->h[0] : L->h[1];
}

void er_compose_plan(er_compose_layout *L, const int *size, int gap, double max_pixels)
{
    const int w0 = size[0], h0 = size[1], w1 = size[2], h1 = size[3];
    double h = h0 > h1 ? h0 : h1, A = ((double)w0 + w1) * h, B = (double)gap * h, s = 1;
    int tries = 0;
    if (max_pixels > 0 && (A + B) > max_pixels) {
        /* (w0 + w1) h / s^2 + gap h / s = max_pixels: the gap is not reduced */
        s = 2 * A / (sqrt(B * B + 4 * A * max_pixels) - B);
    }
    sizes(L, w0, h0, w1, h1, gap, s);
    while (max_pixels > 0 && (double)L->W * L->H > max_pixels && tries++ < 64) {
        s *= 1.0001; /* rounding: a little more */
        sizes(L, w0, h0, w1, h1, gap, s);
    }
}

int er_compose_place(er_canvas *cv, const er_compose_layout *L, int k, const er_image *im,
                     er_error *err)
{
    er_image *r = NULL;
    er_canvas strip = *cv;
    int y;
    if (im->w != L->w[k] || im->h != L->h[k]) {
        r = er_reduce(im, L->w[k], L->h[k], err);
        if (!r)
            return ER_ERR;
        im = r;
    }
    strip.w = im->w;
    for (y = 0; y < im->h; y++) { /* row y of image k at column x0[k] */
        strip.rgb = cv->rgb + 3 * ((size_t)cv->w * y + L->x0[k]);
        er_canvas_set_row(&strip, 0, im->data + (size_t)y * im->w * im->c, im->c);
    }
    er_image_delete(r);
    return ER_OK;
}

int er_compose_place_canvas(er_canvas *cv, const er_compose_layout *L, int k,
                            const er_canvas *im, er_error *err)
{
    er_image *f;
    size_t i, n = (size_t)im->w * im->h * 3;
    int y, r;
    if (im->w == L->w[k] && im->h == L->h[k]) {
        for (y = 0; y < im->h; y++)
            memcpy(cv->rgb + 3 * ((size_t)cv->w * y + L->x0[k]),
                   im->rgb + 3 * (size_t)im->w * y, 3 * (size_t)im->w);
        return ER_OK;
    }
    f = er_image_new(im->w, im->h, 3, err);
    if (!f)
        return ER_ERR;
    for (i = 0; i < n; i++)
        f->data[i] = im->rgb[i];
    r = er_compose_place(cv, L, k, f, err);
    er_image_delete(f);
    return r;
}

void er_compose_lines(er_canvas *cv, int n)
{
    int k;
    for (k = 0; k < n; k++) {
        double yk = (k + 0.5) * cv->h / n;
        er_canvas_line(cv, -1, yk, cv->w, yk, ER_LINE_COLOURS[k % ER_NLINE_COLOURS]);
    }
}

void er_compose_matches(er_canvas *cv, const er_compose_layout *L, const er_match *m, int nm,
                        const er_match *inl, int ni)
{
    int k, r = er_canvas_cross_size((cv->w + 1) / 2, cv->h); /* per image: two side by side */
    for (k = 0; k < 2; k++) {
        const double sx = L->sx[k], sy = L->sy[k];
        const double H[9] = {1 / sx, 0, L->x0[k] + 0.5 / sx - 0.5, 0, 1 / sy, 0.5 / sy - 0.5,
                             0, 0, 1};
        if (m)
            er_canvas_matches(cv, H, &(const er_match_list){m, nm},
                              &(const er_match_list){inl, ni}, k, r);
        else if (inl)
            er_canvas_matches(cv, H, &(const er_match_list){inl, ni}, NULL, k, r);
    }
}
