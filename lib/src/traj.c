/* Phase 2: trajectory generation (Sec. III-B) and the controller. See traj.h. */
#include "wham/traj.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "linalg.h"
#include "wham/alloc.h"
#include "wham/contact.h"
#include "wham/dynamics.h"
#include "wham/sim.h"

struct wham_traj {
  wham_scene scene;
  wham_traj_options opt;
  wham_traj_sample *samples;
  wham_contact *contacts; /* 4 per sample, only during generation */
  int n_samples, cap_samples;
  wham_traj_segment *segments;
  int n_segments;
  wham_traj_interval *intervals;
  int n_intervals, cap_intervals;
  double duration;
};

const char *wham_traj_mode_name(wham_traj_mode m) {
  switch (m) {
    case WHAM_TRAJ_QUASI_STATIC: return "quasi-static";
    case WHAM_TRAJ_DYNAMIC: return "dynamic";
    case WHAM_TRAJ_CAGING: return "caging";
  }
  return "unknown";
}

const char *wham_traj_outcome_name(wham_traj_outcome o) {
  switch (o) {
    case WHAM_TRAJ_OK: return "ok";
    case WHAM_TRAJ_UNVERIFIED: return "unverified";
    case WHAM_TRAJ_NO_TRAJECTORY: return "no_trajectory";
  }
  return "unknown";
}

void wham_quintic_eval(const wham_quintic *q, double t, double *th, double *thd, double *thdd) {
  double T = q->T > 0.0 ? q->T : 1.0;
  double s = t / T;
  if (s < 0.0) s = 0.0;
  if (s > 1.0) s = 1.0;
  double d = q->th1 - q->th0;
  double s2 = s * s, s3 = s2 * s;
  if (th) *th = q->th0 + d * s3 * (10.0 - 15.0 * s + 6.0 * s2);
  if (thd) *thd = d * s2 * (30.0 - 60.0 * s + 30.0 * s2) / T;
  if (thdd) *thdd = d * s * (60.0 - 180.0 * s + 120.0 * s2) / (T * T);
}

wham_traj_options wham_traj_options_from_scene(const wham_scene *s) {
  wham_traj_options o;
  memset(&o, 0, sizeof o);
  o.dt = s ? s->trajectory.dt : 0.001;
  o.segment_time = s ? s->trajectory.segment_time : 0.5;
  o.time_per_rad = 0.0;
  o.tau_margin = s ? s->trajectory.tau_margin : 2.0;
  o.tau_caging = s ? s->trajectory.tau_caging : 0.5;
  o.mu_min = s ? s->friction.mu_min : 0.0;
  o.mu_max = s ? s->friction.mu_max : 0.0;
  o.robust = true;
  o.check_static = true;
  o.assign_fingers = true;
  o.tau_scan = 15;
  o.mu_samples = 3;
  o.n_lead = 4;
  o.lead[0] = 0.1;
  o.lead[1] = 0.2;
  o.lead[2] = 0.3;
  o.lead[3] = 0.4;
  for (int i = 0; i < 3; i++) o.dyn_tol[i] = s ? 0.5 * s->goal.tolerance[i] : 0.005;
  o.kp = s ? s->plant.kp : 60.0;
  o.kd = s ? s->plant.kd : 1.5;
  o.feedforward = true;
  o.v_torque_share = 0.8;
  o.dyn_check = WHAM_TRAJ_CHECK_PRESCRIBED;
  return o;
}

/* ---- small helpers ------------------------------------------------------ */

static bool finite3(const double *v, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return false;
  return true;
}

static wham_config config_add(const wham_config *q, int V, double dth, const double xd[3],
                              const double thd[2]) {
  wham_config r = *q;
  r.x += dth * xd[0];
  r.y += dth * xd[1];
  r.phi += dth * xd[2];
  for (int f = 0; f < 2; f++) r.theta[f] += dth * thd[f];
  r.theta[V] = q->theta[V] + dth;
  return r;
}

static void update_contacts(const wham_scene *s, const wham_config *q, wham_contact *c, int n) {
  for (int i = 0; i < n; i++) c[i] = wham_contact_update(s, q, &c[i]);
}

/* Velocities per unit theta_V' (positive), from eq. (4) at q. xi (optional)
 * for the motion in direction dir. */
static wham_status unit_fk(const wham_scene *s, const wham_config *q, const wham_contact *c0, int V,
                           int dir, double xd[3], double thd[2], int *xi, double *rcond) {
  wham_contact c[4];
  memcpy(c, c0, sizeof c);
  update_contacts(s, q, c, 4);
  wham_statics_problem p;
  wham_status st = wham_statics_problem_from_contacts(&p, s, q, c, 4, V);
  if (st != WHAM_OK) return st;
  wham_statics_fk_result fk;
  st = wham_statics_fk(&p, (double)dir, NULL, &fk);
  if (rcond) *rcond = fk.rcond;
  if (st != WHAM_OK) return st;
  for (int i = 0; i < 3; i++) xd[i] = fk.object_velocity[i] * dir;
  for (int f = 0; f < 2; f++) thd[f] = fk.joint_velocity[f] * dir;
  if (xi) memcpy(xi, fk.xi, 4 * sizeof *xi);
  return WHAM_OK;
}

/* Newton projection onto the four contact constraints with theta_V fixed:
 * the gap rates are [G_n^T  -J_nT] (x_O', theta_T'). */
static wham_status project(const wham_scene *s, wham_config *q, const wham_contact *c0, int V) {
  int T = 1 - V;
  for (int it = 0; it < 20; it++) {
    wham_contact c[4];
    memcpy(c, c0, sizeof c);
    update_contacts(s, q, c, 4);
    double g[4], gmax = 0.0;
    for (int i = 0; i < 4; i++) {
      g[i] = -c[i].gap;
      if (fabs(c[i].gap) > gmax) gmax = fabs(c[i].gap);
    }
    if (gmax <= 1e-13) return WHAM_OK;
    double Gn[12], Jn[8], A[16], d[4];
    wham_status st = wham_contact_matrices(s, q, c, 4, Gn, NULL, Jn, NULL);
    if (st != WHAM_OK) return st;
    for (int i = 0; i < 4; i++) {
      for (int r = 0; r < 3; r++) A[i * 4 + r] = Gn[r * 4 + i];
      A[i * 4 + 3] = -Jn[i * 2 + T];
    }
    st = wham_linalg_solve(4, A, g, d, 1e-12, NULL);
    if (st != WHAM_OK) return st;
    q->x += d[0];
    q->y += d[1];
    q->phi += d[2];
    q->theta[T] += d[3];
    if (it >= 3 && gmax < 1e-11) return WHAM_OK;
  }
  return WHAM_ERR_NUMERIC;
}

/* One kinematic step of theta_V by dth (signed): midpoint rule, then projection. */
static wham_status kin_step(const wham_scene *s, wham_config *q, const wham_contact *c, int V,
                            int dir, double dth) {
  double xd[3], thd[2];
  wham_status st = unit_fk(s, q, c, V, dir, xd, thd, NULL, NULL);
  if (st != WHAM_OK) return st;
  wham_config mid = config_add(q, V, 0.5 * dth, xd, thd);
  st = unit_fk(s, &mid, c, V, dir, xd, thd, NULL, NULL);
  if (st != WHAM_OK) return st;
  wham_config nq = config_add(q, V, dth, xd, thd);
  st = project(s, &nq, c, V);
  if (st != WHAM_OK) return st;
  *q = nq;
  return WHAM_OK;
}

/* ---- Check_Caging and the degree of constraint -------------------------- */

