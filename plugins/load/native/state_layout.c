// vibro.dem: the size and layout of an instance's state (mjData.plugin_state, so that
// mj_copyData and mj_getState carry it), from the schema (engine_schema.h: state_layout), and
// the library's own report of them for the Python side.
#include "dem.h"

// the particles and history slots of an instance (its config count and max_contacts); -1 with
// a warning
int read_count(const mjModel* m, int instance, int* n, int* k) {
  return setting_int(m, instance, S_COUNT, n) || setting_int(m, instance, S_MAX_CONTACTS, k) ? -1 : 0;
}

int attached_body(const mjModel* m, int instance) {
  for (int b = 0; b < m->nbody; b++) {
    if (m->body_plugin[b] == instance) return b;
  }
  return -1;
}

// the body's colliding boxes, planes and meshes (the walls), into out when given; their number
int count_walls(const mjModel* m, int body, int* out) {
  int count = 0;
  for (int g = m->body_geomadr[body]; g < m->body_geomadr[body] + m->body_geomnum[body]; g++) {
    if (!(m->geom_contype[g] || m->geom_conaffinity[g])) continue;
    int type = m->geom_type[g];
    if (type != mjGEOM_BOX && type != mjGEOM_PLANE && type != mjGEOM_MESH) continue;
    if (out) out[count] = g;
    count++;
  }
  return count;
}

// the state's size (the plugin's nstate callback, at compile time); 0 for a config it refuses
int state_size(const mjModel* m, int instance) {
  int n, k;
  if (read_count(m, instance, &n, &k)) return 0;
  int body = attached_body(m, instance);
  int nwall = body >= 0 ? count_walls(m, body, NULL) : 0;
  return state_layout(n, k, nwall).total;
}

// The layout of the state, for the Python side: the offsets of the schema's blocks (header,
// wall_normal, pos, ..., count0, slots0, count1, slots1) for n particles, k slots each and
// nwall walls, then the state's size (STATE_BLOCKS + 1 numbers); returns the mjVERSION_HEADER
// the engine was compiled against.
DEM_EXPORT int vibro_dem_layout(int n, int k, int nwall, int* out) {
  StateLayout o = state_layout(n, k, nwall);
  state_offsets(&o, out);
  return mjVERSION_HEADER;
}

// the digest of the schema the engine was built from (engine_schema.digest() in Python)
DEM_EXPORT const char* vibro_dem_schema_digest(void) { return VIBRO_SCHEMA_DIGEST; }
