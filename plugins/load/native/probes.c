// vibro.dem: the transport probes (config probe_geom, probe), computed in the step: in the
// frame of the probe box's top face (the trough bottom, x from its inlet end), the mean
// velocity along the trough, the particles outside it, the mass through a section, the
// particle-steps in flight and the passes through the periodic boundary (header probe_*), and
// each particle's bookkeeping for them (along, travel, last_touch, rise, touch_height).
#include "dem.h"

// the probes' geom and figures from the config (none without probe_geom); -1 with a warning
int read_probes(Dem* s, const mjModel* m, int instance) {
  s->probe = -1;
  const char* geom = setting_text(m, instance, S_PROBE_GEOM);
  if (!geom[0]) return 0;
  s->probe = mj_name2id(m, mjOBJ_GEOM, geom);
  if (s->probe < 0 || m->geom_type[s->probe] != mjGEOM_BOX) {
    setting_warning(m, instance, "config probe_geom=%s must name a box geom (the trough bottom)", geom);
    return -1;
  }
  double values[5];
  if (setting_vector(m, instance, S_PROBE, values) < 0) return -1;
  s->section = values[0];
  s->fell_off = values[1];
  s->touch_steps = values[2];
  s->flight_rise = values[3];
  s->behind = values[4];
  return 0;
}

// The probes' figures of this step in the trough frame (the probe box's top face, x from its
// inlet end): the mean velocity along the trough relative to it and the particles outside it go
// to the header; each particle's position along it and height wait in scratch for `advance`.
void probe_measure(Dem* s, const mjModel* m, const mjData* d, mjtNum* state) {
  int n = s->n, g = s->probe;
  const double *pos = state + s->off.pos, *vel = state + s->off.vel, *flag = state + s->off.flag,
               *radius = state + s->off.radius;
  const double* R = d->geom_xmat + 9 * g;
  const double* h = m->geom_size + 3 * g;
  const double* c = d->geom_xpos + 3 * g;
  double origin[3], gvel[6];
  for (int a = 0; a < 3; a++) origin[a] = c[a] - R[3 * a] * h[0] + R[3 * a + 2] * h[2];
  mj_objectVelocity(m, d, mjOBJ_GEOM, g, gvel, 0);  // (angular, linear) at the box's centre
  double length = 2 * h[0], width = 2 * h[1];
  double sum = 0, outside = 0;
  int live = 0;
  for (int i = 0; i < n; i++) {
    if (flag[i] == 0) continue;
    const double* p = pos + 3 * i;
    double r[3] = {p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]};
    double x = R[0] * r[0] + R[3] * r[1] + R[6] * r[2];
    double y = R[1] * r[0] + R[4] * r[1] + R[7] * r[2];
    double z = R[2] * r[0] + R[5] * r[1] + R[8] * r[2];
    double arm[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]}, spin[3];
    cross3(spin, gvel, arm);
    double v[3] = {vel[3 * i] - gvel[3] - spin[0], vel[3 * i + 1] - gvel[4] - spin[1],
                   vel[3 * i + 2] - gvel[5] - spin[2]};
    sum += R[0] * v[0] + R[3] * v[1] + R[6] * v[2];
    live++;
    s->p_along[i] = x;
    s->p_height[i] = z;
    double top = radius[i];
    if (x > length + top || (s->behind && x < -top) || z < -s->fell_off || fabs(y) > width / 2 + s->fell_off) {
      outside += 1;
    }
  }
  state[H_PROBE_VELOCITY] = live ? sum / live : 0.0;
  state[H_PROBE_OUTSIDE] = outside;
}

// The probes' bookkeeping, once a step (in `advance`, before the particles move): mass through
// the section, flights ended by a contact of this step, each particle's last position.
void probe_count(Dem* s, mjtNum* state) {
  int n = s->n;
  const double *flag = state + s->off.flag, *radius = state + s->off.radius, *contacts = state + s->off.contacts;
  double *along = state + s->off.along, *last = state + s->off.last_touch, *rise = state + s->off.rise,
         *touch_height = state + s->off.touch_height;
  double step = state[H_STEPS], passed = 0, flight = 0;
  for (int i = 0; i < n; i++) {
    if (flag[i] == 0) continue;
    double x = s->p_along[i], z = s->p_height[i];
    if ((along[i] < s->section) != (x < s->section)) {
      double mass = mass_of(s, radius[i]);
      passed += x > along[i] ? mass : -mass;
    }
    along[i] = x;
    if (z - touch_height[i] > rise[i]) rise[i] = z - touch_height[i];
    if (contacts[i] > 0) {  // landed, or still touching
      double gap = step - last[i];
      if (gap > s->touch_steps && rise[i] > s->flight_rise * radius[i]) flight += gap;
      last[i] = step + 1;
      rise[i] = 0;
      touch_height[i] = z;
    }
  }
  state[H_PROBE_PASSED] += passed;
  state[H_PROBE_FLIGHT] += flight;
}
