/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_constants.h - the numbers the library shares, each named once, with
 * its derivation or reference. */
#ifndef ER_CONSTANTS_H
#define ER_CONSTANTS_H

/* pi, to the 21 digits a double cannot exceed */
#define ER_PI 3.14159265358979323846

/* The Gaussian prefilter of a reduction by s > 1: sigma = ER_PREFILTER_SIGMA
 * sqrt(s^2 - 1) input pixels, the rule of IPOL's SIFT and ASIFT codes (an
 * image is taken to carry a blur of 0.8 px; after the reduction it should
 * carry 0.8 px of the new grid, 0.8 s of the old: the difference is
 * sqrt((0.8 s)^2 - 0.8^2); Morel and Yu, "ASIFT", SIAM J. Imaging Sciences
 * 2(2), 2009).  er_reduce.c (reduced copies) and er_warp_levels.c (the
 * anti-aliasing levels). */
#define ER_PREFILTER_SIGMA 0.8

#endif
