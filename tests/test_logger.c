/* The logger: what a run publishes is what the log holds, in order.
 *
 * In process over memq:// the logic (wham_logger_run) is driven directly;
 * over a private udpm URL the wham-logger executable runs as a child and is
 * stopped by the end-of-run status, SIGTERM or SIGINT. Every log is read back
 * with lcm_eventlog_read_next_event and compared byte for byte with what was
 * published; one is also replayed with lcm-logplayer into a subscriber. */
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

#include "tmpdir.h"
#include "wham_channels.h"
#include "wham_logger.h"
#include "wham_msg.h"
#include "wham_node.h"

#define MAX_SENT 4096
#define TEST_PROCESS "wham-test"

/* ---- what was published ---- */

typedef struct sent {
  char channel[32];
  unsigned char *data;
  size_t len;
} sent;

typedef struct sent_list {
  sent items[MAX_SENT];
  int n;
} sent_list;

static void sent_free(sent_list *l) {
  for (int i = 0; i < l->n; i++) free(l->items[i].data);
  l->n = 0;
}

/* Publish raw bytes; remember them when the logger should record them. */
static void pub_raw(lcm_t *lcm, sent_list *l, const char *channel, const void *data, size_t len, int recorded) {
  ck_assert_int_eq(lcm_publish(lcm, channel, data, (unsigned)len), 0);
  if (!recorded) return;
  ck_assert_int_lt(l->n, MAX_SENT);
  sent *s = &l->items[l->n++];
  snprintf(s->channel, sizeof s->channel, "%s", channel);
  s->data = malloc(len ? len : 1);
  memcpy(s->data, data, len);
  s->len = len;
}

static void pub(lcm_t *lcm, sent_list *l, const char *channel, const wham_msg_type *t, const void *msg, int recorded) {
  void *buf;
  size_t len;
  ck_assert_int_eq(wham_msg_encode(t, msg, &buf, &len), WHAM_OK);
  pub_raw(lcm, l, channel, buf, len, recorded);
  free(buf);
}

static void pub_status(lcm_t *lcm, sent_list *l, int8_t state, int end_of_run, int recorded) {
  wham_status_t st = {.utime = wham_node_now_us(),
                      .process = TEST_PROCESS,
                      .pid = (int32_t)getpid(),
                      .state = state,
                      .tick = 7,
                      .message = end_of_run ? "run over" : "working",
                      .end_of_run = (int8_t)end_of_run};
  pub(lcm, l, WHAM_CHANNEL_STATUS, &wham_msg_status, &st, recorded);
}

/* A run's worth of traffic on every wham channel: a scene, a plan, a
 * trajectory of 2500 samples (about 200 kB), n commands and states, a status
 * of another process, plus a channel the logger must not record and
 * undecodable bytes on WHAM_STATUS (recorded all the same). */
