// vibro.dem: an explicit discrete-element engine for spheres, inside MuJoCo's step.
//
// A MuJoCo engine plugin with the passive capability, attached to the body whose colliding
// geoms are the walls (the trough):
//
//   <extension><plugin plugin="vibro.dem"><instance name="load">
//     <config key="count" value="1000"/> ...
//   </instance></plugin></extension>
//   <body name="trough"> <plugin instance="load"/> <geom type="box" .../> </body>
//
// Contact law: LIGGGHTS's `model hertz tangential history` (Hertz normal spring with the
// restitution mapped to a damping, a Mindlin tangential spring with history, the Coulomb
// limit), plus constant-directional-torque rolling resistance (LIGGGHTS's `cdt`):
//   R* = ri rj / (ri + rj), m* = mi mj / (mi + mj),
//   1/E* = (1 - nui^2)/Ei + (1 - nuj^2)/Ej,  1/G* = 2 (2 - nui)(1 + nui)/Ei + 2 (2 - nuj)(1 + nuj)/Ej,
//   Sn = 2 E* sqrt(R* dn), kn = 4/3 E* sqrt(R* dn), kt = St = 8 G* sqrt(R* dn),
//   beta = ln e / sqrt(ln^2 e + pi^2), gn = -2 sqrt(5/6) beta sqrt(Sn m*), gt = -2 sqrt(5/6) beta sqrt(St m*),
//   Fn = kn dn - gn vn (its tensile end kept, as LIGGGHTS's default limitForce off; config
//   limit_force=on sets a pulling Fn to 0, as limitForce on),
//   xi += vt dt (projected on the tangent plane), Ft = -(kt xi + gt vt) while kt |xi| <= mu |Fn|,
//   else Ft = -mu |Fn| xi / |xi| (sliding, xi rescaled to it); |Ft| never exceeds mu |Fn|
//   (config tangential_cap=total), or, as LIGGGHTS does, the dashpot comes on top of a sticking
//   spring (tangential_cap=spring),
//   rolling torque -mu_r kn dn R* w_r/|w_r| without its part along the normal.
//
// Optionally periodic along one axis (config periodic = origin, axis, length, world frame): a
// particle leaving the period re-enters at its other end, and contacts see across the seam
// (nearest image), as LIGGGHTS's `boundary p`.
//
// Time stepping: `compute` (in MuJoCo's passive stage, at time t, where the trough's pose and
// velocity are current) finds every contact and its force, adds the walls' reaction to
// qfrc_passive, and keeps the new contact histories; `advance` (after MuJoCo's integration)
// moves the particles by symplectic Euler with those forces and commits the histories. Calling
// `compute` twice (an extra mj_forward) changes nothing.
//
// Threads (config threads, OpenMP): each thread takes a consecutive range of particles of about
// equal work, weighed from the state (each particle's contacts of the last step), and sums the
// forces of its pairs (i in its range, j > i) into the step's arrays, those on a later thread's
// particles into a buffer of its own that the owner adds after the particle's walls. The wall
// contacts go in blocks of particles to whichever thread is free once the block's pairs are
// done, each block's reaction on the walls summed on its own and the blocks added in order; so
// a run repeats bit for bit for a given thread count, restored from its state or not, and one
// thread adds in the order of the list.
//
// Plugin state (mjData.plugin_state, so mj_copyData / mj_getState carry it), doubles:
//   header[HEADER]  frame acceleration a0 + a1 sin(omega t + phase) [m/s^2], steps, counters
//   wall_normal[nwall]  normal force on each wall geom, last compute [N]
//   then, per particle (structure of arrays): pos[3N], quat[4N], vel[3N], omega[3N], radius[N],
//   flag[N] (0 parked, 1 active, 3 active with its contact history to be cleared),
//   contacts[N] (contacts this step), the probes' per-particle state (along[N]: position along
//   the trough at the last step, travel[N]: length added by periodic wraps, last_touch[N]: step
//   of the last contact, rise[N], touch_height[N]: height above that contact's), and two banks of contact history, the current one named
//   by header[H_BANK]: count[N], then K slots per particle of 4 values each, the partner
//   (j >= 0: particle j > i, -2 - w: wall w) and the tangential spring's 3 components (a slot
//   in one cache line with its partner). `compute` reads the current bank and writes the
//   other; `advance` swaps them.
// Contact lists, forces and cells are plugin data, rebuilt from the state when needed.

#define _POSIX_C_SOURCE 200809L  // sched_yield
#include <math.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define PLUGIN_NAME "vibro.dem"
#define VIBRO_PI 3.14159265358979323846
#define MAX_THREADS 64
#define MAX_MEMBERS 8   // spheres of a clump
#define WALL_BLOCK 128  // particles of a block of wall work (threads)
#define WEIGHT_BLOCK 64  // particles of a block of the shares' weights (threads)
#define RAYLEIGH_SHARE 0.5  // largest step / Rayleigh time (dem.py: RAYLEIGH_SHARE)

// header layout
enum {
  H_A0 = 0,            // constant frame acceleration (3)
  H_A1 = 3,            // harmonic frame acceleration amplitude (3)
  H_OMEGA = 6,         // its angular frequency [rad/s]
  H_PHASE = 7,         // its phase [rad]
  H_STEPS = 8,         // steps advanced
  H_OVERFLOW = 9,      // contacts whose history found no free slot (whole run)
  H_REBUILDS = 10,     // neighbour-list rebuilds (whole run)
  H_MAX_OVERLAP = 11,  // largest overlap / radius of the last compute
  H_NCONTACT = 12,     // contacts of the last compute
  H_WALL_FORCE = 13,   // total force of the particles on the walls, last compute (3)
  H_VERSION = 16,      // mjVERSION_HEADER the engine was compiled against
  H_BANK = 17,         // which history bank is current (0 or 1)
  // probes of the transport (config probe_geom), in the frame of that box's top face
  H_P_VELOCITY = 18,   // mean velocity of the active particles along it, relative to it [m/s]
  H_P_OUTSIDE = 19,    // active particles outside the trough (past its ends, below it, beside it)
  H_P_PASSED = 20,     // mass through the section, net downstream (whole run) [kg]
  H_P_FLIGHT = 21,     // particle-steps in flight, counted on landing (whole run)
  H_P_WRAPS = 22,      // passes through the periodic boundary (whole run)
  HEADER = 32
};

static const char* kAttributes[] = {
  "count", "radius", "radius_spread", "density", "youngs_modulus", "poisson", "restitution",
  "friction", "rolling_friction", "wall_youngs_modulus", "wall_poisson", "wall_restitution",
  "wall_friction", "wall_rolling_friction", "skin", "max_contacts", "fill", "seed", "color",
  "tangential_cap", "periodic", "threads", "probe_geom", "probe", "clump", "clump_mass", "clump_inertia",
  "rotation", "limit_force",
};
#define NATTR ((int)(sizeof(kAttributes) / sizeof(kAttributes[0])))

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

typedef struct Batch Batch;  // contacts waiting for the law (one per thread)
static Batch* allocate_batches(int threads);
// each share's next wall block and whether its pairs are done (threads)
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
  // state layout (offsets into the instance's state)
  int off_wall, off_pos, off_quat, off_vel, off_omega, off_radius, off_flag, off_contacts,
      off_along, off_travel, off_last, off_rise, off_touch_height, off_count[2], off_slots[2], nstate;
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

static Mesh* build_mesh(const mjModel* m, int g, double cell);
static int closest_on_triangle(const double* p, const double* a, const double* b, const double* c, double* out);

// ---------------------------------------------------------------------------------------------
// configuration

static double attr_double(const mjModel* m, int instance, const char* key, double dflt) {
  const char* s = mj_getPluginConfig(m, instance, key);
  if (!s || !s[0]) return dflt;
  char* end;
  double v = strtod(s, &end);
  return end == s ? NAN : v;
}

static int attr_vector(const mjModel* m, int instance, const char* key, double* out, int n) {
  const char* s = mj_getPluginConfig(m, instance, key);
  if (!s || !s[0]) return 0;
  for (int i = 0; i < n; i++) {
    char* end;
    out[i] = strtod(s, &end);
    if (end == s) return -1;
    s = end;
  }
  return n;
}

static int read_count(const mjModel* m, int instance, int* n, int* k) {
  double count = attr_double(m, instance, "count", NAN);
  double slots = attr_double(m, instance, "max_contacts", 16);
  if (!(count >= 1) || count != floor(count) || count > 1e8) {
    mju_warning("%s: config count=%s must be a whole number >= 1", PLUGIN_NAME,
                mj_getPluginConfig(m, instance, "count"));
    return -1;
  }
  if (!(slots >= 1) || slots != floor(slots) || slots > 64) {
    mju_warning("%s: config max_contacts=%g must be a whole number in 1..64", PLUGIN_NAME, slots);
    return -1;
  }
  *n = (int)count;
  *k = (int)slots;
  return 0;
}

static void layout(Dem* s, int nwall) {
  int n = s->n, k = s->k;
  s->off_wall = HEADER;
  s->off_pos = s->off_wall + nwall;
  s->off_quat = s->off_pos + 3 * n;
  s->off_vel = s->off_quat + 4 * n;
  s->off_omega = s->off_vel + 3 * n;
  s->off_radius = s->off_omega + 3 * n;
  s->off_flag = s->off_radius + n;
  s->off_contacts = s->off_flag + n;
  s->off_along = s->off_contacts + n;
  s->off_travel = s->off_along + n;
  s->off_last = s->off_travel + n;
  s->off_rise = s->off_last + n;
  s->off_touch_height = s->off_rise + n;
  int at = s->off_touch_height + n;
  for (int b = 0; b < 2; b++) {
    s->off_count[b] = at;
    s->off_slots[b] = at + n;
    at += n + 4 * k * n;
  }
  s->nstate = at;
}

static int attached_body(const mjModel* m, int instance) {
  for (int b = 0; b < m->nbody; b++) {
    if (m->body_plugin[b] == instance) return b;
  }
  return -1;
}

static int count_walls(const mjModel* m, int body, int* out) {
  int count = 0;
  for (int g = m->body_geomadr[body]; g < m->body_geomadr[body] + m->body_geomnum[body]; g++) {
    if (!(m->geom_contype[g] || m->geom_conaffinity[g])) continue;
    int type = m->geom_type[g];
    if (type != mjGEOM_BOX && type != mjGEOM_PLANE && type != mjGEOM_MESH) continue;
    if (out) out[count] = g;
    count++;
  }
  return count;
}

static int nstate(const mjModel* m, int instance) {
  int n, k;
  if (read_count(m, instance, &n, &k)) return 0;
  int body = attached_body(m, instance);
  int nwall = body >= 0 ? count_walls(m, body, NULL) : 0;
  Dem s;
  s.n = n;
  s.k = k;
  layout(&s, nwall);
  return s.nstate;
}

static double effective_modulus(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
}

static double effective_shear(double e1, double nu1, double e2, double nu2) {
  return 1.0 / (2 * (2 - nu1) * (1 + nu1) / e1 + 2 * (2 - nu2) * (1 + nu2) / e2);
}

static double damping_beta(double e) {
  if (e <= 0) return -1.0;
  double l = log(e);
  return l / sqrt(l * l + VIBRO_PI * VIBRO_PI);
}

// a config key of two values: *on = 1 for the second, 0 for the first or none; -1 (with a
// warning naming the key, its value and the two allowed) for anything else
static int read_choice(const mjModel* m, int instance, const char* key, const char* first, const char* second,
                       const char* meaning, int* on) {
  const char* value = mj_getPluginConfig(m, instance, key);
  if (value && value[0] && strcmp(value, first) && strcmp(value, second)) {
    mju_warning("%s: config %s=%s must be %s %s", PLUGIN_NAME, key, value, first, meaning);
    return -1;
  }
  *on = value && !strcmp(value, second);
  return 0;
}

