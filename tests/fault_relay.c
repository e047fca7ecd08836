/* wham_fault_relay: a test helper that stands between the controller's LCM
 * URL and the plant's and forwards what each side needs, reordering and
 * duplicating the commands on the way as a bad network would.
 *
 * Controller side to plant side: WHAM_COMMAND (with the faults below) and
 * every WHAM_STATUS not of process "wham-plant" (the plant must hear the end
 * of the run). Plant side to controller side: WHAM_STATE and the WHAM_STATUS
 * of "wham-plant". A message is never sent back to the side it came from, so
 * nothing loops.
 *
 * Faults, drawn from one seeded generator:
 *  - reorder F: a command is held back and sent right after the next one
 *    (or after --hold S when no next one comes);
 *  - duplicate F: a command is sent, and a copy again after 1 to 4 further
 *    commands (or after --hold S), so that it arrives behind newer ticks.
 * At the end of the run (a WHAM_STATUS with end_of_run from the controller
 * side) every held command is sent first, then the status; the relay goes on
 * forwarding the plant's last words for --linger S, then exits. */
#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "wham/rng.h"
#include "wham_channels.h"
#include "wham_node.h"

static const char usage[] =
    "usage: wham_fault_relay --controller-url URL --plant-url URL [--reorder F] [--duplicate F]\n"
    "                        [--seed N] [--hold S] [--linger S] [--timeout S]\n"
    "\n"
    "Forward WHAM_COMMAND and the others' WHAM_STATUS from the controller's URL to\n"
    "the plant's, WHAM_STATE and wham-plant's WHAM_STATUS back, and inject faults\n"
    "into the commands (a test helper).\n"
    "\n"
    "  --reorder F    hold back that share of the commands and send each right after\n"
    "                 the next command (default 0)\n"
    "  --duplicate F  send that share of the commands again after 1 to 4 further\n"
    "                 commands, behind newer ticks (default 0)\n"
    "  --seed N       seed of the choices (default 1)\n"
    "  --hold S       send a held command after S seconds when no next one came\n"
    "                 (default 0.05)\n"
    "  --linger S     after the end of the run, go on forwarding for S seconds (default 0.5)\n"
    "  --timeout S    give up after S seconds, exit 1 (default 120)\n"
    "\n"
    "On exit it prints one line on stderr: commands in, delivered, duplicated,\n"
    "reordered, delivered behind a newer tick; states and statuses forwarded.\n"
    "Exit status: 0 the run ended, 1 timeout or LCM failure, 2 bad usage.\n";

enum { MAX_PENDING = 64 };

typedef struct pending {
  void *data;
  size_t len;
  int after;       /* send once this many more fresh commands were sent */
  double deadline; /* or at this monotonic time */
} pending;

typedef struct relay {
  lcm_t *a, *b;
  wham_rng rng;
  double reorder, duplicate, hold;
  pending q[MAX_PENDING];
  int nq;
  bool end_of_run;
  int64_t max_tick;
  long long in, delivered, duplicated, reordered, behind, states, statuses;
} relay;

static void deliver(relay *r, const void *data, size_t len) {
  wham_command_t c;
  if (wham_msg_decode(&wham_msg_command, data, len, &c) == WHAM_OK) {
    if (c.tick < r->max_tick) r->behind++;
    if (c.tick > r->max_tick) r->max_tick = c.tick;
    wham_msg_release(&wham_msg_command, &c);
  }
  if (lcm_publish(r->b, WHAM_CHANNEL_COMMAND, data, (unsigned)len) == 0) r->delivered++;
}

static void send_pending(relay *r, int i) {
  deliver(r, r->q[i].data, r->q[i].len);
  free(r->q[i].data);
  memmove(&r->q[i], &r->q[i + 1], (size_t)(r->nq - i - 1) * sizeof r->q[0]);
  r->nq--;
}

static void push(relay *r, const void *data, size_t len, int after) {
  if (r->nq == MAX_PENDING) send_pending(r, 0);
  void *copy = malloc(len);
  if (!copy) return;
  memcpy(copy, data, len);
  r->q[r->nq++] = (pending){copy, len, after, wham_node_monotonic_s() + r->hold};
}

/* A fresh command went out: the held ones that waited for it follow, in order. */
static void after_fresh(relay *r) {
  for (int i = 0; i < r->nq; i++) r->q[i].after--;
  for (int i = 0; i < r->nq;)
    if (r->q[i].after <= 0) send_pending(r, i);
    else i++;
}

static void on_command(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  relay *r = user;
  r->in++;
  if (r->reorder > 0 && wham_rng_uniform(&r->rng) < r->reorder) {
    r->reordered++;
    push(r, rbuf->data, rbuf->data_size, 1);
    return;
  }
  deliver(r, rbuf->data, rbuf->data_size);
  after_fresh(r);
  if (r->duplicate > 0 && wham_rng_uniform(&r->rng) < r->duplicate) {
    r->duplicated++;
    push(r, rbuf->data, rbuf->data_size, 1 + (int)wham_rng_below(&r->rng, 4));
  }
}

