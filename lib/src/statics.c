/* statics.c: the quasi-static model of Sec. II and III-B.1 (Yashima &
 * Yamawaki) on the contact matrices.
 *
 * Forward kinematics (eq. 4) is one 4 x 4 solve. The equilibrium (eq. 5) of
 * the object and the torque finger is four linear equations in the n normal
 * forces and tau_T, written with the equilibrium matrix M (4 x n) whose
 * column i is (G_n[:,i] - mu_i xi_i G_t[:,i]; J_n[i,T] - mu_i xi_i J_t[i,T]):
 *
 *     M f = r(tau) = (-g_O; tau - g_T),   f >= f_min,   |tau| <= tau_limit.
 *
 * The set of (f, tau) is a polyhedron, so the set of tau is an interval; its
 * ends are the two linear programs min tau and max tau (eq. 7). For n = 4
 * and M nonsingular, f = a + tau b with a = M^-1 (-g_O; -g_T) and
 * b = M^-1 e_4, and every bound f_i >= f_min is a half-line in tau: the range
 * is the intersection of four half-lines with [-tau_limit, tau_limit]. For
 * any n the two programs go to NLopt (nlopt_qp.c). */
#include "wham/statics.h"

#include <math.h>
#include <string.h>

#include "linalg.h"
#include "nlopt_qp.h"
#include "wham/contact.h"
#include "wham/scene.h"

#define NMAX WHAM_STATICS_MAX_CONTACTS

wham_statics_options wham_statics_options_default(void) {
  wham_statics_options o;
  o.rcond_min = 1e-10;
  o.jnv_tol = 1e-12;
  o.slide_tol_abs = 1e-12;
  o.slide_tol_rel = 1e-9;
  o.feas_tol = 1e-9;
  o.nlopt_xtol_rel = 1e-13;
  o.nlopt_maxeval = 500;
  return o;
}

static bool all_finite(const double *a, int k) {
  for (int i = 0; i < k; i++)
    if (!isfinite(a[i])) return false;
  return true;
}

wham_status wham_statics_problem_init(wham_statics_problem *p, int n, const double *Gn,
                                      const double *Gt, const double *Jn, const double *Jt,
                                      const double g_O[3], const double g_h[2], int vel_finger,
                                      double tau_limit, double f_min) {
  if (!p) return WHAM_ERR_INVALID_ARG;
  memset(p, 0, sizeof *p);
  if (n < 1 || n > NMAX || !Gn || !Gt || !Jn || !Jt || !g_O || !g_h) return WHAM_ERR_INVALID_ARG;
  if (vel_finger != WHAM_LEFT && vel_finger != WHAM_RIGHT) return WHAM_ERR_INVALID_ARG;
  if (!(tau_limit > 0.0) || !isfinite(tau_limit) || !(f_min > 0.0) || !isfinite(f_min))
    return WHAM_ERR_INVALID_ARG;
  if (!all_finite(Gn, 3 * n) || !all_finite(Gt, 3 * n) || !all_finite(Jn, 2 * n) ||
      !all_finite(Jt, 2 * n) || !all_finite(g_O, 3) || !all_finite(g_h, 2))
    return WHAM_ERR_INVALID_ARG;
  p->n = n;
  memcpy(p->Gn, Gn, sizeof(double) * 3 * n);
  memcpy(p->Gt, Gt, sizeof(double) * 3 * n);
  memcpy(p->Jn, Jn, sizeof(double) * 2 * n);
  memcpy(p->Jt, Jt, sizeof(double) * 2 * n);
  memcpy(p->g_O, g_O, sizeof(double) * 3);
  memcpy(p->g_h, g_h, sizeof(double) * 2);
  p->vel_finger = vel_finger;
  p->tau_limit = tau_limit;
  p->f_min = f_min;
  return WHAM_OK;
}

int wham_statics_torque_finger(const wham_statics_problem *p) { return 1 - p->vel_finger; }

