// vibro.dem: the contacts between particles, from the neighbour list (pairs j > i): sphere with
// sphere, or for clumps member sphere with member sphere, each through the law (contact.h).
#include "contact.h"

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
  const double* old = (flag[i] == 3 || flag[j] == 3) ? NULL : find_slot(c->count_old, c->slots_old, s->n, i, key);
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
void pair_pass(const Pass* c, int i0, int i1, double* restrict force, double* restrict torque, double* restrict touching,
               Tally* tally) {
  const Dem* s = c->s;
  const double *restrict radius = c->radius, *restrict flag = c->flag;
  const int *restrict start = s->nbr_start, *restrict nbr = s->nbr;
  const int nm = s->nmem;
  if (spheres_only(s)) {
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
