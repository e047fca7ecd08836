/* plan_motion.c: one stretch of NEW_SUBGOAL motion with a fixed set of four
 * contacts, its events, and the quasi-static feasibility test.
 *
 * With four contacts and the velocity finger's angle theta_V fixed, the four
 * gap equations fix the other four coordinates (x, y, phi, theta_T): the
 * motion is a curve q(theta_V). It is followed by steps in theta_V: an Euler
 * predictor along eq. (4), then Newton's method on the four gaps (Jacobian
 * rows [G_n^T, -J_nT], the gap rate of contact.h) down to gap_tol, so no
 * drift accumulates. After each step every event is tested at the new
 * point; when one holds, the step is bisected on theta_V, each trial point
 * predicted from the last clean one and projected, until the bracket is
 * narrower than angle_tol.
 *
 * Events are tested in a fixed order (joint limit, singular, a contact off
 * its edge, a fifth contact, penetration, infeasible, goal), so that the
 * event reported is the same on every run. */
#include "plan_internal.h"

#include <math.h>
#include <string.h>

#include "linalg.h"
#include "wham/statics.h"

const char *wham_motion_event_name(wham_motion_event e) {
  switch (e) {
    case WHAM_EVENT_NONE: return "none";
    case WHAM_EVENT_X_THROUGH: return "x_through";
    case WHAM_EVENT_Y_NEW: return "y_new";
    case WHAM_EVENT_INFEASIBLE: return "infeasible";
    case WHAM_EVENT_JOINT_LIMIT: return "joint_limit";
    case WHAM_EVENT_SINGULAR: return "singular";
    case WHAM_EVENT_PENETRATION: return "penetration";
    case WHAM_EVENT_GOAL: return "goal";
    case WHAM_EVENT_NO_SUCCESSOR: return "no_successor";
  }
  return "unknown";
}

/* How far outside [0, 1] an edge parameter may be before the contact counts
 * as off its edge (a fraction of the edge). */
#define EDGE_PARAM_TOL 1e-10
/* A vertex this far inside a body not in contact with it is a fifth contact [m]. */
#define NEW_CONTACT_TOL 1e-11
/* A separating-axis overlap beyond this is penetration [m]. */
#define PENETRATION_TOL 1e-9
/* Trial step that tells which contact continues the motion at an X_through [rad]. */
#define SUCCESSOR_TRIAL 1e-5
/* Newton iterations of a projection. */
#define NEWTON_MAX 40

bool wham_plan_at_goal(const wham_scene *s, const wham_config *q) {
  return fabs(q->x - s->goal.pose.x) <= s->goal.tolerance[0] &&
         fabs(q->y - s->goal.pose.y) <= s->goal.tolerance[1] &&
         fabs(wham_wrap_angle(q->phi - s->goal.pose.phi)) <= s->goal.tolerance[2];
}

double wham_plan_goal_distance(const wham_scene *s, const wham_config *q) {
  double d = fabs(q->x - s->goal.pose.x) / s->goal.tolerance[0];
  d = fmax(d, fabs(q->y - s->goal.pose.y) / s->goal.tolerance[1]);
  return fmax(d, fabs(wham_wrap_angle(q->phi - s->goal.pose.phi)) / s->goal.tolerance[2]);
}

void plan_update_contacts(const wham_scene *s, const wham_config *q, wham_contact *c, int n) {
  for (int i = 0; i < n; i++) c[i] = wham_contact_update(s, q, &c[i]);
}

double plan_max_gap(const wham_contact *c, int n) {
  double m = 0.0;
  for (int i = 0; i < n; i++) m = fmax(m, fabs(c[i].gap));
  return m;
}

/* Newton on the gaps of n contacts (4 or 5). With 4, theta[fV] is held and
 * the unknowns are x, y, phi, theta[1 - fV]; with 5 every coordinate moves.
 * On success q and c are the projected point and its contacts. */
