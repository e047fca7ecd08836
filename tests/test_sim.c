/* The plant against closed-form mechanics: a box on a slope slides with
 * g (sin a - mu cos a) or sticks, a dropped box comes to rest without
 * bouncing or sinking, joint limits hold, energy never grows without work,
 * runs are bit-reproducible, bad input leaves the state alone. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wham/alloc.h"
#include "wham/contact.h"
#include "wham/dynamics.h"
#include "wham/scene.h"
#include "wham/sim.h"
#include "wham-sim/simtool.h"

#define SLOPE (20.0 * WHAM_PI / 180.0)

static wham_scene load(const char *path) {
  wham_scene s;
  wham_error err;
  wham_status st = wham_scene_load(path, &s, &err);
  ck_assert_msg(st == WHAM_OK, "%s:%d: %s", err.file, err.line, err.message);
  return s;
}

static wham_scene slope_scene(void) { return load(WHAM_TEST_DATA "/sim/slope20.yaml"); }

/* Displacement of the centroid along the slope (down-slope positive) and
 * across it (away from the slope positive) since the start. */
static void slope_coords(const wham_scene *s, const wham_sim_state *st, double *along, double *across) {
  double dx = st->q.x - s->object.pose.x, dy = st->q.y - s->object.pose.y;
  *along = -(dx * cos(SLOPE) + dy * sin(SLOPE));
  *across = -dx * sin(SLOPE) + dy * cos(SLOPE);
}

static wham_sim *make(const wham_scene *s, double mu) {
  wham_sim_options o = wham_sim_options_default(s);
  o.mu = mu;
  wham_status st;
  wham_sim *sim = wham_sim_create(s, &o, &st);
  ck_assert_int_eq(st, WHAM_OK);
  ck_assert_ptr_nonnull(sim);
  return sim;
}

static const double ZERO[2] = {0.0, 0.0};

/* mu < tan(a): over one second the box slides with a = g (sin a - mu cos a). */
START_TEST(slope_slides_with_closed_form_acceleration) {
  wham_scene s = slope_scene();
  const double mus[] = {0.0, 0.1, 0.2, 0.3};
  for (int k = 0; k < 4; k++) {
    wham_sim *sim = make(&s, mus[k]);
    double worst_across = 0.0;
    for (int i = 0; i < 1000; i++) {
      ck_assert_int_eq(wham_sim_step(sim, ZERO), WHAM_OK);
      wham_sim_state st = wham_sim_get_state(sim);
      double al, ac;
      slope_coords(&s, &st, &al, &ac);
      worst_across = fmax(worst_across, fabs(ac));
    }
    wham_sim_state st = wham_sim_get_state(sim);
    double expect = s.g_eff * (sin(SLOPE) - mus[k] * cos(SLOPE));
    double al, ac;
    slope_coords(&s, &st, &al, &ac);
    double a_pos = 2.0 * al / (st.t * st.t);
    double v_along = -(st.x_dot[0] * cos(SLOPE) + st.x_dot[1] * sin(SLOPE));
    double a_vel = v_along / st.t;
    ck_assert_double_eq_tol(st.t, 1.0, 1e-9);
    ck_assert_msg(fabs(a_pos - expect) < 0.005 * expect, "mu %g: a from position %.6f, expected %.6f",
                  mus[k], a_pos, expect);
    ck_assert_msg(fabs(a_vel - expect) < 0.005 * expect, "mu %g: a from velocity %.6f, expected %.6f",
                  mus[k], a_vel, expect);
    ck_assert_msg(worst_across < 1e-6, "mu %g: left the slope by %g m", mus[k], worst_across);
    ck_assert(fabs(st.q.phi - SLOPE) < 1e-6);
    /* both corners slide down the slope: the object moves along -t of the palm's normal */
    const wham_sim_contact *c;
    int n = wham_sim_contacts(sim, &c);
    ck_assert_int_eq(n, 2);
    for (int i = 0; i < n; i++) {
      ck_assert_int_eq(c[i].contact.body, WHAM_BODY_PALM);
      ck_assert_int_eq(c[i].mode, WHAM_MODE_SLIDING_POS);
      ck_assert_double_eq_tol(fabs(c[i].p_t), mus[k] * c[i].p_n, 1e-12);
    }
    wham_sim_destroy(sim);
  }
}
END_TEST

/* mu >= tan(a): the box stays put (drift below 1e-6 m over a second). */
START_TEST(slope_sticks) {
  wham_scene s = slope_scene();
  const double mus[] = {tan(SLOPE), 0.4, 1.0};
  for (int k = 0; k < 3; k++) {
    wham_sim *sim = make(&s, mus[k]);
    for (int i = 0; i < 1000; i++) ck_assert_int_eq(wham_sim_step(sim, ZERO), WHAM_OK);
    wham_sim_state st = wham_sim_get_state(sim);
    double al, ac;
    slope_coords(&s, &st, &al, &ac);
    ck_assert_msg(hypot(al, ac) < 1e-6, "mu %.17g: drifted %g m along, %g m across", mus[k], al, ac);
    const wham_sim_contact *c;
    int n = wham_sim_contacts(sim, &c);
    ck_assert_int_eq(n, 2);
    for (int i = 0; i < n; i++) ck_assert_int_eq(c[i].mode, WHAM_MODE_ROLLING);
    /* the support carries the weight: sum p_n = m g cos(a) h, sum p_t = m g sin(a) h */
    double pn = c[0].p_n + c[1].p_n, pt = c[0].p_t + c[1].p_t;
    ck_assert_double_eq_tol(pn, s.object.mass * s.g_eff * cos(SLOPE) * 1e-3, 1e-9);
    ck_assert_double_eq_tol(fabs(pt), s.object.mass * s.g_eff * sin(SLOPE) * 1e-3, 1e-9);
    wham_sim_destroy(sim);
  }
}
END_TEST

