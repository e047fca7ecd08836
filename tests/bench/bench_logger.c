/* Benchmark of the message layer: validated encode/decode of the per-tick
 * and the large types, and wham-logger recording a run's worth of traffic
 * (a trajectory of 2500 samples, then 2500 commands and 2500 states) over a
 * private udpm URL as fast as one process can publish it.
 *
 * usage: bench_logger [TICKS]   (default 2500) */
#include <fcntl.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "wham_channels.h"
#include "wham_msg.h"
#include "wham_node.h"

static wham_contact_t contacts[5];

static wham_state_t make_state(int64_t tick) {
  wham_state_t s = {.utime = wham_node_now_us(), .tick = tick, .t = 0.001 * (double)tick,
                    .q = {.x = 0.01, .y = 0.04, .phi = 0.3, .theta = {1.1, 2.0}},
                    .num_contacts = 5, .contacts = contacts, .last_command_tick = tick - 1};
  return s;
}

static wham_command_t make_command(int64_t tick) {
  wham_command_t c = {.utime = wham_node_now_us(), .tick = tick, .tau = {0.3, -0.2}, .theta_ref = {1.1, 2.0},
                      .mode = 0, .vel_finger = 1};
  return c;
}

enum { NS = 2500 };
static double arrays[11][NS];
static int8_t modes[NS];

static wham_trajectory_t make_trajectory(void) {
  for (int k = 0; k < 11; k++)
    for (int i = 0; i < NS; i++) arrays[k][i] = 0.001 * i + k;
  wham_trajectory_t t = {.utime = wham_node_now_us(), .scene = "paper-hexagon", .vel_finger = 1, .dt = 0.001,
                         .tau_limit = 7, .num_samples = NS, .t = arrays[0], .theta_v = arrays[1],
                         .theta_v_dot = arrays[2], .tau_t = arrays[3], .mode = modes, .range_min_lo = arrays[4],
                         .range_min_hi = arrays[5], .range_max_lo = arrays[6], .range_max_hi = arrays[7],
                         .inter_lo = arrays[8], .inter_hi = arrays[9]};
  return t;
}

/* Mean µs of an encode plus a validated decode of msg. */
static double codec_us(const wham_msg_type *type, const void *msg, int reps, size_t *len_out) {
  void *out = malloc(wham_msg_type_size(type));
  double t0 = wham_node_monotonic_s();
  for (int i = 0; i < reps; i++) {
    void *buf;
    size_t len;
    if (wham_msg_encode(type, msg, &buf, &len) != WHAM_OK || wham_msg_decode(type, buf, len, out) != WHAM_OK) {
      fprintf(stderr, "bench_logger: codec failed\n");
      exit(1);
    }
    *len_out = len;
    wham_msg_release(type, out);
    free(buf);
  }
  double us = (wham_node_monotonic_s() - t0) * 1e6 / reps;
  free(out);
  return us;
}

static int logger_running;
static void on_status(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  (void)u;
  wham_status_t st;
  if (wham_msg_decode(&wham_msg_status, rb->data, rb->data_size, &st) != WHAM_OK) return;
  if (strcmp(st.process, "wham-logger") == 0 && st.state == WHAM_STATUS_T_STATE_RUNNING) logger_running = 1;
  wham_msg_release(&wham_msg_status, &st);
}

