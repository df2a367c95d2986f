/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_decode.h - decoding of the image formats a user may upload besides PNG
 * (JPEG, TIFF, BMP, ...), by OpenCV's imgcodecs (libjpeg, libtiff): the C
 * face of the OpenCV shim er_opencv.cpp.  The demo converts every input to
 * PNG with it before anything else, as the IPOL server does. */
#ifndef ER_DECODE_H
#define ER_DECODE_H

#include "er_error.h"
#include "er_image.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Decode any image file OpenCV reads into a new image (grey or RGB, 8-bit
 * scale; 16-bit files are scaled as in er_png.h).  *out owned by the caller. */
int er_decode_image(er_image **out, const char *path, er_error *err);

#ifdef __cplusplus
}
#endif

#endif
