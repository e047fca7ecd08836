/* LCP solver: known answers, random P and positive definite matrices,
 * frictional contact LCPs, degenerate and exponential families, ray
 * termination with an independent infeasibility check, the Siconos
 * instances, bad inputs, mixed LCPs (redundant and contradicting equality
 * rows too), back-end agreement and warm starts.
 *
 * Every answer is checked by check_answer(), which recomputes w = M z + q in
 * long double from the problem data and shares no code with the solver. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "lcp_check.h"
#include "lcp_gen.h"
#include "wham/lcp.h"

/* ---- independent helpers ---------------------------------------------- */

/* Does {z >= 0, M z + q >= 0, z'(Mz+q) = 0} have a solution? Enumerates
 * every complementary basis (n <= 20) with its own Gaussian elimination;
 * solutions on singular principal blocks are not seen, which random
 * problems do not have. */
static int enumerate_has_solution(int n, const double *M, const double *q) {
  double A[20 * 20], b[20], z[20];
  int idx[20];
  for (unsigned mask = 0; mask < (1u << n); mask++) {
    int k = 0;
    for (int i = 0; i < n; i++)
      if (mask & (1u << i)) idx[k++] = i;
    for (int r = 0; r < k; r++) {
      for (int c = 0; c < k; c++) A[r * k + c] = M[idx[r] * n + idx[c]];
      b[r] = -q[idx[r]];
    }
    int ok = 1;
    for (int c = 0; c < k && ok; c++) {
      int piv = c;
      for (int r = c + 1; r < k; r++)
        if (fabs(A[r * k + c]) > fabs(A[piv * k + c])) piv = r;
      if (fabs(A[piv * k + c]) < 1e-12) { ok = 0; break; }
      if (piv != c) {
        for (int t = 0; t < k; t++) { double x = A[c * k + t]; A[c * k + t] = A[piv * k + t]; A[piv * k + t] = x; }
        double x = b[c]; b[c] = b[piv]; b[piv] = x;
      }
      for (int r = c + 1; r < k; r++) {
        double f = A[r * k + c] / A[c * k + c];
        for (int t = c; t < k; t++) A[r * k + t] -= f * A[c * k + t];
        b[r] -= f * b[c];
      }
    }
    if (!ok) continue;
    for (int c = k - 1; c >= 0; c--) {
      double s = b[c];
      for (int t = c + 1; t < k; t++) s -= A[c * k + t] * b[t];
      b[c] = s / A[c * k + c];
    }
    for (int i = 0; i < n; i++) z[i] = 0;
    for (int r = 0; r < k; r++) z[idx[r]] = b[r];
    if (check_answer(n, 0, M, q, z) < 1e-9) return 1;
  }
  return 0;
}

/* Farkas: y >= 0, M'y <= 0 and q'y < 0 prove {z >= 0, Mz + q >= 0} empty. */
static int farkas_certificate(int n, const double *M, const double *q, const double *y) {
  double ymax = 0, qy = 0;
  for (int i = 0; i < n; i++) {
    if (y[i] < -1e-12) return 0;
    ymax = fmax(ymax, fabs(y[i]));
  }
  if (ymax == 0) return 0;
  double mmax = 0;
  for (size_t k = 0; k < (size_t)n * n; k++) mmax = fmax(mmax, fabs(M[k]));
  for (int j = 0; j < n; j++) {
    double s = 0;
    for (int i = 0; i < n; i++) s += M[(size_t)i * n + j] * y[i];
    if (s > 1e-9 * mmax * ymax) return 0;
  }
  for (int i = 0; i < n; i++) qy += q[i] * y[i];
  return qy < 0;
}

static uint64_t rng_state;
static double urand(double lo, double hi) {
  uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return lo + (hi - lo) * (double)(z >> 11) / 9007199254740992.0;
}

/* Dense row-major to CSC (test side). */
typedef struct csc { int *p, *i; double *x; } csc;
static csc to_csc(int N, const double *M) {
  csc c;
  c.p = malloc(sizeof(int) * (N + 1));
  c.i = malloc(sizeof(int) * (size_t)(N * N + 1));
  c.x = malloc(sizeof(double) * (size_t)(N * N + 1));
  int k = 0;
  for (int j = 0; j < N; j++) {
    c.p[j] = k;
    for (int i = 0; i < N; i++)
      if (M[(size_t)i * N + j] != 0) { c.i[k] = i; c.x[k++] = M[(size_t)i * N + j]; }
  }
  c.p[N] = k;
  return c;
}
static void csc_free(csc *c) { free(c->p); free(c->i); free(c->x); }

/* A problem whose cold answer ends on a nearly singular basis (solve_all_ways
 * then lets the warm start from it pivot on to an answer). */
static int warm_may_pivot;

/* Solve cold dense, cold sparse and warm (dense) from the cold basis; check
 * they agree on the outcome and that each answer is right. Returns the
 * outcome of the cold dense solve. */
static wham_lcp_outcome solve_all_ways(const char *what, int n, int nf, const double *M, const double *q,
                                       double *z_out, int *pivots) {
  int N = n + nf;
  wham_lcp_workspace *ws = wham_lcp_workspace_create(N);
  ck_assert_ptr_nonnull(ws);
  double *z = malloc(sizeof(double) * (N + 1)), *w = malloc(sizeof(double) * (N + 1));
  double *z2 = malloc(sizeof(double) * (N + 1));
  int *basis = malloc(sizeof(int) * (n + 1));
  wham_lcp p = {n, nf, M, NULL, NULL, NULL, q};
  wham_lcp_options o = wham_lcp_options_default();
  o.backend = WHAM_LCP_BACKEND_DENSE;
  wham_lcp_report r;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, w, basis, &r), WHAM_OK);
  wham_lcp_outcome out = r.outcome;
  if (pivots) *pivots = r.pivots;
  if (out == WHAM_LCP_SOLVED) {
    double v = check_answer(n, nf, M, q, z);
    ck_assert_msg(v < 1e-9, "%s: dense answer violates the LCP by %g", what, v);
    ck_assert_msg(r.residual <= 1e-9 * 1e6, "%s: residual %g", what, r.residual);
    if (z_out) memcpy(z_out, z, sizeof(double) * N);
  }
  /* sparse */
  csc c = to_csc(N, M);
  wham_lcp ps = {n, nf, NULL, c.p, c.i, c.x, q};
  o.backend = WHAM_LCP_BACKEND_SPARSE;
  wham_lcp_report rs;
  ck_assert_int_eq(wham_lcp_solve(ws, &ps, &o, NULL, z2, w, NULL, &rs), WHAM_OK);
  ck_assert_int_eq(rs.backend_used, WHAM_LCP_BACKEND_SPARSE);
  ck_assert_msg(rs.outcome == out, "%s: sparse says %s, dense %s", what, wham_lcp_outcome_name(rs.outcome),
                wham_lcp_outcome_name(out));
  if (rs.outcome == WHAM_LCP_SOLVED) {
    double v = check_answer(n, nf, M, q, z2);
    ck_assert_msg(v < 1e-9, "%s: sparse answer violates the LCP by %g", what, v);
  }
  /* warm start from the cold basis: one factorization, no pivots */
  if (out == WHAM_LCP_SOLVED) {
    o.backend = WHAM_LCP_BACKEND_DENSE;
    wham_lcp_report rw;
    ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, basis, z2, w, NULL, &rw), WHAM_OK);
    ck_assert_int_eq(rw.outcome, WHAM_LCP_SOLVED);
    ck_assert_int_eq(rw.warm_used, 1);
    if (!warm_may_pivot) ck_assert_int_eq(rw.pivots, 0);
    ck_assert_msg(check_answer(n, nf, M, q, z2) < 1e-9, "%s: warm answer wrong", what);
    o.backend = WHAM_LCP_BACKEND_SPARSE;
    ck_assert_int_eq(wham_lcp_solve(ws, &ps, &o, basis, z2, w, NULL, &rw), WHAM_OK);
    ck_assert_int_eq(rw.outcome, WHAM_LCP_SOLVED);
    ck_assert_int_eq(rw.warm_used, 1);
    ck_assert_msg(check_answer(n, nf, M, q, z2) < 1e-9, "%s: sparse warm answer wrong", what);
  }
  csc_free(&c);
  free(z);
  free(w);
  free(z2);
  free(basis);
  wham_lcp_workspace_destroy(ws);
  return out;
}

/* ---- small LCPs with known answers --------------------------------------- */

typedef struct known {
  const char *name;
  int n;
  double M[16], q[4], z[4];
} known;

static const known KNOWN[] = {
  {"deudeu_pd_2x2", 2, {2, 1, 1, 2}, {-5, -6}, {4.0 / 3, 7.0 / 3}},
  {"q_nonnegative_z_zero", 3, {1, 2, 0, 0, 1, 3, 4, 0, 1}, {0, 1, 2}, {0, 0, 0}},
  {"one_dimensional", 1, {4}, {-2}, {0.5}},
  {"diagonal_mixed_signs", 3, {2, 0, 0, 0, 3, 0, 0, 0, 1}, {-4, 3, -1}, {2, 0, 1}},
  {"cottle_dantzig_upper_triangular", 2, {1, 2, 0, 1}, {-3, -1}, {1, 1}},
  {"degenerate_q_zero_row", 2, {1, 1, 1, 1}, {0, -1}, {0, 1}},
};

START_TEST(known_answers) {
  const known *k = &KNOWN[_i];
  double z[4];
  wham_lcp_outcome o = solve_all_ways(k->name, k->n, 0, k->M, k->q, z, NULL);
  ck_assert_msg(o == WHAM_LCP_SOLVED, "%s: %s", k->name, wham_lcp_outcome_name(o));
  for (int i = 0; i < k->n; i++) ck_assert_double_eq_tol(z[i], k->z[i], 1e-12);
}
END_TEST

/* ---- random positive definite and P-matrix problems ---------------------- */

START_TEST(random_positive_definite) {
  rng_state = 1000 + _i;
  int n = 2 + _i % 30;
  double *A = malloc(sizeof(double) * n * n), *M = malloc(sizeof(double) * n * n), *q = malloc(sizeof(double) * n);
  for (int i = 0; i < n * n; i++) A[i] = urand(-1, 1);
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      double s = 0;
      for (int k = 0; k < n; k++) s += A[k * n + i] * A[k * n + j];
      /* symmetric PD part plus a skew part keeps M positive definite */
      M[i * n + j] = s + (i == j ? 0.1 : 0) + (i < j ? 0.5 : (i > j ? -0.5 : 0)) * A[i * n + j];
    }
  for (int i = 0; i < n; i++) q[i] = urand(-2, 1);
  char name[64];
  snprintf(name, sizeof name, "random_pd_%d_n%d", _i, n);
  wham_lcp_outcome o = solve_all_ways(name, n, 0, M, q, NULL, NULL);
  ck_assert_msg(o == WHAM_LCP_SOLVED, "%s: %s", name, wham_lcp_outcome_name(o));
  free(A);
  free(M);
  free(q);
}
END_TEST

START_TEST(random_p_matrix) {
  /* P^T U P with U upper triangular with a positive diagonal is a P-matrix */
  rng_state = 5000 + _i;
  int n = 2 + _i % 25;
  double *U = calloc((size_t)n * n, sizeof(double)), *M = malloc(sizeof(double) * n * n), *q = malloc(sizeof(double) * n);
  int *perm = malloc(sizeof(int) * n);
  for (int i = 0; i < n; i++) {
    U[i * n + i] = urand(0.5, 2);
    for (int j = i + 1; j < n; j++) U[i * n + j] = urand(-3, 3);
    perm[i] = i;
  }
  for (int i = n - 1; i > 0; i--) {
    int j = (int)urand(0, i + 0.999);
    int t = perm[i]; perm[i] = perm[j]; perm[j] = t;
  }
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) M[i * n + j] = U[perm[i] * n + perm[j]];
  for (int i = 0; i < n; i++) q[i] = urand(-2, 1);
  char name[64];
  snprintf(name, sizeof name, "random_p_%d_n%d", _i, n);
  wham_lcp_outcome o = solve_all_ways(name, n, 0, M, q, NULL, NULL);
  ck_assert_msg(o == WHAM_LCP_SOLVED, "%s: %s", name, wham_lcp_outcome_name(o));
  free(U);
  free(M);
  free(q);
  free(perm);
}
END_TEST

/* ---- frictional contact LCPs (Stewart-Trinkle, copositive-plus) ---------- */

/* Solved answers are checked by check_answer (in solve_all_ways). A ray is
 * checked by enumerating every complementary basis: Stewart-Trinkle M is
 * copositive, but the sigma' U p_n term keeps it from copositive-plus, so
 * Lemke's theorem alone does not prove such a problem unsolvable. */
static void contact_case(const char *name, lcpgen_problem *g, int enumerate) {
  double *M = lcpgen_dense(g);
  ck_assert_ptr_nonnull(M);
  wham_lcp_outcome o = solve_all_ways(name, g->n, 0, M, g->q, NULL, NULL);
  ck_assert_msg(o == WHAM_LCP_SOLVED || o == WHAM_LCP_RAY_TERMINATION, "%s: %s", name, wham_lcp_outcome_name(o));
  if (enumerate) {
    int has = enumerate_has_solution(g->n, M, g->q);
    ck_assert_msg(has == (o == WHAM_LCP_SOLVED), "%s: enumeration says %s, wham %s", name,
                  has ? "solvable" : "unsolvable", wham_lcp_outcome_name(o));
  }
  free(M);
}

/* Which outcome a contact problem has, without checks (to pick cases). */
static wham_lcp_outcome quick_outcome(lcpgen_problem *g) {
  wham_lcp_workspace *ws = wham_lcp_workspace_create(g->n);
  wham_lcp p = {g->n, 0, NULL, g->Mp, g->Mi, g->Mx, g->q};
  wham_lcp_report r;
  wham_lcp_solve(ws, &p, NULL, NULL, NULL, NULL, NULL, &r);
  wham_lcp_workspace_destroy(ws);
  return r.outcome;
}

START_TEST(contact_polygon_4) {
  lcpgen_problem g;
  ck_assert_int_eq(lcpgen_polygon(_i, 4, &g), 0);
  char name[64];
  snprintf(name, sizeof name, "polygon4_seed%d", _i);
  /* enumerate all 2^16 bases for the first cases and for every ray */
  contact_case(name, &g, _i < 8 || quick_outcome(&g) == WHAM_LCP_RAY_TERMINATION);
  lcpgen_free(&g);
}
END_TEST

START_TEST(contact_polygon_5) {
  lcpgen_problem g;
  ck_assert_int_eq(lcpgen_polygon(_i, 5, &g), 0);
  char name[64];
  snprintf(name, sizeof name, "polygon5_seed%d", _i);
  /* 2^20 bases take a second: enumerate the first two solved and the first
   * two rays (seeds 0-49) */
  wham_lcp_outcome o = quick_outcome(&g);
  contact_case(name, &g, _i == 0 || _i == 1 || (_i < 50 && o == WHAM_LCP_RAY_TERMINATION && (_i % 4) == 0));
  lcpgen_free(&g);
}
END_TEST

/* A cold start on the dense back end reads compressed columns as they are:
 * the same outcome as from the dense matrix, a right answer, also when
 * every entry is given as two parts in reverse row order (repeated rows
 * add up). */
START_TEST(csc_dense_cold) {
  lcpgen_problem g;
  ck_assert_int_eq(lcpgen_polygon(_i / 2, 4 + _i % 2, &g), 0);
  int n = g.n, nnz = g.Mp[n];
  double *M = lcpgen_dense(&g);
  int *Mp2 = malloc(sizeof(int) * (n + 1)), *Mi2 = malloc(sizeof(int) * 2 * nnz);
  double *Mx2 = malloc(sizeof(double) * 2 * nnz);
  int k = 0;
  for (int j = 0; j < n; j++) {
    Mp2[j] = k;
    for (int t = g.Mp[j + 1] - 1; t >= g.Mp[j]; t--) {
      Mi2[k] = g.Mi[t];
      Mx2[k++] = 0.25 * g.Mx[t];
      Mi2[k] = g.Mi[t];
      Mx2[k++] = 0.75 * g.Mx[t];
    }
  }
  Mp2[n] = k;
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  wham_lcp_options o = wham_lcp_options_default();
  o.backend = WHAM_LCP_BACKEND_DENSE;
  double z[20];
  wham_lcp_report rd, rc;
  wham_lcp pd = {n, 0, M, NULL, NULL, NULL, g.q};
  ck_assert_int_eq(wham_lcp_solve(ws, &pd, &o, NULL, z, NULL, NULL, &rd), WHAM_OK);
  for (int form = 0; form < 2; form++) {
    wham_lcp pc = {n, 0, NULL, form ? Mp2 : g.Mp, form ? Mi2 : g.Mi, form ? Mx2 : g.Mx, g.q};
    for (int i = 0; i < n; i++) z[i] = -1.0;
    ck_assert_int_eq(wham_lcp_solve(ws, &pc, &o, NULL, z, NULL, NULL, &rc), WHAM_OK);
    ck_assert_int_eq(rc.backend_used, WHAM_LCP_BACKEND_DENSE);
    ck_assert_msg(rc.outcome == rd.outcome, "case %d form %d: compressed %s, dense %s", _i, form,
                  wham_lcp_outcome_name(rc.outcome), wham_lcp_outcome_name(rd.outcome));
    if (rc.outcome == WHAM_LCP_SOLVED) {
      double v = check_answer(n, 0, M, g.q, z);
      ck_assert_msg(v < 1e-9, "case %d form %d: answer violates the LCP by %g", _i, form, v);
    }
  }
  wham_lcp_workspace_destroy(ws);
  free(Mp2); free(Mi2); free(Mx2); free(M);
  lcpgen_free(&g);
}
END_TEST