static int read_material(const mjModel* m, int instance, const char* prefix, Material* mat,
                         const Material* dflt) {
  char key[64];
  snprintf(key, sizeof(key), "%syoungs_modulus", prefix);
  mat->youngs = attr_double(m, instance, key, dflt ? dflt->youngs : 1e7);
  snprintf(key, sizeof(key), "%spoisson", prefix);
  mat->poisson = attr_double(m, instance, key, dflt ? dflt->poisson : 0.3);
  snprintf(key, sizeof(key), "%srestitution", prefix);
  mat->restitution = attr_double(m, instance, key, dflt ? dflt->restitution : 0.5);
  snprintf(key, sizeof(key), "%sfriction", prefix);
  mat->friction = attr_double(m, instance, key, dflt ? dflt->friction : 0.5);
  snprintf(key, sizeof(key), "%srolling_friction", prefix);
  mat->rolling = attr_double(m, instance, key, dflt ? dflt->rolling : 0.0);
  if (!(mat->youngs > 0)) {
    mju_warning("%s: config %syoungs_modulus=%g must be > 0", PLUGIN_NAME, prefix, mat->youngs);
    return -1;
  }
  if (!(mat->poisson > -1 && mat->poisson < 0.5)) {
    mju_warning("%s: config %spoisson=%g must lie in (-1, 0.5)", PLUGIN_NAME, prefix, mat->poisson);
    return -1;
  }
  if (!(mat->restitution >= 0 && mat->restitution <= 1)) {
    mju_warning("%s: config %srestitution=%g must lie in [0, 1]", PLUGIN_NAME, prefix, mat->restitution);
    return -1;
  }
  if (!(mat->friction >= 0) || !(mat->rolling >= 0)) {
    mju_warning("%s: config %sfriction=%g and %srolling_friction=%g must be >= 0", PLUGIN_NAME, prefix,
                mat->friction, prefix, mat->rolling);
    return -1;
  }
  return 0;
}

static void* zalloc(size_t count, size_t size) {
  return calloc(count ? count : 1, size);
}

static void release(Dem* s) {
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
  for (int w = 0; s->mesh && w < s->nwall; w++) {
    if (!s->mesh[w]) continue;
    free(s->mesh[w]->tri);
    free(s->mesh[w]->box);
    free(s->mesh[w]->normal);
    free(s->mesh[w]->start);
    free(s->mesh[w]->items);
    free(s->mesh[w]);
  }
  free(s->mesh);
  free(s->face_base);
  free(s->face_start);
  free(s->face_items);
  free(s);
}

static int allocate(Dem* s) {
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
  (void)k;
  return (s->force && s->torque && s->nbr_start && s->nbr &&
          s->built_pos && s->packed && s->built_quat && s->mpos && s->coord && s->cell_pack && s->cell_of && s->cell_items && s->wall_mask && s->thread_force && s->thread_touched &&
          s->thread_wall && s->block_tally && s->block_wall && s->block_weight && s->sync && s->p_along && s->p_height && s->batch) ? 0 : -1;
}


static Dem* configure(const mjModel* m, int instance) {
  Dem* s = calloc(1, sizeof(Dem));
  if (!s) return NULL;
  if (read_count(m, instance, &s->n, &s->k)) goto fail;
  if (m->opt.integrator == mjINT_RK4) {
    mju_warning("%s: the RK4 integrator calls the passive stage four times a step; use Euler or "
                "implicitfast", PLUGIN_NAME);
    goto fail;
  }
  s->body = attached_body(m, instance);
  if (s->body < 0) {
    mju_warning("%s: instance %d is attached to no body: put <plugin instance=\"...\"/> in the trough's "
                "<body>", PLUGIN_NAME, instance);
    goto fail;
  }
  s->nwall = count_walls(m, s->body, NULL);
  s->wall = zalloc((size_t)s->nwall, sizeof(int));
  if (!s->wall) goto fail;
  count_walls(m, s->body, s->wall);
  s->radius = attr_double(m, instance, "radius", 0.002);
  s->spread = attr_double(m, instance, "radius_spread", 0.0);
  s->density = attr_double(m, instance, "density", 2500.0);
  s->seed = attr_double(m, instance, "seed", 1.0);
  if (!(s->radius > 0) || !(s->spread >= 0 && s->spread < 1) || !(s->density > 0)) {
    mju_warning("%s: config radius=%g (> 0), radius_spread=%g (0..1) or density=%g (> 0) out of range",
                PLUGIN_NAME, s->radius, s->spread, s->density);
    goto fail;
  }
  s->skin = attr_double(m, instance, "skin", 0.4 * s->radius);
  if (!(s->skin > 0)) {
    mju_warning("%s: config skin=%g must be > 0", PLUGIN_NAME, s->skin);
    goto fail;
  }
  if (read_material(m, instance, "", &s->particle, NULL)) goto fail;
  if (read_material(m, instance, "wall_", &s->wall_mat, &s->particle)) goto fail;
  double fill[6] = {-0.05, -0.02, 0.0, 0.05, 0.02, 0.05};
  int got = attr_vector(m, instance, "fill", fill, 6);
  if (got < 0) {
    mju_warning("%s: config fill must be six numbers (x0 y0 z0 x1 y1 z1, body frame)", PLUGIN_NAME);
    goto fail;
  }
  memcpy(s->fill, fill, sizeof(fill));
  double color[4] = {0.85, 0.7, 0.4, 1.0};
  if (attr_vector(m, instance, "color", color, 4) < 0) {
    mju_warning("%s: config color must be four numbers (rgba)", PLUGIN_NAME);
    goto fail;
  }
  for (int i = 0; i < 4; i++) s->color[i] = (float)color[i];
  if (read_choice(m, instance, "tangential_cap", "total", "spring", "(|Ft| <= mu |Fn|) or spring (LIGGGHTS)",
                  &s->cap_spring_only) ||
      read_choice(m, instance, "rotation", "free", "locked", "or locked (the particles only translate)",
                  &s->rotation_locked) ||
      read_choice(m, instance, "limit_force", "off", "on", "or on (the normal force never pulls)", &s->limit_force)) {
    goto fail;
  }
  s->probe = -1;
  const char* probe = mj_getPluginConfig(m, instance, "probe_geom");
  if (probe && probe[0]) {
    s->probe = mj_name2id(m, mjOBJ_GEOM, probe);
    if (s->probe < 0 || m->geom_type[s->probe] != mjGEOM_BOX) {
      mju_warning("%s: config probe_geom=%s must name a box geom (the trough bottom)", PLUGIN_NAME, probe);
      goto fail;
    }
    double values[5] = {0, 0.05, 10, 0.01, 0};
    if (attr_vector(m, instance, "probe", values, 5) < 0) {
      mju_warning("%s: config probe must be five numbers: section (m from the inlet), fell-off margin (m), "
                  "steps without contact that make a flight, rise / radius of a flight, 1 to count the inlet "
                  "end as outside", PLUGIN_NAME);
      goto fail;
    }
    s->section = values[0];
    s->fell_off = values[1];
    s->touch_steps = values[2];
    s->flight_rise = values[3];
    s->behind = values[4];
  }
  double members[4 * MAX_MEMBERS + 1];
  const char* clump = mj_getPluginConfig(m, instance, "clump");
  s->nmem = 1;
  s->mem[0][0] = s->mem[0][1] = s->mem[0][2] = 0;
  s->mem[0][3] = 1;
  s->mass_factor = 4.0 / 3.0 * VIBRO_PI;
  for (int a = 0; a < 3; a++) s->inertia_factor[a] = 0.4 * s->mass_factor;
  if (clump && clump[0]) {
    int count = 0;
    const char* c = clump;
    for (;;) {
      char* end;
      double v = strtod(c, &end);
      if (end == c) break;
      if (count >= 4 * MAX_MEMBERS) {
        count = -1;
        break;
      }
      members[count++] = v;
      c = end;
    }
    double inertia[3];
    double mass = attr_double(m, instance, "clump_mass", NAN);
    if (count <= 0 || count % 4 || attr_vector(m, instance, "clump_inertia", inertia, 3) != 3 || !(mass > 0) ||
        !(inertia[0] > 0 && inertia[1] > 0 && inertia[2] > 0)) {
      mju_warning("%s: config clump must be 1..%d spheres (x y z r each, / radius, principal frame) with "
                  "clump_mass (/ rho r^3 > 0) and clump_inertia (3 principal values / rho r^5 > 0)",
                  PLUGIN_NAME, MAX_MEMBERS);
      goto fail;
    }
    s->nmem = count / 4;
    for (int k = 0; k < s->nmem; k++) {
      for (int a = 0; a < 4; a++) s->mem[k][a] = members[4 * k + a];
      if (!(s->mem[k][3] > 0)) {
        mju_warning("%s: config clump: sphere %d has radius %g", PLUGIN_NAME, k, s->mem[k][3]);
        goto fail;
      }
    }
    s->mass_factor = mass;
    for (int a = 0; a < 3; a++) s->inertia_factor[a] = inertia[a];
  }
  s->bound = s->offset_max = 0;
  for (int k = 0; k < s->nmem; k++) {
    double o = sqrt(s->mem[k][0] * s->mem[k][0] + s->mem[k][1] * s->mem[k][1] + s->mem[k][2] * s->mem[k][2]);
    if (o > s->offset_max) s->offset_max = o;
    if (o + s->mem[k][3] > s->bound) s->bound = o + s->mem[k][3];
  }
  s->isotropic = s->inertia_factor[0] == s->inertia_factor[1] && s->inertia_factor[1] == s->inertia_factor[2];
  double threads = attr_double(m, instance, "threads", 1);
  if (!(threads >= 1 && threads <= MAX_THREADS) || threads != floor(threads)) {
    mju_warning("%s: config threads=%g must be a whole number in 1..%d", PLUGIN_NAME, threads, MAX_THREADS);
    goto fail;
  }
#ifdef _OPENMP
  s->threads = (int)threads;
#else
  s->threads = 1;  // compiled without OpenMP
#endif
  double period[7];
  int given = attr_vector(m, instance, "periodic", period, 7);
  if (given < 0 || (given > 0 && !(period[6] > 0))) {
    mju_warning("%s: config periodic must be seven numbers: origin (3), axis (3), length > 0 (world frame)",
                PLUGIN_NAME);
    goto fail;
  }
  if (given > 0) {
    double* a = s->pbasis;
    double norm = sqrt(period[3] * period[3] + period[4] * period[4] + period[5] * period[5]);
    if (!(norm > 0)) {
      mju_warning("%s: config periodic: the axis is zero", PLUGIN_NAME);
      goto fail;
    }
    for (int k = 0; k < 3; k++) {
      s->porigin[k] = period[k];
      a[k] = period[3 + k] / norm;
    }
    // two axes across the period's: b perpendicular to a, c = a x b
    double helper[3] = {fabs(a[0]) < 0.9 ? 1.0 : 0.0, fabs(a[0]) < 0.9 ? 0.0 : 1.0, 0.0};
    double* b = s->pbasis + 3;
    double along = helper[0] * a[0] + helper[1] * a[1] + helper[2] * a[2];
    for (int k = 0; k < 3; k++) b[k] = helper[k] - along * a[k];
    double bn = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    for (int k = 0; k < 3; k++) b[k] /= bn;
    double* c = s->pbasis + 6;
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
    s->plen = period[6];
    s->periodic = 1;
  }
  const Material* p = &s->particle;
  const Material* w = &s->wall_mat;
  s->pp_estar = effective_modulus(p->youngs, p->poisson, p->youngs, p->poisson);
  s->pp_gstar = effective_shear(p->youngs, p->poisson, p->youngs, p->poisson);
  s->pp_beta = damping_beta(p->restitution);
  s->pw_estar = effective_modulus(p->youngs, p->poisson, w->youngs, w->poisson);
  s->pw_gstar = effective_shear(p->youngs, p->poisson, w->youngs, w->poisson);
  s->pw_beta = damping_beta(w->restitution);
  // the largest step: half the Rayleigh time of the smallest sphere (LIGGGHTS converges at 48 %
  // of it on a vibrating bed), t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu))
  double smallest = s->mem[0][3];
  for (int k = 1; k < s->nmem; k++) smallest = fmin(smallest, s->mem[k][3]);
  double rmin = s->radius * (1 - s->spread) * smallest;
  double shear = p->youngs / (2 * (1 + p->poisson));
  double rayleigh = VIBRO_PI * rmin * sqrt(s->density / shear) / (0.1631 * p->poisson + 0.8766);
  if (m->opt.timestep > RAYLEIGH_SHARE * rayleigh) {
    mju_warning("%s: timestep=%g s is too large for spheres of radius %g m (smallest), youngs_modulus=%g Pa, "
                "poisson=%g, density=%g kg/m^3: the largest step is %.4g s (%g of the Rayleigh time %.4g s)",
                PLUGIN_NAME, m->opt.timestep, rmin, p->youngs, p->poisson, s->density,
                RAYLEIGH_SHARE * rayleigh, RAYLEIGH_SHARE, rayleigh);
    goto fail;
  }
  s->face_base = zalloc((size_t)s->nwall, sizeof(int));
  s->mesh = zalloc((size_t)s->nwall, sizeof(Mesh*));
  if (!s->face_base || !s->mesh) goto fail;
  for (int w = 0, faces = 0; w < s->nwall; w++) {
    s->face_base[w] = faces;
    if (m->geom_type[s->wall[w]] != mjGEOM_MESH) {
      faces += 1;
      continue;
    }
    double reach = s->radius * (1 + s->spread) * s->bound + s->skin;
    s->mesh[w] = build_mesh(m, s->wall[w], 2 * reach);
    if (!s->mesh[w]) {
      const char* name = mj_id2name(m, mjOBJ_GEOM, s->wall[w]);
      mju_warning("%s: mesh geom %s (id %d) of the walls has no mesh data, or no memory for it", PLUGIN_NAME,
                  name ? name : "(unnamed)", s->wall[w]);
      goto fail;
    }
    s->have_mesh = 1;
    faces += s->mesh[w]->nface;
  }
  if (s->have_mesh && s->nwall > 32) {
    const char* name = mj_id2name(m, mjOBJ_BODY, s->body);
    mju_warning("%s: body %s has %d colliding walls with a mesh among them: mesh walls need 32 walls at most "
                "(make the others contype=\"0\" conaffinity=\"0\", or join them into the mesh)", PLUGIN_NAME,
                name ? name : "(unnamed)", s->nwall);
    goto fail;
  }
  layout(s, s->nwall);
  if (allocate(s)) goto fail;
  s->face_start = zalloc((size_t)s->n + 1, sizeof(int));
  if (!s->face_start) goto fail;
  return s;
fail:
  release(s);
  return NULL;
}

