/* Dynamics: one step of eqs. (9)-(14) against closed-form mechanics, the
 * structure of the mixed LCP (13), and residuals recomputed here from the
 * contact points and normals (no code shared with dynamics.c). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wham/contact.h"
#include "wham/dynamics.h"
#include "wham/scene.h"

#define G 9.81
#define H 1e-3

static wham_polygon rect(double x0, double y0, double x1, double y1) {
  wham_polygon p = {4, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
  return p;
}

/* A 6 x 4 cm box of 0.2 kg about its centroid on a wide palm whose top is y = 0. */
static wham_scene box_scene(void) {
  wham_scene s = wham_scene_default();
  snprintf(s.name, sizeof s.name, "dyn-box");
  s.gravity = G;
  s.g_eff = G;
  s.n_palm = 1;
  s.palm[0] = rect(-0.5, -0.03, 0.5, 0.0);
  s.object.polygon = rect(-0.03, -0.02, 0.03, 0.02);
  s.object.mass = 0.2;
  s.object.inertia = wham_polygon_inertia(&s.object.polygon, 0.2);
  s.object.pose = (wham_pose){0.0, 0.02, 0.0};
  return s;
}

static void add_finger(wham_scene *s, int f, wham_vec2 joint, double length) {
  wham_finger *fi = &s->finger[f];
  fi->present = true;
  fi->joint = joint;
  fi->link = rect(0.0, -0.006, length, 0.006);
  fi->mass = 0.12;
  fi->com = wham_polygon_centroid(&fi->link);
  fi->inertia = wham_polygon_inertia_about(&fi->link, fi->mass, wham_v2(0, 0));
  fi->limits[0] = -10;
  fi->limits[1] = 10;
  fi->torque_limit = 7;
}

static wham_config cfg(double x, double y, double phi, double tl, double tr) {
  wham_config q = {x, y, phi, {tl, tr}};
  return q;
}

static int find(const wham_scene *s, const wham_config *q, wham_contact *c) {
  int n = -1;
  wham_contact_options o = wham_contact_options_default();
  o.margin = 1e-7;
  ck_assert_int_eq(wham_contacts_find(s, q, &o, c, WHAM_DYN_MAX_CONTACTS, &n), WHAM_OK);
  return n;
}

static wham_dyn_problem problem(const wham_scene *s, wham_config q, const wham_contact *c, int n,
                                const double *mu, int T) {
  wham_dyn_problem p;
  memset(&p, 0, sizeof p);
  p.scene = s;
  p.q = q;
  p.contacts = c;
  p.n = n;
  p.mu = mu;
  p.torque_finger = T;
  p.h = H;
  return p;
}

/* ---- independent residual helpers --------------------------------------- */

/* Natural-map residual of the mixed LCP blocks at (u, z). */
static double mlcp_residual(const wham_mlcp *m, const double *u, const double *z) {
  double r = 0.0;
  for (int i = 0; i < m->nf; i++) {
    double s = m->a[i];
    for (int j = 0; j < m->nf; j++) s += m->A[i * m->nf + j] * u[j];
    for (int j = 0; j < m->n; j++) s += m->C[i * m->n + j] * z[j];
    r = fmax(r, fabs(s));
  }
  for (int i = 0; i < m->n; i++) {
    double s = m->b[i];
    for (int j = 0; j < m->nf; j++) s += m->D[i * m->nf + j] * u[j];
    for (int j = 0; j < m->n; j++) s += m->B[i * m->n + j] * z[j];
    r = fmax(r, fabs(fmin(z[i], s)));
  }
  return r;
}

/* Newton-Euler balance of the object over the step, from the contact points
 * and normals directly: m dv = sum (n p_n + t p_t) + h g_O, likewise for the
 * angular momentum about the centroid. Returns the largest error [N s]. */
static double object_balance(const wham_scene *s, const wham_dyn_problem *p, const wham_dyn_result *r) {
  double F[3] = {0.0, -s->object.mass * s->g_eff * p->h, 0.0};
  wham_vec2 c = wham_v2(p->q.x, p->q.y);
  for (int i = 0; i < r->n; i++) {
    const wham_contact *k = &p->contacts[i];
    double pt = r->p_f[i] - r->p_f[r->n + i];
    wham_vec2 imp = wham_add(wham_scale(r->p_n[i], k->normal), wham_scale(pt, k->tangent));
    wham_vec2 d = wham_sub(k->point, c);
    F[0] += imp.x;
    F[1] += imp.y;
    F[2] += d.x * imp.y - d.y * imp.x;
  }
  double mm[3] = {s->object.mass, s->object.mass, s->object.inertia};
  double e = 0.0;
  for (int k = 0; k < 3; k++) e = fmax(e, fabs(mm[k] * (r->x_dot[k] - p->x_dot[k]) - F[k]));
  return e;
}

