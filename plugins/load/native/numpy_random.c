// vibro.dem: numpy's random generator, the part the pour draws from, bit for bit:
// numpy.random.default_rng(seed) (SeedSequence -> PCG64), its doubles and uniform, a bounded
// integer (Lemire's method), and choice(population, size, replace=False) with its final shuffle.
// The algorithms are numpy's (numpy/random/bit_generator.pyx, pcg64.h, distributions.c,
// _generator.pyx); tests/test_pour.py draws the same numbers from numpy itself.
#include "dem.h"

typedef unsigned __int128 u128;

// -- SeedSequence (O'Neill's seed_seq with numpy's constants), pool of 4 words ---------------
#define SS_INIT_A 0x43b0d7e5u
#define SS_MULT_A 0x931e8875u
#define SS_INIT_B 0x8b51f9ddu
#define SS_MULT_B 0x58f38dedu
#define SS_MIX_L 0xca01f9ddu
#define SS_MIX_R 0x4973f715u
#define SS_POOL 4

static uint32_t hashmix(uint32_t value, uint32_t* hash_const) {
  value ^= *hash_const;
  *hash_const *= SS_MULT_A;
  value *= *hash_const;
  return value ^ (value >> 16);
}

static uint32_t mix(uint32_t x, uint32_t y) {
  uint32_t result = SS_MIX_L * x - SS_MIX_R * y;
  return result ^ (result >> 16);
}

// the generate_state(4, uint64) of SeedSequence(seed): the seed's 32-bit words low first
static void seed_sequence(uint64_t seed, uint64_t out[4]) {
  uint32_t entropy[2] = {(uint32_t)seed, (uint32_t)(seed >> 32)};
  int nentropy = seed >> 32 ? 2 : 1;
  uint32_t pool[SS_POOL], hash_const = SS_INIT_A;
  for (int i = 0; i < SS_POOL; i++) pool[i] = hashmix(i < nentropy ? entropy[i] : 0, &hash_const);
  for (int src = 0; src < SS_POOL; src++) {
    for (int dst = 0; dst < SS_POOL; dst++) {
      if (src != dst) pool[dst] = mix(pool[dst], hashmix(pool[src], &hash_const));
    }
  }
  uint32_t words[8], hash_b = SS_INIT_B;
  for (int i = 0; i < 8; i++) {
    uint32_t value = pool[i % SS_POOL] ^ hash_b;
    hash_b *= SS_MULT_B;
    value *= hash_b;
    words[i] = value ^ (value >> 16);
  }
  for (int i = 0; i < 4; i++) out[i] = (uint64_t)words[2 * i] | (uint64_t)words[2 * i + 1] << 32;
}

// -- PCG64 (XSL-RR 128/64) --------------------------------------------------------------------
static const u128 kPcgMultiplier = ((u128)2549297995355413924ULL << 64) | 4865540595714422341ULL;

static void pcg_step(NumpyRandom* g) { g->state = g->state * kPcgMultiplier + g->inc; }

void numpy_random_seed(NumpyRandom* g, uint64_t seed) {
  uint64_t words[4];
  seed_sequence(seed, words);
  g->state = 0;
  g->inc = ((((u128)words[2] << 64) | words[3]) << 1) | 1;
  pcg_step(g);
  g->state += ((u128)words[0] << 64) | words[1];
  pcg_step(g);
  g->has_word = 0;
  g->word = 0;
}

uint64_t numpy_random_next64(NumpyRandom* g) {
  pcg_step(g);
  uint64_t value = (uint64_t)(g->state >> 64) ^ (uint64_t)g->state;
  unsigned rot = (unsigned)(g->state >> 122);
  return (value >> rot) | (value << ((64 - rot) & 63));
}

// numpy's next_uint32: the two halves of one 64-bit output, low first
static uint32_t next32(NumpyRandom* g) {
  if (g->has_word) {
    g->has_word = 0;
    return g->word;
  }
  uint64_t value = numpy_random_next64(g);
  g->has_word = 1;
  g->word = (uint32_t)(value >> 32);
  return (uint32_t)value;
}

