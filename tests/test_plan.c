/* Planner: the generator, a crafted motion whose contact change happens at
 * a closed-form angle, the projection residuals, the network on the shipped
 * scenes re-checked by helpers of this file (their own transforms, gaps,
 * point-in-polygon test and equilibrium by a different method), determinism,
 * and a goal that cannot be reached. */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wham/contact.h"
#include "wham/plan.h"
#include "wham/rng.h"
#include "wham/scene.h"

/* Seeds and scenes of the sweeps below; the sanitizer build (ASan and
 * UBSan at -O1) runs the same ones. */
#define PAPER_SEEDS 100
#define PAPER_MIN_FOUND 95
#define GENERATED_SCENES 48 /* valid scenes per hand, half hexagons, half pentagons */
#define GENERATED_SEEDS 2
#define VARIANT_SEEDS 20
#define VARIANT_MIN_FOUND 19
#define BLOCKED_SEEDS 3
#define REGULAR_SEEDS 100
#define REGULAR_MIN_FOUND 95
/* Iteration limit of the generated scenes and the smallest share of runs,
 * per kind (hexagons, pentagons), that must find a path [%]. Every scene is
 * valid (random_scene draws again while the goal window is closed) and is
 * planned for 2 seeds; each was solved for both or for neither, and every
 * unsolved one ends with its network exhausted after both passes (more
 * iterations would not help). Measured on the first design's level palm
 * over the 48: 18 of 24 hexagons and 12 of 24 pentagons (36 and 24 of 48
 * runs; no draw rejected). */
#define GENERATED_ITERATIONS 2000
#define GENERATED_MIN_PERCENT_HEX 60
#define GENERATED_MIN_PERCENT_PENT 40
/* The same on the present paper scene's hand, with objects of its shipped
 * scenes' size (6.5-8 cm) and its goal_share of 0.5: 18 of 24 hexagons (36
 * of 48 runs; random-6-gon-1022 only by the second pass,
 * degenerate_start_second_pass) and 23 of 24 pentagons (46 of 48; 22
 * before a contact change that left the object overlapping the palm was
 * refused, successor_keeps_bodies_apart). On this hand 16 hexagon
 * and 28 pentagon draws were rejected for a closed goal window (the object
 * turned onto its last edge lies over the left joint) and 9 and 4 for a
 * placement without four contacts. Before the draws were checked, of the
 * first 24 draws 4 of 12 hexagons and 3 of 12 pentagons were solved. */
#define GENERATED_MIN_PERCENT_PRESENT_HEX 60
#define GENERATED_MIN_PERCENT_PRESENT_PENT 85




/* ---- independent geometry ------------------------------------------------ */

typedef struct pt { double x, y; } pt;

static pt xform(double px, double py, double phi, double x, double y) {
  pt r = {px + cos(phi) * x - sin(phi) * y, py + sin(phi) * x + cos(phi) * y};
  return r;
}

/* World vertices of a body: 0 palm polygon i, 1 left link, 2 right link, 3 object. */
static int world_poly(const wham_scene *s, const wham_config *q, int body, int index, pt *v) {
  const wham_polygon *p;
  double px = 0, py = 0, phi = 0;
  if (body == 0) {
    p = &s->palm[index];
  } else if (body == 3) {
    p = &s->object.polygon;
    px = q->x; py = q->y; phi = q->phi;
  } else {
    int f = body - 1;
    p = &s->finger[f].link;
    px = s->finger[f].joint.x; py = s->finger[f].joint.y; phi = q->theta[f];
  }
  for (int i = 0; i < p->n; i++) v[i] = xform(px, py, phi, p->v[i].x, p->v[i].y);
  return p->n;
}

/* Signed distance of point a from the line of edge e (outward positive). */
static double edge_dist(const pt *v, int n, int e, pt a) {
  pt p0 = v[e], p1 = v[(e + 1) % n];
  double ex = p1.x - p0.x, ey = p1.y - p0.y, len = sqrt(ex * ex + ey * ey);
  return ((a.x - p0.x) * ey - (a.y - p0.y) * ex) / len;
}

/* Gap of a contact recomputed from scratch. */
static double contact_gap(const wham_scene *s, const wham_config *q, const wham_contact *c) {
  pt O[WHAM_MAX_VERTS], B[WHAM_MAX_VERTS];
  int nO = world_poly(s, q, 3, 0, O);
  int nB = world_poly(s, q, (int)c->body, c->body_index, B);
  if (c->kind == WHAM_CONTACT_OBJECT_VERTEX) return edge_dist(B, nB, c->body_feature, O[c->object_feature]);
  return edge_dist(O, nO, c->object_feature, B[c->body_feature]);
}

/* How deep the deepest vertex of polygon a lies inside b or of b inside a;
 * <= 0 when none is inside. */
static double vertex_depth(const pt *a, int na, const pt *b, int nb) {
  double worst = -1.0;
  for (int side = 0; side < 2; side++) {
    const pt *p = side ? b : a, *o = side ? a : b;
    int np = side ? nb : na, no = side ? na : nb;
    for (int k = 0; k < np; k++) {
      double d = -1e9;
      for (int e = 0; e < no; e++) d = fmax(d, edge_dist(o, no, e, p[k]));
      worst = fmax(worst, -d);
    }
  }
  return worst;
}

/* The largest of depth(object, body) over the hand's bodies (palm polygons
 * and links) at q, and at least -1. */
static double worst_over_hand(const wham_scene *s, const wham_config *q,
                              double (*depth)(const pt *, int, const pt *, int)) {
  pt O[WHAM_MAX_VERTS], B[WHAM_MAX_VERTS];
  int nO = world_poly(s, q, 3, 0, O);
  double worst = -1.0;
  for (int b = 0; b < 3; b++) {
    int count = b == 0 ? s->n_palm : (s->finger[b - 1].present ? 1 : 0);
    for (int i = 0; i < count; i++) {
      int nB = world_poly(s, q, b, i, B);
      worst = fmax(worst, depth(O, nO, B, nB));
    }
  }
  return worst;
}

/* How deep the deepest vertex of one body lies inside the other, over all
 * pairs (object against palm polygons and links); <= 0 when none is inside. */
static double deepest_vertex(const wham_scene *s, const wham_config *q) {
  return worst_over_hand(s, q, vertex_depth);
}

/* How far two convex polygons overlap, by separating axes: the smallest,
 * over the edge normals of both, of the overlap of their projections; <= 0
 * when they do not overlap. Unlike deepest_vertex it also sees an edge of
 * one crossing a corner of the other with no vertex inside. */
static double overlap_depth(const pt *a, int na, const pt *b, int nb) {
  double best = INFINITY;
  for (int side = 0; side < 2; side++) {
    const pt *p = side ? b : a;
    int np = side ? nb : na;
    for (int e = 0; e < np; e++) {
      pt p0 = p[e], p1 = p[(e + 1) % np];
      double nx = p1.y - p0.y, ny = p0.x - p1.x, len = sqrt(nx * nx + ny * ny);
      nx /= len;
      ny /= len;
      double alo = INFINITY, ahi = -INFINITY, blo = INFINITY, bhi = -INFINITY;
      for (int k = 0; k < na; k++) { double d = a[k].x * nx + a[k].y * ny; alo = fmin(alo, d); ahi = fmax(ahi, d); }
      for (int k = 0; k < nb; k++) { double d = b[k].x * nx + b[k].y * ny; blo = fmin(blo, d); bhi = fmax(bhi, d); }
      best = fmin(best, fmin(ahi, bhi) - fmax(alo, blo));
    }
  }
  return best;
}

/* The deepest overlap of the object with any hand body at q. */
static double object_overlap(const wham_scene *s, const wham_config *q) {
  return worst_over_hand(s, q, overlap_depth);
}

/* Contact normal (into the object) and point, from scratch. */
static void contact_frame(const wham_scene *s, const wham_config *q, const wham_contact *c, pt *r, pt *n) {
  pt O[WHAM_MAX_VERTS], B[WHAM_MAX_VERTS];
  int nO = world_poly(s, q, 3, 0, O);
  int nB = world_poly(s, q, (int)c->body, c->body_index, B);
  const pt *E = c->kind == WHAM_CONTACT_OBJECT_VERTEX ? B : O;
  int nE = c->kind == WHAM_CONTACT_OBJECT_VERTEX ? nB : nO;
  int e = c->kind == WHAM_CONTACT_OBJECT_VERTEX ? c->body_feature : c->object_feature;
  *r = c->kind == WHAM_CONTACT_OBJECT_VERTEX ? O[c->object_feature] : B[c->body_feature];
  pt p0 = E[e], p1 = E[(e + 1) % nE];
  double ex = p1.x - p0.x, ey = p1.y - p0.y, len = sqrt(ex * ex + ey * ey);
  pt out = {ey / len, -ex / len}; /* outward normal of a CCW polygon's edge */
  if (c->kind == WHAM_CONTACT_OBJECT_VERTEX) *n = out;
  else { n->x = -out.x; n->y = -out.y; }
}

