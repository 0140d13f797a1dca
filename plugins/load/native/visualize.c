// vibro.dem: the viewer, one sphere per active particle's sphere, as many as the scene has
// room for (the viewer and mujoco.Renderer draw them).
#include "dem.h"

void visualize(const mjModel* m, mjData* d, const mjvOption* opt, mjvScene* scn, int instance) {
  (void)opt;
  Dem* s = (Dem*)d->plugin_data[instance];
  if (!s) return;
  const mjtNum* state = d->plugin_state + m->plugin_stateadr[instance];
  const double* pos = state + s->off.pos;
  const double* quat = state + s->off.quat;
  const double* radius = state + s->off.radius;
  const double* flag = state + s->off.flag;
  for (int i = 0; i < s->n && scn->ngeom < scn->maxgeom; i++) {
    if (flag[i] == 0) continue;
    double mat[9];
    mju_quat2Mat(mat, quat + 4 * i);
    for (int a = 0; a < s->nmem && scn->ngeom < scn->maxgeom; a++) {
      double r = radius[i] * s->mem[a][3], size[3] = {r, r, r};
      double o[3] = {radius[i] * s->mem[a][0], radius[i] * s->mem[a][1], radius[i] * s->mem[a][2]}, centre[3];
      mju_mulMatVec3(centre, mat, o);
      for (int e = 0; e < 3; e++) centre[e] += pos[3 * i + e];
      mjvGeom* g = scn->geoms + scn->ngeom++;
      mjv_initGeom(g, mjGEOM_SPHERE, size, centre, mat, s->color);
      g->category = mjCAT_DYNAMIC;
      g->objtype = mjOBJ_UNKNOWN;
      g->objid = -1;
    }
  }
}

