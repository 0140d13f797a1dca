// vibro.dem: the contact law, LIGGGHTS's `model hertz tangential history` with constant-
// directional-torque rolling resistance (`cdt`), over a batch of contacts at a time:
//   R* = ri rj / (ri + rj), m* = mi mj / (mi + mj),
//   1/E* = (1 - nui^2)/Ei + (1 - nuj^2)/Ej,  1/G* = 2 (2 - nui)(1 + nui)/Ei + 2 (2 - nuj)(1 + nuj)/Ej,
//   Sn = 2 E* sqrt(R* dn), kn = 4/3 E* sqrt(R* dn), kt = St = 8 G* sqrt(R* dn),
//   beta = ln e / sqrt(ln^2 e + pi^2) (damping_beta, engine_schema.h),
//   gn = -2 sqrt(5/6) beta sqrt(Sn m*), gt = -2 sqrt(5/6) beta sqrt(St m*),
//   Fn = kn dn - gn vn (its tensile end kept, as LIGGGHTS's default limitForce off; config
//   limit_force=on sets a pulling Fn to 0, as limitForce on),
//   xi += vt dt (projected on the tangent plane), Ft = -(kt xi + gt vt) while kt |xi| <= mu |Fn|,
//   else Ft = -mu |Fn| xi / |xi| (sliding, xi rescaled to it); |Ft| never exceeds mu |Fn|
//   (config tangential_cap=total), or, as LIGGGHTS does, the dashpot comes on top of a sticking
//   spring (tangential_cap=spring),
//   rolling torque -mu_r kn dn R* w_r/|w_r| without its part along the normal.
// Then each contact's history kept and its force and torques summed (flush).
#include "contact.h"

Law make_law(double estar, double gstar, double beta, double friction, double rolling, int cap_spring_only,
             int limit_force) {
  const double sqrt_five_sixths = 0.91287092917527685576;
  Law law = {estar, gstar, friction, rolling, cap_spring_only, limit_force,
             -2 * sqrt_five_sixths * beta * sqrt(2 * estar), -2 * sqrt_five_sixths * beta * sqrt(8 * gstar)};
  return law;
}

static double effective_modulus(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
}

static double effective_shear(double e1, double nu1, double e2, double nu2) {
  return 1.0 / (2 * (2 - nu1) * (1 + nu1) / e1 + 2 * (2 - nu2) * (1 + nu2) / e2);
}

// the law's constants of the particles' contacts and of the walls' (E*, G*, beta)
void derive_law(Dem* s) {
  const Material* p = &s->particle;
  const Material* w = &s->wall_mat;
  s->pp_estar = effective_modulus(p->youngs, p->poisson, p->youngs, p->poisson);
  s->pp_gstar = effective_shear(p->youngs, p->poisson, p->youngs, p->poisson);
  s->pp_beta = damping_beta(p->restitution);
  s->pw_estar = effective_modulus(p->youngs, p->poisson, w->youngs, w->poisson);
  s->pw_gstar = effective_shear(p->youngs, p->poisson, w->youngs, w->poisson);
  s->pw_beta = damping_beta(w->restitution);
}

Batch* allocate_batches(int threads) {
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


// The batch through the law, then each contact's history kept and its force and torques
// summed, in the order the contacts were found (so the sums are the same whatever BATCH is).
void flush(const Pass* c, double* restrict force, double* restrict torque, double* restrict touching, Tally* tally) {
  const Dem* s = c->s;
  Batch* b = tally->batch;
  contact_law(b, c->dt);
  for (int k = 0; k < b->count; k++) {
    int i = b->i[k], j = b->partner[k];
    double shear[3] = {b->shear[0][k], b->shear[1][k], b->shear[2][k]};
    tally->overflow += keep_history(s->n, s->k, c->count_new, c->slots_new, i, b->key[k], shear);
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
