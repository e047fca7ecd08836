/* plan.c: the subgoal network of Sec. III-A (MAIN_RANDOM_SEARCH,
 * RANDOM_SUBGOAL_Y, RANDOM_SUBGOAL_X, NEW_SUBGOAL) and path extraction.
 *
 * A choice at a Y subgoal is a combination (four of its contacts, the
 * velocity finger, its direction): one subset when the Y has four contacts
 * (the initial configuration), five when it has five, times two fingers
 * times two directions. Each choice is tried at most once, so a Y whose
 * choices are used up is never picked again, and a run ends, at the latest,
 * when no Y has a choice left. NEW_SUBGOAL follows the motion through every
 * X_through (each one a new X subgoal, child of the previous) until a Y_new,
 * the goal or a stopping event.
 *
 * The search runs in two passes. The first is the paper's, with every
 * stretch stopping where eq. (4) gives the statics no sliding direction.
 * When it has tried every choice without reaching the goal, the choices
 * whose first stretch stopped singular at its very start are opened again
 * and, from then on, every stretch takes wham_plan_options.degenerate_start
 * (a start where the velocity finger acts on no contact to first order,
 * such as the link's corner at the joint on an object edge flush with the
 * link, is a second-order motion, not a blocked one). A search that
 * reaches the goal in the first pass never sees the second, so its network
 * is the paper's, bit for bit. */
#include "plan_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "wham/alloc.h"
#include "wham/rng.h"

/* Most choices a Y offers: 5 subsets x 2 fingers x 2 directions. */
#define MAX_CHOICES 20

struct wham_planner {
  wham_scene scene;
  wham_plan_options opt;
  wham_rng rng;
  wham_subgoal *sg;
  uint32_t *used;   /* per subgoal: bit k set when choice k is used or impossible */
  uint32_t *retry;  /* per subgoal: choices whose first stretch stopped singular at its start */
  wham_plan_options opt_first; /* opt without degenerate_start: the first pass's stretches */
  bool second;      /* the second pass runs */
  int n, cap;
  int *ys;          /* ids of the Y subgoals */
  int n_ys;
  int *path;
  int path_len;
  int goal_id;
  wham_plan_report rep;
};

wham_plan_options wham_plan_options_default(void) {
  wham_plan_options o;
  memset(&o, 0, sizeof o);
  o.seed = 1;
  o.max_iterations = 500;
  o.max_subgoals = 5000;
  o.mu = 0.0;
  o.f_min = 0.001;
  o.step = 0.005;
  o.angle_tol = 1e-10;
  o.gap_tol = 1e-12;
  o.rcond_min = 1e-7;
  o.max_travel = 2.0 * WHAM_PI;
  o.caging = true;
  o.v_torque_share = 0.0;
  o.degenerate_start = 1e-4;
  o.goal_share = 1.0;
  o.progress = NULL;
  o.progress_user = NULL;
  return o;
}

wham_plan_options wham_plan_options_from_scene(const wham_scene *s) {
  wham_plan_options o = wham_plan_options_default();
  if (!s) return o;
  o.seed = s->planner.seed;
  o.max_iterations = s->planner.max_iterations;
  o.mu = s->friction.nominal;
  o.f_min = s->statics.f_min;
  o.goal_share = s->planner.goal_share;
  return o;
}

const char *wham_plan_outcome_name(wham_plan_outcome o) {
  switch (o) {
    case WHAM_PLAN_FOUND: return "found";
    case WHAM_PLAN_ITERATION_LIMIT: return "iteration_limit";
    case WHAM_PLAN_EXHAUSTED: return "exhausted";
    case WHAM_PLAN_CAPACITY: return "capacity";
  }
  return "unknown";
}

static int n_subsets(const wham_subgoal *g) { return g->n_contacts == 5 ? 5 : 1; }

/* Choice k of subgoal g: which contact is left out (-1: none), finger, direction. */
static void decode_choice(const wham_subgoal *g, int k, int *skip, int *finger, int *dir) {
  *skip = g->n_contacts == 5 ? k / 4 : -1;
  *finger = (k / 2) % 2;
  *dir = (k % 2) ? 1 : -1;
}

