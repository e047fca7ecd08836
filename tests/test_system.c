/* test_system.c: the processes of a run (wham-run, wham-plant, wham-trajectory,
 * wham-planner, wham-logger) end to end, each case on its own private URL,
 * and the conversions they talk through.
 *
 * What is checked comes from the log that wham-logger wrote, read here with
 * the eventlog API, and from the library run directly: the pose error is
 * computed here from the goal of the scene, not taken from any tool. */
#define _GNU_SOURCE
#include <check.h>
#include <errno.h>
#include <fcntl.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "wham/plan.h"
#include "wham/scene.h"
#include "wham/sim.h"
#include "wham/traj.h"
#include "wham_channels.h"
#include "wham_convert.h"
#include "wham_msg.h"
#include "wham_node.h"
#include "run_fixture.h"
#include "tmpdir.h"

#define SCENE WHAM_SCENES "/paper_hexagon.yaml"

/* The sanitizer build runs Phase 2 several times slower: give the runs time. */
#ifdef WHAM_SANITIZED
#define RUN_TIMEOUT "1500"
#define CASE_TIMEOUT 1800
#else
#define RUN_TIMEOUT "120"
#define CASE_TIMEOUT 240
#endif

/* One loss-free run of the paper scene, made once in main() and shared by
 * the cases that only read it: its directory and wham-run's exit code. */
static char clean_dir[128];
static int clean_code = -1;

/* ---- helpers that know nothing of the code under test ---- */

static void make_tmpdir(char *buf, size_t n, const char *tag) {
  ck_assert_ptr_nonnull(tmpdir_make(buf, n, "wham_test_system", tag));
}

/* fork + exec with stdout and stderr into files; -1 when fork fails. (No
 * Check assertion in these two: main() uses them before the suite runs.) */
static pid_t start(char *const argv[], const char *out_path, const char *err_path) {
  pid_t pid = fork();
  if (pid == 0) {
    int o = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int e = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) _exit(126);
    dup2(o, 1);
    dup2(e, 2);
    execv(argv[0], argv);
    _exit(127);
  }
  return pid;
}