// ---------------------------------------------------------------------------------------------
// small vector helpers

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

static uint64_t splitmix(uint64_t* x) {
  uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

static double uniform(uint64_t* x) { return (splitmix(x) >> 11) * (1.0 / 9007199254740992.0); }

static inline double mass_of(const Dem* s, double r) { return s->density * s->mass_factor * r * r * r; }

// the rotation angle between two unit quaternions
static inline double angle_between(const double* q, const double* p) {
  double c = fabs(q[0] * p[0] + q[1] * p[1] + q[2] * p[2] + q[3] * p[3]);
  return c >= 1 ? 0 : 2 * acos(c);
}

// ---------------------------------------------------------------------------------------------
// callbacks: init, destroy, copy, reset

static int init(const mjModel* m, mjData* d, int instance) {
  Dem* s = configure(m, instance);
  if (!s) return -1;
  d->plugin_data[instance] = (uintptr_t)s;
  return 0;
}

static void destroy(mjData* d, int instance) {
  release((Dem*)d->plugin_data[instance]);
  d->plugin_data[instance] = 0;
}

static void copy(mjData* dest, const mjModel* m, const mjData* src, int instance) {
  // plugin data is rebuilt from the state: a fresh one for the copy
  (void)src;
  destroy(dest, instance);
  init(m, dest, instance);
}

// A starting bed: the particles on a cubic lattice in the fill box (body frame at qpos0), radii
// uniform in radius (1 +- spread) from the seed, at rest. Scenes that pour their own bed write
// positions and radii into the state after reset.
static void reset(const mjModel* m, mjtNum* state, void* data, int instance) {
  Dem* s = (Dem*)data;
  (void)instance;
  if (!s) return;
  int n = s->n, k = s->k;
  memset(state, 0, sizeof(mjtNum) * s->nstate);
  state[H_VERSION] = mjVERSION_HEADER;
  double* pos = state + s->off_pos;
  double* quat = state + s->off_quat;
  double* radius = state + s->off_radius;
  double* flag = state + s->off_flag;
  uint64_t rng = (uint64_t)(s->seed * 1000003.0) + 12345;
  double rmax = s->radius * (1 + s->spread);
  double pitch = 2.05 * rmax;
  const double* f = s->fill;
  int nx = (int)fmax(1, floor((f[3] - f[0]) / pitch));
  int ny = (int)fmax(1, floor((f[4] - f[1]) / pitch));
  // body frame at the model's reference pose (body_pos, body_quat composed up to the world)
  double bpos[3] = {0, 0, 0}, bquat[4] = {1, 0, 0, 0};
  for (int b = s->body; b > 0; b = m->body_parentid[b]) {
    double rotated[3], q[4];
    mju_rotVecQuat(rotated, bpos, m->body_quat + 4 * b);
    for (int a = 0; a < 3; a++) bpos[a] = rotated[a] + m->body_pos[3 * b + a];
    mju_mulQuat(q, m->body_quat + 4 * b, bquat);
    memcpy(bquat, q, sizeof(q));
  }
  double mat[9];
  mju_quat2Mat(mat, bquat);
  for (int i = 0; i < n; i++) {
    int ix = i % nx, iy = (i / nx) % ny, iz = i / (nx * ny);
    double local[3] = {f[0] + (ix + 0.5) * pitch, f[1] + (iy + 0.5) * pitch, f[2] + (iz + 0.5) * pitch};
    double world[3];
    mju_mulMatVec3(world, mat, local);
    for (int a = 0; a < 3; a++) pos[3 * i + a] = world[a] + bpos[a];
    quat[4 * i] = 1.0;
    radius[i] = s->radius * (1 + s->spread * (2 * uniform(&rng) - 1));
    flag[i] = 1.0;
  }
  (void)k;
  s->have_list = 0;
  s->have_wall_mask = 0;
  s->computed = 0;
}

// ---------------------------------------------------------------------------------------------
// neighbour list: cells of side 2 rmax + skin, pairs j > i closer than ri + rj + skin

// the largest bounding radius (a particle's farthest member surface from its centre)
static double max_radius(const Dem* s, const double* radius, const double* flag) {
  double r = 0;
  for (int i = 0; i < s->n; i++) {
    if (flag[i] != 0 && radius[i] > r) r = radius[i];
  }
  return r * s->bound;
}

// a particle's weight in its thread's share, in twentieths of a contact (so that the sums are
// exact in any order): its contacts of the last step (its history count: the pairs it computes,
// j > i, and its walls) and half a contact more (its list and its integration; a parked one
// 0.05). With the walls shared in blocks (shared_walls), the two threads' pairs and walls of
// the hopping bed at N = 20 000 took 0.420 and 0.411 s over 1080 steps, and waited 2 ms.
static inline double share_weight(const double* flag, const double* count_old, int i) {
  return flag[i] == 0 ? 1 : 10 + 20 * count_old[i];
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
static double largest_displacement(Dem* s, const double* pos, const double* flag, const double* quat,
                                   const double* radius, const double* count_old) {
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

// how far the body's walls may have moved since their masks were built, near any particle
static double wall_displacement(const Dem* s, const mjData* d) {
  const double* x = d->xpos + 3 * s->body;
  const double* q = d->xquat + 4 * s->body;
  const double* q0 = s->wall_built_quat;
  double dx = x[0] - s->wall_built_pos[0], dy = x[1] - s->wall_built_pos[1], dz = x[2] - s->wall_built_pos[2];
  double c = fabs(q[0] * q0[0] + q[1] * q0[1] + q[2] * q0[2] + q[3] * q0[3]);
  double angle = c >= 1 ? 0 : 2 * acos(c);
  return sqrt(dx * dx + dy * dy + dz * dz) + angle * s->wall_extent;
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

static int build_list(Dem* s, const double* pos, const double* radius, const double* flag, const double* quat) {
  int n = s->n;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double mean[3] = {0, 0, 0}, square[3] = {0, 0, 0};
  int active = 0;
  double* u = s->coord;  // cell coordinates: the world's, or the period's frame (first one wrapped)
  for (int i = 0; i < n; i++) {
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
  // the grid spans the bulk (mean +- 4 standard deviations, within the extremes): particles
  // far outside it (falling away, flung off) share its edge cells, so that a few of them do
  // not blow up the grid or its cells
  for (int a = 0; a < 3 && active; a++) {
    double m = mean[a] / active, sd = sqrt(fmax(square[a] / active - m * m, 0));
    if (m - 4 * sd > lo[a]) lo[a] = m - 4 * sd;
    if (m + 4 * sd < hi[a]) hi[a] = m + 4 * sd;
  }
  if (s->periodic) {
    lo[0] = 0;
    hi[0] = s->plen;
  }
  memcpy(s->built_pos, pos, sizeof(double) * 3 * n);
  if (quat) memcpy(s->built_quat, quat, sizeof(double) * 4 * n);
  s->have_list = 1;
  if (!active) {
    memset(s->nbr_start, 0, sizeof(int) * (n + 1));
    return 0;
  }
  double cell = 2 * max_radius(s, radius, flag) + s->skin;
  long dims[3];
  double width[3];
  for (;;) {
    long total = 1;
    for (int a = 0; a < 3; a++) {
      dims[a] = hi[a] > lo[a] ? (long)floor((hi[a] - lo[a]) / cell) + 1 : 1;  // a flat layer: one cell thick
      width[a] = cell;
    }
    if (s->periodic) {  // whole cells over the period; under three, one column (no double images)
      dims[0] = (long)floor(s->plen / cell);
      if (dims[0] < 3) dims[0] = 1;
      width[0] = s->plen / dims[0];
    }
    for (int a = 0; a < 3; a++) total *= dims[a];
    if (total <= 4L * active + 64) break;
    cell *= 1.5;  // a sparse cloud: fewer, larger cells
  }
  long ncell = dims[0] * dims[1] * dims[2];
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
  // fill cells in id order (each cell's items ascending), with their centres and radii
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
  // the pairs, cell by cell (with threads, runs of cells to whichever thread is free: each
  // particle's partners are sorted below, so the lists do not depend on who found which pair)
  long off[14][3];
  int noff = forward_cells(dims, off), threads = s->threads, failed = 0;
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
  if (failed) return -2;
  // each particle's partners j > i, ascending in j (so that the force sums do not depend on
  // when the list was built)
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

// ---------------------------------------------------------------------------------------------
// contact force

typedef struct {
  double estar, gstar, friction, rolling;
  int cap_spring_only;  // LIGGGHTS: the Coulomb limit caps the spring, the dashpot comes on top
  int limit_force;      // a pulling normal force is set to 0 (LIGGGHTS's limitForce on)
  double damp_n, damp_t;  // -2 sqrt(5/6) beta sqrt(2 E*) and with sqrt(8 G*): the dashpots over sqrt(m sqrt(R dn))
} Law;

static Law make_law(double estar, double gstar, double beta, double friction, double rolling, int cap_spring_only,
                     int limit_force) {
  const double sqrt_five_sixths = 0.91287092917527685576;
  Law law = {estar, gstar, friction, rolling, cap_spring_only, limit_force,
             -2 * sqrt_five_sixths * beta * sqrt(2 * estar), -2 * sqrt_five_sixths * beta * sqrt(8 * gstar)};
  return law;
}

// Contacts found in a pass and waiting for the law, in the order they were found (structure of
// arrays, so that the law runs over BATCH of them in vector registers). Per contact: i, the
// partner (j >= 0 a particle, -1 - w wall w), the history key, overlap / radius; the law's
// inputs: normal n from the partner to i (unit), overlap dn > 0, relative velocity v of i's
// surface against the partner's at the contact, relative angular velocity w, effective radius
// and mass, the tangential spring (in and out), the lever arms of i and of the partner (a wall:
// from the body's origin); its outputs: the force on i, the torques on i and on the partner
// (rolling included; subtracted for the partner), the normal force (signed).
#define BATCH 128
struct Batch {
  _Alignas(64) int count;  // a batch in cache lines of its own (allocate_batches)
  const Law* law;
  int i[BATCH], partner[BATCH];
  double key[BATCH], rel[BATCH];
  double n[3][BATCH], dn[BATCH], v[3][BATCH], w[3][BATCH], reff[BATCH], meff[BATCH], shear[3][BATCH];
  double arm_i[3][BATCH], arm_j[3][BATCH];
  double f[3][BATCH], ti[3][BATCH], tj[3][BATCH], fn[BATCH];
};

static Batch* allocate_batches(int threads) {
  return aligned_alloc(64, sizeof(Batch) * threads);
}

// The contact law on a batch (the same arithmetic as one contact at a time, lane by lane; both
// branches computed, one kept). LIGGGHTS: Sn = 2 E* sqrt(R dn), St = 8 G* sqrt(R dn),
// kn = 4/3 E* sqrt(R dn), kt = St, gamma = -2 sqrt(5/6) beta sqrt(S m). The tangential spring
// grows by vt dt, loses what left the tangent plane, and is capped at the Coulomb limit
// (sliding: no damping); sticking: spring and dashpot, together within the Coulomb limit
// (LIGGGHTS: only the spring). Rolling resistance: a torque against the relative spin, less
// its part about the normal (no twisting torque).
static inline __attribute__((always_inline)) void contact_lanes(Batch* b, double dt, const int rolls) {
  const Law* law = b->law;
  const double estar = law->estar, gstar = law->gstar, friction = law->friction, rolling = law->rolling,
               damp_n = law->damp_n, damp_t = law->damp_t;
  const int cap_total = !law->cap_spring_only, limit_force = law->limit_force, count = b->count;
#pragma omp simd
  for (int k = 0; k < count; k++) {
    double n0 = b->n[0][k], n1 = b->n[1][k], n2 = b->n[2][k], dn = b->dn[k], reff = b->reff[k];
    double v0 = b->v[0][k], v1 = b->v[1][k], v2 = b->v[2][k];
    double sqrtval = sqrt(reff * dn);
    double kn = 4.0 / 3.0 * estar * sqrtval;
    double kt = 8 * gstar * sqrtval;
    double root = sqrt(sqrtval * b->meff[k]);
    double gn = damp_n * root;
    double gt = damp_t * root;
    double vn = v0 * n0 + v1 * n1 + v2 * n2;
    double fn = kn * dn - gn * vn;
    fn = (limit_force & (fn < 0)) ? 0.0 : fn;  // then its Coulomb limit is 0 too
    double vt0 = v0 - vn * n0, vt1 = v1 - vn * n1, vt2 = v2 - vn * n2;
    double s0 = b->shear[0][k] + vt0 * dt, s1 = b->shear[1][k] + vt1 * dt, s2 = b->shear[2][k] + vt2 * dt;
    double shrmag = sqrt(s0 * s0 + s1 * s1 + s2 * s2);
    double rsht = s0 * n0 + s1 * n1 + s2 * n2;
    s0 -= rsht * n0;
    s1 -= rsht * n1;
    s2 -= rsht * n2;
    double f0 = -kt * s0, f1 = -kt * s1, f2 = -kt * s2;
    double limit = friction * fabs(fn);
    double elastic = kt * shrmag;
    int slides = elastic > limit;  // then shrmag > 0
    double ratio = limit / elastic;
    double p0 = f0 * ratio, p1 = f1 * ratio, p2 = f2 * ratio;  // sliding: the spring at the limit
    double q0 = f0 - gt * vt0, q1 = f1 - gt * vt1, q2 = f2 - gt * vt2;  // sticking
    double total = sqrt(q0 * q0 + q1 * q1 + q2 * q2);
    double cut = limit / total;
    int capped = (total > limit) & cap_total;
    double c0 = q0 * cut, c1 = q1 * cut, c2 = q2 * cut;
    double back0 = -p0 / kt, back1 = -p1 / kt, back2 = -p2 / kt;  // sliding: the spring that gives it
    f0 = slides ? p0 : capped ? c0 : q0;
    f1 = slides ? p1 : capped ? c1 : q1;
    f2 = slides ? p2 : capped ? c2 : q2;
    b->shear[0][k] = slides ? back0 : s0;
    b->shear[1][k] = slides ? back1 : s1;
    b->shear[2][k] = slides ? back2 : s2;
    f0 = fn * n0 + f0;
    f1 = fn * n1 + f1;
    f2 = fn * n2 + f2;
    double r0 = 0, r1 = 0, r2 = 0;
    if (rolls) {
      double w0 = b->w[0][k], w1 = b->w[1][k], w2 = b->w[2][k];
      double wmag = sqrt(w0 * w0 + w1 * w1 + w2 * w2);
      double scale = -rolling * kn * dn * reff / wmag;
      double t0 = scale * w0, t1 = scale * w1, t2 = scale * w2;
      double twist = t0 * n0 + t1 * n1 + t2 * n2;
      double u0 = t0 - twist * n0, u1 = t1 - twist * n1, u2 = t2 - twist * n2;
      r0 = wmag > 0 ? u0 : 0;
      r1 = wmag > 0 ? u1 : 0;
      r2 = wmag > 0 ? u2 : 0;
    }
    b->f[0][k] = f0;
    b->f[1][k] = f1;
    b->f[2][k] = f2;
    b->fn[k] = fn;
    const double a0 = b->arm_i[0][k], a1 = b->arm_i[1][k], a2 = b->arm_i[2][k];
    const double e0 = b->arm_j[0][k], e1 = b->arm_j[1][k], e2 = b->arm_j[2][k];
    b->ti[0][k] = (a1 * f2 - a2 * f1) + r0;
    b->ti[1][k] = (a2 * f0 - a0 * f2) + r1;
    b->ti[2][k] = (a0 * f1 - a1 * f0) + r2;
    b->tj[0][k] = (e1 * f2 - e2 * f1) + r0;
    b->tj[1][k] = (e2 * f0 - e0 * f2) + r1;
    b->tj[2][k] = (e0 * f1 - e1 * f0) + r2;
  }
}

static void contact_law(Batch* b, double dt) {
  if (b->law->rolling > 0) {
    contact_lanes(b, dt, 1);
  } else {
    contact_lanes(b, dt, 0);
  }
}

// the history of a contact in the current bank: the tangential spring of partner p among
// particle i's slots, NULL for a new contact
static inline const double* find_slot(const double* count, const double* slots, int k, int i, double p) {
  const double* mine = slots + 4 * (size_t)k * i;
  int used = (int)count[i];
  for (int q = 0; q < used; q++) {
    if (mine[4 * q] == p) return mine + 4 * q + 1;
  }
  return NULL;
}

// store a contact's new history in the next bank; 0: stored, 1: no free slot
static inline int keep_history(int k, double* count, double* slots, int i, double p, const double* shear) {
  int used = (int)count[i];
  if (used >= k) return 1;
  double* slot = slots + 4 * ((size_t)k * i + used);
  count[i] = used + 1;
  slot[0] = p;
  slot[1] = shear[0];
  slot[2] = shear[1];
  slot[3] = shear[2];
  return 0;
}

// the point c (world) in the frame of geom g
static inline void to_geom_frame(const mjData* d, int g, const double* c, double* local) {
  const double* gp = d->geom_xpos + 3 * g;
  const double* R = d->geom_xmat + 9 * g;  // columns: the geom's axes in the world
  double r[3] = {c[0] - gp[0], c[1] - gp[1], c[2] - gp[2]};
  for (int e = 0; e < 3; e++) local[e] = R[e] * r[0] + R[3 + e] * r[1] + R[6 + e] * r[2];
}

// closest point of a wall geom to centre c: normal (from the wall to c, unit) and signed
// distance; returns 0 when c is farther than `reach` from the wall (tested axis by axis)
static inline int wall_distance(const mjModel* m, const mjData* d, int g, const double* c, double reach,
                                double* normal, double* distance) {
  const double* gp = d->geom_xpos + 3 * g;
  const double* R = d->geom_xmat + 9 * g;  // columns: the geom's axes in the world
  double r[3] = {c[0] - gp[0], c[1] - gp[1], c[2] - gp[2]};
  double nl[3] = {0, 0, 0};
  if (m->geom_type[g] == mjGEOM_PLANE) {
    double z = R[2] * r[0] + R[5] * r[1] + R[8] * r[2];
    if (z >= reach) return 0;
    nl[2] = 1;
    *distance = z;
  } else {  // a box, or a mesh's bounding box in its frame (centre, half sizes: geom_aabb)
    int box = m->geom_type[g] == mjGEOM_BOX;
    const double* h = box ? m->geom_size + 3 * g : m->geom_aabb + 6 * g + 3;
    const double* centre = m->geom_aabb + 6 * g;
    double local[3], diff[3], dist2 = 0;
    for (int a = 0; a < 3; a++) {
      local[a] = R[a] * r[0] + R[3 + a] * r[1] + R[6 + a] * r[2] - (box ? 0 : centre[a]);
      double out = fabs(local[a]) - h[a];
      if (out >= reach) return 0;
      diff[a] = out > 0 ? (local[a] > 0 ? out : -out) : 0;
      dist2 += diff[a] * diff[a];
    }
    if (dist2 == 0) {  // centre inside the box: out through the nearest face
      int axis = 0;
      double best = h[0] - fabs(local[0]);
      for (int a = 1; a < 3; a++) {
        double depth = h[a] - fabs(local[a]);
        if (depth < best) {
          best = depth;
          axis = a;
        }
      }
      nl[axis] = local[axis] >= 0 ? 1 : -1;
      *distance = -best;
    } else {
      if (dist2 >= reach * reach) return 0;
      double dist = sqrt(dist2);
      for (int a = 0; a < 3; a++) nl[a] = diff[a] / dist;
      *distance = dist;
    }
  }
  for (int a = 0; a < 3; a++) normal[a] = R[3 * a] * nl[0] + R[3 * a + 1] * nl[1] + R[3 * a + 2] * nl[2];
  return 1;
}

// the triangles of mesh geom g in its frame, binned on a grid of cells of side about `cell`
static Mesh* build_mesh(const mjModel* m, int g, double cell) {
  int id = m->geom_dataid[g];
  if (id < 0) return NULL;
  Mesh* me = calloc(1, sizeof(Mesh));
  if (!me) return NULL;
  int nface = m->mesh_facenum[id], fadr = m->mesh_faceadr[id], vadr = m->mesh_vertadr[id];
  me->tri = malloc(sizeof(double) * 9 * (nface ? nface : 1));
  me->box = malloc(sizeof(double) * 6 * (nface ? nface : 1));
  me->normal = malloc(sizeof(double) * 3 * (nface ? nface : 1));
  if (!me->tri || !me->box || !me->normal) goto fail;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int f = 0; f < nface; f++) {
    double* v = me->tri + 9 * me->nface;
    for (int k = 0; k < 3; k++) {
      int vert = m->mesh_face[3 * (fadr + f) + k];
      for (int a = 0; a < 3; a++) v[3 * k + a] = m->mesh_vert[3 * (vadr + vert) + a];
    }
    double ab[3] = {v[3] - v[0], v[4] - v[1], v[5] - v[2]}, ac[3] = {v[6] - v[0], v[7] - v[1], v[8] - v[2]}, n[3];
    cross3(n, ab, ac);
    double area = sqrt(dot3(n, n));
    if (!(area > 0)) continue;  // no area: no contact
    for (int a = 0; a < 3; a++) me->normal[3 * me->nface + a] = n[a] / area;
    double* b = me->box + 6 * me->nface;
    for (int a = 0; a < 3; a++) {
      b[a] = fmin(v[a], fmin(v[3 + a], v[6 + a]));
      b[3 + a] = fmax(v[a], fmax(v[3 + a], v[6 + a]));
      lo[a] = fmin(lo[a], b[a]);
      hi[a] = fmax(hi[a], b[3 + a]);
    }
    me->nface++;
  }
  if (!me->nface) return me;
  long total;
  for (;;) {
    total = 1;
    for (int a = 0; a < 3; a++) {
      me->dims[a] = (long)floor((hi[a] - lo[a]) / cell) + 1;
      total *= me->dims[a];
    }
    if (total <= 4L * me->nface + 64) break;
    cell *= 1.5;
  }
  memcpy(me->lo, lo, sizeof(lo));
  me->cell = cell;
  me->start = calloc(total + 1, sizeof(int));
  if (!me->start) goto fail;
  for (int pass = 0; pass < 2; pass++) {  // count the faces of each cell, then list them
    int* cursor = pass ? malloc(sizeof(int) * total) : NULL;
    if (pass && !cursor) goto fail;
    if (pass) memcpy(cursor, me->start, sizeof(int) * total);
    for (int f = 0; f < me->nface; f++) {
      const double* b = me->box + 6 * f;
      long c0[3], c1[3];
      for (int a = 0; a < 3; a++) {
        c0[a] = (long)((b[a] - lo[a]) / cell);
        c1[a] = (long)((b[3 + a] - lo[a]) / cell);
        if (c1[a] >= me->dims[a]) c1[a] = me->dims[a] - 1;
      }
      for (long z = c0[2]; z <= c1[2]; z++)
        for (long y = c0[1]; y <= c1[1]; y++)
          for (long x = c0[0]; x <= c1[0]; x++) {
            long id = (z * me->dims[1] + y) * me->dims[0] + x;
            if (pass) me->items[cursor[id]++] = f;
            else me->start[id + 1]++;
          }
    }
    if (!pass) {
      for (long id = 0; id < total; id++) me->start[id + 1] += me->start[id];
      me->items = malloc(sizeof(int) * (me->start[total] ? me->start[total] : 1));
      if (!me->items) goto fail;
    }
    free(cursor);
  }
  return me;
fail:
  free(me->tri);
  free(me->box);
  free(me->normal);
  free(me->start);
  free(me->items);
  free(me);
  return NULL;
}

// the faces of mesh `me` within `reach` of the point x (the geom's frame), ascending, written to
// out (at most `room`); returns how many there are (past `room`, repeats may count twice: ask
// again with room for that many)
static int mesh_near(const Mesh* me, const double* x, double reach, int* out, int room) {
  if (!me->nface) return 0;
  long c0[3], c1[3];
  for (int a = 0; a < 3; a++) {
    double lo = (x[a] - reach - me->lo[a]) / me->cell, hi = (x[a] + reach - me->lo[a]) / me->cell;
    if (hi < 0 || lo >= me->dims[a]) return 0;
    c0[a] = lo < 0 ? 0 : (long)lo;
    c1[a] = hi >= me->dims[a] ? me->dims[a] - 1 : (long)hi;
  }
  int count = 0;
  for (long z = c0[2]; z <= c1[2]; z++)
    for (long y = c0[1]; y <= c1[1]; y++)
      for (long xc = c0[0]; xc <= c1[0]; xc++) {
        long id = (z * me->dims[1] + y) * me->dims[0] + xc;
        for (int q = me->start[id]; q < me->start[id + 1]; q++) {
          int f = me->items[q];
          const double* b = me->box + 6 * f;
          if (x[0] < b[0] - reach || x[0] > b[3] + reach || x[1] < b[1] - reach || x[1] > b[4] + reach ||
              x[2] < b[2] - reach || x[2] > b[5] + reach) {
            continue;
          }
          const double* v = me->tri + 9 * (size_t)f;
          double near[3];
          closest_on_triangle(x, v, v + 3, v + 6, near);
          double d[3] = {x[0] - near[0], x[1] - near[1], x[2] - near[2]};
          if (dot3(d, d) >= reach * reach) continue;
          int at = count < room ? count : room, dup = 0;
          while (at > 0 && out[at - 1] >= f) {  // insert in order, once
            if (out[at - 1] == f) {
              dup = 1;
              break;
            }
            at--;
          }
          if (dup) continue;
          if (count < room) {
            memmove(out + at + 1, out + at, sizeof(int) * (count - at));
            out[at] = f;
          }
          count++;
        }
      }
  return count;
}

// per particle, the faces of its mesh walls within radius + skin, ascending (global numbers)
static int build_face_lists(Dem* s, const mjModel* m, const mjData* d, const double* pos, const double* radius,
                            const double* flag) {
  s->face_start[0] = 0;
  for (int i = 0; i < s->n; i++) {
    int at = s->face_start[i];
    if (flag[i] != 0) {
      for (uint32_t bits = s->wall_mask[i]; bits; bits &= bits - 1) {
        int w = __builtin_ctz(bits);
        if (!s->mesh[w]) continue;
        double local[3], reach = radius[i] * s->bound + s->skin;
        to_geom_frame(d, s->wall[w], pos + 3 * i, local);
        int found = mesh_near(s->mesh[w], local, reach, s->face_items + at, s->face_cap - at);
        if (at + found > s->face_cap) {  // grown, and asked again
          int cap = 2 * (at + found) + 64;
          int* grown = realloc(s->face_items, sizeof(int) * cap);
          if (!grown) return -1;
          s->face_items = grown;
          s->face_cap = cap;
          found = mesh_near(s->mesh[w], local, reach, s->face_items + at, s->face_cap - at);
        }
        for (int q = 0; q < found; q++) s->face_items[at++] += s->face_base[w];
      }
    }
    s->face_start[i + 1] = at;
  }
  return 0;
}

// walls within radius + skin of each particle (only with at most 32 walls: else all are tested)
static void build_wall_masks(Dem* s, const mjModel* m, const mjData* d, const double* pos, const double* radius,
                             const double* flag) {
  const double* x = d->xpos + 3 * s->body;
  double extent = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) reduction(max : extent) num_threads(s->threads) if (s->threads > 1)
#endif
  for (int i = 0; i < s->n; i++) {
    if (flag[i] == 0) continue;
    uint32_t mask = 0;
    for (int w = 0; w < s->nwall && w < 32; w++) {
      double nrm[3], distance;
      if (wall_distance(m, d, s->wall[w], pos + 3 * i, radius[i] * s->bound + s->skin, nrm, &distance)) {
        mask |= 1u << w;
      }
    }
    s->wall_mask[i] = mask;
    double ex = pos[3 * i] - x[0], ey = pos[3 * i + 1] - x[1], ez = pos[3 * i + 2] - x[2];
    double e2 = ex * ex + ey * ey + ez * ez;
    if (e2 > extent) extent = e2;
  }
  memcpy(s->wall_built_pos, x, sizeof(double) * 3);
  memcpy(s->wall_built_quat, d->xquat + 4 * s->body, sizeof(double) * 4);
  s->wall_extent = sqrt(extent) + s->skin;
  s->have_wall_mask = 1;
  if (s->have_mesh && build_face_lists(s, m, d, pos, radius, flag)) s->have_wall_mask = 0;
}

typedef struct {
  const Dem* s;
  const mjModel* m;
  const mjData* d;
  double dt;
  const double *pos, *vel, *omega, *radius, *flag, *count_old, *slots_old;
  double *count_new, *slots_new;
  int use_masks;
  Law pp, pw;
  double body_vel[6], body_pos[3];
} Pass;


// The batch through the law, then each contact's history kept and its force and torques
// summed, in the order the contacts were found (so the sums are the same whatever BATCH is).
static void flush(const Pass* c, double* restrict force, double* restrict torque, double* restrict touching,
                  Tally* tally) {
  const Dem* s = c->s;
  Batch* b = tally->batch;
  contact_law(b, c->dt);
  for (int k = 0; k < b->count; k++) {
    int i = b->i[k], j = b->partner[k];
    double shear[3] = {b->shear[0][k], b->shear[1][k], b->shear[2][k]};
    tally->overflow += keep_history(s->k, c->count_new, c->slots_new, i, b->key[k], shear);
    for (int e = 0; e < 3; e++) {
      force[3 * i + e] += b->f[e][k];
      torque[3 * i + e] += b->ti[e][k];
    }
    touching[i] += 1;
    if (j < 0) {  // a wall: the reaction on it, -f at the contact point, and -tr
      for (int e = 0; e < 3; e++) {
        tally->reaction[e] -= b->f[e][k];
        tally->reaction[3 + e] -= b->tj[e][k];
      }
      tally->wall_normal[-1 - j] += b->fn[k];
    } else if (__builtin_expect(j < tally->own_end, 1)) {
      for (int e = 0; e < 3; e++) {
        force[3 * j + e] -= b->f[e][k];
        torque[3 * j + e] -= b->tj[e][k];
      }
      touching[j] += 1;
    } else {  // a later thread's particle: into this thread's sums for it
      double *far = tally->far, *far_torque = far + 3 * (size_t)s->n, *far_touching = far + 6 * (size_t)s->n;
      if (far_touching[j] == 0) tally->touched[tally->ntouched++] = j;
      for (int e = 0; e < 3; e++) {
        far[3 * j + e] -= b->f[e][k];
        far_torque[3 * j + e] -= b->tj[e][k];
      }
      far_touching[j] += 1;
    }
    tally->contacts += 1;
    if (b->rel[k] > tally->max_overlap) tally->max_overlap = b->rel[k];
  }
  b->count = 0;
}

// a contact into the batch (through the law when it is full): the law's inputs (Batch), the
// tangential spring of the last step (`old`, NULL for a new contact) and the lever arms
static inline void enqueue(const Pass* c, int i, int partner, double key, double rel, const double* nrm, double dn,
                           const double* vrel, const double* wrel, double reff, double meff, const double* old,
                           const double* arm_i, const double* arm_j, double* restrict force, double* restrict torque,
                           double* restrict touching, Tally* tally) {
  Batch* b = tally->batch;
  if (b->count == BATCH) flush(c, force, torque, touching, tally);
  int k = b->count++;
  b->i[k] = i;
  b->partner[k] = partner;
  b->key[k] = key;
  b->rel[k] = rel;
  for (int e = 0; e < 3; e++) {
    b->n[e][k] = nrm[e];
    b->v[e][k] = vrel[e];
    b->w[e][k] = wrel[e];
    b->shear[e][k] = old ? old[e] : 0;
    b->arm_i[e][k] = arm_i[e];
    b->arm_j[e][k] = arm_j[e];
  }
  b->dn[k] = dn;
  b->reff[k] = reff;
  b->meff[k] = meff;
}

// the contact of sphere a of particle i (centre ca, radius ra) with sphere b of particle j
// (cb, rb) that overlap: dx = ca - cb (nearest image), dist2 = |dx|^2; the history of a contact
// is keyed by (j, member of i, member of j). Out of the list's loop, so that the loop over
// the partners that do not touch stays in registers.
static inline __attribute__((always_inline)) void pair_touch_body(
    const Pass* c, int i, int j, int a, int b, const double* ca, const double* cb, double ra, double rb,
    const double* dx, double dist2, double* restrict force, double* restrict torque, double* restrict touching,
    Tally* tally, const int nm, const int spheres) {
  const Dem* s = c->s;
  const double *restrict pos = c->pos, *restrict vel = c->vel, *restrict omega = c->omega,
               *restrict radius = c->radius, *restrict flag = c->flag;
  const double *xi = pos + 3 * i, *xj = pos + 3 * j;
  double dist = sqrt(dist2), reach = ra + rb, dn = reach - dist;
  double nrm[3] = {dx[0] / dist, dx[1] / dist, dx[2] / dist};
  // lever arms from each particle's centre to its surface point of the contact, and the
  // surface velocities there: v + w x arm
  double arm_i[3], arm_j[3], wi[3], wj[3];
  for (int e = 0; e < 3; e++) {
    arm_i[e] = spheres ? -ra * nrm[e] : ca[e] - ra * nrm[e] - xi[e];
    arm_j[e] = spheres ? rb * nrm[e] : cb[e] + rb * nrm[e] - xj[e];
  }
  if (!spheres && s->periodic) {  // the partner's arm from its own image
    min_image(s, arm_i);
    min_image(s, arm_j);
  }
  cross3(wi, omega + 3 * i, arm_i);
  cross3(wj, omega + 3 * j, arm_j);
  double vrel[3], wrel[3];
  for (int e = 0; e < 3; e++) {
    vrel[e] = vel[3 * i + e] + wi[e] - vel[3 * j + e] - wj[e];
    wrel[e] = omega[3 * i + e] - omega[3 * j + e];
  }
  double reff = ra * rb / reach;
  double mi = mass_of(s, radius[i]), mj = mass_of(s, radius[j]), meff = mi * mj / (mi + mj);
  double key = ((double)j * nm + a) * nm + b;
  const double* old = (flag[i] == 3 || flag[j] == 3) ? NULL : find_slot(c->count_old, c->slots_old, s->k, i, key);
  enqueue(c, i, j, key, dn / (ra < rb ? ra : rb), nrm, dn, vrel, wrel, reff, meff, old, arm_i, arm_j, force, torque,
          touching, tally);
}

static __attribute__((noinline)) void pair_touch_sphere(const Pass* c, int i, int j, const double* dx, double dist2,
                                                        double* restrict force, double* restrict torque,
                                                        double* restrict touching, Tally* tally) {
  const double *xi = c->pos + 3 * i, *xj = c->pos + 3 * j;
  pair_touch_body(c, i, j, 0, 0, xi, xj, c->radius[i], c->radius[j], dx, dist2, force, torque, touching, tally, 1,
                  1);
}

static __attribute__((noinline)) void pair_touch_member(const Pass* c, int i, int j, int a, int b, const double* ca,
                                                        const double* cb, double ra, double rb, const double* dx,
                                                        double dist2, double* restrict force, double* restrict torque,
                                                        double* restrict touching, Tally* tally) {
  pair_touch_body(c, i, j, a, b, ca, cb, ra, rb, dx, dist2, force, torque, touching, tally, c->s->nmem, 0);
}

// sphere-sphere contacts of the particles i0..i1 with their listed partners j > i (a parked
// partner's NaN fails the test); a function of its own, once with the period's seam and once
// without, so that the loop over the partners keeps its values in registers
static inline __attribute__((always_inline)) void sphere_pairs(const Pass* c, int i0, int i1, double* restrict force,
                                                               double* restrict torque, double* restrict touching,
                                                               Tally* tally, const int periodic) {
  const Dem* s = c->s;
  const double *restrict packed = s->packed, *restrict flag = c->flag;
  const int *restrict start = s->nbr_start, *restrict nbr = s->nbr;
  for (int i = i0; i < i1; i++) {
    if (flag[i] == 0) continue;
    const double* xi = packed + 4 * (size_t)i;
    const double xi0 = xi[0], xi1 = xi[1], xi2 = xi[2], si = xi[3];
    for (int q = start[i], end = start[i + 1]; q < end; q++) {
      int j = nbr[q];
      const double* xj = packed + 4 * (size_t)j;
      double dx[3] = {xi0 - xj[0], xi1 - xj[1], xi2 - xj[2]};
      if (periodic) min_image(s, dx);
      double dist2 = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2], reach = si + xj[3];
      if (dist2 < reach * reach && dist2 > 0) pair_touch_sphere(c, i, j, dx, dist2, force, torque, touching, tally);
    }
  }
}

static __attribute__((noinline)) void sphere_pass(const Pass* c, int i0, int i1, double* restrict force,
                                                  double* restrict torque, double* restrict touching, Tally* tally) {
  if (c->s->periodic) {
    sphere_pairs(c, i0, i1, force, torque, touching, tally, 1);
  } else {
    sphere_pairs(c, i0, i1, force, torque, touching, tally, 0);
  }
}

// particle-particle contacts of the particles i0..i1 with their partners j > i (sphere by
// sphere for clumps)
static void pair_pass(const Pass* c, int i0, int i1, double* restrict force, double* restrict torque,
                      double* restrict touching, Tally* tally) {
  const Dem* s = c->s;
  const double *restrict radius = c->radius, *restrict flag = c->flag;
  const int *restrict start = s->nbr_start, *restrict nbr = s->nbr;
  const int nm = s->nmem;
  if (s->nmem == 1 && s->offset_max == 0) {
    sphere_pass(c, i0, i1, force, torque, touching, tally);
    return;
  }
  for (int i = i0; i < i1; i++) {
    if (flag[i] == 0) continue;
    const double si = radius[i];
    for (int q = start[i], end = start[i + 1]; q < end; q++) {
      int j = nbr[q];
      if (flag[j] == 0) continue;
      double sj = radius[j];
      for (int a = 0; a < nm; a++) {
        const double* ca = s->mpos + 3 * ((size_t)nm * i + a);
        double ra = si * s->mem[a][3];
        for (int b = 0; b < nm; b++) {
          const double* cb = s->mpos + 3 * ((size_t)nm * j + b);
          double rb = sj * s->mem[b][3];
          double dx[3] = {ca[0] - cb[0], ca[1] - cb[1], ca[2] - cb[2]};
          min_image(s, dx);
          double dist2 = dot3(dx, dx), reach = ra + rb;
          if (dist2 >= reach * reach || dist2 == 0) continue;
          pair_touch_member(c, i, j, a, b, ca, cb, ra, rb, dx, dist2, force, torque, touching, tally);
        }
      }
    }
  }
}

// the history key of sphere a's contact with face `face` of wall w (0 for a box or plane)
static inline double wall_key(const Dem* s, int w, int face, int a, int nm) {
  return -2.0 - ((double)(s->face_base[w] + face) * nm + a);
}

// a contact of sphere a of particle i (centre ca, radius ra) with wall w at `distance` along the
// normal `nrm` (from the wall to ca, unit); `face`: which of the wall's faces (0 for a box or
// plane); `old`: the contact's tangential spring of the last step, NULL for a new contact
static inline __attribute__((always_inline)) void wall_contact(
    const Pass* c, int i, int w, int face, int a, const double* ca, double ra, const double* nrm, double distance,
    const double* old, double* restrict force, double* restrict torque, double* restrict touching, Tally* tally,
    const int nm, const int spheres) {
  const Dem* s = c->s;
  const double *restrict pos = c->pos, *restrict vel = c->vel, *restrict omega = c->omega,
               *restrict radius = c->radius;
  const double *bvel = c->body_vel, *bx = c->body_pos;
  const double* xi = pos + 3 * i;
  double si = radius[i];
  double dn = ra - distance;
  if (dn <= 0) return;
  double point[3] = {ca[0] - distance * nrm[0], ca[1] - distance * nrm[1], ca[2] - distance * nrm[2]};
  double arm[3] = {point[0] - bx[0], point[1] - bx[1], point[2] - bx[2]};
  double arm_i[3], wall_v[3], wi[3];
  for (int e = 0; e < 3; e++) arm_i[e] = spheres ? -ra * nrm[e] : ca[e] - ra * nrm[e] - xi[e];
  cross3(wall_v, bvel, arm);
  cross3(wi, omega + 3 * i, arm_i);
  double vrel[3], wrel[3];
  for (int e = 0; e < 3; e++) {
    vrel[e] = vel[3 * i + e] + wi[e] - (bvel[3 + e] + wall_v[e]);
    wrel[e] = omega[3 * i + e] - bvel[e];
  }
  enqueue(c, i, -1 - w, wall_key(s, w, face, a, nm), dn / ra, nrm, dn, vrel, wrel, ra, mass_of(s, si), old, arm_i,
          arm, force, torque, touching, tally);
}

// the contacts of particle i's spheres with box or plane wall w (the walls move with the body)
static inline __attribute__((always_inline)) void wall_touch(
    const Pass* c, int i, int w, double* restrict force, double* restrict torque, double* restrict touching,
    Tally* tally, const int nm, const int spheres) {
  const Dem* s = c->s;
  const double* xi = c->pos + 3 * i;
  double si = c->radius[i];
  for (int a = 0; a < nm; a++) {
    const double* ca = spheres ? xi : s->mpos + 3 * ((size_t)nm * i + a);
    double ra = spheres ? si : si * s->mem[a][3];
    double nrm[3], distance;
    if (!wall_distance(c->m, c->d, s->wall[w], ca, ra, nrm, &distance)) continue;
    const double* old = c->flag[i] == 3 ? NULL : find_slot(c->count_old, c->slots_old, s->k, i, wall_key(s, w, 0, a, nm));
    wall_contact(c, i, w, 0, a, ca, ra, nrm, distance, old, force, torque, touching, tally, nm, spheres);
  }
}

// the closest point `out` of triangle (a, b, c) to p; returns where it lies: 0 inside the face,
// 1 on an edge, 2 at a corner (Ericson, Real-Time Collision Detection, section 5.1.5)
static int closest_on_triangle(const double* p, const double* a, const double* b, const double* c, double* out) {
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  for (int e = 0; e < 3; e++) {
    ab[e] = b[e] - a[e];
    ac[e] = c[e] - a[e];
    ap[e] = p[e] - a[e];
    bp[e] = p[e] - b[e];
    cp[e] = p[e] - c[e];
  }
  double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    memcpy(out, a, sizeof(double) * 3);
    return 2;
  }
  double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    memcpy(out, b, sizeof(double) * 3);
    return 2;
  }
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    for (int e = 0; e < 3; e++) out[e] = a[e] + v * ab[e];
    return 1;
  }
  double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    memcpy(out, c, sizeof(double) * 3);
    return 2;
  }
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double v = d2 / (d2 - d6);
    for (int e = 0; e < 3; e++) out[e] = a[e] + v * ac[e];
    return 1;
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    double v = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    for (int e = 0; e < 3; e++) out[e] = b[e] + v * (c[e] - b[e]);
    return 1;
  }
  double scale = 1 / (va + vb + vc), v = vb * scale, u = vc * scale;
  for (int e = 0; e < 3; e++) out[e] = a[e] + ab[e] * v + ac[e] * u;
  return 0;
}