/* ---- free motion -------------------------------------------------------- */

START_TEST(free_fall_no_contacts) {
  wham_scene s = box_scene();
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  ck_assert_ptr_nonnull(ws);
  wham_dyn_problem p = problem(&s, cfg(0, 0.5, 0.3, 0, 0), NULL, 0, NULL, -1);
  p.x_dot[0] = 0.25;
  p.x_dot[1] = -0.5;
  p.x_dot[2] = 2.0;
  wham_dyn_result r;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  ck_assert_int_eq(r.lcp.outcome, WHAM_LCP_SOLVED);
  ck_assert_double_eq_tol(r.x_dot[0], 0.25, 1e-14);
  ck_assert_double_eq_tol(r.x_dot[1], -0.5 - G * H, 1e-14);
  ck_assert_double_eq_tol(r.x_dot[2], 2.0, 1e-14);
  ck_assert(!r.all_sliding);
  wham_dyn_workspace_destroy(ws);
  wham_dyn_workspace_destroy(NULL);
}
END_TEST

/* A free finger: I theta'' = tau - g_h, with gravity turning a finger that
 * points right (com right of the joint) clockwise. */
START_TEST(free_finger_torque_sign) {
  wham_scene s = box_scene();
  add_finger(&s, WHAM_LEFT, wham_v2(-0.2, 0.3), 0.15);
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  double I = s.finger[0].inertia;
  double gh = 0.12 * G * 0.075; /* m g times the com's lever at theta = 0 */
  double taus[3] = {0.0, gh, 0.5};
  for (int k = 0; k < 3; k++) {
    wham_dyn_problem p = problem(&s, cfg(0, 0.5, 0, 0, 0), NULL, 0, NULL, WHAM_LEFT);
    p.tau_T = taus[k];
    p.theta_dot[WHAM_LEFT] = 0.1;
    wham_dyn_result r;
    ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
    ck_assert_double_eq_tol(r.theta_dot[WHAM_LEFT], 0.1 + H * (taus[k] - gh) / I, 1e-12);
  }
  wham_dyn_workspace_destroy(ws);
}
END_TEST

/* ---- a box on the palm: resting, sliding, stopping, lifting ------------- */

START_TEST(box_at_rest_rolling) {
  wham_scene s = box_scene();
  wham_config q = cfg(0.01, 0.02, 0, 0, 0);
  wham_contact c[WHAM_DYN_MAX_CONTACTS];
  int n = find(&s, &q, c);
  ck_assert_int_eq(n, 2);
  double mu[2] = {0.3, 0.3};
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  wham_dyn_problem p = problem(&s, q, c, n, mu, -1);
  wham_dyn_result r;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  for (int k = 0; k < 3; k++) ck_assert(fabs(r.x_dot[k]) < 1e-12);
  /* symmetric support: each corner carries half the weight */
  ck_assert_double_eq_tol(r.p_n[0], 0.5 * 0.2 * G * H, 1e-12);
  ck_assert_double_eq_tol(r.p_n[1], 0.5 * 0.2 * G * H, 1e-12);
  ck_assert_int_eq(r.mode[0], WHAM_MODE_ROLLING);
  ck_assert_int_eq(r.mode[1], WHAM_MODE_ROLLING);
  ck_assert(!r.all_sliding);
  ck_assert(object_balance(&s, &p, &r) < 1e-14);
  wham_dyn_workspace_destroy(ws);
}
END_TEST

/* Moving right at v0 with friction mu: slides and loses mu g h per step. The
 * tangent of the palm's normal (0, 1) is (-1, 0), so moving right is
 * sliding along -t and friction pushes along +t (p_f+). */
START_TEST(box_sliding_decelerates) {
  wham_scene s = box_scene();
  wham_config q = cfg(0, 0.02, 0, 0, 0);
  wham_contact c[WHAM_DYN_MAX_CONTACTS];
  int n = find(&s, &q, c);
  double mu[2] = {0.4, 0.4};
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  wham_dyn_problem p = problem(&s, q, c, n, mu, -1);
  p.x_dot[0] = 0.3;
  wham_dyn_result r;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  ck_assert_double_eq_tol(r.x_dot[0], 0.3 - 0.4 * G * H, 1e-12);
  ck_assert(fabs(r.x_dot[1]) < 1e-12 && fabs(r.x_dot[2]) < 1e-12);
  for (int i = 0; i < 2; i++) {
    ck_assert_int_eq(r.mode[i], WHAM_MODE_SLIDING_NEG);
    ck_assert_double_eq_tol(r.sigma[i], r.x_dot[0], 1e-12);
    ck_assert_double_eq_tol(r.p_f[i], 0.4 * r.p_n[i], 1e-14);
    ck_assert(r.p_f[n + i] < 1e-14);
  }
  ck_assert(r.all_sliding);
  ck_assert(object_balance(&s, &p, &r) < 1e-14);
  /* moving left: sliding + */
  p.x_dot[0] = -0.3;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  ck_assert_double_eq_tol(r.x_dot[0], -0.3 + 0.4 * G * H, 1e-12);
  ck_assert_int_eq(r.mode[0], WHAM_MODE_SLIDING_POS);
  ck_assert_int_eq(r.mode[1], WHAM_MODE_SLIDING_POS);
  /* slower than mu g h: friction stops it within the step (rolling) */
  p.x_dot[0] = 0.5 * 0.4 * G * H;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  ck_assert(fabs(r.x_dot[0]) < 1e-12);
  ck_assert_int_eq(r.mode[0], WHAM_MODE_ROLLING);
  ck_assert(object_balance(&s, &p, &r) < 1e-14);
  wham_dyn_workspace_destroy(ws);
}
END_TEST

