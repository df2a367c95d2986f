/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_fund_robust.c - see er_fund_robust.h */
#include "er_fund_robust.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_fundamental.h"
#include "er_linalg.h"

#define NP 7 /* a (3), b (3), s: Bartoli-Sturm's orthonormal representation */
#define NPMAX (NP + 2) /* and the lenses' lambdas refined with F (0, 1 or 2) */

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

/* The problem: n matches, recorded through the division lenses L (when
 * lensed; F relates the undistorted points), nl of whose lambdas are
 * refined with F (1: one shared by both images, 2: one per image); u the
 * matches undistorted at the current lambdas. */
typedef struct {
    const er_match *m;
    int n, lensed, nl;
    er_lens L[2];
    er_match *u;
} prob;

/* Matches i0 .. i0 + n - 1 undistorted into u by the lenses of lambdas
 * lam (pinhole: copied). */
static void undistort_at(er_match *u, const prob *P, int i0, int n, const double *lam)
{
    er_lens L[2];
    memcpy(u, P->m + i0, (size_t)n * sizeof *u);
    if (!P->lensed)
        return;
    L[0] = P->L[0];
    L[1] = P->L[1];
    L[0].lambda = lam[0];
    L[1].lambda = lam[1];
    er_lens_undistort_matches(u, n, L);
}

/* The lambdas moved by the lens parameters d (after the NP of F). */
static void lambdas_moved(double *out, const prob *P, const double *lam, const double *d)
{
    out[0] = lam[0] + (P->nl >= 1 ? d[NP] : 0);
    out[1] = lam[1] + (P->nl == 2 ? d[NP + 1] : P->nl == 1 ? d[NP] : 0);
}

/* Robust cost sum rho(r_i) of F over the matches undistorted at lam. */
static double cost_of(const double *F, const prob *P, const double *lam, double c)
{
    double s = 0, r;
    int i;
    undistort_at(P->u, P, 0, P->n, lam);
    for (i = 0; i < P->n; i++)
        if (er_fund_sampson(&r, NULL, F, &P->u[i]))
            s += 0.5 * c * c * log1p((r / c) * (r / c));
    return s;
}

/* The Sampson residual of match i at F with lambdas lam (one match
 * undistorted). */
static int residual_at(double *r, const double *F, const prob *P, int i, const double *lam)
{
    er_match u;
    undistort_at(&u, P, i, 1, lam);
    return er_fund_sampson(r, NULL, F, &u);
}

/* The normal equations N = sum w g g^T, b = sum w r g (g = dr/dp, np =
 * NP + nl parameters: F's by the chain rule, the lambdas' by central
 * differences) at the representation o and lambdas lam; returns the
 * cost.  P->u is left undistorted at lam. */
