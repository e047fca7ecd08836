/* dynamics.c: one step of eqs. (9)-(14) as the mixed LCP (13)-(14).
 *
 * The unknowns are v = (x', y', phi', theta_T') (free), and p_n, p_f+,
 * p_f-, sigma (complementary). With n contacts the blocks of (13) are
 *
 *   A = -M                      (nf x nf)
 *   C = [W_n  W_t  -W_t  0]     (nf x 4n)
 *   D = C^T                     (the sigma rows of D are zero, as in C)
 *   B = [0 0 0 0; 0 0 0 I; 0 0 0 I; U -I -I 0]
 *   a = M v^l + h u,  b = (-J_nV theta_V' + gap_factor gap/h, -J_tV theta_V',
 *                          +J_tV theta_V', 0)
 *
 * so that row block 2 is v_n = W_n^T v - J_nV theta_V' >= 0 (10), blocks 3-4
 * are +-v_t + sigma >= 0 (11) and block 5 is mu p_n - p_f+ - p_f- >= 0 (12).
 * Signs are those of dynamics.h. Since A = -M is diagonal and invertible,
 * the step by default eliminates v (a Schur complement on the free block):
 * u = M^-1 (C z + a) leaves the pure LCP (D M^-1 C + B, D M^-1 a + b) of
 * size 4n, which Lemke solves in fewer and cheaper pivots than the mixed
 * form; options.eliminate = false hands (13) to the mixed solver as it
 * stands. Both give the same answer (tests/test_dynamics.c). Everything
 * lives in the workspace, so a step allocates nothing. */
#include "wham/dynamics.h"

#include "wham/alloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NF_MAX 4
#define NC_MAX (4 * WHAM_DYN_MAX_CONTACTS)

struct wham_dyn_workspace {
  wham_lcp_workspace *lcp;
  double A[NF_MAX * NF_MAX];
  double C[NF_MAX * NC_MAX];
  double D[NC_MAX * NF_MAX];
  double B[NC_MAX * NC_MAX];
  double a[NF_MAX];
  double b[NC_MAX];
  double u[NF_MAX];
  double Mr[NC_MAX * NC_MAX]; /* the pure LCP after eliminating v */
  double qr[NC_MAX];
  double z[NC_MAX];
  double w[NC_MAX];
  /* W_n, W_t (nf x n, row-major) and the prescribed parts of v_n, v_t */
  double Wn[NF_MAX * WHAM_DYN_MAX_CONTACTS];
  double Wt[NF_MAX * WHAM_DYN_MAX_CONTACTS];
  double vn0[WHAM_DYN_MAX_CONTACTS];
  double vt0[WHAM_DYN_MAX_CONTACTS];
  /* (13) as one mixed LCP, assembled only for a trace of the mixed form */
  double Mf[(NF_MAX + NC_MAX) * (NF_MAX + NC_MAX)];
  double qf[NF_MAX + NC_MAX];
  int nf, n;
};

const char *wham_contact_mode_name(wham_contact_mode m) {
  switch (m) {
    case WHAM_MODE_SLIDING_POS: return "sliding+";
    case WHAM_MODE_SLIDING_NEG: return "sliding-";
    case WHAM_MODE_ROLLING: return "rolling";
    case WHAM_MODE_BREAKING: return "breaking";
  }
  return "unknown";
}

wham_contact_mode wham_contact_mode_classify(double p_n, double v_n, double v_t,
                                             double impulse_tol, double vel_tol) {
  if (p_n <= impulse_tol && v_n > vel_tol) return WHAM_MODE_BREAKING;
  if (v_t > vel_tol) return WHAM_MODE_SLIDING_POS;
  if (v_t < -vel_tol) return WHAM_MODE_SLIDING_NEG;
  return WHAM_MODE_ROLLING;
}

wham_dyn_options wham_dyn_options_default(void) {
  wham_dyn_options o;
  o.vel_tol = 1e-6;
  o.impulse_tol = 1e-9;
  o.gap_factor = 0.0;
  o.eliminate = true;
  o.lcp = wham_lcp_options_default();
  o.trace = NULL;
  o.trace_user = NULL;
  return o;
}

