/* traj_tool.c: plan, generate, print (and execute) for wham-trajectory. */
#include "traj_tool.h"

#include <math.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "json.h"
#include "wham/plan.h"
#include "wham/sim.h"
#include "wham/traj.h"

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *finger_name(int f) { return f == 0 ? "left" : "right"; }

/* The paper's Fig. 7 timeline, for the comparison column. */
static const char *const paper_timeline =
    "quasi-static 0-0.51 s, dynamic 0.51-0.92 s, quasi-static 0.92-1.05 s, dynamic 1.05-1.17 s,\n"
    "  quasi-static 1.17-1.37 s, dynamic 1.37-1.42 s, quasi-static 1.42-1.46 s, caging from 1.46 s,\n"
    "  goal at 2.46 s";

static void print_text(FILE *out, const wham_scene *s, const wham_traj *tr, const wham_traj_report *r,
                       double ms) {
  fprintf(out, "scene %s: trajectory %s, %d samples at dt %.4g s, %.3f s of motion, %.1f ms\n", s->name,
          wham_traj_outcome_name(r->outcome), r->n_samples, wham_traj_options_of(tr).dt, r->duration, ms);
  fprintf(out, "segments (X_A..X_B between reversals of the velocity finger):\n");
  fprintf(out, "  k  edges   vel finger (planner)  dir   theta_A [rad] theta_B [rad]  t0 [s]  dT [s]  constraint l/r\n");
  for (int i = 0; i < wham_traj_segment_count(tr); i++) {
    const wham_traj_segment *g = wham_traj_segment_at(tr, i);
    fprintf(out, "  %-2d %2d-%-2d   %-5s (%-5s)         %-4s  %12.6f  %12.6f  %6.3f  %6.3f  %d/%d\n", i,
            g->first_edge, g->last_edge, finger_name(g->vel_finger), finger_name(g->planner_finger),
            g->direction > 0 ? "ccw" : "cw", g->quintic.th0, g->quintic.th1, g->t0, g->quintic.T,
            g->constraint[0] < 0 ? -1 : g->constraint[0] / (WHAM_MAX_CONTACTS + 1),
            g->constraint[1] < 0 ? -1 : g->constraint[1] / (WHAM_MAX_CONTACTS + 1));
  }
  fprintf(out, "mode timeline:\n");
  for (int i = 0; i < wham_traj_interval_count(tr); i++) {
    const wham_traj_interval *v = wham_traj_interval_at(tr, i);
    fprintf(out, "  %-12s %6.3f - %6.3f s", wham_traj_mode_name(v->mode), v->t0, v->t1);
    if (v->mode == WHAM_TRAJ_DYNAMIC) {
      if (v->verified)
        fprintf(out, "  case %d, tau_dyn %.3f N m, passing %.3f..%.3f, margin %.3f N m%s", v->dyn_case, v->tau,
                v->tau_pass_lo, v->tau_pass_hi, v->margin, v->dyn_case == 1 ? ", lead" : "");
      else
        fprintf(out, "  case %d, NOT verified: no torque passes; closest tau_dyn %.3f N m%s", v->dyn_case, v->tau,
                v->dyn_case == 1 ? ", lead" : "");
    }
    if (v->mode == WHAM_TRAJ_DYNAMIC && v->dyn_case == 1) fprintf(out, " %.3f s", v->lead);
    if (v->mode == WHAM_TRAJ_CAGING) fprintf(out, "  tau_caging %.3f N m", v->tau);
    fputc('\n', out);
  }
  fprintf(out, "  goal at %.3f s\n", r->duration);
  fprintf(out, "paper (Fig. 7): %s\n", paper_timeline);
  fprintf(out, "checks: %d quasi-static steps failed Check_Static, %d raised to pass, %d made dynamic (case 3), "
               "%d dynamic intervals unverified, %d forward-dynamics steps of verification%s\n",
          r->static_failures, r->static_raised, r->static_rescued, r->dyn_unverified, r->sim_steps,
          r->assignment_fallback ? "; the assigned fingers failed, the planner's were used" : "");
}

static void json_range(wham_json *j, const char *key, wham_torque_range r) {
  wham_json_key(j, key);
  if (r.empty) {
    wham_json_null(j);
    return;
  }
  double v[2] = {r.lo, r.hi};
  wham_json_numbers(j, v, 2);
}