bool plan_project(const wham_scene *s, wham_config *q, wham_contact *c, int n, int fV,
                  double tol) {
  wham_config x = *q;
  wham_contact cc[WHAM_PLAN_MAX_CONTACTS];
  memcpy(cc, c, (size_t)n * sizeof *c);
  int fT = 1 - fV;
  for (int it = 0; it < NEWTON_MAX; it++) {
    plan_update_contacts(s, &x, cc, n);
    double g[WHAM_PLAN_MAX_CONTACTS];
    bool finite = true;
    for (int i = 0; i < n; i++) {
      g[i] = -cc[i].gap;
      finite = finite && isfinite(g[i]);
    }
    if (!finite) return false;
    if (plan_max_gap(cc, n) <= tol) {
      *q = x;
      memcpy(c, cc, (size_t)n * sizeof *c);
      return true;
    }
    double Gn[3 * WHAM_PLAN_MAX_CONTACTS], Jn[2 * WHAM_PLAN_MAX_CONTACTS];
    if (wham_contact_matrices(s, &x, cc, n, Gn, NULL, Jn, NULL) != WHAM_OK) return false;
    double A[25], d[5];
    int m = n == 5 ? 5 : 4;
    for (int i = 0; i < n; i++) {
      for (int r = 0; r < 3; r++) A[i * m + r] = Gn[r * n + i];
      if (m == 5) {
        A[i * m + 3] = -Jn[i * 2 + 0];
        A[i * m + 4] = -Jn[i * 2 + 1];
      } else {
        A[i * m + 3] = -Jn[i * 2 + fT];
      }
    }
    if (wham_linalg_solve(m, A, g, d, 1e-14, NULL) != WHAM_OK) return false;
    x.x += d[0];
    x.y += d[1];
    x.phi += d[2];
    if (m == 5) {
      x.theta[0] += d[3];
      x.theta[1] += d[4];
    } else {
      x.theta[fT] += d[3];
    }
  }
  return false;
}

/* Eq. (4): [G_n^T  -J_nT] [x_O'; theta_T'] = J_nV theta_V' with theta_V' = 1.
 * dq receives the five coordinate rates per unit theta_V. */
wham_status plan_fk(const wham_scene *s, const wham_config *q, const wham_contact c[4], int fV,
                    double rcond_min, double dq[5], double *rcond) {
  double Gn[12], Jn[8], A[16], b[4], x[4];
  wham_status st = wham_contact_matrices(s, q, c, 4, Gn, NULL, Jn, NULL);
  if (st != WHAM_OK) return st;
  int fT = 1 - fV;
  for (int i = 0; i < 4; i++) {
    for (int r = 0; r < 3; r++) A[i * 4 + r] = Gn[r * 4 + i];
    A[i * 4 + 3] = -Jn[i * 2 + fT];
    b[i] = Jn[i * 2 + fV];
  }
  double rc = 0.0;
  st = wham_linalg_solve(4, A, b, x, rcond_min, &rc);
  if (rcond) *rcond = rc;
  if (st != WHAM_OK) return st;
  dq[0] = x[0];
  dq[1] = x[1];
  dq[2] = x[2];
  dq[3 + fV] = 1.0;
  dq[3 + fT] = x[3];
  return WHAM_OK;
}

/* Quasi-static feasibility, the one place where the planner decides it,
 * through the statics module: eq. (4) and the sliding directions of eq. (2)
 * by wham_statics_fk, then the applicable torque range T(mu*) of eq. (7)
 * by wham_statics_torque_range (closed form for four contacts, NLopt where
 * the equilibrium matrix is singular). */
/* The velocity finger's torque in equilibrium at torque finger torque tau. */
static bool v_torque_at(const wham_statics_problem *pr, const double *mus, double tau,
                        const wham_statics_options *so, double *tv) {
  wham_statics_forces_report fr;
  if (wham_statics_forces(pr, mus, tau, WHAM_STATICS_AUTO, so, &fr) != WHAM_OK) return false;
  *tv = wham_statics_velocity_torque(pr, mus, fr.f);
  return isfinite(*tv);
}

