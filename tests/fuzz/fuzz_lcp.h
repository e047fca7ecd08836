/* The body of the two LCP reader fuzz targets (fuzz_lcp_text.c,
 * fuzz_lcp_siconos.c): FUZZ_LCP_NAME, the name the bytes are parsed under,
 * selects the format. Whatever the input, the reader must return a status
 * with a terminated message and no set on failure; a set it returns must
 * hold problems of the sizes it claims with consistent storage, and every
 * problem of up to FUZZ_LCP_MAX_N rows is solved with a small pivot limit by
 * both back ends, cold and warm-started from the first answer: each solve
 * returns one of the outcomes, and an answer called solved is checked row
 * by row against M z + q. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "wham/lcp.h"

#define FUZZ_LCP_MAX_N 48      /* larger problems are read but not solved */
#define FUZZ_LCP_MAX_PIVOTS 200

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* (M z)_i and sum_j |M_ij z_j| for every row. */
static void fuzz_lcp_mz(const wham_lcp *p, const double *z, double *mz, double *amz) {
  int N = p->n + p->nfree;
  for (int i = 0; i < N; i++) mz[i] = amz[i] = 0.0;
  if (p->M) {
    for (int i = 0; i < N; i++)
      for (int j = 0; j < N; j++) {
        mz[i] += p->M[(size_t)i * N + j] * z[j];
        amz[i] += fabs(p->M[(size_t)i * N + j] * z[j]);
      }
  } else {
    for (int j = 0; j < N; j++)
      for (int t = p->Mp[j]; t < p->Mp[j + 1]; t++) {
        mz[p->Mi[t]] += p->Mx[t] * z[j];
        amz[p->Mi[t]] += fabs(p->Mx[t] * z[j]);
      }
  }
}

static void fuzz_lcp_check_answer(const wham_lcp *p, const double *z) {
  int N = p->n + p->nfree;
  double mz[FUZZ_LCP_MAX_N], amz[FUZZ_LCP_MAX_N];
  for (int i = 0; i < N; i++)
    if (!isfinite(z[i])) abort();
  fuzz_lcp_mz(p, z, mz, amz);
  for (int i = 0; i < N; i++) {
    double w = mz[i] + p->q[i];
    double scale = 1.0 + fabs(p->q[i]) + amz[i];
    /* the solver accepts at 1e-9 of the same scale; allow for rounding */
    double tol = 1e-7 * scale;
    if (i < p->nfree) {
      if (!(fabs(w) <= tol)) abort();
    } else {
      if (!(z[i] >= -tol) || !(w >= -tol) || !(fabs(fmin(z[i], w)) <= tol)) abort();
    }
  }
}

static void fuzz_lcp_solve(wham_lcp_workspace *ws, const wham_lcp *p, wham_lcp_backend backend) {
  wham_lcp_options o = wham_lcp_options_default();
  o.max_pivots = FUZZ_LCP_MAX_PIVOTS;
  o.backend = backend;
  double z[FUZZ_LCP_MAX_N], w[FUZZ_LCP_MAX_N];
  int basis[FUZZ_LCP_MAX_N];
  for (int pass = 0; pass < 2; pass++) {
    wham_lcp_report rep;
    wham_status st = wham_lcp_solve(ws, p, &o, pass ? basis : NULL, z, w, pass ? NULL : basis, &rep);
    if (st != WHAM_OK) abort();
    if ((int)rep.outcome < WHAM_LCP_SOLVED || (int)rep.outcome > WHAM_LCP_BAD_INPUT) abort();
    if (rep.pivots < 0) abort();
    if (rep.outcome == WHAM_LCP_SOLVED) {
      fuzz_lcp_check_answer(p, z);
    } else if (pass == 0) {
      return; /* no basis to warm-start from */
    }
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static wham_lcp_workspace *ws;
  if (!ws) ws = wham_lcp_workspace_create(FUZZ_LCP_MAX_N);
  if (!ws) abort();
  wham_lcp_set *s = (wham_lcp_set *)&s;
  char err[256];
  wham_status st = wham_lcp_set_parse((const char *)data, size, FUZZ_LCP_NAME, &s, err, (int)sizeof err);
  if (st != WHAM_OK) {
    if (st != WHAM_ERR_PARSE && st != WHAM_ERR_NO_MEMORY) abort();
    if (s != NULL) abort();
    if (memchr(err, '\0', sizeof err) == NULL) abort();
    if (st == WHAM_ERR_PARSE && strncmp(err, FUZZ_LCP_NAME ":", strlen(FUZZ_LCP_NAME) + 1) != 0) abort();
    return 0;
  }
  int count = wham_lcp_set_count(s);
  if (count < 1 || wham_lcp_set_get(s, count) != NULL || wham_lcp_set_get(s, -1) != NULL) abort();
  for (int k = 0; k < count; k++) {
    const wham_lcp *p = wham_lcp_set_get(s, k);
    const char *name = wham_lcp_set_name(s, k);
    if (!p || !name) abort();
    int N = p->n + p->nfree;
    if (p->n < 0 || p->nfree < 0 || !p->q || (!p->M) == (!p->Mp)) abort();
    if (p->Mp) {
      /* compressed columns: pointers non-decreasing, rows in range */
      if (p->Mp[0] != 0 || !p->Mi || !p->Mx) abort();
      for (int j = 0; j < N; j++) {
        if (p->Mp[j + 1] < p->Mp[j]) abort();
        for (int t = p->Mp[j]; t < p->Mp[j + 1]; t++)
          if (p->Mi[t] < 0 || p->Mi[t] >= N) abort();
      }
    }
    if (N > FUZZ_LCP_MAX_N) continue;
    (void)wham_lcp_residual(p, p->q); /* any vector of the right size */
    fuzz_lcp_solve(ws, p, WHAM_LCP_BACKEND_DENSE);
    fuzz_lcp_solve(ws, p, WHAM_LCP_BACKEND_SPARSE);
  }
  wham_lcp_set_destroy(s);
  return 0;
}
