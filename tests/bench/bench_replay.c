/* bench_replay: a whole run of the paper scene recorded the way a run's log
 * holds it (Phase 1, Phase 2, then the plant stepped by the controller for
 * the trajectory and 0.5 s more, every command and state), written with the
 * eventlog API into DIR/run.lcmlog; then wham-replay's steps on it, timed
 * (wall clock): reading, the re-simulation check, the pictures.
 * usage: bench_replay [DIR] (default /tmp/wham_bench_replay; the pictures
 * stay there). */
#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "replay.h"
#include "wham_convert.h"
#include "wham/plan.h"
#include "wham/sim.h"
#include "wham/traj.h"
#include "wham_channels.h"
#include "wham_msg.h"
#include "wham_node.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static lcm_eventlog_t *out_log;
static int64_t utime = 1700000000000000LL;
static long n_events;

static void put(const char *channel, const wham_msg_type *type, const void *msg) {
  void *buf;
  size_t len;
  if (wham_msg_encode(type, msg, &buf, &len) != WHAM_OK) {
    fprintf(stderr, "bench_replay: cannot encode a %s\n", wham_msg_type_name(type));
    exit(1);
  }
  lcm_eventlog_event_t ev = {0, utime, (int32_t)strlen(channel), (int32_t)len, (char *)channel, buf};
  if (lcm_eventlog_write_event(out_log, &ev) != 0) {
    fprintf(stderr, "bench_replay: cannot write the log\n");
    exit(1);
  }
  n_events++;
  free(buf);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "/tmp/wham_bench_replay";
  mkdir(dir, 0777);
  const char *scene_path = WHAM_SCENES "/paper_hexagon.yaml";
  wham_scene s;
  wham_error e;
  if (wham_scene_load(scene_path, &s, &e) != WHAM_OK) {
    fprintf(stderr, "bench_replay: %s\n", e.message);
    return 1;
  }
  char *text = wham_node_read_text(scene_path);
  char log_path[1024];
  snprintf(log_path, sizeof log_path, "%s/run.lcmlog", dir);
  out_log = lcm_eventlog_create(log_path, "w");
  if (!text || !out_log) {
    fprintf(stderr, "bench_replay: cannot read the scene or write %s\n", log_path);
    return 1;
  }
  wham_scene_t sm = {utime, s.name, (char *)"scenes/paper_hexagon.yaml", text};
  put(WHAM_CHANNEL_SCENE, &wham_msg_scene, &sm);

  /* Phase 1 */
  wham_plan_options po = wham_plan_options_from_scene(&s);
  wham_planner *p = NULL;
  wham_plan_report pr;
  double t0 = now_s();
  if (wham_planner_create(&s, &po, &p) != WHAM_OK || wham_planner_run(p, &pr) != WHAM_OK ||
      pr.outcome != WHAM_PLAN_FOUND) {
    fprintf(stderr, "bench_replay: no plan\n");
    return 1;
  }
  double plan_ms = 1e3 * (now_s() - t0);
  int ns = wham_planner_subgoal_count(p), np = 0;
  wham_planner_path(p, &np);
  utime += 1000;
  wham_plan_t pm;
  if (wham_convert_plan_to_msg(p, s.name, po.seed, plan_ms, &pm) != WHAM_OK) {
    fprintf(stderr, "bench_replay: the plan does not fit a message\n");
    return 1;
  }
  pm.utime = utime;
  put(WHAM_CHANNEL_PLAN, &wham_msg_plan, &pm);
  wham_convert_plan_release(&pm);

  /* Phase 2 */
  wham_traj *tr = NULL;
  wham_traj_report trr;
  if (wham_traj_generate_from_planner(&s, p, NULL, &tr, &trr) != WHAM_OK || !tr) {
    fprintf(stderr, "bench_replay: no trajectory\n");
    return 1;
  }
  int n = wham_traj_sample_count(tr);
  utime += 1000;
  wham_trajectory_t tm;
  if (wham_convert_trajectory_to_msg(tr, &s, &tm) != WHAM_OK) {
    fprintf(stderr, "bench_replay: the trajectory does not fit a message\n");
    return 1;
  }
  tm.utime = utime;
  put(WHAM_CHANNEL_TRAJECTORY, &wham_msg_trajectory, &tm);
  wham_convert_trajectory_release(&tm);

  /* the plant, stepped by the controller */
  wham_sim_options so = wham_sim_options_default(&s);
  char hello_msg[96];
  snprintf(hello_msg, sizeof hello_msg, "stepping mu=%.17g dt=%.17g", so.mu, so.dt);
  wham_status_t hello = {utime, (char *)"wham-plant", 1, WHAM_STATUS_T_STATE_RUNNING, 0, hello_msg, 0};
  put(WHAM_CHANNEL_STATUS, &wham_msg_status, &hello);
  wham_sim *sim = wham_sim_create(&s, &so, NULL);
  int ticks = (int)lround((wham_traj_duration(tr) + 0.5) / so.dt);
  double t_sim = now_s();
  int k = 0;
  for (;; k++) {
    wham_sim_state st = wham_sim_get_state(sim);
    const wham_sim_contact *sc = NULL;
    int nc = wham_sim_contacts(sim, &sc);
    wham_contact_t cm[WHAM_MAX_CONTACTS];
    wham_state_t sm2;
    memset(&sm2, 0, sizeof sm2);
    wham_convert_state_to_msg(&st, sc, nc, cm, WHAM_MAX_CONTACTS, &sm2);
    sm2.utime = utime;
    sm2.last_command_tick = k - 1;
    put(WHAM_CHANNEL_STATE, &wham_msg_state, &sm2);
    if (k == ticks) break;
    wham_traj_command c;
    if (wham_traj_control(tr, &s, st.t, st.q.theta, st.theta_dot, &c) != WHAM_OK) break;
    utime += 1000;
    wham_command_t cmd = {utime, k, {c.tau[0], c.tau[1]}, {0, 0}, {0, 0}, {0, 0}, (int8_t)c.mode,
                          (int8_t)c.vel_finger};
    cmd.theta_ref[c.vel_finger] = c.theta_ref;
    cmd.theta_dot_ref[c.vel_finger] = c.theta_dot_ref;
    put(WHAM_CHANNEL_COMMAND, &wham_msg_command, &cmd);
    if (wham_sim_step(sim, c.tau) != WHAM_OK) {
      fprintf(stderr, "bench_replay: the plant failed at tick %d\n", k);
      break;
    }
  }
  t_sim = now_s() - t_sim;
  wham_sim_destroy(sim);
  utime += 1000;
  wham_status_t bye = {utime, (char *)"bench_replay", 1, WHAM_STATUS_T_STATE_DONE, k, (char *)"run over", 1};
  put(WHAM_CHANNEL_STATUS, &wham_msg_status, &bye);
  lcm_eventlog_destroy(out_log);
  struct stat sb;
  stat(log_path, &sb);
  printf("run: plan %.1f ms (%d subgoals, path %d), %d samples, %d ticks simulated in %.3f s\n", plan_ms,
         ns, np, n, k, t_sim);
  printf("log: %s, %ld events, %.2f MB\n", log_path, n_events, (double)sb.st_size / 1e6);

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
  wham_traj_destroy(tr);
  wham_planner_destroy(p);
  free(text);
  return v.outcome == WHAM_REPLAY_VERIFY_MATCH ? 0 : 1;
}
