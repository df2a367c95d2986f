/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_lib_plain - a plain C program linked with the algorithm library alone
 * (build/liber.a -lm -pthread: no libpng, OpenCV, Ceres or glog; see the
 * Makefile): synthetic matches -> normalized 8-point F -> Loop-Zhang,
 * checked, oriented and framed in one call (er_rectify_pair) -> equal rows;
 * the calibrated method through the same call (the cameras in in.data);
 * metrics; a refusal; a warp. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "er_calibrated.h"
#include "er_fundamental.h"
#include "er_linalg.h"
#include "er_loop_zhang.h"
#include "er_metrics.h"
#include "er_rectify.h"
#include "er_rectify_pair.h"
#include "er_warp.h"
#include "synth.h"

int main(void)
{
    synth_rig g;
    er_match m[60];
    er_rng r;
    er_rect_input in;
    er_pair_params pp;
    er_pair pr;
    er_error err;
    er_metrics mt;
    double ang[3] = {0.05, -0.1, 0.03}, t[3] = {1, 0.1, 0.05}, H0[9], H1[9], worst = 0;
    int i;
    memset(&in, 0, sizeof in);
    er_rng_seed(&r, 1);
    synth_make_rig(&g, 700, 720, 640, 480, ang, t);
    synth_matches(m, 60, &g, 640, 480, &r);
    {
        double F[9];
        check(er_fund_8point(F, m, 60, 1, &err) == ER_OK && er_rect_input_set_F(&in, F),
              "8-point");
    }
    in.m = m;
    in.n = 60;
    in.lens = NULL;
    in.w0 = in.w1 = 640;
    in.h0 = in.h1 = 480;
    in.report = NULL;
    er_pair_params_default(&pp);
    check(er_rectify_pair(&pr, er_rectify_loop_zhang, &in, &pp, &err) == ER_OK, "%s", err.msg);
    check(pr.condition < 1e-9 && pr.warning[0] == 0, "condition %g, warning '%s'",
          pr.condition, pr.warning);
    memcpy(H0, pr.H0, sizeof H0);
    memcpy(H1, pr.H1, sizeof H1);
    for (i = 0; i < 60; i++) {
        double u0, v0, u1, v1;
        er_homog_apply(&u0, &v0, H0, m[i].x0, m[i].y0);
        er_homog_apply(&u1, &v1, H1, m[i].x1, m[i].y1);
        worst = fmax(worst, fabs(v0 - v1));
    }
    /* matches over the whole of both images: the valid framing keeps a
     * valid canvas and cuts those beyond it off (er_rectify.h, stage 3) */
    check(worst < 1e-6 && pr.frame.valid_fraction[0] >= 0.99 &&
          pr.frame.valid_fraction[1] >= 0.99 && pr.frame.inliers_outside < 30,
          "rows differ by %g, %d outside, valid %g %g", worst, pr.frame.inliers_outside,
          pr.frame.valid_fraction[0], pr.frame.valid_fraction[1]);
    {   /* the calibrated method, the same call: F of the cameras, exact rows */
        er_rect_input c = in;
        er_calib_cameras cams;
        double Fc[9], dv = 0;
        cams.P0 = g.P0;
        cams.P1 = g.P1;
        cams.opt.paper_typo = 0;
        cams.opt.du0 = 0;
        er_calib_fundamental(Fc, g.P0, g.P1);
        check(er_rect_input_set_F(&c, Fc), "the cameras' F");
        c.data = &cams;
        pp.check_inliers = 0;
        check(er_rectify_pair(&pr, er_rectify_calibrated, &c, &pp, &err) == ER_OK,
              "calibrated: %s", err.msg);
        for (i = 0; i < 60; i++) {
            double u0, v0, u1, v1;
            er_homog_apply(&u0, &v0, pr.H0, m[i].x0, m[i].y0);
            er_homog_apply(&u1, &v1, pr.H1, m[i].x1, m[i].y1);
            dv = fmax(dv, fabs(v0 - v1));
        }
        check(dv < 1e-6 && pr.condition < 1e-9, "calibrated: rows differ by %g, condition %g",
              dv, pr.condition);
        c.data = NULL; /* no cameras: refused, not a crash */
        check(er_rectify_pair(&pr, er_rectify_calibrated, &c, &pp, &err) != ER_OK &&
              strstr(err.msg, "cameras"), "no cameras: %s", err.msg);
        pp.check_inliers = 1;
    }
    {   /* the same call refuses an epipole inside image 0, and says so */
        er_rect_input bad = in;
        double e[3] = {300, 200, 1}, F[9], ex[9];
        er_mat3_cross(ex, e); /* F = [e1]x ... with e0 = e: F e = 0 */
        memcpy(F, ex, sizeof F);
        check(er_rect_input_set_F(&bad, F), "rank-2 F");
        check(er_rectify_pair(&pr, er_rectify_loop_zhang, &bad, &pp, &err) != ER_OK &&
              (strstr(err.msg, "epipole") || strstr(err.msg, "fit")), "refusal: %s", err.msg);
    }
    check(er_metrics_compute(&mt, H0, 640, 480) && fabs(mt.orthogonality_deg - 90) < 1e-3,
          "Loop-Zhang orthogonality %g", mt.orthogonality_deg);
    {
        er_image *im = er_image_new(64, 48, 1, &err);
        unsigned char out[32 * 24];
        double Hi[9] = {2, 0, 0.5, 0, 2, 0.5, 0, 0, 1};
        check(im && er_warp_to_bytes(&(er_warp_target){out, 1, NULL, 32, 24, 0, 1},
                                     im, Hi, ER_INTERP_BICUBIC, 1, NULL) == 32 * 24, "warp");
        er_image_delete(im);
    }
    return check_report("test_lib_plain");
}
