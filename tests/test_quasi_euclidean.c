/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_quasi_euclidean - the analytic Jacobian of eq. 37-43 against finite
 * differences; the model F(p) against its homographies (F ~ H1^T [i]_x H0,
 * also for images of different sizes); Ceres recovers a rig that fits the
 * model (rows equal after rectification, focal length found). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "er_linalg.h"
#include "er_qe_solve.h"
#include "synth.h"

int main(void)
{
    er_rng rng;
    int t, j, i;
    er_rng_seed(&rng, 99);
    for (t = 0; t < 20; t++) {
        er_qe_sizes s = {640, 480, t % 2 ? 600 : 640, t % 2 ? 500 : 480};
        double p[ER_QE_NPARAM], J[ER_QE_NPARAM], H0[9], H1[9], F[9], a[2];
        er_match m;
        for (j = 0; j < ER_QE_NPARAM; j++)  /* two focals: beta0 != beta1 */
            p[j] = 0.4 * (er_rng_uniform(&rng) - 0.5);
        m.x0 = 600 * er_rng_uniform(&rng);
        m.y0 = 450 * er_rng_uniform(&rng);
        m.x1 = 600 * er_rng_uniform(&rng);
        m.y1 = 450 * er_rng_uniform(&rng);
        er_qe_residual(J, p, &s, &m);
        for (j = 0; j < ER_QE_NPARAM; j++) {
            double q[ER_QE_NPARAM], h = 1e-6, fd;
            memcpy(q, p, sizeof q);
            q[j] += h;
            fd = er_qe_residual(NULL, q, &s, &m);
            q[j] -= 2 * h;
            fd = (fd - er_qe_residual(NULL, q, &s, &m)) / (2 * h);
            check(fabs(fd - J[j]) < 1e-5 * (1 + fabs(fd)), "dE/dp%d: analytic %.9g, "
                  "finite differences %.9g", j, J[j], fd);
        }
        /* the homographies rectify the model's F */
        er_qe_model(F, NULL, p, &s);
        er_qe_homographies(H0, H1, a, p, &s);
        check(er_rect_condition(F, H0, H1) < 1e-12, "F(p) ~ H1^T [i]x H0: %g",
              er_rect_condition(F, H0, H1));
        check(fabs(a[0] - (s.w0 + s.h0) * pow(3, p[5])) < 1e-9 &&
              fabs(a[1] - (s.w0 + s.h0) * pow(3, p[6])) < 1e-9, "alpha");
    }
    /* a rig of the model: K0 = K1 centred, square pixels */
    {
        synth_rig g;
        double ang[3] = {0.03, -0.08, 0.02}, tt[3] = {-1, 0.08, 0.05}, H0[9], H1[9];
        er_match m[100];
        er_rect_input in;
        er_error err;
        char rep[ER_REPORT_SIZE];
        double K[9] = {700, 0, 319.5, 0, 700, 239.5, 0, 0, 1}, worst = 0;
        synth_make_rig(&g, 700, 700, 640, 480, ang, tt);
        memcpy(g.K0, K, sizeof K);
        memcpy(g.K1, K, sizeof K);
        synth_rig_finish(&g);
        synth_matches(m, 100, &g, 640, 480, &rng);
        er_rect_input_set_F(&in, g.F);
        in.m = m;
        in.n = 100;
        in.w0 = in.w1 = 640;
        in.h0 = in.h1 = 480;
        in.report = rep;
        in.lens = NULL;
        check(er_rectify_quasi_euclidean(H0, H1, &in, &err) == ER_OK, "solve: %s", err.msg);
        for (i = 0; i < 100; i++) {
            double u0, v0, u1, v1;
            er_homog_apply(&u0, &v0, H0, m[i].x0, m[i].y0);
            er_homog_apply(&u1, &v1, H1, m[i].x1, m[i].y1);
            worst = fmax(worst, fabs(v0 - v1));
        }
        check(worst < 1e-4, "rows differ by %g px after rectification", worst);
        {   /* the solver's own result: the focal, the model, why it stopped */
            er_qe_result res;
            er_qe_sizes sz = {640, 480, 640, 480};
            double a[2];
            check(er_qe_solve(&res, m, 100, &sz, &err) == ER_OK, "%s", err.msg);
            er_qe_homographies(H0, H1, a, res.p, &sz);
            check(fabs(a[0] - 700) < 1 && fabs(a[1] - 700) < 1, "focal %g %g, true 700",
                  a[0], a[1]);
            check(!res.two_focals && !res.prior_used && strcmp(res.stop, "converged") == 0,
                  "model %d, prior %d, stop %s", res.two_focals, res.prior_used, res.stop);
        }
        printf("%s", rep);
    }
    /* more inliers than ER_QE_MAX_INLIERS: a strided subset is solved (the
     * report says how many), and its homographies rectify every inlier */
    {
        synth_rig g;
        double ang[3] = {0.03, -0.08, 0.02}, tt[3] = {-1, 0.08, 0.05}, H0[9], H1[9], worst = 0;
        const int n = 3 * ER_QE_MAX_INLIERS + 7;
        er_match *m = malloc((size_t)n * sizeof *m);
        er_rect_input in;
        er_error err;
        char rep[ER_REPORT_SIZE];
        double K[9] = {700, 0, 319.5, 0, 700, 239.5, 0, 0, 1};
        check(m != NULL, "alloc");
        synth_make_rig(&g, 700, 700, 640, 480, ang, tt);
        memcpy(g.K0, K, sizeof K);
        memcpy(g.K1, K, sizeof K);
        synth_rig_finish(&g);
        synth_matches(m, n, &g, 640, 480, &rng);
        er_rect_input_set_F(&in, g.F);
        in.m = m;
        in.n = n;
        in.w0 = in.w1 = 640;
        in.h0 = in.h1 = 480;
        in.report = rep;
        in.lens = NULL;
        check(er_rectify_quasi_euclidean(H0, H1, &in, &err) == ER_OK, "solve: %s", err.msg);
        check(strstr(rep, "inliers_used=2000\n") != NULL, "the subset: %s", rep);
        for (i = 0; i < n; i++) {
            double u0, v0, u1, v1;
            er_homog_apply(&u0, &v0, H0, m[i].x0, m[i].y0);
            er_homog_apply(&u1, &v1, H1, m[i].x1, m[i].y1);
            worst = fmax(worst, fabs(v0 - v1));
        }
        check(worst < 1e-4, "subset: rows differ by %g px over all %d inliers", worst, n);
        free(m);
    }
    return check_report("test_quasi_euclidean");
}
