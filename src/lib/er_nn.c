/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_nn.c - see er_nn.h */
#include "er_nn.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>

/* Squared L2 distance of two descriptors, in integers (exact; the loop is
 * vectorised by the compiler because integer sums are associative). */
static int dist2(const unsigned char *a, const unsigned char *b)
{
    int k, s = 0;
    for (k = 0; k < ER_SIFT_DIM; k++) {
        int d = (int)a[k] - (int)b[k];
        s += d * d;
    }
    return s;
}

/* The two smallest distances so far (d1 <= d2) and the index of the first. */
static void keep_two(int *d1, int *d2, int *arg, int d, int j)
{
    if (d < *d1) {
        *d2 = *d1;
        *d1 = d;
        *arg = j;
    } else if (d < *d2) {
        *d2 = d;
    }
}

int er_nn_match(er_match **out, int *n, const er_features *const f[2], double ratio,
                int mutual, er_error *err)
{
    const er_features *f0 = f[0], *f1 = f[1];
    er_nn_candidates cand;
    int i, j;
    int *best1 = NULL, *col_best = NULL, *col_arg = NULL;
    double *rat = NULL;

    *out = NULL;
    *n = 0;
    if (!(ratio > 0.0 && ratio <= 1.0))
        return er_fail(err, ER_ERR, "er_nn_match: 'ratio' must be in (0, 1]");
    if (f0->n == 0 || f1->n < 2)
        return ER_OK;
    best1 = malloc((size_t)f0->n * sizeof *best1);
    rat = malloc((size_t)f0->n * sizeof *rat);
    col_best = malloc((size_t)f1->n * sizeof *col_best);
    col_arg = malloc((size_t)f1->n * sizeof *col_arg);
    if (!best1 || !rat || !col_best || !col_arg) {
        free(best1); free(rat); free(col_best); free(col_arg);
        return er_fail(err, ER_ERR_ALLOC, "out of memory matching descriptors");
    }
    for (j = 0; j < f1->n; j++) {
        col_best[j] = INT_MAX;
        col_arg[j] = -1;
    }
    for (i = 0; i < f0->n; i++) {
        const unsigned char *a = f0->desc + (size_t)i * ER_SIFT_DIM;
        int d1 = INT_MAX, d2 = INT_MAX, arg = -1;
        for (j = 0; j < f1->n; j++) {
            int d = dist2(a, f1->desc + (size_t)j * ER_SIFT_DIM);
            keep_two(&d1, &d2, &arg, d, j);
            if (d < col_best[j]) {
                col_best[j] = d;
                col_arg[j] = i;
            }
        }
        best1[i] = arg;
        /* d1 < ratio d2  <=>  d1^2 < ratio^2 d2^2 */
        rat[i] = d2 > 0 ? (double)d1 / (double)d2 : 1.0;
    }
    cand.best1 = best1;
    cand.rat2 = rat;
    cand.back = mutual ? col_arg : NULL;
    j = er_nn_select(out, n, f, &cand, ratio, err);
    free(best1); free(rat); free(col_best); free(col_arg);
    return j;
}

int er_nn_select(er_match **out, int *n, const er_features *const f[2],
                 const er_nn_candidates *cand, double ratio, er_error *err)
{
    const er_features *f0 = f[0], *f1 = f[1];
    const int *best1 = cand->best1, *back = cand->back;
    const double *rat2 = cand->rat2;
    er_match *m;
    int i, j, cnt = 0;
    *out = NULL;
    *n = 0;
    m = malloc((size_t)(f0->n ? f0->n : 1) * sizeof *m);
    if (!m)
        return er_fail(err, ER_ERR_ALLOC, "out of memory matching descriptors");
    for (i = 0; i < f0->n; i++) {
        int k, dup = 0;
        er_match c;
        j = best1[i];
        if (j < 0 || !(rat2[i] < ratio * ratio))
            continue;
        if (back && back[j] != i)
            continue;
        c.x0 = f0->kp[i].x;
        c.y0 = f0->kp[i].y;
        c.x1 = f1->kp[j].x;
        c.y1 = f1->kp[j].y;
        /* keypoints are sorted by (y, x): repeats are adjacent in image 0 */
        for (k = cnt - 1; k >= 0 && m[k].y0 == c.y0 && m[k].x0 == c.x0; k--)
            if (m[k].x1 == c.x1 && m[k].y1 == c.y1)
                dup = 1;
        if (!dup)
            m[cnt++] = c;
    }
    *out = m;
    *n = cnt;
    return ER_OK;
}

int er_nn_match_guided(er_match **out, int *n, const er_features *const f[2],
                       const double *F, const er_nn_guided_params *p, er_error *err)
{
    const er_features *f0 = f[0], *f1 = f[1];
    er_nn_candidates cand;
    int i, j, *best1 = NULL, r;
    double *rat = NULL;
    *out = NULL;
    *n = 0;
    if (!(p->ratio > 0.0 && p->ratio <= 1.0) || !(p->band > 0))
        return er_fail(err, ER_ERR, "er_nn_match_guided: 'ratio' must be in (0, 1] and "
                       "'band' positive");
    if (f0->n == 0 || f1->n < 1)
        return ER_OK;
    best1 = malloc((size_t)f0->n * sizeof *best1);
    rat = malloc((size_t)f0->n * sizeof *rat);
    if (!best1 || !rat) {
        free(best1);
        free(rat);
        return er_fail(err, ER_ERR_ALLOC, "out of memory matching descriptors");
    }
    for (i = 0; i < f0->n; i++) {
        const unsigned char *a = f0->desc + (size_t)i * ER_SIFT_DIM;
        const double x = f0->kp[i].x, y = f0->kp[i].y;
        /* l1 = F x0, the epipolar line of the keypoint in image 1 */
        const double l0 = F[0] * x + F[1] * y + F[2], l1 = F[3] * x + F[4] * y + F[5],
                     l2 = F[6] * x + F[7] * y + F[8], nl = sqrt(l0 * l0 + l1 * l1);
        int d1 = INT_MAX, d2 = INT_MAX, arg = -1;
        for (j = 0; nl > 0 && j < f1->n; j++) {
            int d;
            if (fabs(l0 * f1->kp[j].x + l1 * f1->kp[j].y + l2) > p->band * nl)
                continue;
            d = dist2(a, f1->desc + (size_t)j * ER_SIFT_DIM);
            keep_two(&d1, &d2, &arg, d, j);
        }
        best1[i] = arg;
        /* the ratio among the candidates of the band (a lone candidate has
         * nothing to be compared with: refused) */
        rat[i] = arg < 0 || d2 == INT_MAX ? 1.0 : d2 > 0 ? (double)d1 / d2 : 1.0;
    }
    cand.best1 = best1;
    cand.rat2 = rat;
    cand.back = NULL;
    r = er_nn_select(out, n, f, &cand, p->ratio, err);
    free(best1);
    free(rat);
    return r;
}
