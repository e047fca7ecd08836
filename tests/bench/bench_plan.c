/* bench_plan: Phase 1 planning time over seeds 1..N on a scene (default
 * the paper's hexagon, N = 100), one planner per seed, on one core. Prints
 * the median time, the subgoal count and the path length beside the
 * paper's figures (about 20 minutes in MATLAB, 60 subgoals, 11 on the path)
 * and the success rate; --csv FILE writes one row per seed. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "wham/plan.h"
#include "wham/scene.h"

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n) {
  if (n == 0) return 0.0;
  qsort(v, (size_t)n, sizeof *v, cmp_double);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int main(int argc, char **argv) {
  const char *path = WHAM_SCENES "/paper_hexagon.yaml";
  const char *csv = NULL;
  int seeds = 100;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!strcmp(argv[i], "--seeds") && i + 1 < argc) seeds = atoi(argv[++i]);
    else path = argv[i];
  }
  if (seeds < 1 || seeds > 100000) {
    fprintf(stderr, "bench_plan: --seeds wants 1..100000\n");
    return 2;
  }
  wham_scene s;
  wham_error e;
  if (wham_scene_load(path, &s, &e) != WHAM_OK) {
    char buf[1024];
    wham_error_format(&e, buf, sizeof buf);
    fprintf(stderr, "bench_plan: %s\n", buf);
    return 2;
  }
  FILE *out = csv ? fopen(csv, "w") : NULL;
  if (csv && !out) {
    fprintf(stderr, "bench_plan: cannot write %s\n", csv);
    return 2;
  }
  if (out) fprintf(out, "seed,found,iterations,subgoals,path_length,ms\n");
  double *ms = calloc((size_t)seeds, sizeof *ms), *ms_found = calloc((size_t)seeds, sizeof *ms_found);
  double *sub = calloc((size_t)seeds, sizeof *sub), *len = calloc((size_t)seeds, sizeof *len);
  double *iters = calloc((size_t)seeds, sizeof *iters);
  if (!ms || !ms_found || !sub || !len || !iters) return 1;
  int found = 0;
  for (int k = 0; k < seeds; k++) {
    wham_plan_options opt = wham_plan_options_from_scene(&s);
    opt.seed = (uint64_t)(k + 1);
    double t0 = now_ms();
    wham_planner *p = NULL;
    wham_plan_report r;
    if (wham_planner_create(&s, &opt, &p) != WHAM_OK || wham_planner_run(p, &r) != WHAM_OK) {
      fprintf(stderr, "bench_plan: planning failed on seed %d\n", k + 1);
      return 1;
    }
    wham_planner_destroy(p);
    ms[k] = now_ms() - t0;
    if (out)
      fprintf(out, "%d,%d,%d,%d,%d,%.6f\n", k + 1, r.outcome == WHAM_PLAN_FOUND, r.iterations,
              r.subgoals, r.path_length, ms[k]);
    if (r.outcome == WHAM_PLAN_FOUND) {
      ms_found[found] = ms[k];
      sub[found] = r.subgoals;
      len[found] = r.path_length;
      iters[found] = r.iterations;
      found++;
    }
  }
  double total = 0.0;
  for (int k = 0; k < seeds; k++) total += ms[k];
  printf("scene %s, seeds 1..%d, default limit %d iterations\n", s.name, seeds, s.planner.max_iterations);
  printf("  success rate          %d/%d (%.1f%%)\n", found, seeds, 100.0 * found / seeds);
  printf("  median planning time  %.2f ms over all seeds (mean %.2f ms)  [paper: about 20 min in MATLAB]\n",
         median(ms, seeds), total / seeds);
  if (found) {
    printf("  median time, found    %.2f ms\n", median(ms_found, found));
    printf("  median subgoals       %.1f  [paper: 60]\n", median(sub, found));
    printf("  median path length    %.1f  [paper: 11]\n", median(len, found));
    printf("  median iterations     %.1f\n", median(iters, found));
  }
  if (out) fclose(out);
  free(ms); free(ms_found); free(sub); free(len); free(iters);
  return 0;
}