/* The mixed LCP (13) of m as one matrix [A C; D B] and vector [a; b]. */
static wham_lcp assemble_mixed(wham_dyn_workspace *ws, const wham_mlcp *m) {
  int nf = m->nf, nc = m->n, N = nf + nc;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double v;
      if (i < nf) v = j < nf ? m->A[i * nf + j] : m->C[i * nc + (j - nf)];
      else v = j < nf ? m->D[(i - nf) * nf + j] : m->B[(i - nf) * nc + (j - nf)];
      ws->Mf[(size_t)i * N + j] = v;
    }
  for (int i = 0; i < nf; i++) ws->qf[i] = m->a[i];
  for (int i = 0; i < nc; i++) ws->qf[nf + i] = m->b[i];
  wham_lcp lp = {nc, nf, ws->Mf, NULL, NULL, NULL, ws->qf};
  return lp;
}

wham_dyn_workspace *wham_dyn_workspace_create(void) {
  wham_dyn_workspace *ws = wham_calloc(1, sizeof *ws);
  if (!ws) return NULL;
  ws->lcp = wham_lcp_workspace_create(NF_MAX + NC_MAX);
  if (!ws->lcp) {
    wham_free(ws);
    return NULL;
  }
  return ws;
}

void wham_dyn_workspace_destroy(wham_dyn_workspace *ws) {
  if (!ws) return;
  wham_lcp_workspace_destroy(ws->lcp);
  wham_free(ws);
}

static bool finite_all(const double *v, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return false;
  return true;
}

static wham_status check_problem(const wham_dyn_problem *p) {
  if (!p || !p->scene) return WHAM_ERR_INVALID_ARG;
  if (p->n < 0 || p->n > WHAM_DYN_MAX_CONTACTS) return WHAM_ERR_INVALID_ARG;
  if (p->n > 0 && (!p->contacts || !p->mu)) return WHAM_ERR_INVALID_ARG;
  if (!(p->h > 0.0) || !isfinite(p->h)) return WHAM_ERR_INVALID_ARG;
  if (p->torque_finger != -1 && p->torque_finger != WHAM_LEFT && p->torque_finger != WHAM_RIGHT)
    return WHAM_ERR_INVALID_ARG;
  if (p->torque_finger >= 0 && !p->scene->finger[p->torque_finger].present) return WHAM_ERR_INVALID_ARG;
  if (p->torque_finger >= 0 && !isfinite(p->tau_T)) return WHAM_ERR_INVALID_ARG;
  if (!finite_all(p->x_dot, 3) || !finite_all(p->theta_dot, 2)) return WHAM_ERR_INVALID_ARG;
  double qv[5] = {p->q.x, p->q.y, p->q.phi, p->q.theta[0], p->q.theta[1]};
  if (!finite_all(qv, 5)) return WHAM_ERR_INVALID_ARG;
  for (int i = 0; i < p->n; i++) {
    if (!(p->mu[i] >= 0.0) || !isfinite(p->mu[i])) return WHAM_ERR_INVALID_ARG;
    if (p->contacts[i].body != WHAM_BODY_PALM) {
      int f = p->contacts[i].body == WHAM_BODY_LEFT ? WHAM_LEFT : WHAM_RIGHT;
      if (!p->scene->finger[f].present) return WHAM_ERR_INVALID_ARG;
    }
  }
  return WHAM_OK;
}