static wham_status quasi_static_check(const wham_scene *s, const wham_config *q,
                                      const wham_contact c[4], int f, int dir, double mu,
                                      double f_min, double rcond_min, double v_cap,
                                      double xdot[3], double thdot[2], double range[2],
                                      bool *feasible);

wham_status wham_plan_quasi_static(const wham_scene *s, const wham_config *q,
                                   const wham_contact c[4], int f, int dir, double mu,
                                   double f_min, double rcond_min,
                                   double xdot[3], double thdot[2], double range[2],
                                   bool *feasible) {
  return quasi_static_check(s, q, c, f, dir, mu, f_min, rcond_min, 0.0, xdot, thdot, range, feasible);
}

/* As wham_plan_quasi_static; with v_cap > 0 the velocity finger's own
 * torque must also stay within v_cap [N m] for some torque of the range
 * (it is affine in the torque finger's torque for four contacts, so the two
 * ends of the range decide). */
static wham_status quasi_static_check(const wham_scene *s, const wham_config *q,
                                      const wham_contact c[4], int f, int dir, double mu,
                                      double f_min, double rcond_min, double v_cap,
                                      double xdot[3], double thdot[2], double range[2],
                                      bool *feasible) {
  if (!s || !q || !c || !feasible || (f != WHAM_LEFT && f != WHAM_RIGHT) || (dir != 1 && dir != -1) ||
      !(mu >= 0.0) || !(f_min > 0.0))
    return WHAM_ERR_INVALID_ARG;
  *feasible = false;
  wham_contact cc[4];
  memcpy(cc, c, sizeof cc);
  plan_update_contacts(s, q, cc, 4);
  double Gn[12], Gt[12], Jn[8], Jt[8], gO[3], gh[2];
  wham_status st = wham_contact_matrices(s, q, cc, 4, Gn, Gt, Jn, Jt);
  if (st != WHAM_OK) return st;
  wham_scene_gravity_wrench(s, gO);
  wham_scene_gravity_torques(s, q->theta, gh);
  wham_statics_problem pr;
  st = wham_statics_problem_init(&pr, 4, Gn, Gt, Jn, Jt, gO, gh, f, s->finger[1 - f].torque_limit, f_min);
  if (st != WHAM_OK) return st;
  wham_statics_options so = wham_statics_options_default();
  so.rcond_min = rcond_min;
  wham_statics_fk_result fk;
  st = wham_statics_fk(&pr, (double)dir, &so, &fk);
  if (st != WHAM_OK) return st;
  if (xdot) memcpy(xdot, fk.object_velocity, 3 * sizeof *xdot);
  if (thdot) memcpy(thdot, fk.joint_velocity, 2 * sizeof *thdot);
  for (int i = 0; i < 4; i++) pr.xi[i] = fk.xi[i];
  double mus[4] = {mu, mu, mu, mu};
  wham_statics_range_report rep;
  st = wham_statics_torque_range(&pr, mus, WHAM_STATICS_AUTO, &so, &rep);
  if (st != WHAM_OK) return st;
  if (range) {
    range[0] = rep.range.lo;
    range[1] = rep.range.hi;
  }
  *feasible = !rep.range.empty;
  if (*feasible && v_cap > 0.0) {
    double a, b;
    if (!v_torque_at(&pr, mus, rep.range.lo, &so, &a) || !v_torque_at(&pr, mus, rep.range.hi, &so, &b)) {
      *feasible = false;
    } else {
      bool crosses = (a <= 0.0 && b >= 0.0) || (a >= 0.0 && b <= 0.0);
      *feasible = crosses || fmin(fabs(a), fabs(b)) <= v_cap;
    }
  }
  return WHAM_OK;
}

