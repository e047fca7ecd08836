#include "inspect.h"

#include <string.h>

#include "cli.h"
#include "json.h"
#include "wham/contact.h"
#include "wham/statics.h"

/* What --vel-finger adds: eq. (4), eq. (2) and the torque ranges. */
typedef struct statics_out {
  bool asked;
  wham_status status;       /* WHAM_OK, or why there is no answer */
  const char *why;          /* words for the status */
  bool fk_ok;               /* the forward kinematics has an answer */
  double joint_speed;
  wham_statics_fk_result fk;
  wham_statics_bounds_report ranges;
} statics_out;

static void compute_statics(const wham_scene *s, const wham_config *q, const wham_contact *c, int n,
                            const inspect_args *a, statics_out *o) {
  o->asked = a->vel_finger >= 0;
  if (!o->asked) return;
  o->joint_speed = a->have_joint_speed ? a->joint_speed : s->planner.joint_speed;
  o->why = "ok";
  if (n != 4) {
    o->status = WHAM_ERR_INVALID_ARG;
    o->why = "the quasi-static model needs exactly four contacts";
    return;
  }
  wham_statics_problem p;
  o->status = wham_statics_problem_from_contacts(&p, s, q, c, n, a->vel_finger);
  if (o->status != WHAM_OK) {
    o->why = "the scene needs both fingers";
    return;
  }
  wham_statics_options opt = wham_statics_options_default();
  o->status = wham_statics_fk(&p, o->joint_speed, &opt, &o->fk);
  o->fk_ok = o->status == WHAM_OK;
  if (o->status != WHAM_OK) {
    o->why = o->status == WHAM_ERR_SINGULAR ? "singular configuration" : wham_status_str(o->status);
    return;
  }
  memcpy(p.xi, o->fk.xi, sizeof p.xi);
  o->status = wham_statics_friction_ranges(&p, s->friction.mu_min, s->friction.mu_max,
                                           WHAM_STATICS_AUTO, true, &opt, &o->ranges);
  if (o->status != WHAM_OK) o->why = wham_status_str(o->status);
}

static void print_range_text(FILE *out, const char *name, wham_torque_range r) {
  if (r.empty)
    fprintf(out, "  %-22s empty\n", name);
  else
    fprintf(out, "  %-22s [%9.5f, %9.5f] N m\n", name, r.lo, r.hi);
}

static void print_statics_text(FILE *out, const wham_scene *s, int n, const statics_out *o, int vf) {
  fprintf(out, "\nquasi-static model, %s finger velocity-controlled at %g rad/s:\n",
          vf == WHAM_LEFT ? "left" : "right", o->joint_speed);
  if (!o->fk_ok) {
    fprintf(out, "  no answer: %s\n", o->why);
    return;
  }
  const double *v = o->fk.object_velocity;
  fprintf(out, "  object velocity        (%.6f m/s, %.6f m/s, %.6f rad/s)\n", v[0], v[1], v[2]);
  fprintf(out, "  torque finger velocity %.6f rad/s\n", o->fk.torque_finger_velocity);
  for (int i = 0; i < n; i++)
    fprintf(out, "  contact %d sliding      %+.6f m/s (%s)\n", i, o->fk.sliding_velocity[i],
            o->fk.xi[i] > 0 ? "+" : o->fk.xi[i] < 0 ? "-" : "rolling");
  if (o->status != WHAM_OK) {
    fprintf(out, "  torque range: %s\n", o->why);
    return;
  }
  fprintf(out, "  applicable torque of the %s finger (limit %g N m):\n",
          vf == WHAM_LEFT ? "right" : "left", s->finger[vf == WHAM_LEFT ? WHAM_RIGHT : WHAM_LEFT].torque_limit);
  char name[64];
  snprintf(name, sizeof name, "T(mu_min = %g)", s->friction.mu_min);
  print_range_text(out, name, o->ranges.mu_min);
  snprintf(name, sizeof name, "T(mu_max = %g)", s->friction.mu_max);
  print_range_text(out, name, o->ranges.mu_max);
  print_range_text(out, "intersection (eq. 8)", o->ranges.intersection);
  print_range_text(out, "robust (per contact)", o->ranges.robust);
  if (o->ranges.intersection_wider)
    fprintf(out, "  note: the two-endpoint intersection is wider than the per-contact robust range\n");
}

static void json_range(wham_json *j, wham_torque_range r) {
  if (r.empty) {
    wham_json_null(j);
  } else {
    double v[2] = {r.lo, r.hi};
    wham_json_numbers(j, v, 2);
  }
}

