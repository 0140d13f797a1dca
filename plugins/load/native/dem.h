// vibro.dem: an explicit discrete-element engine for spheres and clumps, inside MuJoCo's step.
// The types every part of the engine shares, its small inline helpers and the functions one
// part calls in another. README.md in this folder: the state layout and the stages of a step.
//
// engine_schema.h is generated from plugins/load/engine_schema.py by setup.py (the settings
// table, the header fields, the state layout, the constants, the formulas).
#ifndef VIBRO_DEM_H
#define VIBRO_DEM_H

#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L  // sched_yield
#endif
#include <math.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#pragma GCC visibility push(hidden)  // nothing of the engine is the library's but DEM_EXPORT
#include "engine_schema.h"

#define PLUGIN_NAME "vibro.dem"
#define VIBRO_PI 3.14159265358979323846
#define WALL_BLOCK 128   // particles of a block of wall work (threads)
#define WEIGHT_BLOCK 64  // particles of a block of the shares' weights (threads)
#define DEM_EXPORT __attribute__((visibility("default")))  // the library's own symbols (the rest is hidden)
#define DEM_INLINE static inline __attribute__((always_inline))

typedef struct {
  double youngs, poisson, restitution, friction, rolling;
} Material;

// a mesh wall: its triangles in the geom's frame, and a grid of cells listing the triangles
// whose bounding boxes reach into each
typedef struct {
  int nface;
  double* tri;              // 9 per face: its three vertices
  double* box;              // 6 per face: its bounding box, low and high corner
  double* normal;           // 3 per face: its unit normal
  double lo[3], cell;       // the grid: its low corner and cell side
  long dims[3];
  int *start, *items;       // faces of each cell (CSR)
} Mesh;

// A pair list of one thread's cells: (lower, higher) particle numbers, grown as it fills.
typedef struct {
  int* ij;
  long count, cap;
} PairBuffer;

typedef struct Batch Batch;  // contacts waiting for the law (one per thread; contact.h)

// each share's first block whose walls nobody has taken, and its blocks with their pairs done (threads)
struct Sync {
  atomic_int next_block[MAX_THREADS], pairs_done[MAX_THREADS];
};

typedef struct Tally Tally;  // a pass's sums besides the particles' forces
struct Tally {
  _Alignas(64) double overflow;  // tallies in cache lines of their own: no thread writes another's
  double max_overlap, contacts;
  double reaction[6];   // force and torque about the body's origin of the particles on the walls
  double* wall_normal;  // per wall
  // a thread's pair sums on its own particles (below own_end) go to the step's arrays; on a
  // later thread's, to `far` (force 3N, torque 3N, contacts N), listed in `touched`
  int own_end, ntouched;
  double* far;
  int* touched;
  Batch* batch;  // contacts found and not yet through the law
};