static double det3(double a, double b, double c, double d, double e, double f, double g, double h, double i) {
  return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
}

/* Frictionless equilibrium with four contacts, by a method of its own: the
 * compressive forces with G f = -g_O form a segment whose ends have one
 * force at f_min; try each such end (Cramer's rule for the other three).
 * Returns whether a compressive solution exists whose torque-finger torque
 * is within its limit. */
static bool equilibrium_exists(const wham_scene *s, const wham_config *q, const wham_contact c[4], int fV) {
  double G[3][4], w[4];
  int fT = 1 - fV;
  pt jT = {s->finger[fT].joint.x, s->finger[fT].joint.y};
  wham_body bT = fT == WHAM_LEFT ? WHAM_BODY_LEFT : WHAM_BODY_RIGHT;
  for (int i = 0; i < 4; i++) {
    pt r, n;
    contact_frame(s, q, &c[i], &r, &n);
    G[0][i] = n.x;
    G[1][i] = n.y;
    G[2][i] = (r.x - q->x) * n.y - (r.y - q->y) * n.x;
    w[i] = c[i].body == bT ? (r.x - jT.x) * n.y - (r.y - jT.y) * n.x : 0.0;
  }
  double m = s->object.mass, g = s->g_eff;
  double b[3] = {0.0, m * g, 0.0};
  /* holding torque of the torque finger: m g (com - joint).x, com rotated */
  const wham_finger *F = &s->finger[fT];
  double gT = F->mass * g * (cos(q->theta[fT]) * F->com.x - sin(q->theta[fT]) * F->com.y);
  double fmn = s->statics.f_min, tmin = INFINITY, tmax = -INFINITY;
  for (int k = 0; k < 4; k++) {
    int o[3], t = 0;
    for (int i = 0; i < 4; i++)
      if (i != k) o[t++] = i;
    double rhs[3];
    for (int r = 0; r < 3; r++) rhs[r] = b[r] - G[r][k] * fmn;
    double D = det3(G[0][o[0]], G[0][o[1]], G[0][o[2]], G[1][o[0]], G[1][o[1]], G[1][o[2]],
                    G[2][o[0]], G[2][o[1]], G[2][o[2]]);
    if (fabs(D) < 1e-12) continue;
    double f[4];
    f[k] = fmn;
    f[o[0]] = det3(rhs[0], G[0][o[1]], G[0][o[2]], rhs[1], G[1][o[1]], G[1][o[2]], rhs[2], G[2][o[1]], G[2][o[2]]) / D;
    f[o[1]] = det3(G[0][o[0]], rhs[0], G[0][o[2]], G[1][o[0]], rhs[1], G[1][o[2]], G[2][o[0]], rhs[2], G[2][o[2]]) / D;
    f[o[2]] = det3(G[0][o[0]], G[0][o[1]], rhs[0], G[1][o[0]], G[1][o[1]], rhs[1], G[2][o[0]], G[2][o[1]], rhs[2]) / D;
    bool ok = true;
    for (int i = 0; i < 4; i++) ok = ok && f[i] >= fmn - 1e-7;
    if (!ok) continue;
    double tau = gT;
    for (int i = 0; i < 4; i++) tau += w[i] * f[i];
    tmin = fmin(tmin, tau);
    tmax = fmax(tmax, tau);
  }
  return tmin <= tmax && tmin <= F->torque_limit + 1e-9 && tmax >= -F->torque_limit - 1e-9;
}

/* Gravity turns the object about its single palm vertex contact the way the
 * edge turned it (the caging test, from scratch). */
static bool caging_from_scratch(const wham_scene *s, const wham_config *qa, const wham_config *qb,
                                const wham_contact c[4]) {
  int palm = -1, np = 0;
  for (int i = 0; i < 4; i++)
    if (c[i].body == WHAM_BODY_PALM) { palm = i; np++; }
  if (np != 1 || c[palm].kind != WHAM_CONTACT_OBJECT_VERTEX) return false;
  pt O[WHAM_MAX_VERTS];
  world_poly(s, qb, 3, 0, O);
  double moment = -(qb->x - O[c[palm].object_feature].x);
  return moment * (qb->phi - qa->phi) > 0.0;
}

static bool at_goal(const wham_scene *s, const wham_config *q) {
  double dphi = remainder(q->phi - s->goal.pose.phi, 2.0 * WHAM_PI);
  return fabs(q->x - s->goal.pose.x) <= s->goal.tolerance[0] + 1e-12 &&
         fabs(q->y - s->goal.pose.y) <= s->goal.tolerance[1] + 1e-12 &&
         fabs(dphi) <= s->goal.tolerance[2] + 1e-12;
}

/* ---- the generator ---------------------------------------------------------- */

START_TEST(rng_splitmix_seeding) {
  /* splitmix64 from state 0: its first outputs are published with the
   * algorithm (0xe220a8397b1dcdaf, 0x6e789e6aa1b965f4, ...) */
  wham_rng r = wham_rng_make(0);
  ck_assert_uint_eq(r.s[0], 0xe220a8397b1dcdafULL);
  ck_assert_uint_eq(r.s[1], 0x6e789e6aa1b965f4ULL);
  ck_assert_uint_eq(r.s[2], 0x06c45d188009454fULL);
  ck_assert_uint_eq(r.s[3], 0xf88bb8a8724c81ecULL);
  /* xoshiro256**: the first output is rotl(s1 * 5, 7) * 9 of the state */
  uint64_t x = r.s[1] * 5;
  uint64_t expect = ((x << 7) | (x >> 57)) * 9;
  ck_assert_uint_eq(wham_rng_next(&r), expect);
}
END_TEST

START_TEST(rng_uniform_and_below) {
  wham_rng a = wham_rng_make(42), b = wham_rng_make(42), c = wham_rng_make(43);
  int same = 0, counts[7] = {0};
  for (int i = 0; i < 70000; i++) {
    double u = wham_rng_uniform(&a);
    ck_assert(u >= 0.0 && u < 1.0);
    ck_assert(u == wham_rng_uniform(&b));
    if (wham_rng_next(&c) == 0) same++;
    uint32_t k = wham_rng_below(&a, 7);
    ck_assert_uint_lt(k, 7);
    (void)wham_rng_below(&b, 7);
    counts[k]++;
  }
  ck_assert_int_eq(same, 0);
  /* chi-square with 6 degrees of freedom: 22.46 is its 0.999 quantile */
  double chi = 0.0;
  for (int k = 0; k < 7; k++) chi += (counts[k] - 10000.0) * (counts[k] - 10000.0) / 10000.0;
  ck_assert_double_lt(chi, 22.46);
  ck_assert_uint_eq(wham_rng_below(&a, 0), 0);
  ck_assert_uint_eq(wham_rng_below(&a, 1), 0);
}
END_TEST

/* ---- a crafted motion --------------------------------------------------- */

static const wham_polygon LINK = {4, {{0.0, -0.006}, {0.15, -0.006}, {0.15, 0.006}, {0.0, 0.006}}};
#define BOX_W 0.06
#define BOX_H 0.04
#define LINK_T 0.006
#define LINK_L 0.15
#define RIGHT_JX 0.1
#define LEFT_JX (-0.15)

/* A 6 x 4 cm box flat on a wide palm, its top-left vertex 3 on the lower
 * face of the left link and its top-right vertex 2 on the upper face of the
 * right link. Turning the right finger counter-clockwise pushes the box to
 * the left; vertex 2 slides towards the link's tip and leaves it when its
 * distance from the joint along the face reaches the link's length L, that
 * is when the joint-to-vertex offset (-d, h) has d = sqrt(L^2 + t^2 - h^2). */
