/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_rectify - the uncalibrated rectifiers on exact synthetic pairs:
 * F ~ H1^T [i]_x H0 to 1e-9 after orientation and framing, equal rows for
 * exact matches, orientation kept (epipole left or right, camera rolled by
 * 180 degrees), Loop-Zhang's midlines perpendicular, Gluckman-Nayar's area
 * term below the others', epipoles inside refused. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "er_linalg.h"
#include "er_metrics.h"
#include "er_gluckman.h"
#include "er_hartley.h"
#include "er_loop_zhang.h"
#include "er_metrics.h"
#include "synth.h"

static const char *names[3] = {"hartley", "loop_zhang", "gluckman"};
static const er_rectifier methods[3] = {er_rectify_hartley, er_rectify_loop_zhang,
                                        er_rectify_gluckman};

/* Jacobian of H at (x, y): [a b; c d]. */
static void jac(double *J, const double *H, double x, double y)
{
    double z = H[6] * x + H[7] * y + H[8];
    double u = H[0] * x + H[1] * y + H[2], v = H[3] * x + H[4] * y + H[5];
    J[0] = (H[0] * z - u * H[6]) / (z * z);
    J[1] = (H[1] * z - u * H[7]) / (z * z);
    J[2] = (H[3] * z - v * H[6]) / (z * z);
    J[3] = (H[4] * z - v * H[7]) / (z * z);
}