static void print_json(FILE *out, const wham_traj *tr, const wham_traj_report *r, double ms, bool samples) {
  wham_json j;
  wham_json_init(&j, out);
  wham_json_begin_object(&j);
  wham_json_key(&j, "outcome");
  wham_json_string(&j, wham_traj_outcome_name(r->outcome));
  wham_json_key(&j, "duration");
  wham_json_number(&j, r->duration);
  wham_json_key(&j, "samples");
  wham_json_int(&j, r->n_samples);
  wham_json_key(&j, "segments");
  wham_json_begin_array(&j);
  for (int i = 0; i < wham_traj_segment_count(tr); i++) {
    const wham_traj_segment *g = wham_traj_segment_at(tr, i);
    wham_json_begin_object(&j);
    wham_json_key(&j, "vel_finger");
    wham_json_string(&j, finger_name(g->vel_finger));
    wham_json_key(&j, "direction");
    wham_json_int(&j, g->direction);
    wham_json_key(&j, "t0");
    wham_json_number(&j, g->t0);
    wham_json_key(&j, "duration");
    wham_json_number(&j, g->quintic.T);
    wham_json_key(&j, "theta");
    double th[2] = {g->quintic.th0, g->quintic.th1};
    wham_json_numbers(&j, th, 2);
    wham_json_end_object(&j);
  }
  wham_json_end_array(&j);
  wham_json_key(&j, "intervals");
  wham_json_begin_array(&j);
  for (int i = 0; i < wham_traj_interval_count(tr); i++) {
    const wham_traj_interval *v = wham_traj_interval_at(tr, i);
    wham_json_begin_object(&j);
    wham_json_key(&j, "mode");
    wham_json_string(&j, wham_traj_mode_name(v->mode));
    wham_json_key(&j, "t0");
    wham_json_number(&j, v->t0);
    wham_json_key(&j, "t1");
    wham_json_number(&j, v->t1);
    if (v->mode == WHAM_TRAJ_DYNAMIC) {
      wham_json_key(&j, "case");
      wham_json_int(&j, v->dyn_case);
      wham_json_key(&j, "tau");
      wham_json_number(&j, v->tau);
      wham_json_key(&j, "margin");
      wham_json_number(&j, v->margin);
      wham_json_key(&j, "verified");
      wham_json_bool(&j, v->verified);
    }
    wham_json_end_object(&j);
  }
  wham_json_end_array(&j);
  wham_json_key(&j, "static_failures");
  wham_json_int(&j, r->static_failures);
  wham_json_key(&j, "static_rescued");
  wham_json_int(&j, r->static_rescued);
  wham_json_key(&j, "dyn_unverified");
  wham_json_int(&j, r->dyn_unverified);
  wham_json_key(&j, "ms");
  wham_json_number(&j, ms);
  if (samples) {
    wham_json_key(&j, "trajectory");
    wham_json_begin_array(&j);
    for (int i = 0; i < wham_traj_sample_count(tr); i++) {
      const wham_traj_sample *sm = wham_traj_sample_at(tr, i);
      wham_json_begin_object(&j);
      wham_json_key(&j, "t");
      wham_json_number(&j, sm->t);
      wham_json_key(&j, "theta_v");
      wham_json_number(&j, sm->theta_v);
      wham_json_key(&j, "theta_v_dot");
      wham_json_number(&j, sm->theta_v_dot);
      wham_json_key(&j, "tau_t");
      wham_json_number(&j, sm->tau_t);
      wham_json_key(&j, "tau_v_ff");
      wham_json_number(&j, sm->tau_v_ff);
      wham_json_key(&j, "vel_finger");
      wham_json_string(&j, finger_name(sm->vel_finger));
      wham_json_key(&j, "mode");
      wham_json_string(&j, wham_traj_mode_name(sm->mode));
      json_range(&j, "mu_min", sm->range_mu_min);
      json_range(&j, "mu_max", sm->range_mu_max);
      json_range(&j, "intersection", sm->intersection);
      wham_json_end_object(&j);
    }
    wham_json_end_array(&j);
  }
  wham_json_end_object(&j);
  wham_json_finish(&j);
}

