/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_draw.h - overlays on 8-bit RGB images: antialiased lines, crosses.
 *
 * A canvas is w x h RGB pixels, rgb[3 * (x + w * y) + k], pixel centres at
 * integer coordinates (the project's convention).  Lines are one pixel wide
 * at any image size and antialiased by Xiaolin Wu's algorithm ("An efficient
 * antialiasing technique", SIGGRAPH 1991): each step along the major axis
 * lights the two pixels around the exact line with weights 1 - f and f.
 *
 * Colours used by the executables (RGB):
 *   epipolar lines   cycle through ER_LINE_COLOURS (line k gets colour k mod 6,
 *                    the same in both images of a pair);
 *   inlier crosses   green (0, 255, 0); outlier crosses red (255, 0, 0).
 */
#ifndef ER_DRAW_H
#define ER_DRAW_H

#include "er_error.h"
#include "er_image.h"
#include "er_match.h"

typedef struct {
    int w, h;
    unsigned char *rgb;
} er_canvas;

#define ER_NLINE_COLOURS 6
extern const unsigned char ER_LINE_COLOURS[ER_NLINE_COLOURS][3];
extern const unsigned char ER_INLIER_COLOUR[3], ER_OUTLIER_COLOUR[3];

/* A new canvas (caller deletes), black. */
er_canvas *er_canvas_new(int w, int h, er_error *err);
void er_canvas_delete(er_canvas *cv);

/* Set pixel row y from float samples (c = 1: grey replicated, c = 3: RGB). */
void er_canvas_set_row(er_canvas *cv, int y, const float *row, int c);

/* Antialiased segment from (x0, y0) to (x1, y1), clipped to the canvas. */
void er_canvas_line(er_canvas *cv, double x0, double y0, double x1, double y1,
                    const unsigned char *colour);

/* The line a x + b y + c = 0, clipped to the canvas (nothing if it misses). */
void er_canvas_hline(er_canvas *cv, double a, double b, double c,
                     const unsigned char *colour);

/* The half-size of the crosses on an image of w x h pixels: 6 above 1200
 * px a side, else 4 (ER_DRAW_LARGE_PX). */
#define ER_DRAW_LARGE_PX 1200
int er_canvas_cross_size(int w, int h);

/* A cross (+) of half-size r pixels centred at (x, y), with a black outline
 * so that it shows on any background. */
void er_canvas_cross(er_canvas *cv, double x, double y, int r,
                     const unsigned char *colour);

/* Crosses of half-size r at the points of side 'side' (0: x0 y0, 1: x1 y1)
 * of the matches all, mapped by the homography H (NULL: as they are; points
 * H sends to infinity are skipped): green for those also among the matches
 * inl (all of them when inl or inl->m is NULL), red for the others. */
void er_canvas_matches(er_canvas *cv, const double *H, const er_match_list *all,
                       const er_match_list *inl, int side, int r);

#endif
