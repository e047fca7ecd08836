/* draw_bodies.c: the pictures of bodies: scene.png (Fig. 1), subgoals.png
 * (Fig. 6), the motion frames and their contact sheet motion.png (Fig. 8).
 * All panels of one picture share one view, fitted to every configuration
 * the picture shows, so that sizes compare across panels. */
#include "draw_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double TITLE_H = 52.0; /* title band of every picture [px] */

static void draw_title(cairo_t *cr, double width, const char *text) {
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  wd_text(cr, 0.5 * width, 0.5 * TITLE_H, 22, true, 0.5, 0.5, text);
}

static bool check_common(const wham_draw_run *run, const wham_draw_options *opt, const char *path) {
  return run && opt && path && *path;
}

/* ---- scene.png ---- */

/* A value that prints as 0 with this many decimals, made +0 (no "-0.000"). */
static double nz(double v, int decimals) {
  return fabs(v) < 0.5 * pow(10.0, -decimals) ? 0.0 : v;
}

void wham_draw_scene_size(const wham_draw_options *opt, int *width, int *height) {
  *width = opt->width;
  *height = opt->height * 3 / 4;
}

/* The last subgoal on the path, or -1. */
static int last_on_path(const wham_draw_run *run) {
  if (!run->subgoals || run->n_subgoals <= 0) return -1;
  int *order = malloc(sizeof(int) * (size_t)run->n_subgoals);
  if (!order) return -1;
  int n = wham_draw_path_order(run, order, run->n_subgoals);
  int last = n > 0 ? order[n - 1] : -1;
  free(order);
  return last;
}

wham_status wham_draw_scene_configs(const wham_draw_run *run, wham_config q[2], bool *has_goal) {
  if (!run || !q || !run->scene) return WHAM_ERR_INVALID_ARG;
  const wham_scene *s = run->scene;
  q[0] = wham_scene_initial_config(s);
  int last = last_on_path(run);
  bool have = true;
  if (run->goal && wd_config_finite(run->goal)) {
    q[1] = *run->goal;
  } else if (last >= 0 && wd_config_finite(&run->subgoals[last].q)) {
    q[1] = run->subgoals[last].q;
  } else if (run->states && run->n_states > 0 && wd_config_finite(&run->states[run->n_states - 1].q)) {
    q[1] = run->states[run->n_states - 1].q;
  } else {
    q[1] = q[0];
    q[1].x = s->goal.pose.x;
    q[1].y = s->goal.pose.y;
    q[1].phi = s->goal.pose.phi;
    have = false;
  }
  if (has_goal) *has_goal = have;
  return WHAM_OK;
}

/* Panel rectangles of scene.png. */
static void scene_panel(const wham_draw_options *opt, int i, double *l, double *t, double *w,
                        double *h) {
  int W, H;
  wham_draw_scene_size(opt, &W, &H);
  double pad = 16.0, label = 30.0, foot = 44.0;
  *w = 0.5 * W - 2.0 * pad;
  *l = i * 0.5 * W + pad;
  *t = TITLE_H + label;
  *h = H - TITLE_H - label - foot;
}

wham_status wham_draw_scene_views(const wham_draw_run *run, const wham_draw_options *opt,
                                  wham_draw_view views[2]) {
  if (!run || !opt || !views) return WHAM_ERR_INVALID_ARG;
  wham_config q[2];
  bool has_goal;
  wham_status st = wham_draw_scene_configs(run, q, &has_goal);
  if (st != WHAM_OK) return st;
  wd_box box;
  wd_box_init(&box);
  wd_box_add_config(&box, run->scene, &q[0]);
  if (has_goal) {
    wd_box_add_config(&box, run->scene, &q[1]);
  } else {
    wham_polygon o = wham_object_world(run->scene, &q[1]);
    wd_box_add_polygon(&box, &o);
  }
  for (int i = 0; i < 2; i++) {
    double l, t, w, h;
    scene_panel(opt, i, &l, &t, &w, &h);
    views[i] = wd_fit(&box, l, t, w, h, opt->margin);
  }
  return WHAM_OK;
}

