/* bench_lcp: wham's Lemke (dense, sparse, warm-started) beside Siconos
 * numerics' lexicographic Lemke on the same problems, in one run.
 *
 *   bench_lcp [FC2D_DIR] [--quick] [--fc2d-only] [--small] [--files] [--mlcp] [--max-k K] [--sweep RUNS]
 *
 * --small runs only the classes with n <= 20 (one polygon, the sliding box,
 * the stack and the chain of one box); --max-k K leaves out the stacks and
 * chains of more than K boxes (--max-k 10: up to n = 160, in seconds);
 * --files only the Siconos LCP instances and --mlcp only the MLCP ones;
 * --sweep RUNS solves every LCP of the shipped scenes' Phase 2 and of RUNS
 * plant runs each again cold and reports those not solved (sweep_scenes).
 * An unknown option, a K that is not a number or an FC2D_DIR that is not a
 * directory is an error (exit 2) before anything runs.
 *
 * Classes: Stewart-Trinkle LCPs of one box in 4 and 5 contacts (n = 16, 20),
 * a sliding box's consecutive time steps (cold and warm), the paper scene's
 * own time steps (Phase 2's forward dynamics of eq. (13) and the plant's
 * steps along its trajectory, cold and warm), stacks and chains
 * of K = 1, 10, 100, 1000 boxes (n = 16 K), the Siconos LCP instances, and,
 * when FC2D_DIR holds Siconos' granular-flow files, those steps turned into
 * Stewart-Trinkle LCPs. Every answer of either solver is checked here with
 * the natural-map residual; "ok" counts answers that pass, "claimed" the
 * ones a solver reported as solved. Times are medians in microseconds, each
 * call's time less the clock's own cost (the median empty interval).
 * With BENCH_DUMP=FILE set, every recorded problem of the paper scene's
 * steps that wham does not solve is appended to FILE in wham's text format
 * (for wham-lcp and the tests). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "lcp_gen.h"
#include "wham/lcp.h"
#include "wham/plan.h"
#include "wham/scene.h"
#include "wham/sim.h"
#include "wham/traj.h"

#ifdef WHAM_HAVE_SICONOS
#include <siconos/numerics/LCP_Solvers.h>
#include <siconos/numerics/LinearComplementarityProblem.h>
#include <siconos/numerics/NumericsMatrix.h>
#include <siconos/numerics/SolverOptions.h>
#include <siconos/numerics/lcp_cst.h>
#include <siconos/numerics/MLCP_Solvers.h>
#include <siconos/numerics/MixedLinearComplementarityProblem.h>
#include <siconos/numerics/NonSmoothDrivers.h>
#include <siconos/numerics/mlcp_cst.h>
#endif

static double now_us(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return 1e6 * (double)t.tv_sec + 1e-3 * (double)t.tv_nsec;
}

/* The clock's own cost in one timed interval (microseconds): the median of
 * empty intervals, taken off every timed call of either solver. */
static double clock_cost;

static int cmpd(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int k) {
  if (k <= 0) return NAN;
  qsort(v, (size_t)k, sizeof *v, cmpd);
  return k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]);
}

static void measure_clock_cost(void) {
  enum { K = 10001 };
  static double t[K];
  for (int k = 0; k < K; k++) {
    double t0 = now_us();
    t[k] = now_us() - t0;
  }
  clock_cost = median(t, K);
}

/* A timed interval less the clock's cost, never below zero. */
static double net_us(double t0) {
  double d = now_us() - t0 - clock_cost;
  return d > 0 ? d : 0;
}

/* A problem in both storages. */
typedef struct prob {
  int n, nnz;
  int *Mp, *Mi;
  double *Mx, *q;
  double *Md; /* dense row-major or NULL (n too large) */
} prob;

static void prob_from_gen(prob *p, lcpgen_problem *g) {
  p->n = g->n;
  p->nnz = g->nnz;
  p->Mp = g->Mp;
  p->Mi = g->Mi;
  p->Mx = g->Mx;
  p->q = g->q;
  p->Md = g->n <= 2000 ? lcpgen_dense(g) : NULL;
}

/* A dense row-major problem in the bench's two storages, the compressed
 * columns made here and M and q pointed at (free with prob_free). */
static void prob_from_dense(prob *p, int n, const double *M, const double *q) {
  int k = 0;
  p->n = n;
  p->Mp = malloc(sizeof *p->Mp * (size_t)(n + 1));
  p->Mi = malloc(sizeof *p->Mi * (size_t)n * (size_t)n + 1);
  p->Mx = malloc(sizeof *p->Mx * (size_t)n * (size_t)n + 1);
  for (int j = 0; j < n; j++) {
    p->Mp[j] = k;
    for (int i = 0; i < n; i++)
      if (M[(size_t)i * n + j] != 0.0) {
        p->Mi[k] = i;
        p->Mx[k++] = M[(size_t)i * n + j];
      }
  }
  p->Mp[n] = k;
  p->nnz = k;
  p->q = (double *)q;
  p->Md = (double *)M;
}

static void prob_free(prob *p) {
  free(p->Mp);
  free(p->Mi);
  free(p->Mx);
}