/* At n = 16 and 20 the pivoting runs in a copy of its own, every loop's
 * length a constant (lemke_run). The same problems with one more row that
 * takes no part (M_nn = 1, q_n = 1, no coupling: w_n stays basic, z_n = 0)
 * run in the copy for any n: the same outcome, the same pivots and the
 * same answer to rounding, on contact polygons of 4 and 5 contacts. */
START_TEST(fixed_size_copy_agrees) {
  lcpgen_problem g;
  ck_assert_int_eq(lcpgen_polygon((uint64_t)(_i / 2), 4 + _i % 2, &g), 0);
  int n = g.n, m = n + 1;
  double *M = lcpgen_dense(&g), *P = calloc((size_t)m * m, sizeof *P), *q = malloc(sizeof *q * m);
  double *z = malloc(sizeof *z * m), *zp = malloc(sizeof *zp * m);
  ck_assert(M && P && q && z && zp);
  for (int i = 0; i < n; i++) {
    memcpy(P + (size_t)i * m, M + (size_t)i * n, sizeof *P * n);
    q[i] = g.q[i];
  }
  P[(size_t)n * m + n] = 1.0;
  q[n] = 1.0;
  wham_lcp_workspace *ws = wham_lcp_workspace_create(m);
  ck_assert_ptr_nonnull(ws);
  wham_lcp a = {n, 0, M, NULL, NULL, NULL, g.q}, b = {m, 0, P, NULL, NULL, NULL, q};
  wham_lcp_report ra, rb;
  ck_assert_int_eq(wham_lcp_solve(ws, &a, NULL, NULL, z, NULL, NULL, &ra), WHAM_OK);
  ck_assert_int_eq(wham_lcp_solve(ws, &b, NULL, NULL, zp, NULL, NULL, &rb), WHAM_OK);
  ck_assert_msg(ra.outcome == rb.outcome && ra.pivots == rb.pivots, "polygon %d of %d contacts: %s in %d pivots, padded %s in %d",
                _i / 2, 4 + _i % 2, wham_lcp_outcome_name(ra.outcome), ra.pivots, wham_lcp_outcome_name(rb.outcome), rb.pivots);
  if (ra.outcome == WHAM_LCP_SOLVED) {
    ck_assert(zp[n] == 0.0);
    for (int i = 0; i < n; i++) ck_assert_msg(fabs(z[i] - zp[i]) <= 1e-12 * (1.0 + fabs(z[i])), "z[%d] %.17g against %.17g", i, z[i], zp[i]);
    ck_assert(check_answer(n, 0, M, g.q, z) < 1e-9);
  }
  wham_lcp_workspace_destroy(ws);
  free(M);
  free(P);
  free(q);
  free(z);
  free(zp);
  lcpgen_free(&g);
}
END_TEST

START_TEST(contact_stack_chain) {
  int K = _i < 4 ? 1 + _i : 10;
  lcpgen_problem g;
  char name[64];
  snprintf(name, sizeof name, "%s_K%d_seed%d", _i % 2 ? "chain" : "stack", K, _i);
  ck_assert_int_eq(_i % 2 ? lcpgen_chain(_i, K, &g) : lcpgen_stack(_i, K, &g), 0);
  contact_case(name, &g, 0);
  lcpgen_free(&g);
}
END_TEST

/* A sequence of time steps of a sliding box: warm starts agree with cold
 * solves and reuse the previous basis in most steps. */
START_TEST(sliding_sequence_warm) {
  lcpgen_slide s;
  lcpgen_slide_init(&s, 3 + _i);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(16);
  double z[16], zc[16];
  int basis[16], have = 0, reused = 0, steps = 300;
  for (int k = 0; k < steps; k++) {
    lcpgen_problem g;
    ck_assert_int_eq(lcpgen_slide_problem(&s, &g), 0);
    double *M = lcpgen_dense(&g);
    wham_lcp p = {16, 0, M, NULL, NULL, NULL, g.q};
    wham_lcp_report r, rc;
    ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, have ? basis : NULL, z, NULL, basis, &r), WHAM_OK);
    ck_assert_int_eq(r.outcome, WHAM_LCP_SOLVED);
    ck_assert_msg(check_answer(16, 0, M, g.q, z) < 1e-9, "step %d: warm answer wrong", k);
    ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, NULL, zc, NULL, NULL, &rc), WHAM_OK);
    ck_assert_int_eq(rc.outcome, WHAM_LCP_SOLVED);
    /* the normal impulses and the velocity they give are unique */
    for (int i = 0; i < 4; i++) ck_assert_double_eq_tol(z[i] + z[(i + 1) % 4], zc[i] + zc[(i + 1) % 4], 1e-6);
    if (have && r.pivots == 0) reused++;
    have = 1;
    lcpgen_slide_advance(&s, z);
    free(M);
    lcpgen_free(&g);
  }
  ck_assert_msg(reused > steps / 2, "warm start reused the basis in only %d of %d steps", reused, steps);
  wham_lcp_workspace_destroy(ws);
}
END_TEST

/* A warm start from a wrong basis (random, or the answer's with some
 * entries flipped) must still give a right answer, or the cold outcome. */
START_TEST(warm_wrong_basis) {
  lcpgen_problem g;
  ck_assert_int_eq(lcpgen_polygon(100 + _i / 4, 4 + _i % 2, &g), 0);
  int n = g.n;
  double *M = lcpgen_dense(&g);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  wham_lcp pd = {n, 0, M, NULL, NULL, NULL, g.q}, ps = {n, 0, NULL, g.Mp, g.Mi, g.Mx, g.q};
  wham_lcp_options o = wham_lcp_options_default();
  wham_lcp_report rc, r;
  double z[32];
  int cold[32], basis[32];
  ck_assert_int_eq(wham_lcp_solve(ws, &pd, &o, NULL, z, NULL, cold, &rc), WHAM_OK);
  rng_state = 4242 + _i;
  for (int trial = 0; trial < 20; trial++) {
    for (int i = 0; i < n; i++) {
      if (_i % 4 < 2) basis[i] = urand(0, 1) < 0.5; /* random */
      else basis[i] = cold[i] ^ (urand(0, 1) < 0.2); /* near the answer's */
    }
    for (int be = 0; be < 2; be++) {
      o.backend = be ? WHAM_LCP_BACKEND_SPARSE : WHAM_LCP_BACKEND_DENSE;
      ck_assert_int_eq(wham_lcp_solve(ws, be ? &ps : &pd, &o, basis, z, NULL, NULL, &r), WHAM_OK);
      ck_assert_msg(r.outcome == rc.outcome, "trial %d backend %d: warm %s, cold %s", trial, be,
                    wham_lcp_outcome_name(r.outcome), wham_lcp_outcome_name(rc.outcome));
      if (r.outcome == WHAM_LCP_SOLVED) {
        double v = check_answer(n, 0, M, g.q, z);
        ck_assert_msg(v < 1e-9, "trial %d backend %d: warm answer violates the LCP by %g", trial, be, v);
      }
    }
  }
  wham_lcp_workspace_destroy(ws);
  free(M);
  lcpgen_free(&g);
}
END_TEST

/* One workspace for problems of different sizes, storages and kinds in
 * turn gives what a fresh workspace gives each of them: no state of one
 * solve (basis inverse, column patterns) leaks into the next. */
START_TEST(workspace_reuse) {
  wham_lcp_workspace *shared = wham_lcp_workspace_create(160);
  rng_state = 777 + _i;
  int solved = 0;
  for (int k = 0; k < 30; k++) {
    lcpgen_problem g;
    int kind = (k + _i) % 3;
    if (kind == 0) ck_assert_int_eq(lcpgen_polygon(k + 10 * _i, 4 + k % 2, &g), 0);
    else if (kind == 1) ck_assert_int_eq(lcpgen_stack(k, 1 + k % 3, &g), 0);
    else ck_assert_int_eq(lcpgen_chain(k, 1 + k % 2, &g), 0);
    int n = g.n;
    double *M = lcpgen_dense(&g);
    wham_lcp p = k % 2 ? (wham_lcp){n, 0, M, NULL, NULL, NULL, g.q} : (wham_lcp){n, 0, NULL, g.Mp, g.Mi, g.Mx, g.q};
    wham_lcp_options o = wham_lcp_options_default();
    o.backend = k % 4 == 3 ? WHAM_LCP_BACKEND_SPARSE : WHAM_LCP_BACKEND_AUTO;
    double *z1 = malloc(sizeof(double) * n), *z2 = malloc(sizeof(double) * n);
    int *b1 = malloc(sizeof(int) * n), *b2 = malloc(sizeof(int) * n);
    wham_lcp_report r1, r2;
    wham_lcp_workspace *fresh = wham_lcp_workspace_create(n);
    ck_assert_int_eq(wham_lcp_solve(fresh, &p, &o, NULL, z1, NULL, b1, &r1), WHAM_OK);
    ck_assert_int_eq(wham_lcp_solve(shared, &p, &o, NULL, z2, NULL, b2, &r2), WHAM_OK);
    ck_assert_int_eq(r1.outcome, r2.outcome);
    ck_assert_int_eq(r1.pivots, r2.pivots);
    ck_assert_msg(r2.outcome == WHAM_LCP_SOLVED || r2.outcome == WHAM_LCP_RAY_TERMINATION, "problem %d: %s", k,
                  wham_lcp_outcome_name(r2.outcome));
    solved += r2.outcome == WHAM_LCP_SOLVED;
    if (r1.outcome == WHAM_LCP_SOLVED) {
      for (int i = 0; i < n; i++) {
        ck_assert_int_eq(b1[i], b2[i]);
        ck_assert_double_eq_tol(z1[i], z2[i], 1e-12 * (1 + fabs(z1[i])));
      }
      ck_assert(check_answer(n, 0, M, g.q, z2) < 1e-9);
      /* and warm from its own basis on the shared workspace */
      ck_assert_int_eq(wham_lcp_solve(shared, &p, &o, b2, z2, NULL, NULL, &r2), WHAM_OK);
      ck_assert_int_eq(r2.outcome, WHAM_LCP_SOLVED);
      ck_assert_int_eq(r2.pivots, 0);
      ck_assert(check_answer(n, 0, M, g.q, z2) < 1e-9);
    }
    wham_lcp_workspace_destroy(fresh);
    free(z1); free(z2); free(b1); free(b2);
    free(M);
    lcpgen_free(&g);
  }
  ck_assert_msg(solved >= 25, "only %d of 30 solved", solved);
  wham_lcp_workspace_destroy(shared);
}
END_TEST

/* ---- degenerate problems -------------------------------------------------- */

/* Every ratio test ties: q = -1 with a matrix whose rows repeat. Without a
 * degeneracy rule such problems may cycle; the lexicographic rule must end. */
START_TEST(degenerate_ties) {
  int n = 3 + _i;
  double *M = malloc(sizeof(double) * n * n), *q = malloc(sizeof(double) * n);
  for (int i = 0; i < n; i++) {
    q[i] = _i % 2 ? -1.0 : (i % 2 ? 0.0 : -1.0);
    for (int j = 0; j < n; j++) M[i * n + j] = (i == j ? 1.0 : 0.0) + ((i + j) % 3 == 0 ? 1.0 : 0.0) - (j > i ? 1.0 : 0.0);
  }
  char name[64];
  snprintf(name, sizeof name, "degenerate_ties_%d", _i);
  int piv;
  wham_lcp_outcome o = solve_all_ways(name, n, 0, M, q, NULL, &piv);
  ck_assert_msg(o == WHAM_LCP_SOLVED || o == WHAM_LCP_RAY_TERMINATION, "%s: %s", name, wham_lcp_outcome_name(o));
  if (n <= 20) ck_assert_int_eq(enumerate_has_solution(n, M, q), o == WHAM_LCP_SOLVED);
  free(M);
  free(q);
}
END_TEST

/* ---- Murty's exponential family (Murty 1988, ch. 6) ------------------------ */

START_TEST(murty_exponential) {
  int n = 2 + _i;
  double *M = malloc(sizeof(double) * n * n), *q = malloc(sizeof(double) * n);
  /* M lower triangular, 1 on the diagonal and 2 below; q = -1 */
  for (int i = 0; i < n; i++) {
    q[i] = -1;
    for (int j = 0; j < n; j++) M[i * n + j] = i == j ? 1 : (j < i ? 2 : 0);
  }
  char name[64];
  snprintf(name, sizeof name, "murty_exponential_n%d", n);
  int piv;
  wham_lcp_outcome o = solve_all_ways(name, n, 0, M, q, NULL, &piv);
  ck_assert_int_eq(o, WHAM_LCP_SOLVED);
  /* Lemke with d = 1 visits all 2^n bases of this family */
  ck_assert_int_eq(piv, 1 << n);
  free(M);
  free(q);
}
END_TEST

/* ---- ray termination -------------------------------------------------------- */

typedef struct rayc {
  const char *name;
  int n;
  double M[9], q[3];
  int psd; /* positive semi-definite: the ray is a Farkas certificate */
} rayc;

static const rayc RAYS[] = {
  {"negative_scalar", 1, {-1}, {-1}, 0},
  {"psd_sum_negative", 2, {1, -1, -1, 1}, {-1, -1}, 1},
  {"zero_matrix_negative_q", 2, {0, 0, 0, 0}, {1, -1}, 1},
  {"pang_isolated_perturbed_column_major", 3, {0, -1, -1, 1, 0, 0, -1, 0, 0}, {-1e-4, -1, 1}, 0},
};

START_TEST(ray_termination) {
  const rayc *c = &RAYS[_i];
  wham_lcp_outcome o = solve_all_ways(c->name, c->n, 0, c->M, c->q, NULL, NULL);
  ck_assert_msg(o == WHAM_LCP_RAY_TERMINATION, "%s: %s", c->name, wham_lcp_outcome_name(o));
  ck_assert_int_eq(enumerate_has_solution(c->n, c->M, c->q), 0);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(c->n);
  wham_lcp p = {c->n, 0, c->M, NULL, NULL, NULL, c->q};
  wham_lcp_report r;
  double z[3];
  ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, NULL, z, NULL, NULL, &r), WHAM_OK);
  const double *ray = wham_lcp_workspace_ray(ws, NULL);
  ck_assert_ptr_nonnull(ray);
  if (c->psd) ck_assert_msg(farkas_certificate(c->n, c->M, c->q, ray), "%s: ray is no Farkas certificate", c->name);
  ck_assert(isnan(z[0]));
  wham_lcp_workspace_destroy(ws);
}
END_TEST

/* ---- the Siconos instances --------------------------------------------------- */

typedef struct sic {
  const char *file;
  wham_lcp_outcome expect;
} sic;

static const sic SICONOS[] = {
  {"lcp_CPS_1.dat", WHAM_LCP_SOLVED}, {"lcp_CPS_2.dat", WHAM_LCP_SOLVED},
  /* a bimatrix game: Lemke ends on rays, the small-problem enumeration solves it */
  {"lcp_CPS_3.dat", WHAM_LCP_SOLVED},
  {"lcp_CPS_4.dat", WHAM_LCP_SOLVED}, {"lcp_CPS_4bis.dat", WHAM_LCP_SOLVED},
  {"lcp_CPS_5.dat", WHAM_LCP_SOLVED}, {"lcp_Pang_isolated_sol.dat", WHAM_LCP_SOLVED},
  {"lcp_Pang_isolated_sol_perturbed.dat", WHAM_LCP_RAY_TERMINATION},
  {"lcp_deudeu.dat", WHAM_LCP_SOLVED}, {"lcp_deudeu_block.dat", WHAM_LCP_SOLVED},
  {"lcp_enum_fails.dat", WHAM_LCP_SOLVED}, {"lcp_exp_murty.dat", WHAM_LCP_SOLVED},
  {"lcp_exp_murty2.dat", WHAM_LCP_SOLVED}, {"lcp_inf_sol_perturbed.dat", WHAM_LCP_SOLVED},
  {"lcp_mmc.dat", WHAM_LCP_SOLVED}, {"lcp_ortiz.dat", WHAM_LCP_SOLVED},
  {"lcp_ortiz_block.dat", WHAM_LCP_SOLVED}, {"lcp_tobenna.dat", WHAM_LCP_SOLVED},
  {"lcp_trivial.dat", WHAM_LCP_SOLVED}, {"lcp_trivial_block.dat", WHAM_LCP_SOLVED},
};

