/* er_orsa.c - see er_orsa.h.  The loop follows Moisan, Moulon, Monasse, IPOL
 * 2016, Algorithm 1: 'iterations' samples, of which the last 10% are drawn
 * among the inliers of the best model once a meaningful one exists. */
#include "er_orsa.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Errors below this are taken as this (identical images give 0 residuals:
 * the log of 0 must not break the NFA). */
#define ORSA_EPS 1e-9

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

typedef struct {
    const er_orsa_problem *pb;
    double *logc_n, *logc_s, loge0;
    float *err;
    unsigned char *side;
    err_idx *buf;
} orsa_ws;

/* Best NFA of a model whose errors are in ws->err: returns log10 NFA, sets
 * *k (inlier count) and *eps (threshold). */
static double best_nfa(orsa_ws *ws, double cap, int *kbest, double *eps)
{
    const er_orsa_problem *pb = ws->pb;
    int i, m = 0, k, s = pb->sample_size;
    double best = HUGE_VAL;
    const double lim[2] = {fmin(cap, pow(10, -pb->logalpha0[0])),
                           fmin(cap, pow(10, -pb->logalpha0[1]))};
    for (i = 0; i < pb->n; i++) {
        double e = ws->err[i] < ORSA_EPS ? ORSA_EPS : ws->err[i];
        /* only errors with alpha0 e < 1 can lower the NFA */
        if (e < lim[ws->side[i]]) {
            ws->buf[m].e = (float)e;
            ws->buf[m].i = i;
            m++;
        }
    }
    sort_errors(ws->buf, m);
    *kbest = 0;
    *eps = 0;
    for (k = s + 1; k <= m; k++) {
        const err_idx *b = &ws->buf[k - 1];
        double la = pb->logalpha0[ws->side[b->i]] + log10((double)b->e);
        double v = ws->loge0 + ws->logc_n[k] + ws->logc_s[k] + (k - s) * la;
        if (v < best) {
            best = v;
            *kbest = k;
            *eps = b->e;
        }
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
    int *pool = NULL, *inl_pool = NULL, sample[32];
    double *models = NULL;
    orsa_ws ws;
    int it, niter, reserve, refine = 0, ninl_pool = 0, found = 0, total = 0;
    const double cap = par->precision > 0 ? par->precision : HUGE_VAL;
    const int ransac = par->ransac_threshold > 0;
    double best = HUGE_VAL;
    int r = ER_ERR;

    if (n < s + 1 || s > 32)
        return er_fail(err, ER_ERR, "ORSA: %d data, at least %d needed", n, s + 1);
    if (par->iterations < 1)
        return er_fail(err, ER_ERR, "ORSA: 'iterations' must be >= 1");
    memset(&ws, 0, sizeof ws);
    ws.pb = pb;
    ws.logc_n = malloc((size_t)(n + 1) * sizeof(double));
    ws.logc_s = malloc((size_t)(n + 1) * sizeof(double));
    ws.err = malloc((size_t)n * sizeof(float));
    ws.side = malloc((size_t)n);
    ws.buf = malloc((size_t)n * sizeof(err_idx));
    pool = malloc((size_t)n * sizeof(int));
    inl_pool = malloc((size_t)n * sizeof(int));
    models = malloc((size_t)pb->max_models * pb->model_size * sizeof(double));
    if (!ws.logc_n || !ws.logc_s || !ws.err || !ws.side || !ws.buf || !pool ||
        !inl_pool || !models) {
        er_fail(err, ER_ERR_ALLOC, "ORSA: out of memory");
        goto done;
    }
    log_combi(ws.logc_n, ws.logc_s, n, s);
    ws.loge0 = log10((double)pb->max_models * (n - s));
    for (it = 0; it < n; it++)
        pool[it] = it;

    niter = par->iterations;
    reserve = ransac ? 0 : niter / 10;
    niter -= reserve;
    res->ninliers = 0;
    for (it = 0; it < niter; it++) {
        int nm, j;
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
                v = best_nfa(&ws, cap, &k, &eps);
            }
            if (k > 0 && v < best) {
                best = v;
                found = 1;
                memcpy(res->model, M, (size_t)pb->model_size * sizeof(double));
                res->ninliers = 0;
                for (i = 0; i < n; i++) {
                    double e = ws.err[i] < ORSA_EPS ? ORSA_EPS : ws.err[i];
                    res->inlier[i] = e <= eps;
                    res->ninliers += res->inlier[i];
                }
                res->precision = eps;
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
        /* last 10%: sample among the inliers of the best meaningful model */
        if (it + 1 == niter && reserve > 0 && found && best < 0 &&
            res->ninliers > s) {
            int i;
            ninl_pool = 0;
            for (i = 0; i < n; i++)
                if (res->inlier[i])
                    inl_pool[ninl_pool++] = i;
            refine = 1;
            niter = reserve;
            reserve = 0;
            it = -1;
        }
    }
    res->iterations = total;
    if (!found) {
        er_fail(err, ER_ERR, "no sample gave a model (degenerate data)");
        goto done;
    }
    if (ransac) {
        /* the NFA of the RANSAC model, for comparison */
        int k;
        double eps;
        pb->errors(pb->ctx, res->model, ws.err, ws.side);
        res->log10_nfa = best_nfa(&ws, par->ransac_threshold, &k, &eps);
    } else {
        res->log10_nfa = best;
    }
    r = ER_OK;
done:
    free(ws.logc_n);
    free(ws.logc_s);
    free(ws.err);
    free(ws.side);
    free(ws.buf);
    free(pool);
    free(inl_pool);
    free(models);
    return r;
}