bool wham_traj_caging_check(const wham_scene *s, const wham_config *q, const wham_contact *c,
                            int n, double phi_dot) {
  if (!s || !q || !c || n <= 0) return false;
  int palm = 0, k = -1;
  for (int i = 0; i < n; i++)
    if (c[i].body == WHAM_BODY_PALM) {
      palm++;
      k = i;
    }
  if (palm != 1 || c[k].kind != WHAM_CONTACT_OBJECT_VERTEX) return false;
  /* gravity's moment about the pivot: (c - r) x (0, -m g) = -(c.x - r.x) m g */
  double moment = -(q->x - c[k].point.x) * s->object.mass * s->g_eff;
  if (fabs(moment) <= 1e-12 || phi_dot == 0.0) return false;
  return (moment > 0.0) == (phi_dot > 0.0);
}

int wham_traj_constraint_degree(const wham_scene *s, const wham_config *q, const wham_contact *c,
                                int n, int f) {
  if (!s || !q || !c || n <= 0 || n > WHAM_MAX_CONTACTS || (f != 0 && f != 1)) return -1;
  wham_body fb = f == WHAM_LEFT ? WHAM_BODY_LEFT : WHAM_BODY_RIGHT;
  double Gn[3 * WHAM_MAX_CONTACTS], A[3 * WHAM_MAX_CONTACTS];
  if (wham_contact_matrices(s, q, c, n, Gn, NULL, NULL, NULL) != WHAM_OK) return -1;
  int k = 0;
  for (int i = 0; i < n; i++) {
    if (c[i].body != WHAM_BODY_PALM && c[i].body != fb) continue;
    for (int r = 0; r < 3; r++) A[r * n + k] = Gn[r * n + i];
    k++;
  }
  if (k == 0) return 0;
  /* compact to 3 x k row-major */
  double B[3 * WHAM_MAX_CONTACTS];
  for (int r = 0; r < 3; r++)
    for (int j = 0; j < k; j++) B[r * k + j] = A[r * n + j];
  int rank = wham_linalg_rank(3, k, B, 1e-9);
  return rank * (WHAM_MAX_CONTACTS + 1) + k;
}

/* ---- mode assignment on ranges ------------------------------------------ */

static bool ranges_meet(wham_torque_range a, wham_torque_range b) {
  return !wham_torque_range_intersect(a, b).empty;
}

wham_status wham_traj_assign_modes(const wham_traj_step_ranges *in, int n, int lead_steps,
                                   wham_traj_mode *mode, wham_traj_interval *iv, int max_iv,
                                   int *n_iv) {
  if (!in || !mode || n <= 0 || lead_steps < 0 || (max_iv > 0 && !iv) || !n_iv)
    return WHAM_ERR_INVALID_ARG;
  *n_iv = 0;
  /* caging: sticky from its first step to the end of the segment */
  bool caging = false;
  for (int i = 0; i < n; i++) {
    if (i > 0 && in[i].segment != in[i - 1].segment) caging = false;
    if (in[i].caging_possible) caging = true;
    mode[i] = caging ? WHAM_TRAJ_CAGING
              : in[i].intersection.empty ? WHAM_TRAJ_DYNAMIC
                                         : WHAM_TRAJ_QUASI_STATIC;
  }
  /* case 1: a split at an edge change between two quasi-static steps */
  int *cs = NULL;
  (void)cs;
  for (int i = 1; i < n; i++) {
    if (in[i].edge == in[i - 1].edge || in[i].segment != in[i - 1].segment) continue;
    if (mode[i] != WHAM_TRAJ_QUASI_STATIC || mode[i - 1] != WHAM_TRAJ_QUASI_STATIC) continue;
    if (ranges_meet(in[i - 1].intersection, in[i].intersection)) continue;
    int a = i - lead_steps;
    if (a < 0) a = 0;
    for (int j = i - 1; j >= a; j--) {
      if (mode[j] != WHAM_TRAJ_QUASI_STATIC || in[j].segment != in[i - 1].segment) break;
      mode[j] = WHAM_TRAJ_DYNAMIC;
      /* mark split steps by a negative edge marker in a second pass below */
    }
  }
  /* collect the dynamic runs; a run is case 1 when it ends right before an
   * edge change into a quasi-static step and its steps have nonempty ranges */
  int count = 0;
  for (int i = 0; i < n;) {
    if (mode[i] != WHAM_TRAJ_DYNAMIC) {
      i++;
      continue;
    }
    int j = i;
    while (j + 1 < n && mode[j + 1] == WHAM_TRAJ_DYNAMIC && in[j + 1].segment == in[i].segment) j++;
    bool any_empty = false;
    for (int k = i; k <= j; k++)
      if (in[k].intersection.empty) any_empty = true;
    if (count < max_iv) {
      wham_traj_interval *v = &iv[count];
      memset(v, 0, sizeof *v);
      v->mode = WHAM_TRAJ_DYNAMIC;
      v->first = i;
      v->last = j;
      v->dyn_case = any_empty ? 2 : 1;
    }
    count++;
    i = j + 1;
  }
  *n_iv = count;
  return count > max_iv ? WHAM_ERR_LIMIT : WHAM_OK;
}

int wham_traj_push_sign(wham_torque_range r) {
  if (r.empty) return 1;
  return r.lo + r.hi >= 0.0 ? 1 : -1;
}

double wham_traj_tau_static(wham_torque_range r, double tau_margin) {
  if (r.empty) return 0.0;
  double t = wham_traj_push_sign(r) > 0 ? r.lo + tau_margin : r.hi - tau_margin;
  if (t < r.lo) t = r.lo;
  if (t > r.hi) t = r.hi;
  return t;
}

/* ---- the controller ------------------------------------------------------ */

static void command_at(const wham_traj *tr, const wham_scene *s, int i, const double theta[2],
                       const double theta_dot[2], wham_traj_command *out) {
  const wham_traj_sample *sm = &tr->samples[i];
  int V = sm->vel_finger, T = 1 - V;
  double ff = 0.0;
  if (tr->opt.feedforward) ff = sm->tau_v_ff;
  out->tau[V] = tr->opt.kp * (sm->theta_v - theta[V]) + tr->opt.kd * (sm->theta_v_dot - theta_dot[V]) + ff;
  out->tau[T] = sm->tau_t;
  for (int f = 0; f < 2; f++) {
    double L = s->finger[f].present ? s->finger[f].torque_limit : 0.0;
    if (out->tau[f] > L) out->tau[f] = L;
    if (out->tau[f] < -L) out->tau[f] = -L;
  }
  out->sample = i;
  out->vel_finger = V;
  out->theta_ref = sm->theta_v;
  out->theta_dot_ref = sm->theta_v_dot;
  out->mode = sm->mode;
}

static int sample_index(const wham_traj *tr, double t) {
  double k = floor(t / tr->opt.dt + 1e-9);
  if (!(k > 0.0)) return 0;
  if (k >= (double)(tr->n_samples - 1)) return tr->n_samples - 1;
  return (int)k;
}

wham_status wham_traj_control(const wham_traj *tr, const wham_scene *s, double t,
                              const double theta[2], const double theta_dot[2],
                              wham_traj_command *out) {
  if (!tr || !s || !theta || !theta_dot || !out || !isfinite(t) || !finite3(theta, 2) ||
      !finite3(theta_dot, 2) || tr->n_samples <= 0)
    return WHAM_ERR_INVALID_ARG;
  memset(out, 0, sizeof *out);
  command_at(tr, s, sample_index(tr, t), theta, theta_dot, out);
  return WHAM_OK;
}

/* ---- generation ---------------------------------------------------------- */

typedef struct edge_info {
  wham_contact c[4];
  int finger;     /* velocity finger */
  int dir;        /* direction of that finger */
  int pfinger;    /* planner's finger */
  int deg[2];     /* degree of constraint per finger, -1 not eligible */
} edge_info;

