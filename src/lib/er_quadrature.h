/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_quadrature.h - Gauss-Legendre quadrature on [-1, 1], 16 nodes: node i
 * (0 <= i < 16, increasing) and its weight; the weights sum to 2.  Used by
 * the area term of Gluckman & Nayar (er_metrics.h, er_gluckman.h). */
#ifndef ER_QUADRATURE_H
#define ER_QUADRATURE_H

#define ER_GL_N 16

/* Gauss-Legendre nodes and weights on [-1, 1], 16 points. */
static const double er_gl_x[ER_GL_N / 2] = {0.0950125098376374, 0.2816035507792589,
    0.4580167776572274, 0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
    0.9445750230732326, 0.9894009349916499};
static const double er_gl_w[ER_GL_N / 2] = {0.1894506104550685, 0.1826034150449236,
    0.1691565193950025, 0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
    0.0622535239386479, 0.0271524594117541};

static inline void er_gl_node(double *x, double *wt, int i)
{
    int k = i < ER_GL_N / 2 ? ER_GL_N / 2 - 1 - i : i - ER_GL_N / 2;
    *x = i < ER_GL_N / 2 ? -er_gl_x[k] : er_gl_x[k];
    *wt = er_gl_w[k];
}

/* Node k (0 <= k < ER_GL_N^2) of the product rule on a w x h image, which
 * covers [-0.5, w - 0.5] x [-0.5, h - 0.5]: the point (x, y) and its weight
 * (the weights sum to 1, so that the rule gives the mean over the image). */
static inline void er_gl_image_node(double *x, double *y, double *wt, int k, int w, int h)
{
    double xi, wi, yj, wj;
    er_gl_node(&xi, &wi, k / ER_GL_N);
    er_gl_node(&yj, &wj, k % ER_GL_N);
    *x = -0.5 + 0.5 * w * (xi + 1);
    *y = -0.5 + 0.5 * h * (yj + 1);
    *wt = wi * wj / 4;
}

#endif
