/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_calibrated.c - see er_calibrated.h (seed 001, §3-5). */
#include "er_calibrated.h"

#include <math.h>
#include <string.h>

#include "er_linalg.h"

/* Householder QR of a 3x3 matrix M = U B as LAPACK's dgeqrf (MATLAB's qr):
 * for each column, beta = -sign(alpha) |x|, no reflection when the part
 * below the diagonal is 0. */
static void qr3(double *U, double *B, const double *M)
{
    double Q[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    int k, i, j;
    memcpy(B, M, 9 * sizeof *B);
    for (k = 0; k < 3; k++) {
        double alpha = B[3 * k + k], xn = 0, beta, tau, v[3] = {0, 0, 0};
        for (i = k + 1; i < 3; i++)
            xn += B[3 * i + k] * B[3 * i + k];
        if (xn == 0)
            continue; /* H = I */
        beta = -(alpha >= 0 ? 1 : -1) * sqrt(alpha * alpha + xn);
        tau = (beta - alpha) / beta;
        v[k] = 1;
        for (i = k + 1; i < 3; i++)
            v[i] = B[3 * i + k] / (alpha - beta);
        /* B <- (I - tau v v^T) B,  Q <- Q (I - tau v v^T) */
        for (j = 0; j < 3; j++) {
            double s = 0;
            for (i = k; i < 3; i++)
                s += v[i] * B[3 * i + j];
            for (i = k; i < 3; i++)
                B[3 * i + j] -= tau * v[i] * s;
        }
        for (i = 0; i < 3; i++) {
            double s = 0;
            for (j = k; j < 3; j++)
                s += Q[3 * i + j] * v[j];
            for (j = k; j < 3; j++)
                Q[3 * i + j] -= tau * s * v[j];
        }
        for (i = k + 1; i < 3; i++)
            B[3 * i + k] = 0;
    }
    memcpy(U, Q, sizeof Q);
}

/* P = [Q | q]; Qi = Q^-1 when Qi is not NULL (0 when Q is singular). */
static int part3(double *Q, double *q, double *Qi, const double *P)
{
    int i;
    for (i = 0; i < 3; i++) {
        Q[3 * i] = P[4 * i];
        Q[3 * i + 1] = P[4 * i + 1];
        Q[3 * i + 2] = P[4 * i + 2];
        q[i] = P[4 * i + 3];
    }
    return !Qi || er_mat3_inverse(Qi, Q);
}

int er_calib_art(double *A, double *R, double *t, const double *P)
{
    /* Q = inv(P(1:3,1:3)); [U,B] = qr(Q); R = inv(U); t = B*P(1:3,4);
     * A = inv(B); A = A ./ A(3,3); */
    double Q[9], q[3], Qi[9], U[9], B[9];
    int i;
    if (!part3(Q, q, Qi, P))
        return 0;
    qr3(U, B, Qi);
    er_mat3_transpose(R, U);
    er_mat3_apply(t, B, q);
    if (!er_mat3_inverse(A, B) || A[8] == 0)
        return 0;
    {
        double a33 = A[8];
        for (i = 0; i < 9; i++)
            A[i] /= a33;
    }
    return 1;
}

int er_calib_centre(double *c, const double *P)
{
    double Q[9], q[3], Qi[9];
    int i;
    if (!part3(Q, q, Qi, P))
        return 0;
    er_mat3_apply(c, Qi, q);
    for (i = 0; i < 3; i++)
        c[i] = -c[i];
    return 1;
}

int er_calib_rectify(er_calib_rectification *r, const double *Po1, const double *Po2,
                     const er_calib_options *opt, er_error *err)
{
    double *T1 = r->T1, *T2 = r->T2, *Pn1 = r->Pn1, *Pn2 = r->Pn2;
    double A1[9], R1[9], t1[3], A2[9], R2[9], t2[3], c1[3], c2[3], v1[3], v2[3], v3[3];
    double k[3], R[9], A[9], Q[9], q[3], Qi[9], n1, n2, n3;
    const double *P[2] = {Po1, Po2};
    double *Pn[2] = {Pn1, Pn2}, *T[2] = {T1, T2}, *c[2] = {c1, c2};
    int i, j, s;
    if (!er_calib_art(A1, R1, t1, Po1) ||
        !er_calib_art(A2, R2, t2, opt && opt->paper_typo ? Po1 : Po2))
        return er_fail(err, ER_ERR, "a camera matrix has a singular 3x3 part");
    if (!er_calib_centre(c1, Po1) || !er_calib_centre(c2, Po2))
        return er_fail(err, ER_ERR, "a camera matrix has a singular 3x3 part");
    for (i = 0; i < 3; i++) {
        v1[i] = c1[i] - c2[i]; /* new x axis: the baseline */
        k[i] = R1[6 + i];      /* old left z axis */
    }
    er_vec3_cross(v2, k, v1);  /* new y axis, orthogonal to x and old z */
    er_vec3_cross(v3, v1, v2); /* new z axis */
    n1 = sqrt(v1[0] * v1[0] + v1[1] * v1[1] + v1[2] * v1[2]);
    n2 = sqrt(v2[0] * v2[0] + v2[1] * v2[1] + v2[2] * v2[2]);
    n3 = sqrt(v3[0] * v3[0] + v3[1] * v3[1] + v3[2] * v3[2]);
    if (!(n1 > 0))
        return er_fail(err, ER_ERR, "the two optical centres coincide: no baseline");
    if (!(n2 > 1e-9 * n1))
        return er_fail(err, ER_ERR, "the baseline is parallel to the optical axis of "
                       "camera 0: no rectification by rotation (epipole at the centre)");
    for (i = 0; i < 3; i++) {
        R[i] = v1[i] / n1;
        R[3 + i] = v2[i] / n2;
        R[6 + i] = v3[i] / n3;
    }
    /* A [R | t] = (A D)(D R | D t) for any D = diag(+-1): QR fixes A only up to
     * the signs of its columns, and two cameras can come out with different
     * signs (a rotated camera), whose mean would then have a focal length
     * near 0.  The columns of A2 get the signs of those of A1 (D = I for
     * consistent cameras, as the paper's). */
    for (j = 0; j < 3; j++)
        if (A1[4 * j] * A2[4 * j] < 0)
            for (i = 0; i < 3; i++)
                A2[3 * i + j] = -A2[3 * i + j];
    for (i = 0; i < 9; i++)
        A[i] = 0.5 * (A1[i] + A2[i]); /* new intrinsics, arbitrary */
    A[1] = 0;                         /* no skew */
    if (opt)
        A[2] += opt->du0;
    for (s = 0; s < 2; s++) {
        double AR[9], Rc[3];
        er_mat3_mul(AR, A, R);
        er_mat3_apply(Rc, R, c[s]);
        for (i = 0; i < 3; i++) {
            for (j = 0; j < 3; j++)
                Pn[s][4 * i + j] = AR[3 * i + j];
            Pn[s][4 * i + 3] = -(A[3 * i] * Rc[0] + A[3 * i + 1] * Rc[1] + A[3 * i + 2] * Rc[2]);
        }
        /* T = Pn(1:3,1:3) * inv(Po(1:3,1:3)) */
        if (!part3(Q, q, Qi, P[s]))
            return er_fail(err, ER_ERR, "a camera matrix has a singular 3x3 part");
        er_mat3_mul(T[s], AR, Qi);
    }
    return ER_OK;
}

/* F of two cameras, x1^T F x0 = 0: F = [e1]_x Q1 Q0^-1 with e1 = P1 c0 the
 * image of the centre of camera 0 (Hartley & Zisserman, eq. 9.1 with the
 * pseudo-inverse of P0 replaced by Q0^-1, valid for finite cameras). */
void er_calib_fundamental(double *F, const double *P0, const double *P1)
{
    double c0[3] = {0, 0, 0}, Q0[9], Q1[9], Q0i[9] = {0}, q[3], e1[3], E[9];
    int i;
    er_calib_centre(c0, P0);
    part3(Q0, q, Q0i, P0);
    part3(Q1, q, NULL, P1);
    er_mat3_apply(e1, Q1, c0);
    for (i = 0; i < 3; i++)
        e1[i] += q[i]; /* e1 = P1 (c0, 1) */
    er_mat3_cross(E, e1);
    er_mat3_mul3(F, E, Q1, Q0i);
}


int er_rectify_calibrated(double *H0, double *H1, const er_rect_input *in, er_error *err)
{
    const er_calib_cameras *c = in->data;
    er_calib_rectification r;
    if (!c || !c->P0 || !c->P1)
        return er_fail(err, ER_ERR_USAGE, "er_rectify_calibrated: no cameras (in->data)");
    if (er_calib_rectify(&r, c->P0, c->P1, &c->opt, err) != ER_OK)
        return ER_ERR;
    memcpy(H0, r.T1, sizeof r.T1);
    memcpy(H1, r.T2, sizeof r.T2);
    return ER_OK;
}
