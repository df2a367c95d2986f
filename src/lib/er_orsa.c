/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_orsa.c - see er_orsa.h.  The loop follows Moisan, Moulon, Monasse, IPOL
 * 2016, Algorithm 1, with the schedule of its published code (or the
 * continued or the exhaustive one, er_orsa.h): at most 'iterations'
 * samples, 10% of them drawn among the inliers of the best meaningful
 * model. */
#include "er_orsa.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Errors below this (pixels) are taken as this: identical images give 0
 * residuals (the log of 0 must not break the NFA), and a model whose epipole
 * falls on a point matched several times gives those matches an error of
 * exactly 0, which would fake an extremely meaningful fit.  Keypoints are
 * not localised better than a hundredth of a pixel anyway. */
#define ORSA_EPS 0.01f

typedef struct {
    float e;
    int i;
} err_idx;

/* Quicksort of err_idx by e (inline comparisons; insertion sort below 16). */
static void sort_errors(err_idx *a, int n)
{
    while (n > 16) {
        int i = 0, j = n - 1, mid = n / 2;
        float p;
        /* median of three */
        if (a[mid].e < a[0].e) { err_idx t = a[mid]; a[mid] = a[0]; a[0] = t; }
        if (a[n - 1].e < a[0].e) { err_idx t = a[n - 1]; a[n - 1] = a[0]; a[0] = t; }
        if (a[n - 1].e < a[mid].e) { err_idx t = a[n - 1]; a[n - 1] = a[mid]; a[mid] = t; }
        p = a[mid].e;
        while (i <= j) {
            while (a[i].e < p) i++;
            while (a[j].e > p) j--;
            if (i <= j) {
                err_idx t = a[i]; a[i] = a[j]; a[j] = t;
                i++;
                j--;
            }
        }
        /* recurse on the smaller part, loop on the larger */
        if (j + 1 < n - i) {
            sort_errors(a, j + 1);
            a += i;
            n -= i;
        } else {
            sort_errors(a + i, n - i);
            n = j + 1;
        }
    }
    {
        int i, j;
        for (i = 1; i < n; i++) {
            err_idx t = a[i];
            for (j = i; j > 0 && a[j - 1].e > t.e; j--)
                a[j] = a[j - 1];
            a[j] = t;
        }
    }
}

/* log10 of the binomial coefficients C(n, k), k = 0..n, and C(k, s). */
static void log_combi(double *logc_n, double *logc_s, int n, int s)
{
    int k;
    logc_n[0] = 0;
    for (k = 1; k <= n; k++)
        logc_n[k] = logc_n[k - 1] + log10((double)(n - k + 1) / k);
    for (k = 0; k <= n; k++)
        logc_s[k] = k < s ? -HUGE_VAL
                          : k == s ? 0
                                   : logc_s[k - 1] + log10((double)k / (k - s));
}

/* Errors are bucketed by u = alpha0 e on a log scale: OCT octaves below
 * u = 1 (read off the binary exponent, no logarithm), each cut into SUB
 * bins of equal width, bin 0 holding u below the smallest edge.
 * Within bin b, every u_k is at least its lower edge L_b, so that
 *     NFA(k) >= loge0 + logC(n,k) + logC(k,s) + (k - s) log10(L_b):
 * a bin whose bound cannot beat the best NFA so far is neither sorted nor
 * evaluated.  The result is exact (the same as sorting all errors), at the
 * cost of one pass over the data for most models. */
#define OCT 24
#define SUB 8
#define NBIN (OCT * SUB)

typedef struct {
    const er_orsa_problem *pb;
    double *logc_n, *logc_s, loge0;
    float *err;
    unsigned char *side;
    err_idx *buf;
    int *bin_of;   /* n: bin of each datum, -1 when not a candidate */
    double log_edge[NBIN]; /* log10 of the lower edges of the bins */
    int ok;        /* every buffer allocated */
} orsa_ws;

