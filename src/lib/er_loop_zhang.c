/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_loop_zhang.c - Loop & Zhang's rectification (seed 000 §7.3).
 *
 * H = Hs Hr Hp for each image (eq. 64-66).
 * Projective part (eq. 67-71): w0 = [e0]_x z, w1 = F z for a direction
 * z = (lambda, mu, 0) of image 0, chosen to minimise the variation of the
 * weights over both images, z^T A z / z^T B z + z^T A' z / z^T B' z with
 * A = [e0]_x^T P P^T [e0]_x, B = [e0]_x^T pc pc^T [e0]_x, A' = F^T P'P'^T F,
 * B' = F^T pc' pc'^T F.  P P^T is summed over the whole pixel grid, not over
 * the matches: for a w x h image (pixel centres 0..w-1, 0..h-1),
 *     P P^T = (w h / 12) diag(w^2 - 1, h^2 - 1, 0),  pc = ((w-1)/2, (h-1)/2, 1).
 * Loop & Zhang's closed-form start minimises each term alone (B = b b^T has
 * rank one, so z = A^-1 b) and averages the two unit solutions; we then
 * minimise the sum over the angle of z exactly (dense scan of [0, pi) and
 * golden-section refinement: a 1-D problem needs no more).
 * Similarity (eq. 72-76): from F = w1 v0^T - v1 w0^T (er_rectify.h) with the
 * third coordinates of w0, w1 set to 1, the last row and column of F give
 *     v0 = F_3. + t w0,   v1 = v0_3 w1 - F_.3,
 * t being the common vertical offset (t = 0 here; framing sets it).  Seed
 * 000's eq. 77 mixes entries of F (F_12 for F_13, ...): we do not use it, H_r
 * comes from eq. 65 with the v's above, for both images alike.
 * Shear (eq. 79-80): Hs = [a b 0; 0 1 0; 0 0 1] such that the images of the
 * midlines x = b^ - d^, y = c^ - a^ stay perpendicular with the aspect ratio
 * (w - 1) / (h - 1) (Loop & Zhang, §6):
 *     a = (h^2 x_v^2 + w^2 y_v^2) / (h w (x_v y_u - x_u y_v)),
 *     b = (h^2 x_u x_v + w^2 y_u y_v) / (h w (x_u y_v - x_v y_u)),
 * with the sign of (a, b) making a > 0.
 */
#include <math.h>
#include <string.h>

#include "er_constants.h"
#include "er_fundamental.h"
#include "er_linalg.h"
#include "er_loop_zhang.h"

/* 2x2 quadratic forms of the weight variation of one image. */
typedef struct {
    double A[4], B[4];
} lz_forms;

/* A = L^T PP^T L and B = L^T pc pc^T L restricted to z = (l, m, 0); L = [e0]_x
 * or F, whose first two columns are used. */
static void forms(lz_forms *f, const double *L, int w, int h)
{
    double s = (double)w * h / 12.0, d0 = s * ((double)w * w - 1), d1 = s * ((double)h * h - 1);
    double pc[3] = {0.5 * (w - 1), 0.5 * (h - 1), 1}, b[2];
    int i, j;
    for (i = 0; i < 2; i++)
        for (j = 0; j < 2; j++)
            f->A[2 * i + j] = d0 * L[i] * L[j] + d1 * L[3 + i] * L[3 + j];
    for (j = 0; j < 2; j++)
        b[j] = pc[0] * L[j] + pc[1] * L[3 + j] + pc[2] * L[6 + j];
    for (i = 0; i < 2; i++)
        for (j = 0; j < 2; j++)
            f->B[2 * i + j] = b[i] * b[j];
}

static double quad(const double *Q, double l, double m)
{
    return Q[0] * l * l + (Q[1] + Q[2]) * l * m + Q[3] * m * m;
}

static double objective(const lz_forms *f, double th);

static double objective_fn(double th, void *ctx)
{
    return objective(ctx, th);
}

static double objective(const lz_forms *f, double th)
{
    double l = cos(th), m = sin(th);
    double b0 = quad(f[0].B, l, m), b1 = quad(f[1].B, l, m);
    if (!(b0 > 0) || !(b1 > 0))
        return HUGE_VAL;
    return quad(f[0].A, l, m) / b0 + quad(f[1].A, l, m) / b1;
}

/* z = A^-1 b of one term (B = b b^T), as an angle. */
static double closed_form(const lz_forms *f)
{
    double b0 = sqrt(fmax(0, f->B[0])), b1 = f->B[0] > 0 ? f->B[1] / b0 : sqrt(fmax(0, f->B[3]));
    double det = f->A[0] * f->A[3] - f->A[1] * f->A[2];
    double z0 = (f->A[3] * b0 - f->A[1] * b1) / det, z1 = (-f->A[2] * b0 + f->A[0] * b1) / det;
    return atan2(z1, z0);
}

