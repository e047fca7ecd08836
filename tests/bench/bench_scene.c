/* Time to load and validate a scene file. Prints one CSV line per case:
 * case,loads,bytes,us_per_call. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "wham/scene.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : WHAM_TEST_DATA "/scenes/good_full.yaml";
  int n = argc > 2 ? atoi(argv[2]) : 2000;
  if (n <= 0) {
    fprintf(stderr, "usage: bench_scene [SCENE [LOADS]]\n");
    return 2;
  }
  wham_scene s;
  wham_error err;
  char msg[1024];
  if (wham_scene_load(path, &s, &err) != WHAM_OK) {
    wham_error_format(&err, msg, sizeof msg);
    fprintf(stderr, "%s\n", msg);
    return 2;
  }
  FILE *fp = fopen(path, "rb");
  long bytes = 0;
  if (fp && fseek(fp, 0, SEEK_END) == 0) bytes = ftell(fp);
  if (fp) fclose(fp);

  double t0 = now();
  for (int i = 0; i < n; i++) wham_scene_load(path, &s, &err);
  double t1 = now();
  for (int i = 0; i < n; i++) wham_scene_validate(&s, &err);
  double t2 = now();
  printf("case,loads,bytes,us_per_call\n");
  printf("load,%d,%ld,%.2f\n", n, bytes, 1e6 * (t1 - t0) / n);
  printf("validate,%d,%ld,%.2f\n", n, bytes, 1e6 * (t2 - t1) / n);
  return 0;
}
