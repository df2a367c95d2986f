/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_calibrated - Fusiello-Trucco-Verri rectification (seed 001): the Sport
 * table of §6.1 (which variant of the printed code matches it), the synthetic
 * rigs of §6.1 (equal rows to 1e-9, new cameras differing only in the fourth
 * column), art() reproduces P. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "er_calibrated.h"
#include "er_io.h"
#include "er_linalg.h"
#include "synth.h"

/* §6.1, printed to 4 significant digits: tests/data/sport/ (the one copy,
 * read by this test, tests/test_rectify_calibrated.py and the figures) */
static double Po1[12], Po2[12], Pn1p[12], Pn2p[12];

/* er_calib_rectify's result into the paper's four outputs. */
static int rectify4(double *T1, double *T2, double *Pn1, double *Pn2, const double *Po1,
                    const double *Po2, const er_calib_options *opt, er_error *err)
{
    er_calib_rectification r;
    if (er_calib_rectify(&r, Po1, Po2, opt, err) != ER_OK)
        return ER_ERR;
    memcpy(T1, r.T1, sizeof r.T1);
    memcpy(T2, r.T2, sizeof r.T2);
    memcpy(Pn1, r.Pn1, sizeof r.Pn1);
    memcpy(Pn2, r.Pn2, sizeof r.Pn2);
    return ER_OK;
}

static int read_sport(void)
{
    static const char *names[4] = {"Po1", "Po2", "Pn1", "Pn2"};
    double *dst[4] = {Po1, Po2, Pn1p, Pn2p};
    char path[1024];
    er_error err;
    int k;
    for (k = 0; k < 4; k++) {
        snprintf(path, sizeof path, "%s/data/sport/%s.txt", ER_TESTS_DIR, names[k]);
        if (er_matrix_read(dst[k], 3, 4, path, &err) != ER_OK) {
            printf("%s\n", err.msg);
            return 0;
        }
    }
    return 1;
}

/* Largest difference to the printed entries, relative to the scale of the
 * terms that make each entry: its own value, except for the fourth column,
 * -A R c_k, whose entries are differences of terms of the size of
 * |A R| |c| (Pn2(1,4) = 4.069e4 results from terms of about 4e5): the
 * printed inputs have 4 digits, so each entry is known to about 1e-3 of the
 * size of its terms. */
static double table_diff(const double *Pn1, const double *Pn2)
{
    double d = 0;
    int i;
    for (i = 0; i < 12; i++) {
        double s1 = fabs(Pn1p[i]), s2 = fabs(Pn2p[i]);
        if (i % 4 == 3) /* terms of the size of the larger of the two */
            s1 = s2 = fmax(fabs(Pn1p[i]), fabs(Pn2p[i]));
        d = fmax(d, fabs(Pn1[i] - Pn1p[i]) / s1);
        d = fmax(d, fabs(Pn2[i] - Pn2p[i]) / s2);
    }
    return d;
}

static void project(double *u, double *v, const double *P, const double *X)
{
    double x = P[0] * X[0] + P[1] * X[1] + P[2] * X[2] + P[3];
    double y = P[4] * X[0] + P[5] * X[1] + P[6] * X[2] + P[7];
    double z = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11];
    *u = x / z;
    *v = y / z;
}

