/* bench_traj: the whole Phase 2 (wham_traj_generate) for the paper scene on
 * one core, median thread CPU time of several runs, beside the issue's
 * anchor (< 200 ms for about 2.5 s of motion at 1 ms control steps), and
 * the same with parts switched off to show where the time goes. */
#define _GNU_SOURCE /* sched_setaffinity */
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "wham/plan.h"
#include "wham/traj.h"

static double cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median_ms(const wham_scene *s, const wham_planner *p, const wham_traj_options *o, int runs,
                        wham_traj_report *rep) {
  double t[32];
  for (int k = 0; k < runs; k++) {
    wham_traj *tr = NULL;
    double t0 = cpu_s();
    if (wham_traj_generate_from_planner(s, p, o, &tr, rep) != WHAM_OK || !tr) {
      fprintf(stderr, "bench_traj: no trajectory\n");
      exit(1);
    }
    t[k] = 1e3 * (cpu_s() - t0);
    wham_traj_destroy(tr);
  }
  qsort(t, (size_t)runs, sizeof *t, cmp);
  return t[runs / 2];
}

int main(void) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(0, &set);
  int pinned = sched_setaffinity(0, sizeof set, &set) == 0;
  wham_scene s;
  wham_error e;
  if (wham_scene_load(WHAM_SCENES "/paper_hexagon.yaml", &s, &e) != WHAM_OK) {
    fprintf(stderr, "bench_traj: %s\n", e.message);
    return 1;
  }
  wham_plan_options po = wham_plan_options_from_scene(&s);
  wham_planner *p = NULL;
  wham_plan_report pr;
  if (wham_planner_create(&s, &po, &p) != WHAM_OK || wham_planner_run(p, &pr) != WHAM_OK ||
      pr.outcome != WHAM_PLAN_FOUND) {
    fprintf(stderr, "bench_traj: no plan\n");
    return 1;
  }
  const int runs = 7;
  wham_traj_report rep;
  wham_traj_options o = wham_traj_options_from_scene(&s);
  double full = median_ms(&s, p, &o, runs, &rep);
  printf("Phase 2, paper scene (%s one core), %d samples = %.3f s of motion at %.4g s steps, median of %d:\n",
         pinned ? "pinned to" : "NOT pinned to", rep.n_samples, rep.duration, o.dt, runs);
  printf("  whole Phase 2 (defaults)                    %8.1f ms  (anchor < 200 ms: %s)  forward-dynamics "
         "steps of verification %d\n",
         full, full < 200.0 ? "met" : "NOT met", rep.sim_steps);
  wham_traj_options a = o;
  a.robust = false;
  printf("  without the robust range                    %8.1f ms\n", median_ms(&s, p, &a, runs, &rep));
  a = o;
  a.check_static = false;
  printf("  without Check_Static                        %8.1f ms\n", median_ms(&s, p, &a, runs, &rep));
  a = o;
  a.robust = false;
  a.check_static = false;
  a.tau_scan = 2;
  a.mu_samples = 2;
  a.n_lead = 1;
  printf("  kinematics and T(mu) ranges only (minimal search) %4.1f ms\n", median_ms(&s, p, &a, runs, &rep));
  wham_planner_destroy(p);
  return 0;
}
