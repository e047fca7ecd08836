/// @file lcp.h
/// Linear complementarity problems and Lemke's complementary pivoting.
///
/// A pure LCP (M, q) asks for z >= 0 with w = M z + q >= 0 and z'w = 0.
/// A mixed LCP (the form of eq. (13) of the paper) has a block of nfree free
/// variables u with equality rows first:
///
///     [0]   [A C] [u]   [a]
///     [w] = [D B] [z] + [b],   z >= 0, w >= 0, z'w = 0.
///
/// Both are stored as one square matrix of size N = nfree + n (the free
/// block first) and one vector of size N; a pure LCP is nfree = 0.
///
/// The solver is Lemke's method with a covering vector and a lexicographic
/// ratio test, on a revised basis: a dense back end (explicit basis inverse,
/// no allocation inside a solve) for small problems and a sparse back end
/// (KLU factorization of the basis with a product-form eta file between
/// refactorizations) for large block-sparse ones. The sparse back end, and
/// the dense one on a cold solve of more than 100 rows, scale the columns of
/// M by powers of two inside a solve; answers, rays and residuals are in the
/// caller's units.
#ifndef WHAM_LCP_H
#define WHAM_LCP_H

#include <stddef.h>

#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// A (possibly mixed) LCP. Exactly one of M (dense) or Mp/Mi/Mx (sparse) is set.
/// The struct only points at the caller's arrays, which the solver reads
/// during a call and never keeps or frees.
typedef struct wham_lcp {
  int n;            ///< number of complementarity rows (size of z and w), >= 0
  int nfree;        ///< number of free variables and equality rows placed first (0 for a pure LCP)
  const double *M;  ///< dense matrix, row-major, (nfree+n) x (nfree+n); NULL when sparse
  const int *Mp;    ///< sparse: column pointers (nfree+n+1), compressed sparse columns
  const int *Mi;    ///< sparse: row indices (Mp[N]), 0-based
  const double *Mx; ///< sparse: values (Mp[N])
  const double *q;  ///< constant vector, nfree+n entries
} wham_lcp;

/// A mixed LCP given by its four dense blocks, exactly as eq. (13) writes it
/// (the caller's arrays, read during a call only).
typedef struct wham_mlcp {
  int nf;           ///< number of free variables u and equality rows
  int n;            ///< number of complementarity pairs (z, w)
  const double *A;  ///< nf x nf, row-major
  const double *C;  ///< nf x n, row-major
  const double *D;  ///< n x nf, row-major
  const double *B;  ///< n x n, row-major
  const double *a;  ///< nf
  const double *b;  ///< n
} wham_mlcp;

/// What the solver found.
typedef enum wham_lcp_outcome {
  WHAM_LCP_SOLVED = 0,          ///< z, w solve the problem within residual_tol
  WHAM_LCP_RAY_TERMINATION = 1, ///< Lemke ended on an unbounded ray (see wham_lcp_workspace_ray); or, with redundant_rows > 0 and no ray, the equality rows contradict each other (see wham_lcp_solve)
  WHAM_LCP_PIVOT_LIMIT = 2,     ///< max_pivots reached without an answer
  WHAM_LCP_SINGULAR_BASIS = 3,  ///< a basis could not be factored or the answer stayed inaccurate
  WHAM_LCP_BAD_INPUT = 4        ///< NaN/Inf entries, negative or inconsistent sizes
} wham_lcp_outcome;

/// Which linear algebra carries the basis.
typedef enum wham_lcp_backend {
  WHAM_LCP_BACKEND_AUTO = 0,   ///< dense for small or dense problems, sparse otherwise
  WHAM_LCP_BACKEND_DENSE = 1,  ///< explicit basis inverse, O(N^2) per pivot
  WHAM_LCP_BACKEND_SPARSE = 2  ///< KLU factorization plus eta file
} wham_lcp_backend;

/// Solver settings; make them with wham_lcp_options_default().
typedef struct wham_lcp_options {
  int max_pivots;           ///< pivot limit; 0 = automatic, max(5000, 50 N) (default 0)
  double zero_tol;          ///< relative pivot tolerance: entries below zero_tol * max|column| are zero (default 1e-11)
  double residual_tol;      ///< accept when each row's natural-map residual <= residual_tol * (1 + |q_i| + sum_j |M_ij z_j|) (default 1e-9)
  wham_lcp_backend backend; ///< back end (default AUTO)
  int refactor_every;       ///< refactor the basis after this many pivots; 0 = automatic: 100 on the sparse back end; on the dense one 100 below N = 100, else 2N (default 0)
  int dense_max;            ///< AUTO picks dense up to this N, above it up to N = 320 when denser than 4%, and beyond when denser than 20% (default 200)
  int warm_fallback_cold;   ///< after a failed warm start, solve again cold (default 1)
  int ray_retries;          ///< after a ray, try this many other covering vectors (default 2)
} wham_lcp_options;

