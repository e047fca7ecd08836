/* wham_convert.c: library structs <-> wham LCM messages. */
#include "wham_convert.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

wham_config_t wham_convert_config_to_msg(const wham_config *q) {
  wham_config_t m;
  memset(&m, 0, sizeof m);
  m.x = q->x;
  m.y = q->y;
  m.phi = q->phi;
  m.theta[0] = q->theta[0];
  m.theta[1] = q->theta[1];
  return m;
}

wham_config wham_convert_config_from_msg(const wham_config_t *m) {
  wham_config q;
  q.x = m->x;
  q.y = m->y;
  q.phi = m->phi;
  q.theta[0] = m->theta[0];
  q.theta[1] = m->theta[1];
  return q;
}

wham_contact_t wham_convert_contact_to_msg(const wham_contact *c, double p_n, int mode) {
  wham_contact_t m;
  memset(&m, 0, sizeof m);
  m.body = (int8_t)c->body;
  m.body_index = (int16_t)c->body_index;
  m.kind = (int8_t)c->kind;
  m.object_feature = (int16_t)c->object_feature;
  m.body_feature = (int16_t)c->body_feature;
  m.point[0] = c->point.x;
  m.point[1] = c->point.y;
  m.normal[0] = c->normal.x;
  m.normal[1] = c->normal.y;
  m.gap = c->gap;
  m.p_n = p_n;
  m.mode = (int8_t)((mode >= 0 && mode <= WHAM_CONTACT_T_MODE_UNKNOWN) ? mode : WHAM_CONTACT_T_MODE_UNKNOWN);
  return m;
}

wham_status wham_convert_state_to_msg(const wham_sim_state *st, const wham_sim_contact *c, int n,
                                      wham_contact_t *buf, int cap, wham_state_t *m) {
  if (!st || !m || n < 0 || cap < 0 || (n > 0 && !c) || (cap > 0 && !buf)) return WHAM_ERR_INVALID_ARG;
  memset(m, 0, sizeof *m);
  m->tick = (int64_t)st->tick;
  m->t = st->t;
  m->q = wham_convert_config_to_msg(&st->q);
  for (int a = 0; a < 3; a++) m->qd_object[a] = st->x_dot[a];
  m->theta_dot[0] = st->theta_dot[0];
  m->theta_dot[1] = st->theta_dot[1];
  int k = n < cap ? n : cap;
  for (int i = 0; i < k; i++) buf[i] = wham_convert_contact_to_msg(&c[i].contact, c[i].p_n, (int)c[i].mode);
  m->num_contacts = k;
  m->contacts = k > 0 ? buf : NULL;
  m->last_command_tick = -1;
  return WHAM_OK;
}

wham_status wham_convert_state_from_msg(const wham_state_t *m, wham_sim_state *st) {
  if (!m || !st || m->tick < 0) return WHAM_ERR_INVALID_ARG;
  memset(st, 0, sizeof *st);
  st->t = m->t;
  st->tick = (uint64_t)m->tick;
  st->q = wham_convert_config_from_msg(&m->q);
  for (int a = 0; a < 3; a++) st->x_dot[a] = m->qd_object[a];
  st->theta_dot[0] = m->theta_dot[0];
  st->theta_dot[1] = m->theta_dot[1];
  return WHAM_OK;
}

wham_command_t wham_convert_command_to_msg(const wham_traj_command *c, double sample_tau_v_ff,
                                           int64_t tick) {
  wham_command_t m;
  memset(&m, 0, sizeof m);
  m.tick = tick;
  int v = c->vel_finger == WHAM_RIGHT ? WHAM_RIGHT : WHAM_LEFT;
  int t = 1 - v;
  for (int f = 0; f < 2; f++) m.tau[f] = c->tau[f];
  m.theta_ref[v] = c->theta_ref;
  m.theta_dot_ref[v] = c->theta_dot_ref;
  m.theta_ref[t] = NAN;
  m.theta_dot_ref[t] = NAN;
  m.tau_ff[v] = sample_tau_v_ff;
  m.tau_ff[t] = c->tau[t];
  m.mode = (int8_t)c->mode;
  m.vel_finger = (int8_t)v;
  return m;
}

void wham_convert_plan_release(wham_plan_t *m) {
  if (!m) return;
  if (m->subgoals)
    for (int i = 0; i < m->num_subgoals; i++) free(m->subgoals[i].contacts);
  free(m->subgoals);
  free(m->path);
  free(m->scene);
  memset(m, 0, sizeof *m);
}