/* Natural-map check of an answer, relative to the size of each row's terms. */
static int answer_ok(const prob *p, const double *z) {
  int n = p->n;
  double *w = malloc(sizeof *w * (size_t)n), *a = malloc(sizeof *a * (size_t)n);
  for (int i = 0; i < n; i++) {
    w[i] = p->q[i];
    a[i] = fabs(p->q[i]);
  }
  for (int j = 0; j < n; j++)
    for (int k = p->Mp[j]; k < p->Mp[j + 1]; k++) {
      w[p->Mi[k]] += p->Mx[k] * z[j];
      a[p->Mi[k]] += fabs(p->Mx[k] * z[j]);
    }
  int ok = 1;
  for (int i = 0; i < n && ok; i++) {
    double s = 1.0 + a[i];
    if (!isfinite(z[i]) || !isfinite(w[i])) ok = 0;
    else if (z[i] < -1e-9 * s || w[i] < -1e-9 * s || fmin(fabs(z[i]), fabs(w[i])) > 1e-9 * s) ok = 0;
  }
  free(w);
  free(a);
  return ok;
}

typedef struct stats {
  int problems, ok, claimed, rays, pivots_sum, runs;
  double *t; /* per-problem medians */
  int nt;
} stats;

static void stats_init(stats *s, int cap) {
  memset(s, 0, sizeof *s);
  s->t = malloc(sizeof *s->t * (size_t)(cap > 0 ? cap : 1));
}

/* Solve with wham (backend, optional warm basis); returns outcome, time. */
static wham_lcp_outcome run_wham(wham_lcp_workspace *ws, const prob *p, wham_lcp_backend be, const int *basis_in,
                                 int *basis_out, double *z, int reps, double *us, int *pivots) {
  wham_lcp lp = {p->n, 0, NULL, p->Mp, p->Mi, p->Mx, p->q};
  if (be == WHAM_LCP_BACKEND_DENSE && p->Md) {
    lp.M = p->Md;
    lp.Mp = NULL;
    lp.Mi = NULL;
    lp.Mx = NULL;
  }
  wham_lcp_options o = wham_lcp_options_default();
  o.backend = be;
  wham_lcp_report r;
  double *t = malloc(sizeof *t * (size_t)reps);
  for (int k = 0; k < reps; k++) {
    double t0 = now_us();
    wham_lcp_solve(ws, &lp, &o, basis_in, z, NULL, basis_out, &r);
    t[k] = net_us(t0);
  }
  *us = median(t, reps);
  free(t);
  *pivots = r.pivots;
  return r.outcome;
}

#ifdef WHAM_HAVE_SICONOS
/* Siconos lexicographic Lemke on the dense matrix (column-major). */
static int run_siconos(const prob *p, double *z, int reps, double *us) {
  int n = p->n;
  double *Mc = calloc((size_t)n * (size_t)n, sizeof *Mc);
  for (int j = 0; j < n; j++)
    for (int k = p->Mp[j]; k < p->Mp[j + 1]; k++) Mc[(size_t)j * n + p->Mi[k]] += p->Mx[k];
  double *q = malloc(sizeof *q * (size_t)n), *w = malloc(sizeof *w * (size_t)n);
  memcpy(q, p->q, sizeof *q * (size_t)n);
  NumericsMatrix *M = NM_create_from_data(NM_DENSE, n, n, Mc);
  LinearComplementarityProblem lcp = {n, M, q};
  SolverOptions *opt = solver_options_create(SICONOS_LCP_LEMKE);
  int info = -1;
  double *t = malloc(sizeof *t * (size_t)reps);
  for (int k = 0; k < reps; k++) {
    memset(z, 0, sizeof *z * (size_t)n);
    double t0 = now_us();
    lcp_lexicolemke(&lcp, z, w, &info, opt);
    t[k] = net_us(t0);
  }
  *us = median(t, reps);
  free(t);
  solver_options_delete(opt);
  M->matrix0 = NULL; /* Mc is ours */
  NM_free(M);
  free(Mc);
  free(q);
  free(w);
  return info == 0;
}
#endif

static void print_header(void) {
  printf("%-22s %6s %8s %5s | %-7s %6s %5s %9s | %-14s %9s | %7s\n", "class", "n", "nnz", "probs", "wham", "no-sol",
         "piv", "us", "siconos", "us", "ratio");
  printf("%-22s %6s %8s %5s | %-7s %6s %5s %9s | %-14s %9s | %7s\n", "", "", "", "", "ok", "(ray)", "mean", "median",
         "ok/claimed", "median", "sic/wham");
}

static void print_row(const char *cls, int n, int nnz, stats *w, stats *s, int have_s) {
  char wok[32], sok[32], sus[32], ratio[32];
  double wt = median(w->t, w->nt);
  snprintf(wok, sizeof wok, "%d", w->ok);
  if (have_s && s->problems > 0) {
    double st = median(s->t, s->nt);
    snprintf(sok, sizeof sok, "%d/%d", s->ok, s->claimed);
    snprintf(sus, sizeof sus, st < 10 ? "%.2f" : "%.1f", st);
    snprintf(ratio, sizeof ratio, "%.2f", st / wt);
  } else {
    snprintf(sok, sizeof sok, "not run");
    snprintf(sus, sizeof sus, "-");
    snprintf(ratio, sizeof ratio, "-");
  }
  char wus[32];
  snprintf(wus, sizeof wus, wt < 10 ? "%.2f" : "%.1f", wt);
  printf("%-22s %6d %8d %5d | %-7s %6d %5d %9s | %-14s %9s | %7s\n", cls, n, nnz, w->problems, wok, w->rays,
         w->runs ? w->pivots_sum / w->runs : 0, wus, sok, sus, ratio);
  fflush(stdout);
}

