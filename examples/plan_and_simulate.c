/* plan_and_simulate: the whole of wham through the library alone, no LCM.
 *
 *   plan_and_simulate [SCENE]      (default scenes/paper_hexagon.yaml)
 *
 * 1. load and validate a scene file          (wham/scene.h)
 * 2. Phase 1: plan a path of subgoals         (wham/plan.h)
 * 3. Phase 2: the trajectory and its modes    (wham/traj.h)
 * 4. run it in the plant simulator with the   (wham/sim.h, wham_traj_control)
 *    trajectory's controller, 0.5 s beyond its end
 * 5. print what happened: the path, the mode timeline, the final pose
 *    against the goal and whether the goal was reached.
 *
 * Exit 0 when everything ran (whether or not the goal was reached: that is
 * a result, printed), 1 when a library call failed, 2 for a bad scene.
 *
 * Build it against an installed wham:
 *   cc plan_and_simulate.c -o plan_and_simulate $(pkg-config --cflags --libs wham)
 */
#include <math.h>
#include <stdio.h>

#include <wham/plan.h>
#include <wham/scene.h>
#include <wham/sim.h>
#include <wham/status.h>
#include <wham/traj.h>

/* How long the plant runs on after the trajectory's end, holding its last
 * command [s] (the same settling time as wham-run's). */
#define SETTLE_TIME 0.5

static int failed(const char *what, wham_status st) {
  fprintf(stderr, "plan_and_simulate: %s: %s\n", what, wham_status_str(st));
  return 1;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "scenes/paper_hexagon.yaml";
  if (argc > 2) {
    fprintf(stderr, "usage: plan_and_simulate [SCENE]\n");
    return 2;
  }

  /* 1. The scene: a plain struct, filled and validated by the loader. */
  wham_scene scene;
  wham_error err;
  if (wham_scene_load(path, &scene, &err) != WHAM_OK) {
    char msg[1024];
    wham_error_format(&err, msg, sizeof msg);
    fprintf(stderr, "%s\n", msg);
    return 2;
  }
  printf("scene: %s (%s)\n", scene.name, path);

  /* 2. Phase 1 with the scene's own seed and limits. */
  wham_planner *planner = NULL;
  wham_status st = wham_planner_create(&scene, NULL, &planner);
  if (st != WHAM_OK) return failed("planner", st);
  wham_plan_report plan;
  st = wham_planner_run(planner, &plan);
  if (st != WHAM_OK) {
    wham_planner_destroy(planner);
    return failed("planning", st);
  }
  printf("plan: %s after %d iterations, %d subgoals, path of %d subgoals\n",
         wham_plan_outcome_name(plan.outcome), plan.iterations, plan.subgoals, plan.path_length);
  if (plan.outcome != WHAM_PLAN_FOUND) {
    printf("no path to the goal: nothing to simulate\n");
    wham_planner_destroy(planner);
    return 0;
  }
  int n_path = 0;
  const int *ids = wham_planner_path(planner, &n_path);
  for (int k = 1; k < n_path; k++) {
    const wham_subgoal *g = wham_planner_subgoal(planner, ids[k]);
    printf("  %2d  %c  %-9s  %s finger %s  %s  phi %.4f rad\n", k, g->kind == WHAM_SUBGOAL_X ? 'X' : 'Y',
           wham_motion_event_name(g->event), g->finger == WHAM_LEFT ? "left" : "right",
           g->direction > 0 ? "ccw" : "cw", g->mode == WHAM_EDGE_CAGING ? "caging" : "quasi-static", g->q.phi);
  }

  /* 3. Phase 2 along that path (the trajectory copies what it needs: the
   *    planner may go once it has been generated). */
  wham_traj *traj = NULL;
  wham_traj_report trep;
  st = wham_traj_generate_from_planner(&scene, planner, NULL, &traj, &trep);
  wham_planner_destroy(planner);
  if (st != WHAM_OK) return failed("trajectory", st);
  printf("trajectory: %s, %d samples, %.3f s, %d segments; mode timeline:\n",
         wham_traj_outcome_name(trep.outcome), trep.n_samples, trep.duration, trep.n_segments);
  if (!traj) {
    printf("  none: %s\n", trep.message);
    return 0;
  }
  for (int i = 0; i < wham_traj_interval_count(traj); i++) {
    const wham_traj_interval *iv = wham_traj_interval_at(traj, i);
    printf("  %-12s %6.3f - %6.3f s\n", wham_traj_mode_name(iv->mode), iv->t0, iv->t1);
  }

  /* 4. The plant, stepped with the trajectory's controller: PD on the
   *    velocity finger, the planned open-loop torque on the other. */
  wham_sim_options so = wham_sim_options_default(&scene);
  wham_sim *sim = wham_sim_create(&scene, &so, &st);
  if (!sim) {
    wham_traj_destroy(traj);
    return failed("plant", st);
  }
  long steps = (long)ceil((wham_traj_duration(traj) + SETTLE_TIME) / so.dt - 1e-9);
  long taken = 0;
  for (; taken < steps; taken++) {
    wham_sim_state s = wham_sim_get_state(sim);
    wham_traj_command cmd;
    st = wham_traj_control(traj, &scene, s.t, s.q.theta, s.theta_dot, &cmd);
    if (st == WHAM_OK) st = wham_sim_step(sim, cmd.tau);
    if (st != WHAM_OK) break;
  }
  wham_sim_state fin = wham_sim_get_state(sim);
  wham_sim_destroy(sim);
  wham_traj_destroy(traj);
  if (st != WHAM_OK) {
    fprintf(stderr, "plan_and_simulate: plant step %ld at t = %.3f s failed\n", taken, fin.t);
    return failed("simulation", st);
  }

  /* 5. The outcome: centroid poses, as wham works with them. */
  double e[3] = {fabs(fin.q.x - scene.goal.pose.x), fabs(fin.q.y - scene.goal.pose.y),
                 fabs(remainder(fin.q.phi - scene.goal.pose.phi, 2.0 * WHAM_PI))};
  int reached = e[0] <= scene.goal.tolerance[0] && e[1] <= scene.goal.tolerance[1] &&
                e[2] <= scene.goal.tolerance[2];
  printf("plant: %ld steps, %.3f s simulated\n", taken, fin.t);
  printf("final pose: x %.6f m, y %.6f m, phi %.6f rad\n", fin.q.x, fin.q.y, fin.q.phi);
  printf("goal pose:  x %.6f m, y %.6f m, phi %.6f rad\n", scene.goal.pose.x, scene.goal.pose.y,
         scene.goal.pose.phi);
  printf("error: %.4f m, %.4f m, %.4f rad (tolerance %.4f m, %.4f m, %.4f rad)\n", e[0], e[1], e[2],
         scene.goal.tolerance[0], scene.goal.tolerance[1], scene.goal.tolerance[2]);
  printf("goal: %s\n", reached ? "reached" : "NOT reached");
  return 0;
}