/* The problem set of a file under tests/data (rel: "lcp/x.dat"), read and
 * checked to hold count problems. */
static wham_lcp_set *read_data_set(const char *rel, int count) {
  char path[512], err[256];
  snprintf(path, sizeof path, "%s/%s", WHAM_TEST_DATA, rel);
  wham_lcp_set *s;
  ck_assert_msg(wham_lcp_set_read(path, &s, err, sizeof err) == WHAM_OK, "%s", err);
  ck_assert_int_eq(wham_lcp_set_count(s), count);
  return s;
}

/* The one problem of tests/data/dir/file, in *p (valid until the set is destroyed). */
static wham_lcp_set *read_data_problem(const char *dir, const char *file, const wham_lcp **p) {
  char rel[256];
  snprintf(rel, sizeof rel, "%s/%s", dir, file);
  wham_lcp_set *s = read_data_set(rel, 1);
  *p = wham_lcp_set_get(s, 0);
  return s;
}

START_TEST(siconos_instances) {
  const sic *c = &SICONOS[_i];
  const wham_lcp *p;
  wham_lcp_set *s = read_data_problem("lcp", c->file, &p);
  wham_lcp_outcome o = solve_all_ways(c->file, p->n, 0, p->M, p->q, NULL, NULL);
  ck_assert_msg(o == c->expect, "%s: %s", c->file, wham_lcp_outcome_name(o));
  if (o != WHAM_LCP_SOLVED && p->n <= 20) ck_assert_int_eq(enumerate_has_solution(p->n, p->M, p->q), 0);
  wham_lcp_set_destroy(s);
}
END_TEST

/* Plant steps of the paper and regular hexagon scenes whose contacts come
 * in pairs with equal tangential rows (tests/data/lcp/plant_equal_rows.lcp,
 * recorded through wham_sim_options.lcp_trace): each ended singular when
 * solved cold, the first after a pivot on a rounded zero and a cycle (the
 * retries of a failed solve mend it), the others on bases 1.2-1.6e-9
 * infeasible, z0 having left within its wider tie margin ahead of a row
 * whose ratio was smaller (mended where z0's exit is decided). Both back
 * ends solve each; a warm start from a basis whose answer is close to the
 * tolerance may pivot again. */
START_TEST(plant_equal_rows) {
  wham_lcp_set *s = read_data_set("lcp/plant_equal_rows.lcp", 7);
  const wham_lcp *p = wham_lcp_set_get(s, _i);
  warm_may_pivot = 1;
  wham_lcp_outcome o = solve_all_ways(wham_lcp_set_name(s, _i), p->n, 0, p->M, p->q, NULL, NULL);
  warm_may_pivot = 0;
  ck_assert_msg(o == WHAM_LCP_SOLVED, "%s: %s", wham_lcp_set_name(s, _i), wham_lcp_outcome_name(o));
  wham_lcp_set_destroy(s);
}
END_TEST

/* The block-storage files hold the same matrices as their dense twins. */
START_TEST(siconos_block_equals_dense) {
  const char *pairs[][2] = {{"lcp_deudeu.dat", "lcp_deudeu_block.dat"}, {"lcp_ortiz.dat", "lcp_ortiz_block.dat"},
                            {"lcp_trivial.dat", "lcp_trivial_block.dat"}};
  char a[512], b[512], err[256];
  snprintf(a, sizeof a, "%s/lcp/%s", WHAM_TEST_DATA, pairs[_i][0]);
  snprintf(b, sizeof b, "%s/lcp/%s", WHAM_TEST_DATA, pairs[_i][1]);
  wham_lcp_set *sa, *sb;
  ck_assert_msg(wham_lcp_set_read(a, &sa, err, sizeof err) == WHAM_OK, "%s", err);
  ck_assert_msg(wham_lcp_set_read(b, &sb, err, sizeof err) == WHAM_OK, "%s", err);
  const wham_lcp *pa = wham_lcp_set_get(sa, 0), *pb = wham_lcp_set_get(sb, 0);
  ck_assert_int_eq(pa->n, pb->n);
  for (int k = 0; k < pa->n * pa->n; k++) ck_assert_double_eq(pa->M[k], pb->M[k]);
  for (int k = 0; k < pa->n; k++) ck_assert_double_eq(pa->q[k], pb->q[k]);
  wham_lcp_set_destroy(sa);
  wham_lcp_set_destroy(sb);
}
END_TEST

/* ---- bad input -------------------------------------------------------------- */

/* ---- scaling and large degenerate problems -------------------------------- */

/* The worst violation like check_answer, from compressed columns (the large
 * problems have no dense copy). */
static double check_answer_csc(int n, const int *Mp, const int *Mi, const double *Mx, const double *q,
                               const double *z) {
  long double *w = calloc((size_t)n, sizeof *w), *a = calloc((size_t)n, sizeof *a);
  ck_assert(w && a);
  for (int i = 0; i < n; i++) {
    w[i] = q[i];
    a[i] = fabs(q[i]);
  }
  for (int j = 0; j < n; j++)
    for (int t = Mp[j]; t < Mp[j + 1]; t++) {
      long double v = (long double)Mx[t] * z[j];
      w[Mi[t]] += v;
      a[Mi[t]] += fabsl(v);
    }
  double worst = 0;
  for (int i = 0; i < n; i++) {
    double s = 1.0 + (double)a[i], zi = z[i], wi = (double)w[i];
    double v = fmax(fmax(-zi, -wi) / s, fmin(fabs(zi), fabs(wi)) / s);
    if (!(v <= worst)) worst = v;
  }
  free(w);
  free(a);
  return worst;
}

/* Contact LCPs whose columns are multiplied by powers of ten from 1e-4 to
 * 1e4 (z' = z / c solves the scaled problem when z solves the first): the
 * sparse back end, which scales columns itself, solves every one that the
 * dense back end solves unscaled, and reports the residual in the caller's
 * units. */
START_TEST(column_scaled_sparse) {
  lcpgen_problem g;
  int K = 1 + _i / 3;
  int r = _i % 3 == 0 ? lcpgen_polygon((uint64_t)_i + 1, 4, &g)
                      : (_i % 3 == 1 ? lcpgen_stack((uint64_t)_i, K, &g) : lcpgen_chain((uint64_t)_i, K, &g));
  ck_assert_int_eq(r, 0);
  int n = g.n;
  double *M = lcpgen_dense(&g);
  double *c = malloc(sizeof *c * (size_t)n), *z = malloc(sizeof *z * (size_t)n), *w = malloc(sizeof *w * (size_t)n);
  ck_assert(M && c && z && w);
  for (int j = 0; j < n; j++) c[j] = pow(10.0, (double)((j * 7919 + 3 * _i) % 9) - 4.0);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  wham_lcp_options o = wham_lcp_options_default();
  o.backend = WHAM_LCP_BACKEND_DENSE;
  wham_lcp p = {n, 0, M, NULL, NULL, NULL, g.q};
  wham_lcp_report rd;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, w, NULL, &rd), WHAM_OK);
  /* the scaled problem, in compressed columns */
  for (int j = 0; j < n; j++)
    for (int t = g.Mp[j]; t < g.Mp[j + 1]; t++) g.Mx[t] *= c[j];
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) M[(size_t)i * n + j] *= c[j];
  wham_lcp ps = {n, 0, NULL, g.Mp, g.Mi, g.Mx, g.q};
  o.backend = WHAM_LCP_BACKEND_SPARSE;
  wham_lcp_report rs;
  ck_assert_int_eq(wham_lcp_solve(ws, &ps, &o, NULL, z, w, NULL, &rs), WHAM_OK);
  ck_assert_msg(rs.outcome == rd.outcome, "case %d: scaled sparse says %s, unscaled dense %s", _i,
                wham_lcp_outcome_name(rs.outcome), wham_lcp_outcome_name(rd.outcome));
  if (rs.outcome == WHAM_LCP_SOLVED) {
    double v = check_answer(n, 0, M, g.q, z);
    ck_assert_msg(v < 1e-9, "case %d: scaled answer violates the LCP by %g", _i, v);
    ck_assert_msg(fabs(rs.residual - wham_lcp_residual(&ps, z)) <= 1e-15 + 1e-9 * rs.residual,
                  "case %d: reported residual %g, recomputed %g", _i, rs.residual, wham_lcp_residual(&ps, z));
  }
  wham_lcp_workspace_destroy(ws);
  free(M);
  free(c);
  free(z);
  free(w);
  lcpgen_free(&g);
}
END_TEST

/* The dense back end scales the columns of a cold solve above 100 rows:
 * stacks and chains of 8 and 10 boxes (n = 128, 160) with columns times
 * 1e-4..1e4, as above. Unscaled, the dense back end ended 4 of these 24 in
 * false rays (a claim that they have no solution); now it solves all as the
 * sparse back end does. */
START_TEST(column_scaled_dense) {
  lcpgen_problem g;
  int seed = _i % 12, K = _i < 12 ? 8 : 10;
  ck_assert_int_eq(seed % 2 ? lcpgen_chain((uint64_t)seed, K, &g) : lcpgen_stack((uint64_t)seed, K, &g), 0);
  int n = g.n;
  for (int j = 0; j < n; j++) {
    double c = pow(10.0, (double)((j * 7919 + 3 * seed) % 9) - 4.0);
    for (int t = g.Mp[j]; t < g.Mp[j + 1]; t++) g.Mx[t] *= c;
  }
  double *M = lcpgen_dense(&g);
  double *z = malloc(sizeof *z * (size_t)n);
  ck_assert(M && z);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  wham_lcp_options o = wham_lcp_options_default();
  const char *names[2] = {"dense", "sparse"};
  for (int b = 0; b < 2; b++) {
    o.backend = b ? WHAM_LCP_BACKEND_SPARSE : WHAM_LCP_BACKEND_DENSE;
    wham_lcp pd = {n, 0, M, NULL, NULL, NULL, g.q}, ps = {n, 0, NULL, g.Mp, g.Mi, g.Mx, g.q};
    wham_lcp_report r;
    ck_assert_int_eq(wham_lcp_solve(ws, b ? &ps : &pd, &o, NULL, z, NULL, NULL, &r), WHAM_OK);
    ck_assert_msg(r.outcome == WHAM_LCP_SOLVED, "case %d (K = %d, seed %d): %s says %s", _i, K, seed, names[b],
                  wham_lcp_outcome_name(r.outcome));
    double v = check_answer(n, 0, M, g.q, z);
    ck_assert_msg(v < 1e-9, "case %d: %s answer violates the LCP by %g", _i, names[b], v);
  }
  wham_lcp_workspace_destroy(ws);
  free(M);
  free(z);
  lcpgen_free(&g);
}
END_TEST

/* The dense back end's factorization from the basis' block structure
 * (dense_factor: H = A_RS^-1, -A_WS H, unit columns kept where a w sits at
 * its own position), run after every pivot or every second or third: the
 * same outcome as with the default schedule, and a right answer. */
START_TEST(dense_refactor_often) {
  lcpgen_problem g;
  int kind = _i % 4, seed = _i / 4;
  int r = kind == 0 ? lcpgen_polygon((uint64_t)seed, 4, &g)
                    : kind == 1 ? lcpgen_polygon((uint64_t)seed, 5, &g)
                                : kind == 2 ? lcpgen_stack((uint64_t)seed, 2 + seed % 3, &g)
                                            : lcpgen_chain((uint64_t)seed, 2 + seed % 3, &g);
  ck_assert_int_eq(r, 0);
  int n = g.n;
  double *M = lcpgen_dense(&g);
  double *z = malloc(sizeof *z * (size_t)n);
  ck_assert(M && z);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  wham_lcp p = {n, 0, M, NULL, NULL, NULL, g.q};
  wham_lcp_options o = wham_lcp_options_default();
  o.backend = WHAM_LCP_BACKEND_DENSE;
  wham_lcp_report r0, r1;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, NULL, NULL, &r0), WHAM_OK);
  o.refactor_every = 1 + _i % 3;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, NULL, NULL, &r1), WHAM_OK);
  ck_assert_msg(r1.outcome == r0.outcome, "case %d: every %d pivots %s, by default %s", _i, o.refactor_every,
                wham_lcp_outcome_name(r1.outcome), wham_lcp_outcome_name(r0.outcome));
  /* after every refactor_every pivots but the first (z0 entering) and the last */
  ck_assert_int_ge(r1.refactorizations, (r1.pivots - 2) / o.refactor_every);
  if (r1.outcome == WHAM_LCP_SOLVED) {
    double v = check_answer(n, 0, M, g.q, z);
    ck_assert_msg(v < 1e-9, "case %d: answer violates the LCP by %g", _i, v);
  }
  wham_lcp_workspace_destroy(ws);
  free(M);
  free(z);
  lcpgen_free(&g);
}
END_TEST

/* The dense back end's automatic schedule refactors every 100 pivots below
 * N = 100 and every 2N from there (its refactorization costs about as much
 * as N updates): stacks and
 * chains of 7, 9, 11 and 8, 10, 12 boxes (n = 112-192, 100-200 pivots) solved as often as
 * with a refactorization every 100 pivots and every 20, the same outcome,
 * pivots within a few, and a right answer each time. */
START_TEST(dense_refactor_schedule) {
  lcpgen_problem g;
  int K = 7 + _i % 6, seed = _i / 6;
  ck_assert_int_eq((_i % 2 ? lcpgen_chain : lcpgen_stack)((uint64_t)seed, K, &g), 0);
  int n = g.n;
  double *z = malloc(sizeof *z * (size_t)n);
  ck_assert(z);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  wham_lcp p = {n, 0, NULL, g.Mp, g.Mi, g.Mx, g.q};
  wham_lcp_options o = wham_lcp_options_default();
  ck_assert_int_eq(o.refactor_every, 0);
  o.backend = WHAM_LCP_BACKEND_DENSE;
  int every[3] = {0, 100, 20};
  wham_lcp_report r[3];
  for (int k = 0; k < 3; k++) {
    o.refactor_every = every[k];
    ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, NULL, NULL, &r[k]), WHAM_OK);
    ck_assert_msg(r[k].outcome == WHAM_LCP_SOLVED, "case %d: every %d: %s", _i, every[k],
                  wham_lcp_outcome_name(r[k].outcome));
    double v = check_answer_csc(n, g.Mp, g.Mi, g.Mx, g.q, z);
    ck_assert_msg(v < 1e-9, "case %d: every %d: answer violates the LCP by %g", _i, every[k], v);
    int period = every[k] ? every[k] : (n < 100 ? 100 : 2 * n);
    /* a refactorization after every period pivots but the first and the
     * last, and one more for a refinement */
    ck_assert_int_ge(r[k].refactorizations, (r[k].pivots - 2) / period);
    ck_assert_int_le(r[k].refactorizations, r[k].pivots / period + (r[k].refined ? 1 : 0));
  }
  ck_assert_int_le(abs(r[0].pivots - r[1].pivots), 5);
  wham_lcp_workspace_destroy(ws);
  free(z);
  lcpgen_free(&g);
}
END_TEST

/* A step of Siconos' granular flow onto a wall (2020 contacts, n = 8080):
 * the pivoting drifts on it (factored afresh, hundreds of the basic values
 * it carried as zeros are near -1e-8), and the answer is polished on the
 * final basis before it is called solved; checked here independently. */
