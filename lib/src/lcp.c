/* lcp.c: Lemke's complementary pivoting for LCPs and mixed LCPs.
 *
 * The algorithm (Lemke 1965; Cottle, Pang & Stone, "The Linear
 * Complementarity Problem", 1992, sec. 4.4). Write the problem as the linear
 * system
 *
 *     w - M z - d z0 = q,   w, z, z0 >= 0,   z'w = 0,
 *
 * with a covering vector d > 0 and an artificial variable z0. The basis of
 * all w is complementary but infeasible when some q_i < 0; raising z0 to
 * max(-q_i / d_i) makes it feasible, with the blocking w_r leaving. From then
 * on the variable entering is always the complement of the one that just
 * left, and the one leaving is chosen by the minimum ratio test, until z0
 * leaves (a solution) or the entering column has no positive entry (ray
 * termination: the augmented problem is unbounded along a ray). For a
 * copositive-plus M (frictional contact LCPs in Stewart-Trinkle form, every
 * positive semi-definite M), ray termination proves that the LCP has no
 * solution, so every solvable one is solved.
 *
 * Degeneracy. Ties in the ratio test would let the method cycle. They are
 * broken by the lexicographic rule: among tied rows p the one leaving is the
 * lexicographic minimum of [x_p, (B^-1)_p] / col_p, which is the ordinary
 * ratio test on q perturbed by (eps, eps^2, ...). Rows of B^-1 are linearly
 * independent, so the choice is unique and no basis repeats. When z0 is among
 * the tied rows it leaves at once, which ends the method with a solution.
 *
 * Revised form. The basis B (columns of the current basic variables) is kept
 * either as an explicit inverse updated by the product form (dense back end,
 * O(N^2) a pivot, no allocation; refactorized from the basis' block of
 * structural columns, see dense_factor) or as a KLU factorization plus a
 * file of eta vectors (sparse back end), refactorized every refactor_every
 * pivots.
 * Free variables of a mixed LCP start basic (their columns are those of the
 * equality rows) and never leave: they are left out of the ratio test.
 *
 * At the end z and w are computed from the final basis, w again directly as
 * M z + q, and the natural-map residual is checked; when it is poor the final
 * basis is factorized afresh and the basic solution refined iteratively (the
 * residual of each step summed in long double) before the answer is
 * accepted. When basic values still come out negative (on large degenerate
 * problems the values the updates carried as zeros drift), the basis is
 * polished by principal pivots and checked again (see polish).
 *
 * Scaling. The sparse back end (and the dense one on a cold solve of more
 * than DENSE_SCALE_MIN rows) works on M C, with C the diagonal of powers
 * of two that bring each column's largest entry to [1, 2): z = C z' leaves
 * w and the complementarity as they are, and the pivots too in exact
 * arithmetic, but puts the tolerances of every variable in the units of q.
 * Its bases are accepted when KLU's cheap pivot-ratio estimate is above
 * 1e-14 or the 1-norm condition estimate below 1e13.
 *
 * Warm start. A complementary basis from the caller is factorized and its
 * basic solution checked; when feasible it is the answer. Otherwise Lemke
 * continues from that basis with the covering vector d = B 1 (so that z0's
 * column in the basis' coordinates is -1 on every complementarity row), and
 * if that does not end in a solution the problem is solved again cold. */
#include "wham/alloc.h"
#include "wham/lcp.h"

#include <klu.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <math.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>

#define DENSE_CAP 1024
/* The dense back end's updates of its explicit inverse from N = PEND_MIN
 * on are kept, up to PEND_MAX of them, and applied to each column of the
 * inverse in one pass (see basis_update). */
#define PEND_MIN 64
#define PEND_MAX 8

/* f(args..., N) with N passed as the constant 16 or 20 when it is one of
 * them (one contact polygon's four or five contacts): f is an inlined core
 * taking the size last, so these calls are copies of it whose loops have a
 * constant length, which the compiler unrolls. */
#define AT_FIXED_SIZE(N, f, ...) \
  ((N) == 16 ? f(__VA_ARGS__, 16) : (N) == 20 ? f(__VA_ARGS__, 20) : f(__VA_ARGS__, (N)))

/* AUTO's dense back end up to this size: on contact problems of 112-192
 * rows (stacks and chains of 7-12 boxes, 10% dense) it is 1.2-1.6x faster
 * than the sparse one */
#define DENSE_MAX 200

/* ... and up to DENSE_MID rows when denser than DENSE_MID_SHARE: on stacks
 * and chains of 13-20 boxes (208-320 rows, 5-8 % dense) the dense back end
 * is 1.2-1.9x faster; on the delta-sigma circuit's MLCP (221 rows, 1.7 %
 * dense) 1.3x slower. Above it only a matrix denser than 20 % goes dense
 * (at 400 rows the two are even on the stacks and chains, at 480 the
 * sparse one is 1.1-1.2x faster). */
#define DENSE_MID 320
#define DENSE_MID_SHARE 0.04
#define DENSE_SHARE 0.2

/* Above this size the dense back end scales the columns of a cold solve as
 * the sparse one does (below it the scan would cost more than it saves) */
#define DENSE_SCALE_MIN 100

/* Rows of B^-1 for the lexicographic rule solved together (sparse back end) */
#define LEX_BATCH 4

/* An eta column with more than this share of its entries nonzero is stored
 * whole (sparse back end) */
#define ETA_FULL_SHARE 0.5

/* A pivot below PIVOT_SUSPECT of its column's largest entry is checked by
 * factoring the basis it would make (sparse back end), for at most REJ_MAX
 * rows a pivot, until REJ_BUDGET of them were refused in one run of Lemke
 * (past that the path is lost, and each check costs a factorization). */
#define PIVOT_SUSPECT 1e-9
#define REJ_MAX 8
#define REJ_BUDGET 100

/* A hot function starts on a cache line of its own, so that its loops'
 * alignment (and speed) does not move with the code before it. */
#if defined(__GNUC__)
#define HOT_ALIGN __attribute__((aligned(64)))
#else
#define HOT_ALIGN
#endif


/* The dense back end's column updates, y -= a x over N entries, also built
 * for AVX2 and chosen at load time where the processor has it: four lanes
 * instead of SSE2's two, the same multiply and subtract in each (no fused
 * multiply-add), so the results are the same bits on every machine. So are
 * the warm start's check and the test for finite numbers. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__)
#define WIDE_CLONES __attribute__((target_clones("avx2", "default"), noinline))
/* the pivoting's steps inline into lemke_run (3-9 % off a cold solve at n = 16) */
#define PIVOT_INLINE __attribute__((always_inline)) inline
#else
#define WIDE_CLONES
#define PIVOT_INLINE inline
#endif

WIDE_CLONES static void wide_axpy_neg(double *restrict y, const double *restrict x, double a, int n) {
  for (int i = 0; i < n; i++) y[i] -= x[i] * a;
}

WIDE_CLONES static void wide_axpy(double *restrict y, const double *restrict x, double a, int n) {
  for (int i = 0; i < n; i++) y[i] += x[i] * a;
}

/* Short columns stay inline: a call would cost more than the lanes save. */
static inline void col_axpy_neg(double *restrict y, const double *restrict x, double a, int n) {
  if (n >= 64) {
    wide_axpy_neg(y, x, a, n);
    return;
  }
  for (int i = 0; i < n; i++) y[i] -= x[i] * a;
}

static inline void col_axpy(double *restrict y, const double *restrict x, double a, int n) {
  if (n >= 64) {
    wide_axpy(y, x, a, n);
    return;
  }
  for (int i = 0; i < n; i++) y[i] += x[i] * a;
}

/* max and min without libm's NaN rules, which keep them from inlining */
static inline double dmax(double a, double b) { return a > b ? a : b; }
static inline double dmin(double a, double b) { return a < b ? a : b; }

/* The problem in the form the pivoting works on: dense column-major (Mc) or
 * compressed sparse columns, of size N = nf + n. */
typedef struct prob {
  int N, nf, n;
  const double *Mc;
  const int *Mp, *Mi;
  const double *Mx;
  const double *q;
} prob;

typedef struct eta_file {
  int count;       /* etas stored */
  int cap, nnz_cap;
  int *r;          /* pivot position of each eta */
  double *piv;     /* col[r] */
  int *start;      /* count+1 starts into idx/val */
  unsigned char *full; /* the eta is stored whole: N values from start, its pivot row's a zero, no idx */
  int *nzi;        /* cap + 1: the nonzero positions of a row being solved (sparse_rows) */
  int *idx;
  double *val;
} eta_file;

struct wham_lcp_workspace {
  int n_max;
  int dense_cap;
  /* dense back end */
  double *Mc;   /* dense_cap^2, column-major copy of M */
  double *Binv; /* dense_cap^2, column-major basis inverse */
  unsigned char *unit; /* dense_cap: column k of Binv is still e_k */
  int *nonunit; /* dense_cap, in the block of unit: the columns of Binv no longer unit vectors */
  int n_nonunit;
  /* updates of Binv not applied yet (N >= PEND_MIN): the entering columns,
   * their pivot rows and the reciprocals of their pivots */
  double *pend_c; /* PEND_MAX dense_cap */
  int pend_r[PEND_MAX];
  double pend_inv[PEND_MAX];
  int pend;
  int *rl, *sl; /* dense_cap each: the rows and positions of the basis' block A_RS (dense_factor) */
  int *Di;      /* dense_cap^2: the nonzero rows of column j of Mc from Di[j*N] */
  int *Dn; /* dense_cap: nonzeros of column j of Mc in Di[j*N...], or -1 until needed */
  double *LU;   /* dense_cap^2 + dense_cap, column-major LU of the basis */
  int *perm;    /* dense_cap */
  /* vectors, n_max each */
  double *xB, *col, *tmp, *row1, *row2, *dvec, *zf, *wf, *qf, *ray, *absrow, *rat;
  double *cscale;   /* n_max: column scales of the sparse back end (z = c z') */
  double *Cx;       /* the scaled values of M, C_cap entries */
  int C_cap;
  long double *acc; /* n_max: the refinement's residual in extended precision */
  int *head;    /* n_max: variable basic at each position */
  int *pos;     /* 2 n_max + 1: position of each variable or -1 */
  uint64_t *keys; /* 2 n_max + 1: var_key of each variable, for the cycle guard's hash */
  int *cand;    /* n_max */
  int rej[REJ_MAX]; /* positions whose pivot would make a singular basis, this pivot */
  int rejects;  /* pivots refused so in this run of Lemke */
  double ray_z0;
  int has_ray;
  int ray_lost; /* the last ray was met on a basis whose fresh values are infeasible */
  /* cycle guard: hashes of the bases of the current run of degenerate pivots */
  uint64_t ring[64];
  int ring_len;
  uint64_t hash;
  int perturbed;
  /* sparse back end */
  klu_common kc;
  klu_symbolic *sym;
  klu_numeric *num;
  int *Bp, *Bi;
  double *Bx;
  int B_cap;
  eta_file eta;
  double *lexrows; /* LEX_BATCH n_max: rows of B^-1 for the lexicographic rule */
  int *Sp, *Si; /* CSC copy of a dense input */
  double *Sx;
  int S_cap;
  /* state of one solve */
  const prob *P;
  int sparse;
  int refactors;
  int since_refactor;
  double zero_tol;
  double qscale; /* max(1, max_i |q_i|) of the problem being solved */
  double snap;
  /* the caller's row-major M while its column-major copy in Mc is not made
   * yet (a warm start may not need it), else NULL */
  const double *mc_src;
  /* 1 while the finiteness of the caller's M is not checked yet: an accepted
   * warm start proves it (every entry enters w = M z + q), a rejected one
   * checks it before anything else */
  int m_unchecked;
  int refactor_every;
  /* the last solve_prob's cold start of a mixed LCP found no nonsingular
   * principal block: a search of fixed tolerances, which a retry with more
   * refactorizations or a finer zero_tol repeats to the same end */
  int no_start;
};

/* Every variable of ws->P out of the basis: its position -1 (bytes 0xff). */
static void pos_clear(wham_lcp_workspace *ws) {
  memset(ws->pos, 0xff, sizeof *ws->pos * (size_t)(2 * ws->P->n + ws->P->nf + 1));
}

/* A pseudo-random 64-bit key of variable v (splitmix64's finalizer): a
 * basis is hashed as the XOR of its variables' keys. */
