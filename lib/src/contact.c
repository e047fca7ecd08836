/* contact.c: contacts between the object and the hand's bodies, and the
 * matrices of eqs. (1)-(2).
 *
 * Every contact is a vertex of one body against an edge of the other. The
 * object is convex, so a vertex touching an edge from outside is the whole
 * story except where two vertices meet; such vertex-vertex contacts are
 * found first, reported once and flagged, because their normal is not
 * defined by the geometry (the paper's assumption 3 excludes them). */
#include "wham/contact.h"

#include <string.h>

wham_contact_options wham_contact_options_default(void) {
  wham_contact_options o;
  o.margin = 1e-6;
  o.edge_tol = 1e-9;
  o.vertex_tol = 1e-6;
  return o;
}

const char *wham_body_name(wham_body b) {
  switch (b) {
    case WHAM_BODY_PALM: return "palm";
    case WHAM_BODY_LEFT: return "left";
    case WHAM_BODY_RIGHT: return "right";
  }
  return "unknown";
}

const char *wham_contact_kind_name(wham_contact_kind k) {
  return k == WHAM_CONTACT_OBJECT_VERTEX ? "object_vertex" : "body_vertex";
}

static wham_pose object_pose(const wham_config *q) {
  wham_pose p = {q->x, q->y, q->phi};
  return p;
}

wham_pose wham_body_pose(const wham_scene *s, const wham_config *q, wham_body b) {
  wham_pose p = {0.0, 0.0, 0.0};
  if (b == WHAM_BODY_LEFT || b == WHAM_BODY_RIGHT) {
    int f = b == WHAM_BODY_LEFT ? WHAM_LEFT : WHAM_RIGHT;
    p.x = s->finger[f].joint.x;
    p.y = s->finger[f].joint.y;
    p.phi = q->theta[f];
  }
  return p;
}

wham_polygon wham_object_world(const wham_scene *s, const wham_config *q) {
  return wham_polygon_transform(&s->object.polygon, object_pose(q));
}

wham_polygon wham_link_world(const wham_scene *s, const wham_config *q, int f) {
  return wham_polygon_transform(&s->finger[f].link,
                                wham_body_pose(s, q, f == WHAM_LEFT ? WHAM_BODY_LEFT : WHAM_BODY_RIGHT));
}

/* The world polygon of a hand body. */
static wham_polygon body_world(const wham_scene *s, const wham_config *q, wham_body b, int index) {
  if (b == WHAM_BODY_PALM) return s->palm[index];
  return wham_link_world(s, q, b == WHAM_BODY_LEFT ? WHAM_LEFT : WHAM_RIGHT);
}

/* Vertex `vert` of polygon V against edge `edge` of polygon E: fills the
 * geometric fields of c. The normal is E's outward edge normal; when E is the
 * object it is turned round so that it points into the object. */
static void vertex_edge(const wham_polygon *V, int vert, const wham_polygon *E, int edge,
                        bool edge_on_object, wham_contact *c) {
  wham_vec2 a = E->v[edge], b = E->v[(edge + 1) % E->n], p = V->v[vert];
  wham_vec2 e = wham_sub(b, a);
  double len2 = wham_dot(e, e);
  wham_vec2 nrm = wham_polygon_edge_normal(E, edge);
  c->point = p;
  c->gap = wham_dot(nrm, wham_sub(p, a));
  c->edge_param = len2 > 0.0 ? wham_dot(wham_sub(p, a), e) / len2 : 0.0;
  c->normal = edge_on_object ? wham_scale(-1.0, nrm) : nrm;
  c->tangent = wham_perp(c->normal);
}

/* Does vertex p touch edge `edge` of E within the options' tolerances? */
static bool touches(const wham_polygon *E, int edge, wham_vec2 p, const wham_contact_options *o) {
  wham_vec2 a = E->v[edge], b = E->v[(edge + 1) % E->n];
  wham_vec2 e = wham_sub(b, a);
  double len = wham_norm(e);
  if (len <= 0.0) return false;
  double d = wham_dot(wham_polygon_edge_normal(E, edge), wham_sub(p, a));
  if (fabs(d) > o->margin) return false;
  double s = wham_dot(wham_sub(p, a), e) / len;
  return s >= -o->edge_tol && s <= len + o->edge_tol;
}

/* The edge of E next to vertex k whose line the point p is closest to. */
static int nearest_adjacent_edge(const wham_polygon *E, int k, wham_vec2 p) {
  int e0 = (k + E->n - 1) % E->n, e1 = k;
  double d0 = fabs(wham_dot(wham_polygon_edge_normal(E, e0), wham_sub(p, E->v[e0])));
  double d1 = fabs(wham_dot(wham_polygon_edge_normal(E, e1), wham_sub(p, E->v[e1])));
  return d0 < d1 ? e0 : e1;
}

static wham_status push(wham_contact *out, int max, int *count, const wham_contact *c) {
  if (*count >= max) return WHAM_ERR_LIMIT;
  out[(*count)++] = *c;
  return WHAM_OK;
}