static wham_scene box_scene(void) {
  wham_scene s = wham_scene_default();
  snprintf(s.name, sizeof s.name, "crafted-box-push");
  s.gravity = 9.81;
  s.g_eff = 9.81;
  s.n_palm = 1;
  s.palm[0] = (wham_polygon){4, {{-0.14, -0.03}, {0.09, -0.03}, {0.09, 0.0}, {-0.14, 0.0}}};
  s.object.polygon = (wham_polygon){4, {{-BOX_W / 2, -BOX_H / 2}, {BOX_W / 2, -BOX_H / 2}, {BOX_W / 2, BOX_H / 2}, {-BOX_W / 2, BOX_H / 2}}};
  s.object.mass = 0.2;
  s.object.inertia = wham_polygon_inertia(&s.object.polygon, 0.2);
  s.object.pose = (wham_pose){0.0, BOX_H / 2, 0.0};
  double jx[2] = {LEFT_JX, RIGHT_JX};
  for (int f = 0; f < 2; f++) {
    s.finger[f].present = true;
    s.finger[f].joint = wham_v2(jx[f], 0.0);
    s.finger[f].link = LINK;
    s.finger[f].mass = 0.12;
    s.finger[f].inertia = 0.0009;
    s.finger[f].com = wham_v2(0.075, 0.0);
    s.finger[f].limits[0] = -0.2;
    s.finger[f].limits[1] = 3.3;
    s.finger[f].torque_limit = 7.0;
  }
  /* left: vertex 3 at (d, h) from the joint on the face y = -t: theta = atan2(h, d) + atan2(t, s) */
  double dl = -BOX_W / 2 - LEFT_JX, sl = sqrt(dl * dl + BOX_H * BOX_H - LINK_T * LINK_T);
  s.finger[WHAM_LEFT].angle = atan2(BOX_H, dl) + atan2(LINK_T, sl);
  /* right: vertex 2 at (-d, h) on the face y = +t: theta = atan2(h, -d) - atan2(t, s) */
  double dr = RIGHT_JX - BOX_W / 2, sr = sqrt(dr * dr + BOX_H * BOX_H - LINK_T * LINK_T);
  s.finger[WHAM_RIGHT].angle = atan2(BOX_H, -dr) - atan2(LINK_T, sr);
  s.goal.pose = (wham_pose){1.0, 1.0, 3.0};
  s.friction.mu_min = s.friction.mu_max = s.friction.nominal = 0.0;
  return s;
}

static int initial_contacts(const wham_scene *s, wham_contact *c) {
  wham_config q = wham_scene_initial_config(s);
  int n = 0;
  ck_assert_int_eq(wham_contacts_find(s, &q, NULL, c, WHAM_MAX_CONTACTS, &n), WHAM_OK);
  return n;
}

START_TEST(crafted_x_through_at_known_angle) {
  wham_scene s = box_scene();
  wham_error err;
  ck_assert_int_eq(wham_scene_validate(&s, &err), WHAM_OK);
  wham_contact c[WHAM_MAX_CONTACTS];
  ck_assert_int_eq(initial_contacts(&s, c), 4);
  wham_config q0 = wham_scene_initial_config(&s);
  wham_plan_options opt = wham_plan_options_default();
  wham_motion m;
  ck_assert_int_eq(wham_plan_move(&s, &opt, &q0, c, WHAM_RIGHT, +1, 2.0, false, &m), WHAM_OK);
  ck_assert_str_eq(wham_motion_event_name(m.event), "x_through");
  double d = sqrt(LINK_L * LINK_L + LINK_T * LINK_T - BOX_H * BOX_H);
  double theta_star = atan2(BOX_H, -d) - atan2(LINK_T, LINK_L);
  ck_assert_double_eq_tol(m.q.theta[WHAM_RIGHT], theta_star, 1e-6);
  ck_assert_double_eq_tol(m.travel, theta_star - s.finger[WHAM_RIGHT].angle, 1e-6);
  /* the box only slid: its vertex 2 is at x = joint - d */
  ck_assert_double_eq_tol(m.q.x + BOX_W / 2, RIGHT_JX - d, 1e-7);
  ck_assert_double_eq_tol(m.q.y, BOX_H / 2, 1e-10);
  ck_assert_double_eq_tol(m.q.phi, 0.0, 1e-10);
  /* the right link's tip now slides down the box's right edge (edge 1) */
  ck_assert_int_eq(m.changed, 3);
  const wham_contact *nc = &m.contacts[m.changed];
  ck_assert_int_eq(nc->body, WHAM_BODY_RIGHT);
  ck_assert_int_eq(nc->kind, WHAM_CONTACT_BODY_VERTEX);
  ck_assert_int_eq(nc->body_feature, 2);
  ck_assert_int_eq(nc->object_feature, 1);
  for (int i = 0; i < 4; i++) ck_assert_double_lt(fabs(contact_gap(&s, &m.q, &m.contacts[i])), 1e-12);
  ck_assert_double_lt(deepest_vertex(&s, &m.q), 1e-9);
}
END_TEST

START_TEST(crafted_motion_stays_on_constraints) {
  /* stop part way (travel limit): no event, every gap at the stop below
   * 1e-12 m, and the box has slid by the amount the closed form gives */
  wham_scene s = box_scene();
  wham_contact c[WHAM_MAX_CONTACTS];
  ck_assert_int_eq(initial_contacts(&s, c), 4);
  wham_config q0 = wham_scene_initial_config(&s);
  wham_plan_options opt = wham_plan_options_default();
  wham_motion m;
  ck_assert_int_eq(wham_plan_move(&s, &opt, &q0, c, WHAM_RIGHT, +1, 0.2, false, &m), WHAM_OK);
  ck_assert_int_eq(m.event, WHAM_EVENT_NONE);
  ck_assert_double_eq_tol(m.travel, 0.2, 1e-12);
  double th = s.finger[WHAM_RIGHT].angle + 0.2;
  /* vertex 2 at (-d, h) from the joint on the face y = t: h = s sin(th) + t cos(th), d = -(s cos(th) - t sin(th)) */
  double sf = (BOX_H - LINK_T * cos(th)) / sin(th);
  double d = -(sf * cos(th) - LINK_T * sin(th));
  ck_assert_double_eq_tol(m.q.x, RIGHT_JX - d - BOX_W / 2, 1e-10);
  for (int i = 0; i < 4; i++) ck_assert_double_lt(fabs(contact_gap(&s, &m.q, &m.contacts[i])), 1e-12);
  /* the equilibrium of this push holds; so does the test's own check */
  ck_assert(equilibrium_exists(&s, &m.q, m.contacts, WHAM_RIGHT));
  bool feas = false;
  double range[2];
  ck_assert_int_eq(wham_plan_quasi_static(&s, &m.q, m.contacts, WHAM_RIGHT, +1, 0.0, 0.001, 1e-7,
                                          NULL, NULL, range, &feas), WHAM_OK);
  ck_assert(feas);
  ck_assert_double_le(range[0], range[1]);
}
END_TEST

START_TEST(crafted_x_through_other_side) {
  /* turning the right finger clockwise lets the box follow it to the right,
   * pushed by the torque-controlled left finger (frictionless quasi-statics
   * does not care which finger leads): now vertex 3 leaves the tip of the
   * left link, when its offset (d, h) from the left joint has
   * d = sqrt(L^2 + t^2 - h^2), and the right finger's angle there follows */
  wham_scene s = box_scene();
  wham_contact c[WHAM_MAX_CONTACTS];
  ck_assert_int_eq(initial_contacts(&s, c), 4);
  wham_config q0 = wham_scene_initial_config(&s);
  wham_plan_options opt = wham_plan_options_default();
  wham_motion m;
  ck_assert_int_eq(wham_plan_move(&s, &opt, &q0, c, WHAM_RIGHT, -1, 2.0, false, &m), WHAM_OK);
  ck_assert_int_eq(m.event, WHAM_EVENT_X_THROUGH);
  double dl = sqrt(LINK_L * LINK_L + LINK_T * LINK_T - BOX_H * BOX_H);
  double x3 = LEFT_JX + dl;                        /* vertex 3 at the event */
  double dr = RIGHT_JX - (x3 + BOX_W);             /* right joint to vertex 2 */
  double sr = sqrt(dr * dr + BOX_H * BOX_H - LINK_T * LINK_T);
  double theta_star = atan2(BOX_H, -dr) - atan2(LINK_T, sr);
  ck_assert_double_eq_tol(m.q.theta[WHAM_RIGHT], theta_star, 1e-6);
  ck_assert_double_eq_tol(m.q.x, x3 + BOX_W / 2, 1e-7);
  double theta_left = atan2(BOX_H, dl) + atan2(LINK_T, LINK_L);
  ck_assert_double_eq_tol(m.q.theta[WHAM_LEFT], theta_left, 1e-6);
  /* the left link's tip (its vertex 1) slides down the box's left edge (edge 3) */
  ck_assert_int_eq(m.changed, 2);
  const wham_contact *nc = &m.contacts[2];
  ck_assert_int_eq(nc->body, WHAM_BODY_LEFT);
  ck_assert_int_eq(nc->kind, WHAM_CONTACT_BODY_VERTEX);
  ck_assert_int_eq(nc->body_feature, 1);
  ck_assert_int_eq(nc->object_feature, 3);
  for (int i = 0; i < 4; i++) ck_assert_double_lt(fabs(contact_gap(&s, &m.q, &m.contacts[i])), 1e-12);
}
END_TEST

