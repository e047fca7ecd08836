#include "planner_tool.h"

#include <string.h>
#include <time.h>

#include "cli.h"
#include "json.h"
#include "wham/plan.h"

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct progress_state {
  FILE *err;
  double start, last;
  bool printed;
} progress_state;

/* Called by the planner after every iteration: one line per second once the
 * run has lasted a second. Only prints; the plan does not depend on it. */
static void on_progress(void *user, int iteration, int subgoals) {
  progress_state *ps = user;
  double t = now_s();
  if (t - ps->start < 1.0 || t - ps->last < 1.0) return;
  ps->last = t;
  ps->printed = true;
  fprintf(ps->err, "wham-planner: %.1f s, iteration %d, %d subgoals\n", t - ps->start, iteration,
          subgoals);
  fflush(ps->err);
}

static const char *event_why(wham_motion_event e) {
  switch (e) {
    case WHAM_EVENT_INFEASIBLE:
      return "no compressive equilibrium at mu* within the torque limit, and no caging";
    case WHAM_EVENT_JOINT_LIMIT: return "a joint limit";
    case WHAM_EVENT_SINGULAR: return "a singular configuration";
    case WHAM_EVENT_PENETRATION: return "a body not in contact would penetrate the object";
    case WHAM_EVENT_NO_SUCCESSOR: return "a contact left its edge and no contact continues the motion";
    case WHAM_EVENT_Y_NEW: return "a fifth contact (already in the network)";
    case WHAM_EVENT_X_THROUGH: return "a contact changed type";
    case WHAM_EVENT_GOAL: return "the goal";
    case WHAM_EVENT_NONE: return "the travel limit";
  }
  return "unknown";
}

static const char *mode_name(wham_edge_mode m) {
  return m == WHAM_EDGE_CAGING ? "caging" : (m == WHAM_EDGE_QUASI_STATIC ? "quasi-static" : "-");
}

static void print_text(FILE *out, const wham_planner *p, const wham_plan_report *r, double ms,
                       const char *name, uint64_t seed, bool network) {
  fprintf(out, "scene %s, seed %llu: %s after %d iterations, %d subgoals (%d X, %d Y), %.3f ms\n",
          name, (unsigned long long)seed, wham_plan_outcome_name(r->outcome), r->iterations,
          r->subgoals, r->x_subgoals, r->y_subgoals, ms);
  fprintf(out, "%d motions, %lld steps; stretches ended by:", r->motions, r->steps);
  for (int e = 0; e <= WHAM_EVENT_NO_SUCCESSOR; e++)
    if (r->events[e]) fprintf(out, " %s %d", wham_motion_event_name((wham_motion_event)e), r->events[e]);
  fputc('\n', out);
  if (r->retried)
    fprintf(out, "the paper's search exhausted its network; the second pass retried %d choices that start "
                 "degenerate\n", r->retried);
  int n = 0;
  const int *path = wham_planner_path(p, &n);
  if (network) {
    n = wham_planner_subgoal_count(p);
    path = NULL;
    fprintf(out, "network of %d subgoals:\n", n);
  } else {
    if (!path) return;
    fprintf(out, "path of %d subgoals:\n", n);
  }

  fprintf(out, "  %-4s %-4s %-2s %-11s %-9s %-5s %-3s %-12s %10s %10s %10s %10s %10s\n", "id",
          "from", "k", "event", "finger", "dir", "n", "mode", "x [m]", "y [m]", "phi [rad]",
          "th_l [rad]", "th_r [rad]");
  for (int i = 0; i < n; i++) {
    const wham_subgoal *g = wham_planner_subgoal(p, path ? path[i] : i);
    fprintf(out, "  %-4d %-4d %-2s %-11s %-9s %-5s %-3d %-12s %10.6f %10.6f %10.6f %10.6f %10.6f\n",
            g->id, g->parent, g->kind == WHAM_SUBGOAL_Y ? "Y" : "X",
            g->parent < 0 ? "initial" : wham_motion_event_name(g->event),
            g->finger < 0 ? "-" : (g->finger == WHAM_LEFT ? "left" : "right"),
            g->direction > 0 ? "ccw" : (g->direction < 0 ? "cw" : "-"), g->n_contacts,
            mode_name(g->mode), g->q.x, g->q.y, g->q.phi, g->q.theta[0], g->q.theta[1]);
  }
}

