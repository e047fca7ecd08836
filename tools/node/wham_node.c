/* Process plumbing shared by the wham processes. */
#include "wham_node.h"

#include "cli.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "wham_channels.h"

/* ---- LCM URL ---- */

const char *wham_node_url(const char *cli_url) {
  if (cli_url) return cli_url;
  const char *env = getenv("LCM_DEFAULT_URL");
  return (env && *env) ? env : NULL;
}

lcm_t *wham_node_lcm_create(const char *url, char *err, size_t err_size) {
  lcm_t *lcm = lcm_create(url);
  if (!lcm && err && err_size) {
    int udpm = !url || strncmp(url, "udpm://", 7) == 0;
    snprintf(err, err_size, "cannot open LCM URL %s%s", url ? url : "(LCM's default, udpm)",
             udpm ? " (udpm needs a multicast route, e.g. 'ip route add 224.0.0.0/4 dev lo')" : "");
  }
  return lcm;
}

wham_status wham_node_private_url(char *buf, size_t size, int *port) {
  if (!buf || size == 0) return WHAM_ERR_INVALID_ARG;
  buf[0] = 0;
  int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return WHAM_ERR_IO;
  struct sockaddr_in a;
  memset(&a, 0, sizeof a);
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t alen = sizeof a;
  if (bind(fd, (struct sockaddr *)&a, sizeof a) != 0 || getsockname(fd, (struct sockaddr *)&a, &alen) != 0) {
    close(fd);
    return WHAM_ERR_IO;
  }
  close(fd);
  int p = ntohs(a.sin_port);
  int n = snprintf(buf, size, "udpm://" WHAM_NODE_PRIVATE_GROUP ":%d?ttl=0&recv_buf_size=4000000", p);
  if (n < 0 || (size_t)n >= size) {
    buf[0] = 0;
    return WHAM_ERR_LIMIT;
  }
  if (port) *port = p;
  return WHAM_OK;
}

/* ---- signals: the handler records the signal and writes to a pipe ---- */

static volatile sig_atomic_t stop_signal = 0;
static int sig_pipe[2] = {-1, -1};

static void on_signal(int sig) {
  int saved = errno;
  stop_signal = sig;
  if (sig_pipe[1] >= 0) {
    char b = 1;
    ssize_t r = write(sig_pipe[1], &b, 1); /* a full pipe already wakes the loop */
    (void)r;
  }
  errno = saved;
}

static int set_flags(int fd) {
  int fl = fcntl(fd, F_GETFL);
  int fdfl = fcntl(fd, F_GETFD);
  return fl >= 0 && fdfl >= 0 && fcntl(fd, F_SETFL, fl | O_NONBLOCK) == 0 && fcntl(fd, F_SETFD, fdfl | FD_CLOEXEC) == 0;
}