static wham_status push_sample(wham_traj *tr, const wham_traj_sample *sm, const wham_contact *c) {
  if (tr->n_samples == tr->cap_samples) {
    int cap = tr->cap_samples ? 2 * tr->cap_samples : 1024;
    wham_traj_sample *ns = wham_malloc((size_t)cap * sizeof *ns);
    wham_contact *nc = wham_malloc((size_t)cap * 4 * sizeof *nc);
    if (!ns || !nc) {
      wham_free(ns);
      wham_free(nc);
      return WHAM_ERR_NO_MEMORY;
    }
    if (tr->n_samples) {
      memcpy(ns, tr->samples, (size_t)tr->n_samples * sizeof *ns);
      memcpy(nc, tr->contacts, (size_t)tr->n_samples * 4 * sizeof *nc);
    }
    wham_free(tr->samples);
    wham_free(tr->contacts);
    tr->samples = ns;
    tr->contacts = nc;
    tr->cap_samples = cap;
  }
  tr->samples[tr->n_samples] = *sm;
  memcpy(&tr->contacts[tr->n_samples * 4], c, 4 * sizeof *c);
  tr->n_samples++;
  return WHAM_OK;
}

static void fail(wham_traj_report *rep, int edge, const char *what) {
  rep->outcome = WHAM_TRAJ_NO_TRAJECTORY;
  rep->fail_edge = edge;
  snprintf(rep->message, sizeof rep->message, "%s", what);
}

/* Fill the statics of sample sm at sm->q with contacts c (edge ei). */
static wham_status sample_statics(const wham_traj *tr, const edge_info *ei, wham_traj_sample *sm,
                                  wham_contact *c) {
  const wham_scene *s = &tr->scene;
  int V = ei->finger;
  update_contacts(s, &sm->q, c, 4);
  double xd[3], thd[2];
  int xi[4];
  wham_status st = unit_fk(s, &sm->q, c, V, ei->dir, xd, thd, xi, NULL);
  if (st != WHAM_OK) return st;
  double sp = sm->theta_v_dot; /* xd, thd are per unit positive theta_V' */
  for (int i = 0; i < 3; i++) sm->x_dot[i] = xd[i] * sp;
  for (int f = 0; f < 2; f++) sm->theta_dot[f] = thd[f] * sp;
  sm->theta_dot[V] = sm->theta_v_dot;
  wham_statics_problem p;
  st = wham_statics_problem_from_contacts(&p, s, &sm->q, c, 4, V);
  if (st != WHAM_OK) return st;
  memcpy(p.xi, xi, sizeof xi);
  wham_statics_bounds_report br;
  st = wham_statics_friction_ranges(&p, tr->opt.mu_min, tr->opt.mu_max, WHAM_STATICS_AUTO,
                                    tr->opt.robust, NULL, &br);
  if (st != WHAM_OK) {
    /* a singular equilibrium matrix: no quasi-static torque here */
    memset(&br, 0, sizeof br);
    br.mu_min.empty = br.mu_max.empty = br.intersection.empty = br.robust.empty = true;
  }
  sm->range_mu_min = br.mu_min;
  sm->range_mu_max = br.mu_max;
  sm->intersection = br.intersection;
  if (br.has_robust) sm->robust = br.robust;
  else {
    sm->robust.empty = true;
    sm->robust.lo = sm->robust.hi = 0.0;
  }
  sm->caging_possible = wham_traj_caging_check(s, &sm->q, c, 4, xd[2] * ei->dir);
  return WHAM_OK;
}

/* Feed-forward torque of the velocity finger at sample i with torque tau_t:
 * quasi-static: its share of eq. (3) at the mid friction, else gravity. */
static double ff_value_mu(const wham_traj *tr, int i, double tau_t, wham_traj_mode mode, double mm) {
  const wham_scene *s = &tr->scene;
  const wham_traj_sample *sm = &tr->samples[i];
  int V = sm->vel_finger;
  double gh[2];
  wham_scene_gravity_torques(s, sm->q.theta, gh);
  if (mode != WHAM_TRAJ_QUASI_STATIC) return gh[V];
  const wham_contact *c = &tr->contacts[i * 4];
  wham_statics_problem p;
  if (wham_statics_problem_from_contacts(&p, s, &sm->q, c, 4, V) != WHAM_OK) return gh[V];
  double xd[3], thd[2];
  int xi[4];
  int dir = sm->theta_v_dot >= 0.0 ? 1 : -1;
  if (i + 1 < tr->n_samples && tr->samples[i + 1].segment == sm->segment)
    dir = tr->samples[i + 1].theta_v >= sm->theta_v ? 1 : -1;
  if (unit_fk(s, &sm->q, c, V, dir, xd, thd, xi, NULL) != WHAM_OK) return gh[V];
  memcpy(p.xi, xi, sizeof xi);
  double mu[4];
  for (int k = 0; k < 4; k++) mu[k] = mm;
  wham_statics_forces_report fr;
  if (wham_statics_forces(&p, mu, tau_t, WHAM_STATICS_AUTO, NULL, &fr) != WHAM_OK) return gh[V];
  double tv = wham_statics_velocity_torque(&p, mu, fr.f);
  return isfinite(tv) ? tv : gh[V];
}

static double ff_value(const wham_traj *tr, int i, double tau_t, wham_traj_mode mode) {
  return ff_value_mu(tr, i, tau_t, mode, 0.5 * (tr->opt.mu_min + tr->opt.mu_max));
}

/* The velocity finger's quasi-static torque at the worse of the friction
 * bounds (the larger magnitude). */
static double ff_worst(const wham_traj *tr, int i, double tau_t) {
  double a = ff_value_mu(tr, i, tau_t, WHAM_TRAJ_QUASI_STATIC, tr->opt.mu_min);
  double b = ff_value_mu(tr, i, tau_t, WHAM_TRAJ_QUASI_STATIC, tr->opt.mu_max);
  return fabs(a) > fabs(b) ? a : b;
}

/* Feed-forward torque of the velocity finger at sample i: in quasi-static
 * steps its share of eq. (3) at the mid friction with the sample's tau_T,
 * else its gravity torque. */
static void sample_ff(wham_traj *tr, int i) {
  wham_traj_sample *sm = &tr->samples[i];
  sm->tau_v_ff = ff_value(tr, i, sm->tau_t, sm->mode);
}

/* Check_Static at sample i with torque tau: one forward-dynamics step at
 * mu_min and at mu_max; every contact the plan slides must slide the same
 * way, every contact must stay closed. Steps where the plan barely moves
 * are not checked (*checked false). */
static bool check_static(wham_traj *tr, wham_dyn_workspace *ws, int i, double tau, int basis[2][16],
                         bool *checked) {
  const wham_scene *s = &tr->scene;
  wham_traj_sample *sm = &tr->samples[i];
  *checked = false;
  if (i + 1 >= tr->n_samples) return true;
  const wham_traj_sample *nx = &tr->samples[i + 1];
  if (nx->segment != sm->segment) return true;
  wham_contact *c = &tr->contacts[i * 4];
  int V = sm->vel_finger, T = 1 - V;
  wham_statics_problem p;
  if (wham_statics_problem_from_contacts(&p, s, &sm->q, c, 4, V) != WHAM_OK) return false;
  double vt[4];
  if (wham_statics_sliding(&p, sm->x_dot, sm->theta_dot, NULL, vt, NULL) != WHAM_OK) return false;
  wham_dyn_options dopt = wham_dyn_options_default();
  dopt.trace = tr->opt.dyn_trace;
  dopt.trace_user = tr->opt.dyn_trace_user;
  for (int k = 0; k < 4; k++)
    if (fabs(vt[k]) < 100.0 * dopt.vel_tol) return true; /* the plan itself barely slides */
  *checked = true;
  for (int b = 0; b < 2; b++) {
    double mu[4];
    for (int k = 0; k < 4; k++) mu[k] = b == 0 ? tr->opt.mu_min : tr->opt.mu_max;
    wham_dyn_problem dp;
    memset(&dp, 0, sizeof dp);
    dp.scene = s;
    dp.q = sm->q;
    dp.contacts = c;
    dp.n = 4;
    dp.mu = mu;
    dp.torque_finger = T;
    dp.h = tr->opt.dt;
    dp.tau_T = tau;
    memcpy(dp.x_dot, sm->x_dot, sizeof dp.x_dot);
    dp.theta_dot[T] = sm->theta_dot[T];
    dp.theta_dot[V] = nx->theta_v_dot;
    wham_dyn_result r;
    if (wham_dyn_step(ws, &dp, &dopt, basis[b], &r) != WHAM_OK) return false;
    for (int k = 0; k < 4; k++) {
      wham_contact_mode want = vt[k] > 0.0 ? WHAM_MODE_SLIDING_POS : WHAM_MODE_SLIDING_NEG;
      if (r.mode[k] != want) return false;
    }
  }
  return true;
}

