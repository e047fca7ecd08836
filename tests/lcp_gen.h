/* lcp_gen.h: generators of Stewart-Trinkle frictional contact LCPs, shared
 * by the LCP tests and the LCP benchmark.
 *
 * Planar rigid boxes (3 velocities each) touch the ground, walls or each
 * other at point contacts; each contact has a normal impulse p_n, two
 * friction impulses p_f (along +t and -t) and a sliding-speed multiplier
 * sigma, so c contacts give n = 4c rows ordered [p_n (c), p_f (2c), sigma (c)]:
 *
 *     M = [Wn' Mi Wn  Wn' Mi Wf  0 ]      q = [Wn' (v + h Mi f) + phi / h]
 *         [Wf' Mi Wn  Wf' Mi Wf  E ]          [Wf' (v + h Mi f)          ]
 *         [U          -E'        0 ]          [0                         ]
 *
 * with Mi the inverse mass matrix, U = diag(mu) and E the block of ones
 * joining each contact's two friction directions. M is copositive-plus. */
#ifndef WHAM_TEST_LCP_GEN_H
#define WHAM_TEST_LCP_GEN_H

#include <stdint.h>

typedef struct lcpgen_problem {
  int n;          /* rows */
  int nnz;        /* nonzeros of M */
  int *Mp, *Mi;   /* M in compressed columns */
  double *Mx;
  double *q;
  int contacts;
  int bodies;
} lcpgen_problem;

/* One box in 4 or 5 contacts with fixed edges (ground, walls, a finger),
 * random geometry, velocity, push, gaps in [-1e-4, 1e-4] m (bottom) or
 * [-2e-5, 2e-4] m (sides, top) and mu in [0, 1]. */
int lcpgen_polygon(uint64_t seed, int ncontacts, lcpgen_problem *out);

/* A mixed LCP in the velocity form of eq. (13), row-major (nf + n)^2 M
 * and q; the caller frees it with lcpgen_mlcp_free. */
typedef struct lcpgen_mlcp {
  int nf, n;
  double *M, *q;
} lcpgen_mlcp;

/* lcpgen_polygon's box and contacts as an MLCP whose free variables are the
 * velocity after the step v+ (3) and the multipliers of a slider closing a
 * loop through the world (a point of the box may not move along a
 * direction s: G v+ = 0), the loop written `copies` times, every other
 * copy going round the other way (-G v+ = 0) and every copy but the first
 * with the constant drift (0: the copies agree). Rows: momentum
 * Mass v+ - J' p - G' lambda = Mass v + h f, the loop rows, then
 * [p_n, p_f, sigma] as in lcpgen_polygon with w_n = Jn v+ + phi / h,
 * w_f = +-Jt v+ + sigma, w_sigma = mu p_n - p_f+ - p_f-. Returns 0, or -1
 * (bad arguments, no memory; out empty). */
int lcpgen_polygon_loop(uint64_t seed, int ncontacts, int copies, double drift, lcpgen_mlcp *out);

void lcpgen_mlcp_free(lcpgen_mlcp *p);

/* K boxes stacked between two walls, 4 contacts each (n = 16 K). */
int lcpgen_stack(uint64_t seed, int K, lcpgen_problem *out);

/* K boxes in a row on the ground pushed against a wall, 4 contacts each. */
int lcpgen_chain(uint64_t seed, int K, lcpgen_problem *out);

/* A box pushed along the ground on 4 contacts; the state advances with the
 * impulses of each step's solution. */
typedef struct lcpgen_slide {
  double v[3];    /* velocity (m/s, m/s, rad/s) */
  double push;    /* horizontal force, N */
  double mu;
  int step;
} lcpgen_slide;

void lcpgen_slide_init(lcpgen_slide *s, uint64_t seed);
int lcpgen_slide_problem(const lcpgen_slide *s, lcpgen_problem *out);
void lcpgen_slide_advance(lcpgen_slide *s, const double *z);

/* A 2-D frictional contact problem of Siconos numerics (an FC2D .dat file:
 * Delassus matrix W, q and mu per contact) as the Stewart-Trinkle LCP above
 * with W in place of the J' Mi J blocks (rows [p_n, p_f, sigma]). Returns 0,
 * or -1 when the file cannot be read or is malformed (out is then empty). */
int lcpgen_fc2d_read(const char *path, lcpgen_problem *out);

/* Dense row-major copy of M (n*n doubles, caller frees), or NULL. */
double *lcpgen_dense(const lcpgen_problem *p);

void lcpgen_free(lcpgen_problem *p);

#endif
