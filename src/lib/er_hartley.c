/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_hartley.c - Hartley's rectification (seed 000 §7.1).
 *
 * H1 = G R T (eq. 46-47): T takes the centre of image 1 to the origin, R
 * rotates the epipole e1 onto the positive x axis, at (f, 0, 1), and
 * G = [1 0 0; 0 1 0; -1/f 0 1] sends it to infinity (1, 0, 0); G is the
 * identity to first order at the centre.  Then H0 = A H1 M (eq. 48) with
 * F = [e1]_x M: by (84), H1^T [H1 e1]_x H1 = det(H1) [e1]_x, and H1 e1 ~ i,
 * so H1^T [i]_x (A H1 M) ~ [e1]_x M = F for any A = [a b c; 0 1 0; 0 0 1]
 * ([i]_x A = [i]_x).  We take M = [e1]_x F + e1 e0^T: [e1]_x M = [e1]_x^2 F =
 * (e1 e1^T - I) F = -F (|e1| = 1, e1^T F = 0), and M is invertible (its kernel
 * would be in that of F, e0, but M e0 = e1).  (a, b, c) minimise the
 * disparity (eq. 52): sum_i (a x^_i + b y^_i + c - x^'_i)^2, linear least
 * squares, with (x^_i, y^_i) = H1 M x0_i and x^'_i the abscissa of H1 x1_i.
 */
#include <math.h>
#include <string.h>

#include "er_fundamental.h"
#include "er_linalg.h"
#include "er_hartley.h"

int er_rectify_hartley(double *H0, double *H1, const er_rect_input *in, er_error *err)
{
    double e0[3], e1[3], T[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, R[9], G[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double e[3], th, c, s, E[9], M[9], H0p[9], N[9] = {0}, r[3] = {0, 0, 0}, A[9];
    int i, j;
    if (in->n < 3)
        return er_fail(err, ER_ERR, "Hartley: at least 3 inliers are needed");
    memcpy(e0, in->e0, sizeof e0); /* computed once, by the caller */
    memcpy(e1, in->e1, sizeof e1);
    T[2] = -0.5 * (in->w1 - 1);
    T[5] = -0.5 * (in->h1 - 1);
    er_mat3_apply(e, T, e1);
    if (er_epipole_is_finite(e)) {
        double ex = e[0] / e[2], ey = e[1] / e[2];
        th = atan2(ey, ex);
        G[6] = -1 / hypot(ex, ey); /* -1/f */
    } else {
        th = atan2(e[1], e[0]); /* already at infinity: G = I */
    }
    c = cos(th);
    s = sin(th);
    R[0] = c;  R[1] = s; R[2] = 0;
    R[3] = -s; R[4] = c; R[5] = 0;
    R[6] = 0;  R[7] = 0; R[8] = 1;
    er_mat3_mul(H1, G, R);
    er_mat3_mul(H1, H1, T);
    /* M = [e1]_x F + e1 e0^T */
    er_mat3_cross(E, e1);
    er_mat3_mul(M, E, in->F);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            M[3 * i + j] += e1[i] * e0[j];
    er_mat3_mul(H0p, H1, M);
    /* normal equations of eq. 52 */
    for (i = 0; i < in->n; i++) {
        double x, y, xp, yp, p[3];
        if (!er_homog_apply(&x, &y, H0p, in->m[i].x0, in->m[i].y0) ||
            !er_homog_apply(&xp, &yp, H1, in->m[i].x1, in->m[i].y1))
            continue;
        p[0] = x;
        p[1] = y;
        p[2] = 1;
        for (j = 0; j < 3; j++) {
            int k;
            for (k = 0; k < 3; k++)
                N[3 * j + k] += p[j] * p[k];
            r[j] += p[j] * xp;
        }
    }
    if (!er_solve(N, r, 3))
        return er_fail(err, ER_ERR, "Hartley: the inliers do not determine the "
                       "affine correction (eq. 52)");
    A[0] = r[0]; A[1] = r[1]; A[2] = r[2];
    A[3] = 0;    A[4] = 1;    A[5] = 0;
    A[6] = 0;    A[7] = 0;    A[8] = 1;
    er_mat3_mul(H0, A, H0p);
    return ER_OK;
}
