/* Phase 2: quintic boundary conditions, mode switching on crafted ranges,
 * Check_Caging and tau_static on crafted inputs, the paper scene end to end
 * (kinematic consistency checked by an independent contact search,
 * torques against the ranges, determinism), the controller's PD law, and
 * the execution in the plant. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lcp_check.h"
#include "wham/contact.h"
#include "wham/plan.h"
#include "wham/scene.h"
#include "wham/sim.h"
#include "wham/traj.h"

static wham_scene load_from(const char *dir, const char *name) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  wham_scene s;
  wham_error e;
  ck_assert_int_eq(wham_scene_load(path, &s, &e), WHAM_OK);
  return s;
}

/* a shipped scene */
static wham_scene load(const char *name) { return load_from(WHAM_SCENES, name); }

/* a scene of tests/data */
static wham_scene load_data(const char *name) { return load_from(WHAM_TEST_DATA, name); }

/* ---- quintic ------------------------------------------------------------- */

START_TEST(quintic_boundary_conditions) {
  const double cases[][3] = {{0.3, 1.2, 0.5}, {2.3, 2.2143, 0.5}, {-1.0, -3.0, 1.7}, {0.5, 0.5, 0.2}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    wham_quintic q = {cases[k][0], cases[k][1], cases[k][2]};
    double th, thd, thdd;
    wham_quintic_eval(&q, 0.0, &th, &thd, &thdd);
    ck_assert_double_eq_tol(th, q.th0, 1e-15);
    ck_assert_double_eq_tol(thd, 0.0, 1e-15);
    ck_assert_double_eq_tol(thdd, 0.0, 1e-15);
    wham_quintic_eval(&q, q.T, &th, &thd, &thdd);
    ck_assert_double_eq_tol(th, q.th1, 1e-14);
    ck_assert_double_eq_tol(thd, 0.0, 1e-12);
    ck_assert_double_eq_tol(thdd, 0.0, 1e-10);
    /* symmetric about the middle: half way, the largest speed 15/8 d/T, no acceleration */
    wham_quintic_eval(&q, 0.5 * q.T, &th, &thd, &thdd);
    ck_assert_double_eq_tol(th, 0.5 * (q.th0 + q.th1), 1e-14);
    ck_assert_double_eq_tol(thd, 15.0 / 8.0 * (q.th1 - q.th0) / q.T, 1e-12);
    ck_assert_double_eq_tol(thdd, 0.0, 1e-9);
    /* derivatives against central differences of the angle and of the speed */
    double h = 1e-6, worst_v = 0.0, worst_a = 0.0;
    for (int i = 1; i < 50; i++) {
      double t = q.T * i / 50.0, a, b, va, vb;
      wham_quintic_eval(&q, t - h, &a, &va, NULL);
      wham_quintic_eval(&q, t + h, &b, &vb, NULL);
      wham_quintic_eval(&q, t, NULL, &thd, &thdd);
      worst_v = fmax(worst_v, fabs((b - a) / (2 * h) - thd));
      worst_a = fmax(worst_a, fabs((vb - va) / (2 * h) - thdd));
    }
    ck_assert_double_le(worst_v, 1e-6);
    ck_assert_double_le(worst_a, 1e-4);
    /* outside [0, T] it holds the end values */
    wham_quintic_eval(&q, -1.0, &th, &thd, NULL);
    ck_assert_double_eq_tol(th, q.th0, 1e-15);
    wham_quintic_eval(&q, 10.0 * q.T, &th, &thd, NULL);
    ck_assert_double_eq_tol(th, q.th1, 1e-14);
    ck_assert_double_eq_tol(thd, 0.0, 1e-12);
  }
}
END_TEST

/* ---- mode assignment on crafted ranges ------------------------------------ */

static wham_torque_range R(double lo, double hi) {
  wham_torque_range r = {false, lo, hi};
  return r;
}
static const wham_torque_range EMPTY = {true, 0.0, 0.0};

static void fill(wham_traj_step_ranges *in, int a, int b, int edge, int seg, wham_torque_range r) {
  for (int i = a; i < b; i++) {
    in[i].edge = edge;
    in[i].segment = seg;
    in[i].intersection = r;
    in[i].caging_possible = false;
  }
}

START_TEST(modes_all_quasi_static) {
  wham_traj_step_ranges in[40];
  wham_traj_mode m[40];
  wham_traj_interval iv[8];
  int n_iv = -1;
  fill(in, 0, 20, 0, 0, R(0.1, 3.0));
  fill(in, 20, 40, 1, 0, R(0.2, 2.0)); /* overlapping ranges across a transition */
  ck_assert_int_eq(wham_traj_assign_modes(in, 40, 5, m, iv, 8, &n_iv), WHAM_OK);
  ck_assert_int_eq(n_iv, 0);
  for (int i = 0; i < 40; i++) ck_assert_int_eq(m[i], WHAM_TRAJ_QUASI_STATIC);
}
END_TEST

START_TEST(modes_vanished_range_is_case_2) {
  wham_traj_step_ranges in[60];
  wham_traj_mode m[60];
  wham_traj_interval iv[8];
  int n_iv = -1;
  fill(in, 0, 60, 0, 0, R(1.0, 7.0));
  fill(in, 12, 25, 0, 0, EMPTY);
  fill(in, 40, 43, 0, 0, EMPTY);
  ck_assert_int_eq(wham_traj_assign_modes(in, 60, 5, m, iv, 8, &n_iv), WHAM_OK);
  ck_assert_int_eq(n_iv, 2);
  ck_assert_int_eq(iv[0].first, 12);
  ck_assert_int_eq(iv[0].last, 24);
  ck_assert_int_eq(iv[0].dyn_case, 2);
  ck_assert_int_eq(iv[1].first, 40);
  ck_assert_int_eq(iv[1].last, 42);
  ck_assert_int_eq(iv[1].dyn_case, 2);
  for (int i = 0; i < 60; i++)
    ck_assert_int_eq(m[i], (i >= 12 && i < 25) || (i >= 40 && i < 43) ? WHAM_TRAJ_DYNAMIC
                                                                       : WHAM_TRAJ_QUASI_STATIC);
}
END_TEST

