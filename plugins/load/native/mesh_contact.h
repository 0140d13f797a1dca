// vibro.dem: a sphere's contacts with a mesh wall's faces, inline in the walls' pass (walls.c)
// so that the loop over a particle's walls keeps them in one body, as it does a box's. Two-sided:
// a sphere touching a face's inside takes no edge or corner contacts of that mesh, touches a
// shared edge or corner once, and keeps its spring as it slides from face to face. The meshes'
// triangles, cells and each particle's faces near it: mesh_walls.c.
#ifndef VIBRO_MESH_CONTACT_H
#define VIBRO_MESH_CONTACT_H

#include "contact.h"

#define MESH_TOUCHES 16  // contacts of one sphere with one mesh, at most

// the point c (world) in the frame of geom g
static inline void to_geom_frame(const mjData* d, int g, const double* c, double* local) {
  const double* gp = d->geom_xpos + 3 * g;
  const double* R = d->geom_xmat + 9 * g;  // columns: the geom's axes in the world
  double r[3] = {c[0] - gp[0], c[1] - gp[1], c[2] - gp[2]};
  for (int e = 0; e < 3; e++) local[e] = R[e] * r[0] + R[3 + e] * r[1] + R[6 + e] * r[2];
}

// the closest point `out` of triangle (a, b, c) to p; returns where it lies: 0 inside the face,
// 1 on an edge, 2 at a corner (Ericson, Real-Time Collision Detection, section 5.1.5)
static __attribute__((unused)) int closest_on_triangle(const double* p, const double* a, const double* b, const double* c,
                                                      double* out) {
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


// The tangential spring of sphere a's contact with face `now` of mesh wall w: its own of the
// last step, or, for a new contact, the one of a face of the same mesh it touched last step and
// has no contact with now (`touched`), within 30 deg of parallel to `now`, the most nearly
// parallel: a sphere that slides from one face onto the next keeps its spring, as a contact on
// one plane does. NULL if none.
static __attribute__((unused)) const double* mesh_history(const Pass* c, int i, int a, int w, const int* touched,
                                                         int ntouched, int now, int nm) {
  const Dem* s = c->s;
  const Mesh* me = s->mesh[w];
  int base = s->face_base[w];
  double own = wall_key(s, w, now, a, nm);
  int used = (int)c->count_old[i];
  const double* best = NULL;
  double closest = 0.8660254037844386;  // cos 30 deg
  for (int q = 0; q < used; q++) {
    const double* slot = c->slots_old + history_slot(s->n, i, q);
    double key = slot[0];
    if (key == own) return slot + 1;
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
      best = slot + 1;
    }
  }
  return best;
}

// the contacts of particle i's spheres with mesh wall w: its triangles near the particle at the
// last mask build, two-sided. A sphere touching a face's inside takes no edge or corner
// contacts of that mesh (on a flat or concave part they are the neighbours' of that face), and
// touches a shared edge or corner once.
DEM_INLINE void mesh_touch(const Pass* c, int i, int w, double* restrict force, double* restrict torque,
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

#endif  // VIBRO_MESH_CONTACT_H