static uint64_t var_key(int v) {
  uint64_t z = (uint64_t)v * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

wham_lcp_options wham_lcp_options_default(void) {
  wham_lcp_options o;
  o.max_pivots = 0;
  o.zero_tol = 1e-11;
  o.residual_tol = 1e-9;
  o.backend = WHAM_LCP_BACKEND_AUTO;
  o.refactor_every = 0;
  o.dense_max = DENSE_MAX;
  o.warm_fallback_cold = 1;
  o.ray_retries = 2;
  return o;
}

const char *wham_lcp_outcome_name(wham_lcp_outcome o) {
  switch (o) {
    case WHAM_LCP_SOLVED: return "solved";
    case WHAM_LCP_RAY_TERMINATION: return "ray";
    case WHAM_LCP_PIVOT_LIMIT: return "pivot_limit";
    case WHAM_LCP_SINGULAR_BASIS: return "singular";
    case WHAM_LCP_BAD_INPUT: return "bad_input";
  }
  return "unknown";
}

wham_lcp_workspace *wham_lcp_workspace_create(int n_max) {
  if (n_max < 0) return NULL;
  wham_lcp_workspace *ws = wham_calloc(1, sizeof *ws);
  if (!ws) return NULL;
  ws->n_max = n_max;
  ws->dense_cap = n_max < DENSE_CAP ? n_max : DENSE_CAP;
  size_t nv = (size_t)(n_max > 0 ? n_max : 1);
  size_t nd = (size_t)(ws->dense_cap > 0 ? ws->dense_cap : 1);
  int ok = 1;
#define ALLOC(p, cnt) do { (p) = wham_calloc((cnt), sizeof *(p)); ok = ok && (p) != NULL; } while (0)
  ALLOC(ws->Mc, nd * nd);
  ALLOC(ws->Binv, nd * nd);
  ALLOC(ws->pend_c, (size_t)PEND_MAX * nd);
  /* one block: the list of columns that are not unit vectors, then their flags */
  ws->nonunit = wham_calloc(nd, sizeof(int) + 1);
  ok = ok && ws->nonunit != NULL;
  ws->unit = ws->nonunit ? (unsigned char *)(ws->nonunit + nd) : NULL;
  ALLOC(ws->rl, 2 * nd);
  if (ws->rl) ws->sl = ws->rl + nd;
  ALLOC(ws->LU, nd * nd + nd); /* the warm check keeps its right-hand side as one more column */
  ALLOC(ws->perm, nd);
  ALLOC(ws->Dn, nd);
  ALLOC(ws->Di, nd * nd);
  ALLOC(ws->xB, nv);
  ALLOC(ws->col, nv);
  ALLOC(ws->tmp, nv);
  ALLOC(ws->row1, nv);
  ALLOC(ws->row2, nv);
  ALLOC(ws->dvec, nv);
  ALLOC(ws->zf, nv);
  ALLOC(ws->wf, nv);
  ALLOC(ws->qf, nv);
  ALLOC(ws->ray, nv);
  ALLOC(ws->absrow, nv);
  ALLOC(ws->rat, nv);
  ALLOC(ws->acc, nv);
  ALLOC(ws->cscale, nv);
  ALLOC(ws->head, nv);
  ALLOC(ws->pos, 2 * nv + 1);
  ALLOC(ws->keys, 2 * nv + 1);
  ALLOC(ws->cand, nv);
  ALLOC(ws->lexrows, LEX_BATCH * nv); /* last: the sparse back end's alone */
#undef ALLOC
  if (!ok) {
    wham_lcp_workspace_destroy(ws);
    return NULL;
  }
  for (size_t v = 0; v < 2 * nv + 1; v++) ws->keys[v] = var_key((int)v);
  klu_defaults(&ws->kc);
  return ws;
}

static void sparse_release(wham_lcp_workspace *ws) {
  if (ws->num) klu_free_numeric(&ws->num, &ws->kc);
  if (ws->sym) klu_free_symbolic(&ws->sym, &ws->kc);
  ws->num = NULL;
  ws->sym = NULL;
}

void wham_lcp_workspace_destroy(wham_lcp_workspace *ws) {
  if (!ws) return;
  sparse_release(ws);
  wham_free(ws->Mc); wham_free(ws->Binv); wham_free(ws->pend_c); wham_free(ws->nonunit); wham_free(ws->rl); wham_free(ws->Dn); wham_free(ws->Di); wham_free(ws->LU); wham_free(ws->perm);
  wham_free(ws->xB); wham_free(ws->col); wham_free(ws->tmp); wham_free(ws->row1); wham_free(ws->row2); wham_free(ws->lexrows);
  wham_free(ws->dvec); wham_free(ws->zf); wham_free(ws->wf); wham_free(ws->qf); wham_free(ws->ray); wham_free(ws->absrow); wham_free(ws->rat); wham_free(ws->acc); wham_free(ws->cscale); wham_free(ws->Cx);
  wham_free(ws->head); wham_free(ws->pos); wham_free(ws->keys); wham_free(ws->cand);
  wham_free(ws->Bp); wham_free(ws->Bi); wham_free(ws->Bx);
  wham_free(ws->eta.r); wham_free(ws->eta.piv); wham_free(ws->eta.start); wham_free(ws->eta.full); wham_free(ws->eta.nzi); wham_free(ws->eta.idx); wham_free(ws->eta.val);
  wham_free(ws->Sp); wham_free(ws->Si); wham_free(ws->Sx);
  wham_free(ws);
}

const double *wham_lcp_workspace_ray(const wham_lcp_workspace *ws, double *z0) {
  if (!ws || !ws->has_ray) return NULL;
  if (z0) *z0 = ws->ray_z0;
  return ws->ray;
}

/* ---- problem access ------------------------------------------------------ */

/* Variables: u_j = j (j < nf), w_i = nf + i, z_i = nf + n + i, z0 = nf + 2n.
 * The basic column of a variable: u_j -> -M e_j, w_i -> e_{nf+i},
 * z_i -> -M e_{nf+i}, z0 -> -d. */
static int var_mcol(const prob *P, int v) {
  if (v < P->nf) return v;
  if (v >= P->nf + P->n && v < P->nf + 2 * P->n) return v - P->n;
  return -1;
}

/* out = column of variable v (dense, N entries). */
static void var_column(const wham_lcp_workspace *ws, int v, double *out) {
  const prob *P = ws->P;
  int N = P->N;
  int c = var_mcol(P, v);
  if (c >= 0) {
    if (P->Mc) {
      const double *m = P->Mc + (size_t)c * N;
      for (int k = 0; k < N; k++) out[k] = -m[k];
    } else {
      memset(out, 0, sizeof *out * (size_t)N);
      for (int k = P->Mp[c]; k < P->Mp[c + 1]; k++) out[P->Mi[k]] = -P->Mx[k];
    }
  } else if (v == P->nf + 2 * P->n) {
    for (int k = 0; k < N; k++) out[k] = -ws->dvec[k];
  } else {
    memset(out, 0, sizeof *out * (size_t)N);
    out[v] = 1.0;
  }
}

/* w = M z + q, and for a dense M absrow_i = sum_j |M_ij z_j| + |q_i| (for
 * the tolerance) unless absrow is NULL; compressed columns leave absrow to
 * csc_absrow. */
static PIVOT_INLINE void matvec_core(const prob *P, const double *z, double *w, double *absrow, int N) {
  memcpy(w, P->q, sizeof *w * (size_t)N);
  if (absrow)
    for (int i = 0; i < N; i++) absrow[i] = fabs(P->q[i]);
  for (int j = 0; j < N; j++) {
    double zj = z[j];
    if (zj == 0.0) continue;
    if (P->Mc) {
      const double *m = P->Mc + (size_t)j * N;
      for (int i = 0; i < N; i++) w[i] += m[i] * zj;
      if (absrow)
        for (int i = 0; i < N; i++) absrow[i] += fabs(m[i] * zj);
    } else {
      for (int k = P->Mp[j]; k < P->Mp[j + 1]; k++) w[P->Mi[k]] += P->Mx[k] * zj;
    }
  }
}

static void prob_matvec(const prob *P, const double *z, double *w, double *absrow) {
  AT_FIXED_SIZE(P->N, matvec_core, P, z, w, absrow);
}

/* absrow_i = |q_i| + sum_j |M_ij z_j| over compressed columns */
static void csc_absrow(const prob *P, const double *z, double *absrow) {
  int N = P->N;
  for (int i = 0; i < N; i++) absrow[i] = fabs(P->q[i]);
  for (int j = 0; j < N; j++) {
    double zj = z[j];
    if (zj == 0.0) continue;
    for (int k = P->Mp[j]; k < P->Mp[j + 1]; k++) absrow[P->Mi[k]] += fabs(P->Mx[k] * zj);
  }
}

/* ---- dense back end ------------------------------------------------------ */

static void dense_pattern_reset(wham_lcp_workspace *ws, int N);
static const int *dense_col_pattern(wham_lcp_workspace *ws, int j, int *count);

/* t -= s a_v for a basic variable v other than a w (a_v = -M e_c or -d). */
static void struct_axpy(wham_lcp_workspace *ws, int v, double s, double *t) {
  const prob *P = ws->P;
  int c = var_mcol(P, v);
  if (c < 0) {
    const double *d = ws->dvec;
    for (int i = 0, N = P->N; i < N; i++) t[i] += d[i] * s;
  } else if (P->Mc) {
    int cnt;
    const int *di = dense_col_pattern(ws, c, &cnt);
    const double *m = P->Mc + (size_t)c * P->N;
    for (int k = 0; k < cnt; k++) t[di[k]] += m[di[k]] * s;
  } else {
    for (int k = P->Mp[c]; k < P->Mp[c + 1]; k++) t[P->Mi[k]] += P->Mx[k] * s;
  }
}

/* Binv for the basis in head, from its block structure. A basis of Lemke's
 * method is mostly unit columns: with W the rows whose w is basic, R the
 * other k rows and S the k positions of the other basic variables, up to a
 * permutation
 *
 *     B = [A_RS 0; A_WS I],   B^-1 = [H 0; -A_WS H I],   H = A_RS^-1,
 *
 * so the factorization is an LU with partial pivoting of A_RS alone (k^3/3
 * flops instead of N^3/3), its inverse H (k^3), and -A_WS H (one product of
 * the columns of S per column of H, sparse for sparse M). A column of
 * B^-1 of a row of W is e at the position of that row's w: it is flagged
 * unit when that is the row's own position, so that the updates after the
 * factorization still pass it by. Returns 0, or 1 when singular: a pivot
 * of A_RS below 1e-14 of the basis' largest entry (unit columns included). */
WIDE_CLONES static int dense_factor(wham_lcp_workspace *ws) {
  const prob *P = ws->P;
  int N = P->N, nf = P->nf, n = P->n;
  int *rl = ws->rl, *sl = ws->sl, k = 0, s = 0;
  double *col = ws->tmp;
  /* R: the rows whose w is not basic (free rows included) */
  for (int i = 0; i < N; i++)
    if (i < nf || ws->pos[i] < 0) rl[k++] = i;
  for (int p = 0; p < N; p++) {
    int v = ws->head[p];
    if (!(v >= nf && v < nf + n)) sl[s++] = p;
  }
  if (s != k) return 1;
  double *A = ws->LU;
  double amax = k < N ? 1.0 : 0.0;
  for (int a = 0; a < k; a++) {
    double *ac = A + (size_t)a * k;
    memset(col, 0, sizeof *col * (size_t)N);
    struct_axpy(ws, ws->head[sl[a]], -1.0, col);
    for (int b = 0; b < k; b++) {
      ac[b] = col[rl[b]];
      amax = dmax(amax, fabs(ac[b]));
    }
  }
  double tiny = 1e-14 * (amax > 0 ? amax : 1.0);
  int *perm = ws->perm;
  for (int j = 0; j < k; j++) {
    int piv = j;
    double best = fabs(A[(size_t)j * k + j]);
    for (int i = j + 1; i < k; i++) {
      double a = fabs(A[(size_t)j * k + i]);
      if (a > best) { best = a; piv = i; }
    }
    if (!(best > tiny)) return 1;
    perm[j] = piv;
    if (piv != j)
      for (int c = 0; c < k; c++) {
        double x = A[(size_t)c * k + j];
        A[(size_t)c * k + j] = A[(size_t)c * k + piv];
        A[(size_t)c * k + piv] = x;
      }
    double inv = 1.0 / A[(size_t)j * k + j];
    double *cj = A + (size_t)j * k;
    for (int i = j + 1; i < k; i++) cj[i] *= inv;
    for (int c = j + 1; c < k; c++) {
      double *cc = A + (size_t)c * k;
      double f = cc[j];
      if (f == 0.0) continue;
      for (int i = j + 1; i < k; i++) cc[i] -= f * cj[i];
    }
  }
  double *h = ws->row1;
  for (int b = 0; b < k; b++) {
    /* h = H e_b, then column rl[b] of B^-1: h on S, -A_WS h on W */
    memset(h, 0, sizeof *h * (size_t)k);
    h[b] = 1.0;
    for (int j = 0; j < k; j++) {
      int p = perm[j];
      if (p != j) { double x = h[j]; h[j] = h[p]; h[p] = x; }
    }
    for (int j = 0; j < k; j++) {
      double hj = h[j];
      if (hj == 0.0) continue;
      const double *cj = A + (size_t)j * k;
      for (int i = j + 1; i < k; i++) h[i] -= cj[i] * hj;
    }
    for (int j = k - 1; j >= 0; j--) {
      const double *cj = A + (size_t)j * k;
      double hj = h[j] / cj[j];
      h[j] = hj;
      if (hj == 0.0) continue;
      for (int i = 0; i < j; i++) h[i] -= cj[i] * hj;
    }
    memset(col, 0, sizeof *col * (size_t)N);
    for (int a = 0; a < k; a++)
      if (h[a] != 0.0) struct_axpy(ws, ws->head[sl[a]], h[a], col);
    double *bc = ws->Binv + (size_t)rl[b] * N;
    for (int p = 0; p < N; p++) {
      int v = ws->head[p];
      bc[p] = v >= nf && v < nf + n ? col[v] : 0.0;
    }
    for (int a = 0; a < k; a++) bc[sl[a]] = h[a];
  }
  ws->n_nonunit = 0;
  ws->pend = 0; /* the factorization is of the basis as it is now */
  for (int i = 0; i < N; i++) {
    int p = i < nf ? -1 : ws->pos[i];
    if (p >= 0) {
      double *bc = ws->Binv + (size_t)i * N;
      memset(bc, 0, sizeof *bc * (size_t)N);
      bc[p] = 1.0;
    }
    ws->unit[i] = p == i;
    if (p != i) ws->nonunit[ws->n_nonunit++] = i;
  }
  return 0;
}

/* ---- sparse back end ----------------------------------------------------- */

/* Grow an index array and a value array together to hold need entries. */
static int grow_pair(int **ip, double **dp, int *cap, int need) {
  if (need <= *cap) return 0;
  int nc = need + need / 2 + 16;
  int *ni = wham_realloc(*ip, sizeof *ni * (size_t)nc);
  if (!ni) return -1;
  *ip = ni;
  double *nd = wham_realloc(*dp, sizeof *nd * (size_t)nc);
  if (!nd) return -1;
  *dp = nd;
  *cap = nc;
  return 0;
}

/* Factor the basis of the variables in head with KLU into *sym and *num.
 * Returns 0, 1 singular (nothing kept), or a negative status. */
static int sparse_lu(wham_lcp_workspace *ws, klu_symbolic **sym, klu_numeric **num) {
  const prob *P = ws->P;
  int N = P->N;
  int nnz = 0;
  for (int p = 0; p < N; p++) {
    int v = ws->head[p], c = var_mcol(P, v);
    if (c >= 0) nnz += P->Mp[c + 1] - P->Mp[c];
    else if (v == P->nf + 2 * P->n) nnz += N;
    else nnz += 1;
  }
  if (grow_pair(&ws->Bi, &ws->Bx, &ws->B_cap, nnz + 1)) return WHAM_ERR_NO_MEMORY;
  int *np = wham_realloc(ws->Bp, sizeof *np * (size_t)(N + 1));
  if (!np) return WHAM_ERR_NO_MEMORY;
  ws->Bp = np;
  int k = 0;
  for (int p = 0; p < N; p++) {
    ws->Bp[p] = k;
    int v = ws->head[p], c = var_mcol(P, v);
    if (c >= 0) {
      for (int t = P->Mp[c]; t < P->Mp[c + 1]; t++) {
        ws->Bi[k] = P->Mi[t];
        ws->Bx[k++] = -P->Mx[t];
      }
    } else if (v == P->nf + 2 * P->n) {
      for (int i = 0; i < N; i++)
        if (ws->dvec[i] != 0.0) {
          ws->Bi[k] = i;
          ws->Bx[k++] = -ws->dvec[i];
        }
    } else {
      ws->Bi[k] = v;
      ws->Bx[k++] = 1.0;
    }
  }
  ws->Bp[N] = k;
  ws->kc.halt_if_singular = 1;
  *sym = klu_analyze(N, ws->Bp, ws->Bi, &ws->kc);
  if (!*sym) return ws->kc.status == KLU_OUT_OF_MEMORY ? WHAM_ERR_NO_MEMORY : 1;
  *num = klu_factor(ws->Bp, ws->Bi, ws->Bx, *sym, &ws->kc);
  int bad = !*num;
  int oom = bad && ws->kc.status == KLU_OUT_OF_MEMORY;
  /* KLU's rcond (smallest over largest pivot) is cheap but only a hint: a
   * basis of columns of very different sizes has a tiny one while being
   * well conditioned. A small one is settled by the 1-norm estimate. */
  if (!bad && !klu_rcond(*sym, *num, &ws->kc)) bad = 1;
  if (!bad && !(ws->kc.rcond > 1e-14))
    bad = !klu_condest(ws->Bp, ws->Bx, *sym, *num, &ws->kc) || !(ws->kc.condest < 1e13);
  if (bad) {
    if (*num) klu_free_numeric(num, &ws->kc);
    klu_free_symbolic(sym, &ws->kc);
    *num = NULL;
    *sym = NULL;
    return oom ? WHAM_ERR_NO_MEMORY : 1;
  }
  return 0;
}

/* Factor the basis with KLU. Returns 0, 1 singular, or a negative status. */
static int sparse_factor(wham_lcp_workspace *ws) {
  sparse_release(ws);
  ws->eta.count = 0;
  return sparse_lu(ws, &ws->sym, &ws->num);
}

/* Whether the basis with v at position r in place of its variable is one
 * that sparse_factor accepts: 0 yes, 1 singular, <0 a status. The current
 * factors and etas stay as they are. */
static int sparse_trial(wham_lcp_workspace *ws, int r, int v) {
  int old = ws->head[r];
  ws->head[r] = v;
  klu_symbolic *sym = NULL;
  klu_numeric *num = NULL;
  int f = sparse_lu(ws, &sym, &num);
  ws->head[r] = old;
  if (num) klu_free_numeric(&num, &ws->kc);
  if (sym) klu_free_symbolic(&sym, &ws->kc);
  return f;
}

static void sparse_ftran(wham_lcp_workspace *ws, double *x) {
  int N = ws->P->N;
  klu_solve(ws->sym, ws->num, N, 1, x, &ws->kc);
  const eta_file *E = &ws->eta;
  for (int e = 0; e < E->count; e++) {
    int r = E->r[e];
    double xr = x[r] / E->piv[e];
    x[r] = xr;
    if (xr == 0.0) continue;
    if (E->full[e]) {
      /* the same operations in the same order, contiguous: x[r] loses 0 */
      col_axpy_neg(x, E->val + E->start[e], xr, N);
      continue;
    }
    for (int t = E->start[e]; t < E->start[e + 1]; t++) x[E->idx[t]] -= E->val[t] * xr;
  }
}

/* Rows p[0..m) of B^-1 (m <= LEX_BATCH) into Y, row j at Y + j N, that is
 * Y_j := B^-T e_p[j]: the etas from the last, then one KLU solve with m
 * right-hand sides. Before KLU each row is nonzero only at p[j] and at the
 * pivot rows of the etas applied so far, so a whole eta's dot product is
 * taken over those entries alone, in increasing order as over all of them
 * (the terms left out are zeros): O(k^2) for k etas instead of O(k N). */
static void sparse_rows(wham_lcp_workspace *ws, const int *p, int m, double *restrict Y) {
  int N = ws->P->N;
  const eta_file *E = &ws->eta;
  int *nzi = E->nzi;
  memset(Y, 0, sizeof *Y * (size_t)N * (size_t)m);
  for (int j = 0; j < m; j++) {
    double *y = Y + (size_t)j * N;
    y[p[j]] = 1.0;
    if (E->count == 0) continue;
    nzi[0] = p[j];
    int nn = 1;
    for (int e = E->count - 1; e >= 0; e--) {
      int r = E->r[e];
      double s = y[r];
      if (E->full[e]) {
        const double *v = E->val + E->start[e];
        for (int t = 0; t < nn; t++) s -= v[nzi[t]] * y[nzi[t]];
      } else {
        for (int t = E->start[e]; t < E->start[e + 1]; t++) s -= E->val[t] * y[E->idx[t]];
      }
      double yr = s / E->piv[e];
      if (y[r] == 0.0 && yr != 0.0) {
        /* r joins the nonzeros (unless a value of its came out zero),
         * kept in increasing order */
        int t = nn;
        while (t > 0 && nzi[t - 1] > r) t--;
        if (t == 0 || nzi[t - 1] != r) {
          memmove(nzi + t + 1, nzi + t, sizeof *nzi * (size_t)(nn - t));
          nzi[t] = r;
          nn++;
        }
      }
      y[r] = yr;
    }
  }
  klu_tsolve(ws->sym, ws->num, N, m, Y, &ws->kc);
}

static int sparse_push_eta(wham_lcp_workspace *ws, int r, const double *col) {
  int N = ws->P->N;
  eta_file *E = &ws->eta;
  if (E->count + 2 > E->cap) {
    int nc = 2 * E->cap + 16;
    int *nr = wham_realloc(E->r, sizeof *nr * (size_t)nc);
    if (!nr) return WHAM_ERR_NO_MEMORY;
    E->r = nr;
    double *npv = wham_realloc(E->piv, sizeof *npv * (size_t)nc);
    if (!npv) return WHAM_ERR_NO_MEMORY;
    E->piv = npv;
    int *ns = wham_realloc(E->start, sizeof *ns * (size_t)(nc + 1));
    if (!ns) return WHAM_ERR_NO_MEMORY;
    E->start = ns;
    unsigned char *nfl = wham_realloc(E->full, (size_t)nc);
    if (!nfl) return WHAM_ERR_NO_MEMORY;
    E->full = nfl;
    int *nzi = wham_realloc(E->nzi, sizeof *nzi * (size_t)(nc + 1));
    if (!nzi) return WHAM_ERR_NO_MEMORY;
    E->nzi = nzi;
    E->cap = nc;
  }
  if (E->count == 0) E->start[0] = 0;
  int k = E->start[E->count];
  int nz = 0;
  for (int i = 0; i < N; i++) nz += i != r && col[i] != 0.0;
  /* a column mostly nonzero (a stack's or chain's B^-1 a) is kept whole, so
   * that the ftran's pass over it is a contiguous axpy */
  int full = nz > ETA_FULL_SHARE * N;
  if (grow_pair(&E->idx, &E->val, &E->nnz_cap, k + (full ? N : nz))) return WHAM_ERR_NO_MEMORY;
  if (full) {
    memcpy(E->val + k, col, sizeof *col * (size_t)N);
    E->val[k + r] = 0.0;
    k += N;
  } else {
    for (int i = 0; i < N; i++)
      if (i != r && col[i] != 0.0) {
        E->idx[k] = i;
        E->val[k++] = col[i];
      }
  }
  E->full[E->count] = (unsigned char)full;
  E->r[E->count] = r;
  E->piv[E->count] = col[r];
  E->count++;
  E->start[E->count] = k;
  return 0;
}

/* ---- back-end neutral operations ---------------------------------------- */

/* Factor the current basis (and, dense, invert it). 0, 1 singular, <0 status. */
static int basis_factor(wham_lcp_workspace *ws) {
  ws->refactors++;
  ws->since_refactor = 0;
  if (ws->sparse) return sparse_factor(ws);
  return dense_factor(ws);
}

/* x := E x for each pending update E in turn: x computed with Binv before
 * them becomes the present basis' (an x whose entry in an update's pivot
 * row is 0 is left as it is by that update, as basis_update would) */
static PIVOT_INLINE void dense_apply_pending(const wham_lcp_workspace *ws, double *x) {
  int N = ws->P->N;
  for (int e = 0, np = ws->pend; e < np; e++) {
    int r = ws->pend_r[e];
    double t = x[r] * ws->pend_inv[e];
    if (t == 0.0) continue;
    col_axpy_neg(x, ws->pend_c + (size_t)e * N, t, N);
    x[r] = t;
  }
}

/* The pending updates applied to Binv: each column that is not a unit
 * vector, or becomes one of those at an update, goes through all of them
 * in their order while it is in the cache, so Binv ends the same bits as
 * after the updates one at a time. */
static void dense_flush(wham_lcp_workspace *ws) {
  int N = ws->P->N;
  if (ws->pend == 0) return;
  for (int e = 0; e < ws->pend; e++) {
    int r = ws->pend_r[e];
    if (ws->unit[r]) {
      ws->unit[r] = 0;
      ws->nonunit[ws->n_nonunit++] = r;
    }
  }
  for (int i = 0, m = ws->n_nonunit; i < m; i++) dense_apply_pending(ws, ws->Binv + (size_t)ws->nonunit[i] * N);
  ws->pend = 0;
}

/* x := B^-1 x */
static void basis_solve(wham_lcp_workspace *ws, double *x) {
  int N = ws->P->N;
  if (ws->sparse) {
    sparse_ftran(ws, x);
    return;
  }
  dense_flush(ws);
  double *t = ws->tmp;
  memcpy(t, x, sizeof *t * (size_t)N);
  memset(x, 0, sizeof *x * (size_t)N);
  for (int k = 0; k < N; k++) {
    double tk = t[k];
    if (tk == 0.0) continue;
    const double *b = ws->Binv + (size_t)k * N;
    col_axpy(x, b, tk, N);
  }
}

/* col += mk B^-1 e_k, which is mk e_k while column k of B^-1 is a unit
 * vector (never touched since the identity) */
static PIVOT_INLINE void ftran_add(const wham_lcp_workspace *ws, double *col, int k, double mk, int N) {
  if (ws->unit[k]) {
    col[k] += mk;
    return;
  }
  col_axpy(col, ws->Binv + (size_t)k * N, mk, N);
}

/* -m where u is 1, else +0, without a branch: which columns of B^-1 are
 * still unit vectors is no pattern a predictor learns */
static inline double unit_select(unsigned char u, double m) {
  double v = 0.0 - m;
  uint64_t b;
  memcpy(&b, &v, sizeof b);
  b &= (uint64_t)0 - (uint64_t)u;
  memcpy(&v, &b, sizeof v);
  return v;
}

/* col = B^-1 (-m) for a dense column m of M: -m_k in row k for each unit
 * column k of B^-1, in one pass that also clears the rest, then the
 * non-unit columns from their list, those where m has a zero skipped. */
static PIVOT_INLINE void dense_ftran_m(const wham_lcp_workspace *ws, const double *m, double *restrict col, int N) {
  const unsigned char *u = ws->unit;
  for (int k = 0; k < N; k++) col[k] = unit_select(u[k], m[k]);
  const int *nu = ws->nonunit;
  for (int i = 0, nn = ws->n_nonunit; i < nn; i++) {
    int k = nu[i];
    if (m[k] != 0.0) col_axpy(col, ws->Binv + (size_t)k * N, -m[k], N);
  }
}

/* col = B^-1 a_v */
static PIVOT_INLINE void basis_ftran_var(wham_lcp_workspace *ws, int v, double *col, int N) {
  const prob *P = ws->P;
  if (ws->sparse) {
    var_column(ws, v, col);
    sparse_ftran(ws, col);
    return;
  }
  int c = var_mcol(P, v);
  if (c < 0 && v != P->nf + 2 * P->n) {
    memcpy(col, ws->Binv + (size_t)v * N, sizeof *col * (size_t)N);
  } else {
    memset(col, 0, sizeof *col * (size_t)N);
    if (c >= 0 && !P->Mc) {
      /* M in compressed columns (a cold start needs no dense copy): its
       * entries, repeated rows adding up as they should */
      for (int t = P->Mp[c]; t < P->Mp[c + 1]; t++) ftran_add(ws, col, P->Mi[t], -P->Mx[t], N);
    } else if (c >= 0) {
      dense_ftran_m(ws, P->Mc + (size_t)c * N, col, N);
    } else {
      /* z0: its column is -d */
      const double *d = ws->dvec;
      for (int k = 0; k < N; k++)
        if (d[k] != 0.0) ftran_add(ws, col, k, -d[k], N);
    }
  }
  if (ws->pend) dense_apply_pending(ws, col);
}

/* Replace the basic variable at position r; col = B^-1 a_entering. */
static PIVOT_INLINE int basis_update(wham_lcp_workspace *ws, int r, const double *col, int N) {
  ws->since_refactor++;
  if (ws->sparse) return sparse_push_eta(ws, r, col);
  double inv = 1.0 / col[r];
  if (N >= PEND_MIN) {
    /* kept, and applied with the next ones in one pass over Binv
     * (dense_flush): from N = 64 the inverse's k columns outgrow the
     * first-level cache, and one at a time each update read and wrote all
     * of them again (stacks of 10 boxes 1.25x faster, chains 1.16-1.19x).
     * The columns of the ftran (basis_ftran_var) go through the pending
     * updates, and whatever reads the inverse itself (the lexicographic
     * rule, basis_solve) applies them first. */
    int e = ws->pend;
    memcpy(ws->pend_c + (size_t)e * N, col, sizeof *col * (size_t)N);
    ws->pend_r[e] = r;
    ws->pend_inv[e] = inv;
    ws->pend = e + 1;
    if (ws->pend == PEND_MAX) dense_flush(ws);
    return 0;
  }
  /* a unit column e_k, k != r, has a zero in row r and stays as it is; the
   * columns are independent, so the others are updated in any order */
  if (ws->unit[r]) {
    ws->unit[r] = 0;
    ws->nonunit[ws->n_nonunit++] = r;
  }
  const double *c = col;
  const int *nu = ws->nonunit;
  for (int i = 0, m = ws->n_nonunit; i < m; i++) {
    double *b = ws->Binv + (size_t)nu[i] * N;
    double t = b[r] * inv;
    if (t == 0.0) continue;
    col_axpy_neg(b, c, t, N);
    b[r] = t;
  }
  return 0;
}

/* xB = B^-1 q */
static void basis_xb(wham_lcp_workspace *ws) {
  memcpy(ws->xB, ws->P->q, sizeof *ws->xB * (size_t)ws->P->N);
  basis_solve(ws, ws->xB);
}

/* ---- Lemke --------------------------------------------------------------- */

static inline int is_free_pos(const wham_lcp_workspace *ws, int p) { return ws->P->nf > 0 && ws->head[p] < ws->P->nf; }
#define is_free_pos_ws is_free_pos

/* Lexicographic comparison of rows a / ca and b / cb, their k-th entries at
 * a[k sa] and b[k sb] (stride 1 for a row copied out, N for a row of the
 * dense B^-1 read in place, its column k at Binv + k N): <0 when a/ca is
 * smaller. Entries closer than a small fraction of the rows' size are taken
 * as equal, so that rounding noise in B^-1 does not decide. */
static PIVOT_INLINE int lex_cmp(const double *a, size_t sa, double ca, const double *b, size_t sb, double cb, int N) {
  double ia = 1.0 / ca, ib = 1.0 / cb;
  double s0 = 0, s1 = 0;
  for (int k = 0; k < N; k++) {
    s0 = dmax(s0, fabs(a[(size_t)k * sa]));
    s1 = dmax(s1, fabs(b[(size_t)k * sb]));
  }
  double tol = 1e-11 * dmax(s0 * ia, s1 * ib);
  for (int k = 0; k < N; k++) {
    double x = a[(size_t)k * sa] * ia, y = b[(size_t)k * sb] * ib;
    if (x < y - tol) return -1;
    if (x > y + tol) return 1;
  }
  return 0;
}

/* lex_pick on the sparse back end: the rows in batches, each compared in
 * turn with the best so far as one at a time would be; the best's row is
 * copied out of the batch only when another batch follows. Kept out of
 * line, so that the dense back end's pivoting stays small. */
static __attribute__((noinline)) int lex_pick_sparse(wham_lcp_workspace *ws, const int *cand, int nc, const double *col) {
  int N = ws->P->N;
  int best = cand[0];
  double *Y = ws->lexrows;
  const double *brow = NULL;
  for (int t0 = 0; t0 < nc; t0 += LEX_BATCH) {
    int m = nc - t0 < LEX_BATCH ? nc - t0 : LEX_BATCH;
    if (brow && brow != ws->row1) {
      memcpy(ws->row1, brow, sizeof *ws->row1 * (size_t)N);
      brow = ws->row1;
    }
    sparse_rows(ws, cand + t0, m, Y);
    for (int j = 0; j < m; j++) {
      int p = cand[t0 + j];
      const double *y = Y + (size_t)j * N;
      if (!brow) {
        brow = y;
        continue;
      }
      if (lex_cmp(y, 1, fabs(col[p]), brow, 1, fabs(col[best]), N) < 0) {
        best = p;
        brow = y;
      }
    }
  }
  return best;
}

/* Among candidate positions cand[0..nc) pick the lexicographic minimum of
 * (B^-1)_p / scale_p, where scale_p = |col_p|. */
static PIVOT_INLINE int lex_pick(wham_lcp_workspace *ws, const int *cand, int nc, const double *col, int N) {
  if (ws->sparse) return lex_pick_sparse(ws, cand, nc, col);
  /* the rows of B^-1 as it is (forming them from the pending updates
   * instead, without the flush, was 3-4 % slower) */
  dense_flush(ws);
  int best = cand[0];
  const double *Bi = ws->Binv;
  if (ws->n_nonunit == 0) {
    /* B^-1 = I: the rows are e_p / |col_p|, and of two (p > b) the one
     * with the later unit entry is the smaller unless |col_p| is so far
     * below |col_b| that lex_cmp's tolerance hides e_b's entry */
    for (int t = 1; t < nc; t++) {
      double ia = 1.0 / fabs(col[cand[t]]), ib = 1.0 / fabs(col[best]);
      if (0.0 < ib - 1e-11 * dmax(ia, ib)) best = cand[t];
    }
    return best;
  }
  for (int t = 1; t < nc; t++) {
    int p = cand[t];
    if (lex_cmp(Bi + p, (size_t)N, fabs(col[p]), Bi + best, (size_t)N, fabs(col[best]), N) < 0) best = p;
  }
  return best;
}

/* The smallest of the basic values of the complementarity rows and 0
 * (*lo), and the largest magnitude among them and the problem's scale
 * max(1, max |q|) (*hi). */
static void basic_range(const wham_lcp_workspace *ws, double *lo, double *hi) {
  double l = 0.0, h = ws->qscale;
  for (int p = ws->P->nf; p < ws->P->N; p++) {
    l = dmin(l, ws->xB[p]);
    h = dmax(h, fabs(ws->xB[p]));
  }
  *lo = l;
  *hi = h;
}

/* Pivot the entering variable v in at position r with column col. */
static PIVOT_INLINE int do_pivot(wham_lcp_workspace *ws, int r, int v, const double *col, int *leaving, int N) {
  double t = ws->xB[r] / col[r];
  double *restrict x = ws->xB;
  /* values within rounding of zero are degenerate zeros: make them exact so
   * that ties are seen as ties and the lexicographic rule decides them */
  double snap = ws->snap;
#pragma omp simd
  for (int p = 0; p < N; p++) {
    double y = x[p] - t * col[p];
    x[p] = fabs(y) <= snap ? 0.0 : y;
  }
  x[r] = fabs(t) <= snap ? 0.0 : t;
  int st = basis_update(ws, r, col, N);
  if (st) return st;
  *leaving = ws->head[r];
  ws->pos[*leaving] = -1;
  ws->head[r] = v;
  ws->pos[v] = r;
  return 0;
}


/* After a ray, problems with up to ENUM_MAX complementarity rows are settled
 * by trying every complementary basis (2^ENUM_MAX principal solves). */
#define ENUM_MAX 10

/* Basic values within SNAP_REL of the problem's scale are degenerate zeros. */
#define SNAP_REL 1e-11


/* After a pivot of step t: track runs of degenerate pivots and report 1 when
 * a basis repeats within one (a cycle that rounding let through the
 * lexicographic rule). */
static int cycle_check(wham_lcp_workspace *ws, int entering, int leaving, double t) {
  ws->hash ^= ws->keys[entering] ^ ws->keys[leaving];
  if (t > 0) {
    ws->ring_len = 0;
    return 0;
  }
  int k = ws->ring_len < 64 ? ws->ring_len : 64;
  for (int i = 0; i < k; i++)
    if (ws->ring[i] == ws->hash) return 1;
  ws->ring[ws->ring_len % 64] = ws->hash;
  ws->ring_len++;
  return 0;
}

/* Break a cycle: move the basic solution off the degenerate vertex by tiny
 * distinct amounts (the same as perturbing q by B delta); the answer is
 * recomputed from the true q on the final basis. */
static void perturb(wham_lcp_workspace *ws, double scale) {
  int N = ws->P->N;
  for (int p = 0; p < N; p++) {
    if (is_free_pos_ws(ws, p)) continue;
    double d = 1e-9 * scale * (1.0 + (double)(var_key(p + 7 * ws->perturbed) % 1000u) / 1000.0);
    ws->xB[p] = dmax(ws->xB[p], 0.0) + d;
  }
  ws->perturbed++;
  ws->ring_len = 0;
}

/* The ratio test's pass over positions from..N-1: entries of col within
 * ptol of zero become zeros, rat_p = max(x_p, 0) / col_p where col_p > ptol
 * (else infinite), and the smallest ratio is returned. On x86-64 two
 * positions a step in SSE2, which the compiler does not do by itself while
 * floating-point traps are kept (the same operations, so the same bits). */
static PIVOT_INLINE double ratio_pass(double *restrict col, const double *restrict x, double *restrict rat, int from,
                                      int N, double ptol) {
  double minr = INFINITY;
  int p = from;
#if defined(__SSE2__)
  const __m128d vtol = _mm_set1_pd(ptol), vinf = _mm_set1_pd(INFINITY), one = _mm_set1_pd(1.0);
  const __m128d zero = _mm_setzero_pd(), sign = _mm_set1_pd(-0.0);
  __m128d vmin = vinf;
  for (; p + 2 <= N; p += 2) {
    __m128d c = _mm_loadu_pd(col + p);
    /* |c| <= ptol: a zero */
    c = _mm_andnot_pd(_mm_cmple_pd(_mm_andnot_pd(sign, c), vtol), c);
    _mm_storeu_pd(col + p, c);
    __m128d pos = _mm_cmpgt_pd(c, vtol);
    __m128d den = _mm_or_pd(_mm_and_pd(pos, c), _mm_andnot_pd(pos, one));
    __m128d t = _mm_div_pd(_mm_max_pd(_mm_loadu_pd(x + p), zero), den);
    t = _mm_or_pd(_mm_and_pd(pos, t), _mm_andnot_pd(pos, vinf));
    _mm_storeu_pd(rat + p, t);
    vmin = _mm_min_pd(t, vmin);
  }
  double lanes[2];
  _mm_storeu_pd(lanes, vmin);
  minr = dmin(lanes[0], lanes[1]);
#endif
  for (; p < N; p++) {
    double c = col[p];
    c = fabs(c) <= ptol ? 0.0 : c;
    col[p] = c;
    double t = dmax(x[p], 0.0) / (c > ptol ? c : 1.0);
    t = c > ptol ? t : INFINITY;
    rat[p] = t;
    minr = t < minr ? t : minr;
  }
  return minr;
}

/* Lemke's pivoting for lemke_run, N the problem's size (a constant in one
 * of its copies). */
static PIVOT_INLINE int lemke_core(wham_lcp_workspace *ws, int max_piv, int *pivots, int N) {
  const prob *P = ws->P;
  int nf = P->nf, n = P->n;
  int z0 = nf + 2 * n;
  double *xB = ws->xB, *col = ws->col, *rat = ws->rat;
  /* Free variables start basic at positions 0..nf-1 and never leave, so
   * the ratio tests run over positions nf..N-1 only. */
  double qscale = ws->qscale;
  double feas = ws->zero_tol * qscale;
  ws->snap = SNAP_REL * qscale;
  for (int p = 0; p < N; p++)
    if (fabs(xB[p]) <= ws->snap) xB[p] = 0.0;

  double xmin = 0;
  for (int p = nf; p < N; p++) xmin = dmin(xmin, xB[p]);
  if (xmin >= -feas) return WHAM_LCP_SOLVED;
  ws->hash = 0;
  for (int p = 0; p < N; p++) ws->hash ^= ws->keys[ws->head[p]];
  ws->ring_len = 0;
  ws->rejects = 0;

  /* z0 enters */
  basis_ftran_var(ws, z0, col, N);
  int nc = 0, r = -1;
  double best = INFINITY;
  for (int p = nf; p < N; p++) {
    double c = col[p];
    double t = xB[p] / (c < 0 ? -c : 1.0);
    rat[p] = c < 0 ? t : INFINITY;
  }
  for (int p = nf; p < N; p++)
    if (rat[p] < best) { best = rat[p]; r = p; }
  if (r < 0) return WHAM_LCP_RAY_TERMINATION;
  for (int p = nf; p < N; p++)
    if (rat[p] <= best + 1e-12 * fabs(best)) ws->cand[nc++] = p;
  if (nc > 1) {
    /* the lexicographic minimum of [x_p, B^-1_p] / |col_p| */
    r = lex_pick(ws, ws->cand, nc, col, N);
  }
  int leaving;
  int st = do_pivot(ws, r, z0, col, &leaving, N);
  if (st) return st;
  (*pivots)++;

  for (;;) {
    if (leaving == z0) return WHAM_LCP_SOLVED;
    if (*pivots >= max_piv) return WHAM_LCP_PIVOT_LIMIT;
    int entering = (leaving < nf + n) ? leaving + n : leaving - n;
    basis_ftran_var(ws, entering, col, N);
    int confirmed = ws->since_refactor == 0;
    int nrej = 0;
  ratio_test:;
    for (int t = 0; t < nrej; t++) col[ws->rej[t]] = 0.0;
    double cmax = 0, xmax = 0;
#pragma omp simd reduction(max : cmax, xmax)
    for (int p = nf; p < N; p++) {
      cmax = dmax(cmax, fabs(col[p]));
      xmax = dmax(xmax, fabs(xB[p]));
    }
    double ptol = ws->zero_tol * (cmax > 0 ? cmax : 1.0);
    ws->snap = SNAP_REL * dmax(qscale, xmax);
    /* entries within rounding of zero are zeros, in the ratio test and in
     * the update alike; one pass also forms every ratio */
    for (int p = 0; p < nf; p++)
      if (fabs(col[p]) <= ptol) col[p] = 0.0;
    /* the smallest ratio; none below INFINITY is a ray (the row that
     * attains it is among the tied rows found below) */
    double minr = ratio_pass(col, xB, rat, nf, N, ptol);
    r = minr < INFINITY ? nf : -1;
    if (r < 0 && !confirmed) {
      /* A ray is reported only as seen from a basis factored afresh: after
       * many updates the column's small positive entries may have been
       * rounded away, or the basic values gone wrong (then the pivoting
       * has lost its way: ray_lost). */
      confirmed = 1;
      int f = basis_factor(ws);
      if (f < 0) return f;
      if (f > 0) return WHAM_LCP_SINGULAR_BASIS;
      basis_xb(ws);
      double xl, xm;
      basic_range(ws, &xl, &xm);
      if (xl < -1e-6 * xm) {
        /* retried like a ray, but reported singular if it stays the last word */
        ws->ray_lost = 1;
        return WHAM_LCP_RAY_TERMINATION;
      }
      for (int p = 0; p < N; p++)
        if (fabs(xB[p]) <= ws->snap) xB[p] = 0.0;
      basis_ftran_var(ws, entering, col, N);
      goto ratio_test;
    }
    if (r < 0 && ws->pos[z0] >= 0 && xB[ws->pos[z0]] <= feas) {
      /* z0 is still basic but already at zero (its row lost the tie at the
       * step that brought it there, by rounding): the basis is then an
       * answer, the entering pair both nonbasic, and the column's lack of a
       * positive entry says nothing. The stack of 167 boxes of seed 0 met
       * this at pivot 2826 and ended, after the retries, singular. z0 then
       * leaves by a pivot of step 0 for the one of the pair whose entry in
       * its row is the larger against its column (the values stay as they
       * are), so that the basis given back is complementary: a warm start
       * from it is one factorization, where with z0 left in and the pair
       * guessed from it (the stack of 50 boxes of seed 0) the basis was
       * singular and the warm start went cold. */
      int r0 = ws->pos[z0], other = leaving; /* the pair's other one left at the last pivot */
      double best = 0.0, cm = 0.0;
      for (int p = 0; p < N; p++) cm = dmax(cm, fabs(col[p]));
      if (cm > 0.0) best = fabs(col[r0]) / cm;
      double *oc = ws->row2;
      basis_ftran_var(ws, other, oc, N);
      double om = 0.0;
      for (int p = 0; p < N; p++) om = dmax(om, fabs(oc[p]));
      int use_other = om > 0.0 && fabs(oc[r0]) / om > best;
      if (use_other) best = fabs(oc[r0]) / om;
      if (best > PIVOT_SUSPECT) {
        xB[r0] = 0.0;
        int st = do_pivot(ws, r0, use_other ? other : entering, use_other ? oc : col, &leaving, N);
        if (st) return st;
        (*pivots)++;
      }
      return WHAM_LCP_SOLVED;
    }
    if (r < 0) {
      /* ray: the entering variable grows by 1, the basic ones by -col */
      memset(ws->ray, 0, sizeof *ws->ray * (size_t)N);
      ws->ray_z0 = 0;
      int ce = var_mcol(P, entering);
      if (ce >= 0) ws->ray[ce] = 1.0;
      for (int p = 0; p < N; p++) {
        int v = ws->head[p];
        int c = var_mcol(P, v);
        if (c >= 0) ws->ray[c] = -col[p];
        else if (v == z0) ws->ray_z0 = -col[p];
      }
      ws->has_ray = 1;
      return WHAM_LCP_RAY_TERMINATION;
    }
    double ttol = 1e-12 * (minr + xmax / (cmax > 0 ? cmax : 1.0));
    double lim = minr + ttol;
    nc = 0;
    int z0pos = ws->pos[z0];
    int z0tied = 0;
    for (int p = nf; p < N; p++)
      if (rat[p] <= lim) {
        ws->cand[nc++] = p;
        z0tied |= p == z0pos;
      }
    /* z0 leaving ends the method with an answer that is checked anyway: it
     * counts as tied within a wider margin, since the drift of the values
     * the updates carry (5e-10 of the ratio on a stack of 20 boxes) can part
     * a true tie by more than the margin for the others */
    if (!z0tied && z0pos >= 0 && rat[z0pos] <= minr + 1000.0 * ttol) {
      /* but only when the rows whose ratios are smaller stay within
       * rounding of zero at its step: on plant steps whose contacts come
       * in pairs with equal tangential rows, a row's ratio was 1.5e-10
       * below z0's, inside the margin, and z0 leaving first left it
       * 1.2-1.6e-9 negative, a final basis that neither the refinement nor
       * the polish mends, nor a retry (16 of the 254,975 LCPs of
       * `bench_lcp --sweep 60` on the dense back end, 5 on the sparse) */
      double t0 = rat[z0pos], worst = 0.0;
      for (int p = nf; p < N; p++)
        if (rat[p] < t0) worst = dmax(worst, col[p] * (t0 - rat[p]));
      z0tied = worst <= 10.0 * ws->snap;
    }
    if (z0tied) {
      r = z0pos;
    } else if (nc == 1) {
      r = ws->cand[0];
    } else {
      /* a tied row with a pivot far below the others' is likely a rounded
       * zero: leave it out before the lexicographic choice */
      double cbig = 0;
      for (int t = 0; t < nc; t++) cbig = dmax(cbig, col[ws->cand[t]]);
      int m = 0;
      for (int t = 0; t < nc; t++)
        if (col[ws->cand[t]] >= 1e-6 * cbig) ws->cand[m++] = ws->cand[t];
      r = m > 1 ? lex_pick(ws, ws->cand, m, col, N) : ws->cand[0];
    }
    if (ws->sparse && col[r] < PIVOT_SUSPECT * cmax && nrej < REJ_MAX && ws->rejects < REJ_BUDGET) {
      /* A pivot this small against its column may be a zero that the
       * rounding of an ill-conditioned basis made positive: entering on it
       * would make the basis singular in exact arithmetic (the next
       * refactorization finds it so, and the path is lost). It is taken
       * only when the basis it makes is one the factorization accepts,
       * else counted as zero and the ratio test run again. */
      int f = sparse_trial(ws, r, entering);
      if (f < 0) return f;
      if (f > 0) {
        ws->rej[nrej++] = r;
        ws->rejects++;
        goto ratio_test;
      }
    }
    double step = dmax(xB[r], 0.0) / col[r];
    st = do_pivot(ws, r, entering, col, &leaving, N);
    if (st) return st;
    (*pivots)++;
    if (cycle_check(ws, entering, leaving, step > 10 * ttol + 1e-14 * xmax / (cmax > 0 ? cmax : 1.0) ? step : 0.0)) perturb(ws, qscale);
    if (ws->since_refactor >= ws->refactor_every && leaving != z0) {
      int f = basis_factor(ws);
      if (f < 0) return f;
      if (f > 0) return WHAM_LCP_SINGULAR_BASIS;
      basis_xb(ws);
      for (int p = 0; p < N; p++)
        if (fabs(xB[p]) <= ws->snap) xB[p] = 0.0;
    }
  }
}

/* Run Lemke from the current factored basis with xB computed. Returns an
 * outcome (>= 0) or a negative status. */
HOT_ALIGN static int lemke_run(wham_lcp_workspace *ws, int max_piv, int *pivots) {
  return AT_FIXED_SIZE(ws->P->N, lemke_core, ws, max_piv, pivots);
}

/* The natural-map residual of row i: |w_i| on an equality row (i < nf),
 * |min(z_i, w_i)| on a complementarity row. */
static inline double row_residual(int i, int nf, double z, double w) {
  /* an infinite z with w = 0 (or the reverse) is no answer, though min is 0 */
  if (!(fabs(z) < INFINITY && fabs(w) < INFINITY)) return INFINITY;
  return i < nf ? fabs(w) : fabs(dmin(z, w));
}

/* Its largest over the N rows (a row with a value not finite counts as
 * infinitely wrong). */
static double natural_residual(int N, int nf, const double *z, const double *w) {
  double res = 0;
  for (int i = 0; i < N; i++) {
    double r = row_residual(i, nf, z[i], w[i]);
    if (!(r <= res)) res = r;
  }
  return res;
}

/* z (N) from the basic solution; w = M z + q; the residual. */
/* Returns the residual; *rel_out receives the worst row residual relative
 * to 1 + sum_j |M_ij z_j| + |q_i|, the size of that row's terms, among the
 * rows whose residual exceeds tol (a row within tol is within it relative
 * to its terms too, so rel <= tol either way; on a dense M the terms are
 * summed for those rows only). */
static double extract(wham_lcp_workspace *ws, double tol, double *rel_out) {
  const prob *P = ws->P;
  int N = P->N, nf = P->nf, n = P->n;
  double *z = ws->zf;
  memset(z, 0, sizeof *z * (size_t)N);
  for (int p = 0; p < N; p++) {
    int v = ws->head[p];
    if (v < nf) z[v] = ws->xB[p];
    else if (v >= nf + n && v < nf + 2 * n) z[v - n] = dmax(ws->xB[p], 0.0);
  }
  int dense = P->Mc != NULL, have_abs = 0;
  prob_matvec(P, z, ws->wf, NULL);
  double res = 0, rel = 0;
  for (int i = 0; i < N; i++) {
    double r = row_residual(i, nf, z[i], ws->wf[i]);
    if (!(r <= res)) res = r; /* NaN propagates */
    if (r <= tol) continue;
    double a;
    if (dense) {
      a = fabs(P->q[i]);
      for (int j = 0; j < N; j++)
        if (z[j] != 0.0) a += fabs(P->Mc[(size_t)j * N + i] * z[j]);
    } else {
      /* the rows' sums from compressed columns, once and only when some
       * row needs its own */
      if (!have_abs) csc_absrow(P, z, ws->absrow);
      have_abs = 1;
      a = ws->absrow[i];
    }
    double ri = r / (1.0 + a);
    if (!(ri <= rel)) rel = ri;
  }
  if (rel_out) *rel_out = rel;
  return res;
}

/* B x for the current basis (dense columns, into out). */
static void basis_mul(wham_lcp_workspace *ws, const double *x, double *out) {
  const prob *P = ws->P;
  int N = P->N;
  memset(out, 0, sizeof *out * (size_t)N);
  for (int p = 0; p < N; p++) {
    double xp = x[p];
    if (xp == 0.0) continue;
    int v = ws->head[p];
    if (v >= P->nf && v < P->nf + P->n) out[v] += xp;
    else struct_axpy(ws, v, -xp, out);
  }
}

/* r = q - B x with the products and sums in long double, so that the
 * refinement converges to working precision on an ill-conditioned basis
 * (the residual of a double-precision product would be rounding noise of
 * the size of the correction sought). */
static void basis_residual_ext(wham_lcp_workspace *ws, const double *x, double *r, long double *acc) {
  const prob *P = ws->P;
  int N = P->N;
  for (int k = 0; k < N; k++) acc[k] = P->q[k];
  for (int p = 0; p < N; p++) {
    long double xp = x[p];
    if (xp == 0.0L) continue;
    int v = ws->head[p], c = var_mcol(P, v);
    if (c >= 0) {
      if (P->Mc) {
        const double *m = P->Mc + (size_t)c * N;
        for (int k = 0; k < N; k++) acc[k] += (long double)m[k] * xp;
      } else {
        for (int k = P->Mp[c]; k < P->Mp[c + 1]; k++) acc[P->Mi[k]] += (long double)P->Mx[k] * xp;
      }
    } else if (v == P->nf + 2 * P->n) {
      for (int k = 0; k < N; k++) acc[k] += (long double)ws->dvec[k] * xp;
    } else {
      acc[v] -= xp;
    }
  }
  for (int k = 0; k < N; k++) r[k] = (double)acc[k];
}

/* Refactor the final basis, re-solve and refine. 0 ok, 1 singular, <0 status. */
static int refine(wham_lcp_workspace *ws) {
  int N = ws->P->N;
  int f = basis_factor(ws);
  if (f) return f;
  basis_xb(ws);
  double *r = ws->col;
  for (int it = 0; it < 3; it++) {
    basis_residual_ext(ws, ws->xB, r, ws->acc);
    basis_solve(ws, r);
    for (int i = 0; i < N; i++) ws->xB[i] += r[i];
  }
  return 0;
}

static void set_cold_basis(wham_lcp_workspace *ws) {
  const prob *P = ws->P;
  int N = P->N;
  pos_clear(ws);
  for (int p = 0; p < N; p++) {
    ws->head[p] = p;
    ws->pos[p] = p;
    ws->dvec[p] = p < P->nf ? 0.0 : 1.0;
  }
}

/* The null spaces of the principal block G = M[T, T] (T: t row indices):
 * its rank r by LU with complete pivoting (entries below 1e-12 of the
 * largest are zeros), then d = t - r right null vectors (columns of X,
 * t x d, G X = 0) and left null vectors (columns of Y, Y' G = 0), all
 * column-major (G in ws->LU, X and Y in ws->Binv, which no factorization
 * holds yet). Returns r, or -1 when X and Y do not fit. */
static int principal_null(wham_lcp_workspace *ws, const int *T, int t, double **Xo, double **Yo) {
  const prob *P = ws->P;
  double *G = ws->LU, *c = ws->tmp;
  int *rp = ws->perm, *cp = ws->Dn; /* Dn's column patterns are reset after the search */
  for (int b = 0; b < t; b++) {
    int row = T[b];
    var_column(ws, row < P->nf ? row : row + P->n, c);
    for (int a = 0; a < t; a++) G[(size_t)b * t + a] = c[T[a]];
  }
  for (int k = 0; k < t; k++) rp[k] = cp[k] = k;
  double gmax = 0;
  for (size_t k = 0; k < (size_t)t * (size_t)t; k++) gmax = dmax(gmax, fabs(G[k]));
  double tiny = 1e-12 * gmax;
#define GE(i, j) G[(size_t)(j) * t + (i)]
  int r = 0;
  for (; r < t; r++) {
    int pi = r, pj = r;
    double best = 0;
    for (int j = r; j < t; j++)
      for (int i = r; i < t; i++)
        if (fabs(GE(i, j)) > best) { best = fabs(GE(i, j)); pi = i; pj = j; }
    if (!(best > tiny)) break;
    for (int i = 0; i < t; i++) { double x = GE(i, r); GE(i, r) = GE(i, pj); GE(i, pj) = x; }
    for (int j = 0; j < t; j++) { double x = GE(r, j); GE(r, j) = GE(pi, j); GE(pi, j) = x; }
    int x = cp[r]; cp[r] = cp[pj]; cp[pj] = x;
    x = rp[r]; rp[r] = rp[pi]; rp[pi] = x;
    for (int i = r + 1; i < t; i++) {
      double f = GE(i, r) / GE(r, r);
      GE(i, r) = f; /* the multiplier, L below the diagonal */
      if (f == 0.0) continue;
      for (int j = r + 1; j < t; j++) GE(i, j) -= f * GE(r, j);
    }
  }
  int d = t - r;
  if (2 * (size_t)t * (size_t)d > (size_t)ws->dense_cap * (size_t)ws->dense_cap) return -1; /* no room */
  double *X = ws->Binv, *Y = X + (size_t)t * d;
  /* right: x = Q [ -U11^-1 U12 e_j ; e_j ] */
  for (int j = 0; j < d; j++) {
    double *x = X + (size_t)j * t, *v = c;
    for (int k = 0; k < t; k++) v[k] = 0.0;
    v[r + j] = 1.0;
    for (int k = r - 1; k >= 0; k--) {
      double sum = -GE(k, r + j);
      for (int l = k + 1; l < r; l++) sum -= GE(k, l) * v[l];
      v[k] = sum / GE(k, k);
    }
    for (int k = 0; k < t; k++) x[cp[k]] = v[k];
  }
  /* left: y' = [ -L21 L11^-1 , e_j' ] P, i.e. y' P' solves y1' L11 = -l_j' */
  for (int j = 0; j < d; j++) {
    double *y = Y + (size_t)j * t, *v = c;
    for (int k = 0; k < t; k++) v[k] = 0.0;
    v[r + j] = 1.0;
    for (int k = r - 1; k >= 0; k--) {
      double sum = -GE(r + j, k);
      for (int l = k + 1; l < r; l++) sum -= v[l] * GE(l, k);
      v[k] = sum;
    }
    for (int k = 0; k < t; k++) y[rp[k]] = v[k];
  }
#undef GE
  *Xo = X;
  *Yo = Y;
  return r;
}

/* M[p, j], j the column of M of the variable of block row `row` (its u or
 * its z). */
static double mixed_row_entry(const wham_lcp_workspace *ws, int p, int row) {
  const prob *P = ws->P;
  int mc = var_mcol(P, row < P->nf ? row : row + P->n);
  if (P->Mc) return P->Mc[(size_t)mc * P->N + p];
  double m = 0;
  for (int q = P->Mp[mc]; q < P->Mp[mc + 1]; q++)
    if (P->Mi[q] == p) m = P->Mx[q];
  return m;
}

/* Whether some of the def null vectors (V, stride ld) sees v (nt entries):
 * v'x_j off zero by more than 1e-10 of its terms. dot[j] = v'x_j; *best
 * (optional) the j of the largest such |v'x_j|. */
static int null_sees(const double *V, int ld, int def, const double *v, int nt, double *dot, int *best) {
  int seen = 0;
  double big = 0;
  for (int j = 0; j < def; j++) {
    const double *x = V + (size_t)j * ld;
    double sum = 0, a = 0;
    for (int k = 0; k < nt; k++) {
      sum += v[k] * x[k];
      a += fabs(v[k] * x[k]);
    }
    dot[j] = sum;
    if (fabs(sum) > 1e-10 * a && a > 0) {
      seen = 1;
      if (fabs(sum) > big) {
        big = fabs(sum);
        if (best) *best = j;
      }
    }
  }
  return seen;
}

/* The rows that complete the free block to a nonsingular principal block,
 * found by eliminating the grown block M[T, T] again for every row taken
 * (O(t^3) each): what mixed_start falls back on when the basis' factorization
 * finds the block its null vectors chose singular. T[0..nf)
 * are the free rows; returns the deficiency left (0: T[0..*nt) is the
 * block), or -1 when the block does not fit. */
static int mixed_rows_by_elimination(wham_lcp_workspace *ws, int *T, int *nt_out) {
  const prob *P = ws->P;
  int N = P->N, nf = P->nf, n = P->n, nt = nf;
  double *X, *Y, *c = ws->row2, *v = ws->row1, *dot = ws->rat;
  int rank = principal_null(ws, T, nt, &X, &Y);
  int def = rank < 0 ? 1 : nf - rank;
  for (int p = nf; p < N && def > 0 && rank >= 0; p++) {
    var_column(ws, p + n, c);
    for (int k = 0; k < nt; k++) v[k] = c[T[k]];
    int col_out = null_sees(Y, nt, def, v, nt, dot, NULL), row_out = 0;
    if (col_out) {
      for (int k = 0; k < nt; k++) v[k] = mixed_row_entry(ws, p, T[k]);
      row_out = null_sees(X, nt, def, v, nt, dot, NULL);
    }
    if (col_out && row_out) {
      T[nt++] = p;
      rank = principal_null(ws, T, nt, &X, &Y);
      if (rank < 0) break;
      def = nt - rank;
    }
  }
  *nt_out = nt;
  return rank < 0 ? -1 : def;
}

/* The basis of the mixed start: every free variable, the z of the rows
 * T[nf..nt) and the w of the others; factored (basis_factor's result). */
static int mixed_basis(wham_lcp_workspace *ws, const int *T, int nt) {
  const prob *P = ws->P;
  int N = P->N, nf = P->nf, n = P->n;
  pos_clear(ws);
  for (int p = 0; p < N; p++) {
    ws->head[p] = p;
    ws->pos[p] = p;
  }
  for (int k = nf; k < nt; k++) {
    int p = T[k];
    ws->pos[p] = -1;
    ws->head[p] = p + n;
    ws->pos[p + n] = p;
  }
  return basis_factor(ws);
}

/* The cold start of a mixed LCP keeps the free variables basic beside the
 * complementarity rows' w: the basis [A 0; D I], singular when the free
 * block A is (the circuit equations of a diode bridge, whose dependent rows
 * the diodes' currents complete). Then some z_i join the basis in place of
 * their w_i: in row order, each that lowers the rank deficiency of the
 * principal block M[T, T] (T the free rows and the rows chosen) until it is
 * nonsingular, and Lemke starts from that complementary basis with the
 * covering vector carried into it (d := B d, so that z0 moves every basic
 * complementarity value alike, as it does from the identity). Returns 0
 * (basis set and factored, xB computed), 1 when none was found (or the
 * problem is beyond the dense buffers, or the search would take more than
 * about 2e9 flops), <0 status. */
static int mixed_start(wham_lcp_workspace *ws) {
  const prob *P = ws->P;
  int N = P->N, nf = P->nf, n = P->n;
  if (nf == 0 || N > ws->dense_cap) return 1;
  /* the block's elimination with complete pivoting, about nf^3 flops, kept
   * well below a second's work */
  if ((double)nf * nf * nf * (nf > 8 ? 8 : nf) > 2e9) return 1;
  int *T = ws->cand, nt = nf;
  for (int i = 0; i < nf; i++) T[i] = i;
  double *X, *Y, *c = ws->row2, *rowp = ws->row1;
  int rank = principal_null(ws, T, nt, &X, &Y);
  int def = rank < 0 ? 1 : nf - rank;
  /* The null spaces follow the block as it grows: with a column c outside
   * the range of G and a row r' outside its row space, [G c; r' m] has rank
   * two more, its right null vectors are [x; 0] for the x of G's with
   * r' x = 0 and its left ones [y; 0] for y' c = 0, so one elimination among
   * the vectors (O(t d)) replaces an elimination of the block (O(t^3)).
   * They are kept in ws->LU, stride ld = nf + def, the most rows the block
   * can reach: 2 ld def <= N^2 since def <= min(nf, n). */
  if (rank < 0 || def > n) { /* no room, or more than the complementarity rows could mend */
    dense_pattern_reset(ws, N);
    return 1;
  }
  int ld = nf + def;
  double *Xs = ws->LU, *Ys = Xs + (size_t)ld * def;
  for (int j = 0; j < def; j++) {
    memcpy(Xs + (size_t)j * ld, X + (size_t)j * nt, sizeof *Xs * (size_t)nt);
    memcpy(Ys + (size_t)j * ld, Y + (size_t)j * nt, sizeof *Ys * (size_t)nt);
  }
  double *ry = ws->rat, *rx = ws->tmp; /* y_j' c and r' x_j */
  /* a row p lowers the deficiency when its column M[T, p] leaves the
   * block's range and its row M[p, T] its row space: some left null
   * vector sees the column, some right one the row */
  for (int p = nf; p < N && def > 0; p++) {
    var_column(ws, p + n, c); /* the basis column of z_p: -M[:, p] */
    int jy = -1, jx = -1;
    for (int k = 0; k < nt; k++) rowp[k] = c[T[k]];
    if (!null_sees(Ys, ld, def, rowp, nt, ry, &jy)) continue;
    for (int k = 0; k < nt; k++) rowp[k] = mixed_row_entry(ws, p, T[k]);
    if (!null_sees(Xs, ld, def, rowp, nt, rx, &jx)) continue;
    T[nt++] = p;
    /* x_j -= x_jx (r' x_j / r' x_jx), and x_jx goes; likewise y by c */
    double *vx = Xs + (size_t)jx * ld, *vy = Ys + (size_t)jy * ld;
    for (int j = 0; j < def; j++) {
      if (j != jx && rx[j] != 0.0) {
        double f = rx[j] / rx[jx], *x = Xs + (size_t)j * ld;
        for (int k = 0; k < nt - 1; k++) x[k] -= f * vx[k];
      }
      if (j != jy && ry[j] != 0.0) {
        double f = ry[j] / ry[jy], *y = Ys + (size_t)j * ld;
        for (int k = 0; k < nt - 1; k++) y[k] -= f * vy[k];
      }
    }
    def--;
    if (jx != def) memcpy(vx, Xs + (size_t)def * ld, sizeof *vx * (size_t)(nt - 1));
    if (jy != def) memcpy(vy, Ys + (size_t)def * ld, sizeof *vy * (size_t)(nt - 1));
    for (int j = 0; j < def; j++) {
      Xs[(size_t)j * ld + nt - 1] = 0.0;
      Ys[(size_t)j * ld + nt - 1] = 0.0;
    }
  }
  dense_pattern_reset(ws, N);
  if (def != 0) return 1;
  int f = mixed_basis(ws, T, nt);
  if (f > 0) {
    /* Rounding can let a row pass both tests where it raises the rank by
     * less than two (near-singular blocks: 17 of the mixed starts of
     * 20,000 random monotone MLCPs with singular free blocks), and the
     * basis' factorization finds the block singular: the search runs
     * again the slow way. */
    def = mixed_rows_by_elimination(ws, T, &nt);
    dense_pattern_reset(ws, N);
    if (def != 0) return 1;
    f = mixed_basis(ws, T, nt);
  }
  if (f) return f;
  double *d0 = ws->row1;
  for (int p = 0; p < N; p++) d0[p] = p < nf ? 0.0 : ws->dvec[p];
  basis_mul(ws, d0, ws->dvec);
  basis_xb(ws);
  return 0;
}

/* Mend a final basis that Lemke's pivoting reached by a slightly wrong way.
 * On a large degenerate problem the values the updates carry as zeros can
 * be wrong by more than the answer may be: factored afresh and refined, a
 * few hundred basic values of a granular-flow step come out near -1e-8
 * (in the units of q) though the pivoting had them at zero. Each negative
 * one, the worst first, changes places with its complement by one principal
 * pivot, unless the pivot element is a rounded zero (then it is left as it
 * is); then the basis is factored and refined again. Up to 3 swaps per
 * negative value at the start, plus 100; nothing is tried when more than an
 * eighth of the values are negative or one is below -1e-6 of the largest
 * (that is a wrong basis, not a drift). 0 done, 1 not polished or singular,
 * <0 status; the caller checks the answer. */
static int polish(wham_lcp_workspace *ws, int budget, int *pivots) {
  const prob *P = ws->P;
  int N = P->N, nf = P->nf, n = P->n;
  double *xB = ws->xB, *col = ws->col;
  int neg = 0;
  double xmax = ws->qscale, xmin = 0.0;
  for (int p = nf; p < N; p++) {
    neg += xB[p] < 0.0;
    xmax = dmax(xmax, fabs(xB[p]));
    xmin = dmin(xmin, xB[p]);
  }
  /* a drift, not a wrong answer: a few values, small against the rest */
  if (neg > N / 8 + 1 || xmin < -1e-6 * xmax) return 1;
  int limit = 3 * neg + 100;
  ws->snap = 0.0;
  for (int k = 0; k < limit && budget > 0; k++) {
    int r = -1;
    double worst = 0.0;
    for (int p = nf; p < N; p++)
      if (xB[p] < worst) { worst = xB[p]; r = p; }
    if (r < 0) break;
    int v = ws->head[r];
    int c = v < nf + n ? v + n : v - n;
    basis_ftran_var(ws, c, col, N);
    double cmax = 0;
    for (int p = 0; p < N; p++) cmax = dmax(cmax, fabs(col[p]));
    if (!(fabs(col[r]) > 1e-9 * cmax)) {
      xB[r] = 0.0; /* left as it is: the refinement below recomputes it */
      continue;
    }
    int leaving;
    int st = do_pivot(ws, r, c, col, &leaving, N);
    if (st) return st;
    budget--;
    (*pivots)++;
    if (ws->since_refactor >= ws->refactor_every) {
      int f = basis_factor(ws);
      if (f) return f;
      basis_xb(ws);
    }
  }
  return refine(ws);
}

/* One attempt from the basis in head/pos (factored unless identity).
 * Fills rep fields; returns an outcome or a negative status. */
static int attempt(wham_lcp_workspace *ws, int max_piv, double tol, int *pivots, double *res_out, int *refined) {
  int local = 0;
  int out = lemke_run(ws, max_piv, &local);
  *pivots += local;
  if (out < 0) return out;
  if (out != WHAM_LCP_SOLVED) return out;
  double rel;
  double res = extract(ws, tol, &rel);
  if (ws->perturbed || !(rel <= tol)) {
    int f = refine(ws);
    if (f < 0) return f;
    *refined = 1;
    if (f > 0) return WHAM_LCP_SINGULAR_BASIS;
    res = extract(ws, tol, &rel);
  }
  if (!(rel <= tol) && local < max_piv) {
    /* the pivoting drifted (see polish) */
    int f = polish(ws, max_piv - local, pivots);
    if (f < 0) return f;
    if (f == 0) res = extract(ws, tol, &rel);
  }
  *res_out = res;
  return rel <= tol ? WHAM_LCP_SOLVED : WHAM_LCP_SINGULAR_BASIS;
}

static int all_finite(const double *x, size_t k) {
  for (size_t i = 0; i < k; i++)
    if (!isfinite(x[i])) return 0;
  return 1;
}

static void report_init(wham_lcp_report *rep) {
  memset(rep, 0, sizeof *rep);
  rep->outcome = WHAM_LCP_BAD_INPUT;
  rep->residual = NAN;
}

/* y -= a x over n entries (distinct arrays) */
static inline void axpy_neg(double *restrict y, const double *restrict x, double a, int n) {
  int i = 0;
#if defined(__SSE2__)
  /* two entries a step, no peeling for alignment nor a scalar loop after:
   * the warm check's columns are a few entries long (12 x 12 blocks on the
   * plant's sliding steps), and the compiler's vector loop for them cost
   * about 50 instructions a call; the same multiply and subtract an entry */
  __m128d va = _mm_set1_pd(a);
  for (; i + 2 <= n; i += 2) _mm_storeu_pd(y + i, _mm_sub_pd(_mm_loadu_pd(y + i), _mm_mul_pd(_mm_loadu_pd(x + i), va)));
  if (i < n) y[i] -= x[i] * a;
#else
  for (; i < n; i++) y[i] -= x[i] * a;
#endif
}

/* 1 when every one of the cnt numbers is finite. A sum that holds an Inf
 * or a NaN is not finite, so a finite plain sum proves every entry finite
 * with one addition an entry; only a sum that came out not finite (an
 * entry that is not, or finite entries whose sum overflowed) is checked
 * again exactly. Sixteen entries a step in four independent sums of four
 * lanes, two SSE2 registers each or one AVX2 register where the processor
 * has it (the answer is the same): a warm start's check of a 16 x 16 M with
 * v - v in SSE2 was about a ninth of the solve, and half of that the
 * latency of its sums. */
#if defined(__GNUC__)
typedef double v4d __attribute__((vector_size(32)));
WIDE_CLONES static int all_finite_flat(const double *m, size_t cnt) {
  size_t t = 0;
  v4d a0 = {0.0, 0.0, 0.0, 0.0}, a1 = a0, a2 = a0, a3 = a0;
  for (; t + 16 <= cnt; t += 16) {
    v4d x0, x1, x2, x3;
    memcpy(&x0, m + t, sizeof x0);
    memcpy(&x1, m + t + 4, sizeof x1);
    memcpy(&x2, m + t + 8, sizeof x2);
    memcpy(&x3, m + t + 12, sizeof x3);
    a0 += x0;
    a1 += x1;
    a2 += x2;
    a3 += x3;
  }
  v4d r = (a0 + a1) + (a2 + a3);
  double s = (r[0] + r[1]) + (r[2] + r[3]);
  for (; t < cnt; t++) s += m[t];
  return s - s == 0.0 || all_finite(m, cnt);
}
#else
static int all_finite_flat(const double *m, size_t cnt) {
  double s = 0.0;
  for (size_t t = 0; t < cnt; t++) s += m[t];
  return s - s == 0.0 || all_finite(m, cnt);
}
#endif

/* The column-major copy of a row-major M, made on the first need. */
static void dense_need_mc(wham_lcp_workspace *ws) {
  const double *M = ws->mc_src;
  if (!M) return;
  int N = ws->P->N;
  double *Mc = ws->Mc;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) Mc[(size_t)j * N + i] = M[(size_t)i * N + j];
  ws->mc_src = NULL;
}

