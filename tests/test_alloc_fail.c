/* Allocation failure, in the style of SuiteSparse KLU's tests: every
 * create/load path of the library is run again and again with the k-th
 * allocation failing, k = 0, 1, 2, ..., until a run makes no allocation
 * fail. Each run must come back with a status (no crash), and when the
 * failure is reported, with WHAM_ERR_NO_MEMORY; a run that absorbed the
 * failure (a fallback) must still give the answer of the run without
 * failures. After every run the allocator counts that every block it gave
 * out was given back (and the sanitizer build checks the same with LSan).
 *
 * The test's allocator is installed as the wham allocator (wham/alloc.h) and
 * also as SuiteSparse's (SuiteSparse_config), so that the walk reaches the
 * allocations KLU makes inside the sparse LCP back end. It does not reach
 * NLopt's (malloc inside nlopt_create and nlopt_optimize) or Eigen's
 * (operator new inside linalg.cpp, which turns std::bad_alloc into
 * WHAM_ERR_NO_MEMORY).
 *
 * Each path prints how many allocations it walked. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <SuiteSparse_config.h>

#include "lcp_gen.h"
#include "wham/alloc.h"
#include "wham/dynamics.h"
#include "wham/lcp.h"
#include "wham/plan.h"
#include "wham/scene.h"
#include "wham/sim.h"
#include "wham/traj.h"

/* ---- the failing, counting allocator ---- */

static long countdown = -1; /* the allocation that sees 0 fails; -1: none fails */
static long n_failed;       /* allocations failed on purpose */
static long n_calls;        /* allocation calls seen */
static long live;           /* blocks given out and not given back */
static int in_klu;          /* 1 while SuiteSparse's hooks call the allocator */
static int failed_in_klu;   /* the last failure was one of KLU's */

static int fail_now(void) {
  n_calls++;
  if (countdown < 0) return 0;
  if (countdown-- > 0) return 0;
  n_failed++;
  failed_in_klu = in_klu;
  return 1;
}
static void *t_malloc(size_t n) {
  if (fail_now()) return NULL;
  void *p = malloc(n);
  if (p) live++;
  return p;
}
static void *t_calloc(size_t n, size_t m) {
  if (fail_now()) return NULL;
  void *p = calloc(n, m);
  if (p) live++;
  return p;
}
static void *t_realloc(void *p, size_t n) {
  if (fail_now()) return NULL;
  void *q = realloc(p, n);
  if (q && !p) live++;
  return q;
}
static void t_free(void *p) {
  if (p) live--;
  free(p);
}

static const wham_allocator test_allocator = {t_malloc, t_calloc, t_realloc, t_free};

/* SuiteSparse's hooks: the same allocator, with KLU's calls counted apart */
static long n_klu_calls;
static void *s_malloc(size_t n) {
  n_klu_calls++;
  in_klu = 1;
  void *q = t_malloc(n);
  in_klu = 0;
  return q;
}
static void *s_calloc(size_t n, size_t m) {
  n_klu_calls++;
  in_klu = 1;
  void *q = t_calloc(n, m);
  in_klu = 0;
  return q;
}
static void *s_realloc(void *p, size_t n) {
  n_klu_calls++;
  in_klu = 1;
  void *q = t_realloc(p, n);
  in_klu = 0;
  return q;
}

static void install(void) {
  wham_set_allocator(&test_allocator);
  SuiteSparse_config.malloc_func = s_malloc;
  SuiteSparse_config.calloc_func = s_calloc;
  SuiteSparse_config.realloc_func = s_realloc;
  SuiteSparse_config.free_func = t_free;
}
static void uninstall(void) {
  wham_set_allocator(NULL);
  SuiteSparse_config.malloc_func = malloc;
  SuiteSparse_config.calloc_func = calloc;
  SuiteSparse_config.realloc_func = realloc;
  SuiteSparse_config.free_func = free;
}