/* Caging (Sec. III-B.3): one palm contact, an object vertex (the pivot),
 * and gravity's moment about it turning the object the way it moves. */
static bool caging_holds(const wham_scene *s, const wham_config *q, const wham_contact c[4],
                         double phidot) {
  int palm = -1, n_palm = 0;
  for (int i = 0; i < 4; i++)
    if (c[i].body == WHAM_BODY_PALM) { palm = i; n_palm++; }
  if (n_palm != 1 || c[palm].kind != WHAM_CONTACT_OBJECT_VERTEX) return false;
  double rx = q->x - c[palm].point.x;
  double moment = -rx * s->object.mass * s->g_eff;
  return moment * phidot > 0.0 && fabs(phidot) > 1e-9;
}

/* The deepest any vertex sits inside a body it is not in contact with:
 * for a vertex p and a convex polygon E, max over E's edges of the signed
 * distance of p from the edge line is negative exactly when p is inside E.
 * Returns the smallest such value and the pair that attains it. */
typedef struct pair_info {
  double d;
  wham_contact c; /* the pair as a contact (features set, geometry not) */
} pair_info;

static bool pair_in_set(const wham_contact *set, int n, wham_body b, int bi, wham_contact_kind kind,
                        int vertex) {
  for (int i = 0; i < n; i++) {
    if (set[i].body != b || set[i].body_index != bi || set[i].kind != kind) continue;
    int v = kind == WHAM_CONTACT_OBJECT_VERTEX ? set[i].object_feature : set[i].body_feature;
    if (v == vertex) return true;
  }
  return false;
}

static double inside_depth(const wham_polygon *E, wham_vec2 p, int *edge) {
  double best = -INFINITY;
  for (int e = 0; e < E->n; e++) {
    double d = wham_dot(wham_polygon_edge_normal(E, e), wham_sub(p, E->v[e]));
    if (d > best) { best = d; *edge = e; }
  }
  return best;
}

static void body_pairs(const wham_polygon *O, const wham_polygon *B, wham_body b, int bi,
                       const wham_contact *set, int n, pair_info *worst) {
  for (int j = 0; j < O->n; j++) {
    if (pair_in_set(set, n, b, bi, WHAM_CONTACT_OBJECT_VERTEX, j)) continue;
    int e = 0;
    double d = inside_depth(B, O->v[j], &e);
    if (d < worst->d) {
      worst->d = d;
      memset(&worst->c, 0, sizeof worst->c);
      worst->c.body = b; worst->c.body_index = bi; worst->c.kind = WHAM_CONTACT_OBJECT_VERTEX;
      worst->c.object_feature = j; worst->c.body_feature = e;
    }
  }
  for (int k = 0; k < B->n; k++) {
    if (pair_in_set(set, n, b, bi, WHAM_CONTACT_BODY_VERTEX, k)) continue;
    int e = 0;
    double d = inside_depth(O, B->v[k], &e);
    if (d < worst->d) {
      worst->d = d;
      memset(&worst->c, 0, sizeof worst->c);
      worst->c.body = b; worst->c.body_index = bi; worst->c.kind = WHAM_CONTACT_BODY_VERTEX;
      worst->c.object_feature = e; worst->c.body_feature = k;
    }
  }
}

static pair_info deepest_pair(const wham_scene *s, const wham_config *q, const wham_contact *set, int n) {
  pair_info w;
  memset(&w, 0, sizeof w);
  w.d = INFINITY;
  wham_polygon O = wham_object_world(s, q);
  for (int i = 0; i < s->n_palm; i++) body_pairs(&O, &s->palm[i], WHAM_BODY_PALM, i, set, n, &w);
  for (int f = 0; f < 2; f++) {
    if (!s->finger[f].present) continue;
    wham_polygon L = wham_link_world(s, q, f);
    body_pairs(&O, &L, f == WHAM_LEFT ? WHAM_BODY_LEFT : WHAM_BODY_RIGHT, 0, set, n, &w);
  }
  return w;
}

