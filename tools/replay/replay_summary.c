/* replay_summary.c: the summary of a collected run, as a struct, JSON and text. */
#include <limits.h>
#include <math.h>
#include <string.h>

#include "json.h"
#include "replay.h"
#include "replay_internal.h"
#include "wham/geom.h"

static const char *finger_name(int f) {
  return f == WHAM_LEFT ? "left" : f == WHAM_RIGHT ? "right" : "unknown";
}

/* Append an interval of mode m starting at t0, or extend the last one.
 * *last is the mode of the last interval, also beyond the listed ones
 * (INT_MIN before the first), so that the count stays one per change of
 * mode past WHAM_REPLAY_MAX_INTERVALS. */
static void push_mode(wham_replay_summary *s, int m, double t0, int *last) {
  if (s->n_intervals > 0 && *last == m) return;
  *last = m;
  if (s->n_intervals > 0 && s->n_intervals <= WHAM_REPLAY_MAX_INTERVALS)
    s->intervals[s->n_intervals - 1].t1 = t0;
  if (s->n_intervals < WHAM_REPLAY_MAX_INTERVALS) {
    s->intervals[s->n_intervals].mode = m;
    s->intervals[s->n_intervals].t0 = t0;
    s->intervals[s->n_intervals].t1 = t0;
  }
  s->n_intervals++;
}

/* Close the last listed interval at t1. */
static void close_modes(wham_replay_summary *s, double t1) {
  if (s->n_intervals > 0 && s->n_intervals <= WHAM_REPLAY_MAX_INTERVALS)
    s->intervals[s->n_intervals - 1].t1 = t1;
}

void wham_replay_summarize(const wham_replay *r, wham_replay_summary *s) {
  memset(s, 0, sizeof *s);
  s->vel_finger = -1;
  if (!r) return;
  s->has_scene = r->has_scene;
  s->scene_loaded = r->scene_loaded;
  snprintf(s->scene_name, sizeof s->scene_name, "%s", r->scene_name);
  snprintf(s->scene_path, sizeof s->scene_path, "%s", r->scene_path);
  if (r->has_scene && !r->scene_loaded) {
    char msg[600];
    wham_error_format(&r->scene_err, msg, sizeof msg);
    snprintf(s->scene_error, sizeof s->scene_error, "%s", msg);
  }
  if (r->has_plan) {
    s->has_plan = true;
    s->plan_found = r->plan.found;
    s->plan_subgoals = r->plan.num_subgoals;
    s->plan_path_length = r->plan.path_length;
    s->planning_ms = r->plan.planning_time_ms;
    s->plan_iterations = r->plan.iterations;
    s->plan_seed = r->plan.seed;
  }
  if (r->has_traj) {
    const wham_trajectory_t *tr = &r->traj;
    s->has_trajectory = true;
    s->traj_samples = tr->num_samples;
    s->vel_finger = tr->vel_finger == 0 ? WHAM_LEFT : tr->vel_finger == 1 ? WHAM_RIGHT : -1;
    double dt = isfinite(tr->dt) && tr->dt > 0 ? tr->dt : 0;
    int last = INT_MIN;
    for (int i = 0; i < tr->num_samples; i++) push_mode(s, tr->mode[i], tr->t[i], &last);
    if (tr->num_samples > 0) {
      s->traj_duration = tr->t[tr->num_samples - 1] + dt;
      close_modes(s, s->traj_duration);
    }
  } else if (r->n_commands > 0) {
    /* without a trajectory, the modes the controller sent, on the plant's clock */
    double dt = r->scene_loaded ? r->scene.plant.dt : 0;
    s->modes_from_commands = true;
    int last = INT_MIN;
    for (int i = 0; i < r->n_commands; i++)
      push_mode(s, r->commands[i].mode, (double)r->commands[i].tick * dt, &last);
    close_modes(s, ((double)r->commands[r->n_commands - 1].tick + 1.0) * dt); /* tick + 1 may not fit */
  }
  s->n_commands = r->n_commands;
  s->n_states = r->n_states;
  if (r->n_states > 0) {
    const wham_replay_state *first = &r->states[0], *last = &r->states[r->n_states - 1];
    s->ticks = last->tick;
    s->duration = last->t - first->t;
    s->has_final = true;
    s->final_q = last->q;
    for (int i = 0; i < 3; i++) s->ignored[i] = last->ignored[i];
    if (r->scene_loaded) {
      wham_pose g = wham_scene_pose_from_frame(&r->scene, r->scene.goal.pose);
      s->final_error[0] = fabs(last->q.x - g.x);
      s->final_error[1] = fabs(last->q.y - g.y);
      s->final_error[2] = fabs(remainder(last->q.phi - g.phi, 2.0 * WHAM_PI));
      s->goal_reached = true;
      for (int i = 0; i < 3; i++)
        if (!(s->final_error[i] <= r->scene.goal.tolerance[i])) s->goal_reached = false;
    } else {
      for (int i = 0; i < 3; i++) s->final_error[i] = NAN;
    }
  }
  s->end_of_run = r->end_of_run;
  snprintf(s->ended_by, sizeof s->ended_by, "%s", r->ended_by);
  snprintf(s->end_message, sizeof s->end_message, "%s", r->end_message);
  s->wham_events = wham_replay_wham_events(r);
  s->other_events = r->other_events;
  for (int c = 0; c < WHAM_REPLAY_N_CHANNELS; c++) {
    s->channel_events[c] = r->channel_events[c];
    s->undecodable[c] = r->undecodable[c];
    s->undecodable_total += r->undecodable[c];
  }
}

