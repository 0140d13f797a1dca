// vibro.dem: the neighbour list. Cells of side 2 rmax + skin over the bulk, pairs j > i closer
// than ri + rj + skin (bounding spheres for clumps), each particle's partners in ascending
// order; rebuilt once a particle has moved half the skin since the last build.
#include "dem.h"

// the largest bounding radius (a particle's farthest member surface from its centre)
static double max_radius(const Dem* s, const double* radius, const double* flag) {
  double r = 0;
  for (int i = 0; i < s->n; i++) {
    if (flag[i] != 0 && radius[i] > r) r = radius[i];
  }
  return r * s->bound;
}

// the largest squared displacement of the particles i0..i1 since the last build (with a
// list), and their centres and radii packed for the pair loop (one cache line a particle);
// with `weight`, the shares' weights of their blocks of WEIGHT_BLOCK (i0 starts a block)
static double displacement_range(const Dem* s, const double* restrict pos, const double* restrict flag,
                                 const double* restrict quat, const double* restrict radius,
                                 const double* restrict count_old, double* restrict weight, int i0, int i1) {
  const double* restrict built = s->built_pos;
  double* restrict packed = s->packed;
  const int clumps = s->offset_max > 0, listed = s->have_list;
  double largest = 0;
  for (int i = i0; i < i1; i++) {
    if (weight) {
      if (i % WEIGHT_BLOCK == 0) weight[i / WEIGHT_BLOCK] = 0;
      weight[i / WEIGHT_BLOCK] += share_weight(flag, count_old, i);
    }
    double* x = packed + 4 * (size_t)i;
    if (flag[i] == 0) {  // a parked particle is out of every distance test
      x[0] = NAN;
      continue;
    }
    x[0] = pos[3 * i];
    x[1] = pos[3 * i + 1];
    x[2] = pos[3 * i + 2];
    x[3] = radius[i];
    if (!listed) continue;
    double d[3] = {pos[3 * i] - built[3 * i], pos[3 * i + 1] - built[3 * i + 1], pos[3 * i + 2] - built[3 * i + 2]};
    min_image(s, d);
    double moved = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (clumps) {  // a member sphere moves with the turn too
      moved = sqrt(moved) + angle_between(quat + 4 * i, s->built_quat + 4 * i) * radius[i] * s->offset_max;
      moved *= moved;
    }
    if (moved > largest) largest = moved;
  }
  return largest;
}

// the largest displacement of an active particle since the last build (infinite: no list);
// packs the particles for this step's pair loop, and with threads weighs their shares' blocks
double largest_displacement(Dem* s, const double* pos, const double* flag, const double* quat, const double* radius,
                            const double* count_old) {
  int n = s->n, threads = s->threads;
  double largest = 0;
  if (threads == 1) {
    largest = displacement_range(s, pos, flag, quat, radius, count_old, NULL, 0, n);
  } else {
    long blocks = (n + WEIGHT_BLOCK - 1) / WEIGHT_BLOCK;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) reduction(max : largest) num_threads(threads)
#endif
    for (int t = 0; t < threads; t++) {
      int i0 = (int)(blocks * t / threads * WEIGHT_BLOCK), i1 = (int)(blocks * (t + 1) / threads * WEIGHT_BLOCK);
      double part = displacement_range(s, pos, flag, quat, radius, count_old, s->block_weight, i0, i1 < n ? i1 : n);
      if (part > largest) largest = part;
    }
  }
  return s->have_list ? sqrt(largest) : INFINITY;

}

// the cell offsets (x, y, z) that each pair of neighbouring cells comes up under once: the cell
// itself and its 13 forward neighbours (4 in a single column along x, dims[0] == 1)
static int forward_cells(const long* dims, long (*off)[3]) {
  int count = 0;
  for (long z = -1; z <= 1; z++) {
    for (long y = -1; y <= 1; y++) {
      for (long x = -1; x <= 1; x++) {
        if (dims[0] == 1 && x != 0) continue;
        if (z < 0 || (z == 0 && (y < 0 || (y == 0 && x < 0)))) continue;  // a backward one
        off[count][0] = x;
        off[count][1] = y;
        off[count][2] = z;
        count++;
      }
    }
  }
  return count;  // the first is (0, 0, 0)
}