START_TEST(crafted_y_new_at_known_angle) {
  /* the same push towards a small fixed wedge whose tip, at x = -0.075 m,
   * sits halfway up the box's left edge: the fifth contact (the wedge's tip
   * on edge 3) appears when the box's left edge reaches the tip, at a right
   * finger angle that follows from the box's position */
  wham_scene s = box_scene();
  s.n_palm = 2;
  s.palm[1] = (wham_polygon){3, {{-0.085, 0.01}, {-0.075, 0.02}, {-0.085, 0.03}}};
  wham_error err;
  ck_assert_int_eq(wham_scene_validate(&s, &err), WHAM_OK);
  wham_contact c[WHAM_MAX_CONTACTS];
  ck_assert_int_eq(initial_contacts(&s, c), 4);
  wham_config q0 = wham_scene_initial_config(&s);
  wham_plan_options opt = wham_plan_options_default();
  wham_motion m;
  ck_assert_int_eq(wham_plan_move(&s, &opt, &q0, c, WHAM_RIGHT, +1, 2.0, false, &m), WHAM_OK);
  ck_assert_str_eq(wham_motion_event_name(m.event), "y_new");
  ck_assert_int_eq(m.n_contacts, 5);
  double xc = -0.075 + BOX_W / 2;
  double dr = RIGHT_JX - (xc + BOX_W / 2);
  double sr = sqrt(dr * dr + BOX_H * BOX_H - LINK_T * LINK_T);
  double theta_star = atan2(BOX_H, -dr) - atan2(LINK_T, sr);
  ck_assert_double_eq_tol(m.q.theta[WHAM_RIGHT], theta_star, 1e-6);
  ck_assert_double_eq_tol(m.q.x, xc, 1e-9);
  const wham_contact *nc = &m.contacts[4];
  ck_assert_int_eq(nc->body, WHAM_BODY_PALM);
  ck_assert_int_eq(nc->body_index, 1);
  ck_assert_int_eq(nc->kind, WHAM_CONTACT_BODY_VERTEX);
  ck_assert_int_eq(nc->body_feature, 1);
  ck_assert_int_eq(nc->object_feature, 3);
  for (int i = 0; i < 5; i++) ck_assert_double_lt(fabs(contact_gap(&s, &m.q, &m.contacts[i])), 1e-12);
  ck_assert_double_lt(deepest_vertex(&s, &m.q), 1e-9);
}
END_TEST

START_TEST(bad_arguments) {
  wham_scene s = box_scene();
  wham_contact c[WHAM_MAX_CONTACTS];
  initial_contacts(&s, c);
  wham_config q0 = wham_scene_initial_config(&s);
  wham_plan_options opt = wham_plan_options_default();
  wham_motion m;
  ck_assert_int_eq(wham_plan_move(&s, &opt, &q0, c, 2, +1, 1.0, false, &m), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_plan_move(&s, &opt, &q0, c, 0, 0, 1.0, false, &m), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_plan_move(NULL, &opt, &q0, c, 0, 1, 1.0, false, &m), WHAM_ERR_INVALID_ARG);
  wham_planner *p = (wham_planner *)&m;
  ck_assert_int_eq(wham_planner_create(NULL, NULL, &p), WHAM_ERR_INVALID_ARG);
  ck_assert_ptr_null(p);
  opt.step = -1.0;
  ck_assert_int_eq(wham_planner_create(&s, &opt, &p), WHAM_ERR_INVALID_ARG);
  ck_assert_ptr_null(p);
  opt = wham_plan_options_default();
  const double bad_share[] = {0.0, -0.5, 1.5, NAN};
  for (int k = 0; k < 4; k++) {
    opt.goal_share = bad_share[k];
    ck_assert_int_eq(wham_planner_create(&s, &opt, &p), WHAM_ERR_INVALID_ARG);
    ck_assert_ptr_null(p);
  }
  /* an initial configuration with three contacts is refused */
  wham_scene t = s;
  t.finger[WHAM_LEFT].angle += 0.1;
  ck_assert_int_eq(wham_planner_create(&t, NULL, &p), WHAM_ERR_INVALID_SCENE);
  ck_assert_ptr_null(p);
  wham_planner_destroy(NULL);
}
END_TEST

/* ---- the network on scenes ---------------------------------------------- */

static wham_scene load(const char *name) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", WHAM_SCENES, name);
  wham_scene s;
  wham_error e;
  if (wham_scene_load(path, &s, &e) != WHAM_OK) {
    snprintf(path, sizeof path, "%s/plan/%s", WHAM_TEST_DATA, name);
    ck_assert_int_eq(wham_scene_load(path, &s, &e), WHAM_OK);
  }
  return s;
}

/* Everything "What must hold" asks of one network, from scratch. */
static void check_network(const wham_scene *s, const wham_planner *p) {
  int n = wham_planner_subgoal_count(p);
  ck_assert_int_ge(n, 1);
  for (int i = 0; i < n; i++) {
    const wham_subgoal *g = wham_planner_subgoal(p, i);
    ck_assert_int_eq(g->id, i);
    ck_assert(g->n_contacts == 4 || g->n_contacts == 5);
    for (int k = 0; k < g->n_contacts; k++) ck_assert_double_lt(fabs(contact_gap(s, &g->q, &g->contacts[k])), 1e-9);
    ck_assert_double_lt(deepest_vertex(s, &g->q), 1e-9);
    ck_assert_msg(object_overlap(s, &g->q) < 1e-9, "%s: subgoal %d overlaps a body by %.3g m", s->name, i,
                  object_overlap(s, &g->q));
    if (i == 0) {
      ck_assert_int_eq(g->parent, -1);
      continue;
    }
    ck_assert_int_lt(g->parent, i);
    ck_assert_int_ge(g->parent, 0);
    ck_assert(g->event == WHAM_EVENT_X_THROUGH || g->event == WHAM_EVENT_Y_NEW || g->event == WHAM_EVENT_GOAL);
    ck_assert_int_eq(g->kind == WHAM_SUBGOAL_Y, g->n_contacts == 5);
    for (int f = 0; f < 2; f++) {
      ck_assert_double_ge(g->q.theta[f], s->finger[f].limits[0]);
      ck_assert_double_le(g->q.theta[f], s->finger[f].limits[1]);
    }
  }
}

/* Re-check the edges of the path: re-integrate each edge from its parent
 * with the edge's four contacts, finger and direction to half and to all of
 * its travel; the end must be the child, and at both points the test's own
 * equilibrium (or, on a caging edge, its own caging test) must hold. */
static void check_path(const wham_scene *s, const wham_planner *p) {
  int n = 0;
  const int *path = wham_planner_path(p, &n);
  ck_assert_ptr_nonnull(path);
  ck_assert_int_eq(path[0], 0);
  const wham_subgoal *last = wham_planner_subgoal(p, path[n - 1]);
  ck_assert(at_goal(s, &last->q));
  ck_assert(last->at_goal);
  /* and within the scene's share of the tolerance (planner.goal_share) */
  double share = fmax(fabs(last->q.x - s->goal.pose.x) / s->goal.tolerance[0],
                      fabs(last->q.y - s->goal.pose.y) / s->goal.tolerance[1]);
  share = fmax(share, fabs(remainder(last->q.phi - s->goal.pose.phi, 2.0 * WHAM_PI)) / s->goal.tolerance[2]);
  ck_assert_msg(share <= s->planner.goal_share + 1e-6, "%s: the path ends at %.6f of the tolerance, goal_share %.3f",
                s->name, share, s->planner.goal_share);
  wham_plan_options opt = wham_plan_options_from_scene(s);
  for (int i = 1; i < n; i++) {
    const wham_subgoal *g = wham_planner_subgoal(p, path[i]);
    const wham_subgoal *par = wham_planner_subgoal(p, path[i - 1]);
    ck_assert_int_eq(g->parent, par->id);
    wham_contact c[4];
    for (int k = 0; k < 4; k++) c[k] = par->contacts[g->edge_contacts[k]];
    for (int half = 0; half < 2; half++) {
      double travel = half ? g->travel : 0.5 * g->travel;
      wham_motion m;
      /* stop a hair (1e-6 rad) short of the event that ended the edge: a
       * grazing fifth contact crosses its threshold at an angle that is only
       * known to about the gap tolerance over the gap's rate */
      double t = half ? fmax(0.0, travel - 1e-6) : travel;
      ck_assert_int_eq(wham_plan_move(s, &opt, &par->q, c, g->finger, g->direction, t, false, &m), WHAM_OK);
      ck_assert_msg(m.event == WHAM_EVENT_NONE, "%s: edge %d -> %d (%s, travel %.12g) replayed to %.12g stops at %s after %.12g",
                    s->name, par->id, g->id, wham_motion_event_name(g->event), g->travel, t,
                    wham_motion_event_name(m.event), m.travel);
      for (int k = 0; k < 4; k++) ck_assert_double_lt(fabs(contact_gap(s, &m.q, &m.contacts[k])), 1e-9);
      ck_assert_double_lt(deepest_vertex(s, &m.q), 1e-9);
      ck_assert_double_lt(object_overlap(s, &m.q), 1e-9);
      bool qs = equilibrium_exists(s, &m.q, m.contacts, g->finger);
      if (g->mode == WHAM_EDGE_QUASI_STATIC)
        ck_assert_msg(qs, "edge %d -> %d: no equilibrium at %.0f%%", par->id, g->id, half ? 100.0 : 50.0);
      else
        ck_assert_msg(qs || caging_from_scratch(s, &par->q, &m.q, m.contacts),
                      "caging edge %d -> %d fails at %.0f%%", par->id, g->id, half ? 100.0 : 50.0);
      if (half) {
        ck_assert_double_lt(fabs(m.q.theta[g->finger] - g->q.theta[g->finger]), 2e-6);
        ck_assert_double_lt(fabs(m.q.x - g->q.x), 1e-4);
        ck_assert_double_lt(fabs(m.q.y - g->q.y), 1e-4);
        ck_assert_double_lt(fabs(m.q.phi - g->q.phi), 1e-4);
      }
    }
  }
}