static int8_t edge_kind(wham_edge_mode e) {
  switch (e) {
  case WHAM_EDGE_QUASI_STATIC: return WHAM_SUBGOAL_T_EDGE_QUASI_STATIC;
  case WHAM_EDGE_CAGING: return WHAM_SUBGOAL_T_EDGE_CAGING;
  default: return WHAM_SUBGOAL_T_EDGE_ROOT;
  }
}

wham_status wham_convert_plan_to_msg(const wham_planner *p, const char *scene, uint64_t seed,
                                     double planning_time_ms, wham_plan_t *m) {
  if (!p || !scene || !m) return WHAM_ERR_INVALID_ARG;
  memset(m, 0, sizeof *m);
  wham_plan_report r = wham_planner_report(p);
  int ns = wham_planner_subgoal_count(p);
  int np = 0;
  const int *path = wham_planner_path(p, &np);
  if (ns < 0 || ns > WHAM_MSG_MAX_SUBGOALS || np < 0 || np > WHAM_MSG_MAX_PATH) return WHAM_ERR_LIMIT;
  m->scene = strdup(scene);
  m->subgoals = calloc(ns > 0 ? (size_t)ns : 1, sizeof *m->subgoals);
  m->path = calloc(np > 0 ? (size_t)np : 1, sizeof *m->path);
  if (!m->scene || !m->subgoals || !m->path) {
    wham_convert_plan_release(m);
    return WHAM_ERR_NO_MEMORY;
  }
  m->seed = (int64_t)seed;
  m->found = r.outcome == WHAM_PLAN_FOUND;
  m->iterations = r.iterations;
  m->planning_time_ms = planning_time_ms;
  for (int i = 0; i < ns; i++) {
    const wham_subgoal *g = wham_planner_subgoal(p, i);
    wham_subgoal_t *o = &m->subgoals[i];
    m->num_subgoals = i + 1; /* so that a failure below releases what is there */
    o->id = g->id;
    o->parent = g->parent;
    o->kind = g->kind == WHAM_SUBGOAL_Y ? WHAM_SUBGOAL_T_KIND_Y : WHAM_SUBGOAL_T_KIND_X;
    o->config = wham_convert_config_to_msg(&g->q);
    if (g->n_contacts < 0 || g->n_contacts > WHAM_PLAN_MAX_CONTACTS) {
      wham_convert_plan_release(m);
      return WHAM_ERR_LIMIT;
    }
    o->contacts = calloc(g->n_contacts > 0 ? (size_t)g->n_contacts : 1, sizeof *o->contacts);
    if (!o->contacts) {
      wham_convert_plan_release(m);
      return WHAM_ERR_NO_MEMORY;
    }
    o->num_contacts = g->n_contacts;
    for (int k = 0; k < g->n_contacts; k++)
      o->contacts[k] = wham_convert_contact_to_msg(&g->contacts[k], 0.0, WHAM_CONTACT_T_MODE_UNKNOWN);
    o->vel_finger = (int8_t)g->finger;
    o->direction = (int8_t)g->direction;
    o->edge_kind = edge_kind(g->mode);
  }
  m->num_subgoals = ns;
  for (int i = 0; i < np; i++) m->path[i] = path[i];
  m->path_length = np;
  return WHAM_OK;
}

void wham_convert_trajectory_release(wham_trajectory_t *m) {
  if (!m) return;
  free(m->scene);
  free(m->t);
  free(m->theta_v);
  free(m->theta_v_dot);
  free(m->tau_t);
  free(m->mode);
  free(m->range_min_lo);
  free(m->range_min_hi);
  free(m->range_max_lo);
  free(m->range_max_hi);
  free(m->inter_lo);
  free(m->inter_hi);
  memset(m, 0, sizeof *m);
}

static void put_range(wham_torque_range r, double *lo, double *hi) {
  *lo = r.empty ? NAN : r.lo;
  *hi = r.empty ? NAN : r.hi;
}