/* Everything the event test learns at one projected point. */
typedef struct probe {
  wham_motion_event event;
  int off_edge;      /* X_THROUGH: which contact */
  pair_info pair;    /* Y_NEW: the new pair */
  bool caging;       /* feasible only by caging */
  double dq[5];      /* eq. (4) rates per unit theta_V (valid unless SINGULAR) */
} probe;

static probe classify(const plan_motion_ctx *m, const wham_config *q, const wham_contact c[4]) {
  probe p;
  memset(&p, 0, sizeof p);
  p.event = WHAM_EVENT_NONE;
  p.off_edge = -1;
  const wham_scene *s = m->scene;
  for (int f = 0; f < 2; f++) {
    if (!s->finger[f].present) continue;
    if (q->theta[f] < s->finger[f].limits[0] || q->theta[f] > s->finger[f].limits[1]) {
      p.event = WHAM_EVENT_JOINT_LIMIT;
      return p;
    }
  }
  if (plan_fk(s, q, c, m->finger, m->opt->rcond_min, p.dq, NULL) != WHAM_OK) {
    p.event = WHAM_EVENT_SINGULAR;
    return p;
  }
  for (int i = 0; i < 4; i++) {
    if (c[i].edge_param < -EDGE_PARAM_TOL || c[i].edge_param > 1.0 + EDGE_PARAM_TOL) {
      p.event = WHAM_EVENT_X_THROUGH;
      p.off_edge = i;
      return p;
    }
  }
  p.pair = deepest_pair(s, q, c, 4);
  if (p.pair.d < -NEW_CONTACT_TOL) {
    p.event = WHAM_EVENT_Y_NEW;
    return p;
  }
  if (wham_config_penetration(s, q, NULL, NULL) > PENETRATION_TOL) {
    p.event = WHAM_EVENT_PENETRATION;
    return p;
  }
  bool ok = false;
  double v_cap = m->opt->v_torque_share > 0.0 ? m->opt->v_torque_share * s->finger[m->finger].torque_limit : 0.0;
  wham_status st = quasi_static_check(s, q, c, m->finger, m->direction, m->opt->mu, m->opt->f_min,
                                      m->opt->rcond_min, v_cap, NULL, NULL, NULL, &ok);
  if (st != WHAM_OK) {
    p.event = WHAM_EVENT_SINGULAR;
    return p;
  }
  if (!ok) {
    if (m->opt->caging && caging_holds(s, q, c, p.dq[2] * m->direction)) {
      p.caging = true;
    } else {
      p.event = WHAM_EVENT_INFEASIBLE;
      return p;
    }
  }
  if (m->check_goal && wham_plan_goal_distance(s, q) <= m->opt->goal_share) p.event = WHAM_EVENT_GOAL;
  return p;
}

/* The point at velocity-finger angle theta, predicted from (q0, dq0) and
 * projected. */
static bool point_at(const plan_motion_ctx *m, const wham_config *q0, const double dq0[5],
                     const wham_contact c0[4], double dtheta, wham_config *q, wham_contact c[4]) {
  wham_config x = *q0;
  x.x += dq0[0] * dtheta;
  x.y += dq0[1] * dtheta;
  x.phi += dq0[2] * dtheta;
  x.theta[0] += dq0[3] * dtheta;
  x.theta[1] += dq0[4] * dtheta;
  x.theta[m->finger] = q0->theta[m->finger] + dtheta; /* held exactly */
  memcpy(c, c0, 4 * sizeof *c);
  if (!plan_project(m->scene, &x, c, 4, m->finger, m->opt->gap_tol)) return false;
  *q = x;
  return true;
}

/* Candidates that may continue the motion when contact i has left its edge
 * at q: the same vertex on the next edge of the same body, or the vertex at
 * the end of the edge on one of the two edges next to the old vertex. */