/* The checks every entry point makes on a problem it is handed. */
static bool problem_ok(const wham_statics_problem *p) {
  if (!p || p->n < 1 || p->n > NMAX) return false;
  if (p->vel_finger != WHAM_LEFT && p->vel_finger != WHAM_RIGHT) return false;
  if (!(p->tau_limit > 0.0) || !isfinite(p->tau_limit) || !(p->f_min > 0.0) || !isfinite(p->f_min))
    return false;
  for (int i = 0; i < p->n; i++)
    if (p->xi[i] < -1 || p->xi[i] > 1) return false;
  return true;
}

static bool mu_ok(const double *mu, int n) {
  if (!mu) return false;
  for (int i = 0; i < n; i++)
    if (!(mu[i] >= 0.0) || !isfinite(mu[i])) return false;
  return true;
}

/* ---- forward kinematics ------------------------------------------------ */

wham_status wham_statics_sliding(const wham_statics_problem *p, const double x_dot[3],
                                 const double theta_dot[2], const wham_statics_options *opt,
                                 double *v_t, int *xi) {
  if (!problem_ok(p) || !x_dot || !theta_dot || !v_t) return WHAM_ERR_INVALID_ARG;
  if (!all_finite(x_dot, 3) || !all_finite(theta_dot, 2)) return WHAM_ERR_INVALID_ARG;
  wham_statics_options o = opt ? *opt : wham_statics_options_default();
  int n = p->n;
  double vmax = 0.0;
  for (int i = 0; i < n; i++) {
    double v = 0.0;
    for (int r = 0; r < 3; r++) v += p->Gt[r * n + i] * x_dot[r];
    v -= p->Jt[i * 2 + 0] * theta_dot[0] + p->Jt[i * 2 + 1] * theta_dot[1];
    v_t[i] = v;
    if (fabs(v) > vmax) vmax = fabs(v);
  }
  if (xi) {
    double band = o.slide_tol_abs + o.slide_tol_rel * vmax;
    for (int i = 0; i < n; i++) xi[i] = fabs(v_t[i]) <= band ? 0 : (v_t[i] > 0.0 ? 1 : -1);
  }
  return WHAM_OK;
}

wham_status wham_statics_fk(const wham_statics_problem *p, double theta_v_dot,
                            const wham_statics_options *opt, wham_statics_fk_result *out) {
  if (!problem_ok(p) || !out || !isfinite(theta_v_dot) || p->n != 4) return WHAM_ERR_INVALID_ARG;
  wham_statics_options o = opt ? *opt : wham_statics_options_default();
  memset(out, 0, sizeof *out);
  const int n = 4, V = p->vel_finger, T = 1 - V;
  double A[16], b[4], x[4], amax = 0.0, jmax = 0.0;
  for (int i = 0; i < n; i++) {
    for (int r = 0; r < 3; r++) A[i * 4 + r] = p->Gn[r * n + i];
    A[i * 4 + 3] = -p->Jn[i * 2 + T];
    b[i] = p->Jn[i * 2 + V] * theta_v_dot;
    for (int k = 0; k < 4; k++)
      if (fabs(A[i * 4 + k]) > amax) amax = fabs(A[i * 4 + k]);
    if (fabs(p->Jn[i * 2 + V]) > jmax) jmax = fabs(p->Jn[i * 2 + V]);
  }
  double rc = 0.0;
  wham_status st = wham_linalg_solve(4, A, b, x, o.rcond_min, &rc);
  out->rcond = rc;
  if (st != WHAM_OK) return st;
  if (!(jmax > o.jnv_tol * amax)) return WHAM_ERR_SINGULAR;
  for (int r = 0; r < 3; r++) out->object_velocity[r] = x[r];
  out->torque_finger_velocity = x[3];
  out->joint_velocity[V] = theta_v_dot;
  out->joint_velocity[T] = x[3];
  return wham_statics_sliding(p, out->object_velocity, out->joint_velocity, &o,
                              out->sliding_velocity, out->xi);
}

/* ---- equilibrium ------------------------------------------------------- */