/* Dropped flat from 5 cm: lands without bouncing, rests without sinking. */
START_TEST(drop_comes_to_rest) {
  wham_scene s = load(WHAM_TEST_DATA "/sim/drop.yaml");
  wham_sim *sim = make(&s, 0.3);
  double rest_y = 0.02;
  bool landed = false;
  double max_after = -1.0, min_y = 1.0;
  int landed_tick = -1, seen_open = 0;
  for (int i = 0; i < 1000; i++) {
    ck_assert_int_eq(wham_sim_step(sim, ZERO), WHAM_OK);
    wham_sim_state st = wham_sim_get_state(sim);
    min_y = fmin(min_y, st.q.y);
    const wham_sim_contact *c;
    int n = wham_sim_contacts(sim, &c);
    if (!landed) {
      /* corners found within the margin while still falling carry no impulse */
      for (int k = 0; k < n; k++) {
        if (c[k].p_n > 0.0) {
          /* the impact: the gap closes within this step, inelastically, without slip */
          ck_assert_int_eq(c[k].mode, WHAM_MODE_ROLLING);
          continue;
        }
        ck_assert_int_eq(c[k].mode, WHAM_MODE_BREAKING);
        seen_open++;
      }
    } else {
      ck_assert_int_eq(n, 2);
    }
    if (!landed && st.q.y < rest_y + 1e-6) {
      landed = true;
      landed_tick = i;
    }
    if (landed) max_after = fmax(max_after, st.q.y);
  }
  ck_assert(landed);
  ck_assert(seen_open > 0);
  /* free fall of 5 cm in g_eff takes sqrt(2 d / g) */
  double t_fall = sqrt(2.0 * 0.05 / s.g_eff);
  ck_assert_msg(fabs(landed_tick * 1e-3 - t_fall) < 3e-3, "landed at %g s, free fall takes %g s",
                landed_tick * 1e-3, t_fall);
  ck_assert_msg(max_after < rest_y + 1e-6, "bounced to %g m", max_after);
  ck_assert_msg(min_y > rest_y - 1e-6, "sank to %g m", min_y);
  wham_sim_state st = wham_sim_get_state(sim);
  ck_assert(fabs(st.x_dot[0]) < 1e-9 && fabs(st.x_dot[1]) < 1e-9 && fabs(st.x_dot[2]) < 1e-9);
  ck_assert(fabs(st.q.phi) < 1e-9);
  wham_sim_destroy(sim);
}
END_TEST

/* A finger falls under gravity onto its lower joint limit and stays there. */
START_TEST(joint_limit_holds) {
  wham_scene s = load(WHAM_TEST_DATA "/sim/drop.yaml");
  wham_finger *f = &s.finger[WHAM_LEFT];
  f->present = true;
  f->joint = wham_v2(-0.5, 0.3);
  f->link = (wham_polygon){4, {{0.0, -0.006}, {0.15, -0.006}, {0.15, 0.006}, {0.0, 0.006}}};
  f->mass = 0.12;
  f->com = wham_polygon_centroid(&f->link);
  f->inertia = wham_polygon_inertia_about(&f->link, f->mass, wham_v2(0, 0));
  f->angle = 0.3;
  f->limits[0] = 0.0;
  f->limits[1] = 1.0;
  f->torque_limit = 7.0;
  wham_sim *sim = make(&s, 0.3);
  double lowest = 1.0;
  for (int i = 0; i < 1000; i++) {
    ck_assert_int_eq(wham_sim_step(sim, ZERO), WHAM_OK);
    lowest = fmin(lowest, wham_sim_get_state(sim).q.theta[WHAM_LEFT]);
  }
  wham_sim_state st = wham_sim_get_state(sim);
  ck_assert_msg(lowest > -1e-6, "passed the limit: %g rad", lowest);
  ck_assert(fabs(st.q.theta[WHAM_LEFT]) < 1e-6);
  ck_assert(fabs(st.theta_dot[WHAM_LEFT]) < 1e-9);
  wham_sim_report r = wham_sim_last_report(sim);
  ck_assert_int_eq(r.n_limits, 1);
  /* the limit holds the finger's weight: impulse g_h h */
  double gh[2];
  wham_scene_gravity_torques(&s, st.q.theta, gh);
  ck_assert_double_eq_tol(r.limit_impulse[WHAM_LEFT], gh[WHAM_LEFT] * 1e-3, 1e-9);
  /* a torque above the holding torque lifts it off the limit */
  double tau[2] = {gh[WHAM_LEFT] + 0.1, 0.0};
  for (int i = 0; i < 100; i++) ck_assert_int_eq(wham_sim_step(sim, tau), WHAM_OK);
  ck_assert(wham_sim_get_state(sim).q.theta[WHAM_LEFT] > 1e-3);
  wham_sim_destroy(sim);
}
END_TEST