START_TEST(modes_split_range_is_case_1) {
  wham_traj_step_ranges in[50];
  wham_traj_mode m[50];
  wham_traj_interval iv[8];
  int n_iv = -1;
  /* before the transition at step 30 only [0.5, 1.5], after it only [2.0, 7.0] */
  fill(in, 0, 30, 3, 1, R(0.5, 1.5));
  fill(in, 30, 50, 4, 1, R(2.0, 7.0));
  ck_assert_int_eq(wham_traj_assign_modes(in, 50, 8, m, iv, 8, &n_iv), WHAM_OK);
  ck_assert_int_eq(n_iv, 1);
  ck_assert_int_eq(iv[0].first, 22);
  ck_assert_int_eq(iv[0].last, 29);
  ck_assert_int_eq(iv[0].dyn_case, 1);
  for (int i = 0; i < 50; i++)
    ck_assert_int_eq(m[i], i >= 22 && i < 30 ? WHAM_TRAJ_DYNAMIC : WHAM_TRAJ_QUASI_STATIC);
  /* lead 0: the split is found but no step is given to it */
  ck_assert_int_eq(wham_traj_assign_modes(in, 50, 0, m, iv, 8, &n_iv), WHAM_OK);
  ck_assert_int_eq(n_iv, 0);
  /* a lead longer than the edge stops at the segment's start */
  ck_assert_int_eq(wham_traj_assign_modes(in, 50, 100, m, iv, 8, &n_iv), WHAM_OK);
  ck_assert_int_eq(n_iv, 1);
  ck_assert_int_eq(iv[0].first, 0);
  /* touching ranges are not a split (Condition 2 holds at the common torque) */
  fill(in, 30, 50, 4, 1, R(1.5, 7.0));
  ck_assert_int_eq(wham_traj_assign_modes(in, 50, 8, m, iv, 8, &n_iv), WHAM_OK);
  ck_assert_int_eq(n_iv, 0);
  /* between segments the torque finger changes: never a split */
  fill(in, 30, 50, 4, 2, R(2.0, 7.0));
  ck_assert_int_eq(wham_traj_assign_modes(in, 50, 8, m, iv, 8, &n_iv), WHAM_OK);
  ck_assert_int_eq(n_iv, 0);
}
END_TEST

START_TEST(modes_caging_crossing) {
  wham_traj_step_ranges in[60];
  wham_traj_mode m[60];
  wham_traj_interval iv[8];
  int n_iv = -1;
  fill(in, 0, 40, 0, 0, R(0.3, 7.0));
  fill(in, 40, 60, 1, 1, R(0.3, 7.0));
  fill(in, 25, 40, 0, 0, EMPTY); /* the range vanishes once the object tips over */
  for (int i = 20; i < 30; i++) in[i].caging_possible = true; /* the crossing at 20 */
  ck_assert_int_eq(wham_traj_assign_modes(in, 60, 5, m, iv, 8, &n_iv), WHAM_OK);
  ck_assert_int_eq(n_iv, 0); /* caging covers the empty steps: no dynamic interval */
  for (int i = 0; i < 60; i++) {
    wham_traj_mode want = i >= 20 && i < 40 ? WHAM_TRAJ_CAGING : WHAM_TRAJ_QUASI_STATIC;
    ck_assert_int_eq(m[i], want);
  }
  /* without the crossing the empty run is dynamic */
  for (int i = 20; i < 30; i++) in[i].caging_possible = false;
  ck_assert_int_eq(wham_traj_assign_modes(in, 60, 5, m, iv, 8, &n_iv), WHAM_OK);
  ck_assert_int_eq(n_iv, 1);
  ck_assert_int_eq(iv[0].first, 25);
  ck_assert_int_eq(iv[0].last, 39);
}
END_TEST

START_TEST(modes_bad_input) {
  wham_traj_step_ranges in[4];
  wham_traj_mode m[4];
  wham_traj_interval iv[1];
  int n_iv;
  fill(in, 0, 4, 0, 0, EMPTY);
  in[2].intersection = R(0, 1);
  ck_assert_int_eq(wham_traj_assign_modes(NULL, 4, 0, m, iv, 1, &n_iv), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_traj_assign_modes(in, 0, 0, m, iv, 1, &n_iv), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_traj_assign_modes(in, 4, -1, m, iv, 1, &n_iv), WHAM_ERR_INVALID_ARG);
  /* two empty runs, room for one */
  ck_assert_int_eq(wham_traj_assign_modes(in, 4, 0, m, iv, 1, &n_iv), WHAM_ERR_LIMIT);
  ck_assert_int_eq(n_iv, 2);
}
END_TEST

/* ---- tau_static and Check_Caging ------------------------------------------ */

