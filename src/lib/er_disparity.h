/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_disparity.h - what a dense stereo matcher makes of a rectified pair:
 * its search range from the rectification, its disparity in a file, in
 * colour, and carried back to the original image.
 *
 * Disparity: d = x1' - x0' between the rectified images (the sign of the
 * rectifiers' disparity_min= / disparity_max=), for the pixel (x0', y) of
 * rectified image 0 and its match (x0' + d, y) in rectified image 1.
 *
 * 16-bit file (as KITTI's and Middlebury's tools read a disparity PNG, with
 * a sign): v = round(16 d) + 32768 (1/16 px, the matcher's own step), v = 0
 * invalid; so d = (v - 32768) / 16 for |d| < 2048.
 *
 * Back in the original images (er_disparity_flow): for the pixel p0 of
 * original image 0, q0 = H0 p0, its disparity d at q0 (bilinear among valid
 * neighbours), q1 = q0 + (d, 0), p1 = H1^-1 q1: the matching point of p0 in
 * original image 1, stored as the flow p1 - p0 in KITTI's optical-flow PNG
 * (16-bit RGB: R = 64 u + 32768, G = 64 v + 32768, B = 1 valid / 0 not;
 * Geiger, Lenz, Urtasun, CVPR 2012, devkit).
 */
#ifndef ER_DISPARITY_H
#define ER_DISPARITY_H

#include <stdint.h>

#include "er_error.h"
#include "er_image.h"
#include "er_lens.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The 16-bit code of a disparity (NAN: 0) and back (0: NAN). */
uint16_t er_disparity_code(float d);
float er_disparity_decode(uint16_t v);

/* The integer search range [*dmin, *dmax] of a matcher for the robust range
 * [range[0], range[1]] of the rectification (er_disparity_range, lib/er_rectify.h: the
 * inliers' 0.5-99.5th percentiles with their margin), at the scale s
 * (matched width / rectified width): floor and ceil, widened by 1 px on each
 * side for the matcher's sub-pixel fit at the ends.  ER_ERR with a message
 * when the range is not finite or wider than half the matched width w. */
int er_disparity_search(int *dmin, int *dmax, const double *range, double s, int w,
                        er_error *err);

/* Fraction of the valid (finite) values among n. */
double er_disparity_valid_fraction(const float *disp, long n);

/* The colour preview (W x (H + bar) x 3 bytes into rgb, bar = the legend's
 * height, er_disparity_legend_height(W)): a perceptual ramp from dark blue
 * (dmin) through green to yellow (dmax), black for invalid pixels, and
 * below it the legend: the ramp from dmin to dmax, with white ticks at the
 * multiples of the step er_disparity_legend_step(dmin, dmax). */
int er_disparity_legend_height(int W);
double er_disparity_legend_step(double dmin, double dmax);
void er_disparity_colour(unsigned char *rgb, const float *disp, int W, int H, double dmin,
                         double dmax);

/* The disparity at (u, v) of a W x H map: bilinear among the valid ones of
 * its 4 neighbours, when they hold at least half the weight; NAN otherwise. */
double er_disparity_sample(const float *d, int W, int H, double u, double v);

/* KITTI's flow code of n flows uv (2 floats each, NAN: none) into px (3 n
 * samples: R = 64 u + 32768, G = 64 v + 32768, B = 1 valid; a flow beyond
 * 511 px, which the code cannot hold, is invalid); returns the valid count. */
long er_disparity_flow_code(uint16_t *px, const float *uv, long n);

/* How a disparity map relates to the original pair: the rectifying
 * homographies H0, H1; lens NULL (pinhole) or the lenses of both images
 * (er_lens.h: H0, H1 then map undistorted pixels, and the original pixels
 * are undistorted before H0 and distorted after H1^-1); s, the reduction
 * of the copy the map was computed on (rectified pixel q of the map at
 * (q + 0.5) / s - 0.5; 1: the rectified pair itself); the original sizes
 * w0 x h0 (size0) and w1 x h1 (size1). */
typedef struct {
    const double *H0, *H1;
    const er_lens *lens;
    double s;
    int size0[2], size1[2];
} er_disparity_geometry;

/* Invalidate (NAN) the disparities of a W x H map (in rectified pixels, as
 * above) whose pixel of rectified image 0 or whose match in rectified image
 * 1 falls outside its original image through H0^-1, H1^-1: what the
 * matcher found in the black borders.  Returns the number invalidated, or
 * ER_ERR (a singular homography). */
long er_disparity_mask(float *disp, int W, int H, const er_disparity_geometry *g,
                       er_error *err);

/* The flow of the size0 pixels of original image 0 (uv: 2 floats per
 * pixel, NAN when unknown) from the W x H disparity of rectified image 0
 * (in rectified pixels) and the geometry g.  Returns the number of pixels
 * with a flow, or ER_ERR (H1 singular). */
long er_disparity_flow(float *uv, const float *disp, int W, int H,
                       const er_disparity_geometry *g, er_error *err);

/* The dense step, written once for disparity and rectify_polar: two grey
 * images of one size, copies of at most max_pixels made when they are larger
 * (*g0 and *g1 replaced by them, er_reduce.h), the search [dmin, dmax] of
 * range (the robust disparity range, in the pixels of rectified images of
 * width rect_width that the inputs stand for: er_disparity_search at the
 * scale s = matched width / rect_width), then the matcher, a service of
 * the caller (the glue's er_sgbm_dense: OpenCV's semi-global matcher, ctx
 * its parameters), so that the library stays plain C. */
typedef int (*er_dense_fn)(float *d, const er_image *g0, const er_image *g1, int dmin,
                           int dmax, const void *ctx, er_error *err);

/* The matcher's memory grows with the matched width times the disparities
 * searched (OpenCV's semi-global matcher keeps a row of costs per path for
 * each: measured 3.5 GB for a 20000 px wide strip over 8567 disparities,
 * about 20 bytes each); above ER_DENSE_MAX_COST (about 1 GB, 50 times the
 * demo's largest preview over half its width) the pair is refused with that
 * figure, before the matcher allocates it. */
#define ER_DENSE_MAX_COST 5e7
#define ER_DENSE_BYTES_PER_COST 20

typedef struct {
    er_dense_fn match;   /* required */
    const void *ctx;     /* its parameters */
    double max_pixels;   /* the matched copies' budget (0: the images themselves) */
    double rect_width;   /* the rectified width the inputs stand for (0: theirs) */
} er_dense_params;

typedef struct {
    float *d;            /* w x h disparities x1 - x0 in the matched pixels, NaN
                            where none (free()) */
    int w, h;            /* the matched size */
    double s;            /* matched width / rectified width */
    int dmin, dmax;      /* the search, matched pixels */
} er_dense;

int er_dense_disparity(er_dense *out, er_image **g0, er_image **g1, const double *range,
                       const er_dense_params *p, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