static double normal_eq(double *N, double *b, const orep *o, const prob *P, const double *lam,
                        double c)
{
    const int np = NP + P->nl;
    const double h = 1e-6;
    double D[9 * NP], F[9], cost = 0;
    int i, j, k, l;
    rep_F(F, o, NULL);
    rep_jacobian(D, o);
    undistort_at(P->u, P, 0, P->n, lam);
    memset(N, 0, (size_t)np * np * sizeof *N);
    memset(b, 0, (size_t)np * sizeof *b);
    for (i = 0; i < P->n; i++) {
        double r, dF[9], g[NPMAX], w;
        if (!er_fund_sampson(&r, dF, F, &P->u[i]))
            continue;
        for (j = 0; j < NP; j++) {
            g[j] = 0;
            for (k = 0; k < 9; k++)
                g[j] += dF[k] * D[k * NP + j];
        }
        for (j = NP; j < np; j++) {
            double d[NPMAX] = {0}, lp[2], lm[2], rp, rm;
            d[j] = h;
            lambdas_moved(lp, P, lam, d);
            d[j] = -h;
            lambdas_moved(lm, P, lam, d);
            g[j] = residual_at(&rp, F, P, i, lp) && residual_at(&rm, F, P, i, lm)
                       ? (rp - rm) / (2 * h) : 0;
        }
        w = 1 / (1 + (r / c) * (r / c));
        cost += 0.5 * c * c * log1p((r / c) * (r / c));
        for (j = 0; j < np; j++) {
            b[j] += w * r * g[j];
            for (l = 0; l < np; l++)
                N[j * np + l] += w * g[j] * g[l];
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

/* 1.4826 x the median |r| of the flagged matches, undistorted in P->u (0
 * for fewer than 8; -1 out of memory). */
static double noise_of(const double *F, const prob *P, const unsigned char *flag)
{
    double *r = malloc((size_t)(P->n > 0 ? P->n : 1) * sizeof *r), s;
    int i, k = 0;
    if (!r)
        return -1;
    for (i = 0; i < P->n; i++) {
        double ri;
        if (flag[i] && er_fund_sampson(&ri, NULL, F, &P->u[i]))
            r[k++] = fabs(ri);
    }
    if (k < 8) {
        free(r);
        return 0;
    }
    qsort(r, (size_t)k, sizeof *r, cmp_double);
    s = 1.4826 * r[k / 2];
    free(r);
    return s;
}

int er_fund_robust(double *F, er_fund_robust_result *res, const er_fund_robust_data *d,
                   const er_fund_robust_params *p, er_error *err)
{
    const unsigned char *inlier = d->inlier;
    const int n = d->n, w0 = d->w0, h0 = d->h0;
    prob P;
    orep o;
    double N[NPMAX * NPMAX], b[NPMAX], c, lambda = 1e-3, cost, lam[2] = {0, 0};
    int i, k = 0, it, np;
    memset(res, 0, sizeof *res);
    /* check parameters */
    if (p->iterations < 0 || !(p->cauchy_k > 0))
        return er_fail(err, ER_ERR, "er_fund_robust: 'iterations' must be >= 0 and "
                       "'cauchy_k' positive");
    if (d->lens && (d->lens[0].kind != ER_LENS_DIVISION || d->lens[1].kind != ER_LENS_DIVISION))
        return er_fail(err, ER_ERR, "er_fund_robust: the lenses must be division lenses");
    if (d->lens_free < 0 || d->lens_free > 2 || (d->lens_free && !d->lens))
        return er_fail(err, ER_ERR, "er_fund_robust: 'lens_free' must be 0, 1 or 2, with lenses");
    P.m = d->m;
    P.n = n;
    P.lensed = d->lens != NULL;
    P.nl = d->lens_free;
    if (P.lensed) {
        P.L[0] = d->lens[0];
        P.L[1] = d->lens[1];
        lam[0] = P.L[0].lambda;
        lam[1] = P.nl == 1 ? lam[0] : P.L[1].lambda;
    }
    np = NP + P.nl;
    P.u = malloc((size_t)(n > 0 ? n : 1) * sizeof *P.u);
    if (!P.u)
        return er_fail(err, ER_ERR_ALLOC, "er_fund_robust: out of memory");
    undistort_at(P.u, &P, 0, n, lam);
    for (i = 0; i < n; i++) {
        double ri;
        k += inlier[i] && er_fund_sampson(&ri, NULL, F, &P.u[i]);
    }
    if (k < 8) {
        free(P.u);
        return er_fail(err, ER_ERR, "er_fund_robust: %d inliers, at least 8 needed", k);
    }
    res->sigma = noise_of(F, &P, inlier);
    if (res->sigma < 0) {
        free(P.u);
        return er_fail(err, ER_ERR_ALLOC, "er_fund_robust: out of memory");
    }
    if (!(res->sigma > 0))
        res->sigma = 1e-3; /* exact data: keep a positive scale */
    c = p->cauchy_k * res->sigma;
    if (!rep_init(&o, F)) {
        free(P.u);
        return er_fail(err, ER_ERR, "er_fund_robust: SVD of F failed");
    }
    cost = res->cost0 = normal_eq(N, b, &o, &P, lam, c);
    for (it = 0; it < p->iterations; it++) {
        double A[NPMAX * NPMAX], dp[NPMAX], Ft[9], lt[2], ct;
        int j, tries;
        for (tries = 0; tries < 10; tries++) {
            memcpy(A, N, (size_t)np * np * sizeof *A);
            for (j = 0; j < np; j++) {
                A[j * np + j] += lambda * (N[j * np + j] > 0 ? N[j * np + j] : 1);
                dp[j] = -b[j];
            }
            if (!er_solve(A, dp, np)) {
                lambda *= 10;
                continue;
            }
            rep_F(Ft, &o, dp);
            lambdas_moved(lt, &P, lam, dp);
            ct = cost_of(Ft, &P, lt, c);
            if (ct < cost)
                break;
            lambda *= 10;
        }
        if (tries == 10)
            break;
        rep_move(&o, dp);
        lambdas_moved(lam, &P, lam, dp);
        lambda = fmax(lambda / 10, 1e-9);
        {
            double prev = cost;
            cost = normal_eq(N, b, &o, &P, lam, c);
            res->iterations = it + 1;
            if (prev - cost < 1e-9 * prev)
                break;
        }
    }
    res->cost = cost;
    res->lambda[0] = lam[0];
    res->lambda[1] = lam[1];
    rep_F(F, &o, NULL);
    if (P.nl > 0) {
        /* the lenses moved: the noise again, from the final residuals (the
         * start's included the distortion), for the covariance below */
        double s2 = noise_of(F, &P, inlier);
        if (s2 > 0)
            res->sigma = s2;
    }
    {
        /* the covariance sigma^2 (J^T W J)^-1, column by column; its block
         * of F's parameters (the lambdas marginalised) for the prediction,
         * over the matches undistorted at the final lambdas (normal_eq) */
        double C[NP * NP], s2 = res->sigma * res->sigma, e2 = 0;
        int j, l, gx, gy, cnt = 0;
        for (j = 0; j < NP; j++) {
            double A[NPMAX * NPMAX], col[NPMAX] = {0};
            memcpy(A, N, (size_t)np * np * sizeof *A);
            col[j] = 1;
            if (!er_solve(A, col, np)) {
                free(P.u);
                return er_fail(err, ER_ERR, "er_fund_robust: singular normal equations");
            }
            for (l = 0; l < NP; l++)
                C[l * NP + j] = s2 * col[l];
        }
        for (gy = 0; gy < 5; gy++)
            for (gx = 0; gx < 5; gx++) {
                double x0 = (w0 - 1) * gx / 4.0, y0 = (h0 - 1) * gy / 4.0, x1, y1, sd;
                carry(&x1, &y1, F, x0, y0, P.u, n, inlier);
                sd = d1_std(&o, C, x0, y0, x1, y1);
                e2 += sd * sd;
                cnt++;
                if ((gx == 0 || gx == 4) && (gy == 0 || gy == 4) && sd > res->rows_std_corner)
                    res->rows_std_corner = sd;
            }
        res->rows_std_rms = sqrt(e2 / cnt);
    }
    free(P.u);
    er_mat3_normalize(F);
    return ER_OK;
}
