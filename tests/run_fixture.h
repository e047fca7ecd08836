/* A whole run of a scene through the library alone, for the tests that
 * compare the processes with it: Phase 1 and Phase 2 as wham-trajectory makes
 * them, the plant driven by the trajectory's controller, and the run's length
 * (the trajectory and the 0.5 s after its end at which wham-trajectory ends
 * the run). */
#ifndef WHAM_TESTS_RUN_FIXTURE_H
#define WHAM_TESTS_RUN_FIXTURE_H

#include <check.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "wham/plan.h"
#include "wham/sim.h"
#include "wham/traj.h"

/* The trajectory of sc's path, planned with the scene's own options. */
static inline wham_traj *run_fixture_traj(const wham_scene *sc) {
  wham_planner *p = NULL;
  ck_assert_int_eq(wham_planner_create(sc, NULL, &p), WHAM_OK);
  wham_plan_report pr;
  ck_assert_int_eq(wham_planner_run(p, &pr), WHAM_OK);
  ck_assert_int_eq(pr.outcome, WHAM_PLAN_FOUND);
  wham_traj *tr = NULL;
  wham_traj_report trr;
  ck_assert_int_eq(wham_traj_generate_from_planner(sc, p, NULL, &tr, &trr), WHAM_OK);
  ck_assert_ptr_nonnull(tr);
  wham_planner_destroy(p);
  return tr;
}

/* The number of plant ticks of the whole run. */
static inline int64_t run_fixture_ticks(const wham_scene *sc) {
  wham_traj *tr = run_fixture_traj(sc);
  int64_t ticks = (int64_t)ceil((wham_traj_duration(tr) + 0.5) / sc->plant.dt - 1e-9);
  wham_traj_destroy(tr);
  return ticks;
}

/* The configuration [x, y, phi, theta_l, theta_r] after `ticks` steps of the
 * plant with options so, commanded by the trajectory's controller:
 * exactly what the processes compute. */
static inline void run_fixture_library_run(const wham_scene *sc, const wham_sim_options *so, int64_t ticks,
                                           double q[5]) {
  wham_traj *tr = run_fixture_traj(sc);
  wham_status st;
  wham_sim *sim = wham_sim_create(sc, so, &st);
  ck_assert_ptr_nonnull(sim);
  for (int64_t k = 0; k < ticks; k++) {
    wham_sim_state s = wham_sim_get_state(sim);
    wham_traj_command c;
    ck_assert_int_eq(wham_traj_control(tr, sc, s.t, s.q.theta, s.theta_dot, &c), WHAM_OK);
    ck_assert_int_eq(wham_sim_step(sim, c.tau), WHAM_OK);
  }
  wham_sim_state s = wham_sim_get_state(sim);
  double v[5] = {s.q.x, s.q.y, s.q.phi, s.q.theta[0], s.q.theta[1]};
  memcpy(q, v, sizeof v);
  wham_sim_destroy(sim);
  wham_traj_destroy(tr);
}

#endif
