/// @file contact.h
/// Contacts between the object and the hand's bodies (palm polygons, left
/// and right links), and the matrices G_n, G_t, J_n, J_t of eqs. (1)-(2).
///
/// Conventions (DESIGN.md): a contact normal n points into the object, its
/// tangent is t = (-n.y, n.x). For a contact at point r, column i of G_n is
/// (n, (r-c) x n) and of G_t is (t, (r-c) x t), c the object centroid; row i
/// of J_n holds (r-p) x n in the column of the finger whose joint is at p
/// (zero for the palm and for the other finger), likewise J_t with t. Then
/// the rate of the gap is G_n^T x_O' - J_n theta' and the sliding velocity
/// of the object relative to the body is v_t = G_t^T x_O' - J_t theta'.
#ifndef WHAM_CONTACT_H
#define WHAM_CONTACT_H

#include <stdbool.h>

#include "wham/geom.h"
#include "wham/scene.h"
#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Largest number of contacts one search returns.
#define WHAM_MAX_CONTACTS 32

/// The body of the hand a contact is on.
typedef enum wham_body {
  WHAM_BODY_PALM = 0,   ///< a palm polygon (fixed)
  WHAM_BODY_LEFT = 1,   ///< the left finger's link
  WHAM_BODY_RIGHT = 2   ///< the right finger's link
} wham_body;

/// Which side owns the vertex: the paper's type B (object vertex on a body
/// edge) and type A (body vertex on an object edge).
typedef enum wham_contact_kind {
  WHAM_CONTACT_OBJECT_VERTEX = 0, ///< object vertex on a body edge (type B)
  WHAM_CONTACT_BODY_VERTEX = 1    ///< body vertex on an object edge (type A)
} wham_contact_kind;

/// One point contact.
typedef struct wham_contact {
  wham_body body;          ///< palm, left or right
  int body_index;          ///< which palm polygon (0 for a finger)
  wham_contact_kind kind;  ///< which side owns the vertex
  int object_feature;      ///< object vertex (OBJECT_VERTEX) or object edge (BODY_VERTEX) index
  int body_feature;        ///< body edge (OBJECT_VERTEX) or body vertex (BODY_VERTEX) index
  wham_vec2 point;         ///< the touching vertex, world frame [m]
  wham_vec2 normal;        ///< unit normal into the object
  wham_vec2 tangent;       ///< (-normal.y, normal.x)
  double gap;              ///< signed distance of the vertex from the edge line [m], < 0 penetrates
  double edge_param;       ///< where the vertex projects on the edge: 0 at its start, 1 at its end
  bool vertex_vertex;      ///< the vertex is within the margin of a vertex of the other body:
                           ///< flagged, since the normal is then not defined by the geometry
} wham_contact;

/// Body polygons in the world frame at configuration q.
wham_polygon wham_object_world(const wham_scene *s, const wham_config *q);
/// Link polygon of finger f (WHAM_LEFT / WHAM_RIGHT) in the world at q.
wham_polygon wham_link_world(const wham_scene *s, const wham_config *q, int f);
/// The pose of a body's frame (identity for the palm, the joint frame for a link).
wham_pose wham_body_pose(const wham_scene *s, const wham_config *q, wham_body b);

/// Options of the contact search.
typedef struct wham_contact_options {
  double margin;        ///< a vertex within this distance of an edge line (either side) is in contact [m]; default 1e-6
  double edge_tol;      ///< how far past an edge's end a projection still counts [m]; default 1e-9
  double vertex_tol;    ///< two vertices closer than this are vertex-vertex [m]; default 1e-6
} wham_contact_options;

/// Defaults of the contact search.
wham_contact_options wham_contact_options_default(void);

/// Find every contact between the object and the hand at q, in a fixed
/// order: palm polygons, then left, then right; within a body, object
/// vertices on body edges first, then body vertices on object edges, each by
/// feature index. Vertex-vertex contacts are reported once (as an object
/// vertex contact) with the flag set. Returns WHAM_ERR_LIMIT when more than
/// `max` contacts exist (then the first `max` are in out).
wham_status wham_contacts_find(const wham_scene *s, const wham_config *q,
                               const wham_contact_options *opt,
                               wham_contact *out, int max, int *count);

/// Deepest penetration [m] of the object into any hand body at q
/// (wham_polygon_penetration; <= 0 when nothing overlaps), and which body.
double wham_config_penetration(const wham_scene *s, const wham_config *q,
                               wham_body *body, int *body_index);

/// Re-evaluate a contact's features at another configuration q: the same
/// vertex against the same edge line gives the new point, normal, tangent,
/// gap and edge_param. This is the contact constraint function whose
/// derivatives are the matrices below.
wham_contact wham_contact_update(const wham_scene *s, const wham_config *q, const wham_contact *c);

/// The matrices of eqs. (1)-(2) for n contacts at q: Gn and Gt are 3 x n,
/// Jn and Jt are n x 2, all row-major (Gn[r * n + i], Jn[i * 2 + f]). Any of
/// the four may be NULL.
wham_status wham_contact_matrices(const wham_scene *s, const wham_config *q,
                                  const wham_contact *c, int n,
                                  double *Gn, double *Gt, double *Jn, double *Jt);

/// Name of a body: "palm", "left", "right".
const char *wham_body_name(wham_body b);
/// Name of a contact kind: "object_vertex", "body_vertex".
const char *wham_contact_kind_name(wham_contact_kind k);

#ifdef __cplusplus
}
#endif
#endif
