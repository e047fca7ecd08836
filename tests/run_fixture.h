/* The number of plant ticks of a whole run of scene sc through the processes
 * (or the library alone): Phase 1 and Phase 2 as wham-trajectory makes them,
 * then the 0.5 s after the trajectory's end at which wham-trajectory ends the
 * run. For the tests that check a run's length against the scene's plan. */
#ifndef WHAM_TESTS_RUN_FIXTURE_H
#define WHAM_TESTS_RUN_FIXTURE_H

#include <check.h>
#include <math.h>
#include <stdint.h>

#include "wham/plan.h"
#include "wham/traj.h"

static inline int64_t run_fixture_ticks(const wham_scene *sc) {
  wham_planner *p = NULL;
  ck_assert_int_eq(wham_planner_create(sc, NULL, &p), WHAM_OK);
  wham_plan_report pr;
  ck_assert_int_eq(wham_planner_run(p, &pr), WHAM_OK);
  ck_assert_int_eq(pr.outcome, WHAM_PLAN_FOUND);
  wham_traj *tr = NULL;
  wham_traj_report trr;
  ck_assert_int_eq(wham_traj_generate_from_planner(sc, p, NULL, &tr, &trr), WHAM_OK);
  ck_assert_ptr_nonnull(tr);
  int64_t ticks = (int64_t)ceil((wham_traj_duration(tr) + 0.5) / sc->plant.dt - 1e-9);
  wham_traj_destroy(tr);
  wham_planner_destroy(p);
  return ticks;
}

#endif
