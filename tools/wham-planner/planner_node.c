/* planner_node.c: Phase 1 as the process of a run. LCM keeps nothing for
 * late subscribers, so the plan is published again and again until the
 * trajectory process shows (in its heartbeat) that it has it. */
#include "planner_node.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wham_channels.h"
#include "wham_convert.h"
#include "wham_node.h"

planner_node_options planner_node_options_default(const wham_scene *s) {
  planner_node_options o;
  o.plan = wham_plan_options_from_scene(s);
  o.resend_s = 0.1;
  o.ack_timeout_s = 10.0;
  o.serve = false;
  return o;
}

/* What the planner learns from WHAM_STATUS: whether wham-trajectory has the
 * plan (a heartbeat past STARTING), whether one is starting and waits for
 * it, and the end of the run. */
typedef struct status_watch {
  bool ack;
  bool end;
} status_watch;

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  status_watch *w = user;
  wham_status_t m;
  if (wham_msg_decode(&wham_msg_status, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return;
  if (m.end_of_run) w->end = true;
  if (strcmp(m.process, "wham-trajectory") == 0) {
    if (m.state != WHAM_STATUS_T_STATE_STARTING || m.end_of_run)
      w->ack = true;
    else
      w->ack = false; /* a trajectory process (again) waiting for a plan */
  }
  wham_msg_release(&wham_msg_status, &m);
}

wham_status planner_node_run(lcm_t *lcm, const wham_scene *s, const char *scene_yaml,
                             const planner_node_options *opt, planner_node_report *rep, char *err,
                             size_t err_size) {
  if (!lcm || !s || !opt || !rep || !err || err_size == 0) return WHAM_ERR_INVALID_ARG;
  memset(rep, 0, sizeof *rep);
  err[0] = '\0';
  wham_heartbeat *hb = wham_heartbeat_create(lcm, "wham-planner", 0.5);
  status_watch w = {false, false};
  lcm_subscription_t *sub = NULL;
  wham_planner *p = NULL;
  wham_plan_t pm;
  memset(&pm, 0, sizeof pm);
  wham_status st = WHAM_OK;
  if (!hb) {
    snprintf(err, err_size, "cannot set up the heartbeat or subscribe");
    st = WHAM_ERR_IO;
    goto done;
  }
  wham_heartbeat_set(hb, WHAM_STATUS_T_STATE_RUNNING, 0, "planning");
  if (scene_yaml) {
    wham_scene_t sm = {wham_node_now_us(), (char *)s->name, (char *)s->path, (char *)scene_yaml};
    if (wham_node_publish(lcm, WHAM_CHANNEL_SCENE, &wham_msg_scene, &sm) != WHAM_OK)
      wham_node_log("could not publish the scene on WHAM_SCENE");
  }
  st = wham_planner_create(s, &opt->plan, &p);
  if (st != WHAM_OK) {
    snprintf(err, err_size, "%s: cannot plan: %s", s->path, wham_status_str(st));
    goto done;
  }
  double t0 = wham_node_monotonic_s();
  st = wham_planner_run(p, &rep->plan);
  rep->planning_ms = 1e3 * (wham_node_monotonic_s() - t0);
  if (st != WHAM_OK) {
    snprintf(err, err_size, "planning failed: %s", wham_status_str(st));
    goto done;
  }
  st = wham_convert_plan_to_msg(p, s->name, opt->plan.seed, rep->planning_ms, &pm);
  if (st != WHAM_OK) {
    snprintf(err, err_size, "the plan does not fit a WHAM_PLAN message: %s", wham_status_str(st));
    goto done;
  }
  /* Listen for the acknowledgement only now: the statuses heard while planning (seconds in a
   * slow build) would fill the subscription's queue, and LCM drops what comes on a full queue,
   * the acknowledgement with it. It comes after the plan, so none is missed. */
  sub = lcm_subscribe(lcm, WHAM_CHANNEL_STATUS, on_status, &w);
  if (!sub) {
    snprintf(err, err_size, "cannot subscribe to %s", WHAM_CHANNEL_STATUS);
    st = WHAM_ERR_IO;
    goto done;
  }
  lcm_subscription_set_queue_capacity(sub, 1000);
  wham_heartbeat_set(hb, WHAM_STATUS_T_STATE_RUNNING, rep->plan.iterations,
                     pm.found ? "publishing the plan" : "publishing a plan without a path");
  double start = wham_node_monotonic_s(), next = start;
  bool stopped = false;
  while (!w.ack && wham_node_monotonic_s() - start < opt->ack_timeout_s) {
    double now = wham_node_monotonic_s();
    if (now >= next) {
      pm.utime = wham_node_now_us();
      if (wham_node_publish(lcm, WHAM_CHANNEL_PLAN, &wham_msg_plan, &pm) == WHAM_OK) rep->published++;
      next = now + opt->resend_s;
    }
    int t = (int)((next - wham_node_monotonic_s()) * 1e3) + 1;
    wham_node_event ev = wham_node_handle(lcm, t);
    if (ev == WHAM_NODE_STOP) {
      snprintf(err, err_size, "stopped by a signal before the plan was acknowledged");
      stopped = true;
      break;
    }
    if (ev == WHAM_NODE_ERROR) {
      snprintf(err, err_size, "LCM receive failed");
      st = WHAM_ERR_IO;
      goto done;
    }
    wham_heartbeat_poll(hb);
  }
  rep->acknowledged = w.ack;
  if (!w.ack && !err[0]) snprintf(err, err_size, "no acknowledgement of the plan from wham-trajectory within %.1f s",
                                  opt->ack_timeout_s);
  if (opt->serve && w.ack && pm.found && !stopped) {
    /* serve: a trajectory process that starts later (or again) is sent the
     * plan until it has it; the end of the run or a signal ends the job */
    wham_heartbeat_set(hb, WHAM_STATUS_T_STATE_RUNNING, rep->plan.iterations, "serving the plan");
    bool sending = false;
    next = wham_node_monotonic_s();
    while (!w.end) {
      double now = wham_node_monotonic_s();
      if (!w.ack && !sending) {
        sending = true;
        rep->requests++;
      }
      if (w.ack) sending = false;
      if (sending && now >= next) {
        pm.utime = wham_node_now_us();
        if (wham_node_publish(lcm, WHAM_CHANNEL_PLAN, &wham_msg_plan, &pm) == WHAM_OK) rep->published++;
        next = now + opt->resend_s;
      }
      wham_node_event ev = wham_node_handle(lcm, sending ? (int)(opt->resend_s * 1e3) + 1 : 100);
      if (ev == WHAM_NODE_STOP) break;
      if (ev == WHAM_NODE_ERROR) {
        snprintf(err, err_size, "LCM receive failed");
        st = WHAM_ERR_IO;
        goto done;
      }
      wham_heartbeat_poll(hb);
    }
    rep->end_of_run = w.end;
  }
done:
  if (hb) {
    bool ok = st == WHAM_OK && rep->acknowledged && pm.found;
    wham_heartbeat_set(hb, ok ? WHAM_STATUS_T_STATE_DONE : WHAM_STATUS_T_STATE_FAILED, rep->plan.iterations,
                       err[0] ? err : NULL);
  }
  if (sub) lcm_unsubscribe(lcm, sub);
  wham_heartbeat_destroy(hb);
  wham_convert_plan_release(&pm);
  wham_planner_destroy(p);
  return st;
}

int planner_node_main(const planner_args *a, const char *url) {
  wham_node_log_set_name("wham-planner");
  wham_scene s;
  wham_error e;
  if (wham_scene_load(a->scene_path, &s, &e) != WHAM_OK) {
    wham_node_log_scene_error(&e, a->scene_path);
    return 2;
  }
  planner_node_options opt = planner_node_options_default(&s);
  opt.serve = !a->once;
  if (a->have_seed) opt.plan.seed = a->seed;
  if (a->have_max_iterations) opt.plan.max_iterations = a->max_iterations;
  opt.plan.v_torque_share = a->v_torque_share;
  if (a->have_goal_share) opt.plan.goal_share = a->goal_share;
  if (wham_node_signals_install() != WHAM_OK) {
    wham_node_log("cannot install signal handlers");
    return 1;
  }
  char err[512];
  lcm_t *lcm = wham_node_lcm_create(wham_node_url(url), err, sizeof err);
  if (!lcm) {
    wham_node_log("%s", err);
    return 2;
  }
  char *yaml = wham_node_read_text(a->scene_path);
  planner_node_report rep;
  wham_status st = planner_node_run(lcm, &s, yaml, &opt, &rep, err, sizeof err);
  free(yaml);
  lcm_destroy(lcm);
  if (st != WHAM_OK) {
    wham_node_log("%s", err);
    return st == WHAM_ERR_INVALID_SCENE ? 2 : 1;
  }
  wham_node_log("%s after %d iterations, %d subgoals, path of %d, %.1f ms; plan published %d times%s%s",
                wham_plan_outcome_name(rep.plan.outcome), rep.plan.iterations, rep.plan.subgoals,
                rep.plan.path_length, rep.planning_ms, rep.published, rep.acknowledged ? ", acknowledged" : ": ",
                rep.acknowledged ? "" : err);
  if (opt.serve && rep.acknowledged)
    wham_node_log("served the plan to %d later start(s) of wham-trajectory; %s", rep.requests,
                  rep.end_of_run ? "the run ended" : "stopped by a signal");
  if (rep.plan.outcome != WHAM_PLAN_FOUND) {
    wham_node_log("no path to the goal: %s", wham_plan_outcome_name(rep.plan.outcome));
    return 1;
  }
  return rep.acknowledged ? 0 : 1;
}
