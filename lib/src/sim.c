/* sim.c: the plant, a Stewart-Trinkle / Anitescu-Potra time stepper.
 *
 * Generalized coordinates s = (x, y, phi, theta_L, theta_R), mass matrix
 * M = diag(m, m, I_O, I_L, I_R) (constant: every body turns about a fixed
 * axis or is free, so there are no velocity-product terms). Every LCP
 * variable z_k is an impulse along a direction K_k in s-space:
 *
 *   p_n  (contact i)  K = W_n,i = (n, (r-c) x n, -J_n,i)
 *   p_f+ (contact i)  K = W_t,i = (t, (r-c) x t, -J_t,i)
 *   p_f- (contact i)  K = -W_t,i
 *   sigma             K = 0
 *   p_lim (limit j)   K = +e_f at a lower limit, -e_f at an upper one
 *
 * so v+ = v* + M^-1 K z with v* = v + h M^-1 u, and the LCP is
 * w = (K^T M^-1 K + F) z + K^T v* + s, where F holds the friction cone rows
 * (+sigma in the two friction rows, mu p_n - p_f+ - p_f- in the sigma row)
 * and s the gap terms (gap/h when open, penetration_factor gap/h when
 * penetrating). */
#include "wham/sim.h"

#include "wham/alloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NDOF 5
#define NMAX (4 * WHAM_MAX_CONTACTS + WHAM_SIM_MAX_LIMITS)

struct wham_sim {
  wham_scene scene;
  wham_sim_options opt;
  wham_sim_state state;
  double minv[NDOF];
  double mass[NDOF];
  double obj_radius, link_radius[2];

  /* this step's contacts and limits */
  wham_contact found[WHAM_MAX_CONTACTS];
  wham_sim_contact out[WHAM_MAX_CONTACTS];
  int n_out;
  wham_sim_report report;

  /* LCP memory */
  wham_lcp_workspace *lcp;
  double K[NMAX * NDOF];   /* column k of K at K[k * NDOF + r] */
  double M[NMAX * NMAX];
  double q[NMAX], z[NMAX], w[NMAX];
  double stab[NMAX];       /* the position terms of the normal and limit rows */
  int basis[NMAX], prev_basis[NMAX];
  uint32_t keys[WHAM_MAX_CONTACTS + WHAM_SIM_MAX_LIMITS];
  uint32_t prev_keys[WHAM_MAX_CONTACTS + WHAM_SIM_MAX_LIMITS];
  int n_keys, n_prev_keys, prev_basis_n;
};

wham_sim_options wham_sim_options_default(const wham_scene *scene) {
  wham_sim_options o;
  o.dt = scene ? scene->plant.dt : 0.001;
  o.margin = 2e-3;
  o.limit_margin = 0.02;
  o.friction = WHAM_SIM_MU_FIXED;
  o.mu = scene ? scene->friction.nominal : 0.0;
  o.seed = scene ? scene->planner.seed : 1;
  o.penetration_factor = 0.2;
  o.curvature = true;
  o.saturate = true;
  o.vel_tol = 1e-6;
  o.impulse_tol = 1e-9;
  o.lcp = wham_lcp_options_default();
  /* at most 4 * WHAM_MAX_CONTACTS + 4 rows: the dense back end, which
   * allocates nothing once the workspace exists */
  o.lcp.backend = WHAM_LCP_BACKEND_DENSE;
  o.lcp_trace = NULL;
  o.lcp_trace_user = NULL;
  return o;
}

/* splitmix64: a counter-based generator, so that a contact's draw depends
 * on the seed and its identity only. */
static uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

static uint32_t contact_key(const wham_contact *c) {
  return ((uint32_t)c->body & 3u) | (((uint32_t)c->body_index & 15u) << 2) |
         (((uint32_t)c->kind & 1u) << 6) | (((uint32_t)c->object_feature & 255u) << 7) |
         (((uint32_t)c->body_feature & 255u) << 15);
}