wham_status wham_draw_scene(const wham_draw_run *run, const wham_draw_options *opt, const char *path) {
  if (!check_common(run, opt, path)) return WHAM_ERR_INVALID_ARG;
  int W, H;
  wham_draw_scene_size(opt, &W, &H);
  wd_page page;
  wham_status st = wd_page_open(&page, path, W, H);
  if (st != WHAM_OK) return st;
  cairo_t *cr = page.cr;
  char title[160];
  wd_title(run, opt, "initial and goal configurations", title, sizeof title);
  draw_title(cr, W, title);
  if (!run->scene) {
    wd_no_data(cr, 16, TITLE_H, W - 32, H - TITLE_H - 16, "no data: no scene");
    return wd_page_close(&page);
  }
  const wham_scene *s = run->scene;
  wham_config q[2];
  bool has_goal;
  wham_draw_view v[2];
  wham_draw_scene_configs(run, q, &has_goal);
  wham_draw_scene_views(run, opt, v);
  static const char *const name[2] = {"initial", "goal"};
  for (int i = 0; i < 2; i++) {
    double l, t, w, h;
    scene_panel(opt, i, &l, &t, &w, &h);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
    wd_text(cr, l + 0.5 * w, t - 16, 18, true, 0.5, 0.5, name[i]);
    cairo_save(cr);
    cairo_rectangle(cr, l, t, w, h);
    cairo_clip(cr);
    wd_draw_palm(cr, v[i], s);
    wd_draw_object(cr, v[i], s, &q[1 - i], WD_GHOST, false);
    if (i == 0 || has_goal) wd_draw_links(cr, v[i], s, &q[i], WD_SOLID);
    wd_draw_object(cr, v[i], s, &q[i], WD_SOLID, true);
    cairo_restore(cr);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    char foot[160];
    if (i == 0)
      snprintf(foot, sizeof foot, "object (%.3f, %.3f) m, %.1f deg; dashed: goal", nz(q[0].x, 3),
               nz(q[0].y, 3), nz(q[0].phi * 180.0 / WHAM_PI, 1));
    else
      snprintf(foot, sizeof foot, "object (%.3f, %.3f) m, %.1f deg; dashed: initial%s",
               nz(q[1].x, 3), nz(q[1].y, 3), nz(q[1].phi * 180.0 / WHAM_PI, 1),
               has_goal ? "" : "; fingers not known");
    wd_text(cr, l + 0.5 * w, t + h + 26, 14, false, 0.5, 0.5, foot);
  }
  double l, t, w, h;
  scene_panel(opt, 0, &l, &t, &w, &h);
  wd_draw_scale_bar(cr, v[0], l + 12, t + h - 10, 0.3 * w);
  /* a divider between the panels */
  cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, 0.5 * W + 0.5, TITLE_H);
  cairo_line_to(cr, 0.5 * W + 0.5, H - 8);
  cairo_stroke(cr);
  return wd_page_close(&page);
}

/* ---- subgoals.png ---- */

/* Index of the subgoal with this id, -1 when there is none. */
static int find_id(const wham_draw_run *run, int id) {
  for (int i = 0; i < run->n_subgoals; i++)
    if (run->subgoals[i].id == id) return i;
  return -1;
}

/* Depth of subgoal i (0 for a root), following parents at most n steps so a
 * cycle in a broken network cannot hang. */
static int depth_of(const wham_draw_run *run, int i) {
  int d = 0;
  for (int k = 0; k < run->n_subgoals; k++) {
    int p = run->subgoals[i].parent < 0 ? -1 : find_id(run, run->subgoals[i].parent);
    if (p < 0 || p == i) break;
    i = p;
    d++;
  }
  return d;
}

int wham_draw_path_order(const wham_draw_run *run, int *out, int max) {
  if (!run || !run->subgoals || run->n_subgoals <= 0) return 0;
  int n = 0;
  for (int i = 0; i < run->n_subgoals; i++)
    if (run->subgoals[i].on_path) n++;
  if (!out || max <= 0) return n;
  int *idx = malloc(sizeof(int) * (size_t)n * 2 + 1);
  if (!idx) return 0;
  int *dep = idx + n, m = 0;
  for (int i = 0; i < run->n_subgoals; i++) {
    if (!run->subgoals[i].on_path) continue;
    /* insertion by (depth, index): stable and small */
    int d = depth_of(run, i), k = m++;
    while (k > 0 && dep[k - 1] > d) {
      idx[k] = idx[k - 1];
      dep[k] = dep[k - 1];
      k--;
    }
    idx[k] = i;
    dep[k] = d;
  }
  for (int k = 0; k < n && k < max; k++) out[k] = idx[k];
  free(idx);
  return n;
}