static void pub_run(lcm_t *lcm, sent_list *l, int n, int with_big) {
  wham_scene_t sc = {.utime = wham_node_now_us(), .name = "paper-hexagon", .path = "scenes/x.yaml", .yaml = "name: x\n"};
  pub(lcm, l, WHAM_CHANNEL_SCENE, &wham_msg_scene, &sc, 1);

  wham_contact_t cs[3] = {{.body = 0, .p_n = 0.5}, {.body = 1, .p_n = 0.25}, {.body = 2, .gap = -1e-4}};
  wham_subgoal_t sg[2] = {{.id = 0, .parent = -1, .num_contacts = 3, .contacts = cs, .edge_kind = -1},
                          {.id = 1, .parent = 0, .num_contacts = 2, .contacts = cs, .direction = 1}};
  int32_t path[2] = {0, 1};
  wham_plan_t plan = {.utime = wham_node_now_us(), .scene = "paper-hexagon", .seed = 1, .found = 1,
                      .iterations = 42, .planning_time_ms = 12.5, .num_subgoals = 2, .subgoals = sg,
                      .path_length = 2, .path = path};
  pub(lcm, l, WHAM_CHANNEL_PLAN, &wham_msg_plan, &plan, 1);

  if (with_big) {
    enum { NS = 2500 };
    static double d[11][NS];
    static int8_t mode[NS];
    for (int k = 0; k < 11; k++)
      for (int i = 0; i < NS; i++) d[k][i] = (k == 9 && i % 7 == 0) ? NAN : 0.001 * i + k;
    for (int i = 0; i < NS; i++) mode[i] = (int8_t)(i * 3 / NS);
    wham_trajectory_t tr = {.utime = wham_node_now_us(), .scene = "paper-hexagon", .vel_finger = 1, .dt = 0.001,
                            .tau_limit = 7.0, .num_samples = NS, .t = d[0], .theta_v = d[1], .theta_v_dot = d[2],
                            .tau_t = d[3], .mode = mode, .range_min_lo = d[4], .range_min_hi = d[5],
                            .range_max_lo = d[6], .range_max_hi = d[7], .inter_lo = d[8], .inter_hi = d[9]};
    pub(lcm, l, WHAM_CHANNEL_TRAJECTORY, &wham_msg_trajectory, &tr, 1);
  }

  pub_status(lcm, l, WHAM_STATUS_T_STATE_RUNNING, 0, 1);
  pub_raw(lcm, l, "NOT_WHAM", "ignored", 7, 0);
  pub_raw(lcm, l, WHAM_CHANNEL_STATUS, "not a status", 12, 1);
  for (int i = 0; i < n; i++) {
    wham_command_t c = {.utime = wham_node_now_us(), .tick = i, .tau = {0.1 * i, -0.1 * i}, .mode = 0};
    pub(lcm, l, WHAM_CHANNEL_COMMAND, &wham_msg_command, &c, 1);
    wham_state_t s = {.utime = wham_node_now_us(), .tick = i + 1, .t = 0.001 * (i + 1), .q = {.x = 0.001 * i},
                      .num_contacts = i % 4, .contacts = cs, .last_command_tick = i};
    pub(lcm, l, WHAM_CHANNEL_STATE, &wham_msg_state, &s, 1);
  }
}

/* ---- reading a log back ---- */

typedef struct log_check {
  int others;        /* events that matched the expected list */
  int own;           /* the logger's own heartbeats */
  int64_t last_tick; /* tick of the last own heartbeat */
} log_check;

/* Compare the log at path with l: the events that are not the logger's own
 * heartbeats must be l->items[0..k) in order, with k == l->n when exact, else
 * k >= min_prefix. */
