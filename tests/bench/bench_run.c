/* Benchmark of the whole run through the processes: wall time of
 * `wham-run scenes/paper_hexagon.yaml --json --no-replay`, from fork to exit,
 * start-up of the five processes, planning, Phase 2 and about 2500 control
 * ticks in lock-step over udpm included. Anchor: under 2 s.
 *
 * usage: bench_run [RUNS]   (default 5) */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The integer after "key": in a JSON text, -1 when absent. */
static long long json_int(const char *text, const char *key) {
  const char *p = strstr(text, key);
  return p ? atoll(p + strlen(key)) : -1;
}

int main(int argc, char **argv) {
  int runs = argc > 1 ? atoi(argv[1]) : 5;
  if (runs < 1 || runs > 100) {
    fprintf(stderr, "usage: bench_run [RUNS]  (1..100)\n");
    return 2;
  }
  char dir[] = "/tmp/wham_bench_run_XXXXXX";
  if (!mkdtemp(dir)) return 1;
  char out_path[128];
  snprintf(out_path, sizeof out_path, "%s/summary.json", dir);
  double *wall = calloc((size_t)runs, sizeof *wall);
  long long ticks = -1, code = -1;
  for (int r = 0; r < runs; r++) {
    double t0 = now_s();
    pid_t pid = fork();
    if (pid == 0) {
      int fd = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
      int nul = open("/dev/null", O_WRONLY);
      if (fd < 0 || nul < 0) _exit(126);
      dup2(fd, 1);
      dup2(nul, 2);
      execl(WHAM_RUN_BIN, "wham-run", WHAM_SCENES "/paper_hexagon.yaml", "--out", dir, "--json", "--no-replay",
            (char *)NULL);
      _exit(127);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    wall[r] = now_s() - t0;
    code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    FILE *f = fopen(out_path, "r");
    static char text[1 << 16];
    size_t n = f ? fread(text, 1, sizeof text - 1, f) : 0;
    text[n] = '\0';
    if (f) fclose(f);
    ticks = json_int(text, "\"tick\":");
    if (code != 0 && code != 1) {
      fprintf(stderr, "bench_run: wham-run exited %lld\n", code);
      return 1;
    }
  }
  qsort(wall, (size_t)runs, sizeof *wall, cmp);
  printf("bench_run: wham-run paper_hexagon.yaml through the processes, %d runs: median %.3f s, min %.3f s, "
         "max %.3f s wall (anchor: under 2 s); %lld control ticks in lock-step (anchor: about 2500); "
         "exit %lld (%s)\n",
         runs, wall[runs / 2], wall[0], wall[runs - 1], ticks, code, code == 0 ? "goal reached" : "goal missed");
  free(wall);
  return 0;
}