/* Rectify a synthetic pair with every method; returns the area terms. */
static void pair(const char *label, const double *ang, const double *t, double roll1,
                 int same_camera, double *area, int expect_upright1)
{
    synth_rig g;
    er_match m[80];
    er_rng rng;
    er_rect_input in;
    int k, i;
    er_rng_seed(&rng, 17);
    memset(&in, 0, sizeof in);
    synth_make_rig(&g, 800, 820, 640, 480, ang, t);
    if (same_camera) { /* Gluckman & Nayar assume one camera: K1 = K0 */
        memcpy(g.K1, g.K0, sizeof g.K0);
        synth_rig_finish(&g);
    }
    if (roll1 != 0) { /* camera 1 rolled about its optical axis: R <- Rz R, t <- Rz t */
        double Rz[9] = {cos(roll1), -sin(roll1), 0, sin(roll1), cos(roll1), 0, 0, 0, 1};
        er_mat3_mul(g.R, Rz, g.R);
        er_mat3_apply(g.t, Rz, g.t);
        synth_rig_finish(&g);
    }
    synth_matches(m, 80, &g, 640, 480, &rng);
    er_rect_input_set_F(&in, g.F);
    in.m = m;
    in.n = 80;
    in.w0 = in.w1 = 640;
    in.h0 = in.h1 = 480;
    check(er_rect_check_epipoles(&in, 0.02, NULL) == ER_OK,
          "%s: epipoles outside", label);
    for (k = 0; k < 3; k++) {
        double H0[9], H1[9], J[4], maxdy = 0;
        int W, H;
        er_error err;
        er_metrics mt;
        check(methods[k](H0, H1, &in, &err) == ER_OK, "%s %s: %s", label, names[k], err.msg);
        check(er_rect_condition(in.F, H0, H1) < 1e-9, "%s %s: raw condition %g", label,
              names[k], er_rect_condition(in.F, H0, H1));
        check(er_rect_orient(H0, H1, &in, &err) == ER_OK, "%s %s: orient %s", label, names[k], err.msg);
        {
            er_frame_options fo = {ER_FRAME_FULL, 4, 0};
            er_frame_result fr;
            check(er_rect_frame(H0, H1, &fr, &in, &fo, &err) == ER_OK,
                  "%s %s: frame %s", label, names[k], err.msg);
            W = fr.W;
            H = fr.H;
            check(fr.inliers_outside == 0, "%s %s: %d inliers outside", label, names[k],
                  fr.inliers_outside);
        }
        check(er_rect_condition(in.F, H0, H1) < 1e-9, "%s %s: F ~ H1^T [i]x H0: %g", label,
              names[k], er_rect_condition(in.F, H0, H1));
        for (i = 0; i < 80; i++) {
            double u0, v0, u1, v1;
            er_homog_apply(&u0, &v0, H0, m[i].x0, m[i].y0);
            er_homog_apply(&u1, &v1, H1, m[i].x1, m[i].y1);
            maxdy = fmax(maxdy, fabs(v0 - v1));
            /* inside the output */
            if (u0 < -1 || u0 > W || v0 < -1 || v0 > H)
                maxdy = HUGE_VAL;
        }
        check(maxdy < 1e-6, "%s %s: rows differ by %g px", label, names[k], maxdy);
        /* orientation: image 0 keeps both axes, no image mirrored */
        jac(J, H0, 320, 240);
        check(J[0] > 0 && J[3] > 0, "%s %s: image 0 axes flipped (%g %g)", label, names[k],
              J[0], J[3]);
        jac(J, H1, 320, 240);
        check(J[0] * J[3] - J[1] * J[2] > 0, "%s %s: image 1 mirrored", label, names[k]);
        if (expect_upright1)
            check(J[0] > 0 && J[3] > 0, "%s %s: image 1 axes flipped (%g %g)", label,
                  names[k], J[0], J[3]);
        else
            check(J[0] < 0 && J[3] < 0, "%s %s: image 1 should be turned by 180 degrees",
                  label, names[k]);
        check(er_metrics_compute(&mt, H0, 640, 480), "metrics");
        if (k == 1) {
            er_metrics m1;
            er_metrics_compute(&m1, H1, 640, 480);
            check(fabs(mt.orthogonality_deg - 90) < 1e-6 && fabs(m1.orthogonality_deg - 90) < 1e-6,
                  "%s loop_zhang: orthogonality %g %g", label, mt.orthogonality_deg,
                  m1.orthogonality_deg);
            /* eq. 80: the images of the midlines keep the aspect (w-1)/(h-1) */
            {
                const double *Hs[2] = {H0, H1};
                int q;
                for (q = 0; q < 2; q++) {
                    double ax, ay, bx, by, cx, cy, dx, dy;
                    er_homog_apply(&ax, &ay, Hs[q], 319.5, 0);
                    er_homog_apply(&bx, &by, Hs[q], 639, 239.5);
                    er_homog_apply(&cx, &cy, Hs[q], 319.5, 479);
                    er_homog_apply(&dx, &dy, Hs[q], 0, 239.5);
                    check(fabs(hypot(bx - dx, by - dy) / hypot(cx - ax, cy - ay) - 639.0 / 479.0)
                              < 1e-9, "%s loop_zhang: midline aspect of image %d", label, q);
                }
            }
        }
        {
            er_metrics m1;
            er_metrics_compute(&m1, H1, 640, 480);
            area[k] = mt.area_term + m1.area_term;
        }
    }
}