static int successor_candidates(const wham_scene *s, const wham_contact *old, wham_contact out[3]) {
  int nO = s->object.polygon.n;
  int nB = old->body == WHAM_BODY_PALM ? s->palm[old->body_index].n
                                       : s->finger[old->body == WHAM_BODY_LEFT ? 0 : 1].link.n;
  bool past_end = old->edge_param > 1.0;
  wham_contact base;
  memset(&base, 0, sizeof base);
  base.body = old->body;
  base.body_index = old->body_index;
  int k = 0;
  if (old->kind == WHAM_CONTACT_OBJECT_VERTEX) {
    int j = old->object_feature, e = old->body_feature;
    int end_vertex = past_end ? (e + 1) % nB : e;
    out[k] = base; out[k].kind = WHAM_CONTACT_OBJECT_VERTEX; out[k].object_feature = j;
    out[k].body_feature = past_end ? (e + 1) % nB : (e + nB - 1) % nB; k++;
    out[k] = base; out[k].kind = WHAM_CONTACT_BODY_VERTEX; out[k].body_feature = end_vertex;
    out[k].object_feature = j; k++;
    out[k] = base; out[k].kind = WHAM_CONTACT_BODY_VERTEX; out[k].body_feature = end_vertex;
    out[k].object_feature = (j + nO - 1) % nO; k++;
  } else {
    int e = old->object_feature, v = old->body_feature;
    int end_vertex = past_end ? (e + 1) % nO : e;
    out[k] = base; out[k].kind = WHAM_CONTACT_BODY_VERTEX; out[k].body_feature = v;
    out[k].object_feature = past_end ? (e + 1) % nO : (e + nO - 1) % nO; k++;
    out[k] = base; out[k].kind = WHAM_CONTACT_OBJECT_VERTEX; out[k].object_feature = end_vertex;
    out[k].body_feature = v; k++;
    out[k] = base; out[k].kind = WHAM_CONTACT_OBJECT_VERTEX; out[k].object_feature = end_vertex;
    out[k].body_feature = (v + nB - 1) % nB; k++;
  }
  return k;
}

/* At an X_through at q (contact i off its edge), the contact set that lets
 * the motion go on: each candidate replaces contact i, the point is
 * projected onto the new set, and a short trial step must keep the new
 * contact on its edge, put no vertex inside a body and leave the object
 * overlapping no body: a vertex going on from a body's corner onto the next
 * face keeps every vertex outside, but the object's edge from that vertex
 * may cut through the corner (an object pushed over the palm's corner with
 * its vertex on the palm's side face overlaps the palm by 1.4e-6 m after
 * the 1e-5 rad trial, and the stretch after it stopped at once in
 * penetration). The first candidate that passes wins (a fixed order). */
static bool successor(const plan_motion_ctx *m, const wham_config *q, const wham_contact c[4], int i,
                      wham_config *qn, wham_contact cn[4]) {
  wham_contact cand[3];
  int nc = successor_candidates(m->scene, &c[i], cand);
  for (int k = 0; k < nc; k++) {
    wham_contact set[4];
    memcpy(set, c, sizeof set);
    set[i] = cand[k];
    wham_config x = *q;
    plan_update_contacts(m->scene, &x, set, 4);
    if (fabs(set[i].gap) > 1e-7) continue;
    if (!plan_project(m->scene, &x, set, 4, m->finger, m->opt->gap_tol)) continue;
    if (set[i].edge_param < -EDGE_PARAM_TOL || set[i].edge_param > 1.0 + EDGE_PARAM_TOL) continue;
    double dq[5];
    if (plan_fk(m->scene, &x, set, m->finger, m->opt->rcond_min, dq, NULL) != WHAM_OK) continue;
    wham_config xt;
    wham_contact st[4];
    if (!point_at(m, &x, dq, set, m->direction * SUCCESSOR_TRIAL, &xt, st)) continue;
    if (st[i].edge_param < 0.0 || st[i].edge_param > 1.0) continue;
    if (deepest_pair(m->scene, &xt, st, 4).d < -NEW_CONTACT_TOL) continue;
    if (wham_config_penetration(m->scene, &xt, NULL, NULL) > PENETRATION_TOL) continue;
    *qn = x;
    memcpy(cn, set, sizeof set);
    return true;
  }
  return false;
}