/* A path runs one create/load ... destroy sequence under the test
 * allocator and returns its status. When it returns WHAM_OK it also says,
 * through *same, whether its answer equals the reference answer (the one
 * of the run without failures, which it records on its first call). */
typedef wham_status (*path_fn)(void *ctx, int *same);

/* Walk a path: run it with allocation k failing for k = 0, 1, ... until
 * no allocation fails. Returns the number of allocations walked (the
 * allocation calls of the run without failures). */
static long walk(const char *name, path_fn fn, void *ctx, wham_status expected) {
  long base = live;
  int same = 1;
  /* the reference run: nothing fails */
  countdown = -1;
  n_calls = n_klu_calls = 0;
  wham_status st = fn(ctx, &same);
  long calls = n_calls, klu_calls = n_klu_calls;
  ck_assert_msg(st == expected, "%s: %s without failures, expected %s", name, wham_status_str(st),
                wham_status_str(expected));
  ck_assert_msg(live == base, "%s: %ld blocks leaked without failures", name, live - base);
  long absorbed = 0;
  for (long k = 0;; k++) {
    ck_assert_msg(k <= calls + 1000, "%s: the walk does not end (%ld allocations in the reference run)", name,
                  calls);
    long before = n_failed;
    countdown = k;
    same = 1;
    st = fn(ctx, &same);
    countdown = -1;
    ck_assert_msg(live == base, "%s: %ld blocks leaked with allocation %ld failing (%s)", name, live - base, k,
                  wham_status_str(st));
    if (n_failed == before) { /* nothing failed: the walk is over */
      ck_assert_msg(st == expected && same, "%s: %s after %ld allocations", name, wham_status_str(st), k);
      printf("alloc walk %-28s %5ld allocations walked (%ld in KLU), %ld failures absorbed, 0 leaks\n", name, k,
             klu_calls, absorbed);
      fflush(stdout);
      return k;
    }
    if (st == WHAM_OK || st == expected) {
      /* the failure was absorbed: the answer must be the reference one */
      ck_assert_msg(same, "%s: allocation %ld failed, %s returned with a different answer", name, k,
                    wham_status_str(st));
      /* only KLU absorbs a failure (its final shrink of the LU storage) */
      ck_assert_msg(failed_in_klu, "%s: allocation %ld, not KLU's, failed and was absorbed", name, k);
      absorbed++;
      if (getenv("WHAM_ALLOC_WALK_VERBOSE")) printf("  %s: allocation %ld failed and was absorbed\n", name, k);
    } else {
      ck_assert_msg(st == WHAM_ERR_NO_MEMORY, "%s: allocation %ld failed, got %s", name, k,
                    wham_status_str(st));
    }
  }
}

static wham_scene load_scene(const char *path) {
  wham_scene s;
  wham_error e;
  ck_assert_msg(wham_scene_load(path, &s, &e) == WHAM_OK, "%s:%d: %s", e.file, e.line, e.message);
  return s;
}

/* ---- scenes ---- */

static wham_status path_scene_load(void *ctx, int *same) {
  static wham_scene ref;
  static int have_ref;
  wham_scene s;
  wham_error e;
  wham_status st = wham_scene_load((const char *)ctx, &s, &e);
  if (st == WHAM_ERR_NO_MEMORY) {
    const unsigned char *b = (const unsigned char *)&s;
    for (size_t i = 0; i < sizeof s; i++)
      if (b[i]) return WHAM_ERR_INVALID_ARG; /* not zeroed: reported as a wrong status */
    if (!strstr(e.message, "out of memory")) return WHAM_ERR_INVALID_ARG;
  }
  if (st == WHAM_OK) {
    if (!have_ref) {
      ref = s;
      have_ref = 1;
    }
    *same = memcmp(&ref, &s, sizeof s) == 0;
  }
  return st;
}

START_TEST(scene_load) {
  install();
  long k = walk("scene load (paper_hexagon)", path_scene_load, WHAM_SCENES "/paper_hexagon.yaml", WHAM_OK);
  ck_assert_int_gt(k, 10);
  walk("scene load (a bad scene)", path_scene_load, WHAM_TEST_DATA "/scenes/bad_clockwise_polygon.yaml",
       WHAM_ERR_INVALID_SCENE);
  uninstall();
}
END_TEST