/* The warm check of a complementary basis on the dense back end, by its
 * principal block alone: with J the rows whose free or z variable is basic,
 * z_J = -M_JJ^-1 q_J and w = M z + q. Returns 1 when that is the answer
 * (zf, wf filled, *res set), 0 otherwise. k^3/3 flops instead of N^3/3, and
 * it reads M where it is: the caller's row-major array before the
 * column-major copy is made, so that an accepted warm start makes none.
 * Also built for AVX2 (the same operations in the same order, no fused
 * multiply-add, so the same bits): 4-6 % off the warm start on the plant's
 * sliding steps, whose blocks are 12 x 12. */
static PIVOT_INLINE int warm_core(wham_lcp_workspace *ws, double tol, double *res, int N) {
  const prob *P = ws->P;
  int nf = P->nf;
  int *J = ws->cand, k = 0;
  for (int p = 0; p < N; p++) {
    J[k] = p; /* branch-free: the slot is kept only for a basic free or z */
    k += p < nf || ws->head[p] != p;
  }
  /* entry (i, j) of M is src[i * rs + j * cs] */
  const double *src = ws->mc_src ? ws->mc_src : P->Mc;
  size_t rs = ws->mc_src ? (size_t)N : 1, cs = ws->mc_src ? 1 : (size_t)N;
  double *A = ws->LU;
  /* the block and its largest magnitude, from the rows' offsets in src */
  int *off = ws->perm;
  for (int r = 0; r < k; r++) off[r] = J[r] * (int)rs;
  double am0 = 0, am1 = 0;
  for (int c = 0; c < k; c++) {
    const double *m = src + (size_t)J[c] * cs;
    double *ac = A + (size_t)c * k;
    int r = 0;
    for (; r + 2 <= k; r += 2) {
      double v0 = m[off[r]], v1 = m[off[r + 1]];
      ac[r] = v0;
      ac[r + 1] = v1;
      am0 = dmax(am0, fabs(v0));
      am1 = dmax(am1, fabs(v1));
    }
    if (r < k) {
      double v0 = m[off[r]];
      ac[r] = v0;
      am0 = dmax(am0, fabs(v0));
    }
  }
  double amax = dmax(am0, am1);
  /* b = -q_J as column k of A */
  double *b = A + (size_t)k * k;
  for (int r = 0; r < k; r++) b[r] = -P->q[J[r]];
  /* Gaussian elimination with partial pivoting on column-major [A b], the
   * multipliers not kept: each later column updated as a contiguous axpy,
   * the next column's pivot found during its update */
  int piv = 0;
  double big = 0;
  for (int r = 0; r < k; r++) {
    double a = fabs(A[r]);
    piv = a > big ? r : piv;
    big = a > big ? a : big;
  }
  double tiny = 1e-13 * amax;
  double *dinv = ws->row2; /* the pivots' reciprocals: the back substitution multiplies */
  for (int c = 0; c < k; c++) {
    double *ac = A + (size_t)c * k;
    if (!(big > tiny)) return 0;
    if (piv != c)
      for (int t = c; t <= k; t++) {
        double x = A[(size_t)t * k + c];
        A[(size_t)t * k + c] = A[(size_t)t * k + piv];
        A[(size_t)t * k + piv] = x;
      }
    double inv = 1.0 / ac[c];
    dinv[c] = inv;
    if (c + 1 < k) {
      /* two independent maxima keep the search off the update's path; the
       * pivot is the first row that attains their maximum */
      double *an = ac + k;
      double f = an[c] * inv, b0 = 0, b1 = 0;
      int r = c + 1;
      for (; r + 2 <= k; r += 2) {
        double a0 = an[r] - ac[r] * f, a1 = an[r + 1] - ac[r + 1] * f;
        an[r] = a0;
        an[r + 1] = a1;
        b0 = dmax(b0, fabs(a0));
        b1 = dmax(b1, fabs(a1));
      }
      if (r < k) {
        double a0 = an[r] - ac[r] * f;
        an[r] = a0;
        b0 = dmax(b0, fabs(a0));
      }
      big = dmax(b0, b1);
      piv = c + 1;
      for (r = c + 1; r < k; r++)
        if (fabs(an[r]) == big) {
          piv = r;
          break;
        }
    }
    for (int t = c + 2; t <= k; t++) {
      double *at = A + (size_t)t * k;
      double f = at[c] * inv;
      if (f == 0.0) continue;
      axpy_neg(at + c + 1, ac + c + 1, f, k - c - 1);
    }
  }
  for (int c = k - 1; c >= 0; c--) {
    double x = b[c] * dinv[c];
    b[c] = x;
    axpy_neg(b, A + (size_t)c * k, x, c);
  }
  /* z on J is the candidate; every other basic value is w = M z + q */
  double zmin = 0;
  for (int c = 0; c < k; c++)
    if (J[c] >= nf) zmin = dmin(zmin, b[c]);
  double feas = ws->zero_tol * ws->qscale;
  if (!(zmin >= -feas)) return 0;
  for (int c = 0; c < k; c++)
    if (J[c] >= nf) b[c] = dmax(b[c], 0.0);
  double *z = ws->zf, *w = ws->wf;
  memset(z, 0, sizeof *z * (size_t)N);
  for (int c = 0; c < k; c++) z[J[c]] = b[c];
  int all_entries = 0; /* every entry of M entered w (0 * Inf is NaN) */
  if (ws->mc_src && 2 * k < N) {
    /* w_i = q_i + M_iJ z_J summed in the order of J, four columns a pass
     * with their pointers and values held (the same sums as column by
     * column) */
    memcpy(w, P->q, sizeof *w * (size_t)N);
    int c = 0;
    for (; c + 4 <= k; c += 4) {
      const double *m0 = src + J[c], *m1 = src + J[c + 1], *m2 = src + J[c + 2], *m3 = src + J[c + 3];
      double b0 = b[c], b1 = b[c + 1], b2 = b[c + 2], b3 = b[c + 3];
      for (size_t i = 0, o = 0; i < (size_t)N; i++, o += (size_t)N) {
        double s = w[i];
        s += m0[o] * b0;
        s += m1[o] * b1;
        s += m2[o] * b2;
        s += m3[o] * b3;
        w[i] = s;
      }
    }
    for (; c < k; c++) {
      const double *m0 = src + J[c];
      double b0 = b[c];
      for (size_t i = 0, o = 0; i < (size_t)N; i++, o += (size_t)N) w[i] += m0[o] * b0;
    }
  } else if (ws->mc_src) {
    all_entries = 1;
    /* z is dense enough for whole rows (its zeros add nothing) */
    for (int i = 0; i < N; i++) {
      const double *mi = src + (size_t)i * N;
      double s0 = 0, s1 = 0;
      int j = 0;
#if defined(__SSE2__)
      /* the same sums: the even entries in one lane, the odd in the other */
      __m128d acc = _mm_setzero_pd();
      for (; j + 2 <= N; j += 2) acc = _mm_add_pd(acc, _mm_mul_pd(_mm_loadu_pd(mi + j), _mm_loadu_pd(z + j)));
      double lanes[2];
      _mm_storeu_pd(lanes, acc);
      s0 = lanes[0];
      s1 = lanes[1];
#endif
      for (; j + 2 <= N; j += 2) {
        s0 += mi[j] * z[j];
        s1 += mi[j + 1] * z[j + 1];
      }
      if (j < N) s0 += mi[j] * z[j];
      w[i] = P->q[i] + (s0 + s1);
    }
  } else {
    memcpy(w, P->q, sizeof *w * (size_t)N);
    for (int c = 0; c < k; c++) {
      const double *m = src + (size_t)J[c] * N;
      double zc = b[c];
      for (int i = 0; i < N; i++) w[i] += m[i] * zc;
    }
  }
  double wmin = 0;
  for (int p = nf; p < N; p++)
    if (ws->head[p] == p) wmin = dmin(wmin, w[p]);
  if (!(wmin >= -feas)) return 0;
  /* each row's residual against the size of its terms, |q_i| + sum_j
   * |M_ij z_j|, which is summed only for a row whose residual exceeds tol */
  double r = 0, fin = 0;
  int ok = 1;
  for (int i = 0; i < N; i++) {
    double wi = w[i];
    fin += wi - wi; /* NaN once some w_i is not finite */
    double ri = i < nf ? fabs(wi) : fabs(dmin(z[i], wi));
    if (!(ri <= r)) r = ri;
    if (!(ri <= tol)) {
      double a = fabs(P->q[i]);
      for (int c = 0; c < k; c++) a += fabs(src[(size_t)i * rs + (size_t)J[c] * cs] * b[c]);
      ok &= ri <= tol * (1.0 + a);
    }
  }
  *res = r;
  ok &= fin == 0.0;
  /* with every entry of M in a finite w, M is finite: an Inf or NaN times
   * z_j, zero or not, is not */
  if (ok && ws->m_unchecked && !all_entries) ok = all_finite_flat(ws->mc_src, (size_t)N * (size_t)N);
  if (ok) ws->m_unchecked = 0;
  return ok;
}

