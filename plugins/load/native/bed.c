// vibro.dem: the starting bed as MuJoCo's own tools open it: the pour (pour.c) in the fill box
// (body frame at qpos0), at rest; a clump keeps its principal frame. vibro's bulk load pours
// with the same code and writes its bed (settled) into the state after reset.
#include "dem.h"

// the body's frame at the model's reference pose (body_pos, body_quat composed up to the world)
static void reference_pose(const mjModel* m, int body, double* bpos, double* bquat) {
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    double rotated[3], q[4];
    mju_rotVecQuat(rotated, bpos, m->body_quat + 4 * b);
    for (int a = 0; a < 3; a++) bpos[a] = rotated[a] + m->body_pos[3 * b + a];
    mju_mulQuat(q, m->body_quat + 4 * b, bquat);
    memcpy(bquat, q, sizeof(q));
  }
}

// the pour's largest bounding radius of particles of radius r (a clump: its farthest member surface)
double pour_bound(const Dem* s, double r) { return r * s->bound; }

// the pour into a state just cleared (positions, orientations, radii, flags); configure checked
// that the fill box holds it (check_fill)
void reset_bed(const Dem* s, const mjModel* m, mjtNum* state) {
  int n = s->n;
  double* pos = state + s->off.pos;
  double* radius = state + s->off.radius;
  const double* f = s->fill;
  vibro_dem_radii(n, s->seed, s->radius, s->spread, radius);
  double rmax = 0;
  for (int i = 0; i < n; i++) rmax = fmax(rmax, radius[i]);
  if (vibro_dem_pour(n, s->seed, pour_bound(s, rmax), f[0], f[3] - f[0], f[4] - f[1], pos)) {
    mju_warning("%s: the pour of %d particles found no memory: they start at the fill box's corner", PLUGIN_NAME, n);
    for (int i = 0; i < 3 * n; i++) pos[i] = f[i % 3];
  }
  double bpos[3] = {0, 0, 0}, bquat[4] = {1, 0, 0, 0};
  reference_pose(m, s->body, bpos, bquat);
  double mat[9], across = (f[1] + f[4]) / 2;
  mju_quat2Mat(mat, bquat);
  for (int i = 0; i < n; i++) {
    double local[3] = {pos[3 * i], pos[3 * i + 1] + across, pos[3 * i + 2] + f[2]}, world[3];
    mju_mulMatVec3(world, mat, local);
    for (int a = 0; a < 3; a++) pos[3 * i + a] = world[a] + bpos[a];
    state[s->off.quat + 4 * i] = 1.0;
    state[s->off.flag + i] = 1.0;
  }
}