#define MESH_TOUCHES 16  // contacts of one sphere with one mesh, at most

// The tangential spring of sphere a's contact with face `now` of mesh wall w: its own of the
// last step, or, for a new contact, the one of a face of the same mesh it touched last step and
// has no contact with now (`touched`), within 30 deg of parallel to `now`, the most nearly
// parallel: a sphere that slides from one face onto the next keeps its spring, as a contact on
// one plane does. NULL if none.
static const double* mesh_history(const Pass* c, int i, int a, int w, const int* touched, int ntouched, int now,
                                  int nm) {
  const Dem* s = c->s;
  const Mesh* me = s->mesh[w];
  int base = s->face_base[w];
  double own = wall_key(s, w, now, a, nm);
  const double* mine = c->slots_old + 4 * (size_t)s->k * i;
  int used = (int)c->count_old[i];
  const double* best = NULL;
  double closest = 0.8660254037844386;  // cos 30 deg
  for (int q = 0; q < used; q++) {
    double key = mine[4 * q];
    if (key == own) return mine + 4 * q + 1;
    if (key > -2.0) continue;     // a particle partner
    double index = -2.0 - key;
    int member = (int)fmod(index, nm), global = (int)((index - member) / nm), f = global - base;
    if (member != a || f < 0 || f >= me->nface) continue;
    int still = 0;
    for (int u = 0; u < ntouched && !still; u++) still = touched[u] == f;
    if (still) continue;
    double along = dot3(me->normal + 3 * (size_t)f, me->normal + 3 * (size_t)now);
    if (fabs(along) > closest) {
      closest = fabs(along);
      best = mine + 4 * q + 1;
    }
  }
  return best;
}

