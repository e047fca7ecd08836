/* nlopt_qp.h: the one wrapper around NLopt, behind a C interface (private).
 *
 * It solves small linearly constrained programs
 *
 *     minimise   c^T x + 1/2 sum_j q_j x_j^2
 *     subject to A_eq x = b_eq,   lb <= x <= ub
 *
 * with NLopt's SLSQP (sequential least squares, which takes linear equality
 * constraints and bounds directly). With q = NULL it is a linear program.
 * No NLopt type crosses this header; NLopt's result codes come back as a
 * wham_status, and the raw code is kept in the report for diagnostics. */
#ifndef WHAM_NLOPT_QP_H
#define WHAM_NLOPT_QP_H

#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A problem; every array is borrowed for the duration of the call. */
typedef struct wham_qp {
  int n;               /* number of variables, >= 1 */
  int m_eq;            /* number of equality rows, 0..64 */
  const double *c;     /* linear cost, n entries (NULL: zero) */
  const double *q;     /* diagonal quadratic cost, n entries >= 0 (NULL: none) */
  const double *A_eq;  /* m_eq x n, row-major (NULL when m_eq = 0) */
  const double *b_eq;  /* m_eq entries */
  const double *lb;    /* n lower bounds (-HUGE_VAL: none) */
  const double *ub;    /* n upper bounds (+HUGE_VAL: none) */
} wham_qp;

/* Stopping rules. */
typedef struct wham_qp_options {
  double xtol_rel;     /* relative step tolerance; default 1e-13 */
  double ftol_abs;     /* absolute cost change tolerance; default 1e-15 */
  double eq_tol;       /* tolerance NLopt may allow on each equality row; default 1e-12 */
  int maxeval;         /* largest number of cost evaluations; default 500 */
} wham_qp_options;

wham_qp_options wham_qp_options_default(void);

/* What the solver did. */
typedef struct wham_qp_report {
  int evaluations;     /* cost evaluations */
  int nlopt_code;      /* NLopt's result code, for diagnostics only */
  double cost;         /* cost at the returned x */
} wham_qp_report;

/* Solve from the start point in x (clipped into the bounds first); the
 * answer replaces it. Returns WHAM_OK when NLopt reports success, a
 * tolerance reached, or a round-off limited stop (the caller checks the
 * constraints of the returned point in every case); WHAM_ERR_LIMIT when
 * maxeval was reached; WHAM_ERR_INVALID_ARG for a malformed problem;
 * WHAM_ERR_NO_MEMORY; WHAM_ERR_SOLVER for any other NLopt failure. */
wham_status wham_qp_solve(const wham_qp *qp, const wham_qp_options *opt, double *x,
                          wham_qp_report *rep);

#ifdef __cplusplus
}
#endif
#endif
