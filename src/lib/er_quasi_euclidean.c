/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_quasi_euclidean.c - the model of er_quasi_euclidean.h (seed 000 §6). */
#include "er_quasi_euclidean.h"

#include <math.h>
#include <string.h>

#include "er_fundamental.h"
#include "er_linalg.h"

static void rot_x(double *R, double *dR, double t)
{
    double c = cos(t), s = sin(t);
    double r[9] = {1, 0, 0, 0, c, -s, 0, s, c}, d[9] = {0, 0, 0, 0, -s, -c, 0, c, -s};
    memcpy(R, r, sizeof r);
    memcpy(dR, d, sizeof d); /* eq. 40 */
}

static void rot_y(double *R, double *dR, double t)
{
    double c = cos(t), s = sin(t);
    double r[9] = {c, 0, s, 0, 1, 0, -s, 0, c}, d[9] = {-s, 0, c, 0, 0, 0, -c, 0, -s};
    memcpy(R, r, sizeof r);
    memcpy(dR, d, sizeof d);
}

static void rot_z(double *R, double *dR, double t)
{
    double c = cos(t), s = sin(t);
    double r[9] = {c, -s, 0, s, c, 0, 0, 0, 1}, d[9] = {-s, -c, 0, c, -s, 0, 0, 0, 0};
    memcpy(R, r, sizeof r);
    memcpy(dR, d, sizeof d);
}

/* K^-1 and dK^-1/dbeta (eq. 42-43). */
static void kinv(double *Ki, double *dKi, double alpha, double cx, double cy)
{
    double L = log(3.0);
    double k[9] = {1 / alpha, 0, -cx / alpha, 0, 1 / alpha, -cy / alpha, 0, 0, 1};
    double d[9] = {-L / alpha, 0, L * cx / alpha, 0, -L / alpha, L * cy / alpha, 0, 0, 0};
    memcpy(Ki, k, sizeof k);
    memcpy(dKi, d, sizeof d);
}

/* F = K1^-T R1^T X R0 K0^-1 with X = [i]_x, from its factors. */
static void compose(double *F, const double *K0i, const double *R0, const double *R1,
                    const double *K1i)
{
    static const double X[9] = {0, 0, 0, 0, 0, -1, 0, 1, 0};
    double K1it[9], R1t[9], T[9];
    er_mat3_transpose(K1it, K1i);
    er_mat3_transpose(R1t, R1);
    er_mat3_mul3(T, K1it, R1t, X);
    er_mat3_mul3(F, T, R0, K0i);
}

double er_qe_focal(double beta, const er_qe_sizes *s)
{
    return (s->w0 + s->h0) * pow(3.0, beta); /* beta = log3(alpha / (w + h)), §6.2 */
}

void er_qe_model(double *F, double *dF, const double *p, const er_qe_sizes *s)
{
    double alpha0 = er_qe_focal(p[5], s), alpha1 = er_qe_focal(p[6], s);
    double Ry0[9], dRy0[9], Rz0[9], dRz0[9], Rx1[9], dRx1[9], Ry1[9], dRy1[9], Rz1[9], dRz1[9];
    double K0i[9], dK0i[9], K1i[9], dK1i[9], R0[9], R1[9], dR[5][9];
    int k;
    rot_y(Ry0, dRy0, p[0]);
    rot_z(Rz0, dRz0, p[1]);
    rot_x(Rx1, dRx1, p[2]);
    rot_y(Ry1, dRy1, p[3]);
    rot_z(Rz1, dRz1, p[4]);
    kinv(K0i, dK0i, alpha0, 0.5 * (s->w0 - 1), 0.5 * (s->h0 - 1));
    kinv(K1i, dK1i, alpha1, 0.5 * (s->w1 - 1), 0.5 * (s->h1 - 1));
    er_mat3_mul(R0, Rz0, Ry0);          /* R0 = Rz Ry */
    er_mat3_mul3(R1, Rz1, Ry1, Rx1);    /* R1 = Rz Ry Rx */
    compose(F, K0i, R0, R1, K1i);
    if (!dF)
        return;
    /* the rotations' derivatives (eq. 40), in the order of p */
    er_mat3_mul(dR[0], Rz0, dRy0);
    er_mat3_mul(dR[1], dRz0, Ry0);
    er_mat3_mul3(dR[2], Rz1, Ry1, dRx1);
    er_mat3_mul3(dR[3], Rz1, dRy1, Rx1);
    er_mat3_mul3(dR[4], dRz1, Ry1, Rx1);
    for (k = 0; k < 5; k++)
        compose(dF + 9 * k, K0i, k < 2 ? dR[k] : R0, k < 2 ? R1 : dR[k], K1i);
    /* d/dbeta0, d/dbeta1: eq. 41 is their sum (one focal: beta0 = beta1) */
    compose(dF + 45, dK0i, R0, R1, K1i);
    compose(dF + 54, K0i, R0, R1, dK1i);
}

double er_qe_residual(double *J, const double *p, const er_qe_sizes *s, const er_match *m)
{
    double F[9], dF[9 * ER_QE_NPARAM], g[9], r;
    int j, k;
    er_qe_model(F, J ? dF : NULL, p, s);
    er_fund_sampson(&r, J ? g : NULL, F, m); /* eq. 36 */
    if (J)
        for (j = 0; j < ER_QE_NPARAM; j++) { /* eq. 37 by the chain rule */
            J[j] = 0;
            for (k = 0; k < 9; k++)
                J[j] += g[k] * dF[9 * j + k];
        }
    return r;
}

void er_qe_homographies(double *H0, double *H1, double *alpha, const double *p,
                        const er_qe_sizes *s)
{
    double d[9], R0[9], R1[9], A[9], B[9], C[9], K[9], Ki[9];
    double al[2] = {er_qe_focal(p[5], s), er_qe_focal(p[6], s)};
    double a = sqrt(al[0] * al[1]); /* the new focal: alpha when both are equal */
    int k;
    rot_y(A, d, p[0]);
    rot_z(B, d, p[1]);
    er_mat3_mul(R0, B, A);
    rot_x(A, d, p[2]);
    rot_y(B, d, p[3]);
    rot_z(C, d, p[4]);
    er_mat3_mul(R1, C, B);
    er_mat3_mul(R1, R1, A);
    /* H_k = Kn R_k K_k^-1 with one new intrinsic matrix Kn = K_0 for both:
     * the second rows of the new matrices must be equal (seed 000, before
     * eq. 33), which matters when the images differ in size */
    {
        double Kn[9] = {a, 0, 0.5 * (s->w0 - 1), 0, a, 0.5 * (s->h0 - 1), 0, 0, 1};
        memcpy(K, Kn, sizeof K);
    }
    for (k = 0; k < 2; k++) {
        double cx = 0.5 * ((k ? s->w1 : s->w0) - 1), cy = 0.5 * ((k ? s->h1 : s->h0) - 1);
        double Kk[9] = {al[k], 0, cx, 0, al[k], cy, 0, 0, 1};
        er_mat3_inverse(Ki, Kk);
        er_mat3_mul(k ? H1 : H0, K, k ? R1 : R0);   /* eq. 31-32 */
        er_mat3_mul(k ? H1 : H0, k ? H1 : H0, Ki);
    }
    alpha[0] = al[0];
    alpha[1] = al[1];
}