wham_status wham_node_signals_install(void) {
  if (sig_pipe[0] < 0) {
    int p[2];
    if (pipe(p) != 0) return WHAM_ERR_IO;
    if (!set_flags(p[0]) || !set_flags(p[1])) {
      close(p[0]);
      close(p[1]);
      return WHAM_ERR_IO;
    }
    sig_pipe[0] = p[0];
    sig_pipe[1] = p[1];
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0; /* no SA_RESTART: a blocking call returns EINTR */
  if (sigaction(SIGINT, &sa, NULL) != 0 || sigaction(SIGTERM, &sa, NULL) != 0) return WHAM_ERR_IO;
  struct sigaction ign;
  memset(&ign, 0, sizeof ign);
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  if (sigaction(SIGPIPE, &ign, NULL) != 0) return WHAM_ERR_IO;
  return WHAM_OK;
}

int wham_node_stop_signal(void) { return (int)stop_signal; }

int wham_node_signal_fd(void) { return sig_pipe[0]; }

void wham_node_signals_clear(void) {
  stop_signal = 0;
  if (sig_pipe[0] >= 0) {
    char b[64];
    while (read(sig_pipe[0], b, sizeof b) > 0) {
    }
  }
}

/* ---- the event loop ---- */

wham_node_event wham_node_handle(lcm_t *lcm, int timeout_ms) {
  if (!lcm) return WHAM_NODE_ERROR;
  if (stop_signal) return WHAM_NODE_STOP;
  struct pollfd fds[2] = {{lcm_get_fileno(lcm), POLLIN, 0}, {sig_pipe[0], POLLIN, 0}};
  int r = poll(fds, 2, timeout_ms < 0 ? -1 : timeout_ms);
  if (stop_signal) return WHAM_NODE_STOP;
  if (r < 0) return errno == EINTR ? WHAM_NODE_TIMEOUT : WHAM_NODE_ERROR;
  if (r == 0 || !(fds[0].revents & POLLIN)) return WHAM_NODE_TIMEOUT;
  return lcm_handle(lcm) == 0 ? WHAM_NODE_HANDLED : WHAM_NODE_ERROR;
}

int wham_node_drain(lcm_t *lcm) {
  if (!lcm) return -1;
  int n = 0;
  for (;;) {
    struct pollfd fd = {lcm_get_fileno(lcm), POLLIN, 0};
    int r = poll(&fd, 1, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0 || !(fd.revents & POLLIN)) return n;
    if (lcm_handle(lcm) != 0) return -1;
    n++;
  }
}

int64_t wham_node_now_us(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

double wham_node_monotonic_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- publishing ---- */

wham_status wham_node_publish(lcm_t *lcm, const char *channel, const wham_msg_type *type, const void *msg) {
  if (!lcm || !channel) return WHAM_ERR_INVALID_ARG;
  void *buf;
  size_t len;
  wham_status st = wham_msg_encode(type, msg, &buf, &len);
  if (st != WHAM_OK) return st;
  int r = lcm_publish(lcm, channel, buf, (unsigned int)len);
  free(buf);
  return r == 0 ? WHAM_OK : WHAM_ERR_IO;
}

/* ---- heartbeat ---- */

struct wham_heartbeat {
  lcm_t *lcm;
  char *process;
  char *message;
  double period_s;
  double last_s; /* monotonic time of the last publish; -inf before the first */
  int8_t state;
  int64_t tick;
};

wham_heartbeat *wham_heartbeat_create(lcm_t *lcm, const char *process, double period_s) {
  if (!lcm || !process || !(period_s > 0) || !isfinite(period_s)) return NULL;
  wham_heartbeat *hb = calloc(1, sizeof *hb);
  if (!hb) return NULL;
  size_t n = strlen(process) + 1;
  hb->process = malloc(n);
  hb->message = calloc(1, 1);
  if (!hb->process || !hb->message) {
    wham_heartbeat_destroy(hb);
    return NULL;
  }
  memcpy(hb->process, process, n);
  hb->lcm = lcm;
  hb->period_s = period_s;
  hb->last_s = -INFINITY;
  hb->state = WHAM_STATUS_T_STATE_STARTING;
  return hb;
}

void wham_heartbeat_destroy(wham_heartbeat *hb) {
  if (!hb) return;
  free(hb->process);
  free(hb->message);
  free(hb);
}

wham_status wham_heartbeat_publish(wham_heartbeat *hb, bool end_of_run) {
  if (!hb) return WHAM_ERR_INVALID_ARG;
  wham_status_t m = {.utime = wham_node_now_us(),
                     .process = hb->process,
                     .pid = (int32_t)getpid(),
                     .state = hb->state,
                     .tick = hb->tick,
                     .message = hb->message,
                     .end_of_run = end_of_run};
  hb->last_s = wham_node_monotonic_s();
  return wham_node_publish(hb->lcm, WHAM_CHANNEL_STATUS, &wham_msg_status, &m);
}

wham_status wham_heartbeat_set(wham_heartbeat *hb, int8_t state, int64_t tick, const char *message) {
  if (!hb) return WHAM_ERR_INVALID_ARG;
  if (!message) message = "";
  if (strcmp(message, hb->message) != 0) {
    size_t n = strlen(message) + 1;
    char *m = malloc(n);
    if (!m) return WHAM_ERR_NO_MEMORY;
    memcpy(m, message, n);
    free(hb->message);
    hb->message = m;
  }
  bool changed = state != hb->state;
  hb->state = state;
  hb->tick = tick;
  return changed ? wham_heartbeat_publish(hb, false) : WHAM_OK;
}

wham_status wham_heartbeat_poll(wham_heartbeat *hb) {
  if (!hb) return WHAM_ERR_INVALID_ARG;
  if (wham_node_monotonic_s() - hb->last_s < hb->period_s) return WHAM_OK;
  return wham_heartbeat_publish(hb, false);
}

int wham_heartbeat_due_ms(const wham_heartbeat *hb) {
  if (!hb) return -1;
  double left = hb->last_s + hb->period_s - wham_node_monotonic_s();
  if (!(left > 0)) return 0;
  return (int)ceil(left * 1000.0);
}

/* ---- logging ---- */

static char log_name[64] = "wham";

void wham_node_log_set_name(const char *name) {
  if (!name) return;
  snprintf(log_name, sizeof log_name, "%s", name);
}

void wham_node_log(const char *fmt, ...) {
  char line[1024];
  int n = snprintf(line, sizeof line, "%s[%d]: ", log_name, (int)getpid());
  if (n < 0) return;
  va_list ap;
  va_start(ap, fmt);
  if ((size_t)n < sizeof line) vsnprintf(line + n, sizeof line - (size_t)n, fmt, ap);
  va_end(ap);
  /* one write per line, so that lines of concurrent processes do not mix */
  fprintf(stderr, "%s\n", line);
}

void wham_node_log_scene_error(const wham_error *e, const char *path) {
  if (e->line > 0)
    wham_node_log("%s:%d: %s", e->file, e->line, e->message);
  else
    wham_node_log("%s: %s", e->file[0] ? e->file : path, e->message);
}

/* ---- files ---- */

char *wham_node_read_text(const char *path) {
  if (!path) return NULL;
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    size_t got = fread(buf + n, 1, cap - 1 - n, f);
    n += got;
    if (n < cap - 1) break;
    char *nb = cap < WHAM_MSG_MAX_STRING ? realloc(buf, cap * 2) : NULL;
    if (!nb) {
      free(buf);
      buf = NULL;
      break;
    }
    buf = nb;
    cap *= 2;
  }
  if (buf && ferror(f)) {
    free(buf);
    buf = NULL;
  }
  fclose(f);
  if (buf) buf[n] = '\0';
  return buf;
}

/* ---- argument parsing ---- */

/* The tools' one number parser (tools/common/cli.h) serves the processes too. */
bool wham_node_parse_double(const char *s, double *out) { return wham_cli_parse_double(s, out); }

bool wham_node_parse_int64(const char *s, int64_t *out) {
  long long v;
  if (!wham_cli_parse_int(s, INT64_MIN, INT64_MAX, &v)) return false;
  *out = (int64_t)v;
  return true;
}