static void json_ticks(wham_json *j, const char *key, const wham_replay_ticks *t) {
  wham_json_key(j, key);
  wham_json_begin_object(j);
  wham_json_key(j, "first");
  wham_json_int(j, t->first);
  wham_json_key(j, "last");
  wham_json_int(j, t->last);
  wham_json_key(j, "missing");
  wham_json_int(j, t->missing);
  wham_json_key(j, "out_of_order");
  wham_json_int(j, t->out_of_order);
  wham_json_key(j, "repeated");
  wham_json_int(j, t->repeated);
  wham_json_end_object(j);
}

static const char *outcome_name(wham_replay_verify_outcome o) {
  switch (o) {
  case WHAM_REPLAY_VERIFY_MATCH: return "match";
  case WHAM_REPLAY_VERIFY_DEVIATES: return "deviates";
  default: return "incomplete";
  }
}

void wham_replay_write_json(FILE *out, const wham_replay_summary *s,
                            const wham_replay_verify_report *v) {
  wham_json j;
  wham_json_init(&j, out);
  wham_json_begin_object(&j);

  wham_json_key(&j, "scene");
  wham_json_begin_object(&j);
  wham_json_key(&j, "present");
  wham_json_bool(&j, s->has_scene);
  wham_json_key(&j, "name");
  wham_json_string(&j, s->scene_name);
  wham_json_key(&j, "path");
  wham_json_string(&j, s->scene_path);
  wham_json_key(&j, "loaded");
  wham_json_bool(&j, s->scene_loaded);
  wham_json_key(&j, "error");
  if (s->scene_error[0])
    wham_json_string(&j, s->scene_error);
  else
    wham_json_null(&j);
  wham_json_end_object(&j);

  wham_json_key(&j, "plan");
  if (s->has_plan) {
    wham_json_begin_object(&j);
    wham_json_key(&j, "found");
    wham_json_bool(&j, s->plan_found);
    wham_json_key(&j, "subgoals");
    wham_json_int(&j, s->plan_subgoals);
    wham_json_key(&j, "path_length");
    wham_json_int(&j, s->plan_path_length);
    wham_json_key(&j, "planning_ms");
    wham_json_number(&j, s->planning_ms);
    wham_json_key(&j, "iterations");
    wham_json_int(&j, s->plan_iterations);
    wham_json_key(&j, "seed");
    wham_json_int(&j, s->plan_seed);
    wham_json_end_object(&j);
  } else {
    wham_json_null(&j);
  }

  wham_json_key(&j, "trajectory");
  if (s->has_trajectory) {
    wham_json_begin_object(&j);
    wham_json_key(&j, "samples");
    wham_json_int(&j, s->traj_samples);
    wham_json_key(&j, "duration");
    wham_json_number(&j, s->traj_duration);
    wham_json_key(&j, "vel_finger");
    wham_json_string(&j, finger_name(s->vel_finger));
    wham_json_end_object(&j);
  } else {
    wham_json_null(&j);
  }

  wham_json_key(&j, "modes_from");
  wham_json_string(&j, s->has_trajectory ? "trajectory" : s->modes_from_commands ? "commands" : "none");
  wham_json_key(&j, "modes");
  wham_json_begin_array(&j);
  int listed = s->n_intervals < WHAM_REPLAY_MAX_INTERVALS ? s->n_intervals : WHAM_REPLAY_MAX_INTERVALS;
  for (int i = 0; i < listed; i++) {
    wham_json_begin_object(&j);
    wham_json_key(&j, "mode");
    wham_json_string(&j, wham_draw_mode_name(s->intervals[i].mode));
    wham_json_key(&j, "t0");
    wham_json_number(&j, s->intervals[i].t0);
    wham_json_key(&j, "t1");
    wham_json_number(&j, s->intervals[i].t1);
    wham_json_end_object(&j);
  }
  wham_json_end_array(&j);
  wham_json_key(&j, "mode_intervals");
  wham_json_int(&j, s->n_intervals);

  wham_json_key(&j, "run");
  wham_json_begin_object(&j);
  wham_json_key(&j, "commands");
  wham_json_int(&j, s->n_commands);
  wham_json_key(&j, "states");
  wham_json_int(&j, s->n_states);
  wham_json_key(&j, "ticks");
  wham_json_int(&j, s->ticks);
  wham_json_key(&j, "duration");
  wham_json_number(&j, s->duration);
  wham_json_key(&j, "final");
  if (s->has_final) {
    double q[5] = {s->final_q.x, s->final_q.y, s->final_q.phi, s->final_q.theta[0], s->final_q.theta[1]};
    wham_json_numbers(&j, q, 5);
  } else {
    wham_json_null(&j);
  }
  wham_json_key(&j, "goal_error");
  if (s->has_final)
    wham_json_numbers(&j, s->final_error, 3);
  else
    wham_json_null(&j);
  wham_json_key(&j, "goal_reached");
  wham_json_bool(&j, s->goal_reached);
  wham_json_key(&j, "ignored_wrong_tick");
  wham_json_int(&j, s->ignored[0]);
  wham_json_key(&j, "ignored_stale");
  wham_json_int(&j, s->ignored[1]);
  wham_json_key(&j, "ignored_undecodable");
  wham_json_int(&j, s->ignored[2]);
  wham_json_end_object(&j);

  wham_json_key(&j, "end_of_run");
  wham_json_begin_object(&j);
  wham_json_key(&j, "seen");
  wham_json_bool(&j, s->end_of_run);
  wham_json_key(&j, "process");
  wham_json_string(&j, s->ended_by);
  wham_json_key(&j, "message");
  wham_json_string(&j, s->end_message);
  wham_json_end_object(&j);

  wham_json_key(&j, "messages");
  wham_json_begin_object(&j);
  wham_json_key(&j, "wham");
  wham_json_int(&j, s->wham_events);
  wham_json_key(&j, "other");
  wham_json_int(&j, s->other_events);
  wham_json_key(&j, "undecodable");
  wham_json_int(&j, s->undecodable_total);
  for (int c = 0; c < WHAM_REPLAY_N_CHANNELS; c++) {
    wham_json_key(&j, wham_replay_channel_name(c));
    wham_json_begin_array(&j);
    wham_json_int(&j, s->channel_events[c]);
    wham_json_int(&j, s->undecodable[c]);
    wham_json_end_array(&j);
  }
  wham_json_end_object(&j);

  if (v) {
    wham_json_key(&j, "verify");
    wham_json_begin_object(&j);
    wham_json_key(&j, "outcome");
    wham_json_string(&j, outcome_name(v->outcome));
    wham_json_key(&j, "log_ok");
    wham_json_bool(&j, v->log_ok);
    wham_json_key(&j, "friction");
    wham_json_string(&j, v->friction == WHAM_SIM_MU_RANDOM ? "random" : "fixed");
    wham_json_key(&j, "mu");
    wham_json_number(&j, v->mu);
    wham_json_key(&j, "mu_from");
    wham_json_string(&j, v->mu_from_log ? "log" : "scene");
    wham_json_key(&j, "dt");
    wham_json_number(&j, v->dt);
    wham_json_key(&j, "start_tick");
    wham_json_int(&j, v->start_tick);
    wham_json_key(&j, "steps");
    wham_json_int(&j, v->steps);
    wham_json_key(&j, "compared");
    wham_json_int(&j, v->compared);
    wham_json_key(&j, "max_deviation");
    wham_json_number(&j, v->max_deviation);
    wham_json_key(&j, "max_deviation_tick");
    wham_json_int(&j, v->max_tick);
    wham_json_key(&j, "max_dev");
    wham_json_numbers(&j, v->max_dev, 5);
    wham_json_key(&j, "max_velocity_deviation");
    wham_json_number(&j, v->max_velocity_deviation);
    wham_json_key(&j, "tolerance");
    wham_json_number(&j, v->tolerance);
    wham_json_key(&j, "deviating");
    wham_json_int(&j, v->deviating);
    json_ticks(&j, "state_ticks", &v->state_ticks);
    json_ticks(&j, "command_ticks", &v->command_ticks);
    wham_json_key(&j, "problems");
    wham_json_int(&j, v->problems);
    wham_json_key(&j, "problem_list");
    wham_json_begin_array(&j);
    for (int i = 0; i < v->n_listed; i++) wham_json_string(&j, v->problem[i]);
    wham_json_end_array(&j);
    wham_json_end_object(&j);
  }
  wham_json_end_object(&j);
  wham_json_finish(&j);
}