static uint32_t impossible_choices(const wham_planner *p, const wham_subgoal *g) {
  uint32_t m = 0;
  int nc = n_subsets(g) * 4;
  for (int k = 0; k < MAX_CHOICES; k++) {
    if (k >= nc) { m |= 1u << k; continue; }
    int skip, f, dir;
    decode_choice(g, k, &skip, &f, &dir);
    (void)dir;
    /* both fingers must be present and each must touch the object */
    bool has[2] = {false, false};
    for (int i = 0; i < g->n_contacts; i++) {
      if (i == skip) continue;
      if (g->contacts[i].body == WHAM_BODY_LEFT) has[0] = true;
      if (g->contacts[i].body == WHAM_BODY_RIGHT) has[1] = true;
    }
    if (!p->scene.finger[f].present || !p->scene.finger[1 - f].present || !has[0] || !has[1])
      m |= 1u << k;
  }
  return m;
}

static wham_status add_subgoal(wham_planner *p, const wham_subgoal *g, int *id) {
  if (p->n >= p->opt.max_subgoals) return WHAM_ERR_LIMIT;
  if (p->n == p->cap) {
    int cap = p->cap ? 2 * p->cap : 64;
    if (cap > p->opt.max_subgoals) cap = p->opt.max_subgoals;
    wham_subgoal *sg = wham_realloc(p->sg, (size_t)cap * sizeof *sg);
    if (!sg) return WHAM_ERR_NO_MEMORY;
    p->sg = sg;
    uint32_t *used = wham_realloc(p->used, (size_t)cap * sizeof *used);
    if (!used) return WHAM_ERR_NO_MEMORY;
    p->used = used;
    uint32_t *retry = wham_realloc(p->retry, (size_t)cap * sizeof *retry);
    if (!retry) return WHAM_ERR_NO_MEMORY;
    p->retry = retry;
    int *ys = wham_realloc(p->ys, (size_t)cap * sizeof *ys);
    if (!ys) return WHAM_ERR_NO_MEMORY;
    p->ys = ys;
    int *path = wham_realloc(p->path, (size_t)cap * sizeof *path);
    if (!path) return WHAM_ERR_NO_MEMORY;
    p->path = path;
    p->cap = cap;
  }
  int i = p->n++;
  p->sg[i] = *g;
  p->sg[i].id = i;
  p->sg[i].at_goal = wham_plan_goal_distance(&p->scene, &g->q) <= p->opt.goal_share;
  p->used[i] = 0;
  p->retry[i] = 0;
  if (g->kind == WHAM_SUBGOAL_Y) {
    p->used[i] = impossible_choices(p, &p->sg[i]);
    p->ys[p->n_ys++] = i;
    p->rep.y_subgoals++;
  } else {
    p->used[i] = 0xffffffffu;
    p->rep.x_subgoals++;
  }
  p->rep.subgoals = p->n;
  *id = i;
  return WHAM_OK;
}

static void extract_path(wham_planner *p, int goal) {
  int len = 0;
  for (int i = goal; i >= 0; i = p->sg[i].parent) len++;
  int k = len;
  for (int i = goal; i >= 0; i = p->sg[i].parent) p->path[--k] = i;
  p->path_len = len;
  p->goal_id = goal;
  p->rep.path_length = len;
  p->rep.outcome = WHAM_PLAN_FOUND;
}

static void reset(wham_planner *p) {
  p->rng = wham_rng_make(p->opt.seed);
  p->n = 0;
  p->n_ys = 0;
  p->path_len = 0;
  p->goal_id = -1;
  p->second = false;
  memset(&p->rep, 0, sizeof p->rep);
  p->rep.outcome = WHAM_PLAN_ITERATION_LIMIT;
  p->rep.closest_distance = INFINITY;
  p->rep.closest_from = -1;
  p->rep.closest_finger = -1;
}