typedef struct {
  // configuration
  int n, k;                 // particles, history slots per particle
  double radius, spread, density, skin;
  // the particle's shape, scaled by its radius: member spheres (centre in the body's principal
  // frame, radius), mass / (rho r^3), principal inertia / (rho r^5); one sphere by default
  int nmem;
  double mem[MAX_MEMBERS][4];
  double mass_factor, inertia_factor[3];
  double bound, offset_max;               // farthest member surface, farthest member centre (/ r)
  int isotropic;
  Material particle, wall_mat;
  double fill[6];
  int fill_given;                         // the config gave the fill box (else the default: no top)
  double seed;
  int periodic;                           // periodic along axis pbasis[0:3] through porigin, length plen
  double porigin[3], pbasis[9], plen;     // pbasis: three orthonormal axes (rows), the first the period's
  float color[4];
  int cap_spring_only;
  int rotation_locked;  // config rotation=locked: no particle turns (LIGGGHTS's template tflag off off off)
  int limit_force;      // config limit_force=on: the normal force never pulls (LIGGGHTS's limitForce on)
  int threads;                            // OpenMP threads of a step (results repeat for a given count)
  double *thread_force, *thread_wall;     // sums on the later threads' particles: (3 + 3 + 1) N and nwall each
  int* thread_touched;                    // the particles each of those sums touched (N each)
  double* block_weight;                   // threads: the shares' weights summed by WEIGHT_BLOCK particles
  // threads: each share's wall contacts in blocks of WALL_BLOCK particles, taken by whichever
  // thread is free once that share's pairs are done; a block's sums on the walls are its own
  Tally* block_tally;
  double* block_wall;                     // each block's normal force per wall
  int block0[MAX_THREADS + 1];            // the first block of each share
  struct Sync* sync;                      // the blocks' counters, in cache lines of their own
  int body;                 // body the plugin is attached to
  int nwall, *wall;         // its colliding geoms (boxes, planes and meshes)
  int* face_base;           // per wall: the number of its first face (a box or plane is one face)
  Mesh** mesh;              // per wall: its triangles (meshes only)
  int have_mesh;
  int *face_start, *face_items, face_cap;  // per particle: mesh faces near it at the last mask build
  // derived contact constants
  double pp_estar, pp_gstar, pp_beta, pw_estar, pw_gstar, pw_beta;
  StateLayout off;                        // the state's blocks (engine_schema.h), off.total its size
  // probes
  int probe;                              // the box geom whose top face is the trough bottom; -1: none
  double section, fell_off, touch_steps, flight_rise, behind;
  double *p_along, *p_height;             // this step's position along the trough and height (scratch)
  // scratch, rebuilt from the state
  double *force, *torque;                 // 3N each
  int *nbr_start, *nbr;                   // CSR neighbour list (j > i)
  int nbr_cap;
  double *built_pos;                      // positions at the last build (3N)
  double *packed;                         // this step's x, y, z, r per particle (4N; x NaN: parked)
  double *built_quat;                     // orientations at the last build (4N; clumps)
  double *mpos;                           // member centres this step (3 N nmem; clumps)
  double *coord;                          // cell coordinates of the last build (3N)
  double *cell_pack;                      // x, y, z, r of the last build in cell order (4N)
  int have_list;
  int *cell_of, *cell_start, *cell_items;  // cell_of: a particle's cell during a build (then its list's fill cursor)
  int cell_cap;
  PairBuffer pairs[MAX_THREADS];          // each thread's pairs of the last build
  Batch* batch;                           // each thread's contacts waiting for the law
  uint32_t* wall_mask;                    // per particle: walls within radius + skin at the last build
  int have_wall_mask;
  double wall_built_pos[3], wall_built_quat[4], wall_extent;  // the body's pose then; reach of its walls
  double gravity[3];                      // frame + MuJoCo gravity used by the last compute
  int computed;                           // a compute is waiting for its advance
} Dem;

typedef struct Pass Pass;  // one compute's inputs, shared by its threads (contact.h)

// ---------------------------------------------------------------------------------------------
// small helpers

static inline double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static inline void cross3(double* r, const double* a, const double* b) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

// the nearest image of a separation vector d across the period
static inline void min_image(const Dem* s, double* d) {
  if (!s->periodic) return;
  const double* a = s->pbasis;
  double along = d[0] * a[0] + d[1] * a[1] + d[2] * a[2];
  double shift = s->plen * nearbyint(along / s->plen);
  if (shift != 0) {
    for (int k = 0; k < 3; k++) d[k] -= shift * a[k];
  }
}

// a position brought back into the period [0, L) along its axis; returns the length taken off
static inline double wrap(const Dem* s, double* p) {
  if (!s->periodic) return 0;
  const double* a = s->pbasis;
  double along = (p[0] - s->porigin[0]) * a[0] + (p[1] - s->porigin[1]) * a[1] + (p[2] - s->porigin[2]) * a[2];
  if (along >= 0 && along < s->plen) return 0;
  double shift = s->plen * floor(along / s->plen);
  for (int k = 0; k < 3; k++) p[k] -= shift * a[k];
  return shift;
}

static inline double mass_of(const Dem* s, double r) { return s->density * s->mass_factor * r * r * r; }

// the rotation angle between two unit quaternions
static inline double angle_between(const double* q, const double* p) {
  double c = fabs(q[0] * p[0] + q[1] * p[1] + q[2] * p[2] + q[3] * p[3]);
  return c >= 1 ? 0 : 2 * acos(c);
}

// one sphere (or the clumps' spheres moving with their bodies)
static inline int spheres_only(const Dem* s) { return s->nmem == 1 && s->offset_max == 0; }

// a particle's weight in its thread's share, in twentieths of a contact (so that the sums are
// exact in any order): its contacts of the last step (its history count: the pairs it computes,
// j > i, and its walls) and half a contact more (its list and its integration; a parked one
// 0.05). With the walls shared in blocks (share_blocks, threads.c), the two threads' pairs and walls of
// the hopping bed at N = 20 000 took 0.420 and 0.411 s over 1080 steps, and waited 2 ms.
static inline double share_weight(const double* flag, const double* count_old, int i) {
  return flag[i] == 0 ? 1 : 10 + 20 * count_old[i];
}

static inline void* zalloc(size_t count, size_t size) { return calloc(count ? count : 1, size); }

// ---------------------------------------------------------------------------------------------
// what one part calls in another