START_TEST(granular_flow_step) {
  char path[1024];
  snprintf(path, sizeof path, "%s/lcp/fc2d_granularflowonwall_02020_00213.dat", WHAM_TEST_DATA);
  lcpgen_problem g;
  ck_assert_int_eq(lcpgen_fc2d_read(path, &g), 0);
  ck_assert_int_eq(g.n, 8080);
  double *z = malloc(sizeof *z * (size_t)g.n), *w = malloc(sizeof *w * (size_t)g.n);
  int *basis = malloc(sizeof *basis * (size_t)g.n);
  ck_assert(z && w && basis);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(g.n);
  ck_assert_ptr_nonnull(ws);
  wham_lcp p = {g.n, 0, NULL, g.Mp, g.Mi, g.Mx, g.q};
  wham_lcp_report r;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, NULL, z, w, basis, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_SOLVED, "outcome %s after %d pivots", wham_lcp_outcome_name(r.outcome),
                r.pivots);
  ck_assert_int_eq(r.backend_used, WHAM_LCP_BACKEND_SPARSE);
  double v = check_answer_csc(g.n, g.Mp, g.Mi, g.Mx, g.q, z);
  ck_assert_msg(v < 1e-9, "the answer violates the LCP by %g", v);
  /* its basis, given back, is accepted at once */
  wham_lcp_report rw;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, basis, z, w, NULL, &rw), WHAM_OK);
  ck_assert_int_eq(rw.outcome, WHAM_LCP_SOLVED);
  ck_assert_int_eq(rw.pivots, 0);
  ck_assert(check_answer_csc(g.n, g.Mp, g.Mi, g.Mx, g.q, z) < 1e-9);
  wham_lcp_workspace_destroy(ws);
  free(z);
  free(w);
  free(basis);
  lcpgen_free(&g);
}
END_TEST

/* Stacks of boxes between two walls (lcpgen_stack), tall enough that the
 * impulses grow by orders of magnitude up the stack (each box pushed up
 * along the walls' friction) and Lemke's bases reach condition estimates
 * of 1e11. The stack of 150 boxes of seed 0 met, at pivot 1885, an entry
 * of 6.2e-11 in a column whose largest is 4.9: a zero in exact arithmetic
 * that rounding had made positive. Taken as the pivot, it made the basis
 * singular and the solve ended singular (5504 pivots, the retries
 * included); the sparse back end now checks so small a pivot by factoring
 * the basis it would make. The stack of 167 boxes (n = 2672) brought z0
 * to zero at pivot 2825 without its row winning the tie; the next column
 * had no positive entry, a ray that was none (with z0 basic at zero the
 * basis is an answer), and the solve ended singular after the retries. */
static const struct {
  int K;
  uint64_t seed;
} TALL_STACKS[] = {{150, 0}, {167, 0}};

/* A warm start of the compressed-column LCP p from basis, a cold solve's
 * final one: solved again with no pivot, its answer (into z) checked. */
static void warm_again_without_pivot(const char *what, wham_lcp_workspace *ws, const wham_lcp *p,
                                     const wham_lcp_options *o, const int *basis, double *z) {
  wham_lcp_report rw;
  ck_assert_int_eq(wham_lcp_solve(ws, p, o, basis, z, NULL, NULL, &rw), WHAM_OK);
  ck_assert_msg(rw.outcome == WHAM_LCP_SOLVED, "%s: warm %s", what, wham_lcp_outcome_name(rw.outcome));
  ck_assert_int_eq(rw.warm_used, 1);
  ck_assert_int_eq(rw.pivots, 0);
  double v = check_answer_csc(p->n, p->Mp, p->Mi, p->Mx, p->q, z);
  ck_assert_msg(v < 1e-9, "%s: the warm answer violates the LCP by %g", what, v);
}

START_TEST(tall_stack_rounded_zero_pivot) {
  lcpgen_problem g;
  ck_assert_int_eq(lcpgen_stack(TALL_STACKS[_i].seed, TALL_STACKS[_i].K, &g), 0);
  double *z = malloc(sizeof *z * (size_t)g.n);
  int *basis = malloc(sizeof *basis * (size_t)g.n);
  ck_assert(z && basis);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(g.n);
  ck_assert_ptr_nonnull(ws);
  wham_lcp p = {g.n, 0, NULL, g.Mp, g.Mi, g.Mx, g.q};
  wham_lcp_report r;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, NULL, z, NULL, basis, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_SOLVED, "stack K=%d seed %d: %s after %d pivots", TALL_STACKS[_i].K,
                (int)TALL_STACKS[_i].seed, wham_lcp_outcome_name(r.outcome), r.pivots);
  ck_assert_int_eq(r.backend_used, WHAM_LCP_BACKEND_SPARSE);
  double v = check_answer_csc(g.n, g.Mp, g.Mi, g.Mx, g.q, z);
  ck_assert_msg(v < 1e-9, "the answer violates the LCP by %g", v);
  /* the basis given back is complementary (z0 pivoted out at zero after
   * the ray that was none): a warm start from it is one factorization */
  warm_again_without_pivot("tall stack", ws, &p, NULL, basis, z);
  wham_lcp_workspace_destroy(ws);
  free(z);
  free(basis);
  lcpgen_free(&g);
}
END_TEST

/* Stacks and chains of 2-120 boxes (n = 32-1920), 4 seeds each, on the
 * back end the solver picks: each is solved, with an answer the
 * independent check (long double) accepts, and a warm start from its final
 * basis solves it again, on the back end of the cold solve, without a
 * pivot. Before, with 20 seeds of stacks and chains of 2-150 boxes, 130
 * of 595 such warm starts went on pivoting (their values factored afresh
 * a little below zero by rounding, against answers of 1e4-1e8) and 6 went
 * cold (a basis left with z0 in it at zero, whose complementary guess was
 * singular). Swept with 20 seeds of each of these sizes and chains of
 * 150-500 boxes (README, "What does not work yet"): all solved; the walled
 * stacks fail from about 150 boxes (see tall_stack_rounded_zero_pivot). */
static const int MID_BOXES[] = {2, 5, 8, 12, 16, 20, 25, 30, 40, 50, 64, 80, 100, 120};
#define N_MID_BOXES ((int)(sizeof MID_BOXES / sizeof MID_BOXES[0]))
#define MID_SEEDS 4

START_TEST(stacks_and_chains_mid_sizes) {
  int K = MID_BOXES[_i % N_MID_BOXES], chain = (_i / N_MID_BOXES) % 2;
  uint64_t seed = (uint64_t)(_i / (2 * N_MID_BOXES));
  lcpgen_problem g;
  ck_assert_int_eq(chain ? lcpgen_chain(seed, K, &g) : lcpgen_stack(seed, K, &g), 0);
  int n = g.n, *basis = malloc(sizeof *basis * (size_t)n);
  double *z = malloc(sizeof *z * (size_t)n);
  ck_assert(z && basis);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  ck_assert_ptr_nonnull(ws);
  wham_lcp p = {n, 0, NULL, g.Mp, g.Mi, g.Mx, g.q};
  wham_lcp_report r;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, NULL, z, NULL, basis, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_SOLVED, "%s K=%d seed %d: %s after %d pivots", chain ? "chain" : "stack", K,
                (int)seed, wham_lcp_outcome_name(r.outcome), r.pivots);
  double v = check_answer_csc(n, g.Mp, g.Mi, g.Mx, g.q, z);
  ck_assert_msg(v < 1e-9, "%s K=%d seed %d: the answer violates the LCP by %g", chain ? "chain" : "stack", K,
                (int)seed, v);
  wham_lcp_options o = wham_lcp_options_default();
  o.backend = r.backend_used;
  char name[64];
  snprintf(name, sizeof name, "%s K=%d seed %d", chain ? "chain" : "stack", K, (int)seed);
  warm_again_without_pivot(name, ws, &p, &o, basis, z);
  wham_lcp_workspace_destroy(ws);
  free(z);
  free(basis);
  lcpgen_free(&g);
}
END_TEST

/* Stacks of 40 and 60 boxes between two walls (n = 640, 960) forced onto
 * the dense back end, which refactors its explicit inverse every 2N pivots
 * there: these ended in rays (and one more of the 30 tried in a singular
 * basis) that do not exist, the pivoting led astray by the updates' drift.
 * A ray or singular end of a pure LCP that large is handed to the sparse
 * back end, which solves each. Since the dense back end keeps its updates
 * pending and applies them in batches (the ftran's columns rounded
 * otherwise), the two stacks of 60 boxes of seeds 0 and 2 are solved on it
 * directly, and since a ray seen with z0 basic at zero counts as the
 * answer it is, so is the stack of 40 (its false ray was one); the stack of
 * 60 boxes of seed 5 still goes astray there and is handed on. */
static const struct {
  int K;
  uint64_t seed;
  int handed_on;
} DRIFT_STACKS[] = {{40, 9, 0}, {60, 0, 0}, {60, 2, 0}, {60, 5, 1}};

START_TEST(dense_drift_ray_handed_on) {
  lcpgen_problem g;
  ck_assert_int_eq(lcpgen_stack(DRIFT_STACKS[_i].seed, DRIFT_STACKS[_i].K, &g), 0);
  double *z = malloc(sizeof *z * (size_t)g.n);
  ck_assert_ptr_nonnull(z);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(g.n);
  ck_assert_ptr_nonnull(ws);
  wham_lcp p = {g.n, 0, NULL, g.Mp, g.Mi, g.Mx, g.q};
  wham_lcp_options o = wham_lcp_options_default();
  o.backend = WHAM_LCP_BACKEND_DENSE;
  wham_lcp_report r;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_SOLVED, "stack K=%d seed %d: %s after %d pivots", DRIFT_STACKS[_i].K,
                (int)DRIFT_STACKS[_i].seed, wham_lcp_outcome_name(r.outcome), r.pivots);
  ck_assert_int_eq(r.backend_used, DRIFT_STACKS[_i].handed_on ? WHAM_LCP_BACKEND_SPARSE : WHAM_LCP_BACKEND_DENSE);
  double v = check_answer_csc(g.n, g.Mp, g.Mi, g.Mx, g.q, z);
  ck_assert_msg(v < 1e-9, "the answer violates the LCP by %g", v);
  wham_lcp_workspace_destroy(ws);
  free(z);
  lcpgen_free(&g);
}
END_TEST

/* AUTO's choice of back end by size and density, as lcp.h documents it:
 * dense up to dense_max (200) rows, up to 320 when denser than 4 %, above
 * that when denser than 20 %; the same given M dense or in compressed
 * columns. Each is a random symmetric, diagonally dominant M of about the
 * share of nonzeros named, with q in [-1, 1], solved either way. */
static const struct {
  const char *what;
  int N;
  double share;
  wham_lcp_backend expect;
} AUTO_CASES[] = {
    {"200 rows, 1 % (up to dense_max)", 200, 0.01, WHAM_LCP_BACKEND_DENSE},
    {"250 rows, 6 % (a stack of 15 boxes)", 250, 0.06, WHAM_LCP_BACKEND_DENSE},
    {"250 rows, 2 % (a circuit)", 250, 0.02, WHAM_LCP_BACKEND_SPARSE},
    {"320 rows, 6 %", 320, 0.06, WHAM_LCP_BACKEND_DENSE},
    {"330 rows, 6 %", 330, 0.06, WHAM_LCP_BACKEND_SPARSE},
    {"330 rows, 25 %", 330, 0.25, WHAM_LCP_BACKEND_DENSE},
};

START_TEST(auto_backend_choice) {
  int N = AUTO_CASES[_i / 2].N, as_csc = _i % 2;
  rng_state = 31000 + _i / 2;
  double *M = calloc((size_t)N * N, sizeof *M), *q = malloc(sizeof *q * N), *z = malloc(sizeof *z * N);
  ck_assert(M && q && z);
  long want = (long)(AUTO_CASES[_i / 2].share * N * N), have = N;
  while (have < want) {
    int i = (int)urand(0, N), j = (int)urand(0, N);
    if (i == j || M[(size_t)i * N + j] != 0.0) continue;
    double v = urand(-1, 1);
    if (v == 0.0) continue;
    M[(size_t)i * N + j] = M[(size_t)j * N + i] = v;
    have += 2;
  }
  for (int i = 0; i < N; i++) {
    double r = 1.0;
    for (int j = 0; j < N; j++) r += fabs(M[(size_t)i * N + j]);
    M[(size_t)i * N + i] = r;
    q[i] = urand(-1, 1);
  }
  csc c = to_csc(N, M);
  ck_assert_int_eq(c.p[N], have);
  wham_lcp pd = {N, 0, M, NULL, NULL, NULL, q}, ps = {N, 0, NULL, c.p, c.i, c.x, q};
  wham_lcp_workspace *ws = wham_lcp_workspace_create(N);
  ck_assert_ptr_nonnull(ws);
  wham_lcp_report r;
  ck_assert_int_eq(wham_lcp_solve(ws, as_csc ? &ps : &pd, NULL, NULL, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_SOLVED, "%s: %s", AUTO_CASES[_i / 2].what, wham_lcp_outcome_name(r.outcome));
  ck_assert_msg(r.backend_used == AUTO_CASES[_i / 2].expect, "%s, %s: back end %d, expected %d",
                AUTO_CASES[_i / 2].what, as_csc ? "compressed columns" : "dense", (int)r.backend_used,
                (int)AUTO_CASES[_i / 2].expect);
  double v = check_answer(N, 0, M, q, z);
  ck_assert_msg(v < 1e-9, "%s: the answer violates the LCP by %g", AUTO_CASES[_i / 2].what, v);
  wham_lcp_workspace_destroy(ws);
  csc_free(&c);
  free(M);
  free(q);
  free(z);
}
END_TEST

/* A non-finite entry anywhere in a dense M, of odd or even size (the copy
 * into columns goes by 2 x 2 blocks, with a last row and column of their
 * own), is bad input on a cold solve; so on the warm start, whose check
 * comes later, and on the sparse back end, which makes no copy; the same M
 * with the entry finite is solved. */
START_TEST(dense_nonfinite_anywhere) {
  int n = 1 + _i % 5, at = _i / 5;
  if (at >= n * n) return;
  double M[25], q[5], z[5];
  for (int k = 0; k < n * n; k++) M[k] = k % (n + 1) == 0 ? 2.0 : 0.25;
  for (int i = 0; i < n; i++) q[i] = -1.0;
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  wham_lcp p = {n, 0, M, NULL, NULL, NULL, q};
  wham_lcp_options o = wham_lcp_options_default();
  o.backend = WHAM_LCP_BACKEND_DENSE;
  wham_lcp_report r;
  int basis[5];
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, NULL, basis, &r), WHAM_OK);
  ck_assert_int_eq(r.outcome, WHAM_LCP_SOLVED);
  M[at] = at % 2 ? NAN : -INFINITY;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_BAD_INPUT, "n = %d, entry %d: %s", n, at, wham_lcp_outcome_name(r.outcome));
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, basis, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_BAD_INPUT, "warm, n = %d, entry %d: %s", n, at, wham_lcp_outcome_name(r.outcome));
  /* the sparse back end checks the rows as it counts their nonzeros */
  o.backend = WHAM_LCP_BACKEND_SPARSE;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_BAD_INPUT, "sparse, n = %d, entry %d: %s", n, at, wham_lcp_outcome_name(r.outcome));
  wham_lcp_workspace_destroy(ws);
}
END_TEST