/* A finger presses its tip on a resting box with a constant torque: once
 * settled, the tip force is (g_h - tau) / lever and the palm corners share
 * m g + F by moments, as statics says (the same case as the dynamics suite,
 * here through the whole plant). */
START_TEST(finger_presses_box) {
  wham_scene s = load(WHAM_TEST_DATA "/sim/drop.yaml");
  s.object.pose.y = 0.02;
  wham_finger *f = &s.finger[WHAM_LEFT];
  double th = -WHAM_PI / 2 + 0.25, xt = 0.01;
  f->present = true;
  f->link = (wham_polygon){4, {{0.0, -0.006}, {0.1, -0.006}, {0.1, 0.006}, {0.0, 0.006}}};
  wham_vec2 tip = wham_rotate(th, f->link.v[1]);
  f->joint = wham_v2(xt - tip.x, 0.04 - tip.y);
  f->mass = 0.12;
  f->com = wham_polygon_centroid(&f->link);
  f->inertia = wham_polygon_inertia_about(&f->link, f->mass, wham_v2(0, 0));
  f->angle = th;
  f->limits[0] = -3.0;
  f->limits[1] = 3.0;
  f->torque_limit = 7.0;
  wham_sim *sim = make(&s, 0.0); /* frictionless: the tip force is vertical and statically determinate */
  const double tau[2] = {-0.3, 0.0};
  for (int i = 0; i < 300; i++) ck_assert_int_eq(wham_sim_step(sim, tau), WHAM_OK);
  wham_sim_state st = wham_sim_get_state(sim);
  const wham_sim_contact *c;
  int n = wham_sim_contacts(sim, &c);
  ck_assert_int_eq(n, 3);
  ck_assert_int_eq(c[2].contact.body, WHAM_BODY_LEFT);
  double gh[2];
  wham_scene_gravity_torques(&s, st.q.theta, gh);
  double lever = c[2].contact.point.x - f->joint.x;
  double F = (gh[WHAM_LEFT] - tau[WHAM_LEFT]) / lever, h = 1e-3;
  ck_assert_msg(fabs(c[2].p_n / h - F) < 1e-6 * F, "tip force %.9f N, statics %.9f N", c[2].p_n / h, F);
  double W = s.object.mass * s.g_eff + F, x = c[2].contact.point.x - st.q.x;
  double right = 0.5 * W + F * x / 0.06;
  ck_assert(fabs(c[1].p_n / h - right) < 1e-6 * W);
  ck_assert(fabs(c[0].p_n / h - (W - right)) < 1e-6 * W);
  ck_assert(fabs(st.theta_dot[WHAM_LEFT]) < 1e-9);
  for (int i = 0; i < n; i++) ck_assert_int_eq(c[i].mode, WHAM_MODE_ROLLING);
  wham_sim_destroy(sim);
}
END_TEST

/* Energy never grows across a step when the joints do no work (zero
 * torques; gravity is in the potential), on the paper scene and a sliding box. */
START_TEST(energy_does_not_grow) {
  const char *paths[] = {WHAM_SCENES "/paper_hexagon.yaml", WHAM_TEST_DATA "/sim/slope20.yaml",
                         WHAM_TEST_DATA "/sim/drop.yaml"};
  for (int k = 0; k < 3; k++) {
    wham_scene s = load(paths[k]);
    wham_sim *sim = make(&s, 0.1);
    double e = wham_sim_energy(sim), worst = -INFINITY;
    for (int i = 0; i < 2000; i++) {
      ck_assert_int_eq(wham_sim_step(sim, ZERO), WHAM_OK);
      double e1 = wham_sim_energy(sim);
      worst = fmax(worst, e1 - e);
      e = e1;
    }
    ck_assert_msg(worst <= 1e-12, "%s: energy grew by %g J in one step", paths[k], worst);
    wham_sim_destroy(sim);
  }
}
END_TEST

/* With the joints working, E(t) - E(0) never exceeds the joints' work
 * sum tau (theta+ - theta) when friction dissipates; in a frictionless
 * squeeze, where the linearized contact rows are the only error, the
 * excess is first order in the time step (halves with dt). */
static double energy_excess(const char *path, double mu, double dt, const double tau[2], double seconds) {
  wham_scene s = load(path);
  wham_sim_options o = wham_sim_options_default(&s);
  o.mu = mu;
  o.dt = dt;
  wham_sim *sim = wham_sim_create(&s, &o, NULL);
  ck_assert_ptr_nonnull(sim);
  double E0 = wham_sim_energy(sim), W = 0.0, worst = -INFINITY;
  wham_sim_state a = wham_sim_get_state(sim);
  int steps = (int)lround(seconds / dt);
  for (int i = 0; i < steps; i++) {
    ck_assert_int_eq(wham_sim_step(sim, tau), WHAM_OK);
    wham_sim_state b = wham_sim_get_state(sim);
    W += tau[0] * (b.q.theta[0] - a.q.theta[0]) + tau[1] * (b.q.theta[1] - a.q.theta[1]);
    worst = fmax(worst, wham_sim_energy(sim) - E0 - W);
    a = b;
  }
  ck_assert(W > 1e-3); /* the joints did work */
  wham_sim_destroy(sim);
  return worst;
}