/* The equilibrium matrix M (4 x n, row-major M[r * n + i]) at coefficients mu. */
static void equilibrium_matrix(const wham_statics_problem *p, const double *mu, double *M) {
  const int n = p->n, T = 1 - p->vel_finger;
  for (int i = 0; i < n; i++) {
    double k = mu[i] * (double)p->xi[i];
    for (int r = 0; r < 3; r++) M[r * n + i] = p->Gn[r * n + i] - k * p->Gt[r * n + i];
    M[3 * n + i] = p->Jn[i * 2 + T] - k * p->Jt[i * 2 + T];
  }
}

static double g_torque(const wham_statics_problem *p) { return p->g_h[1 - p->vel_finger]; }

static double residual_m(const wham_statics_problem *p, const double *M, const double *f,
                         double tau) {
  const int n = p->n;
  double rhs[4] = {-p->g_O[0], -p->g_O[1], -p->g_O[2], tau - g_torque(p)};
  double worst = 0.0;
  for (int r = 0; r < 4; r++) {
    double s = -rhs[r];
    for (int i = 0; i < n; i++) s += M[r * n + i] * f[i];
    if (!(fabs(s) <= worst)) worst = fabs(s);
  }
  return worst;
}

double wham_statics_velocity_torque(const wham_statics_problem *p, const double *mu,
                                    const double *f) {
  if (!problem_ok(p) || !mu_ok(mu, p ? p->n : 0) || !f) return NAN;
  const int V = p->vel_finger;
  double t = p->g_h[V];
  for (int i = 0; i < p->n; i++) t += (p->Jn[i * 2 + V] - mu[i] * (double)p->xi[i] * p->Jt[i * 2 + V]) * f[i];
  return t;
}

double wham_statics_residual(const wham_statics_problem *p, const double *mu, const double *f,
                             double tau) {
  if (!problem_ok(p) || !mu_ok(mu, p ? p->n : 0) || !f) return NAN;
  double M[4 * NMAX];
  equilibrium_matrix(p, mu, M);
  return residual_m(p, M, f, tau);
}

/* Scale of the right-hand side, for relative tolerances. */
static double rhs_scale(const wham_statics_problem *p) {
  double s = p->tau_limit;
  for (int r = 0; r < 3; r++)
    if (fabs(p->g_O[r]) > s) s = fabs(p->g_O[r]);
  if (fabs(g_torque(p)) > s) s = fabs(g_torque(p));
  return 1.0 + s;
}

/* M is square (n = 4): the affine map tau -> f = a + tau b. */
static wham_status affine_forces(const wham_statics_problem *p, const double *M, double rcond_min,
                                 double a[4], double b[4], double *rcond) {
  double r0[4] = {-p->g_O[0], -p->g_O[1], -p->g_O[2], -g_torque(p)};
  double e4[4] = {0.0, 0.0, 0.0, 1.0};
  wham_status st = wham_linalg_solve(4, M, r0, a, rcond_min, rcond);
  if (st != WHAM_OK) return st;
  return wham_linalg_solve(4, M, e4, b, rcond_min, NULL);
}

static wham_torque_range range_empty(void) {
  wham_torque_range r = {true, 0.0, 0.0};
  return r;
}

static wham_torque_range range_make(double lo, double hi) {
  if (!(lo <= hi)) return range_empty();
  wham_torque_range r = {false, lo, hi};
  return r;
}

wham_torque_range wham_torque_range_intersect(wham_torque_range a, wham_torque_range b) {
  if (a.empty || b.empty) return range_empty();
  return range_make(a.lo > b.lo ? a.lo : b.lo, a.hi < b.hi ? a.hi : b.hi);
}

/* n = 3: eq. (5) is four equations in (f_1, f_2, f_3, tau), so the range
 * is the single solution when it satisfies the bounds, else empty. */