static int grid_columns(const wham_draw_options *opt, int n) {
  int c = opt->columns > 0 ? opt->columns : 1;
  return n < c ? (n > 0 ? n : 1) : c;
}

static const double LEGEND_H = 40.0;

/* The box of every subgoal on the path (the one view of all panels). */
static wd_box path_box(const wham_draw_run *run, const int *order, int n) {
  wd_box box;
  wd_box_init(&box);
  for (int k = 0; run->scene && k < n; k++) wd_box_add_config(&box, run->scene, &run->subgoals[order[k]].q);
  return box;
}

static int panel_width(const wham_draw_options *opt) { return opt->panel > 40 ? opt->panel : 40; }
static double panel_font(int P) { return P * 0.065 > 11.0 ? P * 0.065 : 11.0; }

/* Panels are as tall as the bodies need at the panel's width, within
 * [0.4, 1] of it, so that a wide hand does not leave empty bands. */
static int panel_height(const wham_draw_options *opt, const wd_box *b) {
  int P = panel_width(opt);
  if (!b->any) return P;
  double dx = b->xmax - b->xmin, dy = b->ymax - b->ymin, ext = dx > dy ? dx : dy;
  double m = opt->margin >= 0.0 && isfinite(opt->margin) ? opt->margin : 0.0;
  if (!(ext > 0.0)) return P;
  dx += 2.0 * m * ext;
  dy += 2.0 * m * ext;
  double h = panel_font(P) + 20.0 + (P - 8.0) * dy / dx;
  if (h < 0.4 * P) h = 0.4 * P;
  if (h > P) h = P;
  return (int)ceil(h);
}

/* Path order (malloc'd, NULL when empty or out of memory), its box and the panel height. */
static int *path_layout(const wham_draw_run *run, const wham_draw_options *opt, int *n,
                        wd_box *box, int *ph) {
  *n = run ? wham_draw_path_order(run, NULL, 0) : 0;
  int *order = *n > 0 ? malloc(sizeof(int) * (size_t)*n) : NULL;
  if (!order) *n = 0;
  if (order) wham_draw_path_order(run, order, *n);
  *box = path_box(run, order, *n);
  *ph = panel_height(opt, box);
  return order;
}

void wham_draw_subgoals_size(const wham_draw_run *run, const wham_draw_options *opt, int *width,
                             int *height) {
  int n, ph, P = panel_width(opt);
  wd_box box;
  int *order = path_layout(run, opt, &n, &box, &ph);
  free(order);
  if (n <= 0 || !run->scene) {
    *width = 3 * P > 600 ? 3 * P : 600;
    *height = (int)(TITLE_H + P + LEGEND_H);
    return;
  }
  int c = grid_columns(opt, n), rows = (n + c - 1) / c;
  *width = c * P > 600 ? c * P : 600;
  *height = (int)(TITLE_H + rows * ph + LEGEND_H);
}

static void legend_contacts(cairo_t *cr, double x, double y) {
  wham_draw_contact c = {{0, 0}, {0, 1}, WHAM_BODY_PALM};
  wham_draw_view v = {1.0, x, y};
  wd_draw_contacts(cr, v, &c, 1, 16);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  wd_text(cr, x + 12, y - 6, 14, false, 0.0, 0.5, "contact and its normal (into the object)");
}