START_TEST(energy_with_joint_work) {
  const double tau[2] = {-0.5, -0.2};
  const char *paths[] = {WHAM_SCENES "/paper_hexagon.yaml", WHAM_SCENES "/regular_hexagon.yaml",
                         WHAM_SCENES "/pentagon.yaml"};
  for (int k = 0; k < 3; k++) {
    double ex = energy_excess(paths[k], 0.05, 1e-3, tau, 3.0);
    ck_assert_msg(ex <= 1e-9, "%s: energy exceeded the joints' work by %g J", paths[k], ex);
  }
  double e1 = energy_excess(WHAM_SCENES "/pentagon.yaml", 0.0, 1e-3, tau, 3.0);
  double e2 = energy_excess(WHAM_SCENES "/pentagon.yaml", 0.0, 0.5e-3, tau, 3.0);
  ck_assert_msg(e1 < 1e-4, "frictionless excess %g J at 1 ms", e1);
  ck_assert_msg(e2 < fmax(0.6 * e1, 1e-9), "frictionless excess %g J at 0.5 ms vs %g J at 1 ms", e2, e1);
}
END_TEST

/* The same frictionless squeeze at 1, 0.5 and 0.25 ms on the shipped
 * scenes and on the 4.8 cm pentagon the shipped one grew from: the excess
 * stays below 0.1 mJ and falls with the step. At 5 cm the pentagon once
 * slid until its vertex 1 rested on the palm's top face within 2 mm of
 * the palm's corner, and later on the right link's face near its end; the
 * plant took the vertex's distance behind the adjacent side face's line
 * for a penetration and pushed it out at 0.2 depth / h, so the excess grew
 * as the step shrank (7.7 mJ, 43 mJ, 170 mJ). */
START_TEST(frictionless_excess_falls_with_dt) {
  const double tau[2] = {-0.5, -0.2};
  const char *paths[] = {WHAM_SCENES "/paper_hexagon.yaml", WHAM_SCENES "/regular_hexagon.yaml",
                         WHAM_SCENES "/pentagon.yaml", WHAM_TEST_DATA "/sim/pentagon_r048.yaml"};
  for (int k = 0; k < 4; k++) {
    double e[3];
    for (int j = 0; j < 3; j++) e[j] = energy_excess(paths[k], 0.0, 1e-3 / (double)(1 << j), tau, 3.0);
    ck_assert_msg(e[0] < 1e-4, "%s: frictionless excess %g J at 1 ms", paths[k], e[0]);
    for (int j = 1; j < 3; j++)
      ck_assert_msg(e[j] < fmax(0.6 * e[j - 1], 1e-9), "%s: frictionless excess %g J at %g ms vs %g J at %g ms",
                    paths[k], e[j], 1.0 / (1 << j), e[j - 1], 2.0 / (1 << j));
  }
}
END_TEST

/* The shipped grasps without friction, held by the holding torques, for
 * 1 s at 0.25 ms: every step is solved (the regular hexagon at rest used to
 * end on a ray at its 74th step, from the degenerate friction rows of
 * frictionless contacts) and no contact carries a tangential impulse. */
START_TEST(frictionless_grasps_are_solved) {
  const char *paths[] = {WHAM_SCENES "/paper_hexagon.yaml", WHAM_SCENES "/regular_hexagon.yaml",
                         WHAM_SCENES "/pentagon.yaml"};
  for (int k = 0; k < 3; k++) {
    wham_scene s = load(paths[k]);
    double th[2] = {s.finger[0].angle, s.finger[1].angle}, gh[2];
    wham_scene_gravity_torques(&s, th, gh);
    wham_sim_options o = wham_sim_options_default(&s);
    o.mu = 0.0;
    o.dt = 0.25e-3;
    wham_sim *sim = wham_sim_create(&s, &o, NULL);
    ck_assert_ptr_nonnull(sim);
    int touching = 0;
    for (int i = 0; i < 4000; i++) {
      wham_status st = wham_sim_step(sim, gh);
      ck_assert_msg(st == WHAM_OK, "%s: step %d: %s", paths[k], i, wham_status_str(st));
      const wham_sim_contact *c;
      int n = wham_sim_contacts(sim, &c);
      for (int m = 0; m < n; m++) {
        ck_assert_msg(c[m].p_t == 0.0, "%s: step %d: tangential impulse %g", paths[k], i, c[m].p_t);
        touching += c[m].p_n > 0.0;
      }
    }
    ck_assert_int_gt(touching, 4000);
    wham_sim_destroy(sim);
  }
}
END_TEST

/* Random friction, the left finger driven onto its upper limit while the
 * right one pushes the pentagon along the palm: Lemke used to end in a
 * basis it could not factor (at step 105 on the 4.8 cm pentagon at 1 ms,
 * at step 419 on the 5 cm one at 0.25 ms), in every retry; the last retry,
 * with a coarser pivot tolerance, solves it. */