START_TEST(tau_static_rule) {
  /* pushing with positive torque: tau_min + margin (the paper) */
  ck_assert_double_eq_tol(wham_traj_tau_static(R(-0.05, 7.0), 2.0), 1.95, 1e-15);
  ck_assert_int_eq(wham_traj_push_sign(R(-0.05, 7.0)), 1);
  /* pushing with negative torque: the mirror, tau_max - margin */
  ck_assert_double_eq_tol(wham_traj_tau_static(R(-7.0, 0.0017), 2.0), -1.9983, 1e-15);
  ck_assert_int_eq(wham_traj_push_sign(R(-7.0, 0.0017)), -1);
  /* a narrow range clips */
  ck_assert_double_eq_tol(wham_traj_tau_static(R(0.21, 0.39), 2.0), 0.39, 1e-15);
  ck_assert_double_eq_tol(wham_traj_tau_static(R(-0.39, -0.21), 2.0), -0.39, 1e-15);
  ck_assert_double_eq(wham_traj_tau_static(EMPTY, 2.0), 0.0);
}
END_TEST

static wham_contact palm_vertex(double x, double y) {
  wham_contact c;
  memset(&c, 0, sizeof c);
  c.body = WHAM_BODY_PALM;
  c.kind = WHAM_CONTACT_OBJECT_VERTEX;
  c.point = wham_v2(x, y);
  c.normal = wham_v2(0, 1);
  c.tangent = wham_v2(-1, 0);
  return c;
}

START_TEST(caging_check_crafted) {
  wham_scene s = load("paper_hexagon.yaml");
  wham_config q = {0.01, 0.05, 0.3, {1.0, 2.0}};
  wham_contact c[4];
  memset(c, 0, sizeof c);
  c[0] = palm_vertex(0.0, 0.0); /* pivot left of the centroid */
  c[1].body = WHAM_BODY_LEFT;
  c[2].body = WHAM_BODY_RIGHT;
  c[3].body = WHAM_BODY_RIGHT;
  /* gravity about a pivot left of the centroid turns the object clockwise */
  ck_assert(wham_traj_caging_check(&s, &q, c, 4, -0.2));
  ck_assert(!wham_traj_caging_check(&s, &q, c, 4, +0.2));
  ck_assert(!wham_traj_caging_check(&s, &q, c, 4, 0.0));
  /* the centroid crosses the vertical through the pivot: counter-clockwise now */
  q.x = -0.01;
  ck_assert(wham_traj_caging_check(&s, &q, c, 4, +0.2));
  ck_assert(!wham_traj_caging_check(&s, &q, c, 4, -0.2));
  /* exactly above the pivot: no moment */
  q.x = 0.0;
  ck_assert(!wham_traj_caging_check(&s, &q, c, 4, +0.2));
  /* two palm contacts: no pivot */
  q.x = -0.01;
  c[1] = palm_vertex(0.05, 0.0);
  ck_assert(!wham_traj_caging_check(&s, &q, c, 4, +0.2));
  /* a palm vertex on an object edge is no pivot vertex of the object */
  c[1].body = WHAM_BODY_LEFT;
  c[0].kind = WHAM_CONTACT_BODY_VERTEX;
  ck_assert(!wham_traj_caging_check(&s, &q, c, 4, +0.2));
}
END_TEST

/* ---- the paper scene end to end ------------------------------------------- */

/* Phase 1 and Phase 2 on the scene in *s */
static wham_traj *scene_traj(wham_scene *s, wham_traj_report *rep, uint64_t seed) {
  wham_plan_options po = wham_plan_options_from_scene(s);
  po.seed = seed;
  wham_planner *p = NULL;
  ck_assert_int_eq(wham_planner_create(s, &po, &p), WHAM_OK);
  wham_plan_report pr;
  ck_assert_int_eq(wham_planner_run(p, &pr), WHAM_OK);
  ck_assert_int_eq(pr.outcome, WHAM_PLAN_FOUND);
  wham_traj *tr = NULL;
  ck_assert_int_eq(wham_traj_generate_from_planner(s, p, NULL, &tr, rep), WHAM_OK);
  wham_planner_destroy(p);
  ck_assert_ptr_nonnull(tr);
  return tr;
}

static wham_traj *paper_traj(wham_scene *s, wham_traj_report *rep, uint64_t seed) {
  *s = load("paper_hexagon.yaml");
  return scene_traj(s, rep, seed);
}

