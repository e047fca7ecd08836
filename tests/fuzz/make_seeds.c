/* make_seeds: writes the seed inputs of the msg and log fuzz targets from a
 * real run of the paper scene (Phase 1, Phase 2, a few plant ticks), so the
 * fuzzers start from well-formed encodings of every type:
 *   DIR/msg/seed_<type>   one byte (the type's index in wham_msg_all) and
 *                         an encoded message of that type;
 *   DIR/log/seed_run  a short log as wham-logger writes it: the scene,
 *                         the plan, the first samples of the trajectory, the
 *                         plant's status, states and commands, the end of run.
 * usage: make_seeds SCENE DIR [TICKS] (TICKS default 12). Exit 0, 1 on a
 * failure. The files in tests/fuzz/corpus/{msg,log} were made with it. */
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "wham/plan.h"
#include "wham/sim.h"
#include "wham/traj.h"
#include "wham_channels.h"
#include "wham_convert.h"
#include "wham_msg.h"
#include "wham_node.h"

#define TRAJ_SAMPLES 40 /* the seed log's trajectory: its first samples */

static const char *out_dir;
static lcm_eventlog_t *out_log;
static int64_t utime = 1700000000000000LL;
static int written[WHAM_MSG_NUM_TYPES];

static void die(const char *what) {
  fprintf(stderr, "make_seeds: %s\n", what);
  exit(1);
}

static int type_index(const wham_msg_type *t) {
  for (int i = 0; i < WHAM_MSG_NUM_TYPES; i++)
    if (wham_msg_all[i] == t) return i;
  die("unknown type");
  return -1;
}

/* The first message of each type also becomes a msg seed. */
static void seed(const wham_msg_type *type, const void *msg) {
  int i = type_index(type);
  if (written[i]) return;
  void *buf;
  size_t len;
  if (wham_msg_encode(type, msg, &buf, &len) != WHAM_OK) die("cannot encode a message");
  char path[1024];
  const char *name = wham_msg_type_name(type); /* "wham.x_t" */
  const char *dot = strchr(name, '.');
  snprintf(path, sizeof path, "%s/msg/seed_%s", out_dir, dot ? dot + 1 : name);
  FILE *f = fopen(path, "wb");
  unsigned char b = (unsigned char)i;
  if (!f || fwrite(&b, 1, 1, f) != 1 || fwrite(buf, 1, len, f) != len || fclose(f) != 0) die(path);
  free(buf);
  written[i] = 1;
}

