/* Contacts: crafted configurations of each kind, and every Jacobian against
 * finite differences of the geometry on random configurations of crafted
 * and shipped scenes. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wham/contact.h"
#include "wham/scene.h"

/* ---- crafted scenes, built in code -------------------------------------- */

static wham_polygon rect(double x0, double y0, double x1, double y1) {
  wham_polygon p = {4, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
  return p;
}

static const wham_polygon LINK = {4, {{0.0, -0.006}, {0.15, -0.006}, {0.15, 0.006}, {0.0, 0.006}}};

/* A 6 x 4 cm box about its centroid on a palm whose top is y = 0. */
static wham_scene box_scene(void) {
  wham_scene s;
  memset(&s, 0, sizeof s);
  snprintf(s.name, sizeof s.name, "crafted-box");
  s.gravity = 9.81;
  s.g_eff = 9.81;
  s.n_palm = 1;
  s.palm[0] = rect(-0.1, -0.03, 0.1, 0.0);
  s.object.polygon = rect(-0.03, -0.02, 0.03, 0.02);
  s.object.mass = 0.2;
  s.object.inertia = wham_polygon_inertia(&s.object.polygon, 0.2);
  s.object.pose = (wham_pose){0.0, 0.02, 0.0};
  return s;
}

static void add_finger(wham_scene *s, int f, double jx, double jy) {
  s->finger[f].present = true;
  s->finger[f].joint = wham_v2(jx, jy);
  s->finger[f].link = LINK;
  s->finger[f].mass = 0.12;
  s->finger[f].limits[0] = -10;
  s->finger[f].limits[1] = 10;
  s->finger[f].torque_limit = 7;
}

static wham_config cfg(double x, double y, double phi, double tl, double tr) {
  wham_config q = {x, y, phi, {tl, tr}};
  return q;
}

static int find(const wham_scene *s, const wham_config *q, wham_contact *c) {
  int n = -1;
  ck_assert_int_eq(wham_contacts_find(s, q, NULL, c, WHAM_MAX_CONTACTS, &n), WHAM_OK);
  return n;
}

static void assert_contact(const wham_contact *c, wham_body body, wham_contact_kind kind, int of,
                           int bf, double nx, double ny) {
  ck_assert_int_eq(c->body, body);
  ck_assert_int_eq(c->kind, kind);
  ck_assert_int_eq(c->object_feature, of);
  ck_assert_int_eq(c->body_feature, bf);
  ck_assert_double_eq_tol(c->normal.x, nx, 1e-12);
  ck_assert_double_eq_tol(c->normal.y, ny, 1e-12);
  ck_assert(c->tangent.x == -c->normal.y);
  ck_assert(c->tangent.y == c->normal.x);
  ck_assert(fabs(c->gap) < 1e-12);
  ck_assert(!c->vertex_vertex);
}

/* Place a finger pointing almost straight down so that its lowest tip
 * vertex touches height y (the joint sits at x = jx). */
static double joint_height_for_tip(double theta, double y) {
  wham_vec2 a = wham_rotate(theta, LINK.v[1]), b = wham_rotate(theta, LINK.v[2]);
  return y - fmin(a.y, b.y);
}

START_TEST(resting_edge) {
  wham_scene s = box_scene();
  wham_config q = cfg(0.0, 0.02, 0.0, 0, 0);
  wham_contact c[WHAM_MAX_CONTACTS];
  ck_assert_int_eq(find(&s, &q, c), 2);
  assert_contact(&c[0], WHAM_BODY_PALM, WHAM_CONTACT_OBJECT_VERTEX, 0, 2, 0.0, 1.0);
  assert_contact(&c[1], WHAM_BODY_PALM, WHAM_CONTACT_OBJECT_VERTEX, 1, 2, 0.0, 1.0);
  ck_assert_double_eq_tol(c[0].point.x, -0.03, 1e-15);
  ck_assert_double_eq_tol(c[1].point.x, 0.03, 1e-15);
  /* lifted by 1 mm: no contact; sunk by 1 um (inside the default margin): still two */
  q.y = 0.021;
  ck_assert_int_eq(find(&s, &q, c), 0);
  q.y = 0.02 - 0.5e-6;
  ck_assert_int_eq(find(&s, &q, c), 2);
  ck_assert_double_eq_tol(c[0].gap, -0.5e-6, 1e-15);
}
END_TEST

START_TEST(finger_vertex_on_object_edge) {
  wham_scene s = box_scene();
  double th = -WHAM_PI / 2 + 0.1;
  add_finger(&s, WHAM_LEFT, 0.0, joint_height_for_tip(th, 0.04));
  wham_config q = cfg(0.0, 0.02, 0.0, th, 0);
  wham_contact c[WHAM_MAX_CONTACTS];
  ck_assert_int_eq(find(&s, &q, c), 3);
  /* box top edge is edge 2; the touching tip vertex of the link is vertex 1 */
  assert_contact(&c[2], WHAM_BODY_LEFT, WHAM_CONTACT_BODY_VERTEX, 2, 1, 0.0, -1.0);
  ck_assert_double_eq_tol(c[2].point.y, 0.04, 1e-15);
}
END_TEST

START_TEST(object_vertex_on_finger_edge) {
  wham_scene s = box_scene();
  add_finger(&s, WHAM_RIGHT, -0.12, 0.06);
  /* turn the box by 0.3 rad and put its highest vertex on the link's lower face y = 0.054 */
  double phi = 0.3;
  wham_vec2 top = wham_rotate(phi, s.object.polygon.v[2]);
  wham_config q = cfg(0.0, 0.054 - top.y, phi, 0, 0.0);
  wham_contact c[WHAM_MAX_CONTACTS];
  ck_assert_int_eq(find(&s, &q, c), 1);
  assert_contact(&c[0], WHAM_BODY_RIGHT, WHAM_CONTACT_OBJECT_VERTEX, 2, 0, 0.0, -1.0);
}
END_TEST

START_TEST(edge_edge_as_two_contacts) {
  wham_scene s = box_scene();
  /* link pointing straight down, its tip edge flat on the box's top edge */
  add_finger(&s, WHAM_LEFT, 0.0, 0.04 + 0.15);
  wham_config q = cfg(0.0, 0.02, 0.0, -WHAM_PI / 2, 0);
  wham_contact c[WHAM_MAX_CONTACTS];
  ck_assert_int_eq(find(&s, &q, c), 4);
  assert_contact(&c[2], WHAM_BODY_LEFT, WHAM_CONTACT_BODY_VERTEX, 2, 1, 0.0, -1.0);
  assert_contact(&c[3], WHAM_BODY_LEFT, WHAM_CONTACT_BODY_VERTEX, 2, 2, 0.0, -1.0);
}
END_TEST

START_TEST(five_contacts) {
  wham_scene s = box_scene();
  s.n_palm = 2;
  s.palm[1] = rect(-0.06, 0.005, -0.03, 0.1); /* a wall on the left, clear of the floor */
  double th = -WHAM_PI / 2 + 0.1;
  add_finger(&s, WHAM_RIGHT, 0.0, joint_height_for_tip(th, 0.04));
  wham_config q = cfg(0.0, 0.02, 0.0, 0, th);
  wham_contact c[WHAM_MAX_CONTACTS];
  ck_assert_int_eq(find(&s, &q, c), 5);
  assert_contact(&c[0], WHAM_BODY_PALM, WHAM_CONTACT_OBJECT_VERTEX, 0, 2, 0.0, 1.0);
  assert_contact(&c[1], WHAM_BODY_PALM, WHAM_CONTACT_OBJECT_VERTEX, 1, 2, 0.0, 1.0);
  /* the wall: box vertex 3 on wall edge 1, wall vertex 1 on box edge 3 */
  assert_contact(&c[2], WHAM_BODY_PALM, WHAM_CONTACT_OBJECT_VERTEX, 3, 1, 1.0, 0.0);
  ck_assert_int_eq(c[2].body_index, 1);
  assert_contact(&c[3], WHAM_BODY_PALM, WHAM_CONTACT_BODY_VERTEX, 3, 1, 1.0, 0.0);
  assert_contact(&c[4], WHAM_BODY_RIGHT, WHAM_CONTACT_BODY_VERTEX, 2, 1, 0.0, -1.0);
}
END_TEST

START_TEST(vertex_vertex_is_flagged) {
  wham_scene s = box_scene();
  /* link pointing down; its tip vertex 2, local (0.15, 0.006), sits on the box corner (0.03, 0.04) */
  add_finger(&s, WHAM_LEFT, 0.03 - 0.006, 0.04 + 0.15);
  wham_config q = cfg(0.0, 0.02, 0.0, -WHAM_PI / 2, 0);
  wham_contact c[WHAM_MAX_CONTACTS];
  int n = find(&s, &q, c);
  ck_assert_int_eq(n, 4);
  int vv = 0, tip = 0;
  for (int i = 2; i < n; i++) {
    if (c[i].vertex_vertex) {
      vv++;
      ck_assert_int_eq(c[i].object_feature, 2);
      ck_assert_int_eq(c[i].kind, WHAM_CONTACT_OBJECT_VERTEX);
    } else {
      tip++;
      ck_assert_int_eq(c[i].kind, WHAM_CONTACT_BODY_VERTEX);
      ck_assert_int_eq(c[i].body_feature, 1);
    }
  }
  ck_assert_int_eq(vv, 1);
  ck_assert_int_eq(tip, 1);
}
END_TEST

START_TEST(capacity_is_reported) {
  wham_scene s = box_scene();
  wham_config q = cfg(0.0, 0.02, 0.0, 0, 0);
  wham_contact c[1];
  int n = 0;
  ck_assert_int_eq(wham_contacts_find(&s, &q, NULL, c, 1, &n), WHAM_ERR_LIMIT);
  ck_assert_int_eq(n, 1);
  ck_assert_int_eq(wham_contacts_find(NULL, &q, NULL, c, 1, &n), WHAM_ERR_INVALID_ARG);
}
END_TEST

/* ---- finite differences of the geometry -------------------------------- */

static double urand(unsigned *seed, double lo, double hi) {
  *seed = *seed * 1103515245u + 12345u;
  return lo + (hi - lo) * ((*seed >> 8) & 0xffffff) / (double)0xffffff;
}

static void perturb(wham_config *q, int k, double h) {
  switch (k) {
    case 0: q->x += h; break;
    case 1: q->y += h; break;
    case 2: q->phi += h; break;
    default: q->theta[k - 3] += h; break;
  }
}

/* A material point's world position after the move q0 -> q1 of the body
 * that carries it, computed here from the poses alone. */
static wham_vec2 carried(const wham_scene *s, wham_body body, bool on_object, const wham_config *q0,
                         const wham_config *q1, wham_vec2 r) {
  double x0, y0, a0, x1, y1, a1;
  if (on_object) {
    x0 = q0->x; y0 = q0->y; a0 = q0->phi;
    x1 = q1->x; y1 = q1->y; a1 = q1->phi;
  } else if (body == WHAM_BODY_PALM) {
    return r;
  } else {
    int f = body == WHAM_BODY_LEFT ? 0 : 1;
    x0 = x1 = s->finger[f].joint.x;
    y0 = y1 = s->finger[f].joint.y;
    a0 = q0->theta[f];
    a1 = q1->theta[f];
  }
  double dx = r.x - x0, dy = r.y - y0, da = a1 - a0;
  return wham_v2(x1 + cos(da) * dx - sin(da) * dy, y1 + sin(da) * dx + cos(da) * dy);
}

/* Check one contact's rows of [Gn^T -Jn] and [Gt^T -Jt] against central
 * differences of its gap and of its tangential displacement. */
static double fd_error(const wham_scene *s, const wham_config *q, const wham_contact *c) {
  double Gn[3], Gt[3], Jn[2], Jt[2];
  ck_assert_int_eq(wham_contact_matrices(s, q, c, 1, Gn, Gt, Jn, Jt), WHAM_OK);
  double an_n[5] = {Gn[0], Gn[1], Gn[2], -Jn[0], -Jn[1]};
  double an_t[5] = {Gt[0], Gt[1], Gt[2], -Jt[0], -Jt[1]};
  const double h = 1e-6;
  double worst = 0.0, scale_n = 0.0, scale_t = 0.0, err_n = 0.0, err_t = 0.0;
  for (int k = 0; k < 5; k++) {
    wham_config qp = *q, qm = *q;
    perturb(&qp, k, h);
    perturb(&qm, k, -h);
    double gp = wham_contact_update(s, &qp, c).gap, gm = wham_contact_update(s, &qm, c).gap;
    double fd_n = (gp - gm) / (2 * h);
    bool obj_vertex = c->kind == WHAM_CONTACT_OBJECT_VERTEX;
    (void)obj_vertex;
    /* tangential displacement of the object's material point at r relative
     * to the body's material point at r, along the tangent at q */
    wham_vec2 rop = carried(s, c->body, true, q, &qp, c->point);
    wham_vec2 rom = carried(s, c->body, true, q, &qm, c->point);
    wham_vec2 rbp = carried(s, c->body, false, q, &qp, c->point);
    wham_vec2 rbm = carried(s, c->body, false, q, &qm, c->point);
    double fd_t = (wham_dot(c->tangent, wham_sub(rop, rbp)) - wham_dot(c->tangent, wham_sub(rom, rbm))) / (2 * h);
    err_n = fmax(err_n, fabs(fd_n - an_n[k]));
    err_t = fmax(err_t, fabs(fd_t - an_t[k]));
    scale_n = fmax(scale_n, fabs(an_n[k]));
    scale_t = fmax(scale_t, fabs(an_t[k]));
  }
  worst = fmax(err_n / scale_n, err_t / scale_t);
  return worst;
}

/* Every vertex-edge feature pair of the object against every hand body. */
static int all_pairs(const wham_scene *s, const wham_config *q, wham_contact *out, int max) {
  int n = 0;
  wham_polygon O = wham_object_world(s, q);
  for (int b = 0; b < s->n_palm + 2; b++) {
    wham_body body = b < s->n_palm ? WHAM_BODY_PALM : (b == s->n_palm ? WHAM_BODY_LEFT : WHAM_BODY_RIGHT);
    int f = body == WHAM_BODY_LEFT ? 0 : 1;
    if (body != WHAM_BODY_PALM && !s->finger[f].present) continue;
    wham_polygon B = body == WHAM_BODY_PALM ? s->palm[b] : wham_link_world(s, q, f);
    for (int kind = 0; kind < 2; kind++) {
      int nv = kind == 0 ? O.n : B.n, ne = kind == 0 ? B.n : O.n;
      for (int v = 0; v < nv; v++)
        for (int e = 0; e < ne && n < max; e++) {
          wham_contact c;
          memset(&c, 0, sizeof c);
          c.body = body;
          c.body_index = body == WHAM_BODY_PALM ? b : 0;
          c.kind = kind == 0 ? WHAM_CONTACT_OBJECT_VERTEX : WHAM_CONTACT_BODY_VERTEX;
          c.object_feature = kind == 0 ? v : e;
          c.body_feature = kind == 0 ? e : v;
          out[n++] = wham_contact_update(s, q, &c);
        }
    }
  }
  return n;
}

static void fd_check_scene(const wham_scene *s, unsigned seed, int configs) {
  static wham_contact pairs[2048];
  wham_config q0 = wham_scene_initial_config(s);
  double worst = 0.0;
  int checked = 0;
  for (int k = 0; k < configs; k++) {
    wham_config q = q0;
    q.x += urand(&seed, -0.02, 0.02);
    q.y += urand(&seed, -0.02, 0.02);
    q.phi += urand(&seed, -1.0, 1.0);
    q.theta[0] += urand(&seed, -0.5, 0.5);
    q.theta[1] += urand(&seed, -0.5, 0.5);
    int n = all_pairs(s, &q, pairs, 2048);
    for (int i = 0; i < n; i++) {
      double e = fd_error(s, &q, &pairs[i]);
      if (e > worst) worst = e;
      checked++;
    }
  }
  ck_assert_msg(checked > 0, "no feature pairs checked");
  ck_assert_msg(worst < 1e-6, "%s: worst relative Jacobian error %.3e over %d pairs", s->name, worst, checked);
}

START_TEST(jacobians_crafted) {
  wham_scene s = box_scene();
  add_finger(&s, WHAM_LEFT, -0.1, 0.0);
  add_finger(&s, WHAM_RIGHT, 0.1, 0.0);
  s.finger[WHAM_LEFT].angle = 0.9;
  s.finger[WHAM_RIGHT].angle = 2.2;
  fd_check_scene(&s, 11u, 40);
}
END_TEST

static const char *const SHIPPED[] = {"paper_hexagon.yaml", "regular_hexagon.yaml", "pentagon.yaml"};

static wham_scene load_shipped(int i) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", WHAM_SCENES, SHIPPED[i]);
  wham_scene s;
  wham_error e;
  wham_status st = wham_scene_load(path, &s, &e);
  ck_assert_msg(st == WHAM_OK, "%s:%d: %s", e.file, e.line, e.message);
  return s;
}