/* A start where the velocity finger acts on no contact to first order: eq.
 * (4) is regular but gives zero rates for every other coordinate (a link
 * whose contact lies where its rotation only slides it along the object,
 * e.g. the corner at the joint on an object edge flush with the link's
 * face), so the statics cannot tell the sliding directions and the start
 * classifies as singular. The motion is then of second order in theta_V:
 * the finger turns by h with everything else held, the point is projected
 * back onto the four contacts, and if it is clean it becomes the start
 * (*travel = h). false leaves q, c and *p as they were. */
static bool degenerate_start(const plan_motion_ctx *m, wham_config *q, wham_contact c[4], double h, probe *p,
                             double *travel) {
  double dq[5];
  if (!(h > 0.0)) return false;
  if (plan_fk(m->scene, q, c, m->finger, m->opt->rcond_min, dq, NULL) != WHAM_OK) return false;
  int fT = 1 - m->finger;
  if (fabs(dq[0]) > 1e-9 || fabs(dq[1]) > 1e-9 || fabs(dq[2]) > 1e-9 || fabs(dq[3 + fT]) > 1e-9) return false;
  dq[0] = dq[1] = dq[2] = dq[3 + fT] = 0.0;
  wham_config x;
  wham_contact cx[4];
  if (!point_at(m, q, dq, c, m->direction * h, &x, cx)) return false;
  probe px = classify(m, &x, cx);
  if (px.event != WHAM_EVENT_NONE) return false;
  *q = x;
  memcpy(c, cx, sizeof cx);
  *p = px;
  *travel = h;
  return true;
}