/* Run the plant over samples [a, b] from the planned state at a with the
 * trajectory's commands; returns the pose error at the end relative to
 * dyn_tol and whether a contact rolled. */
static wham_status run_plant(wham_traj *tr, wham_sim *sim, int a, int b, double *err,
                             bool *rolled, int *steps) {
  const wham_scene *s = &tr->scene;
  wham_sim_state st;
  memset(&st, 0, sizeof st);
  const wham_traj_sample *sa = &tr->samples[a];
  st.t = sa->t;
  st.tick = (uint64_t)a;
  st.q = sa->q;
  memcpy(st.x_dot, sa->x_dot, sizeof st.x_dot);
  memcpy(st.theta_dot, sa->theta_dot, sizeof st.theta_dot);
  wham_status rc = wham_sim_set_state(sim, &st);
  if (rc != WHAM_OK) return rc;
  *rolled = false;
  for (int i = a; i <= b; i++) {
    wham_sim_state cur = wham_sim_get_state(sim);
    wham_traj_command cmd;
    command_at(tr, s, i, cur.q.theta, cur.theta_dot, &cmd);
    rc = wham_sim_step_dt(sim, cmd.tau, tr->opt.dt);
    (*steps)++;
    if (rc != WHAM_OK) return rc;
    const wham_sim_contact *sc;
    int nc = wham_sim_contacts(sim, &sc);
    for (int k = 0; k < nc; k++)
      if (sc[k].mode == WHAM_MODE_ROLLING && sc[k].p_n > 0.0) *rolled = true;
  }
  wham_sim_state end = wham_sim_get_state(sim);
  int e = b + 1 < tr->n_samples ? b + 1 : b;
  const wham_config *qp = &tr->samples[e].q;
  double d[3] = {fabs(end.q.x - qp->x), fabs(end.q.y - qp->y),
                 fabs(remainder(end.q.phi - qp->phi, 2.0 * WHAM_PI))};
  double m = 0.0;
  for (int k = 0; k < 3; k++) {
    double r = d[k] / tr->opt.dyn_tol[k];
    if (r > m) m = r;
  }
  *err = m;
  return WHAM_OK;
}

/* The paper's check: the forward dynamics of eqs. (9)-(14) stepped over
 * samples [a, b] with the velocity finger prescribed (theta_V' of the
 * trajectory) and the object and the torque finger dynamic, from the
 * planned state at a, with the planned contact set of each step (their
 * gaps re-evaluated at the simulated configuration); every contact must
 * slide or break (none rolls). Returns the pose error at the end relative
 * to dyn_tol. */
static wham_status run_prescribed(wham_traj *tr, wham_dyn_workspace *ws, int a, int b, double mu,
                                  double *err, bool *rolled, int *steps, int *roll_sample,
                                  wham_contact *roll_contact) {
  const wham_scene *s = &tr->scene;
  const wham_traj_sample *sa = &tr->samples[a];
  int V = sa->vel_finger, T = 1 - V;
  wham_config q = sa->q;
  double xd[3], thT = sa->theta_dot[T];
  memcpy(xd, sa->x_dot, sizeof xd);
  wham_dyn_options dopt = wham_dyn_options_default();
  dopt.gap_factor = 0.2;
  dopt.trace = tr->opt.dyn_trace;
  dopt.trace_user = tr->opt.dyn_trace_user;
  int basis[16];
  memset(basis, 0, sizeof basis);
  double mus[4] = {mu, mu, mu, mu};
  *rolled = false;
  for (int i = a; i <= b; i++) {
    int nx = i + 1 < tr->n_samples ? i + 1 : i;
    wham_contact c[4];
    memcpy(c, &tr->contacts[i * 4], sizeof c);
    update_contacts(s, &q, c, 4);
    wham_dyn_problem dp;
    memset(&dp, 0, sizeof dp);
    dp.scene = s;
    dp.q = q;
    dp.contacts = c;
    dp.n = 4;
    dp.mu = mus;
    dp.torque_finger = T;
    dp.h = tr->opt.dt;
    dp.tau_T = tr->samples[i].tau_t;
    memcpy(dp.x_dot, xd, sizeof xd);
    dp.theta_dot[T] = thT;
    dp.theta_dot[V] = tr->samples[nx].theta_v_dot;
    wham_dyn_result r;
    wham_status rc = wham_dyn_step(ws, &dp, &dopt, basis, &r);
    (*steps)++;
    if (rc != WHAM_OK) return rc;
    for (int k = 0; k < 4; k++)
      if (r.mode[k] == WHAM_MODE_ROLLING) {
        if (!*rolled && roll_sample) {
          *roll_sample = i;
          *roll_contact = c[k];
        }
        *rolled = true;
      }
    memcpy(xd, r.x_dot, sizeof xd);
    thT = r.theta_dot[T];
    q.x += dp.h * xd[0];
    q.y += dp.h * xd[1];
    q.phi += dp.h * xd[2];
    q.theta[T] += dp.h * thT;
    q.theta[V] = tr->samples[nx].theta_v;
    if (!isfinite(q.x) || !isfinite(q.y) || !isfinite(q.phi) || !isfinite(q.theta[T])) return WHAM_ERR_NUMERIC;
  }
  int e = b + 1 < tr->n_samples ? b + 1 : b;
  const wham_config *qp = &tr->samples[e].q;
  double d[3] = {fabs(q.x - qp->x), fabs(q.y - qp->y), fabs(remainder(q.phi - qp->phi, 2.0 * WHAM_PI))};
  double m = 0.0;
  for (int k = 0; k < 3; k++) {
    double rr = d[k] / tr->opt.dyn_tol[k];
    if (rr > m) m = rr;
  }
  *err = m;
  return WHAM_OK;
}

