/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_polar_warp - the polar images in the library (er_polar_warp.h): a
 * forward-moving synthetic rig (epipoles inside both images), its rows
 * resampled on 1, 2 and 3 threads give the same bytes; exact matches have
 * a rectification error under 1e-3 rows (2e-5 measured: the rows' angles
 * are interpolated) and every one is located; a canvas of the wrong size
 * and a frame through a pinhole lens are handled as documented. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "er_polar.h"
#include "er_polar_warp.h"
#include "synth.h"

int main(void)
{
    synth_rig g;
    er_match m[80];
    er_rng r;
    er_error err;
    er_polar p;
    er_polar_frame f;
    double ang[3] = {0.01, -0.02, 0.005}, t[3] = {0.05, -0.03, 1}, F[9];
    const int size[2][2] = {{160, 120}, {160, 120}};
    er_image *im = er_image_new(160, 120, 3, &err);
    er_canvas *cv[3] = {NULL, NULL, NULL};
    int i, k;
    check(im != NULL, "image");
    for (i = 0; i < 160 * 120 * 3; i++) /* a texture */
        im->data[i] = (float)(127 + 100 * sin(0.37 * (i / 3 % 160)) * cos(0.23 * (i / 480)) +
                              20 * (i % 3));
    er_rng_seed(&r, 3);
    synth_make_rig(&g, 150, 150, 160, 120, ang, t);
    synth_matches(m, 80, &g, 160, 120, &r);
    memcpy(F, g.F, sizeof F);
    er_polar_frame_set(&f, NULL, size, F, m, 80);
    check(!f.on && f.w[0] == 160 && f.h[1] == 120, "pinhole frame: the images");
    {
        const er_polar_input in = {F, m, 80, 160, 120, 160, 120, 40000};
        check(er_polar_build(&p, &in, &err) == ER_OK, "build: %s", err.msg);
    }
    check(er_warp_prepare(im, ER_INTERP_BICUBIC, 1, &err) == ER_OK, "prepare");
    for (k = 0; k < 3; k++) {
        const er_polar_warp_params q = {1, ER_INTERP_BICUBIC, k + 1};
        double v;
        cv[k] = er_canvas_new(p.width[1], p.rows, &err);
        v = er_polar_resample(cv[k], im, &p, &f, &q, &err);
        check(v > 0.3 && v <= 1, "%d threads: valid fraction %g (%s)", k + 1, v, err.msg);
    }
    check(memcmp(cv[0]->rgb, cv[1]->rgb, (size_t)3 * p.width[1] * p.rows) == 0 &&
          memcmp(cv[0]->rgb, cv[2]->rgb, (size_t)3 * p.width[1] * p.rows) == 0,
          "the same bytes on 1, 2 and 3 threads");
    {
        const er_polar_warp_params q = {1, ER_INTERP_BICUBIC, 2};
        er_canvas *bad = er_canvas_new(p.width[1] + 1, p.rows, &err);
        check(bad && er_polar_resample(bad, im, &p, &f, &q, &err) < 0 &&
              strstr(err.msg, "canvas"), "a canvas of the wrong size refused: %s", err.msg);
        er_canvas_delete(bad);
    }
    {
        er_polar_figures fg;
        check(er_polar_figures_compute(&fg, &p, m, 80, 1, &err) == ER_OK, "figures");
        check(fg.located == 80 && fg.conflicts == 0 && fg.rms_rows < 1e-3 &&
              fg.input_rms_px < 1e-3 && fg.has_disparity,
              "exact matches: %d located, %d conflicts, rows %g, px %g", fg.located,
              fg.conflicts, fg.rms_rows, fg.input_rms_px);
    }
    {   /* pinhole lenses are no frame change */
        er_lens L[2];
        double F2[9];
        er_match m2[80];
        er_lens_init(&L[0], 160, 120, 0);
        er_lens_init(&L[1], 160, 120, 0);
        memcpy(F2, g.F, sizeof F2);
        memcpy(m2, m, sizeof m2);
        er_polar_frame_set(&f, L, size, F2, m2, 80);
        check(!f.on && memcmp(m2, m, sizeof m2) == 0, "pinhole lenses: no frame change");
    }
    for (k = 0; k < 3; k++)
        er_canvas_delete(cv[k]);
    er_polar_free(&p);
    er_image_delete(im);
    return check_report("test_polar_warp");
}