wham_status wham_dyn_build(wham_dyn_workspace *ws, const wham_dyn_problem *p, wham_mlcp *out) {
  if (!ws || !out) return WHAM_ERR_INVALID_ARG;
  wham_status st = check_problem(p);
  if (st != WHAM_OK) return st;
  const wham_scene *s = p->scene;
  const int n = p->n, T = p->torque_finger, nf = T >= 0 ? 4 : 3, nc = 4 * n;
  ws->nf = nf;
  ws->n = n;

  double Gn[3 * WHAM_DYN_MAX_CONTACTS], Gt[3 * WHAM_DYN_MAX_CONTACTS];
  double Jn[2 * WHAM_DYN_MAX_CONTACTS], Jt[2 * WHAM_DYN_MAX_CONTACTS];
  st = wham_contact_matrices(s, &p->q, p->contacts, n, Gn, Gt, Jn, Jt);
  if (st != WHAM_OK) return st;

  /* W_n = [G_n; -J_nT], W_t = [G_t; -J_tT]; the prescribed joints' share */
  for (int i = 0; i < n; i++) {
    for (int r = 0; r < 3; r++) {
      ws->Wn[r * n + i] = Gn[r * n + i];
      ws->Wt[r * n + i] = Gt[r * n + i];
    }
    if (T >= 0) {
      ws->Wn[3 * n + i] = -Jn[i * 2 + T];
      ws->Wt[3 * n + i] = -Jt[i * 2 + T];
    }
    double vn0 = 0.0, vt0 = 0.0;
    for (int f = 0; f < 2; f++) {
      if (f == T) continue;
      vn0 -= Jn[i * 2 + f] * p->theta_dot[f];
      vt0 -= Jt[i * 2 + f] * p->theta_dot[f];
    }
    ws->vn0[i] = vn0;
    ws->vt0[i] = vt0;
  }

  /* inertia and applied forces */
  double Mdiag[NF_MAX] = {s->object.mass, s->object.mass, s->object.inertia, 0.0};
  double gO[3];
  wham_scene_gravity_wrench(s, gO);
  double uvec[NF_MAX] = {gO[0], gO[1], gO[2], 0.0};
  double vl[NF_MAX] = {p->x_dot[0], p->x_dot[1], p->x_dot[2], 0.0};
  if (T >= 0) {
    double gh[2];
    wham_scene_gravity_torques(s, p->q.theta, gh);
    Mdiag[3] = s->finger[T].inertia;
    uvec[3] = p->tau_T - gh[T];
    vl[3] = p->theta_dot[T];
  }

  memset(ws->A, 0, sizeof(double) * (size_t)(nf * nf));
  memset(ws->C, 0, sizeof(double) * (size_t)(nf * nc));
  memset(ws->D, 0, sizeof(double) * (size_t)(nc * nf));
  memset(ws->B, 0, sizeof(double) * (size_t)(nc * nc));
  for (int r = 0; r < nf; r++) {
    ws->A[r * nf + r] = -Mdiag[r];
    ws->a[r] = Mdiag[r] * vl[r] + p->h * uvec[r];
    for (int i = 0; i < n; i++) {
      ws->C[r * nc + i] = ws->Wn[r * n + i];
      ws->C[r * nc + n + i] = ws->Wt[r * n + i];
      ws->C[r * nc + 2 * n + i] = -ws->Wt[r * n + i];
    }
  }
  for (int k = 0; k < nc; k++)
    for (int r = 0; r < nf; r++) ws->D[k * nf + r] = ws->C[r * nc + k];
  for (int i = 0; i < n; i++) {
    ws->B[(n + i) * nc + 3 * n + i] = 1.0;       /* +v_t + sigma */
    ws->B[(2 * n + i) * nc + 3 * n + i] = 1.0;   /* -v_t + sigma */
    ws->B[(3 * n + i) * nc + i] = p->mu[i];      /* mu p_n */
    ws->B[(3 * n + i) * nc + n + i] = -1.0;      /* - p_f+ */
    ws->B[(3 * n + i) * nc + 2 * n + i] = -1.0;  /* - p_f- */
    ws->b[i] = ws->vn0[i];
    ws->b[n + i] = ws->vt0[i];
    ws->b[2 * n + i] = -ws->vt0[i];
    ws->b[3 * n + i] = 0.0;
  }
  out->nf = nf;
  out->n = nc;
  out->A = ws->A;
  out->C = ws->C;
  out->D = ws->D;
  out->B = ws->B;
  out->a = ws->a;
  out->b = ws->b;
  return WHAM_OK;
}

