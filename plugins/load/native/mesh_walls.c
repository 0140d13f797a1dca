// vibro.dem: mesh walls, the colliding mesh geoms of the body: their triangles in the geom's
// frame on a grid of cells, and each particle's faces within reach at the last mask build. A
// sphere's contacts with them: mesh_contact.h.
#include "mesh_contact.h"

static void free_mesh(Mesh* me) {
  if (!me) return;
  free(me->tri);
  free(me->box);
  free(me->normal);
  free(me->start);
  free(me->items);
  free(me);
}

// the faces with an area of mesh `id`, their bounding boxes and normals; lo, hi: the bounding
// box of them all
static void read_faces(Mesh* me, const mjModel* m, int id, double* lo, double* hi) {
  int nface = m->mesh_facenum[id], fadr = m->mesh_faceadr[id], vadr = m->mesh_vertadr[id];
  for (int f = 0; f < nface; f++) {
    double* v = me->tri + 9 * me->nface;
    for (int k = 0; k < 3; k++) {
      int vert = m->mesh_face[3 * (fadr + f) + k];
      for (int a = 0; a < 3; a++) v[3 * k + a] = m->mesh_vert[3 * (vadr + vert) + a];
    }
    double ab[3] = {v[3] - v[0], v[4] - v[1], v[5] - v[2]}, ac[3] = {v[6] - v[0], v[7] - v[1], v[8] - v[2]}, n[3];
    cross3(n, ab, ac);
    double area = sqrt(dot3(n, n));
    if (!(area > 0)) continue;  // no area: no contact
    for (int a = 0; a < 3; a++) me->normal[3 * me->nface + a] = n[a] / area;
    double* b = me->box + 6 * me->nface;
    for (int a = 0; a < 3; a++) {
      b[a] = fmin(v[a], fmin(v[3 + a], v[6 + a]));
      b[3 + a] = fmax(v[a], fmax(v[3 + a], v[6 + a]));
      lo[a] = fmin(lo[a], b[a]);
      hi[a] = fmax(hi[a], b[3 + a]);
    }
    me->nface++;
  }
}

// the faces binned on a grid of cells of side about `cell` over lo..hi (CSR: start, items);
// -1 without memory
static int bin_faces(Mesh* me, const double* lo, const double* hi, double cell) {
  long total;
  for (;;) {
    total = 1;
    for (int a = 0; a < 3; a++) {
      me->dims[a] = (long)floor((hi[a] - lo[a]) / cell) + 1;
      total *= me->dims[a];
    }
    if (total <= 4L * me->nface + 64) break;
    cell *= 1.5;
  }
  memcpy(me->lo, lo, sizeof(double) * 3);
  me->cell = cell;
  me->start = calloc(total + 1, sizeof(int));
  if (!me->start) return -1;
  for (int pass = 0; pass < 2; pass++) {  // count the faces of each cell, then list them
    int* cursor = pass ? malloc(sizeof(int) * total) : NULL;
    if (pass && !cursor) return -1;
    if (pass) memcpy(cursor, me->start, sizeof(int) * total);
    for (int f = 0; f < me->nface; f++) {
      const double* b = me->box + 6 * f;
      long c0[3], c1[3];
      for (int a = 0; a < 3; a++) {
        c0[a] = (long)((b[a] - lo[a]) / cell);
        c1[a] = (long)((b[3 + a] - lo[a]) / cell);
        if (c1[a] >= me->dims[a]) c1[a] = me->dims[a] - 1;
      }
      for (long z = c0[2]; z <= c1[2]; z++)
        for (long y = c0[1]; y <= c1[1]; y++)
          for (long x = c0[0]; x <= c1[0]; x++) {
            long id = (z * me->dims[1] + y) * me->dims[0] + x;
            if (pass) me->items[cursor[id]++] = f;
            else me->start[id + 1]++;
          }
    }
    if (!pass) {
      for (long id = 0; id < total; id++) me->start[id + 1] += me->start[id];
      me->items = malloc(sizeof(int) * (me->start[total] ? me->start[total] : 1));
      if (!me->items) return -1;
    }
    free(cursor);
  }
  return 0;
}

// the triangles of mesh geom g in its frame, binned on a grid of cells of side about `cell`
static Mesh* build_mesh(const mjModel* m, int g, double cell) {
  int id = m->geom_dataid[g];
  if (id < 0) return NULL;
  Mesh* me = calloc(1, sizeof(Mesh));
  if (!me) return NULL;
  int nface = m->mesh_facenum[id];
  me->tri = malloc(sizeof(double) * 9 * (nface ? nface : 1));
  me->box = malloc(sizeof(double) * 6 * (nface ? nface : 1));
  me->normal = malloc(sizeof(double) * 3 * (nface ? nface : 1));
  if (!me->tri || !me->box || !me->normal) goto fail;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  read_faces(me, m, id, lo, hi);
  if (!me->nface) return me;
  if (bin_faces(me, lo, hi, cell)) goto fail;
  return me;
fail:
  free_mesh(me);
  return NULL;
}