int main(int argc, char **argv) {
  int ticks = 2500;
  if (argc > 1) ticks = atoi(argv[1]);
  if (ticks <= 0 || argc > 2) {
    fprintf(stderr, "usage: bench_logger [TICKS]\n");
    return 2;
  }

  size_t len;
  wham_state_t s = make_state(7);
  wham_command_t c = make_command(7);
  wham_trajectory_t tr = make_trajectory();
  double us = codec_us(&wham_msg_state, &s, 100000, &len);
  printf("codec  state_t (5 contacts):       %6zu bytes, encode+validated decode %8.2f us\n", len, us);
  us = codec_us(&wham_msg_command, &c, 100000, &len);
  printf("codec  command_t:                  %6zu bytes, encode+validated decode %8.2f us\n", len, us);
  us = codec_us(&wham_msg_trajectory, &tr, 200, &len);
  printf("codec  trajectory_t (2500 samples): %6zu bytes, encode+validated decode %8.2f us\n", len, us);

  char url[128], dir[] = "/tmp/wham-bench-logger-XXXXXX", path[160];
  if (wham_node_private_url(url, sizeof url, NULL) != WHAM_OK || !mkdtemp(dir)) return 1;
  snprintf(path, sizeof path, "%s/run.lcmlog", dir);
  lcm_t *lcm = lcm_create(url);
  if (!lcm) {
    fprintf(stderr, "bench_logger: cannot open %s\n", url);
    return 1;
  }
  lcm_subscribe(lcm, WHAM_CHANNEL_STATUS, on_status, NULL);

  double t_spawn = wham_node_monotonic_s();
  pid_t pid = fork();
  if (pid == 0) {
    int fd = open("/dev/null", O_WRONLY);
    dup2(fd, 2);
    execl(WHAM_LOGGER_BIN, WHAM_LOGGER_BIN, "--lcm-url", url, "--out", path, "--timeout", "60", (char *)NULL);
    _exit(127);
  }
  while (!logger_running && wham_node_monotonic_s() - t_spawn < 10) lcm_handle_timeout(lcm, 20);
  double t_ready = wham_node_monotonic_s();

  int64_t published = 0, bytes = 0;
  void *buf;
#define PUB(CH, T, M)                                                    \
  do {                                                                   \
    wham_msg_encode(T, M, &buf, &len);                                   \
    lcm_publish(lcm, CH, buf, (unsigned)len);                            \
    free(buf);                                                           \
    published++;                                                         \
    bytes += (int64_t)len;                                               \
  } while (0)
  PUB(WHAM_CHANNEL_TRAJECTORY, &wham_msg_trajectory, &tr);
  for (int i = 0; i < ticks; i++) {
    c = make_command(i);
    PUB(WHAM_CHANNEL_COMMAND, &wham_msg_command, &c);
    s = make_state(i + 1);
    PUB(WHAM_CHANNEL_STATE, &wham_msg_state, &s);
  }
  wham_status_t end = {.utime = wham_node_now_us(), .process = "bench", .pid = (int32_t)getpid(),
                       .state = WHAM_STATUS_T_STATE_DONE, .message = "", .end_of_run = 1};
  PUB(WHAM_CHANNEL_STATUS, &wham_msg_status, &end);
  double t_published = wham_node_monotonic_s();
  int status = 0;
  waitpid(pid, &status, 0);
  double t_exit = wham_node_monotonic_s();

  int64_t recorded = 0, own = 0;
  lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
  lcm_eventlog_event_t *ev;
  while (log && (ev = lcm_eventlog_read_next_event(log)) != NULL) {
    wham_status_t st;
    int mine = 0;
    if (strcmp(ev->channel, WHAM_CHANNEL_STATUS) == 0 &&
        wham_msg_decode(&wham_msg_status, ev->data, (size_t)ev->datalen, &st) == WHAM_OK) {
      mine = strcmp(st.process, "wham-logger") == 0;
      wham_msg_release(&wham_msg_status, &st);
    }
    if (mine)
      own++;
    else
      recorded++;
    lcm_eventlog_free_event(ev);
  }
  if (log) lcm_eventlog_destroy(log);
  unlink(path);
  rmdir(dir);
  lcm_destroy(lcm);

  printf("logger start-up (spawn to first heartbeat):       %8.1f ms\n", (t_ready - t_spawn) * 1e3);
  printf("logger run: %d ticks, %lld messages, %lld bytes published in %.1f ms\n", ticks, (long long)published,
         (long long)bytes, (t_published - t_ready) * 1e3);
  printf("logger exit after the end-of-run status:          %8.1f ms (exit status %d)\n",
         (t_exit - t_published) * 1e3, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  printf("logger recorded %lld of %lld messages (%lld lost), plus %lld own heartbeats\n", (long long)recorded,
         (long long)published, (long long)(published - recorded), (long long)own);
  return recorded == published ? 0 : 1;
}
