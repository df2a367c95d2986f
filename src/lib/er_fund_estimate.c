/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_fund_estimate.c - see er_fund_estimate.h */
#include "er_fund_estimate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "er_fund_robust.h"
#include "er_fundamental.h"
#include "er_homography.h"
#include "er_lens.h"
#include "er_linalg.h"
#include "er_orsa.h"
#include "er_rng.h"

void er_fund_params_default(er_fund_params *p)
{
    p->iterations = 10000;
    p->schedule = ER_ORSA_CONTINUED;
    p->precision = 0;
    p->ransac_threshold = 0;
    p->seed = 42;
    p->refine = NULL; /* measured: no gain on gt-warped (src/README.txt) */
    p->check_degenerate = 1;
    p->degenerate_fraction = 0.9;
    p->distortion = ER_DISTORTION_NONE;
    p->robust = 1; /* measured on gt-warped against its corrected truth
                      (demo/epirect/truth.py): 0.025 / 0.033 px against 0.027 /
                      0.049 for the 8-point refit, the same for every seed */
}

/* ---- the F problem for ORSA: 7-point samples, max of the two distances */
typedef struct {
    const er_match *m;  /* distinct matches, pixels */
    int n;
} fprob;

static int f_fit(void *ctx, const int *sample, double *models)
{
    fprob *p = ctx;
    er_match s[7];
    er_match_gather(s, p->m, sample, 7);
    return er_fund_7point(models, s); /* normalizes the sample itself */
}

static int f_refit(void *ctx, const int *idx, int k, double *model)
{
    fprob *p = ctx;
    er_match *s = malloc((size_t)k * sizeof *s);
    int i, ok;
    if (!s)
        return 0;
    for (i = 0; i < k; i++)
        s[i] = p->m[idx[i]];
    ok = er_fund_8point(model, s, k, 1, NULL) == ER_OK;
    free(s);
    return ok;
}

/* The larger of the two point-to-epipolar-line distances (er_fund_distances
 * in single precision, the inner loop of ORSA): |x1^T F x0| over the
 * smaller of the norms of the first two coordinates of F x0 and F^T x1. */
static void f_errors(void *ctx, const double *F, float *err, unsigned char *side)
{
    fprob *p = ctx;
    int i;
    for (i = 0; i < p->n; i++) {
        const er_match *m = &p->m[i];
        double l1[3], l0[2], r = fabs(er_fund_lines(l1, l0, F, m));
        double n1 = l1[0] * l1[0] + l1[1] * l1[1], n0 = l0[0] * l0[0] + l0[1] * l0[1];
        double nmin = n0 < n1 ? n0 : n1;
        side[i] = n0 < n1 ? 0 : 1; /* the distance is larger in image 0 */
        err[i] = nmin > 0 ? (float)(r / sqrt(nmin)) : HUGE_VALF;
    }
}

/* Order of matches by key: ER_KEY_ALL (x0, y0, x1, y1), ER_KEY_P0 (x0, y0)
 * or ER_KEY_P1 (x1, y1); ties by index, so that the order is total. */
enum { ER_KEY_ALL, ER_KEY_P0, ER_KEY_P1 };

static int cmp_match(int a, int b, const er_match *m, int key)
{
    const er_match *p = &m[a], *q = &m[b];
    if (key != ER_KEY_P1) {
        if (p->x0 != q->x0) return p->x0 < q->x0 ? -1 : 1;
        if (p->y0 != q->y0) return p->y0 < q->y0 ? -1 : 1;
    }
    if (key != ER_KEY_P0) {
        if (p->x1 != q->x1) return p->x1 < q->x1 ? -1 : 1;
        if (p->y1 != q->y1) return p->y1 < q->y1 ? -1 : 1;
    }
    return a - b;
}

/* qsort has no context argument: a small merge sort of indices instead. */
static void sort_idx(int *idx, int *tmp, int n, const er_match *m, int key)
{
    int h, i, j, k;
    if (n < 2)
        return;
    h = n / 2;
    sort_idx(idx, tmp, h, m, key);
    sort_idx(idx + h, tmp, n - h, m, key);
    for (i = 0, j = h, k = 0; i < h || j < n;)
        tmp[k++] = (j >= n || (i < h && cmp_match(idx[i], idx[j], m, key) <= 0))
                       ? idx[i++] : idx[j++];
    memcpy(idx, tmp, (size_t)n * sizeof *idx);
}