HOT_ALIGN WIDE_CLONES static int warm_principal(wham_lcp_workspace *ws, double tol, double *res) {
  return AT_FIXED_SIZE(ws->P->N, warm_core, ws, tol, res);
}

/* solve_prob's answer when a deferred check finds a NaN or Inf in M */
#define LATE_BAD_INPUT ((wham_status)1)

/* The solve on the internal problem P (validated, but for M's finiteness
 * while ws->m_unchecked). A cold start tries the covering vector cover
 * first (0: the vector 1, k > 0: the k-th pseudo-random one), then after
 * a ray the ones after it. */
static wham_status solve_prob(wham_lcp_workspace *ws, const prob *P, const wham_lcp_options *opt, int sparse,
                              const int *basis_in, int cover, wham_lcp_report *rep) {
  int N = P->N, nf = P->nf, n = P->n;
  ws->P = P;
  ws->sparse = sparse;
  ws->has_ray = 0;
  ws->ray_lost = 0;
  ws->perturbed = 0;
  ws->refactors = 0;
  ws->no_start = 0;
  ws->zero_tol = opt->zero_tol > 0 ? opt->zero_tol : 1e-11;
  /* The dense back end's refactorization costs about k^3 flops for k basic
   * z (an LU of their block, its inverse and the rows below it) where a
   * pivot's update costs k N: every 100 pivots at n = 160 it took half of a
   * solve (one refactorization, about 90 updates' worth of instructions).
   * Its explicit inverse is refactored every 2N pivots instead (every N, a
   * quarter of the chains of 10 boxes paid for one refactorization near
   * their end, 16 % of their instructions); an answer is checked and
   * refined in any case, and a ray is confirmed on a fresh factorization. */
  if (opt->refactor_every > 0) ws->refactor_every = opt->refactor_every;
  else ws->refactor_every = sparse || N < 100 ? 100 : 2 * N;
  ws->eta.count = 0;
  double qm[4] = {1.0, 1.0, 1.0, 1.0};
  int i4 = 0;
  for (; i4 + 4 <= N; i4 += 4) {
    qm[0] = dmax(qm[0], fabs(P->q[i4]));
    qm[1] = dmax(qm[1], fabs(P->q[i4 + 1]));
    qm[2] = dmax(qm[2], fabs(P->q[i4 + 2]));
    qm[3] = dmax(qm[3], fabs(P->q[i4 + 3]));
  }
  for (; i4 < N; i4++) qm[0] = dmax(qm[0], fabs(P->q[i4]));
  ws->qscale = dmax(dmax(qm[0], qm[1]), dmax(qm[2], qm[3]));
  rep->backend_used = sparse ? WHAM_LCP_BACKEND_SPARSE : WHAM_LCP_BACKEND_DENSE;
  int max_piv = opt->max_pivots > 0 ? opt->max_pivots : (50 * N > 5000 ? 50 * N : 5000);
  double tol = opt->residual_tol > 0 ? opt->residual_tol : 1e-9;
  int pivots = 0, refined = 0, out = -1;
  double res = NAN;

  if (basis_in) {
    pos_clear(ws);
    for (int p = 0; p < N; p++) {
      int v = p < nf ? p : (basis_in[p - nf] ? p + n : p);
      ws->head[p] = v;
      ws->pos[v] = p;
    }
    int f;
    if (!sparse && warm_principal(ws, tol, &res)) {
      out = WHAM_LCP_SOLVED;
      rep->warm_used = 1;
      f = 1; /* skip the general check below */
      ws->refactors++;
    } else if (!sparse) {
      if (ws->m_unchecked) {
        if (!all_finite_flat(ws->mc_src, (size_t)N * (size_t)N)) return LATE_BAD_INPUT;
        ws->m_unchecked = 0;
      }
      dense_need_mc(ws);
      f = basis_factor(ws);
      if (!f) basis_xb(ws);
    } else {
      f = basis_factor(ws);
      if (!f) basis_xb(ws);
    }
    if (f < 0) return (wham_status)f;
    if (f == 0 && out != WHAM_LCP_SOLVED) {
      /* Values factored afresh may come out below zero by rounding where
       * the pivoting's were zero: by up to 1.8e-12 of the largest on the
       * stacks of 25-150 boxes, whose answers reach 1e4-1e8 and whose
       * bases are about a fifth degenerate. Their own final bases, given
       * back and held to zero_tol * qscale, went on pivoting (136 of 595
       * stacks and chains of 2-150 boxes); the tolerance is now relative to
       * the largest value too (1e-11 of it). A value below zero beyond
       * rounding (-4.7e-7 against 1 on a plant step) still goes on to
       * Lemke. */
      double xmin, xmax;
      basic_range(ws, &xmin, &xmax);
      if (xmin >= -ws->zero_tol * xmax) {
        double rel;
        res = extract(ws, tol, &rel);
        if (rel <= tol) out = WHAM_LCP_SOLVED;
      }
      if (out != WHAM_LCP_SOLVED) {
        /* continue Lemke from this basis with d = B 1 on the complementarity rows */
        double *one = ws->row1;
        for (int p = 0; p < N; p++) one[p] = p < nf ? 0.0 : 1.0;
        memset(ws->dvec, 0, sizeof *ws->dvec * (size_t)N);
        basis_mul(ws, one, ws->dvec);
        out = attempt(ws, max_piv, tol, &pivots, &res, &refined);
        if (out < 0) return (wham_status)out;
      }
      if (out == WHAM_LCP_SOLVED) rep->warm_used = 1;
    }
    if (out != WHAM_LCP_SOLVED && !opt->warm_fallback_cold) {
      if (out < 0) out = WHAM_LCP_SINGULAR_BASIS;
    } else if (out != WHAM_LCP_SOLVED) {
      out = -1;
    }
  }
  /* Cold starts: the covering vector 1 first; after a ray termination (which
   * proves infeasibility only for copositive-plus M) other covering vectors. */
  int retries = opt->ray_retries >= 0 ? opt->ray_retries : 0;
  int do_cold = out < 0, numerics_retry = 0;
  if (do_cold) dense_need_mc(ws);
  for (int k = 0; do_cold && k <= retries; k++) {
    ws->has_ray = 0;
    ws->ray_lost = 0;
    set_cold_basis(ws);
    int kc = k + cover;
    if (kc > 0)
      for (int p = nf; p < N; p++) ws->dvec[p] = 1.0 + (double)((unsigned)(p - nf) * 7919u * (unsigned)kc % 101u) / 101.0;
    ws->eta.count = 0;
    int q_feasible = 0;
    if (nf == 0 && k == 0) {
      double qmin = 0;
      for (int i = 0; i < N; i++) qmin = dmin(qmin, P->q[i]);
      q_feasible = qmin >= -ws->zero_tol * ws->qscale;
    }
    if (q_feasible) {
      /* q >= 0: z = 0 is the answer, no factorization needed */
      memcpy(ws->xB, P->q, sizeof *ws->xB * (size_t)N);
      out = attempt(ws, max_piv, tol, &pivots, &res, &refined);
    } else if (nf == 0) {
      /* the identity basis needs no factorization */
      if (sparse) {
        int f = basis_factor(ws);
        if (f < 0) return (wham_status)f;
      } else {
        memset(ws->Binv, 0, sizeof *ws->Binv * (size_t)N * (size_t)N);
        for (int p = 0; p < N; p++) ws->Binv[(size_t)p * N + p] = 1.0;
        memset(ws->unit, 1, (size_t)N);
        ws->n_nonunit = 0;
        ws->pend = 0;
        ws->since_refactor = 0;
      }
      memcpy(ws->xB, P->q, sizeof *ws->xB * (size_t)N);
      out = attempt(ws, max_piv, tol, &pivots, &res, &refined);
    } else {
      int f = basis_factor(ws);
      if (f < 0) return (wham_status)f;
      if (f > 0) f = mixed_start(ws); /* the free block is singular */
      else basis_xb(ws);
      if (f < 0) return (wham_status)f;
      if (f > 0) out = WHAM_LCP_SINGULAR_BASIS;
      else out = attempt(ws, max_piv, tol, &pivots, &res, &refined);
      ws->no_start = f > 0;
    }
    if (out < 0) return (wham_status)out;
    if ((out == WHAM_LCP_SINGULAR_BASIS || out == WHAM_LCP_PIVOT_LIMIT) && !numerics_retry && !ws->no_start &&
        !(out == WHAM_LCP_PIVOT_LIMIT && opt->max_pivots > 0)) {
      /* rounding led the pivoting astray (a cycle the lexicographic rule
       * missed, a pivot on a rounded zero): once more from the start, with
       * the basis refactorized more often */
      numerics_retry = 1;
      ws->refactor_every = ws->refactor_every > 20 ? ws->refactor_every / 4 + 1 : 5;
      k--;
      continue;
    }
    if (out != WHAM_LCP_RAY_TERMINATION) break;
  }
  if (do_cold && out == WHAM_LCP_RAY_TERMINATION && ws->ray_lost && !(n <= ENUM_MAX && n > 0 && N <= ws->dense_cap)) {
    /* no ray to show and no enumeration to settle it: a numerical failure */
    out = WHAM_LCP_SINGULAR_BASIS;
    ws->has_ray = 0;
  }
  if (do_cold && out == WHAM_LCP_RAY_TERMINATION && n <= ENUM_MAX && n > 0 && N <= ws->dense_cap) {
    /* A ray proves nothing for a matrix that is not copositive-plus (a
     * bimatrix game, say). Small problems get the last word from every
     * complementary basis, on a dense copy of M. */
    prob Pd = *P;
    if (!P->Mc) {
      memset(ws->Mc, 0, sizeof *ws->Mc * (size_t)N * (size_t)N);
      for (int j = 0; j < N; j++)
        for (int t = P->Mp[j]; t < P->Mp[j + 1]; t++) ws->Mc[(size_t)j * N + P->Mi[t]] += P->Mx[t];
      Pd.Mc = ws->Mc;
      Pd.Mp = NULL;
      Pd.Mi = NULL;
      Pd.Mx = NULL;
    }
    ws->P = &Pd;
    for (unsigned mask = 0; mask < (1u << n); mask++) {
      pos_clear(ws);
      for (int p = 0; p < N; p++) {
        int v = p < nf ? p : ((mask >> (p - nf)) & 1u ? p + n : p);
        ws->head[p] = v;
        ws->pos[v] = p;
      }
      if (warm_principal(ws, tol, &res)) {
        out = WHAM_LCP_SOLVED;
        ws->has_ray = 0;
        break;
      }
    }
    ws->P = P;
  }
  rep->outcome = (wham_lcp_outcome)out;
  rep->pivots = pivots;
  rep->residual = res;
  rep->refactorizations = ws->refactors;
  rep->refined = refined;
  return WHAM_OK;
}