static log_check check_log(const char *path, const sent_list *l, int exact, int min_prefix) {
  log_check r = {0, 0, -1};
  lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
  ck_assert_msg(log != NULL, "cannot read %s", path);
  lcm_eventlog_event_t *ev;
  /* event numbers count up; receive times need not (over udpm they were
   * seen out of order by tens of microseconds) */
  int64_t last_num = -1;
  while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
    ck_assert_int_eq(ev->eventnum, last_num + 1);
    ck_assert_int_gt(ev->timestamp, 0);
    last_num = ev->eventnum;
    wham_status_t st;
    int own = 0;
    if (strcmp(ev->channel, WHAM_CHANNEL_STATUS) == 0 &&
        wham_msg_decode(&wham_msg_status, ev->data, (size_t)ev->datalen, &st) == WHAM_OK) {
      if (strcmp(st.process, "wham-logger") == 0) {
        own = 1;
        r.last_tick = st.tick;
      }
      wham_msg_release(&wham_msg_status, &st);
    }
    if (own) {
      r.own++;
    } else {
      ck_assert_msg(r.others < l->n, "unexpected event %d on %s", r.others, ev->channel);
      const sent *s = &l->items[r.others];
      ck_assert_str_eq(ev->channel, s->channel);
      ck_assert_int_eq(ev->datalen, (int)s->len);
      ck_assert_msg(memcmp(ev->data, s->data, s->len) == 0, "event %d on %s differs", r.others, s->channel);
      r.others++;
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  if (exact)
    ck_assert_int_eq(r.others, l->n);
  else
    ck_assert_int_ge(r.others, min_prefix);
  return r;
}

static char tmpdir[64];

static void make_tmpdir(void) { ck_assert_ptr_nonnull(tmpdir_make(tmpdir, sizeof tmpdir, "wham_test_logger", "case")); }

static void remove_tmpdir(const char *file) {
  if (file) unlink(file);
  rmdir(tmpdir);
}

/* ---- in process, over memq:// ---- */

typedef struct memq_run {
  sent_list *l;
  int n;
  int end;
  int signal; /* raised after publishing, before the logger handles anything */
} memq_run;

static void publish_when_ready(lcm_t *lcm, void *user) {
  memq_run *r = user;
  pub_run(lcm, r->l, r->n, 1);
  if (r->signal) raise(r->signal);
  if (r->end) {
    pub_status(lcm, r->l, WHAM_STATUS_T_STATE_DONE, 1, 1);
    /* after the end of the run: not recorded */
    wham_command_t c = {.tick = 99999};
    pub(lcm, r->l, WHAM_CHANNEL_COMMAND, &wham_msg_command, &c, 0);
    pub_status(lcm, r->l, WHAM_STATUS_T_STATE_DONE, 1, 0);
  }
}

START_TEST(memq_records_until_end_of_run) {
  static sent_list l;
  make_tmpdir();
  char path[128];
  snprintf(path, sizeof path, "%s/run.lcmlog", tmpdir);
  lcm_t *lcm = lcm_create("memq://");
  ck_assert_ptr_nonnull(lcm);
  memq_run mr = {&l, 300, 1, 0};
  wham_logger_options opt = wham_logger_options_default();
  opt.out_path = path;
  opt.heartbeat_period_s = 0;
  opt.timeout_s = 20;
  opt.ready = publish_when_ready;
  opt.ready_user = &mr;
  wham_logger_report rep;
  char err[256];
  ck_assert_int_eq(wham_logger_run(lcm, &opt, &rep, err, sizeof err), WHAM_OK);
  ck_assert_int_eq(rep.outcome, WHAM_LOGGER_END_OF_RUN);
  ck_assert_str_eq(rep.ended_by, TEST_PROCESS);
  ck_assert_int_eq(rep.events, l.n);
  ck_assert_int_eq(rep.own_events, 0);
  ck_assert_int_eq(rep.bad_status, 1);
  int64_t bytes = 0;
  for (int i = 0; i < l.n; i++) bytes += (int64_t)l.items[i].len;
  ck_assert_int_eq(rep.bytes, bytes);
  log_check c = check_log(path, &l, 1, 0);
  ck_assert_int_eq(c.own, 0);
  ck_assert_int_eq(c.others, 2 * 300 + 6);
  lcm_destroy(lcm);
  sent_free(&l);
  remove_tmpdir(path);
}
END_TEST

/* Without an end of run it stops at the timeout, and its own heartbeats
 * (recorded as it hears them) count in their tick the events of others. */
START_TEST(memq_timeout_with_heartbeats) {
  static sent_list l;
  make_tmpdir();
  char path[128];
  snprintf(path, sizeof path, "%s/run.lcmlog", tmpdir);
  lcm_t *lcm = lcm_create("memq://");
  ck_assert_ptr_nonnull(lcm);
  memq_run mr = {&l, 20, 0, 0};
  wham_logger_options opt = wham_logger_options_default();
  opt.out_path = path;
  opt.heartbeat_period_s = 0.05;
  opt.timeout_s = 0.4;
  opt.ready = publish_when_ready;
  opt.ready_user = &mr;
  wham_logger_report rep;
  double t0 = wham_node_monotonic_s();
  ck_assert_int_eq(wham_logger_run(lcm, &opt, &rep, NULL, 0), WHAM_OK);
  double dt = wham_node_monotonic_s() - t0;
  ck_assert_int_eq(rep.outcome, WHAM_LOGGER_TIMEOUT);
  ck_assert(dt >= 0.4 && dt < 2.0);
  ck_assert_int_ge(rep.own_events, 4);
  ck_assert_int_eq(rep.events, l.n + rep.own_events);
  log_check c = check_log(path, &l, 1, 0);
  ck_assert_int_eq(c.own, rep.own_events);
  ck_assert_int_eq(c.last_tick, l.n);
  lcm_destroy(lcm);
  sent_free(&l);
  remove_tmpdir(path);
}
END_TEST

/* A stop signal that arrives while messages wait in LCM's queue: every one
 * of them is recorded before the file is closed. */
START_TEST(memq_signal_records_what_arrived) {
  static sent_list l;
  make_tmpdir();
  char path[128];
  snprintf(path, sizeof path, "%s/run.lcmlog", tmpdir);
  ck_assert_int_eq(wham_node_signals_install(), WHAM_OK);
  lcm_t *lcm = lcm_create("memq://");
  ck_assert_ptr_nonnull(lcm);
  memq_run mr = {&l, 100, 0, _i ? SIGINT : SIGTERM};
  wham_logger_options opt = wham_logger_options_default();
  opt.out_path = path;
  opt.heartbeat_period_s = 0;
  opt.ready = publish_when_ready;
  opt.ready_user = &mr;
  wham_logger_report rep;
  ck_assert_int_eq(wham_logger_run(lcm, &opt, &rep, NULL, 0), WHAM_OK);
  ck_assert_int_eq(rep.outcome, WHAM_LOGGER_SIGNAL);
  ck_assert_int_eq(rep.stop_signal, mr.signal);
  ck_assert_int_eq(rep.events, l.n);
  check_log(path, &l, 1, 0);
  lcm_destroy(lcm);
  sent_free(&l);
  remove_tmpdir(path);
}
END_TEST

START_TEST(bad_options_rejected) {
  lcm_t *lcm = lcm_create("memq://");
  ck_assert_ptr_nonnull(lcm);
  wham_logger_options opt = wham_logger_options_default();
  char err[256];
  opt.out_path = "";
  ck_assert_int_eq(wham_logger_run(lcm, &opt, NULL, err, sizeof err), WHAM_ERR_INVALID_ARG);
  opt = wham_logger_options_default();
  opt.timeout_s = -1;
  ck_assert_int_eq(wham_logger_run(lcm, &opt, NULL, err, sizeof err), WHAM_ERR_INVALID_ARG);
  opt = wham_logger_options_default();
  opt.channels = "WHAM_(";
  ck_assert_int_eq(wham_logger_run(lcm, &opt, NULL, err, sizeof err), WHAM_ERR_INVALID_ARG);
  ck_assert_ptr_nonnull(strstr(err, "invalid channel pattern 'WHAM_('"));
  opt = wham_logger_options_default();
  opt.out_path = "/nonexistent-dir/x.lcmlog";
  ck_assert_int_eq(wham_logger_run(lcm, &opt, NULL, err, sizeof err), WHAM_ERR_IO);
  ck_assert_ptr_nonnull(strstr(err, "/nonexistent-dir/x.lcmlog"));
  ck_assert_int_eq(wham_logger_run(NULL, &opt, NULL, err, sizeof err), WHAM_ERR_INVALID_ARG);
  /* a full disk: the logger stops at the first flush that fails and says so */
  opt = wham_logger_options_default();
  opt.out_path = "/dev/full";
  opt.heartbeat_period_s = 0.05;
  opt.timeout_s = 10;
  wham_logger_report rep;
  double t0 = wham_node_monotonic_s();
  ck_assert_int_eq(wham_logger_run(lcm, &opt, &rep, err, sizeof err), WHAM_ERR_IO);
  ck_assert(wham_node_monotonic_s() - t0 < 5);
  ck_assert_int_gt(rep.events, 0);
  ck_assert_ptr_nonnull(strstr(err, "cannot write /dev/full"));
  lcm_destroy(lcm);
}
END_TEST

/* ---- the executable over a private udpm URL ---- */

static pid_t spawn(char *const argv[], int quiet) {
  pid_t pid = fork();
  ck_assert_int_ge(pid, 0);
  if (pid == 0) {
    if (quiet) {
      int fd = open("/dev/null", O_WRONLY);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
      }
    }
    execv(argv[0], argv);
    _exit(127);
  }
  return pid;
}

