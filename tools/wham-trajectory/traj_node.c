/* traj_node.c: Phase 2 and the controller as a process.
 *
 * The controller answers each state with the command of that state's tick,
 * computed from the state alone (time, joint angles and velocities), so a
 * state that arrives twice (the plant re-sends it when a command is lost)
 * gets the same command twice and the run does not depend on the link.
 *
 * What the bus may do wrong is described in traj_node.h (plans twice, a
 * plant restarted, a logger started late). */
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
  o.scene_yaml = NULL;
  o.republish_s = 1.0;
  return o;
}

enum { TRAJ_NODE_MAX_LOGGERS = 16 };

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
  int64_t max_tick;      /* the newest state tick handled, -1 before the first */
  bool plan_conflict;    /* a different plan arrived after the first; why in abort_msg */
  bool plant_restarted;  /* another wham-plant appeared once commands were sent; why in abort_msg */
  char abort_msg[400];
  /* the messages re-published for a logger started late */
  bool have_traj_msg;
  wham_trajectory_t traj_msg;
  int64_t latched_utime; /* wall clock [us] of their last publication, 0 before the first */
  double last_republish; /* monotonic s of the same */
  bool republish_asked;  /* a wham-logger said it misses one of them */
  int32_t loggers[TRAJ_NODE_MAX_LOGGERS]; /* pids of the wham-loggers heard */
  int n_loggers;
} node;

/* Two plans are the same when they encode to the same bytes once the time
 * they were made and published is set aside. */
static bool plan_same(const wham_plan_t *a, const wham_plan_t *b) {
  wham_plan_t x = *a, y = *b;
  x.utime = y.utime = 0;
  x.planning_time_ms = y.planning_time_ms = 0.0;
  void *bx = NULL, *by = NULL;
  size_t nx = 0, ny = 0;
  bool same = wham_msg_encode(&wham_msg_plan, &x, &bx, &nx) == WHAM_OK &&
              wham_msg_encode(&wham_msg_plan, &y, &by, &ny) == WHAM_OK && nx == ny && memcmp(bx, by, nx) == 0;
  free(bx);
  free(by);
  return same;
}

static void on_plan(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  node *n = user;
  if (!n->have_plan) {
    if (wham_msg_decode(&wham_msg_plan, rbuf->data, rbuf->data_size, &n->plan) != WHAM_OK) {
      wham_node_log("ignored a WHAM_PLAN message that does not decode");
      return;
    }
    n->have_plan = true;
    return;
  }
  if (n->plan_conflict) return;
  wham_plan_t m;
  if (wham_msg_decode(&wham_msg_plan, rbuf->data, rbuf->data_size, &m) != WHAM_OK) {
    wham_node_log("ignored a WHAM_PLAN message that does not decode");
    return;
  }
  if (plan_same(&m, &n->plan)) {
    if (m.utime != n->plan.utime) n->rep->plans_repeated++; /* not this process's own re-publication */
  } else {
    n->plan_conflict = true;
    snprintf(n->abort_msg, sizeof n->abort_msg,
             "run aborted: a second, different plan on WHAM_PLAN (scene '%s', seed %lld, %d subgoals, path of %d) "
             "while running the plan of scene '%s', seed %lld (%d subgoals, path of %d); two plans are never mixed",
             m.scene, (long long)m.seed, m.num_subgoals, m.path_length, n->plan.scene, (long long)n->plan.seed,
             n->plan.num_subgoals, n->plan.path_length);
  }
  wham_msg_release(&wham_msg_plan, &m);
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)channel;
  node *n = user;
  wham_status_t m;
  if (wham_msg_decode(&wham_msg_status, rbuf->data, rbuf->data_size, &m) != WHAM_OK) return;
  if (!strcmp(m.process, "wham-plant") && m.pid > 0 && m.pid != n->rep->plant_pid) {
    if (n->rep->plant_pid == 0 || n->rep->commands == 0) {
      n->rep->plant_pid = m.pid; /* before the first command, the newest plant is the plant of the run */
    } else if (!n->plant_restarted) {
      n->plant_restarted = true;
      snprintf(n->abort_msg, sizeof n->abort_msg,
               "run aborted: the plant restarted mid-run: wham-plant pid %d drove the run up to tick %lld, now "
               "wham-plant pid %d is on the bus (a new plant starts again from tick 0 and cannot resume the run)",
               (int)n->rep->plant_pid, (long long)n->max_tick, (int)m.pid);
    }
  } else if (!strcmp(m.process, "wham-logger")) {
    bool known = false;
    for (int i = 0; i < n->n_loggers && !known; i++) known = n->loggers[i] == m.pid;
    if (!known && n->n_loggers < TRAJ_NODE_MAX_LOGGERS) n->loggers[n->n_loggers++] = m.pid;
    /* a logger that says what it misses: new (started after the last publication, or not), or
     * heard long enough after the last publication to have had it */
    if (m.end_of_run || m.state != WHAM_STATUS_T_STATE_RUNNING || !strstr(m.message, "missing") ||
        n->latched_utime == 0 || (known && m.utime <= n->latched_utime + 100000)) {
      wham_msg_release(&wham_msg_status, &m);
      return;
    }
    if (!n->republish_asked) wham_node_log("wham-logger pid %d says '%s': publishing them again", (int)m.pid, m.message);
    n->republish_asked = true;
  }
  wham_msg_release(&wham_msg_status, &m);
}