/* msg into the log, and into the corpus too when as_seed */
static void put(const char *channel, const wham_msg_type *type, const void *msg, bool as_seed) {
  if (as_seed) seed(type, msg);
  void *buf;
  size_t len;
  if (wham_msg_encode(type, msg, &buf, &len) != WHAM_OK) die("cannot encode a message");
  lcm_eventlog_event_t ev = {0, utime, (int32_t)strlen(channel), (int32_t)len, (char *)channel, buf};
  if (lcm_eventlog_write_event(out_log, &ev) != 0) die("cannot write the log");
  free(buf);
  utime += 1000;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: make_seeds SCENE DIR [TICKS]\n");
    return 2;
  }
  const char *scene_path = argv[1];
  out_dir = argv[2];
  int ticks = argc > 3 ? atoi(argv[3]) : 12;
  char path[1024];
  mkdir(out_dir, 0777);
  snprintf(path, sizeof path, "%s/msg", out_dir);
  mkdir(path, 0777);
  snprintf(path, sizeof path, "%s/log", out_dir);
  mkdir(path, 0777);

  wham_scene s;
  wham_error e;
  if (wham_scene_load(scene_path, &s, &e) != WHAM_OK) die(e.message);
  char *text = wham_node_read_text(scene_path);
  if (!text) die("cannot read the scene");
  snprintf(path, sizeof path, "%s/log/seed_run", out_dir);
  out_log = lcm_eventlog_create(path, "w");
  if (!out_log) die(path);

  wham_scene_t sm = {utime, s.name, (char *)scene_path, text};
  put(WHAM_CHANNEL_SCENE, &wham_msg_scene, &sm, true);

  wham_plan_options po = wham_plan_options_from_scene(&s);
  wham_planner *p = NULL;
  wham_plan_report pr;
  if (wham_planner_create(&s, &po, &p) != WHAM_OK || wham_planner_run(p, &pr) != WHAM_OK ||
      pr.outcome != WHAM_PLAN_FOUND)
    die("no plan");
  wham_plan_t pm;
  if (wham_convert_plan_to_msg(p, s.name, po.seed, 1.0, &pm) != WHAM_OK) die("plan message");
  pm.utime = utime;
  if (pm.num_subgoals > 0) {
    seed(&wham_msg_subgoal, &pm.subgoals[pm.num_subgoals - 1]);
    seed(&wham_msg_config, &pm.subgoals[pm.num_subgoals - 1].config);
  }
  put(WHAM_CHANNEL_PLAN, &wham_msg_plan, &pm, true);

  wham_traj *tr = NULL;
  wham_traj_report trr;
  if (wham_traj_generate_from_planner(&s, p, NULL, &tr, &trr) != WHAM_OK || !tr) die("no trajectory");
  wham_trajectory_t tm;
  if (wham_convert_trajectory_to_msg(tr, &s, &tm) != WHAM_OK) die("trajectory message");
  tm.utime = utime;
  int all = tm.num_samples;
  if (tm.num_samples > TRAJ_SAMPLES) tm.num_samples = TRAJ_SAMPLES;
  put(WHAM_CHANNEL_TRAJECTORY, &wham_msg_trajectory, &tm, true);
  tm.num_samples = all;
  wham_convert_trajectory_release(&tm);

  wham_sim_options so = wham_sim_options_default(&s);
  char hello_msg[96];
  snprintf(hello_msg, sizeof hello_msg, "stepping mu=%.17g dt=%.17g", so.mu, so.dt);
  wham_status_t hello = {utime, (char *)"wham-plant", 1, WHAM_STATUS_T_STATE_RUNNING, 0, hello_msg, 0};
  put(WHAM_CHANNEL_STATUS, &wham_msg_status, &hello, true);
  wham_sim *sim = wham_sim_create(&s, &so, NULL);
  if (!sim) die("no plant");
  int k = 0;
  for (;; k++) {
    wham_sim_state st = wham_sim_get_state(sim);
    const wham_sim_contact *sc = NULL;
    int nc = wham_sim_contacts(sim, &sc);
    wham_contact_t cm[WHAM_MAX_CONTACTS];
    wham_state_t sm2;
    memset(&sm2, 0, sizeof sm2);
    if (wham_convert_state_to_msg(&st, sc, nc, cm, WHAM_MAX_CONTACTS, &sm2) != WHAM_OK) die("state message");
    sm2.utime = utime;
    sm2.last_command_tick = k - 1;
    if (nc > 0) seed(&wham_msg_contact, &cm[0]);
    put(WHAM_CHANNEL_STATE, &wham_msg_state, &sm2, sm2.num_contacts > 0); /* a state seed with contacts covers more of the decoder */
    if (k == ticks) break;
    wham_traj_command c;
    if (wham_traj_control(tr, &s, st.t, st.q.theta, st.theta_dot, &c) != WHAM_OK) die("controller");
    wham_command_t cmd = {utime, k, {c.tau[0], c.tau[1]}, {0, 0}, {0, 0}, {0, 0}, (int8_t)c.mode,
                          (int8_t)c.vel_finger};
    cmd.theta_ref[c.vel_finger] = c.theta_ref;
    cmd.theta_dot_ref[c.vel_finger] = c.theta_dot_ref;
    put(WHAM_CHANNEL_COMMAND, &wham_msg_command, &cmd, true);
    if (wham_sim_step(sim, c.tau) != WHAM_OK) die("plant step");
  }
  wham_sim_destroy(sim);
  wham_status_t bye = {utime, (char *)"wham-trajectory", 1, WHAM_STATUS_T_STATE_DONE, k, (char *)"run over", 1};
  put(WHAM_CHANNEL_STATUS, &wham_msg_status, &bye, true);
  lcm_eventlog_destroy(out_log);
  wham_convert_plan_release(&pm);
  wham_traj_destroy(tr);
  wham_planner_destroy(p);
  free(text);
  for (int i = 0; i < WHAM_MSG_NUM_TYPES; i++)
    if (!written[i]) die("a type has no seed");
  printf("make_seeds: %d message seeds and a log of %d ticks in %s\n", WHAM_MSG_NUM_TYPES, ticks, out_dir);
  return 0;
}