/* Wait up to timeout_s for pid; kill it and fail when it does not end. */
static int wait_exit(pid_t pid, double timeout_s) {
  double t0 = wham_node_monotonic_s();
  int status;
  for (;;) {
    pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (wham_node_monotonic_s() - t0 > timeout_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ck_abort_msg("child %d did not end within %.1f s", (int)pid, timeout_s);
    }
    struct timespec ts = {0, 5000000};
    nanosleep(&ts, NULL);
  }
  ck_assert_msg(WIFEXITED(status), "child ended by signal %d", WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return WEXITSTATUS(status);
}

typedef struct watch {
  int running;      /* a wham-logger status arrived */
  int64_t tick;     /* its latest tick */
} watch;

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  watch *w = user;
  wham_status_t st;
  if (wham_msg_decode(&wham_msg_status, rbuf->data, rbuf->data_size, &st) != WHAM_OK) return;
  if (strcmp(st.process, "wham-logger") == 0 && st.state == WHAM_STATUS_T_STATE_RUNNING) {
    w->running = 1;
    w->tick = st.tick;
  }
  wham_msg_release(&wham_msg_status, &st);
}

/* Handle lcm until cond(w) holds or timeout_s passes. */
static int wait_for(lcm_t *lcm, watch *w, int64_t min_tick, double timeout_s) {
  double t0 = wham_node_monotonic_s();
  while (!(w->running && w->tick >= min_tick)) {
    if (wham_node_monotonic_s() - t0 > timeout_s) return 0;
    lcm_handle_timeout(lcm, 50);
  }
  return 1;
}

