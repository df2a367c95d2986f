/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_fund_robust.c - see er_fund_robust.h */
#include "er_fund_robust.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_fundamental.h"
#include "er_linalg.h"

#define NP 7 /* a (3), b (3), s: Bartoli-Sturm's orthonormal representation */

void er_fund_robust_params_default(er_fund_robust_params *p)
{
    p->iterations = 20;
    p->cauchy_k = 2.385;
}

/* R = exp([w]x) (Rodrigues' formula). */
static void rotation(double *R, const double *w)
{
    double t = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), K[9], K2[9], a, b;
    int i;
    er_mat3_cross(K, w);
    er_mat3_mul(K2, K, K);
    a = t > 1e-12 ? sin(t) / t : 1 - t * t / 6;
    b = t > 1e-12 ? (1 - cos(t)) / (t * t) : 0.5 - t * t / 24;
    for (i = 0; i < 9; i++)
        R[i] = (i % 4 == 0) + a * K[i] + b * K2[i];
}

/* The representation: F = U diag(1, s, 0) V^T. */
typedef struct {
    double U[9], V[9], s;
} orep;

/* The representation moved by p: U R(a), V R(b), s + ds (p NULL: o). */
static void rep_moved(orep *m, const orep *o, const double *p)
{
    double Ra[9], Rb[9];
    if (!p) {
        *m = *o;
        return;
    }
    rotation(Ra, p);
    rotation(Rb, p + 3);
    er_mat3_mul(m->U, o->U, Ra);
    er_mat3_mul(m->V, o->V, Rb);
    m->s = o->s + p[6];
}

/* F of the representation moved by the parameters p (NULL: not moved). */
static void rep_F(double *F, const orep *o, const double *p)
{
    orep m;
    double S[9] = {0}, Vt[9];
    rep_moved(&m, o, p);
    S[0] = 1;
    S[4] = m.s;
    er_mat3_transpose(Vt, m.V);
    er_mat3_mul3(F, m.U, S, Vt);
}

static void rep_move(orep *o, const double *p)
{
    orep m;
    rep_moved(&m, o, p);
    *o = m;
}

static int rep_init(orep *o, const double *F)
{
    double s[3];
    if (er_svd3(o->U, s, o->V, F) != 0 || !(s[0] > 0))
        return 0;
    o->s = s[1] / s[0];
    return 1;
}

/* dF/dp at p = 0 (9 x NP, row-major), by central differences of the smooth
 * map p -> F (exact to about 1e-10 of |F|). */
