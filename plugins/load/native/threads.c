// vibro.dem: threads within a step (config threads, OpenMP). Each thread takes a consecutive
// range of particles of about equal work, weighed from the state (each particle's contacts of
// the last step), and sums the forces of its pairs (i in its range, j > i) into the step's
// arrays, those on a later thread's particles into a buffer of its own that the owner adds
// after the particle's walls. The wall contacts go in blocks of particles to whichever thread
// is free once the block's pairs are done, each block's reaction on the walls summed on its own
// and the blocks added in order; so a run repeats bit for bit for a given thread count,
// restored from its state or not, and one thread adds in the order of the list.
#include "contact.h"

#include <sched.h>

// The threads' shares of the particles: consecutive ranges of about equal work, weighed from
// the state alone (share_weight), so that a run repeats bit for bit for a given thread count,
// restored or not: a share ends at the first particle whose weights' sum reaches its part of
// the total (found by the blocks' sums, then within one block).
static void balance(const Dem* s, const double* flag, const double* count_old, int threads, int* split) {
  int n = s->n, blocks = (n + WEIGHT_BLOCK - 1) / WEIGHT_BLOCK;
  const double* weight = s->block_weight;
  double total = 0;
  for (int b = 0; b < blocks; b++) total += weight[b];
  double sum = 0;
  int t = 1;
  split[0] = 0;
  for (int b = 0; b < blocks && t < threads; b++) {
    if ((sum + weight[b]) * threads < total * t) {  // the next share ends past this block
      sum += weight[b];
      continue;
    }
    for (int i = b * WEIGHT_BLOCK, end = i + WEIGHT_BLOCK < n ? i + WEIGHT_BLOCK : n; i < end && t < threads; i++) {
      sum += share_weight(flag, count_old, i);
      while (t < threads && sum * threads >= total * t) split[t++] = i + 1;
    }
  }
  while (t <= threads) split[t++] = n;
}

static inline void relax(void) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// With threads, a share's pairs and walls go block by block (WALL_BLOCK particles), a block's
// walls right after its pairs while its histories are in the cache; the walls of a block whose
// pairs are done may be taken by any thread (pairs_done counts a share's blocks with their
// pairs done, next_block its first block whose walls nobody has taken), so that a faster core,
// or a share with fewer wall contacts, takes more of them. A thread takes a block only once
// its pairs are done, so nobody waits holding one. A block's contacts go through the law in
// its particles' order and its sums on the walls into its own tally, added in block order
// after the step: the results do not depend on which thread took which block.
static void block_walls(Dem* s, const Pass* pass, double* contacts, const int* split, int u, int b, Batch* batch) {
  int i0 = split[u] + b * WALL_BLOCK, i1 = i0 + WALL_BLOCK < split[u + 1] ? i0 + WALL_BLOCK : split[u + 1];
  Tally* block = s->block_tally + s->block0[u] + b;
  memset(block, 0, sizeof(*block));
  block->wall_normal = s->block_wall + (size_t)s->nwall * (s->block0[u] + b);
  memset(block->wall_normal, 0, sizeof(double) * s->nwall);
  block->batch = batch;
  wall_pass(pass, i0, i1, s->force, s->torque, contacts, block);
  flush(pass, s->force, s->torque, contacts, block);
}

// share u's blocks whose pairs are done and whose walls nobody has taken, taken one at a time;
// 1 when all of the share's blocks are taken
static int take_walls(Dem* s, const Pass* pass, double* contacts, const int* split, int u, Batch* batch) {
  int nb = s->block0[u + 1] - s->block0[u];
  for (;;) {
    int b = atomic_load_explicit(&s->sync->next_block[u], memory_order_relaxed);
    if (b >= nb) return 1;
    if (b >= atomic_load_explicit(&s->sync->pairs_done[u], memory_order_acquire)) return 0;
    if (!atomic_compare_exchange_weak_explicit(&s->sync->next_block[u], &b, b + 1, memory_order_relaxed,
                                               memory_order_relaxed)) {
      continue;
    }
    block_walls(s, pass, contacts, split, u, b, batch);
  }
}

// thread t's share: each block's pairs, then the walls of the blocks that are ready; then the
// other shares' walls as their pairs get done
static void share_blocks(Dem* s, const Pass* pass, double* contacts, const int* split, int t, int threads,
                         Tally* tally) {
  Batch* batch = tally->batch;
  int nb = s->block0[t + 1] - s->block0[t];
  for (int b = 0; b < nb; b++) {
    int i0 = split[t] + b * WALL_BLOCK, i1 = i0 + WALL_BLOCK < split[t + 1] ? i0 + WALL_BLOCK : split[t + 1];
    batch->law = &pass->pp;
    pair_pass(pass, i0, i1, s->force, s->torque, contacts, tally);
    flush(pass, s->force, s->torque, contacts, tally);
    atomic_store_explicit(&s->sync->pairs_done[t], b + 1, memory_order_release);
    batch->law = &pass->pw;
    take_walls(s, pass, contacts, split, t, batch);
  }
  batch->law = &pass->pw;
  for (int k = 0; k < threads; k++) {
    int u = (t + k) % threads;
    for (int spin = 1; !take_walls(s, pass, contacts, split, u, batch); spin++) {
      if (spin % 1024 == 0) {
        sched_yield();  // more threads than cores: let the share's own thread run
      } else {
        relax();
      }
    }
  }
}

