/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_gluckman.c - Gluckman & Nayar's rectification (seed 000 §7.2).
 *
 * Pre-transforms (rigid, area preserving): T0 takes the centre of image 0 to
 * the origin and rotates the epipole e0 onto the x axis; T1 takes image 1 so
 * that the epipolar line corresponding to the new x axis of image 0 becomes
 * its x axis (translation to the foot of the perpendicular from the centre,
 * rotation).  Then F' = T1^-T F T0^-1 has the form of eq. 58,
 *     F' = [0 f2 0; f4 f5 f6; 0 f8 0],
 * (the x axis of image 0, points (x, 0, 1), has the x axis (0, 1, 0) as
 * epipolar line: F'_11 = F'_13 = F'_31 = F'_33 = 0), and (eq. 61)
 *     H0' = [h1 0 0; 0 h1 0; f4 h8 f6],  H1' = [-h1 0 0; 0 -h1 0; f2 f5-h8 f8]
 * rectify it for all (h1, h8): w1 v0^T - v1 w0^T = h1 F' (er_rectify.h).
 * The area term (eq. 62) eps = sum_k int (det J_k - 1)^2, with
 * det J_0 = h1^2 f6 / (f4 x + h8 y + f6)^3, det J_1 = h1^2 f8 / (f2 x + (f5 - h8) y + f8)^3
 * (eq. 56), is quadratic in q = h1^2: for a given h8, q = sum int g / sum int g^2
 * (g = det J / h1^2, its magnitude: a mirrored image is set right by the
 * orientation step); q in closed form (d eps / d h1 = 0).  h8 by a 1-D
 * minimisation: a scan of a bracket around
 * f5 / 2 (the paper's start) and golden-section refinement; the integrals by
 * Gauss-Legendre quadrature over each image.  H_k = H_k' T_k.
 */
#include <math.h>
#include <string.h>

#include "er_constants.h"
#include "er_fundamental.h"
#include "er_linalg.h"
#include "er_gluckman.h"
#include "er_quadrature.h"

#define NQ ER_GL_N

/* Quadrature points of image k in the pre-transformed frame, with weights. */
typedef struct {
    double x[2][NQ * NQ], y[2][NQ * NQ], wt[NQ * NQ];
    double f2, f4, f5, f6, f8;
} gn_problem;

/* sum int |g_k| and sum int g_k^2 for h8; 0 if a denominator changes sign. */
static int gn_sums(const gn_problem *p, double h8, double *s1, double *s2)
{
    int k, i, pos[2] = {0, 0}, neg[2] = {0, 0};
    *s1 = *s2 = 0;
    for (k = 0; k < 2; k++)
        for (i = 0; i < NQ * NQ; i++) {
            double x = p->x[k][i], y = p->y[k][i], z, g;
            if (k == 0) {
                z = p->f4 * x + h8 * y + p->f6;
                g = p->f6 / (z * z * z);
            } else {
                z = p->f2 * x + (p->f5 - h8) * y + p->f8;
                g = p->f8 / (z * z * z);
            }
            pos[k] += z > 0;
            neg[k] += z < 0;
            *s1 += p->wt[i] * fabs(g);
            *s2 += p->wt[i] * g * g;
        }
    return !(pos[0] && neg[0]) && !(pos[1] && neg[1]) && *s2 > 0 && isfinite(*s2);
}

/* eps(h8) minimised over q = h1^2: d eps / d h1 = 0 gives q = s1 / s2
 * (eq. 62 is quadratic in q), then eps = 2 - s1^2 / s2 (the weights of each
 * image sum to 1).  The framing rescales every method to keep the total
 * area; the h8 found here is also the best under that normalisation to the
 * precision the tests measure. */
static double gn_eps(const gn_problem *p, double h8, double *q);

static double gn_eps_fn(double h8, void *ctx)
{
    double q;
    return gn_eps(ctx, h8, &q);
}

static double gn_eps(const gn_problem *p, double h8, double *q)
{
    double s1, s2;
    if (!gn_sums(p, h8, &s1, &s2))
        return HUGE_VAL;
    *q = s1 / s2;
    return 2 - s1 * s1 / s2;
}

/* Rigid transform T = rotation(-theta) translation(-ox, -oy). */
static void rigid(double *T, double ox, double oy, double th)
{
    double c = cos(th), s = sin(th);
    T[0] = c;  T[1] = s; T[2] = -(c * ox + s * oy);
    T[3] = -s; T[4] = c; T[5] = -(-s * ox + c * oy);
    T[6] = 0;  T[7] = 0; T[8] = 1;
}

int er_rectify_gluckman(double *H0, double *H1, const er_rect_input *in, er_error *err)
{
    double e0[3], e1[3], T0[9], T1[9], T0i[9], T1i[9], Fp[9], c0x, c0y, c1x, c1y;
    double l[3], pc[3], th0, q = 1, best, h8, S;
    gn_problem p;
    int i, k;
    const double *F = in->F;
    memcpy(e0, in->e0, sizeof e0); /* computed once, by the caller */
    memcpy(e1, in->e1, sizeof e1);
    c0x = 0.5 * (in->w0 - 1);
    c0y = 0.5 * (in->h0 - 1);
    c1x = 0.5 * (in->w1 - 1);
    c1y = 0.5 * (in->h1 - 1);
    /* T0: centre of image 0 to the origin, e0 on the x axis */
    if (er_epipole_is_finite(e0))
        th0 = atan2(e0[1] / e0[2] - c0y, e0[0] / e0[2] - c0x);
    else
        th0 = atan2(e0[1], e0[0]);
    rigid(T0, c0x, c0y, th0);
    /* T1: the epipolar line l = F c0 of the centre of image 0 (a point of the
     * new x axis) becomes the x axis of image 1 */
    pc[0] = c0x;
    pc[1] = c0y;
    pc[2] = 1;
    er_mat3_apply(l, F, pc);
    {
        double a = l[0], b = l[1], n2 = a * a + b * b, dist, fx, fy, th1;
        if (!(n2 > 0))
            return er_fail(err, ER_ERR, "Gluckman-Nayar: degenerate epipolar line");
        dist = (a * c1x + b * c1y + l[2]) / n2;
        fx = c1x - a * dist; /* foot of the perpendicular from the centre */
        fy = c1y - b * dist;
        th1 = atan2(a, -b); /* direction (-b, a) of the line */
        /* keep the rotation within (-90, 90] degrees */
        if (th1 > 0.5 * ER_PI)
            th1 -= ER_PI;
        if (th1 <= -0.5 * ER_PI)
            th1 += ER_PI;
        rigid(T1, fx, fy, th1);
    }
    if (!er_mat3_inverse(T0i, T0) || !er_mat3_inverse(T1i, T1))
        return er_fail(err, ER_ERR, "Gluckman-Nayar: singular pre-transform");
    er_mat3_transpose(T1i, T1i);
    er_mat3_mul3(Fp, T1i, F, T0i); /* F' = T1^-T F T0^-1 */
    er_mat3_normalize(Fp);
    /* eq. 58: four entries vanish by construction; the rest define H0', H1' */
    if (fabs(Fp[0]) + fabs(Fp[2]) + fabs(Fp[6]) + fabs(Fp[8]) > 1e-6)
        return er_fail(err, ER_ERR, "Gluckman-Nayar: pre-transforms failed (F' not of the form of eq. 58)");
    p.f2 = Fp[1];
    p.f4 = Fp[3];
    p.f5 = Fp[4];
    p.f6 = Fp[5];
    p.f8 = Fp[7];
    if (p.f6 == 0 || p.f8 == 0)
        return er_fail(err, ER_ERR, "Gluckman-Nayar: an epipole is at the centre of its image");
    /* quadrature nodes, mapped by T_k (rigid: det J unchanged) */
    for (k = 0; k < 2; k++) {
        int w = k ? in->w1 : in->w0, h = k ? in->h1 : in->h0;
        const double *T = k ? T1 : T0;
        for (i = 0; i < NQ * NQ; i++) {
            double x, y;
            er_gl_image_node(&x, &y, &p.wt[i], i, w, h);
            p.x[k][i] = T[0] * x + T[1] * y + T[2];
            p.y[k][i] = T[3] * x + T[4] * y + T[5];
        }
    }
    /* h8: scan a bracket around f5/2, then golden section */
    S = 4 * (fabs(p.f6) + fabs(p.f8)) / fmin(in->h0, in->h1) + fabs(p.f5);
    {
        const er_minimize_search s = {0.5 * p.f5, 0.5 * p.f5 - S, 0.5 * p.f5 + S, 800, 0, 80};
        h8 = er_minimize_1d(gn_eps_fn, &p, &s, &best);
    }
    if (!isfinite(best))
        return er_fail(err, ER_ERR, "Gluckman-Nayar: no h8 keeps the images finite");
    gn_eps(&p, h8, &q);
    {
        double h1 = sqrt(q);
        double A[9] = {0}, B[9] = {0};
        A[0] = h1; A[4] = h1; A[6] = p.f4; A[7] = h8; A[8] = p.f6;
        B[0] = -h1; B[4] = -h1; B[6] = p.f2; B[7] = p.f5 - h8; B[8] = p.f8;
        er_mat3_mul(H0, A, T0);
        er_mat3_mul(H1, B, T1);
    }
    return ER_OK;
}