// the pairs closer than ri + rj + skin between cell c's particles and those of c's forward
// cells (within c: each pair once), appended to `out`; -2 when it cannot grow. The cells'
// particles are read from `packed`: x, y, z, r in cell order (one cache line each, in a row).
static inline __attribute__((always_inline)) int cell_pairs_of(const Dem* s, long c, const long* dims,
                                                               const long (*off)[3], int noff,
                                                               const double* restrict packed, PairBuffer* out,
                                                               const int periodic) {
  long cx = c % dims[0], cy = (c / dims[0]) % dims[1], cz = c / (dims[0] * dims[1]);
  int wraps = periodic && dims[0] >= 3;
  const int* restrict start = s->cell_start;
  const double bound = s->bound, skin = s->skin;
  for (int o = 0; o < noff; o++) {
    long x = cx + off[o][0], y = cy + off[o][1], z = cz + off[o][2];
    if (wraps) x = (x + dims[0]) % dims[0];
    if (x < 0 || x >= dims[0] || y < 0 || y >= dims[1] || z < 0 || z >= dims[2]) continue;
    long other = (z * dims[1] + y) * dims[0] + x;
    for (int p = start[c]; p < start[c + 1]; p++) {
      const double* xi = packed + 4 * (size_t)p;
      const double xi0 = xi[0], xi1 = xi[1], xi2 = xi[2], ri = xi[3];
      for (int q = other == c ? p + 1 : start[other], end = start[other + 1]; q < end; q++) {
        const double* xj = packed + 4 * (size_t)q;
        double d[3] = {xj[0] - xi0, xj[1] - xi1, xj[2] - xi2};
        if (periodic) min_image(s, d);
        double reach = (ri + xj[3]) * bound + skin;
        if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= reach * reach) continue;
        if (out->count == out->cap) {
          long cap = 2 * out->cap + 1024;
          int* grown = realloc(out->ij, sizeof(int) * 2 * cap);
          if (!grown) return -2;
          out->ij = grown;
          out->cap = cap;
        }
        int i = s->cell_items[p], j = s->cell_items[q];
        out->ij[2 * out->count] = i < j ? i : j;
        out->ij[2 * out->count + 1] = i < j ? j : i;
        out->count++;
      }
    }
  }
  return 0;
}

static int cell_pairs(const Dem* s, long c, const long* dims, const long (*off)[3], int noff, const double* packed,
                      PairBuffer* out) {
  return s->periodic ? cell_pairs_of(s, c, dims, off, noff, packed, out, 1)
                     : cell_pairs_of(s, c, dims, off, noff, packed, out, 0);
}

// The active particles' cell coordinates (the world's, or the period's frame with the first
// one wrapped) into s->coord, and the box lo..hi of the grid: the bulk, mean +- 4 standard
// deviations within the extremes, so that particles far outside it (falling away, flung off)
// share its edge cells and a few of them do not blow up the grid or its cells; the period's
// length along its axis. Returns the active particles, -1 for a position that is not finite.
static int grid_box(Dem* s, const double* pos, const double* flag, double* lo, double* hi) {
  double mean[3] = {0, 0, 0}, square[3] = {0, 0, 0};
  int active = 0;
  double* u = s->coord;
  for (int i = 0; i < s->n; i++) {
    if (flag[i] == 0) continue;
    active++;
    const double* p = pos + 3 * i;
    if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) return -1;
    if (s->periodic) {
      double r[3] = {p[0] - s->porigin[0], p[1] - s->porigin[1], p[2] - s->porigin[2]};
      for (int a = 0; a < 3; a++) u[3 * i + a] = dot3(s->pbasis + 3 * a, r);
      u[3 * i] -= s->plen * floor(u[3 * i] / s->plen);
    } else {
      memcpy(u + 3 * i, p, sizeof(double) * 3);
    }
    for (int a = 0; a < 3; a++) {
      double x = u[3 * i + a];
      if (x < lo[a]) lo[a] = x;
      if (x > hi[a]) hi[a] = x;
      mean[a] += x;
      square[a] += x * x;
    }
  }
  for (int a = 0; a < 3 && active; a++) {
    double m = mean[a] / active, sd = sqrt(fmax(square[a] / active - m * m, 0));
    if (m - 4 * sd > lo[a]) lo[a] = m - 4 * sd;
    if (m + 4 * sd < hi[a]) hi[a] = m + 4 * sd;
  }
  if (s->periodic) {
    lo[0] = 0;
    hi[0] = s->plen;
  }
  return active;
}

