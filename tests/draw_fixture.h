/* draw_fixture.h: a synthetic run on the shipped paper scene for the
 * drawing suite and its benchmark: configurations interpolated between the
 * scene's initial and goal poses (contacts found by the contact module),
 * smooth made-up trajectories and a small made-up network. It only has to
 * exercise the drawing, not to be physically consistent. Include once. */
#ifndef WHAM_TESTS_DRAW_FIXTURE_H
#define WHAM_TESTS_DRAW_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "draw.h"
#include "wham/contact.h"
#include "wham/scene.h"


#define N_NODES 14
#define N_SAMPLES 251
#define N_STATES 2501
#define T_END 2.5

static wham_scene scene;
static wham_draw_subgoal nodes[N_NODES];
static wham_draw_sample samples[N_SAMPLES];
static wham_draw_state states[N_STATES];
static wham_draw_contact state_contacts[N_STATES][4];

/* A smooth step from 0 to 1 on [0, 1] (fifth order). */
static double smooth(double s) {
  if (s <= 0) return 0;
  if (s >= 1) return 1;
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

/* The configuration a fraction s of the way from the initial to the goal pose. */
static wham_config between(double s) {
  wham_config q = wham_scene_initial_config(&scene);
  double e = smooth(s);
  q.x += e * (scene.goal.pose.x - q.x);
  q.y += e * (scene.goal.pose.y - q.y);
  q.phi += e * (scene.goal.pose.phi - q.phi);
  q.theta[WHAM_LEFT] += e * (1.6 - q.theta[WHAM_LEFT]);
  q.theta[WHAM_RIGHT] += e * (1.9 - q.theta[WHAM_RIGHT]);
  return q;
}

static int mode_at(double t) {
  if (t < 0.51) return WHAM_DRAW_QUASI_STATIC;
  if (t < 0.92) return WHAM_DRAW_DYNAMIC;
  if (t < 1.05) return WHAM_DRAW_QUASI_STATIC;
  if (t < 1.17) return WHAM_DRAW_DYNAMIC;
  if (t < 1.46) return WHAM_DRAW_QUASI_STATIC;
  return WHAM_DRAW_CAGING;
}

static void contacts_of(const wham_config *q, wham_draw_contact *out, int max, int *n) {
  wham_contact_options o = wham_contact_options_default();
  o.margin = 0.004;
  wham_contact c[WHAM_MAX_CONTACTS];
  int k = 0;
  wham_status st = wham_contacts_find(&scene, q, &o, c, WHAM_MAX_CONTACTS, &k);
  if (st != WHAM_OK && st != WHAM_ERR_LIMIT) k = 0;
  *n = k < max ? k : max;
  for (int i = 0; i < *n; i++) {
    out[i].point = c[i].point;
    out[i].normal = c[i].normal;
    out[i].body = c[i].body;
  }
}

/* The run; *st (optional) says whether the scene loaded. */
static wham_draw_run make_run_status(wham_status *st) {
  char path[512];
  snprintf(path, sizeof path, "%s/paper_hexagon.yaml", WHAM_SCENES);
  wham_error err;
  wham_status ls = wham_scene_load(path, &scene, &err);
  if (st) *st = ls;

  /* a network: ids, parents (by id), the path 0-2-5-8-11-13, written out
   * of order on purpose */
  static const int id[N_NODES] = {5, 0, 13, 2, 1, 3, 4, 6, 7, 8, 9, 10, 11, 12};
  static const int parent[N_NODES] = {2, -1, 11, 0, 0, 1, 1, 2, 5, 5, 6, 8, 8, 11};
  static const int depth_on_path[14] = {2, 0, 5, 1, -1, -1, -1, -1, -1, 3, -1, -1, 4, -1};
  for (int i = 0; i < N_NODES; i++) {
    wham_draw_subgoal *g = &nodes[i];
    memset(g, 0, sizeof *g);
    g->id = id[i];
    g->parent = parent[i];
    g->kind = id[i] % 2 ? 'Y' : 'X';
    g->edge = id[i] >= 11 ? WHAM_DRAW_EDGE_CAGING : WHAM_DRAW_EDGE_QUASI_STATIC;
    g->on_path = depth_on_path[i] >= 0;
    double s = g->on_path ? depth_on_path[i] / 5.0 : 0.5;
    g->q = between(s);
    contacts_of(&g->q, g->contacts, WHAM_DRAW_MAX_CONTACTS, &g->n_contacts);
    g->velocity_finger = WHAM_RIGHT;
    g->direction = id[i] % 3 ? -1 : 1;
  }
  for (int i = 0; i < N_SAMPLES; i++) {
    wham_draw_sample *x = &samples[i];
    double t = T_END * i / (N_SAMPLES - 1);
    x->t = t;
    x->mode = mode_at(t);
    x->theta_v = scene.finger[WHAM_LEFT].angle + (1.6 - scene.finger[WHAM_LEFT].angle) * smooth(t / T_END);
    double lo = 0.8 + 0.9 * sin(2.0 * t), hi = 3.2 + 1.5 * sin(1.3 * t + 0.4);
    x->t_mu_max[0] = lo - 0.6;
    x->t_mu_max[1] = hi + 1.8 > 7.0 ? 7.0 : hi + 1.8;
    x->t_mu_min[0] = lo;
    x->t_mu_min[1] = hi;
    if (x->mode == WHAM_DRAW_DYNAMIC) x->t_mu_min[0] = x->t_mu_min[1] = NAN;
    if (t > 2.2) x->t_mu_min[1] = x->t_mu_max[1] = INFINITY; /* unbounded above */
    double a = fmax(x->t_mu_min[0], x->t_mu_max[0]), b = fmin(x->t_mu_min[1], x->t_mu_max[1]);
    x->t_both[0] = a <= b ? a : NAN; /* fmax/fmin pass NaN through as the other value */
    x->t_both[1] = a <= b ? b : NAN;
    if (isnan(x->t_mu_min[0])) x->t_both[0] = x->t_both[1] = NAN;
    x->tau_t = x->mode == WHAM_DRAW_CAGING ? 0.5 : x->mode == WHAM_DRAW_DYNAMIC ? 3.5 : lo + 2.0;
  }
  for (int i = 0; i < N_STATES; i++) {
    double t = T_END * i / (N_STATES - 1);
    states[i].t = t;
    states[i].q = between(t / T_END);
    states[i].q.theta[WHAM_LEFT] += 0.03 * sin(8.0 * t);
    contacts_of(&states[i].q, state_contacts[i], 4, &states[i].n_contacts);
    states[i].contacts = state_contacts[i];
  }
  wham_draw_run run = wham_draw_run_empty();
  run.scene = &scene;
  run.subgoals = nodes;
  run.n_subgoals = N_NODES;
  run.samples = samples;
  run.n_samples = N_SAMPLES;
  run.states = states;
  run.n_states = N_STATES;
  run.velocity_finger = WHAM_LEFT;
  run.tau_limit = 7.0;
  return run;
}

#endif