static void print_statics_json(wham_json *j, int n, const statics_out *o) {
  wham_json_key(j, "fk");
  if (!o->fk_ok) {
    wham_json_null(j);
  } else {
    wham_json_begin_object(j);
    wham_json_key(j, "object_velocity");
    wham_json_numbers(j, o->fk.object_velocity, 3);
    wham_json_key(j, "torque_finger_velocity");
    wham_json_number(j, o->fk.torque_finger_velocity);
    wham_json_key(j, "sliding_velocity");
    wham_json_numbers(j, o->fk.sliding_velocity, n);
    wham_json_key(j, "xi");
    wham_json_begin_array(j);
    for (int i = 0; i < n; i++) wham_json_int(j, o->fk.xi[i]);
    wham_json_end_array(j);
    wham_json_end_object(j);
  }
  wham_json_key(j, "torque_range");
  if (o->status != WHAM_OK) {
    wham_json_null(j);
  } else {
    wham_json_begin_object(j);
    wham_json_key(j, "mu_min");
    json_range(j, o->ranges.mu_min);
    wham_json_key(j, "mu_max");
    json_range(j, o->ranges.mu_max);
    wham_json_key(j, "intersection");
    json_range(j, o->ranges.intersection);
    wham_json_key(j, "robust");
    json_range(j, o->ranges.robust);
    wham_json_key(j, "intersection_wider");
    wham_json_bool(j, o->ranges.intersection_wider);
    wham_json_end_object(j);
  }
  wham_json_key(j, "status");
  wham_json_string(j, o->why);
}

static void print_matrix(FILE *out, const char *name, const double *m, int rows, int cols) {
  fprintf(out, "%s (%d x %d):\n", name, rows, cols);
  for (int r = 0; r < rows; r++) {
    fputs("  ", out);
    for (int c = 0; c < cols; c++) fprintf(out, " %10.6f", m[r * cols + c]);
    fputc('\n', out);
  }
}

static void print_text(FILE *out, const wham_scene *s, const wham_config *q, wham_pose frame,
                       const wham_contact *c, int n, const double *Gn, const double *Gt,
                       const double *Jn, const double *Jt, const statics_out *so, int vf) {
  fprintf(out, "scene %s (%s)\n", s->name, s->path);
  fprintf(out, "gravity %.4g m/s^2, tilt %.4g deg, in-plane %.4f m/s^2\n", s->gravity,
          s->tilt * 180.0 / WHAM_PI, s->g_eff);
  fprintf(out, "friction mu in [%g, %g], nominal %g\n", s->friction.mu_min, s->friction.mu_max,
          s->friction.nominal);
  fprintf(out, "object: %d vertices, mass %.4g kg, inertia %.6g kg m^2, area %.6g m^2\n",
          s->object.polygon.n, s->object.mass, s->object.inertia,
          wham_polygon_area(&s->object.polygon));
  fprintf(out, "  pose (file frame) x %.6f y %.6f phi %.6f; centroid x %.6f y %.6f\n", frame.x,
          frame.y, frame.phi, q->x, q->y);
  fprintf(out, "palm: %d polygon(s)\n", s->n_palm);
  for (int f = 0; f < 2; f++) {
    const wham_finger *fi = &s->finger[f];
    if (!fi->present) {
      fprintf(out, "%s finger: none\n", f == WHAM_LEFT ? "left" : "right");
      continue;
    }
    fprintf(out, "%s finger: joint (%.4f, %.4f), angle %.6f rad, limits [%.4f, %.4f], "
                 "mass %.4g kg, inertia %.6g kg m^2, torque limit %.4g N m\n",
            f == WHAM_LEFT ? "left" : "right", fi->joint.x, fi->joint.y, q->theta[f],
            fi->limits[0], fi->limits[1], fi->mass, fi->inertia, fi->torque_limit);
  }
  fprintf(out, "\n%d contact(s):\n", n);
  fprintf(out, "  %-2s %-6s %-14s %-5s %-5s %-22s %-22s %s\n", "#", "body", "kind", "obj", "body",
          "point [m]", "normal", "gap [m]");
  for (int i = 0; i < n; i++) {
    fprintf(out, "  %-2d %-6s %-14s %-5d %-5d (%9.6f, %9.6f) (%9.6f, %9.6f) %.3e%s\n", i,
            wham_body_name(c[i].body), wham_contact_kind_name(c[i].kind), c[i].object_feature,
            c[i].body_feature, c[i].point.x, c[i].point.y, c[i].normal.x, c[i].normal.y, c[i].gap,
            c[i].vertex_vertex ? "  vertex-vertex!" : "");
  }
  if (n > 0) {
    fputc('\n', out);
    print_matrix(out, "Gn", Gn, 3, n);
    print_matrix(out, "Gt", Gt, 3, n);
    print_matrix(out, "Jn", Jn, n, 2);
    print_matrix(out, "Jt", Jt, n, 2);
  }
  if (so->asked) print_statics_text(out, s, n, so, vf);
}