double numpy_random_double(NumpyRandom* g) { return (numpy_random_next64(g) >> 11) * (1.0 / 9007199254740992.0); }

double numpy_random_uniform(NumpyRandom* g, double low, double high) {
  double range = high - low;
  return low + range * numpy_random_double(g);
}

// an integer in 0..most, Lemire's multiply-and-reject (numpy's random_bounded_uint64)
static uint64_t bounded(NumpyRandom* g, uint64_t most) {
  if (most == 0) return 0;
  if (most < 0xFFFFFFFFull) {
    uint32_t span = (uint32_t)most + 1;
    uint64_t m = (uint64_t)next32(g) * span;
    uint32_t leftover = (uint32_t)m;
    if (leftover < span) {
      uint32_t threshold = (UINT32_MAX - (uint32_t)most) % span;
      while (leftover < threshold) {
        m = (uint64_t)next32(g) * span;
        leftover = (uint32_t)m;
      }
    }
    return m >> 32;
  }
  if (most == 0xFFFFFFFFull) return next32(g);
  uint64_t span = most + 1;  // (most < 2^64 - 1 here: populations are far smaller)
  u128 m = (u128)numpy_random_next64(g) * span;
  uint64_t leftover = (uint64_t)m;
  if (leftover < span) {
    uint64_t threshold = (UINT64_MAX - most) % span;
    while (leftover < threshold) {
      m = (u128)numpy_random_next64(g) * span;
      leftover = (uint64_t)m;
    }
  }
  return (uint64_t)(m >> 64);
}

// numpy's _shuffle_int(n, first, data): Fisher-Yates from the end down to first (Lemire's bounds)
static void shuffle(NumpyRandom* g, int64_t n, int64_t first, int64_t* data) {
  for (int64_t i = n - 1; i >= first; i--) {
    int64_t j = (int64_t)bounded(g, (uint64_t)i);
    int64_t t = data[i];
    data[i] = data[j];
    data[j] = t;
  }
}

int numpy_random_choice(NumpyRandom* g, int64_t population, int64_t size, int64_t* out) {
  if (size < 0 || size > population) return -1;
  if (population > 10000 && size > population / 50) {  // a tail shuffle of the whole population
    int64_t* all = malloc(sizeof(int64_t) * (size_t)(population ? population : 1));
    if (!all) return -1;
    for (int64_t i = 0; i < population; i++) all[i] = i;
    shuffle(g, population, population - size > 1 ? population - size : 1, all);
    memcpy(out, all + (population - size), sizeof(int64_t) * (size_t)size);
    free(all);
    return 0;  // (in a random order already)
  }
  // Floyd's algorithm with an open-addressing set of a power of two above 1.2 size
  uint64_t mask = (uint64_t)(1.2 * (double)size);
  for (int shift = 1; shift < 64; shift *= 2) mask |= mask >> shift;
  uint64_t* set = malloc(sizeof(uint64_t) * (size_t)(mask + 1));
  if (!set) return -1;
  memset(set, 0xFF, sizeof(uint64_t) * (size_t)(mask + 1));
  for (int64_t j = population - size; j < population; j++) {
    uint64_t value = bounded(g, (uint64_t)j), loc = value & mask;
    while (set[loc] != UINT64_MAX && set[loc] != value) loc = (loc + 1) & mask;
    if (set[loc] == UINT64_MAX) {
      set[loc] = value;
    } else {  // taken before: j instead
      value = (uint64_t)j;
      for (loc = value & mask; set[loc] != UINT64_MAX;) loc = (loc + 1) & mask;
      set[loc] = value;
    }
    out[j - population + size] = (int64_t)value;
  }
  free(set);
  shuffle(g, size, 1, out);  // Floyd's draws come in an order of their own
  return 0;
}