static wham_status add_initial(wham_planner *p) {
  wham_subgoal g;
  memset(&g, 0, sizeof g);
  g.kind = WHAM_SUBGOAL_Y;
  g.q = wham_scene_initial_config(&p->scene);
  wham_contact c[WHAM_MAX_CONTACTS];
  int n = 0;
  wham_status st = wham_contacts_find(&p->scene, &g.q, NULL, c, WHAM_MAX_CONTACTS, &n);
  if (st != WHAM_OK && st != WHAM_ERR_LIMIT) return st;
  if (st == WHAM_ERR_LIMIT || n < 4 || n > 5) return WHAM_ERR_INVALID_SCENE;
  for (int i = 0; i < n; i++)
    if (c[i].vertex_vertex) return WHAM_ERR_INVALID_SCENE;
  /* a scene file rounds its numbers: put the start exactly on its contacts
   * (the left joint held for four contacts, everything free for five) */
  if (!plan_project(&p->scene, &g.q, c, n, WHAM_LEFT, p->opt.gap_tol)) return WHAM_ERR_INVALID_SCENE;
  g.n_contacts = n;
  memcpy(g.contacts, c, (size_t)n * sizeof *c);
  g.parent = -1;
  g.finger = -1;
  g.direction = 0;
  g.mode = WHAM_EDGE_NONE;
  for (int i = 0; i < 4; i++) g.edge_contacts[i] = -1;
  g.event = WHAM_EVENT_NONE;
  int id;
  st = add_subgoal(p, &g, &id);
  if (st != WHAM_OK) return st;
  if (p->sg[id].at_goal) extract_path(p, id);
  return WHAM_OK;
}

wham_status wham_planner_create(const wham_scene *s, const wham_plan_options *opt,
                                wham_planner **out) {
  if (!out) return WHAM_ERR_INVALID_ARG;
  *out = NULL;
  if (!s) return WHAM_ERR_INVALID_ARG;
  wham_plan_options o = opt ? *opt : wham_plan_options_from_scene(s);
  if (o.max_iterations < 0 || o.max_subgoals < 1 || !(o.mu >= 0.0) || !(o.f_min > 0.0) ||
      !(o.step > 0.0) || !(o.angle_tol > 0.0) || !(o.gap_tol > 0.0) || !(o.rcond_min >= 0.0) ||
      !(o.max_travel > 0.0) || !(o.degenerate_start >= 0.0) || !(o.goal_share > 0.0 && o.goal_share <= 1.0))
    return WHAM_ERR_INVALID_ARG;
  wham_planner *p = wham_calloc(1, sizeof *p);
  if (!p) return WHAM_ERR_NO_MEMORY;
  p->scene = *s;
  p->opt = o;
  p->opt_first = o;
  p->opt_first.degenerate_start = 0.0;
  reset(p);
  wham_status st = add_initial(p);
  if (st != WHAM_OK) {
    wham_planner_destroy(p);
    return st;
  }
  *out = p;
  return WHAM_OK;
}

void wham_planner_destroy(wham_planner *p) {
  if (!p) return;
  wham_free(p->sg);
  wham_free(p->used);
  wham_free(p->retry);
  wham_free(p->ys);
  wham_free(p->path);
  wham_free(p);
}

static int popcount_free(uint32_t used) {
  int n = 0;
  for (int k = 0; k < MAX_CHOICES; k++)
    if (!(used & (1u << k))) n++;
  return n;
}

static bool same_feature(const wham_contact *a, const wham_contact *b) {
  return a->body == b->body && a->body_index == b->body_index && a->kind == b->kind &&
         a->object_feature == b->object_feature && a->body_feature == b->body_feature;
}

/* An existing Y with the same contact set at the same configuration (to
 * 1e-8 in every coordinate), or -1: reaching a Y again adds nothing. */
