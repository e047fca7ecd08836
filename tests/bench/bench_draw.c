/* bench_draw: how long the pictures of a run take, on the synthetic
 * paper-scene run of the drawing suite (2.5 s, 2501 states, 251 samples,
 * 14 subgoals). wham-run draws them at the end of every run, so this is
 * the time a user waits for them. Prints CSV: picture, bytes, median ms.
 *
 *   bench_draw [OUT_DIR] [REPEATS]   (default: a temporary directory, 5) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "draw_fixture.h"

static double now_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static long file_size(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0 ? (long)sb.st_size : -1;
}

typedef wham_status (*picture_fn)(const wham_draw_run *, const wham_draw_options *, const char *);

int main(int argc, char **argv) {
  char dir[512];
  if (argc > 1) {
    snprintf(dir, sizeof dir, "%s", argv[1]);
    mkdir(dir, 0777);
  } else {
    snprintf(dir, sizeof dir, "/tmp/wham_bench_draw_XXXXXX");
    if (!mkdtemp(dir)) {
      perror("bench_draw: mkdtemp");
      return 2;
    }
  }
  int repeats = argc > 2 ? atoi(argv[2]) : 5;
  if (repeats < 1 || repeats > 1000) {
    fprintf(stderr, "bench_draw: REPEATS must be 1..1000\n");
    return 2;
  }
  wham_status st;
  wham_draw_run run = make_run_status(&st);
  if (st != WHAM_OK) {
    fprintf(stderr, "bench_draw: cannot load the paper scene: %s\n", wham_status_str(st));
    return 2;
  }
  wham_draw_options opt = wham_draw_options_default();
  static const struct {
    const char *file;
    picture_fn fn;
  } pics[] = {
      {"scene.png", wham_draw_scene},     {"subgoals.png", wham_draw_subgoals},
      {"network.svg", wham_draw_network}, {"network.png", wham_draw_network},
      {"torque.png", wham_draw_torque},
      {"torque.pdf", wham_draw_torque},   {"angle.png", wham_draw_angle},
      {"motion.png", wham_draw_motion},
  };
  double *ms = malloc(sizeof(double) * (size_t)repeats);
  if (!ms) return 1;
  char path[700];
  printf("picture,bytes,median_ms\n");
  for (size_t i = 0; i < sizeof pics / sizeof pics[0]; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, pics[i].file);
    for (int r = 0; r < repeats; r++) {
      double t0 = now_ms();
      st = pics[i].fn(&run, &opt, path);
      ms[r] = now_ms() - t0;
      if (st != WHAM_OK) {
        fprintf(stderr, "bench_draw: %s: %s\n", path, wham_status_str(st));
        free(ms);
        return 1;
      }
    }
    qsort(ms, (size_t)repeats, sizeof *ms, cmp_double);
    printf("%s,%ld,%.1f\n", pics[i].file, file_size(path), ms[repeats / 2]);
  }
  snprintf(path, sizeof path, "%s/frames", dir);
  mkdir(path, 0777);
  int frames = 0;
  for (int r = 0; r < repeats; r++) {
    double t0 = now_ms();
    st = wham_draw_frames(&run, &opt, path, &frames);
    ms[r] = now_ms() - t0;
    if (st != WHAM_OK) {
      fprintf(stderr, "bench_draw: frames: %s\n", wham_status_str(st));
      free(ms);
      return 1;
    }
  }
  qsort(ms, (size_t)repeats, sizeof *ms, cmp_double);
  printf("frames/ (%d of %dx%d),-,%.1f\n", frames, opt.frame_width, opt.frame_height, ms[repeats / 2]);
  free(ms);
  fprintf(stderr, "bench_draw: pictures in %s\n", dir);
  return 0;
}