/* tau_dyn by a scan over the torque at every friction sample. */
static wham_status search_dyn(wham_traj *tr, wham_sim **sims, wham_dyn_workspace *ws,
                              wham_traj_interval *iv, wham_traj_report *rep) {
  const wham_scene *s = &tr->scene;
  int T = 1 - tr->samples[iv->first].vel_finger;
  double L = s->finger[T].torque_limit;
  int N = tr->opt.tau_scan;
  double best_err = INFINITY, best_tau = 0.0;
  int run_a = -1, run_b = -1, cur_a = -1;
  iv->mu_verified = -1.0;
  iv->tau_mu_verified = 0.0;
  double saved_err[64];
  bool pass[64];
  for (int j = 0; j < N && j < 64; j++) {
    double tau = -L + 2.0 * L * j / (N - 1);
    for (int i = iv->first; i <= iv->last; i++) tr->samples[i].tau_t = tau;
    double worst = 0.0;
    bool ok = true;
    int lead_ok = 0; /* friction samples passed from mu_min on */
    for (int m = 0; m < tr->opt.mu_samples; m++) {
      double err;
      bool rolled;
      const wham_traj_options *o = &tr->opt;
      double mu = o->mu_min + (o->mu_max - o->mu_min) * m / (o->mu_samples - 1);
      wham_status rc = o->dyn_check == WHAM_TRAJ_CHECK_PLANT
                           ? run_plant(tr, sims[m], iv->first, iv->last, &err, &rolled, &rep->sim_steps)
                           : run_prescribed(tr, ws, iv->first, iv->last, mu, &err, &rolled, &rep->sim_steps, NULL,
                                            NULL);
      if (rc != WHAM_OK) {
        ok = false;
        worst = INFINITY;
        break;
      }
      if (err > worst) worst = err;
      if (ok && !rolled && err <= 1.0) lead_ok = m + 1;
      if (rolled || err > 1.0) {
        ok = false;
        if (!isfinite(worst)) break;
      }
      if (!ok && worst > 1.0) break; /* one failure suffices */
    }
    pass[j] = ok;
    saved_err[j] = worst;
    if (lead_ok > 0) {
      const wham_traj_options *o = &tr->opt;
      double mu_ok = o->mu_min + (o->mu_max - o->mu_min) * (lead_ok - 1) / (o->mu_samples - 1);
      if (mu_ok > iv->mu_verified) {
        iv->mu_verified = mu_ok;
        iv->tau_mu_verified = tau;
      }
    }
    if (worst < best_err) {
      best_err = worst;
      best_tau = tau;
    }
    if (ok) {
      if (cur_a < 0) cur_a = j;
      if (run_a < 0 || j - cur_a > run_b - run_a) {
        run_a = cur_a;
        run_b = j;
      }
    } else {
      cur_a = -1;
    }
  }
  if (run_a >= 0) {
    int mid = (run_a + run_b) / 2;
    iv->tau = -L + 2.0 * L * mid / (N - 1);
    iv->tau_pass_lo = -L + 2.0 * L * run_a / (N - 1);
    iv->tau_pass_hi = -L + 2.0 * L * run_b / (N - 1);
    iv->margin = 0.5 * (iv->tau_pass_hi - iv->tau_pass_lo);
    iv->verified = true;
    iv->dyn_error = saved_err[mid];
  } else {
    iv->tau = best_tau;
    iv->tau_pass_lo = iv->tau_pass_hi = best_tau;
    iv->margin = 0.0;
    iv->verified = false;
    iv->dyn_error = best_err;
  }
  (void)pass;
  for (int i = iv->first; i <= iv->last; i++) tr->samples[i].tau_t = iv->tau;
  iv->fail_mu = -1.0;
  iv->roll_sample = -1;
  if (!iv->verified && tr->opt.dyn_check == WHAM_TRAJ_CHECK_PRESCRIBED) {
    /* say where the chosen torque fails: the first friction sample, and
     * the first contact that rolls there */
    const wham_traj_options *o = &tr->opt;
    for (int m = 0; m < o->mu_samples; m++) {
      double mu = o->mu_min + (o->mu_max - o->mu_min) * m / (o->mu_samples - 1), err = INFINITY;
      bool rolled;
      int rs = -1;
      wham_contact rc;
      memset(&rc, 0, sizeof rc);
      if (run_prescribed(tr, ws, iv->first, iv->last, mu, &err, &rolled, &rep->sim_steps, &rs, &rc) != WHAM_OK ||
          rolled || err > 1.0) {
        iv->fail_mu = mu;
        iv->roll_sample = rs;
        iv->roll_contact = rc;
        iv->fail_error = err;
        break;
      }
    }
  }
  return WHAM_OK;
}

static void clip_tau(const wham_scene *s, int T, double *tau) {
  double L = s->finger[T].torque_limit;
  if (*tau > L) *tau = L;
  if (*tau < -L) *tau = -L;
}

/* Assign fingers and directions to the edges. */
static wham_status edges_setup(const wham_scene *s, const wham_subgoal *path, int n, bool assign,
                               edge_info *E) {
  for (int k = 0; k + 1 < n; k++) {
    const wham_subgoal *P = &path[k], *C = &path[k + 1];
    edge_info *e = &E[k];
    for (int i = 0; i < 4; i++) {
      int j = C->edge_contacts[i];
      if (j < 0 || j >= P->n_contacts) return WHAM_ERR_INVALID_ARG;
      e->c[i] = P->contacts[j];
    }
    e->pfinger = C->finger;
    e->finger = C->finger;
    e->dir = C->direction;
    for (int f = 0; f < 2; f++) {
      e->deg[f] = -1;
      double dth = C->q.theta[f] - P->q.theta[f];
      if (!s->finger[f].present || fabs(dth) < 1e-6) continue;
      double xd[3], thd[2];
      if (unit_fk(s, &P->q, e->c, f, dth > 0 ? 1 : -1, xd, thd, NULL, NULL) != WHAM_OK) continue;
      e->deg[f] = wham_traj_constraint_degree(s, &P->q, e->c, 4, f);
    }
    if (assign) {
      int best = e->pfinger;
      int o = 1 - best;
      if (e->deg[o] >= 0 && (e->deg[best] < 0 || e->deg[o] < e->deg[best])) best = o;
      if (best != e->pfinger) {
        e->finger = best;
        e->dir = C->q.theta[best] > P->q.theta[best] ? 1 : -1;
      }
    }
  }
  return WHAM_OK;
}

