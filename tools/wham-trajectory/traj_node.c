/* traj_node.c: Phase 2 and the controller as a process.
 *
 * The controller answers each state with the command of that state's tick,
 * computed from the state alone (time, joint angles and velocities), so a
 * state that arrives twice (the plant re-sends it when a command is lost)
 * gets the same command twice and the run does not depend on the link. */
#include "traj_node.h"

#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wham_channels.h"
#include "wham_convert.h"
#include "wham_node.h"

traj_node_options traj_node_options_default(const wham_scene *s) {
  traj_node_options o;
  memset(&o, 0, sizeof o);
  o.plan_timeout_s = 60.0;
  o.state_timeout_s = 10.0;
  o.settle_s = 0.5;
  o.traj = wham_traj_options_from_scene(s);
  o.plan = wham_plan_options_from_scene(s);
  return o;
}

typedef struct node {
  lcm_t *lcm;
  const wham_scene *s;
  const traj_node_options *opt;
  traj_node_report *rep;
  wham_heartbeat *hb;
  bool have_plan;
  wham_plan_t plan;      /* decoded, owned */
  wham_traj *tr;
  double plant_dt;
  bool ended;
  double last_state;     /* monotonic s */
} node;

static void on_plan(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  node *n = user;
  if (n->have_plan) return;
  if (wham_msg_decode(&wham_msg_plan, rbuf->data, rbuf->data_size, &n->plan) != WHAM_OK) {
    wham_node_log("ignored a WHAM_PLAN message that does not decode");
    return;
  }
  n->have_plan = true;
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  node *n = user;
  if (!n->tr || n->ended) return;
  wham_state_t m;
  if (wham_msg_decode(&wham_msg_state, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return;
  wham_sim_state st;
  wham_status cs = wham_convert_state_from_msg(&m, &st);
  wham_msg_release(&wham_msg_state, &m);
  if (cs != WHAM_OK) return;
  n->last_state = wham_node_monotonic_s();
  n->rep->final_tick = (int64_t)st.tick;
  n->rep->final = st.q;
  if ((int64_t)st.tick >= n->rep->end_tick) {
    n->ended = true;
    return;
  }
  wham_traj_command c;
  if (wham_traj_control(n->tr, n->s, st.t, st.q.theta, st.theta_dot, &c) != WHAM_OK) return;
  const wham_traj_sample *sm = wham_traj_sample_at(n->tr, c.sample);
  wham_command_t cmd = wham_convert_command_to_msg(&c, sm ? sm->tau_v_ff : 0.0, (int64_t)st.tick);
  cmd.utime = wham_node_now_us();
  if (wham_node_publish(n->lcm, WHAM_CHANNEL_COMMAND, &wham_msg_command, &cmd) == WHAM_OK) n->rep->commands++;
  wham_heartbeat_set(n->hb, WHAM_STATUS_T_STATE_RUNNING, (int64_t)st.tick, NULL);
}

/* The first WHAM_PLAN event of an LCM log, decoded into *plan. */
static bool plan_from_log(const char *path, wham_plan_t *plan, char *err, size_t err_size) {
  lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
  if (!log) {
    snprintf(err, err_size, "%s: cannot open the log", path);
    return false;
  }
  bool ok = false, seen = false;
  lcm_eventlog_event_t *ev;
  while (!ok && (ev = lcm_eventlog_read_next_event(log)) != NULL) {
    if (ev->channel && strcmp(ev->channel, WHAM_CHANNEL_PLAN) == 0) {
      seen = true;
      size_t where = 0;
      wham_status st = wham_msg_check(&wham_msg_plan, ev->data, (size_t)ev->datalen, &where);
      if (st == WHAM_OK && wham_msg_decode(&wham_msg_plan, ev->data, (size_t)ev->datalen, plan) == WHAM_OK)
        ok = true;
      else
        snprintf(err, err_size, "%s: event %lld on WHAM_PLAN does not decode (%s at byte %zu)", path,
                 (long long)ev->eventnum, wham_status_str(st), where);
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  if (!ok && !seen) snprintf(err, err_size, "%s: no WHAM_PLAN event in the log", path);
  return ok;
}

static void end_run(node *n, int8_t state, const char *message) {
  wham_heartbeat_set(n->hb, state, n->rep->final_tick, message);
  /* three times: every listener (logger, plant, wham-run) must hear it */
  for (int i = 0; i < 3; i++) wham_heartbeat_publish(n->hb, true);
}

static bool wait_for_plan(node *n, char *err, size_t err_size) {
  double deadline = wham_node_monotonic_s() + n->opt->plan_timeout_s;
  while (!n->have_plan) {
    double left = deadline - wham_node_monotonic_s();
    if (left <= 0) {
      snprintf(err, err_size, "no plan on WHAM_PLAN within %.1f s", n->opt->plan_timeout_s);
      n->rep->outcome = TRAJ_NODE_NO_PLAN;
      return false;
    }
    int t = wham_heartbeat_due_ms(n->hb);
    if (t > (int)(left * 1e3) + 1) t = (int)(left * 1e3) + 1;
    wham_node_event ev = wham_node_handle(n->lcm, t);
    if (ev == WHAM_NODE_STOP) {
      n->rep->outcome = TRAJ_NODE_SIGNAL;
      snprintf(err, err_size, "stopped by a signal while waiting for the plan");
      return false;
    }
    if (ev == WHAM_NODE_ERROR) {
      snprintf(err, err_size, "LCM receive failed");
      n->rep->outcome = TRAJ_NODE_NO_PLAN;
      return false;
    }
    wham_heartbeat_poll(n->hb);
  }
  return true;
}

static bool make_trajectory(node *n, char *err, size_t err_size) {
  wham_subgoal *path = calloc(WHAM_MSG_MAX_PATH, sizeof *path);
  if (!path) {
    snprintf(err, err_size, "out of memory");
    n->rep->outcome = TRAJ_NODE_NO_TRAJECTORY;
    return false;
  }
  int np = 0;
  wham_status st = wham_convert_path_from_msg(n->s, &n->plan, &n->opt->plan, path, WHAM_MSG_MAX_PATH, &np);
  if (st == WHAM_ERR_INFEASIBLE) {
    snprintf(err, err_size, "the plan of scene '%s' (seed %lld) has no path to the goal, so no trajectory",
             n->plan.scene, (long long)n->plan.seed);
    n->rep->outcome = TRAJ_NODE_NO_PLAN;
  } else if (st != WHAM_OK) {
    snprintf(err, err_size, "the plan of scene '%s' does not fit scene '%s': %s", n->plan.scene, n->s->name,
             wham_status_str(st));
    n->rep->outcome = TRAJ_NODE_BAD_PLAN;
  } else {
    st = wham_traj_generate(n->s, path, np, &n->opt->traj, &n->tr, &n->rep->traj);
    if (st != WHAM_OK) {
      snprintf(err, err_size, "trajectory generation failed: %s", wham_status_str(st));
      n->rep->outcome = TRAJ_NODE_NO_TRAJECTORY;
    } else if (!n->tr) {
      snprintf(err, err_size, "no trajectory for the plan: %s", n->rep->traj.message);
      n->rep->outcome = TRAJ_NODE_NO_TRAJECTORY;
    }
  }
  free(path);
  return n->tr != NULL;
}

wham_status traj_node_run(lcm_t *lcm, const wham_scene *s, const traj_node_options *opt,
                          traj_node_report *rep, char *err, size_t err_size) {
  if (!lcm || !s || !opt || !rep || !err || err_size == 0 || !(opt->settle_s >= 0) ||
      !(opt->plan_timeout_s > 0) || !(opt->state_timeout_s > 0) || !(s->plant.dt > 0))
    return WHAM_ERR_INVALID_ARG;
  memset(rep, 0, sizeof *rep);
  err[0] = '\0';
  node n;
  memset(&n, 0, sizeof n);
  n.lcm = lcm;
  n.s = s;
  n.opt = opt;
  n.rep = rep;
  n.plant_dt = s->plant.dt;
  rep->final_tick = -1;
  wham_status result = WHAM_OK;
  n.hb = wham_heartbeat_create(lcm, "wham-trajectory", 0.5);
  lcm_subscription_t *sp = lcm_subscribe(lcm, WHAM_CHANNEL_PLAN, on_plan, &n);
  lcm_subscription_t *ss = NULL;
  if (!n.hb || !sp) {
    snprintf(err, err_size, "cannot set up the heartbeat or subscribe");
    result = WHAM_ERR_IO;
    goto done;
  }
  wham_heartbeat_set(n.hb, WHAM_STATUS_T_STATE_STARTING, 0, "waiting for the plan");
  if (opt->plan_log) {
    if (!plan_from_log(opt->plan_log, &n.plan, err, err_size)) {
      rep->outcome = TRAJ_NODE_BAD_PLAN;
      end_run(&n, WHAM_STATUS_T_STATE_FAILED, err);
      goto done;
    }
    n.have_plan = true;
  } else if (!wait_for_plan(&n, err, err_size)) {
    end_run(&n, WHAM_STATUS_T_STATE_FAILED, err);
    goto done;
  }
  wham_heartbeat_set(n.hb, WHAM_STATUS_T_STATE_RUNNING, 0, "plan received");
  if (!make_trajectory(&n, err, err_size)) {
    end_run(&n, WHAM_STATUS_T_STATE_FAILED, err);
    goto done;
  }
  if (rep->traj.outcome == WHAM_TRAJ_UNVERIFIED)
    wham_node_log("the trajectory is unverified (%d quasi-static steps failed Check_Static, %d dynamic "
                  "intervals have no verified torque); executing it anyway",
                  rep->traj.static_failures, rep->traj.dyn_unverified);
  wham_trajectory_t tm;
  if (wham_convert_trajectory_to_msg(n.tr, s, &tm) == WHAM_OK) {
    tm.utime = wham_node_now_us();
    if (wham_node_publish(lcm, WHAM_CHANNEL_TRAJECTORY, &wham_msg_trajectory, &tm) != WHAM_OK)
      wham_node_log("could not publish the trajectory on WHAM_TRAJECTORY");
    wham_convert_trajectory_release(&tm);
  }
  rep->end_tick = (int64_t)ceil((wham_traj_duration(n.tr) + opt->settle_s) / n.plant_dt - 1e-9);
  /* subscribe to the states only now: the plant re-sends its state while it waits, and a backlog
   * of those re-sends from the time Phase 2 took would each be answered in vain */
  ss = lcm_subscribe(lcm, WHAM_CHANNEL_STATE, on_state, &n);
  if (!ss) {
    snprintf(err, err_size, "cannot subscribe to %s", WHAM_CHANNEL_STATE);
    result = WHAM_ERR_IO;
    goto done;
  }
  lcm_subscription_set_queue_capacity(ss, 1000);
  n.last_state = wham_node_monotonic_s();
  while (!n.ended) {
    if (wham_node_monotonic_s() - n.last_state > opt->state_timeout_s) {
      snprintf(err, err_size, "no state from the plant for %.1f s (last tick %lld)", opt->state_timeout_s,
               (long long)rep->final_tick);
      rep->outcome = TRAJ_NODE_NO_STATE;
      end_run(&n, WHAM_STATUS_T_STATE_FAILED, err);
      goto done;
    }
    wham_node_event ev = wham_node_handle(lcm, wham_heartbeat_due_ms(n.hb));
    if (ev == WHAM_NODE_STOP) {
      rep->outcome = TRAJ_NODE_SIGNAL;
      snprintf(err, err_size, "stopped by a signal at tick %lld", (long long)rep->final_tick);
      wham_heartbeat_set(n.hb, WHAM_STATUS_T_STATE_FAILED, rep->final_tick, err);
      goto done;
    }
    if (ev == WHAM_NODE_ERROR) {
      snprintf(err, err_size, "LCM receive failed");
      result = WHAM_ERR_IO;
      goto done;
    }
    wham_heartbeat_poll(n.hb);
  }
  rep->goal_error[0] = fabs(rep->final.x - s->goal.pose.x);
  rep->goal_error[1] = fabs(rep->final.y - s->goal.pose.y);
  rep->goal_error[2] = fabs(wham_wrap_angle(rep->final.phi - s->goal.pose.phi));
  bool reached = wham_plan_at_goal(s, &rep->final);
  rep->outcome = reached ? TRAJ_NODE_GOAL_REACHED : TRAJ_NODE_GOAL_MISSED;
  snprintf(err, err_size, "goal %s at tick %lld: error %.4f m, %.4f m, %.4f rad (tolerance %.4f m, %.4f m, %.4f rad)",
           reached ? "reached" : "missed", (long long)rep->final_tick, rep->goal_error[0], rep->goal_error[1],
           rep->goal_error[2], s->goal.tolerance[0], s->goal.tolerance[1], s->goal.tolerance[2]);
  end_run(&n, reached ? WHAM_STATUS_T_STATE_DONE : WHAM_STATUS_T_STATE_FAILED, err);
done:
  if (sp) lcm_unsubscribe(lcm, sp);
  if (ss) lcm_unsubscribe(lcm, ss);
  wham_heartbeat_destroy(n.hb);
  wham_traj_destroy(n.tr);
  if (n.have_plan) wham_msg_release(&wham_msg_plan, &n.plan);
  return result;
}

int traj_node_main(const traj_args *a, const char *url, const char *plan_log) {
  wham_node_log_set_name("wham-trajectory");
  wham_scene s;
  wham_error e;
  if (wham_scene_load(a->scene_path, &s, &e) != WHAM_OK) {
    if (e.line > 0)
      wham_node_log("%s:%d: %s", e.file, e.line, e.message);
    else
      wham_node_log("%s: %s", e.file[0] ? e.file : a->scene_path, e.message);
    return 2;
  }
  traj_node_options opt = traj_node_options_default(&s);
  opt.plan_log = plan_log;
  if (a->have_seed) opt.plan.seed = a->seed;
  if (a->have_segment_time) opt.traj.segment_time = a->segment_time;
  if (a->have_time_per_rad) opt.traj.time_per_rad = a->time_per_rad;
  if (a->planner_fingers) opt.traj.assign_fingers = false;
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
  traj_node_report rep;
  wham_status st = traj_node_run(lcm, &s, &opt, &rep, err, sizeof err);
  lcm_destroy(lcm);
  if (st != WHAM_OK) {
    wham_node_log("%s", err[0] ? err : wham_status_str(st));
    return 1;
  }
  wham_node_log("%s (%lld commands sent)", err, (long long)rep.commands);
  switch (rep.outcome) {
  case TRAJ_NODE_GOAL_REACHED: return 0;
  case TRAJ_NODE_BAD_PLAN: return 2;
  default: return 1;
  }
}
