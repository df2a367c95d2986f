/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* to_png - convert an image of any format OpenCV reads (JPEG, TIFF, BMP, PNG,
 * ...) to PNG (8-bit grey or RGB), as the IPOL server does with uploads. */
#define _POSIX_C_SOURCE 200809L /* setenv, execv */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "er_cli.h"
#include "er_decode.h"
#include "er_png.h"
#include "er_reduce.h"

#define PROG "to_png"

typedef struct {
    double max_pixels;
    int level;
} opts_t;

static int run(char **pos, int npos, void *ctx, er_error *err)
{
    const opts_t *o = ctx;
    er_image *im = NULL, *red = NULL;
    int w, h, rc = ER_ERR;
    (void)npos;
    if (er_decode_image(&im, pos[0], err) != ER_OK)
        return ER_ERR;
    er_reduce_size(im->w, im->h, o->max_pixels > 0 ? o->max_pixels : ER_REDUCE_NO_LIMIT, &w, &h);
    if ((w == im->w && h == im->h) || (red = er_reduce(im, w, h, err)) != NULL)
        rc = er_png_write(pos[1], red ? red : im, o->level, err);
    if (rc == ER_OK)
        printf("width=%d\nheight=%d\nchannels=%d\nsource_size=%d %d\n", w, h, im->c, im->w,
               im->h);
    er_image_delete(im);
    er_image_delete(red);
    return rc;
}

/* OpenCV's decoders refuse an image whose header declares more than
 * $OPENCV_IO_MAX_IMAGE_PIXELS pixels before allocating it, but imgcodecs reads
 * the variable once, when it is loaded, before main: to make our limit
 * (ER_IMAGE_MAX_PIXELS) theirs, it is put into the environment and the
 * program started again (once: the second start finds it there).  A smaller
 * limit the user set is kept.  Should the new start fail, the program goes
 * on: the size is still checked after decoding (er_decode.h). */
static void limit_decoders(char **argv)
{
    char want[32];
    const char *have = getenv("OPENCV_IO_MAX_IMAGE_PIXELS");
    char *end;
    snprintf(want, sizeof want, "%ld", (long)ER_IMAGE_MAX_PIXELS);
    if (have && *have && strtod(have, &end) <= (double)ER_IMAGE_MAX_PIXELS && *end == 0)
        return;
    if (setenv("OPENCV_IO_MAX_IMAGE_PIXELS", want, 1) == 0)
        execv("/proc/self/exe", argv);
}

int main(int argc, char **argv)
{
    opts_t o;
    const er_opt opts[] = {
        {"max-pixels", ER_OPT_DOUBLE, &o.max_pixels, "0", 0, 1e9, NULL, "P",
         "write a copy reduced to at most P pixels (Gaussian prefilter, pixel centres: "
         "er_reduce.h), e.g. for display (0 = the image's own size)", 0},
        {"compression", ER_OPT_INT, &o.level, "6", 0, 9, NULL, "L",
         "PNG (zlib) compression level (6: a conversion is kept; the programs' outputs use 1)",
         0},
    };
    const er_cli cli = {
        PROG, "in.img out.png", "Convert an image (JPEG, TIFF, BMP, ...) to PNG.",
        "  in.img   any image OpenCV's imgcodecs decodes\n"
        "  out.png  output, 8-bit grey or RGB\n"
        "stdout: width=, height=, channels= (of out.png), source_size=W H (in.img's)\n",
        opts, (int)(sizeof opts / sizeof *opts), 2, 2, "io",
        "width height channels source_size"};
    limit_decoders(argv);
    return er_cli_run(&cli, argc, argv, run, &o);
}