/* One class of generated problems. gen(seed, out) makes problem number seed. */
typedef int (*gen_fn)(uint64_t seed, int arg, lcpgen_problem *out);
static int gen_poly(uint64_t s, int arg, lcpgen_problem *o) { return lcpgen_polygon(s, arg, o); }
static int gen_stack(uint64_t s, int arg, lcpgen_problem *o) { return lcpgen_stack(s, arg, o); }
static int gen_chain(uint64_t s, int arg, lcpgen_problem *o) { return lcpgen_chain(s, arg, o); }

static void bench_class(const char *cls, gen_fn gen, int arg, int count, int reps, wham_lcp_backend be, int siconos_max) {
  stats w, s;
  stats_init(&w, count);
  stats_init(&s, count);
  int n = 0, nnz = 0;
  for (int k = 0; k < count; k++) {
    lcpgen_problem g;
    if (gen((uint64_t)k, arg, &g)) continue;
    prob p;
    prob_from_gen(&p, &g);
    n = p.n;
    nnz = p.nnz;
    wham_lcp_workspace *ws = wham_lcp_workspace_create(p.n);
    double *z = malloc(sizeof *z * (size_t)p.n);
    double us;
    int piv;
    wham_lcp_outcome o = run_wham(ws, &p, be, NULL, NULL, z, reps, &us, &piv);
    w.problems++;
    w.t[w.nt++] = us;
    w.pivots_sum += piv;
    w.runs++;
    if (o == WHAM_LCP_SOLVED && answer_ok(&p, z)) w.ok++;
    if (o == WHAM_LCP_RAY_TERMINATION) w.rays++;
#ifdef WHAM_HAVE_SICONOS
    if (p.n <= siconos_max && k < (p.n >= 1000 ? 1 : count)) {
      int claimed = run_siconos(&p, z, p.n >= 1000 ? 1 : reps, &us);
      s.problems++;
      s.t[s.nt++] = us;
      s.claimed += claimed;
      if (claimed && answer_ok(&p, z)) s.ok++;
    }
#else
    (void)siconos_max;
#endif
    free(z);
    wham_lcp_workspace_destroy(ws);
    free(p.Md);
    lcpgen_free(&g);
  }
#ifdef WHAM_HAVE_SICONOS
  print_row(cls, n, nnz, &w, &s, 1);
#else
  print_row(cls, n, nnz, &w, &s, 0);
#endif
  free(w.t);
  free(s.t);
}

/* Consecutive time steps of a sliding box: cold, warm (basis of the
 * previous step) and Siconos. */
static void bench_slide(int steps, int reps) {
  stats wc, ww, s;
  stats_init(&wc, steps);
  stats_init(&ww, steps);
  stats_init(&s, steps);
  lcpgen_slide st;
  lcpgen_slide_init(&st, 1);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(16);
  int basis[16], nb[16], have = 0, n = 16, nnz = 0;
  double z[16];
  for (int k = 0; k < steps; k++) {
    lcpgen_problem g;
    lcpgen_slide_problem(&st, &g);
    prob p;
    prob_from_gen(&p, &g);
    nnz = p.nnz;
    double us;
    int piv;
    wham_lcp_outcome o = run_wham(ws, &p, WHAM_LCP_BACKEND_DENSE, NULL, nb, z, reps, &us, &piv);
    wc.problems++;
    wc.t[wc.nt++] = us;
    wc.pivots_sum += piv;
    wc.runs++;
    if (o == WHAM_LCP_SOLVED && answer_ok(&p, z)) wc.ok++;
    if (have) {
      o = run_wham(ws, &p, WHAM_LCP_BACKEND_DENSE, basis, NULL, z, reps, &us, &piv);
      ww.problems++;
      ww.t[ww.nt++] = us;
      ww.pivots_sum += piv;
      ww.runs++;
      if (o == WHAM_LCP_SOLVED && answer_ok(&p, z)) ww.ok++;
    }
    memcpy(basis, nb, sizeof basis);
    have = 1;
#ifdef WHAM_HAVE_SICONOS
    double zs[16];
    int claimed = run_siconos(&p, zs, reps, &us);
    s.problems++;
    s.t[s.nt++] = us;
    s.claimed += claimed;
    if (claimed && answer_ok(&p, zs)) s.ok++;
#endif
    lcpgen_slide_advance(&st, z);
    free(p.Md);
    lcpgen_free(&g);
  }
  int hs = 0;
#ifdef WHAM_HAVE_SICONOS
  hs = 1;
#endif
  print_row("slide cold", n, nnz, &wc, &s, hs);
  print_row("slide warm", n, nnz, &ww, &s, hs);
  wham_lcp_workspace_destroy(ws);
  free(wc.t);
  free(ww.t);
  free(s.t);
}

/* ---- the LCPs of wham's own dynamics on the paper scene ------------------ */

/* One LCP as a run solved it: dense row-major M, q, and the warm-start
 * basis it was offered (NULL when cold). */
typedef struct recorded {
  int n, orig;
  double *M, *q;
  int *basis;
} recorded;

typedef struct recorder {
  recorded *v;
  int count, cap;
} recorder;

/* wham_lcp_trace_fn: a copy of each pure LCP solved (none is mixed here:
 * Phase 2 eliminates v, the plant's LCP has no free rows). */