START_TEST(bad_inputs) {
  wham_lcp_workspace *ws = wham_lcp_workspace_create(4);
  double M[4] = {1, 0, 0, 1}, q[2] = {-1, -1}, z[2], w[2];
  wham_lcp_report r;
  wham_lcp p = {2, 0, M, NULL, NULL, NULL, q};
  switch (_i) {
    case 0: { double Mn[4] = {1, NAN, 0, 1}; p.M = Mn;
      ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, NULL, z, w, NULL, &r), WHAM_OK);
      ck_assert_int_eq(r.outcome, WHAM_LCP_BAD_INPUT); break; }
    case 1: { double qi[2] = {INFINITY, -1}; p.q = qi;
      ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, NULL, z, w, NULL, &r), WHAM_OK);
      ck_assert_int_eq(r.outcome, WHAM_LCP_BAD_INPUT); break; }
    case 2: p.n = -1;
      ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, NULL, z, w, NULL, &r), WHAM_OK);
      ck_assert_int_eq(r.outcome, WHAM_LCP_BAD_INPUT); break;
    case 3: p.q = NULL;
      ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, NULL, z, w, NULL, &r), WHAM_OK);
      ck_assert_int_eq(r.outcome, WHAM_LCP_BAD_INPUT); break;
    case 4: { int Mp[3] = {0, 1, 2}, Mi[2] = {0, 5}; double Mx[2] = {1, 1};
      wham_lcp ps = {2, 0, NULL, Mp, Mi, Mx, q};
      ck_assert_int_eq(wham_lcp_solve(ws, &ps, NULL, NULL, z, w, NULL, &r), WHAM_OK);
      ck_assert_int_eq(r.outcome, WHAM_LCP_BAD_INPUT); break; }
    case 5: { double big[36] = {0}, qb[6] = {0}; wham_lcp pb = {6, 0, big, NULL, NULL, NULL, qb};
      ck_assert_int_eq(wham_lcp_solve(ws, &pb, NULL, NULL, z, w, NULL, &r), WHAM_ERR_LIMIT); break; }
    case 6: ck_assert_int_eq(wham_lcp_solve(NULL, &p, NULL, NULL, z, w, NULL, &r), WHAM_ERR_INVALID_ARG);
      ck_assert_int_eq(wham_lcp_solve(ws, NULL, NULL, NULL, z, w, NULL, &r), WHAM_ERR_INVALID_ARG);
      ck_assert_int_eq(wham_lcp_solve(ws, &p, NULL, NULL, z, w, NULL, NULL), WHAM_ERR_INVALID_ARG); break;
    case 7: { int Mp[3] = {0, 2, 1}, Mi[2] = {0, 1}; double Mx[2] = {1, 1};
      wham_lcp ps = {2, 0, NULL, Mp, Mi, Mx, q};
      ck_assert_int_eq(wham_lcp_solve(ws, &ps, NULL, NULL, z, w, NULL, &r), WHAM_OK);
      ck_assert_int_eq(r.outcome, WHAM_LCP_BAD_INPUT); break; }
    case 8: { /* a mixed LCP whose equality block is singular: the start takes
               * z basic beside u, where the equality row forces z = -1 < 0:
               * no solution, a ray (settled by enumeration, n = 1); with the
               * equality row all zero (0 = 1) every basis holding u is
               * singular, and the row contradicts itself: no solution, a ray
               * with no ray vector; as 0 = 0 the row is redundant, but u's
               * column is not, so the solve stays singular */
      double A[1] = {0}, C[1] = {1}, D[1] = {1}, B[1] = {1}, a[1] = {1}, b[1] = {-1}, u[1];
      wham_mlcp m = {1, 1, A, C, D, B, a, b};
      ck_assert_int_eq(wham_mlcp_solve(ws, &m, NULL, NULL, u, z, w, NULL, &r), WHAM_OK);
      ck_assert_int_eq(r.outcome, WHAM_LCP_RAY_TERMINATION);
      double C0[1] = {0};
      m.C = C0;
      ck_assert_int_eq(wham_mlcp_solve(ws, &m, NULL, NULL, u, z, w, NULL, &r), WHAM_OK);
      ck_assert_int_eq(r.outcome, WHAM_LCP_RAY_TERMINATION);
      ck_assert_int_eq(r.redundant_rows, 1);
      ck_assert_ptr_null(wham_lcp_workspace_ray(ws, NULL));
      double a0[1] = {0};
      m.a = a0;
      ck_assert_int_eq(wham_mlcp_solve(ws, &m, NULL, NULL, u, z, w, NULL, &r), WHAM_OK);
      ck_assert_int_eq(r.outcome, WHAM_LCP_SINGULAR_BASIS);
      ck_assert_int_eq(r.redundant_rows, 1); break; }
    case 9: { double An[1] = {NAN}, C[1] = {1}, D[1] = {1}, B[1] = {1}, a[1] = {1}, b[1] = {-1}, u[1];
      wham_mlcp m = {1, 1, An, C, D, B, a, b};
      ck_assert_int_eq(wham_mlcp_solve(ws, &m, NULL, NULL, u, z, w, NULL, &r), WHAM_OK);
      ck_assert_int_eq(r.outcome, WHAM_LCP_BAD_INPUT); break; }
  }
  ck_assert(wham_lcp_workspace_create(-1) == NULL);
  wham_lcp_workspace_destroy(NULL);
  wham_lcp_workspace_destroy(ws);
}
END_TEST

/* A NaN or Inf anywhere in M is bad input for a warm start too (an Inf
 * times a positive z_j would pass a check of w alone), whichever
 * rows the given basis makes basic (the dense warm check reads all of M
 * only when half the rows or more are basic), and z is left as it was. */
START_TEST(warm_bad_input) {
  static const double M0[16] = {2, 1, 0, 0, 1, 2, 0, 0, 0, 0, 2, 1, 0, 0, 1, 2};
  static const double q[4] = {-1, -1, 1, -1};
  static const int bases[4][4] = {{1, 1, 0, 1}, {1, 0, 0, 0}, {0, 0, 0, 0}, {1, 1, 1, 1}};
  const double bad[3] = {NAN, INFINITY, -INFINITY};
  wham_lcp_workspace *ws = wham_lcp_workspace_create(4);
  wham_lcp_options o = wham_lcp_options_default();
  wham_lcp_report r;
  double M[16], z[4];
  int basis[4];
  wham_lcp p = {4, 0, M, NULL, NULL, NULL, q};
  memcpy(M, M0, sizeof M);
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, NULL, basis, &r), WHAM_OK);
  ck_assert_int_eq(r.outcome, WHAM_LCP_SOLVED);
  ck_assert_int_eq(basis[0] + basis[1] + basis[2] + basis[3], 3);
  for (int be = 0; be < 2; be++) {
    o.backend = be ? WHAM_LCP_BACKEND_DENSE : WHAM_LCP_BACKEND_AUTO;
    for (int b = 0; b < 4; b++) {
      /* the clean problem from this basis is solved */
      memcpy(M, M0, sizeof M);
      ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, bases[b], z, NULL, NULL, &r), WHAM_OK);
      ck_assert_int_eq(r.outcome, WHAM_LCP_SOLVED);
      ck_assert_double_eq_tol(z[0], 1.0 / 3.0, 1e-12);
      ck_assert_double_eq_tol(z[3], 0.5, 1e-12);
      for (int e = 0; e < 16; e++)
        for (int v = 0; v < 3; v++) {
          memcpy(M, M0, sizeof M);
          M[e] = bad[v];
          for (int i = 0; i < 4; i++) z[i] = 7.0;
          ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, bases[b], z, NULL, NULL, &r), WHAM_OK);
          ck_assert_msg(r.outcome == WHAM_LCP_BAD_INPUT, "backend %d basis %d entry %d value %g: %s", be, b, e,
                        bad[v], wham_lcp_outcome_name(r.outcome));
          ck_assert(isnan(r.residual));
          for (int i = 0; i < 4; i++) ck_assert_double_eq(z[i], 7.0);
        }
    }
  }
  wham_lcp_workspace_destroy(ws);
}
END_TEST

/* The check for numbers that are not finite goes sixteen entries a step
 * and adds them up; a NaN or Inf at any place of a 19 x 19 M (21 full
 * steps and a tail of 13) is bad input for a cold solve, a warm start from
 * a basis with two basic z (whose check reads M's other entries only to
 * test them), one from the answer's basis (12 basic: w over whole rows)
 * and one with all basic, and the sparse back end given the entries as
 * compressed columns. */