START_TEST(box_lifting_breaks) {
  wham_scene s = box_scene();
  wham_config q = cfg(0, 0.02, 0, 0, 0);
  wham_contact c[WHAM_DYN_MAX_CONTACTS];
  int n = find(&s, &q, c);
  double mu[2] = {0.4, 0.4};
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  wham_dyn_problem p = problem(&s, q, c, n, mu, -1);
  p.x_dot[1] = 0.2;
  wham_dyn_result r;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  ck_assert_double_eq_tol(r.x_dot[1], 0.2 - G * H, 1e-12);
  ck_assert_int_eq(r.mode[0], WHAM_MODE_BREAKING);
  ck_assert_int_eq(r.mode[1], WHAM_MODE_BREAKING);
  ck_assert(r.p_n[0] == 0.0 && r.p_n[1] == 0.0);
  /* spinning up about the left corner: the right corner breaks, the left one stays */
  p.x_dot[1] = 0.0;
  p.x_dot[2] = 5.0;           /* phi' about the centroid */
  p.x_dot[0] = -5.0 * 0.02;   /* so that the left corner (-0.03, 0) is at rest: v + w x (r - c) = 0 */
  p.x_dot[1] = 5.0 * 0.03;    /* and the right corner rises at 5 * 0.06 m/s */
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  ck_assert_int_eq(r.mode[1], WHAM_MODE_BREAKING);
  ck_assert(r.mode[0] != WHAM_MODE_BREAKING);
  ck_assert(r.p_n[0] > 0.0);
  ck_assert(object_balance(&s, &p, &r) < 1e-13);
  wham_dyn_workspace_destroy(ws);
}
END_TEST

/* ---- a box pressed by a finger with a known torque ---------------------- */

/* The left finger, almost straight down, presses its tip on the box's top
 * edge at x = xt: statics gives the tip force F = (g_h - tau) / lever with
 * lever = (r - p).x, and the two palm corners share m g + F by moments. */
START_TEST(box_pressed_by_finger) {
  wham_scene s = box_scene();
  double th = -WHAM_PI / 2 + 0.25;
  wham_vec2 tip = wham_rotate(th, wham_v2(0.1, -0.006)); /* lowest vertex of a 0.1 m link */
  double xt = 0.01;
  add_finger(&s, WHAM_LEFT, wham_v2(xt - tip.x, 0.04 - tip.y), 0.1);
  wham_config q = cfg(0, 0.02, 0, th, 0);
  wham_contact c[WHAM_DYN_MAX_CONTACTS];
  int n = find(&s, &q, c);
  ck_assert_int_eq(n, 3);
  ck_assert_int_eq(c[2].body, WHAM_BODY_LEFT);
  double mu[3] = {0.5, 0.5, 0.0};
  double gh[2];
  wham_scene_gravity_torques(&s, q.theta, gh);
  double tau = -0.3;
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  wham_dyn_problem p = problem(&s, q, c, n, mu, WHAM_LEFT);
  p.tau_T = tau;
  wham_dyn_result r;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  double lever = xt - s.finger[0].joint.x;
  double F = (gh[0] - tau) / lever;
  ck_assert(F > 0);
  ck_assert_double_eq_tol(r.p_n[2] / H, F, 1e-9 * F);
  /* palm corners at x = -0.03 and 0.03: moments about the centroid */
  double W = 0.2 * G + F;
  double right = (W * 0.5 + F * xt / 0.06) , left = W - right;
  ck_assert_double_eq_tol(r.p_n[0] / H, left, 1e-9 * W);
  ck_assert_double_eq_tol(r.p_n[1] / H, right, 1e-9 * W);
  ck_assert(fabs(r.theta_dot[0]) < 1e-12);
  for (int k = 0; k < 3; k++) ck_assert(fabs(r.x_dot[k]) < 1e-12);
  ck_assert(object_balance(&s, &p, &r) < 1e-13);
  /* a torque that lifts the finger (tau > g_h) breaks the tip contact */
  p.tau_T = gh[0] + 0.2;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  ck_assert_int_eq(r.mode[2], WHAM_MODE_BREAKING);
  ck_assert_double_eq_tol(r.theta_dot[0], H * 0.2 / s.finger[0].inertia, 1e-12);
  wham_dyn_workspace_destroy(ws);
}
END_TEST