/// The defaults documented on each field.
wham_lcp_options wham_lcp_options_default(void);

/// What a solve did.
typedef struct wham_lcp_report {
  wham_lcp_outcome outcome;      ///< what was found
  int pivots;                    ///< Lemke pivots taken (over all attempts)
  double residual;               ///< natural-map residual max_i |min(z_i, (Mz+q)_i)|, equality rows |(Mz+q)_i|; dimensionless like q
  wham_lcp_backend backend_used; ///< DENSE or SPARSE
  int warm_used;                 ///< 1 when the given basis was accepted or Lemke continued from it to the answer
  int refactorizations;          ///< basis factorizations performed
  int refined;                   ///< 1 when the answer was refined on its final basis
  int redundant_rows;            ///< equality rows of a mixed LCP found to be combinations of the others (see wham_lcp_solve); 0 when none was looked for or found
} wham_lcp_report;

/// An observer of the solves made inside wham's dynamics and plant
/// (wham_dyn_options.trace, wham_sim_options.lcp_trace,
/// wham_traj_options.dyn_trace): called after each solve with the problem
/// as it was solved, the basis it was offered (p->n entries, NULL for a cold
/// start) and the solve's report, all valid during the call only. user is
/// the pointer given beside the function. For recording the LCPs a run
/// solves (the benchmark re-solves them) and for inspecting them; the
/// observer must not call back into the solver's caller.
typedef void (*wham_lcp_trace_fn)(void *user, const wham_lcp *p, const int *basis_in,
                                  const wham_lcp_report *rep);

/// Opaque solver memory.
typedef struct wham_lcp_workspace wham_lcp_workspace;

/// Create a workspace for problems of up to n_max rows in all (nfree + n);
/// the caller owns it and frees it with wham_lcp_workspace_destroy. One
/// workspace serves one thread at a time.
/// The dense back end allocates nothing after this call (but on the path of
/// redundant equality rows, see wham_lcp_solve); the sparse back end
/// allocates (through KLU) inside each solve. Returns NULL when out of memory
/// or n_max < 0. The dense buffers hold up to min(n_max, 1024) rows
/// (3 N^2 doubles); larger problems go to the sparse back end.
wham_lcp_workspace *wham_lcp_workspace_create(int n_max);

/// Free a workspace; NULL is a no-op.
void wham_lcp_workspace_destroy(wham_lcp_workspace *ws);

/// Solve an LCP or mixed LCP.
///
/// basis_in (n entries, or NULL for a cold start): 1 when z_i is basic, 0
/// when w_i is basic, as returned in basis_out by an earlier solve; free
/// variables are always basic. z and w (either may be NULL) receive N = nfree
/// + n entries: u then z, and M z + q (about zero on the equality rows, then
/// w); NaN unless solved. basis_out (optional) n entries. Returns WHAM_OK whatever
/// the outcome (see rep->outcome), WHAM_ERR_INVALID_ARG for NULL pointers,
/// WHAM_ERR_LIMIT when N exceeds the workspace or dense storage is forced
/// beyond it, WHAM_ERR_NO_MEMORY or WHAM_ERR_SOLVER for failures of the
/// sparse factorization's memory.
///
/// A pure LCP of more than 100 rows that the dense back end (chosen or
/// forced) ends in ray termination or a singular basis is solved once more,
/// cold, by the sparse back end, whose outcome is the answer
/// (rep->backend_used says SPARSE; pivots and refactorizations count both):
/// long runs of updates of a large explicit inverse can lead the pivoting
/// into a ray that does not exist. That second solve allocates like any on
/// the sparse back end.
///
/// Redundant equality rows. When every basis holding all the free
/// variables is singular because the equality rows [A C] are dependent (a
/// closed kinematic loop written twice, a row that is a combination of
/// others), the solve that ended singular is followed by this, and only
/// then (an ordinary LCP or MLCP never runs it):
/// - the rank of the rows [A C] and of the free columns [A; D] is found by
///   Householder QR with column pivoting (each row or column first scaled
///   by a power of two to a largest entry in [1, 2)), each step taking the
///   row (column) whose part outside the span of those taken is largest
///   against its own norm; a row (column) is dependent when that part is
///   at most 1e-10 of its norm (a zero row is dependent);
/// - each dependent row i is y'[A C] with y its coefficients on the
///   independent rows R; it is consistent when |a_i - y'a_R| <=
///   residual_tol (1 + |a_i| + sum_k |y_k a_{R_k}|). If one is not, no (u, z)
///   satisfies the equality rows at all: the outcome is ray termination
///   with no ray (wham_lcp_workspace_ray gives NULL), which is what a ray
///   of Lemke's method tells a caller of a copositive-plus problem: there
///   is no solution;
/// - when all are consistent and the free columns lose as much rank as the
///   rows (so whenever A is symmetric and D = C' or D = -C', as in the
///   MLCPs of mechanics and circuits), the d dependent rows are dropped and
///   d free variables, those whose columns are combinations of the others,
///   are fixed at 0;
///   the square MLCP that remains (nfree - d free variables) is solved by
///   the same solver, warm-started from basis_in when given;
/// - u is then made the minimum-norm choice among the u that give the same
///   z and w (its part in the null space of the free columns removed, so
///   that it depends neither on the order of the rows nor on which free
///   variables were fixed); if that costs accuracy, the u with the fixed
///   ones at 0 is kept;
/// - the answer is called solved only when the ORIGINAL problem, every row
///   including the dropped ones, passes the residual test of residual_tol.
/// rep->redundant_rows counts the dependent rows found (also when the
/// outcome stays singular: the free columns lost a different rank, or the
/// reduced problem failed). This path needs N <= 1024 and allocates
/// through wham_malloc (2 N^2 + nfree (N + nfree) + 10 N doubles, and a
/// compressed copy of the reduced matrix for the sparse back end), unlike
/// the rest of a dense solve.
/// Still singular, both rectangular problems in disguise: free columns
/// dependent while the rows are not (a free variable that no row sees:
/// fixing it leaves more equality rows than free variables), and rows
/// dependent while the free columns are not (dropping them leaves more free
/// variables than equality rows).
wham_status wham_lcp_solve(wham_lcp_workspace *ws, const wham_lcp *p, const wham_lcp_options *opt,
                           const int *basis_in, double *z, double *w, int *basis_out,
                           wham_lcp_report *rep);