START_TEST(wide_nonfinite_anywhere) {
  enum { n = 19 };
  int at = _i / 3;
  double bad = _i % 3 == 0 ? NAN : _i % 3 == 1 ? INFINITY : -INFINITY;
  double M[n * n], q[n], z[n];
  for (int i = 0; i < n; i++) {
    q[i] = i % 3 ? -1.0 : 1.0;
    for (int j = 0; j < n; j++) M[i * n + j] = i == j ? 4.0 : (i + j) % 5 == 0 ? 0.5 : 0.0;
  }
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  wham_lcp_options o = wham_lcp_options_default();
  o.backend = WHAM_LCP_BACKEND_DENSE;
  wham_lcp_report r;
  int few[n], answer[n], most[n];
  wham_lcp p = {n, 0, M, NULL, NULL, NULL, q};
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, NULL, answer, &r), WHAM_OK);
  ck_assert_int_eq(r.outcome, WHAM_LCP_SOLVED);
  for (int i = 0; i < n; i++) {
    few[i] = i == 1 || i == 2;
    most[i] = 1;
  }
  M[at] = bad;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_BAD_INPUT, "cold, entry %d: %s", at, wham_lcp_outcome_name(r.outcome));
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, few, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_BAD_INPUT, "warm, two basic, entry %d: %s", at, wham_lcp_outcome_name(r.outcome));
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, answer, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_BAD_INPUT, "warm, the answer's basis, entry %d: %s", at,
                wham_lcp_outcome_name(r.outcome));
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, most, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_BAD_INPUT, "warm, all basic, entry %d: %s", at, wham_lcp_outcome_name(r.outcome));
  csc c = to_csc(n, M);
  wham_lcp pc = {n, 0, NULL, c.p, c.i, c.x, q};
  o.backend = WHAM_LCP_BACKEND_SPARSE;
  ck_assert_int_eq(wham_lcp_solve(ws, &pc, &o, NULL, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_msg(r.outcome == WHAM_LCP_BAD_INPUT, "sparse, entry %d: %s", at, wham_lcp_outcome_name(r.outcome));
  csc_free(&c);
  wham_lcp_workspace_destroy(ws);
}
END_TEST

/* Finite entries whose sum overflows are not bad input: a 20 x 20 M whose
 * last column is 1e308 in every row (z_20 = 0 in the answer, q_20 > 0)
 * is solved cold and warm on the dense back end and from compressed
 * columns on the sparse one, z = 1 on the other rows. */
START_TEST(huge_entries_not_bad_input) {
  enum { n = 20 };
  double M[n * n], q[n], z[n];
  for (int i = 0; i < n; i++) {
    q[i] = i == n - 1 ? 1.0 : -1.0;
    for (int j = 0; j < n; j++) M[i * n + j] = j == n - 1 ? 1e308 : i == j ? 1.0 : 0.0;
  }
  M[(n - 1) * n + n - 1] = 1.0; /* the last row is z_20's own */
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  wham_lcp_options o = wham_lcp_options_default();
  o.backend = _i ? WHAM_LCP_BACKEND_SPARSE : WHAM_LCP_BACKEND_DENSE;
  wham_lcp_report r;
  int basis[n];
  csc c = to_csc(n, M);
  wham_lcp pd = {n, 0, M, NULL, NULL, NULL, q}, pc = {n, 0, NULL, c.p, c.i, c.x, q};
  for (int form = 0; form < 2; form++) {
    const wham_lcp *p = form ? &pc : &pd;
    for (int warm = 0; warm < 2; warm++) {
      if (warm && _i) break; /* the warm start is the dense back end's */
      ck_assert_int_eq(wham_lcp_solve(ws, p, &o, warm ? basis : NULL, z, NULL, warm ? NULL : basis, &r), WHAM_OK);
      ck_assert_msg(r.outcome == WHAM_LCP_SOLVED, "backend %d form %d warm %d: %s", _i, form, warm,
                    wham_lcp_outcome_name(r.outcome));
      if (warm) ck_assert(r.warm_used);
      for (int i = 0; i < n; i++) ck_assert_double_eq(z[i], i == n - 1 ? 0.0 : 1.0);
    }
  }
  csc_free(&c);
  wham_lcp_workspace_destroy(ws);
}
END_TEST

START_TEST(outcome_names) {
  ck_assert_str_eq(wham_lcp_outcome_name(WHAM_LCP_SOLVED), "solved");
  ck_assert_str_eq(wham_lcp_outcome_name(WHAM_LCP_RAY_TERMINATION), "ray");
  ck_assert_str_eq(wham_lcp_outcome_name(WHAM_LCP_PIVOT_LIMIT), "pivot_limit");
  ck_assert_str_eq(wham_lcp_outcome_name(WHAM_LCP_SINGULAR_BASIS), "singular");
  ck_assert_str_eq(wham_lcp_outcome_name(WHAM_LCP_BAD_INPUT), "bad_input");
}
END_TEST

START_TEST(pivot_limit) {
  /* Murty n = 10 needs 1024 pivots */
  int n = 10;
  double M[100], q[10], z[10];
  for (int i = 0; i < n; i++) {
    q[i] = -1;
    for (int j = 0; j < n; j++) M[i * n + j] = i == j ? 1 : (j < i ? 2 : 0);
  }
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  wham_lcp p = {n, 0, M, NULL, NULL, NULL, q};
  wham_lcp_options o = wham_lcp_options_default();
  o.max_pivots = 100;
  wham_lcp_report r;
  ck_assert_int_eq(wham_lcp_solve(ws, &p, &o, NULL, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_int_eq(r.outcome, WHAM_LCP_PIVOT_LIMIT);
  ck_assert_int_eq(r.pivots, 100);
  wham_lcp_workspace_destroy(ws);
}
END_TEST

/* ---- mixed LCPs ------------------------------------------------------------- */

/* The velocity form of a contact time step, eq. (13): free block = the
 * body's velocities, A = mass matrix; its z must solve the pure LCP that
 * eliminating the velocities gives (same M and q as the generator's). */
START_TEST(mixed_random_pd) {
  rng_state = 9000 + _i;
  int nf = 1 + _i % 4, n = 2 + _i % 16, N = nf + n;
  double *G = malloc(sizeof(double) * N * N), *M = malloc(sizeof(double) * N * N), *q = malloc(sizeof(double) * N);
  for (int i = 0; i < N * N; i++) G[i] = urand(-1, 1);
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double s = 0;
      for (int k = 0; k < N; k++) s += G[k * N + i] * G[k * N + j];
      M[i * N + j] = s + (i == j ? 0.2 : 0);
    }
  for (int i = 0; i < N; i++) q[i] = urand(-2, 2);
  char name[64];
  snprintf(name, sizeof name, "mixed_pd_%d_nf%d_n%d", _i, nf, n);
  wham_lcp_outcome o = solve_all_ways(name, n, nf, M, q, NULL, NULL);
  ck_assert_msg(o == WHAM_LCP_SOLVED, "%s: %s", name, wham_lcp_outcome_name(o));
  /* the block form gives the same answer */
  double *A = malloc(sizeof(double) * nf * nf), *C = malloc(sizeof(double) * nf * n);
  double *D = malloc(sizeof(double) * n * nf), *B = malloc(sizeof(double) * n * n);
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double v = M[i * N + j];
      if (i < nf && j < nf) A[i * nf + j] = v;
      else if (i < nf) C[i * n + j - nf] = v;
      else if (j < nf) D[(i - nf) * nf + j] = v;
      else B[(i - nf) * n + j - nf] = v;
    }
  wham_mlcp m = {nf, n, A, C, D, B, q, q + nf};
  wham_lcp_workspace *ws = wham_lcp_workspace_create(N);
  double *u = malloc(sizeof(double) * nf), *z = malloc(sizeof(double) * n), *w = malloc(sizeof(double) * n);
  double *all = malloc(sizeof(double) * N);
  int *basis = malloc(sizeof(int) * n);
  wham_lcp_report r;
  ck_assert_int_eq(wham_mlcp_solve(ws, &m, NULL, NULL, u, z, w, basis, &r), WHAM_OK);
  ck_assert_int_eq(r.outcome, WHAM_LCP_SOLVED);
  memcpy(all, u, sizeof(double) * nf);
  memcpy(all + nf, z, sizeof(double) * n);
  ck_assert_msg(check_answer(n, nf, M, q, all) < 1e-9, "%s: block form answer wrong", name);
  ck_assert_int_eq(wham_mlcp_solve(ws, &m, NULL, basis, u, z, w, NULL, &r), WHAM_OK);
  ck_assert_int_eq(r.outcome, WHAM_LCP_SOLVED);
  ck_assert_int_eq(r.warm_used, 1);
  free(A); free(C); free(D); free(B); free(u); free(z); free(w); free(all); free(basis);
  wham_lcp_workspace_destroy(ws);
  free(G);
  free(M);
  free(q);
}
END_TEST

/* ---- the reader -------------------------------------------------------------- */

START_TEST(text_format) {
  wham_lcp_set *s = read_data_set("lcp/text_sample.lcp", 3);
  ck_assert_str_eq(wham_lcp_set_name(s, 1), "the same in sparse triplets");
  ck_assert_str_eq(wham_lcp_set_name(s, 2), "trivial: q >= 0");
  wham_lcp_workspace *ws = wham_lcp_workspace_create(2);
  double z[2];
  for (int i = 0; i < 2; i++) {
    wham_lcp_report r;
    ck_assert_int_eq(wham_lcp_solve(ws, wham_lcp_set_get(s, i), NULL, NULL, z, NULL, NULL, &r), WHAM_OK);
    ck_assert_int_eq(r.outcome, WHAM_LCP_SOLVED);
    ck_assert_double_eq_tol(z[0], 4.0 / 3, 1e-12);
    ck_assert_double_eq_tol(z[1], 7.0 / 3, 1e-12);
  }
  ck_assert_ptr_nonnull(wham_lcp_set_get(s, 0)->M);
  ck_assert_ptr_nonnull(wham_lcp_set_get(s, 1)->Mp);
  wham_lcp_workspace_destroy(ws);
  wham_lcp_set_destroy(s);
}
END_TEST

typedef struct badfile {
  const char *name, *text, *expect;
} badfile;

static const badfile BADFILES[] = {
  {"word_in_matrix", "2\n1 2\n3 x\n1 1\n", ":3: expected a number for an entry of M"},
  {"short_q", "# c\n2\n1 0\n0 1\n-1\n", ":6: end of file while reading an entry of q"},
  {"index_out_of_range", "2 1\n0 7 1.0\n1 1\n", ":2: a column index must be an integer in [0, 1]"},
  {"empty", "# nothing\n", ":1: no problem in file"},
  {"negative_size", "-3\n", ":1: the size n must be an integer"},
  /* found by fuzz_lcp_text: a few bytes claiming a huge n once asked for n^2 doubles */
  {"huge_n", "1\n2\n3\n# claims 33333 rows\n33333\n0\n", ":5: M and q: the file is too short for the 1111122222 numbers"},
  {"huge_nnz", "2 2000000000\n0 0 1\n", ":1: the triplets and q: the file is too short"},
};

START_TEST(text_format_errors) {
  const badfile *b = &BADFILES[_i];
  char path[] = "/tmp/wham_lcp_badXXXXXX";
  int fd = mkstemp(path);
  ck_assert_int_ge(fd, 0);
  ck_assert_int_eq((int)write(fd, b->text, strlen(b->text)), (int)strlen(b->text));
  close(fd);
  wham_lcp_set *s = (wham_lcp_set *)1;
  char err[256];
  wham_status st = wham_lcp_set_read(path, &s, err, sizeof err);
  unlink(path);
  ck_assert_int_eq(st, WHAM_ERR_PARSE);
  ck_assert_ptr_null(s);
  ck_assert_msg(strstr(err, b->expect) != NULL, "%s: message \"%s\"", b->name, err);
  ck_assert_int_eq(wham_lcp_set_read("/nonexistent/x.lcp", &s, err, sizeof err), WHAM_ERR_IO);
}
END_TEST

/* ---- the Siconos mixed LCPs --------------------------------------------- */

typedef struct sicm {
  const char *file;
  int nfree, n;
  int warm_may_pivot; /* its answer's basis is nearly singular (KLU's condition estimate about 1e10-1e13) */
} sicm;

/* Every file of Siconos' MLCP folder copied into tests/data/mlcp but the
 * rectangular one (refused, see mlcp_bad_inputs). PD, the diode bridges:
 * the free block A is singular (the cold start's basis [A 0; D I] is);
 * delta-sigma: the cold solve ends on a wrong basis with the default pivot
 * tolerance (see solve_finer in lcp.c). */
static const sicm SICONOS_MLCP[] = {
  {"Buck2_mlcp.dat", 20, 12, 0},        {"BuckConverter_mlcp.dat", 20, 12, 0}, {"BuckFirstStep_mlcp.dat", 20, 12, 0},
  {"PDSym_mlcp.dat", 3, 4, 0},          {"PD_mlcp.dat", 3, 4, 0},              {"RCD_mlcp.dat", 2, 1, 0},
  {"RLCD_mlcp.dat", 6, 2, 0},           {"deltasigma_mlcp.dat", 65, 156, 1},   {"deudeu_mlcp.dat", 1, 1, 0},
  {"diodeBridge20_mlcp.dat", 11, 20, 0}, {"diodeBridge40_mlcp.dat", 21, 40, 0}, {"diodeBridge_mlcp.dat", 3, 4, 0},
  {"m2n1_mlcp.dat", 1, 2, 0},           {"m3n2_mlcp.dat", 2, 3, 0},            {"relay2_mlcp.dat", 4, 2, 0},
  {"relay3_mlcp.dat", 4, 2, 0},
};

START_TEST(siconos_mlcp_instances) {
  const sicm *c = &SICONOS_MLCP[_i];
  const wham_lcp *p;
  wham_lcp_set *s = read_data_problem("mlcp", c->file, &p);
  ck_assert_int_eq(p->nfree, c->nfree);
  ck_assert_int_eq(p->n, c->n);
  warm_may_pivot = c->warm_may_pivot;
  wham_lcp_outcome o = solve_all_ways(c->file, p->n, p->nfree, p->M, p->q, NULL, NULL);
  warm_may_pivot = 0;
  ck_assert_msg(o == WHAM_LCP_SOLVED, "%s: %s", c->file, wham_lcp_outcome_name(o));
  wham_lcp_set_destroy(s);
}
END_TEST

/* Each file holds both of Siconos' storages of its problem: the whole
 * matrix with q (storage 1, what the reader takes) and the blocks A, B, C,
 * D, a, b (storage 2). The numbers of storage 2 alone, behind a header that
 * announces only it, must give the same problem. */
START_TEST(mlcp_storage2_equals_storage1) {
  const sicm *c = &SICONOS_MLCP[_i];
  char path[512], err[256];
  snprintf(path, sizeof path, "%s/mlcp/%s", WHAM_TEST_DATA, c->file);
  FILE *f = fopen(path, "rb");
  ck_assert_ptr_nonnull(f);
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *text = malloc((size_t)len + 1);
  ck_assert_uint_eq(fread(text, 1, (size_t)len, f), (size_t)len);
  fclose(f);
  text[len] = 0;
  /* skip storage 1 token by token: flags, n, m, the block starts up to
   * n + m, one flag per block, storage type, sizes, "rows cols", M, q */
  int N = c->nfree + c->n;
  char *cur = text, *end;
  for (int k = 0; k < 4; k++) strtod(cur, &end), cur = end;
  int blocks = -1;
  for (double v = -1; v < N; blocks++) v = strtod(cur, &end), cur = end;
  long skip = blocks + 5 + (long)N * N + N;
  for (long k = 0; k < skip; k++) {
    strtod(cur, &end);
    ck_assert_ptr_ne(end, cur);
    cur = end;
  }
  char head[64];
  int hl = snprintf(head, sizeof head, "0 1 %d %d ", c->nfree, c->n);
  size_t rest = strlen(cur);
  char *only2 = malloc((size_t)hl + rest + 1);
  memcpy(only2, head, (size_t)hl);
  memcpy(only2 + hl, cur, rest + 1);
  wham_lcp_set *a, *b;
  ck_assert_msg(wham_lcp_set_read(path, &a, err, sizeof err) == WHAM_OK, "%s", err);
  ck_assert_msg(wham_lcp_set_parse(only2, (size_t)hl + rest, "storage2.dat", &b, err, sizeof err) == WHAM_OK, "%s",
                err);
  const wham_lcp *pa = wham_lcp_set_get(a, 0), *pb = wham_lcp_set_get(b, 0);
  ck_assert_int_eq(pb->nfree, c->nfree);
  ck_assert_int_eq(pb->n, c->n);
  for (int k = 0; k < N * N; k++) ck_assert_msg(pa->M[k] == pb->M[k], "%s: M[%d][%d]", c->file, k / N, k % N);
  for (int k = 0; k < N; k++) ck_assert_msg(pa->q[k] == pb->q[k], "%s: q[%d]", c->file, k);
  wham_lcp_set_destroy(a);
  wham_lcp_set_destroy(b);
  free(only2);
  free(text);
}
END_TEST

/* A random monotone MLCP with a singular free block (nf = 4, n = 15; A =
 * K K' with K of rank 1, D = -C', B = L L' + I/10), written out to the
 * digit: the cold start's search for rows that complete A follows its null
 * vectors, and rounding let it take a row that raises the rank of this
 * nearly singular block by less than two, so that the block it chose was
 * singular and the solve ended so without a pivot. The chosen block is now
 * checked by an elimination of its own, and the search run again the slow
 * way when it fails: solved, as before the null vectors. (Of 20,000 such
 * random problems 17 mixed starts fell back; two other problems, nearly
 * singular enough for the back ends to disagree on them, ended singular
 * before and now in a ray and in an answer.) */
typedef struct mstart {
  const char *file;
  wham_lcp_outcome outcome;
} mstart;
static const mstart MIXED_START[] = {
    {"random_singular_free_2786_mlcp.dat", WHAM_LCP_SOLVED},
};

START_TEST(mixed_start_checked) {
  const mstart *c = &MIXED_START[_i];
  const wham_lcp *p;
  wham_lcp_set *s = read_data_problem("mlcp", c->file, &p);
  wham_lcp_outcome o = solve_all_ways(c->file, p->n, p->nfree, p->M, p->q, NULL, NULL);
  ck_assert_msg(o == c->outcome, "%s: %s, expected %s", c->file, wham_lcp_outcome_name(o),
                wham_lcp_outcome_name(c->outcome));
  wham_lcp_set_destroy(s);
}
END_TEST

/* A mixed start that finds no nonsingular block (the free block's
 * deficiency is more than the complementarity rows can mend) is a search
 * of fixed tolerances: the retries with more refactorizations and with a
 * finer zero_tol would repeat it to the same end, and are not run; the
 * redundant-row path then answers. Before, the hand-made files took 5 and
 * 4 factorizations (four searches each), now 2 and 1. */
typedef struct nostart {
  const char *file;
  wham_lcp_outcome outcome;
  int max_refactorizations;
} nostart;
static const nostart NO_START[] = {
    {"handmade_redundant_row.dat", WHAM_LCP_SOLVED, 2},
    {"handmade_contradicting_rows.dat", WHAM_LCP_RAY_TERMINATION, 1},
};

START_TEST(mixed_no_start_not_retried) {
  const nostart *c = &NO_START[_i];
  const wham_lcp *p;
  wham_lcp_set *s = read_data_problem("mlcp", c->file, &p);
  int N = p->n + p->nfree;
  wham_lcp_workspace *ws = wham_lcp_workspace_create(N);
  double *z = malloc(sizeof *z * (size_t)N);
  ck_assert(ws && z);
  wham_lcp_report r;
  ck_assert_int_eq(wham_lcp_solve(ws, p, NULL, NULL, z, NULL, NULL, &r), WHAM_OK);
  ck_assert_msg(r.outcome == c->outcome, "%s: %s", c->file, wham_lcp_outcome_name(r.outcome));
  ck_assert_int_eq(r.redundant_rows, 1);
  ck_assert_msg(r.refactorizations <= c->max_refactorizations, "%s: %d factorizations", c->file,
                r.refactorizations);
  if (r.outcome == WHAM_LCP_SOLVED) ck_assert(check_answer(p->n, p->nfree, p->M, p->q, z) < 1e-9);
  free(z);
  wham_lcp_workspace_destroy(ws);
  wham_lcp_set_destroy(s);
}
END_TEST

/* A mixed LCP whose free block is singular, A = [1 1; 1 1]: the cold
 * start's basis [A 0; D I] cannot be factored, but M's principal block on
 * the free rows and the complementarity row is (det 1). The one solution:
 * u1 + u2 + z = 2, u1 + u2 = 1, w = -u1 + z = 0, so u = (1, 0), z = 1. */
START_TEST(mixed_singular_free_block) {
  const double M[9] = {1, 1, 1, 1, 1, 0, -1, 0, 1}, q[3] = {-2, -1, 0};
  ck_assert_double_eq(M[0] * M[4] - M[1] * M[3], 0.0);
  double z[3];
  ck_assert_int_eq(solve_all_ways("singular free block", 1, 2, M, q, z, NULL), WHAM_LCP_SOLVED);
  ck_assert_double_eq_tol(z[0], 1.0, 1e-12);
  ck_assert_double_eq_tol(z[1], 0.0, 1e-12);
  ck_assert_double_eq_tol(z[2], 1.0, 1e-12);
  /* the same through the blocks of eq. (13) */
  const double A[4] = {1, 1, 1, 1}, C[2] = {1, 0}, D[2] = {-1, 0}, B[1] = {1}, a[2] = {-2, -1}, b[1] = {0};
  wham_mlcp mp = {2, 1, A, C, D, B, a, b};
  wham_lcp_workspace *ws = wham_lcp_workspace_create(3);
  double u[2], zz[1], w[1];
  wham_lcp_report r;
  ck_assert_int_eq(wham_mlcp_solve(ws, &mp, NULL, NULL, u, zz, w, NULL, &r), WHAM_OK);
  ck_assert_int_eq(r.outcome, WHAM_LCP_SOLVED);
  ck_assert_double_eq_tol(u[0], 1.0, 1e-12);
  ck_assert_double_eq_tol(u[1], 0.0, 1e-12);
  ck_assert_double_eq_tol(zz[0], 1.0, 1e-12);
  ck_assert_double_eq_tol(w[0], 0.0, 1e-12);
  wham_lcp_workspace_destroy(ws);
}
END_TEST

/* The natural-map residual counts a value that is not finite as infinitely
 * wrong: an infinite z_0 whose column has no entry in its own row leaves
 * w_0 = q_0 = 0, and min(z_0, w_0) = 0 would have passed it (the fuzzer
 * found the solver calling such a point solved). */
START_TEST(residual_not_finite) {
  int Mp[3] = {0, 1, 1}, Mi[1] = {1};
  double Mx[1] = {1.0}, q[2] = {0.0, 0.0};
  wham_lcp p = {2, 0, NULL, Mp, Mi, Mx, q};
  double z[2] = {INFINITY, 0.0};
  ck_assert(isinf(wham_lcp_residual(&p, z)));
  z[0] = NAN;
  ck_assert(!(wham_lcp_residual(&p, z) < INFINITY));
  z[0] = 1.0;
  ck_assert_double_eq(wham_lcp_residual(&p, z), 0.0);
}
END_TEST

/* The row-major N x N M (N = nf + m) of a monotone mixed LCP built like a
 * circuit's: A = K K' + a0 I (K nf x r), C random (drawn here), D = -C',
 * B = L L' + I/10 (L m x m), so that M + M' = [2A 0; 0 2B] is positive
 * semidefinite. */
static void monotone_mlcp(double *M, int nf, int m, const double *K, int r, double a0, const double *L) {
  int N = nf + m;
  for (int i = 0; i < nf; i++)
    for (int j = 0; j < nf; j++) {
      double v = i == j ? a0 : 0.0;
      for (int k = 0; k < r; k++) v += K[i * r + k] * K[j * r + k];
      M[i * N + j] = v;
    }
  for (int i = 0; i < nf; i++)
    for (int j = 0; j < m; j++) {
      double c = urand(-1, 1);
      M[i * N + nf + j] = c;
      M[(nf + j) * N + i] = -c;
    }
  for (int i = 0; i < m; i++)
    for (int j = 0; j < m; j++) {
      double v = i == j ? 0.1 : 0.0;
      for (int k = 0; k < m; k++) v += L[i * m + k] * L[j * m + k];
      M[(nf + i) * N + nf + j] = v;
    }
}

/* Random monotone mixed LCPs whose free block is singular, built like a
 * circuit's: A = K K' of rank r < nf (positive semidefinite), C random, D =
 * -C', B = L L' + I/10, so M + M' = [2A 0; 0 2B] is positive semidefinite;
 * M's free columns [A; -C'] are independent (C' is one to one on A's null
 * space when m >= nf), but the cold start's basis [A 0; D I] is singular.
 * q comes from a chosen answer (u*, z*, w*), z* and w* complementary, so a
 * solution exists, and Lemke on a monotone problem ends on one. */
START_TEST(random_singular_free_block) {
  rng_state = 5000 + _i;
  int nf = 2 + _i % 6, m = nf + (_i / 6) % 6, N = nf + m;
  int r = 1 + _i % (nf - 1); /* rank of A, below nf */
  double *K = malloc(sizeof(double) * nf * r), *L = malloc(sizeof(double) * m * m);
  double *M = calloc((size_t)N * N, sizeof(double)), *q = malloc(sizeof(double) * N), *x = malloc(sizeof(double) * N);
  for (int k = 0; k < nf * r; k++) K[k] = urand(-1, 1);
  for (int k = 0; k < m * m; k++) L[k] = urand(-1, 1);
  monotone_mlcp(M, nf, m, K, r, 0.0, L);
  /* the free block really is singular: its rank, by elimination here */
  {
    double A[64];
    for (int i = 0; i < nf; i++)
      for (int j = 0; j < nf; j++) A[i * nf + j] = M[i * N + j];
    int rank = 0;
    for (int c = 0; c < nf && rank < nf; c++) {
      int p = -1;
      double best = 1e-9;
      for (int i = rank; i < nf; i++)
        if (fabs(A[i * nf + c]) > best) { best = fabs(A[i * nf + c]); p = i; }
      if (p < 0) continue;
      for (int j = 0; j < nf; j++) { double t = A[rank * nf + j]; A[rank * nf + j] = A[p * nf + j]; A[p * nf + j] = t; }
      for (int i = rank + 1; i < nf; i++) {
        double f = A[i * nf + c] / A[rank * nf + c];
        for (int j = 0; j < nf; j++) A[i * nf + j] -= f * A[rank * nf + j];
      }
      rank++;
    }
    ck_assert_int_lt(rank, nf);
  }
  /* an answer: u* free, z* and w* complementary */
  for (int i = 0; i < N; i++) x[i] = i < nf ? urand(-1, 1) : (urand(0, 1) < 0.5 ? urand(0.1, 1) : 0.0);
  for (int i = 0; i < N; i++) {
    double v = 0;
    for (int j = 0; j < N; j++) v += M[i * N + j] * x[j];
    double w = i < nf ? 0.0 : (x[i] > 0 ? 0.0 : urand(0.1, 1));
    q[i] = w - v;
  }
  char name[64];
  snprintf(name, sizeof name, "singular_free_%d_nf%d_m%d_r%d", _i, nf, m, r);
  wham_lcp_outcome o = solve_all_ways(name, m, nf, M, q, NULL, NULL);
  ck_assert_msg(o == WHAM_LCP_SOLVED, "%s: %s", name, wham_lcp_outcome_name(o));
  free(K);
  free(L);
  free(M);
  free(q);
  free(x);
}
END_TEST

/* ---- mixed LCPs with redundant equality rows ------------------------------- */

/* An MLCP solved every way the library offers: wham_lcp_solve dense and
 * sparse, cold and warm-started from the dense answer's basis, and
 * wham_mlcp_solve from the blocks, cold and warm. Each must end in expect
 * with rep.redundant_rows == rows; a solved answer must pass check_answer
 * on the whole problem (the dropped rows too), and its z and w, which are
 * unique for these problems, must agree between the ways (u is not unique
 * and is not compared here). contradicts: the rows contradict each other,
 * so a ray outcome comes with no ray. z_out (N entries, optional) gets the
 * dense cold answer. */
static void redundant_ways(const char *what, int n, int nf, const double *M, const double *q, wham_lcp_outcome expect,
                           int rows, int contradicts, double *z_out) {
  int N = n + nf;
  wham_lcp_workspace *ws = wham_lcp_workspace_create(N);
  ck_assert_ptr_nonnull(ws);
  double *z0 = malloc(sizeof(double) * N), *w0 = malloc(sizeof(double) * N);
  double *z = malloc(sizeof(double) * N), *w = malloc(sizeof(double) * N);
  int *basis = malloc(sizeof(int) * (n + 1)), *basis2 = malloc(sizeof(int) * (n + 1));
  csc c = to_csc(N, M);
  double *A = malloc(sizeof(double) * (nf * nf + 1)), *C = malloc(sizeof(double) * (nf * n + 1));
  double *D = malloc(sizeof(double) * (n * nf + 1)), *B = malloc(sizeof(double) * (n * n + 1));
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double v = M[i * N + j];
      if (i < nf && j < nf) A[i * nf + j] = v;
      else if (i < nf) C[i * n + j - nf] = v;
      else if (j < nf) D[(i - nf) * nf + j] = v;
      else B[(i - nf) * n + j - nf] = v;
    }
  wham_mlcp mb = {nf, n, A, C, D, B, q, q + nf};
  wham_lcp pd = {n, nf, M, NULL, NULL, NULL, q}, ps = {n, nf, NULL, c.p, c.i, c.x, q};
  static const char *way[6] = {"dense cold", "sparse cold", "blocks cold", "dense warm", "sparse warm", "blocks warm"};
  for (int k = 0; k < 6; k++) {
    wham_lcp_options o = wham_lcp_options_default();
    o.backend = k % 3 == 1 ? WHAM_LCP_BACKEND_SPARSE : WHAM_LCP_BACKEND_DENSE;
    const int *bin = k >= 3 ? basis : NULL;
    if (k >= 3 && expect != WHAM_LCP_SOLVED) break;
    wham_lcp_report r;
    for (int i = 0; i < n; i++) basis2[i] = -1;
    if (k % 3 == 2) {
      ck_assert_int_eq(wham_mlcp_solve(ws, &mb, &o, bin, z, z + nf, w + nf, basis2, &r), WHAM_OK);
      /* w on the equality rows, from the answer */
      for (int i = 0; i < nf; i++) {
        long double s = q[i];
        for (int j = 0; j < N; j++) s += (long double)M[i * N + j] * z[j];
        w[i] = (double)s;
      }
    } else {
      ck_assert_int_eq(wham_lcp_solve(ws, k % 3 ? &ps : &pd, &o, bin, z, w, basis2, &r), WHAM_OK);
    }
    ck_assert_msg(r.outcome == expect, "%s, %s: %s, expected %s", what, way[k], wham_lcp_outcome_name(r.outcome),
                  wham_lcp_outcome_name(expect));
    ck_assert_msg(r.redundant_rows == rows, "%s, %s: %d redundant rows, expected %d", what, way[k], r.redundant_rows,
                  rows);
    ck_assert_int_eq(r.backend_used, k % 3 == 1 ? WHAM_LCP_BACKEND_SPARSE : WHAM_LCP_BACKEND_DENSE);
    if (expect != WHAM_LCP_SOLVED) {
      if (contradicts) ck_assert_ptr_null(wham_lcp_workspace_ray(ws, NULL));
      for (int i = 0; i < n; i++) ck_assert_int_eq(basis2[i], 0);
      continue;
    }
    double v = check_answer(n, nf, M, q, z);
    ck_assert_msg(v < 1e-9, "%s, %s: the answer violates the whole problem by %g", what, way[k], v);
    ck_assert_msg(r.residual <= 1e-9 * 1e6, "%s, %s: residual %g", what, way[k], r.residual);
    for (int i = 0; i < n; i++) ck_assert_msg(basis2[i] == 0 || basis2[i] == 1, "%s: basis", what);
    if (k == 0) {
      memcpy(z0, z, sizeof(double) * N);
      memcpy(w0, w, sizeof(double) * N);
      memcpy(basis, basis2, sizeof(int) * n);
      if (z_out) memcpy(z_out, z, sizeof(double) * N);
      continue;
    }
    if (k >= 3) ck_assert_msg(r.warm_used == 1, "%s, %s: warm start not used", what, way[k]);
    /* the dense warm start takes the answer by elimination on the reduced
     * problem's principal block, without a pivot */
    if (k == 3 || k == 5) ck_assert_msg(r.pivots == 0, "%s, %s: %d pivots", what, way[k], r.pivots);
    for (int i = nf; i < N; i++) {
      double sz = 1e-8 * (1 + fabs(z0[i])), sw = 1e-8 * (1 + fabs(w0[i]));
      ck_assert_msg(fabs(z[i] - z0[i]) <= sz, "%s, %s: z_%d = %.17g, dense cold %.17g", what, way[k], i - nf, z[i],
                    z0[i]);
      ck_assert_msg(fabs(w[i] - w0[i]) <= sw, "%s, %s: w_%d = %.17g, dense cold %.17g", what, way[k], i - nf, w[i],
                    w0[i]);
    }
  }
  csc_free(&c);
  free(A); free(C); free(D); free(B);
  free(z0); free(w0); free(z); free(w); free(basis); free(basis2);
  wham_lcp_workspace_destroy(ws);
}