START_TEST(paper_scene_trajectory) {
  wham_scene s;
  wham_traj_report rep;
  wham_traj *tr = paper_traj(&s, &rep, 1);
  int n = wham_traj_sample_count(tr);
  double dt = s.trajectory.dt;
  ck_assert_int_eq(n, rep.n_samples);
  ck_assert_double_eq_tol(wham_traj_sample_at(tr, n - 1)->t, rep.duration, 1e-9);
  /* every segment lasts segment_time (time_per_rad = 0) */
  for (int k = 0; k < wham_traj_segment_count(tr); k++) {
    const wham_traj_segment *g = wham_traj_segment_at(tr, k);
    ck_assert_double_eq_tol(g->quintic.T, s.trajectory.segment_time, 0.5 * dt);
    /* the segment's samples follow its quintic, and its last planned
     * configuration reaches theta_B */
    for (int i = g->first_sample; i < g->first_sample + g->n_samples; i++) {
      const wham_traj_sample *sm = wham_traj_sample_at(tr, i);
      double th;
      wham_quintic_eval(&g->quintic, sm->t - g->t0, &th, NULL, NULL);
      ck_assert_double_eq_tol(sm->theta_v, th, 1e-12);
      ck_assert_double_eq_tol(sm->q.theta[g->vel_finger], sm->theta_v, 1e-9);
    }
    /* consecutive segments reverse or change the velocity finger */
    if (k > 0) {
      const wham_traj_segment *p = wham_traj_segment_at(tr, k - 1);
      ck_assert(p->vel_finger != g->vel_finger || p->direction != g->direction);
    }
  }
  /* planned configurations: at least four contacts within 1e-6 m by an
   * independent contact search, and no penetration */
  int modes[3] = {0, 0, 0};
  double worst_pen = 0.0;
  for (int i = 0; i < n; i++) {
    const wham_traj_sample *sm = wham_traj_sample_at(tr, i);
    wham_contact_options co = {1e-6, 1e-6, 1e-6};
    wham_contact c[WHAM_MAX_CONTACTS];
    int nc = 0;
    ck_assert_int_eq(wham_contacts_find(&s, &sm->q, &co, c, WHAM_MAX_CONTACTS, &nc), WHAM_OK);
    ck_assert_int_ge(nc, 4);
    double pen = wham_config_penetration(&s, &sm->q, NULL, NULL);
    if (pen > worst_pen) worst_pen = pen;
    /* torques: within the limit; quasi-static steps inside the intersection */
    int T = 1 - sm->vel_finger;
    ck_assert_double_le(fabs(sm->tau_t), s.finger[T].torque_limit + 1e-12);
    if (sm->mode == WHAM_TRAJ_QUASI_STATIC) {
      ck_assert(!sm->intersection.empty);
      ck_assert_double_ge(sm->tau_t, sm->intersection.lo - 1e-12);
      ck_assert_double_le(sm->tau_t, sm->intersection.hi + 1e-12);
    }
    /* the intersection is inside both ranges */
    if (!sm->intersection.empty) {
      ck_assert(!sm->range_mu_min.empty && !sm->range_mu_max.empty);
      ck_assert_double_ge(sm->intersection.lo, fmax(sm->range_mu_min.lo, sm->range_mu_max.lo) - 1e-12);
      ck_assert_double_le(sm->intersection.hi, fmin(sm->range_mu_min.hi, sm->range_mu_max.hi) + 1e-12);
    }
    modes[sm->mode]++;
  }
  printf("paper scene: %d samples, %.3f s, deepest penetration of a planned configuration %.3g m; "
         "steps quasi-static %d, dynamic %d, caging %d\n",
         n, rep.duration, worst_pen, modes[0], modes[1], modes[2]);
  ck_assert_double_le(worst_pen, 1e-6);
  ck_assert_int_gt(modes[WHAM_TRAJ_QUASI_STATIC], 0);
  ck_assert_int_gt(modes[WHAM_TRAJ_DYNAMIC], 0);
  ck_assert_int_gt(modes[WHAM_TRAJ_CAGING], 0);
  /* the timeline covers the samples once, in order */
  int next = 0;
  for (int k = 0; k < wham_traj_interval_count(tr); k++) {
    const wham_traj_interval *v = wham_traj_interval_at(tr, k);
    ck_assert_int_eq(v->first, next);
    for (int i = v->first; i <= v->last; i++) ck_assert_int_eq(wham_traj_sample_at(tr, i)->mode, v->mode);
    printf("  %-12s %.3f - %.3f s tau %.3f margin %.3f%s\n", wham_traj_mode_name(v->mode), v->t0, v->t1,
           v->tau, v->margin, v->mode == WHAM_TRAJ_DYNAMIC && !v->verified ? " (not verified)" : "");
    next = v->last + 1;
  }
  ck_assert_int_eq(next, n);
  wham_traj_destroy(tr);
}
END_TEST

static bool same_range(wham_torque_range a, wham_torque_range b) {
  return a.empty == b.empty && a.lo == b.lo && a.hi == b.hi;
}

/* bit-identical values (compared field by field: struct padding is not data) */
static bool same_sample(const wham_traj_sample *a, const wham_traj_sample *b) {
  return a->t == b->t && a->segment == b->segment && a->edge == b->edge && a->vel_finger == b->vel_finger &&
         a->theta_v == b->theta_v && a->theta_v_dot == b->theta_v_dot && a->theta_v_ddot == b->theta_v_ddot &&
         a->tau_t == b->tau_t && a->tau_v_ff == b->tau_v_ff && a->mode == b->mode &&
         same_range(a->range_mu_min, b->range_mu_min) && same_range(a->range_mu_max, b->range_mu_max) &&
         same_range(a->intersection, b->intersection) && same_range(a->robust, b->robust) &&
         a->caging_possible == b->caging_possible && a->static_ok == b->static_ok && a->q.x == b->q.x &&
         a->q.y == b->q.y && a->q.phi == b->q.phi && a->q.theta[0] == b->q.theta[0] &&
         a->q.theta[1] == b->q.theta[1] && memcmp(a->x_dot, b->x_dot, sizeof a->x_dot) == 0 &&
         memcmp(a->theta_dot, b->theta_dot, sizeof a->theta_dot) == 0;
}

