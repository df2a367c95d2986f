/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rng.c - see er_rng.h */
#include "er_rng.h"

#include <math.h>

void er_rng_seed(er_rng *r, uint64_t seed)
{
    r->s = seed ^ 0x9E3779B97F4A7C15ull;
    if (r->s == 0)
        r->s = 1;
}

uint64_t er_rng_next(er_rng *r)
{
    /* splitmix64: good equidistribution, one multiply-xorshift chain */
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

uint32_t er_rng_below(er_rng *r, uint32_t n)
{
    /* rejection of the incomplete last block: no modulo bias */
    uint32_t lim = (uint32_t)(0x100000000ull - (0x100000000ull % n)) - 1u;
    uint32_t x;
    if (n == 0)
        return 0;
    do
        x = (uint32_t)(er_rng_next(r) >> 32);
    while (0x100000000ull % n != 0 && x > lim);
    return x % n;
}

double er_rng_uniform(er_rng *r)
{
    return (double)(er_rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

double er_rng_normal(er_rng *r)
{
    double u = er_rng_uniform(r), v = er_rng_uniform(r);
    if (u < 1e-300)
        u = 1e-300;
    return sqrt(-2 * log(u)) * cos(6.283185307179586 * v);
}
