/* run_log.c: a library run written as an LCM log (see run_log.h). */
#include "run_log.h"

#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "wham/plan.h"
#include "wham/sim.h"
#include "wham/traj.h"
#include "wham_channels.h"
#include "wham_convert.h"
#include "wham_node.h"

typedef struct writer {
  lcm_eventlog_t *log;
  const run_log_options *o;
  int64_t utime;
  long events;
  char *err;
  size_t err_size;
} writer;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* msg as the next event, at the log's present time. 0, or 1 with err set. */
static int put(writer *w, const char *channel, const wham_msg_type *type, const void *msg) {
  if (w->o->hook) w->o->hook(w->o->hook_ctx, type, msg);
  void *buf;
  size_t len;
  if (wham_msg_encode(type, msg, &buf, &len) != WHAM_OK) {
    snprintf(w->err, w->err_size, "cannot encode a %s", wham_msg_type_name(type));
    return 1;
  }
  lcm_eventlog_event_t ev = {0, w->utime, (int32_t)strlen(channel), (int32_t)len, (char *)channel, buf};
  int bad = lcm_eventlog_write_event(w->log, &ev) != 0;
  free(buf);
  if (bad) {
    snprintf(w->err, w->err_size, "cannot write the log");
    return 1;
  }
  w->events++;
  w->utime += w->o->event_us;
  return 0;
}

/* The plant from the scene's initial state, stepped by tr's controller: the
 * status, then a state a tick and the command after it. 0, or 1 with err. */
static int plant(writer *w, const wham_scene *s, const wham_traj *tr, run_log_report *r) {
  wham_sim_options so = wham_sim_options_default(s);
  char hello_msg[96];
  snprintf(hello_msg, sizeof hello_msg, "stepping mu=%.17g dt=%.17g", so.mu, so.dt);
  wham_status_t hello = {w->utime, (char *)"wham-plant", 1, WHAM_STATUS_T_STATE_RUNNING, 0, hello_msg, 0};
  if (put(w, WHAM_CHANNEL_STATUS, &wham_msg_status, &hello)) return 1;
  wham_sim *sim = wham_sim_create(s, &so, NULL);
  if (!sim) {
    snprintf(w->err, w->err_size, "no plant");
    return 1;
  }
  int ticks = w->o->to_end ? (int)lround((wham_traj_duration(tr) + 0.5) / so.dt) : w->o->ticks;
  double t0 = now_s();
  int k = 0, rc = 0;
  for (;; k++) {
    wham_sim_state st = wham_sim_get_state(sim);
    const wham_sim_contact *sc = NULL;
    int nc = wham_sim_contacts(sim, &sc);
    wham_contact_t cm[WHAM_MAX_CONTACTS];
    wham_state_t sm;
    memset(&sm, 0, sizeof sm);
    if (wham_convert_state_to_msg(&st, sc, nc, cm, WHAM_MAX_CONTACTS, &sm) != WHAM_OK) {
      r->failed = "state message";
      break;
    }
    sm.utime = w->utime;
    sm.last_command_tick = k - 1;
    if ((rc = put(w, WHAM_CHANNEL_STATE, &wham_msg_state, &sm))) break;
    if (k == ticks) break;
    wham_traj_command c;
    if (wham_traj_control(tr, s, st.t, st.q.theta, st.theta_dot, &c) != WHAM_OK) {
      r->failed = "controller";
      break;
    }
    w->utime += w->o->step_us;
    wham_command_t cmd = {w->utime, k, {c.tau[0], c.tau[1]}, {0, 0}, {0, 0}, {0, 0}, (int8_t)c.mode,
                          (int8_t)c.vel_finger};
    cmd.theta_ref[c.vel_finger] = c.theta_ref;
    cmd.theta_dot_ref[c.vel_finger] = c.theta_dot_ref;
    if ((rc = put(w, WHAM_CHANNEL_COMMAND, &wham_msg_command, &cmd))) break;
    if (wham_sim_step(sim, c.tau) != WHAM_OK) {
      r->failed = "plant step";
      break;
    }
  }
  r->sim_s = now_s() - t0;
  r->ticks = k;
  wham_sim_destroy(sim);
  return rc;
}