static void rep_jacobian(double *D, const orep *o)
{
    const double h = 1e-6;
    int j, k;
    for (j = 0; j < NP; j++) {
        double p[NP] = {0}, Fp[9], Fm[9];
        p[j] = h;
        rep_F(Fp, o, p);
        p[j] = -h;
        rep_F(Fm, o, p);
        for (k = 0; k < 9; k++)
            D[k * NP + j] = (Fp[k] - Fm[k]) / (2 * h);
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Robust cost sum rho(r_i) of F over the matches. */
static double cost_of(const double *F, const er_match *m, int n, double c)
{
    double s = 0, r;
    int i;
    for (i = 0; i < n; i++)
        if (er_fund_sampson(&r, NULL, F, &m[i]))
            s += 0.5 * c * c * log1p((r / c) * (r / c));
    return s;
}

/* The normal equations N = sum w g g^T, b = sum w r g (g = dr/dp) at the
 * representation o; returns the cost. */
static double normal_eq(double *N, double *b, const orep *o, const er_match *m, int n,
                        double c)
{
    double D[9 * NP], F[9], cost = 0;
    int i, j, k, l;
    rep_F(F, o, NULL);
    rep_jacobian(D, o);
    memset(N, 0, NP * NP * sizeof *N);
    memset(b, 0, NP * sizeof *b);
    for (i = 0; i < n; i++) {
        double r, dF[9], g[NP], w;
        if (!er_fund_sampson(&r, dF, F, &m[i]))
            continue;
        for (j = 0; j < NP; j++) {
            g[j] = 0;
            for (k = 0; k < 9; k++)
                g[j] += dF[k] * D[k * NP + j];
        }
        w = 1 / (1 + (r / c) * (r / c));
        cost += 0.5 * c * c * log1p((r / c) * (r / c));
        for (j = 0; j < NP; j++) {
            b[j] += w * r * g[j];
            for (l = 0; l < NP; l++)
                N[j * NP + l] += w * g[j] * g[l];
        }
    }
    return cost;
}

/* Standard deviation of d1 (the distance of x1 to F x0) at the pair (x0,
 * x1) under the covariance C of the parameters. */
static double d1_std(const orep *o, const double *C, double x0, double y0, double x1,
                     double y1)
{
    double D[9 * NP], F[9], g[NP], v = 0, dd[9];
    int j, k, l;
    rep_F(F, o, NULL);
    rep_jacobian(D, o);
    {
        /* d1 = (x1^T F x0) / sqrt(l1x^2 + l1y^2), l1 = F x0: its gradient in F */
        double X0[3] = {x0, y0, 1}, X1[3] = {x1, y1, 1}, l[3], e, q;
        er_mat3_apply(l, F, X0);
        e = X1[0] * l[0] + X1[1] * l[1] + l[2];
        q = sqrt(l[0] * l[0] + l[1] * l[1]);
        if (!(q > 0))
            return 0;
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++) {
                double de = X1[j] * X0[k];
                double dq = j < 2 ? l[j] * X0[k] / q : 0;
                dd[3 * j + k] = de / q - e * dq / (q * q);
            }
    }
    for (j = 0; j < NP; j++) {
        g[j] = 0;
        for (k = 0; k < 9; k++)
            g[j] += dd[k] * D[k * NP + j];
    }
    for (j = 0; j < NP; j++)
        for (l = 0; l < NP; l++)
            v += g[j] * C[j * NP + l] * g[l];
    return v > 0 ? sqrt(v) : 0;
}

/* The point x1 of a grid point x0 of image 0: the disparity of the nearest
 * inlier, then the foot of the perpendicular on the epipolar line F x0. */
static void carry(double *x1, double *y1, const double *F, double x0, double y0,
                  const er_match *m, int n, const unsigned char *inlier)
{
    double best = HUGE_VAL, u = x0, v = y0, X0[3] = {x0, y0, 1}, l[3], q, e;
    int i;
    for (i = 0; i < n; i++)
        if (inlier[i]) {
            double d = hypot(m[i].x0 - x0, m[i].y0 - y0);
            if (d < best) {
                best = d;
                u = x0 + m[i].x1 - m[i].x0;
                v = y0 + m[i].y1 - m[i].y0;
            }
        }
    er_mat3_apply(l, F, X0);
    q = l[0] * l[0] + l[1] * l[1];
    e = q > 0 ? (l[0] * u + l[1] * v + l[2]) / q : 0;
    *x1 = u - e * l[0];
    *y1 = v - e * l[1];
}

int er_fund_robust(double *F, er_fund_robust_result *res, const er_fund_robust_data *d,
                   const er_fund_robust_params *p, er_error *err)
{
    const er_match *m = d->m;
    const unsigned char *inlier = d->inlier;
    const int n = d->n, w0 = d->w0, h0 = d->h0;
    orep o;
    double N[NP * NP], b[NP], c, lambda = 1e-3, cost, *r;
    int i, k = 0, it;
    memset(res, 0, sizeof *res);
    /* check parameters */
    if (p->iterations < 0 || !(p->cauchy_k > 0))
        return er_fail(err, ER_ERR, "er_fund_robust: 'iterations' must be >= 0 and "
                       "'cauchy_k' positive");
    r = malloc((size_t)(n > 0 ? n : 1) * sizeof *r);
    if (!r)
        return er_fail(err, ER_ERR_ALLOC, "er_fund_robust: out of memory");
    for (i = 0; i < n; i++) {
        double ri;
        if (inlier[i] && er_fund_sampson(&ri, NULL, F, &m[i]))
            r[k++] = fabs(ri);
    }
    if (k < 8) {
        free(r);
        return er_fail(err, ER_ERR, "er_fund_robust: %d inliers, at least 8 needed", k);
    }
    qsort(r, (size_t)k, sizeof *r, cmp_double);
    res->sigma = 1.4826 * r[k / 2];
    free(r);
    if (!(res->sigma > 0))
        res->sigma = 1e-3; /* exact data: keep a positive scale */
    c = p->cauchy_k * res->sigma;
    if (!rep_init(&o, F))
        return er_fail(err, ER_ERR, "er_fund_robust: SVD of F failed");
    cost = res->cost0 = normal_eq(N, b, &o, m, n, c);
    for (it = 0; it < p->iterations; it++) {
        double A[NP * NP], d[NP], Ft[9], ct;
        int j, tries;
        for (tries = 0; tries < 10; tries++) {
            memcpy(A, N, sizeof A);
            for (j = 0; j < NP; j++) {
                A[j * NP + j] += lambda * (N[j * NP + j] > 0 ? N[j * NP + j] : 1);
                d[j] = -b[j];
            }
            if (!er_solve(A, d, NP)) {
                lambda *= 10;
                continue;
            }
            rep_F(Ft, &o, d);
            ct = cost_of(Ft, m, n, c);
            if (ct < cost)
                break;
            lambda *= 10;
        }
        if (tries == 10)
            break;
        rep_move(&o, d);
        lambda = fmax(lambda / 10, 1e-9);
        {
            double prev = cost;
            cost = normal_eq(N, b, &o, m, n, c);
            res->iterations = it + 1;
            if (prev - cost < 1e-9 * prev)
                break;
        }
    }
    res->cost = cost;
    rep_F(F, &o, NULL);
    {
        /* the covariance sigma^2 (J^T W J)^-1, column by column */
        double C[NP * NP], s2 = res->sigma * res->sigma, e2 = 0;
        int j, l, gx, gy, cnt = 0;
        for (j = 0; j < NP; j++) {
            double A[NP * NP], col[NP] = {0};
            memcpy(A, N, sizeof A);
            col[j] = 1;
            if (!er_solve(A, col, NP))
                return er_fail(err, ER_ERR, "er_fund_robust: singular normal equations");
            for (l = 0; l < NP; l++)
                C[l * NP + j] = s2 * col[l];
        }
        for (gy = 0; gy < 5; gy++)
            for (gx = 0; gx < 5; gx++) {
                double x0 = (w0 - 1) * gx / 4.0, y0 = (h0 - 1) * gy / 4.0, x1, y1, sd;
                carry(&x1, &y1, F, x0, y0, m, n, inlier);
                sd = d1_std(&o, C, x0, y0, x1, y1);
                e2 += sd * sd;
                cnt++;
                if ((gx == 0 || gx == 4) && (gy == 0 || gy == 4) && sd > res->rows_std_corner)
                    res->rows_std_corner = sd;
            }
        res->rows_std_rms = sqrt(e2 / cnt);
    }
    er_mat3_normalize(F);
    return ER_OK;
}
