// vibro.dem: how many threads a step takes (config threads). 0 asks for the cores this process
// may use (its CPU affinity, as os.sched_getaffinity; no more than OMP_NUM_THREADS where that is
// set, as a study's workers each get their share), at most one a THREAD_PARTICLES particles (a
// smaller share costs more in its waits than it gains) and MAX_THREADS. The one rule: the
// engine's configure and vibro's summary (vibro_dem_threads through ctypes) both ask it.
#define _GNU_SOURCE
#include <sched.h>
#include <stdlib.h>

#include "dem.h"

DEM_EXPORT int vibro_dem_threads(int requested, int count) {
#ifdef _OPENMP
  if (requested > 0) return requested;
  int cores = 1;
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof(set), &set) == 0) cores = CPU_COUNT(&set);
  const char* limit = getenv("OMP_NUM_THREADS");
  int most_asked = limit ? atoi(limit) : 0;
  if (most_asked >= 1 && most_asked < cores) cores = most_asked;
  int most = count / THREAD_PARTICLES;
  int threads = cores < most ? cores : most;
  if (threads < 1) threads = 1;
  return threads < MAX_THREADS ? threads : MAX_THREADS;
#else
  (void)requested;
  (void)count;
  return 1;  // compiled without OpenMP
#endif
}