/* The exit code, or -1 when the process could not be waited for or did not exit normally. */
static int wait_exit(pid_t pid) {
  if (pid < 0) return -1;
  int st = 0;
  while (waitpid(pid, &st, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return strdup("");
  static char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  return strdup(buf);
}

/* Run wham-run SCENE --out dir --no-replay [extra...]; returns its exit code;
 * stdout and stderr go to dir/stdout and dir/stderr. */
static int run_wham(const char *dir, const char *const *extra, int n_extra) {
  char *argv[32];
  int k = 0;
  argv[k++] = WHAM_RUN_BIN;
  argv[k++] = SCENE;
  argv[k++] = "--out";
  argv[k++] = (char *)dir;
  argv[k++] = "--no-replay";
  argv[k++] = "--timeout";
  argv[k++] = RUN_TIMEOUT;
  for (int i = 0; i < n_extra; i++) argv[k++] = (char *)extra[i];
  argv[k] = NULL;
  char o[600], e[600];
  snprintf(o, sizeof o, "%s/stdout", dir);
  snprintf(e, sizeof e, "%s/stderr", dir);
  return wait_exit(start(argv, o, e));
}

/* Every event of a log, by channel, in file order. */
typedef struct log_state {
  int64_t tick;
  double t;
  double q[5];
  int32_t ignored[3];
} log_state;

typedef struct log_summary {
  int n_states;
  log_state *states;
  int n_plans, n_trajectories, n_commands, n_end_of_run, n_scenes;
  int n_trajectories_differing; /* trajectory messages that differ from the first (a re-publication is identical) */
  int n_undecodable;
} log_summary;

static log_summary read_log(const char *path) {
  log_summary s;
  memset(&s, 0, sizeof s);
  lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
  ck_assert_msg(log != NULL, "no log at %s", path);
  int cap = 8192;
  s.states = malloc((size_t)cap * sizeof *s.states);
  lcm_eventlog_event_t *ev;
  void *first_traj = NULL;
  int32_t first_traj_len = 0;
  while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
    const wham_msg_type *ty = wham_msg_type_of(ev->data, (size_t)ev->datalen);
    if (!strcmp(ev->channel, WHAM_CHANNEL_STATE)) {
      wham_state_t m;
      if (ty != &wham_msg_state || wham_msg_decode(&wham_msg_state, ev->data, (size_t)ev->datalen, &m) != WHAM_OK) {
        s.n_undecodable++;
      } else {
        if (s.n_states == cap) {
          cap *= 2;
          s.states = realloc(s.states, (size_t)cap * sizeof *s.states);
        }
        log_state *x = &s.states[s.n_states++];
        x->tick = m.tick;
        x->t = m.t;
        double q[5] = {m.q.x, m.q.y, m.q.phi, m.q.theta[0], m.q.theta[1]};
        memcpy(x->q, q, sizeof q);
        x->ignored[0] = m.ignored_wrong_tick;
        x->ignored[1] = m.ignored_stale;
        x->ignored[2] = m.ignored_undecodable;
        wham_msg_release(&wham_msg_state, &m);
      }
    } else if (!strcmp(ev->channel, WHAM_CHANNEL_PLAN)) {
      s.n_plans += ty == &wham_msg_plan;
    } else if (!strcmp(ev->channel, WHAM_CHANNEL_TRAJECTORY)) {
      s.n_trajectories += ty == &wham_msg_trajectory;
      if (!first_traj) {
        first_traj = malloc((size_t)ev->datalen);
        memcpy(first_traj, ev->data, (size_t)ev->datalen);
        first_traj_len = ev->datalen;
      } else if (ev->datalen != first_traj_len || memcmp(ev->data, first_traj, (size_t)ev->datalen) != 0) {
        s.n_trajectories_differing++;
      }
    } else if (!strcmp(ev->channel, WHAM_CHANNEL_COMMAND)) {
      s.n_commands += ty == &wham_msg_command;
    } else if (!strcmp(ev->channel, WHAM_CHANNEL_SCENE)) {
      s.n_scenes += ty == &wham_msg_scene;
    } else if (!strcmp(ev->channel, WHAM_CHANNEL_STATUS)) {
      wham_status_t m;
      if (wham_msg_decode(&wham_msg_status, ev->data, (size_t)ev->datalen, &m) == WHAM_OK) {
        s.n_end_of_run += m.end_of_run;
        wham_msg_release(&wham_msg_status, &m);
      }
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  free(first_traj);
  return s;
}

/* The state of the largest tick (the last one of that tick in the file). */
static const log_state *last_state(const log_summary *s) {
  const log_state *best = NULL;
  for (int i = 0; i < s->n_states; i++)
    if (!best || s->states[i].tick >= best->tick) best = &s->states[i];
  return best;
}

static bool within_goal(const wham_scene *sc, const double q[5], double err[3]) {
  err[0] = fabs(q[0] - sc->goal.pose.x);
  err[1] = fabs(q[1] - sc->goal.pose.y);
  double d = fmod(q[2] - sc->goal.pose.phi, 2.0 * 3.14159265358979323846);
  if (d > 3.14159265358979323846) d -= 2.0 * 3.14159265358979323846;
  if (d < -3.14159265358979323846) d += 2.0 * 3.14159265358979323846;
  err[2] = fabs(d);
  return err[0] <= sc->goal.tolerance[0] && err[1] <= sc->goal.tolerance[1] && err[2] <= sc->goal.tolerance[2];
}

static wham_scene load_scene(void) {
  wham_scene s;
  wham_error e;
  ck_assert_msg(wham_scene_load(SCENE, &s, &e) == WHAM_OK, "%s", e.message);
  return s;
}

static bool process_gone(pid_t pid) { return kill(pid, 0) != 0 && errno == ESRCH; }

/* The pids that wham-run wrote into dir/pids (name pid per line). */
static int read_pids(const char *dir, pid_t pids[8], char names[8][32]) {
  char path[600];
  snprintf(path, sizeof path, "%s/pids", dir);
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  int n = 0, p;
  while (n < 8 && fscanf(f, "%31s %d", names[n], &p) == 2) pids[n++] = (pid_t)p;
  fclose(f);
  return n;
}

/* ---- the full run ---- */

START_TEST(full_run_through_processes) {
  const char *dir = clean_dir;
  int code = clean_code;
  char path[600];
  snprintf(path, sizeof path, "%s/stdout", dir);
  char *out = slurp(path);
  ck_assert_msg(code == 0 || code == 1, "wham-run exit %d", code);
  snprintf(path, sizeof path, "%s/run.lcmlog", dir);
  log_summary L = read_log(path);
  wham_scene sc = load_scene();
  /* the log holds the whole run: scene, plan, trajectory, every tick's state and command, the end */
  ck_assert_int_ge(L.n_scenes, 1);
  ck_assert_int_ge(L.n_plans, 1);
  /* one trajectory, generated once: a copy re-published for a late logger is the same bytes */
  ck_assert_int_ge(L.n_trajectories, 1);
  ck_assert_int_eq(L.n_trajectories_differing, 0);
  ck_assert_int_ge(L.n_end_of_run, 1);
  ck_assert_int_eq(L.n_undecodable, 0);
  const log_state *f = last_state(&L);
  ck_assert_ptr_nonnull(f);
  /* the trajectory's duration and 0.5 s of settling */
  ck_assert_int_eq(f->tick, run_fixture_ticks(&sc));
  ck_assert_int_ge(L.n_commands, f->tick);
  ck_assert_double_eq_tol(f->t, (double)f->tick * sc.plant.dt, 1e-9);
  double err[3];
  bool reached = within_goal(&sc, f->q, err);
  fprintf(stderr, "full run: exit %d, %lld ticks, final error %.4f m %.4f m %.4f rad: goal %s\n", code,
          (long long)f->tick, err[0], err[1], err[2], reached ? "reached" : "NOT reached");
  /* wham-run's verdict and summary agree with the log */
  ck_assert_int_eq(code, reached ? 0 : 1);
  ck_assert_ptr_nonnull(strstr(out, reached ? "goal: reached" : "goal: NOT reached"));
  /* and the paper scene's run does reach its goal, within the tolerance by the log's own last state */
  ck_assert_msg(reached, "the full run missed the goal: error %.4f m %.4f m %.4f rad", err[0], err[1], err[2]);
  ck_assert_int_eq(code, 0);
  ck_assert_ptr_nonnull(strstr(out, "plan: found"));
  ck_assert_ptr_nonnull(strstr(out, "mode timeline"));
  char want[128];
  snprintf(want, sizeof want, "error %.4f m, %.4f m, %.4f rad", err[0], err[1], err[2]);
  ck_assert_msg(strstr(out, want) != NULL, "summary lacks '%s':\n%s", want, out);
  free(out);
  free(L.states);
}
END_TEST

/* ---- the log replayed by lcm-logplayer ---- */

typedef struct heard {
  int n;
  int cap;
  int64_t *ticks;
} heard;

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  heard *h = user;
  wham_state_t m;
  if (wham_msg_decode(&wham_msg_state, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return;
  if (h->n < h->cap) h->ticks[h->n++] = m.tick;
  wham_msg_release(&wham_msg_state, &m);
}

START_TEST(logplayer_replay_yields_every_state_in_order) {
  const char *dir = clean_dir;
  int code = clean_code;
  ck_assert_msg(code == 0 || code == 1, "wham-run exit %d", code);
  char path[600];
  snprintf(path, sizeof path, "%s/run.lcmlog", dir);
  log_summary L = read_log(path);
  wham_scene sc;
  wham_error se;
  ck_assert_int_eq(wham_scene_load(SCENE, &sc, &se), WHAM_OK);
  ck_assert_int_gt(L.n_states, run_fixture_ticks(&sc)); /* every tick's state, and the first one twice or more */

  char url[160];
  ck_assert_int_eq(wham_node_private_url(url, sizeof url, NULL), WHAM_OK);
  char err[256];
  lcm_t *lcm = wham_node_lcm_create(url, err, sizeof err);
  ck_assert_msg(lcm != NULL, "%s", err);
  heard h = {0, L.n_states + 16, malloc((size_t)(L.n_states + 16) * sizeof(int64_t))};
  lcm_subscription_t *sub = lcm_subscribe(lcm, WHAM_CHANNEL_STATE, on_state, &h);
  lcm_subscription_set_queue_capacity(sub, 100000);
  char url_arg[200];
  snprintf(url_arg, sizeof url_arg, "--lcm-url=%s", url);
  char *argv[] = {LCM_LOGPLAYER, "--speed=4", url_arg, path, NULL};
  char o[600], e[600];
  snprintf(o, sizeof o, "%s/logplayer.out", dir);
  snprintf(e, sizeof e, "%s/logplayer.err", dir);
  pid_t pid = start(argv, o, e);
  ck_assert_int_gt(pid, 0);
  int st = 0;
  double t0 = wham_node_monotonic_s();
  while (waitpid(pid, &st, WNOHANG) == 0 && wham_node_monotonic_s() - t0 < 30.0) lcm_handle_timeout(lcm, 10);
  double t_end = wham_node_monotonic_s() + 0.5;
  while (h.n < L.n_states && wham_node_monotonic_s() < t_end) lcm_handle_timeout(lcm, 10);
  lcm_unsubscribe(lcm, sub);
  lcm_destroy(lcm);
  ck_assert_msg(WIFEXITED(st) && WEXITSTATUS(st) == 0, "lcm-logplayer failed: %s", slurp(e));
  /* every state of the log, in the log's order, and the ticks never go back */
  ck_assert_int_eq(h.n, L.n_states);
  for (int i = 0; i < h.n; i++) {
    ck_assert_int_eq(h.ticks[i], L.states[i].tick);
    if (i > 0) ck_assert_int_ge(h.ticks[i], h.ticks[i - 1]);
  }
  /* and every tick from 0 to the last is there */
  int64_t want = 0;
  for (int i = 0; i < h.n; i++)
    if (h.ticks[i] == want) want++;
  ck_assert_int_eq(want, L.states[L.n_states - 1].tick + 1);
  free(h.ticks);
  free(L.states);
}
END_TEST

/* ---- a plant killed mid-run ---- */

static void run_and_kill(const char *victim, int sig, const char *expect) {
  char dir[128];
  make_tmpdir(dir, sizeof dir, "kill");
  /* in real time the run takes 2.5 s of wall clock, long enough to hit it in the middle */
  char *argv[] = {WHAM_RUN_BIN, SCENE, "--out", dir, "--no-replay", "--timeout", RUN_TIMEOUT, "--plant-arg",
                  "--realtime", NULL};
  char o[600], e[600];
  snprintf(o, sizeof o, "%s/stdout", dir);
  snprintf(e, sizeof e, "%s/stderr", dir);
  pid_t run = start(argv, o, e);
  ck_assert_int_gt(run, 0);
  pid_t pids[8];
  char names[8][32];
  int n = 0;
  double t0 = wham_node_monotonic_s();
  while ((n = read_pids(dir, pids, names)) < 5 && wham_node_monotonic_s() - t0 < 10.0) usleep(10000);
  ck_assert_int_eq(n, 5);
  usleep(800000);
  pid_t target = 0;
  for (int i = 0; i < n; i++)
    if (!strcmp(names[i], victim)) target = pids[i];
  ck_assert_int_gt(target, 0);
  ck_assert_int_eq(kill(target, sig), 0);
  int code = wait_exit(run);
  char *msg = slurp(e);
  ck_assert_msg(code == 1, "wham-run exit %d after %s got signal %d:\n%s", code, victim, sig, msg);
  ck_assert_msg(strstr(msg, expect) != NULL, "stderr lacks '%s':\n%s", expect, msg);
  for (int i = 0; i < n; i++) ck_assert_msg(process_gone(pids[i]), "%s (pid %d) is still there", names[i], (int)pids[i]);
  free(msg);
}

START_TEST(plant_killed_fails_cleanly) {
  run_and_kill("wham-plant", SIGKILL, "wham-plant was killed by signal 9");
}
END_TEST

START_TEST(run_interrupted_leaves_no_child) {
  run_and_kill("wham-run", SIGINT, "interrupted by signal 2");
}
END_TEST

/* ---- a lossy link ---- */

START_TEST(lossy_link_same_final_state) {
  char d1[128];
  const char *d0 = clean_dir;
  make_tmpdir(d1, sizeof d1, "lossy");
  int c0 = clean_code;
  /* a short re-send time keeps the test quick: about 500 commands are lost */
  const char *lossy[] = {"--plant-arg", "--drop-commands", "--plant-arg", "0.2",
                         "--plant-arg", "--resend", "--plant-arg", "0.005"};
  int c1 = run_wham(d1, lossy, 8);
  ck_assert_int_eq(c0, c1);
  char p0[600], p1[600];
  snprintf(p0, sizeof p0, "%s/run.lcmlog", d0);
  snprintf(p1, sizeof p1, "%s/run.lcmlog", d1);
  log_summary L0 = read_log(p0), L1 = read_log(p1);
  const log_state *f0 = last_state(&L0), *f1 = last_state(&L1);
  ck_assert_int_eq(f0->tick, f1->tick);
  for (int i = 0; i < 5; i++) ck_assert_msg(f0->q[i] == f1->q[i], "q[%d]: %.17g vs %.17g", i, f0->q[i], f1->q[i]);
  /* lock-step over the lossy link: commands were lost (the plant re-sent states), each tick still came once in order */
  ck_assert_int_gt(L1.n_states, L0.n_states + 200);
  int64_t prev = -1;
  for (int i = 0; i < L1.n_states; i++) {
    ck_assert_int_ge(L1.states[i].tick, prev);
    ck_assert_int_le(L1.states[i].tick, prev + 1);
    prev = L1.states[i].tick;
  }
  fprintf(stderr, "lossy link: %d states logged against %d without loss, same final state at tick %lld\n",
          L1.n_states, L0.n_states, (long long)f1->tick);
  free(L0.states);
  free(L1.states);
}
END_TEST

/* ---- the processes against the library alone ---- */

static void compare_with_library(const char *tag, const char *mu) {
  char own[128];
  const char *dir = clean_dir;
  int code = clean_code;
  if (mu) {
    make_tmpdir(own, sizeof own, tag);
    const char *extra[] = {"--mu", mu};
    code = run_wham(own, extra, 2);
    dir = own;
  }
  ck_assert_msg(code == 0 || code == 1, "wham-run exit %d", code);
  char path[600];
  snprintf(path, sizeof path, "%s/run.lcmlog", dir);
  log_summary L = read_log(path);
  const log_state *f = last_state(&L);
  wham_scene sc = load_scene();
  wham_sim_options so = wham_sim_options_default(&sc);
  if (mu && !strcmp(mu, "random")) so.friction = WHAM_SIM_MU_RANDOM;
  else if (mu) {
    so.friction = WHAM_SIM_MU_FIXED;
    so.mu = atof(mu);
  }
  double q[5];
  run_fixture_library_run(&sc, &so, f->tick, q);
  for (int i = 0; i < 5; i++)
    ck_assert_msg(q[i] == f->q[i], "%s: q[%d] through the processes %.17g, library alone %.17g", tag, i, f->q[i], q[i]);
  free(L.states);
}

START_TEST(processes_equal_library_nominal_mu) { compare_with_library("lib_nominal", NULL); }
END_TEST

START_TEST(processes_equal_library_random_mu) { compare_with_library("lib_random", "random"); }
END_TEST


/* ---- wham-trajectory with the plan from a log ---- */

typedef struct last_heard {
  int64_t tick;
  double q[5];
} last_heard;

static void on_last_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  last_heard *h = user;
  wham_state_t m;
  if (wham_msg_decode(&wham_msg_state, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return;
  if (m.tick >= h->tick) {
    h->tick = m.tick;
    double q[5] = {m.q.x, m.q.y, m.q.phi, m.q.theta[0], m.q.theta[1]};
    memcpy(h->q, q, sizeof q);
  }
  wham_msg_release(&wham_msg_state, &m);
}

START_TEST(plan_from_log_gives_the_same_run) {
  char path[600];
  snprintf(path, sizeof path, "%s/run.lcmlog", clean_dir);
  log_summary L = read_log(path);
  const log_state *f = last_state(&L);
  ck_assert_ptr_nonnull(f);
  char url[160];
  ck_assert_int_eq(wham_node_private_url(url, sizeof url, NULL), WHAM_OK);
  char err[256];
  lcm_t *lcm = wham_node_lcm_create(url, err, sizeof err);
  ck_assert_msg(lcm != NULL, "%s", err);
  last_heard h = {-1, {0}};
  lcm_subscription_t *sub = lcm_subscribe(lcm, WHAM_CHANNEL_STATE, on_last_state, &h);
  lcm_subscription_set_queue_capacity(sub, 100000);
  char dir[128];
  make_tmpdir(dir, sizeof dir, "planlog");
  char po[600], pe[600], to[600], te[600];
  snprintf(po, sizeof po, "%s/plant.out", dir);
  snprintf(pe, sizeof pe, "%s/plant.err", dir);
  snprintf(to, sizeof to, "%s/traj.out", dir);
  snprintf(te, sizeof te, "%s/traj.err", dir);
  char *plant[] = {WHAM_PLANT_BIN, SCENE, "--lcm-url", url, NULL};
  char *traj[] = {WHAM_TRAJECTORY_BIN, SCENE, "--lcm-url", url, "--plan-log", path, NULL};
  pid_t pp = start(plant, po, pe), tp = start(traj, to, te);
  ck_assert(pp > 0 && tp > 0);
  int st = 0;
  while (waitpid(tp, &st, WNOHANG) == 0) lcm_handle_timeout(lcm, 10);
  int pcode = -1;
  double t_end = wham_node_monotonic_s() + 5.0;
  while (wham_node_monotonic_s() < t_end) {
    lcm_handle_timeout(lcm, 10);
    int ps = 0;
    if (waitpid(pp, &ps, WNOHANG) == pp) {
      pcode = WIFEXITED(ps) ? WEXITSTATUS(ps) : -1;
      break;
    }
  }
  if (pcode < 0) {
    kill(pp, SIGKILL);
    waitpid(pp, NULL, 0);
  }
  /* the plant's last states may still wait in the socket (this process lags
   * behind the plant on a loaded machine): read until 0.3 s pass in silence */
  while (lcm_handle_timeout(lcm, 300) > 0) {
  }
  lcm_unsubscribe(lcm, sub);
  lcm_destroy(lcm);
  ck_assert_msg(pcode == 0, "wham-plant did not stop by itself at the end of the run: %s", slurp(pe));
  ck_assert_msg(WIFEXITED(st) && (int)WEXITSTATUS(st) == clean_code, "wham-trajectory: %s", slurp(te));
  ck_assert_int_eq(h.tick, f->tick);
  for (int i = 0; i < 5; i++) ck_assert_msg(h.q[i] == f->q[i], "q[%d]: %.17g vs %.17g", i, h.q[i], f->q[i]);
  free(L.states);
}
END_TEST

/* ---- conversions ---- */

/* The path rebuilt from an encoded and decoded plan message is the planner's. */
START_TEST(plan_message_rebuilds_the_path) {
  wham_scene sc = load_scene();
  wham_plan_options po = wham_plan_options_from_scene(&sc);
  wham_planner *p = NULL;
  ck_assert_int_eq(wham_planner_create(&sc, &po, &p), WHAM_OK);
  wham_plan_report pr;
  ck_assert_int_eq(wham_planner_run(p, &pr), WHAM_OK);
  ck_assert_int_eq(pr.outcome, WHAM_PLAN_FOUND);
  wham_plan_t m;
  ck_assert_int_eq(wham_convert_plan_to_msg(p, sc.name, po.seed, 1.0, &m), WHAM_OK);
  void *buf = NULL;
  size_t len = 0;
  ck_assert_int_eq(wham_msg_encode(&wham_msg_plan, &m, &buf, &len), WHAM_OK);
  wham_plan_t d;
  ck_assert_int_eq(wham_msg_decode(&wham_msg_plan, buf, len, &d), WHAM_OK);
  free(buf);
  wham_subgoal path[64];
  int n = 0;
  ck_assert_int_eq(wham_convert_path_from_msg(&sc, &d, &po, path, 64, &n), WHAM_OK);
  int np = 0;
  const int *ids = wham_planner_path(p, &np);
  ck_assert_int_eq(n, np);
  int five_contact_parents = 0;
  for (int k = 0; k < n; k++) {
    const wham_subgoal *g = wham_planner_subgoal(p, ids[k]);
    ck_assert_int_eq(path[k].id, g->id);
    ck_assert_int_eq(path[k].n_contacts, g->n_contacts);
    ck_assert(memcmp(&path[k].q, &g->q, sizeof g->q) == 0);
    if (k > 0) {
      ck_assert_int_eq(path[k].finger, g->finger);
      ck_assert_int_eq(path[k].direction, g->direction);
      for (int i = 0; i < 4; i++) ck_assert_int_eq(path[k].edge_contacts[i], g->edge_contacts[i]);
      five_contact_parents += path[k - 1].n_contacts == 5;
    }
    for (int i = 0; i < g->n_contacts; i++) {
      const wham_contact *a = &path[k].contacts[i], *b = &g->contacts[i];
      ck_assert(a->body == b->body && a->kind == b->kind && a->object_feature == b->object_feature &&
                a->body_feature == b->body_feature && a->body_index == b->body_index);
      ck_assert_double_eq_tol(a->point.x, b->point.x, 1e-12);
      ck_assert_double_eq_tol(a->point.y, b->point.y, 1e-12);
      ck_assert_double_eq_tol(a->normal.x, b->normal.x, 1e-12);
      ck_assert_double_eq_tol(a->normal.y, b->normal.y, 1e-12);
    }
  }
  ck_assert_int_gt(five_contact_parents, 0); /* the case where the message leaves the kept contacts open */
  /* a path that does not follow its parents is refused */
  d.path[1] = d.path[0];
  ck_assert_int_eq(wham_convert_path_from_msg(&sc, &d, &po, path, 64, &n), WHAM_ERR_PARSE);
  d.found = false;
  ck_assert_int_eq(wham_convert_path_from_msg(&sc, &d, &po, path, 64, &n), WHAM_ERR_INFEASIBLE);
  wham_msg_release(&wham_msg_plan, &d);
  wham_convert_plan_release(&m);
  wham_planner_destroy(p);
}
END_TEST

/* A state goes to a message and back unchanged; a command carries the references. */
START_TEST(state_and_command_round_trip) {
  wham_scene sc = load_scene();
  wham_status st;
  wham_sim *sim = wham_sim_create(&sc, NULL, &st);
  ck_assert_ptr_nonnull(sim);
  double tau[2] = {0.3, -0.2};
  for (int i = 0; i < 20; i++) ck_assert_int_eq(wham_sim_step(sim, tau), WHAM_OK);
  wham_sim_state s = wham_sim_get_state(sim);
  const wham_sim_contact *c = NULL;
  int nc = wham_sim_contacts(sim, &c);
  wham_contact_t buf[WHAM_MSG_MAX_CONTACTS];
  wham_state_t m;
  ck_assert_int_eq(wham_convert_state_to_msg(&s, c, nc, buf, WHAM_MSG_MAX_CONTACTS, &m), WHAM_OK);
  ck_assert_int_eq(m.num_contacts, nc);
  void *enc = NULL;
  size_t len = 0;
  ck_assert_int_eq(wham_msg_encode(&wham_msg_state, &m, &enc, &len), WHAM_OK);
  wham_state_t d;
  ck_assert_int_eq(wham_msg_decode(&wham_msg_state, enc, len, &d), WHAM_OK);
  free(enc);
  wham_sim_state back;
  ck_assert_int_eq(wham_convert_state_from_msg(&d, &back), WHAM_OK);
  ck_assert_int_eq(back.tick, 20);
  ck_assert(back.t == s.t && memcmp(&back.q, &s.q, sizeof s.q) == 0);
  ck_assert(memcmp(back.x_dot, s.x_dot, sizeof s.x_dot) == 0 && memcmp(back.theta_dot, s.theta_dot, sizeof s.theta_dot) == 0);
  for (int i = 0; i < nc; i++) {
    ck_assert_int_eq(d.contacts[i].body, (int)c[i].contact.body);
    ck_assert(d.contacts[i].p_n == c[i].p_n);
    ck_assert_int_eq(d.contacts[i].mode, (int)c[i].mode);
  }
  wham_msg_release(&wham_msg_state, &d);
  /* a state whose buffer is too small keeps what fits */
  ck_assert_int_eq(wham_convert_state_to_msg(&s, c, nc, buf, 1, &m), WHAM_OK);
  ck_assert_int_eq(m.num_contacts, nc < 1 ? nc : 1);
  d.tick = -1;
  ck_assert_int_eq(wham_convert_state_from_msg(&d, &back), WHAM_ERR_INVALID_ARG);
  wham_traj_command cmd = {{1.5, -0.5}, 7, WHAM_RIGHT, 2.0, -0.25, WHAM_TRAJ_DYNAMIC};
  wham_command_t cm = wham_convert_command_to_msg(&cmd, 0.4, 42);
  ck_assert_int_eq(cm.tick, 42);
  ck_assert(cm.tau[0] == 1.5 && cm.tau[1] == -0.5);
  ck_assert(cm.theta_ref[1] == 2.0 && cm.theta_dot_ref[1] == -0.25 && isnan(cm.theta_ref[0]));
  ck_assert(cm.tau_ff[1] == 0.4 && cm.tau_ff[0] == 1.5);
  ck_assert_int_eq(cm.mode, WHAM_TRAJECTORY_T_MODE_DYNAMIC);
  ck_assert_int_eq(cm.vel_finger, 1);
  wham_sim_destroy(sim);
}
END_TEST

int main(void) {
  if (!tmpdir_make(clean_dir, sizeof clean_dir, "wham_test_system", "clean")) {
    perror("test_system: mkdtemp");
    return 1;
  }
  clean_code = run_wham(clean_dir, NULL, 0);
  Suite *s = suite_create("system");
  TCase *conv = tcase_create("convert");
  tcase_set_timeout(conv, 60);
  tcase_add_test(conv, plan_message_rebuilds_the_path);
  tcase_add_test(conv, state_and_command_round_trip);
  suite_add_tcase(s, conv);
  TCase *proc = tcase_create("processes");
  tcase_set_timeout(proc, CASE_TIMEOUT);
  tcase_add_test(proc, full_run_through_processes);
  tcase_add_test(proc, logplayer_replay_yields_every_state_in_order);
  tcase_add_test(proc, plant_killed_fails_cleanly);
  tcase_add_test(proc, run_interrupted_leaves_no_child);
  tcase_add_test(proc, lossy_link_same_final_state);
  tcase_add_test(proc, processes_equal_library_nominal_mu);
  tcase_add_test(proc, processes_equal_library_random_mu);
  tcase_add_test(proc, plan_from_log_gives_the_same_run);
  suite_add_tcase(s, proc);
  SRunner *r = srunner_create(s);
  srunner_run_all(r, CK_NORMAL);
  int failed = srunner_ntests_failed(r);
  srunner_free(r);
  return failed ? 1 : 0;
}