static void record_lcp(void *user, const wham_lcp *p, const int *basis_in, const wham_lcp_report *rep) {
  recorder *r = user;
  if (p->nfree != 0 || p->n <= 0) return;
  if (r->count == r->cap) {
    r->cap = 2 * r->cap + 64;
    r->v = realloc(r->v, sizeof *r->v * (size_t)r->cap);
  }
  int n = p->n;
  recorded *e = &r->v[r->count++];
  e->n = n;
  e->orig = rep->outcome;
  e->M = calloc((size_t)n * (size_t)n, sizeof *e->M);
  e->q = malloc(sizeof *e->q * (size_t)n);
  memcpy(e->q, p->q, sizeof *e->q * (size_t)n);
  if (p->M) memcpy(e->M, p->M, sizeof *e->M * (size_t)n * (size_t)n);
  else
    for (int j = 0; j < n; j++)
      for (int k = p->Mp[j]; k < p->Mp[j + 1]; k++) e->M[(size_t)p->Mi[k] * n + j] += p->Mx[k];
  e->basis = NULL;
  if (basis_in) {
    e->basis = malloc(sizeof *e->basis * (size_t)n);
    memcpy(e->basis, basis_in, sizeof *e->basis * (size_t)n);
  }
}

static void recorder_free(recorder *r) {
  for (int k = 0; k < r->count; k++) {
    free(r->v[k].M);
    free(r->v[k].q);
    free(r->v[k].basis);
  }
  free(r->v);
  r->v = NULL;
  r->count = r->cap = 0;
}

/* A recorded problem in the bench's two storages (free with prob_free). */
static void prob_from_recorded(prob *p, const recorded *e) { prob_from_dense(p, e->n, e->M, e->q); }

/* Append recorded problem k (solved cold, mode 0, or warm, 1, with outcome
 * o) to the file at path in wham's text format. */
static void dump_recorded(const char *path, const char *what, int k, int mode, wham_lcp_outcome o,
                          const recorded *e) {
  FILE *f = fopen(path, "a");
  if (!f) return;
  int n = e->n;
  fprintf(f, "# %s n=%d problem %d %s: %s (%s in the run)\n%d\n", what, n, k, mode ? "warm" : "cold",
          wham_lcp_outcome_name(o), wham_lcp_outcome_name((wham_lcp_outcome)e->orig), n);
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++) fprintf(f, "%.17g ", e->M[(size_t)i * n + j]);
    fprintf(f, "\n");
  }
  for (int i = 0; i < n; i++) fprintf(f, "%.17g ", e->q[i]);
  fprintf(f, "\n");
  fclose(f);
}

/* The recorded problems of n rows, solved cold (and, warm, from the basis
 * each was offered, those offered one) by wham's dense back end and by
 * Siconos, as bench_class does; a row per mode. max caps the problems
 * taken, evenly spread over those there are. */
static void bench_recorded(const char *what, const recorder *r, int n, int max, int reps) {
  int have = 0;
  for (int k = 0; k < r->count; k++) have += r->v[k].n == n;
  if (have == 0) return;
  int step = have > max ? (have + max - 1) / max : 1;
  stats wc, ww, sc, sw;
  stats_init(&wc, have);
  stats_init(&ww, have);
  stats_init(&sc, have);
  stats_init(&sw, have);
  wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
  double *z = malloc(sizeof *z * (size_t)n);
  int nnz = 0, seen = 0;
  for (int k = 0; k < r->count; k++) {
    const recorded *e = &r->v[k];
    if (e->n != n || seen++ % step) continue;
    prob p;
    prob_from_recorded(&p, e);
    nnz = p.nnz;
    for (int mode = 0; mode < 2; mode++) {
      if (mode == 1 && !e->basis) break;
      stats *w = mode ? &ww : &wc, *s = mode ? &sw : &sc;
      double us;
      int piv;
      wham_lcp_outcome o = run_wham(ws, &p, WHAM_LCP_BACKEND_DENSE, mode ? e->basis : NULL, NULL, z, reps, &us, &piv);
      w->problems++;
      w->t[w->nt++] = us;
      w->pivots_sum += piv;
      w->runs++;
      if (o == WHAM_LCP_SOLVED && answer_ok(&p, z)) w->ok++;
      else if (getenv("BENCH_DUMP")) dump_recorded(getenv("BENCH_DUMP"), what, k, mode, o, e);
      if (o == WHAM_LCP_RAY_TERMINATION) w->rays++;
#ifdef WHAM_HAVE_SICONOS
      int claimed = run_siconos(&p, z, reps, &us);
      s->problems++;
      s->t[s->nt++] = us;
      s->claimed += claimed;
      if (claimed && answer_ok(&p, z)) s->ok++;
#else
      (void)s;
#endif
    }
    prob_free(&p);
  }
  int hs = 0;
#ifdef WHAM_HAVE_SICONOS
  hs = 1;
#endif
  char cls[64];
  snprintf(cls, sizeof cls, "%s cold", what);
  print_row(cls, n, nnz, &wc, &sc, hs);
  if (ww.problems > 0) {
    snprintf(cls, sizeof cls, "%s warm", what);
    print_row(cls, n, nnz, &ww, &sw, hs);
  }
  free(z);
  wham_lcp_workspace_destroy(ws);
  free(wc.t);
  free(ww.t);
  free(sc.t);
  free(sw.t);
}

/* Shipped scene `file` into *s, its plan (the scene's seed) and Phase 2 with
 * its forward-dynamics checks recorded into *phase2; the trajectory, or
 * NULL with a line printed saying what failed and *code 2 (the scene did
 * not load) or 1 (no plan or trajectory). */
