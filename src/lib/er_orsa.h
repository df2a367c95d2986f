/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_orsa.h - ORSA, the a contrario RANSAC, and plain RANSAC, for any model.
 *
 * L. Moisan, B. Stival, "A probabilistic criterion to detect rigid point
 * matches between two images and estimate the fundamental matrix", IJCV
 * 57(3), 2004, doi:10.1023/B:VISI.0000013094.38752.54; L. Moisan, P. Moulon,
 * P. Monasse, "Fundamental matrix of a stereo pair, with a contrario
 * elimination of outliers", IPOL 6 (2016), doi:10.5201/ipol.2016.147.
 *
 * A model fitted to a minimal sample of s data has k inliers among n when the
 * k-th smallest error is e_k.  Its number of false alarms is
 *     NFA(k) = N_models (n - s) C(n, k) C(k, s) (alpha0 e_k)^(k - s),
 * where alpha0 e is the probability that a random datum has an error below e
 * (alpha0 = 2 D / A for the distance of a uniform point of an image of
 * diagonal D and area A to a line).  A model is meaningful when NFA < 1; the
 * smallest NFA wins.  All is computed in log10.
 *
 * The estimator is described by an er_orsa_problem, whose contract is:
 *   fit(ctx, sample, models): up to max_models models (model_size doubles
 *       each) from the sample_size data of indices sample[]; returns their
 *       number (0 for a degenerate sample);
 *   errors(ctx, model, err, side): for every datum i < n, its error err[i]
 *       (pixels, >= 0) and the image side[i] (0 or 1) where it is measured,
 *       whose log10(alpha0) is logalpha0[side];
 *   refit (optional): the least-squares model of a set of inliers.  Each
 *       time a new best meaningful model is found, it is refitted on its
 *       inliers while that lowers the NFA (local optimisation, Chum, Matas,
 *       Kittler, "Locally optimized RANSAC", DAGM 2003), which recovers the
 *       inliers that the noise of a minimal sample misses; then 10 fits of
 *       random subsets of its inliers (LO-RANSAC's inner samples), and 100
 *       more for the best model once the sampling ends, each better one
 *       refitted in turn.  The NFA never gets worse (res->log10_nfa <=
 *       res->log10_nfa_sampled).
 */
#ifndef ER_ORSA_H
#define ER_ORSA_H

#include "er_error.h"
#include "er_rng.h"

typedef struct {
    int n;            /* number of data */
    int sample_size;  /* s, size of a minimal sample (7 for F) */
    int max_models;   /* models per sample (3 for the 7-point solver) */
    int model_size;   /* doubles per model (9) */
    double logalpha0[2];
    int (*fit)(void *ctx, const int *sample, double *models);
    void (*errors)(void *ctx, const double *model, float *err, unsigned char *side);
    /* optional (may be NULL): least-squares model from the k data of
     * indices idx[]; returns 0 on failure.  Used for local optimisation. */
    int (*refit)(void *ctx, const int *idx, int k, double *model);
    void *ctx;
} er_orsa_problem;

/* How the samples are spent (all draw at most 'iterations'):
 *   ER_ORSA_IPOL: the schedule of the published code (IPOL 2016.147,
 *     orsa.cpp): 10% of the samples are held in reserve; the first time a
 *     meaningful model improves on the best, sampling moves to its inliers
 *     (and to those of every later better model) and the run stops after the
 *     reserve - about 1,000 samples when a good model comes early;
 *   ER_ORSA_CONTINUED (suggested): the published schedule, then escapes: a
 *     reserve of samples over all the data; when one of them beats the best
 *     model, a reserve among its inliers and another escape; the run stops
 *     after an escape that found nothing better.  The published schedule
 *     never samples outside the inliers of its first meaningful model, and
 *     when that model is a wrong basin (a plane and a few points off it:
 *     chess-raw 01, seeds 1, 3 and 42: log10 NFA -251 to -263, epipole
 *     inside the image, against -334 to -345) the run ends there; one escape
 *     costs half a reserve (about 500 samples);
 *   ER_ORSA_EXHAUSTIVE: 90% of the samples over all the data, then the
 *     reserve among the inliers of the best meaningful model. */
typedef enum { ER_ORSA_IPOL, ER_ORSA_CONTINUED, ER_ORSA_EXHAUSTIVE } er_orsa_schedule;

typedef struct {
    int iterations;          /* samples drawn at most, 10000 suggested */
    er_orsa_schedule schedule;
    double precision;        /* cap on the inlier threshold e_k, pixels; 0: none */
    double ransac_threshold; /* > 0: plain RANSAC with this fixed threshold */
    er_rng *rng;
} er_orsa_params;

typedef struct {
    double *model;          /* best model (model_size doubles, given by caller) */
    unsigned char *inlier;  /* n flags (given by the caller) */
    int ninliers;
    double log10_nfa;       /* of the best model (also for RANSAC) */
    double log10_nfa_sampled; /* of the best model when the sampling ended,
                                 before the final local optimisation */
    double precision;       /* inlier threshold: e_k of the best model */
    int iterations;         /* samples actually drawn */
} er_orsa_result;

/* Run ORSA (or RANSAC when ransac_threshold > 0).  ER_OK when a model was
 * found (for ORSA it may still be not meaningful: check log10_nfa < 0);
 * ER_ERR when no sample gave a model. */
int er_orsa(er_orsa_result *res, const er_orsa_problem *pb,
            const er_orsa_params *par, er_error *err);

/* The NFA of a given model on the problem's data (no sampling), as er_orsa
 * computes them: into res, its best log10 NFA (log10_nfa), the number of
 * data k of the best cut (ninliers) and its threshold e_k (precision,
 * capped at 'precision' when > 0); res->model and res->inlier are not
 * used. */
int er_orsa_evaluate(er_orsa_result *res, const er_orsa_problem *pb, const double *model,
                     double precision, er_error *err);

#endif