/* y proves the equality rows inconsistent: y'M[0:nf, :] = 0 (to rounding)
 * and y'q[0:nf] far from 0, so no (u, z) satisfies them. */
static int equality_certificate(int n, int nf, const double *M, const double *q, const double *y) {
  int N = n + nf;
  double ymax = 0, mmax = 0, g = 0;
  for (int i = 0; i < nf; i++) ymax = fmax(ymax, fabs(y[i]));
  for (int k = 0; k < nf * N; k++) mmax = fmax(mmax, fabs(M[k]));
  for (int j = 0; j < N; j++) {
    long double s = 0;
    for (int i = 0; i < nf; i++) s += (long double)y[i] * M[i * N + j];
    if (fabsl(s) > 1e-12L * mmax * ymax * nf) return 0;
  }
  for (int i = 0; i < nf; i++) g += y[i] * q[i];
  return ymax > 0 && fabs(g) > 1e-6 * ymax;
}

/* A hand-built MLCP with its constraint row written twice: free u = (v,
 * l1, l2), rows 2v - l1 - l2 - z - 1 = 0, v - 1 = 0 twice, and w = v + z -
 * 3. So v = 1, w = z - 2 forces z = 2, w = 0, and l1 + l2 = -1, whose
 * minimum-norm choice is l1 = l2 = -1/2. With the copy's constant changed
 * (v - 1.5 = 0) the rows contradict each other: (0, 1, -1) proves it. The
 * copy may be written times s2, constant included. */
typedef struct dup_case {
  const char *name;
  double q2;
  double s2; /* the copy written times s2 (its constant too) */
  wham_lcp_outcome outcome;
} dup_case;

static const dup_case DUP_CASES[] = {
  {"duplicated_row_consistent", -1.0, 1.0, WHAM_LCP_SOLVED},
  {"duplicated_row_inconsistent", -1.5, 1.0, WHAM_LCP_RAY_TERMINATION},
  {"duplicated_row_off_by_rounding", -1.0 - 1e-13, 1.0, WHAM_LCP_SOLVED},
  /* squares of such entries overflow: the rank search scales each row */
  {"duplicated_row_times_1e180", -1.0, 1e180, WHAM_LCP_SOLVED},
  {"duplicated_row_times_1e180_inconsistent", -1.5, 1e180, WHAM_LCP_RAY_TERMINATION},
};

START_TEST(mlcp_duplicated_row) {
  const dup_case *c = &DUP_CASES[_i];
  double M[16] = {2, -1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1};
  M[8] = c->s2;
  double q[4] = {-1, -1, c->q2 * c->s2, -3}, z[4];
  redundant_ways(c->name, 1, 3, M, q, c->outcome, 1, c->outcome != WHAM_LCP_SOLVED, z);
  if (c->outcome == WHAM_LCP_SOLVED) {
    const double expect[4] = {1.0, -0.5, -0.5, 2.0};
    for (int i = 0; i < 4; i++)
      ck_assert_msg(fabs(z[i] - expect[i]) < 1e-12, "%s: x_%d = %.17g, expected %g", c->name, i, z[i], expect[i]);
    /* the blocks give the same minimum-norm u */
    const double A[9] = {2, -1, -1, 1, 0, 0, c->s2, 0, 0}, Cb[3] = {-1, 0, 0}, D[3] = {1, 0, 0}, B[1] = {1};
    wham_mlcp mb = {3, 1, A, Cb, D, B, q, q + 3};
    wham_lcp_workspace *ws = wham_lcp_workspace_create(4);
    double u[3], zz[1], w[1];
    wham_lcp_report r;
    ck_assert_int_eq(wham_mlcp_solve(ws, &mb, NULL, NULL, u, zz, w, NULL, &r), WHAM_OK);
    ck_assert_int_eq(r.outcome, WHAM_LCP_SOLVED);
    for (int i = 0; i < 3; i++) ck_assert_double_eq_tol(u[i], expect[i], 1e-12);
    ck_assert_double_eq_tol(zz[0], 2.0, 1e-12);
    ck_assert_double_eq_tol(w[0], 0.0, 1e-12);
    wham_lcp_workspace_destroy(ws);
  } else {
    const double y[3] = {0, 1, -1 / c->s2};
    ck_assert(equality_certificate(1, 3, M, q, y));
  }
}
END_TEST

/* Random monotone MLCPs (sizes nf0 1-5, n 2-10, d 1-3 dependent rows; the
 * last 8 cases nf0 10-45, n 20-90, d 2-6) (A = K K' + I/5, D = -C', B = L L' + I/10: M + M'
 * is positive definite, so z and w are unique) with d equality rows added
 * that are random combinations of the others (some plain copies), and as
 * many free variables whose columns are combinations of the others: M =
 * L0 M0 R0 with L0 = [I; S'] on the rows and R0 = [I T] on the columns,
 * then the free rows and free columns shuffled. q = L0 q0 is consistent;
 * the odd cases change one added row's constant, which the combination y
 * = (-S_t, 1) then shows inconsistent. */
START_TEST(mlcp_random_combination_rows) {
  rng_state = 7100 + _i;
  int inconsistent = _i % 2, big = _i >= 48;
  int nf0 = 1 + (_i / 2) % 5, n = 2 + (_i * 7) % 9, d = 1 + (_i / 3) % 3;
  if (big) { /* the dense back end scales the columns of the larger ones (N > 100) */
    nf0 = 10 + 5 * (_i - 48);
    n = 20 + 10 * (_i - 48);
    d = 2 + (_i - 48) % 5;
  }
  int N0 = nf0 + n, nf = nf0 + d, N = nf + n;
  double *M0 = calloc((size_t)N0 * N0, sizeof(double)), *q0 = malloc(sizeof(double) * N0);
  double *K = malloc(sizeof(double) * nf0 * nf0), *L = malloc(sizeof(double) * n * n);
  for (int k = 0; k < nf0 * nf0; k++) K[k] = urand(-1, 1);
  for (int k = 0; k < n * n; k++) L[k] = urand(-1, 1);
  monotone_mlcp(M0, nf0, n, K, nf0, 0.2, L);
  for (int i = 0; i < N0; i++) q0[i] = urand(-2, 2);
  /* S (nf0 x d) for the rows, T (nf0 x d) for the columns: a copy of one
   * row (column) for the first added one of every third case, else random */
  double *S = calloc((size_t)nf0 * d, sizeof(double)), *T = calloc((size_t)nf0 * d, sizeof(double));
  for (int t = 0; t < d; t++)
    for (int k = 0; k < nf0; k++) {
      int copy = t == 0 && _i % 3 == 0;
      S[k * d + t] = copy ? (k == _i % nf0) : urand(-1.5, 1.5);
      T[k * d + t] = copy ? (k == (_i + 1) % nf0) : urand(-1.5, 1.5);
    }
  /* Lrow (N x N0) and Rcol (N0 x N) in the unshuffled order: free rows
   * (base, then added), complementarity rows */
  double *Lr = calloc((size_t)N * N0, sizeof(double)), *Rc = calloc((size_t)N0 * N, sizeof(double));
  for (int i = 0; i < nf0; i++) Lr[i * N0 + i] = 1;
  for (int t = 0; t < d; t++)
    for (int k = 0; k < nf0; k++) Lr[(nf0 + t) * N0 + k] = S[k * d + t];
  for (int i = 0; i < n; i++) Lr[(nf + i) * N0 + nf0 + i] = 1;
  for (int j = 0; j < nf0; j++) Rc[j * N + j] = 1;
  for (int t = 0; t < d; t++)
    for (int k = 0; k < nf0; k++) Rc[k * N + nf0 + t] = T[k * d + t];
  for (int j = 0; j < n; j++) Rc[(nf0 + j) * N + nf + j] = 1;
  /* a random order of the free rows and another of the free columns */
  int *pr = malloc(sizeof(int) * nf), *pc = malloc(sizeof(int) * nf);
  for (int i = 0; i < nf; i++) pr[i] = pc[i] = i;
  for (int i = nf - 1; i > 0; i--) {
    int a = (int)urand(0, i + 1), b = (int)urand(0, i + 1), x;
    if (a > i) a = i;
    if (b > i) b = i;
    x = pr[i]; pr[i] = pr[a]; pr[a] = x;
    x = pc[i]; pc[i] = pc[b]; pc[b] = x;
  }
  double *M = malloc(sizeof(double) * N * N), *q = malloc(sizeof(double) * N), *LM = malloc(sizeof(double) * N * N0);
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N0; j++) {
      double v = 0;
      for (int k = 0; k < N0; k++) v += Lr[i * N0 + k] * M0[k * N0 + j];
      LM[i * N0 + j] = v;
    }
  for (int i = 0; i < N; i++) {
    int si = i < nf ? pr[i] : i;
    double v = 0;
    for (int k = 0; k < N0; k++) v += Lr[si * N0 + k] * q0[k];
    q[i] = v;
    for (int j = 0; j < N; j++) {
      int sj = j < nf ? pc[j] : j;
      double s = 0;
      for (int k = 0; k < N0; k++) s += LM[si * N0 + k] * Rc[k * N + sj];
      M[i * N + j] = s;
    }
  }
  /* where the first added row went, and the combination that gives it */
  int row_t = -1;
  for (int i = 0; i < nf; i++)
    if (pr[i] == nf0) row_t = i;
  double *y = calloc((size_t)nf, sizeof(double));
  for (int i = 0; i < nf; i++) {
    if (pr[i] < nf0) y[i] = -S[pr[i] * d + 0];
    if (pr[i] == nf0) y[i] = 1;
  }
  if (inconsistent) q[row_t] += 1e-3 * (1 + fabs(q[row_t]));
  char name[96];
  snprintf(name, sizeof name, "random_combination_%d_nf%d+%d_n%d_%s", _i, nf0, d, n,
           inconsistent ? "inconsistent" : "consistent");
  if (inconsistent) ck_assert_msg(equality_certificate(n, nf, M, q, y), "%s: no certificate", name);
  double *x = malloc(sizeof(double) * N);
  redundant_ways(name, n, nf, M, q, inconsistent ? WHAM_LCP_RAY_TERMINATION : WHAM_LCP_SOLVED, d, inconsistent, x);
  if (!inconsistent) {
    /* u is the minimum-norm choice: orthogonal to every null vector of the
     * free columns, (-T_t, e_t) in the shuffled order */
    for (int t = 0; t < d; t++) {
      double dot = 0, nu = 0, nv = 0;
      for (int j = 0; j < nf; j++) {
        double v = pc[j] < nf0 ? -T[pc[j] * d + t] : (pc[j] == nf0 + t ? 1.0 : 0.0);
        dot += v * x[j];
        nu += x[j] * x[j];
        nv += v * v;
      }
      ck_assert_msg(fabs(dot) <= 1e-9 * (1 + sqrt(nu * nv)), "%s: u . null vector %d = %g", name, t, dot);
    }
  }
  free(x);
  free(M0); free(q0); free(K); free(L); free(S); free(T); free(Lr); free(Rc); free(pr); free(pc);
  free(M); free(q); free(LM); free(y);
}
END_TEST