/* ---- pushing at constant speed (prescribed finger) ---------------------- */

/* The right finger, nearly vertical, is velocity-controlled and pushes the
 * box leftwards at a constant speed with its tip on the box's right face
 * (its joint rate is set each step from the geometry so that the tip's
 * horizontal speed stays at v). The finger-box contact is frictionless; the
 * palm has mu. Over 200 steps with the geometry updated, the box moves with
 * the tip, and the joint torque beyond gravity, (r - p) x n p_n / h, equals
 * the friction force mu m g times the lever arm |(r - p).y|; without
 * friction no force is needed beyond the first step's inertia. */
static void push_run(double mu_palm) {
  wham_scene s = box_scene();
  double th = -WHAM_PI / 2 - 0.1;
  wham_vec2 tip = wham_rotate(th, wham_v2(0.05, -0.006)); /* the leftmost vertex at this angle */
  add_finger(&s, WHAM_RIGHT, wham_v2(0.03 - tip.x, 0.02 - tip.y), 0.05);
  wham_config q = cfg(0, 0.02, 0, 0, th);
  const double v = -0.05, m = 0.2;
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  wham_dyn_options o = wham_dyn_options_default();
  o.gap_factor = 1.0;
  double xdot[3] = {0, 0, 0};
  double worst_rel = 0.0, worst_free = 0.0;
  for (int step = 0; step < 200; step++) {
    wham_contact c[WHAM_DYN_MAX_CONTACTS];
    wham_contact_options co = wham_contact_options_default();
    co.margin = 1e-5;
    int n = -1;
    ck_assert_int_eq(wham_contacts_find(&s, &q, &co, c, WHAM_DYN_MAX_CONTACTS, &n), WHAM_OK);
    ck_assert_int_eq(n, 3);
    ck_assert_int_eq(c[2].body, WHAM_BODY_RIGHT);
    wham_vec2 rp = wham_sub(c[2].point, s.finger[1].joint);
    double thdot = -v / rp.y; /* (w x (r - p)).x = -w (r - p).y = v */
    double mu[3] = {mu_palm, mu_palm, 0.0};
    wham_dyn_problem p = problem(&s, q, c, n, mu, -1);
    memcpy(p.x_dot, xdot, sizeof xdot);
    p.theta_dot[WHAM_RIGHT] = thdot;
    wham_dyn_result r;
    ck_assert_int_eq(wham_dyn_step(ws, &p, &o, NULL, &r), WHAM_OK);
    ck_assert_double_eq_tol(r.x_dot[0], v, 0.01 * fabs(v));
    double torque = (rp.x * c[2].normal.y - rp.y * c[2].normal.x) * r.p_n[2] / H;
    if (step == 0) {
      /* from rest to the tip's speed in one step: the box's inertia */
      ck_assert_double_eq_tol(r.p_n[2], m * fabs(r.x_dot[0]) + mu_palm * m * G * H, 1e-3 * m * fabs(v));
    } else if (mu_palm == 0.0) {
      worst_free = fmax(worst_free, r.p_n[2] / H);
    } else {
      double expect = mu_palm * m * G * fabs(rp.y);
      worst_rel = fmax(worst_rel, fabs(fabs(torque) - expect) / expect);
    }
    ck_assert(object_balance(&s, &p, &r) < 1e-12);
    memcpy(xdot, r.x_dot, sizeof xdot);
    q.x += H * xdot[0];
    q.y += H * xdot[1];
    q.phi += H * xdot[2];
    q.theta[WHAM_RIGHT] += H * thdot;
  }
  ck_assert(q.x < -0.009);
  if (mu_palm == 0.0) ck_assert_msg(worst_free < 1e-3 * m * G, "push force %g N", worst_free);
  else ck_assert_msg(worst_rel < 0.01, "torque off by %g", worst_rel);
  wham_dyn_workspace_destroy(ws);
}

START_TEST(push_frictionless) { push_run(0.0); }
END_TEST

START_TEST(push_with_friction) { push_run(0.3); }
END_TEST

