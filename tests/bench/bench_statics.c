/* Benchmark of the statics module: the median time of one applicable torque
 * range as Phase 2 needs it at every control step (both bounds tau_min and
 * tau_max, at mu_min and at mu_max, and their intersection, eq. 8), by the
 * closed form and by NLopt, of the 16-corner robust range, and of one
 * forward kinematics solve. One thread pinned to one core; printed beside
 * the anchor of issue 4 (under 20 us median). */
#define _GNU_SOURCE /* sched_setaffinity, sched_getcpu */
#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "wham/scene.h"
#include "wham/statics.h"

/* A box of half sizes 0.035 x 0.025 m on the palm line y = 0, the left
 * link's tip on its left side and the right link's tip on its right side. */
static void bench_problem(wham_statics_problem *p) {
  const double x0 = 0.004, a = 0.035, b = 0.025;
  const double r[4][2] = {{x0 - a, 0.0}, {x0 + a, 0.0}, {x0 - a, 0.018}, {x0 + a, 0.031}};
  const double nrm[4][2] = {{0, 1}, {0, 1}, {1, 0}, {-1, 0}};
  const int body[4] = {-1, -1, WHAM_LEFT, WHAM_RIGHT};
  const double joint[2][2] = {{-0.1, 0.0}, {0.1, 0.0}};
  double Gn[12], Gt[12], Jn[8], Jt[8];
  for (int i = 0; i < 4; i++) {
    double nx = nrm[i][0], ny = nrm[i][1], tx = -ny, ty = nx;
    double cx = r[i][0] - x0, cy = r[i][1] - b;
    Gn[i] = nx, Gn[4 + i] = ny, Gn[8 + i] = cx * ny - cy * nx;
    Gt[i] = tx, Gt[4 + i] = ty, Gt[8 + i] = cx * ty - cy * tx;
    for (int f = 0; f < 2; f++) {
      double px = r[i][0] - joint[f][0], py = r[i][1] - joint[f][1];
      Jn[i * 2 + f] = body[i] == f ? px * ny - py * nx : 0.0;
      Jt[i * 2 + f] = body[i] == f ? px * ty - py * tx : 0.0;
    }
  }
  const double g = 9.81 * cos(15.0 * 3.14159265358979323846 / 180.0);
  double gO[3] = {0.0, -0.353 * g, 0.0}, gh[2] = {-0.12 * g * 0.04, 0.12 * g * 0.04};
  if (wham_statics_problem_init(p, 4, Gn, Gt, Jn, Jt, gO, gh, WHAM_LEFT, 7.0, 0.001) != WHAM_OK) {
    fprintf(stderr, "bench_statics: bad problem\n");
    exit(1);
  }
  wham_statics_fk_result fk;
  if (wham_statics_fk(p, -0.5, NULL, &fk) != WHAM_OK) {
    fprintf(stderr, "bench_statics: singular configuration\n");
    exit(1);
  }
  for (int i = 0; i < 4; i++) p->xi[i] = fk.xi[i];
}

static double now_us(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* median and 90th percentile of `samples` timings of `reps` calls each [us per call] */
static void time_ranges(const char *label, const wham_statics_problem *p, wham_statics_method m,
                        bool robust, int samples, int reps) {
  double *t = malloc(sizeof(double) * samples);
  if (!t) exit(1);
  wham_statics_bounds_report br;
  for (int s = 0; s < samples; s++) {
    double t0 = now_us();
    for (int k = 0; k < reps; k++)
      if (wham_statics_friction_ranges(p, 0.0, 0.1, m, robust, NULL, &br) != WHAM_OK) {
        fprintf(stderr, "bench_statics: %s failed\n", label);
        exit(1);
      }
    t[s] = (now_us() - t0) / reps;
  }
  qsort(t, samples, sizeof(double), cmp_double);
  printf("%-34s median %8.2f us  p90 %8.2f us  (%d samples x %d calls)  "
         "T(mu~) = [%.6f, %.6f] N m\n",
         label, t[samples / 2], t[(samples * 9) / 10], samples, reps, br.intersection.lo,
         br.intersection.hi);
  free(t);
}

static void time_fk(const wham_statics_problem *p, int samples, int reps) {
  double *t = malloc(sizeof(double) * samples);
  if (!t) exit(1);
  wham_statics_fk_result fk;
  for (int s = 0; s < samples; s++) {
    double t0 = now_us();
    for (int k = 0; k < reps; k++)
      if (wham_statics_fk(p, -0.5, NULL, &fk) != WHAM_OK) exit(1);
    t[s] = (now_us() - t0) / reps;
  }
  qsort(t, samples, sizeof(double), cmp_double);
  printf("%-34s median %8.2f us  p90 %8.2f us  (%d samples x %d calls)\n", "forward kinematics (eq. 4, 2)",
         t[samples / 2], t[(samples * 9) / 10], samples, reps);
  free(t);
}

int main(void) {
  cpu_set_t one;
  CPU_ZERO(&one);
  int cpu = sched_getcpu();
  CPU_SET(cpu >= 0 ? cpu : 0, &one);
  if (sched_setaffinity(0, sizeof one, &one) != 0) fprintf(stderr, "bench_statics: not pinned\n");
  wham_statics_problem p;
  bench_problem(&p);
  printf("statics: one torque range = tau_min and tau_max at mu_min = 0 and mu_max = 0.1, "
         "and their intersection (eq. 8); anchor: under 20 us median\n");
  time_ranges("closed form", &p, WHAM_STATICS_CLOSED_FORM, false, 2001, 20);
  time_ranges("NLopt (SLSQP)", &p, WHAM_STATICS_NLOPT, false, 201, 2);
  time_ranges("closed form + robust (16 corners)", &p, WHAM_STATICS_CLOSED_FORM, true, 501, 5);
  time_fk(&p, 2001, 20);
  return 0;
}