/// Solve the mixed LCP of eq. (13) given by its blocks: u (nf) and z (n)
/// come back separately, w (n) for the complementarity rows. Same rules as
/// wham_lcp_solve (redundant equality rows included); the workspace must
/// hold nf + n rows.
wham_status wham_mlcp_solve(wham_lcp_workspace *ws, const wham_mlcp *p, const wham_lcp_options *opt,
                            const int *basis_in, double *u, double *z, double *w, int *basis_out,
                            wham_lcp_report *rep);

/// After a ray termination: the direction (z part, N entries) along which
/// the augmented problem is unbounded, and its z0 component in *z0 (may be
/// NULL). Valid until the next solve with this workspace; NULL if none.
const double *wham_lcp_workspace_ray(const wham_lcp_workspace *ws, double *z0);

/// "solved", "ray", "pivot_limit", "singular", "bad_input".
const char *wham_lcp_outcome_name(wham_lcp_outcome o);

/// Natural-map residual of a candidate answer, computed directly from M and
/// q: max over complementarity rows of |min(z_i, (Mz+q)_i)| and over equality
/// rows of |(Mz+q)_i|; a row whose z_i or (Mz+q)_i is not finite counts as
/// infinitely wrong (INFINITY). Returns NaN on invalid arguments.
double wham_lcp_residual(const wham_lcp *p, const double *z);

/// A list of LCPs read from a file; owns its memory.
typedef struct wham_lcp_set wham_lcp_set;

/// Read every problem of a file into a new set that the caller frees with
/// wham_lcp_set_destroy. Files ending in ".dat" are read as Siconos
/// numerics LCP files (one problem; dense or sparse-block storage; the dense
/// numbers fill M column by column, as Siconos' own reader does), others
/// in wham's text format (several problems; "n" then M row by row then q, or
/// "n nnz" then nnz lines "i j value" 0-based then q; the last "#" comment
/// line before a problem names it). On failure returns WHAM_ERR_IO,
/// WHAM_ERR_PARSE or WHAM_ERR_NO_MEMORY, sets *out to NULL and writes
/// "file:line: what" into err.
wham_status wham_lcp_set_read(const char *path, wham_lcp_set **out, char *err, int errlen);

/// The same from text in memory (len bytes, not necessarily NUL-terminated):
/// name stands for the file in messages ("name:line: what") and, ending in
/// ".dat", selects the Siconos format. Returns WHAM_OK, WHAM_ERR_PARSE,
/// WHAM_ERR_NO_MEMORY or WHAM_ERR_INVALID_ARG (NULL out or name, NULL text
/// with len > 0); *out is NULL on failure.
wham_status wham_lcp_set_parse(const char *text, size_t len, const char *name, wham_lcp_set **out,
                               char *err, int errlen);

/// Number of problems in a set (0 for NULL).
int wham_lcp_set_count(const wham_lcp_set *s);

/// Problem i of a set, valid until the set is destroyed; NULL when out of range.
const wham_lcp *wham_lcp_set_get(const wham_lcp_set *s, int i);

/// Name of problem i (its comment, or "" when none), valid as long as the set.
const char *wham_lcp_set_name(const wham_lcp_set *s, int i);

/// Free a set; NULL is a no-op.
void wham_lcp_set_destroy(wham_lcp_set *s);

#ifdef __cplusplus
}
#endif
#endif
