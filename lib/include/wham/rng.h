/// @file rng.h
/// One seeded pseudo-random generator, passed explicitly to whoever draws:
/// xoshiro256** (Blackman and Vigna, "Scrambled linear pseudorandom number
/// generators", 2021) with its state filled from the seed by splitmix64, as
/// its authors recommend. No global state: the same seed gives the same
/// sequence on every platform.
#ifndef WHAM_RNG_H
#define WHAM_RNG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/// Generator state (a plain value; copy it to fork a stream).
typedef struct wham_rng {
  uint64_t s[4]; ///< xoshiro256** state, never all zero
} wham_rng;

/// A generator seeded from `seed` (any value, 0 included).
wham_rng wham_rng_make(uint64_t seed);

/// The next 64 random bits.
uint64_t wham_rng_next(wham_rng *r);

/// A uniform double in [0, 1) with 53 random bits.
double wham_rng_uniform(wham_rng *r);

/// A uniform integer in [0, n), without modulo bias; 0 when n is 0.
uint32_t wham_rng_below(wham_rng *r, uint32_t n);

#ifdef __cplusplus
}
#endif
#endif