static bool from_plant(const lcm_recv_buf_t *rbuf, bool *end_of_run) {
  wham_status_t m;
  if (wham_msg_decode(&wham_msg_status, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return false;
  bool plant = !strcmp(m.process, "wham-plant");
  *end_of_run = m.end_of_run;
  wham_msg_release(&wham_msg_status, &m);
  return plant;
}

static void on_status_a(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  relay *r = user;
  bool eor = false;
  if (from_plant(rbuf, &eor)) return; /* the plant's own, come back from this side */
  if (eor) {
    while (r->nq > 0) send_pending(r, 0);
    r->end_of_run = true;
  }
  if (lcm_publish(r->b, channel, rbuf->data, rbuf->data_size) == 0) r->statuses++;
}

static void on_state_b(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  relay *r = user;
  if (lcm_publish(r->a, channel, rbuf->data, rbuf->data_size) == 0) r->states++;
}

static void on_status_b(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  relay *r = user;
  bool eor = false;
  if (!from_plant(rbuf, &eor)) return;
  if (lcm_publish(r->a, channel, rbuf->data, rbuf->data_size) == 0) r->statuses++;
}

static int bad(const char *what, const char *arg) {
  fprintf(stderr, "wham_fault_relay: %s '%s' (see --help)\n", what, arg);
  return 2;
}

int main(int argc, char **argv) {
  const char *ua = NULL, *ub = NULL;
  relay r;
  memset(&r, 0, sizeof r);
  r.hold = 0.05;
  r.max_tick = -1;
  long long seed = 1;
  double linger = 0.5, timeout = 120.0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help")) {
      fputs(usage, stdout);
      return 0;
    }
    if (i + 1 >= argc) return bad("missing value after", a);
    const char *v = argv[++i];
    double *d = !strcmp(a, "--reorder")     ? &r.reorder
                : !strcmp(a, "--duplicate") ? &r.duplicate
                : !strcmp(a, "--hold")      ? &r.hold
                : !strcmp(a, "--linger")    ? &linger
                : !strcmp(a, "--timeout")   ? &timeout
                                            : NULL;
    if (!strcmp(a, "--controller-url")) ua = v;
    else if (!strcmp(a, "--plant-url")) ub = v;
    else if (!strcmp(a, "--seed")) {
      if (!wham_cli_parse_int(v, 0, 9223372036854775807LL, &seed)) return bad("--seed wants an integer >= 0, not", v);
    } else if (d) {
      if (!wham_cli_parse_double(v, d) || *d < 0 || ((d == &r.reorder || d == &r.duplicate) && *d > 1))
        return bad("a fraction in [0, 1] or seconds >= 0 wanted, not", v);
    } else {
      return bad("unknown option", a);
    }
  }
  if (!ua || !ub) return bad("both URLs are needed:", "--controller-url, --plant-url");
  wham_node_log_set_name("wham_fault_relay");
  if (wham_node_signals_install() != WHAM_OK) return 1;
  char err[256];
  r.a = wham_node_lcm_create(ua, err, sizeof err);
  r.b = r.a ? wham_node_lcm_create(ub, err, sizeof err) : NULL;
  if (!r.a || !r.b) {
    wham_node_log("%s", err);
    if (r.a) lcm_destroy(r.a);
    return 2;
  }
  r.rng = wham_rng_make((uint64_t)seed);
  lcm_subscription_t *s1 = lcm_subscribe(r.a, WHAM_CHANNEL_COMMAND, on_command, &r);
  lcm_subscription_t *s2 = lcm_subscribe(r.a, WHAM_CHANNEL_STATUS, on_status_a, &r);
  lcm_subscription_t *s3 = lcm_subscribe(r.b, WHAM_CHANNEL_STATE, on_state_b, &r);
  lcm_subscription_t *s4 = lcm_subscribe(r.b, WHAM_CHANNEL_STATUS, on_status_b, &r);
  lcm_subscription_set_queue_capacity(s1, 1000);
  lcm_subscription_set_queue_capacity(s3, 1000);
  double t0 = wham_node_monotonic_s(), end_at = 0;
  int code = 0;
  for (;;) {
    double now = wham_node_monotonic_s();
    if (r.end_of_run && end_at == 0) end_at = now + linger;
    if (end_at > 0 && now >= end_at) break;
    if (now - t0 > timeout) {
      wham_node_log("no end of run within %.1f s", timeout);
      code = 1;
      break;
    }
    if (wham_node_stop_signal()) break;
    for (int i = 0; i < r.nq;)
      if (now >= r.q[i].deadline) send_pending(&r, i);
      else i++;
    struct pollfd fds[3] = {{lcm_get_fileno(r.a), POLLIN, 0}, {lcm_get_fileno(r.b), POLLIN, 0},
                            {wham_node_signal_fd(), POLLIN, 0}};
    int n = poll(fds, 3, 5);
    if (n < 0 && errno != EINTR) {
      code = 1;
      break;
    }
    if (n > 0 && (fds[0].revents & POLLIN) && lcm_handle(r.a) != 0) code = 1;
    if (n > 0 && (fds[1].revents & POLLIN) && lcm_handle(r.b) != 0) code = 1;
    if (code) break;
  }
  while (r.nq > 0) send_pending(&r, 0);
  wham_node_log("%lld commands in, %lld delivered (%lld duplicated, %lld reordered), %lld delivered behind a newer "
                "tick; %lld states, %lld statuses forwarded",
                r.in, r.delivered, r.duplicated, r.reordered, r.behind, r.states, r.statuses);
  lcm_unsubscribe(r.a, s1);
  lcm_unsubscribe(r.a, s2);
  lcm_unsubscribe(r.b, s3);
  lcm_unsubscribe(r.b, s4);
  lcm_destroy(r.b);
  lcm_destroy(r.a);
  return code;
}
