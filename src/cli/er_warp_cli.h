/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_warp_cli.h - the work of warp_epipolar on a decoded image, shared with
 * rectify_pair: the resampling of one image through its homography (and
 * lens) onto its canvas, with its anti-aliasing, the epipolar lines and
 * crosses drawn on it and on the original, and the outputs written
 * (out.png, --plain, --mask, --original; er_cli_run commits them). */
#ifndef ER_WARP_CLI_H
#define ER_WARP_CLI_H

#include "er_error.h"
#include "er_image.h"
#include "er_lens.h"
#include "er_match.h"

/* warp_epipolar's options (its table says what each means). */
typedef struct {
    int size[2], source_size[2], lines, noaa, supersample, level, threads, timing;
    double fill, plain_max_pixels, max_pixels, original_max_pixels;
    const char *interp, *mask, *matches, *inliers, *original, *plain, *lens, *side_name;
    int side;       /* --side, 0 when not given */
} er_warp_opts;


/* One image to warp: the names (for the messages, and the output written),
 * H (original, undistorted pixels -> output pixels, normalised) and the
 * lens, the output's size before --max-pixels, the overlays' matches in
 * the original's pixels (owned by the job: the run frees them). */
typedef struct {
    const char *image, *homography, *out;
    double H[9];
    er_lens L;
    int have_lens;          /* L is not a pinhole */
    int W, H_out;
    er_match *m, *inl;      /* NULL: none */
    int nm, ni;
    int quiet;              /* print nothing */
    int keep;               /* hand the output back in result */
    er_image *result;       /* out, with keep: the output as written (grey or
                               RGB samples), the caller deletes it */
    double valid_fraction;  /* out: the output's pixels inside the input */
} er_warp_job;

/* The warp of in (owned: prepared in place, then deleted) by job under o;
 * prints output_size=, valid_fraction=, antialias_samples= (and with
 * timing resample_seconds=) unless quiet. */
int er_warp_cli_run(er_warp_job *job, er_image *in, const er_warp_opts *o, er_error *err);

#endif