static int bin_index(double u)
{
    /* u in (0, 1): u = f 2^x, f in [0.5, 1), x <= 0; octave x - 1 + OCT
     * covers [2^(x-1), 2^x), cut at 2^(x-1) (1 + j / SUB), j = 0..SUB-1 */
    int x, o, j;
    double f = frexp(u, &x);
    o = x - 1 + OCT;
    if (o < 0)
        return 0;
    if (o >= OCT)
        return NBIN - 1;
    j = (int)((2 * f - 1) * SUB);
    if (j >= SUB)
        j = SUB - 1;
    return o * SUB + j;
}

/* log10 of the lower edge of bin b (b >= 1; bin 0 has no lower edge). */
static double bin_log_edge(int b)
{
    int o = b / SUB, j = b % SUB;
    return (o - OCT) * 0.30102999566398120 + log10(1 + (double)j / SUB);
}

/* Best NFA of a model whose errors are in ws->err, if it can be below 'beat'
 * (else some value >= beat): returns log10 NFA, sets *kbest and *eps. */
static double best_nfa(orsa_ws *ws, double cap, double beat, int *kbest, double *eps)
{
    const er_orsa_problem *pb = ws->pb;
    int i, k, b, s = pb->sample_size, count[NBIN + 1], start[NBIN + 1];
    double best = HUGE_VAL;
    const double alpha0[2] = {pow(10, pb->logalpha0[0]), pow(10, pb->logalpha0[1])};
    const double lim[2] = {fmin(cap, 1 / alpha0[0]), fmin(cap, 1 / alpha0[1])};
    *kbest = 0;
    *eps = 0;
    memset(count, 0, sizeof count);
    for (i = 0; i < pb->n; i++) {
        float e = ws->err[i] < ORSA_EPS ? ORSA_EPS : ws->err[i];
        /* only errors with alpha0 e < 1 can lower the NFA */
        if (e < lim[ws->side[i]]) {
            b = bin_index(alpha0[ws->side[i]] * e);
            ws->bin_of[i] = b;
            count[b]++;
        } else {
            ws->bin_of[i] = -1;
        }
    }
    start[0] = 0;
    for (b = 0; b < NBIN; b++)
        start[b + 1] = start[b] + count[b];
    {
        int fill[NBIN];
        memcpy(fill, start, sizeof fill);
        for (i = 0; i < pb->n; i++)
            if (ws->bin_of[i] >= 0) {
                err_idx *d = &ws->buf[fill[ws->bin_of[i]]++];
                d->e = ws->err[i] < ORSA_EPS ? ORSA_EPS : ws->err[i];
                d->i = i;
            }
    }
    for (b = 0; b < NBIN; b++) {
        int k0 = start[b] + 1, k1 = start[b + 1];
        double logL = b == 0 ? -HUGE_VAL : ws->log_edge[b];
        if (k1 < s + 1 || k1 < k0)
            continue;
        if (k0 < s + 1)
            k0 = s + 1;
        if (b > 0) {
            /* lower bound over the bin: k -> loge0 + logC(n,k) + logC(k,s) +
             * (k - s) logL is concave in k (log-gamma is convex), so that its
             * minimum over [k0, k1] is at an end */
            double c = ws->loge0 - s * logL;
            double v0 = c + ws->logc_n[k0] + ws->logc_s[k0] + k0 * logL;
            double v1 = c + ws->logc_n[k1] + ws->logc_s[k1] + k1 * logL;
            double lb = v0 < v1 ? v0 : v1;
            if (lb >= beat && lb >= best)
                continue;
        }
        sort_errors(ws->buf + start[b], k1 - start[b]);
        for (k = k0; k <= k1; k++) {
            const err_idx *e = &ws->buf[k - 1];
            double c = ws->loge0 + ws->logc_n[k] + ws->logc_s[k], la, v;
            /* log10(alpha0 e_k) >= logL in this bin: skip the logarithm when
             * even that bound cannot beat the best */
            if (b > 0 && c + (k - s) * logL >= best)
                continue;
            /* float log: the NFA needs no more than 7 digits */
            la = pb->logalpha0[ws->side[e->i]] + log10f(e->e);
            v = c + (k - s) * la;
            if (v < best) {
                best = v;
                *kbest = k;
                *eps = e->e;
            }
        }
    }
    return best;
}