static void print_json(FILE *out, const wham_scene *s, const wham_config *q, wham_pose frame,
                       const wham_contact *c, int n, const double *Gn, const double *Gt,
                       const double *Jn, const double *Jt, const statics_out *so) {
  wham_json j;
  wham_json_init(&j, out);
  wham_json_begin_object(&j);
  wham_json_key(&j, "scene");
  wham_json_string(&j, s->name);
  wham_json_key(&j, "config");
  double cfg[5] = {frame.x, frame.y, frame.phi, q->theta[0], q->theta[1]};
  wham_json_numbers(&j, cfg, 5);
  wham_json_key(&j, "centroid");
  double cen[3] = {q->x, q->y, q->phi};
  wham_json_numbers(&j, cen, 3);
  wham_json_key(&j, "contacts");
  wham_json_begin_array(&j);
  for (int i = 0; i < n; i++) {
    wham_json_begin_object(&j);
    wham_json_key(&j, "body");
    wham_json_string(&j, wham_body_name(c[i].body));
    wham_json_key(&j, "body_index");
    wham_json_int(&j, c[i].body_index);
    wham_json_key(&j, "kind");
    wham_json_string(&j, wham_contact_kind_name(c[i].kind));
    wham_json_key(&j, "object_feature");
    wham_json_int(&j, c[i].object_feature);
    wham_json_key(&j, "body_feature");
    wham_json_int(&j, c[i].body_feature);
    wham_json_key(&j, "point");
    wham_json_numbers(&j, &c[i].point.x, 2);
    wham_json_key(&j, "normal");
    wham_json_numbers(&j, &c[i].normal.x, 2);
    wham_json_key(&j, "gap");
    wham_json_number(&j, c[i].gap);
    wham_json_key(&j, "vertex_vertex");
    wham_json_bool(&j, c[i].vertex_vertex);
    wham_json_end_object(&j);
  }
  wham_json_end_array(&j);
  wham_json_key(&j, "Gn");
  wham_json_matrix(&j, Gn, n > 0 ? 3 : 0, n);
  wham_json_key(&j, "Gt");
  wham_json_matrix(&j, Gt, n > 0 ? 3 : 0, n);
  wham_json_key(&j, "Jn");
  wham_json_matrix(&j, Jn, n, 2);
  wham_json_key(&j, "Jt");
  wham_json_matrix(&j, Jt, n, 2);
  if (so->asked) print_statics_json(&j, n, so);
  wham_json_end_object(&j);
  wham_json_finish(&j);
}

int inspect_run(const inspect_args *a, FILE *out, FILE *err) {
  wham_scene s;
  wham_error e;
  wham_status st = wham_scene_load(a->scene_path, &s, &e);
  if (st != WHAM_OK) {
    wham_cli_print_error("wham-inspect", &e);
    return WHAM_EXIT_BAD_INPUT;
  }
  wham_config q = wham_scene_initial_config(&s);
  wham_pose frame = wham_scene_pose_to_frame(&s, s.object.pose);
  if (a->have_config) {
    frame = (wham_pose){a->config[0], a->config[1], a->config[2]};
    wham_pose cp = wham_scene_pose_from_frame(&s, frame);
    q.x = cp.x;
    q.y = cp.y;
    q.phi = cp.phi;
    q.theta[0] = a->config[3];
    q.theta[1] = a->config[4];
  }
  wham_contact_options opt = wham_contact_options_default();
  if (a->margin > 0.0) opt.margin = a->margin;
  wham_contact c[WHAM_MAX_CONTACTS];
  int n = 0;
  st = wham_contacts_find(&s, &q, &opt, c, WHAM_MAX_CONTACTS, &n);
  if (st != WHAM_OK) {
    fprintf(err, "wham-inspect: contact search failed: %s\n", wham_status_str(st));
    return WHAM_EXIT_FAILED;
  }
  double Gn[3 * WHAM_MAX_CONTACTS], Gt[3 * WHAM_MAX_CONTACTS];
  double Jn[2 * WHAM_MAX_CONTACTS], Jt[2 * WHAM_MAX_CONTACTS];
  wham_contact_matrices(&s, &q, c, n, Gn, Gt, Jn, Jt);
  statics_out so;
  memset(&so, 0, sizeof so);
  compute_statics(&s, &q, c, n, a, &so);
  if (a->json)
    print_json(out, &s, &q, frame, c, n, Gn, Gt, Jn, Jt, &so);
  else
    print_text(out, &s, &q, frame, c, n, Gn, Gt, Jn, Jt, &so, a->vel_finger);
  return WHAM_EXIT_OK;
}
