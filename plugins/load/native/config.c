// vibro.dem: an instance's engine from its config (at init). Each step reads one group of
// settings against the schema (settings.c), the clumps, the periodic boundary and the probes
// read their own (clumps.c, periodic.c, probes.c); then the law's constants, the check of the
// time step, the walls and the memory.
#include "contact.h"

// the integrator and the body the engine is attached to, with its walls; -1 with a warning
static int read_model(Dem* s, const mjModel* m, int instance) {
  if (m->opt.integrator == mjINT_RK4) {
    mju_warning("%s: the RK4 integrator calls the passive stage four times a step; use Euler or "
                "implicitfast", PLUGIN_NAME);
    return -1;
  }
  s->body = attached_body(m, instance);
  if (s->body < 0) {
    mju_warning("%s: instance %d is attached to no body: put <plugin instance=\"...\"/> in the trough's "
                "<body>", PLUGIN_NAME, instance);
    return -1;
  }
  s->nwall = count_walls(m, s->body, NULL);
  s->wall = zalloc((size_t)s->nwall, sizeof(int));
  if (!s->wall) return -1;
  count_walls(m, s->body, s->wall);
  return 0;
}

// the particles: radius, spread, density, seed, the neighbour list's skin
static int read_particles(Dem* s, const mjModel* m, int instance) {
  return setting_double(m, instance, S_RADIUS, &s->radius) || setting_double(m, instance, S_RADIUS_SPREAD, &s->spread) ||
         setting_double(m, instance, S_DENSITY, &s->density) || setting_double(m, instance, S_SEED, &s->seed) ||
         setting_double(m, instance, S_SKIN, &s->skin) ? -1 : 0;
}

// a material's five settings (ids: Young's modulus, Poisson's ratio, restitution, friction,
// rolling friction)
static int read_material(const mjModel* m, int instance, const int* ids, Material* mat) {
  double* out[5] = {&mat->youngs, &mat->poisson, &mat->restitution, &mat->friction, &mat->rolling};
  for (int k = 0; k < 5; k++) {
    if (setting_double(m, instance, ids[k], out[k])) return -1;
  }
  return 0;
}

// the particles' and the walls' materials (the walls' defaults: the particles')
static int read_materials(Dem* s, const mjModel* m, int instance) {
  static const int particle[5] = {S_YOUNGS_MODULUS, S_POISSON, S_RESTITUTION, S_FRICTION, S_ROLLING_FRICTION};
  static const int wall[5] = {S_WALL_YOUNGS_MODULUS, S_WALL_POISSON, S_WALL_RESTITUTION, S_WALL_FRICTION,
                              S_WALL_ROLLING_FRICTION};
  return read_material(m, instance, particle, &s->particle) || read_material(m, instance, wall, &s->wall_mat) ? -1
                                                                                                               : 0;
}

// the starting lattice's box, the viewer's colour, the law's and the motion's switches
static int read_switches(Dem* s, const mjModel* m, int instance) {
  double color[4];
  s->fill_given = setting_vector(m, instance, S_FILL, s->fill);
  if (s->fill_given < 0 || setting_vector(m, instance, S_COLOR, color) < 0) return -1;
  for (int i = 0; i < 4; i++) s->color[i] = (float)color[i];
  return setting_choice(m, instance, S_TANGENTIAL_CAP, &s->cap_spring_only) ||
         setting_choice(m, instance, S_ROTATION, &s->rotation_locked) ||
         setting_choice(m, instance, S_LIMIT_FORCE, &s->limit_force) ? -1 : 0;
}

// the threads of a step (0: as many as the cores and the bed allow, vibro_dem_threads)
static int read_threads(Dem* s, const mjModel* m, int instance) {
  int threads;
  if (setting_int(m, instance, S_THREADS, &threads)) return -1;
  s->threads = vibro_dem_threads(threads, s->n);
  return 0;
}

// The largest step: RAYLEIGH_SHARE of the Rayleigh time of the smallest sphere (LIGGGHTS
// converges at 48 % of it on a vibrating bed); -1 with a warning naming it.
static int check_timestep(const Dem* s, const mjModel* m) {
  const Material* p = &s->particle;
  double smallest = s->mem[0][3];
  for (int k = 1; k < s->nmem; k++) smallest = fmin(smallest, s->mem[k][3]);
  double rmin = s->radius * (1 - s->spread) * smallest;
  double rayleigh = rayleigh_time(rmin, s->density, p->youngs, p->poisson);
  if (m->opt.timestep > RAYLEIGH_SHARE * rayleigh) {
    mju_warning("%s: timestep=%g s is too large for spheres of radius %g m (smallest), youngs_modulus=%g Pa, "
                "poisson=%g, density=%g kg/m^3: the largest step is %.4g s (%g of the Rayleigh time %.4g s)",
                PLUGIN_NAME, m->opt.timestep, rmin, p->youngs, p->poisson, s->density,
                RAYLEIGH_SHARE * rayleigh, RAYLEIGH_SHARE, rayleigh);
    return -1;
  }
  return 0;
}

// the fill box holds the pour (pour.c) of the count: its lattice along x0..x1 and across y0..y1,
// its layers from z0 no higher than z1 (-1 with a warning naming the box and what it lacks). The
// default box takes any count, its layers as high as they go (a scene that writes its own bed).
static int check_fill(const Dem* s, const mjModel* m, int instance) {
  const double* f = s->fill;
  double bound = pour_bound(s, s->radius * (1 + s->spread));
  double height = vibro_dem_pour_height(s->n, bound, f[3] - f[0], f[4] - f[1]);
  if (height < 0) {
    setting_warning(m, instance, "fill box %g %g %g %g %g %g: %g x %g m does not hold one site of the pour's "
                    "lattice for particles of bounding radius %g m", f[0], f[1], f[2], f[3], f[4], f[5],
                    f[3] - f[0], f[4] - f[1], bound);
    return -1;
  }
  if (s->fill_given && f[2] + height > f[5] + 1e-12) {
    setting_warning(m, instance, "fill box %g %g %g %g %g %g: the pour of count=%d particles rises to z = %g m, above "
                    "its top %g m: raise z1 or widen the box", f[0], f[1], f[2], f[3], f[4], f[5], s->n,
                    f[2] + height, f[5]);
    return -1;
  }
  return 0;
}

Dem* configure(const mjModel* m, int instance) {
  Dem* s = calloc(1, sizeof(Dem));
  if (!s) return NULL;
  if (read_count(m, instance, &s->n, &s->k) || read_model(s, m, instance) || read_particles(s, m, instance) ||
      read_materials(s, m, instance) || read_switches(s, m, instance) || read_probes(s, m, instance) ||
      read_shape(s, m, instance) || read_threads(s, m, instance) || read_periodic(s, m, instance)) {
    release(s);
    return NULL;
  }
  derive_law(s);
  if (check_timestep(s, m) || check_fill(s, m, instance) || prepare_meshes(s, m)) {
    release(s);
    return NULL;
  }
  s->off = state_layout(s->n, s->k, s->nwall);
  if (allocate(s)) {
    release(s);
    return NULL;
  }
  return s;
}