/* The workspace of a problem: its tables and buffers (ws->ok when all are
 * allocated); ws_free releases them. */
static void ws_init(orsa_ws *ws, const er_orsa_problem *pb)
{
    const int n = pb->n, s = pb->sample_size;
    int b;
    memset(ws, 0, sizeof *ws);
    ws->pb = pb;
    ws->logc_n = malloc((size_t)(n + 1) * sizeof(double));
    ws->logc_s = malloc((size_t)(n + 1) * sizeof(double));
    ws->err = malloc((size_t)n * sizeof(float));
    ws->side = malloc((size_t)n);
    ws->buf = malloc((size_t)n * sizeof(err_idx));
    ws->bin_of = malloc((size_t)n * sizeof(int));
    ws->ok = ws->logc_n && ws->logc_s && ws->err && ws->side && ws->buf && ws->bin_of;
    if (!ws->ok)
        return;
    log_combi(ws->logc_n, ws->logc_s, n, s);
    for (b = 1; b < NBIN; b++)
        ws->log_edge[b] = bin_log_edge(b);
    ws->loge0 = log10((double)pb->max_models * (n - s));
}

static void ws_free(orsa_ws *ws)
{
    free(ws->logc_n);
    free(ws->logc_s);
    free(ws->err);
    free(ws->side);
    free(ws->buf);
    free(ws->bin_of);
}

int er_orsa_evaluate(er_orsa_result *res, const er_orsa_problem *pb, const double *model,
                     double precision, er_error *err)
{
    orsa_ws ws;
    double eps;
    int k;
    if (pb->n < pb->sample_size + 1)
        return er_fail(err, ER_ERR, "ORSA: %d data, at least %d needed", pb->n,
                       pb->sample_size + 1);
    ws_init(&ws, pb);
    if (!ws.ok) {
        ws_free(&ws);
        return er_fail(err, ER_ERR_ALLOC, "ORSA: out of memory");
    }
    pb->errors(pb->ctx, model, ws.err, ws.side);
    res->log10_nfa = best_nfa(&ws, precision > 0 ? precision : HUGE_VAL, HUGE_VAL, &k, &eps);
    res->ninliers = k;
    res->precision = eps;
    ws_free(&ws);
    return ER_OK;
}

/* Make 'model' (of errors in ws->err, best cut at eps) the best. */
static void take_model(er_orsa_result *res, const er_orsa_problem *pb, const orsa_ws *ws,
                       const double *model, double eps)
{
    int i;
    memcpy(res->model, model, (size_t)pb->model_size * sizeof(double));
    res->ninliers = 0;
    for (i = 0; i < pb->n; i++) {
        float e = ws->err[i] < ORSA_EPS ? ORSA_EPS : ws->err[i];
        res->inlier[i] = e <= eps;
        res->ninliers += res->inlier[i];
    }
    res->precision = eps;
}

/* Refit the best model on its inliers while the NFA decreases (at most
 * ORSA_LO_ROUNDS rounds).  Returns the new best log10 NFA. */
#define ORSA_LO_ROUNDS 4
static double refit_rounds(er_orsa_result *res, const er_orsa_problem *pb, orsa_ws *ws,
                           double cap, double best, int *idx, double *model)
{
    int round, i;
    for (round = 0; round < ORSA_LO_ROUNDS; round++) {
        int k = 0, kb;
        double v, eps;
        for (i = 0; i < pb->n; i++)
            if (res->inlier[i])
                idx[k++] = i;
        if (!pb->refit(pb->ctx, idx, k, model))
            break;
        pb->errors(pb->ctx, model, ws->err, ws->side);
        v = best_nfa(ws, cap, best, &kb, &eps);
        if (!(v < best) || kb == 0)
            break;
        best = v;
        take_model(res, pb, ws, model, eps);
    }
    return best;
}

/* Local optimisation (Chum, Matas, Kittler, DAGM 2003, "LO-RANSAC", its
 * inner RANSAC): the refit rounds, then ORSA_LO_SAMPLES least-squares fits
 * of random non-minimal subsets of the best model's inliers (ORSA_LO_SIZE
 * minimal samples' worth, at most half the inliers), each better one
 * refitted in turn.  A minimal sample's noise leaves the refit rounds in
 * the basin of a worse inlier set; the subsets jump out of it.  Returns the
 * new best log10 NFA. */
