/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* synth.h - synthetic two-view scenes for the tests: random 3-D points seen
 * by two cameras P0 = K0 [I | 0], P1 = K1 [R | t], exact projections and the
 * true F = K1^-T [t]_x R K0^-1 (seed 000, eq. 19, with x1^T F x0 = 0). */
#ifndef SYNTH_H
#define SYNTH_H

#include <math.h>

#include "er_match.h"
#include "er_linalg.h"
#include "er_rng.h"

typedef struct {
    double K0[9], K1[9], R[9], t[3], F[9];
    double P0[12], P1[12];
} synth_rig;

/* R = Rz(c) Ry(b) Rx(a) */
static inline void synth_rotation(double *R, double a, double b, double c)
{
    double Rx[9] = {1, 0, 0, 0, cos(a), -sin(a), 0, sin(a), cos(a)};
    double Ry[9] = {cos(b), 0, sin(b), 0, 1, 0, -sin(b), 0, cos(b)};
    double Rz[9] = {cos(c), -sin(c), 0, sin(c), cos(c), 0, 0, 0, 1};
    er_mat3_mul(R, Rz, Ry);
    er_mat3_mul(R, R, Rx);
}

/* The rig of intrinsics K0, K1, rotation R = Rz Ry Rx (angles) and
 * translation t of camera 1: F, P0, P1. */
static inline void synth_rig_finish(synth_rig *g)
{
    double K0i[9], K1i[9], K1it[9], Tx[9];
    int i, j;
    er_mat3_inverse(K0i, g->K0);
    er_mat3_inverse(K1i, g->K1);
    er_mat3_transpose(K1it, K1i);
    er_mat3_cross(Tx, g->t);
    er_mat3_mul(g->F, K1it, Tx);
    er_mat3_mul(g->F, g->F, g->R);
    er_mat3_mul(g->F, g->F, K0i);
    er_mat3_normalize(g->F);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 4; j++) {
            g->P0[4 * i + j] = j < 3 ? g->K0[3 * i + j] : 0;
            g->P1[4 * i + j] = j < 3 ? g->K1[3 * i] * g->R[j] + g->K1[3 * i + 1] * g->R[3 + j] +
                                           g->K1[3 * i + 2] * g->R[6 + j]
                                     : g->K1[3 * i] * g->t[0] + g->K1[3 * i + 1] * g->t[1] +
                                           g->K1[3 * i + 2] * g->t[2];
        }
}

/* Camera 0 of focal f0, camera 1 of focal f1 (aspect 1.01, principal point
 * moved by (3, -2)), both centred on a w x h image. */
static inline void synth_make_rig(synth_rig *g, double f0, double f1, double w, double h,
                           const double *angles, const double *t)
{
    int i;
    double K0[9] = {f0, 0, w / 2, 0, f0, h / 2, 0, 0, 1};
    double K1[9] = {f1, 0.0, w / 2 + 3, 0, f1 * 1.01, h / 2 - 2, 0, 0, 1};
    for (i = 0; i < 9; i++) {
        g->K0[i] = K0[i];
        g->K1[i] = K1[i];
    }
    synth_rotation(g->R, angles[0], angles[1], angles[2]);
    for (i = 0; i < 3; i++)
        g->t[i] = t[i];
    synth_rig_finish(g);
}

static inline void synth_project(double *u, double *v, const double *P, const double *X)
{
    double x = P[0] * X[0] + P[1] * X[1] + P[2] * X[2] + P[3];
    double y = P[4] * X[0] + P[5] * X[1] + P[6] * X[2] + P[7];
    double z = P[8] * X[0] + P[9] * X[1] + P[10] * X[2] + P[11];
    *u = x / z;
    *v = y / z;
}

/* n matches of random points in front of both cameras, depth in [zmin, zmax]. */
static inline void synth_matches(er_match *m, int n, const synth_rig *g, double w, double h,
                          er_rng *rng)
{
    int i = 0;
    while (i < n) {
        double X[3], u0, v0, u1, v1, z = 4 + 6 * er_rng_uniform(rng);
        X[0] = (er_rng_uniform(rng) - 0.5) * z * w / g->K0[0];
        X[1] = (er_rng_uniform(rng) - 0.5) * z * h / g->K0[4];
        X[2] = z;
        synth_project(&u0, &v0, g->P0, X);
        synth_project(&u1, &v1, g->P1, X);
        if (u1 < 0 || u1 > w - 1 || v1 < 0 || v1 > h - 1)
            continue;
        m[i].x0 = u0;
        m[i].y0 = v0;
        m[i].x1 = u1;
        m[i].y1 = v1;
        i++;
    }
}

/* max_ij |A_ij - B_ij| after both are normalized (sign included). */
static inline double synth_mat_diff(const double *A, const double *B)
{
    double a[9], b[9], d = 0;
    int i;
    for (i = 0; i < 9; i++) {
        a[i] = A[i];
        b[i] = B[i];
    }
    er_mat3_normalize(a);
    er_mat3_normalize(b);
    for (i = 0; i < 9; i++)
        d = fmax(d, fabs(a[i] - b[i]));
    return d;
}

#endif