/* ---- LCP ---- */

typedef struct lcp_ctx {
  wham_lcp lcp;
  int n_max;
  wham_lcp_backend backend;
  int warm;         /* solve twice, the second time warm-started from the first */
  double z_ref[4096];
  int have_ref;
} lcp_ctx;

/* max_i |min(z_i, (M z + q)_i)|, computed here without the library */
static double residual(const wham_lcp *p, const double *z) {
  int N = p->n + p->nfree;
  double res = 0;
  for (int i = 0; i < N; i++) {
    double w = p->q[i];
    for (int j = 0; j < N; j++) {
      if (p->M) {
        w += p->M[(size_t)i * N + j] * z[j];
      } else {
        for (int k = p->Mp[j]; k < p->Mp[j + 1]; k++)
          if (p->Mi[k] == i) w += p->Mx[k] * z[j];
      }
    }
    double r = i < p->nfree ? fabs(w) : fabs(fmin(z[i], w));
    if (!(r <= res)) res = r;
  }
  return res;
}

static wham_status path_lcp(void *vctx, int *same) {
  lcp_ctx *c = vctx;
  int N = c->lcp.n + c->lcp.nfree;
  wham_lcp_workspace *ws = wham_lcp_workspace_create(c->n_max);
  if (!ws) return WHAM_ERR_NO_MEMORY;
  wham_lcp_options o = wham_lcp_options_default();
  o.backend = c->backend;
  double *z = malloc(sizeof *z * (size_t)N);
  int *basis = malloc(sizeof *basis * (size_t)(c->lcp.n > 0 ? c->lcp.n : 1));
  wham_lcp_report rep;
  wham_status st = wham_lcp_solve(ws, &c->lcp, &o, NULL, z, NULL, basis, &rep);
  if (st == WHAM_OK && c->warm && rep.outcome == WHAM_LCP_SOLVED)
    st = wham_lcp_solve(ws, &c->lcp, &o, basis, z, NULL, basis, &rep);
  if (st == WHAM_OK) {
    if (rep.outcome != WHAM_LCP_SOLVED) {
      *same = 0;
    } else if (!c->have_ref) {
      memcpy(c->z_ref, z, sizeof *z * (size_t)N);
      c->have_ref = 1;
    } else {
      /* another basis may be reached after a fallback: check the answer */
      *same = residual(&c->lcp, z) <= 1e-8;
    }
  }
  free(z);
  free(basis);
  wham_lcp_workspace_destroy(ws);
  return st;
}

START_TEST(lcp_dense) {
  lcpgen_problem g;
  ck_assert_int_eq(lcpgen_polygon(3, 4, &g), 0);
  double *M = lcpgen_dense(&g);
  static lcp_ctx c;
  memset(&c, 0, sizeof c);
  c.lcp = (wham_lcp){.n = g.n, .nfree = 0, .M = M, .q = g.q};
  c.n_max = g.n;
  c.backend = WHAM_LCP_BACKEND_DENSE;
  c.warm = 1;
  install();
  long k = walk("LCP dense n=16", path_lcp, &c, WHAM_OK);
  ck_assert_int_ge(k, 20); /* the workspace's buffers, one by one */
  uninstall();
  free(M);
  lcpgen_free(&g);
}
END_TEST

