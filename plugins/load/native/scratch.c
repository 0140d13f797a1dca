// vibro.dem: the plugin data's memory, the scratch a step rebuilds from the state (forces, the
// neighbour list, cells, the threads' buffers, the batches of contacts).
#define _DEFAULT_SOURCE  // madvise's MADV_HUGEPAGE
#include "contact.h"

#ifdef __linux__
#include <sys/mman.h>
#ifndef MADV_COLLAPSE
#define MADV_COLLAPSE 25
#endif
#endif

// Ask the kernel for 2 MiB pages under [start, start + bytes) (the whole pages within it):
// a step walks a dozen arrays of the particles, and at 20 000 and more their 4 kB pages overflow
// the translation cache. Only a hint: where the kernel says no, nothing changes, least of all
// the results.
void huge_pages(const void* start, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const uintptr_t page = (uintptr_t)2 << 20;
  uintptr_t lo = ((uintptr_t)start + page - 1) & ~(page - 1), hi = ((uintptr_t)start + bytes) & ~(page - 1);
  if (hi <= lo) return;
  madvise((void*)lo, hi - lo, MADV_HUGEPAGE);
  madvise((void*)lo, hi - lo, MADV_COLLAPSE);  // pages already in use, now (Linux 6.1 on)
#else
  (void)start;
  (void)bytes;
#endif
}

void release(Dem* s) {
  if (!s) return;
  free(s->wall);
  free(s->force);
  free(s->torque);
  free(s->nbr_start);
  free(s->nbr);
  free(s->built_pos);
  free(s->packed);
  free(s->built_quat);
  free(s->mpos);
  free(s->coord);
  free(s->cell_pack);
  free(s->cell_of);
  free(s->cell_start);
  free(s->cell_items);
  for (int t = 0; t < MAX_THREADS; t++) free(s->pairs[t].ij);
  free(s->batch);
  free(s->wall_mask);
  free(s->thread_force);
  free(s->p_along);
  free(s->p_height);
  free(s->thread_wall);
  free(s->thread_touched);
  free(s->block_tally);
  free(s->block_wall);
  free(s->block_weight);
  free(s->sync);
  release_meshes(s);
  free(s);
}

int allocate(Dem* s) {
  int n = s->n, k = s->k;
  s->force = zalloc(3 * (size_t)n, sizeof(double));
  s->torque = zalloc(3 * (size_t)n, sizeof(double));
  s->nbr_start = zalloc((size_t)n + 1, sizeof(int));
  s->nbr_cap = 8 * n;
  s->nbr = zalloc((size_t)s->nbr_cap, sizeof(int));
  s->built_pos = zalloc(3 * (size_t)n, sizeof(double));
  s->packed = zalloc(4 * (size_t)n, sizeof(double));
  s->built_quat = zalloc(4 * (size_t)n, sizeof(double));
  s->mpos = zalloc(3 * (size_t)n * s->nmem, sizeof(double));
  s->coord = zalloc(3 * (size_t)n, sizeof(double));
  s->cell_pack = zalloc(4 * (size_t)n, sizeof(double));
  s->cell_of = zalloc((size_t)n, sizeof(int));
  s->cell_items = zalloc((size_t)n, sizeof(int));
  s->wall_mask = zalloc((size_t)n, sizeof(uint32_t));
  s->thread_force = zalloc(7 * (size_t)n * (s->threads - 1), sizeof(double));
  s->thread_touched = zalloc((size_t)n * (s->threads - 1), sizeof(int));
  s->p_along = zalloc((size_t)n, sizeof(double));
  s->p_height = zalloc((size_t)n, sizeof(double));
  s->thread_wall = zalloc((size_t)(s->nwall ? s->nwall : 1) * s->threads, sizeof(double));
  size_t blocks = s->threads > 1 ? (size_t)n / WALL_BLOCK + s->threads + 1 : 1;
  s->block_tally = aligned_alloc(64, blocks * sizeof(Tally));
  s->block_wall = zalloc(blocks * (s->nwall ? s->nwall : 1), sizeof(double));
  s->block_weight = zalloc((size_t)n / WEIGHT_BLOCK + 1, sizeof(double));
  s->sync = aligned_alloc(64, (sizeof(struct Sync) + 63) / 64 * 64);
  s->cell_cap = 0;
  s->cell_start = NULL;
  s->batch = allocate_batches(s->threads);
  s->face_start = zalloc((size_t)n + 1, sizeof(int));
  (void)k;
  huge_pages(s->force, 3 * (size_t)n * sizeof(double));
  huge_pages(s->torque, 3 * (size_t)n * sizeof(double));
  huge_pages(s->nbr, (size_t)s->nbr_cap * sizeof(int));
  huge_pages(s->built_pos, 3 * (size_t)n * sizeof(double));
  huge_pages(s->packed, 4 * (size_t)n * sizeof(double));
  return (s->force && s->torque && s->nbr_start && s->nbr &&
          s->built_pos && s->packed && s->built_quat && s->mpos && s->coord && s->cell_pack && s->cell_of && s->cell_items && s->wall_mask && s->thread_force && s->thread_touched &&
          s->thread_wall && s->block_tally && s->block_wall && s->block_weight && s->sync && s->p_along && s->p_height && s->batch &&
          s->face_start) ? 0 : -1;
}