// the contacts of particle i's spheres with mesh wall w: its triangles near the particle at the
// last mask build, two-sided. A sphere touching a face's inside takes no edge or corner
// contacts of that mesh (on a flat or concave part they are the neighbours' of that face), and
// touches a shared edge or corner once.
static inline __attribute__((always_inline)) void mesh_touch(
    const Pass* c, int i, int w, double* restrict force, double* restrict torque, double* restrict touching,
    Tally* tally, const int nm, const int spheres) {
  const Dem* s = c->s;
  const Mesh* me = s->mesh[w];
  int g = s->wall[w], base = s->face_base[w];
  const double* R = c->d->geom_xmat + 9 * g;  // columns: the geom's axes in the world
  const int *first = s->face_items + s->face_start[i], *last = s->face_items + s->face_start[i + 1];
  while (first < last && *first < base) first++;
  const double* xi = c->pos + 3 * i;
  double si = c->radius[i];
  for (int a = 0; a < nm; a++) {
    const double* ca = spheres ? xi : s->mpos + 3 * ((size_t)nm * i + a);
    double ra = spheres ? si : si * s->mem[a][3];
    double local[3];
    to_geom_frame(c->d, g, ca, local);
    int found = 0, on_face = 0, face[MESH_TOUCHES], where[MESH_TOUCHES];
    double point[MESH_TOUCHES][3], dist2[MESH_TOUCHES];
    for (const int* q = first; q < last && *q < base + me->nface; q++) {
      int t = *q - base;
      const double* v = me->tri + 9 * (size_t)t;
      double near[3];
      int kind = closest_on_triangle(local, v, v + 3, v + 6, near);
      double d[3] = {local[0] - near[0], local[1] - near[1], local[2] - near[2]}, d2 = dot3(d, d);
      if (d2 >= ra * ra) continue;
      if (found == MESH_TOUCHES) {
        tally->overflow += 1;
        break;
      }
      face[found] = t;
      where[found] = kind;
      dist2[found] = d2;
      memcpy(point[found], near, sizeof(near));
      on_face |= kind == 0;
      found++;
    }
    int kept[MESH_TOUCHES], nkept = 0;
    for (int k = 0; k < found; k++) {
      if (on_face && where[k] != 0) continue;
      int seen = 0;
      for (int u = 0; u < nkept && !seen; u++) {
        const double* other = point[kept[u]];
        double e0 = other[0] - point[k][0], e1 = other[1] - point[k][1], e2 = other[2] - point[k][2];
        seen = e0 * e0 + e1 * e1 + e2 * e2 <= 1e-24 * ra * ra;
      }
      if (!seen) kept[nkept++] = k;  // an edge or corner of two faces: one contact
    }
    int kept_face[MESH_TOUCHES];
    for (int u = 0; u < nkept; u++) kept_face[u] = face[kept[u]];
    for (int u = 0; u < nkept; u++) {
      int k = kept[u];
      double dist = sqrt(dist2[k]), nl[3];
      if (dist > 0) {
        for (int e = 0; e < 3; e++) nl[e] = (local[e] - point[k][e]) / dist;
      } else {  // the centre on the surface: the face's normal
        const double* v = me->tri + 9 * (size_t)face[k];
        double ab[3] = {v[3] - v[0], v[4] - v[1], v[5] - v[2]}, ac[3] = {v[6] - v[0], v[7] - v[1], v[8] - v[2]};
        cross3(nl, ab, ac);
        double len = sqrt(dot3(nl, nl));
        for (int e = 0; e < 3; e++) nl[e] /= len;
      }
      double nrm[3];
      for (int e = 0; e < 3; e++) nrm[e] = R[3 * e] * nl[0] + R[3 * e + 1] * nl[1] + R[3 * e + 2] * nl[2];
      const double* old = c->flag[i] == 3 ? NULL : mesh_history(c, i, a, w, kept_face, nkept, face[k], nm);
      wall_contact(c, i, w, face[k], a, ca, ra, nrm, dist, old, force, torque, touching, tally, nm, spheres);
    }
  }
}