/* The paper's presumption, checked for a given torque: the box is pushed
 * left along the palm by the velocity-controlled right finger while the
 * torque-controlled left finger presses its tip on the box's top edge
 * (frictionless tip contacts). By hand: both palm corners slide along +t
 * (t = (-1, 0) there), the left tip slides along -t (t = (1, 0) on the top
 * edge, the box moves left under it), and the right tip slides along the
 * box's face with the sign of its vertical speed. All four slide; a torque
 * that lifts the left finger breaks its contact instead. */
START_TEST(all_sliding_presumption) {
  wham_scene s = box_scene();
  double thr = -WHAM_PI / 2 - 0.1;
  wham_vec2 tip_r = wham_rotate(thr, wham_v2(0.05, -0.006));
  add_finger(&s, WHAM_RIGHT, wham_v2(0.03 - tip_r.x, 0.02 - tip_r.y), 0.05);
  double thl = -WHAM_PI / 2 + 0.25;
  wham_vec2 tip_l = wham_rotate(thl, wham_v2(0.1, -0.006));
  add_finger(&s, WHAM_LEFT, wham_v2(0.0 - tip_l.x, 0.04 - tip_l.y), 0.1);
  wham_config q = cfg(0, 0.02, 0, thl, thr);
  wham_contact c[WHAM_DYN_MAX_CONTACTS];
  int n = find(&s, &q, c);
  ck_assert_int_eq(n, 4);
  ck_assert_int_eq(c[2].body, WHAM_BODY_LEFT);
  ck_assert_int_eq(c[3].body, WHAM_BODY_RIGHT);
  const double v = -0.05;
  wham_vec2 rp = wham_sub(c[3].point, s.finger[WHAM_RIGHT].joint);
  double thdot = -v / rp.y;
  double mu[4] = {0.3, 0.3, 0.0, 0.0};
  double gh[2];
  wham_scene_gravity_torques(&s, q.theta, gh);
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  wham_dyn_problem p = problem(&s, q, c, n, mu, WHAM_LEFT);
  p.tau_T = -0.3;
  p.x_dot[0] = v;
  p.theta_dot[WHAM_RIGHT] = thdot;
  wham_dyn_result r;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  /* the right tip's vertical speed w (r - p).x decides its sliding sign:
   * v_t = t . (v_object - v_tip) with t = (0, -1) on the box's right face */
  double tip_vy = thdot * rp.x;
  wham_contact_mode right_mode = tip_vy > 0 ? WHAM_MODE_SLIDING_POS : WHAM_MODE_SLIDING_NEG;
  ck_assert(fabs(tip_vy) > 1e-3);
  ck_assert_int_eq(r.mode[0], WHAM_MODE_SLIDING_POS);
  ck_assert_int_eq(r.mode[1], WHAM_MODE_SLIDING_POS);
  ck_assert_int_eq(r.mode[2], WHAM_MODE_SLIDING_NEG);
  ck_assert_int_eq(r.mode[3], right_mode);
  ck_assert(r.all_sliding);
  for (int i = 0; i < 4; i++) ck_assert(r.p_n[i] > 0.0);
  ck_assert(object_balance(&s, &p, &r) < 1e-12);
  p.tau_T = gh[WHAM_LEFT] + 0.5;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  ck_assert_int_eq(r.mode[2], WHAM_MODE_BREAKING);
  ck_assert(!r.all_sliding);
  wham_dyn_workspace_destroy(ws);
}
END_TEST

/* ---- the LCP itself ----------------------------------------------------- */

