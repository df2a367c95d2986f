/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* to_png - convert an image of any format OpenCV reads (JPEG, TIFF, BMP, PNG,
 * ...) to PNG (8-bit grey or RGB), as the IPOL server does with uploads. */
#include <stdio.h>

#include "er_cli.h"
#include "er_decode.h"
#include "er_png.h"

#define PROG "to_png"

static int run(char **pos, int npos, void *ctx, er_error *err)
{
    er_image *im = NULL;
    (void)npos;
    (void)ctx;
    if (er_decode_image(&im, pos[0], err) != ER_OK ||
        er_png_write(pos[1], im, 6, err) != ER_OK) {
        er_image_delete(im);
        return ER_ERR;
    }
    printf("width=%d\nheight=%d\nchannels=%d\n", im->w, im->h, im->c);
    er_image_delete(im);
    return ER_OK;
}

int main(int argc, char **argv)
{
    const er_cli cli = {
        PROG, "in.img out.png", "Convert an image (JPEG, TIFF, BMP, ...) to PNG.",
        "  in.img   any image OpenCV's imgcodecs decodes\n"
        "  out.png  output, 8-bit grey or RGB\n"
        "stdout: width=, height=, channels=\n",
        NULL, 0, 2, 2, "io", "width height channels"};
    return er_cli_run(&cli, argc, argv, run, NULL);
}
