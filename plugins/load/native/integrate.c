// vibro.dem: `advance`, the second half of a step (after MuJoCo's integration): the probes'
// bookkeeping, then every particle moved by symplectic Euler with the forces of `compute`
// (velocities, then positions and orientations), the periodic seam, the history banks swapped.
#include "dem.h"

// the particles i0..i1 one step on (symplectic Euler: velocities, then positions and
// orientations); returns how many crossed the period's seam. A function of its own, so that
// the loop's constants are its locals (an OpenMP region shares the caller's by reference).
static double advance_range(const Dem* s, mjtNum* state, double dt, int i0, int i1) {
  double* restrict travel = state + s->off.travel;
  double* restrict along = state + s->off.along;
  const double* restrict radius = state + s->off.radius;
  double* restrict flag = state + s->off.flag;
  const double mass_factor = s->density * s->mass_factor, inertia = s->density * s->inertia_factor[0];
  const double fall0 = s->gravity[0] * dt, fall1 = s->gravity[1] * dt, fall2 = s->gravity[2] * dt, h = 0.5 * dt;
  const int isotropic = s->isotropic, periodic = s->periodic, turns = s->offset_max > 0,
            locked = s->rotation_locked;
  double wraps = 0;
  double* restrict pos = state + s->off.pos;
  double* restrict vel = state + s->off.vel;
  double* restrict omega = state + s->off.omega;
  double* restrict quat = state + s->off.quat;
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

void advance(const mjModel* m, mjData* d, int instance) {
  Dem* s = (Dem*)d->plugin_data[instance];
  if (!s || !s->computed) return;
  mjtNum* state = d->plugin_state + m->plugin_stateadr[instance];
  int n = s->n, threads = s->threads;
  double dt = m->opt.timestep;
  if (s->probe >= 0) probe_count(s, state);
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
  state[H_PROBE_WRAPS] += wraps;
  if (wraps > 0) s->have_wall_mask = 0;  // a particle on the period's other end: its walls are others
  state[H_BANK] = state[H_BANK] != 0 ? 0 : 1;
  state[H_STEPS] += 1;
  s->computed = 0;
}