static void copy_out(wham_lcp_workspace *ws, const prob *P, double *z, double *w, int *basis_out, int solved) {
  int N = P->N, nf = P->nf, n = P->n;
  if (solved) {
    if (z) memcpy(z, ws->zf, sizeof *z * (size_t)N);
    if (w) memcpy(w, ws->wf, sizeof *w * (size_t)N);
    if (basis_out)
      for (int i = 0; i < n; i++) basis_out[i] = ws->pos[nf + n + i] >= 0 ? 1 : 0;
  } else {
    if (z) for (int i = 0; i < N; i++) z[i] = NAN;
    if (w) for (int i = 0; i < N; i++) w[i] = NAN;
    if (basis_out) for (int i = 0; i < n; i++) basis_out[i] = 0;
  }
}

/* Validate a CSC matrix of size N. */
static int csc_ok(int N, const int *Mp, const int *Mi, const double *Mx) {
  if (Mp[0] != 0) return 0;
  for (int j = 0; j < N; j++)
    if (Mp[j + 1] < Mp[j]) return 0;
  /* without a branch an entry: a row outside [0, N) sets bad */
  int nnz = Mp[N];
  unsigned bad = 0;
  for (int k = 0; k < nnz; k++) bad |= (unsigned)Mi[k] >= (unsigned)N;
  return !bad && all_finite_flat(Mx, (size_t)nnz);
}