START_TEST(determinism) {
  wham_scene s;
  wham_traj_report r1, r2;
  wham_traj *a = paper_traj(&s, &r1, 1);
  wham_traj *b = paper_traj(&s, &r2, 1);
  ck_assert_int_eq(wham_traj_sample_count(a), wham_traj_sample_count(b));
  for (int i = 0; i < wham_traj_sample_count(a); i++)
    ck_assert(same_sample(wham_traj_sample_at(a, i), wham_traj_sample_at(b, i)));
  ck_assert_int_eq(wham_traj_interval_count(a), wham_traj_interval_count(b));
  for (int i = 0; i < wham_traj_interval_count(a); i++) {
    const wham_traj_interval *u = wham_traj_interval_at(a, i), *v = wham_traj_interval_at(b, i);
    ck_assert(u->mode == v->mode && u->first == v->first && u->last == v->last && u->tau == v->tau &&
              u->margin == v->margin && u->verified == v->verified && u->dyn_error == v->dyn_error);
  }
  ck_assert_int_eq(r1.n_samples, r2.n_samples);
  ck_assert_int_eq(r1.sim_steps, r2.sim_steps);
  ck_assert_int_eq(r1.static_raised, r2.static_raised);
  /* executing either in the plant gives bit-identical runs */
  wham_sim_options so = wham_sim_options_default(&s);
  so.friction = WHAM_SIM_MU_RANDOM;
  so.seed = 7;
  wham_traj_exec_report ea, eb;
  ck_assert_int_eq(wham_traj_execute(a, &s, &so, 0.1, NULL, NULL, &ea), WHAM_OK);
  ck_assert_int_eq(wham_traj_execute(b, &s, &so, 0.1, NULL, NULL, &eb), WHAM_OK);
  ck_assert_int_eq(ea.steps, eb.steps);
  ck_assert(ea.final.x == eb.final.x && ea.final.y == eb.final.y && ea.final.phi == eb.final.phi &&
            ea.final.theta[0] == eb.final.theta[0] && ea.final.theta[1] == eb.final.theta[1]);
  wham_traj_destroy(a);
  wham_traj_destroy(b);
}
END_TEST

START_TEST(controller_pd_law) {
  wham_scene s;
  wham_traj_report rep;
  wham_traj *tr = paper_traj(&s, &rep, 1);
  wham_traj_options o = wham_traj_options_of(tr);
  int n = wham_traj_sample_count(tr);
  for (int i = 0; i < n; i += 97) {
    const wham_traj_sample *sm = wham_traj_sample_at(tr, i);
    int V = sm->vel_finger, T = 1 - V;
    double th[2] = {sm->q.theta[0] + 0.01, sm->q.theta[1] - 0.02};
    double thd[2] = {0.3, -0.1};
    wham_traj_command cmd;
    ck_assert_int_eq(wham_traj_control(tr, &s, sm->t + 0.25 * o.dt, th, thd, &cmd), WHAM_OK);
    ck_assert_int_eq(cmd.sample, i);
    double want = o.kp * (sm->theta_v - th[V]) + o.kd * (sm->theta_v_dot - thd[V]) + sm->tau_v_ff;
    double L = s.finger[V].torque_limit;
    want = fmax(-L, fmin(L, want));
    ck_assert_double_eq_tol(cmd.tau[V], want, 1e-12);
    ck_assert_double_eq(cmd.tau[T], sm->tau_t);
  }
  /* after the end: the last sample */
  double th[2] = {0, 0}, thd[2] = {0, 0};
  wham_traj_command cmd;
  ck_assert_int_eq(wham_traj_control(tr, &s, 100.0, th, thd, &cmd), WHAM_OK);
  ck_assert_int_eq(cmd.sample, n - 1);
  ck_assert_int_eq(wham_traj_control(tr, &s, NAN, th, thd, &cmd), WHAM_ERR_INVALID_ARG);
  wham_traj_destroy(tr);
}
END_TEST

START_TEST(bad_input) {
  wham_scene s = load("paper_hexagon.yaml");
  wham_traj *tr = (wham_traj *)&s;
  wham_traj_report rep;
  wham_subgoal path[2];
  memset(path, 0, sizeof path);
  ck_assert_int_eq(wham_traj_generate(&s, path, 1, NULL, &tr, &rep), WHAM_ERR_INVALID_ARG);
  ck_assert_ptr_null(tr);
  path[1].finger = 3;
  path[1].direction = 1;
  ck_assert_int_eq(wham_traj_generate(&s, path, 2, NULL, &tr, &rep), WHAM_ERR_INVALID_ARG);
  wham_traj_options o = wham_traj_options_from_scene(&s);
  o.dt = 0.0;
  path[1].finger = 0;
  ck_assert_int_eq(wham_traj_generate(&s, path, 2, &o, &tr, &rep), WHAM_ERR_INVALID_ARG);
  wham_traj_destroy(NULL);
}
END_TEST

/* The first design of the paper scene (tests/data/traj/hexagon_far_slide.yaml):
 * its tipping edge (the object leaves the palm's corner and turns about its
 * left palm vertex) is quasi-static at mu* = 0 only for an ideal velocity
 * finger: judged with the velocity finger's own torque limit
 * (wham_plan_options.v_torque_share) the same motion is infeasible from its
 * first step, and no path is left. */
