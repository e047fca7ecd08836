/// @file geom.h
/// Planar geometry by value: vectors, poses, convex polygons.
///
/// Conventions (see DESIGN.md): SI units, angles counter-clockwise positive,
/// world frame x to the right and y up in the support plane. The 2-D cross
/// product a x b is the scalar a.x*b.y - a.y*b.x.
#ifndef WHAM_GEOM_H
#define WHAM_GEOM_H

#include <math.h>
#include <stdbool.h>

#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// pi, spelled out so that the header needs no feature-test macro.
#define WHAM_PI 3.14159265358979323846

/// Largest number of vertices of one polygon.
#define WHAM_MAX_VERTS 16

/// A point or a vector in the plane [m].
typedef struct wham_vec2 {
  double x; ///< [m]
  double y; ///< [m]
} wham_vec2;

/// A rigid pose in the plane: translation [m] and rotation [rad].
typedef struct wham_pose {
  double x;   ///< [m]
  double y;   ///< [m]
  double phi; ///< [rad], counter-clockwise
} wham_pose;

/// A convex polygon, vertices counter-clockwise. Edge i runs from v[i] to
/// v[(i+1) % n]. A plain value: copy it freely.
typedef struct wham_polygon {
  int n;                        ///< number of vertices, 3..WHAM_MAX_VERTS
  wham_vec2 v[WHAM_MAX_VERTS];  ///< vertices [m]
} wham_polygon;

/// The vector (x, y).
static inline wham_vec2 wham_v2(double x, double y) { wham_vec2 r = {x, y}; return r; }
/// a + b.
static inline wham_vec2 wham_add(wham_vec2 a, wham_vec2 b) { return wham_v2(a.x + b.x, a.y + b.y); }
/// a - b.
static inline wham_vec2 wham_sub(wham_vec2 a, wham_vec2 b) { return wham_v2(a.x - b.x, a.y - b.y); }
/// s a.
static inline wham_vec2 wham_scale(double s, wham_vec2 a) { return wham_v2(s * a.x, s * a.y); }
/// The dot product a . b.
static inline double wham_dot(wham_vec2 a, wham_vec2 b) { return a.x * b.x + a.y * b.y; }
/// Scalar 2-D cross product a x b.
static inline double wham_cross(wham_vec2 a, wham_vec2 b) { return a.x * b.y - a.y * b.x; }
/// The vector turned by +90 degrees: (-a.y, a.x) (equals z x a).
static inline wham_vec2 wham_perp(wham_vec2 a) { return wham_v2(-a.y, a.x); }
/// The Euclidean length |a|.
static inline double wham_norm(wham_vec2 a) { return sqrt(a.x * a.x + a.y * a.y); }
/// a / |a|; the zero vector stays zero.
static inline wham_vec2 wham_normalize(wham_vec2 a) {
  double n = wham_norm(a);
  return n > 0.0 ? wham_scale(1.0 / n, a) : a;
}
/// Rotate a by angle phi [rad].
static inline wham_vec2 wham_rotate(double phi, wham_vec2 a) {
  double c = cos(phi), s = sin(phi);
  return wham_v2(c * a.x - s * a.y, s * a.x + c * a.y);
}
/// Map a point from the frame of pose p into the world.
static inline wham_vec2 wham_pose_apply(wham_pose p, wham_vec2 a) {
  return wham_add(wham_v2(p.x, p.y), wham_rotate(p.phi, a));
}
/// Map a world point into the frame of pose p.
static inline wham_vec2 wham_pose_inverse_apply(wham_pose p, wham_vec2 a) {
  return wham_rotate(-p.phi, wham_sub(a, wham_v2(p.x, p.y)));
}
/// Wrap an angle into (-pi, pi].
static inline double wham_wrap_angle(double a) {
  a = fmod(a + WHAM_PI, 2.0 * WHAM_PI);
  if (a <= 0.0) a += 2.0 * WHAM_PI;
  return a - WHAM_PI;
}

/// Signed area [m^2]; positive for a counter-clockwise polygon.
double wham_polygon_area(const wham_polygon *p);
/// Centroid of the polygon's area [m].
wham_vec2 wham_polygon_centroid(const wham_polygon *p);
/// Moment of inertia about the centroid of a uniform lamina of the given
/// mass [kg] in the shape of the polygon [kg m^2].
double wham_polygon_inertia(const wham_polygon *p, double mass);
/// Moment of inertia of the same lamina about an arbitrary point [kg m^2].
double wham_polygon_inertia_about(const wham_polygon *p, double mass, wham_vec2 point);

/// Why a polygon is refused by wham_polygon_check.
typedef enum wham_polygon_defect {
  WHAM_POLYGON_OK = 0,        ///< no defect
  WHAM_POLYGON_TOO_FEW,       ///< fewer than 3 vertices
  WHAM_POLYGON_TOO_MANY,      ///< more than WHAM_MAX_VERTS vertices
  WHAM_POLYGON_NOT_FINITE,    ///< a coordinate is NaN or infinite
  WHAM_POLYGON_DEGENERATE,    ///< zero area, a repeated vertex or a zero-length edge
  WHAM_POLYGON_CLOCKWISE,     ///< vertices run clockwise
  WHAM_POLYGON_NOT_CONVEX     ///< a reflex or collinear-turning vertex
} wham_polygon_defect;

/// Check that a polygon is finite, convex, counter-clockwise and not
/// degenerate (vertex turns must be strictly left, beyond a relative tolerance).
wham_polygon_defect wham_polygon_check(const wham_polygon *p);
/// A message for a defect ("the polygon is clockwise", ...).
const char *wham_polygon_defect_str(wham_polygon_defect d);

/// The polygon with every vertex mapped by pose (a world copy of a body).
wham_polygon wham_polygon_transform(const wham_polygon *p, wham_pose pose);
/// The polygon translated by d [m] (by minus its centroid, for instance, to put it about its centroid).
wham_polygon wham_polygon_translate(const wham_polygon *p, wham_vec2 d);

/// Penetration depth of two convex polygons by the separating axis test:
/// the smallest overlap over the edge normals of both, positive when they
/// overlap, zero or negative (the separation) when they do not [m].
double wham_polygon_penetration(const wham_polygon *a, const wham_polygon *b);

/// Outward unit normal of edge i (0 <= i < p->n) of a counter-clockwise polygon.
static inline wham_vec2 wham_polygon_edge_normal(const wham_polygon *p, int i) {
  wham_vec2 e = wham_sub(p->v[(i + 1) % p->n], p->v[i]);
  return wham_normalize(wham_v2(e.y, -e.x));
}

#ifdef __cplusplus
}
#endif
#endif