START_TEST(lcp_sparse) {
  lcpgen_problem g;
  ck_assert_int_eq(lcpgen_chain(5, 10, &g), 0);
  static lcp_ctx c;
  memset(&c, 0, sizeof c);
  c.lcp = (wham_lcp){.n = g.n, .nfree = 0, .Mp = g.Mp, .Mi = g.Mi, .Mx = g.Mx, .q = g.q};
  c.n_max = g.n;
  c.backend = WHAM_LCP_BACKEND_SPARSE;
  c.warm = 1;
  install();
  long k = walk("LCP sparse n=160 (KLU)", path_lcp, &c, WHAM_OK);
  ck_assert_int_gt(k, 40); /* the workspace, the basis and eta arrays and KLU's own */
  /* the same problem given densely to the sparse back end (compressed inside) */
  double *M = lcpgen_dense(&g);
  c.lcp = (wham_lcp){.n = g.n, .nfree = 0, .M = M, .q = g.q};
  c.have_ref = 0;
  walk("LCP dense input, sparse", path_lcp, &c, WHAM_OK);
  uninstall();
  free(M);
  lcpgen_free(&g);
}
END_TEST

static wham_status path_lcp_read(void *ctx, int *same) {
  wham_lcp_set *set = NULL;
  char err[256];
  wham_status st = wham_lcp_set_read((const char *)ctx, &set, err, sizeof err);
  if (st != WHAM_OK) {
    if (set) return WHAM_ERR_INVALID_ARG; /* *out must be NULL on failure */
    return st;
  }
  /* the answer: the count and a checksum of every problem */
  static char ref_path[512];
  static double ref_sum;
  static int ref_count;
  double sum = 0;
  int cnt = wham_lcp_set_count(set);
  for (int i = 0; i < cnt; i++) {
    const wham_lcp *p = wham_lcp_set_get(set, i);
    int N = p->n + p->nfree;
    for (int j = 0; j < N; j++) sum += (j + 1) * p->q[j];
    if (p->M)
      for (long j = 0; j < (long)N * N; j++) sum += (double)(j % 7 + 1) * p->M[j];
    else
      for (int j = 0; j < p->Mp[N]; j++) sum += (p->Mi[j] + 1) * p->Mx[j];
    sum += (double)strlen(wham_lcp_set_name(set, i));
  }
  wham_lcp_set_destroy(set);
  if (strcmp(ref_path, (const char *)ctx) != 0) {
    snprintf(ref_path, sizeof ref_path, "%s", (const char *)ctx);
    ref_sum = sum;
    ref_count = cnt;
  }
  *same = cnt == ref_count && sum == ref_sum;
  return st;
}

START_TEST(lcp_read) {
  install();
  ck_assert_int_gt(walk("LCP file, text format", path_lcp_read, WHAM_TEST_DATA "/lcp/text_sample.lcp", WHAM_OK), 3);
  ck_assert_int_gt(walk("LCP file, Siconos .dat", path_lcp_read, WHAM_TEST_DATA "/lcp/lcp_CPS_1.dat", WHAM_OK), 1);
  walk("LCP file, Siconos sparse", path_lcp_read, WHAM_TEST_DATA "/lcp/lcp_deudeu_block.dat", WHAM_OK);
  ck_assert_int_gt(walk("MLCP file, Siconos .dat", path_lcp_read, WHAM_TEST_DATA "/mlcp/diodeBridge_mlcp.dat", WHAM_OK), 1);
  uninstall();
}
END_TEST

/* A mixed LCP whose free block is singular (the diode bridge), on the
 * sparse back end: its start basis with some z basic is factored by KLU. */
START_TEST(mlcp_singular_free_block) {
  wham_lcp_set *set;
  char err[256];
  ck_assert_msg(wham_lcp_set_read(WHAM_TEST_DATA "/mlcp/diodeBridge_mlcp.dat", &set, err, sizeof err) == WHAM_OK, "%s",
                err);
  const wham_lcp *p = wham_lcp_set_get(set, 0);
  int N = p->n + p->nfree;
  int *Mp = malloc(sizeof *Mp * (size_t)(N + 1)), *Mi = malloc(sizeof *Mi * (size_t)(N * N));
  double *Mx = malloc(sizeof *Mx * (size_t)(N * N));
  int k = 0;
  for (int j = 0; j < N; j++) {
    Mp[j] = k;
    for (int i = 0; i < N; i++)
      if (p->M[i * N + j] != 0.0) {
        Mi[k] = i;
        Mx[k++] = p->M[i * N + j];
      }
  }
  Mp[N] = k;
  static lcp_ctx c;
  memset(&c, 0, sizeof c);
  c.lcp = (wham_lcp){.n = p->n, .nfree = p->nfree, .Mp = Mp, .Mi = Mi, .Mx = Mx, .q = p->q};
  c.n_max = N;
  c.backend = WHAM_LCP_BACKEND_SPARSE;
  c.warm = 1;
  install();
  ck_assert_int_gt(walk("MLCP sparse, singular free block", path_lcp, &c, WHAM_OK), 5);
  uninstall();
  free(Mp);
  free(Mi);
  free(Mx);
  wham_lcp_set_destroy(set);
}
END_TEST