// settings.c: a setting of the instance, read, defaulted and checked against the schema's range
// (0; -1 with a warning naming the instance, the key and the value)
int setting_double(const mjModel* m, int instance, int id, double* out);
int setting_int(const mjModel* m, int instance, int id, int* out);
int setting_choice(const mjModel* m, int instance, int id, int* out);
int setting_vector(const mjModel* m, int instance, int id, double* out);  // numbers read, 0 not given, -1
const char* setting_text(const mjModel* m, int instance, int id);          // "" when not given
void setting_warning(const mjModel* m, int instance, const char* format, ...);

// config.c, scratch.c, state_layout.c: an instance's engine from its config, its memory, its state's size
Dem* configure(const mjModel* m, int instance);
int allocate(Dem* s);
void release(Dem* s);
void huge_pages(const void* start, size_t bytes);  // 2 MiB pages where the kernel gives them
int state_size(const mjModel* m, int instance);
int read_count(const mjModel* m, int instance, int* n, int* k);
int attached_body(const mjModel* m, int instance);
int count_walls(const mjModel* m, int body, int* out);

// bed.c: the starting bed
double pour_bound(const Dem* s, double r);
void reset_bed(const Dem* s, const mjModel* m, mjtNum* state);

// numpy_random.c: numpy's default_rng(seed), the draws the pour makes, bit for bit
typedef struct {
  unsigned __int128 state, inc;  // PCG64
  int has_word;                  // the upper half of the last 64-bit output, not yet used
  uint32_t word;
} NumpyRandom;
void numpy_random_seed(NumpyRandom* g, uint64_t seed);
uint64_t numpy_random_next64(NumpyRandom* g);
double numpy_random_double(NumpyRandom* g);
double numpy_random_uniform(NumpyRandom* g, double low, double high);
int numpy_random_choice(NumpyRandom* g, int64_t population, int64_t size, int64_t* out);  // replace=False

// pour.c: the pour (vibro's bulk load calls it through ctypes): radii, the lattice's height, centres
DEM_EXPORT void vibro_dem_radii(int n, double seed, double radius, double spread, double* radii);
DEM_EXPORT double vibro_dem_pour_height(int n, double bound, double span, double width);
DEM_EXPORT int vibro_dem_pour(int n, double seed, double bound, double start, double span, double width,
                              double* centres);

// clumps.c, periodic.c, probes.c: their config, and what each does in a step
int read_shape(Dem* s, const mjModel* m, int instance);
int read_periodic(Dem* s, const mjModel* m, int instance);
int read_probes(Dem* s, const mjModel* m, int instance);
void place_members(Dem* s, const mjtNum* state);
void euler_turn(const Dem* s, const double* quat, double* omega, const double* torque, double scale, double dt);
void probe_measure(Dem* s, const mjModel* m, const mjData* d, mjtNum* state);
void probe_count(Dem* s, mjtNum* state);

// neighbour_list.c
double largest_displacement(Dem* s, const double* pos, const double* flag, const double* quat, const double* radius,
                            const double* count_old);
int build_list(Dem* s, const double* pos, const double* radius, const double* flag, const double* quat);

// walls.c, mesh_walls.c
double wall_displacement(const Dem* s, const mjData* d);
void build_wall_masks(Dem* s, const mjModel* m, const mjData* d, const double* pos, const double* radius,
                      const double* flag);
int prepare_meshes(Dem* s, const mjModel* m);
void release_meshes(Dem* s);
int build_face_lists(Dem* s, const mjModel* m, const mjData* d, const double* pos, const double* radius,
                     const double* flag);

// pairs.c, walls.c: the contacts of the particles i0..i1 with their partners j > i, with the walls
void pair_pass(const Pass* c, int i0, int i1, double* restrict force, double* restrict torque,
               double* restrict touching, Tally* tally);
void wall_pass(const Pass* c, int i0, int i1, double* restrict force, double* restrict torque,
               double* restrict touching, Tally* tally);

// cores.c: the threads of a step for a requested count (0: the cores and the bed's size)
DEM_EXPORT int vibro_dem_threads(int requested, int count);

// threads.c: a compute's contacts on the instance's threads
void run_shares(Dem* s, const Pass* pass, double* contacts, double* count_new, const double* flag,
                const double* count_old, Tally* tally);
void add_tally(Tally* sum, const Tally* part, int nwall);

// step.c, integrate.c, visualize.c: the plugin's callbacks of a step
void compute(const mjModel* m, mjData* d, int instance, int capability_bit);
void advance(const mjModel* m, mjData* d, int instance);
void visualize(const mjModel* m, mjData* d, const mjvOption* opt, mjvScene* scn, int instance);

#pragma GCC visibility pop
#endif  // VIBRO_DEM_H
