/* test_faults.c: the processes of a run against faults on the bus, each
 * case a ctest of its own (CK_RUN_CASE) on its own private URLs:
 *
 *  reorder_duplicate     commands reordered and duplicated by a relay between
 *                        controller and plant: the same final state, bit for bit;
 *  plant_restart         the plant killed mid-run and a new one started: the
 *                        run is aborted with a clear message, the new plant is
 *                        never driven;
 *  run_second_plant      the same through wham-run: exit 1, outcome aborted;
 *  plan_twice_same       the same plan published again mid-run (as a planner
 *                        started again would): ignored, the same final state;
 *  plan_twice_different  another plan (seed 2) published mid-run: the run is
 *                        aborted, never mixing the two;
 *  logger_late           a logger started mid-run: its log still holds scene,
 *                        plan and trajectory, ends in the run's final state and
 *                        wham-replay reads and checks it.
 *
 * Nothing waits without a limit, and every process started is checked gone
 * at the end (children of a failing case die with it: PR_SET_PDEATHSIG).
 * The reference final state comes from the library alone (planner,
 * trajectory, controller and simulator in this process), computed once the
 * processes are done, so that the test never lags behind the bus it watches. */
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
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "wham/plan.h"
#include "wham/scene.h"
#include "wham/sim.h"
#include "wham/traj.h"
#include "wham_channels.h"
#include "wham_convert.h"
#include "wham_msg.h"
#include "run_fixture.h"
#include "tmpdir.h"
#include "wham_node.h"

#define SCENE WHAM_SCENES "/paper_hexagon.yaml"

#ifdef WHAM_SANITIZED
#define SLOW 10.0
#else
#define SLOW 1.0
#endif

/* ---- processes ---- */

typedef struct proc {
  pid_t pid;
  char name[32];
  char out[200], err[200];
  int code; /* exit code once waited for; -1 not (yet) */
} proc;

static void make_tmpdir(char *buf, size_t n, const char *tag) {
  ck_assert_ptr_nonnull(tmpdir_make(buf, n, "wham_test_faults", tag));
}

