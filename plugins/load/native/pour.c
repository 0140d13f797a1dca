// vibro.dem: the pour, the one starting bed of vibro's bulk load (through ctypes, in trough axes)
// and of the engine opened by MuJoCo's own tools (reset, in its fill box). Radii uniform in
// radius (1 +- spread); centres on a lattice of pitch POUR_PITCH bounding radii, its layers from
// the bottom up, POUR_SITES_FILLED of its sites taken at random and each centre moved by up to
// POUR_JITTER bounding radii along each axis (the gaps stay at least 0.02 of that radius).
// Drawn with numpy's generator (numpy_random.c), so the bed is the one numpy would draw from the
// same seed.
#include "dem.h"

// (POUR_PITCH, POUR_LIFT, POUR_JITTER, POUR_SITES_FILLED, POUR_SEED_OFFSET: engine_schema.h)

// Python's float floor division x // y (y > 0): the lattice's sites along a span, as vibro's
// settings in Python would count them
static double floor_divide(double x, double y) {
  double mod = fmod(x, y);
  double div = (x - mod) / y;
  if (mod != 0 && mod < 0) div -= 1.0;
  if (div == 0) return 0;
  double whole = floor(div);
  return div - whole > 0.5 ? whole + 1.0 : whole;
}

// the lattice over span x width for n particles of bounding radius bound: sites along and across,
// layers; -1 when the region does not hold one site
static int pour_lattice(int n, double bound, double span, double width, long dims[3]) {
  double pitch = POUR_PITCH * bound;
  if (span < pitch || width < pitch) return -1;
  dims[0] = (long)floor_divide(span, pitch);
  dims[1] = (long)floor_divide(width, pitch);
  long sites = (long)ceil(n / POUR_SITES_FILLED);
  dims[2] = (long)ceil((double)sites / (double)(dims[0] * dims[1]));
  return 0;
}

static int ascending(const void* a, const void* b) {
  int64_t x = *(const int64_t*)a, y = *(const int64_t*)b;
  return (x > y) - (x < y);
}

DEM_EXPORT void vibro_dem_radii(int n, double seed, double radius, double spread, double* radii) {
  NumpyRandom g;
  numpy_random_seed(&g, (uint64_t)seed);
  for (int i = 0; i < n; i++) radii[i] = radius * (1.0 + numpy_random_uniform(&g, -spread, spread));
}

DEM_EXPORT double vibro_dem_pour_height(int n, double bound, double span, double width) {
  long dims[3];
  if (n < 1 || pour_lattice(n, bound, span, width, dims)) return -1;
  return POUR_LIFT * bound + (dims[2] - 1) * POUR_PITCH * bound + bound;
}

DEM_EXPORT int vibro_dem_pour(int n, double seed, double bound, double start, double span, double width,
                              double* centres) {
  long dims[3];
  if (n < 1 || pour_lattice(n, bound, span, width, dims)) return -1;
  long nx = dims[0], ny = dims[1], nz = dims[2], sites = nx * ny * nz;
  int64_t* chosen = malloc(sizeof(int64_t) * (size_t)n);
  if (!chosen) return -1;
  NumpyRandom g;
  numpy_random_seed(&g, (uint64_t)seed + (uint64_t)POUR_SEED_OFFSET);
  if (numpy_random_choice(&g, sites, n, chosen)) {
    free(chosen);
    return -1;
  }
  qsort(chosen, (size_t)n, sizeof(int64_t), ascending);  // the lattice's order: x slowest, then y, then z
  double pitch = POUR_PITCH * bound;
  for (int i = 0; i < n; i++) {
    long site = (long)chosen[i], ix = site / (ny * nz), iy = (site / nz) % ny, iz = site % nz;
    centres[3 * i] = start + (ix + 0.5) * pitch + (span - nx * pitch) / 2;
    centres[3 * i + 1] = -width / 2 + (iy + 0.5) * pitch + (width - ny * pitch) / 2;
    centres[3 * i + 2] = bound * POUR_LIFT + iz * pitch;
  }
  free(chosen);
  for (int i = 0; i < 3 * n; i++) centres[i] += numpy_random_uniform(&g, -POUR_JITTER, POUR_JITTER) * bound;
  return 0;
}
