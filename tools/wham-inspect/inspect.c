#include "inspect.h"

#include "cli.h"
#include "json.h"
#include "wham/contact.h"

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
                       const double *Jn, const double *Jt) {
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
}

static void print_json(FILE *out, const wham_scene *s, const wham_config *q, wham_pose frame,
                       const wham_contact *c, int n, const double *Gn, const double *Gt,
                       const double *Jn, const double *Jt) {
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
  if (a->json)
    print_json(out, &s, &q, frame, c, n, Gn, Gt, Jn, Jt);
  else
    print_text(out, &s, &q, frame, c, n, Gn, Gt, Jn, Jt);
  return WHAM_EXIT_OK;
}
