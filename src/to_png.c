/* to_png - convert an image of any format OpenCV reads (JPEG, TIFF, BMP, PNG,
 * ...) to PNG (8-bit grey or RGB), as the IPOL server does with uploads. */
#include <stdio.h>
#include <stdlib.h>

#include "er_cli.h"
#include "er_decode.h"
#include "er_png.h"

#define PROG "to_png"

int main(int argc, char **argv)
{
    int npos, code;
    char **pos = malloc((size_t)argc * sizeof *pos);
    const er_cli cli = {
        PROG, "in.img out.png", "Convert an image (JPEG, TIFF, BMP, ...) to PNG.",
        "  in.img   any image OpenCV's imgcodecs decodes\n"
        "  out.png  output, 8-bit grey or RGB\n"
        "stdout: width=, height=, channels=\n",
        NULL, 0, 2, 2};
    er_error err;
    er_image *im = NULL;
    if (!pos) {
        fprintf(stderr, PROG ": out of memory\n");
        return 1;
    }
    if (er_cli_main(&cli, argc, argv, pos, &npos, &code)) {
        free(pos);
        return code;
    }
    er_error_clear(&err);
    if (er_decode_image(&im, pos[0], &err) != ER_OK ||
        er_png_write(pos[1], im, 6, &err) != ER_OK) {
        fprintf(stderr, PROG ": %s\n", err.msg);
        er_image_delete(im);
        free(pos);
        return 1;
    }
    printf("width=%d\nheight=%d\nchannels=%d\n", im->w, im->h, im->c);
    er_image_delete(im);
    free(pos);
    return 0;
}