/* A subscriber of a replay: event number got must equal the log's, channel and bytes. */
typedef struct replay_rx {
  const sent_list *expect;
  int got, bad;
} replay_rx;

static void on_any(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  replay_rx *rx = u;
  if (rx->got >= rx->expect->n) {
    rx->bad++;
    return;
  }
  const sent *s = &rx->expect->items[rx->got++];
  if (strcmp(s->channel, ch) != 0 || s->len != rb->data_size || memcmp(s->data, rb->data, s->len) != 0) rx->bad++;
}

enum stop_mode { STOP_END_OF_RUN, STOP_SIGTERM, STOP_SIGINT, NUM_STOP_MODES };

START_TEST(executable_over_udpm) {
  static sent_list l;
  enum stop_mode mode = (enum stop_mode)_i;
  char url[128];
  ck_assert_int_eq(wham_node_private_url(url, sizeof url, NULL), WHAM_OK);
  make_tmpdir();
  char path[128];
  snprintf(path, sizeof path, "%s/run.lcmlog", tmpdir);

  lcm_t *lcm = lcm_create(url);
  ck_assert_msg(lcm != NULL, "cannot open %s", url);
  watch w = {0, -1};
  lcm_subscription_t *sub = lcm_subscribe(lcm, WHAM_CHANNEL_STATUS, on_status, &w);
  lcm_subscription_set_queue_capacity(sub, 0);
  char *argv[] = {WHAM_LOGGER_BIN, "--lcm-url", url, "--out", path, "--timeout", "30", NULL};
  pid_t pid = spawn(argv, 1);
  ck_assert_msg(wait_for(lcm, &w, 0, 10), "wham-logger did not report running");

  pub_run(lcm, &l, 400, 1);
  int first = l.n;
  int rc;
  if (mode == STOP_END_OF_RUN) {
    pub_status(lcm, &l, WHAM_STATUS_T_STATE_DONE, 1, 1);
    rc = wait_exit(pid, 10);
  } else {
    /* once its heartbeat says all of the first part is recorded, send more
     * and stop it at once: the log holds the first part and then a prefix
     * of the rest, in order, and the file is complete */
    ck_assert_msg(wait_for(lcm, &w, first, 10), "logger tick %lld of %d", (long long)w.tick, first);
    pub_run(lcm, &l, 200, 0);
    kill(pid, mode == STOP_SIGTERM ? SIGTERM : SIGINT);
    rc = wait_exit(pid, 10);
  }
  ck_assert_int_eq(rc, 0);
  log_check c = check_log(path, &l, mode == STOP_END_OF_RUN, first);
  ck_assert_int_ge(c.own, 1);
  lcm_unsubscribe(lcm, sub);
  lcm_destroy(lcm);

  if (mode == STOP_END_OF_RUN) {
    /* lcm-logplayer reads the log and replays every event in order */
    lcm = lcm_create(url);
    ck_assert_ptr_nonnull(lcm);
    static sent_list replay;
    replay.n = 0;
    int replay_total = l.n + c.own;
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
      ck_assert_int_lt(replay.n, MAX_SENT);
      sent *s = &replay.items[replay.n++];
      snprintf(s->channel, sizeof s->channel, "%s", ev->channel);
      s->len = (size_t)ev->datalen;
      s->data = malloc(s->len);
      memcpy(s->data, ev->data, s->len);
      lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    ck_assert_int_eq(replay.n, replay_total);
    replay_rx rx = {&replay, 0, 0};
    lcm_subscription_t *all = lcm_subscribe(lcm, ".*", on_any, &rx);
    lcm_subscription_set_queue_capacity(all, 0);
    char *pargv[] = {LCM_LOGPLAYER_BIN, "--speed=20", "--lcm-url", url, path, NULL};
    pid_t pp = spawn(pargv, 1);
    double t0 = wham_node_monotonic_s();
    while (rx.got < replay.n && wham_node_monotonic_s() - t0 < 20) lcm_handle_timeout(lcm, 100);
    ck_assert_int_eq(wait_exit(pp, 20), 0);
    ck_assert_int_eq(rx.bad, 0);
    ck_assert_int_eq(rx.got, replay.n);
    lcm_unsubscribe(lcm, all);
    lcm_destroy(lcm);
    sent_free(&replay);
  }
  sent_free(&l);
  remove_tmpdir(path);
}
END_TEST