// the grid's cells over lo..hi: their number along each axis and their widths (a sparse cloud:
// fewer, larger cells; periodic: whole cells over the period, under three one column)
static void grid_cells(const Dem* s, const double* radius, const double* flag, const double* lo, const double* hi,
                       int active, long* dims, double* width) {
  double cell = 2 * max_radius(s, radius, flag) + s->skin;
  for (;;) {
    long total = 1;
    for (int a = 0; a < 3; a++) {
      dims[a] = hi[a] > lo[a] ? (long)floor((hi[a] - lo[a]) / cell) + 1 : 1;  // a flat layer: one cell thick
      width[a] = cell;
    }
    if (s->periodic) {  // no double images
      dims[0] = (long)floor(s->plen / cell);
      if (dims[0] < 3) dims[0] = 1;
      width[0] = s->plen / dims[0];
    }
    for (int a = 0; a < 3; a++) total *= dims[a];
    if (total <= 4L * active + 64) break;
    cell *= 1.5;
  }
}

// the active particles into their cells (CSR cell_start, cell_items), each cell's items
// ascending, with their centres and radii in cell order (cell_pack); -2 without memory
static int bin_particles(Dem* s, const double* pos, const double* radius, const double* flag, const double* lo,
                         const long* dims, const double* width) {
  int n = s->n;
  long ncell = dims[0] * dims[1] * dims[2];
  const double* u = s->coord;
  if (ncell + 1 > s->cell_cap) {
    free(s->cell_start);
    s->cell_cap = (int)(ncell + 1);
    s->cell_start = malloc(sizeof(int) * s->cell_cap);
    if (!s->cell_start) return -2;
  }
  memset(s->cell_start, 0, sizeof(int) * (ncell + 1));
  for (int i = 0; i < n; i++) {
    if (flag[i] == 0) {
      s->cell_of[i] = -1;
      continue;
    }
    long c[3];
    for (int a = 0; a < 3; a++) {
      c[a] = (long)((u[3 * i + a] - lo[a]) / width[a]);
      if (c[a] >= dims[a]) c[a] = dims[a] - 1;
      if (c[a] < 0) c[a] = 0;
    }
    int id = (int)((c[2] * dims[1] + c[1]) * dims[0] + c[0]);
    s->cell_of[i] = id;
    s->cell_start[id + 1]++;
  }
  for (long c = 0; c < ncell; c++) s->cell_start[c + 1] += s->cell_start[c];
  int* cursor = malloc(sizeof(int) * ncell);
  if (!cursor) return -2;
  memcpy(cursor, s->cell_start, sizeof(int) * ncell);
  double* cell_pack = s->cell_pack;
  for (int i = 0; i < n; i++) {
    if (s->cell_of[i] < 0) continue;
    int p = cursor[s->cell_of[i]]++;
    s->cell_items[p] = i;
    for (int a = 0; a < 3; a++) cell_pack[4 * (size_t)p + a] = pos[3 * i + a];
    cell_pack[4 * (size_t)p + 3] = radius[i];
  }
  free(cursor);
  return 0;
}