static wham_status generate_once(wham_traj *tr, const wham_subgoal *path, int n, bool assign,
                                 wham_traj_report *rep) {
  const wham_scene *s = &tr->scene;
  const wham_traj_options *o = &tr->opt;
  int ne = n - 1;
  edge_info *E = wham_malloc((size_t)ne * sizeof *E);
  wham_traj_segment *seg = wham_malloc((size_t)ne * sizeof *seg);
  if (!E || !seg) {
    wham_free(E);
    wham_free(seg);
    return WHAM_ERR_NO_MEMORY;
  }
  wham_status st = edges_setup(s, path, n, assign, E);
  if (st != WHAM_OK) {
    wham_free(E);
    wham_free(seg);
    return st;
  }
  /* segments: maximal runs of edges with the same finger and direction */
  int ns = 0;
  for (int k = 0; k < ne; k++) {
    if (ns > 0 && seg[ns - 1].vel_finger == E[k].finger && seg[ns - 1].direction == E[k].dir) {
      seg[ns - 1].last_edge = k;
      continue;
    }
    wham_traj_segment *g = &seg[ns++];
    memset(g, 0, sizeof *g);
    g->first_edge = g->last_edge = k;
    g->vel_finger = E[k].finger;
    g->planner_finger = E[k].pfinger;
    g->direction = E[k].dir;
    g->constraint[0] = E[k].deg[0];
    g->constraint[1] = E[k].deg[1];
  }
  /* pass 1: kinematics and ranges at every control step */
  double t0 = 0.0;
  wham_config q = path[0].q;
  for (int si = 0; si < ns && rep->outcome != WHAM_TRAJ_NO_TRAJECTORY; si++) {
    wham_traj_segment *g = &seg[si];
    int V = g->vel_finger, dir = g->direction;
    double thA = path[g->first_edge].q.theta[V];
    double thB = path[g->last_edge + 1].q.theta[V];
    double T = o->segment_time + o->time_per_rad * fabs(thB - thA);
    int N = (int)ceil(T / o->dt - 1e-9);
    if (N < 1) N = 1;
    g->quintic.th0 = thA;
    g->quintic.th1 = thB;
    g->quintic.T = N * o->dt;
    g->t0 = t0;
    g->first_sample = tr->n_samples;
    g->n_samples = N;
    q = path[g->first_edge].q;
    int k = g->first_edge;
    wham_contact c[4];
    memcpy(c, E[k].c, sizeof c);
    for (int j = 0; j < N; j++) {
      wham_traj_sample sm;
      memset(&sm, 0, sizeof sm);
      sm.t = t0 + j * o->dt;
      sm.segment = si;
      sm.edge = k;
      sm.vel_finger = V;
      wham_quintic_eval(&g->quintic, j * o->dt, &sm.theta_v, &sm.theta_v_dot, &sm.theta_v_ddot);
      sm.q = q;
      st = sample_statics(tr, &E[k], &sm, c);
      if (st != WHAM_OK) {
        char msg[160];
        snprintf(msg, sizeof msg, "eq. (4) failed on edge %d at t = %.3f s (%s)", k, sm.t,
                 wham_status_str(st));
        fail(rep, k, msg);
        break;
      }
      st = push_sample(tr, &sm, c);
      if (st != WHAM_OK) goto out;
      /* advance theta_V to the next step */
      double next;
      wham_quintic_eval(&g->quintic, (j + 1) * o->dt, &next, NULL, NULL);
      double remain = (next - q.theta[V]) * dir;
      int guard = 0;
      while (remain > 1e-13 && guard++ < 64) {
        double to_end = (path[k + 1].q.theta[V] - q.theta[V]) * dir;
        if (remain >= to_end - 1e-12) {
          /* the edge ends within this step: the child subgoal */
          q = path[k + 1].q;
          remain -= to_end;
          if (k == g->last_edge) break;
          k++;
          memcpy(c, E[k].c, sizeof c);
          continue;
        }
        double h = remain;
        /* substeps no longer than 0.01 rad */
        int sub = (int)ceil(h / 0.01);
        bool bad = false;
        for (int u = 0; u < sub && !bad; u++)
          if (kin_step(s, &q, c, V, dir, dir * h / sub) != WHAM_OK) bad = true;
        if (bad) {
          char msg[160];
          snprintf(msg, sizeof msg, "the motion along edge %d could not be followed at t = %.3f s", k,
                   sm.t);
          fail(rep, k, msg);
          break;
        }
        remain = 0.0;
      }
      if (rep->outcome == WHAM_TRAJ_NO_TRAJECTORY) break;
    }
    t0 += g->quintic.T;
  }
  if (rep->outcome == WHAM_TRAJ_NO_TRAJECTORY) goto out;
  {
    /* the final sample, at the goal, at rest */
    wham_traj_segment *g = &seg[ns - 1];
    wham_traj_sample sm = tr->samples[tr->n_samples - 1];
    sm.t = t0;
    sm.q = path[n - 1].q;
    sm.theta_v = g->quintic.th1;
    sm.theta_v_dot = sm.theta_v_ddot = 0.0;
    memset(sm.x_dot, 0, sizeof sm.x_dot);
    memset(sm.theta_dot, 0, sizeof sm.theta_dot);
    st = push_sample(tr, &sm, &tr->contacts[(tr->n_samples - 1) * 4]);
    if (st != WHAM_OK) goto out;
    g->n_samples++;
  }
  tr->duration = t0;
  tr->segments = wham_malloc((size_t)ns * sizeof *tr->segments);
  if (!tr->segments) {
    st = WHAM_ERR_NO_MEMORY;
    goto out;
  }
  memcpy(tr->segments, seg, (size_t)ns * sizeof *seg);
  tr->n_segments = ns;
out:
  wham_free(E);
  wham_free(seg);
  return st;
}

