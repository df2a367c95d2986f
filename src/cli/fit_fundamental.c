/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* fit_fundamental - F fitted to all the matches, without outlier removal:
 * the normalized 8-point algorithm (seed 000, Algorithm 1), or without its
 * normalization (the comparison of seed 000 §4.2.2; Hartley 1997). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "er_cli.h"
#include "er_fundamental.h"
#include "er_io.h"

#define PROG "fit_fundamental"

static int run(char **pos, int npos, void *ctx, er_error *err)
{
    const int *nonorm = ctx;
    er_match *m = NULL;
    double F[9], s2 = 0;
    int i, n = 0;
    (void)npos;
    if (er_matches_read(&m, NULL, &n, pos[0], err) != ER_OK ||
        er_fund_8point(F, m, n, !*nonorm, err) != ER_OK ||
        er_matrix_write(pos[1], F, 3, 3, err) != ER_OK) {
        free(m);
        return ER_ERR;
    }
    for (i = 0; i < n; i++) {
        double d0, d1, e;
        er_fund_distances(&d0, &d1, F, &m[i]);
        e = d0 > d1 ? d0 : d1;
        s2 += e * e;
    }
    printf("matches=%d\nrms_error_px=%.6g\n", n, n ? sqrt(s2 / n) : 0);
    free(m);
    return ER_OK;
}

int main(int argc, char **argv)
{
    int nonorm;
    const er_opt opts[] = {
        {"no-normalization", ER_OPT_FLAG, &nonorm, NULL, 0, 0, NULL, NULL,
         "skip Hartley's normalization (step 1 of Algorithm 1)", 0},
    };
    const er_cli cli = {
        PROG, "matches.txt F.txt",
        "Fundamental matrix of all the matches by the 8-point algorithm (x1^T F x0 = 0).",
        "  matches.txt  at least 8 matches, x0 y0 x1 y1\n"
        "  F.txt        output, rank 2, unit Frobenius norm\n"
        "stdout: matches=, rms_error_px= (larger of the two epipolar distances)\n",
        opts, (int)(sizeof opts / sizeof *opts), 2, 2, "io", "matches rms_error_px"};
    return er_cli_run(&cli, argc, argv, run, &nonorm);
}