/* lcpgen_polygon's box in the velocity form with a slider closing a loop
 * through the world, the loop written once and twice (the copy going round
 * the other way, -G v+ = 0): twice, the outcome, z, w and the velocity v+
 * must be those of once (the second multiplier only splits the first's
 * impulse, and the minimum-norm split is half each); with the copy's
 * constant off by 1e-2 m/s the rows contradict each other: (0.., 1, 1)
 * proves it. */
START_TEST(mlcp_contact_loop_twice) {
  int nc = 4 + _i % 2, seed = 300 + _i;
  lcpgen_mlcp once, twice, off;
  ck_assert_int_eq(lcpgen_polygon_loop((uint64_t)seed, nc, 1, 0.0, &once), 0);
  ck_assert_int_eq(lcpgen_polygon_loop((uint64_t)seed, nc, 2, 0.0, &twice), 0);
  ck_assert_int_eq(lcpgen_polygon_loop((uint64_t)seed, nc, 2, 1e-2, &off), 0);
  int n = once.n, N1 = once.nf + n, N2 = twice.nf + n;
  wham_lcp_workspace *ws = wham_lcp_workspace_create(N1);
  double *z1 = malloc(sizeof(double) * N1), *w1 = malloc(sizeof(double) * N1);
  double *z2 = malloc(sizeof(double) * N2), *w2 = malloc(sizeof(double) * N2);
  wham_lcp p1 = {n, once.nf, once.M, NULL, NULL, NULL, once.q};
  wham_lcp_report r;
  ck_assert_int_eq(wham_lcp_solve(ws, &p1, NULL, NULL, z1, w1, NULL, &r), WHAM_OK);
  wham_lcp_outcome o1 = r.outcome;
  ck_assert_int_eq(r.redundant_rows, 0);
  ck_assert_msg(o1 == WHAM_LCP_SOLVED || o1 == WHAM_LCP_RAY_TERMINATION, "once: %s", wham_lcp_outcome_name(o1));
  char name[64];
  snprintf(name, sizeof name, "contact_loop_twice_%d_c%d", seed, nc);
  redundant_ways(name, n, twice.nf, twice.M, twice.q, o1, 1, 0, z2);
  if (o1 == WHAM_LCP_SOLVED) {
    ck_assert_msg(check_answer(n, once.nf, once.M, once.q, z1) < 1e-9, "%s: once", name);
    for (int i = 0; i < N2; i++) {
      long double s = twice.q[i];
      for (int j = 0; j < N2; j++) s += (long double)twice.M[(size_t)i * N2 + j] * z2[j];
      w2[i] = (double)s;
    }
    for (int k = 0; k < 3; k++)
      ck_assert_msg(fabs(z2[k] - z1[k]) <= 1e-9 * (1 + fabs(z1[k])), "%s: v+_%d %.17g, once %.17g", name, k, z2[k],
                    z1[k]);
    ck_assert_msg(fabs(z2[3] - 0.5 * z1[3]) <= 1e-9 * (1 + fabs(z1[3])) &&
                      fabs(z2[4] + 0.5 * z1[3]) <= 1e-9 * (1 + fabs(z1[3])),
                  "%s: multipliers %g, %g of once's %g", name, z2[3], z2[4], z1[3]);
    for (int i = 0; i < n; i++) {
      ck_assert_msg(fabs(z2[twice.nf + i] - z1[once.nf + i]) <= 1e-9 * (1 + fabs(z1[once.nf + i])), "%s: z_%d", name,
                    i);
      ck_assert_msg(fabs(w2[twice.nf + i] - w1[once.nf + i]) <= 1e-9 * (1 + fabs(w1[once.nf + i])), "%s: w_%d", name,
                    i);
    }
  }
  double y[5] = {0, 0, 0, 1, 1};
  ck_assert(equality_certificate(n, off.nf, off.M, off.q, y));
  snprintf(name, sizeof name, "contact_loop_contradicting_%d_c%d", seed, nc);
  redundant_ways(name, n, off.nf, off.M, off.q, WHAM_LCP_RAY_TERMINATION, 1, 1, NULL);
  free(z1); free(w1); free(z2); free(w2);
  wham_lcp_workspace_destroy(ws);
  lcpgen_mlcp_free(&once);
  lcpgen_mlcp_free(&twice);
  lcpgen_mlcp_free(&off);
}
END_TEST

/* Dependent rows the solver leaves singular, as lcp.h says. Rows
 * dependent, free columns not: u1 + u2 = 1 written twice and w = u1 + z
 * (dropping the copy leaves two free variables for one equality row).
 * Free column dependent, rows not: u appears nowhere, z = 1, w = z. The
 * first counts its redundant row, the second has none. */
typedef struct unsup_case {
  const char *name;
  int nf, n;
  double M[9], q[3];
  int rows;
} unsup_case;

static const unsup_case UNSUP_CASES[] = {
  {"rows_dependent_columns_not", 2, 1, {1, 1, 0, 1, 1, 0, 1, 0, 1}, {-1, -1, 0}, 1},
  {"free_column_nowhere", 1, 1, {0, 1, 0, 1}, {-1, 0}, 0},
};

START_TEST(mlcp_dependent_unsupported) {
  const unsup_case *c = &UNSUP_CASES[_i];
  redundant_ways(c->name, c->n, c->nf, c->M, c->q, WHAM_LCP_SINGULAR_BASIS, c->rows, 0, NULL);
}
END_TEST

/* A text the reader must refuse, and the start of its message. */
typedef struct bad_text {
  const char *text, *expect;
} bad_text;

/* Each text, parsed under name, is a parse error with no set and a message
 * containing its expectation. */
static void expect_parse_errors(const bad_text *bad, size_t count, const char *name) {
  char err[256];
  for (size_t i = 0; i < count; i++) {
    wham_lcp_set *s = (wham_lcp_set *)1;
    ck_assert_int_eq(wham_lcp_set_parse(bad[i].text, strlen(bad[i].text), name, &s, err, sizeof err),
                     WHAM_ERR_PARSE);
    ck_assert_ptr_null(s);
    ck_assert_msg(strstr(err, bad[i].expect) != NULL, "case %zu: message \"%s\"", i, err);
  }
}

/* Siconos MLCP files wham does not take are refused with file and line. */
START_TEST(mlcp_bad_inputs) {
  char path[512], err[256];
  wham_lcp_set *s = (wham_lcp_set *)1;
  snprintf(path, sizeof path, "%s/mlcp/Rectangular_mlcp.dat", WHAM_TEST_DATA);
  ck_assert_int_eq(wham_lcp_set_read(path, &s, err, sizeof err), WHAM_ERR_PARSE);
  ck_assert_ptr_null(s);
  ck_assert_msg(strstr(err, "Rectangular_mlcp.dat:9: a rectangular MLCP (3 rows, 2 columns) is not supported"), "%s",
                err);
  const bad_text bad[] = {
    {"0 0 1 1\n", "m.dat:1: neither storage of the MLCP is given"},
    /* blocks: complementarity rows 0-1, free row 2 */
    {"1 1 1 2\n0 2 3\n1 0\n0 3 3 3 3\n", "m.dat:2: a free block follows a complementarity block"},
    {"1 1 2 1\n0 1 3\n0 1\n0 3 3 3 3\n", "m.dat:2: the free blocks hold 1 rows where n = 2"},
    {"1 1 1 1\n0 1 2\n0 1\n0 3 3 3 3\n", "m.dat:4: the matrix is 3 x 3 where n + m = 2"},
    {"1 1 1 1\n0 1 2\n0 1\n0 2 2\n2 2\n1 2\n", "m.dat:4: M and q: the file is too short for the 6 numbers announced"},
    {"0 1 50000000 50000000\n1 2\n", "m.dat:1: A, B, C, D, a and b: the file is too short"},
    {"1 1 1 1\n0 1 2\n0 1\n0 2 2\n2 2\n1 2 3 x\n", "m.dat:6: expected a number for an entry of M, found \"x\""},
  };
  expect_parse_errors(bad, sizeof bad / sizeof bad[0], "m.dat");
  /* a one-row LCP file is still read as an LCP (it starts 1 0 1 1 like a
   * header of two flags, n = m = 1, but goes on with its dense row count) */
  const char lcp1[] = "1\n0\n1\n1\n1 1\n2\n-1\n";
  ck_assert_int_eq(wham_lcp_set_parse(lcp1, strlen(lcp1), "one.dat", &s, err, sizeof err), WHAM_OK);
  ck_assert_int_eq(wham_lcp_set_get(s, 0)->nfree, 0);
  ck_assert_double_eq(wham_lcp_set_get(s, 0)->M[0], 2.0);
  wham_lcp_set_destroy(s);
}
END_TEST

/* The same text parsed from memory and read from its file gives the same
 * problems; the Siconos reader, chosen by a name ending in ".dat", refuses
 * headers that announce more numbers than follow before allocating. */
START_TEST(parse_from_memory) {
  char path[512], err[256];
  snprintf(path, sizeof path, "%s/lcp/lcp_deudeu_block.dat", WHAM_TEST_DATA);
  FILE *f = fopen(path, "rb");
  ck_assert_ptr_nonnull(f);
  char text[8192];
  size_t len = fread(text, 1, sizeof text, f);
  fclose(f);
  ck_assert_uint_lt(len, sizeof text);
  wham_lcp_set *a, *b;
  ck_assert_msg(wham_lcp_set_read(path, &a, err, sizeof err) == WHAM_OK, "%s", err);
  ck_assert_msg(wham_lcp_set_parse(text, len, "deudeu.dat", &b, err, sizeof err) == WHAM_OK, "%s", err);
  const wham_lcp *pa = wham_lcp_set_get(a, 0), *pb = wham_lcp_set_get(b, 0);
  ck_assert_int_eq(pa->n, pb->n);
  for (int k = 0; k < pa->n * pa->n; k++) ck_assert_double_eq(pa->M[k], pb->M[k]);
  for (int k = 0; k < pa->n; k++) ck_assert_double_eq(pa->q[k], pb->q[k]);
  ck_assert_str_eq(wham_lcp_set_name(b, 0), "deudeu.dat");
  wham_lcp_set_destroy(a);
  wham_lcp_set_destroy(b);
  /* not NUL-terminated: only len bytes are read */
  const char two[] = "1\n2\n-1\n7";
  ck_assert_int_eq(wham_lcp_set_parse(two, sizeof two - 2, "two.lcp", &b, err, sizeof err), WHAM_OK);
  ck_assert_int_eq(wham_lcp_set_count(b), 1);
  ck_assert_double_eq(wham_lcp_set_get(b, 0)->q[0], -1.0);
  wham_lcp_set_destroy(b);
  const bad_text bad[] = {
    {"100000000 0 100000000 100000000 100000000 100000000\n1 2 3\n", "x.dat:1: M and q: the file is too short"},
    {"99999 1 99999 99999 0 1 1 99999 99999\n", "x.dat:1: q: the file is too short"},
    {"4 1 4 4 100000000 1 1 4 4 2 100000000\n", "x.dat:1: the block structure and q: the file is too short"},
  };
  expect_parse_errors(bad, sizeof bad / sizeof bad[0], "x.dat");
  ck_assert_int_eq(wham_lcp_set_parse(NULL, 3, "x.lcp", &b, err, sizeof err), WHAM_ERR_INVALID_ARG);
}
END_TEST

static Suite *lcp_suite(void) {
  Suite *s = suite_create("lcp");
  TCase *t;
#define CASE(fn, n, timeout)                 \
  t = tcase_create(#fn);                     \
  tcase_set_timeout(t, timeout);             \
  tcase_add_loop_test(t, fn, 0, n);          \
  suite_add_tcase(s, t)
  CASE(known_answers, (int)(sizeof KNOWN / sizeof KNOWN[0]), 10);
  CASE(random_positive_definite, 60, 20);
  CASE(random_p_matrix, 60, 20);
  CASE(contact_polygon_4, 200, 120);
  CASE(contact_polygon_5, 200, 60);
  CASE(contact_stack_chain, 8, 60);
  CASE(sliding_sequence_warm, 4, 60);
  CASE(warm_wrong_basis, 16, 60);
  CASE(workspace_reuse, 3, 60);
  CASE(degenerate_ties, 12, 60);
  CASE(murty_exponential, 9, 30);
  CASE(ray_termination, (int)(sizeof RAYS / sizeof RAYS[0]), 10);
  CASE(siconos_instances, (int)(sizeof SICONOS / sizeof SICONOS[0]), 30);
  CASE(plant_equal_rows, 7, 30);
  CASE(siconos_block_equals_dense, 3, 10);
  CASE(siconos_mlcp_instances, (int)(sizeof SICONOS_MLCP / sizeof SICONOS_MLCP[0]), 120);
  CASE(mlcp_storage2_equals_storage1, (int)(sizeof SICONOS_MLCP / sizeof SICONOS_MLCP[0]), 60);
  CASE(mixed_singular_free_block, 1, 10);
  CASE(mixed_start_checked, (int)(sizeof MIXED_START / sizeof MIXED_START[0]), 10);
  CASE(mixed_no_start_not_retried, (int)(sizeof NO_START / sizeof NO_START[0]), 10);
  CASE(random_singular_free_block, 48, 30);
  CASE(mlcp_duplicated_row, (int)(sizeof DUP_CASES / sizeof DUP_CASES[0]), 10);
  CASE(mlcp_random_combination_rows, 56, 60);
  CASE(mlcp_contact_loop_twice, 40, 60);
  CASE(mlcp_dependent_unsupported, (int)(sizeof UNSUP_CASES / sizeof UNSUP_CASES[0]), 10);
  CASE(mlcp_bad_inputs, 1, 10);
  CASE(residual_not_finite, 1, 10);
  CASE(column_scaled_sparse, 12, 60);
  CASE(column_scaled_dense, 24, 60);
  CASE(dense_refactor_often, 40, 30);
  CASE(dense_refactor_schedule, 24, 60);
  CASE(granular_flow_step, 1, 600);
  CASE(tall_stack_rounded_zero_pivot, (int)(sizeof TALL_STACKS / sizeof TALL_STACKS[0]), 60);
  CASE(stacks_and_chains_mid_sizes, 2 * N_MID_BOXES * MID_SEEDS, 120);
  CASE(bad_inputs, 10, 10);
  CASE(dense_nonfinite_anywhere, 125, 10);
  CASE(dense_drift_ray_handed_on, (int)(sizeof DRIFT_STACKS / sizeof DRIFT_STACKS[0]), 120);
  CASE(auto_backend_choice, 2 * (int)(sizeof AUTO_CASES / sizeof AUTO_CASES[0]), 60);
  CASE(warm_bad_input, 1, 30);
  CASE(wide_nonfinite_anywhere, 3 * 19 * 19, 30);
  CASE(huge_entries_not_bad_input, 2, 10);
  CASE(csc_dense_cold, 60, 60);
  CASE(fixed_size_copy_agrees, 400, 60);
  CASE(outcome_names, 1, 10);
  CASE(pivot_limit, 1, 10);
  CASE(mixed_random_pd, 40, 20);
  CASE(text_format, 1, 10);
  CASE(text_format_errors, (int)(sizeof BADFILES / sizeof BADFILES[0]), 10);
  CASE(parse_from_memory, 1, 10);
#undef CASE
  return s;
}

int main(void) {
  SRunner *sr = srunner_create(lcp_suite());
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