static uint64_t fnv(uint64_t h, const void *data, size_t n) {
  const unsigned char *b = data;
  for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 0x100000001b3ULL;
  return h;
}

static uint64_t network_hash(const wham_planner *p) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (int i = 0; i < wham_planner_subgoal_count(p); i++) {
    const wham_subgoal *g = wham_planner_subgoal(p, i);
    double v[5] = {g->q.x, g->q.y, g->q.phi, g->q.theta[0], g->q.theta[1]};
    h = fnv(h, v, sizeof v);
    int meta[5] = {g->parent, g->finger, g->direction, g->n_contacts, (int)g->mode};
    h = fnv(h, meta, sizeof meta);
    for (int k = 0; k < g->n_contacts; k++) {
      int f[4] = {(int)g->contacts[k].body, (int)g->contacts[k].kind, g->contacts[k].object_feature,
                  g->contacts[k].body_feature};
      h = fnv(h, f, sizeof f);
    }
  }
  return h;
}

START_TEST(determinism) {
  wham_scene s = load("paper_hexagon.yaml");
  uint64_t h[3];
  int counts[3];
  for (int run = 0; run < 3; run++) {
    wham_plan_options opt = wham_plan_options_from_scene(&s);
    opt.seed = run < 2 ? 7 : 8;
    wham_planner *p = NULL;
    ck_assert_int_eq(wham_planner_create(&s, &opt, &p), WHAM_OK);
    wham_plan_report r;
    ck_assert_int_eq(wham_planner_run(p, &r), WHAM_OK);
    if (run == 0) {
      /* a second run on the same planner starts afresh */
      wham_plan_report r2;
      uint64_t first = network_hash(p);
      ck_assert_int_eq(wham_planner_run(p, &r2), WHAM_OK);
      ck_assert_uint_eq(network_hash(p), first);
      ck_assert_int_eq(r2.iterations, r.iterations);
    }
    h[run] = network_hash(p);
    counts[run] = wham_planner_subgoal_count(p);
    wham_planner_destroy(p);
  }
  ck_assert_uint_eq(h[0], h[1]);
  ck_assert_int_eq(counts[0], counts[1]);
  ck_assert_uint_ne(h[0], h[2]);
}
END_TEST

START_TEST(unreachable_goal_ends) {
  /* the goal is a metre away: the run must end (exhausted or at the limit),
   * not hang, and say so in its outcome */
  wham_scene s = load("paper_hexagon.yaml");
  s.goal.pose.x = 1.0;
  wham_plan_options opt = wham_plan_options_from_scene(&s);
  opt.max_iterations = 200;
  wham_planner *p = NULL;
  ck_assert_int_eq(wham_planner_create(&s, &opt, &p), WHAM_OK);
  wham_plan_report r;
  ck_assert_int_eq(wham_planner_run(p, &r), WHAM_OK);
  ck_assert(r.outcome == WHAM_PLAN_ITERATION_LIMIT || r.outcome == WHAM_PLAN_EXHAUSTED);
  ck_assert_int_le(r.iterations, 200);
  ck_assert_int_eq(r.path_length, 0);
  int n = -1;
  ck_assert_ptr_null(wham_planner_path(p, &n));
  ck_assert_int_eq(n, 0);
  check_network(&s, p);
  wham_planner_destroy(p);
}
END_TEST

/* Seed sweeps, one row per scene: seeds 1..seeds at the iteration limit
 * (0: the scene's own), every network sound, every path re-checked from
 * scratch and ending within the goal tolerance, and at least min_found
 * paths. The counts were measured (tools: bench_plan SCENE): paper_hexagon
 * 100/100, pentagon 100/100, hexagon_wide 100/100, pentagon_r050 100/100
 * at the default 500 iterations. The regular hexagon's first design
 * (regular_hexagon_level_palm) finds none (see regular_hexagon_is_blocked);
 * its row checks that its networks are sound and that every run ends by
 * exhausting the network, not at the limit. */
typedef struct sweep_row {
  const char *scene;
  int seeds, max_iterations, min_found;
  bool exhausts; /* every run must end with every choice tried */
} sweep_row;

static const sweep_row SWEEPS[] = {
    {"paper_hexagon.yaml", PAPER_SEEDS, 0, PAPER_MIN_FOUND, false},
    {"pentagon.yaml", PAPER_SEEDS, 0, PAPER_MIN_FOUND, false},
    {"hexagon_wide.yaml", VARIANT_SEEDS, 0, VARIANT_MIN_FOUND, false},
    {"pentagon_r050.yaml", VARIANT_SEEDS, 0, VARIANT_MIN_FOUND, false},
    {"regular_hexagon.yaml", REGULAR_SEEDS, 0, REGULAR_MIN_FOUND, false},
    {"regular_hexagon_level_palm.yaml", VARIANT_SEEDS, 0, 0, true},
};
#define N_SWEEPS ((int)(sizeof SWEEPS / sizeof SWEEPS[0]))

START_TEST(seed_sweep) {
  const sweep_row *row = &SWEEPS[_i];
  wham_scene s = load(row->scene);
  int found = 0;
  for (int seed = 1; seed <= row->seeds; seed++) {
    wham_plan_options opt = wham_plan_options_from_scene(&s);
    opt.seed = (uint64_t)seed;
    if (row->max_iterations > 0) opt.max_iterations = row->max_iterations;
    wham_planner *p = NULL;
    ck_assert_int_eq(wham_planner_create(&s, &opt, &p), WHAM_OK);
    wham_plan_report r;
    ck_assert_int_eq(wham_planner_run(p, &r), WHAM_OK);
    check_network(&s, p);
    if (r.outcome == WHAM_PLAN_FOUND) {
      found++;
      check_path(&s, p);
      ck_assert_int_ge(r.path_length, 2);
      ck_assert_int_eq(r.subgoals, r.x_subgoals + r.y_subgoals);
      ck_assert_double_le(r.closest_distance, 1.0);
    } else {
      ck_assert_double_gt(r.closest_distance, 1.0);
    }
    if (row->exhausts) ck_assert_int_eq(r.outcome, WHAM_PLAN_EXHAUSTED);
    /* a path of the first pass: the network is the paper's search's, which
     * Phase 2's scene designs were made against (plan.c, the two passes) */
    if (r.outcome == WHAM_PLAN_FOUND) ck_assert_int_eq(r.retried, 0);
    wham_planner_destroy(p);
  }
  printf("%s: paths found for %d of %d seeds\n", row->scene, found, row->seeds);
  ck_assert_int_ge(found, row->min_found);
}
END_TEST

/* The furthest counter-clockwise turn any stretch of a network reaches over
 * seeds 1..seeds (the planner's closest approach to a goal turned further),
 * and its report; no seed may find a path. */
static double furthest_turn(const wham_scene *s, int seeds, wham_plan_report *out) {
  double best = -INFINITY;
  for (int seed = 1; seed <= seeds; seed++) {
    wham_plan_options opt = wham_plan_options_from_scene(s);
    opt.seed = (uint64_t)seed;
    wham_planner *p = NULL;
    ck_assert_int_eq(wham_planner_create(s, &opt, &p), WHAM_OK);
    wham_plan_report r;
    ck_assert_int_eq(wham_planner_run(p, &r), WHAM_OK);
    ck_assert_int_ne(r.outcome, WHAM_PLAN_FOUND);
    ck_assert_int_ge(r.closest_from, 0);
    if (r.closest_q.phi > best) {
      best = r.closest_q.phi;
      *out = r;
    }
    wham_planner_destroy(p);
  }
  return best;
}

/* Why the regular hexagon of the first design has no path (README, "Scenes"):
 * the turn stops at about 24 degrees, short of the 30 degrees at which its
 * centre of gravity crosses the pivot (vertex 0 on the palm) and caging
 * could take over, because the torque the torque finger needs grows without
 * bound there (the equilibrium becomes singular). The checks: the closest
 * approach to the goal is a stretch that ends infeasible below pi/6 with
 * the centre of gravity still on the far side of the pivot; a hundredfold
 * actuator (100 N m for 7) moves that end by less than 1e-3 rad, so it is
 * not the torque limit; and the same holds for regular hexagons of other
 * sizes and placements on the palm, so it is not the scene's reading of the
 * paper's (unspecified) size and placement. */