/* pass 2: modes, torques, checks; then the mode intervals. */
static wham_status assign_torques(wham_traj *tr, wham_traj_report *rep) {
  const wham_scene *s = &tr->scene;
  const wham_traj_options *o = &tr->opt;
  int n = tr->n_samples;
  wham_status st = WHAM_OK;
  wham_traj_step_ranges *in = wham_malloc((size_t)n * sizeof *in);
  wham_traj_mode *mode = wham_malloc((size_t)n * sizeof *mode);
  wham_traj_mode *best_mode = wham_malloc((size_t)n * sizeof *best_mode);
  double *keep = wham_malloc((size_t)n * sizeof *keep); /* quasi-static torques of a case-3 try */
  int max_iv = 256;
  wham_traj_interval *iv = wham_malloc((size_t)max_iv * sizeof *iv);
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  wham_sim *sims[16] = {0};
  if (!in || !mode || !best_mode || !keep || !iv || !ws) {
    st = WHAM_ERR_NO_MEMORY;
    goto out;
  }
  for (int i = 0; i < n; i++) {
    in[i].edge = tr->samples[i].edge;
    in[i].segment = tr->samples[i].segment;
    in[i].intersection = tr->samples[i].intersection;
    in[i].caging_possible = tr->samples[i].caging_possible;
  }
  for (int m = 0; m < o->mu_samples; m++) {
    wham_sim_options so = wham_sim_options_default(s);
    so.dt = o->dt;
    so.friction = WHAM_SIM_MU_FIXED;
    so.mu = o->mu_samples > 1 ? o->mu_min + (o->mu_max - o->mu_min) * m / (o->mu_samples - 1) : o->mu_min;
    so.lcp_trace = o->dyn_trace;
    so.lcp_trace_user = o->dyn_trace_user;
    sims[m] = wham_sim_create(s, &so, &st);
    if (!sims[m]) goto out;
  }
  /* quasi-static and caging torques first (they do not depend on the dynamic intervals) */
  int n_iv = 0;
  st = wham_traj_assign_modes(in, n, 0, mode, iv, max_iv, &n_iv);
  if (st != WHAM_OK) goto out;
  int basis[2][16];
  memset(basis, 0, sizeof basis);
  int push = 1;
  for (int i = 0; i < n; i++) {
    wham_traj_sample *sm = &tr->samples[i];
    int T = 1 - sm->vel_finger;
    sm->mode = mode[i];
    sm->static_ok = true;
    if (i > 0 && sm->segment != tr->samples[i - 1].segment) push = 1;
    if (!sm->intersection.empty) push = wham_traj_push_sign(sm->intersection);
    if (mode[i] == WHAM_TRAJ_CAGING) {
      sm->tau_t = push * o->tau_caging;
      clip_tau(s, T, &sm->tau_t);
    } else if (mode[i] == WHAM_TRAJ_QUASI_STATIC) {
      double tau = wham_traj_tau_static(sm->intersection, o->tau_margin);
      sm->tau_t = tau;
      if (o->check_static) {
        bool checked;
        bool ok = check_static(tr, ws, i, tau, basis, &checked);
        if (!ok) {
          /* raise the torque through the intersection until the check passes */
          const wham_torque_range R = sm->intersection;
          for (int j = 0; j < o->tau_scan && !ok; j++) {
            double tj = R.lo + (R.hi - R.lo) * j / (o->tau_scan - 1);
            ok = check_static(tr, ws, i, tj, basis, &checked);
            if (ok) {
              sm->tau_t = tj;
              rep->static_raised++;
            }
          }
          if (!ok) {
            sm->static_ok = false;
            sm->tau_t = tau;
            rep->static_failures++;
          }
        }
      }
      /* the velocity finger's own torque limit: lower the margin until the
       * torque it needs for equilibrium leaves room for the PD */
      double capv = o->v_torque_share * s->finger[sm->vel_finger].torque_limit;
      if (fabs(ff_worst(tr, i, sm->tau_t)) > capv) {
        const wham_torque_range Rg = sm->intersection;
        double weak = wham_traj_push_sign(Rg) > 0 ? Rg.lo : Rg.hi;
        double from = sm->tau_t;
        for (int j = o->tau_scan - 1; j >= 0; j--) {
          double tj = weak + (from - weak) * j / (o->tau_scan - 1);
          if (fabs(ff_worst(tr, i, tj)) <= capv) {
            sm->tau_t = tj;
            rep->v_limited++;
            break;
          }
        }
      }
    } else {
      sm->tau_t = 0.0; /* set by the search */
    }
  }
  for (int i = 0; i < n; i++) sample_ff(tr, i);
  /* the case-1 lead: try each lead time; keep the one whose intervals verify best */
  {
    int best_lead = 0;
    double best_score = INFINITY;
    int n_lead = o->n_lead;
    double *qs_tau = wham_malloc((size_t)n * sizeof *qs_tau);
    if (!qs_tau) {
      st = WHAM_ERR_NO_MEMORY;
      goto out;
    }
    for (int i = 0; i < n; i++) qs_tau[i] = tr->samples[i].tau_t;
    bool any_split = false;
    {
      int tmp_n;
      wham_traj_mode *tm = best_mode;
      st = wham_traj_assign_modes(in, n, (int)lround(o->lead[0] / o->dt), tm, iv, max_iv, &tmp_n);
      if (st != WHAM_OK) {
        wham_free(qs_tau);
        goto out;
      }
      for (int v = 0; v < tmp_n; v++)
        if (iv[v].dyn_case == 1) any_split = true;
    }
    if (!any_split) n_lead = 1;
    for (int L = 0; L < n_lead; L++) {
      int lead = (int)lround(o->lead[L] / o->dt);
      st = wham_traj_assign_modes(in, n, lead, mode, iv, max_iv, &n_iv);
      if (st != WHAM_OK) break;
      double score = 0.0;
      for (int v = 0; v < n_iv; v++) {
        if (iv[v].dyn_case != 1) continue;
        for (int i = iv[v].first; i <= iv[v].last; i++) tr->samples[i].mode = WHAM_TRAJ_DYNAMIC;
        st = search_dyn(tr, sims, ws, &iv[v], rep);
        if (st != WHAM_OK) break;
        score += iv[v].verified ? -iv[v].margin : 1e3 + iv[v].dyn_error;
        /* restore the quasi-static steps for the next lead */
        for (int i = iv[v].first; i <= iv[v].last; i++) {
          if (!tr->samples[i].intersection.empty) tr->samples[i].mode = WHAM_TRAJ_QUASI_STATIC;
          tr->samples[i].tau_t = qs_tau[i];
        }
      }
      if (st != WHAM_OK) break;
      if (score < best_score) {
        best_score = score;
        best_lead = L;
      }
    }
    wham_free(qs_tau);
    if (st != WHAM_OK) goto out;
    st = wham_traj_assign_modes(in, n, (int)lround(o->lead[best_lead] / o->dt), mode, iv, max_iv,
                                &n_iv);
    if (st != WHAM_OK) goto out;
    for (int v = 0; v < n_iv; v++) {
      if (iv[v].dyn_case == 1) iv[v].lead = o->lead[best_lead];
      for (int i = iv[v].first; i <= iv[v].last; i++) tr->samples[i].mode = WHAM_TRAJ_DYNAMIC;
    }
    for (int v = 0; v < n_iv; v++) {
      for (int i = iv[v].first; i <= iv[v].last; i++) sample_ff(tr, i);
      st = search_dyn(tr, sims, ws, &iv[v], rep);
      if (st != WHAM_OK) goto out;
      if (!iv[v].verified) rep->dyn_unverified++;
    }
  }
  /* case 3: a stretch of quasi-static steps where Check_Static fails at every
   * torque of the intersection (a contact would roll at some friction
   * sample) is not feasible quasi-statically either; try it as dynamic
   * manipulation, verified like the others, and keep it quasi-static (and
   * failing) when no torque passes */
  for (int a = 0; a < n && o->check_static;) {
    if (tr->samples[a].mode != WHAM_TRAJ_QUASI_STATIC || tr->samples[a].static_ok) {
      a++;
      continue;
    }
    int b = a;
    while (b + 1 < n && tr->samples[b + 1].mode == WHAM_TRAJ_QUASI_STATIC && !tr->samples[b + 1].static_ok &&
           tr->samples[b + 1].segment == tr->samples[a].segment)
      b++;
    if (n_iv == max_iv) break;
    wham_traj_interval c;
    memset(&c, 0, sizeof c);
    c.mode = WHAM_TRAJ_DYNAMIC;
    c.first = a;
    c.last = b;
    c.dyn_case = 3;
    for (int i = a; i <= b; i++) {
      keep[i] = tr->samples[i].tau_t;
      tr->samples[i].mode = WHAM_TRAJ_DYNAMIC;
      sample_ff(tr, i);
    }
    st = search_dyn(tr, sims, ws, &c, rep);
    if (st != WHAM_OK) goto out;
    if (c.verified) {
      rep->static_failures -= b - a + 1;
      rep->static_rescued += b - a + 1;
      for (int i = a; i <= b; i++) tr->samples[i].static_ok = true;
      int at = n_iv++;
      while (at > 0 && iv[at - 1].first > a) {
        iv[at] = iv[at - 1];
        at--;
      }
      iv[at] = c;
    } else {
      for (int i = a; i <= b; i++) {
        tr->samples[i].mode = WHAM_TRAJ_QUASI_STATIC;
        tr->samples[i].tau_t = keep[i];
        sample_ff(tr, i);
      }
    }
    a = b + 1;
  }
  /* the mode intervals of the timeline */
  tr->n_intervals = 0;
  {
    int cap = 16, cnt = 0;
    wham_traj_interval *out_iv = wham_malloc((size_t)cap * sizeof *out_iv);
    if (!out_iv) {
      st = WHAM_ERR_NO_MEMORY;
      goto out;
    }
    int dv = 0;
    for (int i = 0; i < n;) {
      int j = i;
      wham_traj_mode m = tr->samples[i].mode;
      const wham_traj_interval *dyn = NULL;
      if (m == WHAM_TRAJ_DYNAMIC) {
        while (dv < n_iv && iv[dv].last < i) dv++;
        if (dv < n_iv) dyn = &iv[dv];
        j = dyn ? dyn->last : i;
      } else {
        while (j + 1 < n && tr->samples[j + 1].mode == m) j++;
      }
      if (cnt == cap) {
        cap *= 2;
        wham_traj_interval *g = wham_malloc((size_t)cap * sizeof *g);
        if (!g) {
          wham_free(out_iv);
          st = WHAM_ERR_NO_MEMORY;
          goto out;
        }
        memcpy(g, out_iv, (size_t)cnt * sizeof *g);
        wham_free(out_iv);
        out_iv = g;
      }
      wham_traj_interval *w = &out_iv[cnt++];
      if (dyn) *w = *dyn;
      else memset(w, 0, sizeof *w);
      w->mode = m;
      w->first = i;
      w->last = j;
      w->t0 = tr->samples[i].t;
      w->t1 = j + 1 < n ? tr->samples[j + 1].t : tr->samples[j].t;
      if (m == WHAM_TRAJ_CAGING) w->tau = tr->samples[i].tau_t;
      i = j + 1;
    }
    tr->intervals = out_iv;
    tr->n_intervals = cnt;
  }
out:
  for (int m = 0; m < 16; m++) wham_sim_destroy(sims[m]);
  wham_dyn_workspace_destroy(ws);
  wham_free(in);
  wham_free(mode);
  wham_free(best_mode);
  wham_free(keep);
  wham_free(iv);
  return st;
}

static void traj_clear(wham_traj *tr) {
  wham_free(tr->samples);
  wham_free(tr->contacts);
  wham_free(tr->segments);
  wham_free(tr->intervals);
  tr->samples = NULL;
  tr->contacts = NULL;
  tr->segments = NULL;
  tr->intervals = NULL;
  tr->n_samples = tr->cap_samples = tr->n_segments = tr->n_intervals = 0;
}