static wham_status range_point(const wham_statics_problem *p, const double *M, double rcond_min,
                               wham_statics_range_report *rep) {
  double A[16], x[4];
  double r0[4] = {-p->g_O[0], -p->g_O[1], -p->g_O[2], -g_torque(p)};
  for (int r = 0; r < 4; r++) {
    for (int i = 0; i < 3; i++) A[r * 4 + i] = M[r * 3 + i];
    A[r * 4 + 3] = r == 3 ? -1.0 : 0.0;
  }
  wham_status st = wham_linalg_solve(4, A, r0, x, rcond_min, &rep->rcond);
  if (st != WHAM_OK) return st;
  rep->method = WHAM_STATICS_CLOSED_FORM;
  rep->residual = 0.0;
  bool ok = fabs(x[3]) <= p->tau_limit;
  for (int i = 0; i < 3; i++) ok = ok && x[i] >= p->f_min;
  rep->range = ok ? range_make(x[3], x[3]) : range_empty();
  if (ok) {
    memcpy(rep->f_lo, x, sizeof(double) * 3);
    memcpy(rep->f_hi, x, sizeof(double) * 3);
    rep->residual = residual_m(p, M, x, x[3]);
  }
  return WHAM_OK;
}

static wham_status range_closed(const wham_statics_problem *p, const double *M, double rcond_min,
                                wham_statics_range_report *rep) {
  if (p->n == 3) return range_point(p, M, rcond_min, rep);
  double a[4], b[4];
  wham_status st = affine_forces(p, M, rcond_min, a, b, &rep->rcond);
  if (st != WHAM_OK) return st;
  double lo = -p->tau_limit, hi = p->tau_limit;
  bool empty = false;
  for (int i = 0; i < 4; i++) {
    /* a_i + tau b_i >= f_min */
    double slack = p->f_min - a[i];
    if (b[i] > 0.0) {
      double t = slack / b[i];
      if (t > lo) lo = t;
    } else if (b[i] < 0.0) {
      double t = slack / b[i];
      if (t < hi) hi = t;
    } else if (slack > 0.0) {
      empty = true;
    }
  }
  rep->method = WHAM_STATICS_CLOSED_FORM;
  rep->range = empty ? range_empty() : range_make(lo, hi);
  rep->residual = 0.0;
  if (!rep->range.empty) {
    for (int i = 0; i < 4; i++) {
      rep->f_lo[i] = a[i] + rep->range.lo * b[i];
      rep->f_hi[i] = a[i] + rep->range.hi * b[i];
    }
    double r1 = residual_m(p, M, rep->f_lo, rep->range.lo);
    double r2 = residual_m(p, M, rep->f_hi, rep->range.hi);
    rep->residual = r1 > r2 ? r1 : r2;
  }
  return WHAM_OK;
}

/* Does (f, tau) satisfy eqs. (5), (6) and the torque limit within tol? */
static bool feasible(const wham_statics_problem *p, const double *M, const double *f, double tau,
                     double tol) {
  if (!(residual_m(p, M, f, tau) <= tol)) return false;
  for (int i = 0; i < p->n; i++)
    if (!(f[i] >= p->f_min - tol)) return false;
  return fabs(tau) <= p->tau_limit + tol;
}

/* KKT test of an LP answer x of  min c^T x  s.t.  A x = b,  lb <= x <= ub
 * (A is 4 x N): with the bounds that x meets taken as active, c restricted
 * to the free variables must be A_F^T y for some y, and the reduced costs
 * c - A^T y must point out of the active bounds. SLSQP on a linear program
 * can stop short (its quasi-Newton model of a zero Hessian degenerates);
 * this certificate tells a finished answer from one to restart. A
 * degenerate vertex (fewer than 4 free variables) may fail the test
 * spuriously; that costs restarts, not a wrong answer. */