void wham_replay_write_text(FILE *out, const wham_replay_summary *s,
                            const wham_replay_verify_report *v) {
  if (!s->has_scene)
    fprintf(out, "scene: none in the log\n");
  else if (!s->scene_loaded)
    fprintf(out, "scene: %s (%s) does not load: %s\n", s->scene_name, s->scene_path, s->scene_error);
  else
    fprintf(out, "scene: %s (%s)\n", s->scene_name, s->scene_path);
  if (s->has_plan)
    fprintf(out, "plan: %s, %d subgoals, path of %d, %.3f ms, %d iterations, seed %lld\n",
            s->plan_found ? "found" : "not found", s->plan_subgoals, s->plan_path_length,
            s->planning_ms, s->plan_iterations, (long long)s->plan_seed);
  else
    fprintf(out, "plan: none in the log\n");
  if (s->has_trajectory)
    fprintf(out, "trajectory: %d samples, %.4f s, velocity finger %s\n", s->traj_samples,
            s->traj_duration, finger_name(s->vel_finger));
  else
    fprintf(out, "trajectory: none in the log\n");
  if (s->n_intervals > 0) {
    fprintf(out, "modes (%s):\n", s->has_trajectory ? "trajectory" : "commands");
    int listed = s->n_intervals < WHAM_REPLAY_MAX_INTERVALS ? s->n_intervals : WHAM_REPLAY_MAX_INTERVALS;
    for (int i = 0; i < listed; i++)
      fprintf(out, "  %8.4f .. %8.4f s  %s\n", s->intervals[i].t0, s->intervals[i].t1,
              wham_draw_mode_name(s->intervals[i].mode));
    if (listed < s->n_intervals) fprintf(out, "  ... %d intervals in all\n", s->n_intervals);
  }
  fprintf(out, "run: %d commands, %d states, %lld ticks, %.4f s\n", s->n_commands, s->n_states,
          (long long)s->ticks, s->duration);
  if (s->has_final) {
    fprintf(out, "final: x %.6f m, y %.6f m, phi %.6f rad, theta %.6f %.6f rad\n", s->final_q.x,
            s->final_q.y, s->final_q.phi, s->final_q.theta[0], s->final_q.theta[1]);
    fprintf(out, "goal: %s (error %.3g m, %.3g m, %.3g rad)\n",
            s->goal_reached ? "reached" : "not reached", s->final_error[0], s->final_error[1],
            s->final_error[2]);
  }
  fprintf(out, "ignored commands: %d wrong tick, %d stale, %d undecodable\n", s->ignored[0],
          s->ignored[1], s->ignored[2]);
  if (s->end_of_run)
    fprintf(out, "end of run: by %s%s%s\n", s->ended_by, s->end_message[0] ? ": " : "",
            s->end_message);
  else
    fprintf(out, "end of run: not in the log\n");
  fprintf(out, "messages: %lld on WHAM_ channels (%lld undecodable), %lld others\n",
          (long long)s->wham_events, (long long)s->undecodable_total, (long long)s->other_events);
  if (v) {
    fprintf(out, "verify: %s; log %s\n", outcome_name(v->outcome), v->log_ok ? "ok" : "broken");
    fprintf(out, "  plant: dt %.6g s, friction %s, mu %.6g (from the %s)\n", v->dt,
            v->friction == WHAM_SIM_MU_RANDOM ? "random" : "fixed", v->mu,
            v->mu_from_log ? "log" : "scene");
    fprintf(out, "  %lld steps from tick %lld, %lld states compared\n", (long long)v->steps,
            (long long)v->start_tick, (long long)v->compared);
    if (v->max_deviation > 0)
      fprintf(out, "  max deviation %.6g (tick %lld; x %.3g m, y %.3g m, phi %.3g, theta %.3g %.3g rad), "
                   "velocities %.6g\n",
              v->max_deviation, (long long)v->max_tick, v->max_dev[0], v->max_dev[1], v->max_dev[2],
              v->max_dev[3], v->max_dev[4], v->max_velocity_deviation);
    else
      fprintf(out, "  max deviation %.6g, velocities %.6g\n", v->max_deviation,
              v->max_velocity_deviation);
    fprintf(out, "  %lld states beyond the tolerance %.3g\n", (long long)v->deviating, v->tolerance);
    fprintf(out, "  state ticks %lld..%lld: %lld missing, %lld out of order, %lld repeated\n",
            (long long)v->state_ticks.first, (long long)v->state_ticks.last,
            (long long)v->state_ticks.missing, (long long)v->state_ticks.out_of_order,
            (long long)v->state_ticks.repeated);
    fprintf(out, "  command ticks %lld..%lld: %lld missing, %lld out of order, %lld repeated\n",
            (long long)v->command_ticks.first, (long long)v->command_ticks.last,
            (long long)v->command_ticks.missing, (long long)v->command_ticks.out_of_order,
            (long long)v->command_ticks.repeated);
    for (int i = 0; i < v->n_listed; i++) fprintf(out, "  problem: %s\n", v->problem[i]);
    if (v->problems > v->n_listed)
      fprintf(out, "  ... %lld problems in all\n", (long long)v->problems);
  }
}