wham_status wham_draw_subgoals(const wham_draw_run *run, const wham_draw_options *opt,
                               const char *path) {
  if (!check_common(run, opt, path)) return WHAM_ERR_INVALID_ARG;
  int W, H;
  wham_draw_subgoals_size(run, opt, &W, &H);
  wd_page page;
  wham_status st = wd_page_open(&page, path, W, H);
  if (st != WHAM_OK) return st;
  cairo_t *cr = page.cr;
  int n = wham_draw_path_order(run, NULL, 0);
  char title[160], what[96];
  snprintf(what, sizeof what, "the %d subgoals along the path (of %d)", n,
           run->subgoals ? run->n_subgoals : 0);
  wd_title(run, opt, what, title, sizeof title);
  draw_title(cr, W, title);
  int P = panel_width(opt), PH, m;
  wd_box box;
  int *order = path_layout(run, opt, &m, &box, &PH);
  if (m != n) { /* out of memory */
    free(order);
    wd_page_free(&page);
    return WHAM_ERR_NO_MEMORY;
  }
  if (n <= 0 || !run->scene) {
    free(order);
    wd_no_data(cr, 10, TITLE_H, W - 20, P, run->scene ? "no data: no subgoals" : "no data: no scene");
    return wd_page_close(&page);
  }
  const wham_scene *s = run->scene;
  int c = grid_columns(opt, n);
  double fs = panel_font(P);
  for (int k = 0; k < n; k++) {
    const wham_draw_subgoal *g = &run->subgoals[order[k]];
    double l = (k % c) * P, t = TITLE_H + (k / c) * PH;
    wham_draw_view v = wd_fit(&box, l + 4, t + fs + 8, P - 8, PH - fs - 12, opt->margin);
    cairo_save(cr);
    cairo_rectangle(cr, l + 2, t + 2, P - 4, PH - 4);
    cairo_clip(cr);
    wd_draw_palm(cr, v, s);
    wd_draw_links(cr, v, s, &g->q, WD_SOLID);
    wd_draw_object(cr, v, s, &g->q, WD_SOLID, false);
    int nc = g->n_contacts < 0 ? 0 : g->n_contacts > WHAM_DRAW_MAX_CONTACTS ? WHAM_DRAW_MAX_CONTACTS
                                                                           : g->n_contacts;
    double len = v.scale * 0.02;
    if (len < 12.0) len = 12.0;
    wd_draw_contacts(cr, v, g->contacts, nc, len);
    wd_draw_rotation_arrow(cr, v, s, g->velocity_finger, g->direction, P * 0.07 > 8 ? P * 0.07 : 8);
    cairo_restore(cr);
    /* panel frame and labels */
    cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, l + 2.5, t + 2.5, P - 5, PH - 5);
    cairo_stroke(cr);
    char lab[48];
    snprintf(lab, sizeof lab, "#%d", k + 1);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
    wd_text(cr, l + 8, t + 6, fs * 1.25, true, 0.0, 0.0, lab);
    const char *dir = g->direction > 0 ? "CCW" : g->direction < 0 ? "CW" : "";
    const char *fing = g->velocity_finger == WHAM_LEFT ? "left" : g->velocity_finger == WHAM_RIGHT ? "right" : "";
    snprintf(lab, sizeof lab, "%c%d %s%s%s", g->kind ? g->kind : '?', g->id, fing, *fing && *dir ? " " : "",
             dir);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
    wd_text(cr, l + P - 8, t + 8, fs, false, 1.0, 0.0, lab);
  }
  free(order);
  double y = H - LEGEND_H * 0.5;
  legend_contacts(cr, 20, y + 6);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  /* on a narrow strip (few subgoals) the two legend texts would overlap:
   * the right one shrinks into the room the left one leaves */
  static const char arrow_text[] =
      "arrow: rotation of the velocity-controlled finger; label: kind, id, finger, direction";
  double room = W - 16 - (32 + wd_text_width(cr, 14, false, "contact and its normal (into the object)") + 24);
  double fs_arrow = 14;
  double need = wd_text_width(cr, fs_arrow, false, arrow_text);
  if (need > room && room > 0) fs_arrow = fs_arrow * room / need;
  if (fs_arrow < 7) fs_arrow = 7;
  wd_text(cr, W - 16, y, fs_arrow, false, 1.0, 0.5, arrow_text);
  return wd_page_close(&page);
}

/* ---- motion frames ---- */

int wham_draw_frame_times(const wham_draw_run *run, const wham_draw_options *opt, double *out,
                          int max) {
  if (!run || !opt || !run->states || run->n_states <= 0) return 0;
  double t0 = run->states[0].t, t1 = run->states[run->n_states - 1].t;
  if (!isfinite(t0) || !isfinite(t1) || t1 < t0) return 0;
  double dt = opt->frame_interval > 0.0 && isfinite(opt->frame_interval) ? opt->frame_interval : 0.1;
  int cap = opt->max_frames > 0 ? opt->max_frames : 1;
  /* frames at t0 + k dt, k = 0.., while within the run (a tolerance keeps
   * the frame at exactly the last state) */
  double span = (t1 - t0) / dt + 1e-9;
  double nf = floor(span) + 1.0;
  int n = nf > cap ? cap : (int)nf;
  for (int k = 0; out && k < n && k < max; k++) out[k] = t0 + k * dt;
  return n;
}

