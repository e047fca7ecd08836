#include "wham/geom.h"

#include <float.h>

double wham_polygon_area(const wham_polygon *p) {
  double a = 0.0;
  for (int i = 0; i < p->n; i++) a += wham_cross(p->v[i], p->v[(i + 1) % p->n]);
  return 0.5 * a;
}

/* Triangle fan about v[0]: exact for any simple polygon and well conditioned
 * when the polygon sits far from the origin. */
wham_vec2 wham_polygon_centroid(const wham_polygon *p) {
  wham_vec2 o = p->v[0], c = wham_v2(0.0, 0.0);
  double area = 0.0;
  for (int i = 1; i + 1 < p->n; i++) {
    wham_vec2 a = wham_sub(p->v[i], o), b = wham_sub(p->v[i + 1], o);
    double t = 0.5 * wham_cross(a, b);
    area += t;
    c = wham_add(c, wham_scale(t / 3.0, wham_add(a, b)));
  }
  if (area == 0.0) return o;
  return wham_add(o, wham_scale(1.0 / area, c));
}

double wham_polygon_inertia_about(const wham_polygon *p, double mass, wham_vec2 q) {
  /* Second moment of area about q: sum over fan triangles (q, v_i, v_i+1) of
   * cross(a,b)/12 * (a.a + a.b + b.b). */
  double j = 0.0, area = 0.0;
  for (int i = 0; i < p->n; i++) {
    wham_vec2 a = wham_sub(p->v[i], q), b = wham_sub(p->v[(i + 1) % p->n], q);
    double cr = wham_cross(a, b);
    area += 0.5 * cr;
    j += cr * (wham_dot(a, a) + wham_dot(a, b) + wham_dot(b, b)) / 12.0;
  }
  if (area == 0.0) return 0.0;
  return mass * j / area;
}

double wham_polygon_inertia(const wham_polygon *p, double mass) {
  return wham_polygon_inertia_about(p, mass, wham_polygon_centroid(p));
}

wham_polygon_defect wham_polygon_check(const wham_polygon *p) {
  if (p->n < 3) return WHAM_POLYGON_TOO_FEW;
  if (p->n > WHAM_MAX_VERTS) return WHAM_POLYGON_TOO_MANY;
  double scale = 0.0;
  for (int i = 0; i < p->n; i++) {
    if (!isfinite(p->v[i].x) || !isfinite(p->v[i].y)) return WHAM_POLYGON_NOT_FINITE;
  }
  for (int i = 0; i < p->n; i++) {
    double l = wham_norm(wham_sub(p->v[(i + 1) % p->n], p->v[i]));
    if (l > scale) scale = l;
  }
  if (scale == 0.0) return WHAM_POLYGON_DEGENERATE;
  double area = wham_polygon_area(p);
  if (fabs(area) <= 1e-12 * scale * scale) return WHAM_POLYGON_DEGENERATE;
  if (area < 0.0) return WHAM_POLYGON_CLOCKWISE;
  for (int i = 0; i < p->n; i++) {
    wham_vec2 a = p->v[i], b = p->v[(i + 1) % p->n], c = p->v[(i + 2) % p->n];
    wham_vec2 e1 = wham_sub(b, a), e2 = wham_sub(c, b);
    double l1 = wham_norm(e1), l2 = wham_norm(e2);
    if (l1 <= 1e-9 * scale || l2 <= 1e-9 * scale) return WHAM_POLYGON_DEGENERATE;
    /* sine of the turn at b must be clearly positive */
    if (wham_cross(e1, e2) / (l1 * l2) <= 1e-9) return WHAM_POLYGON_NOT_CONVEX;
  }
  /* A star polygon turns left at every vertex yet winds twice: the turning
   * angles of a convex polygon add up to exactly 2 pi. */
  double turn = 0.0;
  for (int i = 0; i < p->n; i++) {
    wham_vec2 e1 = wham_sub(p->v[(i + 1) % p->n], p->v[i]);
    wham_vec2 e2 = wham_sub(p->v[(i + 2) % p->n], p->v[(i + 1) % p->n]);
    turn += atan2(wham_cross(e1, e2), wham_dot(e1, e2));
  }
  if (fabs(turn - 2.0 * WHAM_PI) > 1e-6) return WHAM_POLYGON_NOT_CONVEX;
  return WHAM_POLYGON_OK;
}

const char *wham_polygon_defect_str(wham_polygon_defect d) {
  switch (d) {
    case WHAM_POLYGON_OK: return "ok";
    case WHAM_POLYGON_TOO_FEW: return "a polygon needs at least 3 vertices";
    case WHAM_POLYGON_TOO_MANY: return "the polygon has more vertices than wham supports (16)";
    case WHAM_POLYGON_NOT_FINITE: return "a vertex coordinate is not a finite number";
    case WHAM_POLYGON_DEGENERATE: return "the polygon is degenerate (zero area or a repeated vertex)";
    case WHAM_POLYGON_CLOCKWISE: return "the polygon runs clockwise; vertices must be counter-clockwise";
    case WHAM_POLYGON_NOT_CONVEX: return "the polygon is not convex";
  }
  return "unknown polygon defect";
}

wham_polygon wham_polygon_transform(const wham_polygon *p, wham_pose pose) {
  wham_polygon r = *p;
  for (int i = 0; i < p->n; i++) r.v[i] = wham_pose_apply(pose, p->v[i]);
  return r;
}

wham_polygon wham_polygon_translate(const wham_polygon *p, wham_vec2 d) {
  wham_polygon r = *p;
  for (int i = 0; i < p->n; i++) r.v[i] = wham_add(p->v[i], d);
  return r;
}

/* Overlap of a and b along the outward normals of a's edges; the smallest
 * one bounds the penetration depth from a's side. */
static double axis_overlap(const wham_polygon *a, const wham_polygon *b) {
  double best = DBL_MAX;
  for (int i = 0; i < a->n; i++) {
    wham_vec2 nrm = wham_polygon_edge_normal(a, i);
    double amax = wham_dot(nrm, a->v[i]);
    double bmin = DBL_MAX;
    for (int j = 0; j < b->n; j++) {
      double d = wham_dot(nrm, b->v[j]);
      if (d < bmin) bmin = d;
    }
    double ov = amax - bmin;
    if (ov < best) best = ov;
  }
  return best;
}

double wham_polygon_penetration(const wham_polygon *a, const wham_polygon *b) {
  double ab = axis_overlap(a, b), ba = axis_overlap(b, a);
  return ab < ba ? ab : ba;
}