static bool lp_optimal(int N, const double *A, const double *c, const double *lb,
                       const double *ub, const double *x) {
  double AT[(NMAX + 1) * 4], cf[NMAX + 1], y[4];
  int state[NMAX + 1], nf = 0;
  for (int j = 0; j < N; j++) {
    double atol = 1e-9 * (1.0 + fabs(x[j]));
    state[j] = x[j] - lb[j] <= atol ? -1 : (ub[j] - x[j] <= atol ? 1 : 0);
    if (state[j] == 0) {
      for (int r = 0; r < 4; r++) AT[nf * 4 + r] = A[r * N + j];
      cf[nf++] = c[j];
    }
  }
  if (nf == 0) {
    y[0] = y[1] = y[2] = y[3] = 0.0;
  } else {
    if (wham_linalg_lstsq(nf, 4, AT, cf, y) != WHAM_OK) return false;
    for (int k = 0; k < nf; k++) {
      double s = -cf[k];
      for (int r = 0; r < 4; r++) s += AT[k * 4 + r] * y[r];
      if (!(fabs(s) <= 1e-9)) return false;
    }
  }
  for (int j = 0; j < N; j++) {
    if (state[j] == 0) continue;
    double d = c[j];
    for (int r = 0; r < 4; r++) d -= A[r * N + j] * y[r];
    if (state[j] < 0 && d < -1e-9) return false;
    if (state[j] > 0 && d > 1e-9) return false;
  }
  return true;
}

/* One of the two programs of eq. (7), from x: solve, then restart SLSQP
 * from its answer (a fresh quasi-Newton model) until the KKT test passes,
 * at most three times. *found tells whether x satisfies the constraints. */
static wham_status lp_solve(const wham_statics_problem *p, const double *M, wham_qp *qp,
                            const wham_qp_options *qo, double tol, double *x, bool *found,
                            int *evaluations) {
  const int n = p->n;
  *found = false;
  for (int pass = 0; pass < 4; pass++) {
    wham_qp_report qr;
    wham_status st = wham_qp_solve(qp, qo, x, &qr);
    *evaluations += qr.evaluations;
    if (st != WHAM_OK && st != WHAM_ERR_LIMIT) return st;
    *found = feasible(p, M, x, x[n], tol);
    if (!*found) return st;
    if (lp_optimal(qp->n, qp->A_eq, qp->c, qp->lb, qp->ub, x)) return WHAM_OK;
    if (st == WHAM_ERR_LIMIT) return st;
  }
  return WHAM_OK;
}

/* The linear programs of eq. (7) over x = (f_1..f_n, tau). */
static wham_status range_nlopt(const wham_statics_problem *p, const double *M,
                               const wham_statics_options *o, wham_statics_range_report *rep) {
  const int n = p->n, N = n + 1;
  double A[4 * (NMAX + 1)], beq[4], lb[NMAX + 1], ub[NMAX + 1], c[NMAX + 1], x[NMAX + 1];
  for (int r = 0; r < 4; r++) {
    for (int i = 0; i < n; i++) A[r * N + i] = M[r * n + i];
    A[r * N + n] = r == 3 ? -1.0 : 0.0;
  }
  beq[0] = -p->g_O[0];
  beq[1] = -p->g_O[1];
  beq[2] = -p->g_O[2];
  beq[3] = -g_torque(p);
  for (int i = 0; i < n; i++) {
    lb[i] = p->f_min;
    ub[i] = HUGE_VAL;
    c[i] = 0.0;
  }
  lb[n] = -p->tau_limit;
  ub[n] = p->tau_limit;
  c[n] = 1.0;

  /* Start from the smallest-norm solution of the equalities. */
  double x0[NMAX + 1];
  wham_status st = wham_linalg_lstsq(4, N, A, beq, x0);
  if (st != WHAM_OK)
    for (int j = 0; j < N; j++) x0[j] = 0.0;
  memcpy(x, x0, sizeof(double) * N);

  wham_qp qp = {N, 4, c, NULL, A, beq, lb, ub};
  wham_qp_options qo = wham_qp_options_default();
  qo.xtol_rel = o->nlopt_xtol_rel;
  qo.maxeval = o->nlopt_maxeval;
  double tol = o->feas_tol * rhs_scale(p);
  bool found = false;

  rep->method = WHAM_STATICS_NLOPT;
  rep->rcond = 0.0;
  rep->residual = 0.0;
  st = lp_solve(p, M, &qp, &qo, tol, x, &found, &rep->evaluations);
  if (st != WHAM_OK) return st;
  if (!found) {
    /* SLSQP found no point of the polyhedron: the range is empty. */
    rep->range = range_empty();
    return WHAM_OK;
  }
  double lo = x[n];
  memcpy(rep->f_lo, x, sizeof(double) * n);

  c[n] = -1.0; /* maximise tau, from the same start */
  memcpy(x, x0, sizeof(double) * N);
  st = lp_solve(p, M, &qp, &qo, tol, x, &found, &rep->evaluations);
  if (st != WHAM_OK) return st;
  if (!found) return WHAM_ERR_SOLVER;
  double hi = x[n];
  memcpy(rep->f_hi, x, sizeof(double) * n);
  if (hi < lo) {
    if (lo - hi > tol) return WHAM_ERR_SOLVER;
    hi = lo;
  }
  rep->range = range_make(lo, hi);
  double r1 = residual_m(p, M, rep->f_lo, lo), r2 = residual_m(p, M, rep->f_hi, hi);
  rep->residual = r1 > r2 ? r1 : r2;
  return WHAM_OK;
}