/* --help exits 0; bad usage, URL or pattern exits 2; an unwritable file or a timeout exits 1. */
START_TEST(executable_usage) {
  char url[128];
  ck_assert_int_eq(wham_node_private_url(url, sizeof url, NULL), WHAM_OK);
  char *help[] = {WHAM_LOGGER_BIN, "--help", NULL};
  ck_assert_int_eq(wait_exit(spawn(help, 1), 10), 0);
  char *bad1[] = {WHAM_LOGGER_BIN, "--timeout", "soon", NULL};
  ck_assert_int_eq(wait_exit(spawn(bad1, 1), 10), 2);
  char *bad2[] = {WHAM_LOGGER_BIN, "--frobnicate", NULL};
  ck_assert_int_eq(wait_exit(spawn(bad2, 1), 10), 2);
  char *bad3[] = {WHAM_LOGGER_BIN, "--out", NULL};
  ck_assert_int_eq(wait_exit(spawn(bad3, 1), 10), 2);
  char *bad4[] = {WHAM_LOGGER_BIN, "--lcm-url", url, "--out", "/nonexistent-dir/x.lcmlog", NULL};
  ck_assert_int_eq(wait_exit(spawn(bad4, 1), 10), 1);
  char *bad5[] = {WHAM_LOGGER_BIN, "--lcm-url", "nosuchprovider://", "--out", "/dev/null", NULL};
  ck_assert_int_eq(wait_exit(spawn(bad5, 1), 10), 2);
  char *bad6[] = {WHAM_LOGGER_BIN, "--lcm-url", url, "--channels", "(", "--out", "/dev/null", NULL};
  ck_assert_int_eq(wait_exit(spawn(bad6, 1), 10), 2);
  char *to[] = {WHAM_LOGGER_BIN, "--lcm-url", url, "--out", "/dev/null", "--timeout", "0.2", NULL};
  ck_assert_int_eq(wait_exit(spawn(to, 1), 10), 1);
}
END_TEST