typedef struct gen_hand gen_hand;
static const gen_hand LEVEL_PALM;
static bool place_scene(const gen_hand *h, const wham_polygon *P, double x0, wham_scene *out);
static wham_polygon regular_polygon(int n, double R);

START_TEST(regular_hexagon_is_blocked) {
  wham_scene s = load("regular_hexagon_level_palm.yaml");
  wham_plan_report r;
  double phi = furthest_turn(&s, BLOCKED_SEEDS, &r);
  ck_assert_int_eq(r.closest_event, WHAM_EVENT_INFEASIBLE);
  ck_assert_double_gt(phi, 0.35);
  ck_assert_double_lt(phi, WHAM_PI / 6.0);
  /* the centre of gravity is still right of the lowest vertex, the pivot */
  wham_polygon W = wham_polygon_transform(&s.object.polygon, (wham_pose){r.closest_q.x, r.closest_q.y, r.closest_q.phi});
  int low = 0;
  for (int k = 1; k < W.n; k++)
    if (W.v[k].y < W.v[low].y) low = k;
  ck_assert_int_eq(low, 0);
  ck_assert_double_gt(r.closest_q.x - W.v[0].x, 0.004);
  printf("regular hexagon: furthest turn %.6f rad (%s), centre of gravity %.6f m right of the pivot\n", phi,
         wham_motion_event_name(r.closest_event), r.closest_q.x - W.v[0].x);
  /* not the actuators: a hundred newton metres get no further */
  wham_scene strong = s;
  for (int f = 0; f < 2; f++) strong.finger[f].torque_limit = 100.0;
  wham_plan_report rs;
  double phi_strong = furthest_turn(&strong, 1, &rs);
  ck_assert_double_lt(fabs(phi_strong - phi), 1e-3);
  /* not the size or the placement */
  const double radius[] = {0.045, 0.048, 0.055, 0.06};
  const double offset[] = {-0.01, 0.01};
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 2; j++) {
      wham_polygon P = regular_polygon(6, radius[i]);
      wham_scene v;
      ck_assert(place_scene(&LEVEL_PALM, &P, offset[j], &v));
      wham_plan_report rv;
      double pv = furthest_turn(&v, 1, &rv);
      ck_assert_double_lt(pv, WHAM_PI / 6.0);
    }
}
END_TEST

/* ---- generated scenes ---------------------------------------------------- */

/* The two hands the generated scenes are placed on, with objects of the size
 * and placement of their shipped scenes: the first design's level palm with
 * objects of about 5 cm radius within 5 mm of the middle and a goal slid
 * 1 cm; the present paper scene's hand with objects of 6.5-8 cm radius 1-3 cm
 * right of the middle, a goal slid 5 mm and the scene's goal_share (0.5).
 * min_percent: the smallest share of runs that must find a path, for
 * hexagons and for pentagons (measured: see GENERATED_MIN_PERCENT_HEX and
 * the README). */
struct gen_hand {
  const char *scene;
  double r_lo, r_hi;  /* vertex radius [m] */
  double x_lo, x_hi;  /* centroid placement [m] */
  double slide;       /* the goal's slide of vertex 0 [m] */
  int min_percent[2];
};
static const gen_hand LEVEL_PALM = {"regular_hexagon_level_palm.yaml", 0.045, 0.055, -0.005, 0.005, 0.01,
                                    {GENERATED_MIN_PERCENT_HEX, GENERATED_MIN_PERCENT_PENT}};
static const gen_hand PRESENT_HAND = {"paper_hexagon.yaml", 0.065, 0.08, 0.01, 0.03, 0.005,
                                      {GENERATED_MIN_PERCENT_PRESENT_HEX, GENERATED_MIN_PERCENT_PRESENT_PENT}};

/* A random convex polygon of n vertices of radius r_lo..r_hi, turned so that
 * one of its edges (at least 3 cm long for 4.5 cm, in proportion, with the
 * centroid over its middle three fifths, so that it rests stably) is edge 0
 * at the bottom, and written about its centroid. false when the draw does
 * not give one. */
static bool random_object(wham_rng *r, int n, double r_lo, double r_hi, wham_polygon *out) {
  wham_polygon p;
  p.n = n;
  for (int k = 0; k < n; k++) {
    double a = 2.0 * WHAM_PI * (k + 0.5 * (wham_rng_uniform(r) - 0.5)) / n;
    double rad = r_lo + (r_hi - r_lo) * wham_rng_uniform(r);
    p.v[k] = wham_v2(rad * cos(a), rad * sin(a));
  }
  if (wham_polygon_check(&p) != WHAM_POLYGON_OK) return false;
  p = wham_polygon_translate(&p, wham_scale(-1.0, wham_polygon_centroid(&p)));
  int start = (int)wham_rng_below(r, (uint32_t)n);
  for (int t = 0; t < n; t++) {
    int i = (start + t) % n;
    wham_vec2 nrm = wham_polygon_edge_normal(&p, i);
    double psi = -0.5 * WHAM_PI - atan2(nrm.y, nrm.x);
    wham_polygon q;
    q.n = n;
    for (int k = 0; k < n; k++) q.v[k] = wham_rotate(psi, p.v[(i + k) % n]);
    double len = q.v[1].x - q.v[0].x;
    if (len < 0.03 * r_lo / 0.045) continue;
    double u = (0.0 - q.v[0].x) / len; /* centroid at the origin */
    if (u < 0.2 || u > 0.8) continue;
    *out = q;
    return true;
  }
  return false;
}

/* The angle at which a link lowered onto the object first touches it: for
 * the left finger the face y = -t coming down (largest angle over the
 * vertices), for the right the face y = +t (smallest). Fails when the touch
 * is not at a single vertex well inside the face. */
static bool touch_angle(const wham_scene *s, const wham_polygon *O, int f, double *theta) {
  const wham_finger *F = &s->finger[f];
  double t = F->link.v[2].y, L = F->link.v[1].x;
  double best = f == WHAM_LEFT ? -INFINITY : INFINITY, second = best, sbest = 0.0;
  for (int k = 0; k < O->n; k++) {
    double dx = O->v[k].x - F->joint.x, dy = O->v[k].y - F->joint.y, rr = sqrt(dx * dx + dy * dy);
    double th = f == WHAM_LEFT ? atan2(dy, dx) + asin(t / rr) : atan2(dy, dx) - asin(t / rr);
    if (f == WHAM_RIGHT && th < 0.0) th += 2.0 * WHAM_PI; /* a vertex below the right joint, to its left */
    bool better = f == WHAM_LEFT ? th > best : th < best;
    if (better) { second = best; best = th; sbest = sqrt(rr * rr - t * t); }
    else if (f == WHAM_LEFT ? th > second : th < second) second = th;
  }
  if (fabs(best - second) < 0.002 || sbest < 0.01 || sbest > L - 0.01) return false;
  if (best < F->limits[0] + 0.05 || best > F->limits[1] - 0.05) return false;
  *theta = best;
  return true;
}

/* The hand, palm and settings of h's scene (for LEVEL_PALM the 17 cm palm
 * level with the joints of the paper scene's first design) with object P of
 * 353 g (about its centroid, edge 0 at the bottom) resting on edge 0 at x0 on
 * the palm, each link lowered onto it as in the shipped scenes, and their
 * goal: turned counter-clockwise about vertex 0 until the last edge lies on
 * the palm, vertex 0 slid h->slide to the right. false when the placement
 * does not give four contacts. */
static bool place_scene(const gen_hand *h, const wham_polygon *P, double x0, wham_scene *out) {
  wham_scene s = load(h->scene);
  s.object.mass = 0.353;
  int n = P->n;
  double top = -INFINITY; /* the palm's top face */
  for (int k = 0; k < s.palm[0].n; k++) top = fmax(top, s.palm[0].v[k].y);
  s.object.polygon = *P;
  s.object.frame_offset = wham_v2(0.0, 0.0);
  s.object.inertia = wham_polygon_inertia(P, s.object.mass);
  s.object.pose = (wham_pose){x0, top - P->v[0].y, 0.0};
  wham_polygon W = wham_polygon_transform(P, s.object.pose);
  double tl, tr;
  if (!touch_angle(&s, &W, WHAM_LEFT, &tl) || !touch_angle(&s, &W, WHAM_RIGHT, &tr)) return false;
  s.finger[WHAM_LEFT].angle = tl;
  s.finger[WHAM_RIGHT].angle = tr;
  wham_vec2 d = wham_sub(W.v[0], W.v[n - 1]);
  double beta = -atan2(d.y, d.x);
  wham_vec2 pivot = wham_add(W.v[0], wham_v2(h->slide, 0.0));
  wham_vec2 c = wham_add(pivot, wham_rotate(beta, wham_sub(wham_v2(x0, s.object.pose.y), W.v[0])));
  s.goal.pose = (wham_pose){c.x, c.y, beta};
  snprintf(s.name, sizeof s.name, "placed-%d-gon", n);
  s.path[0] = '\0';
  wham_error e;
  if (wham_scene_validate(&s, &e) != WHAM_OK) return false;
  wham_config q = wham_scene_initial_config(&s);
  wham_contact c4[WHAM_MAX_CONTACTS];
  int nc = 0;
  if (wham_contacts_find(&s, &q, NULL, c4, WHAM_MAX_CONTACTS, &nc) != WHAM_OK || nc != 4) return false;
  *out = s;
  return true;
}

