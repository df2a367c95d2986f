/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* test_rng - the seeded generator: the same seed gives the same sequence,
 * another seed another; uniform in [0, 1) with mean 1/2 and variance 1/12;
 * below(n) in [0, n) and uniform (chi-square); normal with mean 0, var 1. */
#include <math.h>

#include "check.h"
#include "er_rng.h"

int main(void)
{
    er_rng a, b;
    int i, same = 1, differ = 0, counts[10] = {0};
    double s = 0, s2 = 0, n1 = 0, n2 = 0, chi = 0;
    const int N = 200000;
    er_rng_seed(&a, 42);
    er_rng_seed(&b, 42);
    for (i = 0; i < 1000; i++)
        same &= er_rng_next(&a) == er_rng_next(&b);
    check(same, "same seed, different sequences");
    er_rng_seed(&a, 42);
    er_rng_seed(&b, 43);
    for (i = 0; i < 1000; i++)
        differ += er_rng_next(&a) != er_rng_next(&b);
    check(differ > 990, "seeds 42 and 43 agree %d times in 1000", 1000 - differ);
    er_rng_seed(&a, 7);
    for (i = 0; i < N; i++) {
        double u = er_rng_uniform(&a), g = er_rng_normal(&a);
        uint32_t k = er_rng_below(&a, 10);
        check(u >= 0 && u < 1, "uniform %g outside [0, 1)", u);
        check(k < 10, "below(10) gave %u", k);
        s += u;
        s2 += u * u;
        n1 += g;
        n2 += g * g;
        counts[k < 10 ? k : 0]++;
    }
    check(fabs(s / N - 0.5) < 0.005, "uniform mean %g", s / N);
    check(fabs(s2 / N - s * s / ((double)N * N) - 1.0 / 12) < 0.002, "uniform variance");
    check(fabs(n1 / N) < 0.01 && fabs(n2 / N - 1) < 0.02, "normal mean %g, var %g", n1 / N,
          n2 / N);
    for (i = 0; i < 10; i++)
        chi += (counts[i] - N / 10.0) * (counts[i] - N / 10.0) / (N / 10.0);
    check(chi < 27.9, "below(10) chi-square %g (9 dof, 0.1%%: 27.9)", chi);
    return check_report("test_rng");
}