START_TEST(finger_at_limit_steps_are_solved) {
  const char *paths[2] = {WHAM_TEST_DATA "/sim/pentagon_r048.yaml", WHAM_SCENES "/pentagon.yaml"};
  const double dts[2] = {1e-3, 0.25e-3}, off[2][2] = {{0.5, 1.0}, {0.5, 0.5}};
  for (int k = 0; k < 2; k++) {
    wham_scene s = load(paths[k]);
    double th[2] = {s.finger[0].angle, s.finger[1].angle}, gh[2];
    wham_scene_gravity_torques(&s, th, gh);
    wham_sim_options o = wham_sim_options_default(&s);
    o.friction = WHAM_SIM_MU_RANDOM;
    o.dt = dts[k];
    wham_sim *sim = wham_sim_create(&s, &o, NULL);
    ck_assert_ptr_nonnull(sim);
    double tau[2] = {gh[0] + off[k][0], gh[1] + off[k][1]};
    bool at_limit = false;
    for (int i = 0; i < 1000; i++) {
      wham_status st = wham_sim_step(sim, tau);
      ck_assert_msg(st == WHAM_OK, "%s: step %d: %s", paths[k], i, wham_status_str(st));
      at_limit = at_limit || wham_sim_last_report(sim).n_limits > 0;
    }
    ck_assert(at_limit);
    wham_sim_destroy(sim);
  }
}
END_TEST

/* A box on a frictionless level palm 17 cm wide, at rest near the palm's
 * right corner: its bottom right vertex 1 mm short of the corner (then it
 * lies 1 mm behind the line of the palm's right face, onto whose end it
 * projects), or overhanging the corner by 1 mm (then the palm's corner lies
 * 1 mm behind the line of the box's right face). Neither is a penetration:
 * the box stays where it is, reports no contact deeper than a micrometre
 * and gains no energy. */
static wham_scene corner_scene(double x) {
  wham_scene s = load(WHAM_TEST_DATA "/sim/drop.yaml");
  s.palm[0] = (wham_polygon){4, {{-0.085, -0.03}, {0.085, -0.03}, {0.085, 0.0}, {-0.085, 0.0}}};
  s.object.pose = (wham_pose){x, 0.02, 0.0};
  return s;
}

START_TEST(box_rests_near_palm_corner) {
  const double xs[2] = {0.085 - 0.001 - 0.03, 0.085 + 0.001 - 0.03};
  const double dts[3] = {1e-3, 0.5e-3, 0.25e-3};
  for (int k = 0; k < 2; k++)
    for (int j = 0; j < 3; j++) {
      wham_scene s = corner_scene(xs[k]);
      wham_sim_options o = wham_sim_options_default(&s);
      o.mu = 0.0;
      o.dt = dts[j];
      wham_sim *sim = wham_sim_create(&s, &o, NULL);
      ck_assert_ptr_nonnull(sim);
      double E0 = wham_sim_energy(sim), worst_e = -INFINITY, deepest = 0.0;
      int steps = (int)lround(0.5 / dts[j]);
      for (int i = 0; i < steps; i++) {
        ck_assert_int_eq(wham_sim_step(sim, ZERO), WHAM_OK);
        worst_e = fmax(worst_e, wham_sim_energy(sim) - E0);
        const wham_sim_contact *c;
        int n = wham_sim_contacts(sim, &c);
        for (int m = 0; m < n; m++) deepest = fmin(deepest, c[m].contact.gap);
      }
      wham_sim_state st = wham_sim_get_state(sim);
      ck_assert_msg(fabs(st.q.x - xs[k]) < 1e-9 && fabs(st.q.y - 0.02) < 1e-9 && fabs(st.q.phi) < 1e-9,
                    "x0 %g dt %g: moved to %.9g %.9g %.3g", xs[k], dts[j], st.q.x, st.q.y, st.q.phi);
      ck_assert_msg(worst_e <= 1e-12, "x0 %g dt %g: energy grew by %g J", xs[k], dts[j], worst_e);
      ck_assert_msg(deepest > -1e-6, "x0 %g dt %g: a contact %g m deep", xs[k], dts[j], deepest);
      wham_sim_destroy(sim);
    }
}
END_TEST

/* The same box sliding frictionless to the right at 0.3 m/s from 3 cm
 * short of the corner: its bottom right vertex crosses the corner and
 * runs on past it while the energy never exceeds its start by more than
 * 1e-5 J, at any step size. (Where the vertex meets the corner flush, the
 * palm's corner against the end of the box's right face and the vertex
 * against the end of the palm's right face stop part of the motion, as an
 * inelastic impact would: energy is lost there, not made.) */
