/* test_planner_node.c: wham-planner as a process on a private udpm URL.
 * Without --once it serves the plan: it stays after the acknowledgement,
 * sends the plan again to a wham-trajectory that starts later, and ends
 * with the run's end_of_run status; with --once it ends at the
 * acknowledgement. The test plays wham-trajectory itself with status
 * messages and counts the WHAM_PLAN messages it hears. */
#define _GNU_SOURCE
#include <check.h>
#include <errno.h>
#include <fcntl.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "wham_channels.h"
#include "wham_msg.h"
#include "wham_node.h"
#include "tmpdir.h"

#define SCENE WHAM_SCENES "/paper_hexagon.yaml"

typedef struct heard {
  int plans;
  bool found;
} heard;

static void on_plan(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  heard *h = user;
  wham_plan_t m;
  if (wham_msg_decode(&wham_msg_plan, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return;
  h->plans++;
  h->found = m.found;
  wham_msg_release(&wham_msg_plan, &m);
}

static pid_t start_planner(const char *url, bool once, const char *err_path) {
  pid_t pid = fork();
  if (pid == 0) {
    int e = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int o = open("/dev/null", O_WRONLY);
    if (e < 0 || o < 0) _exit(126);
    dup2(o, 1);
    dup2(e, 2);
    char *argv[] = {WHAM_PLANNER_BIN, SCENE, "--lcm-url", (char *)url, once ? "--once" : NULL, NULL};
    execv(argv[0], argv);
    _exit(127);
  }
  return pid;
}

/* Listen for t seconds; the exit code when the process ended meanwhile, else -1. */
static int listen_for(lcm_t *lcm, pid_t pid, double t, int *code) {
  double until = wham_node_monotonic_s() + t;
  while (wham_node_monotonic_s() < until) {
    lcm_handle_timeout(lcm, 10);
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) {
      *code = WIFEXITED(st) ? WEXITSTATUS(st) : -2;
      return 1;
    }
  }
  return 0;
}

/* Listen until at least n plans were heard (or t seconds). */
static void wait_plans(lcm_t *lcm, heard *h, int n, double t) {
  double until = wham_node_monotonic_s() + t;
  while (h->plans < n && wham_node_monotonic_s() < until) lcm_handle_timeout(lcm, 10);
}

static void say(lcm_t *lcm, const char *process, int8_t state, bool end) {
  wham_status_t m = {wham_node_now_us(), (char *)process, 4242, state, 0, (char *)"", end};
  ck_assert_int_eq(wham_node_publish(lcm, WHAM_CHANNEL_STATUS, &wham_msg_status, &m), WHAM_OK);
}

static void slurp_into(const char *path, char *buf, size_t n) {
  FILE *f = fopen(path, "r");
  buf[0] = '\0';
  if (!f) return;
  size_t k = fread(buf, 1, n - 1, f);
  buf[k] = '\0';
  fclose(f);
}

/* One wham-planner process on its own private URL, with this test listening
 * for its plans and its stderr in a temporary directory. */
typedef struct planner_run {
  lcm_t *lcm;
  lcm_subscription_t *sub;
  heard h;
  pid_t pid;
  char dir[128];
  char err_path[200];
} planner_run;

static void run_start(planner_run *r, bool once, const char *tag) {
  memset(r, 0, sizeof *r);
  char url[160];
  ck_assert_int_eq(wham_node_private_url(url, sizeof url, NULL), WHAM_OK);
  char err[256];
  r->lcm = wham_node_lcm_create(url, err, sizeof err);
  ck_assert_msg(r->lcm != NULL, "%s", err);
  r->sub = lcm_subscribe(r->lcm, WHAM_CHANNEL_PLAN, on_plan, &r->h);
  ck_assert_ptr_nonnull(tmpdir_make(r->dir, sizeof r->dir, "wham_test_planner_node", tag));
  snprintf(r->err_path, sizeof r->err_path, "%s/planner.err", r->dir);
  r->pid = start_planner(url, once, r->err_path);
  ck_assert_int_gt(r->pid, 0);
}

/* Listen up to t seconds for the process to end (killed if it does not);
 * its stderr into log. Whether it ended by itself; its exit code in *code. */
static int run_end(planner_run *r, double t, int *code, char *log, size_t n) {
  int ended = listen_for(r->lcm, r->pid, t, code);
  if (!ended) {
    kill(r->pid, SIGKILL);
    waitpid(r->pid, NULL, 0);
  }
  slurp_into(r->err_path, log, n);
  lcm_unsubscribe(r->lcm, r->sub);
  lcm_destroy(r->lcm);
  return ended;
}

START_TEST(serves_until_end_of_run) {
  planner_run r;
  run_start(&r, false, "serve");
  lcm_t *lcm = r.lcm;
  heard *h = &r.h;
  /* the plan comes again and again until a trajectory process has it */
  wait_plans(lcm, h, 2, 30.0);
  ck_assert_int_ge(h->plans, 2);
  ck_assert(h->found);
  say(lcm, "wham-trajectory", WHAM_STATUS_T_STATE_RUNNING, false);
  int code = 0;
  /* acknowledged: it stays, and stops re-sending */
  ck_assert_int_eq(listen_for(lcm, r.pid, 0.5, &code), 0);
  int after_ack = h->plans;
  ck_assert_int_eq(listen_for(lcm, r.pid, 0.5, &code), 0);
  ck_assert_int_eq(h->plans, after_ack);
  /* a trajectory process that starts again is sent the plan */
  say(lcm, "wham-trajectory", WHAM_STATUS_T_STATE_STARTING, false);
  wait_plans(lcm, h, after_ack + 1, 5.0);
  ck_assert_int_gt(h->plans, after_ack);
  say(lcm, "wham-trajectory", WHAM_STATUS_T_STATE_RUNNING, false);
  ck_assert_int_eq(listen_for(lcm, r.pid, 0.3, &code), 0);
  /* the end of the run ends it, with exit 0 */
  say(lcm, "wham-trajectory", WHAM_STATUS_T_STATE_DONE, true);
  char log[4096];
  int ended = run_end(&r, 5.0, &code, log, sizeof log);
  ck_assert_msg(ended && code == 0, "ended %d code %d: %s", ended, code, log);
  ck_assert_msg(strstr(log, "served the plan to 1 later start(s)") != NULL, "%s", log);
}
END_TEST

START_TEST(once_ends_at_the_acknowledgement) {
  planner_run r;
  run_start(&r, true, "once");
  wait_plans(r.lcm, &r.h, 1, 30.0);
  ck_assert_int_ge(r.h.plans, 1);
  say(r.lcm, "wham-trajectory", WHAM_STATUS_T_STATE_RUNNING, false);
  int code = 0;
  char log[4096];
  int ended = run_end(&r, 5.0, &code, log, sizeof log);
  ck_assert_msg(ended && code == 0, "ended %d code %d: %s", ended, code, log);
  ck_assert_ptr_null(strstr(log, "served the plan"));
}
END_TEST

START_TEST(serving_stops_cleanly_on_sigterm) {
  planner_run r;
  run_start(&r, false, "term");
  wait_plans(r.lcm, &r.h, 1, 30.0);
  say(r.lcm, "wham-trajectory", WHAM_STATUS_T_STATE_RUNNING, false);
  int code = 0;
  ck_assert_int_eq(listen_for(r.lcm, r.pid, 0.5, &code), 0);
  kill(r.pid, SIGTERM);
  char log[4096];
  int ended = run_end(&r, 5.0, &code, log, sizeof log);
  ck_assert_msg(ended && code == 0, "ended %d code %d: %s", ended, code, log);
  ck_assert_msg(strstr(log, "stopped by a signal") != NULL, "%s", log);
}
END_TEST

int main(void) {
  Suite *s = suite_create("planner_node");
  TCase *t = tcase_create("serve");
  tcase_set_timeout(t, 120);
  tcase_add_test(t, serves_until_end_of_run);
  tcase_add_test(t, once_ends_at_the_acknowledgement);
  tcase_add_test(t, serving_stops_cleanly_on_sigterm);
  suite_add_tcase(s, t);
  SRunner *r = srunner_create(s);
  srunner_run_all(r, CK_NORMAL);
  int failed = srunner_ntests_failed(r);
  srunner_free(r);
  return failed ? 1 : 0;
}
