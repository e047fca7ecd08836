/* wham-lcp: solve LCPs from files and report outcome, pivots, residual and
 * time per problem.
 *
 *   wham-lcp FILE... [--backend dense|sparse|auto] [--repeat N] [--json]
 *
 * Files ending in .dat are Siconos numerics LCP or MLCP files, others
 * wham's text format (see wham/lcp.h). Exit status: 0 when every problem is solved, 1
 * when some are not, 2 on bad usage or unreadable input. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "json.h"
#include "wham/lcp.h"

static void usage(void) {
  fprintf(stderr, "usage: wham-lcp FILE... [--backend dense|sparse|auto] [--repeat N] [--json]\n");
}

static double now_us(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return 1e6 * (double)t.tv_sec + 1e-3 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  wham_lcp_options opt = wham_lcp_options_default();
  int repeat = 0, json = 0, nfiles = 0;
  const char **files = calloc((size_t)argc, sizeof *files);
  if (!files) return 2;
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "--json")) {
      json = 1;
    } else if (!strcmp(argv[a], "--backend") && a + 1 < argc) {
      const char *b = argv[++a];
      if (!strcmp(b, "dense")) opt.backend = WHAM_LCP_BACKEND_DENSE;
      else if (!strcmp(b, "sparse")) opt.backend = WHAM_LCP_BACKEND_SPARSE;
      else if (!strcmp(b, "auto")) opt.backend = WHAM_LCP_BACKEND_AUTO;
      else { fprintf(stderr, "wham-lcp: unknown back end \"%s\"\n", b); usage(); free(files); return 2; }
    } else if (!strcmp(argv[a], "--repeat") && a + 1 < argc) {
      char *end;
      long r = strtol(argv[++a], &end, 10);
      if (*end || r < 1 || r > 100000000) { fprintf(stderr, "wham-lcp: --repeat needs a count >= 1\n"); free(files); return 2; }
      repeat = (int)r;
    } else if (argv[a][0] == '-' && argv[a][1]) {
      fprintf(stderr, "wham-lcp: unknown option \"%s\"\n", argv[a]);
      usage();
      free(files);
      return 2;
    } else {
      files[nfiles++] = argv[a];
    }
  }
  if (nfiles == 0) { usage(); free(files); return 2; }

  /* read everything first: bad input stops before any solving */
  wham_lcp_set **sets = calloc((size_t)nfiles, sizeof *sets);
  if (!sets) { free(files); return 2; }
  int rc = 0;
  for (int f = 0; f < nfiles && rc == 0; f++) {
    char err[512];
    if (wham_lcp_set_read(files[f], &sets[f], err, sizeof err) != WHAM_OK) {
      fprintf(stderr, "wham-lcp: %s\n", err);
      rc = 2;
    }
  }
  int all_solved = 1;
  wham_json jw;
  wham_json_init(&jw, stdout);
  for (int f = 0; f < nfiles && rc == 0; f++) {
    for (int i = 0; i < wham_lcp_set_count(sets[f]); i++) {
      const wham_lcp *p = wham_lcp_set_get(sets[f], i);
      const char *name = wham_lcp_set_name(sets[f], i);
      int N = p->n + p->nfree;
      wham_lcp_workspace *ws = wham_lcp_workspace_create(N);
      double *z = malloc(sizeof *z * (size_t)(N > 0 ? N : 1));
      double *t = malloc(sizeof *t * (size_t)(repeat > 0 ? repeat : 1));
      if (!ws || !z || !t) {
        fprintf(stderr, "wham-lcp: out of memory for %s problem %d (n = %d)\n", files[f], i, N);
        wham_lcp_workspace_destroy(ws);
        free(z);
        free(t);
        rc = 2;
        break;
      }
      wham_lcp_report rep;
      double t0 = now_us();
      wham_status st = wham_lcp_solve(ws, p, &opt, NULL, z, NULL, NULL, &rep);
      t[0] = now_us() - t0;
      for (int k = 1; k < repeat && st == WHAM_OK; k++) {
        wham_lcp_report r2;
        t0 = now_us();
        st = wham_lcp_solve(ws, p, &opt, NULL, z, NULL, NULL, &r2);
        t[k] = now_us() - t0;
      }
      int nt = repeat > 0 ? repeat : 1;
      qsort(t, (size_t)nt, sizeof *t, cmp_double);
      double med = nt % 2 ? t[nt / 2] : 0.5 * (t[nt / 2 - 1] + t[nt / 2]);
      if (st != WHAM_OK) {
        fprintf(stderr, "wham-lcp: %s problem %d: %s\n", files[f], i, wham_status_str(st));
        all_solved = 0;
      }
      if (rep.outcome != WHAM_LCP_SOLVED) all_solved = 0;
      const char *oname = wham_lcp_outcome_name(rep.outcome);
      if (json) {
        wham_json_begin_object(&jw);
        wham_json_key(&jw, "file"); wham_json_string(&jw, files[f]);
        wham_json_key(&jw, "index"); wham_json_int(&jw, i);
        wham_json_key(&jw, "name"); wham_json_string(&jw, name);
        wham_json_key(&jw, "n"); wham_json_int(&jw, N);
        wham_json_key(&jw, "nfree"); wham_json_int(&jw, p->nfree);
        wham_json_key(&jw, "outcome"); wham_json_string(&jw, oname);
        wham_json_key(&jw, "pivots"); wham_json_int(&jw, rep.pivots);
        wham_json_key(&jw, "residual"); wham_json_number(&jw, rep.residual);
        wham_json_key(&jw, "us_median");
        if (repeat > 0) wham_json_number(&jw, med);
        else wham_json_null(&jw);
        wham_json_key(&jw, "backend"); wham_json_string(&jw, rep.backend_used == WHAM_LCP_BACKEND_SPARSE ? "sparse" : "dense");
        wham_json_key(&jw, "redundant_rows"); wham_json_int(&jw, rep.redundant_rows);
        wham_json_key(&jw, "z");
        wham_json_begin_array(&jw);
        for (int k = 0; k < N && rep.outcome == WHAM_LCP_SOLVED; k++) wham_json_number(&jw, z[k]);
        wham_json_end_array(&jw);
        wham_json_end_object(&jw);
        wham_json_finish(&jw);
      } else {
        printf("%s #%d %s n=%d", files[f], i, name[0] ? name : "-", N);
        if (p->nfree > 0) printf(" nfree=%d", p->nfree);
        printf(" %s pivots=%d residual=%.3g backend=%s", oname, rep.pivots, rep.residual,
               rep.backend_used == WHAM_LCP_BACKEND_SPARSE ? "sparse" : "dense");
        if (rep.redundant_rows > 0) printf(" redundant_rows=%d", rep.redundant_rows);
        if (repeat > 0) printf(" us_median=%.3f (of %d)", med, repeat);
        printf("\n");
      }
      wham_lcp_workspace_destroy(ws);
      free(z);
      free(t);
    }
  }
  for (int f = 0; f < nfiles; f++) wham_lcp_set_destroy(sets[f]);
  free(sets);
  free(files);
  if (rc) return rc;
  return all_solved ? 0 : 1;
}