wham_status wham_statics_torque_range(const wham_statics_problem *p, const double *mu,
                                      wham_statics_method method,
                                      const wham_statics_options *opt,
                                      wham_statics_range_report *rep) {
  if (!problem_ok(p) || !rep || !mu_ok(mu, p->n)) return WHAM_ERR_INVALID_ARG;
  if (method != WHAM_STATICS_AUTO && method != WHAM_STATICS_CLOSED_FORM &&
      method != WHAM_STATICS_NLOPT)
    return WHAM_ERR_INVALID_ARG;
  if (method == WHAM_STATICS_CLOSED_FORM && p->n != 4 && p->n != 3) return WHAM_ERR_INVALID_ARG;
  wham_statics_options o = opt ? *opt : wham_statics_options_default();
  memset(rep, 0, sizeof *rep);
  double M[4 * NMAX];
  equilibrium_matrix(p, mu, M);
  if (method != WHAM_STATICS_NLOPT && (p->n == 4 || p->n == 3)) {
    wham_status st = range_closed(p, M, o.rcond_min, rep);
    if (st == WHAM_OK || method == WHAM_STATICS_CLOSED_FORM) return st;
    if (st != WHAM_ERR_SINGULAR) return st;
    memset(rep, 0, sizeof *rep);
  }
  return range_nlopt(p, M, &o, rep);
}