/* §6.1 rigs: translation -t mm, roll, pitch, yaw in degrees */
static void rig(const char *name, const double *t, double roll, double pitch, double yaw,
                int negative_focal)
{
    double K[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1}, R[9], P1[12], P2[12], T1[9], T2[9];
    double Pn1[12], Pn2[12], d = (3.14159265358979323846 / 180), worst = 0, diff34 = 0;
    er_rng rng;
    er_error err;
    int i, j;
    if (negative_focal) {
        K[0] = -800;
        K[4] = -800;
    }
    synth_rotation(R, pitch * d, yaw * d, roll * d);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++) {
            P1[4 * i + j] = j < 3 ? K[3 * i + j] : 0;
            P2[4 * i + j] = j < 3 ? K[3 * i] * R[j] + K[3 * i + 1] * R[3 + j] + K[3 * i + 2] * R[6 + j]
                                  : -(K[3 * i] * t[0] + K[3 * i + 1] * t[1] + K[3 * i + 2] * t[2]);
        }
    check(rectify4(T1, T2, Pn1, Pn2, P1, P2, NULL, &err) == ER_OK, "%s: %s", name,
          err.msg);
    for (i = 0; i < 12; i++)
        if (i % 4 != 3)
            diff34 = fmax(diff34, fabs(Pn1[i] - Pn2[i]) / (fabs(Pn1[i]) + 1e-300));
    check(diff34 < 1e-12, "%s: Pn1 and Pn2 differ outside the fourth column (%g)", name, diff34);
    er_rng_seed(&rng, 5);
    for (i = 0; i < 200; i++) {
        double X[3] = {800 * (er_rng_uniform(&rng) - 0.5), 600 * (er_rng_uniform(&rng) - 0.5),
                       1500 + 1000 * er_rng_uniform(&rng)};
        double u1, v1, u2, v2, a, b, c, e, xo[3], xn[3], ho[3];
        project(&u1, &v1, Pn1, X);
        project(&u2, &v2, Pn2, X);
        worst = fmax(worst, fabs(v1 - v2) / (1 + fabs(v1)));
        /* T maps the old projection to the new one */
        project(&a, &b, P1, X);
        ho[0] = a; ho[1] = b; ho[2] = 1;
        er_mat3_apply(xo, T1, ho);
        project(&c, &e, Pn1, X);
        xn[0] = xo[0] / xo[2];
        xn[1] = xo[1] / xo[2];
        check(fabs(xn[0] - c) < 1e-6 && fabs(xn[1] - e) < 1e-6, "%s: T1 maps onto Pn1", name);
    }
    check(worst < 1e-9, "%s: rows of the rectified projections differ by %g", name, worst);
    /* and they are a real image, not a point: the new focal length is close
     * to the old ones (a degenerate mean of the intrinsics would fail here) */
    check(fabs(fabs(er_mat3_det(T1)) - 1) < 0.5,
          "%s: T1 far from a rotation (det %g)", name, er_mat3_det(T1));
}

int main(void)
{
    if (!read_sport())
        return 1;
    double T1[9], T2[9], Pn1[12], Pn2[12], A[9], R[9], t[3];
    er_calib_options typo = {1, 160}, fixed = {0, 160};
    double dt, df;
    int i;
    /* art: A [R | t] reproduces P up to scale, R a rotation (up to sign) */
    check(er_calib_art(A, R, t, Po1), "art");
    {
        double RRt[9], Rt[9], worst = 0, scale = Po1[11] / (A[6] * t[0] + A[7] * t[1] + A[8] * t[2]);
        er_mat3_transpose(Rt, R);
        er_mat3_mul(RRt, R, Rt);
        for (i = 0; i < 9; i++)
            worst = fmax(worst, fabs(RRt[i] - (i % 4 == 0)));
        check(worst < 1e-12, "R orthogonal: %g", worst);
        check(A[3] == 0 && A[6] == 0 && A[7] == 0 && A[8] == 1, "A upper triangular, A33 = 1");
        for (i = 0; i < 12; i++) {
            int r = i / 4, c = i % 4;
            double v = c < 3 ? A[3 * r] * R[c] + A[3 * r + 1] * R[3 + c] + A[3 * r + 2] * R[6 + c]
                             : A[3 * r] * t[0] + A[3 * r + 1] * t[1] + A[3 * r + 2] * t[2];
            check(fabs(scale * v - Po1[i]) < 1e-9 * fabs(Po1[i]) + 1e-9, "art reproduces P");
        }
        printf("art(Po1): alpha_u = %.4g, alpha_v = %.4g (signs of the paper's model)\n",
               A[0], A[4]);
    }
    /* the Sport table */
    check(rectify4(T1, T2, Pn1, Pn2, Po1, Po2, &typo, NULL) == ER_OK, "sport typo");
    dt = table_diff(Pn1, Pn2);
    check(rectify4(T1, T2, Pn1, Pn2, Po1, Po2, &fixed, NULL) == ER_OK, "sport fixed");
    df = table_diff(Pn1, Pn2);
    printf("Sport table: largest relative difference to the printed Pn1, Pn2 (to the "
           "size of the terms): code as printed (art(Po1) twice) %.3g, corrected "
           "(art(Po2)) %.3g\n", dt, df);
    /* pinned: the printed table comes from the code with the typo */
    check(dt < 2e-3, "the printed code reproduces the table to the printed precision: %g", dt);
    check(df > 3 * dt, "the corrected code is further from the table: %g vs %g", df, dt);
    {
        const double near[3] = {100, 2, 3}, gen[3] = {100, 20, 30};
        rig("nearly rectified rig", near, 1.5, 2, 1, 0);
        rig("general rig", gen, 19, 32, 5, 0);
        rig("general rig, negative focal lengths", gen, 19, 32, 5, 1);
    }
    return check_report("test_calibrated");
}