/* Contacts of the object O with one hand body B. */
static wham_status body_contacts(const wham_polygon *O, const wham_polygon *B, wham_body body,
                                 int body_index, const wham_contact_options *o,
                                 wham_contact *out, int max, int *count) {
  bool obj_vv[WHAM_MAX_VERTS] = {false}, body_vv[WHAM_MAX_VERTS] = {false};
  int vv_body_vertex[WHAM_MAX_VERTS];
  for (int j = 0; j < O->n; j++) {
    for (int k = 0; k < B->n; k++) {
      if (!obj_vv[j] && !body_vv[k] && wham_norm(wham_sub(O->v[j], B->v[k])) <= o->vertex_tol) {
        obj_vv[j] = body_vv[k] = true;
        vv_body_vertex[j] = k;
      }
    }
  }
  wham_status st = WHAM_OK;
  /* object vertices on body edges (type B), vertex-vertex ones among them */
  for (int j = 0; j < O->n && st == WHAM_OK; j++) {
    if (obj_vv[j]) {
      int edge = nearest_adjacent_edge(B, vv_body_vertex[j], O->v[j]);
      wham_contact c = {body, body_index, WHAM_CONTACT_OBJECT_VERTEX, j, edge, {0, 0}, {0, 0}, {0, 0}, 0, 0, true};
      vertex_edge(O, j, B, edge, false, &c);
      st = push(out, max, count, &c);
      continue;
    }
    for (int k = 0; k < B->n && st == WHAM_OK; k++) {
      if (!touches(B, k, O->v[j], o)) continue;
      wham_contact c = {body, body_index, WHAM_CONTACT_OBJECT_VERTEX, j, k, {0, 0}, {0, 0}, {0, 0}, 0, 0, false};
      vertex_edge(O, j, B, k, false, &c);
      st = push(out, max, count, &c);
    }
  }
  /* body vertices on object edges (type A) */
  for (int k = 0; k < B->n && st == WHAM_OK; k++) {
    if (body_vv[k]) continue;
    for (int j = 0; j < O->n && st == WHAM_OK; j++) {
      if (!touches(O, j, B->v[k], o)) continue;
      wham_contact c = {body, body_index, WHAM_CONTACT_BODY_VERTEX, j, k, {0, 0}, {0, 0}, {0, 0}, 0, 0, false};
      vertex_edge(B, k, O, j, true, &c);
      st = push(out, max, count, &c);
    }
  }
  return st;
}

wham_status wham_contacts_find(const wham_scene *s, const wham_config *q,
                               const wham_contact_options *opt,
                               wham_contact *out, int max, int *count) {
  if (!s || !q || !out || !count || max < 0) return WHAM_ERR_INVALID_ARG;
  wham_contact_options o = opt ? *opt : wham_contact_options_default();
  *count = 0;
  wham_polygon O = wham_object_world(s, q);
  wham_status st = WHAM_OK;
  for (int i = 0; i < s->n_palm && st == WHAM_OK; i++)
    st = body_contacts(&O, &s->palm[i], WHAM_BODY_PALM, i, &o, out, max, count);
  for (int f = 0; f < 2 && st == WHAM_OK; f++) {
    if (!s->finger[f].present) continue;
    wham_polygon L = wham_link_world(s, q, f);
    st = body_contacts(&O, &L, f == WHAM_LEFT ? WHAM_BODY_LEFT : WHAM_BODY_RIGHT, 0, &o, out, max, count);
  }
  return st;
}

double wham_config_penetration(const wham_scene *s, const wham_config *q,
                               wham_body *body, int *body_index) {
  wham_polygon O = wham_object_world(s, q);
  double worst = -INFINITY;
  wham_body wb = WHAM_BODY_PALM;
  int wi = 0;
  for (int i = 0; i < s->n_palm; i++) {
    double d = wham_polygon_penetration(&O, &s->palm[i]);
    if (d > worst) { worst = d; wb = WHAM_BODY_PALM; wi = i; }
  }
  for (int f = 0; f < 2; f++) {
    if (!s->finger[f].present) continue;
    wham_polygon L = wham_link_world(s, q, f);
    double d = wham_polygon_penetration(&O, &L);
    if (d > worst) { worst = d; wb = f == WHAM_LEFT ? WHAM_BODY_LEFT : WHAM_BODY_RIGHT; wi = 0; }
  }
  if (body) *body = wb;
  if (body_index) *body_index = wi;
  return worst;
}

wham_contact wham_contact_update(const wham_scene *s, const wham_config *q, const wham_contact *c) {
  wham_contact r = *c;
  wham_polygon O = wham_object_world(s, q);
  wham_polygon B = body_world(s, q, c->body, c->body_index);
  if (c->kind == WHAM_CONTACT_OBJECT_VERTEX)
    vertex_edge(&O, c->object_feature, &B, c->body_feature, false, &r);
  else
    vertex_edge(&B, c->body_feature, &O, c->object_feature, true, &r);
  return r;
}

wham_status wham_contact_matrices(const wham_scene *s, const wham_config *q,
                                  const wham_contact *c, int n,
                                  double *Gn, double *Gt, double *Jn, double *Jt) {
  if (!s || !q || (n > 0 && !c) || n < 0) return WHAM_ERR_INVALID_ARG;
  wham_vec2 centre = wham_v2(q->x, q->y);
  for (int i = 0; i < n; i++) {
    wham_vec2 r = wham_sub(c[i].point, centre);
    wham_vec2 nn = c[i].normal, t = c[i].tangent;
    if (Gn) { Gn[0 * n + i] = nn.x; Gn[1 * n + i] = nn.y; Gn[2 * n + i] = wham_cross(r, nn); }
    if (Gt) { Gt[0 * n + i] = t.x; Gt[1 * n + i] = t.y; Gt[2 * n + i] = wham_cross(r, t); }
    for (int f = 0; f < 2; f++) {
      bool on = (f == WHAM_LEFT && c[i].body == WHAM_BODY_LEFT) ||
                (f == WHAM_RIGHT && c[i].body == WHAM_BODY_RIGHT);
      wham_vec2 rp = on ? wham_sub(c[i].point, s->finger[f].joint) : wham_v2(0.0, 0.0);
      if (Jn) Jn[i * 2 + f] = on ? wham_cross(rp, nn) : 0.0;
      if (Jt) Jt[i * 2 + f] = on ? wham_cross(rp, t) : 0.0;
    }
  }
  return WHAM_OK;
}
