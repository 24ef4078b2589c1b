/* sp_rng.h: the plant's and the tools' pseudo-random numbers, written once.
 *
 * xoshiro256** (Blackman and Vigna) seeded through splitmix64, as its authors recommend.
 * Header-only (static inline) so the plant library and the tools that generate seeded
 * inputs (tools/nav/field.c) draw the same sequence from the same seed; the tools may use
 * plant/, never the reverse.  Changing anything here changes every seeded result
 * (sensor noise, generated fields): keep the output bit for bit.
 */
#ifndef SP_RNG_H
#define SP_RNG_H

#include <stdint.h>

/* splitmix64: one step; spreads a seed over the xoshiro state. */
static inline uint64_t sp_splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* Fills the four words of state from one seed (four splitmix64 steps). */
static inline void sp_rng_seed(uint64_t s[4], uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++)
        s[i] = sp_splitmix64(&x);
}

static inline uint64_t sp_rotl64(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

/* xoshiro256** next value. */
static inline uint64_t sp_rng_next(uint64_t s[4])
{
    uint64_t result = sp_rotl64(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = sp_rotl64(s[3], 45);
    return result;
}

/* Uniform in [0, 1): the top 53 bits. */
static inline double sp_rng_u01(uint64_t s[4])
{
    return (double)(sp_rng_next(s) >> 11) * (1.0 / 9007199254740992.0);
}

/* Uniform in (0, 1): the top 53 bits plus half a step, never 0 (for log in Box-Muller). */
static inline double sp_rng_u01_open(uint64_t s[4])
{
    return ((double)(sp_rng_next(s) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

#endif /* SP_RNG_H */