START_TEST(mlcp_structure) {
  wham_scene s = box_scene();
  double th = -WHAM_PI / 2 + 0.25;
  wham_vec2 tip = wham_rotate(th, wham_v2(0.1, -0.006));
  add_finger(&s, WHAM_LEFT, wham_v2(0.01 - tip.x, 0.04 - tip.y), 0.1);
  wham_config q = cfg(0, 0.02, 0, th, 0);
  wham_contact c[WHAM_DYN_MAX_CONTACTS];
  int n = find(&s, &q, c);
  ck_assert_int_eq(n, 3);
  double mu[3] = {0.1, 0.2, 0.3};
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  wham_dyn_problem p = problem(&s, q, c, n, mu, WHAM_LEFT);
  p.tau_T = -0.2;
  p.x_dot[0] = 0.01;
  p.theta_dot[0] = 0.3;
  wham_mlcp m;
  ck_assert_int_eq(wham_dyn_build(ws, &p, &m), WHAM_OK);
  ck_assert_int_eq(m.nf, 4);
  ck_assert_int_eq(m.n, 12);
  double Mv[4] = {0.2, 0.2, s.object.inertia, s.finger[0].inertia};
  double gh[2];
  wham_scene_gravity_torques(&s, q.theta, gh);
  double u[4] = {0, -0.2 * G, 0, -0.2 - gh[0]};
  double v[4] = {0.01, 0, 0, 0.3};
  for (int i = 0; i < 4; i++) {
    for (int j = 0; j < 4; j++) ck_assert(m.A[i * 4 + j] == (i == j ? -Mv[i] : 0.0));
    ck_assert_double_eq_tol(m.a[i], Mv[i] * v[i] + H * u[i], 1e-15);
  }
  for (int k = 0; k < 12; k++)
    for (int i = 0; i < 4; i++) ck_assert(m.D[k * 4 + i] == m.C[i * 12 + k]);
  /* columns of C: W_n, W_t, -W_t, 0 with W = (n, (r-c) x n, -(r-p) x n) */
  for (int i = 0; i < n; i++) {
    wham_vec2 d = wham_sub(c[i].point, wham_v2(q.x, q.y));
    wham_vec2 dp = wham_sub(c[i].point, s.finger[0].joint);
    bool on = c[i].body == WHAM_BODY_LEFT;
    double wn[4] = {c[i].normal.x, c[i].normal.y, d.x * c[i].normal.y - d.y * c[i].normal.x,
                    on ? -(dp.x * c[i].normal.y - dp.y * c[i].normal.x) : 0.0};
    double wt[4] = {c[i].tangent.x, c[i].tangent.y, d.x * c[i].tangent.y - d.y * c[i].tangent.x,
                    on ? -(dp.x * c[i].tangent.y - dp.y * c[i].tangent.x) : 0.0};
    for (int r = 0; r < 4; r++) {
      ck_assert_double_eq_tol(m.C[r * 12 + i], wn[r], 1e-15);
      ck_assert_double_eq_tol(m.C[r * 12 + n + i], wt[r], 1e-15);
      ck_assert_double_eq_tol(m.C[r * 12 + 2 * n + i], -wt[r], 1e-15);
      ck_assert(m.C[r * 12 + 3 * n + i] == 0.0);
    }
  }
  /* B: E in the friction rows, (U, -E^T) in the sigma rows; b zero (no V finger moving) */
  for (int i = 0; i < 12; i++) {
    for (int j = 0; j < 12; j++) {
      double e = 0.0;
      if ((i >= n && i < 3 * n) && j == 3 * n + (i % n)) e = 1.0;
      if (i >= 3 * n && j == i - 3 * n) e = mu[i - 3 * n];
      if (i >= 3 * n && (j == i - 2 * n || j == i - n)) e = -1.0;
      ck_assert(m.B[i * 12 + j] == e);
    }
    ck_assert(m.b[i] == 0.0);
  }
  /* and a solve satisfies it */
  wham_dyn_result r;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_OK);
  double uu[4] = {r.x_dot[0], r.x_dot[1], r.x_dot[2], r.theta_dot[0]};
  double z[12];
  for (int i = 0; i < n; i++) {
    z[i] = r.p_n[i];
    z[n + i] = r.p_f[i];
    z[2 * n + i] = r.p_f[n + i];
    z[3 * n + i] = r.sigma[i];
  }
  ck_assert_int_eq(wham_dyn_build(ws, &p, &m), WHAM_OK);
  ck_assert(mlcp_residual(&m, uu, z) < 1e-12);
  ck_assert(object_balance(&s, &p, &r) < 1e-13);
  /* the mixed form solved as it stands gives the same step */
  wham_dyn_options o = wham_dyn_options_default();
  o.eliminate = false;
  wham_dyn_result r2;
  ck_assert_int_eq(wham_dyn_step(ws, &p, &o, NULL, &r2), WHAM_OK);
  for (int k = 0; k < 3; k++) ck_assert_double_eq_tol(r2.x_dot[k], r.x_dot[k], 1e-12);
  ck_assert_double_eq_tol(r2.theta_dot[0], r.theta_dot[0], 1e-10);
  for (int i = 0; i < n; i++) {
    ck_assert_double_eq_tol(r2.p_n[i], r.p_n[i], 1e-12);
    ck_assert_int_eq(r2.mode[i], r.mode[i]);
  }
  wham_dyn_workspace_destroy(ws);
}
END_TEST

/* The warm-start basis of one step, handed to the next identical step,
 * gives the same answer. */
START_TEST(warm_start_same_answer) {
  wham_scene s = box_scene();
  wham_config q = cfg(0, 0.02, 0, 0, 0);
  wham_contact c[WHAM_DYN_MAX_CONTACTS];
  int n = find(&s, &q, c);
  double mu[2] = {0.4, 0.4};
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  wham_dyn_problem p = problem(&s, q, c, n, mu, -1);
  p.x_dot[0] = 0.3;
  int basis[4 * WHAM_DYN_MAX_CONTACTS];
  wham_dyn_result r1, r2;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, basis, &r1), WHAM_OK);
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, basis, &r2), WHAM_OK);
  ck_assert_int_eq(r2.lcp.warm_used, 1);
  for (int k = 0; k < 3; k++) ck_assert_double_eq_tol(r1.x_dot[k], r2.x_dot[k], 1e-14);
  ck_assert(r2.lcp.pivots <= r1.lcp.pivots);
  wham_dyn_workspace_destroy(ws);
}
END_TEST