static void print_json(FILE *out, const wham_planner *p, const wham_plan_report *r, double ms) {
  wham_json j;
  wham_json_init(&j, out);
  wham_json_begin_object(&j);
  wham_json_key(&j, "found");
  wham_json_bool(&j, r->outcome == WHAM_PLAN_FOUND);
  wham_json_key(&j, "iterations");
  wham_json_int(&j, r->iterations);
  wham_json_key(&j, "subgoals");
  wham_json_int(&j, r->subgoals);
  wham_json_key(&j, "path_length");
  wham_json_int(&j, r->path_length);
  wham_json_key(&j, "path");
  wham_json_begin_array(&j);
  int n = 0;
  const int *path = wham_planner_path(p, &n);
  for (int i = 0; i < n; i++) wham_json_int(&j, path[i]);
  wham_json_end_array(&j);
  wham_json_key(&j, "ms");
  wham_json_number(&j, ms);
  if (r->closest_from >= 0) {
    /* the stretch that ended closest to the goal (in goal tolerances) */
    wham_json_key(&j, "closest");
    wham_json_begin_object(&j);
    wham_json_key(&j, "distance");
    wham_json_number(&j, r->closest_distance);
    wham_json_key(&j, "pose");
    wham_json_begin_array(&j);
    wham_json_number(&j, r->closest_q.x);
    wham_json_number(&j, r->closest_q.y);
    wham_json_number(&j, r->closest_q.phi);
    wham_json_end_array(&j);
    wham_json_key(&j, "event");
    wham_json_string(&j, wham_motion_event_name(r->closest_event));
    wham_json_key(&j, "from");
    wham_json_int(&j, r->closest_from);
    wham_json_end_object(&j);
  }
  wham_json_end_object(&j);
  wham_json_finish(&j);
}

int planner_tool_run(const planner_args *a, FILE *out, FILE *err) {
  wham_scene s;
  wham_error e;
  if (wham_scene_load(a->scene_path, &s, &e) != WHAM_OK) {
    wham_cli_print_error("wham-planner", &e);
    return WHAM_EXIT_BAD_INPUT;
  }
  wham_plan_options opt = wham_plan_options_from_scene(&s);
  if (a->have_seed) opt.seed = a->seed;
  if (a->have_max_iterations) opt.max_iterations = a->max_iterations;
  opt.v_torque_share = a->v_torque_share;
  if (a->have_goal_share) opt.goal_share = a->goal_share;
  progress_state ps = {err, 0.0, 0.0, false};
  if (a->progress) {
    opt.progress = on_progress;
    opt.progress_user = &ps;
  }
  wham_planner *p = NULL;
  wham_status st = wham_planner_create(&s, &opt, &p);
  if (st != WHAM_OK) {
    if (st == WHAM_ERR_INVALID_SCENE)
      fprintf(err, "wham-planner: %s: the initial configuration must have 4 or 5 contacts, "
                   "none of them vertex-vertex (see wham-inspect)\n", a->scene_path);
    else
      fprintf(err, "wham-planner: %s: %s\n", a->scene_path, wham_status_str(st));
    return WHAM_EXIT_BAD_INPUT;
  }
  ps.start = ps.last = now_s();
  wham_plan_report r;
  st = wham_planner_run(p, &r);
  double ms = 1e3 * (now_s() - ps.start);
  if (st != WHAM_OK) {
    fprintf(err, "wham-planner: %s: planning failed: %s\n", a->scene_path, wham_status_str(st));
    wham_planner_destroy(p);
    return WHAM_EXIT_FAILED;
  }
  if (a->json)
    print_json(out, p, &r, ms);
  else
    print_text(out, p, &r, ms, s.name, opt.seed, a->network);
  int code = WHAM_EXIT_OK;
  if (r.outcome != WHAM_PLAN_FOUND) {
    const char *why = r.outcome == WHAM_PLAN_EXHAUSTED
                          ? "every choice at every five-contact subgoal was tried"
                          : (r.outcome == WHAM_PLAN_CAPACITY ? "the network is full"
                                                             : "the iteration limit was reached");
    fprintf(err, "wham-planner: %s: no path to the goal after %d iterations and %d subgoals: %s\n",
            a->scene_path, r.iterations, r.subgoals, why);
    if (r.closest_from >= 0)
      fprintf(err,
              "wham-planner: closest approach: x %.6f m, y %.6f m, phi %.6f rad (goal x %.6f, y %.6f, "
              "phi %.6f; %.2f tolerances away), where the %s finger turning %s from subgoal %d "
              "stopped: %s\n",
              r.closest_q.x, r.closest_q.y, r.closest_q.phi, s.goal.pose.x, s.goal.pose.y,
              s.goal.pose.phi, r.closest_distance, r.closest_finger == WHAM_LEFT ? "left" : "right",
              r.closest_direction > 0 ? "ccw" : "cw", r.closest_from, event_why(r.closest_event));
    code = WHAM_EXIT_FAILED;
  }
  wham_planner_destroy(p);
  return code;
}