/* The midline shear of eq. 79-80 for H over a w x h image. */
static void shear(double *Hs, const double *H, int w, int h)
{
    double ax, ay, bx, by, cx, cy, dx, dy, xu, xv, yu, yv, W = w - 1, Hh = h - 1, a, b, den;
    er_homog_apply(&ax, &ay, H, 0.5 * W, 0);
    er_homog_apply(&bx, &by, H, W, 0.5 * Hh);
    er_homog_apply(&cx, &cy, H, 0.5 * W, Hh);
    er_homog_apply(&dx, &dy, H, 0, 0.5 * Hh);
    xu = bx - dx; xv = by - dy;
    yu = cx - ax; yv = cy - ay;
    den = Hh * W * (xv * yu - xu * yv);
    a = (Hh * Hh * xv * xv + W * W * yv * yv) / den;
    b = (Hh * Hh * xu * xv + W * W * yu * yv) / -den;
    if (a < 0) {
        a = -a;
        b = -b;
    }
    Hs[0] = a; Hs[1] = b; Hs[2] = 0;
    Hs[3] = 0; Hs[4] = 1; Hs[5] = 0;
    Hs[6] = 0; Hs[7] = 0; Hs[8] = 1;
}

/* Hr (eq. 65) from v, w (w[2] = 1) so that Hr Hp has rows v, w. */
static void similarity(double *H, const double *v, const double *w)
{
    double Hr[9], Hp[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    Hp[6] = w[0];
    Hp[7] = w[1];
    Hr[0] = v[1] - v[2] * w[1]; Hr[1] = v[2] * w[0] - v[0]; Hr[2] = 0;
    Hr[3] = v[0] - v[2] * w[0]; Hr[4] = v[1] - v[2] * w[1]; Hr[5] = v[2];
    Hr[6] = 0;                  Hr[7] = 0;                  Hr[8] = 1;
    er_mat3_mul(H, Hr, Hp);
}

int er_rectify_loop_zhang(double *H0, double *H1, const er_rect_input *in, er_error *err)
{
    double e0[3], e1[3], E[9], w0[3], w1[3], v0[3], v1[3], z[3], th, best, Hs[9];
    const double *F = in->F;
    lz_forms f[2];
    int i;
    memcpy(e0, in->e0, sizeof e0); /* computed once, by the caller */
    memcpy(e1, in->e1, sizeof e1);
    er_mat3_cross(E, e0);
    forms(&f[0], E, in->w0, in->h0);
    forms(&f[1], F, in->w1, in->h1);
    /* closed-form start: mean of the unit minimisers of each term */
    {
        double t0 = closed_form(&f[0]), t1 = closed_form(&f[1]);
        double zx = cos(t0) + (cos(t0) * cos(t1) + sin(t0) * sin(t1) < 0 ? -1 : 1) * cos(t1);
        double zy = sin(t0) + (cos(t0) * cos(t1) + sin(t0) * sin(t1) < 0 ? -1 : 1) * sin(t1);
        th = atan2(zy, zx);
        best = objective(f, th);
    }
    /* exact minimisation over the angle (period pi) */
    {   /* a periodic grid of 3600 angles, then 60 golden-section steps */
        const er_minimize_search s = {th, 0, ER_PI, 3600, 1, 60};
        th = er_minimize_1d(objective_fn, f, &s, &best);
    }
    if (!isfinite(objective(f, th)))
        return er_fail(err, ER_ERR, "Loop-Zhang: no valid projective transform");
    z[0] = cos(th);
    z[1] = sin(th);
    z[2] = 0;
    er_mat3_apply(w0, E, z);
    er_mat3_apply(w1, F, z);
    if (fabs(w0[2]) < 1e-300 || fabs(w1[2]) < 1e-300)
        return er_fail(err, ER_ERR, "Loop-Zhang: the line sent to infinity passes "
                       "through the origin");
    {
        double c0 = w0[2], c1 = w1[2];
        for (i = 0; i < 3; i++) {
            w0[i] /= c0;
            w1[i] /= c1;
        }
    }
    /* v0 = F_3. (t = 0), v1 = v0_3 w1 - F_.3 */
    for (i = 0; i < 3; i++)
        v0[i] = F[6 + i];
    for (i = 0; i < 3; i++)
        v1[i] = v0[2] * w1[i] - F[3 * i + 2];
    similarity(H0, v0, w0);
    similarity(H1, v1, w1);
    shear(Hs, H0, in->w0, in->h0);
    er_mat3_mul(H0, Hs, H0);
    shear(Hs, H1, in->w1, in->h1);
    er_mat3_mul(H1, Hs, H1);
    return ER_OK;
}
