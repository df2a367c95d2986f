/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_compose.h - the side-by-side composite of a pair: image 0, gap black
 * columns, image 1, rows aligned at the top (on a rectified pair,
 * corresponding points lie on the same row), both reduced by one factor
 * when the composite must fit a pixel budget (er_reduce: IPOL's Gaussian
 * prefilter, then bilinear sampling at the reduced pixel centres), with
 * horizontal lines across both and crosses at the matches.
 *
 * Used by compose_pair (from two PNG files) and rectify_polar (from the
 * images it has just made, without writing and decoding them again). */
#ifndef ER_COMPOSE_H
#define ER_COMPOSE_H

#include "er_draw.h"
#include "er_error.h"
#include "er_image.h"
#include "er_match.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int w[2], h[2];       /* the (reduced) sizes of the two images */
    int x0[2];            /* the column where each starts */
    int W, H;             /* the composite */
    double sx[2], sy[2];  /* original / reduced size, per axis */
} er_compose_layout;

/* The layout for images of size[0] x size[1] and size[2] x size[3] pixels
 * (w0 h0 w1 h1): one factor s for
 * both when the composite's area exceeds max_pixels (> 0; 0: no limit), the
 * smallest for which the composite (the gap not reduced) has at most
 * max_pixels pixels, each reduced size floor(w / s) x floor(h / s) (at least
 * 1; with 1-pixel images and a large gap the budget can be beyond reach). */
void er_compose_plan(er_compose_layout *L, const int *size, int gap, double max_pixels);

/* Image k of the layout into the composite cv (L->W x L->H), reduced to its
 * planned size when that differs from its own. */
int er_compose_place(er_canvas *cv, const er_compose_layout *L, int k, const er_image *im,
                     er_error *err);

/* The same for an 8-bit image (a canvas): copied when it keeps its size,
 * else reduced through a float copy (freed before returning). */
int er_compose_place_canvas(er_canvas *cv, const er_compose_layout *L, int k,
                            const er_canvas *im, er_error *err);

/* n evenly spaced horizontal lines across the composite, at rows
 * (i + 1/2) H / n, coloured as the rectified images' lines. */
void er_compose_lines(er_canvas *cv, int n);

/* Crosses at both points of the matches m (nm; may be NULL) and inl (ni;
 * may be NULL): the inliers green, the other matches red, all green with
 * one list; point k of a match is taken from image k's original pixels to
 * the composite's (the reduction about pixel centres, then the shift). */
void er_compose_matches(er_canvas *cv, const er_compose_layout *L, const er_match *m, int nm,
                        const er_match *inl, int ni);

#ifdef __cplusplus
}
#endif

#endif