wham_status wham_plan_move(const wham_scene *s, const wham_plan_options *opt,
                           const wham_config *q0, const wham_contact c0[4],
                           int finger, int direction, double max_travel, bool check_goal,
                           wham_motion *out) {
  if (!s || !opt || !q0 || !c0 || !out || (finger != WHAM_LEFT && finger != WHAM_RIGHT) ||
      (direction != 1 && direction != -1) || !(max_travel >= 0.0) || !(opt->step > 0.0) ||
      !(opt->angle_tol > 0.0) || !(opt->gap_tol > 0.0))
    return WHAM_ERR_INVALID_ARG;
  if (!s->finger[finger].present || !s->finger[1 - finger].present) return WHAM_ERR_INVALID_ARG;
  plan_motion_ctx m = {s, opt, finger, direction, check_goal};
  memset(out, 0, sizeof *out);
  out->changed = -1;
  out->n_contacts = 4;
  wham_config q = *q0;
  wham_contact c[4];
  memcpy(c, c0, sizeof c);
  memcpy(out->contacts, c0, 4 * sizeof *c0);
  out->q = q;
  if (!plan_project(s, &q, c, 4, finger, opt->gap_tol)) {
    out->event = WHAM_EVENT_SINGULAR;
    return WHAM_OK;
  }
  out->q = q;
  memcpy(out->contacts, c, sizeof c);
  probe p = classify(&m, &q, c);
  out->steps = 1;
  double travel = 0.0;
  if (p.event == WHAM_EVENT_SINGULAR && opt->degenerate_start > 0.0 &&
      degenerate_start(&m, &q, c, fmin(opt->degenerate_start, max_travel), &p, &travel)) {
    out->steps++;
    out->q = q;
    memcpy(out->contacts, c, sizeof c);
  }
  if (p.event != WHAM_EVENT_NONE) {
    /* nothing to move: the start itself is an event */
    out->event = p.event;
    return WHAM_OK;
  }
  out->caging = p.caging;
  for (;;) {
    if (travel >= max_travel) {
      out->event = WHAM_EVENT_NONE;
      break;
    }
    double h = fmin(opt->step, max_travel - travel);
    wham_config qn;
    wham_contact cn[4];
    bool ok = point_at(&m, &q, p.dq, c, direction * h, &qn, cn);
    out->steps++;
    probe pn;
    if (ok) {
      pn = classify(&m, &qn, cn);
    } else {
      memset(&pn, 0, sizeof pn);
      pn.event = WHAM_EVENT_SINGULAR;
    }
    if (pn.event == WHAM_EVENT_NONE) {
      q = qn;
      memcpy(c, cn, sizeof c);
      p = pn;
      travel += h;
      out->caging = out->caging || p.caging;
      continue;
    }
    /* bisect on theta_V between the clean q (lo) and the event (hi) */
    double lo = 0.0, hi = h;
    wham_config q_hi = qn;
    wham_contact c_hi[4];
    memcpy(c_hi, cn, sizeof c_hi);
    probe p_hi = pn;
    bool hi_ok = ok;
    while (hi - lo > opt->angle_tol) {
      double mid = 0.5 * (lo + hi);
      wham_config qm;
      wham_contact cm[4];
      bool okm = point_at(&m, &q, p.dq, c, direction * (mid - lo), &qm, cm);
      out->steps++;
      probe pm;
      if (okm) {
        pm = classify(&m, &qm, cm);
      } else {
        memset(&pm, 0, sizeof pm);
        pm.event = WHAM_EVENT_SINGULAR;
      }
      if (pm.event == WHAM_EVENT_NONE) {
        travel += mid - lo;
        lo = mid;
        q = qm;
        memcpy(c, cm, sizeof c);
        p = pm;
        out->caging = out->caging || p.caging;
      } else {
        hi = mid;
        q_hi = qm;
        memcpy(c_hi, cm, sizeof c_hi);
        p_hi = pm;
        hi_ok = okm;
      }
    }
    out->event = p_hi.event;
    /* the stopping point: the event side for the events that make a
     * subgoal, the last clean point for the others */
    out->q = q;
    memcpy(out->contacts, c, sizeof c);
    out->travel = travel;
    if (hi_ok && p_hi.event == WHAM_EVENT_GOAL) {
      out->q = q_hi;
      memcpy(out->contacts, c_hi, sizeof c_hi);
      out->travel = travel + (hi - lo);
    } else if (hi_ok && p_hi.event == WHAM_EVENT_Y_NEW) {
      wham_contact c5[5];
      memcpy(c5, c_hi, sizeof c_hi);
      c5[4] = p_hi.pair.c;
      wham_config x = q_hi;
      if (!plan_project(s, &x, c5, 5, finger, opt->gap_tol)) {
        /* the five-contact point is not regular: report where it started */
        plan_update_contacts(s, &x, c5, 5);
        out->event = WHAM_EVENT_SINGULAR;
        return WHAM_OK;
      }
      out->q = x;
      memcpy(out->contacts, c5, sizeof c5);
      out->n_contacts = 5;
      out->changed = 4;
      out->travel = travel + fabs(x.theta[finger] - q.theta[finger]);
    } else if (hi_ok && p_hi.event == WHAM_EVENT_X_THROUGH) {
      wham_config x;
      wham_contact cx[4];
      if (successor(&m, &q_hi, c_hi, p_hi.off_edge, &x, cx)) {
        out->q = x;
        memcpy(out->contacts, cx, sizeof cx);
        out->changed = p_hi.off_edge;
        out->travel = travel + (hi - lo);
      } else {
        out->event = WHAM_EVENT_NO_SUCCESSOR;
      }
    }
    break;
  }
  if (out->event == WHAM_EVENT_NONE) {
    out->q = q;
    memcpy(out->contacts, c, sizeof c);
    out->travel = travel;
  }
  return WHAM_OK;
}
