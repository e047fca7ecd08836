/* bench_sim: steps per second of the plant on the paper scene and the cost
 * of one Phase 2 forward dynamics check at n = 4, beside the anchors of
 * issue 5 (>= 50,000 steps/s, aim 200x real time at 1 ms; < 10 us).
 *
 * Times are the thread's CPU time (one core), so that other jobs on the
 * machine do not count; each figure is the median of five runs, with the
 * best beside it. */
#include <stdio.h>
#include <time.h>

#include "wham/contact.h"
#include "wham/dynamics.h"
#include "wham/scene.h"
#include "wham/sim.h"

#define RUNS 5

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void sort(double *v, int n) {
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && v[j] < v[j - 1]; j--) {
      double t = v[j];
      v[j] = v[j - 1];
      v[j - 1] = t;
    }
}

static int bench_plant(const wham_scene *s, const char *label, const double tau[2], bool random_mu, int steps) {
  wham_sim_options o = wham_sim_options_default(s);
  if (random_mu) o.friction = WHAM_SIM_MU_RANDOM;
  double sps[RUNS];
  long pivots = 0, warm = 0, contacts = 0;
  for (int run = 0; run < RUNS; run++) {
    wham_sim *sim = wham_sim_create(s, &o, NULL);
    if (!sim) return 1;
    pivots = warm = contacts = 0;
    double t0 = now();
    for (int i = 0; i < steps; i++) {
      if (wham_sim_step(sim, tau) != WHAM_OK) {
        fprintf(stderr, "bench_sim: plant step %d failed\n", i);
        wham_sim_destroy(sim);
        return 1;
      }
      wham_sim_report r = wham_sim_last_report(sim);
      pivots += r.lcp.pivots;
      warm += r.lcp.warm_used;
      contacts += r.n_contacts;
    }
    sps[run] = steps / (now() - t0);
    wham_sim_destroy(sim);
  }
  sort(sps, RUNS);
  double med = sps[RUNS / 2], best = sps[RUNS - 1];
  printf("plant %-34s %7d steps  %8.0f steps/s (best %8.0f)  %6.1fx real time at %g ms  "
         "(anchor >= 50000 steps/s: %s; aim 200x: %s)  mean contacts %.2f, pivots/step %.2f, warm %.0f%%\n",
         label, steps, med, best, med * o.dt, 1e3 * o.dt, med >= 50000 ? "met" : "NOT met",
         med * o.dt >= 200 ? "met" : "not met", (double)contacts / steps, (double)pivots / steps,
         100.0 * warm / steps);
  return 0;
}

static int bench_dynamics(const wham_scene *s, bool warm, bool eliminate, int reps) {
  wham_config q = wham_scene_initial_config(s);
  wham_contact c[WHAM_MAX_CONTACTS];
  wham_contact_options co = wham_contact_options_default();
  int n = 0;
  if (wham_contacts_find(s, &q, &co, c, WHAM_MAX_CONTACTS, &n) != WHAM_OK || n != 4) {
    fprintf(stderr, "bench_sim: expected 4 contacts at the paper scene's start, found %d\n", n);
    return 1;
  }
  double mu[4] = {0.1, 0.1, 0.1, 0.1};
  double gh[2];
  wham_scene_gravity_torques(s, q.theta, gh);
  wham_dyn_problem p = {0};
  p.scene = s;
  p.q = q;
  p.contacts = c;
  p.n = n;
  p.mu = mu;
  p.torque_finger = WHAM_LEFT;
  p.h = 1e-3;
  p.tau_T = gh[WHAM_LEFT] - 0.5;
  p.theta_dot[WHAM_RIGHT] = -0.3;
  wham_dyn_workspace *ws = wham_dyn_workspace_create();
  if (!ws) return 1;
  int basis[4 * WHAM_DYN_MAX_CONTACTS];
  wham_dyn_result r;
  wham_dyn_options o = wham_dyn_options_default();
  o.eliminate = eliminate;
  if (wham_dyn_step(ws, &p, &o, basis, &r) != WHAM_OK) {
    fprintf(stderr, "bench_sim: dynamics step failed\n");
    wham_dyn_workspace_destroy(ws);
    return 1;
  }
  volatile double sink = 0.0;
  long pivots = 0;
  double times[RUNS];
  for (int run = 0; run < RUNS; run++) {
    pivots = 0;
    double t0 = now();
    for (int i = 0; i < reps; i++) {
      p.tau_T = gh[WHAM_LEFT] - 0.5 + 1e-6 * (i & 7);
      wham_dyn_step(ws, &p, &o, warm ? basis : NULL, &r);
      sink += r.x_dot[0];
      pivots += r.lcp.pivots;
    }
    times[run] = 1e6 * (now() - t0) / reps;
  }
  sort(times, RUNS);
  double us = times[RUNS / 2];
  printf("dynamics check n = 4, %-26s %-4s start: %7.3f us per check (best %6.3f)  (anchor < 10 us: %s)  "
         "pivots %.1f, modes %s %s %s %s\n",
         eliminate ? "v eliminated, LCP 16:" : "mixed LCP (13), 4 + 16:", warm ? "warm" : "cold", us, times[0],
         us < 10 ? "met" : "NOT met", (double)pivots / reps,
         wham_contact_mode_name(r.mode[0]), wham_contact_mode_name(r.mode[1]), wham_contact_mode_name(r.mode[2]),
         wham_contact_mode_name(r.mode[3]));
  (void)sink;
  wham_dyn_workspace_destroy(ws);
  return 0;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : WHAM_SCENES "/paper_hexagon.yaml";
  wham_scene s;
  wham_error e;
  if (wham_scene_load(path, &s, &e) != WHAM_OK) {
    char msg[1024];
    wham_error_format(&e, msg, sizeof msg);
    fprintf(stderr, "bench_sim: %s\n", msg);
    return 2;
  }
  double th[2] = {s.finger[0].angle, s.finger[1].angle}, hold[2];
  wham_scene_gravity_torques(&s, th, hold);
  double squeeze[2] = {hold[0] - 0.5, hold[1] + 0.2};
  int bad = 0;
  bad |= bench_plant(&s, "holding torques, mu nominal", hold, false, 100000);
  bad |= bench_plant(&s, "squeeze -0.5/+0.2 N m, mu random", squeeze, true, 100000);
  bad |= bench_dynamics(&s, false, true, 50000);
  bad |= bench_dynamics(&s, true, true, 50000);
  bad |= bench_dynamics(&s, false, false, 50000);
  bad |= bench_dynamics(&s, true, false, 50000);
  return bad;
}