wham_status wham_convert_trajectory_to_msg(const wham_traj *tr, const wham_scene *s,
                                           wham_trajectory_t *m) {
  if (!tr || !s || !m) return WHAM_ERR_INVALID_ARG;
  memset(m, 0, sizeof *m);
  int n = wham_traj_sample_count(tr);
  if (n < 0 || n > WHAM_MSG_MAX_SAMPLES) return WHAM_ERR_LIMIT;
  size_t k = n > 0 ? (size_t)n : 1;
  m->scene = strdup(s->name);
  m->t = calloc(k, sizeof(double));
  m->theta_v = calloc(k, sizeof(double));
  m->theta_v_dot = calloc(k, sizeof(double));
  m->tau_t = calloc(k, sizeof(double));
  m->mode = calloc(k, sizeof(int8_t));
  m->range_min_lo = calloc(k, sizeof(double));
  m->range_min_hi = calloc(k, sizeof(double));
  m->range_max_lo = calloc(k, sizeof(double));
  m->range_max_hi = calloc(k, sizeof(double));
  m->inter_lo = calloc(k, sizeof(double));
  m->inter_hi = calloc(k, sizeof(double));
  if (!m->scene || !m->t || !m->theta_v || !m->theta_v_dot || !m->tau_t || !m->mode || !m->range_min_lo ||
      !m->range_min_hi || !m->range_max_lo || !m->range_max_hi || !m->inter_lo || !m->inter_hi) {
    wham_convert_trajectory_release(m);
    return WHAM_ERR_NO_MEMORY;
  }
  const wham_traj_sample *first = wham_traj_sample_at(tr, 0);
  int v = first && first->vel_finger == WHAM_RIGHT ? WHAM_RIGHT : WHAM_LEFT;
  m->vel_finger = (int8_t)v;
  m->dt = wham_traj_options_of(tr).dt;
  m->tau_limit = s->finger[1 - v].torque_limit;
  for (int i = 0; i < n; i++) {
    const wham_traj_sample *sm = wham_traj_sample_at(tr, i);
    m->t[i] = sm->t;
    m->theta_v[i] = sm->theta_v;
    m->theta_v_dot[i] = sm->theta_v_dot;
    m->tau_t[i] = sm->tau_t;
    m->mode[i] = (int8_t)sm->mode;
    put_range(sm->range_mu_min, &m->range_min_lo[i], &m->range_min_hi[i]);
    put_range(sm->range_mu_max, &m->range_max_lo[i], &m->range_max_hi[i]);
    put_range(sm->intersection, &m->inter_lo[i], &m->inter_hi[i]);
  }
  m->num_samples = n;
  return WHAM_OK;
}

wham_contact wham_convert_contact_from_msg(const wham_scene *s, const wham_config *q,
                                           const wham_contact_t *m) {
  wham_contact c;
  memset(&c, 0, sizeof c);
  c.body = (wham_body)m->body;
  c.body_index = m->body_index;
  c.kind = (wham_contact_kind)m->kind;
  c.object_feature = m->object_feature;
  c.body_feature = m->body_feature;
  c.point.x = m->point[0];
  c.point.y = m->point[1];
  c.normal.x = m->normal[0];
  c.normal.y = m->normal[1];
  c.tangent.x = -m->normal[1];
  c.tangent.y = m->normal[0];
  c.gap = m->gap;
  return wham_contact_update(s, q, &c);
}

static bool same_features(const wham_contact_t *a, const wham_contact_t *b) {
  return a->body == b->body && a->body_index == b->body_index && a->kind == b->kind &&
         a->object_feature == b->object_feature && a->body_feature == b->body_feature;
}

static bool contact_valid(const wham_scene *s, const wham_contact_t *c) {
  if (c->body < WHAM_CONTACT_T_BODY_PALM || c->body > WHAM_CONTACT_T_BODY_RIGHT) return false;
  if (c->kind != WHAM_CONTACT_T_KIND_OBJECT_VERTEX && c->kind != WHAM_CONTACT_T_KIND_BODY_VERTEX) return false;
  const wham_polygon *body;
  if (c->body == WHAM_CONTACT_T_BODY_PALM) {
    if (c->body_index < 0 || c->body_index >= s->n_palm) return false;
    body = &s->palm[c->body_index];
  } else {
    int f = c->body == WHAM_CONTACT_T_BODY_LEFT ? WHAM_LEFT : WHAM_RIGHT;
    if (!s->finger[f].present) return false;
    body = &s->finger[f].link;
  }
  return c->object_feature >= 0 && c->object_feature < s->object.polygon.n && c->body_feature >= 0 &&
         c->body_feature < body->n;
}

static double config_distance(const wham_config *a, const wham_config *b) {
  double d = fabs(a->x - b->x) + fabs(a->y - b->y) + fabs(wham_wrap_angle(a->phi - b->phi));
  return d + fabs(a->theta[0] - b->theta[0]) + fabs(a->theta[1] - b->theta[1]);
}

