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
 * symmetric).  Where H shrinks the image (smallest singular value s of its
 * Jacobian over the input below 1), the input is first blurred by a
 * Gaussian of standard deviation 0.8 sqrt(1/s^2 - 1) (anti-aliasing as in
 * IPOL's homography tool); it is one blur for the whole image, sized for the
 * strongest shrinking.  A blur below 0.3 px (s above 0.936) is skipped: its
 * side weights, exp(-1 / (2 sigma^2)), are under 0.4%, invisible in 8 bits.
 */
#ifndef ER_WARP_H
#define ER_WARP_H

#include "er_error.h"
#include "er_image.h"

typedef enum { ER_INTERP_BILINEAR, ER_INTERP_BICUBIC, ER_INTERP_SPLINE } er_interp;

/* Smallest singular value of the Jacobian of H over the w x h input (checked
 * on a grid), i.e. its strongest local shrinking; HUGE_VAL if H is invalid. */
double er_warp_min_scale(const double *H, int w, int h);

/* Prepare the input for sampling, in place: anti-aliasing blur when H
 * shrinks (antialias != 0), B-spline prefilter for ER_INTERP_SPLINE.
 * *sigma receives the blur applied (0 if none). */
int er_warp_prepare(er_image *in, const double *H, er_interp interp,
                    int antialias, double *sigma, er_error *err);

/* Compute output row y (W pixels, in->c channels) into row[W * c]; mask
 * (may be NULL) gets 255 where the pixel maps inside the input, else 0.
 * Hinv is the inverse of H.  Returns the number of valid pixels. */
int er_warp_row(float *row, unsigned char *mask, int W, int y,
                const er_image *prepared, const double *Hinv, er_interp interp,
                float fill);

/* Warp the whole output: W x H pixels of c_out 8-bit samples (c_out = 3
 * with a grey input replicates it), rounded and clamped; mask as in
 * er_warp_row (may be NULL).  Rows are shared among nthreads POSIX threads.
 * Returns the number of valid pixels, or -1 when a thread cannot start. */
long er_warp_to_bytes(unsigned char *out, int c_out, unsigned char *mask, int W,
                      int H, const er_image *prepared, const double *Hinv,
                      er_interp interp, float fill, int nthreads);

#endif