/* A regular n-gon of circumradius R about its centroid, edge 0 at the bottom. */
static wham_polygon regular_polygon(int n, double R) {
  wham_polygon p;
  p.n = n;
  for (int k = 0; k < n; k++) {
    double a = -0.5 * WHAM_PI - WHAM_PI / n + 2.0 * WHAM_PI * k / n;
    p.v[k] = wham_v2(R * cos(a), R * sin(a));
  }
  return p;
}

/* Whether the goal can be reached at all: some pose within goal_share of
 * the goal tolerance at which the object rests on the palm (its lowest
 * vertex on the palm's top face; a grid of 21 x 11 over x and phi, y
 * following from them and within its share of the tolerance too) and each
 * finger has an angle within its limits (every 1/200 of the range) clear of
 * the object. On the present hand many goals turned onto the last edge lie
 * over the left finger's joint, which no angle of the link clears; a pose
 * lifted off the palm may clear it (the links could hold the object there,
 * but it is not the object lying on its last edge, which the goal is). */
static bool goal_window_open(const wham_scene *s) {
  double share = s->planner.goal_share, top = -INFINITY;
  for (int k = 0; k < s->palm[0].n; k++) top = fmax(top, s->palm[0].v[k].y);
  for (int ix = -10; ix <= 10; ix++)
    for (int ip = -5; ip <= 5; ip++) {
      wham_config q;
      q.x = s->goal.pose.x + share * s->goal.tolerance[0] * ix / 10.0;
      q.y = s->goal.pose.y;
      q.phi = s->goal.pose.phi + share * s->goal.tolerance[2] * ip / 5.0;
      q.theta[0] = s->finger[0].angle;
      q.theta[1] = s->finger[1].angle;
      wham_polygon O = wham_object_world(s, &q);
      double low = INFINITY;
      for (int k = 0; k < O.n; k++) low = fmin(low, O.v[k].y);
      q.y += top - low;
      if (fabs(q.y - s->goal.pose.y) > share * s->goal.tolerance[1]) continue;
      O = wham_object_world(s, &q);
      bool clear = true;
      for (int k = 0; k < s->n_palm && clear; k++) clear = wham_polygon_penetration(&O, &s->palm[k]) <= 1e-9;
      for (int f = 0; f < 2 && clear; f++) {
        bool free_angle = false;
        for (int a = 0; a <= 200 && !free_angle; a++) {
          wham_config qa = q;
          qa.theta[f] = s->finger[f].limits[0] + (s->finger[f].limits[1] - s->finger[f].limits[0]) * a / 200.0;
          wham_polygon L = wham_link_world(s, &qa, f);
          free_angle = wham_polygon_penetration(&O, &L) <= 0.0;
        }
        clear = free_angle;
      }
      if (clear) return true;
    }
  return false;
}

/* Why random_scene() drew again: the polygon drawn is not convex or has no
 * edge it rests on stably (random_object), the placement does not give four
 * contacts (place_scene), or its goal window is closed (goal_window_open). */
typedef struct gen_rejects {
  int object, placement, window;
} gen_rejects;

/* A random scene on hand h: a random convex n-gon placed at a random x in
 * h's range (place_scene) whose goal some finger configuration can
 * accommodate (goal_window_open); a draw that does not give one is drawn
 * again from the same generator, so the scene stays the same for the same
 * seed. 200 draws at most; the draws rejected are added to *rej (may be
 * NULL). */
static bool random_scene(const gen_hand *h, uint64_t seed, int n, wham_scene *out, gen_rejects *rej) {
  gen_rejects none = {0, 0, 0};
  if (!rej) rej = &none;
  wham_rng r = wham_rng_make(seed);
  for (int attempt = 0; attempt < 200; attempt++) {
    wham_polygon P;
    if (!random_object(&r, n, h->r_lo, h->r_hi, &P)) { rej->object++; continue; }
    double x0 = h->x_lo + (h->x_hi - h->x_lo) * wham_rng_uniform(&r);
    if (!place_scene(h, &P, x0, out)) { rej->placement++; continue; }
    if (!goal_window_open(out)) { rej->window++; continue; }
    snprintf(out->name, sizeof out->name, "random-%d-gon-%llu", n, (unsigned long long)seed);
    return true;
  }
  return false;
}

START_TEST(generated_scenes) {
  /* random hexagons (even k) and pentagons (odd k) on hand _i, GENERATED_SEEDS
   * seeds each at GENERATED_ITERATIONS: every network must satisfy the
   * invariants, every path found must re-check and end within the goal
   * tolerance, and paths must be found in at least the hand's min_percent
   * of the runs of each kind (measured: see the figures above the table) */
  const gen_hand *h = _i ? &PRESENT_HAND : &LEVEL_PALM;
  int found[2] = {0, 0}, runs[2] = {0, 0}, solved[2] = {0, 0}, drawn[2] = {0, 0};
  gen_rejects rej[2] = {{0, 0, 0}, {0, 0, 0}};
  for (int k = 0; k < GENERATED_SCENES; k++) {
    int n = k % 2 ? 5 : 6, kind = k % 2;
    wham_scene s;
    gen_rejects here_rej = {0, 0, 0};
    /* every seed gives a valid scene within its 200 draws */
    ck_assert_msg(random_scene(h, 1000 + (uint64_t)k, n, &s, &here_rej), "%d-gon %d: no valid draw", n, 1000 + k);
    rej[kind].object += here_rej.object;
    rej[kind].placement += here_rej.placement;
    rej[kind].window += here_rej.window;
    drawn[kind]++;
    int here = 0;
    wham_plan_report last;
    for (int seed = 1; seed <= GENERATED_SEEDS; seed++) {
      wham_plan_options opt = wham_plan_options_from_scene(&s);
      opt.seed = (uint64_t)seed;
      opt.max_iterations = GENERATED_ITERATIONS;
      wham_planner *p = NULL;
      ck_assert_int_eq(wham_planner_create(&s, &opt, &p), WHAM_OK);
      wham_plan_report r;
      ck_assert_int_eq(wham_planner_run(p, &r), WHAM_OK);
      runs[kind]++;
      last = r;
      check_network(&s, p);
      if (r.outcome == WHAM_PLAN_FOUND) {
        found[kind]++;
        here++;
        check_path(&s, p);
      } else {
        ck_assert_msg(r.outcome == WHAM_PLAN_EXHAUSTED, "%s seed %d: %s", s.name, seed,
                      wham_plan_outcome_name(r.outcome));
      }
      wham_planner_destroy(p);
    }
    if (here) solved[kind]++;
    printf("  %s: %d of %d seeds; last run %s (%d choices retried), furthest turn %.3f of %.3f rad, closest %.3f "
           "tolerances at (%.4f, %.4f) m, goal (%.4f, %.4f) m (%s); draws rejected: %d object, %d placement, %d "
           "goal window\n",
           s.name, here, GENERATED_SEEDS, wham_plan_outcome_name(last.outcome), last.retried, last.closest_q.phi,
           s.goal.pose.phi, last.closest_distance, last.closest_q.x, last.closest_q.y, s.goal.pose.x, s.goal.pose.y,
           wham_motion_event_name(last.closest_event), here_rej.object, here_rej.placement, here_rej.window);
    fflush(stdout); /* the test runs in a child of its own */
  }
  printf("generated scenes on %s's hand: hexagons: paths in %d of %d runs, %d of %d scenes solved (draws "
         "rejected: %d object, %d placement, %d goal window closed); pentagons: %d of %d runs, %d of %d scenes "
         "(rejected: %d, %d, %d)\n",
         h->scene, found[0], runs[0], solved[0], drawn[0], rej[0].object, rej[0].placement, rej[0].window,
         found[1], runs[1], solved[1], drawn[1], rej[1].object, rej[1].placement, rej[1].window);
  fflush(stdout);
  for (int kind = 0; kind < 2; kind++) ck_assert_int_ge(100 * found[kind], h->min_percent[kind] * runs[kind]);
}
END_TEST

