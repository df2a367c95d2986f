/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_warp.h - resampling of an image through a homography.
 *
 * Inverse mapping: the output pixel p (centre at integer coordinates) takes
 * the value of the input at H^-1 p, where H maps input pixel coordinates to
 * output pixel coordinates.  Interpolation:
 *   ER_INTERP_BILINEAR  bilinear (seed 001, §4);
 *   ER_INTERP_BICUBIC   Keys' cubic convolution, a = -0.5 (R. Keys, "Cubic
 *                       convolution interpolation for digital image
 *                       processing", IEEE TASSP 29(6), 1981);
 *   ER_INTERP_SPLINE    quintic B-spline (order 5), with the exact
 *                       prefilter of Unser, "Splines: a perfect fit for
 *                       signal and image processing", IEEE SPM 16(6), 1999.
 * Outside the input domain [-0.5, w - 0.5] x [-0.5, h - 0.5] the output gets
 * 'fill'; inside, taps beyond the border read the mirrored image (half-sample
 * symmetric).
 * Anti-aliasing, where H shrinks the image: at each output pixel, s is the
 * largest singular value of the Jacobian of H^-1 (input pixels per output
 * pixel).  Sampling without aliasing needs a blur of the input by a Gaussian
 * of sigma = 0.8 sqrt(s^2 - 1) input pixels (the rule of IPOL's homography
 * tool); here it is a tent of the same variance, half-width r = sqrt(6)
 * sigma, integrated by n x n interpolated samples (n = ceil(2 r), 2 to 16)
 * at each output pixel: a filter that follows the local scale of the
 * projective map, where one blur of the whole input, sized for its most
 * shrunk part, would blur the rest.  Below sigma = 0.3 (s < 1.068) one
 * sample is taken: the Gaussian's side weights, exp(-1 / (2 sigma^2)), would
 * be under 0.4%, invisible in 8-bit output.
 */
#ifndef ER_WARP_H
#define ER_WARP_H

/* The anti-aliasing's threshold (above): local scales s <= this take one
 * sample, sigma = 0.8 sqrt(s^2 - 1) <= 0.3 px; and the margin under it at
 * which a 33 x 33 grid of an output's local scales lets the whole output,
 * or a row, skip the test (a homography's scale varies smoothly). */
/* The local scale of a map is sampled on a grid of (ER_WARP_SCALE_GRID +
 * 1)^2 output points (33 x 33; a row: 33 points): the levels' range and the
 * anti-aliasing's per-row decision (er_warp.c, er_warp_lens.c). */
#define ER_WARP_SCALE_GRID 32
#define ER_WARP_AA_SCALE 1.068
#define ER_WARP_AA_SKIP_SCALE 1.06

#include "er_error.h"
#include "er_image.h"
#include "er_lens.h"

typedef enum { ER_INTERP_BILINEAR, ER_INTERP_BICUBIC, ER_INTERP_SPLINE } er_interp;

/* Prefiltered levels for anti-aliasing (the default of warp_epipolar):
 * level k is the input blurred by IPOL's rule for a zoom-out by
 * s_k = 2^(k/2), sigma_k = 0.8 sqrt(s_k^2 - 1) input pixels, and kept at the
 * resolution of its octave (every other pixel kept every two levels: the
 * blur is already that of the zoom-out by 2, and pixel x' of octave o sits
 * at x = 2^o x').  An output pixel of local scale s > 1.068
 * takes the level t = 2 log2(s), blended linearly between its two
 * neighbours: two samples per pixel whatever the shrink, where the n x n
 * supersampling takes up to 256.  Memory: about 2.7 times
 * the input.  A nearly uniform zoom-out takes one level instead (sigma1,
 * er_warp_levels_build): one sample per pixel.  Level 0 is the caller's
 * input (prepared by the caller after the levels are built). */
#define ER_WARP_LEVELS 16

/* The most threads a resampling or prefilter uses (more are taken as this). */
#define ER_WARP_MAX_THREADS 16 /* = ER_MAX_THREADS (er_parallel.h) */
typedef struct {
    int n;
    er_image *level[ER_WARP_LEVELS];
    double sigma1; /* > 0: one level only, level 1 = the input blurred by
                      sigma1 (the blur is nearly uniform over the output), */
    int octave1;   /* at the resolution of this octave (x' = x / 2^octave1) */
} er_warp_levels;