/* Standard deviations along the principal axes of points (stride 4). */
static void spread(double *smin, double *smax, const double *x, int n)
{
    double cx = 0, cy = 0, sxx = 0, syy = 0, sxy = 0, tr, det, disc;
    int i;
    for (i = 0; i < n; i++) {
        cx += x[4 * i];
        cy += x[4 * i + 1];
    }
    cx /= n;
    cy /= n;
    for (i = 0; i < n; i++) {
        double dx = x[4 * i] - cx, dy = x[4 * i + 1] - cy;
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    sxx /= n;
    syy /= n;
    sxy /= n;
    tr = sxx + syy;
    det = sxx * syy - sxy * sxy;
    disc = sqrt(fmax(0, tr * tr / 4 - det));
    *smax = sqrt(fmax(0, tr / 2 + disc));
    *smin = sqrt(fmax(0, tr / 2 - disc));
}

/* The work of er_fund_estimate, stage by stage (IPOL 2016.147's pipeline:
 * checks, ORSA, refit; then what real matches need: duplicates and
 * ambiguous matches, degeneracy). */
/* What a match is to the pipeline (fund_work.kind). */
enum { KIND_DUPLICATE = 0, KIND_KEPT = 1, KIND_AMBIGUOUS = 2 };

typedef struct {
    const er_match *m;
    int n;
    unsigned char *kind; /* per match: KIND_DUPLICATE, KIND_KEPT, KIND_AMBIGUOUS */
    int *idx, *scratch;
    er_match *d;         /* the kept matches ... */
    int *orig, nd;       /* ... and their indices in m */
    unsigned char *din;  /* ORSA's flags over d */
    er_match *inl;       /* the inliers */
    int k;
    int w0, h0;          /* size of image 0 */
    er_rng rng;
} fund_work;

/* Duplicates fake consensus: the first occurrence of each match is kept.  A
 * point matched to several distinct points of the other image: at most one
 * of these matches is right, and a model whose epipole falls on the point
 * fits them all exactly: all are set aside (KIND_AMBIGUOUS). */
static int stage_classify(fund_work *w, er_fund_result *res, er_error *err)
{
    const er_match *m = w->m;
    int i, k, n = w->n;
    for (i = 0; i < n; i++)
        w->idx[i] = i;
    sort_idx(w->idx, w->scratch, n, m, ER_KEY_ALL);
    for (i = 0; i < n; i++)
        w->kind[i] = KIND_KEPT;
    for (i = 1; i < n; i++) {
        const er_match *a = &m[w->idx[i]], *b = &m[w->idx[i - 1]];
        if (a->x0 == b->x0 && a->y0 == b->y0 && a->x1 == b->x1 && a->y1 == b->y1)
            w->kind[w->idx[i]] = KIND_DUPLICATE;
    }
    for (k = 0; k < 2; k++) {
        int j = 0;
        for (i = 0; i < n; i++)
            if (w->kind[i] != KIND_DUPLICATE)
                w->idx[j++] = i;
        sort_idx(w->idx, w->scratch, j, m, k ? ER_KEY_P1 : ER_KEY_P0);
        for (i = 0; i + 1 < j; i++)
            if (k ? m[w->idx[i]].x1 == m[w->idx[i + 1]].x1 && m[w->idx[i]].y1 == m[w->idx[i + 1]].y1
                  : m[w->idx[i]].x0 == m[w->idx[i + 1]].x0 && m[w->idx[i]].y0 == m[w->idx[i + 1]].y0)
                w->kind[w->idx[i]] = w->kind[w->idx[i + 1]] = KIND_AMBIGUOUS;
    }
    for (i = 0; i < n; i++) {
        if (w->kind[i] == KIND_KEPT) {
            w->orig[w->nd] = i;
            w->d[w->nd++] = m[i];
        } else if (w->kind[i] == KIND_AMBIGUOUS) {
            res->n_ambiguous++;
        }
    }
    res->n_distinct = w->nd + res->n_ambiguous;
    if (w->nd >= 8)
        return ER_OK;
    if (res->n_ambiguous)
        return er_fail(err, ER_ERR, "only %d distinct unambiguous matches (%d more pair one "
                       "point with several): at least 8 are needed", w->nd, res->n_ambiguous);
    return er_fail(err, ER_ERR, "only %d distinct matches: at least 8 are needed", w->nd);
}

/* All matches on a line of one image: F is not determined. */
static int stage_spread(const fund_work *w, er_error *err)
{
    double smin, smax;
    int k;
    for (k = 0; k < 2; k++) {
        spread(&smin, &smax, k ? &w->d[0].x1 : &w->d[0].x0, w->nd);
        if (smin < 0.5 || smin < 0.01 * smax)
            return er_fail(err, ER_ERR, "degenerate configuration: all matches lie on a "
                           "line in image %d, F is not determined", k);
    }
    return ER_OK;
}

/* The ORSA problem of F on the matches of fp: 7-point samples (up to 3
 * models), the larger of the two epipolar distances. */
static void orsa_problem(er_orsa_problem *pb, fprob *fp, int w0, int h0, int w1, int h1)
{
    pb->n = fp->n;
    pb->sample_size = 7;
    pb->max_models = 3;
    pb->model_size = 9;
    /* alpha0 = 2 D / A: probability that a uniform point of the image is
     * within distance 1 of a line (D diagonal, A area) */
    pb->logalpha0[0] = log10(2.0 * hypot(w0, h0) / ((double)w0 * h0));
    pb->logalpha0[1] = log10(2.0 * hypot(w1, h1) / ((double)w1 * h1));
    pb->fit = f_fit;
    pb->errors = f_errors;
    pb->refit = f_refit;
    pb->ctx = fp;
}

/* ORSA (or RANSAC) with the 7-point solver; its inliers into w->inl. */
static int stage_orsa(fund_work *w, er_fund_result *res, unsigned char *inlier, int w0, int h0,
                      int w1, int h1, const er_fund_params *p, er_error *err)
{
    fprob fp;
    er_orsa_problem pb;
    er_orsa_params op;
    er_orsa_result orr;
    int i;
    memset(&fp, 0, sizeof fp);
    fp.m = w->d;
    fp.n = w->nd;
    orsa_problem(&pb, &fp, w0, h0, w1, h1);
    op.iterations = p->iterations;
    op.schedule = p->schedule;
    op.precision = p->precision;
    op.ransac_threshold = p->ransac_threshold;
    op.rng = &w->rng;
    orr.model = res->F;
    orr.inlier = w->din;
    if (er_orsa(&orr, &pb, &op, err) != ER_OK) {
        if (err && err->code == ER_ERR)
            er_fail(err, ER_ERR, "degenerate configuration: no 7 matches determine "
                    "a fundamental matrix (identical images or no camera motion?)");
        return ER_ERR;
    }
    res->iterations = orr.iterations;
    res->log10_nfa = orr.log10_nfa;
    res->log10_nfa_sampled = orr.log10_nfa_sampled;
    res->precision = orr.precision;
    if (p->ransac_threshold <= 0 && !(orr.log10_nfa < 0))
        return er_fail(err, ER_ERR, "no meaningful fundamental matrix (best log10 NFA = %.1f)",
                       orr.log10_nfa);
    for (i = 0, w->k = 0; i < w->nd; i++)
        if (w->din[i]) {
            w->inl[w->k++] = w->d[i];
            inlier[w->orig[i]] = 1;
        }
    res->ninliers = w->k;
    if (w->k < 8)
        return er_fail(err, ER_ERR, "only %d inliers: at least 8 are needed", w->k);
    return ER_OK;
}

/* The robust fit (p->robust) or only the uncertainty of F (iterations 0)
 * over the distinct matches within ER_FUND_ROBUST_GATE times ORSA's
 * threshold of the starting F: the Cauchy loss keeps an influence r / (1 +
 * (r/c)^2) at any distance, and the gross outliers far from every line,
 * 60% of the matches in tests/test_orsa.c, would add up; the matches just
 * beyond the threshold, which a hard refit ignores, count with their
 * weight. */
#define ER_FUND_ROBUST_GATE 3.0

/* The matches of a robust fit: keep[i] (with its inlier flag into gin)
 * for every inlier and every match whose test[i] lies within gate pixels
 * of F in both images (test: keep itself, or keep undistorted).  Returns
 * their number. */
static int gate_matches(er_match *g, unsigned char *gin, const er_match *keep,
                        const er_match *test, const unsigned char *inlier, int n,
                        const double *F, double gate)
{
    int i, ng = 0;
    for (i = 0; i < n; i++) {
        double d0, d1;
        er_fund_distances(&d0, &d1, F, &test[i]);
        if (inlier[i] || (d0 <= gate && d1 <= gate)) {
            g[ng] = keep[i];
            gin[ng++] = inlier[i];
        }
    }
    return ng;
}
static int robust_fit(fund_work *w, er_fund_result *res, const er_fund_params *p,
                      er_error *err)
{
    er_fund_robust_params rp;
    er_fund_robust_result rr;
    er_match *g = malloc((size_t)w->nd * sizeof *g);
    unsigned char *gin = malloc((size_t)w->nd);
    double gate = ER_FUND_ROBUST_GATE * res->precision;
    int ng, r;
    if (!g || !gin) {
        free(g);
        free(gin);
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    }
    ng = gate_matches(g, gin, w->d, w->d, w->din, w->nd, res->F, gate);
    er_fund_robust_params_default(&rp);
    if (!p->robust)
        rp.iterations = 0;
    {
        const er_fund_robust_data data = {g, ng, gin, w->w0, w->h0, NULL, 0};
        r = er_fund_robust(res->F, &rr, &data, &rp, err);
    }
    free(g);
    free(gin);
    if (r != ER_OK)
        return r;
    res->sigma = rr.sigma;
    res->rows_std_rms = rr.rows_std_rms;
    res->rows_std_corner = rr.rows_std_corner;
    return ER_OK;
}

/* Refit on all inliers: normalized 8-point, the optional Sampson
 * refinement, then the robust fit. */
static int stage_refit(fund_work *w, er_fund_result *res, const er_fund_params *p,
                       er_error *err)
{
    double F8[9];
    if (er_fund_8point(F8, w->inl, w->k, 1, err) != ER_OK)
        return ER_ERR;
    memcpy(res->F, F8, sizeof F8);
    if (p->refine && p->refine(res->F, w->inl, w->k, err) != ER_OK)
        return ER_ERR;
    return robust_fit(w, res, p, err);
}

/* The ambiguous matches, set aside, classified by the final F: the best of
 * each group (smallest error, below the ORSA threshold), whose points no
 * inlier uses yet, joins the inliers. */
static int stage_readmit(fund_work *w, er_fund_result *res, unsigned char *inlier,
                         er_error *err)
{
    const er_match *m = w->m;
    int na = 0, a, b, i, n = w->n;
    int *amb;
    double *ae;
    if (res->n_ambiguous == 0)
        return ER_OK;
    amb = malloc((size_t)n * sizeof *amb);
    ae = malloc((size_t)n * sizeof *ae);
    if (!amb || !ae) {
        free(amb);
        free(ae);
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    }
    for (i = 0; i < n; i++)
        if (w->kind[i] == KIND_AMBIGUOUS) {
            double d0, d1;
            er_fund_distances(&d0, &d1, res->F, &m[i]);
            amb[na] = i;
            ae[na++] = d0 > d1 ? d0 : d1;
        }
    for (a = 1; a < na; a++) { /* by increasing error */
        int ia = amb[a];
        double ea = ae[a];
        for (b = a; b > 0 && ae[b - 1] > ea; b--) {
            amb[b] = amb[b - 1];
            ae[b] = ae[b - 1];
        }
        amb[b] = ia;
        ae[b] = ea;
    }
    for (a = 0; a < na && ae[a] <= res->precision; a++) {
        const er_match *c = &m[amb[a]];
        int used = 0;
        for (i = 0; i < n && !used; i++)
            used = inlier[i] && ((m[i].x0 == c->x0 && m[i].y0 == c->y0) ||
                                 (m[i].x1 == c->x1 && m[i].y1 == c->y1));
        if (!used) {
            inlier[amb[a]] = 1;
            w->inl[w->k++] = *c;
        }
    }
    res->ninliers = w->k;
    free(amb);
    free(ae);
    return ER_OK;
}

/* RMS and max of the larger of the two epipolar distances of the inliers. */
static void stage_errors(const fund_work *w, er_fund_result *res)
{
    double s2 = 0, mx = 0;
    int i;
    for (i = 0; i < w->k; i++) {
        double d0, d1, e;
        er_fund_distances(&d0, &d1, res->F, &w->inl[i]);
        e = d0 > d1 ? d0 : d1;
        s2 += e * e;
        if (e > mx)
            mx = e;
    }
    res->rms_error = sqrt(s2 / w->k);
    res->max_error = mx;
}

/* The NFA of the output F over every distinct match (kind 1 and 2), the
 * IPOL reference's way of counting (it keeps the ambiguous matches). */
static int stage_final_nfa(fund_work *w, er_fund_result *res, int w0, int h0, int w1, int h1,
                           er_error *err)
{
    fprob fp;
    er_orsa_problem pb;
    er_match *all = malloc((size_t)w->n * sizeof *all);
    int i, k = 0, r;
    if (!all)
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    for (i = 0; i < w->n; i++)
        if (w->kind[i] != KIND_DUPLICATE)
            all[k++] = w->m[i];
    fp.m = all;
    fp.n = k;
    orsa_problem(&pb, &fp, w0, h0, w1, h1);
    {
        er_orsa_result ev;
        r = er_orsa_evaluate(&ev, &pb, res->F, 0, err);
        res->final_log10_nfa = ev.log10_nfa;
        res->final_inliers = ev.ninliers;
        res->final_precision = ev.precision;
    }
    free(all);
    return r;
}

/* Planar scene or pure rotation: one homography explains the inliers. */
static int stage_degeneracy(fund_work *w, er_fund_result *res, const er_fund_params *p,
                            er_error *err)
{
    double H[9], t = fmax(2 * res->precision, 1.0);
    int c = er_homog_ransac(H, w->inl, w->k, t, 500, &w->rng);
    res->homography_fraction = (double)c / w->k;
    if (p->check_degenerate && res->homography_fraction >= p->degenerate_fraction)
        return er_fail(err, ER_ERR, "degenerate configuration: %d of the %d inliers "
                       "(%.0f%%) fit one homography within %.2f px (planar scene or "
                       "pure rotation), F is not determined", c, w->k,
                       100 * res->homography_fraction, t);
    return ER_OK;
}

/* The pinhole pipeline on matches already checked (undistorted ones may lie
 * outside the images). */
static int estimate(er_fund_result *res, unsigned char *inlier,
                    const er_match *m, int n, int w0, int h0, int w1, int h1,
                    const er_fund_params *p, er_error *err)
{
    fund_work w;
    int r = ER_ERR;
    memset(res, 0, sizeof *res);
    memset(&w, 0, sizeof w);
    if (n > 0)
        memset(inlier, 0, (size_t)n);
    if (n < 8)
        return er_fail(err, ER_ERR, "only %d matches: at least 8 distinct matches are needed", n);
    w.m = m;
    w.n = n;
    w.w0 = w0;
    w.h0 = h0;
    w.kind = malloc((size_t)n);
    w.idx = malloc((size_t)n * sizeof *w.idx);
    w.scratch = malloc((size_t)n * sizeof *w.scratch);
    w.orig = malloc((size_t)n * sizeof *w.orig);
    w.d = malloc((size_t)n * sizeof *w.d);
    w.din = malloc((size_t)n);
    w.inl = malloc((size_t)n * sizeof *w.inl);
    if (!w.kind || !w.idx || !w.scratch || !w.orig || !w.d || !w.din || !w.inl) {
        er_fail(err, ER_ERR_ALLOC, "out of memory");
        goto done;
    }
    er_rng_seed(&w.rng, p->seed);
    if (stage_classify(&w, res, err) != ER_OK || stage_spread(&w, err) != ER_OK ||
        stage_orsa(&w, res, inlier, w0, h0, w1, h1, p, err) != ER_OK ||
        stage_refit(&w, res, p, err) != ER_OK || stage_readmit(&w, res, inlier, err) != ER_OK)
        goto done;
    stage_errors(&w, res);
    if (stage_final_nfa(&w, res, w0, h0, w1, h1, err) != ER_OK ||
        stage_degeneracy(&w, res, p, err) != ER_OK)
        goto done;
    if (!er_fund_epipoles(res->e0, res->e1, res->F)) {
        er_fail(err, ER_ERR, "cannot compute the epipoles");
        goto done;
    }
    r = ER_OK;
done:
    if (r != ER_OK && n > 0)
        memset(inlier, 0, (size_t)n);
    free(w.kind);
    free(w.idx);
    free(w.scratch);
    free(w.orig);
    free(w.d);
    free(w.din);
    free(w.inl);
    return r;
}

/* ---- lens distortion estimated with F (er_lens.h) ----------------------- */

/* The matches undistorted by a lens per image. */
static void undistort_all(er_match *u, const er_match *m, int n, const er_lens *L0,
                          const er_lens *L1)
{
    int i;
    for (i = 0; i < n; i++) {
        er_lens_undistort(&u[i].x0, &u[i].y0, L0, m[i].x0, m[i].y0);
        er_lens_undistort(&u[i].x1, &u[i].y1, L1, m[i].x1, m[i].y1);
    }
}

typedef struct {
    const er_match *m;      /* all the matches */
    int n;
    const unsigned char *inl; /* the pinhole inliers */
    er_match *u, *ui;       /* scratch: n undistorted, and their inliers */
    unsigned char *set, *prev; /* scratch: a set; the last evaluation's inliers */
    unsigned char *at0, *atbest; /* scratch: the inliers at lambda 0, at the best */
    float *e;               /* scratch: n errors */
    unsigned char *side;
    int w0, h0, w1, h1, evaluations, have_prev;
    double fixed[2];        /* the per-image search: the other image's lambda */
    int which;              /* -1: one lambda for both; 0, 1: this image's */
} lens_search;

/* The search's scratch freed (with_u: ls->u too). */
static void lens_search_free(lens_search *ls, int with_u)
{
    if (with_u)
        free(ls->u);
    free(ls->ui);
    free(ls->set);
    free(ls->prev);
    free(ls->side);
    free(ls->e);
    free(ls->at0);
    free(ls->atbest);
}

/* The local optimisation of one lambda from a set of matches (flags over
 * ls->u, undistorted): the 8-point F of the set, then the robust fit
 * (er_fund_robust.h) over every undistorted match from it, the set's flags
 * its starting inliers (the fit follows the basin that the set defines,
 * where an 8-point fit of a set with outliers does not); then
 * ER_LENS_ROUNDS rounds of the 8-point F of the inliers of the best cut,
 * judged by ORSA's criterion.  Returns the best log10 NFA; its inliers into
 * out (flags). */
#define ER_LENS_ROUNDS 4
static double lens_local(lens_search *ls, const unsigned char *set, unsigned char *out,
                         const er_orsa_problem *pb, fprob *fp)
{
    er_orsa_result ev;
    er_fund_robust_params rp;
    er_fund_robust_result rr;
    double F[9], nfa, best = HUGE_VAL;
    int i, k = 0, round;
    for (i = 0; i < ls->n; i++)
        if (set[i])
            ls->ui[k++] = ls->u[i];
    if (er_fund_8point(F, ls->ui, k, 1, NULL) != ER_OK)
        return HUGE_VAL;
    er_fund_robust_params_default(&rp);
    {
        const er_fund_robust_data data = {ls->u, ls->n, set, ls->w0, ls->h0, NULL, 0};
        double Fr[9];
        memcpy(Fr, F, sizeof Fr);
        if (er_fund_robust(Fr, &rr, &data, &rp, NULL) == ER_OK)
            memcpy(F, Fr, sizeof F);
    }
    for (round = 0; round < ER_LENS_ROUNDS; round++) {
        if (er_orsa_evaluate(&ev, pb, F, 0, NULL) != ER_OK || ev.ninliers < 8)
            break;
        nfa = ev.log10_nfa;
        if (!(nfa < best - 1e-9))
            break;
        best = nfa;
        f_errors(fp, F, ls->e, ls->side);
        for (i = 0, k = 0; i < ls->n; i++) {
            out[i] = ls->e[i] <= ev.precision;
            if (out[i])
                ls->ui[k++] = ls->u[i];
        }
        if (er_fund_8point(F, ls->ui, k, 1, NULL) != ER_OK)
            break;
    }
    return best;
}

/* log10 NFA of lambda: the better of two local optimisations
 * (lens_local), from the loose pinhole set (the matches within
 * ER_LENS_LOOSE_PX of the pinhole F: the distortion puts the good matches of
 * the periphery there) and from the inliers of the previous evaluation (a
 * continuation: the search's neighbouring lambdas share their basin). */
#define ER_LENS_LOOSE_PX 4.0
static double lens_nfa(double lambda, void *ctx)
{
    lens_search *ls = ctx;
    er_lens L0, L1;
    er_orsa_problem pb;
    fprob fp;
    double nfa, nfa2;
    er_lens_init(&L0, ls->w0, ls->h0, ls->which == 1 ? ls->fixed[0] : lambda);
    er_lens_init(&L1, ls->w1, ls->h1, ls->which == 0 ? ls->fixed[1] : lambda);
    undistort_all(ls->u, ls->m, ls->n, &L0, &L1);
    ls->evaluations++;
    fp.m = ls->u;
    fp.n = ls->n;
    orsa_problem(&pb, &fp, ls->w0, ls->h0, ls->w1, ls->h1);
    nfa = lens_local(ls, ls->inl, ls->set, &pb, &fp);
    if (ls->have_prev) {
        nfa2 = lens_local(ls, ls->prev, ls->prev, &pb, &fp);
        if (nfa2 < nfa) {
            nfa = nfa2;
            memcpy(ls->set, ls->prev, (size_t)ls->n);
        }
    }
    if (nfa < HUGE_VAL) {
        memcpy(ls->prev, ls->set, (size_t)ls->n);
        ls->have_prev = 1;
    }
    return nfa;
}

/* The shared lambda's search, after lambda 0 (its log10 NFA nfa0; ls->prev
 * its inliers): the grid of ER_LENS_GRID steps walked from 0 outwards, each
 * side continuing from its neighbour (lens_nfa), then golden section
 * around the best from the best's inliers.  Returns the best lambda (0 if
 * none beats nfa0), its log10 NFA into *nfa1. */
static double search_shared(lens_search *ls, double nfa0, double *nfa1)
{
    const size_t n = (size_t)ls->n;
    const double step = 2 * ER_LENS_LAMBDA_MAX / ER_LENS_GRID;
    double lambda = 0, v;
    int side, j;
    memcpy(ls->at0, ls->prev, n);
    memcpy(ls->atbest, ls->prev, n);
    *nfa1 = nfa0;
    for (side = -1; side <= 1; side += 2) {
        memcpy(ls->prev, ls->at0, n);
        for (j = 1; j <= ER_LENS_GRID / 2; j++) {
            v = lens_nfa(side * j * step, ls);
            if (v < *nfa1) {
                *nfa1 = v;
                lambda = side * j * step;
                memcpy(ls->atbest, ls->prev, n);
            }
        }
    }
    memcpy(ls->prev, ls->atbest, n);
    {
        const er_minimize_search around = {lambda, lambda - step, lambda + step, 2, 0, 8};
        double l2 = er_minimize_1d(lens_nfa, ls, &around, &v);
        if (v < *nfa1) {
            *nfa1 = v;
            lambda = l2;
        }
    }
    return lambda;
}

/* The lenses and F refined together (er_fund_robust.h with lens_free):
 * the robust fit over the matches within ER_FUND_ROBUST_GATE x the
 * precision of F (r: its estimate from the matches undistorted by L0, L1;
 * inlier: its inliers), one lambda when L0 and L1 share theirs, else one
 * per image; then F estimated again (estimate, its inliers into inlier)
 * from the matches undistorted by the refined lenses.  The search judges
 * lambda by the NFA, a count whose value hardly moves over a range of
 * lambdas when the matches leave part of the image bare (measured on the
 * raw chessboard rig: 1 order between -0.05 and -0.15); the fit's cost has
 * one minimum there, reached from 0 as from the search's value.  Nothing
 * changes when the fit or the estimate fails (u: scratch). */
static void refine_lenses(er_fund_result *r, unsigned char *inlier, er_lens *L0, er_lens *L1,
                          er_match *u, const er_match *m, int n, int w0, int h0, int w1,
                          int h1, const er_fund_params *p)
{
    er_fund_robust_params rp;
    er_fund_robust_result rr;
    er_fund_result r3;
    er_match *g = malloc((size_t)n * sizeof *g);
    unsigned char *gin = malloc((size_t)n), *in3 = malloc((size_t)n);
    const double gate = ER_FUND_ROBUST_GATE * r->precision;
    double F[9];
    er_lens L[2], N0, N1;
    int ng;
    if (!g || !gin || !in3)
        goto done;
    undistort_all(u, m, n, L0, L1);
    ng = gate_matches(g, gin, m, u, inlier, n, r->F, gate);
    L[0] = *L0;
    L[1] = *L1;
    memcpy(F, r->F, sizeof F);
    er_fund_robust_params_default(&rp);
    {
        const er_fund_robust_data data = {g, ng, gin, w0, h0, L,
                                          L0->lambda == L1->lambda ? 1 : 2};
        if (er_fund_robust(F, &rr, &data, &rp, NULL) != ER_OK ||
            !(fabs(rr.lambda[0]) < ER_LENS_LAMBDA_MAX && fabs(rr.lambda[1]) < ER_LENS_LAMBDA_MAX))
            goto done;
    }
    er_lens_init(&N0, w0, h0, rr.lambda[0]);
    er_lens_init(&N1, w1, h1, rr.lambda[1]);
    undistort_all(u, m, n, &N0, &N1);
    if (estimate(&r3, in3, u, n, w0, h0, w1, h1, p, NULL) != ER_OK)
        goto done;
    *r = r3;
    memcpy(inlier, in3, (size_t)n);
    *L0 = N0;
    *L1 = N1;
done:
    free(g);
    free(gin);
    free(in3);
}

int er_fund_estimate(er_fund_result *res, unsigned char *inlier, const er_fund_data *d,
                     const er_fund_params *p, er_error *err)
{
    const er_match *m = d->m;
    const int n = d->n, w0 = d->w0, h0 = d->h0, w1 = d->w1, h1 = d->h1;
    lens_search ls;
    unsigned char *loose;
    double lambda, nfa0, nfa1, nfa_each, lam[2];
    int tests_shared;
    er_lens L0, L1;
    er_match *u;
    int r, bad = er_matches_check(m, n, w0, h0, w1, h1);
    if (n > ER_FUND_MAX_MATCHES) {
        memset(res, 0, sizeof *res);
        memset(inlier, 0, (size_t)n);
        return er_fail(err, ER_ERR, "%d matches: more than %d, the most ORSA takes (its cost "
                       "grows with their number); keep fewer (sift_match --ratio 0.6 or "
                       "--max-pixels)", n, ER_FUND_MAX_MATCHES);
    }
    if (bad >= 0) {
        memset(res, 0, sizeof *res);
        if (n > 0)
            memset(inlier, 0, (size_t)n);
        return er_fail(err, ER_ERR, "match %d is outside the images or not finite", bad + 1);
    }
    r = estimate(res, inlier, m, n, w0, h0, w1, h1, p, err);
    er_lens_init(&res->lens[0], w0, h0, 0);
    er_lens_init(&res->lens[1], w1, h1, 0);
    if (r != ER_OK || p->distortion == ER_DISTORTION_NONE)
        return r;
    /* the shared lambda of the best NFA, from the pinhole inliers: a grid
     * over [-ER_LENS_LAMBDA_MAX, ER_LENS_LAMBDA_MAX], then golden section */
    memset(&ls, 0, sizeof ls);
    ls.m = m;
    ls.n = n;
    loose = malloc((size_t)n);
    if (!loose)
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    {
        int i;
        for (i = 0; i < n; i++) {
            double d0, d1;
            er_fund_distances(&d0, &d1, res->F, &m[i]);
            loose[i] = inlier[i] || fmax(d0, d1) <= ER_LENS_LOOSE_PX;
        }
    }
    ls.inl = loose;
    ls.w0 = w0;
    ls.h0 = h0;
    ls.w1 = w1;
    ls.h1 = h1;
    ls.u = malloc((size_t)n * sizeof *ls.u);
    ls.ui = malloc((size_t)n * sizeof *ls.ui);
    ls.set = malloc((size_t)n);
    ls.prev = malloc((size_t)n);
    ls.side = malloc((size_t)n);
    ls.e = malloc((size_t)n * sizeof *ls.e);
    ls.at0 = malloc((size_t)n);
    ls.atbest = malloc((size_t)n);
    if (!ls.u || !ls.ui || !ls.set || !ls.prev || !ls.side || !ls.e || !ls.at0 || !ls.atbest) {
        lens_search_free(&ls, 1);
        free(loose);
        return er_fail(err, ER_ERR_ALLOC, "out of memory");
    }
    ls.which = -1;
    memcpy(ls.prev, loose, (size_t)n); /* defined even when lambda 0 fails */
    nfa0 = lens_nfa(0, &ls);
    lambda = search_shared(&ls, nfa0, &nfa1);
    lam[0] = lam[1] = lambda;
    tests_shared = ls.evaluations;
    nfa_each = nfa1;
    if (p->distortion == ER_DISTORTION_EACH ||
        (p->distortion == ER_DISTORTION_AUTO &&
         nfa1 + log10((double)tests_shared) + ER_LENS_MIN_GAIN < nfa0)) {
        /* one lambda per image (two cameras): coordinate descent from the
         * shared one, ER_LENS_SWEEPS sweeps of a 1-D search per image over
         * +-ER_LENS_EACH_SPAN around it */
        int sweep, k;
        double v = nfa1;
        for (sweep = 0; sweep < ER_LENS_SWEEPS; sweep++)
            for (k = 0; k < 2; k++) {
                const er_minimize_search around = {lam[k], lam[k] - ER_LENS_EACH_SPAN,
                                                   lam[k] + ER_LENS_EACH_SPAN, 12, 0, 8};
                double vk;
                ls.which = k;
                ls.fixed[0] = lam[0];
                ls.fixed[1] = lam[1];
                lam[k] = er_minimize_1d(lens_nfa, &ls, &around, &vk);
                if (vk < v)
                    v = vk;
            }
        nfa_each = v;
    }
    lens_search_free(&ls, 0);
    free(loose);
    u = ls.u;
    res->lens_tests = ls.evaluations;
    res->lens_log10_nfa[0] = nfa0;
    res->lens_log10_nfa[1] = nfa1;
    res->lens_search_lambda = lambda;
    res->lens_min_gain = ER_LENS_MIN_GAIN + log10((double)tests_shared);
    /* a contrario model choice: each model's NFA multiplied by the number of
     * models its search tried; a lens is kept when it beats the pinhole's by
     * ER_LENS_MIN_GAIN orders, two lenses when they beat the shared one by
     * as much again */
    {
        const double sh = nfa1 + log10((double)tests_shared) + ER_LENS_MIN_GAIN;
        const double ea = nfa_each + log10((double)ls.evaluations) + ER_LENS_MIN_GAIN;
        if (p->distortion == ER_DISTORTION_AUTO) {
            if (!(sh < nfa0) || !(lambda <= ER_LENS_AUTO_MAX)) {
                free(u);
                return ER_OK;
            }
            if (!(ea < nfa1) || !(lam[0] <= ER_LENS_AUTO_MAX && lam[1] <= ER_LENS_AUTO_MAX))
                lam[0] = lam[1] = lambda;
        } else if (p->distortion == ER_DISTORTION_SHARED) {
            lam[0] = lam[1] = lambda;
        }
        res->lens_log10_nfa[1] = lam[0] == lam[1] ? nfa1 : nfa_each;
    }
    {
        er_fund_result r2;
        unsigned char *in2 = malloc((size_t)n);
        double nfa_pin = nfa0, nfa_sh = res->lens_log10_nfa[1];
        int tests = ls.evaluations;
        if (!in2) {
            free(u);
            return er_fail(err, ER_ERR_ALLOC, "out of memory");
        }
        er_lens_init(&L0, w0, h0, lam[0]);
        er_lens_init(&L1, w1, h1, lam[1]);
        undistort_all(u, m, n, &L0, &L1);
        r = estimate(&r2, in2, u, n, w0, h0, w1, h1, p, err);
        if (r == ER_OK)
            refine_lenses(&r2, in2, &L0, &L1, u, m, n, w0, h0, w1, h1, p);
        if (r == ER_OK) {
            *res = r2;
            memcpy(inlier, in2, (size_t)n);
            res->lens[0] = L0;
            res->lens[1] = L1;
            res->lens_tests = tests;
            res->lens_log10_nfa[0] = nfa_pin;
            res->lens_log10_nfa[1] = nfa_sh;
            res->lens_search_lambda = lambda;
            res->lens_min_gain = ER_LENS_MIN_GAIN + log10((double)tests_shared);
        }
        free(in2);
    }
    free(u);
    return r;
}