START_TEST(tipping_needs_more_than_the_velocity_finger_has) {
  wham_scene s = load_data("traj/hexagon_far_slide.yaml");
  wham_plan_options po = wham_plan_options_from_scene(&s);
  ck_assert(po.v_torque_share == 0.0);
  wham_planner *p = NULL;
  ck_assert_int_eq(wham_planner_create(&s, &po, &p), WHAM_OK);
  wham_plan_report pr;
  ck_assert_int_eq(wham_planner_run(p, &pr), WHAM_OK);
  ck_assert_int_eq(pr.outcome, WHAM_PLAN_FOUND);
  int n = 0;
  const int *path = wham_planner_path(p, &n);
  wham_plan_options lim = po;
  lim.v_torque_share = 0.8;
  int tipping = 0, blocked = 0;
  for (int k = 0; k + 1 < n; k++) {
    const wham_subgoal *P = wham_planner_subgoal(p, path[k]), *C = wham_planner_subgoal(p, path[k + 1]);
    wham_contact c[4];
    int palm = 0;
    for (int i = 0; i < 4; i++) {
      c[i] = P->contacts[C->edge_contacts[i]];
      palm += c[i].body == WHAM_BODY_PALM;
    }
    wham_motion ideal, real;
    ck_assert_int_eq(wham_plan_move(&s, &po, &P->q, c, C->finger, C->direction, 0.02, false, &ideal), WHAM_OK);
    ck_assert_int_eq(wham_plan_move(&s, &lim, &P->q, c, C->finger, C->direction, 0.02, false, &real), WHAM_OK);
    bool turns = palm == 1 && fabs(C->q.phi - P->q.phi) > 0.02 && C->mode == WHAM_EDGE_QUASI_STATIC;
    if (!turns) continue;
    tipping++;
    ck_assert_int_ne(ideal.event, WHAM_EVENT_INFEASIBLE);
    if (real.event == WHAM_EVENT_INFEASIBLE && real.travel < 1e-6) blocked++;
  }
  printf("tipping edges on the path: %d, infeasible for a velocity finger limited to 0.8 x %.1f N m: %d\n",
         tipping, s.finger[WHAM_LEFT].torque_limit, blocked);
  ck_assert_int_ge(tipping, 1);
  ck_assert_int_ge(blocked, 1);
  wham_planner_destroy(p);
  ck_assert_int_eq(wham_planner_create(&s, &lim, &p), WHAM_OK);
  ck_assert_int_eq(wham_planner_run(p, &pr), WHAM_OK);
  ck_assert_int_ne(pr.outcome, WHAM_PLAN_FOUND);
  wham_planner_destroy(p);
}
END_TEST

/* Seed 2's plan of the paper scene has quasi-static steps where Check_Static
 * fails at every torque of the intersection (a contact would roll at some
 * friction sample). Phase 2 makes each such stretch dynamic manipulation
 * (case 3) and verifies it like the others: the trajectory is verified, the
 * stretch is a verified dynamic interval, and the plant reaches the goal at
 * both friction bounds. */
START_TEST(check_static_failure_becomes_dynamic) {
  wham_scene s;
  wham_traj_report rep;
  wham_traj *tr = paper_traj(&s, &rep, 2);
  ck_assert_int_gt(rep.static_rescued, 0);
  ck_assert_int_eq(rep.static_failures, 0);
  ck_assert_int_eq(rep.dyn_unverified, 0);
  ck_assert_int_eq(rep.outcome, WHAM_TRAJ_OK);
  int case3 = 0, steps = 0;
  for (int k = 0; k < wham_traj_interval_count(tr); k++) {
    const wham_traj_interval *v = wham_traj_interval_at(tr, k);
    if (v->mode != WHAM_TRAJ_DYNAMIC || v->dyn_case != 3) continue;
    case3++;
    ck_assert(v->verified);
    ck_assert_double_le(fabs(v->tau), s.finger[1 - wham_traj_sample_at(tr, v->first)->vel_finger].torque_limit);
    for (int i = v->first; i <= v->last; i++) {
      const wham_traj_sample *sm = wham_traj_sample_at(tr, i);
      ck_assert_int_eq(sm->mode, WHAM_TRAJ_DYNAMIC);
      ck_assert(sm->static_ok);
      ck_assert_double_eq(sm->tau_t, v->tau);
      steps++;
    }
  }
  ck_assert_int_ge(case3, 1);
  ck_assert_int_eq(steps, rep.static_rescued);
  for (int m = 0; m < 2; m++) {
    wham_sim_options so = wham_sim_options_default(&s);
    so.mu = m ? s.friction.mu_max : s.friction.mu_min;
    wham_traj_exec_report er;
    ck_assert_int_eq(wham_traj_execute(tr, &s, &so, 0.5, NULL, NULL, &er), WHAM_OK);
    ck_assert_msg(er.reached, "seed 2 at mu %.3f: final error %.4f m %.4f m %.4f rad", so.mu, er.goal_error[0],
                  er.goal_error[1], er.goal_error[2]);
  }
  wham_traj_destroy(tr);
}
END_TEST

/* ---- execution in the plant (the decisive test) ---------------------------- */

/* Largest position deviation of the plant from the plan before time t_end. */
typedef struct track_dev {
  double t_end;
  double dev;
} track_dev;

static void track_fn(void *user, const wham_sim_state *st, const wham_traj_sample *sm, const double tau[2]) {
  (void)tau;
  track_dev *d = user;
  if (st->t >= d->t_end) return;
  double e = fmax(fabs(st->q.x - sm->q.x), fabs(st->q.y - sm->q.y));
  if (e > d->dev) d->dev = e;
}

/* The quasi-static motion before the first dynamic interval is followed by
 * the plant at every friction coefficient of the bounds. On the first design
 * of the paper scene (a long slide along the palm) within half the goal's
 * position tolerance: the velocity finger's torque cap is judged at the
 * worse bound, so the finger does not saturate at mu_max and fall behind (it
 * did by 7.2 mm at mu = 0.075 when the cap was judged at the mid friction).
 * On the paper scene within the whole tolerance: there the tipping that
 * precedes the dynamic interval starts up to 40 ms late at mu = 0.1 (6.7 mm
 * behind at the worst) and the plant catches up in the caging that follows. */
