/* SPDX-License-Identifier: BSD-2-Clause (see LICENSE) */
/* er_rng.h - a small seeded random generator (splitmix64 / xorshift64*).
 *
 * Randomness always goes through an er_rng passed by the caller: no global
 * state, reproducible runs for a given seed. */
#ifndef ER_RNG_H
#define ER_RNG_H

#include <stdint.h>

typedef struct {
    uint64_t s;
} er_rng;

void er_rng_seed(er_rng *r, uint64_t seed);
uint64_t er_rng_next(er_rng *r);
/* Uniform integer in [0, n) without modulo bias (n > 0). */
uint32_t er_rng_below(er_rng *r, uint32_t n);
/* Uniform double in [0, 1). */
double er_rng_uniform(er_rng *r);
/* Standard normal variate (Box-Muller). */
double er_rng_normal(er_rng *r);

#endif