/* Counts the heartbeats of this process and keeps the last one's fields. */
typedef struct beats {
  int count;
  int8_t state, end_of_run;
  int64_t tick;
  char message[32];
} beats;

static void on_count(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  beats *b = u;
  wham_status_t st;
  if (wham_msg_decode(&wham_msg_status, rb->data, rb->data_size, &st) != WHAM_OK) return;
  if (strcmp(st.process, "wham-test") == 0 && st.pid == (int32_t)getpid()) {
    b->count++;
    b->state = st.state;
    b->end_of_run = st.end_of_run;
    b->tick = st.tick;
    snprintf(b->message, sizeof b->message, "%s", st.message);
  }
  wham_msg_release(&wham_msg_status, &st);
}

/* The plumbing: URL choice, private URLs, signals waking the loop, heartbeat period. */
START_TEST(node_plumbing) {
  unsetenv("LCM_DEFAULT_URL");
  ck_assert_ptr_null(wham_node_url(NULL));
  setenv("LCM_DEFAULT_URL", "memq://", 1);
  ck_assert_str_eq(wham_node_url(NULL), "memq://");
  ck_assert_str_eq(wham_node_url("udpm://239.255.76.67:7777"), "udpm://239.255.76.67:7777");
  setenv("LCM_DEFAULT_URL", "", 1);
  ck_assert_ptr_null(wham_node_url(NULL));

  char a[128], b[128], tiny[8];
  int pa, pb;
  ck_assert_int_eq(wham_node_private_url(a, sizeof a, &pa), WHAM_OK);
  ck_assert_int_eq(wham_node_private_url(b, sizeof b, &pb), WHAM_OK);
  ck_assert(pa > 0 && pa < 65536 && pb > 0 && pb < 65536);
  char expect[128];
  snprintf(expect, sizeof expect, "udpm://239.255.76.67:%d?ttl=0&recv_buf_size=4000000", pa);
  ck_assert_str_eq(a, expect);
  ck_assert_int_eq(wham_node_private_url(tiny, sizeof tiny, NULL), WHAM_ERR_LIMIT);

  char err[256];
  ck_assert_ptr_null(wham_node_lcm_create("nosuchprovider://x", err, sizeof err));
  ck_assert_ptr_nonnull(strstr(err, "nosuchprovider://x"));

  /* a signal wakes a loop that waits forever */
  ck_assert_int_eq(wham_node_signals_install(), WHAM_OK);
  ck_assert_int_ge(wham_node_signal_fd(), 0);
  lcm_t *lcm = lcm_create("memq://");
  ck_assert_ptr_nonnull(lcm);
  ck_assert_int_eq(wham_node_handle(lcm, 10), WHAM_NODE_TIMEOUT);
  pid_t parent = getpid();
  pid_t k = fork();
  if (k == 0) {
    struct timespec ts = {0, 100000000};
    nanosleep(&ts, NULL);
    kill(parent, SIGTERM);
    _exit(0);
  }
  double t0 = wham_node_monotonic_s();
  ck_assert_int_eq(wham_node_handle(lcm, -1), WHAM_NODE_STOP);
  ck_assert(wham_node_monotonic_s() - t0 < 5);
  ck_assert_int_eq(wham_node_stop_signal(), SIGTERM);
  waitpid(k, NULL, 0);
  ck_assert_int_eq(wham_node_handle(lcm, 0), WHAM_NODE_STOP);
  wham_node_signals_clear();
  ck_assert_int_eq(wham_node_stop_signal(), 0);

  /* the heartbeat publishes at its period and on a change of state */
  beats hbs = {0};
  lcm_subscription_t *sub = lcm_subscribe(lcm, WHAM_CHANNEL_STATUS, on_count, &hbs);
  ck_assert_ptr_null(wham_heartbeat_create(lcm, "x", 0));
  ck_assert_ptr_null(wham_heartbeat_create(NULL, "x", 0.5));
  wham_heartbeat_destroy(NULL);
  wham_heartbeat *hb = wham_heartbeat_create(lcm, "wham-test", 0.1);
  ck_assert_ptr_nonnull(hb);
  ck_assert_int_eq(wham_heartbeat_due_ms(hb), 0);
  ck_assert_int_eq(wham_heartbeat_set(hb, WHAM_STATUS_T_STATE_RUNNING, 5, "go"), WHAM_OK); /* publishes */
  ck_assert_int_gt(wham_heartbeat_due_ms(hb), 50);
  t0 = wham_node_monotonic_s();
  while (wham_node_monotonic_s() - t0 < 0.55) {
    wham_heartbeat_poll(hb);
    wham_node_drain(lcm);
    lcm_handle_timeout(lcm, wham_heartbeat_due_ms(hb));
  }
  wham_node_drain(lcm);
  /* one on the change, then one every 0.1 s for 0.55 s: 6, fewer when the
   * machine is loaded, never more than the period allows */
  ck_assert_int_ge(hbs.count, 3);
  ck_assert_int_le(hbs.count, 7);
  ck_assert_int_eq(hbs.state, WHAM_STATUS_T_STATE_RUNNING);
  ck_assert_int_eq(hbs.tick, 5);
  ck_assert_str_eq(hbs.message, "go");
  ck_assert_int_eq(hbs.end_of_run, 0);
  /* a change of state publishes at once; the end of the run is flagged */
  int before = hbs.count;
  ck_assert_int_eq(wham_heartbeat_set(hb, WHAM_STATUS_T_STATE_DONE, 9, "done"), WHAM_OK);
  ck_assert_int_eq(wham_heartbeat_publish(hb, true), WHAM_OK);
  wham_node_drain(lcm);
  ck_assert_int_eq(hbs.count, before + 2);
  ck_assert_int_eq(hbs.state, WHAM_STATUS_T_STATE_DONE);
  ck_assert_int_eq(hbs.tick, 9);
  ck_assert_int_eq(hbs.end_of_run, 1);
  wham_heartbeat_destroy(hb);
  /* publishing refuses what a receiver would reject */
  wham_status_t bad = {.process = NULL, .message = ""};
  ck_assert_int_eq(wham_node_publish(lcm, WHAM_CHANNEL_STATUS, &wham_msg_status, &bad), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_node_publish(NULL, WHAM_CHANNEL_STATUS, &wham_msg_status, &bad), WHAM_ERR_INVALID_ARG);
  lcm_unsubscribe(lcm, sub);
  lcm_destroy(lcm);

  double d;
  int64_t n;
  ck_assert(wham_node_parse_double("0.25", &d) && d == 0.25);
  ck_assert(!wham_node_parse_double("0.25s", &d) && !wham_node_parse_double("", &d) &&
            !wham_node_parse_double("nan", &d) && !wham_node_parse_double("1e999", &d));
  ck_assert(wham_node_parse_int64("-12", &n) && n == -12);
  ck_assert(!wham_node_parse_int64("12x", &n) && !wham_node_parse_int64("99999999999999999999", &n));
}
END_TEST

int main(void) {
  Suite *s = suite_create("logger");
  TCase *tc = tcase_create("logger");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, memq_records_until_end_of_run);
  tcase_add_test(tc, memq_timeout_with_heartbeats);
  tcase_add_loop_test(tc, memq_signal_records_what_arrived, 0, 2);
  tcase_add_test(tc, bad_options_rejected);
  tcase_add_loop_test(tc, executable_over_udpm, 0, NUM_STOP_MODES);
  tcase_add_test(tc, executable_usage);
  tcase_add_test(tc, node_plumbing);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