static int execute_all(FILE *out, FILE *err, const wham_scene *s, const wham_traj *tr, int draws) {
  static const double mus[5] = {0.0, 0.025, 0.05, 0.075, 0.1};
  int missed = 0, runs = 0;
  for (int k = 0; k < 5 + draws; k++) {
    wham_sim_options so = wham_sim_options_default(s);
    char label[64];
    if (k < 5) {
      if (mus[k] < s->friction.mu_min || mus[k] > s->friction.mu_max) continue;
      so.friction = WHAM_SIM_MU_FIXED;
      so.mu = mus[k];
      snprintf(label, sizeof label, "mu = %.3f", mus[k]);
    } else {
      so.friction = WHAM_SIM_MU_RANDOM;
      so.seed = (uint64_t)(k - 4);
      snprintf(label, sizeof label, "draw %d", k - 4);
    }
    wham_traj_exec_report er;
    if (wham_traj_execute(tr, s, &so, 0.5, NULL, NULL, &er) != WHAM_OK) {
      fprintf(err, "wham-trajectory: execution failed to start\n");
      return WHAM_EXIT_FAILED;
    }
    runs++;
    if (!er.reached) missed++;
    fprintf(out, "  %-12s %-7s final error %.4f m %.4f m %.4f rad; largest deviation from plan %.4f m %.4f m "
                 "%.4f rad",
            label, er.reached ? "goal" : "MISSED", er.goal_error[0], er.goal_error[1], er.goal_error[2],
            er.max_dev[0], er.max_dev[1], er.max_dev[2]);
    if (er.first_off >= 0) {
      const wham_traj_sample *sm = wham_traj_sample_at(tr, er.first_off);
      fprintf(out, "; off the plan from t = %.3f s (segment %d, %s)", sm->t, er.first_off_segment,
              wham_traj_mode_name(er.first_off_mode));
    }
    if (er.plant_failed)
      fprintf(out, "; the plant failed at t = %.3f s: %s", er.fail_time, wham_status_str(er.plant_status));
    fputc('\n', out);
  }
  fprintf(out, "execution: %d of %d runs reached the goal\n", runs - missed, runs);
  return missed ? WHAM_EXIT_FAILED : WHAM_EXIT_OK;
}

typedef struct trace_state {
  FILE *out;
  long k;
} trace_state;

static void on_trace(void *user, const wham_sim_state *st, const wham_traj_sample *sm, const double tau[2]) {
  trace_state *ts = user;
  if (ts->k++ % 10 != 0) return;
  fprintf(ts->out,
          "%.3f %-12s plan x %.4f y %.4f phi %.4f th %.4f %.4f | plant x %.4f y %.4f phi %.4f th %.4f %.4f | "
          "tau %.3f %.3f\n",
          st->t, wham_traj_mode_name(sm->mode), sm->q.x, sm->q.y, sm->q.phi, sm->q.theta[0], sm->q.theta[1],
          st->q.x, st->q.y, st->q.phi, st->q.theta[0], st->q.theta[1], tau[0], tau[1]);
}

static int trace_run(FILE *out, const wham_scene *s, const wham_traj *tr, double mu) {
  wham_sim_options so = wham_sim_options_default(s);
  so.friction = WHAM_SIM_MU_FIXED;
  so.mu = mu;
  trace_state ts = {out, 0};
  wham_traj_exec_report er;
  if (wham_traj_execute(tr, s, &so, 0.5, on_trace, &ts, &er) != WHAM_OK) return WHAM_EXIT_FAILED;
  fprintf(out, "trace mu = %.3f: %s", mu, er.reached ? "goal reached" : "goal MISSED");
  if (er.plant_failed)
    fprintf(out, "; the plant failed at t = %.3f s: %s (%d contacts, %d limit rows, LCP outcome %d, relaxed %d)", er.fail_time,
            wham_status_str(er.plant_status), er.fail_report.n_contacts, er.fail_report.n_limits,
            (int)er.fail_report.lcp.outcome, (int)er.fail_report.relaxed);
  fputc('\n', out);
  return er.reached ? WHAM_EXIT_OK : WHAM_EXIT_FAILED;
}