double wham_sim_contact_mu(const wham_scene *scene, const wham_sim_options *opt, const wham_contact *c) {
  if (!scene || !opt || !c) return NAN;
  if (opt->friction == WHAM_SIM_MU_FIXED) return opt->mu;
  uint64_t r = splitmix64(splitmix64(opt->seed) ^ (uint64_t)contact_key(c));
  double u01 = (double)(r >> 11) * (1.0 / 9007199254740992.0);
  return scene->friction.mu_min + (scene->friction.mu_max - scene->friction.mu_min) * u01;
}

/* One solve of the step's LCP into z, w and basis, then the options' trace. */
static wham_status solve_traced(wham_sim *sim, const wham_lcp *prob, const wham_lcp_options *lo,
                                const int *basis_in, wham_lcp_report *rep) {
  wham_status st = wham_lcp_solve(sim->lcp, prob, lo, basis_in, sim->z, sim->w, sim->basis, rep);
  if (st == WHAM_OK && sim->opt.lcp_trace) sim->opt.lcp_trace(sim->opt.lcp_trace_user, prob, basis_in, rep);
  return st;
}

static bool options_ok(const wham_sim_options *o) {
  return isfinite(o->dt) && o->dt > 0.0 && isfinite(o->margin) && o->margin > 0.0 &&
         isfinite(o->limit_margin) && o->limit_margin > 0.0 && isfinite(o->mu) && o->mu >= 0.0 &&
         (o->curvature == true || o->curvature == false) && isfinite(o->penetration_factor) && o->penetration_factor >= 0.0 &&
         o->penetration_factor <= 1.0 && o->vel_tol >= 0.0 && o->impulse_tol >= 0.0 &&
         (o->friction == WHAM_SIM_MU_FIXED || o->friction == WHAM_SIM_MU_RANDOM);
}

static double max_vertex_norm(const wham_polygon *p, wham_vec2 about) {
  double r = 0.0;
  for (int i = 0; i < p->n; i++) r = fmax(r, wham_norm(wham_sub(p->v[i], about)));
  return r;
}

wham_sim *wham_sim_create(const wham_scene *scene, const wham_sim_options *opt, wham_status *status) {
  wham_status dummy;
  if (!status) status = &dummy;
  if (!scene) {
    *status = WHAM_ERR_INVALID_ARG;
    return NULL;
  }
  wham_sim_options o = opt ? *opt : wham_sim_options_default(scene);
  if (!options_ok(&o) || !(scene->object.mass > 0.0) || !(scene->object.inertia > 0.0)) {
    *status = WHAM_ERR_INVALID_ARG;
    return NULL;
  }
  for (int f = 0; f < 2; f++)
    if (scene->finger[f].present && !(scene->finger[f].inertia > 0.0)) {
      *status = WHAM_ERR_INVALID_ARG;
      return NULL;
    }
  wham_sim *s = wham_calloc(1, sizeof *s);
  if (!s) {
    *status = WHAM_ERR_NO_MEMORY;
    return NULL;
  }
  s->lcp = wham_lcp_workspace_create(NMAX);
  if (!s->lcp) {
    wham_free(s);
    *status = WHAM_ERR_NO_MEMORY;
    return NULL;
  }
  s->scene = *scene;
  s->opt = o;
  s->state.q = wham_scene_initial_config(scene);
  s->mass[0] = s->mass[1] = scene->object.mass;
  s->mass[2] = scene->object.inertia;
  for (int f = 0; f < 2; f++) {
    s->mass[3 + f] = scene->finger[f].present ? scene->finger[f].inertia : 0.0;
    s->link_radius[f] = scene->finger[f].present ? max_vertex_norm(&scene->finger[f].link, wham_v2(0, 0)) : 0.0;
  }
  for (int r = 0; r < NDOF; r++) s->minv[r] = s->mass[r] > 0.0 ? 1.0 / s->mass[r] : 0.0;
  s->obj_radius = max_vertex_norm(&scene->object.polygon, wham_v2(0, 0));
  s->n_prev_keys = -1;
  *status = WHAM_OK;
  return s;
}