/* Build the levels needed for local scales in [scales[0], scales[1]]
 * (er_warp_scale_range) from the input in, not yet prepared, on nthreads
 * threads; levels 1.. are owned by L (er_warp_levels_free).  When the blur
 * the shrunk pixels need varies by at most 0.1 pixel of octave o over the
 * output (2^o <= the smallest scale; a nearly uniform zoom-out, as most
 * rectifications), one level - the pyramid up to octave o, then the blur
 * that brings it to the mean of that range - replaces the pyramid: one
 * sample per pixel. */
int er_warp_levels_build(er_warp_levels *L, er_image *in, er_interp interp,
                         const double *scales, int nthreads, er_error *err);
void er_warp_levels_free(er_warp_levels *L);

/* The largest local scale of H^-1 over a 33 x 33 grid of the W x H output. */
double er_warp_max_scale(const double *Hinv, int W, int H);
/* The smallest and largest local scales over the same grid. */
void er_warp_scale_range(const double *Hinv, int W, int H, double *smin, double *smax);

/* Where a resampling writes: W x H pixels of c_out 8-bit samples (c_out = 3
 * with a grey input replicates it), rounded and clamped, 'fill' where the
 * pixel maps outside the input; mask (may be NULL) gets 255 where it maps
 * inside, else 0; rows shared among nthreads POSIX threads. */
typedef struct {
    unsigned char *out;
    int c_out;
    unsigned char *mask;
    int W, H;
    float fill;
    int nthreads;
} er_warp_target;

/* er_warp_to_bytes with the levels' anti-aliasing. */
long er_warp_levels_to_bytes(const er_warp_target *t, const er_warp_levels *levels,
                             const double *Hinv, er_interp interp, int *max_samples);

/* The interpolation of a name: "bilinear", "bicubic", anything else spline
 * (the option tables of the executables list the three). */
er_interp er_interp_named(const char *name);

/* Prepare the input for sampling, in place: the B-spline prefilter for
 * ER_INTERP_SPLINE (nothing for the others), on nthreads threads (the rows
 * shared among them, then blocks of columns). */
int er_warp_prepare(er_image *in, er_interp interp, int nthreads, er_error *err);

/* Warp the whole output into t (above).  Hinv is the inverse of H;
 * antialias: see above; *max_samples (may be NULL) is raised to the largest
 * n used.  Returns the number of valid pixels, or -1 when out of memory. */
long er_warp_to_bytes(const er_warp_target *t, const er_image *prepared, const double *Hinv,
                      er_interp interp, int antialias, int *max_samples);

/* W output samples along a straight line of a prepared input (1 or 3
 * channels): sample j is the value at u = A[0] j + A[1], v = A[2] j + A[3],
 * rounded and clamped into c_out 8-bit channels (c_out = 3 with a grey
 * input replicates it), 'fill' outside the input domain.  The kernels of
 * er_warp_to_bytes without anti-aliasing (polar rectification: a row of its
 * output is a half-line of the input).  Returns the number of samples inside
 * the domain, -1 for another channel count. */
long er_warp_line_to_bytes(const er_warp_target *t, const er_image *prepared,
                           const double *A, er_interp interp);

/* The value at p[0], p[1] of the input (levels->level[0], prepared) seen at
 * the local scale p[2] (input pixels per output pixel): above 1.068, from
 * the levels, as er_warp_levels_to_bytes; 'fill' outside the input
 * domain.  For maps other than homographies (a lens).  Returns 1 inside. */
int er_warp_levels_sample(float *out, const er_warp_levels *L, const double *p,
                          er_interp interp, float fill);

/* The resampling of an image recorded through a lens L (er_lens.h): the
 * output pixel q takes the value of the input at distort(H^-1 q), H mapping
 * undistorted input pixels to output pixels, seen at the local scale of
 * that map (the largest singular value of its Jacobian, by differences
 * between neighbouring output pixels) - the anti-aliasing of the levels
 * (levels built for er_warp_lens_scale_range, or one level, the prepared
 * input, for none); into t as er_warp_to_bytes.  Returns the number of
 * pixels inside the input, -1 for another channel count or out of memory. */
long er_warp_lens_to_bytes(const er_warp_target *t, const er_warp_levels *levels,
                           const double *Hi, const er_lens *L, er_interp interp);

/* The smallest and largest local scales of q -> distort(H^-1 q) over a
 * 33 x 33 grid of the W x H output (the levels' range). */
void er_warp_lens_scale_range(const double *Hi, const er_lens *L, int W, int H, double *smin,
                              double *smax);

#endif