int traj_tool_run(const traj_args *a, FILE *out, FILE *err) {
  wham_scene s;
  wham_error e;
  if (wham_scene_load(a->scene_path, &s, &e) != WHAM_OK) {
    wham_cli_print_error("wham-trajectory", &e);
    return WHAM_EXIT_BAD_INPUT;
  }
  wham_plan_options opt = wham_plan_options_from_scene(&s);
  if (a->have_seed) opt.seed = a->seed;
  wham_planner *p = NULL;
  wham_status st = wham_planner_create(&s, &opt, &p);
  if (st != WHAM_OK) {
    fprintf(err, "wham-trajectory: %s: cannot plan: %s\n", a->scene_path, wham_status_str(st));
    return WHAM_EXIT_BAD_INPUT;
  }
  wham_plan_report pr;
  st = wham_planner_run(p, &pr);
  if (st != WHAM_OK || pr.outcome != WHAM_PLAN_FOUND) {
    fprintf(err, "wham-trajectory: %s: no path to the goal (%s), so no trajectory\n", a->scene_path,
            st != WHAM_OK ? wham_status_str(st) : wham_plan_outcome_name(pr.outcome));
    wham_planner_destroy(p);
    return WHAM_EXIT_FAILED;
  }
  double t0 = now_s();
  wham_traj *tr = NULL;
  wham_traj_report r;
  wham_traj_options to = wham_traj_options_from_scene(&s);
  if (a->have_segment_time) to.segment_time = a->segment_time;
  if (a->have_time_per_rad) to.time_per_rad = a->time_per_rad;
  if (a->planner_fingers) to.assign_fingers = false;
  st = wham_traj_generate_from_planner(&s, p, &to, &tr, &r);
  double ms = 1e3 * (now_s() - t0);
  wham_planner_destroy(p);
  if (st != WHAM_OK) {
    fprintf(err, "wham-trajectory: %s: trajectory generation failed: %s\n", a->scene_path,
            wham_status_str(st));
    return WHAM_EXIT_FAILED;
  }
  if (!tr) {
    fprintf(err, "wham-trajectory: %s: no trajectory for the plan: %s\n", a->scene_path, r.message);
    return WHAM_EXIT_FAILED;
  }
  if (a->json)
    print_json(out, tr, &r, ms, a->samples);
  else
    print_text(out, &s, tr, &r, ms);
  int code = WHAM_EXIT_OK;
  if (r.outcome == WHAM_TRAJ_UNVERIFIED) {
    /* the paper's GET_TRAJ stops when Check_Static or Check_Dyn fails */
    for (int i = 0; i < wham_traj_interval_count(tr); i++) {
      const wham_traj_interval *v = wham_traj_interval_at(tr, i);
      if (v->mode == WHAM_TRAJ_DYNAMIC && !v->verified)
        fprintf(err,
                "wham-trajectory: %s: no trajectory for the plan: no torque in [-tau_limit, tau_limit] makes the "
                "dynamic interval %.3f-%.3f s (case %d) reach the planned configuration without a rolling contact "
                "at every friction sample in [%.3g, %.3g] (best pose error %.2f x dyn_tol; ",
                a->scene_path, v->t0, v->t1, v->dyn_case, s.friction.mu_min, s.friction.mu_max, v->dyn_error);
      if (v->mode == WHAM_TRAJ_DYNAMIC && !v->verified) {
        if (v->mu_verified >= 0.0)
          fprintf(err, "tau = %.3f N m passes from mu = %.3g up to mu = %.3g only)\n", v->tau_mu_verified,
                  s.friction.mu_min, v->mu_verified);
        else
          fprintf(err, "no torque passes even at mu = %.3g)\n", s.friction.mu_min);
        const wham_traj_sample *first = wham_traj_sample_at(tr, v->first);
        fprintf(err, "wham-trajectory: %s: the interval lies on path edge %d", a->scene_path, first->edge);
        if (v->fail_mu >= 0.0) {
          fprintf(err, "; with tau_dyn %.3f N m it fails at mu = %.3g", v->tau, v->fail_mu);
          if (v->roll_sample >= 0)
            fprintf(err, ": the %s contact (%s %d on %s feature %d) rolls from t = %.3f s", wham_body_name(v->roll_contact.body),
                    v->roll_contact.kind == WHAM_CONTACT_OBJECT_VERTEX ? "object vertex" : "object edge",
                    v->roll_contact.object_feature, wham_body_name(v->roll_contact.body), v->roll_contact.body_feature,
                    wham_traj_sample_at(tr, v->roll_sample)->t);
          else
            fprintf(err, ": the object ends %.2f x dyn_tol from the plan", v->fail_error);
        }
        fputc('\n', err);
      }
    }
    if (r.static_failures > 0)
      fprintf(err, "wham-trajectory: %s: no trajectory for the plan: %d quasi-static steps fail Check_Static\n",
              a->scene_path, r.static_failures);
    code = WHAM_EXIT_FAILED;
  }
  if (a->execute && execute_all(a->json ? err : out, err, &s, tr, a->draws) != WHAM_EXIT_OK) code = WHAM_EXIT_FAILED;
  if (a->trace && trace_run(a->json ? err : out, &s, tr, a->trace_mu) != WHAM_EXIT_OK) code = WHAM_EXIT_FAILED;
  wham_traj_destroy(tr);
  return code;
}
