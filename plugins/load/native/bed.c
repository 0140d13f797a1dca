// vibro.dem: the starting bed. The particles on a cubic lattice in the fill box (body frame at
// qpos0), radii uniform in radius (1 +- spread) from the seed, at rest. Scenes that pour their
// own bed write positions and radii into the state after reset.
#include "dem.h"

static uint64_t splitmix(uint64_t* x) {
  uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

static double uniform(uint64_t* x) { return (splitmix(x) >> 11) * (1.0 / 9007199254740992.0); }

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

// the lattice into a state just cleared (positions, orientations, radii, flags)
void reset_bed(const Dem* s, const mjModel* m, mjtNum* state) {
  int n = s->n;
  double* pos = state + s->off.pos;
  double* quat = state + s->off.quat;
  double* radius = state + s->off.radius;
  double* flag = state + s->off.flag;
  uint64_t rng = (uint64_t)(s->seed * 1000003.0) + 12345;
  double rmax = s->radius * (1 + s->spread);
  double pitch = 2.05 * rmax;
  const double* f = s->fill;
  int nx = (int)fmax(1, floor((f[3] - f[0]) / pitch));
  int ny = (int)fmax(1, floor((f[4] - f[1]) / pitch));
  double bpos[3] = {0, 0, 0}, bquat[4] = {1, 0, 0, 0};
  reference_pose(m, s->body, bpos, bquat);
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
}