/* The latest state at or before t (the first when t precedes them all). */
static int state_at(const wham_draw_run *run, double t) {
  int lo = 0, hi = run->n_states - 1;
  if (t < run->states[0].t) return 0;
  while (lo < hi) {
    int mid = (lo + hi + 1) / 2;
    if (run->states[mid].t <= t + 1e-12)
      lo = mid;
    else
      hi = mid - 1;
  }
  return lo;
}

/* One view for all frames: every state and the goal. */
static wd_box motion_box(const wham_draw_run *run) {
  wd_box box;
  wd_box_init(&box);
  const wham_scene *s = run->scene;
  int step = run->n_states > 4000 ? run->n_states / 2000 : 1;
  for (int i = 0; i < run->n_states; i += step) wd_box_add_config(&box, s, &run->states[i].q);
  wd_box_add_config(&box, s, &run->states[run->n_states - 1].q);
  wham_config g = wham_scene_initial_config(s);
  g.x = s->goal.pose.x;
  g.y = s->goal.pose.y;
  g.phi = s->goal.pose.phi;
  wham_polygon o = wham_object_world(s, &g);
  wd_box_add_polygon(&box, &o);
  return box;
}

/* Draw one frame into the rectangle: the scene's goal pose as a ghost, the
 * bodies at the state, its contacts, the time and the mode. */
static void draw_frame(cairo_t *cr, const wham_draw_run *run, const wd_box *box, double t, double l,
                       double top, double w, double h, const wham_draw_options *opt) {
  const wham_scene *s = run->scene;
  const wham_draw_state *x = &run->states[state_at(run, t)];
  double fs = h * 0.045;
  if (fs < 12.0) fs = 12.0;
  if (fs > 18.0) fs = 18.0;
  wham_draw_view v = wd_fit(box, l + 4, top + fs * 1.6, w - 8, h - fs * 1.6 - 4, opt->margin);
  cairo_save(cr);
  cairo_rectangle(cr, l, top, w, h);
  cairo_clip(cr);
  wham_config g = x->q;
  g.x = s->goal.pose.x;
  g.y = s->goal.pose.y;
  g.phi = s->goal.pose.phi;
  wd_draw_palm(cr, v, s);
  wd_draw_object(cr, v, s, &g, WD_GHOST, false);
  wd_draw_links(cr, v, s, &x->q, WD_SOLID);
  wd_draw_object(cr, v, s, &x->q, WD_SOLID, false);
  if (x->contacts && x->n_contacts > 0) {
    double len = v.scale * 0.015;
    if (len < 8.0) len = 8.0;
    wd_draw_contacts(cr, v, x->contacts, x->n_contacts, len);
  }
  cairo_restore(cr);
  if (h >= 300) wd_draw_scale_bar(cr, v, l + 12, top + h - 10, 0.25 * w);
  char buf[64];
  snprintf(buf, sizeof buf, "t = %.2f s", t);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  wd_text(cr, l + 8, top + 6, fs * 1.2, true, 0.0, 0.0, buf);
  int mode = wd_mode_at(run, t);
  if (mode >= 0) {
    const char *name = wham_draw_mode_name(mode);
    double tw = wd_text_width(cr, fs, true, name);
    double bx = l + w - tw - 20, by = top + 6;
    wd_set_rgb(cr, wham_draw_mode_color(mode));
    cairo_rectangle(cr, bx, by, tw + 12, fs * 1.4);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    wd_text(cr, bx + 6, by + 0.5 * fs * 1.4, fs, true, 0.0, 0.5, name);
  }
}