// one thread's share of a step (its particles i0..i1): their pair contacts, the wall contacts
// (with threads, share_blocks), then the earlier threads' sums on them (one wait). Each
// particle's sum runs in the same order whatever the timing: its own thread's pairs, its
// walls, the earlier threads' pairs in thread order.
static void step_share(Dem* s, const Pass* pass, double* contacts, double* count_new, Tally* tally, const int* split,
                       int t, int threads) {
  int n = s->n, i0 = split[t], i1 = split[t + 1];
  memset(s->force + 3 * (size_t)i0, 0, sizeof(double) * 3 * (i1 - i0));
  memset(s->torque + 3 * (size_t)i0, 0, sizeof(double) * 3 * (i1 - i0));
  memset(contacts + i0, 0, sizeof(double) * (i1 - i0));
  memset(count_new + i0, 0, sizeof(double) * (i1 - i0));
  tally[t].wall_normal = s->thread_wall + (size_t)s->nwall * t;
  memset(tally[t].wall_normal, 0, sizeof(double) * s->nwall);
  tally[t].own_end = i1;
  tally[t].far = t < threads - 1 ? s->thread_force + 7 * (size_t)n * t : NULL;  // zero: the last reduction cleared it
  tally[t].touched = t < threads - 1 ? s->thread_touched + (size_t)n * t : NULL;
  tally[t].ntouched = 0;
  Batch* batch = tally[t].batch = s->batch + t;
  batch->count = 0;
  if (threads == 1) {  // a block's pairs, then its walls, while its histories are in the cache
    for (int b0 = i0; b0 < i1; b0 += WALL_BLOCK) {
      int b1 = b0 + WALL_BLOCK < i1 ? b0 + WALL_BLOCK : i1;
      batch->law = &pass->pp;
      pair_pass(pass, b0, b1, s->force, s->torque, contacts, &tally[t]);
      flush(pass, s->force, s->torque, contacts, &tally[t]);
      batch->law = &pass->pw;
      wall_pass(pass, b0, b1, s->force, s->torque, contacts, &tally[t]);
      flush(pass, s->force, s->torque, contacts, &tally[t]);
    }
    return;
  }
  share_blocks(s, pass, contacts, split, t, threads, &tally[t]);
#ifdef _OPENMP
#pragma omp barrier  // the walls and the earlier threads' sums are complete
#endif
  for (int u = 0; u < t; u++) {  // the earlier threads' sums on this thread's particles, cleared as taken
    double* far = tally[u].far;
    for (int q = 0; q < tally[u].ntouched; q++) {
      int i = tally[u].touched[q];
      if (i < i0 || i >= i1) continue;
      for (int a = 0; a < 3; a++) {
        s->force[3 * i + a] += far[3 * i + a];
        s->torque[3 * i + a] += far[3 * (size_t)n + 3 * i + a];
        far[3 * i + a] = 0;
        far[3 * (size_t)n + 3 * i + a] = 0;
      }
      contacts[i] += far[6 * (size_t)n + i];
      far[6 * (size_t)n + i] = 0;
    }
  }
}

// a pass's tally added into `sum` (whose wall_normal are the step's)
void add_tally(Tally* sum, const Tally* part, int nwall) {
  sum->overflow += part->overflow;
  sum->contacts += part->contacts;
  if (part->max_overlap > sum->max_overlap) sum->max_overlap = part->max_overlap;
  for (int a = 0; a < 6; a++) sum->reaction[a] += part->reaction[a];
  for (int w = 0; w < nwall; w++) sum->wall_normal[w] += part->wall_normal[w];
}

// A compute's contacts, pairs and walls, on the instance's threads, each thread's tally in
// `tally` (the walls' blocks in s->block_tally with threads)
void run_shares(Dem* s, const Pass* pass, double* contacts, double* count_new, const double* flag,
                const double* count_old, Tally* tally) {
  int n = s->n, threads = s->threads, split[MAX_THREADS + 1] = {0, n};
  memset(tally, 0, sizeof(Tally) * threads);
  if (threads == 1) {
    step_share(s, pass, contacts, count_new, tally, split, 0, 1);
    return;
  }
  balance(s, flag, count_old, threads, split);
  s->block0[0] = 0;
  for (int t = 0; t < threads; t++) {
    s->block0[t + 1] = s->block0[t] + (split[t + 1] - split[t] + WALL_BLOCK - 1) / WALL_BLOCK;
    atomic_store_explicit(&s->sync->next_block[t], 0, memory_order_relaxed);
    atomic_store_explicit(&s->sync->pairs_done[t], 0, memory_order_relaxed);
  }
#ifdef _OPENMP
#pragma omp parallel num_threads(threads)
  step_share(s, pass, contacts, count_new, tally, split, omp_get_thread_num(), threads);
#endif
}