#define ORSA_LO_SAMPLES 10
#define ORSA_LO_SIZE 4
/* the final local optimisation of the best model, after the sampling: the
 * run ends on the best model its own inliers reach, whatever the schedule */
#define ORSA_LO_FINAL 100
static double local_opt(er_orsa_result *res, const er_orsa_problem *pb, orsa_ws *ws,
                        double cap, double best, int *idx, double *model, er_rng *rng,
                        int samples)
{
    int t, i;
    best = refit_rounds(res, pb, ws, cap, best, idx, model);
    for (t = 0; t < samples; t++) {
        int k = 0, q, kb;
        double v, eps;
        for (i = 0; i < pb->n; i++)
            if (res->inlier[i])
                idx[k++] = i;
        q = ORSA_LO_SIZE * pb->sample_size;
        if (q > k / 2)
            q = k / 2;
        if (q <= pb->sample_size)
            break;
        for (i = 0; i < q; i++) { /* partial Fisher-Yates */
            int r = i + (int)er_rng_below(rng, (uint32_t)(k - i)), tmp = idx[i];
            idx[i] = idx[r];
            idx[r] = tmp;
        }
        if (!pb->refit(pb->ctx, idx, q, model))
            continue;
        pb->errors(pb->ctx, model, ws->err, ws->side);
        v = best_nfa(ws, cap, best, &kb, &eps);
        if (!(v < best) || kb == 0)
            continue;
        best = v;
        take_model(res, pb, ws, model, eps);
        best = refit_rounds(res, pb, ws, cap, best, idx, model);
    }
    return best;
}

/* Draw k distinct indices among pool[0..np) (partial Fisher-Yates). */
static void draw(int *sample, int k, int *pool, int np, er_rng *rng)
{
    int j;
    for (j = 0; j < k; j++) {
        int r = j + (int)er_rng_below(rng, (uint32_t)(np - j));
        int t = pool[j];
        pool[j] = pool[r];
        pool[r] = t;
        sample[j] = pool[j];
    }
}

