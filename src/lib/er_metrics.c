/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_metrics.c - see er_metrics.h */
#include "er_metrics.h"

#include <math.h>
#include <stdio.h>

#include "er_constants.h"
#include "er_linalg.h"
#include "er_quadrature.h"

int er_metrics_compute(er_metrics *m, const double *H, int w, int h)
{
    double W = w - 1, Hh = h - 1, P[8][2], in[8][2] = {
        {0.5 * W, 0}, {W, 0.5 * Hh}, {0.5 * W, Hh}, {0, 0.5 * Hh},
        {0, 0}, {W, 0}, {W, Hh}, {0, Hh}};
    double xu, xv, yu, yv, c, d1, d2, area = 0;
    int i;
    for (i = 0; i < 8; i++)
        if (!er_homog_apply(&P[i][0], &P[i][1], H, in[i][0], in[i][1]))
            return 0;
    for (i = 5; i < 8; i++) /* the corners' weights of one sign: nothing at infinity */
        if ((H[6] * in[i][0] + H[7] * in[i][1] + H[8] > 0) !=
            (H[6] * in[4][0] + H[7] * in[4][1] + H[8] > 0))
            return 0;
    xu = P[1][0] - P[3][0];
    xv = P[1][1] - P[3][1];
    yu = P[2][0] - P[0][0];
    yv = P[2][1] - P[0][1];
    c = (xu * yu + xv * yv) / (hypot(xu, xv) * hypot(yu, yv));
    m->orthogonality_deg = acos(fmax(-1, fmin(1, c))) * 180 / ER_PI;
    d1 = hypot(P[6][0] - P[4][0], P[6][1] - P[4][1]);
    d2 = hypot(P[7][0] - P[5][0], P[7][1] - P[5][1]);
    m->aspect_ratio = d1 / d2;
    m->midline_length_ratio = (hypot(xu, xv) / hypot(yu, yv)) / (W / Hh);
    for (i = 4; i < 8; i++) {
        int j = i == 7 ? 4 : i + 1;
        area += P[i][0] * P[j][1] - P[j][0] * P[i][1];
    }
    m->area_ratio = 0.5 * fabs(area) / (W * Hh);
    {
        /* sum over the grid of (w_i - w_c)^2 = (wx^2 (w^2 - 1) + wy^2 (h^2 - 1)) w h / 12 */
        double wc = H[6] * 0.5 * W + H[7] * 0.5 * Hh + H[8];
        m->projective = (H[6] * H[6] * ((double)w * w - 1) + H[7] * H[7] * ((double)h * h - 1)) /
                        12.0 / (wc * wc);
    }
    m->area_term = er_rect_area_term(H, w, h);
    return 1;
}

int er_metrics_distortion(char *msg, size_t n, const er_metrics *m, int image)
{
    int k = 0;
    size_t used = 0;
    double skew = fabs(m->orthogonality_deg - 90), sq = m->midline_length_ratio;
    msg[0] = 0;
    if (skew > ER_DISTORTION_MAX_SKEW_DEG) {
        used += (size_t)snprintf(msg + used, n - used,
                                 "image %d sheared: its midlines meet at %.1f degrees", image,
                                 m->orthogonality_deg);
        k++;
    }
    if (used < n && fabs(sq - 1) > ER_DISTORTION_MAX_SQUASH) {
        snprintf(msg + used, n - used, "%simage %d %s: midline length ratio %.3f of the "
                 "input's", k ? "; " : "", image, sq < 1 ? "stretched vertically" :
                 "squashed vertically", sq);
        k++;
    }
    return k;
}

double er_rect_area_term(const double *H, int w, int h)
{
    double det = er_mat3_det(H), s = 0;
    int k;
    for (k = 0; k < ER_GL_N * ER_GL_N; k++) {
        double x, y, wt, z, d;
        er_gl_image_node(&x, &y, &wt, k, w, h);
        z = H[6] * x + H[7] * y + H[8];
        d = fabs(det / (z * z * z)) - 1; /* |det J| (eq. 56) */
        s += wt * d * d;
    }
    return s;
}