// the pairs, cell by cell, into the threads' pair buffers (with threads, runs of cells to
// whichever thread is free: each particle's partners are sorted after, so the lists do not
// depend on who found which pair); -2 without memory
static int find_pairs(Dem* s, const long* dims) {
  long ncell = dims[0] * dims[1] * dims[2];
  long off[14][3];
  int noff = forward_cells(dims, off), threads = s->threads, failed = 0;
  const double* cell_pack = s->cell_pack;
  for (int t = 0; t < threads; t++) s->pairs[t].count = 0;
  if (threads == 1) {
    for (long c = 0; c < ncell; c++) {
      if (s->cell_start[c] == s->cell_start[c + 1]) continue;
      if (cell_pairs(s, c, dims, (const long(*)[3])off, noff, cell_pack, s->pairs)) failed = 1;
    }
  }
#ifdef _OPENMP
  else {
#pragma omp parallel num_threads(threads) reduction(| : failed)
    {
      PairBuffer* own = &s->pairs[omp_get_thread_num()];
      PairBuffer out = *own;  // on this thread's stack while it fills (no other thread's count in its line)
#pragma omp for schedule(dynamic, 64)
      for (long c = 0; c < ncell; c++) {
        if (s->cell_start[c] == s->cell_start[c + 1]) continue;
        if (cell_pairs(s, c, dims, (const long(*)[3])off, noff, cell_pack, &out)) failed = 1;
      }
      *own = out;
    }
  }
#endif
  return failed ? -2 : 0;
}

// each particle's partners j > i from the threads' pairs (CSR nbr_start, nbr), ascending in j
// (so that the force sums do not depend on when the list was built); -2 without memory
static int gather_partners(Dem* s) {
  int n = s->n, threads = s->threads;
  long total = 0;
  memset(s->nbr_start, 0, sizeof(int) * (n + 1));
  for (int t = 0; t < threads; t++) {
    total += s->pairs[t].count;
    for (long q = 0; q < s->pairs[t].count; q++) s->nbr_start[s->pairs[t].ij[2 * q] + 1]++;
  }
  if (total > s->nbr_cap) {
    int cap = (int)(total + total / 4 + 16);
    int* grown = realloc(s->nbr, sizeof(int) * cap);
    if (!grown) return -2;
    s->nbr = grown;
    s->nbr_cap = cap;
  }
  for (int i = 0; i < n; i++) {
    s->nbr_start[i + 1] += s->nbr_start[i];
    s->cell_of[i] = s->nbr_start[i];  // (the cells are done with: a fill cursor per particle)
  }
  for (int t = 0; t < threads; t++) {
    const int* ij = s->pairs[t].ij;
    for (long q = 0; q < s->pairs[t].count; q++) s->nbr[s->cell_of[ij[2 * q]]++] = ij[2 * q + 1];
  }
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
#endif
  for (int i = 0; i < n; i++) {
    int* list = s->nbr + s->nbr_start[i];
    for (int q = 1, end = s->nbr_start[i + 1] - s->nbr_start[i]; q < end; q++) {
      int j = list[q], at = q;
      for (; at > 0 && list[at - 1] > j; at--) list[at] = list[at - 1];
      list[at] = j;
    }
  }
  return 0;
}

// The neighbour list from the positions (and orientations, clumps) of now; 0, -1 for a
// position that is not finite, -2 without memory.
int build_list(Dem* s, const double* pos, const double* radius, const double* flag, const double* quat) {
  int n = s->n;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  int active = grid_box(s, pos, flag, lo, hi);
  if (active < 0) return -1;
  memcpy(s->built_pos, pos, sizeof(double) * 3 * n);
  if (quat) memcpy(s->built_quat, quat, sizeof(double) * 4 * n);
  s->have_list = 1;
  if (!active) {
    memset(s->nbr_start, 0, sizeof(int) * (n + 1));
    return 0;
  }
  long dims[3];
  double width[3];
  grid_cells(s, radius, flag, lo, hi, active, dims, width);
  if (bin_particles(s, pos, radius, flag, lo, dims, width)) return -2;
  if (find_pairs(s, dims)) return -2;
  return gather_partners(s);
}