static wham_traj *recorded_trajectory(const char *file, wham_scene *s, recorder *phase2, int *code) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", WHAM_SCENES, file);
  wham_error e;
  *code = 2;
  if (wham_scene_load(path, s, &e) != WHAM_OK) {
    printf("%s: %s\n", path, e.message);
    return NULL;
  }
  *code = 1;
  wham_plan_options po = wham_plan_options_from_scene(s);
  wham_planner *pl = NULL;
  wham_plan_report pr;
  wham_traj *tr = NULL;
  wham_traj_report trep;
  wham_traj_options to = wham_traj_options_from_scene(s);
  to.dyn_trace = record_lcp;
  to.dyn_trace_user = phase2;
  if (wham_planner_create(s, &po, &pl) != WHAM_OK || wham_planner_run(pl, &pr) != WHAM_OK ||
      pr.outcome != WHAM_PLAN_FOUND || wham_traj_generate_from_planner(s, pl, &to, &tr, &trep) != WHAM_OK) {
    printf("%s: no plan or trajectory\n", file);
    tr = NULL;
  }
  wham_planner_destroy(pl);
  return tr;
}

/* The trajectory run in the plant under so (hold s held at the end), every
 * LCP of its steps recorded into *plant; 0 when the run was made. */
static int record_plant_run(const wham_traj *tr, const wham_scene *s, wham_sim_options so, double hold,
                            recorder *plant) {
  so.lcp_trace = record_lcp;
  so.lcp_trace_user = plant;
  wham_traj_exec_report xr;
  return wham_traj_execute(tr, s, &so, hold, NULL, NULL, &xr) != WHAM_OK || xr.plant_failed;
}

/* The paper scene's own time steps: its plan (seed of the scene), Phase 2
 * with its forward-dynamics checks of eq. (13) recorded (v eliminated,
 * n = 16: four contacts), then the trajectory run in the plant with every
 * step's LCP recorded (4 rows a contact, one a joint limit near; warm when
 * the step's contacts and limits are the last step's). Each is solved
 * again here, cold and from the basis its caller offered. */
static void bench_paper_steps(int reps, int max) {
  wham_scene s;
  recorder phase2 = {NULL, 0, 0}, plant = {NULL, 0, 0};
  int code;
  wham_traj *tr = recorded_trajectory("paper_hexagon.yaml", &s, &phase2, &code);
  if (!tr) {
    recorder_free(&phase2);
    return;
  }
  bench_recorded("Phase 2 steps", &phase2, 16, max, reps);
  recorder_free(&phase2);
  /* the plant at the nominal coefficient (the plan's) and at the upper bound */
  double mus[2] = {s.friction.nominal, s.friction.mu_max};
  for (int m = 0; m < 2; m++) {
    wham_sim_options so = wham_sim_options_default(&s);
    so.mu = mus[m];
    if (record_plant_run(tr, &s, so, 0.0, &plant)) printf("paper steps: the plant run at mu = %g failed\n", mus[m]);
    /* its sizes, most frequent first (up to three) */
    int sizes[4 * WHAM_MAX_CONTACTS + WHAM_SIM_MAX_LIMITS + 1];
    memset(sizes, 0, sizeof sizes);
    for (int k = 0; k < plant.count; k++)
      if (plant.v[k].n < (int)(sizeof sizes / sizeof sizes[0])) sizes[plant.v[k].n]++;
    char what[32];
    snprintf(what, sizeof what, "plant mu=%g", mus[m]);
    for (int t = 0; t < 3; t++) {
      int best = 0;
      for (int n = 1; n < (int)(sizeof sizes / sizeof sizes[0]); n++)
        if (sizes[n] > sizes[best]) best = n;
      if (sizes[best] == 0) break;
      bench_recorded(what, &plant, best, max, reps);
      sizes[best] = 0;
    }
    recorder_free(&plant);
  }
  wham_traj_destroy(tr);
}

/* --sweep RUNS: every LCP of each shipped scene's Phase 2 checks and of RUNS
 * plant runs along its trajectory (mu_min, the nominal mu, mu_max, then
 * per-contact random coefficients of seeds 1, 2, ...; 0.2 s held at the
 * end) solved again cold by the dense and the sparse back end, the answers
 * checked here; prints the count and each one not solved. */
static int sweep_scenes(int runs) {
  static const char *scenes[] = {"paper_hexagon.yaml", "regular_hexagon.yaml", "pentagon.yaml"};
  long total = 0, failed[2] = {0, 0}, pivots[2] = {0, 0};
  wham_lcp_workspace *ws = wham_lcp_workspace_create(4 * WHAM_MAX_CONTACTS + WHAM_SIM_MAX_LIMITS);
  for (size_t f = 0; f < sizeof scenes / sizeof scenes[0]; f++) {
    wham_scene s;
    recorder r = {NULL, 0, 0};
    int code;
    wham_traj *tr = recorded_trajectory(scenes[f], &s, &r, &code);
    if (!tr) {
      recorder_free(&r);
      wham_lcp_workspace_destroy(ws);
      return code;
    }
    int phase2 = r.count;
    for (int m = 0; m < runs; m++) {
      wham_sim_options so = wham_sim_options_default(&s);
      if (m < 3) so.mu = m == 0 ? s.friction.mu_min : m == 1 ? s.friction.nominal : s.friction.mu_max;
      else {
        so.friction = WHAM_SIM_MU_RANDOM;
        so.seed = (uint64_t)(m - 2);
      }
      record_plant_run(tr, &s, so, 0.2, &r);
    }
    wham_traj_destroy(tr);
    for (int k = 0; k < r.count; k++) {
      prob p;
      prob_from_recorded(&p, &r.v[k]);
      double z[4 * WHAM_MAX_CONTACTS + WHAM_SIM_MAX_LIMITS];
      for (int b = 0; b < 2; b++) {
        double us;
        int piv;
        wham_lcp_outcome o = run_wham(ws, &p, b ? WHAM_LCP_BACKEND_SPARSE : WHAM_LCP_BACKEND_DENSE, NULL, NULL, z, 1, &us, &piv);
        pivots[b] += piv;
        if (o != WHAM_LCP_SOLVED || !answer_ok(&p, z)) {
          failed[b]++;
          printf("  %s %s LCP %d (n = %d, %s in the run), %s back end: %s after %d pivots\n", scenes[f],
                 k < phase2 ? "Phase 2" : "plant", k, p.n, wham_lcp_outcome_name((wham_lcp_outcome)r.v[k].orig),
                 b ? "sparse" : "dense", wham_lcp_outcome_name(o), piv);
        }
      }
      prob_free(&p);
      total++;
    }
    printf("%s: %d Phase 2 and %d plant LCPs\n", scenes[f], phase2, r.count - phase2);
    recorder_free(&r);
  }
  printf("sweep: %ld LCPs, not solved cold: %ld dense, %ld sparse; pivots %ld dense, %ld sparse\n", total,
         failed[0], failed[1], pivots[0], pivots[1]);
  wham_lcp_workspace_destroy(ws);
  return failed[0] || failed[1];
}