int run_log_write(const char *scene_file, const char *log_path, const run_log_options *o,
                  run_log_report *r, char *err, size_t err_size) {
  memset(r, 0, sizeof *r);
  writer w = {NULL, o, 1700000000000000LL, 0, err, err_size};
  wham_scene s;
  wham_error e;
  if (wham_scene_load(scene_file, &s, &e) != WHAM_OK) {
    snprintf(err, err_size, "%s", e.message);
    return 1;
  }
  char *text = wham_node_read_text(scene_file);
  if (!text) {
    snprintf(err, err_size, "cannot read the scene");
    return 1;
  }
  wham_planner *p = NULL;
  wham_traj *tr = NULL;
  int rc = 1;
  w.log = lcm_eventlog_create(log_path, "w");
  if (!w.log) {
    snprintf(err, err_size, "cannot write %s", log_path);
    goto out;
  }
  wham_scene_t scm = {w.utime, s.name, (char *)(o->scene_path ? o->scene_path : scene_file), text};
  if (put(&w, WHAM_CHANNEL_SCENE, &wham_msg_scene, &scm)) goto out;

  /* Phase 1 */
  wham_plan_options po = wham_plan_options_from_scene(&s);
  wham_plan_report pr;
  double t0 = now_s();
  if (wham_planner_create(&s, &po, &p) != WHAM_OK || wham_planner_run(p, &pr) != WHAM_OK ||
      pr.outcome != WHAM_PLAN_FOUND) {
    snprintf(err, err_size, "no plan");
    goto out;
  }
  r->plan_ms = 1e3 * (now_s() - t0);
  r->subgoals = wham_planner_subgoal_count(p);
  wham_planner_path(p, &r->path);
  w.utime += o->step_us;
  wham_plan_t pm;
  if (wham_convert_plan_to_msg(p, s.name, po.seed, o->plan_ms < 0 ? r->plan_ms : o->plan_ms, &pm) !=
      WHAM_OK) {
    snprintf(err, err_size, "the plan does not fit a message");
    goto out;
  }
  pm.utime = w.utime;
  int bad = put(&w, WHAM_CHANNEL_PLAN, &wham_msg_plan, &pm);
  wham_convert_plan_release(&pm);
  if (bad) goto out;

  /* Phase 2 */
  wham_traj_report trr;
  if (wham_traj_generate_from_planner(&s, p, NULL, &tr, &trr) != WHAM_OK || !tr) {
    snprintf(err, err_size, "no trajectory");
    goto out;
  }
  r->samples = wham_traj_sample_count(tr);
  w.utime += o->step_us;
  wham_trajectory_t tm;
  if (wham_convert_trajectory_to_msg(tr, &s, &tm) != WHAM_OK) {
    snprintf(err, err_size, "the trajectory does not fit a message");
    goto out;
  }
  tm.utime = w.utime;
  int all = tm.num_samples;
  if (o->max_samples > 0 && tm.num_samples > o->max_samples) tm.num_samples = o->max_samples;
  bad = put(&w, WHAM_CHANNEL_TRAJECTORY, &wham_msg_trajectory, &tm);
  tm.num_samples = all;
  wham_convert_trajectory_release(&tm);
  if (bad) goto out;

  /* the plant, and the end of the run */
  if (plant(&w, &s, tr, r)) goto out;
  w.utime += o->step_us;
  wham_status_t bye = {w.utime, (char *)o->end_sender, 1, WHAM_STATUS_T_STATE_DONE, r->ticks,
                       (char *)"run over", 1};
  if (put(&w, WHAM_CHANNEL_STATUS, &wham_msg_status, &bye)) goto out;
  rc = 0;
out:
  if (w.log) lcm_eventlog_destroy(w.log);
  r->events = w.events;
  wham_traj_destroy(tr);
  wham_planner_destroy(p);
  free(text);
  return rc;
}
