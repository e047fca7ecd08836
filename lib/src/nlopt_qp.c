/* nlopt_qp.c: the one wrapper file around NLopt. It states a small linearly
 * constrained program to SLSQP (Kraft's sequential least-squares method as
 * shipped by NLopt) and translates NLopt's result codes into wham_status. */
#include "nlopt_qp.h"

#include <math.h>
#include <nlopt.h>
#include <stddef.h>

wham_qp_options wham_qp_options_default(void) {
  wham_qp_options o;
  o.xtol_rel = 1e-13;
  o.ftol_abs = 1e-15;
  o.eq_tol = 1e-12;
  o.maxeval = 500;
  return o;
}

typedef struct qp_data {
  const wham_qp *qp;
  int evaluations;
} qp_data;

static double qp_cost(unsigned n, const double *x, double *grad, void *data) {
  qp_data *d = data;
  const wham_qp *qp = d->qp;
  double f = 0.0;
  d->evaluations++;
  for (unsigned j = 0; j < n; j++) {
    double cj = qp->c ? qp->c[j] : 0.0;
    double qj = qp->q ? qp->q[j] : 0.0;
    f += cj * x[j] + 0.5 * qj * x[j] * x[j];
    if (grad) grad[j] = cj + qj * x[j];
  }
  return f;
}

static void qp_equalities(unsigned m, double *result, unsigned n, const double *x,
                          double *grad, void *data) {
  const wham_qp *qp = ((qp_data *)data)->qp;
  for (unsigned i = 0; i < m; i++) {
    double s = -qp->b_eq[i];
    for (unsigned j = 0; j < n; j++) {
      s += qp->A_eq[i * n + j] * x[j];
      if (grad) grad[i * n + j] = qp->A_eq[i * n + j];
    }
    result[i] = s;
  }
}

static wham_status from_nlopt(nlopt_result r) {
  switch (r) {
  case NLOPT_SUCCESS:
  case NLOPT_STOPVAL_REACHED:
  case NLOPT_FTOL_REACHED:
  case NLOPT_XTOL_REACHED:
  case NLOPT_ROUNDOFF_LIMITED:
    return WHAM_OK;
  case NLOPT_MAXEVAL_REACHED:
  case NLOPT_MAXTIME_REACHED:
    return WHAM_ERR_LIMIT;
  case NLOPT_INVALID_ARGS:
    return WHAM_ERR_INVALID_ARG;
  case NLOPT_OUT_OF_MEMORY:
    return WHAM_ERR_NO_MEMORY;
  default:
    return WHAM_ERR_SOLVER;
  }
}

#define QP_MAX_EQ 64

wham_status wham_qp_solve(const wham_qp *qp, const wham_qp_options *opt, double *x,
                          wham_qp_report *rep) {
  if (!qp || !x || qp->n < 1 || qp->m_eq < 0 || qp->m_eq > QP_MAX_EQ ||
      !qp->lb || !qp->ub || (qp->m_eq > 0 && (!qp->A_eq || !qp->b_eq)))
    return WHAM_ERR_INVALID_ARG;
  wham_qp_options o = opt ? *opt : wham_qp_options_default();
  for (int j = 0; j < qp->n; j++) {
    if (isnan(qp->lb[j]) || isnan(qp->ub[j]) || qp->lb[j] > qp->ub[j]) return WHAM_ERR_INVALID_ARG;
    if (!isfinite(x[j])) x[j] = 0.0;
    if (x[j] < qp->lb[j]) x[j] = qp->lb[j];
    if (x[j] > qp->ub[j]) x[j] = qp->ub[j];
  }

  nlopt_opt nl = nlopt_create(NLOPT_LD_SLSQP, (unsigned)qp->n);
  if (!nl) return WHAM_ERR_NO_MEMORY;
  qp_data data = {qp, 0};
  double tol[QP_MAX_EQ];
  for (int i = 0; i < qp->m_eq; i++) tol[i] = o.eq_tol;

  nlopt_result r = nlopt_set_min_objective(nl, qp_cost, &data);
  if (r > 0) r = nlopt_set_lower_bounds(nl, qp->lb);
  if (r > 0) r = nlopt_set_upper_bounds(nl, qp->ub);
  if (r > 0 && qp->m_eq > 0)
    r = nlopt_add_equality_mconstraint(nl, (unsigned)qp->m_eq, qp_equalities, &data, tol);
  if (r > 0) r = nlopt_set_xtol_rel(nl, o.xtol_rel);
  if (r > 0) r = nlopt_set_ftol_abs(nl, o.ftol_abs);
  if (r > 0) r = nlopt_set_maxeval(nl, o.maxeval);
  double f = 0.0;
  if (r > 0) r = nlopt_optimize(nl, x, &f);
  nlopt_destroy(nl);

  if (rep) {
    rep->evaluations = data.evaluations;
    rep->nlopt_code = (int)r;
    rep->cost = f;
  }
  return from_nlopt(r);
}