/* The problems of a file under tests/data/SUB, or NULL (the reader's message
 * printed); the file's path into path. */
static wham_lcp_set *read_data_set(const char *sub, const char *file, char *path, size_t len) {
  char err[256];
  snprintf(path, len, "%s/%s/%s", WHAM_TEST_DATA, sub, file);
  wham_lcp_set *set;
  if (wham_lcp_set_read(path, &set, err, sizeof err)) {
    printf("%s\n", err);
    return NULL;
  }
  return set;
}

/* The Siconos LCP instances. */
static void bench_siconos_files(int reps) {
  static const char *files[] = {"lcp_CPS_1.dat", "lcp_CPS_2.dat", "lcp_CPS_3.dat", "lcp_CPS_4.dat",
                                "lcp_CPS_4bis.dat", "lcp_CPS_5.dat", "lcp_Pang_isolated_sol.dat",
                                "lcp_Pang_isolated_sol_perturbed.dat", "lcp_deudeu.dat", "lcp_enum_fails.dat",
                                "lcp_exp_murty.dat", "lcp_exp_murty2.dat", "lcp_inf_sol_perturbed.dat", "lcp_mmc.dat",
                                "lcp_ortiz.dat", "lcp_tobenna.dat", "lcp_trivial.dat"};
  for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
    char path[512];
    wham_lcp_set *set = read_data_set("lcp", files[f], path, sizeof path);
    if (!set) continue;
    const wham_lcp *lp = wham_lcp_set_get(set, 0);
    int n = lp->n;
    prob p;
    prob_from_dense(&p, n, lp->M, lp->q);
    stats w, s;
    stats_init(&w, 1);
    stats_init(&s, 1);
    wham_lcp_workspace *ws = wham_lcp_workspace_create(n);
    double *z = malloc(sizeof *z * (size_t)n), us;
    int piv;
    wham_lcp_outcome o = run_wham(ws, &p, WHAM_LCP_BACKEND_DENSE, NULL, NULL, z, reps, &us, &piv);
    w.problems = 1;
    w.t[w.nt++] = us;
    w.pivots_sum = piv;
    w.runs = 1;
    w.ok = o == WHAM_LCP_SOLVED && answer_ok(&p, z);
    w.rays = o == WHAM_LCP_RAY_TERMINATION;
    int hs = 0;
#ifdef WHAM_HAVE_SICONOS
    int claimed = run_siconos(&p, z, reps, &us);
    s.problems = 1;
    s.t[s.nt++] = us;
    s.claimed = claimed;
    s.ok = claimed && answer_ok(&p, z);
    hs = 1;
#endif
    char cls[64];
    snprintf(cls, sizeof cls, "%.22s", files[f] + 4);
    print_row(cls, n, p.nnz, &w, &s, hs);
    free(w.t);
    free(s.t);
    free(z);
    prob_free(&p);
    wham_lcp_workspace_destroy(ws);
    wham_lcp_set_destroy(set);
  }
}

/* The Siconos MLCP instances (circuits and small mechanical problems),
 * wham beside Siconos' Lemke for MLCPs (SICONOS_MLCP_LCP_LEMKE: the free
 * block eliminated, lexicographic Lemke on the rest): n counts every row,
 * free ones too; "ok" is the bench's own check of the equality rows and the
 * complementarity pairs, relative to each row's terms. */
static int mlcp_ok(const wham_lcp *lp, const double *z) {
  int N = lp->n + lp->nfree, ok = 1;
  for (int i = 0; i < N && ok; i++) {
    double w = lp->q[i], a = fabs(lp->q[i]);
    for (int j = 0; j < N; j++) {
      w += lp->M[(size_t)i * N + j] * z[j];
      a += fabs(lp->M[(size_t)i * N + j] * z[j]);
    }
    double tol = 1e-9 * (1.0 + a);
    if (!isfinite(w) || !isfinite(z[i])) ok = 0;
    else if (i < lp->nfree) ok = fabs(w) <= tol;
    else ok = z[i] >= -tol && w >= -tol && fmin(fabs(z[i]), fabs(w)) <= tol;
  }
  return ok;
}