wham_status wham_statics_forces(const wham_statics_problem *p, const double *mu, double tau,
                                wham_statics_method method, const wham_statics_options *opt,
                                wham_statics_forces_report *rep) {
  if (!problem_ok(p) || !rep || !mu_ok(mu, p->n) || !isfinite(tau)) return WHAM_ERR_INVALID_ARG;
  if (method != WHAM_STATICS_AUTO && method != WHAM_STATICS_CLOSED_FORM &&
      method != WHAM_STATICS_NLOPT)
    return WHAM_ERR_INVALID_ARG;
  if (method == WHAM_STATICS_CLOSED_FORM && p->n > 4) return WHAM_ERR_INVALID_ARG;
  wham_statics_options o = opt ? *opt : wham_statics_options_default();
  memset(rep, 0, sizeof *rep);
  const int n = p->n;
  double M[4 * NMAX];
  equilibrium_matrix(p, mu, M);
  double tol = o.feas_tol * rhs_scale(p);
  wham_status st = WHAM_ERR_SINGULAR;
  if (method != WHAM_STATICS_NLOPT && n == 4) {
    double rhs[4] = {-p->g_O[0], -p->g_O[1], -p->g_O[2], tau - g_torque(p)};
    st = wham_linalg_solve(4, M, rhs, rep->f, o.rcond_min, NULL);
    if (st == WHAM_OK) rep->method = WHAM_STATICS_CLOSED_FORM;
    else if (method == WHAM_STATICS_CLOSED_FORM || st != WHAM_ERR_SINGULAR) return st;
  }
  if (st != WHAM_OK && n < 4) {
    /* more equations than forces: the least-squares solution, whose
     * residual says whether eq. (5) can hold at this tau at all */
    double rhs[4] = {-p->g_O[0], -p->g_O[1], -p->g_O[2], tau - g_torque(p)};
    st = wham_linalg_lstsq(4, n, M, rhs, rep->f);
    if (st != WHAM_OK) return st;
    rep->method = WHAM_STATICS_CLOSED_FORM;
  }
  if (st != WHAM_OK) {
    /* smallest-norm compressive forces: min 1/2 |f|^2 s.t. M f = r(tau), f >= f_min */
    double beq[4] = {-p->g_O[0], -p->g_O[1], -p->g_O[2], tau - g_torque(p)};
    double q[NMAX], lb[NMAX], ub[NMAX];
    for (int i = 0; i < n; i++) {
      q[i] = 1.0;
      lb[i] = p->f_min;
      ub[i] = HUGE_VAL;
    }
    st = wham_linalg_lstsq(4, n, M, beq, rep->f);
    if (st != WHAM_OK)
      for (int i = 0; i < n; i++) rep->f[i] = p->f_min;
    wham_qp qp = {n, 4, NULL, q, M, beq, lb, ub};
    wham_qp_options qo = wham_qp_options_default();
    qo.xtol_rel = o.nlopt_xtol_rel;
    qo.maxeval = o.nlopt_maxeval;
    st = wham_qp_solve(&qp, &qo, rep->f, NULL);
    if (st != WHAM_OK && st != WHAM_ERR_LIMIT) return st;
    rep->method = WHAM_STATICS_NLOPT;
  }
  rep->residual = residual_m(p, M, rep->f, tau);
  rep->min_force = rep->f[0];
  for (int i = 1; i < n; i++)
    if (rep->f[i] < rep->min_force) rep->min_force = rep->f[i];
  rep->compressive = rep->min_force >= p->f_min - tol && rep->residual <= tol;
  return WHAM_OK;
}

/* ---- friction bounds --------------------------------------------------- */

wham_status wham_statics_friction_ranges(const wham_statics_problem *p, double mu_min,
                                         double mu_max, wham_statics_method method, bool robust,
                                         const wham_statics_options *opt,
                                         wham_statics_bounds_report *rep) {
  if (!problem_ok(p) || !rep || !(mu_min >= 0.0) || !(mu_max >= mu_min) || !isfinite(mu_max))
    return WHAM_ERR_INVALID_ARG;
  if (robust && p->n > WHAM_STATICS_MAX_ROBUST) return WHAM_ERR_LIMIT;
  memset(rep, 0, sizeof *rep);
  const int n = p->n;
  double mu[NMAX] = {0.0};
  wham_statics_range_report rr;
  wham_status st;

  for (int i = 0; i < n; i++) mu[i] = mu_min;
  if ((st = wham_statics_torque_range(p, mu, method, opt, &rr)) != WHAM_OK) return st;
  rep->mu_min = rr.range;
  rep->residual = rr.residual;
  for (int i = 0; i < n; i++) mu[i] = mu_max;
  if ((st = wham_statics_torque_range(p, mu, method, opt, &rr)) != WHAM_OK) return st;
  rep->mu_max = rr.range;
  if (rr.residual > rep->residual) rep->residual = rr.residual;
  rep->intersection = wham_torque_range_intersect(rep->mu_min, rep->mu_max);
  if (!robust) return WHAM_OK;

  /* Every corner of the box [mu_min, mu_max]^n; bit i of k puts contact i at mu_max. */
  wham_torque_range acc = {false, -p->tau_limit, p->tau_limit};
  int sign = 0;
  bool sign_constant = n == 4;
  const int corners = 1 << n;
  for (int k = 0; k < corners; k++) {
    for (int i = 0; i < n; i++) mu[i] = (k >> i) & 1 ? mu_max : mu_min;
    if ((st = wham_statics_torque_range(p, mu, method, opt, &rr)) != WHAM_OK) return st;
    acc = wham_torque_range_intersect(acc, rr.range);
    if (rr.residual > rep->residual) rep->residual = rr.residual;
    if (n == 4) {
      /* the sign of det M, zero when below 1e-12 of Hadamard's bound */
      double M[16], det = 0.0, bound = 1.0;
      equilibrium_matrix(p, mu, M);
      if ((st = wham_linalg_det(4, M, &det)) != WHAM_OK) return st;
      for (int i = 0; i < 4; i++)
        bound *= sqrt(M[i] * M[i] + M[4 + i] * M[4 + i] + M[8 + i] * M[8 + i] + M[12 + i] * M[12 + i]);
      int s = fabs(det) <= 1e-12 * bound ? 0 : (det > 0.0 ? 1 : -1);
      if (s == 0 || (sign != 0 && s != sign)) sign_constant = false;
      sign = s;
    }
  }
  rep->corners = corners;
  rep->has_robust = true;
  rep->robust_exact = sign_constant;
  rep->robust = (n == 4 && !sign_constant) ? range_empty() : acc;
  const wham_statics_options o = opt ? *opt : wham_statics_options_default();
  double tol = o.feas_tol * (1.0 + p->tau_limit);
  const wham_torque_range I = rep->intersection, R = rep->robust;
  rep->intersection_wider =
      !I.empty && (R.empty || I.lo < R.lo - tol || I.hi > R.hi + tol);
  return WHAM_OK;
}