START_TEST(box_slides_over_palm_corner) {
  const double dts[3] = {1e-3, 0.5e-3, 0.25e-3};
  for (int j = 0; j < 3; j++) {
    wham_scene s = corner_scene(0.085 - 0.03 - 0.03);
    wham_sim_options o = wham_sim_options_default(&s);
    o.mu = 0.0;
    o.dt = dts[j];
    wham_sim *sim = wham_sim_create(&s, &o, NULL);
    ck_assert_ptr_nonnull(sim);
    wham_sim_state st = wham_sim_get_state(sim);
    st.x_dot[0] = 0.3;
    ck_assert_int_eq(wham_sim_set_state(sim, &st), WHAM_OK);
    double E0 = wham_sim_energy(sim), worst_e = -INFINITY;
    int steps = (int)lround(0.4 / dts[j]);
    for (int i = 0; i < steps; i++) {
      ck_assert_int_eq(wham_sim_step(sim, ZERO), WHAM_OK);
      worst_e = fmax(worst_e, wham_sim_energy(sim) - E0);
    }
    st = wham_sim_get_state(sim);
    ck_assert_msg(st.q.x + 0.03 > 0.085 + 0.005, "dt %g: the vertex did not cross the corner (x %g)", dts[j], st.q.x);
    ck_assert_msg(worst_e <= 1e-5, "dt %g: energy grew by %g J", dts[j], worst_e);
    wham_sim_destroy(sim);
  }
}
END_TEST

/* The shipped scenes under constant torques up to 0.6 N m off the holding
 * torques, random friction: no step fails, and no body sinks into the
 * object by more than 20 um (the worst seen is about 8 um, during impacts
 * of a finger at several rad/s). The case (-0.6, 0) on the paper scene is
 * where a tip used to cut into the object past a vertex-vertex meeting. */
START_TEST(shipped_scenes_stay_apart) {
  const char *paths[] = {WHAM_SCENES "/paper_hexagon.yaml", WHAM_SCENES "/regular_hexagon.yaml",
                         WHAM_SCENES "/pentagon.yaml"};
  const double d[3] = {-0.6, 0.0, 0.6};
  for (int k = 0; k < 3; k++) {
    wham_scene s = load(paths[k]);
    double th[2] = {s.finger[0].angle, s.finger[1].angle}, gh[2];
    wham_scene_gravity_torques(&s, th, gh);
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) {
        wham_sim_options o = wham_sim_options_default(&s);
        o.friction = WHAM_SIM_MU_RANDOM;
        wham_sim *sim = wham_sim_create(&s, &o, NULL);
        ck_assert_ptr_nonnull(sim);
        double tau[2] = {gh[0] + d[a], gh[1] + d[b]}, worst = 0.0;
        for (int i = 0; i < 3000; i++) {
          wham_status st = wham_sim_step(sim, tau);
          ck_assert_msg(st == WHAM_OK, "%s tau %g %g: step %d: %s", paths[k], tau[0], tau[1], i, wham_status_str(st));
          wham_sim_state q = wham_sim_get_state(sim);
          worst = fmax(worst, wham_config_penetration(&s, &q.q, NULL, NULL));
        }
        ck_assert_msg(worst < 2e-5, "%s tau %g %g: penetration %g m", paths[k], tau[0], tau[1], worst);
        wham_sim_destroy(sim);
      }
  }
}
END_TEST

/* Steps allocate nothing through the wham allocator, and a failed
 * allocation at creation is reported, not crashed on. */
static long n_allocs = 0;
static long fail_after = -1;
static void *count_malloc(size_t n) {
  if (fail_after >= 0 && n_allocs >= fail_after) return NULL;
  n_allocs++;
  return malloc(n);
}
static void *count_calloc(size_t c, size_t n) {
  if (fail_after >= 0 && n_allocs >= fail_after) return NULL;
  n_allocs++;
  return calloc(c, n);
}
static void *count_realloc(void *p, size_t n) {
  n_allocs++;
  return realloc(p, n);
}

START_TEST(steps_do_not_allocate) {
  wham_scene s = load(WHAM_SCENES "/paper_hexagon.yaml");
  wham_allocator a = {count_malloc, count_calloc, count_realloc, free};
  wham_set_allocator(&a);
  n_allocs = 0;
  fail_after = 0;
  wham_status st = WHAM_OK;
  ck_assert_ptr_null(wham_sim_create(&s, NULL, &st));
  ck_assert_int_eq(st, WHAM_ERR_NO_MEMORY);
  ck_assert_ptr_null(wham_dyn_workspace_create());
  fail_after = -1;
  wham_sim *sim = wham_sim_create(&s, NULL, &st);
  ck_assert_ptr_nonnull(sim);
  double th[2] = {s.finger[0].angle, s.finger[1].angle}, tau[2];
  wham_scene_gravity_torques(&s, th, tau);
  tau[0] -= 0.5;
  long before = n_allocs;
  for (int i = 0; i < 1000; i++) ck_assert_int_eq(wham_sim_step(sim, tau), WHAM_OK);
  ck_assert_int_eq(n_allocs, before);
  wham_sim_destroy(sim);
  wham_set_allocator(NULL);
}
END_TEST

/* Same scene, torques and seed: bit-identical state after 10,000 steps. */
static uint64_t run_hash(const wham_scene *s, uint64_t seed, int steps) {
  wham_sim_options o = wham_sim_options_default(s);
  o.friction = WHAM_SIM_MU_RANDOM;
  o.seed = seed;
  wham_sim *sim = wham_sim_create(s, &o, NULL);
  ck_assert_ptr_nonnull(sim);
  double th[2] = {s->finger[0].angle, s->finger[1].angle}, gh[2];
  wham_scene_gravity_torques(s, th, gh);
  double tau[2] = {gh[0] - 0.05, gh[1] + 0.05};
  for (int i = 0; i < steps; i++) ck_assert_int_eq(wham_sim_step(sim, tau), WHAM_OK);
  ck_assert_int_eq(wham_sim_get_state(sim).tick, (uint64_t)steps);
  uint64_t h = wham_sim_state_hash(sim);
  wham_sim_destroy(sim);
  return h;
}