/* The trace of a step (wham_dyn_options.trace) is called once, after the
 * solve, with the LCP whose answer the step's result is: the pure LCP of
 * size 4n when v is eliminated, (13) whole (nfree = nf, v first) when not;
 * the basis it was offered is the one given before the call. Checked by
 * the step's own impulses (and velocities) put into the traced problem. */
typedef struct dyn_trace_seen {
  int calls, n, nfree;
  double M[(4 + 4 * WHAM_DYN_MAX_CONTACTS) * (4 + 4 * WHAM_DYN_MAX_CONTACTS)];
  double q[4 + 4 * WHAM_DYN_MAX_CONTACTS];
  int basis[4 * WHAM_DYN_MAX_CONTACTS], had_basis;
  wham_lcp_outcome outcome;
} dyn_trace_seen;

static void dyn_trace(void *user, const wham_lcp *p, const int *basis_in, const wham_lcp_report *rep) {
  dyn_trace_seen *t = user;
  t->calls++;
  t->n = p->n;
  t->nfree = p->nfree;
  int N = p->n + p->nfree;
  ck_assert_ptr_nonnull(p->M);
  memcpy(t->M, p->M, sizeof(double) * (size_t)N * (size_t)N);
  memcpy(t->q, p->q, sizeof(double) * (size_t)N);
  t->had_basis = basis_in != NULL;
  if (basis_in) memcpy(t->basis, basis_in, sizeof(int) * (size_t)p->n);
  t->outcome = rep->outcome;
}

START_TEST(trace_sees_the_lcp_solved) {
  wham_scene s = box_scene();
  wham_config q = cfg(0, 0.02, 0, 0, 0);
  wham_contact c[WHAM_DYN_MAX_CONTACTS];
  int n = find(&s, &q, c);
  ck_assert_int_eq(n, 2);
  double mu[2] = {0.4, 0.4};
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  wham_dyn_problem p = problem(&s, q, c, n, mu, -1);
  p.x_dot[0] = 0.3;
  wham_dyn_options o = wham_dyn_options_default();
  o.eliminate = _i == 0;
  static dyn_trace_seen t;
  memset(&t, 0, sizeof t);
  o.trace = dyn_trace;
  o.trace_user = &t;
  int basis[4 * WHAM_DYN_MAX_CONTACTS], given[4 * WHAM_DYN_MAX_CONTACTS];
  wham_dyn_result r;
  ck_assert_int_eq(wham_dyn_step(ws, &p, &o, NULL, &r), WHAM_OK);
  ck_assert_int_eq(t.calls, 1);
  ck_assert_int_eq(t.had_basis, 0);
  /* a second step from a basis of our own: every z basic but the sigmas */
  for (int k = 0; k < 4 * n; k++) basis[k] = k < 3 * n;
  memcpy(given, basis, sizeof given);
  ck_assert_int_eq(wham_dyn_step(ws, &p, &o, basis, &r), WHAM_OK);
  ck_assert_int_eq(t.calls, 2);
  ck_assert_int_eq(t.had_basis, 1);
  for (int k = 0; k < 4 * n; k++) ck_assert_int_eq(t.basis[k], given[k]);
  ck_assert_int_eq(t.outcome, WHAM_LCP_SOLVED);
  ck_assert_int_eq(t.n, 4 * n);
  ck_assert_int_eq(t.nfree, _i == 0 ? 0 : 3);
  /* the step's answer in the traced problem: v (when kept), p_n, p_f+, p_f-, sigma */
  int nf = t.nfree, N = nf + 4 * n;
  double x[4 + 4 * WHAM_DYN_MAX_CONTACTS];
  for (int k = 0; k < nf; k++) x[k] = r.x_dot[k];
  for (int i = 0; i < n; i++) {
    x[nf + i] = r.p_n[i];
    x[nf + n + i] = r.p_f[i];
    x[nf + 2 * n + i] = r.p_f[n + i];
    x[nf + 3 * n + i] = r.sigma[i];
  }
  double worst = 0.0;
  for (int i = 0; i < N; i++) {
    double w = t.q[i], a = fabs(t.q[i]);
    for (int j = 0; j < N; j++) {
      w += t.M[i * N + j] * x[j];
      a += fabs(t.M[i * N + j] * x[j]);
    }
    double v = i < nf ? fabs(w) : fmax(fmax(-w, -x[i]), fmin(fabs(w), fabs(x[i])));
    worst = fmax(worst, v / (1.0 + a));
  }
  ck_assert_msg(worst < 1e-12, "eliminate %d: the step's answer violates the traced LCP by %g", o.eliminate, worst);
  /* sliding: the friction impulse is there, so the check is not one of zeros */
  double pf = 0.0;
  for (int k = 0; k < 2 * n; k++) pf += r.p_f[k];
  ck_assert(pf > 1e-6);
  wham_dyn_workspace_destroy(ws);
}
END_TEST

