/* simtool.c: wham-sim's run: the plant offline from the scene's initial
 * state with constant joint torques. */
#include "simtool.h"

#include <math.h>

#include "cli.h"
#include "json.h"
#include "wham/sim.h"

simtool_args simtool_args_default(void) {
  simtool_args a = {0};
  a.duration = 1.0;
  a.sample = 0.01;
  return a;
}

/* The object's pose as the scene file writes it (the polygon's frame). */
static wham_pose frame_pose(const wham_scene *s, const wham_sim_state *st) {
  wham_pose c = {st->q.x, st->q.y, st->q.phi};
  return wham_scene_pose_to_frame(s, c);
}

static void print_sample(wham_json *j, const wham_scene *s, const wham_sim *sim, double dt) {
  wham_sim_state st = wham_sim_get_state(sim);
  wham_pose p = frame_pose(s, &st);
  double obj[3] = {p.x, p.y, p.phi};
  const wham_sim_contact *c;
  int n = wham_sim_contacts(sim, &c);
  wham_json_begin_object(j);
  wham_json_key(j, "t");
  wham_json_number(j, st.t);
  wham_json_key(j, "tick");
  wham_json_int(j, (int64_t)st.tick);
  wham_json_key(j, "object");
  wham_json_numbers(j, obj, 3);
  wham_json_key(j, "joints");
  wham_json_numbers(j, st.q.theta, 2);
  wham_json_key(j, "contacts");
  wham_json_begin_array(j);
  for (int i = 0; i < n; i++) {
    double pt[2] = {c[i].contact.point.x, c[i].contact.point.y};
    double nr[2] = {c[i].contact.normal.x, c[i].contact.normal.y};
    wham_json_begin_object(j);
    wham_json_key(j, "body");
    wham_json_string(j, wham_body_name(c[i].contact.body));
    wham_json_key(j, "point");
    wham_json_numbers(j, pt, 2);
    wham_json_key(j, "normal");
    wham_json_numbers(j, nr, 2);
    wham_json_key(j, "p_n");
    wham_json_number(j, c[i].p_n);
    wham_json_key(j, "f_n");
    wham_json_number(j, c[i].p_n / dt);
    wham_json_key(j, "mu");
    wham_json_number(j, c[i].mu);
    wham_json_key(j, "mode");
    wham_json_string(j, wham_contact_mode_name(c[i].mode));
    wham_json_end_object(j);
  }
  wham_json_end_array(j);
  wham_json_end_object(j);
  wham_json_finish(j);
}

static void print_final(FILE *out, const wham_scene *s, const wham_sim *sim, const wham_sim_options *o,
                        const double tau[2], double dt) {
  wham_sim_state st = wham_sim_get_state(sim);
  wham_pose p = frame_pose(s, &st);
  fprintf(out, "scene %s: %llu steps of %g s, torques %.6f %.6f N m, mu %s", s->name,
          (unsigned long long)st.tick, dt, tau[0], tau[1],
          o->friction == WHAM_SIM_MU_RANDOM ? "random" : "fixed");
  if (o->friction == WHAM_SIM_MU_RANDOM)
    fprintf(out, " in [%g, %g], seed %llu\n", s->friction.mu_min, s->friction.mu_max,
            (unsigned long long)o->seed);
  else
    fprintf(out, " %g\n", o->mu);
  fprintf(out, "t %.6f s\n", st.t);
  fprintf(out, "object x %.6f m, y %.6f m, phi %.6f rad; velocity %.6f m/s, %.6f m/s, %.6f rad/s\n",
          p.x, p.y, p.phi, st.x_dot[0], st.x_dot[1], st.x_dot[2]);
  fprintf(out, "joints left %.6f rad, right %.6f rad; velocity %.6f, %.6f rad/s\n", st.q.theta[0],
          st.q.theta[1], st.theta_dot[0], st.theta_dot[1]);
  const wham_sim_contact *c;
  int n = wham_sim_contacts(sim, &c);
  fprintf(out, "%d contact(s):\n", n);
  for (int i = 0; i < n; i++)
    fprintf(out, "  %-5s point (%9.6f, %9.6f) normal (%9.6f, %9.6f) f_n %10.6f N  mu %.4f  %s\n",
            wham_body_name(c[i].contact.body), c[i].contact.point.x, c[i].contact.point.y,
            c[i].contact.normal.x, c[i].contact.normal.y, c[i].p_n / dt, c[i].mu,
            wham_contact_mode_name(c[i].mode));
  fprintf(out, "energy %.9f J, state hash %016llx\n", wham_sim_energy(sim),
          (unsigned long long)wham_sim_state_hash(sim));
}

int simtool_run(const simtool_args *a, FILE *out, FILE *err) {
  if (!a->scene_path || !(a->duration > 0.0) || !isfinite(a->duration) || !(a->sample > 0.0) ||
      !isfinite(a->sample) || (a->have_mu && !(a->mu >= 0.0))) {
    fprintf(err, "wham-sim: bad arguments\n");
    return WHAM_EXIT_BAD_INPUT;
  }
  wham_scene s;
  wham_error e;
  if (wham_scene_load(a->scene_path, &s, &e) != WHAM_OK) {
    char msg[1024];
    wham_error_format(&e, msg, sizeof msg);
    fprintf(err, "wham-sim: %s\n", msg);
    return WHAM_EXIT_BAD_INPUT;
  }
  wham_sim_options o = wham_sim_options_default(&s);
  if (a->mu_random) o.friction = WHAM_SIM_MU_RANDOM;
  if (a->have_mu) o.mu = a->mu;
  if (a->have_seed) o.seed = a->seed;
  double tau[2];
  if (a->have_torques) {
    tau[0] = a->torques[0];
    tau[1] = a->torques[1];
  } else {
    double th[2] = {s.finger[0].angle, s.finger[1].angle};
    wham_scene_gravity_torques(&s, th, tau);
  }
  wham_status st;
  wham_sim *sim = wham_sim_create(&s, &o, &st);
  if (!sim) {
    fprintf(err, "wham-sim: %s: cannot make the plant: %s\n", a->scene_path, wham_status_str(st));
    return st == WHAM_ERR_NO_MEMORY ? WHAM_EXIT_FAILED : WHAM_EXIT_BAD_INPUT;
  }
  const double dt = o.dt;
  long long steps = llround(a->duration / dt);
  if (steps < 1) steps = 1;
  long long every = llround(a->sample / dt);
  if (every < 1) every = 1;
  wham_json j;
  wham_json_init(&j, out);
  int code = WHAM_EXIT_OK;
  for (long long k = 1; k <= steps; k++) {
    st = wham_sim_step(sim, tau);
    if (st != WHAM_OK) {
      wham_sim_report r = wham_sim_last_report(sim);
      wham_sim_state now = wham_sim_get_state(sim);
      fprintf(err, "wham-sim: step %lld at t = %.6f s failed: %s (LCP %s, %d contacts)\n", k, now.t,
              wham_status_str(st), wham_lcp_outcome_name(r.lcp.outcome), r.n_contacts);
      code = WHAM_EXIT_FAILED;
      break;
    }
    if (a->json && (k % every == 0 || k == steps)) print_sample(&j, &s, sim, dt);
  }
  if (!a->json) print_final(out, &s, sim, &o, tau, dt);
  wham_sim_destroy(sim);
  return code;
}
