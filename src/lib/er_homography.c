/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_homography.c - see er_homography.h */
#include "er_homography.h"

#include <math.h>
#include <stdlib.h>

#include "er_fundamental.h"
#include "er_linalg.h"
#include "er_orsa.h"

int er_homog_dlt(double *H, const er_match *m, int n)
{
    double T0[9], T1[9], T1i[9], Hn[9], s[9], V[81], *A;
    int i, rows = 2 * n;
    if (n < 4 || !er_fund_normalization(T0, &m[0].x0, 4, n) ||
        !er_fund_normalization(T1, &m[0].x1, 4, n))
        return 0;
    A = malloc((size_t)rows * 9 * sizeof *A);
    if (!A)
        return 0;
    for (i = 0; i < n; i++) {
        double x = T0[0] * m[i].x0 + T0[2], y = T0[4] * m[i].y0 + T0[5];
        double u = T1[0] * m[i].x1 + T1[2], v = T1[4] * m[i].y1 + T1[5];
        double *a = A + 18 * i, *b = a + 9;
        /* x1 x (H x0) = 0: two independent rows */
        a[0] = 0; a[1] = 0; a[2] = 0; a[3] = -x; a[4] = -y; a[5] = -1;
        a[6] = v * x; a[7] = v * y; a[8] = v;
        b[0] = x; b[1] = y; b[2] = 1; b[3] = 0; b[4] = 0; b[5] = 0;
        b[6] = -u * x; b[7] = -u * y; b[8] = -u;
    }
    if (er_svd(A, rows, 9, s, V, NULL) != 0) {
        free(A);
        return 0;
    }
    free(A);
    if (s[7] <= 1e-10 * s[0])
        return 0;
    for (i = 0; i < 9; i++)
        Hn[i] = V[9 * i + 8];
    /* H = T1^-1 Hn T0 */
    if (!er_mat3_inverse(T1i, T1))
        return 0;
    er_mat3_mul(H, T1i, Hn);
    er_mat3_mul(H, H, T0);
    er_mat3_normalize(H);
    return fabs(er_mat3_det(H)) > 1e-300;
}

double er_homog_error(const double *H, const double *Hinv, const er_match *m)
{
    double u, v, e1, e0;
    if (!er_homog_apply(&u, &v, H, m->x0, m->y0))
        return HUGE_VAL;
    e1 = hypot(u - m->x1, v - m->y1);
    if (!er_homog_apply(&u, &v, Hinv, m->x1, m->y1))
        return HUGE_VAL;
    e0 = hypot(u - m->x0, v - m->y0);
    return e0 > e1 ? e0 : e1;
}

static int consensus(const double *H, const er_match *m, int n, double t,
                     er_match *keep)
{
    double Hi[9];
    int i, c = 0;
    if (!er_mat3_inverse(Hi, H))
        return 0;
    for (i = 0; i < n; i++)
        if (er_homog_error(H, Hi, &m[i]) <= t) {
            if (keep)
                keep[c] = m[i];
            c++;
        }
    return c;
}

/* The RANSAC problem of er_orsa.h: samples of 4, the normalized DLT, the
 * symmetric transfer error. */
typedef struct {
    const er_match *m;
    int n;
} hprob;

static int h_fit(void *ctx, const int *sample, double *models)
{
    const hprob *p = ctx;
    er_match s[4];
    er_match_gather(s, p->m, sample, 4);
    return er_homog_dlt(models, s, 4);
}

static void h_errors(void *ctx, const double *H, float *err, unsigned char *side)
{
    const hprob *p = ctx;
    double Hi[9];
    int i, ok = er_mat3_inverse(Hi, H);
    for (i = 0; i < p->n; i++) {
        err[i] = ok ? (float)er_homog_error(H, Hi, &p->m[i]) : HUGE_VALF;
        side[i] = 0;
    }
}

int er_homog_ransac(double *H, const er_match *m, int n, double threshold,
                    int iters, er_rng *rng)
{
    hprob hp;
    er_orsa_problem pb;
    er_orsa_params op;
    er_orsa_result res;
    er_match *keep;
    unsigned char *flags;
    double Hk[9];
    int best, k;
    if (n < 5)
        return 0;
    keep = malloc((size_t)n * sizeof *keep);
    flags = malloc((size_t)n);
    if (!keep || !flags) {
        free(keep);
        free(flags);
        return 0;
    }
    hp.m = m;
    hp.n = n;
    pb.n = n;
    pb.sample_size = 4;
    pb.max_models = 1;
    pb.model_size = 9;
    pb.logalpha0[0] = pb.logalpha0[1] = 0;
    pb.fit = h_fit;
    pb.errors = h_errors;
    pb.refit = NULL;
    pb.ctx = &hp;
    op.iterations = iters;
    op.schedule = ER_ORSA_IPOL;
    op.precision = 0;
    op.ransac_threshold = threshold; /* plain RANSAC, adaptive stop at 99% */
    op.rng = rng;
    res.model = H;
    res.inlier = flags;
    best = er_orsa(&res, &pb, &op, NULL) == ER_OK ? res.ninliers : 0;
    /* refit on the consensus, keep it if it does not lose support */
    if (best >= 4) {
        int c = consensus(H, m, n, threshold, keep);
        if (er_homog_dlt(Hk, keep, c)) {
            int c2 = consensus(Hk, m, n, threshold, NULL);
            if (c2 >= best) {
                best = c2;
                for (k = 0; k < 9; k++)
                    H[k] = Hk[k];
            }
        }
    }
    free(keep);
    free(flags);
    return best;
}
