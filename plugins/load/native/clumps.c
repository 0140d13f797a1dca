// vibro.dem: clumps, particles of several spheres moving as one rigid body (config clump,
// clump_mass, clump_inertia): their shape from the config, where their spheres are in a step,
// and their turning by Euler's equations in the principal frame. A sphere is a clump of one
// sphere at its centre.
#include "dem.h"

// the numbers of config clump (x y z r of each sphere); their count, -1 past 4 MAX_MEMBERS
static int clump_numbers(const char* text, double* members) {
  int count = 0;
  for (const char* c = text;;) {
    char* end;
    double v = strtod(c, &end);
    if (end == c) break;
    if (count >= 4 * MAX_MEMBERS) return -1;
    members[count++] = v;
    c = end;
  }
  return count;
}

// the clump's spheres, mass and inertia factors from the config; -1 with a warning
static int read_clump(Dem* s, const mjModel* m, int instance, const char* clump) {
  double members[4 * MAX_MEMBERS + 1], inertia[3], mass;
  int count = clump_numbers(clump, members);
  if (count <= 0 || count % 4) {
    setting_warning(m, instance, "config clump=%s must be 1..%d spheres (x y z r each, / radius, principal frame)",
                    clump, MAX_MEMBERS);
    return -1;
  }
  if (setting_double(m, instance, S_CLUMP_MASS, &mass)) return -1;
  int given = setting_vector(m, instance, S_CLUMP_INERTIA, inertia);
  if (given < 0) return -1;
  if (given == 0) {
    setting_warning(m, instance, "config clump needs clump_inertia (%s)", kSettings[S_CLUMP_INERTIA].doc);
    return -1;
  }
  s->nmem = count / 4;
  for (int k = 0; k < s->nmem; k++) {
    for (int a = 0; a < 4; a++) s->mem[k][a] = members[4 * k + a];
    if (!(s->mem[k][3] > 0)) {
      setting_warning(m, instance, "config clump: sphere %d has radius %g", k, s->mem[k][3]);
      return -1;
    }
  }
  s->mass_factor = mass;
  for (int a = 0; a < 3; a++) s->inertia_factor[a] = inertia[a];
  return 0;
}

// The particle's shape: one sphere, or the config's clump; then its reach (the farthest
// member surface and centre) and whether its inertia is isotropic. -1 with a warning.
int read_shape(Dem* s, const mjModel* m, int instance) {
  const char* clump = setting_text(m, instance, S_CLUMP);
  s->nmem = 1;
  s->mem[0][0] = s->mem[0][1] = s->mem[0][2] = 0;
  s->mem[0][3] = 1;
  s->mass_factor = 4.0 / 3.0 * VIBRO_PI;
  for (int a = 0; a < 3; a++) s->inertia_factor[a] = 0.4 * s->mass_factor;
  if (clump[0] && read_clump(s, m, instance, clump)) return -1;
  s->bound = s->offset_max = 0;
  for (int k = 0; k < s->nmem; k++) {
    double o = sqrt(s->mem[k][0] * s->mem[k][0] + s->mem[k][1] * s->mem[k][1] + s->mem[k][2] * s->mem[k][2]);
    if (o > s->offset_max) s->offset_max = o;
    if (o + s->mem[k][3] > s->bound) s->bound = o + s->mem[k][3];
  }
  s->isotropic = s->inertia_factor[0] == s->inertia_factor[1] && s->inertia_factor[1] == s->inertia_factor[2];
  return 0;
}

// where the clumps' spheres are now (s->mpos), from their centres and orientations
void place_members(Dem* s, const mjtNum* state) {
  const double* pos = state + s->off.pos;
  const double* quat = state + s->off.quat;
  const double* radius = state + s->off.radius;
  const double* flag = state + s->off.flag;
  for (int i = 0; i < s->n; i++) {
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

// a clump's angular velocity one step on: Euler's equations in its principal frame,
// I dw/dt = T - w x (I w) (scale: density r^5, the inertia's factor per axis)
__attribute__((noinline)) void euler_turn(const Dem* s, const double* quat, double* omega, const double* torque,
                                          double scale, double dt) {
  double R[9], wb[3], tb[3], iw[3], gyro[3];
  mju_quat2Mat(R, quat);
  mju_mulMatTVec3(wb, R, omega);
  mju_mulMatTVec3(tb, R, torque);
  for (int a = 0; a < 3; a++) iw[a] = s->inertia_factor[a] * scale * wb[a];
  cross3(gyro, wb, iw);
  for (int a = 0; a < 3; a++) wb[a] += (tb[a] - gyro[a]) / (s->inertia_factor[a] * scale) * dt;
  mju_mulMatVec3(omega, R, wb);
}