static int find_y(const wham_planner *p, const wham_motion *mo) {
  for (int i = 0; i < p->n_ys; i++) {
    const wham_subgoal *g = &p->sg[p->ys[i]];
    if (g->n_contacts != mo->n_contacts) continue;
    if (fabs(g->q.x - mo->q.x) > 1e-8 || fabs(g->q.y - mo->q.y) > 1e-8 ||
        fabs(wham_wrap_angle(g->q.phi - mo->q.phi)) > 1e-8 ||
        fabs(g->q.theta[0] - mo->q.theta[0]) > 1e-8 || fabs(g->q.theta[1] - mo->q.theta[1]) > 1e-8)
      continue;
    bool all = true;
    for (int a = 0; a < mo->n_contacts && all; a++) {
      bool found = false;
      for (int b = 0; b < g->n_contacts && !found; b++) found = same_feature(&mo->contacts[a], &g->contacts[b]);
      all = found;
    }
    if (all) return p->ys[i];
  }
  return -1;
}

/* NEW_SUBGOAL from Y subgoal y with choice k. */
static wham_status new_subgoal(wham_planner *p, int y, int k, bool *reached) {
  const wham_subgoal *Y = &p->sg[y];
  int skip, f, dir;
  decode_choice(Y, k, &skip, &f, &dir);
  wham_contact c[4];
  int idx[4], m = 0;
  for (int i = 0; i < Y->n_contacts; i++)
    if (i != skip) { idx[m] = i; c[m++] = Y->contacts[i]; }
  wham_config q = Y->q;
  int parent = y;
  double left = p->opt.max_travel;
  const wham_plan_options *mopt = p->second ? &p->opt : &p->opt_first;
  for (;;) {
    wham_motion mo;
    wham_status st = wham_plan_move(&p->scene, mopt, &q, c, f, dir, left, true, &mo);
    if (st != WHAM_OK) return st;
    if (!p->second && parent == y && mo.event == WHAM_EVENT_SINGULAR && mo.travel == 0.0 &&
        p->opt.degenerate_start > 0.0)
      p->retry[y] |= 1u << k;
    p->rep.motions++;
    p->rep.steps += mo.steps;
    p->rep.events[mo.event]++;
    double d = wham_plan_goal_distance(&p->scene, &mo.q);
    if (d < p->rep.closest_distance) {
      p->rep.closest_distance = d;
      p->rep.closest_q = mo.q;
      p->rep.closest_event = mo.event;
      p->rep.closest_from = parent;
      p->rep.closest_finger = f;
      p->rep.closest_direction = dir;
    }
    left -= mo.travel;
    if (mo.event != WHAM_EVENT_X_THROUGH && mo.event != WHAM_EVENT_Y_NEW &&
        mo.event != WHAM_EVENT_GOAL)
      return WHAM_OK;
    /* a stretch that does not move is a blocked direction, not a new subgoal */
    if (mo.travel <= 10.0 * p->opt.angle_tol) return WHAM_OK;
    if (mo.event == WHAM_EVENT_Y_NEW && find_y(p, &mo) >= 0) return WHAM_OK;
    wham_subgoal g;
    memset(&g, 0, sizeof g);
    g.kind = mo.n_contacts == 5 ? WHAM_SUBGOAL_Y : WHAM_SUBGOAL_X;
    g.q = mo.q;
    g.n_contacts = mo.n_contacts;
    memcpy(g.contacts, mo.contacts, (size_t)mo.n_contacts * sizeof *mo.contacts);
    g.parent = parent;
    g.finger = f;
    g.direction = dir;
    g.mode = mo.caging ? WHAM_EDGE_CAGING : WHAM_EDGE_QUASI_STATIC;
    memcpy(g.edge_contacts, idx, sizeof idx);
    g.travel = mo.travel;
    g.event = mo.event;
    int id;
    st = add_subgoal(p, &g, &id);
    if (st == WHAM_ERR_LIMIT) {
      p->rep.outcome = WHAM_PLAN_CAPACITY;
      return WHAM_OK;
    }
    if (st != WHAM_OK) return st;
    if (p->sg[id].at_goal) {
      extract_path(p, id);
      *reached = true;
      return WHAM_OK;
    }
    if (mo.event != WHAM_EVENT_X_THROUGH) return WHAM_OK;
    /* go on from the X_through with its new contact set */
    q = mo.q;
    memcpy(c, mo.contacts, sizeof c);
    for (int i = 0; i < 4; i++) idx[i] = i;
    parent = id;
    if (left <= 0.0) return WHAM_OK;
  }
}