START_TEST(jacobians_shipped) {
  wham_scene s = load_shipped(_i);
  fd_check_scene(&s, 1000u + (unsigned)_i, 100);
}
END_TEST

/* The shipped scenes start in a four-contact configuration: the object's
 * edge 0 on the palm and one contact on each finger, nothing penetrating. */
START_TEST(shipped_initial_four_contacts) {
  wham_scene s = load_shipped(_i);
  wham_config q = wham_scene_initial_config(&s);
  wham_contact c[WHAM_MAX_CONTACTS];
  int n = find(&s, &q, c);
  ck_assert_int_eq(n, 4);
  ck_assert_int_eq(c[0].body, WHAM_BODY_PALM);
  ck_assert_int_eq(c[1].body, WHAM_BODY_PALM);
  ck_assert_int_eq(c[2].body, WHAM_BODY_LEFT);
  ck_assert_int_eq(c[3].body, WHAM_BODY_RIGHT);
  for (int i = 0; i < n; i++) {
    ck_assert_msg(fabs(c[i].gap) < 1e-9, "contact %d gap %.3e", i, c[i].gap);
    ck_assert(!c[i].vertex_vertex);
  }
  ck_assert(wham_config_penetration(&s, &q, NULL, NULL) < 1e-9);
}
END_TEST

int main(void) {
  Suite *su = suite_create("contact");
  TCase *tc = tcase_create("crafted");
  tcase_add_test(tc, resting_edge);
  tcase_add_test(tc, finger_vertex_on_object_edge);
  tcase_add_test(tc, object_vertex_on_finger_edge);
  tcase_add_test(tc, edge_edge_as_two_contacts);
  tcase_add_test(tc, five_contacts);
  tcase_add_test(tc, vertex_vertex_is_flagged);
  tcase_add_test(tc, capacity_is_reported);
  suite_add_tcase(su, tc);
  TCase *fd = tcase_create("jacobians");
  tcase_set_timeout(fd, 60);
  tcase_add_test(fd, jacobians_crafted);
  tcase_add_loop_test(fd, jacobians_shipped, 0, 3);
  tcase_add_loop_test(fd, shipped_initial_four_contacts, 0, 3);
  suite_add_tcase(su, fd);
  SRunner *sr = srunner_create(su);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