/* Publish scene, plan and trajectory again (as first published: same utime). */
static void republish(node *n) {
  if (n->opt->scene_yaml) {
    wham_scene_t sm = {wham_node_now_us(), (char *)n->s->name, (char *)n->s->path, (char *)n->opt->scene_yaml};
    wham_node_publish(n->lcm, WHAM_CHANNEL_SCENE, &wham_msg_scene, &sm);
  }
  wham_node_publish(n->lcm, WHAM_CHANNEL_PLAN, &wham_msg_plan, &n->plan);
  if (n->have_traj_msg) wham_node_publish(n->lcm, WHAM_CHANNEL_TRAJECTORY, &wham_msg_trajectory, &n->traj_msg);
  n->latched_utime = wham_node_now_us();
  n->last_republish = wham_node_monotonic_s();
  n->republish_asked = false;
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
  if ((int64_t)st.tick < n->max_tick) {
    n->rep->stale_states++; /* a late copy: its command would be stale at the plant */
    return;
  }
  n->max_tick = (int64_t)st.tick;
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
  n.max_tick = -1;
  rep->final_tick = -1;
  wham_status result = WHAM_OK;
  n.hb = wham_heartbeat_create(lcm, "wham-trajectory", 0.5);
  lcm_subscription_t *sp = lcm_subscribe(lcm, WHAM_CHANNEL_PLAN, on_plan, &n);
  lcm_subscription_t *ss = NULL;
  lcm_subscription_t *sst = lcm_subscribe(lcm, WHAM_CHANNEL_STATUS, on_status, &n);
  if (!n.hb || !sp || !sst) {
    snprintf(err, err_size, "cannot set up the heartbeat or subscribe");
    result = WHAM_ERR_IO;
    goto done;
  }
  /* Phase 2 takes seconds in a slow build: room for what comes meanwhile (a second plan above all) */
  lcm_subscription_set_queue_capacity(sp, 100);
  lcm_subscription_set_queue_capacity(sst, 1000);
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
  wham_node_drain(lcm); /* what came during Phase 2: a second plan, another plant */
  if (rep->traj.outcome == WHAM_TRAJ_UNVERIFIED)
    wham_node_log("the trajectory is unverified (%d quasi-static steps failed Check_Static, %d dynamic "
                  "intervals have no verified torque); executing it anyway",
                  rep->traj.static_failures, rep->traj.dyn_unverified);
  if (wham_convert_trajectory_to_msg(n.tr, s, &n.traj_msg) == WHAM_OK) {
    n.have_traj_msg = true;
    n.traj_msg.utime = wham_node_now_us();
    if (wham_node_publish(lcm, WHAM_CHANNEL_TRAJECTORY, &wham_msg_trajectory, &n.traj_msg) != WHAM_OK)
      wham_node_log("could not publish the trajectory on WHAM_TRAJECTORY");
  }
  n.latched_utime = wham_node_now_us();
  n.last_republish = wham_node_monotonic_s();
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
    if (n.plan_conflict || n.plant_restarted) {
      snprintf(err, err_size, "%s", n.abort_msg);
      rep->outcome = TRAJ_NODE_ABORTED;
      end_run(&n, WHAM_STATUS_T_STATE_FAILED, err);
      goto done;
    }
    if (n.republish_asked || (opt->republish_s > 0 && wham_node_monotonic_s() - n.last_republish >= opt->republish_s)) {
      republish(&n);
      rep->republished++;
    }
    if (wham_node_monotonic_s() - n.last_state > opt->state_timeout_s) {
      snprintf(err, err_size, "no state from the plant for %.1f s (last tick %lld)", opt->state_timeout_s,
               (long long)rep->final_tick);
      rep->outcome = TRAJ_NODE_NO_STATE;
      end_run(&n, WHAM_STATUS_T_STATE_FAILED, err);
      goto done;
    }
    int wait_ms = wham_heartbeat_due_ms(n.hb);
    if (opt->republish_s > 0) {
      int r = (int)ceil((n.last_republish + opt->republish_s - wham_node_monotonic_s()) * 1e3);
      if (r < wait_ms) wait_ms = r < 0 ? 0 : r;
    }
    wham_node_event ev = wham_node_handle(lcm, wait_ms);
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
  if (sst) lcm_unsubscribe(lcm, sst);
  if (n.have_traj_msg) wham_convert_trajectory_release(&n.traj_msg);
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
    wham_node_log_scene_error(&e, a->scene_path);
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
  char *yaml = wham_node_read_text(a->scene_path);
  opt.scene_yaml = yaml;
  traj_node_report rep;
  wham_status st = traj_node_run(lcm, &s, &opt, &rep, err, sizeof err);
  lcm_destroy(lcm);
  free(yaml);
  if (st != WHAM_OK) {
    wham_node_log("%s", err[0] ? err : wham_status_str(st));
    return 1;
  }
  wham_node_log("%s (%lld commands sent; %lld repeated plans ignored, %lld stale states not answered, "
                "scene, plan and trajectory re-published %lld times)",
                err, (long long)rep.commands, (long long)rep.plans_repeated, (long long)rep.stale_states,
                (long long)rep.republished);
  switch (rep.outcome) {
  case TRAJ_NODE_GOAL_REACHED: return 0;
  case TRAJ_NODE_BAD_PLAN: return 2;
  default: return 1;
  }
}