static void bench_mlcp_files(int reps) {
  static const char *files[] = {"Buck2_mlcp.dat",   "BuckConverter_mlcp.dat", "BuckFirstStep_mlcp.dat",
                                "PDSym_mlcp.dat",   "PD_mlcp.dat",            "RCD_mlcp.dat",
                                "RLCD_mlcp.dat",    "deltasigma_mlcp.dat",    "deudeu_mlcp.dat",
                                "diodeBridge20_mlcp.dat", "diodeBridge40_mlcp.dat", "diodeBridge_mlcp.dat",
                                "m2n1_mlcp.dat",    "m3n2_mlcp.dat",          "relay2_mlcp.dat",
                                "relay3_mlcp.dat",
                                /* hand-made: a row the sum of two others, and contradicting them */
                                "handmade_redundant_row.dat", "handmade_contradicting_rows.dat"};
  for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
    char path[512];
    wham_lcp_set *set = read_data_set("mlcp", files[f], path, sizeof path);
    if (!set) continue;
    const wham_lcp *lp = wham_lcp_set_get(set, 0);
    int N = lp->n + lp->nfree, nnz = 0;
    for (size_t k = 0; k < (size_t)N * (size_t)N; k++) nnz += lp->M[k] != 0.0;
    wham_lcp_workspace *ws = wham_lcp_workspace_create(N);
    double *z = malloc(sizeof *z * (size_t)N), *t = malloc(sizeof *t * (size_t)reps);
    wham_lcp_options o = wham_lcp_options_default();
    wham_lcp_report r;
    for (int k = 0; k < reps; k++) {
      double t0 = now_us();
      wham_lcp_solve(ws, lp, &o, NULL, z, NULL, NULL, &r);
      t[k] = net_us(t0);
    }
    stats w;
    stats_init(&w, 1);
    w.problems = 1;
    w.t[w.nt++] = median(t, reps);
    w.pivots_sum = r.pivots;
    w.runs = 1;
    w.ok = r.outcome == WHAM_LCP_SOLVED && mlcp_ok(lp, z);
    w.rays = r.outcome == WHAM_LCP_RAY_TERMINATION;
    stats sc;
    stats_init(&sc, 1);
    int hs = 0;
#ifdef WHAM_HAVE_SICONOS
    /* Siconos' Lemke for MLCPs (the free block eliminated), on the file as
     * its own reader takes it; its answer z = [u; v] in the same order */
    MixedLinearComplementarityProblem *mp = mixedLinearComplementarity_new();
    if (mp && mixedLinearComplementarity_newFromFilename(mp, path) == 0) {
      SolverOptions *so = solver_options_create(SICONOS_MLCP_LCP_LEMKE);
      double *zs = calloc((size_t)N, sizeof *zs), *ws2 = calloc((size_t)N, sizeof *ws2);
      int info = -1;
      mlcp_driver_init(mp, so);
      int done = 0;
      for (int k = 0; k < reps; k++) {
        memset(zs, 0, sizeof *zs * (size_t)N);
        double t0 = now_us();
        info = mlcp_driver(mp, zs, ws2, so);
        t[k] = net_us(t0);
        done = k + 1;
        if (info != 0) break; /* a failure is timed once (and printed once) */
      }
      mlcp_driver_reset(mp, so);
      sc.problems = 1;
      sc.t[sc.nt++] = median(t, done);
      sc.claimed = info == 0;
      sc.ok = info == 0 && mlcp_ok(lp, zs);
      hs = 1;
      solver_options_delete(so);
      free(zs);
      free(ws2);
    }
    if (mp) mixedLinearComplementarity_free(mp);
#endif
    char cls[64];
    snprintf(cls, sizeof cls, "%.22s", files[f]);
    print_row(cls, N, nnz, &w, &sc, hs);
    free(sc.t);
    free(w.t);
    free(t);
    free(z);
    wham_lcp_workspace_destroy(ws);
    wham_lcp_set_destroy(set);
  }
}

/* ---- Siconos FC2D files (2-D frictional contact) as Stewart-Trinkle LCPs --- */

static void bench_fc2d(const char *dir, int siconos_max) {
  static const char *files[] = {"FC2D_SliderCrankLagrangian00000.dat", "FC2D_SliderCrankLagrangian00001.dat",
                                "fc2d_granularflowonwall_00667_00000.dat", "fc2d_granularflowonwall_02020_00213.dat",
                                "fc2d_granularflowonwall_07002_00801.dat"};
  for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, files[f]);
    lcpgen_problem g;
    if (lcpgen_fc2d_read(path, &g)) {
      printf("%s: cannot read\n", path);
      continue;
    }
    prob p;
    prob_from_gen(&p, &g);
    stats w, s;
    stats_init(&w, 1);
    stats_init(&s, 1);
    wham_lcp_workspace *ws = wham_lcp_workspace_create(p.n);
    double *z = malloc(sizeof *z * (size_t)p.n), us;
    int piv;
    wham_lcp_outcome o = run_wham(ws, &p, WHAM_LCP_BACKEND_AUTO, NULL, NULL, z, p.n < 100 ? 21 : 1, &us, &piv);
    w.problems = 1;
    w.t[w.nt++] = us;
    w.pivots_sum = piv;
    w.runs = 1;
    w.ok = o == WHAM_LCP_SOLVED && answer_ok(&p, z);
    w.rays = o == WHAM_LCP_RAY_TERMINATION;
    int hs = 0;
#ifdef WHAM_HAVE_SICONOS
    if (p.n <= siconos_max) {
      int claimed = run_siconos(&p, z, p.n < 100 ? 21 : 1, &us);
      s.problems = 1;
      s.t[s.nt++] = us;
      s.claimed = claimed;
      s.ok = claimed && answer_ok(&p, z);
    }
    hs = 1;