wham_status wham_convert_path_from_msg(const wham_scene *s, const wham_plan_t *m,
                                       const wham_plan_options *popt, wham_subgoal *out, int cap,
                                       int *n) {
  if (!s || !m || !popt || !out || !n || cap < 0) return WHAM_ERR_INVALID_ARG;
  *n = 0;
  if (!m->found || m->path_length < 2) return WHAM_ERR_INFEASIBLE;
  if (m->path_length > cap) return WHAM_ERR_LIMIT;
  for (int k = 0; k < m->path_length; k++) {
    int id = m->path[k];
    if (id < 0 || id >= m->num_subgoals) return WHAM_ERR_PARSE;
    const wham_subgoal_t *g = &m->subgoals[id];
    if (g->num_contacts < 4 || g->num_contacts > WHAM_PLAN_MAX_CONTACTS) return WHAM_ERR_PARSE;
    if (k == 0 ? g->parent != -1 : g->parent != m->path[k - 1]) return WHAM_ERR_PARSE;
    if (k > 0 && ((g->vel_finger != WHAM_LEFT && g->vel_finger != WHAM_RIGHT) ||
                  (g->direction != 1 && g->direction != -1)))
      return WHAM_ERR_PARSE;
    wham_subgoal *o = &out[k];
    memset(o, 0, sizeof *o);
    o->id = g->id;
    o->kind = g->num_contacts == 5 ? WHAM_SUBGOAL_Y : WHAM_SUBGOAL_X;
    o->q = wham_convert_config_from_msg(&g->config);
    o->n_contacts = g->num_contacts;
    for (int i = 0; i < g->num_contacts; i++) {
      if (!contact_valid(s, &g->contacts[i])) return WHAM_ERR_PARSE;
      o->contacts[i] = wham_convert_contact_from_msg(s, &o->q, &g->contacts[i]);
    }
    o->parent = k == 0 ? -1 : out[k - 1].id;
    o->finger = k == 0 ? -1 : g->vel_finger;
    o->direction = k == 0 ? 0 : g->direction;
    o->mode = g->edge_kind == WHAM_SUBGOAL_T_EDGE_CAGING
                  ? WHAM_EDGE_CAGING
                  : (g->edge_kind == WHAM_SUBGOAL_T_EDGE_QUASI_STATIC ? WHAM_EDGE_QUASI_STATIC : WHAM_EDGE_NONE);
    o->at_goal = wham_plan_at_goal(s, &o->q);
    o->event = k == 0 ? WHAM_EVENT_NONE
                      : (o->at_goal ? WHAM_EVENT_GOAL
                                    : (o->kind == WHAM_SUBGOAL_Y ? WHAM_EVENT_Y_NEW : WHAM_EVENT_X_THROUGH));
    for (int i = 0; i < 4; i++) o->edge_contacts[i] = i;
    if (k == 0) continue;
    const wham_subgoal_t *P = &m->subgoals[m->path[k - 1]];
    if (P->num_contacts == 4) continue;
    /* a five-contact parent: which contact did the edge leave out? */
    int cand[5], nc = 0;
    for (int i = 0; i < 5; i++) {
      bool kept = false;
      for (int j = 0; j < g->num_contacts && !kept; j++) kept = same_features(&P->contacts[i], &g->contacts[j]);
      if (!kept) cand[nc++] = i;
    }
    if (nc == 0) {
      for (int i = 0; i < 5; i++) cand[i] = i;
      nc = 5;
    }
    int best = cand[0];
    if (nc > 1) {
      double best_d = INFINITY;
      for (int a = 0; a < nc; a++) {
        wham_contact c[4];
        for (int i = 0, j = 0; i < 5; i++)
          if (i != cand[a]) c[j++] = out[k - 1].contacts[i];
        wham_motion mo;
        if (wham_plan_move(s, popt, &out[k - 1].q, c, o->finger, o->direction, popt->max_travel, true, &mo) !=
            WHAM_OK)
          continue;
        double d = config_distance(&mo.q, &o->q);
        if (d < best_d) {
          best_d = d;
          best = cand[a];
        }
      }
      if (!(best_d < 1e-6)) return WHAM_ERR_PARSE;
    }
    for (int i = 0, j = 0; i < 5; i++)
      if (i != best) o->edge_contacts[j++] = i;
  }
  *n = m->path_length;
  return WHAM_OK;
}