/* A mixed LCP with an equality row that is the sum of two others: the
 * solve that ends singular, then the reduced problem's (wham_lcp_solve's
 * redundant-row path), dense and sparse, cold then warm. */
START_TEST(mlcp_redundant_rows) {
  wham_lcp_set *set;
  char err[256];
  ck_assert_msg(wham_lcp_set_read(WHAM_TEST_DATA "/mlcp/handmade_redundant_row.dat", &set, err, sizeof err) == WHAM_OK,
                "%s", err);
  const wham_lcp *p = wham_lcp_set_get(set, 0);
  static lcp_ctx c;
  memset(&c, 0, sizeof c);
  c.lcp = *p;
  c.n_max = p->n + p->nfree;
  c.backend = WHAM_LCP_BACKEND_DENSE;
  c.warm = 1;
  install();
  ck_assert_int_gt(walk("MLCP dense, redundant row", path_lcp, &c, WHAM_OK), 20);
  c.backend = WHAM_LCP_BACKEND_SPARSE;
  c.have_ref = 0;
  ck_assert_int_gt(walk("MLCP sparse, redundant row", path_lcp, &c, WHAM_OK), 20);
  uninstall();
  wham_lcp_set_destroy(set);
}
END_TEST

/* ---- dynamics ---- */

typedef struct dyn_ctx {
  wham_scene s;
  wham_contact c[WHAM_MAX_CONTACTS];
  int n;
  wham_dyn_result ref;
  int have_ref;
} dyn_ctx;

static wham_status path_dyn(void *vctx, int *same) {
  dyn_ctx *c = vctx;
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  if (!ws) return WHAM_ERR_NO_MEMORY;
  double mu[WHAM_DYN_MAX_CONTACTS];
  for (int i = 0; i < c->n; i++) mu[i] = 0.05;
  wham_dyn_problem p = {.scene = &c->s, .q = wham_scene_initial_config(&c->s), .contacts = c->c, .n = c->n,
                        .mu = mu, .torque_finger = WHAM_RIGHT, .h = 1e-3, .tau_T = 1.0};
  p.theta_dot[WHAM_LEFT] = 0.3;
  wham_dyn_options o = wham_dyn_options_default();
  wham_dyn_result r;
  wham_status st = wham_dyn_step(ws, &p, &o, NULL, &r);
  wham_dyn_workspace_destroy(ws);
  if (st == WHAM_OK) {
    if (!c->have_ref) {
      c->ref = r;
      c->have_ref = 1;
    }
    *same = memcmp(c->ref.x_dot, r.x_dot, sizeof r.x_dot) == 0;
  }
  return st;
}

START_TEST(dynamics) {
  static dyn_ctx c;
  memset(&c, 0, sizeof c);
  c.s = load_scene(WHAM_SCENES "/paper_hexagon.yaml");
  wham_config q = wham_scene_initial_config(&c.s);
  wham_contact_options co = wham_contact_options_default();
  co.margin = 1e-6;
  ck_assert_int_eq(wham_contacts_find(&c.s, &q, &co, c.c, WHAM_MAX_CONTACTS, &c.n), WHAM_OK);
  ck_assert_int_eq(c.n, 4);
  install();
  ck_assert_int_gt(walk("dynamics workspace + step", path_dyn, &c, WHAM_OK), 10);
  uninstall();
}
END_TEST