void wham_sim_destroy(wham_sim *sim) {
  if (!sim) return;
  wham_lcp_workspace_destroy(sim->lcp);
  wham_free(sim);
}

wham_sim_state wham_sim_get_state(const wham_sim *sim) {
  wham_sim_state z;
  if (!sim) {
    memset(&z, 0, sizeof z);
    return z;
  }
  return sim->state;
}

static bool state_finite(const wham_sim_state *st) {
  double v[] = {st->t, st->q.x, st->q.y, st->q.phi, st->q.theta[0], st->q.theta[1],
                st->x_dot[0], st->x_dot[1], st->x_dot[2], st->theta_dot[0], st->theta_dot[1]};
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
    if (!isfinite(v[i])) return false;
  return true;
}

wham_status wham_sim_set_state(wham_sim *sim, const wham_sim_state *state) {
  if (!sim || !state || !state_finite(state)) return WHAM_ERR_INVALID_ARG;
  sim->state = *state;
  sim->n_prev_keys = -1; /* no warm start across a jump */
  return WHAM_OK;
}

int wham_sim_contacts(const wham_sim *sim, const wham_sim_contact **out) {
  if (!sim) {
    if (out) *out = NULL;
    return 0;
  }
  if (out) *out = sim->out;
  return sim->n_out;
}

wham_sim_report wham_sim_last_report(const wham_sim *sim) {
  wham_sim_report r;
  if (!sim) {
    memset(&r, 0, sizeof r);
    return r;
  }
  return sim->report;
}

double wham_sim_energy(const wham_sim *sim) {
  if (!sim) return NAN;
  const wham_sim_state *st = &sim->state;
  const wham_scene *sc = &sim->scene;
  double v[NDOF] = {st->x_dot[0], st->x_dot[1], st->x_dot[2], st->theta_dot[0], st->theta_dot[1]};
  double e = 0.0;
  for (int r = 0; r < NDOF; r++) e += 0.5 * sim->mass[r] * v[r] * v[r];
  e += sc->object.mass * sc->g_eff * st->q.y;
  for (int f = 0; f < 2; f++) {
    if (!sc->finger[f].present) continue;
    wham_vec2 c = wham_add(sc->finger[f].joint, wham_rotate(st->q.theta[f], sc->finger[f].com));
    e += sc->finger[f].mass * sc->g_eff * c.y;
  }
  return e;
}

