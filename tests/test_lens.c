/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_lens - er_lens.h: the division model (Fitzgibbon 2001, eq. 3), its
 * closed-form inverse, the pinhole identity, the displacement at the
 * corners; the lens file read back, and its bad forms refused. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "er_io.h"
#include "er_lens.h"

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

int main(void)
{
    er_lens L, M[2], R[2];
    double lambdas[4] = {-0.3, -0.05, 0.1, 0.2};
    int k, i;
    char dir[512], path[600];
    er_error err;
    er_lens_init(&L, 640, 480, 0);
    check(L.cx == 319.5 && L.cy == 239.5 && L.r0 == 400, "centre and radius");
    for (k = 0; k < 4; k++) {
        er_lens_init(&L, 640, 480, lambdas[k]);
        for (i = 0; i < 50; i++) {
            double x = -0.5 + 640 * (i % 10) / 9.0, y = -0.5 + 480 * (i / 10) / 4.0, u, v, X, Y;
            double r2 = (pow((x - L.cx) / L.r0, 2) + pow((y - L.cy) / L.r0, 2));
            er_lens_undistort(&u, &v, &L, x, y);
            /* eq. 3 itself */
            check(fabs(u - (L.cx + (x - L.cx) / (1 + L.lambda * r2))) < 1e-9, "eq. 3");
            check(er_lens_distort(&X, &Y, &L, u, v), "inverse defined");
            check(hypot(X - x, Y - y) < 1e-9, "round trip %g %g -> %g %g (lambda %g)", x, y, X,
                  Y, L.lambda);
        }
        /* barrel (lambda < 0): the undistortion pushes the corners out */
        {
            double u, v, d = er_lens_max_displacement(&L, 640, 480);
            er_lens_undistort(&u, &v, &L, -0.5, -0.5);
            check(fabs(d - hypot(u + 0.5, v + 0.5)) < 1e-9, "displacement at the corner");
            check((L.lambda < 0) == (u < -0.5), "barrel pushes out, pincushion pulls in");
        }
    }
    {
        double u, v;
        er_lens_init(&L, 640, 480, 0);
        er_lens_undistort(&u, &v, &L, 12.25, 400.5);
        check(u == 12.25 && v == 400.5, "lambda 0 is the identity");
        check(er_lens_max_displacement(&L, 640, 480) == 0, "no displacement");
        /* lambda > 0: beyond 1 / (2 sqrt(lambda)) no recorded pixel */
        er_lens_init(&L, 640, 480, 0.5);
        check(!er_lens_distort(&u, &v, &L, L.cx + 2 * L.r0, L.cy), "out of the model's range");
    }
    /* the file, and its refusals */
    check(check_tmpdir(dir, sizeof dir, "test_lens") == 0, "temporary folder");
    snprintf(path, sizeof path, "%s/L.txt", dir);
    er_lens_init(&M[0], 640, 480, -0.17);
    er_lens_init(&M[1], 612, 459, -0.21);
    check(er_lens_write(path, M, &err) == ER_OK, "write: %s", err.msg);
    check(er_lens_read(R, path, &err) == ER_OK, "read: %s", err.msg);
    check(memcmp(R, M, sizeof M) == 0, "round trip of the file (%.17g)", R[1].lambda);
    {
        const char *bad[] = {"division -0.1 1 2 3\n",                  /* one line */
                             "division -0.1 1 2 3\ndivision x 1 2 3\n",  /* not a number */
                             "division -0.1 1 2 3\ndivision nan 1 2 3\n",
                             "division -0.1 1 2 3\ndivision -0.1 1 2 0\n", /* r0 = 0 */
                             "polynomial -0.1 1 2 3\ndivision -0.1 1 2 3\n",
                             "division -0.1 1 2 3\ndivision -0.1 1 2 3\ndivision 0 1 2 3\n"};
        for (k = 0; k < 6; k++) {
            write_text(path, bad[k]);
            check(er_lens_read(R, path, &err) == ER_ERR && strstr(err.msg, path),
                  "bad file %d refused: %s", k, err.msg);
        }
    }
    remove(path);
    remove(dir);
    return check_report("test_lens");
}
