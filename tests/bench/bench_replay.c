/* bench_replay: a whole run of the paper scene recorded the way a run's log
 * holds it (Phase 1, Phase 2, then the plant stepped by the controller for
 * the trajectory and 0.5 s more, every command and state), written by
 * run_log_write (tests/run_log.h) into DIR/run.lcmlog; then wham-replay's steps on it, timed
 * (wall clock): reading, the re-simulation check, the pictures.
 * usage: bench_replay [DIR] (default /tmp/wham_bench_replay; the pictures
 * stay there). */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "replay.h"
#include "run_log.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "/tmp/wham_bench_replay";
  mkdir(dir, 0777);
  char log_path[1024];
  snprintf(log_path, sizeof log_path, "%s/run.lcmlog", dir);
  /* the whole run, its planning time as measured; a state and the command
   * before it share a millisecond */
  run_log_options o = {.scene_path = "scenes/paper_hexagon.yaml", .plan_ms = -1, .to_end = true,
                       .step_us = 1000, .end_sender = "bench_replay"};
  run_log_report rl;
  char err[1024];
  if (run_log_write(WHAM_SCENES "/paper_hexagon.yaml", log_path, &o, &rl, err, sizeof err) != 0) {
    fprintf(stderr, "bench_replay: %s\n", err);
    return 1;
  }
  if (rl.failed && strcmp(rl.failed, "plant step") == 0)
    fprintf(stderr, "bench_replay: the plant failed at tick %d\n", rl.ticks);
  struct stat sb;
  stat(log_path, &sb);
  printf("run: plan %.1f ms (%d subgoals, path %d), %d samples, %d ticks simulated in %.3f s\n", rl.plan_ms,
         rl.subgoals, rl.path, rl.samples, rl.ticks, rl.sim_s);
  printf("log: %s, %ld events, %.2f MB\n", log_path, rl.events, (double)sb.st_size / 1e6);

  /* wham-replay's steps */
  wham_replay *r = wham_replay_create();
  wham_replay_read_report rd;
  double a = now_s();
  wham_replay_read_file(r, log_path, &rd, NULL, 0);
  double read_s = now_s() - a;
  wham_replay_verify_report v;
  a = now_s();
  wham_replay_verify(r, NULL, rd.truncated, &v);
  double verify_s = now_s() - a;
  wham_draw_run run;
  wham_replay_draw_store store;
  wham_replay_draw_run(r, &run, &store);
  wham_draw_options dopt = wham_draw_options_default();
  wham_draw_report drep;
  a = now_s();
  wham_status dst = wham_draw_all(&run, &dopt, dir, &drep);
  double draw_s = now_s() - a;
  wham_replay_summary sum;
  wham_replay_summarize(r, &sum);
  printf("replay: read %.3f s, verify %.3f s (%lld steps, max deviation %.3g, %s), pictures %.3f s "
         "(%d frames%s)\n",
         read_s, verify_s, (long long)v.steps, v.max_deviation,
         v.outcome == WHAM_REPLAY_VERIFY_MATCH ? "match" : "MISMATCH", draw_s, drep.frames,
         dst == WHAM_OK ? "" : ", a picture failed");
  printf("summary: goal %s, error %.4f m %.4f m %.4f rad, %d mode intervals; pictures in %s\n",
         sum.goal_reached ? "reached" : "not reached", sum.final_error[0], sum.final_error[1],
         sum.final_error[2], sum.n_intervals, dir);
  wham_replay_draw_release(&store);
  wham_replay_destroy(r);
  return v.outcome == WHAM_REPLAY_VERIFY_MATCH ? 0 : 1;
}
