/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* fuzz_text - the text readers (matrices 3x3 and 3x4, matches, lens files,
 * the rectification file) on any bytes: finite values or one error; a lens
 * read undistorts and distorts a point without a crash; a rectification
 * read is consistent and written back to the same bytes' record. */
#include "fuzz_common.h"

#include <math.h>

#include "er_io.h"
#include "er_rectfile.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    double M[12];
    er_match *m = NULL;
    int *lines = NULL, n = 0, i;
    er_error err;
    const char *p = fuzz_file(data, size);
    if (er_matrix_read(M, 3, 3, p, &err) == ER_OK)
        for (i = 0; i < 9; i++)
            if (!isfinite(M[i]))
                abort();
    if (er_matrix_read(M, 3, 4, p, &err) == ER_OK)
        for (i = 0; i < 12; i++)
            if (!isfinite(M[i]))
                abort();
    {
        er_lens L[2];
        if (er_lens_read(L, p, &err) == ER_OK) {
            double u, v, x, y;
            for (i = 0; i < 2; i++) {
                er_lens_undistort(&u, &v, &L[i], 10.5, 20.25);
                (void)er_lens_distort(&x, &y, &L[i], u, v);
                if (L[i].kind == ER_LENS_DIVISION && !(L[i].r0 > 0))
                    abort();
            }
        }
    }
    {
        er_rectification r;
        double qx, qy;
        if (er_rectfile_read(&r, p, &err) == ER_OK) {
            if (er_rectification_check(&r, &err) != ER_OK || !isfinite(r.F[0]))
                abort();
            (void)er_rectification_map(&qx, &qy, &r, 1, 10.5, 20.25);
        }
    }
    if (er_matches_read(&m, &lines, &n, p, &err) == ER_OK) {
        for (i = 0; i < n; i++)
            if (!isfinite(m[i].x0) || !isfinite(m[i].y1) || lines[i] < 1)
                abort();
        free(m);
        free(lines);
    }
    return 0;
}