int main(void)
{
    double area[3];
    /* epipole to the right of image 0 (camera 1 to the right) */
    double a1[3] = {0.02, 0.12, -0.03}, t1[3] = {-1, 0.05, 0.1};
    /* epipole on the left side */
    double a2[3] = {-0.03, -0.15, 0.05}, t2[3] = {1, -0.1, 0.15};
    /* nearly rectified */
    double a3[3] = {0.01, 0.01, 0.005}, t3[3] = {-1, 0.02, 0.01};
    int k;
    const char *lab[3] = {"right epipole", "left epipole", "nearly rectified"};
    const double *as[3] = {a1, a2, a3}, *ts[3] = {t1, t2, t3};
    for (k = 0; k < 3; k++) {
        /* two cameras with different intrinsics: exactness and orientation */
        pair(lab[k], as[k], ts[k], 0, 0, area, 1);
        printf("%s, K0 != K1: area terms Hartley %.4g, Loop-Zhang %.4g, Gluckman-Nayar %.4g\n",
               lab[k], area[0], area[1], area[2]);
        /* Gluckman-Nayar minimise the area term within the family of eq. 61
         * (same x and y scale in both images); the others have a free x scale
         * per image and can do better (Hartley when the focal lengths differ,
         * Loop-Zhang by < 2% here): a lower area term is not a theorem.  On
         * the left-epipole pair it is lower than both: */
        if (k == 1)
            check(area[2] < area[0] && area[2] < area[1], "%s: Gluckman-Nayar area term "
                  "%g not below Hartley %g and Loop-Zhang %g", lab[k], area[2], area[0],
                  area[1]);
        pair(lab[k], as[k], ts[k], 0, 1, area, 1);
        printf("%s, K0 = K1: area terms Hartley %.4g, Loop-Zhang %.4g, Gluckman-Nayar %.4g\n",
               lab[k], area[0], area[1], area[2]);
        /* and never far above the best of the others */
        check(area[2] < 1.02 * fmin(area[0], area[1]) || area[2] < 1e-3, "%s: Gluckman-Nayar "
              "area term %g far above Hartley %g, Loop-Zhang %g", lab[k], area[2], area[0],
              area[1]);
    }
    pair("camera 1 rolled by 180 degrees", a1, t1, 3.14159265358979323846, 0, area, 0);
    /* an epipole 9 px from the image: refused by the default margin; with no
     * margin, the framing (which keeps the total area) gives a 974x1210
     * output, 3.8 times the input: the area bound (4 by default, 3 here)
     * refuses it and says why */
    {
        double a[3] = {0, 0, 0}, t[3] = {1, 0, -2.43}, H0[9], H1[9]; /* epipoles 9 and 14 px left */
        synth_rig g;
        er_match m[40];
        er_rect_input in;
        er_error err;
        er_rng rng;
        int W, H, r;
        er_rng_seed(&rng, 3);
        synth_make_rig(&g, 800, 800, 640, 480, a, t);
        synth_matches(m, 40, &g, 640, 480, &rng);
        er_rect_input_set_F(&in, g.F);
        in.m = m;
        in.n = 40;
        in.w0 = in.w1 = 640;
        in.h0 = in.h1 = 480;
        in.report = NULL;
        in.lens = NULL;
        /* refused by the default margin (2% of the diagonal) ... */
        check(er_rect_check_epipoles(&in, 0.02, &err) != ER_OK &&
              strstr(err.msg, "too close to image"), "margin: %s", err.msg);
        /* ... and, with no margin, by the framing */
        r = er_rect_check_epipoles(&in, 0, &err);
        check(r == ER_OK, "epipole outside: %s", err.msg);
        if (r == ER_OK) {
            er_rectify_hartley(H0, H1, &in, &err);
            er_rect_orient(H0, H1, &in, &err);
            er_frame_options fo = {ER_FRAME_FULL, 3, 0};
            er_frame_result fr;
            r = er_rect_frame(H0, H1, &fr, &in, &fo, &err);
            W = fr.W;
            H = fr.H;
            check(r != ER_OK && strstr(err.msg, "more than 3 times the input area") &&
                  strstr(err.msg, "epipole is too close"),
                  "absurd output refused: %s (%dx%d)", r == ER_OK ? "accepted" : err.msg, W, H);
        }
    }
    /* forward motion: epipoles inside both images */
    {
        double a[3] = {0.01, 0.02, 0}, t[3] = {0.05, 0.02, -1};
        synth_rig g;
        er_error err;
        er_rect_input fin;
        synth_make_rig(&g, 800, 800, 640, 480, a, t);
        memset(&fin, 0, sizeof fin);
        fin.w0 = fin.w1 = 640;
        fin.h0 = fin.h1 = 480;
        er_rect_input_set_F(&fin, g.F);
        check(er_rect_check_epipoles(&fin, 0.02, &err) != ER_OK &&
              strstr(err.msg, "epipole inside image 0"), "forward motion: %s", err.msg);
    }
    return check_report("test_rectify");
}