START_TEST(bad_input) {
  wham_scene s = box_scene();
  wham_config q = cfg(0, 0.02, 0, 0, 0);
  wham_contact c[WHAM_DYN_MAX_CONTACTS];
  int n = find(&s, &q, c);
  double mu[2] = {0.4, 0.4};
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  wham_dyn_result r;
  wham_dyn_problem p = problem(&s, q, c, n, mu, -1);
  p.h = 0.0;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_ERR_INVALID_ARG);
  p.h = -1e-3;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_ERR_INVALID_ARG);
  p.h = H;
  p.x_dot[0] = NAN;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_ERR_INVALID_ARG);
  p.x_dot[0] = 0;
  double bad_mu[2] = {0.4, -0.1};
  p.mu = bad_mu;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_ERR_INVALID_ARG);
  p.mu = mu;
  p.torque_finger = WHAM_LEFT; /* the scene has no fingers */
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_ERR_INVALID_ARG);
  p.torque_finger = -1;
  p.n = WHAM_DYN_MAX_CONTACTS + 1;
  ck_assert_int_eq(wham_dyn_step(ws, &p, NULL, NULL, &r), WHAM_ERR_INVALID_ARG);
  p.n = n;
  ck_assert_int_eq(wham_dyn_step(NULL, &p, NULL, NULL, &r), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_dyn_step(ws, NULL, NULL, NULL, &r), WHAM_ERR_INVALID_ARG);
  /* a solver that may not pivot reports the failure */
  wham_dyn_options o = wham_dyn_options_default();
  o.lcp.max_pivots = 1;
  o.lcp.warm_fallback_cold = 0;
  p.x_dot[0] = 0.3;
  wham_status st = wham_dyn_step(ws, &p, &o, NULL, &r);
  ck_assert_int_eq(st, WHAM_ERR_SOLVER);
  ck_assert_int_ne(r.lcp.outcome, WHAM_LCP_SOLVED);
  wham_dyn_workspace_destroy(ws);
}
END_TEST

START_TEST(mode_names_and_classify) {
  ck_assert_str_eq(wham_contact_mode_name(WHAM_MODE_SLIDING_POS), "sliding+");
  ck_assert_str_eq(wham_contact_mode_name(WHAM_MODE_SLIDING_NEG), "sliding-");
  ck_assert_str_eq(wham_contact_mode_name(WHAM_MODE_ROLLING), "rolling");
  ck_assert_str_eq(wham_contact_mode_name(WHAM_MODE_BREAKING), "breaking");
  ck_assert_int_eq(wham_contact_mode_classify(0.0, 1e-3, 0.5, 1e-9, 1e-6), WHAM_MODE_BREAKING);
  ck_assert_int_eq(wham_contact_mode_classify(1e-3, 0.0, 0.5, 1e-9, 1e-6), WHAM_MODE_SLIDING_POS);
  ck_assert_int_eq(wham_contact_mode_classify(1e-3, 0.0, -0.5, 1e-9, 1e-6), WHAM_MODE_SLIDING_NEG);
  ck_assert_int_eq(wham_contact_mode_classify(1e-3, 0.0, 1e-8, 1e-9, 1e-6), WHAM_MODE_ROLLING);
  ck_assert_int_eq(wham_contact_mode_classify(0.0, 0.0, 0.0, 1e-9, 1e-6), WHAM_MODE_ROLLING);
}
END_TEST

int main(void) {
  Suite *s = suite_create("dynamics");
  TCase *tc = tcase_create("dynamics");
  tcase_add_test(tc, free_fall_no_contacts);
  tcase_add_test(tc, free_finger_torque_sign);
  tcase_add_test(tc, box_at_rest_rolling);
  tcase_add_test(tc, box_sliding_decelerates);
  tcase_add_test(tc, box_lifting_breaks);
  tcase_add_test(tc, box_pressed_by_finger);
  tcase_add_test(tc, push_frictionless);
  tcase_add_test(tc, push_with_friction);
  tcase_add_test(tc, all_sliding_presumption);
  tcase_add_test(tc, mlcp_structure);
  tcase_add_test(tc, warm_start_same_answer);
  tcase_add_loop_test(tc, trace_sees_the_lcp_solved, 0, 2);
  tcase_add_test(tc, bad_input);
  tcase_add_test(tc, mode_names_and_classify);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? 1 : 0;
}
