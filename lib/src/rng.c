/* rng.c: xoshiro256** seeded by splitmix64, written from the published
 * descriptions of both (Blackman and Vigna 2021; Steele, Lea and Flood,
 * "Fast splittable pseudorandom number generators", 2014). */
#include "wham/rng.h"

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

/* splitmix64: add the golden-ratio increment, then mix the sum. */
static uint64_t splitmix64(uint64_t *x) {
  uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

wham_rng wham_rng_make(uint64_t seed) {
  wham_rng r;
  uint64_t x = seed;
  for (int i = 0; i < 4; i++) r.s[i] = splitmix64(&x);
  /* splitmix64 is a bijection of its counter, so four outputs are never all
   * zero; guard anyway, since the all-zero state is a fixed point. */
  if (!(r.s[0] | r.s[1] | r.s[2] | r.s[3])) r.s[0] = 1;
  return r;
}

uint64_t wham_rng_next(wham_rng *r) {
  uint64_t *s = r->s;
  uint64_t result = rotl(s[1] * 5, 7) * 9;
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double wham_rng_uniform(wham_rng *r) {
  return (double)(wham_rng_next(r) >> 11) * 0x1.0p-53;
}

uint32_t wham_rng_below(wham_rng *r, uint32_t n) {
  if (n == 0) return 0;
  /* reject the top partial copy of [0, n) in the 32-bit range */
  uint32_t limit = (uint32_t)(0x100000000ULL - (0x100000000ULL % n));
  for (;;) {
    uint32_t x = (uint32_t)(wham_rng_next(r) >> 32);
    if (limit == 0 || x < limit) return x % n;
  }
}