wham_status wham_planner_iterate(wham_planner *p, bool *reached) {
  if (!p) return WHAM_ERR_INVALID_ARG;
  bool got = p->path_len > 0;
  if (reached) *reached = got;
  if (got) return WHAM_OK;
  /* RANDOM_SUBGOAL_Y: uniformly among the Ys with a choice left */
  int avail = 0;
  for (int i = 0; i < p->n_ys; i++)
    if (popcount_free(p->used[p->ys[i]]) > 0) avail++;
  if (avail == 0 && !p->second) {
    /* the first pass is used up: the second opens its retries */
    p->second = true;
    for (int i = 0; i < p->n_ys; i++) {
      int id = p->ys[i];
      p->used[id] &= ~p->retry[id];
      if (popcount_free(p->used[id]) > 0) avail++;
      for (uint32_t m = p->retry[id]; m; m &= m - 1) p->rep.retried++;
    }
  }
  if (avail == 0) {
    p->rep.outcome = WHAM_PLAN_EXHAUSTED;
    return WHAM_OK;
  }
  p->rep.iterations++;
  uint32_t pick = wham_rng_below(&p->rng, (uint32_t)avail);
  int y = -1;
  for (int i = 0; i < p->n_ys; i++) {
    if (popcount_free(p->used[p->ys[i]]) == 0) continue;
    if (pick-- == 0) { y = p->ys[i]; break; }
  }
  /* RANDOM_SUBGOAL_X: one of the unused choices */
  int nfree = popcount_free(p->used[y]);
  uint32_t kpick = wham_rng_below(&p->rng, (uint32_t)nfree);
  int k = -1;
  for (int j = 0; j < MAX_CHOICES; j++) {
    if (p->used[y] & (1u << j)) continue;
    if (kpick-- == 0) { k = j; break; }
  }
  p->used[y] |= 1u << k;
  bool r = false;
  wham_status st = new_subgoal(p, y, k, &r);
  if (reached) *reached = r;
  return st;
}

wham_status wham_planner_run(wham_planner *p, wham_plan_report *rep) {
  if (!p) return WHAM_ERR_INVALID_ARG;
  reset(p);
  wham_status st = add_initial(p);
  if (st != WHAM_OK) return st;
  while (p->path_len == 0 && p->rep.iterations < p->opt.max_iterations) {
    int before = p->rep.iterations;
    st = wham_planner_iterate(p, NULL);
    if (st != WHAM_OK) break;
    if (p->opt.progress) p->opt.progress(p->opt.progress_user, p->rep.iterations, p->n);
    if (p->rep.outcome == WHAM_PLAN_EXHAUSTED || p->rep.outcome == WHAM_PLAN_CAPACITY) break;
    if (p->rep.iterations == before) break;
  }
  if (p->path_len == 0 && p->rep.outcome == WHAM_PLAN_FOUND) p->rep.outcome = WHAM_PLAN_ITERATION_LIMIT;
  if (rep) *rep = p->rep;
  return st;
}

int wham_planner_subgoal_count(const wham_planner *p) { return p ? p->n : 0; }

const wham_subgoal *wham_planner_subgoal(const wham_planner *p, int i) {
  if (!p || i < 0 || i >= p->n) return NULL;
  return &p->sg[i];
}

const int *wham_planner_path(const wham_planner *p, int *n) {
  if (n) *n = p ? p->path_len : 0;
  if (!p || p->path_len == 0) return NULL;
  return p->path;
}

wham_plan_report wham_planner_report(const wham_planner *p) {
  wham_plan_report r;
  if (p) return p->rep;
  memset(&r, 0, sizeof r);
  return r;
}