wham_status wham_draw_frames(const wham_draw_run *run, const wham_draw_options *opt,
                             const char *dir, int *count) {
  if (count) *count = 0;
  if (!check_common(run, opt, dir)) return WHAM_ERR_INVALID_ARG;
  if (!run->scene) return WHAM_OK;
  int n = wham_draw_frame_times(run, opt, NULL, 0);
  if (n <= 0) return WHAM_OK;
  if (strlen(dir) > 4000) return WHAM_ERR_INVALID_ARG;
  wd_box box = motion_box(run);
  double dt = opt->frame_interval > 0.0 && isfinite(opt->frame_interval) ? opt->frame_interval : 0.1;
  char path[4100];
  for (int k = 0; k < n; k++) {
    double t = run->states[0].t + k * dt;
    snprintf(path, sizeof path, "%s/frame_%03d.png", dir, k);
    wd_page page;
    wham_status st = wd_page_open(&page, path, opt->frame_width, opt->frame_height);
    if (st != WHAM_OK) return st;
    draw_frame(page.cr, run, &box, t, 0, 0, opt->frame_width, opt->frame_height, opt);
    st = wd_page_close(&page);
    if (st != WHAM_OK) return st;
    if (count) *count = k + 1;
  }
  return WHAM_OK;
}

/* Thumbnails of motion.png: how many, and the cell size. */
static int sheet_count(const wham_draw_run *run, const wham_draw_options *opt) {
  int n = run && run->scene ? wham_draw_frame_times(run, opt, NULL, 0) : 0;
  int cap = opt->sheet_max > 0 ? opt->sheet_max : 1;
  return n > cap ? cap : n;
}

static void sheet_cell(const wham_draw_options *opt, double *cw, double *ch) {
  *cw = opt->sheet_cell > 40 ? opt->sheet_cell : 40;
  double fw = opt->frame_width > 0 ? opt->frame_width : 4, fh = opt->frame_height > 0 ? opt->frame_height : 3;
  *ch = floor(*cw * fh / fw);
  if (*ch < 30) *ch = 30;
}

void wham_draw_motion_size(const wham_draw_run *run, const wham_draw_options *opt, int *width,
                           int *height) {
  int m = sheet_count(run, opt);
  double cw, ch;
  sheet_cell(opt, &cw, &ch);
  int c = grid_columns(opt, m), rows = m > 0 ? (m + c - 1) / c : 1;
  int w = (int)(c * cw), minw = 600;
  *width = w > minw ? w : minw;
  *height = (int)(TITLE_H + rows * ch + 8);
}

wham_status wham_draw_motion(const wham_draw_run *run, const wham_draw_options *opt,
                             const char *path) {
  if (!check_common(run, opt, path)) return WHAM_ERR_INVALID_ARG;
  int W, H;
  wham_draw_motion_size(run, opt, &W, &H);
  wd_page page;
  wham_status st = wd_page_open(&page, path, W, H);
  if (st != WHAM_OK) return st;
  cairo_t *cr = page.cr;
  int n = run->scene ? wham_draw_frame_times(run, opt, NULL, 0) : 0;
  int m = sheet_count(run, opt);
  double dt = opt->frame_interval > 0.0 && isfinite(opt->frame_interval) ? opt->frame_interval : 0.1;
  char title[160], what[96];
  if (n > 0)
    snprintf(what, sizeof what, "executed motion, %d frames every %.2f s%s", n, dt,
             m < n ? " (a selection)" : "");
  else
    snprintf(what, sizeof what, "executed motion");
  wd_title(run, opt, what, title, sizeof title);
  draw_title(cr, W, title);
  if (m <= 0) {
    wd_no_data(cr, 10, TITLE_H, W - 20, H - TITLE_H - 10,
               run->scene ? "no data: no executed states" : "no data: no scene");
    return wd_page_close(&page);
  }
  wd_box box = motion_box(run);
  double cw, ch;
  sheet_cell(opt, &cw, &ch);
  int c = grid_columns(opt, m);
  for (int k = 0; k < m; k++) {
    /* evenly chosen frames, first and last included */
    int f = m > 1 ? (int)floor((double)k * (n - 1) / (m - 1) + 0.5) : 0;
    double t = run->states[0].t + f * dt;
    double l = (k % c) * cw, top = TITLE_H + (k / c) * ch;
    draw_frame(cr, run, &box, t, l + 2, top + 2, cw - 4, ch - 4, opt);
    cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, l + 2.5, top + 2.5, cw - 5, ch - 5);
    cairo_stroke(cr);
  }
  return wd_page_close(&page);
}
