/* wham-logger's logic: an LCM subscriber that writes events with the
 * eventlog API. Writing in the handler keeps the order of arrival; LCM's
 * per-subscription queue is made unbounded so that a burst (a plan and a
 * trajectory among thousands of states) is never dropped while a write
 * waits on the disk. */
#include "wham_logger.h"

#include <errno.h>
#include <glib.h>
#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "wham_channels.h"
#include "wham_node.h"

wham_logger_options wham_logger_options_default(void) {
  wham_logger_options o = {
      .out_path = "wham.lcmlog",
      .channels = WHAM_CHANNELS_ALL,
      .timeout_s = 0.0,
      .stop_on_end_of_run = true,
      .heartbeat_period_s = 0.5,
      .process_name = "wham-logger",
      .ready = NULL,
      .ready_user = NULL,
  };
  return o;
}

typedef struct logger {
  lcm_eventlog_t *log;
  const wham_logger_options *opt;
  wham_logger_report *rep;
  bool end_of_run;
  int write_errno; /* set when a write failed */
  int32_t pid;
  /* The messages a run publishes once (scene, plan, trajectory): whether the
   * pattern takes each, and whether one was recorded. Until each taken one
   * is, the heartbeat says which are missing, so that a logger started late
   * gets them re-published (wham-trajectory answers). */
  bool wants[3], got[3];
} logger;

static const char *const latched[3] = {WHAM_CHANNEL_SCENE, WHAM_CHANNEL_PLAN, WHAM_CHANNEL_TRAJECTORY};

/* "recording", or "recording; missing WHAM_SCENE WHAM_PLAN ..." */
static void heartbeat_message(const logger *lg, char *buf, size_t n) {
  size_t k = (size_t)snprintf(buf, n, "recording");
  bool first = true;
  for (int i = 0; i < 3 && k < n; i++)
    if (lg->wants[i] && !lg->got[i]) {
      k += (size_t)snprintf(buf + k, n - k, "%s%s", first ? "; missing " : " ", latched[i]);
      first = false;
    }
}

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  logger *lg = user;
  if (lg->write_errno || (lg->end_of_run && lg->opt->stop_on_end_of_run)) return;
  lcm_eventlog_event_t ev = {
      .eventnum = lg->rep->events,
      .timestamp = rbuf->recv_utime,
      .channellen = (int32_t)strlen(channel),
      .datalen = (int32_t)rbuf->data_size,
      .channel = (char *)channel,
      .data = rbuf->data,
  };
  errno = 0;
  if (lcm_eventlog_write_event(lg->log, &ev) != 0) {
    lg->write_errno = errno ? errno : EIO;
    return;
  }
  lg->rep->events++;
  lg->rep->bytes += rbuf->data_size;
  for (int i = 0; i < 3; i++)
    if (!strcmp(channel, latched[i])) lg->got[i] = true;
  if (strcmp(channel, WHAM_CHANNEL_STATUS) != 0) return;
  wham_status_t st;
  if (wham_msg_decode(&wham_msg_status, rbuf->data, rbuf->data_size, &st) != WHAM_OK) {
    lg->rep->bad_status++;
    return;
  }
  if (st.pid == lg->pid && strcmp(st.process, lg->opt->process_name) == 0) lg->rep->own_events++;
  if (st.end_of_run && !lg->end_of_run) {
    lg->end_of_run = true;
    snprintf(lg->rep->ended_by, sizeof lg->rep->ended_by, "%s", st.process);
  }
  wham_msg_release(&wham_msg_status, &st);
}

static void set_err(char *err, size_t n, const char *fmt, const char *a, const char *b) {
  if (err && n) snprintf(err, n, fmt, a, b);
}