wham_status wham_dyn_step(wham_dyn_workspace *ws, const wham_dyn_problem *p,
                          const wham_dyn_options *opt, int *basis, wham_dyn_result *res) {
  if (!ws || !res) return WHAM_ERR_INVALID_ARG;
  wham_dyn_options o = opt ? *opt : wham_dyn_options_default();
  if (!isfinite(o.gap_factor) || !(o.vel_tol >= 0.0) || !(o.impulse_tol >= 0.0))
    return WHAM_ERR_INVALID_ARG;
  wham_mlcp m;
  wham_status st = wham_dyn_build(ws, p, &m);
  if (st != WHAM_OK) return st;
  const int n = p->n, nf = ws->nf, T = p->torque_finger;
  if (o.gap_factor != 0.0)
    for (int i = 0; i < n; i++) ws->b[i] += o.gap_factor * p->contacts[i].gap / p->h;

  memset(res, 0, sizeof *res);
  res->n = n;
  int offered[NC_MAX]; /* the basis given, for the trace (the solve overwrites it) */
  if (o.eliminate) {
    /* A = -M is diagonal: u = M^-1 (C z + a), so w = (D M^-1 C + B) z + D M^-1 a + b */
    const int nc = m.n;
    double minv[NF_MAX];
    for (int r = 0; r < nf; r++) minv[r] = -1.0 / m.A[r * nf + r];
    for (int k = 0; k < nc; k++) {
      double qk = m.b[k];
      for (int r = 0; r < nf; r++) qk += m.D[k * nf + r] * minv[r] * m.a[r];
      ws->qr[k] = qk;
      for (int j = 0; j < nc; j++) {
        double v = m.B[k * nc + j];
        for (int r = 0; r < nf; r++) v += m.D[k * nf + r] * minv[r] * m.C[r * nc + j];
        ws->Mr[k * nc + j] = v;
      }
    }
    wham_lcp lp = {nc, 0, ws->Mr, NULL, NULL, NULL, ws->qr};
    if (o.trace && basis) memcpy(offered, basis, sizeof *offered * (size_t)nc);
    st = wham_lcp_solve(ws->lcp, &lp, &o.lcp, basis, ws->z, ws->w, basis, &res->lcp);
    if (st != WHAM_OK) return st;
    if (o.trace) o.trace(o.trace_user, &lp, basis ? offered : NULL, &res->lcp);
    if (res->lcp.outcome != WHAM_LCP_SOLVED) return WHAM_ERR_SOLVER;
    for (int r = 0; r < nf; r++) {
      double v = m.a[r];
      for (int j = 0; j < nc; j++) v += m.C[r * nc + j] * ws->z[j];
      ws->u[r] = minv[r] * v;
    }
  } else {
    if (o.trace && basis) memcpy(offered, basis, sizeof *offered * (size_t)m.n);
    st = wham_mlcp_solve(ws->lcp, &m, &o.lcp, basis, ws->u, ws->z, ws->w, basis, &res->lcp);
    if (st != WHAM_OK) return st;
    if (o.trace) {
      wham_lcp lp = assemble_mixed(ws, &m);
      o.trace(o.trace_user, &lp, basis ? offered : NULL, &res->lcp);
    }
    if (res->lcp.outcome != WHAM_LCP_SOLVED) return WHAM_ERR_SOLVER;
  }

  for (int r = 0; r < 3; r++) res->x_dot[r] = ws->u[r];
  res->theta_dot[0] = p->theta_dot[0];
  res->theta_dot[1] = p->theta_dot[1];
  if (T >= 0) res->theta_dot[T] = ws->u[3];
  res->all_sliding = n > 0;
  for (int i = 0; i < n; i++) {
    res->p_n[i] = ws->z[i];
    res->p_f[i] = ws->z[n + i];
    res->p_f[n + i] = ws->z[2 * n + i];
    res->sigma[i] = ws->z[3 * n + i];
    double vn = ws->vn0[i], vt = ws->vt0[i];
    for (int r = 0; r < nf; r++) {
      vn += ws->Wn[r * n + i] * ws->u[r];
      vt += ws->Wt[r * n + i] * ws->u[r];
    }
    res->v_n[i] = vn;
    res->v_t[i] = vt;
    res->mode[i] = wham_contact_mode_classify(res->p_n[i], vn, vt, o.impulse_tol, o.vel_tol);
    if (res->mode[i] != WHAM_MODE_SLIDING_POS && res->mode[i] != WHAM_MODE_SLIDING_NEG)
      res->all_sliding = false;
  }
  return WHAM_OK;
}