/* fork + exec argv (argv[0] a path) with stdout and stderr into dir/name.out, .err. */
static void start(proc *p, const char *dir, const char *name, char *const argv[]) {
  memset(p, 0, sizeof *p);
  p->code = -1;
  snprintf(p->name, sizeof p->name, "%s", name);
  snprintf(p->out, sizeof p->out, "%s/%s.out", dir, name);
  snprintf(p->err, sizeof p->err, "%s/%s.err", dir, name);
  pid_t parent = getpid();
  p->pid = fork();
  ck_assert_int_ge(p->pid, 0);
  if (p->pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL); /* a failing case takes its processes with it */
    if (getppid() != parent) _exit(126);
    int o = open(p->out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int e = open(p->err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) _exit(126);
    dup2(o, 1);
    dup2(e, 2);
    execv(argv[0], argv);
    _exit(127);
  }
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

/* Wait up to timeout_s for p to exit, handling lcm (may be NULL) meanwhile;
 * returns its exit code, or -1 when it did not exit in time (then it is killed). */
static int wait_for(proc *p, double timeout_s, lcm_t *lcm) {
  if (p->code >= 0) return p->code;
  double until = wham_node_monotonic_s() + timeout_s * SLOW;
  for (;;) {
    int st = 0;
    pid_t r = waitpid(p->pid, &st, WNOHANG);
    if (r == p->pid) {
      p->code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
      return p->code;
    }
    if (wham_node_monotonic_s() > until) {
      kill(p->pid, SIGKILL);
      waitpid(p->pid, NULL, 0);
      p->code = 999;
      return -1;
    }
    if (lcm) lcm_handle_timeout(lcm, 5);
    else usleep(5000);
  }
}

/* Every process waited for and gone. */
static void assert_all_gone(proc *ps, int n) {
  for (int i = 0; i < n; i++) {
    if (ps[i].pid <= 0) continue;
    ck_assert_msg(ps[i].code >= 0 && ps[i].code != 999, "%s (pid %d) did not exit by itself: %s", ps[i].name,
                  (int)ps[i].pid, slurp(ps[i].err));
    ck_assert_msg(kill(ps[i].pid, 0) != 0 && errno == ESRCH, "%s (pid %d) is still there", ps[i].name,
                  (int)ps[i].pid);
  }
}

/* ---- the bus, as the test hears it ---- */

typedef struct heard {
  int64_t tick;   /* the largest state tick heard, -1 none */
  double q[5];    /* its configuration */
  int32_t ignored[3];
  int64_t states;
} heard;

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  heard *h = user;
  wham_state_t m;
  if (wham_msg_decode(&wham_msg_state, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return;
  h->states++;
  if (m.tick >= h->tick) {
    h->tick = m.tick;
    double q[5] = {m.q.x, m.q.y, m.q.phi, m.q.theta[0], m.q.theta[1]};
    memcpy(h->q, q, sizeof q);
    h->ignored[0] = m.ignored_wrong_tick;
    h->ignored[1] = m.ignored_stale;
    h->ignored[2] = m.ignored_undecodable;
  }
  wham_msg_release(&wham_msg_state, &m);
}

typedef struct bus {
  char url[160];
  lcm_t *lcm;
  lcm_subscription_t *sub;
  heard h;
} bus;

static void bus_open(bus *b) {
  memset(b, 0, sizeof *b);
  ck_assert_int_eq(wham_node_private_url(b->url, sizeof b->url, NULL), WHAM_OK);
  char err[256];
  b->lcm = wham_node_lcm_create(b->url, err, sizeof err);
  ck_assert_msg(b->lcm != NULL, "%s", err);
  b->h.tick = -1;
  b->sub = lcm_subscribe(b->lcm, WHAM_CHANNEL_STATE, on_state, &b->h);
  lcm_subscription_set_queue_capacity(b->sub, 100000);
}

static void bus_close(bus *b) {
  lcm_unsubscribe(b->lcm, b->sub);
  lcm_destroy(b->lcm);
}

/* Handle the bus until a state of tick >= tick was heard; false after timeout_s. */
static bool wait_tick(bus *b, int64_t tick, double timeout_s) {
  double until = wham_node_monotonic_s() + timeout_s * SLOW;
  while (b->h.tick < tick) {
    if (wham_node_monotonic_s() > until) return false;
    lcm_handle_timeout(b->lcm, 5);
  }
  return true;
}

/* Go on handling the bus for s seconds (the last states of a run). */
static void listen_for(bus *b, double s) {
  double until = wham_node_monotonic_s() + s;
  while (wham_node_monotonic_s() < until) lcm_handle_timeout(b->lcm, 5);
}

/* ---- the reference: the library alone ---- */

static wham_scene load_scene(void) {
  wham_scene s;
  wham_error e;
  ck_assert_msg(wham_scene_load(SCENE, &s, &e) == WHAM_OK, "%s", e.message);
  return s;
}

/* The length of a whole run of the paper scene, in plant ticks. */
static int64_t run_fixture_ticks_of_scene(void) {
  wham_scene sc = load_scene();
  return run_fixture_ticks(&sc);
}

/* The state after `ticks` steps of the paper scene, planned with the scene's
 * seed, at the nominal friction: exactly what the processes compute. */
static void library_run(int64_t ticks, double q[5]) {
  wham_scene sc = load_scene();
  wham_sim_options so = wham_sim_options_default(&sc);
  run_fixture_library_run(&sc, &so, ticks, q);
}

/* wham-trajectory's exit code for a run that ends in q: 0 within the goal, 1 not. */
static int expected_code(const double q[5]) {
  wham_scene sc = load_scene();
  wham_config c = {q[0], q[1], q[2], {q[3], q[4]}};
  return wham_plan_at_goal(&sc, &c) ? 0 : 1;
}

static void assert_same_state(const char *what, const double got[5], const double want[5]) {
  for (int i = 0; i < 5; i++)
    ck_assert_msg(got[i] == want[i], "%s: q[%d] %.17g, the library alone %.17g", what, i, got[i], want[i]);
}

/* A number that follows `key` in text, or -1. */
static long long number_after(const char *text, const char *key) {
  const char *p = strstr(text, key);
  return p ? atoll(p + strlen(key)) : -1;
}

/* The number right before `key` in text ("... 12 stale, ..."), or -1. */
static long long number_before(const char *text, const char *key) {
  const char *p = strstr(text, key);
  if (!p) return -1;
  while (p > text && p[-1] == ' ') p--;
  while (p > text && p[-1] >= '0' && p[-1] <= '9') p--;
  return atoll(p);
}

/* ---- reordered and duplicated commands ---- */

START_TEST(reorder_duplicate) {
  char dir[128];
  make_tmpdir(dir, sizeof dir, "relay");
  bus ctl, pl; /* the controller's URL (heard by the test) and the plant's */
  bus_open(&ctl);
  bus_open(&pl);
  char *relay[] = {WHAM_FAULT_RELAY_BIN, "--controller-url", ctl.url, "--plant-url", pl.url, "--reorder", "0.1",
                   "--duplicate", "0.1", "--seed", "7", "--timeout", "300", NULL};
  char *plant[] = {WHAM_PLANT_BIN, SCENE, "--lcm-url", pl.url, "--resend", "0.005", "--idle-timeout", "300", NULL};
  char *traj[] = {WHAM_TRAJECTORY_BIN, SCENE, "--lcm-url", ctl.url, NULL};
  char *planner[] = {WHAM_PLANNER_BIN, SCENE, "--lcm-url", ctl.url, NULL};
  proc ps[4];
  start(&ps[0], dir, "relay", relay);
  start(&ps[1], dir, "plant", plant);
  start(&ps[2], dir, "trajectory", traj);
  start(&ps[3], dir, "planner", planner);
  int tc = wait_for(&ps[2], 60, ctl.lcm);
  for (int i = 0; i < 4; i++) wait_for(&ps[i], 10, ctl.lcm);
  listen_for(&ctl, 0.1);
  double want[5];
  library_run(run_fixture_ticks_of_scene(), want);
  assert_all_gone(ps, 4);
  char *terr = slurp(ps[2].err), *perr = slurp(ps[1].err), *rerr = slurp(ps[0].err);
  ck_assert_msg(tc == expected_code(want), "wham-trajectory exit %d: %s", tc, terr);
  ck_assert_int_eq(ps[1].code, 0);
  ck_assert_int_eq(ps[0].code, 0);
  /* the run over the faulty link ends where the library does, bit for bit */
  ck_assert_int_eq(ctl.h.tick, run_fixture_ticks_of_scene());
  assert_same_state("over a reordering, duplicating link", ctl.h.q, want);
  /* the relay did disturb the link: the plant saw every delivered command and
   * applied exactly one per tick, every other one a stale copy */
  long long delivered = number_before(rerr, "delivered ("), dup = number_before(rerr, "duplicated"),
            reo = number_before(rerr, "reordered"), behind = number_before(rerr, "delivered behind");
  long long ticks = number_after(perr, "after "), stale = number_before(perr, "stale"),
            wrong = number_before(perr, "wrong tick");
  fprintf(stderr, "reorder_duplicate: %lld commands delivered, %lld duplicated, %lld reordered, %lld behind a newer "
          "tick; the plant: %lld ticks, %lld stale, %lld wrong tick\n", delivered, dup, reo, behind, ticks, stale, wrong);
  ck_assert_int_gt(dup, 100);
  ck_assert_int_gt(reo, 100);
  ck_assert_int_gt(behind, 100);
  ck_assert_int_eq(ticks, run_fixture_ticks_of_scene());
  ck_assert_int_eq(wrong, 0);
  ck_assert_int_eq(ticks + stale, delivered);
  free(terr);
  free(perr);
  free(rerr);
  bus_close(&ctl);
  bus_close(&pl);
}
END_TEST

/* ---- a plant restarted mid-run ---- */

START_TEST(plant_restart) {
  char dir[128];
  make_tmpdir(dir, sizeof dir, "restart");
  bus b;
  bus_open(&b);
  /* a paced plant makes the run last 2.5 s, long enough to kill it in the middle */
  char *plant1[] = {WHAM_PLANT_BIN, SCENE, "--lcm-url", b.url, "--pace", "0.001", NULL};
  char *plant2[] = {WHAM_PLANT_BIN, SCENE, "--lcm-url", b.url, "--idle-timeout", "60", NULL};
  char *traj[] = {WHAM_TRAJECTORY_BIN, SCENE, "--lcm-url", b.url, NULL};
  char *planner[] = {WHAM_PLANNER_BIN, SCENE, "--lcm-url", b.url, NULL};
  proc ps[4];
  start(&ps[0], dir, "plant1", plant1);
  start(&ps[1], dir, "trajectory", traj);
  start(&ps[2], dir, "planner", planner);
  ck_assert_msg(wait_tick(&b, 500, 30), "the run did not reach tick 500 (last %lld)", (long long)b.h.tick);
  ck_assert_int_eq(kill(ps[0].pid, SIGKILL), 0);
  wait_for(&ps[0], 5, NULL);
  int64_t at = b.h.tick;
  start(&ps[3], dir, "plant2", plant2);
  int tc = wait_for(&ps[1], 20, b.lcm);
  for (int i = 0; i < 4; i++) wait_for(&ps[i], 10, b.lcm);
  char *terr = slurp(ps[1].err), *p2err = slurp(ps[3].err);
  fprintf(stderr, "plant_restart: killed at tick %lld; %s", (long long)at, terr);
  ck_assert_msg(tc == 1, "wham-trajectory exit %d: %s", tc, terr);
  ck_assert_msg(strstr(terr, "run aborted: the plant restarted mid-run") != NULL, "%s", terr);
  /* the new plant stopped at the end of the run and was never driven from the middle of the old run */
  ck_assert_msg(ps[3].code == 0, "the new plant: exit %d: %s", ps[3].code, p2err);
  ck_assert_msg(strstr(p2err, "end of run after 0 ticks") != NULL, "%s", p2err);
  ck_assert_int_eq(ps[2].code, 0);
  ck_assert_int_eq(ps[0].code, 128 + SIGKILL);
  assert_all_gone(ps, 4);
  free(terr);
  free(p2err);
  bus_close(&b);
}
END_TEST

/* The same seen from wham-run: a second plant joins its private URL mid-run. */
START_TEST(run_second_plant) {
  char dir[128];
  make_tmpdir(dir, sizeof dir, "run2");
  char *run[] = {WHAM_RUN_BIN, SCENE, "--out", dir, "--no-replay", "--timeout", "300", "--plant-arg", "--pace",
                 "--plant-arg", "0.001", NULL};
  proc ps[6];
  start(&ps[0], dir, "wham-run", run);
  /* the URL from wham-run's progress lines, the children from its pids file */
  char url[200] = "";
  double until = wham_node_monotonic_s() + 10 * SLOW;
  while (!url[0] && wham_node_monotonic_s() < until) {
    char *e = slurp(ps[0].err);
    const char *u = strstr(e, "private LCM URL ");
    if (u && sscanf(u + 16, "%199s", url) != 1) url[0] = 0;
    free(e);
    usleep(10000);
  }
  ck_assert_msg(url[0], "wham-run named no URL");
  char path[300];
  snprintf(path, sizeof path, "%s/pids", dir);
  int n = 0;
  pid_t pids[5];
  char names[5][32];
  while (n < 5 && wham_node_monotonic_s() < until + 10 * SLOW) {
    FILE *f = fopen(path, "r");
    n = 0;
    int p;
    while (f && n < 5 && fscanf(f, "%31s %d", names[n], &p) == 2) pids[n++] = (pid_t)p;
    if (f) fclose(f);
    usleep(10000);
  }
  ck_assert_int_eq(n, 5);
  /* wait for the run to be under way, on wham-run's own URL */
  char err[256];
  lcm_t *lcm = wham_node_lcm_create(url, err, sizeof err);
  ck_assert_msg(lcm != NULL, "%s", err);
  heard h = {-1, {0}, {0}, 0};
  lcm_subscription_t *sub = lcm_subscribe(lcm, WHAM_CHANNEL_STATE, on_state, &h);
  until = wham_node_monotonic_s() + 30 * SLOW;
  while (h.tick < 300 && wham_node_monotonic_s() < until) lcm_handle_timeout(lcm, 5);
  ck_assert_msg(h.tick >= 300, "the run did not reach tick 300");
  char *plant2[] = {WHAM_PLANT_BIN, SCENE, "--lcm-url", url, "--idle-timeout", "60", NULL};
  start(&ps[1], dir, "plant2", plant2);
  int code = wait_for(&ps[0], 30, lcm);
  wait_for(&ps[1], 10, lcm);
  lcm_unsubscribe(lcm, sub);
  lcm_destroy(lcm);
  char *out = slurp(ps[0].out), *e = slurp(ps[0].err);
  fprintf(stderr, "run_second_plant: %s", out);
  ck_assert_msg(code == 1, "wham-run exit %d: %s", code, e);
  ck_assert_msg(strstr(out, "run failed (aborted): wham-trajectory: run aborted: the plant restarted mid-run"), "%s", out);
  ck_assert_msg(ps[1].code == 0, "the second plant: exit %d", ps[1].code);
  for (int i = 0; i < n; i++)
    ck_assert_msg(kill(pids[i], 0) != 0 && errno == ESRCH, "%s (pid %d) is still there", names[i], (int)pids[i]);
  assert_all_gone(ps, 2);
  free(out);
  free(e);
}
END_TEST

/* ---- a plan published twice ---- */

/* The plan message wham-planner publishes for the scene and seed, made here by the library. */
static wham_plan_t plan_message(uint64_t seed) {
  wham_scene sc = load_scene();
  wham_plan_options po = wham_plan_options_from_scene(&sc);
  po.seed = seed;
  wham_planner *p = NULL;
  ck_assert_int_eq(wham_planner_create(&sc, &po, &p), WHAM_OK);
  wham_plan_report pr;
  ck_assert_int_eq(wham_planner_run(p, &pr), WHAM_OK);
  wham_plan_t m;
  ck_assert_int_eq(wham_convert_plan_to_msg(p, sc.name, po.seed, 12.5, &m), WHAM_OK);
  wham_planner_destroy(p);
  return m;
}

/* Mid-run, the plan of seed2 is published three times more on WHAM_PLAN, with new times, as a
 * planner started again (or one that repeats itself) would: the same plan (seed 1) is ignored,
 * another one aborts the run. */
static void plan_twice(uint64_t seed2, bool same) {
  char dir[128];
  make_tmpdir(dir, sizeof dir, same ? "plan_same" : "plan_diff");
  bus b;
  bus_open(&b);
  char *plant[] = {WHAM_PLANT_BIN, SCENE, "--lcm-url", b.url, "--pace", "0.001", NULL};
  char *traj[] = {WHAM_TRAJECTORY_BIN, SCENE, "--lcm-url", b.url, NULL};
  char *planner[] = {WHAM_PLANNER_BIN, SCENE, "--lcm-url", b.url, NULL};
  wham_plan_t again = plan_message(seed2); /* before the run: the test must not lag behind the bus */
  proc ps[3];
  start(&ps[0], dir, "plant", plant);
  start(&ps[1], dir, "trajectory", traj);
  start(&ps[2], dir, "planner", planner);
  ck_assert_msg(wait_tick(&b, 300, 60), "the run did not reach tick 300 (last %lld)", (long long)b.h.tick);
  int64_t at = b.h.tick;
  for (int i = 0; i < 3; i++) {
    again.utime = wham_node_now_us();
    ck_assert_int_eq(wham_node_publish(b.lcm, WHAM_CHANNEL_PLAN, &wham_msg_plan, &again), WHAM_OK);
    listen_for(&b, 0.01);
  }
  wham_convert_plan_release(&again);
  int tc = wait_for(&ps[1], 30, b.lcm);
  for (int i = 0; i < 3; i++) wait_for(&ps[i], 10, b.lcm);
  listen_for(&b, 0.1);
  double want[5];
  library_run(run_fixture_ticks_of_scene(), want);
  char *terr = slurp(ps[1].err);
  fprintf(stderr, "plan_twice (%s): published again at tick %lld; %s", same ? "same" : "different", (long long)at, terr);
  if (same) {
    ck_assert_msg(tc == expected_code(want), "wham-trajectory exit %d: %s", tc, terr);
    ck_assert_int_ge(number_before(terr, "repeated plans ignored"), 3);
    ck_assert_int_eq(b.h.tick, run_fixture_ticks_of_scene());
    assert_same_state("with the plan published twice", b.h.q, want);
  } else {
    ck_assert_msg(tc == 1, "wham-trajectory exit %d: %s", tc, terr);
    ck_assert_msg(strstr(terr, "run aborted: a second, different plan on WHAM_PLAN") != NULL, "%s", terr);
    ck_assert_msg(strstr(terr, "seed 2") != NULL, "%s", terr);
    ck_assert_int_lt(b.h.tick, run_fixture_ticks_of_scene()); /* stopped mid-run */
  }
  ck_assert_int_eq(ps[0].code, 0); /* the plant stopped at the end of the run */
  ck_assert_msg(ps[2].code == 0, "wham-planner exit %d: %s", ps[2].code, slurp(ps[2].err));
  assert_all_gone(ps, 3);
  free(terr);
  bus_close(&b);
}

START_TEST(plan_twice_same) { plan_twice(1, true); }
END_TEST

START_TEST(plan_twice_different) { plan_twice(2, false); }
END_TEST

/* ---- a logger started late ---- */

START_TEST(logger_late) {
  char dir[128];
  make_tmpdir(dir, sizeof dir, "late");
  bus b;
  bus_open(&b);
  char log[300];
  snprintf(log, sizeof log, "%s/late.lcmlog", dir);
  char *plant[] = {WHAM_PLANT_BIN, SCENE, "--lcm-url", b.url, "--pace", "0.001", NULL};
  char *traj[] = {WHAM_TRAJECTORY_BIN, SCENE, "--lcm-url", b.url, NULL};
  char *planner[] = {WHAM_PLANNER_BIN, SCENE, "--lcm-url", b.url, NULL};
  char *logger[] = {WHAM_LOGGER_BIN, "--lcm-url", b.url, "--out", log, "--timeout", "120", NULL};
  proc ps[6];
  memset(ps, 0, sizeof ps);
  start(&ps[0], dir, "plant", plant);
  start(&ps[1], dir, "trajectory", traj);
  start(&ps[2], dir, "planner", planner);
  ck_assert_msg(wait_tick(&b, 800, 30), "the run did not reach tick 800 (last %lld)", (long long)b.h.tick);
  start(&ps[3], dir, "logger", logger);
  int tc = wait_for(&ps[1], 30, b.lcm);
  for (int i = 0; i < 4; i++) wait_for(&ps[i], 10, b.lcm);
  double want[5];
  library_run(run_fixture_ticks_of_scene(), want);
  ck_assert_msg(tc == expected_code(want), "wham-trajectory exit %d: %s", tc, slurp(ps[1].err));
  ck_assert_msg(ps[3].code == 0, "wham-logger exit %d: %s", ps[3].code, slurp(ps[3].err));

  /* the log: scene, plan and trajectory although they were first published before it started */
  lcm_eventlog_t *lg = lcm_eventlog_create(log, "r");
  ck_assert_ptr_nonnull(lg);
  int64_t first_tick = -1, last_tick = -1, traj_by_tick = -1;
  int scenes = 0, plans = 0, trajs = 0;
  double q[5] = {0};
  lcm_eventlog_event_t *ev;
  while ((ev = lcm_eventlog_read_next_event(lg)) != NULL) {
    if (!strcmp(ev->channel, WHAM_CHANNEL_STATE)) {
      wham_state_t m;
      ck_assert_int_eq(wham_msg_decode(&wham_msg_state, ev->data, (size_t)ev->datalen, &m), WHAM_OK);
      if (first_tick < 0) first_tick = m.tick;
      if (m.tick >= last_tick) {
        last_tick = m.tick;
        double v[5] = {m.q.x, m.q.y, m.q.phi, m.q.theta[0], m.q.theta[1]};
        memcpy(q, v, sizeof v);
      }
      wham_msg_release(&wham_msg_state, &m);
    } else if (!strcmp(ev->channel, WHAM_CHANNEL_SCENE)) {
      scenes++;
    } else if (!strcmp(ev->channel, WHAM_CHANNEL_PLAN)) {
      plans++;
    } else if (!strcmp(ev->channel, WHAM_CHANNEL_TRAJECTORY)) {
      if (trajs++ == 0) traj_by_tick = last_tick;
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(lg);
  fprintf(stderr, "logger_late: log from tick %lld to %lld; %d scene, %d plan, %d trajectory messages, the first "
          "trajectory by tick %lld\n", (long long)first_tick, (long long)last_tick, scenes, plans, trajs,
          (long long)traj_by_tick);
  ck_assert_int_ge(first_tick, 800);
  ck_assert_int_ge(scenes, 1);
  ck_assert_int_ge(plans, 1);
  ck_assert_int_ge(trajs, 1);
  /* asked for by the logger's heartbeat, not only the periodic re-publication (1 s = 1000 paced ticks) */
  ck_assert_int_lt(traj_by_tick, first_tick + 200);
  ck_assert_int_eq(last_tick, run_fixture_ticks_of_scene());
  assert_same_state("the late log's last state", q, want);

  /* wham-replay reads it and says where it starts; re-simulated from there (without the plant's
   * warm start and contacts of the steps before) the logged commands give the logged states closely */
  char from[64];
  snprintf(from, sizeof from, "the log starts at tick %lld:", (long long)first_tick);
  char *replay[] = {WHAM_REPLAY_BIN, log, "--no-pictures", "--out", dir, NULL};
  start(&ps[4], dir, "replay", replay);
  int rc = wait_for(&ps[4], 120, NULL);
  char *rout = slurp(ps[4].out), *rerr = slurp(ps[4].err);
  ck_assert_msg(rc == 0, "wham-replay exit %d: %s%s", rc, rerr, rout);
  ck_assert_msg(strstr(rerr, from) != NULL, "%s", rerr);
  ck_assert_msg(strstr(rerr, "no WHAM_") == NULL, "%s", rerr);
  ck_assert_msg(strstr(rout, "scene: paper-hexagon") && strstr(rout, "plan: found") && strstr(rout, "trajectory: ") &&
                    strstr(rout, " samples"),
                "%s", rout);
  free(rout);
  free(rerr);
  char *verify[] = {WHAM_REPLAY_BIN, log, "--verify", "--tolerance", "1e-5", "--no-pictures", "--out", dir, NULL};
  start(&ps[5], dir, "verify", verify);
  rc = wait_for(&ps[5], 120, NULL);
  rout = slurp(ps[5].out);
  rerr = slurp(ps[5].err);
  const char *dev = strstr(rout, "max deviation");
  fprintf(stderr, "logger_late: wham-replay --verify exit %d, %.60s\n", rc, dev ? dev : "no deviation line");
  ck_assert_msg(rc == 0, "wham-replay --verify exit %d: %s%s", rc, rerr, rout);
  ck_assert_msg(strstr(rout, "verify: match;") != NULL, "%s", rout);
  assert_all_gone(ps, 6);
  free(rout);
  free(rerr);
  bus_close(&b);
}
END_TEST

int main(void) {
  Suite *s = suite_create("faults");
  struct {
    const char *name;
    const TTest *test;
  } cases[] = {{"reorder_duplicate", reorder_duplicate}, {"plant_restart", plant_restart},
               {"run_second_plant", run_second_plant},   {"plan_twice_same", plan_twice_same},
               {"plan_twice_different", plan_twice_different}, {"logger_late", logger_late}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    TCase *tc = tcase_create(cases[i].name);
    tcase_set_timeout(tc, 240 * SLOW);
    tcase_add_test(tc, cases[i].test);
    suite_add_tcase(s, tc);
  }
  SRunner *r = srunner_create(s);
  srunner_run_all(r, CK_NORMAL);
  int failed = srunner_ntests_failed(r);
  srunner_free(r);
  return failed ? 1 : 0;
}