/* Forget the column patterns of ws->Mc (a new matrix). */
static void dense_pattern_reset(wham_lcp_workspace *ws, int N) {
  for (int j = 0; j < N; j++) ws->Dn[j] = -1;
}

/* The nonzero rows of column j of ws->Mc, found on the first use. */
static const int *dense_col_pattern(wham_lcp_workspace *ws, int j, int *count) {
  int N = ws->P->N;
  int *di = ws->Di + (size_t)j * N;
  if (ws->Dn[j] < 0) {
    const double *m = ws->Mc + (size_t)j * N;
    int k = 0;
    for (int i = 0; i < N; i++) {
      di[k] = i; /* branch-free: the slot is kept only for a nonzero */
      k += m[i] != 0.0;
    }
    ws->Dn[j] = k;
  }
  *count = ws->Dn[j];
  return di;
}

/* Column scaling of the sparse back end: z_j = c_j z'_j with c_j the power
 * of two that brings column j's largest entry into [1, 2), so that the
 * tolerances of the pivoting (entries, basic values, zeros) are measured in
 * the units of q for every variable (a column of 1/m or 1/I of a light body
 * can be 10^4 times another). Complementarity is unchanged by a positive
 * scaling of z, and the pivots are the same in exact arithmetic (the
 * lexicographic comparisons too); powers of two add no rounding. Returns 1
 * when P now points at the scaled copy, 0 when no column needs it, <0 when
 * out of memory. */
/* The scale of a column whose largest magnitude is mx (into *c), and 1 when
 * it is worth applying: outside [0.5, 4). */
static int column_scale(double mx, double *c) {
  *c = mx > 0 ? ldexp(1.0, -ilogb(mx)) : 1.0;
  return mx > 0 && (mx < 0.5 || mx >= 4.0);
}

