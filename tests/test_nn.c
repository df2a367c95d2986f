/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_nn - descriptor matching: each keypoint of image 0 finds the
 * descriptor it was copied from (with noise) among distractors; the ratio
 * test drops a keypoint with two equally near neighbours; 'mutual' drops a
 * keypoint whose neighbour prefers another; coordinates are carried over. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "er_nn.h"
#include "er_rng.h"

static er_features *features(int n)
{
    er_features *f = calloc(1, sizeof *f);
    f->n = n;
    f->kp = calloc((size_t)n, sizeof *f->kp);
    f->desc = calloc((size_t)n, ER_SIFT_DIM);
    return f;
}

int main(void)
{
    er_rng r;
    er_features *f0 = features(50), *f1 = features(120);
    const er_features *f[2];
    er_match *m = NULL;
    er_error err;
    int i, j, n = 0, right = 0;
    f[0] = f0;
    f[1] = f1;
    er_rng_seed(&r, 5);
    for (i = 0; i < 120; i++) {
        for (j = 0; j < ER_SIFT_DIM; j++)
            f1->desc[ER_SIFT_DIM * i + j] = (unsigned char)er_rng_below(&r, 256);
        f1->kp[i].x = (float)(100 + i);
        f1->kp[i].y = (float)(2 * i);
    }
    for (i = 0; i < 50; i++) { /* keypoint i of image 0 is keypoint 2i+1 of image 1 */
        for (j = 0; j < ER_SIFT_DIM; j++) {
            int v = f1->desc[ER_SIFT_DIM * (2 * i + 1) + j] + (int)er_rng_below(&r, 7) - 3;
            f0->desc[ER_SIFT_DIM * i + j] = (unsigned char)(v < 0 ? 0 : v > 255 ? 255 : v);
        }
        f0->kp[i].x = (float)i;
        f0->kp[i].y = (float)(3 * i);
    }
    /* keypoint 0's descriptor copied exactly into keypoint 0 of image 1 too:
     * two equal nearest neighbours, refused by the ratio test */
    memcpy(f1->desc, f0->desc, ER_SIFT_DIM);
    memcpy(f1->desc + ER_SIFT_DIM, f0->desc, ER_SIFT_DIM);
    check(er_nn_match(&m, &n, f, 0.8, 0, &err) == ER_OK, "%s", err.msg);
    for (i = 0; i < n; i++) {
        int k = (int)m[i].x0;
        right += m[i].y0 == 3 * k && m[i].x1 == 100 + 2 * k + 1 && m[i].y1 == 2 * (2 * k + 1);
        check(k != 0, "the ambiguous keypoint 0 was matched");
    }
    check(n == 49 && right == 49, "%d matches, %d right (49 expected)", n, right);
    free(m);
    /* mutual: keypoint 5 of image 1 (= match of 2) gets a nearer twin in
     * image 0 (keypoint 7 made equal to it): 2 is then not mutual */
    memcpy(f0->desc + ER_SIFT_DIM * 7, f1->desc + ER_SIFT_DIM * 5, ER_SIFT_DIM);
    check(er_nn_match(&m, &n, f, 1.0, 1, &err) == ER_OK, "%s", err.msg);
    for (i = 0; i < n; i++)
        check((int)m[i].x0 != 2, "keypoint 2 kept although not mutual");
    free(m);
    er_features_delete(f0);
    er_features_delete(f1);
    return check_report("test_nn");
}