// particle-wall contacts of the particles i0..i1: the walls of each one's mask (all walls
// past 32), in ascending order
static inline __attribute__((always_inline)) void wall_members(
    const Pass* c, int i0, int i1, double* restrict force, double* restrict torque, double* restrict touching,
    Tally* tally, const int nm, const int spheres) {
  const Dem* s = c->s;
  const double* flag = c->flag;
  for (int i = i0; i < i1; i++) {
    if (flag[i] == 0) continue;
    if (c->use_masks) {
      for (uint32_t bits = s->wall_mask[i]; bits; bits &= bits - 1) {
        int w = __builtin_ctz(bits);
        if (s->have_mesh && s->mesh[w]) {
          mesh_touch(c, i, w, force, torque, touching, tally, nm, spheres);
        } else {
          wall_touch(c, i, w, force, torque, touching, tally, nm, spheres);
        }
      }
    } else {
      for (int w = 0; w < s->nwall; w++) wall_touch(c, i, w, force, torque, touching, tally, nm, spheres);
    }
  }
}

static void wall_pass(const Pass* c, int i0, int i1, double* restrict force, double* restrict torque,
                      double* restrict touching, Tally* tally) {
  if (c->s->nmem == 1 && c->s->offset_max == 0) {
    wall_members(c, i0, i1, force, torque, touching, tally, 1, 1);
  } else {
    wall_members(c, i0, i1, force, torque, touching, tally, c->s->nmem, 0);
  }
}