START_TEST(quasi_static_tracked_at_every_mu) {
  wham_scene s;
  wham_traj_report rep;
  static const struct {
    const char *name;
    bool data;
    double share;
  } cases[2] = {{"traj/hexagon_far_slide.yaml", true, 0.5}, {"paper_hexagon.yaml", false, 1.0}};
  int c = _i;
  s = cases[c].data ? load_data(cases[c].name) : load(cases[c].name);
  wham_traj *tr = scene_traj(&s, &rep, 1);
  double t_dyn = -1.0;
  for (int k = 0; k < wham_traj_interval_count(tr); k++)
    if (wham_traj_interval_at(tr, k)->mode == WHAM_TRAJ_DYNAMIC) {
      t_dyn = wham_traj_interval_at(tr, k)->t0;
      break;
    }
  ck_assert(t_dyn > 0.5);
  for (int m = 0; m <= 4; m++) {
    wham_sim_options so = wham_sim_options_default(&s);
    so.mu = s.friction.mu_min + (s.friction.mu_max - s.friction.mu_min) * m / 4.0;
    track_dev d = {t_dyn, 0.0};
    wham_traj_exec_report er;
    ck_assert_int_eq(wham_traj_execute(tr, &s, &so, 0.0, track_fn, &d, &er), WHAM_OK);
    printf("%s, mu %.3f: largest deviation before %.3f s: %.2f mm\n", cases[c].name, so.mu, t_dyn, 1e3 * d.dev);
    ck_assert_msg(d.dev < cases[c].share * s.goal.tolerance[0],
                  "%s, mu %.3f: the plant left the plan by %.4f m before %.3f s", cases[c].name, so.mu, d.dev, t_dyn);
  }
  wham_traj_destroy(tr);
}
END_TEST

/* ---- the LCPs Phase 2 and the plant solve ------------------------------- */

/* Copies of the pure LCPs a run solves (wham_lcp_trace_fn), dense. */
typedef struct traced {
  int count, cap, warm, mixed, unsolved;
  int *n;
  double **M, **q;
} traced;

static void trace_lcp(void *user, const wham_lcp *p, const int *basis_in, const wham_lcp_report *rep) {
  traced *t = user;
  if (p->nfree != 0 || !p->M) {
    t->mixed++;
    return;
  }
  if (rep->outcome != WHAM_LCP_SOLVED) t->unsolved++;
  if (t->count == t->cap) {
    t->cap = 2 * t->cap + 256;
    t->n = realloc(t->n, sizeof *t->n * (size_t)t->cap);
    t->M = realloc(t->M, sizeof *t->M * (size_t)t->cap);
    t->q = realloc(t->q, sizeof *t->q * (size_t)t->cap);
    ck_assert(t->n && t->M && t->q);
  }
  int n = p->n, k = t->count++;
  t->n[k] = n;
  t->M[k] = malloc(sizeof(double) * (size_t)n * (size_t)n);
  t->q[k] = malloc(sizeof(double) * (size_t)n);
  ck_assert(t->M[k] && t->q[k]);
  memcpy(t->M[k], p->M, sizeof(double) * (size_t)n * (size_t)n);
  memcpy(t->q[k], p->q, sizeof(double) * (size_t)n);
  t->warm += basis_in != NULL;
}

static void traced_free(traced *t) {
  for (int k = 0; k < t->count; k++) {
    free(t->M[k]);
    free(t->q[k]);
  }
  free(t->n);
  free(t->M);
  free(t->q);
  memset(t, 0, sizeof *t);
}

/* Every LCP of a shipped scene's run: Phase 2's forward-dynamics checks of
 * eq. (13) (v eliminated, n = 16) and the plant along the trajectory at
 * mu_min, the nominal mu and mu_max (4 rows a contact, one a joint limit).
 * Each was solved in the run (the plant's relaxed retries aside, which are
 * counted), and each is solved again cold by both back ends, the answer
 * checked here. Before the retries of a failed solve took other covering
 * vectors and coarser pivot tolerances, the dense back end ended singular
 * on a plant step of each scene (the first: paper LCP 2522, n = 20;
 * regular 2731, n = 16; pentagon 3020, n = 16): contacts in pairs with
 * equal tangential rows (see tests/data/lcp/plant_equal_rows.lcp). */
