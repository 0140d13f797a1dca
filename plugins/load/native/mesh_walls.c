// vibro.dem: mesh walls, the colliding mesh geoms of the body: their triangles in the geom's
// frame on a grid of cells, each particle's faces within reach at the last mask build, and its
// contacts with them, two-sided (a shared edge or corner once, its spring kept from face to
// face as it slides).
#include "contact.h"

#define MESH_TOUCHES 16  // contacts of one sphere with one mesh, at most

// the point c (world) in the frame of geom g
static inline void to_geom_frame(const mjData* d, int g, const double* c, double* local) {
  const double* gp = d->geom_xpos + 3 * g;
  const double* R = d->geom_xmat + 9 * g;  // columns: the geom's axes in the world
  double r[3] = {c[0] - gp[0], c[1] - gp[1], c[2] - gp[2]};
  for (int e = 0; e < 3; e++) local[e] = R[e] * r[0] + R[3 + e] * r[1] + R[6 + e] * r[2];
}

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

// the closest point `out` of triangle (a, b, c) to p; returns where it lies: 0 inside the face,
// 1 on an edge, 2 at a corner (Ericson, Real-Time Collision Detection, section 5.1.5)
static int closest_on_triangle(const double* p, const double* a, const double* b, const double* c, double* out) {
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  for (int e = 0; e < 3; e++) {
    ab[e] = b[e] - a[e];
    ac[e] = c[e] - a[e];
    ap[e] = p[e] - a[e];
    bp[e] = p[e] - b[e];
    cp[e] = p[e] - c[e];
  }
  double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    memcpy(out, a, sizeof(double) * 3);
    return 2;
  }
  double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    memcpy(out, b, sizeof(double) * 3);
    return 2;
  }
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    for (int e = 0; e < 3; e++) out[e] = a[e] + v * ab[e];
    return 1;
  }
  double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    memcpy(out, c, sizeof(double) * 3);
    return 2;
  }
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double v = d2 / (d2 - d6);
    for (int e = 0; e < 3; e++) out[e] = a[e] + v * ac[e];
    return 1;
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    double v = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    for (int e = 0; e < 3; e++) out[e] = b[e] + v * (c[e] - b[e]);
    return 1;
  }
  double scale = 1 / (va + vb + vc), v = vb * scale, u = vc * scale;
  for (int e = 0; e < 3; e++) out[e] = a[e] + ab[e] * v + ac[e] * u;
  return 0;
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

// The tangential spring of sphere a's contact with face `now` of mesh wall w: its own of the
// last step, or, for a new contact, the one of a face of the same mesh it touched last step and
// has no contact with now (`touched`), within 30 deg of parallel to `now`, the most nearly
// parallel: a sphere that slides from one face onto the next keeps its spring, as a contact on
// one plane does. NULL if none.
static const double* mesh_history(const Pass* c, int i, int a, int w, const int* touched, int ntouched, int now,
                                  int nm) {
  const Dem* s = c->s;
  const Mesh* me = s->mesh[w];
  int base = s->face_base[w];
  double own = wall_key(s, w, now, a, nm);
  const double* mine = c->slots_old + 4 * (size_t)s->k * i;
  int used = (int)c->count_old[i];
  const double* best = NULL;
  double closest = 0.8660254037844386;  // cos 30 deg
  for (int q = 0; q < used; q++) {
    double key = mine[4 * q];
    if (key == own) return mine + 4 * q + 1;
    if (key > -2.0) continue;     // a particle partner
    double index = -2.0 - key;
    int member = (int)fmod(index, nm), global = (int)((index - member) / nm), f = global - base;
    if (member != a || f < 0 || f >= me->nface) continue;
    int still = 0;
    for (int u = 0; u < ntouched && !still; u++) still = touched[u] == f;
    if (still) continue;
    double along = dot3(me->normal + 3 * (size_t)f, me->normal + 3 * (size_t)now);
    if (fabs(along) > closest) {
      closest = fabs(along);
      best = mine + 4 * q + 1;
    }
  }
  return best;
}