/* ---- torque with margin and transitions -------------------------------- */

wham_status wham_statics_tau_static(wham_torque_range range, double tau_margin, double *tau) {
  if (!tau || !isfinite(tau_margin)) return WHAM_ERR_INVALID_ARG;
  if (range.empty) return WHAM_ERR_INFEASIBLE;
  if (!isfinite(range.lo) || !isfinite(range.hi) || range.lo > range.hi) return WHAM_ERR_INVALID_ARG;
  double t = range.lo + tau_margin;
  if (t > range.hi) t = range.hi;
  if (t < range.lo) t = range.lo;
  *tau = t;
  return WHAM_OK;
}

bool wham_statics_transition_possible(wham_torque_range before, wham_torque_range after,
                                      wham_torque_range *common) {
  wham_torque_range c = wham_torque_range_intersect(before, after);
  if (common) *common = c;
  return !c.empty;
}

wham_status wham_statics_problem_from_contacts(wham_statics_problem *p, const wham_scene *s,
                                               const wham_config *q, const wham_contact *c, int n,
                                               int vel_finger) {
  if (!p || !s || !q || !c || n < 1 || n > WHAM_STATICS_MAX_CONTACTS) return WHAM_ERR_INVALID_ARG;
  if (vel_finger != WHAM_LEFT && vel_finger != WHAM_RIGHT) return WHAM_ERR_INVALID_ARG;
  int tf = vel_finger == WHAM_LEFT ? WHAM_RIGHT : WHAM_LEFT;
  if (!s->finger[WHAM_LEFT].present || !s->finger[WHAM_RIGHT].present) return WHAM_ERR_INVALID_ARG;
  double Gn[3 * WHAM_STATICS_MAX_CONTACTS], Gt[3 * WHAM_STATICS_MAX_CONTACTS];
  double Jn[2 * WHAM_STATICS_MAX_CONTACTS], Jt[2 * WHAM_STATICS_MAX_CONTACTS];
  wham_status st = wham_contact_matrices(s, q, c, n, Gn, Gt, Jn, Jt);
  if (st != WHAM_OK) return st;
  double g_O[3], g_h[2];
  wham_scene_gravity_wrench(s, g_O);
  wham_scene_gravity_torques(s, q->theta, g_h);
  return wham_statics_problem_init(p, n, Gn, Gt, Jn, Jt, g_O, g_h, vel_finger,
                                   s->finger[tf].torque_limit, s->statics.f_min);
}