/* ---- the plant ---- */

typedef struct sim_ctx {
  wham_scene s;
  uint64_t ref_hash;
  int have_ref;
} sim_ctx;

static wham_status path_sim(void *vctx, int *same) {
  sim_ctx *c = vctx;
  wham_status st = WHAM_ERR_SOLVER;
  wham_sim *sim = wham_sim_create(&c->s, NULL, &st);
  if (!sim) return st;
  double th[2] = {c->s.finger[0].angle, c->s.finger[1].angle}, tau[2];
  wham_scene_gravity_torques(&c->s, th, tau);
  tau[0] -= 0.5;
  for (int i = 0; i < 200 && st == WHAM_OK; i++) st = wham_sim_step(sim, tau);
  uint64_t h = wham_sim_state_hash(sim);
  wham_sim_destroy(sim);
  if (st == WHAM_OK) {
    if (!c->have_ref) {
      c->ref_hash = h;
      c->have_ref = 1;
    }
    *same = h == c->ref_hash;
  }
  return st;
}

START_TEST(sim) {
  static sim_ctx c;
  memset(&c, 0, sizeof c);
  c.s = load_scene(WHAM_SCENES "/paper_hexagon.yaml");
  install();
  ck_assert_int_gt(walk("plant create + 200 steps", path_sim, &c, WHAM_OK), 10);
  uninstall();
}
END_TEST

/* ---- Phase 1 ---- */

typedef struct plan_ctx {
  wham_scene s;
  wham_plan_report ref;
  int have_ref;
} plan_ctx;

static wham_status path_plan(void *vctx, int *same) {
  plan_ctx *c = vctx;
  wham_planner *p = NULL;
  wham_status st = wham_planner_create(&c->s, NULL, &p);
  if (st != WHAM_OK) return p ? WHAM_ERR_INVALID_ARG : st;
  wham_plan_report rep;
  st = wham_planner_run(p, &rep);
  if (st == WHAM_OK) {
    if (!c->have_ref) {
      c->ref = rep;
      c->have_ref = 1;
    }
    *same = rep.outcome == c->ref.outcome && rep.subgoals == c->ref.subgoals &&
            rep.path_length == c->ref.path_length && rep.steps == c->ref.steps;
  }
  wham_planner_destroy(p);
  return st;
}

START_TEST(plan) {
  static plan_ctx c;
  memset(&c, 0, sizeof c);
  c.s = load_scene(WHAM_SCENES "/paper_hexagon.yaml");
  install();
  ck_assert_int_gt(walk("planner create + run", path_plan, &c, WHAM_OK), 3);
  ck_assert_int_eq(c.ref.outcome, WHAM_PLAN_FOUND);
  /* a network of more than 64 subgoals: the arrays grow on the way */
  memset(&c, 0, sizeof c);
  uninstall();
  c.s = load_scene(WHAM_TEST_DATA "/plan/hexagon_wide.yaml");
  install();
  ck_assert_int_gt(walk("planner, a larger network", path_plan, &c, WHAM_OK), 5);
  ck_assert_int_gt(c.ref.subgoals, 64);
  uninstall();
}
END_TEST

/* ---- Phase 2 ---- */

typedef struct traj_ctx {
  wham_scene s;
  wham_planner *planner;
  wham_traj *traj; /* for the execution path */
  wham_traj_options opt;
  wham_traj_report ref;
  double ref_tau_sum;
  wham_traj_exec_report ref_exec;
  int have_ref, have_exec_ref;
} traj_ctx;

