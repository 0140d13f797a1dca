// vibro.dem: the walls, the colliding boxes and planes of the body the engine is attached to
// (its meshes: mesh_walls.c, mesh_contact.h). Each particle's walls within reach at the last
// mask build (a bit per wall, 32 at most: past that every wall is tested), their closest
// points, and the particles' contacts with them, the walls moving with the body; the pass over
// a particle's walls in ascending order, boxes, planes and meshes alike.
#include "mesh_contact.h"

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


// walls within radius + skin of each particle (only with at most 32 walls: else all are tested)
void build_wall_masks(Dem* s, const mjModel* m, const mjData* d, const double* pos, const double* radius,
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


// how far the body's walls may have moved since their masks were built, near any particle
double wall_displacement(const Dem* s, const mjData* d) {
  const double* x = d->xpos + 3 * s->body;
  const double* q = d->xquat + 4 * s->body;
  const double* q0 = s->wall_built_quat;
  double dx = x[0] - s->wall_built_pos[0], dy = x[1] - s->wall_built_pos[1], dz = x[2] - s->wall_built_pos[2];
  double c = fabs(q[0] * q0[0] + q[1] * q0[1] + q[2] * q0[2] + q[3] * q0[3]);
  double angle = c >= 1 ? 0 : 2 * acos(c);
  return sqrt(dx * dx + dy * dy + dz * dz) + angle * s->wall_extent;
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
    const double* old = c->flag[i] == 3 ? NULL : find_slot(c->count_old, c->slots_old, s->n, i, wall_key(s, w, 0, a, nm));
    wall_contact(c, i, w, 0, a, ca, ra, nrm, distance, old, force, torque, touching, tally, nm, spheres);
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

void wall_pass(const Pass* c, int i0, int i1, double* restrict force, double* restrict torque, double* restrict touching,
               Tally* tally) {
  if (spheres_only(c->s)) {
    wall_members(c, i0, i1, force, torque, touching, tally, 1, 1);
  } else {
    wall_members(c, i0, i1, force, torque, touching, tally, c->s->nmem, 0);
  }
}