// the contacts of particle i's spheres with mesh wall w: its triangles near the particle at the
// last mask build, two-sided. A sphere touching a face's inside takes no edge or corner
// contacts of that mesh (on a flat or concave part they are the neighbours' of that face), and
// touches a shared edge or corner once.
DEM_INLINE void mesh_touch_of(const Pass* c, int i, int w, double* restrict force, double* restrict torque,
                              double* restrict touching, Tally* tally, const int nm, const int spheres) {
  const Dem* s = c->s;
  const Mesh* me = s->mesh[w];
  int g = s->wall[w], base = s->face_base[w];
  const double* R = c->d->geom_xmat + 9 * g;  // columns: the geom's axes in the world
  const int *first = s->face_items + s->face_start[i], *last = s->face_items + s->face_start[i + 1];
  while (first < last && *first < base) first++;
  const double* xi = c->pos + 3 * i;
  double si = c->radius[i];
  for (int a = 0; a < nm; a++) {
    const double* ca = spheres ? xi : s->mpos + 3 * ((size_t)nm * i + a);
    double ra = spheres ? si : si * s->mem[a][3];
    double local[3];
    to_geom_frame(c->d, g, ca, local);
    int found = 0, on_face = 0, face[MESH_TOUCHES], where[MESH_TOUCHES];
    double point[MESH_TOUCHES][3], dist2[MESH_TOUCHES];
    for (const int* q = first; q < last && *q < base + me->nface; q++) {
      int t = *q - base;
      const double* v = me->tri + 9 * (size_t)t;
      double near[3];
      int kind = closest_on_triangle(local, v, v + 3, v + 6, near);
      double d[3] = {local[0] - near[0], local[1] - near[1], local[2] - near[2]}, d2 = dot3(d, d);
      if (d2 >= ra * ra) continue;
      if (found == MESH_TOUCHES) {
        tally->overflow += 1;
        break;
      }
      face[found] = t;
      where[found] = kind;
      dist2[found] = d2;
      memcpy(point[found], near, sizeof(near));
      on_face |= kind == 0;
      found++;
    }
    int kept[MESH_TOUCHES], nkept = 0;
    for (int k = 0; k < found; k++) {
      if (on_face && where[k] != 0) continue;
      int seen = 0;
      for (int u = 0; u < nkept && !seen; u++) {
        const double* other = point[kept[u]];
        double e0 = other[0] - point[k][0], e1 = other[1] - point[k][1], e2 = other[2] - point[k][2];
        seen = e0 * e0 + e1 * e1 + e2 * e2 <= 1e-24 * ra * ra;
      }
      if (!seen) kept[nkept++] = k;  // an edge or corner of two faces: one contact
    }
    int kept_face[MESH_TOUCHES];
    for (int u = 0; u < nkept; u++) kept_face[u] = face[kept[u]];
    for (int u = 0; u < nkept; u++) {
      int k = kept[u];
      double dist = sqrt(dist2[k]), nl[3];
      if (dist > 0) {
        for (int e = 0; e < 3; e++) nl[e] = (local[e] - point[k][e]) / dist;
      } else {  // the centre on the surface: the face's normal
        const double* v = me->tri + 9 * (size_t)face[k];
        double ab[3] = {v[3] - v[0], v[4] - v[1], v[5] - v[2]}, ac[3] = {v[6] - v[0], v[7] - v[1], v[8] - v[2]};
        cross3(nl, ab, ac);
        double len = sqrt(dot3(nl, nl));
        for (int e = 0; e < 3; e++) nl[e] /= len;
      }
      double nrm[3];
      for (int e = 0; e < 3; e++) nrm[e] = R[3 * e] * nl[0] + R[3 * e + 1] * nl[1] + R[3 * e + 2] * nl[2];
      const double* old = c->flag[i] == 3 ? NULL : mesh_history(c, i, a, w, kept_face, nkept, face[k], nm);
      wall_contact(c, i, w, face[k], a, ca, ra, nrm, dist, old, force, torque, touching, tally, nm, spheres);
    }
  }
}

void mesh_touch(const Pass* c, int i, int w, double* restrict force, double* restrict torque,
                double* restrict touching, Tally* tally, int nm, int spheres) {
  if (spheres) {
    mesh_touch_of(c, i, w, force, torque, touching, tally, 1, 1);
  } else {
    mesh_touch_of(c, i, w, force, torque, touching, tally, nm, 0);
  }
}
