/* lcp_check.h: the tests' own check of an LCP answer, sharing no code with
 * the solver (test_lcp, test_traj). */
#ifndef WHAM_TESTS_LCP_CHECK_H
#define WHAM_TESTS_LCP_CHECK_H

#include <math.h>
#include <stddef.h>

/* Worst violation of z >= 0, w >= 0, z.w = 0, w = M z + q (equality rows:
 * |w| itself), relative to 1 + |q| + |M||z| of the row. Dense row-major M. */
static inline double check_answer(int n, int nf, const double *M, const double *q, const double *z) {
  int N = n + nf;
  double worst = 0;
  for (int i = 0; i < N; i++) {
    long double w = q[i], a = fabs(q[i]);
    for (int j = 0; j < N; j++) {
      w += (long double)M[(size_t)i * N + j] * z[j];
      a += fabsl((long double)M[(size_t)i * N + j] * z[j]);
    }
    double s = 1.0 + (double)a;
    double v;
    if (i < nf) {
      v = fabs((double)w) / s;
    } else {
      double zi = z[i], wi = (double)w;
      v = fmax(fmax(-zi, -wi) / s, fabs(zi * wi) / (s * (1.0 + fabs(zi))));
      v = fmax(v, fmin(fabs(zi), fabs(wi)) / s);
    }
    if (!(v <= worst)) worst = v;
  }
  return worst;
}

#endif