wham_status wham_logger_run(lcm_t *lcm, const wham_logger_options *opt, wham_logger_report *rep_out, char *err,
                            size_t err_size) {
  wham_logger_report rep_local;
  wham_logger_report *rep = rep_out ? rep_out : &rep_local;
  memset(rep, 0, sizeof *rep);
  if (err && err_size) err[0] = 0;
  if (!lcm || !opt || !opt->out_path || !*opt->out_path || !opt->channels || !*opt->channels ||
      !(opt->timeout_s >= 0) || !(opt->heartbeat_period_s >= 0) || !opt->process_name) {
    set_err(err, err_size, "%s%s", "invalid logger options", "");
    return WHAM_ERR_INVALID_ARG;
  }
  /* lcm_subscribe() compiles "^PATTERN$" with GLib and, in LCM 1.3.1, leaks
   * on a pattern it cannot compile: compile it here first, the same way, to
   * refuse it with GLib's reason. */
  gchar *anchored = g_strdup_printf("^%s$", opt->channels);
  GError *rerr = NULL;
  GRegex *re = g_regex_new(anchored, (GRegexCompileFlags)0, (GRegexMatchFlags)0, &rerr);
  g_free(anchored);
  if (!re) {
    set_err(err, err_size, "invalid channel pattern '%s': %s", opt->channels, rerr ? rerr->message : "?");
    if (rerr) g_error_free(rerr);
    return WHAM_ERR_INVALID_ARG;
  }

  double t0 = wham_node_monotonic_s();
  lcm_eventlog_t *log = lcm_eventlog_create(opt->out_path, "w");
  if (!log) {
    set_err(err, err_size, "cannot create %s: %s", opt->out_path, strerror(errno));
    g_regex_unref(re);
    return WHAM_ERR_IO;
  }
  logger lg = {.log = log, .opt = opt, .rep = rep, .pid = (int32_t)getpid()};
  for (int i = 0; i < 3; i++) lg.wants[i] = g_regex_match(re, latched[i], (GRegexMatchFlags)0, NULL);
  g_regex_unref(re);
  lcm_subscription_t *sub = lcm_subscribe(lcm, opt->channels, on_message, &lg);
  if (!sub) {
    lcm_eventlog_destroy(log);
    set_err(err, err_size, "cannot subscribe to channels '%s'%s", opt->channels, "");
    return WHAM_ERR_IO;
  }
  lcm_subscription_set_queue_capacity(sub, 0);

  wham_heartbeat *hb = NULL;
  if (opt->heartbeat_period_s > 0) {
    hb = wham_heartbeat_create(lcm, opt->process_name, opt->heartbeat_period_s);
    if (!hb) {
      lcm_unsubscribe(lcm, sub);
      lcm_eventlog_destroy(log);
      set_err(err, err_size, "%s%s", "out of memory", "");
      return WHAM_ERR_NO_MEMORY;
    }
    char hm[128];
    heartbeat_message(&lg, hm, sizeof hm);
    wham_heartbeat_set(hb, WHAM_STATUS_T_STATE_RUNNING, 0, hm);
  }

  if (opt->ready) opt->ready(lcm, opt->ready_user);
  wham_status result = WHAM_OK;
  double last_flush = t0;
  for (;;) {
    if (lg.write_errno) break;
    if (lg.end_of_run && opt->stop_on_end_of_run) {
      rep->outcome = WHAM_LOGGER_END_OF_RUN;
      break;
    }
    double now = wham_node_monotonic_s();
    if (opt->timeout_s > 0 && now - t0 >= opt->timeout_s) {
      rep->outcome = WHAM_LOGGER_TIMEOUT;
      break;
    }
    int wait_ms = 200;
    if (hb) {
      char hm[128];
      heartbeat_message(&lg, hm, sizeof hm);
      wham_heartbeat_set(hb, WHAM_STATUS_T_STATE_RUNNING, rep->events - rep->own_events, hm);
      if (wham_heartbeat_poll(hb) != WHAM_OK) wham_node_log("cannot publish a heartbeat");
      int due = wham_heartbeat_due_ms(hb);
      if (due < wait_ms) wait_ms = due;
    }
    /* a log that stays open for hours holds all but the last half second */
    if (now - last_flush >= 0.5) {
      if (fflush(log->f) != 0) {
        lg.write_errno = errno ? errno : EIO; /* a full disk shows here first */
        break;
      }
      last_flush = now;
    }
    if (opt->timeout_s > 0) {
      int left = (int)ceil((opt->timeout_s - (now - t0)) * 1000.0);
      if (left < wait_ms) wait_ms = left < 0 ? 0 : left;
    }
    wham_node_event ev = wham_node_handle(lcm, wait_ms);
    if (ev == WHAM_NODE_STOP) {
      rep->outcome = WHAM_LOGGER_SIGNAL;
      rep->stop_signal = wham_node_stop_signal();
      break;
    }
    if (ev == WHAM_NODE_ERROR) {
      set_err(err, err_size, "%s%s", "lcm_handle failed", "");
      result = WHAM_ERR_IO;
      break;
    }
  }
  /* what has arrived is recorded before the file closes */
  if (result == WHAM_OK && !lg.write_errno && rep->outcome != WHAM_LOGGER_END_OF_RUN) wham_node_drain(lcm);

  lcm_unsubscribe(lcm, sub);
  int flush_failed = fflush(log->f) != 0 || ferror(log->f);
  int flush_errno = errno;
  lcm_eventlog_destroy(log);
  if (lg.write_errno || flush_failed) {
    set_err(err, err_size, "cannot write %s: %s", opt->out_path,
            strerror(lg.write_errno ? lg.write_errno : flush_errno));
    result = WHAM_ERR_IO;
  }
  if (hb) {
    int ok = result == WHAM_OK;
    wham_heartbeat_set(hb, ok ? WHAM_STATUS_T_STATE_DONE : WHAM_STATUS_T_STATE_FAILED,
                       rep->events - rep->own_events, ok ? "log closed" : (err && *err ? err : "failed"));
    wham_heartbeat_destroy(hb);
  }
  rep->duration_s = wham_node_monotonic_s() - t0;
  return result;
}