int er_orsa(er_orsa_result *res, const er_orsa_problem *pb,
            const er_orsa_params *par, er_error *err)
{
    const int n = pb->n, s = pb->sample_size;
    int *pool = NULL, *inl_pool = NULL, sample[32], *lo_idx = NULL;
    double *models = NULL, *lo_model = NULL;
    orsa_ws ws;
    int it, niter, reserve, refine = 0, ninl_pool = 0, found = 0, total = 0;
    int escape = 0, phase; /* ER_ORSA_CONTINUED: 1 during an escape; its length */
    const double cap = par->precision > 0 ? par->precision : HUGE_VAL;
    const int ransac = par->ransac_threshold > 0;
    double best = HUGE_VAL;
    int r = ER_ERR;

    if (n < s + 1 || s > 32)
        return er_fail(err, ER_ERR, "ORSA: %d data, at least %d needed", n, s + 1);
    if (par->iterations < 1)
        return er_fail(err, ER_ERR, "ORSA: 'iterations' must be >= 1");
    ws_init(&ws, pb);
    pool = malloc((size_t)n * sizeof(int));
    inl_pool = malloc((size_t)n * sizeof(int));
    models = malloc((size_t)pb->max_models * pb->model_size * sizeof(double));
    lo_idx = malloc((size_t)n * sizeof(int));
    lo_model = malloc((size_t)pb->model_size * sizeof(double));
    if (!ws.ok || !pool || !inl_pool || !models || !lo_idx || !lo_model) {
        er_fail(err, ER_ERR_ALLOC, "ORSA: out of memory");
        goto done;
    }
    for (it = 0; it < n; it++)
        pool[it] = it;

    niter = par->iterations;
    reserve = ransac ? 0 : niter / 10;
    niter -= reserve;
    phase = reserve / 2; /* an escape: half a reserve (chess-raw 01 escapes in 500) */
    res->ninliers = 0;
    for (it = 0; it < niter; it++) {
        int nm, j, better = 0;
        total++;
        if (refine)
            draw(sample, s, inl_pool, ninl_pool, par->rng);
        else
            draw(sample, s, pool, n, par->rng);
        nm = pb->fit(pb->ctx, sample, models);
        for (j = 0; j < nm; j++) {
            const double *M = models + j * pb->model_size;
            int k, i;
            double v, eps;
            pb->errors(pb->ctx, M, ws.err, ws.side);
            if (ransac) {
                for (i = 0, k = 0; i < n; i++)
                    k += ws.err[i] <= par->ransac_threshold;
                v = -(double)k; /* more inliers is better */
                eps = par->ransac_threshold;
            } else {
                v = best_nfa(&ws, cap, best, &k, &eps);
            }
            if (k > 0 && v < best) {
                best = v;
                found = better = 1;
                memcpy(res->model, M, (size_t)pb->model_size * sizeof(double));
                res->ninliers = 0;
                for (i = 0; i < n; i++) {
                    float e = ws.err[i] < ORSA_EPS ? ORSA_EPS : ws.err[i];
                    res->inlier[i] = e <= (float)eps; /* the float of the sorted errors */
                    res->ninliers += res->inlier[i];
                }
                res->precision = eps;
                if (!ransac && best < 0 && pb->refit)
                    best = local_opt(res, pb, &ws, cap, best, lo_idx, lo_model, par->rng,
                                     ORSA_LO_SAMPLES);
                if (ransac) {
                    /* adaptive stop, confidence 0.99 (Fischler & Bolles) */
                    double w = (double)k / n, den = log(1 - pow(w, s));
                    if (den < 0) {
                        double need = ceil(log(0.01) / den);
                        if (need < niter)
                            niter = need > it + 1 ? (int)need : it + 1;
                    }
                }
            }
        }
        /* focused sampling: among the inliers of the best meaningful model -
         * at once and on every better one (IPOL's schedule, and the
         * continued one), or for the reserve after the main samples
         * (exhaustive) */
        if (!ransac && found && best < 0 && res->ninliers > s &&
            ((par->schedule != ER_ORSA_EXHAUSTIVE && better) ||
             (it + 1 == niter && reserve > 0))) {
            int i;
            ninl_pool = 0;
            for (i = 0; i < n; i++)
                if (res->inlier[i])
                    inl_pool[ninl_pool++] = i;
            refine = 1;
            if (reserve > 0) {
                niter = it + 1 + reserve; /* the reserve, and no more */
                reserve = 0;
            } else if (escape) {
                /* an escape found a better model: a reserve among its inliers */
                escape = 0;
                niter = it + 1 + phase < par->iterations ? it + 1 + phase : par->iterations;
            }
        }
        /* continued: a focused reserve ends, an escape over all the data
         * begins (the run ends with an escape that found nothing better) */
        if (par->schedule == ER_ORSA_CONTINUED && !ransac && found && best < 0 && phase > 0 &&
            !escape && reserve == 0 && it + 1 == niter && niter < par->iterations) {
            escape = 1;
            refine = 0;
            niter = it + 1 + phase < par->iterations ? it + 1 + phase : par->iterations;
        }
    }
    res->iterations = total;
    res->log10_nfa_sampled = best;
    if (found && !ransac && best < 0 && pb->refit)
        best = local_opt(res, pb, &ws, cap, best, lo_idx, lo_model, par->rng, ORSA_LO_FINAL);
    if (!found) {
        er_fail(err, ER_ERR, "no sample gave a model (degenerate data)");
        goto done;
    }
    if (ransac) {
        /* the NFA of the RANSAC model, for comparison */
        int k;
        double eps;
        pb->errors(pb->ctx, res->model, ws.err, ws.side);
        res->log10_nfa = best_nfa(&ws, par->ransac_threshold, HUGE_VAL, &k, &eps);
    } else {
        res->log10_nfa = best;
    }
    r = ER_OK;
done:
    ws_free(&ws);
    free(pool);
    free(inl_pool);
    free(models);
    free(lo_idx);
    free(lo_model);
    return r;
}
