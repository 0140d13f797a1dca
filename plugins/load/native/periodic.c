// vibro.dem: the periodic boundary along one axis (config periodic = origin, axis, length,
// world frame), as LIGGGHTS's `boundary p`: a particle leaving the period re-enters at its other
// end (wrap, dem.h) and contacts see across the seam (min_image, the nearest image). Here: the
// period's frame from the config.
#include "dem.h"

// the period's origin, its orthonormal axes (the period's first) and length; none when the
// config has no periodic. -1 with a warning.
int read_periodic(Dem* s, const mjModel* m, int instance) {
  double period[7];
  int given = setting_vector(m, instance, S_PERIODIC, period);
  if (given <= 0) return given;
  if (!(period[6] > 0)) {
    setting_warning(m, instance, "config periodic: the length %g must be > 0 (%s)", period[6],
                    kSettings[S_PERIODIC].doc);
    return -1;
  }
  double* a = s->pbasis;
  double norm = sqrt(period[3] * period[3] + period[4] * period[4] + period[5] * period[5]);
  if (!(norm > 0)) {
    setting_warning(m, instance, "config periodic: the axis is zero");
    return -1;
  }
  for (int k = 0; k < 3; k++) {
    s->porigin[k] = period[k];
    a[k] = period[3 + k] / norm;
  }
  // two axes across the period's: b perpendicular to a, c = a x b
  double helper[3] = {fabs(a[0]) < 0.9 ? 1.0 : 0.0, fabs(a[0]) < 0.9 ? 0.0 : 1.0, 0.0};
  double* b = s->pbasis + 3;
  double along = helper[0] * a[0] + helper[1] * a[1] + helper[2] * a[2];
  for (int k = 0; k < 3; k++) b[k] = helper[k] - along * a[k];
  double bn = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  for (int k = 0; k < 3; k++) b[k] /= bn;
  double* c = s->pbasis + 6;
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
  s->plen = period[6];
  s->periodic = 1;
  return 0;
}