#else
    (void)siconos_max;
#endif
    char cls[64];
    snprintf(cls, sizeof cls, "%.22s", files[f] + 5);
    print_row(cls, p.n, p.nnz, &w, &s, hs);
    if (!w.ok) printf("%-22s   wham outcome: %s\n", "", wham_lcp_outcome_name(o));
    free(w.t);
    free(s.t);
    free(z);
    wham_lcp_workspace_destroy(ws);
    free(p.Md);
    lcpgen_free(&g);
  }
}

#define USAGE "usage: bench_lcp [FC2D_DIR] [--quick] [--fc2d-only] [--small] [--files] [--mlcp] [--max-k K] [--sweep RUNS]\n"

static int usage(const char *why, const char *what) {
  fprintf(stderr, "bench_lcp: %s%s\n" USAGE, why, what);
  return 2;
}

int main(int argc, char **argv) {
  int quick = 0, only_fc2d = 0, small = 0, only_mlcp = 0, only_files = 0, max_k = 1000, sweep = 0;
  const char *fc2d = NULL;
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "--quick")) quick = 1;
    else if (!strcmp(argv[a], "--fc2d-only")) only_fc2d = 1;
    else if (!strcmp(argv[a], "--small")) small = 1;
    else if (!strcmp(argv[a], "--files")) only_files = 1;
    else if (!strcmp(argv[a], "--max-k")) {
      char *end = NULL;
      long k = a + 1 < argc ? strtol(argv[a + 1], &end, 10) : -1;
      if (a + 1 >= argc || end == argv[a + 1] || *end || k < 0) return usage("--max-k needs a number of boxes", "");
      max_k = k > 1000 ? 1000 : (int)k;
      a++;
    } else if (!strcmp(argv[a], "--sweep")) {
      char *end = NULL;
      long k = a + 1 < argc ? strtol(argv[a + 1], &end, 10) : -1;
      if (a + 1 >= argc || end == argv[a + 1] || *end || k < 1 || k > 10000)
        return usage("--sweep needs a number of plant runs (1-10000)", "");
      sweep = (int)k;
      a++;
    } else if (!strcmp(argv[a], "--mlcp")) only_mlcp = 1;
    else if (!strcmp(argv[a], "--help") || !strcmp(argv[a], "-h")) {
      fputs(USAGE, stdout);
      return 0;
    } else if (argv[a][0] == '-') return usage("unknown option ", argv[a]);
    else if (fc2d) return usage("more than one FC2D_DIR: ", argv[a]);
    else {
      struct stat st;
      if (stat(argv[a], &st) != 0 || !S_ISDIR(st.st_mode)) return usage("not a directory: ", argv[a]);
      fc2d = argv[a];
    }
  }
  if (only_fc2d && !fc2d) return usage("--fc2d-only needs FC2D_DIR", "");
  if (sweep) return sweep_scenes(sweep);
  int reps = quick ? 5 : 21;
  measure_clock_cost();
  printf("times are net of the clock's own cost, %.1f ns per timed call (the median of 10,001 empty intervals)\n",
         1e3 * clock_cost);
  print_header();
  if (only_mlcp || only_files) {
    if (only_files) bench_siconos_files(reps);
    if (only_mlcp) bench_mlcp_files(reps);
    return 0;
  }
  if (fc2d && only_fc2d) {
    bench_fc2d(fc2d, quick ? 100 : 3000);
    return 0;
  }
  bench_class("polygon 4 contacts", gen_poly, 4, 200, reps, WHAM_LCP_BACKEND_AUTO, 100000);
  bench_class("polygon 5 contacts", gen_poly, 5, 200, reps, WHAM_LCP_BACKEND_AUTO, 100000);
  bench_slide(quick ? 200 : 1000, reps);
  bench_paper_steps(reps, quick ? 200 : 1000);
  if (small) {
    /* the other n = 16 classes: one box of the stacks and chains */
    bench_class("stack K=1", gen_stack, 1, 20, reps, WHAM_LCP_BACKEND_AUTO, 1600);
    bench_class("chain K=1", gen_chain, 1, 20, reps, WHAM_LCP_BACKEND_AUTO, 1600);
    return 0;
  }
  static const int Ks[] = {1, 10, 100, 1000};
  for (int i = 0; i < 4; i++) {
    int K = Ks[i];
    if (K > max_k) break;
    int count = K <= 10 ? 20 : (K == 100 ? 3 : 1);
    int r = K <= 10 ? reps : 1;
    char cls[64];
    snprintf(cls, sizeof cls, "stack K=%d", K);
    bench_class(cls, gen_stack, K, count, r, WHAM_LCP_BACKEND_AUTO, quick ? 200 : 1600);
    snprintf(cls, sizeof cls, "chain K=%d", K);
    bench_class(cls, gen_chain, K, count, r, WHAM_LCP_BACKEND_AUTO, quick ? 200 : 1600);
    if (K >= 10 && K <= 100) {
      snprintf(cls, sizeof cls, "stack K=%d dense", K);
      if (K == 10) bench_class(cls, gen_stack, K, count, r, WHAM_LCP_BACKEND_DENSE, 0);
      snprintf(cls, sizeof cls, "stack K=%d sparse", K);
      bench_class(cls, gen_stack, K, count, r, WHAM_LCP_BACKEND_SPARSE, 0);
    }
  }
  bench_siconos_files(reps);
  bench_mlcp_files(reps);
  if (fc2d) bench_fc2d(fc2d, quick ? 100 : 3000);
  return 0;
}
