// vibro.dem: the MuJoCo engine plugin. A plugin with the passive capability, attached to the
// body whose colliding geoms are the walls (the trough):
//
//   <extension><plugin plugin="vibro.dem"><instance name="load">
//     <config key="count" value="1000"/> ...
//   </instance></plugin></extension>
//   <body name="trough"> <plugin instance="load"/> <geom type="box" .../> </body>
//
// Its config keys are the schema's settings (plugins/load/engine_schema.py; kAttributes in the
// generated engine_schema.h), its state the schema's layout (README.md in this folder). The
// plugin data (Dem) is scratch, rebuilt from the state when needed.
#include "dem.h"

static int init(const mjModel* m, mjData* d, int instance) {
  Dem* s = configure(m, instance);
  if (!s) return -1;
  d->plugin_data[instance] = (uintptr_t)s;
  huge_pages(d->plugin_state + m->plugin_stateadr[instance], sizeof(mjtNum) * m->plugin_statenum[instance]);
  return 0;
}

static void destroy(mjData* d, int instance) {
  release((Dem*)d->plugin_data[instance]);
  d->plugin_data[instance] = 0;
}

static void copy(mjData* dest, const mjModel* m, const mjData* src, int instance) {
  // plugin data is rebuilt from the state: a fresh one for the copy
  (void)src;
  destroy(dest, instance);
  init(m, dest, instance);
}

// the starting bed (bed.c), every counter and history at zero, the lists to be built
static void reset(const mjModel* m, mjtNum* state, void* data, int instance) {
  Dem* s = (Dem*)data;
  (void)instance;
  if (!s) return;
  memset(state, 0, sizeof(mjtNum) * s->off.total);
  state[H_VERSION] = mjVERSION_HEADER;
  reset_bed(s, m, state);
  s->have_list = 0;
  s->have_wall_mask = 0;
  s->computed = 0;
}

static int nstate(const mjModel* m, int instance) { return state_size(m, instance); }

mjPLUGIN_LIB_INIT(vibro_dem) {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = PLUGIN_NAME;
  plugin.capabilityflags = mjPLUGIN_PASSIVE;
  plugin.nattribute = NSETTING;
  plugin.attributes = kAttributes;
  plugin.nstate = nstate;
  plugin.init = init;
  plugin.destroy = destroy;
  plugin.copy = copy;
  plugin.reset = reset;
  plugin.compute = compute;
  plugin.advance = advance;
  plugin.visualize = visualize;
  mjp_registerPlugin(&plugin);
}