START_TEST(determinism) {
  wham_scene s = load(WHAM_SCENES "/paper_hexagon.yaml");
  uint64_t a = run_hash(&s, 7, 10000), b = run_hash(&s, 7, 10000);
  ck_assert_msg(a == b, "hash %016llx vs %016llx", (unsigned long long)a, (unsigned long long)b);
}
END_TEST

START_TEST(random_mu_per_contact) {
  wham_scene s = slope_scene();
  wham_sim_options o = wham_sim_options_default(&s);
  o.friction = WHAM_SIM_MU_RANDOM;
  wham_contact c = {0};
  double lo = INFINITY, hi = -INFINITY;
  for (int f = 0; f < 16; f++) {
    c.object_feature = f;
    double mu = wham_sim_contact_mu(&s, &o, &c);
    ck_assert(mu >= s.friction.mu_min && mu <= s.friction.mu_max);
    ck_assert(mu == wham_sim_contact_mu(&s, &o, &c));
    lo = fmin(lo, mu);
    hi = fmax(hi, mu);
  }
  ck_assert(hi - lo > 0.1); /* 16 draws in [0.1, 0.5] spread out */
  c.object_feature = 3;
  double m1 = wham_sim_contact_mu(&s, &o, &c);
  o.seed += 1;
  ck_assert(m1 != wham_sim_contact_mu(&s, &o, &c));
  o.friction = WHAM_SIM_MU_FIXED;
  o.mu = 0.25;
  ck_assert(wham_sim_contact_mu(&s, &o, &c) == 0.25);
}
END_TEST

/* NaN torque, dt <= 0 and a failing LCP are reported; the state is kept. */
START_TEST(bad_input_keeps_state) {
  wham_scene s = load(WHAM_SCENES "/paper_hexagon.yaml");
  wham_sim_options o = wham_sim_options_default(&s);
  wham_status st;
  o.dt = 0.0;
  ck_assert_ptr_null(wham_sim_create(&s, &o, &st));
  ck_assert_int_eq(st, WHAM_ERR_INVALID_ARG);
  o.dt = NAN;
  ck_assert_ptr_null(wham_sim_create(&s, &o, &st));
  o = wham_sim_options_default(&s);
  o.mu = -0.1;
  ck_assert_ptr_null(wham_sim_create(&s, &o, &st));
  ck_assert_ptr_null(wham_sim_create(NULL, NULL, &st));
  wham_sim_destroy(NULL);

  wham_sim *sim = make(&s, 0.05);
  for (int i = 0; i < 20; i++) ck_assert_int_eq(wham_sim_step(sim, ZERO), WHAM_OK);
  uint64_t h = wham_sim_state_hash(sim);
  double nan_tau[2] = {NAN, 0.0}, inf_tau[2] = {0.0, INFINITY};
  ck_assert_int_eq(wham_sim_step(sim, nan_tau), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_sim_step(sim, inf_tau), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_sim_step(sim, NULL), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_sim_step_dt(sim, ZERO, 0.0), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_sim_step_dt(sim, ZERO, -1e-3), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_sim_step_dt(sim, ZERO, NAN), WHAM_ERR_INVALID_ARG);
  ck_assert(wham_sim_state_hash(sim) == h);
  wham_sim_state bad = wham_sim_get_state(sim);
  bad.q.x = NAN;
  ck_assert_int_eq(wham_sim_set_state(sim, &bad), WHAM_ERR_INVALID_ARG);
  ck_assert(wham_sim_state_hash(sim) == h);
  wham_sim_destroy(sim);

  /* an LCP solver allowed one pivot and no cold retry fails on contact */
  o = wham_sim_options_default(&s);
  o.lcp.max_pivots = 1;
  o.lcp.warm_fallback_cold = 0;
  sim = wham_sim_create(&s, &o, &st);
  ck_assert_ptr_nonnull(sim);
  h = wham_sim_state_hash(sim);
  ck_assert_int_eq(wham_sim_step(sim, ZERO), WHAM_ERR_SOLVER);
  ck_assert_int_ne(wham_sim_last_report(sim).lcp.outcome, WHAM_LCP_SOLVED);
  ck_assert(wham_sim_state_hash(sim) == h);
  ck_assert_int_eq(wham_sim_get_state(sim).tick, 0);
  wham_sim_destroy(sim);
}
END_TEST

/* The paper scene at rest with the holding torques: contacts found, the
 * object and the fingers stay close to where they started over 0.2 s, and
 * the warm start is used once the contact set settles. */