wham_status wham_traj_generate(const wham_scene *s, const wham_subgoal *path, int n,
                               const wham_traj_options *opt, wham_traj **out,
                               wham_traj_report *rep) {
  if (out) *out = NULL;
  if (!s || !path || n < 2 || !out || !rep) return WHAM_ERR_INVALID_ARG;
  memset(rep, 0, sizeof *rep);
  rep->fail_edge = -1;
  wham_traj_options o = opt ? *opt : wham_traj_options_from_scene(s);
  if (!(o.dt > 0.0) || !(o.segment_time > 0.0) || !(o.time_per_rad >= 0.0) || !isfinite(o.tau_margin) ||
      !isfinite(o.tau_caging) || !(o.mu_min >= 0.0) || !(o.mu_max >= o.mu_min) || o.tau_scan < 2 ||
      o.tau_scan > 64 || o.mu_samples < 2 || o.mu_samples > 16 || o.n_lead < 1 || o.n_lead > 8 ||
      !isfinite(o.kp) || !isfinite(o.kd))
    return WHAM_ERR_INVALID_ARG;
  for (int i = 0; i < 3; i++)
    if (!(o.dyn_tol[i] > 0.0)) return WHAM_ERR_INVALID_ARG;
  for (int i = 0; i < o.n_lead; i++)
    if (!(o.lead[i] >= 0.0)) return WHAM_ERR_INVALID_ARG;
  if (!s->finger[0].present || !s->finger[1].present) return WHAM_ERR_INVALID_ARG;
  for (int k = 1; k < n; k++)
    if (path[k].finger < 0 || path[k].finger > 1 || (path[k].direction != 1 && path[k].direction != -1))
      return WHAM_ERR_INVALID_ARG;
  wham_traj *tr = wham_malloc(sizeof *tr);
  if (!tr) return WHAM_ERR_NO_MEMORY;
  memset(tr, 0, sizeof *tr);
  tr->scene = *s;
  tr->opt = o;
  wham_status st = generate_once(tr, path, n, o.assign_fingers, rep);
  if (st == WHAM_OK && rep->outcome == WHAM_TRAJ_NO_TRAJECTORY && o.assign_fingers) {
    traj_clear(tr);
    memset(rep, 0, sizeof *rep);
    rep->fail_edge = -1;
    rep->assignment_fallback = true;
    st = generate_once(tr, path, n, false, rep);
  }
  if (st == WHAM_OK && rep->outcome != WHAM_TRAJ_NO_TRAJECTORY) st = assign_torques(tr, rep);
  if (st != WHAM_OK || rep->outcome == WHAM_TRAJ_NO_TRAJECTORY) {
    traj_clear(tr);
    wham_free(tr);
    return st;
  }
  wham_free(tr->contacts);
  tr->contacts = NULL;
  rep->n_samples = tr->n_samples;
  rep->n_segments = tr->n_segments;
  rep->n_intervals = tr->n_intervals;
  rep->duration = tr->duration;
  if (rep->static_failures > 0 || rep->dyn_unverified > 0) rep->outcome = WHAM_TRAJ_UNVERIFIED;
  *out = tr;
  return WHAM_OK;
}

wham_status wham_traj_generate_from_planner(const wham_scene *s, const wham_planner *p,
                                            const wham_traj_options *opt, wham_traj **out,
                                            wham_traj_report *rep) {
  if (out) *out = NULL;
  if (!s || !p || !out || !rep) return WHAM_ERR_INVALID_ARG;
  int n = 0;
  const int *ids = wham_planner_path(p, &n);
  if (!ids || n < 2) return WHAM_ERR_INFEASIBLE;
  wham_subgoal *path = wham_malloc((size_t)n * sizeof *path);
  if (!path) return WHAM_ERR_NO_MEMORY;
  for (int k = 0; k < n; k++) path[k] = *wham_planner_subgoal(p, ids[k]);
  wham_status st = wham_traj_generate(s, path, n, opt, out, rep);
  wham_free(path);
  return st;
}

void wham_traj_destroy(wham_traj *tr) {
  if (!tr) return;
  traj_clear(tr);
  wham_free(tr);
}

int wham_traj_sample_count(const wham_traj *tr) { return tr ? tr->n_samples : 0; }
int wham_traj_segment_count(const wham_traj *tr) { return tr ? tr->n_segments : 0; }
int wham_traj_interval_count(const wham_traj *tr) { return tr ? tr->n_intervals : 0; }
const wham_traj_sample *wham_traj_sample_at(const wham_traj *tr, int i) {
  return tr && i >= 0 && i < tr->n_samples ? &tr->samples[i] : NULL;
}
const wham_traj_segment *wham_traj_segment_at(const wham_traj *tr, int i) {
  return tr && i >= 0 && i < tr->n_segments ? &tr->segments[i] : NULL;
}
const wham_traj_interval *wham_traj_interval_at(const wham_traj *tr, int i) {
  return tr && i >= 0 && i < tr->n_intervals ? &tr->intervals[i] : NULL;
}
double wham_traj_duration(const wham_traj *tr) { return tr ? tr->duration : 0.0; }
wham_traj_options wham_traj_options_of(const wham_traj *tr) {
  wham_traj_options o;
  if (tr) return tr->opt;
  memset(&o, 0, sizeof o);
  return o;
}

wham_status wham_traj_execute(const wham_traj *tr, const wham_scene *s,
                              const wham_sim_options *sim_opt, double hold_time,
                              wham_traj_trace_fn trace, void *trace_user,
                              wham_traj_exec_report *rep) {
  if (!tr || !s || !rep || !(hold_time >= 0.0) || tr->n_samples <= 0) return WHAM_ERR_INVALID_ARG;
  memset(rep, 0, sizeof *rep);
  rep->first_off = rep->first_off_segment = -1;
  wham_sim_options so = sim_opt ? *sim_opt : wham_sim_options_default(s);
  wham_status st;
  wham_sim *sim = wham_sim_create(s, &so, &st);
  if (!sim) return st;
  double t_end = tr->duration + hold_time;
  long steps = (long)ceil(t_end / so.dt - 1e-9);
  for (long k = 0; k < steps; k++) {
    wham_sim_state cur = wham_sim_get_state(sim);
    int i = sample_index(tr, cur.t);
    if (cur.t <= tr->duration + 1e-12) {
      const wham_config *qp = &tr->samples[i].q;
      double d[3] = {fabs(cur.q.x - qp->x), fabs(cur.q.y - qp->y),
                     fabs(remainder(cur.q.phi - qp->phi, 2.0 * WHAM_PI))};
      bool off = false;
      for (int a = 0; a < 3; a++) {
        if (d[a] > rep->max_dev[a]) rep->max_dev[a] = d[a];
        if (d[a] > s->goal.tolerance[a]) off = true;
      }
      if (off && rep->first_off < 0) {
        rep->first_off = i;
        rep->first_off_segment = tr->samples[i].segment;
        rep->first_off_mode = tr->samples[i].mode;
      }
    }
    wham_traj_command cmd;
    command_at(tr, s, i, cur.q.theta, cur.theta_dot, &cmd);
    if (trace) trace(trace_user, &cur, &tr->samples[i], cmd.tau);
    st = wham_sim_step(sim, cmd.tau);
    rep->steps++;
    if (st != WHAM_OK) {
      rep->plant_failed = true;
      rep->plant_status = st;
      rep->fail_time = cur.t;
      rep->fail_report = wham_sim_last_report(sim);
      break;
    }
  }
  wham_sim_state fin = wham_sim_get_state(sim);
  rep->final = fin.q;
  rep->goal_error[0] = fabs(fin.q.x - s->goal.pose.x);
  rep->goal_error[1] = fabs(fin.q.y - s->goal.pose.y);
  rep->goal_error[2] = fabs(remainder(fin.q.phi - s->goal.pose.phi, 2.0 * WHAM_PI));
  rep->reached = !rep->plant_failed;
  for (int a = 0; a < 3; a++)
    if (rep->goal_error[a] > s->goal.tolerance[a]) rep->reached = false;
  wham_sim_destroy(sim);
  return WHAM_OK;
}