START_TEST(traced_lcps_solved_cold) {
  static const char *scenes[3] = {"paper_hexagon.yaml", "regular_hexagon.yaml", "pentagon.yaml"};
  wham_scene s = load(scenes[_i]);
  wham_plan_options po = wham_plan_options_from_scene(&s);
  wham_planner *p = NULL;
  ck_assert_int_eq(wham_planner_create(&s, &po, &p), WHAM_OK);
  wham_plan_report pr;
  ck_assert_int_eq(wham_planner_run(p, &pr), WHAM_OK);
  ck_assert_int_eq(pr.outcome, WHAM_PLAN_FOUND);
  traced phase2 = {0}, plant = {0};
  wham_traj_options to = wham_traj_options_from_scene(&s);
  to.dyn_trace = trace_lcp;
  to.dyn_trace_user = &phase2;
  wham_traj *tr = NULL;
  wham_traj_report rep;
  ck_assert_int_eq(wham_traj_generate_from_planner(&s, p, &to, &tr, &rep), WHAM_OK);
  wham_planner_destroy(p);
  ck_assert_ptr_nonnull(tr);
  /* every verification step was seen (Check_Static's steps come besides) */
  ck_assert_int_ge(phase2.count, rep.sim_steps);
  ck_assert_int_gt(phase2.count, 0);
  ck_assert_int_eq(phase2.mixed, 0);
  ck_assert_int_eq(phase2.warm, phase2.count); /* Phase 2 hands each step the last one's basis */
  const double mus[3] = {s.friction.mu_min, s.friction.nominal, s.friction.mu_max};
  int steps = 0;
  for (int m = 0; m < 3; m++) {
    wham_sim_options so = wham_sim_options_default(&s);
    so.mu = mus[m];
    so.lcp_trace = trace_lcp;
    so.lcp_trace_user = &plant;
    wham_traj_exec_report er;
    ck_assert_int_eq(wham_traj_execute(tr, &s, &so, 0.0, NULL, NULL, &er), WHAM_OK);
    ck_assert(!er.plant_failed);
    steps += er.steps;
  }
  wham_traj_destroy(tr);
  /* the object always lies on something, so every plant step solves one at least */
  ck_assert_int_ge(plant.count, steps);
  ck_assert_int_gt(plant.warm, 0);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(64);
  traced *sets[2] = {&phase2, &plant};
  int solved = 0, total = 0;
  for (int k = 0; k < 2; k++)
    for (int i = 0; i < sets[k]->count; i++) {
      int n = sets[k]->n[i];
      wham_lcp lp = {n, 0, sets[k]->M[i], NULL, NULL, NULL, sets[k]->q[i]};
      for (int be = WHAM_LCP_BACKEND_DENSE; be <= WHAM_LCP_BACKEND_SPARSE; be++) {
        wham_lcp_options o = wham_lcp_options_default();
        o.backend = (wham_lcp_backend)be;
        double z[64];
        wham_lcp_report r;
        ck_assert_int_eq(wham_lcp_solve(ws, &lp, &o, NULL, z, NULL, NULL, &r), WHAM_OK);
        total++;
        ck_assert_msg(r.outcome == WHAM_LCP_SOLVED, "%s: %s LCP %d (n = %d), back end %d: %s after %d pivots",
                      scenes[_i], k ? "plant" : "Phase 2", i, n, be, wham_lcp_outcome_name(r.outcome), r.pivots);
        double v = check_answer(n, 0, lp.M, lp.q, z);
        ck_assert_msg(v < 1e-9, "%s: %s LCP %d: the answer violates it by %g", scenes[_i], k ? "plant" : "Phase 2", i, v);
        solved++;
      }
    }
  printf("%s: %d Phase 2 and %d plant LCPs (%d plant solves warm-started, %d not solved in the run), "
         "%d of %d cold solves right\n",
         scenes[_i], phase2.count, plant.count, plant.warm, plant.unsolved, solved, total);
  wham_lcp_workspace_destroy(ws);
  traced_free(&phase2);
  traced_free(&plant);
}
END_TEST

START_TEST(execution_reaches_goal) {
  wham_scene s;
  wham_traj_report rep;
  wham_traj *tr = paper_traj(&s, &rep, 1);
  static const double mus[5] = {0.0, 0.025, 0.05, 0.075, 0.1};
  int reached = 0, runs = 0;
  for (int k = 0; k < 25; k++) {
    wham_sim_options so = wham_sim_options_default(&s);
    if (k < 5) {
      so.friction = WHAM_SIM_MU_FIXED;
      so.mu = mus[k];
    } else {
      so.friction = WHAM_SIM_MU_RANDOM;
      so.seed = (uint64_t)(k - 4);
    }
    wham_traj_exec_report er;
    ck_assert_int_eq(wham_traj_execute(tr, &s, &so, 0.5, NULL, NULL, &er), WHAM_OK);
    runs++;
    reached += er.reached;
    printf("execution %s %.3f: %s, final error %.4f m %.4f m %.4f rad, off plan from sample %d (segment %d, %s)\n",
           k < 5 ? "mu" : "draw", k < 5 ? mus[k] : (double)(k - 4), er.reached ? "goal" : "MISSED",
           er.goal_error[0], er.goal_error[1], er.goal_error[2], er.first_off, er.first_off_segment,
           er.first_off >= 0 ? wham_traj_mode_name(er.first_off_mode) : "-");
  }
  printf("execution: %d of %d runs reached the goal\n", reached, runs);
  ck_assert_int_eq(reached, runs);
  wham_traj_destroy(tr);
}
END_TEST

int main(void) {
  Suite *s = suite_create("traj");
  TCase *tc = tcase_create("units");
  tcase_add_test(tc, quintic_boundary_conditions);
  tcase_add_test(tc, modes_all_quasi_static);
  tcase_add_test(tc, modes_vanished_range_is_case_2);
  tcase_add_test(tc, modes_split_range_is_case_1);
  tcase_add_test(tc, modes_caging_crossing);
  tcase_add_test(tc, modes_bad_input);
  tcase_add_test(tc, tau_static_rule);
  tcase_add_test(tc, caging_check_crafted);
  suite_add_tcase(s, tc);
  TCase *tp = tcase_create("paper");
  tcase_set_timeout(tp, 900);
  tcase_add_test(tp, paper_scene_trajectory);
  tcase_add_test(tp, determinism);
  tcase_add_test(tp, controller_pd_law);
  tcase_add_test(tp, bad_input);
  tcase_add_loop_test(tp, quasi_static_tracked_at_every_mu, 0, 2);
  tcase_add_test(tp, tipping_needs_more_than_the_velocity_finger_has);
  tcase_add_test(tp, check_static_failure_becomes_dynamic);
  tcase_add_loop_test(tp, traced_lcps_solved_cold, 0, 3);
  suite_add_tcase(s, tp);
  /* The decisive test runs when WHAM_TRAJ_EXECUTE is set (see the
   * registration in tests/CMakeLists.txt). */
  if (getenv("WHAM_TRAJ_EXECUTE")) {
    TCase *te = tcase_create("execution");
    tcase_set_timeout(te, 1800);
    tcase_add_test(te, execution_reaches_goal);
    suite_add_tcase(s, te);
  }
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