// Each wall's first face number, and the mesh walls' triangles (cells of twice a particle's
// reach); -1 with a warning for a mesh without data, or with more than 32 walls on the body
int prepare_meshes(Dem* s, const mjModel* m) {
  s->face_base = zalloc((size_t)s->nwall, sizeof(int));
  s->mesh = zalloc((size_t)s->nwall, sizeof(Mesh*));
  if (!s->face_base || !s->mesh) return -1;
  for (int w = 0, faces = 0; w < s->nwall; w++) {
    s->face_base[w] = faces;
    if (m->geom_type[s->wall[w]] != mjGEOM_MESH) {
      faces += 1;
      continue;
    }
    double reach = s->radius * (1 + s->spread) * s->bound + s->skin;
    s->mesh[w] = build_mesh(m, s->wall[w], 2 * reach);
    if (!s->mesh[w]) {
      const char* name = mj_id2name(m, mjOBJ_GEOM, s->wall[w]);
      mju_warning("%s: mesh geom %s (id %d) of the walls has no mesh data, or no memory for it", PLUGIN_NAME,
                  name ? name : "(unnamed)", s->wall[w]);
      return -1;
    }
    s->have_mesh = 1;
    faces += s->mesh[w]->nface;
  }
  if (s->have_mesh && s->nwall > 32) {
    const char* name = mj_id2name(m, mjOBJ_BODY, s->body);
    mju_warning("%s: body %s has %d colliding walls with a mesh among them: mesh walls need 32 walls at most "
                "(make the others contype=\"0\" conaffinity=\"0\", or join them into the mesh)", PLUGIN_NAME,
                name ? name : "(unnamed)", s->nwall);
    return -1;
  }
  return 0;
}

void release_meshes(Dem* s) {
  for (int w = 0; s->mesh && w < s->nwall; w++) free_mesh(s->mesh[w]);
  free(s->mesh);
  free(s->face_base);
  free(s->face_start);
  free(s->face_items);
}

// the faces of mesh `me` within `reach` of the point x (the geom's frame), ascending, written to
// out (at most `room`); returns how many there are (past `room`, repeats may count twice: ask
// again with room for that many)
static int mesh_near(const Mesh* me, const double* x, double reach, int* out, int room) {
  if (!me->nface) return 0;
  long c0[3], c1[3];
  for (int a = 0; a < 3; a++) {
    double lo = (x[a] - reach - me->lo[a]) / me->cell, hi = (x[a] + reach - me->lo[a]) / me->cell;
    if (hi < 0 || lo >= me->dims[a]) return 0;
    c0[a] = lo < 0 ? 0 : (long)lo;
    c1[a] = hi >= me->dims[a] ? me->dims[a] - 1 : (long)hi;
  }
  int count = 0;
  for (long z = c0[2]; z <= c1[2]; z++)
    for (long y = c0[1]; y <= c1[1]; y++)
      for (long xc = c0[0]; xc <= c1[0]; xc++) {
        long id = (z * me->dims[1] + y) * me->dims[0] + xc;
        for (int q = me->start[id]; q < me->start[id + 1]; q++) {
          int f = me->items[q];
          const double* b = me->box + 6 * f;
          if (x[0] < b[0] - reach || x[0] > b[3] + reach || x[1] < b[1] - reach || x[1] > b[4] + reach ||
              x[2] < b[2] - reach || x[2] > b[5] + reach) {
            continue;
          }
          const double* v = me->tri + 9 * (size_t)f;
          double near[3];
          closest_on_triangle(x, v, v + 3, v + 6, near);
          double d[3] = {x[0] - near[0], x[1] - near[1], x[2] - near[2]};
          if (dot3(d, d) >= reach * reach) continue;
          int at = count < room ? count : room, dup = 0;
          while (at > 0 && out[at - 1] >= f) {  // insert in order, once
            if (out[at - 1] == f) {
              dup = 1;
              break;
            }
            at--;
          }
          if (dup) continue;
          if (count < room) {
            memmove(out + at + 1, out + at, sizeof(int) * (count - at));
            out[at] = f;
          }
          count++;
        }
      }
  return count;
}

// per particle, the faces of its mesh walls within radius + skin, ascending (global numbers)
int build_face_lists(Dem* s, const mjModel* m, const mjData* d, const double* pos, const double* radius,
                     const double* flag) {
  s->face_start[0] = 0;
  for (int i = 0; i < s->n; i++) {
    int at = s->face_start[i];
    if (flag[i] != 0) {
      for (uint32_t bits = s->wall_mask[i]; bits; bits &= bits - 1) {
        int w = __builtin_ctz(bits);
        if (!s->mesh[w]) continue;
        double local[3], reach = radius[i] * s->bound + s->skin;
        to_geom_frame(d, s->wall[w], pos + 3 * i, local);
        int found = mesh_near(s->mesh[w], local, reach, s->face_items + at, s->face_cap - at);
        if (at + found > s->face_cap) {  // grown, and asked again
          int cap = 2 * (at + found) + 64;
          int* grown = realloc(s->face_items, sizeof(int) * cap);
          if (!grown) return -1;
          s->face_items = grown;
          s->face_cap = cap;
          found = mesh_near(s->mesh[w], local, reach, s->face_items + at, s->face_cap - at);
        }
        for (int q = 0; q < found; q++) s->face_items[at++] += s->face_base[w];
      }
    }
    s->face_start[i + 1] = at;
  }
  return 0;
}
