// vibro.dem: a contact on its way to the law. The law's constants (Law), the batch of contacts
// waiting for it (Batch), one compute's inputs (Pass), and the inline steps every kind of
// contact takes: its history (find_slot, keep_history), its place in the batch (enqueue), and
// for the walls the contact of a sphere with a face (wall_contact). The law: contact_law.c.
#ifndef VIBRO_CONTACT_H
#define VIBRO_CONTACT_H

#include "dem.h"

#pragma GCC visibility push(hidden)

typedef struct {
  double estar, gstar, friction, rolling;
  int cap_spring_only;  // LIGGGHTS: the Coulomb limit caps the spring, the dashpot comes on top
  int limit_force;      // a pulling normal force is set to 0 (LIGGGHTS's limitForce on)
  double damp_n, damp_t;  // -2 sqrt(5/6) beta sqrt(2 E*) and with sqrt(8 G*): the dashpots over sqrt(m sqrt(R dn))
} Law;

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

// one compute's inputs: the state's arrays, the histories read and written, the laws, the
// walls' body (its velocity: angular, linear at its origin xpos, world axes)
struct Pass {
  const Dem* s;
  const mjModel* m;
  const mjData* d;
  double dt;
  const double *pos, *vel, *omega, *radius, *flag, *count_old, *slots_old;
  double *count_new, *slots_new;
  int use_masks;
  Law pp, pw;
  double body_vel[6], body_pos[3];
};

// contact_law.c
Law make_law(double estar, double gstar, double beta, double friction, double rolling, int cap_spring_only,
             int limit_force);
Batch* allocate_batches(int threads);
void derive_law(Dem* s);
void flush(const Pass* c, double* restrict force, double* restrict torque, double* restrict touching, Tally* tally);

// A bank's slots lie slot by slot: slot q of every particle in a row, particle i's at
// 4 (q n + i) from the bank's start (the partner's key, then the spring), so that a pass over the particles in order
// reads and writes each row of slots in order (most particles use their first one or two).
static inline size_t history_slot(int n, int i, int q) { return 4 * ((size_t)q * n + i); }

// the history of a contact in the current bank: the tangential spring of partner p among
// particle i's slots, NULL for a new contact
static inline const double* find_slot(const double* count, const double* slots, int n, int i, double p) {
  int used = (int)count[i];
  for (int q = 0; q < used; q++) {
    const double* slot = slots + history_slot(n, i, q);
    if (slot[0] == p) return slot + 1;
  }
  return NULL;
}

// store a contact's new history in the next bank; 0: stored, 1: no free slot
static inline int keep_history(int n, int k, double* count, double* slots, int i, double p, const double* shear) {
  int used = (int)count[i];
  if (used >= k) return 1;
  double* slot = slots + history_slot(n, i, used);
  count[i] = used + 1;
  slot[0] = p;
  slot[1] = shear[0];
  slot[2] = shear[1];
  slot[3] = shear[2];
  return 0;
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

// the history key of sphere a's contact with face `face` of wall w (0 for a box or plane)
static inline double wall_key(const Dem* s, int w, int face, int a, int nm) {
  return -2.0 - ((double)(s->face_base[w] + face) * nm + a);
}

// a contact of sphere a of particle i (centre ca, radius ra) with wall w at `distance` along the
// normal `nrm` (from the wall to ca, unit); `face`: which of the wall's faces (0 for a box or
// plane); `old`: the contact's tangential spring of the last step, NULL for a new contact
DEM_INLINE void wall_contact(const Pass* c, int i, int w, int face, int a, const double* ca, double ra,
                             const double* nrm, double distance, const double* old, double* restrict force,
                             double* restrict torque, double* restrict touching, Tally* tally, const int nm,
                             const int spheres) {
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

#pragma GCC visibility pop
#endif  // VIBRO_CONTACT_H