START_TEST(paper_scene_contacts) {
  wham_scene s = load(WHAM_SCENES "/paper_hexagon.yaml");
  wham_sim *sim = make(&s, 0.05);
  double th[2] = {s.finger[0].angle, s.finger[1].angle}, gh[2];
  wham_scene_gravity_torques(&s, th, gh);
  int warm = 0;
  for (int i = 0; i < 200; i++) {
    ck_assert_int_eq(wham_sim_step(sim, gh), WHAM_OK);
    warm += wham_sim_last_report(sim).warm;
  }
  const wham_sim_contact *c;
  int n = wham_sim_contacts(sim, &c);
  ck_assert(n >= 3);
  int on_palm = 0;
  for (int i = 0; i < n; i++) {
    on_palm += c[i].contact.body == WHAM_BODY_PALM;
    ck_assert(c[i].p_n >= 0.0);
  }
  ck_assert(on_palm >= 1);
  ck_assert(warm > 100);
  wham_sim_destroy(sim);
}
END_TEST

/* ---- wham-sim's run ------------------------------------------------------ */

static char *slurp(FILE *f) {
  static char buf[1 << 16];
  rewind(f);
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  return buf;
}

START_TEST(tool_json_samples) {
  simtool_args a = simtool_args_default();
  a.scene_path = WHAM_SCENES "/paper_hexagon.yaml";
  a.duration = 0.05;
  a.json = true;
  a.mu_random = true;
  FILE *out = tmpfile(), *err = tmpfile();
  ck_assert_int_eq(simtool_run(&a, out, err), 0);
  char *text = slurp(out);
  int lines = 0;
  for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
    lines++;
    ck_assert(strncmp(line, "{\"t\":", 5) == 0);
    ck_assert(strstr(line, "\"object\":[") && strstr(line, "\"joints\":[") && strstr(line, "\"contacts\":["));
    ck_assert(strstr(line, "\"body\":\"palm\"") && strstr(line, "\"p_n\":") && strstr(line, "\"mode\":\""));
  }
  ck_assert_int_eq(lines, 5); /* every 10 ms over 50 ms */
  fclose(out);
  fclose(err);
}
END_TEST

START_TEST(tool_text_and_bad_input) {
  simtool_args a = simtool_args_default();
  a.scene_path = WHAM_TEST_DATA "/sim/drop.yaml";
  a.duration = 0.5;
  FILE *out = tmpfile(), *err = tmpfile();
  ck_assert_int_eq(simtool_run(&a, out, err), 0);
  char *text = slurp(out);
  ck_assert(strstr(text, "t 0.500000 s"));
  ck_assert(strstr(text, "object x 0.000000 m, y 0.020000 m"));
  ck_assert(strstr(text, "2 contact(s)"));
  /* a scene that breaks the contract: the file, the line and what is wrong */
  char path[] = "/tmp/wham-sim-test-XXXXXX";
  int fd = mkstemp(path);
  ck_assert(fd >= 0);
  FILE *f = fdopen(fd, "w");
  fputs("name: bad\npalm:\n  - [[-0.3, -0.03], [0.3, -0.03], [0.3, 0.0], [-0.3, 0.0]]\n"
        "object:\n  polygon: [[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]]\n"
        "  mass: -0.2\n  pose: [0.0, 0.07, 0.0]\ngoal: { pose: [0, 0.02, 0] }\n"
        "friction: { bounds: [0.2, 0.4] }\n", f);
  fclose(f);
  a.scene_path = path;
  rewind(err);
  ck_assert_int_eq(simtool_run(&a, out, err), 2);
  char *msg = slurp(err);
  char expect[600];
  snprintf(expect, sizeof expect, "wham-sim: %s:6: ", path);
  ck_assert_msg(strstr(msg, expect), "got [%s], wanted [%s]", msg, expect);
  remove(path);
  a.scene_path = WHAM_TEST_DATA "/sim/drop.yaml";
  a.duration = -1.0;
  ck_assert_int_eq(simtool_run(&a, out, err), 2);
  a.duration = 1.0;
  a.have_mu = true;
  a.mu = -0.5;
  ck_assert_int_eq(simtool_run(&a, out, err), 2);
  fclose(out);
  fclose(err);
}
END_TEST

int main(void) {
  Suite *s = suite_create("sim");
  TCase *tc = tcase_create("sim");
  tcase_set_timeout(tc, 120); /* the sanitizer build runs the scene sweeps several times slower */
  tcase_add_test(tc, slope_slides_with_closed_form_acceleration);
  tcase_add_test(tc, slope_sticks);
  tcase_add_test(tc, drop_comes_to_rest);
  tcase_add_test(tc, joint_limit_holds);
  tcase_add_test(tc, finger_presses_box);
  tcase_add_test(tc, energy_does_not_grow);
  tcase_add_test(tc, energy_with_joint_work);
  tcase_add_test(tc, frictionless_excess_falls_with_dt);
  tcase_add_test(tc, frictionless_grasps_are_solved);
  tcase_add_test(tc, finger_at_limit_steps_are_solved);
  tcase_add_test(tc, box_rests_near_palm_corner);
  tcase_add_test(tc, box_slides_over_palm_corner);
  tcase_add_test(tc, determinism);
  tcase_add_test(tc, steps_do_not_allocate);
  tcase_add_test(tc, shipped_scenes_stay_apart);
  tcase_add_test(tc, random_mu_per_contact);
  tcase_add_test(tc, bad_input_keeps_state);
  tcase_add_test(tc, paper_scene_contacts);
  tcase_add_test(tc, tool_json_samples);
  tcase_add_test(tc, tool_text_and_bad_input);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? 1 : 0;
}
