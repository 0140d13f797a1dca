// vibro.dem: `compute`, the first half of a step (in MuJoCo's passive stage, at time t, where
// the trough's pose and velocity are current): the frame's acceleration, the clumps' spheres,
// the neighbour list and the wall masks where something moved too far, every contact and its
// force (threads.c), the walls' reaction added to qfrc_passive, the probes. The new contact
// histories go to the other bank; `advance` (integrate.c) moves the particles with these
// forces. Calling `compute` twice (an extra mj_forward) changes nothing.
#include "contact.h"

// MuJoCo's gravity and the frame's acceleration a0 + a1 sin(omega t + phase) (the header's), the
// sine under the run-up of length ramp_s from ramp_from (formula ramped_wave) until that ends
static void frame_gravity(Dem* s, const mjModel* m, const mjData* d, const mjtNum* state) {
  double theta = state[H_OMEGA] * d->time + state[H_PHASE], wave = sin(theta), length = state[H_RAMP_S];
  if (length > 0 && state[H_OMEGA] > 0) {
    double u = (d->time - state[H_RAMP_FROM]) / length;
    wave = ramped_wave(wave, cos(theta), u > 0 ? u : 0, state[H_OMEGA] * length);
  }
  for (int a = 0; a < 3; a++) s->gravity[a] = m->opt.gravity[a] + state[H_A0 + a] + state[H_A1 + a] * wave;
}

// Lists are valid while nothing has moved half the skin since they were built: particles
// against particles, and (for the walls) particles plus the walls themselves. Packs the
// particles for this step's pair loop. -1 (with a warning) for a position that is not finite.
static int refresh_lists(Dem* s, const mjModel* m, const mjData* d, mjtNum* state, const double* count_old) {
  const double* pos = state + s->off.pos;
  const double* radius = state + s->off.radius;
  const double* flag = state + s->off.flag;
  double moved = largest_displacement(s, pos, flag, state + s->off.quat, radius, count_old);
  if (moved > 0.5 * s->skin) {
    if (build_list(s, pos, radius, flag, state + s->off.quat)) {
      mju_warning("%s: a particle's position is not finite at t = %g s", PLUGIN_NAME, d->time);
      s->have_list = 0;
      s->computed = 0;
      return -1;
    }
    state[H_REBUILDS] += 1;
    moved = 0;
    s->have_wall_mask = 0;
  }
  int use_masks = s->nwall <= 32;
  if (use_masks && (!s->have_wall_mask || moved + wall_displacement(s, d) > 0.5 * s->skin)) {
    build_wall_masks(s, m, d, pos, radius, flag);
  }
  return 0;
}

// this compute's inputs: the state's arrays, the banks of history (read the current one,
// write the other), the laws, the walls' body's velocity and origin
static void make_pass(Pass* pass, const Dem* s, const mjModel* m, const mjData* d, mjtNum* state) {
  int bank = state[H_BANK] != 0;
  *pass = (Pass){
      .s = s, .m = m, .d = d, .dt = m->opt.timestep,
      .pos = state + s->off.pos, .vel = state + s->off.vel, .omega = state + s->off.omega,
      .radius = state + s->off.radius, .flag = state + s->off.flag,
      .count_old = state + s->off.count[bank], .slots_old = state + s->off.slots[bank],
      .count_new = state + s->off.count[!bank], .slots_new = state + s->off.slots[!bank],
      .use_masks = s->nwall <= 32,
      .pp = make_law(s->pp_estar, s->pp_gstar, s->pp_beta, s->particle.friction, s->particle.rolling,
                     s->cap_spring_only, s->limit_force),
      .pw = make_law(s->pw_estar, s->pw_gstar, s->pw_beta, s->wall_mat.friction, s->wall_mat.rolling,
                     s->cap_spring_only, s->limit_force),
  };
  mj_objectVelocity(m, d, mjOBJ_XBODY, s->body, pass->body_vel, 0);  // (angular, linear) at xpos, world axes
  memcpy(pass->body_pos, d->xpos + 3 * s->body, sizeof(double) * 3);
}

// the threads' pair tallies, then the walls' blocks in order, into the header and the walls'
// normal forces; the particles' reaction on the walls into qfrc_passive where the body moves
static void store_tallies(const Dem* s, const mjModel* m, mjData* d, mjtNum* state, const Tally* tally,
                          const Pass* pass) {
  int threads = s->threads;
  Tally sum = {.wall_normal = state + s->off.wall_normal};
  for (int t = 0; t < threads; t++) add_tally(&sum, tally + t, s->nwall);
  for (int b = 0; threads > 1 && b < s->block0[threads]; b++) add_tally(&sum, s->block_tally + b, s->nwall);
  for (int a = 0; a < 3; a++) state[H_WALL_FORCE + a] = sum.reaction[a];
  state[H_OVERFLOW] += sum.overflow;
  state[H_MAX_OVERLAP] = sum.max_overlap;
  state[H_CONTACTS] = sum.contacts;
  if (m->body_dofnum[s->body] > 0 || m->body_weldid[s->body] != 0) {
    mj_applyFT(m, d, sum.reaction, sum.reaction + 3, pass->body_pos, s->body, d->qfrc_passive);
  }
}

void compute(const mjModel* m, mjData* d, int instance, int capability_bit) {
  (void)capability_bit;
  Dem* s = (Dem*)d->plugin_data[instance];
  if (!s) return;
  mjtNum* state = d->plugin_state + m->plugin_stateadr[instance];
  int bank = state[H_BANK] != 0;
  const double* count_old = state + s->off.count[bank];
  frame_gravity(s, m, d, state);
  if (!spheres_only(s)) place_members(s, state);  // clumps: where their spheres are now
  if (refresh_lists(s, m, d, state, count_old)) return;
  memset(state + s->off.wall_normal, 0, sizeof(double) * s->nwall);
  Pass pass;
  make_pass(&pass, s, m, d, state);
  Tally tally[MAX_THREADS];
  run_shares(s, &pass, state + s->off.contacts, state + s->off.count[!bank], state + s->off.flag, count_old, tally);
  store_tallies(s, m, d, state, tally, &pass);
  if (s->probe >= 0) probe_measure(s, m, d, state);
  s->computed = 1;
}