// The probes' figures of this step in the trough frame (the probe box's top face, x from its
// inlet end): the mean velocity along the trough relative to it and the particles outside it go
// to the header; each particle's position along it and height wait in scratch for `advance`.
static void measure(Dem* s, const mjModel* m, const mjData* d, mjtNum* state) {
  int n = s->n, g = s->probe;
  const double *pos = state + s->off_pos, *vel = state + s->off_vel, *flag = state + s->off_flag,
               *radius = state + s->off_radius;
  const double* R = d->geom_xmat + 9 * g;
  const double* h = m->geom_size + 3 * g;
  const double* c = d->geom_xpos + 3 * g;
  double origin[3], gvel[6];
  for (int a = 0; a < 3; a++) origin[a] = c[a] - R[3 * a] * h[0] + R[3 * a + 2] * h[2];
  mj_objectVelocity(m, d, mjOBJ_GEOM, g, gvel, 0);  // (angular, linear) at the box's centre
  double length = 2 * h[0], width = 2 * h[1];
  double sum = 0, outside = 0;
  int live = 0;
  for (int i = 0; i < n; i++) {
    if (flag[i] == 0) continue;
    const double* p = pos + 3 * i;
    double r[3] = {p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]};
    double x = R[0] * r[0] + R[3] * r[1] + R[6] * r[2];
    double y = R[1] * r[0] + R[4] * r[1] + R[7] * r[2];
    double z = R[2] * r[0] + R[5] * r[1] + R[8] * r[2];
    double arm[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]}, spin[3];
    cross3(spin, gvel, arm);
    double v[3] = {vel[3 * i] - gvel[3] - spin[0], vel[3 * i + 1] - gvel[4] - spin[1],
                   vel[3 * i + 2] - gvel[5] - spin[2]};
    sum += R[0] * v[0] + R[3] * v[1] + R[6] * v[2];
    live++;
    s->p_along[i] = x;
    s->p_height[i] = z;
    double top = radius[i];
    if (x > length + top || (s->behind && x < -top) || z < -s->fell_off || fabs(y) > width / 2 + s->fell_off) {
      outside += 1;
    }
  }
  state[H_P_VELOCITY] = live ? sum / live : 0.0;
  state[H_P_OUTSIDE] = outside;
}

// The probes' bookkeeping, once a step (in `advance`, before the particles move): mass through
// the section, flights ended by a contact of this step, each particle's last position.
static void count(Dem* s, mjtNum* state) {
  int n = s->n;
  const double *flag = state + s->off_flag, *radius = state + s->off_radius, *contacts = state + s->off_contacts;
  double *along = state + s->off_along, *last = state + s->off_last, *rise = state + s->off_rise,
         *touch_height = state + s->off_touch_height;
  double step = state[H_STEPS], passed = 0, flight = 0;
  for (int i = 0; i < n; i++) {
    if (flag[i] == 0) continue;
    double x = s->p_along[i], z = s->p_height[i];
    if ((along[i] < s->section) != (x < s->section)) {
      double mass = mass_of(s, radius[i]);
      passed += x > along[i] ? mass : -mass;
    }
    along[i] = x;
    if (z - touch_height[i] > rise[i]) rise[i] = z - touch_height[i];
    if (contacts[i] > 0) {  // landed, or still touching
      double gap = step - last[i];
      if (gap > s->touch_steps && rise[i] > s->flight_rise * radius[i]) flight += gap;
      last[i] = step + 1;
      rise[i] = 0;
      touch_height[i] = z;
    }
  }
  state[H_P_PASSED] += passed;
  state[H_P_FLIGHT] += flight;
}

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

// With threads, the wall contacts of every share in blocks of WALL_BLOCK particles: a thread
// takes its own share's blocks, then those of the other shares once their pairs are done (the
// walls come after a particle's own pairs), so that a faster core, or a share with fewer wall
// contacts, takes more of them. A block's contacts go through the law in its particles' order
// and its sums on the walls into its own tally, added in block order after the step: the
// results do not depend on which thread took which block.
static void shared_walls(Dem* s, const Pass* pass, double* contacts, const int* split, int t, int threads) {
  Batch* batch = s->batch + t;
  batch->law = &pass->pw;
  atomic_store_explicit(&s->sync->pairs_done[t], 1, memory_order_release);
  for (int k = 0; k < threads; k++) {
    int u = (t + k) % threads, nb = s->block0[u + 1] - s->block0[u];
    for (int spin = 1; !atomic_load_explicit(&s->sync->pairs_done[u], memory_order_acquire); spin++) {
      if (atomic_load_explicit(&s->sync->next_block[u], memory_order_relaxed) >= nb) break;
      if (spin % 1024 == 0) {
        sched_yield();  // more threads than cores: let the share's own thread run
      } else {
        relax();
      }
    }
    for (int b; (b = atomic_fetch_add_explicit(&s->sync->next_block[u], 1, memory_order_relaxed)) < nb;) {
      int i0 = split[u] + b * WALL_BLOCK, i1 = i0 + WALL_BLOCK < split[u + 1] ? i0 + WALL_BLOCK : split[u + 1];
      Tally* block = s->block_tally + s->block0[u] + b;
      memset(block, 0, sizeof(*block));
      block->wall_normal = s->block_wall + (size_t)s->nwall * (s->block0[u] + b);
      memset(block->wall_normal, 0, sizeof(double) * s->nwall);
      block->batch = batch;
      wall_pass(pass, i0, i1, s->force, s->torque, contacts, block);
      flush(pass, s->force, s->torque, contacts, block);
    }
  }
}

// one thread's share of a step (its particles i0..i1): their pair contacts, the wall contacts
// (with threads, shared_walls), then the earlier threads' sums on them (one wait). Each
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
  batch->law = &pass->pp;
  pair_pass(pass, i0, i1, s->force, s->torque, contacts, &tally[t]);
  flush(pass, s->force, s->torque, contacts, &tally[t]);
  if (threads == 1) {
    batch->law = &pass->pw;
    wall_pass(pass, i0, i1, s->force, s->torque, contacts, &tally[t]);
    flush(pass, s->force, s->torque, contacts, &tally[t]);
    return;
  }
  shared_walls(s, pass, contacts, split, t, threads);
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
static void add_tally(Tally* sum, const Tally* part, int nwall) {
  sum->overflow += part->overflow;
  sum->contacts += part->contacts;
  if (part->max_overlap > sum->max_overlap) sum->max_overlap = part->max_overlap;
  for (int a = 0; a < 6; a++) sum->reaction[a] += part->reaction[a];
  for (int w = 0; w < nwall; w++) sum->wall_normal[w] += part->wall_normal[w];
}