static wham_status path_traj(void *vctx, int *same) {
  traj_ctx *c = vctx;
  wham_traj *tr = NULL;
  wham_traj_report rep;
  wham_status st = wham_traj_generate_from_planner(&c->s, c->planner, &c->opt, &tr, &rep);
  if (st != WHAM_OK) return tr ? WHAM_ERR_INVALID_ARG : st;
  double sum = 0;
  for (int i = 0; i < wham_traj_sample_count(tr); i++) sum += wham_traj_sample_at(tr, i)->tau_t;
  if (!c->have_ref) {
    c->ref = rep;
    c->ref_tau_sum = sum;
    c->have_ref = 1;
  }
  *same = rep.outcome == c->ref.outcome && rep.n_samples == c->ref.n_samples &&
          rep.n_intervals == c->ref.n_intervals && sum == c->ref_tau_sum;
  wham_traj_destroy(tr);
  return st;
}

static wham_status path_exec(void *vctx, int *same) {
  traj_ctx *c = vctx;
  wham_traj_exec_report rep;
  wham_status st = wham_traj_execute(c->traj, &c->s, NULL, 0.1, NULL, NULL, &rep);
  if (st == WHAM_OK) {
    if (!c->have_exec_ref) {
      c->ref_exec = rep;
      c->have_exec_ref = 1;
    }
    *same = memcmp(&rep.final, &c->ref_exec.final, sizeof rep.final) == 0 && rep.steps == c->ref_exec.steps;
  }
  return st;
}

START_TEST(traj) {
  static traj_ctx c;
  memset(&c, 0, sizeof c);
  c.s = load_scene(WHAM_SCENES "/paper_hexagon.yaml");
  install();
  /* the planner is made under the test allocator, without failures, so
   * that it can be destroyed under it */
  ck_assert_int_eq(wham_planner_create(&c.s, NULL, &c.planner), WHAM_OK);
  wham_plan_report prep;
  ck_assert_int_eq(wham_planner_run(c.planner, &prep), WHAM_OK);
  ck_assert_int_eq(prep.outcome, WHAM_PLAN_FOUND);
  /* a coarser control step and fewer candidates keep the walk short (it
   * generates the trajectory once per allocation); the code paths, and so
   * the allocation sites, are those of the default options */
  c.opt = wham_traj_options_from_scene(&c.s);
  c.opt.dt = 0.02;
  c.opt.tau_scan = 4;
  c.opt.mu_samples = 2;
  c.opt.n_lead = 1;
  ck_assert_int_gt(walk("trajectory generation", path_traj, &c, WHAM_OK), 10);
  ck_assert_int_gt(c.ref.n_samples, 50);
  wham_traj_report rep;
  ck_assert_int_eq(wham_traj_generate_from_planner(&c.s, c.planner, &c.opt, &c.traj, &rep), WHAM_OK);
  ck_assert_ptr_nonnull(c.traj);
  ck_assert_int_gt(walk("trajectory execution", path_exec, &c, WHAM_OK), 10);
  ck_assert_int_gt(c.ref_exec.steps, 100);
  wham_traj_destroy(c.traj);
  wham_planner_destroy(c.planner);
  ck_assert_int_eq(live, 0);
  uninstall();
}
END_TEST

int main(void) {
  /* one case per path, so that CK_RUN_CASE=traj runs one walk */
  Suite *s = suite_create("alloc_fail");
  const struct {
    const char *name;
    const TTest *test;
  } cases[] = {{"scene", scene_load},
               {"lcp_dense", lcp_dense},
               {"lcp_sparse", lcp_sparse},
               {"lcp_read", lcp_read},
               {"mlcp_singular_free_block", mlcp_singular_free_block},
               {"mlcp_redundant_rows", mlcp_redundant_rows},
               {"dynamics", dynamics},
               {"sim", sim},
               {"plan", plan},
               {"traj", traj}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    TCase *tc = tcase_create(cases[i].name);
    tcase_set_timeout(tc, 1200);
    tcase_add_test(tc, cases[i].test);
    suite_add_tcase(s, tc);
  }
  SRunner *sr = srunner_create(s);
  srunner_set_fork_status(sr, CK_NOFORK);
  srunner_run_all(sr, CK_NORMAL);
  int nf = srunner_ntests_failed(sr);
  srunner_free(sr);
  return nf ? 1 : 0;
}