/* The second pass (plan.c): random hexagon 1022 on the present hand turns
 * onto its last edge 5.7 mm right of the goal with the left link's corner
 * at the joint on the object's edge, flush with the link, where turning the
 * link moves nothing to first order. The paper's search exhausts its
 * network there; the second pass turns the link on by degenerate_start and
 * slides the object the remaining millimetre. Checked: without the option
 * no path, with it a path that re-checks (check_path replays every edge),
 * some of its edges start where the statics find no sliding direction (the
 * replay without the option stops singular at once) and go on with it. */
START_TEST(degenerate_start_second_pass) {
  wham_scene s;
  ck_assert(random_scene(&PRESENT_HAND, 1022, 6, &s, NULL));
  wham_plan_options opt = wham_plan_options_from_scene(&s);
  opt.max_iterations = GENERATED_ITERATIONS;
  wham_plan_options off = opt;
  off.degenerate_start = 0.0;
  wham_planner *p = NULL;
  wham_plan_report r;
  ck_assert_int_eq(wham_planner_create(&s, &off, &p), WHAM_OK);
  ck_assert_int_eq(wham_planner_run(p, &r), WHAM_OK);
  ck_assert_int_eq(r.outcome, WHAM_PLAN_EXHAUSTED);
  ck_assert_int_eq(r.retried, 0);
  ck_assert_double_gt(r.closest_distance, s.planner.goal_share);
  int first_pass_subgoals = r.subgoals;
  double first_pass_closest = r.closest_distance;
  wham_planner_destroy(p);
  ck_assert_int_eq(wham_planner_create(&s, &opt, &p), WHAM_OK);
  ck_assert_int_eq(wham_planner_run(p, &r), WHAM_OK);
  ck_assert_int_eq(r.outcome, WHAM_PLAN_FOUND);
  ck_assert_int_gt(r.retried, 0);
  ck_assert_int_gt(r.subgoals, first_pass_subgoals);
  check_network(&s, p);
  check_path(&s, p);
  int n = 0, degenerate = 0;
  const int *path = wham_planner_path(p, &n);
  for (int i = 1; i < n; i++) {
    const wham_subgoal *g = wham_planner_subgoal(p, path[i]);
    const wham_subgoal *par = wham_planner_subgoal(p, path[i - 1]);
    wham_contact c[4];
    for (int k = 0; k < 4; k++) c[k] = par->contacts[g->edge_contacts[k]];
    wham_motion m;
    ck_assert_int_eq(wham_plan_move(&s, &off, &par->q, c, g->finger, g->direction, g->travel, false, &m), WHAM_OK);
    if (m.event != WHAM_EVENT_SINGULAR || m.travel != 0.0) continue;
    degenerate++;
    bool feasible = true;
    ck_assert_int_eq(wham_plan_quasi_static(&s, &par->q, c, g->finger, g->direction, opt.mu, opt.f_min,
                                            opt.rcond_min, NULL, NULL, NULL, &feasible),
                     WHAM_ERR_SINGULAR);
    ck_assert_double_gt(g->travel, opt.degenerate_start);
  }
  ck_assert_int_ge(degenerate, 1);
  printf("random hexagon 1022, present hand: first pass exhausted at %d subgoals, %.3f of the tolerance; second "
         "pass: %d choices retried, path of %d subgoals, edges starting degenerate: %d, %d subgoals, %.3f\n",
         first_pass_subgoals, first_pass_closest, r.retried, n, degenerate, r.subgoals,
         r.closest_distance);
  wham_planner_destroy(p);
}
END_TEST

/* A contact change must not put the object into a body (plan_motion.c,
 * successor). Random pentagon 1017 on the level palm, pushed left by the
 * left finger: its vertex 0 runs off the palm's top face at the palm's left
 * corner. The first candidate, vertex 0 on the palm's left side face, keeps
 * every vertex outside the palm, but the object's bottom edge then cuts
 * through the palm's corner (overlap 1.4e-6 m after a 1e-5 rad trial), and
 * the stretch after it ended at once in penetration. The successor is the
 * palm's corner on the object's bottom edge: the object slides on over the
 * corner, checked here by this file's own separating-axis overlap. */
START_TEST(successor_keeps_bodies_apart) {
  wham_scene s;
  ck_assert(random_scene(&LEVEL_PALM, 1017, 5, &s, NULL));
  wham_plan_options opt = wham_plan_options_from_scene(&s);
  wham_planner *p = NULL;
  ck_assert_int_eq(wham_planner_create(&s, &opt, &p), WHAM_OK);
  const wham_subgoal *g0 = wham_planner_subgoal(p, 0);
  ck_assert_int_eq(g0->n_contacts, 4);
  wham_config q = g0->q;
  wham_contact c[4];
  memcpy(c, g0->contacts, sizeof c);
  wham_motion m;
  /* the first X_through changes a link contact; the second is vertex 0 at the palm's corner */
  for (int k = 0; k < 2; k++) {
    ck_assert_int_eq(wham_plan_move(&s, &opt, &q, c, WHAM_LEFT, 1, opt.max_travel, true, &m), WHAM_OK);
    ck_assert_int_eq(m.event, WHAM_EVENT_X_THROUGH);
    ck_assert_double_gt(m.travel, 0.1);
    if (k == 1) {
      const wham_contact *old = &c[m.changed], *nw = &m.contacts[m.changed];
      ck_assert_int_eq(old->body, WHAM_BODY_PALM);
      ck_assert_int_eq(old->kind, WHAM_CONTACT_OBJECT_VERTEX);
      ck_assert_int_eq(old->object_feature, 0);
      ck_assert_int_eq(nw->body, WHAM_BODY_PALM);
      ck_assert_int_eq(nw->kind, WHAM_CONTACT_BODY_VERTEX);
      ck_assert_int_eq(nw->object_feature, 0); /* the object's bottom edge */
    }
    q = m.q;
    memcpy(c, m.contacts, sizeof c);
  }
  ck_assert_double_lt(object_overlap(&s, &q), 1e-9);
  /* short and long steps on from the change stay clear of every body */
  const double steps[] = {1e-5, 1e-4, 1e-3, 0.05};
  for (int k = 0; k < 4; k++) {
    ck_assert_int_eq(wham_plan_move(&s, &opt, &q, c, WHAM_LEFT, 1, steps[k], false, &m), WHAM_OK);
    ck_assert_int_eq(m.event, WHAM_EVENT_NONE);
    ck_assert_double_lt(object_overlap(&s, &m.q), 1e-9);
    ck_assert_double_lt(m.q.x, q.x); /* still sliding left */
  }
  ck_assert_int_eq(wham_plan_move(&s, &opt, &q, c, WHAM_LEFT, 1, opt.max_travel, true, &m), WHAM_OK);
  ck_assert_int_ne(m.event, WHAM_EVENT_PENETRATION);
  ck_assert_double_gt(m.travel, 0.05);
  printf("random pentagon 1017, level palm: over the palm's corner at x %.4f m, then %s after %.3f rad\n", q.x,
         wham_motion_event_name(m.event), m.travel);
  wham_planner_destroy(p);
}
END_TEST

static Suite *suite(void) {
  Suite *s = suite_create("plan");
  TCase *t = tcase_create("rng");
  tcase_add_test(t, rng_splitmix_seeding);
  tcase_add_test(t, rng_uniform_and_below);
  suite_add_tcase(s, t);
  t = tcase_create("motion");
  tcase_add_test(t, crafted_x_through_at_known_angle);
  tcase_add_test(t, crafted_motion_stays_on_constraints);
  tcase_add_test(t, crafted_x_through_other_side);
  tcase_add_test(t, crafted_y_new_at_known_angle);
  tcase_add_test(t, bad_arguments);
  tcase_add_test(t, successor_keeps_bodies_apart);
  suite_add_tcase(s, t);
  t = tcase_create("network");
  tcase_set_timeout(t, 1200);
  tcase_add_test(t, determinism);
  tcase_add_test(t, unreachable_goal_ends);
  tcase_add_test(t, regular_hexagon_is_blocked);
  suite_add_tcase(s, t);
  /* the two long ones are tagged so that ctest runs them as tests of their
   * own (plan_generated, plan_sweeps; CK_INCLUDE_TAGS / CK_EXCLUDE_TAGS) */
  t = tcase_create("generated");
  tcase_set_tags(t, "generated");
  tcase_set_timeout(t, 1200);
  tcase_add_loop_test(t, generated_scenes, 0, 2);
  tcase_add_test(t, degenerate_start_second_pass);
  suite_add_tcase(s, t);
  t = tcase_create("sweeps");
  tcase_set_tags(t, "sweeps");
  tcase_set_timeout(t, 1200);
  tcase_add_loop_test(t, seed_sweep, 0, N_SWEEPS);
  suite_add_tcase(s, t);
  return s;
}

int main(void) {
  SRunner *r = srunner_create(suite());
  srunner_run_all(r, CK_NORMAL);
  int failed = srunner_ntests_failed(r);
  srunner_free(r);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