static int scale_columns(wham_lcp_workspace *ws, prob *P) {
  int N = P->N;
  int need = 0;
  for (int j = 0; j < N; j++) {
    double mx = 0;
    for (int t = P->Mp[j]; t < P->Mp[j + 1]; t++) mx = dmax(mx, fabs(P->Mx[t]));
    need |= column_scale(mx, &ws->cscale[j]);
  }
  if (!need) return 0;
  int nnz = P->Mp[N];
  if (nnz + 1 > ws->C_cap) {
    double *nx = wham_realloc(ws->Cx, sizeof *nx * (size_t)(nnz + 1));
    if (!nx) return -1;
    ws->Cx = nx;
    ws->C_cap = nnz + 1;
  }
  for (int j = 0; j < N; j++)
    for (int t = P->Mp[j]; t < P->Mp[j + 1]; t++) ws->Cx[t] = P->Mx[t] * ws->cscale[j];
  P->Mx = ws->Cx;
  return 1;
}

/* The same for the dense back end's column-major copy, scaled in place
 * (undo: back to the caller's values, exactly, by the same powers of two).
 * Returns 1 when scaled, 0 when no column needs it. */
static int scale_dense_columns(wham_lcp_workspace *ws, prob *P, int undo) {
  int N = P->N;
  double *Mc = ws->Mc;
  if (undo) {
    for (int j = 0; j < N; j++) {
      double c = 1.0 / ws->cscale[j], *m = Mc + (size_t)j * N;
      for (int i = 0; i < N; i++) m[i] *= c;
    }
    return 0;
  }
  int need = 0;
  for (int j = 0; j < N; j++) {
    const double *m = Mc + (size_t)j * N;
    double mx = 0;
    for (int i = 0; i < N; i++) mx = dmax(mx, fabs(m[i]));
    need |= column_scale(mx, &ws->cscale[j]);
  }
  if (!need) return 0;
  for (int j = 0; j < N; j++) {
    double c = ws->cscale[j], *m = Mc + (size_t)j * N;
    for (int i = 0; i < N; i++) m[i] *= c;
  }
  return 1;
}

/* Back to the caller's units after a scaled solve: z_j = c_j z'_j (w is the
 * same), the ray likewise, and the natural-map residual of the answer in
 * those units (from w = M z + q as extract computed it, which is the same
 * for both). */
static void unscale(wham_lcp_workspace *ws, const prob *P, wham_lcp_report *rep) {
  int N = P->N, nf = P->nf;
  for (int j = 0; j < N; j++) ws->zf[j] *= ws->cscale[j];
  if (ws->has_ray)
    for (int j = 0; j < N; j++) ws->ray[j] *= ws->cscale[j];
  if (rep->outcome == WHAM_LCP_SOLVED) {
    rep->residual = natural_residual(N, nf, ws->zf, ws->wf);
    /* a value beyond the doubles in the caller's units is no answer */
    if (!(rep->residual < INFINITY)) rep->outcome = WHAM_LCP_SINGULAR_BASIS;
  }
}

/* Whether a cold solve that failed is tried again (solve_retried): it
 * ended on a singular basis, or at the automatic pivot limit, although the
 * numerics retry inside solve_prob refactored more often. */
static int retry_needed(const wham_lcp_options *opt, const wham_lcp_report *rep) {
  return rep->outcome == WHAM_LCP_SINGULAR_BASIS || (rep->outcome == WHAM_LCP_PIVOT_LIMIT && opt->max_pivots <= 0);
}

/* Once more from a cold start with the pivot tolerance times factor and
 * covering vector cover first (0: the vector 1), in at most budget pivots
 * (its numerics retry included; no other covering vectors). The sparse
 * back end runs it on the columns as the caller gave them: their scaling
 * moves which entries the tolerances see as zeros and ties. The report
 * counts the pivots and factorizations of every solve and, when the retry
 * fails too, gives the first one's outcome; the answer of either is checked
 * against the problem as given, like any. */
static wham_status solve_retry(wham_lcp_workspace *ws, const prob *P, const wham_lcp_options *opt, int sparse,
                               double factor, int cover, int budget, wham_lcp_report *rep) {
  wham_lcp_options retry = *opt;
  retry.zero_tol = (opt->zero_tol > 0 ? opt->zero_tol : 1e-11) * factor;
  int pivots = rep->pivots, refactors = rep->refactorizations;
  wham_lcp_outcome first = rep->outcome;
  retry.max_pivots = budget;
  retry.ray_retries = 0;
  wham_status st = solve_prob(ws, P, &retry, sparse, NULL, cover, rep);
  if (st == WHAM_OK && rep->outcome != WHAM_LCP_SOLVED) rep->outcome = first;
  rep->pivots += pivots;
  rep->refactorizations += refactors;
  rep->warm_used = 0;
  return st;
}

/* The retries of a cold solve that failed, each only while the last one
 * failed too (solve_retry), each in at most an eighth of the failed
 * solve's pivots (1000 at least), so that a large problem that fails
 * whatever is tried fails in about twice the time, not after the
 * automatic limit's 50 N pivots an attempt:
 * 1. a pivot tolerance 100 times finer: a true pivot taken for a rounded
 *    zero (a delta-sigma circuit's MLCP, entries from 2e-4 to 5e5, whose
 *    Lemke columns span more than the 1e-11 that zero_tol sets apart; the
 *    pivoting then lets a basic value run negative and ends on a wrong
 *    basis);
 * 2. the first and second of the other covering vectors: rows that are
 *    equal, or nearly, with the covering vector 1 make ties that rounding
 *    decides. Two contacts of one edge on a face have equal tangential
 *    rows; on a plant step of the paper scene at mu = 0.1 (5 contacts, two
 *    such pairs, n = 20, the two rows' q 1.75e-11 apart) a pivot on a
 *    column entry of 4e-9 of the column, zero in exact arithmetic, made
 *    the basis nearly singular and the pivoting cycled through bases 1e9
 *    apart in scale (singular after 7542 pivots); the next covering vector
 *    solves it in 18 pivots;
 * 3. a pivot tolerance 100, then 10^4 times coarser: a rounded zero taken
 *    for a pivot (that step is solved at 1e-9 by the dense back end, at
 *    1e-7 by the sparse one). */
static wham_status solve_retried(wham_lcp_workspace *ws, const prob *P, const wham_lcp_options *opt, int sparse,
                                 wham_lcp_report *rep) {
  static const struct {
    double factor;
    int cover;
  } ladder[] = {{1e-2, 0}, {1.0, 1}, {1.0, 2}, {1e2, 0}, {1e4, 0}};
  int budget = rep->pivots / 8 > 1000 ? rep->pivots / 8 : 1000;
  wham_status st = WHAM_OK;
  for (size_t k = 0; k < sizeof ladder / sizeof ladder[0] && st == WHAM_OK && retry_needed(opt, rep); k++)
    st = solve_retry(ws, P, opt, sparse, ladder[k].factor, ladder[k].cover, budget, rep);
  return st;
}

/* The size up to which AUTO picks the dense back end whatever M's density. */
static int auto_dense_max(const wham_lcp_options *opt) { return opt->dense_max > 0 ? opt->dense_max : DENSE_MAX; }

static int choose_sparse(const wham_lcp_workspace *ws, const wham_lcp_options *opt, int N, long nnz) {
  if (opt->backend == WHAM_LCP_BACKEND_SPARSE) return 1;
  if (opt->backend == WHAM_LCP_BACKEND_DENSE) return 0;
  if (N > ws->dense_cap) return 1;
  if (N <= auto_dense_max(opt)) return 0;
  double share = N <= DENSE_MID ? DENSE_MID_SHARE : DENSE_SHARE;
  return (double)nnz > share * (double)N * (double)N ? 0 : 1;
}

static int redundant_solve(wham_lcp_workspace *ws, const wham_lcp *p, const double *Mcol, const wham_lcp_options *opt,
                           int sparse, const int *basis_in, int *basis_out, wham_lcp_report *rep, wham_status *st);

/* Mc = the column-major copy of the row-major N x N M; returns the sum of
 * v - v over its entries, 0 when every one is finite and NaN otherwise. On
 * x86-64 a 2 x 2 block a step in SSE2 (two rows' pairs, unpacked into two
 * columns' pairs), which the compiler does not do with the copy's stride. */
static PIVOT_INLINE double transpose_core(const double *M, double *Mc, int N) {
  double pr = 0;
  int i = 0;
#if defined(__SSE2__)
  __m128d acc0 = _mm_setzero_pd(), acc1 = _mm_setzero_pd();
  for (; i + 2 <= N; i += 2) {
    const double *r0 = M + (size_t)i * N, *r1 = r0 + N;
    int j = 0;
    for (; j + 2 <= N; j += 2) {
      __m128d a = _mm_loadu_pd(r0 + j), b = _mm_loadu_pd(r1 + j);
      acc0 = _mm_add_pd(acc0, _mm_sub_pd(a, a));
      acc1 = _mm_add_pd(acc1, _mm_sub_pd(b, b));
      _mm_storeu_pd(Mc + (size_t)j * N + i, _mm_unpacklo_pd(a, b));
      _mm_storeu_pd(Mc + (size_t)(j + 1) * N + i, _mm_unpackhi_pd(a, b));
    }
    for (; j < N; j++) {
      pr += (r0[j] - r0[j]) + (r1[j] - r1[j]);
      Mc[(size_t)j * N + i] = r0[j];
      Mc[(size_t)j * N + i + 1] = r1[j];
    }
  }
  double lanes[2];
  _mm_storeu_pd(lanes, _mm_add_pd(acc0, acc1));
  pr += lanes[0] + lanes[1];
#endif
  for (; i < N; i++)
    for (int j = 0; j < N; j++) {
      double v = M[(size_t)i * N + j];
      pr += v - v;
      Mc[(size_t)j * N + i] = v;
    }
  return pr;
}

static double copy_transposed(const double *M, double *Mc, int N) { return AT_FIXED_SIZE(N, transpose_core, M, Mc); }

/* wham_lcp_solve; reduce: 0 inside redundant_solve (the reduced problem's
 * rows are independent), else 1. */
static wham_status lcp_solve(wham_lcp_workspace *ws, const wham_lcp *p, const wham_lcp_options *opt,
                             const int *basis_in, double *z, double *w, int *basis_out, wham_lcp_report *rep,
                             int reduce) {
  if (!rep) return WHAM_ERR_INVALID_ARG;
  report_init(rep);
  if (!ws || !p) return WHAM_ERR_INVALID_ARG;
  wham_lcp_options dflt = wham_lcp_options_default();
  if (!opt) opt = &dflt;
  ws->has_ray = 0;
  ws->mc_src = NULL;
  ws->m_unchecked = 0;
  if (p->n < 0 || p->nfree < 0 || !p->q || (!p->M && !(p->Mp && p->Mi && p->Mx)) || (p->M && p->Mp)) {
    return WHAM_OK; /* outcome bad_input */
  }
  int N = p->n + p->nfree;
  if (N > ws->n_max) return WHAM_ERR_LIMIT;
  if (!all_finite_flat(p->q, (size_t)N)) return WHAM_OK;
  if (p->Mp && !csc_ok(N, p->Mp, p->Mi, p->Mx)) return WHAM_OK;
  long nnz = 0;
  int transposed = 0;
  if (p->M) {
    /* finiteness, nonzeros, and (when it fits) the column-major copy; a
     * warm start leaves the copy until it needs it */
    int fits = N <= ws->dense_cap && opt->backend != WHAM_LCP_BACKEND_SPARSE && !basis_in;
    /* The nonzeros matter only where the back end depends on the density. */
    int count = opt->backend == WHAM_LCP_BACKEND_SPARSE || N > ws->dense_cap ||
                (opt->backend == WHAM_LCP_BACKEND_AUTO && N > auto_dense_max(opt));
    /* a warm start on the dense back end leaves the check to the solve
     * (see m_unchecked) */
    if (!fits && !count) ws->m_unchecked = 1;
    /* 0 while every entry is finite: the check rides along with the copy */
    double nanprobe = fits ? copy_transposed(p->M, ws->Mc, N) : 0.0;
    for (int i = 0; i < N && count; i++) {
      const double *row = p->M + (size_t)i * N;
      if (!fits && !all_finite_flat(row, (size_t)N)) nanprobe = NAN;
      int cnt = 0;
      for (int j = 0; j < N; j++) cnt += row[j] != 0.0;
      nnz += cnt;
    }
    if (nanprobe != 0.0 || nanprobe != nanprobe) return WHAM_OK;
    transposed = fits;
  } else {
    nnz = p->Mp[N];
  }
  int sparse = choose_sparse(ws, opt, N, nnz);
  if (!sparse && N > ws->dense_cap) return WHAM_ERR_LIMIT;
  prob P = {N, p->nfree, p->n, NULL, NULL, NULL, NULL, p->q};
  if (!sparse) {
    double *Mc = ws->Mc;
    if (p->M) {
      if (!transposed) ws->mc_src = p->M; /* copied by dense_need_mc */
      P.Mc = Mc;
    } else if (!basis_in) {
      /* a cold start reads compressed columns as they are */
      P.Mp = p->Mp;
      P.Mi = p->Mi;
      P.Mx = p->Mx;
    } else {
      memset(Mc, 0, sizeof *Mc * (size_t)N * (size_t)N);
      for (int j = 0; j < N; j++)
        for (int k = p->Mp[j]; k < p->Mp[j + 1]; k++) Mc[(size_t)j * N + p->Mi[k]] += p->Mx[k];
      P.Mc = Mc;
    }
    dense_pattern_reset(ws, N); /* each column's is made on its first use */
  } else if (p->Mp) {
    P.Mp = p->Mp;
    P.Mi = p->Mi;
    P.Mx = p->Mx;
  } else {
    /* a dense input on the sparse back end: compress it */
    int need = (int)nnz + 1;
    if (grow_pair(&ws->Si, &ws->Sx, &ws->S_cap, need)) return WHAM_ERR_NO_MEMORY;
    int *sp = wham_realloc(ws->Sp, sizeof *sp * (size_t)(N + 1));
    if (!sp) return WHAM_ERR_NO_MEMORY;
    ws->Sp = sp;
    int k = 0;
    for (int j = 0; j < N; j++) {
      ws->Sp[j] = k;
      for (int i = 0; i < N; i++) {
        double v = p->M[(size_t)i * N + j];
        if (v != 0.0) {
          ws->Si[k] = i;
          ws->Sx[k++] = v;
        }
      }
    }
    ws->Sp[N] = k;
    P.Mp = ws->Sp;
    P.Mi = ws->Si;
    P.Mx = ws->Sx;
  }
  int scaled = 0, q_nonneg = 0;
  const double *Mx_given = P.Mx;
  /* the dense back end scales a cold solve's columns too when it is large
   * enough for their sizes to matter (unscaled, stacks of 8-10 boxes with
   * columns times 1e-4..1e4 ended in false rays) and the matrix is in hand
   * (not yet for a warm start, whose check reads the caller's) */
  int scaling = sparse || (N > DENSE_SCALE_MIN && !basis_in && (P.Mp || !ws->mc_src));
  if (scaling) {
    q_nonneg = p->nfree == 0;
    for (int i = 0; i < N && q_nonneg; i++) q_nonneg = p->q[i] >= 0.0;
  }
  if (scaling && !q_nonneg) { /* q >= 0 is answered by z = 0 without a pivot */
    int f = P.Mc ? scale_dense_columns(ws, &P, 0) : scale_columns(ws, &P);
    if (f < 0) {
      rep->outcome = WHAM_LCP_SINGULAR_BASIS;
      copy_out(ws, &P, z, w, basis_out, 0);
      return WHAM_ERR_NO_MEMORY;
    }
    scaled = f;
  }
  wham_status st = solve_prob(ws, &P, opt, sparse, basis_in, 0, rep);
  if (scaled) unscale(ws, &P, rep);
  /* a mixed start that found no block finds none again on the same
   * columns (its tolerances are its own) */
  if (st == WHAM_OK && retry_needed(opt, rep) && !(ws->no_start && !scaled)) {
    /* the columns as the caller gave them */
    if (scaled && P.Mc) scale_dense_columns(ws, &P, 1);
    P.Mx = Mx_given;
    scaled = 0;
    st = solve_retried(ws, &P, opt, sparse, rep);
  }
  int reduced = 0;
  if (st == WHAM_OK && reduce && p->nfree > 0 && rep->outcome == WHAM_LCP_SINGULAR_BASIS)
    reduced = redundant_solve(ws, p, NULL, opt, sparse, basis_in, basis_out, rep, &st);
  if (st == LATE_BAD_INPUT) {
    report_init(rep);
    return WHAM_OK; /* outcome bad_input */
  }
  if (st != WHAM_OK) {
    rep->outcome = WHAM_LCP_SINGULAR_BASIS;
    copy_out(ws, &P, z, w, basis_out, 0);
    return st;
  }
  copy_out(ws, &P, z, w, reduced ? NULL : basis_out, rep->outcome == WHAM_LCP_SOLVED);
  return WHAM_OK;
}

wham_status wham_lcp_solve(wham_lcp_workspace *ws, const wham_lcp *p, const wham_lcp_options *opt,
                           const int *basis_in, double *z, double *w, int *basis_out,
                           wham_lcp_report *rep) {
  wham_status st = lcp_solve(ws, p, opt, basis_in, z, w, basis_out, rep, 1);
  if (st != WHAM_OK || !rep || rep->backend_used != WHAM_LCP_BACKEND_DENSE || p->nfree > 0 ||
      p->n <= DENSE_SCALE_MIN || (rep->outcome != WHAM_LCP_RAY_TERMINATION && rep->outcome != WHAM_LCP_SINGULAR_BASIS))
    return st;
  /* A large dense inverse carried through long runs of updates can lead
   * Lemke astray into a ray that does not exist (stacks of 40-60 boxes
   * forced onto the dense back end: 7 of 30 ended in rays or a singular
   * basis, each solved by the sparse back end). For a pure LCP of more than
   * DENSE_SCALE_MIN rows the sparse back end (KLU, refactored every 100
   * pivots, suspect pivots refused) has the last word, from a cold start;
   * the report says which back end answered. (A mixed LCP's ray or
   * singular end there comes from its equality rows, which the sparse back
   * end would find the same.) */
  wham_lcp_options so = opt ? *opt : wham_lcp_options_default();
  so.backend = WHAM_LCP_BACKEND_SPARSE;
  int pivots = rep->pivots, refactors = rep->refactorizations;
  st = lcp_solve(ws, p, &so, NULL, z, w, basis_out, rep, 1);
  rep->pivots += pivots;
  rep->refactorizations += refactors;
  return st;
}

/* ---- mixed LCPs with redundant equality rows ------------------------------ */

/* A row (or free column) depends on those taken before it when its part
 * outside their span is at most this much of its own norm. */
#define REDUNDANT_TOL 1e-10

