/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_matching.h - the matches of two images: SIFT keypoints (Lowe, IJCV
 * 2004, doi:10.1023/B:VISI.0000029664.99615.94) on copies reduced to at most
 * max_pixels, nearest neighbours by Lowe's ratio test (exhaustive, er_nn.h,
 * or an approximate search), optionally guided by an F, the sub-pixel
 * refinement of x1 (er_subpixel.h), and the coordinates taken back to the
 * full images.  The keypoints and the approximate search are services of
 * the caller, through function pointers (the glue provides OpenCV's SIFT,
 * er_sift_detect_pair, and FLANN, er_flann_match), so that the library
 * stays plain C.
 *
 *     er_match_params p;
 *     er_match_result r;
 *     er_match_params_default(&p);
 *     p.detect = er_sift_detect_pair;          (glue/er_sift.h)
 *     p.flann = er_flann_match;                (glue/er_flann.h, or NULL)
 *     if (er_match_images(&r, &grey0, &grey1, &p, &err) == ER_OK)
 *         ... r.m[0 .. r.n - 1] ...; er_match_result_free(&r);
 */
#ifndef ER_MATCHING_H
#define ER_MATCHING_H

#include "er_error.h"
#include "er_features.h"
#include "er_image.h"
#include "er_match.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Keypoints and descriptors of two grey images (at most max_features per
 * image, the strongest; 0: all): new feature sets the caller deletes. */
typedef int (*er_detect_fn)(er_features **out0, er_features **out1, const er_image *grey0,
                            const er_image *grey1, int max_features, er_error *err);

/* Approximate nearest neighbours by the ratio test: a new array of *n
 * matches (free()), trees kd-trees, checks leaves visited per query. */
typedef int (*er_flann_fn)(er_match **out, int *n, const er_features *f0,
                           const er_features *f1, double ratio, int mutual, int trees,
                           int checks, er_error *err);

typedef enum { ER_NN_AUTO, ER_NN_EXACT, ER_NN_FLANN } er_nn_search;

/* Exhaustive search up to this many keypoints in both images, the
 * approximate one above (ER_NN_AUTO): 5000 x 5000 pairs take about 0.2 s. */
#define ER_NN_AUTO_EXACT_MAX 5000
/* The kd-trees of the approximate search. */
#define ER_NN_FLANN_TREES 4

typedef struct {
    er_detect_fn detect;   /* required */
    er_flann_fn flann;     /* NULL: the exhaustive search always */
    double ratio;          /* Lowe's ratio, d1 < ratio d2 (0.8) */
    int mutual;            /* mutual nearest neighbours only (0) */
    int max_features;      /* strongest keypoints kept per image (0: all) */
    er_nn_search search;   /* ER_NN_AUTO */
    int flann_checks;      /* 64 */
    int subpixel;          /* the affine refinement of x1 (1) */
    double max_pixels;     /* SIFT on copies of at most this many pixels (0:
                              the images themselves) */
    const double *guided;  /* NULL; or an F (x1^T F x0 = 0, full images'
                              pixels): each keypoint of image 0 matched among
                              those of image 1 within `band` px of its line */
    double band;           /* 3 */
} er_match_params;

void er_match_params_default(er_match_params *p);

typedef struct {
    er_match *m;           /* n matches, full images' pixels (free(), or
                              er_match_result_free) */
    int n;
    int keypoints[2];
    int matched_size[2][2]; /* the sizes SIFT ran at */
    const char *search;    /* "exact", "flann" or "guided" */
    int refined, rejected; /* with subpixel: refined, and removed */
    double median_move;    /* with subpixel: median move of x1, px of the
                              matched images */
} er_match_result;

/* The matches of im0 and im1 (grey, or colour: converted to grey as
 * er_image_grey).  Their coordinates carry ER_MATCH_DIGITS significant
 * digits (er_match_round), the precision of the match file, so that the
 * matches of a file and of memory are the same numbers. */
int er_match_images(er_match_result *out, const er_image *im0, const er_image *im1,
                    const er_match_params *p, er_error *err);

/* The same, taking the images over: *im0 and *im1 are deleted (and set to
 * NULL) as soon as the copies SIFT runs on exist, whatever the outcome - a
 * caller that needs the images no more keeps them out of SIFT's peak (96 MB
 * for a grey 12 Mpx pair matched at 3 Mpx). */
int er_match_images_release(er_match_result *out, er_image **im0, er_image **im1,
                            const er_match_params *p, er_error *err);

void er_match_result_free(er_match_result *r);

/* The match file's precision (er_io.h writes %.10g): coordinates rounded to
 * it, as writing and reading the file would (1e-7 px at 1000 px). */
#define ER_MATCH_DIGITS 10
void er_match_round(er_match *m, int n);

#ifdef __cplusplus
}
#endif

#endif
