/* bench_plan: Phase 1 planning time over seeds 1..N (default 100), one
 * planner per seed, on one core, for each scene given (default the three
 * shipped scenes: paper_hexagon, regular_hexagon, pentagon). Prints, per
 * scene, the success rate, the median time, the subgoal count and the path
 * length beside the paper's figures (about 20 minutes in MATLAB, 60
 * subgoals, 11 on the path), how the failed runs ended, the closest
 * approach to the goal of a failed one, and a summary table at the end.
 * --csv FILE writes one row per seed (one scene only).
 *
 *   bench_plan [SCENE...] [--seeds N] [--max-iterations N] [--csv FILE] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "wham/plan.h"
#include "wham/scene.h"

#define MAX_SCENES 16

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

typedef struct row {
  char name[64];
  int found, seeds;
  double ms, ms_found, subgoals, path_length, iterations;
} row;

/* One scene over seeds 1..seeds; false on a planner failure. */
static bool bench_scene(const char *path, int seeds, int max_iterations, FILE *csv, row *out) {
  wham_scene s;
  wham_error e;
  if (wham_scene_load(path, &s, &e) != WHAM_OK) {
    char buf[1024];
    wham_error_format(&e, buf, sizeof buf);
    fprintf(stderr, "bench_plan: %s\n", buf);
    return false;
  }
  double *ms = calloc((size_t)seeds, sizeof *ms), *ms_found = calloc((size_t)seeds, sizeof *ms_found);
  double *sub = calloc((size_t)seeds, sizeof *sub), *len = calloc((size_t)seeds, sizeof *len);
  double *iters = calloc((size_t)seeds, sizeof *iters);
  if (!ms || !ms_found || !sub || !len || !iters) return false;
  int found = 0, outcomes[4] = {0, 0, 0, 0};
  wham_plan_report closest;
  closest.closest_distance = INFINITY;
  closest.closest_from = -1;
  for (int k = 0; k < seeds; k++) {
    wham_plan_options opt = wham_plan_options_from_scene(&s);
    opt.seed = (uint64_t)(k + 1);
    if (max_iterations > 0) opt.max_iterations = max_iterations;
    double t0 = now_ms();
    wham_planner *p = NULL;
    wham_plan_report r;
    if (wham_planner_create(&s, &opt, &p) != WHAM_OK || wham_planner_run(p, &r) != WHAM_OK) {
      fprintf(stderr, "bench_plan: %s: planning failed on seed %d\n", path, k + 1);
      return false;
    }
    wham_planner_destroy(p);
    ms[k] = now_ms() - t0;
    outcomes[r.outcome]++;
    if (csv)
      fprintf(csv, "%d,%d,%d,%d,%d,%.6f\n", k + 1, r.outcome == WHAM_PLAN_FOUND, r.iterations, r.subgoals,
              r.path_length, ms[k]);
    if (r.outcome == WHAM_PLAN_FOUND) {
      ms_found[found] = ms[k];
      sub[found] = r.subgoals;
      len[found] = r.path_length;
      iters[found] = r.iterations;
      found++;
    } else if (r.closest_distance < closest.closest_distance) {
      closest = r;
    }
  }
  double total = 0.0;
  for (int k = 0; k < seeds; k++) total += ms[k];
  printf("scene %s (%s), seeds 1..%d, limit %d iterations\n", s.name, path, seeds,
         max_iterations > 0 ? max_iterations : s.planner.max_iterations);
  printf("  success rate          %d/%d (%.1f%%)\n", found, seeds, 100.0 * found / seeds);
  printf("  median planning time  %.2f ms over all seeds (mean %.2f ms)  [paper: about 20 min in MATLAB]\n",
         median(ms, seeds), total / seeds);
  memset(out, 0, sizeof *out);
  snprintf(out->name, sizeof out->name, "%s", s.name);
  out->found = found;
  out->seeds = seeds;
  out->ms = median(ms, seeds);
  if (found) {
    out->ms_found = median(ms_found, found);
    out->subgoals = median(sub, found);
    out->path_length = median(len, found);
    out->iterations = median(iters, found);
    printf("  median time, found    %.2f ms\n", out->ms_found);
    printf("  median subgoals       %.1f  [paper: 60]\n", out->subgoals);
    printf("  median path length    %.1f  [paper: 11]\n", out->path_length);
    printf("  median iterations     %.1f\n", out->iterations);
  }
  if (found < seeds) {
    printf("  failed runs: %d iteration limit, %d exhausted, %d capacity\n", outcomes[WHAM_PLAN_ITERATION_LIMIT],
           outcomes[WHAM_PLAN_EXHAUSTED], outcomes[WHAM_PLAN_CAPACITY]);
    if (closest.closest_from >= 0)
      printf("  closest approach      phi %.6f rad (goal %.6f), x %.6f m (goal %.6f), %.2f tolerances away, "
             "stopped by %s\n",
             closest.closest_q.phi, s.goal.pose.phi, closest.closest_q.x, s.goal.pose.x, closest.closest_distance,
             wham_motion_event_name(closest.closest_event));
  }
  free(ms); free(ms_found); free(sub); free(len); free(iters);
  return true;
}

int main(int argc, char **argv) {
  const char *paths[MAX_SCENES];
  int n = 0;
  const char *csv = NULL;
  int seeds = 100, max_iterations = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
    else if (!strcmp(argv[i], "--seeds") && i + 1 < argc) seeds = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--max-iterations") && i + 1 < argc) max_iterations = atoi(argv[++i]);
    else if (argv[i][0] == '-') {
      fprintf(stderr, "bench_plan: unknown option %s\n", argv[i]);
      return 2;
    } else if (n < MAX_SCENES) paths[n++] = argv[i];
    else {
      fprintf(stderr, "bench_plan: at most %d scenes\n", MAX_SCENES);
      return 2;
    }
  }
  if (seeds < 1 || seeds > 100000 || max_iterations < 0) {
    fprintf(stderr, "bench_plan: --seeds wants 1..100000, --max-iterations a count >= 0\n");
    return 2;
  }
  if (n == 0) {
    paths[n++] = WHAM_SCENES "/paper_hexagon.yaml";
    paths[n++] = WHAM_SCENES "/regular_hexagon.yaml";
    paths[n++] = WHAM_SCENES "/pentagon.yaml";
  }
  if (csv && n != 1) {
    fprintf(stderr, "bench_plan: --csv wants exactly one scene\n");
    return 2;
  }
  FILE *out = csv ? fopen(csv, "w") : NULL;
  if (csv && !out) {
    fprintf(stderr, "bench_plan: cannot write %s\n", csv);
    return 2;
  }
  if (out) fprintf(out, "seed,found,iterations,subgoals,path_length,ms\n");
  row rows[MAX_SCENES];
  for (int i = 0; i < n; i++)
    if (!bench_scene(paths[i], seeds, max_iterations, out, &rows[i])) return 1;
  if (out) fclose(out);
  printf("\n%-20s %9s %10s %16s %18s\n", "scene", "found", "median ms", "subgoals (60)", "path length (11)");
  for (int i = 0; i < n; i++) {
    char f[32];
    snprintf(f, sizeof f, "%d/%d", rows[i].found, rows[i].seeds);
    if (rows[i].found)
      printf("%-20s %9s %10.1f %16.1f %18.1f\n", rows[i].name, f, rows[i].ms, rows[i].subgoals, rows[i].path_length);
    else
      printf("%-20s %9s %10.1f %16s %18s\n", rows[i].name, f, rows[i].ms, "-", "-");
  }
  return 0;
}