/* Householder QR with column pivoting of the m x k column-major X: each
 * step takes the column whose part outside the span of the columns taken
 * is largest against its own norm, and the factorization stops when that
 * is at most tol (every column left depends on those taken; a zero column
 * does). The columns are first scaled by powers of two to a largest
 * magnitude in [1, 2) (scale: k doubles; no square over- or underflows).
 * perm receives the columns' order (X's columns and scale are permuted
 * alike); X holds R on and above its diagonal, R11 in its first r columns
 * and R12 beside it, and zeros below. Returns the rank r. nrm0: k doubles,
 * work: m doubles. */
static int qr_pivoted(double *X, int m, int k, double tol, int *perm, double *scale, double *nrm0, double *work) {
  for (int c = 0; c < k; c++) {
    double *x = X + (size_t)c * m;
    double mx = 0, s = 0;
    for (int i = 0; i < m; i++) mx = dmax(mx, fabs(x[i]));
    scale[c] = mx > 0 ? ldexp(1.0, -ilogb(mx)) : 1.0;
    for (int i = 0; i < m; i++) {
      x[i] *= scale[c];
      s += x[i] * x[i];
    }
    perm[c] = c;
    nrm0[c] = sqrt(s);
  }
  int r = 0;
  for (; r < k && r < m; r++) {
    int best = -1;
    double bv = 0;
    for (int c = r; c < k; c++) {
      const double *x = X + (size_t)c * m;
      double s = 0;
      for (int i = r; i < m; i++) s += x[i] * x[i];
      double rel = nrm0[c] > 0 ? sqrt(s) / nrm0[c] : 0.0;
      if (rel > bv) {
        bv = rel;
        best = c;
      }
    }
    if (!(bv > tol)) break;
    if (best != r) {
      double *a = X + (size_t)r * m, *b = X + (size_t)best * m;
      for (int i = 0; i < m; i++) {
        double t = a[i];
        a[i] = b[i];
        b[i] = t;
      }
      double t = nrm0[r];
      nrm0[r] = nrm0[best];
      nrm0[best] = t;
      t = scale[r];
      scale[r] = scale[best];
      scale[best] = t;
      int pi = perm[r];
      perm[r] = perm[best];
      perm[best] = pi;
    }
    /* the reflection I - 2 v v' / v'v taking x[r..m) to alpha e_r */
    double *x = X + (size_t)r * m;
    double s = 0;
    for (int i = r; i < m; i++) s += x[i] * x[i];
    double alpha = -copysign(sqrt(s), x[r]);
    double vv = 0;
    for (int i = r; i < m; i++) {
      work[i] = x[i] - (i == r ? alpha : 0.0);
      vv += work[i] * work[i];
    }
    x[r] = alpha;
    for (int i = r + 1; i < m; i++) x[i] = 0.0;
    if (!(vv > 0)) continue;
    for (int c = r + 1; c < k; c++) {
      double *y = X + (size_t)c * m, dot = 0;
      for (int i = r; i < m; i++) dot += work[i] * y[i];
      double f = 2.0 * dot / vv;
      for (int i = r; i < m; i++) y[i] -= f * work[i];
    }
  }
  return r;
}

/* The coefficients b of the dependent column c (after qr_pivoted) on the
 * columns taken, in the columns' own units: R11 b' = (column c)[0..r)
 * (R11 upper triangular, leading dimension m), b_k = b'_k scale_k /
 * scale_c. */
static void qr_coefficients(const double *X, int m, int r, int c, const double *scale, double *b) {
  const double *y = X + (size_t)c * m;
  for (int k = r - 1; k >= 0; k--) {
    double s = y[k];
    for (int l = k + 1; l < r; l++) s -= X[(size_t)l * m + k] * b[l];
    b[k] = s / X[(size_t)k * m + k];
  }
  for (int k = 0; k < r; k++) b[k] *= scale[k] / scale[c];
}

/* w = M z + q on the column-major N x N M, and the worst row residual
 * against 1 + |q_i| + sum_j |M_ij z_j| (the test of extract), NaN and
 * infinite values counting as infinitely wrong. abs: N doubles. */
static double full_check(const double *M, const double *q, int N, int nf, const double *z, double *w, double *abs) {
  prob P = {N, nf, N - nf, M, NULL, NULL, NULL, q};
  prob_matvec(&P, z, w, abs);
  double rel = 0;
  for (int i = 0; i < N; i++) {
    double ri = row_residual(i, nf, z[i], w[i]) / (1.0 + abs[i]);
    if (!(ri <= rel)) rel = ri;
  }
  return rel;
}

static int cmp_int(const void *a, const void *b) {
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

/* After a solve of a mixed LCP ended singular: whether its equality rows
 * [A C] are dependent, and then the answer of the problem without them
 * (see wham_lcp_solve in lcp.h for what is done and why). p is the problem
 * in the caller's units (M row-major, or compressed columns, or, when Mcol
 * is given, that column-major matrix; p->q), sparse the back end the solve
 * used. Returns 0 when nothing was changed but rep->redundant_rows (no
 * dependent row, or the free columns lose another rank, or the problem is
 * beyond this path's limits), 1 when rep holds the new outcome (ws->zf and
 * ws->wf then hold u, z and w = M z + q of the whole problem when solved,
 * basis_out, when given, the basis of the reduced problem's answer, or
 * zeros). *st receives a status other than WHAM_OK on a failure of memory
 * or of the sparse factorization. */
static int redundant_solve(wham_lcp_workspace *ws, const wham_lcp *p, const double *Mcol, const wham_lcp_options *opt,
                           int sparse, const int *basis_in, int *basis_out, wham_lcp_report *rep, wham_status *st) {
  int nf = p->nfree, n = p->n, N = nf + n;
  *st = WHAM_OK;
  if (nf <= 0 || N > ws->dense_cap || (double)N * nf * nf > 4e9) return 0;
  size_t NN = (size_t)N * N;
  double *M0 = wham_malloc(sizeof *M0 * (2 * NN + (size_t)N * nf + (size_t)nf * nf + 10 * (size_t)N + 4));
  int *iw = wham_malloc(sizeof *iw * (4 * (size_t)N + (size_t)n + 4));
  if (!M0 || !iw) {
    wham_free(M0);
    wham_free(iw);
    *st = WHAM_ERR_NO_MEMORY;
    return 1;
  }
  double *X = M0 + NN, *Mr = X + (size_t)N * nf, *Qn = Mr + NN, *q0 = Qn + (size_t)nf * nf;
  double *work = q0 + N, *nrm0 = work + N, *coef = nrm0 + N, *qr = coef + N, *zr = qr + N, *wr = zr + N;
  double *u0 = wr + N, *absr = u0 + N, *cs = absr + N;
  int *prow = iw, *pcol = prow + N, *rowmap = pcol + N, *colmap = rowmap + N, *basis_r = colmap + N;
  int *Rp = NULL, *Ri = NULL;
  double *Rx = NULL;
  /* the original problem, column-major: the inner solve overwrites ws->Mc */
  if (Mcol) {
    memcpy(M0, Mcol, sizeof *M0 * NN);
  } else if (p->M) {
    for (int i = 0; i < N; i++)
      for (int j = 0; j < N; j++) M0[(size_t)j * N + i] = p->M[(size_t)i * N + j];
  } else {
    memset(M0, 0, sizeof *M0 * NN);
    for (int j = 0; j < N; j++)
      for (int k = p->Mp[j]; k < p->Mp[j + 1]; k++) M0[(size_t)j * N + p->Mi[k]] += p->Mx[k];
  }
  memcpy(q0, p->q, sizeof *q0 * (size_t)N);
  double tol = opt->residual_tol > 0 ? opt->residual_tol : 1e-9;
  int handled = 0;
  /* the equality rows as the columns of X (N x nf) */
  for (int i = 0; i < nf; i++)
    for (int j = 0; j < N; j++) X[(size_t)i * N + j] = M0[(size_t)j * N + i];
  int r = qr_pivoted(X, N, nf, REDUNDANT_TOL, prow, cs, nrm0, work), d = nf - r;
  if (d == 0) goto done;
  rep->redundant_rows = d;
  /* each dependent row is y' times the rows taken: its constant must be y'a */
  int consistent = 1;
  for (int t = r; t < nf && consistent; t++) {
    qr_coefficients(X, N, r, t, cs, coef);
    double g = q0[prow[t]], s = fabs(q0[prow[t]]);
    for (int k = 0; k < r; k++) {
      g -= coef[k] * q0[prow[k]];
      s += fabs(coef[k] * q0[prow[k]]);
    }
    consistent = fabs(g) <= tol * (1.0 + s);
  }
  if (!consistent) {
    /* no (u, z) satisfies the equality rows: no solution, and no ray */
    rep->outcome = WHAM_LCP_RAY_TERMINATION;
    rep->residual = NAN;
    ws->has_ray = 0;
    handled = 1;
    goto done;
  }
  /* the free columns [A; D]: as many must depend on the others */
  memcpy(X, M0, sizeof *X * (size_t)N * nf);
  if (qr_pivoted(X, N, nf, REDUNDANT_TOL, pcol, cs, nrm0, work) != r) goto done;
  /* an orthonormal basis Qn (nf x d) of their null space, for the minimum-norm u */
  for (int t = 0; t < d; t++) {
    double *x = Qn + (size_t)t * nf;
    qr_coefficients(X, N, r, r + t, cs, coef);
    memset(x, 0, sizeof *x * (size_t)nf);
    x[pcol[r + t]] = 1.0;
    for (int k = 0; k < r; k++) x[pcol[k]] = -coef[k];
    for (int pass = 0; pass < 2; pass++) /* Gram-Schmidt, twice */
      for (int o = 0; o < t; o++) {
        const double *y = Qn + (size_t)o * nf;
        double dot = 0;
        for (int k = 0; k < nf; k++) dot += y[k] * x[k];
        for (int k = 0; k < nf; k++) x[k] -= dot * y[k];
      }
    double nx = 0;
    for (int k = 0; k < nf; k++) nx += x[k] * x[k];
    nx = sqrt(nx);
    for (int k = 0; k < nf; k++) x[k] /= nx;
  }
  /* the reduced problem: the independent equality rows and free columns in
   * their order, then every complementarity row and column */
  qsort(prow, (size_t)r, sizeof *prow, cmp_int);
  qsort(pcol, (size_t)r, sizeof *pcol, cmp_int);
  int Nr = N - d;
  for (int k = 0; k < Nr; k++) {
    rowmap[k] = k < r ? prow[k] : k + d;
    colmap[k] = k < r ? pcol[k] : k + d;
  }
  for (int i = 0; i < Nr; i++) {
    qr[i] = q0[rowmap[i]];
    for (int j = 0; j < Nr; j++) Mr[(size_t)i * Nr + j] = M0[(size_t)colmap[j] * N + rowmap[i]];
  }
  wham_lcp red = {n, r, Mr, NULL, NULL, NULL, qr};
  if (sparse) {
    /* the back end the solve chose, fed as it is fed: compressed columns */
    Rp = wham_malloc(sizeof *Rp * (size_t)(Nr + 1));
    Ri = wham_malloc(sizeof *Ri * ((size_t)Nr * Nr + 1));
    Rx = wham_malloc(sizeof *Rx * ((size_t)Nr * Nr + 1));
    if (!Rp || !Ri || !Rx) {
      *st = WHAM_ERR_NO_MEMORY;
      handled = 1;
      goto done;
    }
    int k = 0;
    for (int j = 0; j < Nr; j++) {
      Rp[j] = k;
      for (int i = 0; i < Nr; i++) {
        double v = Mr[(size_t)i * Nr + j];
        if (v != 0.0) {
          Ri[k] = i;
          Rx[k++] = v;
        }
      }
    }
    Rp[Nr] = k;
    red.M = NULL;
    red.Mp = Rp;
    red.Mi = Ri;
    red.Mx = Rx;
  }
  wham_lcp_options o2 = *opt;
  o2.backend = sparse ? WHAM_LCP_BACKEND_SPARSE : WHAM_LCP_BACKEND_DENSE;
  wham_lcp_report r2;
  *st = lcp_solve(ws, &red, &o2, basis_in, zr, wr, basis_r, &r2, 0);
  handled = 1;
  if (*st != WHAM_OK) goto done;
  r2.pivots += rep->pivots;
  r2.refactorizations += rep->refactorizations;
  r2.redundant_rows = d;
  *rep = r2;
  if (rep->outcome == WHAM_LCP_RAY_TERMINATION && ws->has_ray) {
    /* the reduced ray with the fixed free variables at 0 is one of the
     * whole problem: the dropped rows are combinations of the others */
    memcpy(work, ws->ray, sizeof *work * (size_t)Nr);
    memset(ws->ray, 0, sizeof *ws->ray * (size_t)N);
    for (int j = 0; j < Nr; j++) ws->ray[colmap[j]] = work[j];
  }
  if (rep->outcome != WHAM_LCP_SOLVED) goto done;
  double *zf = ws->zf, *wf = ws->wf;
  memset(zf, 0, sizeof *zf * (size_t)N);
  for (int j = 0; j < Nr; j++) zf[colmap[j]] = zr[j];
  memcpy(u0, zf, sizeof *u0 * (size_t)nf);
  for (int t = 0; t < d; t++) {
    const double *x = Qn + (size_t)t * nf;
    double dot = 0;
    for (int k = 0; k < nf; k++) dot += x[k] * zf[k];
    for (int k = 0; k < nf; k++) zf[k] -= dot * x[k];
  }
  double rel = full_check(M0, q0, N, nf, zf, wf, absr);
  if (!(rel <= tol)) {
    memcpy(zf, u0, sizeof *zf * (size_t)nf); /* the fixed ones at 0 */
    rel = full_check(M0, q0, N, nf, zf, wf, absr);
  }
  if (rel <= tol) {
    rep->residual = natural_residual(N, nf, zf, wf);
    if (basis_out) memcpy(basis_out, basis_r, sizeof *basis_out * (size_t)n);
  } else {
    rep->outcome = WHAM_LCP_SINGULAR_BASIS;
  }
done:
  if (handled && basis_out && rep->outcome != WHAM_LCP_SOLVED)
    for (int i = 0; i < n; i++) basis_out[i] = 0;
  wham_free(M0);
  wham_free(iw);
  wham_free(Rp);
  wham_free(Ri);
  wham_free(Rx);
  return handled;
}

wham_status wham_mlcp_solve(wham_lcp_workspace *ws, const wham_mlcp *p, const wham_lcp_options *opt,
                            const int *basis_in, double *u, double *z, double *w, int *basis_out,
                            wham_lcp_report *rep) {
  if (!rep) return WHAM_ERR_INVALID_ARG;
  report_init(rep);
  if (!ws || !p) return WHAM_ERR_INVALID_ARG;
  wham_lcp_options dflt = wham_lcp_options_default();
  if (!opt) opt = &dflt;
  ws->has_ray = 0;
  ws->mc_src = NULL;
  ws->m_unchecked = 0;
  int nf = p->nf, n = p->n;
  if (nf < 0 || n < 0) return WHAM_OK;
  if ((nf > 0 && (!p->A || !p->a)) || (n > 0 && (!p->B || !p->b)) || (nf > 0 && n > 0 && (!p->C || !p->D)))
    return WHAM_OK;
  int N = nf + n;
  if (N > ws->dense_cap) return WHAM_ERR_LIMIT;
  if ((nf && (!all_finite(p->A, (size_t)nf * nf) || !all_finite(p->a, (size_t)nf))) ||
      (n && (!all_finite(p->B, (size_t)n * n) || !all_finite(p->b, (size_t)n))) ||
      (nf && n && (!all_finite(p->C, (size_t)nf * n) || !all_finite(p->D, (size_t)n * nf))))
    return WHAM_OK;
  double *Mc = ws->Mc, *q = ws->qf;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      double v;
      if (i < nf) v = j < nf ? p->A[(size_t)i * nf + j] : p->C[(size_t)i * n + (j - nf)];
      else v = j < nf ? p->D[(size_t)(i - nf) * nf + j] : p->B[(size_t)(i - nf) * n + (j - nf)];
      Mc[(size_t)j * N + i] = v;
    }
  for (int i = 0; i < nf; i++) q[i] = p->a[i];
  for (int i = 0; i < n; i++) q[nf + i] = p->b[i];
  dense_pattern_reset(ws, N);
  prob P = {N, nf, n, Mc, NULL, NULL, NULL, q};
  wham_status st = solve_prob(ws, &P, opt, 0, basis_in, 0, rep);
  if (st == WHAM_OK && retry_needed(opt, rep) && !ws->no_start) st = solve_retried(ws, &P, opt, 0, rep); /* unscaled */
  int reduced = 0;
  if (st == WHAM_OK && nf > 0 && rep->outcome == WHAM_LCP_SINGULAR_BASIS) {
    wham_lcp lp = {n, nf, NULL, NULL, NULL, NULL, q};
    reduced = redundant_solve(ws, &lp, Mc, opt, 0, basis_in, basis_out, rep, &st);
  }
  int ok = st == WHAM_OK && rep->outcome == WHAM_LCP_SOLVED;
  if (st != WHAM_OK) rep->outcome = WHAM_LCP_SINGULAR_BASIS;
  for (int i = 0; i < nf; i++) if (u) u[i] = ok ? ws->zf[i] : NAN;
  for (int i = 0; i < n; i++) {
    if (z) z[i] = ok ? ws->zf[nf + i] : NAN;
    if (w) w[i] = ok ? ws->wf[nf + i] : NAN;
    if (basis_out && !(reduced && ok)) basis_out[i] = ok ? (ws->pos[nf + n + i] >= 0) : 0;
  }
  return st;
}

double wham_lcp_residual(const wham_lcp *p, const double *z) {
  if (!p || !z || !p->q || p->n < 0 || p->nfree < 0 || (!p->M && !(p->Mp && p->Mi && p->Mx))) return NAN;
  int N = p->n + p->nfree;
  double *w = wham_malloc(sizeof *w * (size_t)(N > 0 ? N : 1));
  if (!w) return NAN;
  for (int i = 0; i < N; i++) w[i] = p->q[i];
  for (int j = 0; j < N; j++) {
    if (p->M) {
      for (int i = 0; i < N; i++) w[i] += p->M[(size_t)i * N + j] * z[j];
    } else {
      for (int k = p->Mp[j]; k < p->Mp[j + 1]; k++) w[p->Mi[k]] += p->Mx[k] * z[j];
    }
  }
  double res = natural_residual(N, p->nfree, z, w);
  wham_free(w);
  return res;
}