static void compute(const mjModel* m, mjData* d, int instance, int capability_bit) {
  (void)capability_bit;
  Dem* s = (Dem*)d->plugin_data[instance];
  if (!s) return;
  mjtNum* state = d->plugin_state + m->plugin_stateadr[instance];
  int n = s->n;
  double dt = m->opt.timestep;
  const double* pos = state + s->off_pos;
  const double* vel = state + s->off_vel;
  const double* omega = state + s->off_omega;
  const double* radius = state + s->off_radius;
  const double* flag = state + s->off_flag;
  double* contacts = state + s->off_contacts;
  int bank = state[H_BANK] != 0;
  const double* count_old = state + s->off_count[bank];
  const double* slots_old = state + s->off_slots[bank];
  double* count_new = state + s->off_count[!bank];
  double* slots_new = state + s->off_slots[!bank];
  double* wall_normal = state + s->off_wall;

  double wave = sin(state[H_OMEGA] * d->time + state[H_PHASE]);
  for (int a = 0; a < 3; a++) s->gravity[a] = m->opt.gravity[a] + state[H_A0 + a] + state[H_A1 + a] * wave;

  if (!(s->nmem == 1 && s->offset_max == 0)) {  // clumps: where their spheres are now
    const double* quat = state + s->off_quat;
    for (int i = 0; i < n; i++) {
      if (flag[i] == 0) continue;
      double R[9];
      mju_quat2Mat(R, quat + 4 * i);
      for (int a = 0; a < s->nmem; a++) {
        double o[3] = {radius[i] * s->mem[a][0], radius[i] * s->mem[a][1], radius[i] * s->mem[a][2]}, r[3];
        mju_mulMatVec3(r, R, o);
        double* c = s->mpos + 3 * ((size_t)s->nmem * i + a);
        for (int e = 0; e < 3; e++) c[e] = pos[3 * i + e] + r[e];
      }
    }
  }
  // lists are valid while nothing has moved half the skin since they were built: particles
  // against particles, and (for the walls) particles plus the walls themselves
  double moved = largest_displacement(s, pos, flag, state + s->off_quat, radius, count_old);
  if (moved > 0.5 * s->skin) {
    if (build_list(s, pos, radius, flag, state + s->off_quat)) {
      mju_warning("%s: a particle's position is not finite at t = %g s", PLUGIN_NAME, d->time);
      s->have_list = 0;
      s->computed = 0;
      return;
    }
    state[H_REBUILDS] += 1;
    moved = 0;
    s->have_wall_mask = 0;
  }
  int use_masks = s->nwall <= 32;
  if (use_masks && (!s->have_wall_mask || moved + wall_displacement(s, d) > 0.5 * s->skin)) {
    build_wall_masks(s, m, d, pos, radius, flag);
  }
  memset(wall_normal, 0, sizeof(double) * s->nwall);
  Pass pass = {s, m, d, dt, pos, vel, omega, radius, flag, count_old, slots_old, count_new, slots_new, use_masks,
               make_law(s->pp_estar, s->pp_gstar, s->pp_beta, s->particle.friction, s->particle.rolling,
                        s->cap_spring_only, s->limit_force),
               make_law(s->pw_estar, s->pw_gstar, s->pw_beta, s->wall_mat.friction, s->wall_mat.rolling,
                        s->cap_spring_only, s->limit_force),
               {0}, {0}};
  mj_objectVelocity(m, d, mjOBJ_XBODY, s->body, pass.body_vel, 0);  // (angular, linear) at xpos, world axes
  memcpy(pass.body_pos, d->xpos + 3 * s->body, sizeof(double) * 3);
  int threads = s->threads, split[MAX_THREADS + 1] = {0, n};
  Tally tally[MAX_THREADS];
  memset(tally, 0, sizeof(Tally) * threads);
  if (threads == 1) {
    step_share(s, &pass, contacts, count_new, tally, split, 0, 1);
  } else {
    balance(s, flag, count_old, threads, split);
    s->block0[0] = 0;
    for (int t = 0; t < threads; t++) {
      s->block0[t + 1] = s->block0[t] + (split[t + 1] - split[t] + WALL_BLOCK - 1) / WALL_BLOCK;
      atomic_store_explicit(&s->sync->next_block[t], 0, memory_order_relaxed);
      atomic_store_explicit(&s->sync->pairs_done[t], 0, memory_order_relaxed);
    }
#ifdef _OPENMP
#pragma omp parallel num_threads(threads)
    step_share(s, &pass, contacts, count_new, tally, split, omp_get_thread_num(), threads);
#endif
  }
  Tally sum = {.wall_normal = wall_normal};  // the threads' pair tallies, then the walls' blocks in order
  for (int t = 0; t < threads; t++) add_tally(&sum, tally + t, s->nwall);
  for (int b = 0; threads > 1 && b < s->block0[threads]; b++) add_tally(&sum, s->block_tally + b, s->nwall);
  for (int a = 0; a < 3; a++) state[H_WALL_FORCE + a] = sum.reaction[a];
  state[H_OVERFLOW] += sum.overflow;
  state[H_MAX_OVERLAP] = sum.max_overlap;
  state[H_NCONTACT] = sum.contacts;
  if (m->body_dofnum[s->body] > 0 || m->body_weldid[s->body] != 0) {
    mj_applyFT(m, d, sum.reaction, sum.reaction + 3, pass.body_pos, s->body, d->qfrc_passive);
  }
  if (s->probe >= 0) measure(s, m, d, state);
  s->computed = 1;
}

// a clump's angular velocity one step on: Euler's equations in its principal frame,
// I dw/dt = T - w x (I w) (scale: density r^5, the inertia's factor per axis)
static __attribute__((noinline)) void euler_turn(const Dem* s, const double* quat, double* omega,
                                                 const double* torque, double scale, double dt) {
  double R[9], wb[3], tb[3], iw[3], gyro[3];
  mju_quat2Mat(R, quat);
  mju_mulMatTVec3(wb, R, omega);
  mju_mulMatTVec3(tb, R, torque);
  for (int a = 0; a < 3; a++) iw[a] = s->inertia_factor[a] * scale * wb[a];
  cross3(gyro, wb, iw);
  for (int a = 0; a < 3; a++) wb[a] += (tb[a] - gyro[a]) / (s->inertia_factor[a] * scale) * dt;
  mju_mulMatVec3(omega, R, wb);
}

// the particles i0..i1 one step on (symplectic Euler: velocities, then positions and
// orientations); returns how many crossed the period's seam. A function of its own, so that
// the loop's constants are its locals (an OpenMP region shares the caller's by reference).
static double advance_range(const Dem* s, mjtNum* state, double dt, int i0, int i1) {
  double* restrict travel = state + s->off_travel;
  double* restrict along = state + s->off_along;
  const double* restrict radius = state + s->off_radius;
  double* restrict flag = state + s->off_flag;
  const double mass_factor = s->density * s->mass_factor, inertia = s->density * s->inertia_factor[0];
  const double fall0 = s->gravity[0] * dt, fall1 = s->gravity[1] * dt, fall2 = s->gravity[2] * dt, h = 0.5 * dt;
  const int isotropic = s->isotropic, periodic = s->periodic, turns = s->offset_max > 0,
            locked = s->rotation_locked;
  double wraps = 0;
  double* restrict pos = state + s->off_pos;
  double* restrict vel = state + s->off_vel;
  double* restrict omega = state + s->off_omega;
  double* restrict quat = state + s->off_quat;
  const double* restrict force = s->force;
  const double* restrict torque = s->torque;
  for (int i = i0; i < i1; i++) {
    if (flag[i] == 0) continue;
    double* restrict x = pos + 3 * (size_t)i;
    double* restrict v = vel + 3 * (size_t)i;
    double* restrict w = omega + 3 * (size_t)i;
    double* restrict q = quat + 4 * (size_t)i;
    const double* restrict f = force + 3 * (size_t)i;
    const double* restrict t = torque + 3 * (size_t)i;
    double r = radius[i], r3 = r * r * r, r5 = r3 * r * r;
    if (locked) {  // the particle only translates: its orientation stays the one it was given
      w[0] = w[1] = w[2] = 0;
    } else if (isotropic) {
      double dw = dt / (inertia * r5);
      w[0] += t[0] * dw;
      w[1] += t[1] * dw;
      w[2] += t[2] * dw;
    } else {
      euler_turn(s, q, w, t, s->density * r5, dt);
    }
    double dv = dt / (mass_factor * r3);
    v[0] += f[0] * dv + fall0;
    v[1] += f[1] * dv + fall1;
    v[2] += f[2] * dv + fall2;
    x[0] += v[0] * dt;
    x[1] += v[1] * dt;
    x[2] += v[2] * dt;
    if (periodic) {
      double shift = wrap(s, x);
      if (shift != 0) {  // the travel goes on; the last position on the new image
        travel[i] += shift;
        along[i] -= shift;
        wraps += 1;
      }
    }
    // q <- q + dt/2 (0, w) q (world axes), back onto |q| = 1 by one Newton step of
    // 1 / sqrt(|q|^2) about 1: the step moved |q|^2 by (w dt / 2)^2, and leaves an error of the
    // square of that, taken off again next step. A sphere's orientation changes nothing (its
    // members sit at its centre): it keeps the one it was given, as in LIGGGHTS.
    const double w0 = h * w[0], w1 = h * w[1], w2 = h * w[2];
    if (turns && (w0 != 0 || w1 != 0 || w2 != 0)) {
      const double a0 = q[0], a1 = q[1], a2 = q[2], a3 = q[3];
      double q0 = a0 - (w0 * a1 + w1 * a2 + w2 * a3);
      double q1 = a1 + (w0 * a0 + w1 * a3 - w2 * a2);
      double q2 = a2 + (w1 * a0 + w2 * a1 - w0 * a3);
      double q3 = a3 + (w2 * a0 + w0 * a2 - w1 * a1);
      double q2sum = q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3;
      double norm = fabs(q2sum - 1) < 1e-3 ? 1.5 - 0.5 * q2sum : 1.0 / sqrt(q2sum);
      q[0] = q0 * norm;
      q[1] = q1 * norm;
      q[2] = q2 * norm;
      q[3] = q3 * norm;
    }
    if (flag[i] == 3) flag[i] = 1;
  }
  return wraps;
}

static void advance(const mjModel* m, mjData* d, int instance) {
  Dem* s = (Dem*)d->plugin_data[instance];
  if (!s || !s->computed) return;
  mjtNum* state = d->plugin_state + m->plugin_stateadr[instance];
  int n = s->n, threads = s->threads;
  double dt = m->opt.timestep;
  if (s->probe >= 0) count(s, state);
  double wraps = 0;
  if (threads == 1) {
    wraps = advance_range(s, state, dt, 0, n);
  } else {
#ifdef _OPENMP
#pragma omp parallel for schedule(static) reduction(+ : wraps) num_threads(threads)
#endif
    for (int t = 0; t < threads; t++) {
      wraps += advance_range(s, state, dt, (int)((long)n * t / threads), (int)((long)n * (t + 1) / threads));
    }
  }
  state[H_P_WRAPS] += wraps;
  if (wraps > 0) s->have_wall_mask = 0;  // a particle on the period's other end: its walls are others
  state[H_BANK] = state[H_BANK] != 0 ? 0 : 1;
  state[H_STEPS] += 1;
  s->computed = 0;
}

// ---------------------------------------------------------------------------------------------
// viewer: one sphere per active particle, as many as the scene has room for

static void visualize(const mjModel* m, mjData* d, const mjvOption* opt, mjvScene* scn, int instance) {
  (void)opt;
  Dem* s = (Dem*)d->plugin_data[instance];
  if (!s) return;
  const mjtNum* state = d->plugin_state + m->plugin_stateadr[instance];
  const double* pos = state + s->off_pos;
  const double* quat = state + s->off_quat;
  const double* radius = state + s->off_radius;
  const double* flag = state + s->off_flag;
  for (int i = 0; i < s->n && scn->ngeom < scn->maxgeom; i++) {
    if (flag[i] == 0) continue;
    double mat[9];
    mju_quat2Mat(mat, quat + 4 * i);
    for (int a = 0; a < s->nmem && scn->ngeom < scn->maxgeom; a++) {
      double r = radius[i] * s->mem[a][3], size[3] = {r, r, r};
      double o[3] = {radius[i] * s->mem[a][0], radius[i] * s->mem[a][1], radius[i] * s->mem[a][2]}, centre[3];
      mju_mulMatVec3(centre, mat, o);
      for (int e = 0; e < 3; e++) centre[e] += pos[3 * i + e];
      mjvGeom* g = scn->geoms + scn->ngeom++;
      mjv_initGeom(g, mjGEOM_SPHERE, size, centre, mat, s->color);
      g->category = mjCAT_DYNAMIC;
      g->objtype = mjOBJ_UNKNOWN;
      g->objid = -1;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// registration

mjPLUGIN_LIB_INIT(vibro_dem) {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = PLUGIN_NAME;
  plugin.capabilityflags = mjPLUGIN_PASSIVE;
  plugin.nattribute = NATTR;
  plugin.attributes = kAttributes;
  plugin.nstate = nstate;
  plugin.init = init;
  plugin.destroy = destroy;
  plugin.copy = copy;
  plugin.reset = reset;
  plugin.compute = compute;
  plugin.advance = advance;
  plugin.visualize = visualize;
  mjp_registerPlugin(&plugin);
}

// The layout of the state, for the Python side: offsets of each block for a given instance.
int vibro_dem_layout(int n, int k, int nwall, int* out) {
  Dem s;
  s.n = n;
  s.k = k;
  layout(&s, nwall);
  out[0] = HEADER;
  out[1] = s.off_wall;
  out[2] = s.off_pos;
  out[3] = s.off_quat;
  out[4] = s.off_vel;
  out[5] = s.off_omega;
  out[6] = s.off_radius;
  out[7] = s.off_flag;
  out[8] = s.off_contacts;
  out[9] = s.off_count[0];
  out[10] = s.off_slots[0];  // partners and springs share the slots
  out[11] = s.off_slots[0] + 1;
  out[12] = s.off_count[1];
  out[13] = s.off_slots[1];
  out[14] = s.off_slots[1] + 1;
  out[15] = s.nstate;
  out[16] = s.off_along;
  out[17] = s.off_travel;
  out[18] = s.off_last;
  out[19] = s.off_rise;
  out[20] = s.off_touch_height;
  return mjVERSION_HEADER;
}
