/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* fuzz_png - the PNG reader on any bytes: an image or one error, never a
 * crash, a leak or undefined behaviour. */
#include "fuzz_common.h"

#include "er_png.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    er_image *im = NULL;
    er_error err;
    int w, h;
    const char *p = fuzz_file(data, size);
    if (er_png_read_size(&w, &h, p, &err) == ER_OK && (double)w * h > 4e6)
        return 0; /* a valid header of a huge image: decoding it is not the point */
    if (er_png_read(&im, p, &err) == ER_OK) {
        if (!im || im->w < 1 || im->h < 1 || (im->c != 1 && im->c != 3))
            abort();
        er_image_delete(im);
    }
    return 0;
}