static uint64_t fnv_bytes(uint64_t h, const void *p, size_t n) {
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++) {
    h ^= b[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

uint64_t wham_sim_state_hash(const wham_sim *sim) {
  if (!sim) return 0;
  const wham_sim_state *st = &sim->state;
  double v[] = {st->t, st->q.x, st->q.y, st->q.phi, st->q.theta[0], st->q.theta[1],
                st->x_dot[0], st->x_dot[1], st->x_dot[2], st->theta_dot[0], st->theta_dot[1]};
  uint64_t h = 0xcbf29ce484222325ULL;
  h = fnv_bytes(h, &st->tick, sizeof st->tick);
  return fnv_bytes(h, v, sizeof v);
}

/* Where two vertices meet, the contact search reports one contact: the
 * object's vertex against one edge of the body. Alone it lets the body's
 * vertex cut into the object's edge next to that vertex (a finger tip
 * sliding round an object corner), so the plant adds the body's vertex
 * against whichever of the object's two edges at the meeting separates
 * them best (the larger gap). */
static wham_status complete_vertex_vertex(const wham_scene *sc, const wham_config *q,
                                          wham_contact *c, int *count) {
  int n = *count;
  for (int i = 0; i < n; i++) {
    if (!c[i].vertex_vertex || c[i].kind != WHAM_CONTACT_OBJECT_VERTEX) continue;
    const wham_polygon *B = c[i].body == WHAM_BODY_PALM ? &sc->palm[c[i].body_index]
                                                          : &sc->finger[c[i].body == WHAM_BODY_LEFT ? 0 : 1].link;
    const int no = sc->object.polygon.n;
    /* the body vertex at the meeting: the end of the reported edge nearer the object vertex */
    int e = c[i].body_feature, k0 = e, k1 = (e + 1) % B->n;
    wham_pose bp = wham_body_pose(sc, q, c[i].body);
    wham_vec2 p0 = wham_pose_apply(bp, B->v[k0]), p1 = wham_pose_apply(bp, B->v[k1]);
    int k = wham_norm(wham_sub(p0, c[i].point)) <= wham_norm(wham_sub(p1, c[i].point)) ? k0 : k1;
    int j = c[i].object_feature;
    wham_contact best = c[i];
    double best_gap = -INFINITY;
    for (int t = 0; t < 2; t++) {
      wham_contact cand = c[i];
      cand.kind = WHAM_CONTACT_BODY_VERTEX;
      cand.object_feature = t == 0 ? (j + no - 1) % no : j;
      cand.body_feature = k;
      cand.vertex_vertex = true;
      cand = wham_contact_update(sc, q, &cand);
      if (cand.gap > best_gap) {
        best_gap = cand.gap;
        best = cand;
      }
    }
    bool dup = false;
    for (int m = 0; m < *count; m++)
      dup = dup || (c[m].body == best.body && c[m].body_index == best.body_index && c[m].kind == best.kind &&
                    c[m].object_feature == best.object_feature && c[m].body_feature == best.body_feature);
    if (dup) continue;
    if (*count >= WHAM_MAX_CONTACTS) return WHAM_ERR_LIMIT;
    c[(*count)++] = best;
  }
  return WHAM_OK;
}

/* A vertex is reported against every edge whose line it lies within the
 * margin of, on either side, as long as it projects onto the edge. A
 * vertex resting on a face near the face's end also projects onto the end
 * of the adjacent face, and lies behind that face's line by its distance
 * from the corner (up to the margin, 2 mm), though it is outside the
 * polygon or barely inside it: taken as a penetration, that depth would be
 * pushed out at penetration_factor * depth / h, an impulse that grows as
 * the step shrinks and creates energy. A vertex behind an edge's line
 * enters the polygon only through the edge it lies least deep behind (the
 * largest signed distance over the polygon's edges; outside the polygon
 * that edge's line separates them), so such a contact is moved to that
 * edge, or dropped when the vertex already has it. Ties within tol keep
 * the contact as found. */
static int keep_true_penetrations(const wham_scene *sc, const wham_config *q, wham_contact *c, int count,
                                  double tol) {
  wham_polygon world;
  int n = 0;
  for (int i = 0; i < count; i++) {
    wham_contact ci = c[i];
    if (ci.gap < 0.0) {
      if (ci.kind == WHAM_CONTACT_BODY_VERTEX)
        world = wham_object_world(sc, q);
      else if (ci.body == WHAM_BODY_PALM)
        world = sc->palm[ci.body_index];
      else
        world = wham_link_world(sc, q, ci.body == WHAM_BODY_LEFT ? WHAM_LEFT : WHAM_RIGHT);
      const wham_polygon *E = &world;
      int edge = ci.kind == WHAM_CONTACT_BODY_VERTEX ? ci.object_feature : ci.body_feature;
      int best = edge;
      double best_d = ci.gap;
      for (int e = 0; e < E->n; e++) {
        double d = wham_dot(wham_polygon_edge_normal(E, e), wham_sub(ci.point, E->v[e]));
        if (d > best_d) {
          best_d = d;
          best = e;
        }
      }
      if (best != edge && best_d > ci.gap + tol) {
        if (ci.kind == WHAM_CONTACT_BODY_VERTEX)
          ci.object_feature = best;
        else
          ci.body_feature = best;
        ci = wham_contact_update(sc, q, &ci);
      }
    }
    bool dup = false;
    for (int m = 0; m < n && !dup; m++)
      dup = c[m].body == ci.body && c[m].body_index == ci.body_index && c[m].kind == ci.kind &&
            c[m].object_feature == ci.object_feature && c[m].body_feature == ci.body_feature;
    for (int m = i + 1; m < count && !dup; m++)
      dup = c[m].body == ci.body && c[m].body_index == ci.body_index && c[m].kind == ci.kind &&
            c[m].object_feature == ci.object_feature && c[m].body_feature == ci.body_feature;
    if (!dup) c[n++] = ci;
  }
  return n;
}

/* The gap term of a normal or limit row: a gap may close in one step, a
 * penetration is removed by a share per step. */
static double gap_term(double gap, double h, double pf) {
  return gap >= 0.0 ? gap / h : pf * gap / h;
}

wham_status wham_sim_step_dt(wham_sim *sim, const double tau_in[2], double h) {
  if (!sim || !tau_in) return WHAM_ERR_INVALID_ARG;
  if (!(h > 0.0) || !isfinite(h)) return WHAM_ERR_INVALID_ARG;
  if (!isfinite(tau_in[0]) || !isfinite(tau_in[1])) return WHAM_ERR_INVALID_ARG;
  const wham_scene *sc = &sim->scene;
  const wham_sim_options *o = &sim->opt;
  wham_sim_state st = sim->state;
  wham_sim_report *rep = &sim->report;
  memset(rep, 0, sizeof *rep);

  double tau[2];
  for (int f = 0; f < 2; f++) {
    tau[f] = sc->finger[f].present ? tau_in[f] : 0.0;
    if (o->saturate && sc->finger[f].present)
      tau[f] = fmax(-sc->finger[f].torque_limit, fmin(sc->finger[f].torque_limit, tau[f]));
    rep->tau[f] = tau[f];
  }

  /* 1. contacts within a margin wide enough for this step's motion */
  double speed = hypot(st.x_dot[0], st.x_dot[1]) + fabs(st.x_dot[2]) * sim->obj_radius;
  double fspeed = 0.0;
  for (int f = 0; f < 2; f++) fspeed = fmax(fspeed, fabs(st.theta_dot[f]) * sim->link_radius[f]);
  wham_contact_options copt = wham_contact_options_default();
  copt.margin = fmax(o->margin, 1.5 * h * (speed + fspeed));
  /* a vertex may pass the end of an edge within one step (a tip sliding
   * round a corner at speed): at speed, edges count a little past their
   * ends, by the distance a point can travel in the step */
  copt.edge_tol = fmax(copt.edge_tol, 1.5 * h * (speed + fspeed));
  int nc = 0;
  wham_status fst = wham_contacts_find(sc, &st.q, &copt, sim->found, WHAM_MAX_CONTACTS, &nc);
  if (fst != WHAM_OK) return fst;
  fst = complete_vertex_vertex(sc, &st.q, sim->found, &nc);
  if (fst != WHAM_OK) return fst;
  nc = keep_true_penetrations(sc, &st.q, sim->found, nc, 1e-9);

  /* joint limits within their margin */
  int lim_f[WHAM_SIM_MAX_LIMITS], lim_sign[WHAM_SIM_MAX_LIMITS], nl = 0;
  double lim_d[WHAM_SIM_MAX_LIMITS];
  for (int f = 0; f < 2; f++) {
    if (!sc->finger[f].present) continue;
    double lm = fmax(o->limit_margin, 1.5 * h * fabs(st.theta_dot[f]));
    double dlo = st.q.theta[f] - sc->finger[f].limits[0];
    double dhi = sc->finger[f].limits[1] - st.q.theta[f];
    if (dlo < lm) { lim_f[nl] = f; lim_sign[nl] = 1; lim_d[nl] = dlo; nl++; }
    if (dhi < lm) { lim_f[nl] = f; lim_sign[nl] = -1; lim_d[nl] = dhi; nl++; }
  }
  const int N = 4 * nc + nl;
  rep->n_contacts = nc;
  rep->n_limits = nl;

  /* 2. directions K and free velocity v* */
  double Gn[3 * WHAM_MAX_CONTACTS], Gt[3 * WHAM_MAX_CONTACTS];
  double Jn[2 * WHAM_MAX_CONTACTS], Jt[2 * WHAM_MAX_CONTACTS];
  wham_status mst = wham_contact_matrices(sc, &st.q, sim->found, nc, Gn, Gt, Jn, Jt);
  if (mst != WHAM_OK) return mst;
  double gh[2], gO[3];
  wham_scene_gravity_torques(sc, st.q.theta, gh);
  wham_scene_gravity_wrench(sc, gO);
  double u[NDOF] = {gO[0], gO[1], gO[2], tau[0] - gh[0], tau[1] - gh[1]};
  double v0[NDOF] = {st.x_dot[0], st.x_dot[1], st.x_dot[2], st.theta_dot[0], st.theta_dot[1]};
  double vs[NDOF];
  for (int r = 0; r < NDOF; r++) vs[r] = v0[r] + h * sim->minv[r] * u[r];

  double *K = sim->K;
  memset(K, 0, sizeof(double) * (size_t)(N * NDOF));
  double mu[WHAM_MAX_CONTACTS];
  for (int i = 0; i < nc; i++) {
    double *kn = K + (size_t)i * NDOF, *kp = K + (size_t)(nc + i) * NDOF, *km = K + (size_t)(2 * nc + i) * NDOF;
    for (int r = 0; r < 3; r++) {
      kn[r] = Gn[r * nc + i];
      kp[r] = Gt[r * nc + i];
    }
    for (int f = 0; f < 2; f++) {
      kn[3 + f] = -Jn[i * 2 + f];
      kp[3 + f] = -Jt[i * 2 + f];
    }
    for (int r = 0; r < NDOF; r++) km[r] = -kp[r];
    mu[i] = wham_sim_contact_mu(sc, o, &sim->found[i]);
    sim->keys[i] = contact_key(&sim->found[i]);
  }
  for (int j = 0; j < nl; j++) {
    K[(size_t)(4 * nc + j) * NDOF + 3 + lim_f[j]] = (double)lim_sign[j];
    sim->keys[nc + j] = 0x80000000u | (uint32_t)(lim_f[j] * 2 + (lim_sign[j] > 0 ? 0 : 1));
  }
  sim->n_keys = nc + nl;

  /* the LCP: M = K^T M^-1 K + F, q = K^T v* + gap terms */
  double *Mm = sim->M;
  for (int a = 0; a < N; a++) {
    const double *ka = K + (size_t)a * NDOF;
    double qa = 0.0;
    for (int r = 0; r < NDOF; r++) qa += ka[r] * vs[r];
    sim->q[a] = qa;
    for (int b = a; b < N; b++) {
      const double *kb = K + (size_t)b * NDOF;
      double m = 0.0;
      for (int r = 0; r < NDOF; r++) m += ka[r] * sim->minv[r] * kb[r];
      Mm[(size_t)a * N + b] = m;
      Mm[(size_t)b * N + a] = m;
    }
  }
  for (int i = 0; i < nc; i++) {
    Mm[(size_t)(nc + i) * N + 3 * nc + i] += 1.0;
    Mm[(size_t)(2 * nc + i) * N + 3 * nc + i] += 1.0;
    Mm[(size_t)(3 * nc + i) * N + i] += mu[i];
    Mm[(size_t)(3 * nc + i) * N + nc + i] -= 1.0;
    Mm[(size_t)(3 * nc + i) * N + 2 * nc + i] -= 1.0;
    sim->stab[i] = gap_term(sim->found[i].gap, h, o->penetration_factor);
  }
  if (o->curvature) {
    /* the second-order remainder of each gap along the free motion: the
     * linearized row W_n^T v+ + gap/h >= 0 misses how a vertex sliding
     * along a turning edge curves into it; evaluating the constraint at
     * q + h v* and subtracting its linear part restores that term */
    wham_config qp = st.q;
    qp.x += h * vs[0];
    qp.y += h * vs[1];
    qp.phi += h * vs[2];
    qp.theta[0] += h * vs[3];
    qp.theta[1] += h * vs[4];
    for (int i = 0; i < nc; i++) {
      wham_contact cp = wham_contact_update(sc, &qp, &sim->found[i]);
      const double *kn = K + (size_t)i * NDOF;
      double lin = 0.0;
      for (int r = 0; r < NDOF; r++) lin += kn[r] * vs[r];
      double rem = cp.gap - sim->found[i].gap - h * lin;
      if (isfinite(rem)) sim->stab[i] += rem / h;
    }
  }
  for (int j = 0; j < nl; j++) sim->stab[4 * nc + j] = gap_term(lim_d[j], h, o->penetration_factor);
  for (int i = 0; i < nc; i++) sim->q[i] += sim->stab[i];
  for (int j = 0; j < nl; j++) sim->q[4 * nc + j] += sim->stab[4 * nc + j];

  /* A frictionless contact's friction impulses and sigma are zero in every
   * solution (mu p_n - p_f+ - p_f- >= 0 with mu = 0), but their rows make
   * the LCP degenerate (the sigma row is 0 >= 0 at p_f = 0), on which
   * Lemke can end on a ray even for a body at rest. Their rows are
   * replaced by w = z + 1, which gives z = 0 and leaves the other rows as
   * they were. */
  for (int i = 0; i < nc; i++) {
    if (mu[i] != 0.0) continue;
    for (int k = 1; k < 4; k++) {
      int a = k * nc + i;
      for (int b = 0; b < N; b++) {
        Mm[(size_t)a * N + b] = 0.0;
        Mm[(size_t)b * N + a] = 0.0;
      }
      Mm[(size_t)a * N + a] = 1.0;
      sim->q[a] = 1.0;
    }
  }

  /* 3. solve, warm-started when the active set is the same as last step's */
  bool same = sim->n_prev_keys == sim->n_keys && sim->prev_basis_n == N &&
              memcmp(sim->keys, sim->prev_keys, sizeof(uint32_t) * (size_t)sim->n_keys) == 0;
  rep->warm = same && N > 0;
  double vn[WHAM_MAX_CONTACTS], vt[WHAM_MAX_CONTACTS];
  double vnew[NDOF];
  memcpy(vnew, vs, sizeof vnew);
  if (N > 0) {
    wham_lcp prob = {N, 0, Mm, NULL, NULL, NULL, sim->q};
    wham_status lst = solve_traced(sim, &prob, &o->lcp, rep->warm ? sim->prev_basis : NULL, &rep->lcp);
    if (lst != WHAM_OK) return lst;
    if (rep->lcp.outcome != WHAM_LCP_SOLVED) {
      /* The position terms (penetration recovery, curvature) can ask for
       * opening rates no motion meets at once, as in a wedged frictionless
       * grasp. Without them, keeping only the positive gaps, v+ = 0 is
       * feasible and the LCP has an answer (Anitescu and Potra). */
      int pivots = rep->lcp.pivots;
      for (int i = 0; i < nc; i++) {
        sim->q[i] -= sim->stab[i];
        sim->stab[i] = fmax(sim->found[i].gap, 0.0) / h;
        sim->q[i] += sim->stab[i];
      }
      for (int j = 0; j < nl; j++) {
        sim->q[4 * nc + j] -= sim->stab[4 * nc + j];
        sim->stab[4 * nc + j] = fmax(lim_d[j], 0.0) / h;
        sim->q[4 * nc + j] += sim->stab[4 * nc + j];
      }
      lst = solve_traced(sim, &prob, &o->lcp, NULL, &rep->lcp);
      if (lst != WHAM_OK) return lst;
      rep->lcp.pivots += pivots;
      rep->relaxed = true;
      if (rep->lcp.outcome != WHAM_LCP_SOLVED) {
        /* redundant contacts (an edge on an edge seen from both sides) can
         * leave the basis singular or make Lemke stall on ties: a
         * compliance of 1e-10 of the largest diagonal entry on the normal
         * and limit rows separates them */
        double dmax = 0.0;
        for (int a = 0; a < N; a++) dmax = fmax(dmax, Mm[(size_t)a * N + a]);
        for (int i = 0; i < nc; i++) Mm[(size_t)i * N + i] += 1e-10 * dmax;
        for (int j = 0; j < nl; j++) Mm[(size_t)(4 * nc + j) * N + 4 * nc + j] += 1e-10 * dmax;
        pivots = rep->lcp.pivots;
        lst = solve_traced(sim, &prob, &o->lcp, NULL, &rep->lcp);
        if (lst != WHAM_OK) return lst;
        rep->lcp.pivots += pivots;
      }
      if (rep->lcp.outcome != WHAM_LCP_SOLVED && o->lcp.zero_tol < 1e-9) {
        /* a nearly dependent pair of rows (a finger at its joint limit
         * with a contact on its link) can let Lemke pivot on an entry just
         * above its zero tolerance into a basis it cannot factor: a coarser
         * pivot tolerance passes over that entry */
        wham_lcp_options coarse = o->lcp;
        coarse.zero_tol = 1e-9;
        pivots = rep->lcp.pivots;
        lst = solve_traced(sim, &prob, &coarse, NULL, &rep->lcp);
        if (lst != WHAM_OK) return lst;
        rep->lcp.pivots += pivots;
      }
    }
    if (rep->lcp.outcome != WHAM_LCP_SOLVED) return WHAM_ERR_SOLVER;
    for (int k = 0; k < N; k++) {
      const double *kk = K + (size_t)k * NDOF;
      if (sim->z[k] == 0.0) continue;
      for (int r = 0; r < NDOF; r++) vnew[r] += sim->minv[r] * kk[r] * sim->z[k];
    }
  } else {
    rep->lcp.outcome = WHAM_LCP_SOLVED;
  }

  /* 4. semi-implicit Euler */
  wham_sim_state ns = st;
  ns.x_dot[0] = vnew[0];
  ns.x_dot[1] = vnew[1];
  ns.x_dot[2] = vnew[2];
  for (int f = 0; f < 2; f++) ns.theta_dot[f] = sc->finger[f].present ? vnew[3 + f] : 0.0;
  ns.q.x += h * ns.x_dot[0];
  ns.q.y += h * ns.x_dot[1];
  ns.q.phi += h * ns.x_dot[2];
  ns.q.theta[0] += h * ns.theta_dot[0];
  ns.q.theta[1] += h * ns.theta_dot[1];
  ns.t += h;
  ns.tick += 1;
  if (!state_finite(&ns)) return WHAM_ERR_NUMERIC;

  /* commit */
  sim->state = ns;
  for (int j = 0; j < nl; j++) rep->limit_impulse[lim_f[j]] += lim_sign[j] * sim->z[4 * nc + j];
  for (int i = 0; i < nc; i++) {
    const double *kn = K + (size_t)i * NDOF, *kp = K + (size_t)(nc + i) * NDOF;
    vn[i] = vt[i] = 0.0;
    for (int r = 0; r < NDOF; r++) {
      vn[i] += kn[r] * vnew[r];
      vt[i] += kp[r] * vnew[r];
    }
    wham_sim_contact *c = &sim->out[i];
    c->contact = sim->found[i];
    c->mu = mu[i];
    c->p_n = sim->z[i];
    c->p_t = sim->z[nc + i] - sim->z[2 * nc + i];
    c->v_n = vn[i];
    c->v_t = vt[i];
    double open = vn[i] + sim->stab[i];
    c->mode = wham_contact_mode_classify(c->p_n, open, vt[i], o->impulse_tol, o->vel_tol);
  }
  sim->n_out = nc;
  memcpy(sim->prev_keys, sim->keys, sizeof(uint32_t) * (size_t)sim->n_keys);
  sim->n_prev_keys = sim->n_keys;
  memcpy(sim->prev_basis, sim->basis, sizeof(int) * (size_t)N);
  sim->prev_basis_n = N;
  return WHAM_OK;
}

wham_status wham_sim_step(wham_sim *sim, const double tau[2]) {
  if (!sim) return WHAM_ERR_INVALID_ARG;
  return wham_sim_step_dt(sim, tau, sim->opt.dt);
}
