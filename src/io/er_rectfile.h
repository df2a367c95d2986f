/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rectfile.h - the rectification file: one small text file per pair that
 * holds a whole rectification (er_rectification.h), written by every
 * rectifier (--rect) and read by the tools downstream in place of a
 * homography.
 *
 * Format, version 1: key=value lines (the keys the programs print on
 * stdout), '#' comments and blank lines ignored, every key exactly once, in
 * any order:
 *     rectification=1                       the version (first key written)
 *     method=loop_zhang                     the rectifier
 *     framing=valid                         full | valid | input | polar | raw
 *                                           (raw: rectify_calibrated --raw)
 *     F=f11 f12 f13 f21 ... f33             x1^T F x0 = 0 (undistorted pixels)
 *     image0_size=w h                       the original image 0
 *     image0_lens=pinhole                   or a lens line of er_io.h:
 *                                           division lambda cx cy r0 |
 *                                           opencv fx fy cx cy n k1 ... kn
 *     image0_H=h11 ... h33                  undistorted pixels -> canvas;
 *                                           "none" for polar (its maps)
 *     image0_canvas=W H                     the rectified image 0
 *     image1_size=, image1_lens=, image1_H=, image1_canvas=  the same
 * Numbers are written %.17g: write, read and write again gives the same
 * bytes.  A reader refuses another version, a missing, repeated or unknown
 * key, a number that does not parse or is not finite, and an inconsistent
 * record (er_rectification_check), with one line naming the file.
 *
 * OpenCV's form (--opencv, write only): a cv::FileStorage YAML with
 * method, size0, size1, canvas (as [w, h]), F, H0, H1, and for each image its
 * lens in OpenCV's terms, K0 D0 (k1 k2 p1 p2 k3 ...), D0_error_px (0 for a
 * pinhole or an OpenCV lens: exact; for a division lens, the largest
 * distance between the two models' recorded pixels over the image,
 * er_lens_to_opencv), and P0 = H0 K0, so that
 *     cv2.warpPerspective(im0, H0, canvas)                  (pinhole)
 *     m = cv2.initUndistortRectifyMap(K0, D0, None, P0, canvas, cv2.CV_32FC1)
 *     cv2.remap(im0, m[0], m[1], cv2.INTER_LINEAR)           (with a lens)
 * give the rectified image (initUndistortRectifyMap samples the recording
 * at K0 distort(K0^-1 P0^-1 q) = distort(H0^-1 q)).
 */
#ifndef ER_RECTFILE_H
#define ER_RECTFILE_H

#include "er_error.h"
#include "er_rectification.h"

int er_rectfile_write(const char *path, const er_rectification *r, er_error *err);
int er_rectfile_read(er_rectification *r, const char *path, er_error *err);

/* The same from a string (name used in the messages). */
int er_rectfile_parse(er_rectification *r, const char *text, const char *name,
                      er_error *err);

/* 1 when text (a file's content) is a rectification file: its first key is
 * "rectification" - the test of the tools that take either a bare 3x3
 * homography or a rectification file. */
int er_rectfile_is(const char *text);

/* Read path as a homography of image `side`: a bare 3x3 matrix (er_io.h),
 * *r untouched and *is_rect = 0; or a rectification file, *r filled, H its
 * image side's, *is_rect = 1. */
int er_rectfile_read_homography(double *H, er_rectification *r, int *is_rect, int side,
                                const char *path, er_error *err);

/* An image of w x h given as image `side` of the rectification in `name`:
 * ER_ERR "im.png is WxH, name's image k is wxh" when they differ. */
int er_rectfile_check_image(const er_rectification *r, int side, int w, int h,
                            const char *image, const char *name, er_error *err);

/* OpenCV's form (above); ER_ERR for a record without homographies. */
int er_rectfile_write_opencv(const char *path, const er_rectification *r, er_error *err);

#endif
