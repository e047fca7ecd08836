/* draw_plot.c: the time plots torque.png (Fig. 7a) and angle.png (Fig. 7b):
 * axes with ticks, the mode bands along the time axis, curves broken at
 * NaN, the hatched intersection of the applicable torque ranges, legends. */
#include "draw_internal.h"

#include <stdio.h>
#include <string.h>

/* UTF-8 spellings of the symbols the labels use. */
#define TAU "\xcf\x84"
#define MU "\xce\xbc"
#define THETA "\xce\xb8"
#define PLUSMINUS "\xc2\xb1"
#define CAP "\xe2\x88\xa9"

static const double TITLE_H = 52.0;
static const wham_draw_rgb TAU_RGB = {0.86, 0.08, 0.10};
static const wham_draw_rgb RANGE_RGB = {0.12, 0.12, 0.14};
static const wham_draw_rgb LIMIT_RGB = {0.50, 0.12, 0.52};
static const wham_draw_rgb PLANNED_RGB = {0.10, 0.18, 0.42};
static const wham_draw_rgb EXECUTED_RGB = {0.86, 0.08, 0.10};

typedef struct plot {
  double l, t, w, h;   /* the axes rectangle [px] */
  double x0, x1;       /* time range [s] */
  double y0, y1;       /* value range */
} plot;

static double px(const plot *p, double x) { return p->l + (x - p->x0) / (p->x1 - p->x0) * p->w; }
static double py(const plot *p, double y) { return p->t + p->h - (y - p->y0) / (p->y1 - p->y0) * p->h; }

/* A range accumulator that ignores non-finite values. */
typedef struct range {
  double lo, hi;
  bool any;
} range;
static void range_add(range *r, double v) {
  if (!isfinite(v)) return;
  if (!r->any || v < r->lo) r->lo = v;
  if (!r->any || v > r->hi) r->hi = v;
  r->any = true;
}
/* Padded, never empty. */
static void range_finish(range *r, double pad, double empty_half) {
  if (!r->any) {
    r->lo = -empty_half;
    r->hi = empty_half;
    r->any = true;
  }
  double d = r->hi - r->lo;
  if (!(d > 0.0)) {
    double m = fabs(r->lo) > 0.0 ? 0.1 * fabs(r->lo) : empty_half;
    r->lo -= m;
    r->hi += m;
    d = r->hi - r->lo;
  }
  r->lo -= pad * d;
  r->hi += pad * d;
}

/* A tick step of 1, 2 or 5 times a power of ten giving about n ticks. */
static double nice_step(double span, int n) {
  double raw = span / (n > 0 ? n : 1);
  double e = pow(10.0, floor(log10(raw)));
  double f = raw / e;
  double m = f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0;
  return m * e;
}

static void format_tick(char *buf, size_t size, double v, double step) {
  int digits = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
  if (digits > 6) digits = 6;
  if (fabs(v) < step * 1e-6) v = 0.0;
  snprintf(buf, size, "%.*f", digits, v);
}

/* Axes box, grid, ticks and labels. */
static void draw_axes(cairo_t *cr, const plot *p, const char *xlabel, const char *ylabel) {
  double xs = nice_step(p->x1 - p->x0, 10), ys = nice_step(p->y1 - p->y0, 8);
  char buf[32];
  cairo_set_line_width(cr, 1.0);
  double kx0 = ceil(p->x0 / xs - 1e-9), kx1 = floor(p->x1 / xs + 1e-9);
  /* ticks by integer count: a step that vanishes against huge values (or a
   * NaN step) draws no ticks instead of looping */
  int nx = kx1 - kx0 >= 0.0 && kx1 - kx0 <= 1000.0 ? (int)(kx1 - kx0) + 1 : 0;
  for (int i = 0; i < nx; i++) {
    double x = (kx0 + i) * xs;
    double u = floor(px(p, x)) + 0.5;
    cairo_set_source_rgb(cr, 0.90, 0.90, 0.90);
    cairo_move_to(cr, u, p->t);
    cairo_line_to(cr, u, p->t + p->h);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
    cairo_move_to(cr, u, p->t + p->h);
    cairo_line_to(cr, u, p->t + p->h + 6);
    cairo_stroke(cr);
    format_tick(buf, sizeof buf, x, xs);
    wd_text(cr, u, p->t + p->h + 10, 15, false, 0.5, 0.0, buf);
  }
  double ky0 = ceil(p->y0 / ys - 1e-9), ky1 = floor(p->y1 / ys + 1e-9);
  int ny = ky1 - ky0 >= 0.0 && ky1 - ky0 <= 1000.0 ? (int)(ky1 - ky0) + 1 : 0;
  for (int i = 0; i < ny; i++) {
    double y = (ky0 + i) * ys;
    double v = floor(py(p, y)) + 0.5;
    cairo_set_source_rgb(cr, 0.90, 0.90, 0.90);
    cairo_move_to(cr, p->l, v);
    cairo_line_to(cr, p->l + p->w, v);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
    cairo_move_to(cr, p->l - 6, v);
    cairo_line_to(cr, p->l, v);
    cairo_stroke(cr);
    format_tick(buf, sizeof buf, y, ys);
    wd_text(cr, p->l - 10, v, 15, false, 1.0, 0.5, buf);
  }
  if (p->y0 < 0.0 && p->y1 > 0.0) { /* the zero line */
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    cairo_move_to(cr, p->l, floor(py(p, 0.0)) + 0.5);
    cairo_line_to(cr, p->l + p->w, floor(py(p, 0.0)) + 0.5);
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, p->l, p->t, p->w, p->h);
  cairo_stroke(cr);
  wd_text(cr, p->l + 0.5 * p->w, p->t + p->h + 36, 17, false, 0.5, 0.0, xlabel);
  cairo_save(cr);
  cairo_translate(cr, p->l - 72, p->t + 0.5 * p->h);
  cairo_rotate(cr, -WHAM_PI / 2.0);
  wd_text(cr, 0, 0, 17, false, 0.5, 0.5, ylabel);
  cairo_restore(cr);
}

/* The mode bands: faint tints over the plot and a labelled strip above it. */
static void draw_mode_bands(cairo_t *cr, const wham_draw_run *run, const plot *p, double strip_h) {
  const wham_draw_sample *s = run->samples;
  int n = run->n_samples;
  if (!s || n <= 0) return;
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && s[j + 1].mode == s[i].mode) j++;
    double a = s[i].t, b = j + 1 < n ? s[j + 1].t : s[j].t;
    if (isfinite(a) && isfinite(b) && b >= a) {
      double ua = px(p, a), ub = px(p, b);
      if (ua < p->l) ua = p->l;
      if (ub > p->l + p->w) ub = p->l + p->w;
      wham_draw_rgb c = wham_draw_mode_color(s[i].mode);
      wd_set_rgba(cr, c, 0.10);
      cairo_rectangle(cr, ua, p->t, ub - ua, p->h);
      cairo_fill(cr);
      wd_set_rgb(cr, c);
      cairo_rectangle(cr, ua, p->t - strip_h - 4, ub - ua, strip_h);
      cairo_fill(cr);
      const char *name = wham_draw_mode_name(s[i].mode);
      if (wd_text_width(cr, 13, true, name) + 6 < ub - ua) {
        cairo_set_source_rgb(cr, 1, 1, 1);
        wd_text(cr, 0.5 * (ua + ub), p->t - 4 - 0.5 * strip_h, 13, true, 0.5, 0.5, name);
      }
    }
    i = j + 1;
  }
}

/* A curve through (t_i, y_i), broken where y is not finite. Values are read
 * at a byte stride so that one function serves every field of a sample. */
static void curve(cairo_t *cr, const plot *p, const double *t, const double *y, size_t stride,
                  int n) {
  bool down = false;
  cairo_new_path(cr);
  for (int i = 0; i < n; i++) {
    double ti = *(const double *)((const char *)t + i * stride);
    double yi = *(const double *)((const char *)y + i * stride);
    if (!isfinite(ti) || !isfinite(yi)) {
      down = false;
      continue;
    }
    if (!down)
      cairo_move_to(cr, px(p, ti), py(p, yi));
    else
      cairo_line_to(cr, px(p, ti), py(p, yi));
    down = true;
  }
  cairo_stroke(cr);
}

static void set_dash(cairo_t *cr, double on, double off) {
  double d[2] = {on, off};
  cairo_set_dash(cr, d, 2, 0.0);
}

/* A diagonal hatch as a repeating pattern. */
static cairo_pattern_t *hatch_pattern(void) {
  cairo_surface_t *tile = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 10, 10);
  cairo_t *c = cairo_create(tile);
  cairo_set_source_rgba(c, 0.35, 0.35, 0.38, 0.9);
  cairo_set_line_width(c, 1.4);
  cairo_move_to(c, -2, 12);
  cairo_line_to(c, 12, -2);
  cairo_move_to(c, -2, 2);
  cairo_line_to(c, 2, -2);
  cairo_move_to(c, 8, 12);
  cairo_line_to(c, 12, 8);
  cairo_stroke(c);
  cairo_destroy(c);
  cairo_pattern_t *pat = cairo_pattern_create_for_surface(tile);
  cairo_surface_destroy(tile);
  cairo_pattern_set_extend(pat, CAIRO_EXTEND_REPEAT);
  return pat;
}

/* Whether sample k has a non-empty intersection (an unbounded end is an
 * infinity, an empty range NaN). */
static bool has_both(const wham_draw_sample *s, int k) {
  return isfinite(s[k].t) && !isnan(s[k].t_both[0]) && !isnan(s[k].t_both[1]) &&
         s[k].t_both[0] <= s[k].t_both[1] && s[k].t_both[0] < INFINITY && s[k].t_both[1] > -INFINITY;
}

/* A value clamped into the plot's range (infinities to its edges). */
static double clamp_y(const plot *p, double y) {
  double lo = p->y0 - 0.05 * (p->y1 - p->y0), hi = p->y1 + 0.05 * (p->y1 - p->y0);
  return y < lo ? lo : y > hi ? hi : y;
}

/* The intersection T(mu~) hatched over each run of samples where it is not empty. */
static void hatch_intersection(cairo_t *cr, const wham_draw_run *run, const plot *p) {
  const wham_draw_sample *s = run->samples;
  int n = run->n_samples;
  cairo_pattern_t *pat = hatch_pattern();
  for (int i = 0; i < n;) {
    while (i < n && !has_both(s, i)) i++;
    if (i >= n) break;
    int j = i;
    while (j + 1 < n && has_both(s, j + 1)) j++;
    /* a lone sample gets half a sample interval on each side */
    double half = 0.0;
    if (i == j) half = 0.5 * (j + 1 < n ? s[j + 1].t - s[j].t : i > 0 ? s[i].t - s[i - 1].t : 0.0);
    if (!isfinite(half)) half = 0.0;
    cairo_new_path(cr);
    cairo_move_to(cr, px(p, s[i].t - half), py(p, clamp_y(p, s[i].t_both[0])));
    for (int k = i; k <= j; k++) cairo_line_to(cr, px(p, s[k].t), py(p, clamp_y(p, s[k].t_both[0])));
    cairo_line_to(cr, px(p, s[j].t + half), py(p, clamp_y(p, s[j].t_both[0])));
    cairo_line_to(cr, px(p, s[j].t + half), py(p, clamp_y(p, s[j].t_both[1])));
    for (int k = j; k >= i; k--) cairo_line_to(cr, px(p, s[k].t), py(p, clamp_y(p, s[k].t_both[1])));
    cairo_line_to(cr, px(p, s[i].t - half), py(p, clamp_y(p, s[i].t_both[1])));
    cairo_close_path(cr);
    cairo_set_source_rgba(cr, 0.55, 0.55, 0.58, 0.18);
    cairo_fill_preserve(cr);
    cairo_set_source(cr, pat);
    cairo_fill(cr);
    i = j + 1;
  }
  cairo_pattern_destroy(pat);
}

/* Legend entries, laid out in rows from (x, y) within width w. */
typedef enum { LG_LINE, LG_HATCH, LG_BAND } lg_kind;
typedef struct legend {
  cairo_t *cr;
  double x0, x, y, w;
} legend;

static void legend_item(legend *lg, lg_kind kind, wham_draw_rgb c, double lw, double dash,
                        const char *text) {
  cairo_t *cr = lg->cr;
  double tw = wd_text_width(cr, 15, false, text), need = 40 + tw + 26;
  if (lg->x + need > lg->x0 + lg->w && lg->x > lg->x0) {
    lg->x = lg->x0;
    lg->y += 24;
  }
  double x = lg->x, y = lg->y;
  if (kind == LG_LINE) {
    wd_set_rgb(cr, c);
    cairo_set_line_width(cr, lw);
    if (dash > 0.0) set_dash(cr, dash, 0.6 * dash);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + 34, y);
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0.0);
  } else if (kind == LG_HATCH) {
    cairo_pattern_t *pat = hatch_pattern();
    cairo_rectangle(cr, x, y - 8, 34, 16);
    cairo_set_source_rgba(cr, 0.55, 0.55, 0.58, 0.18);
    cairo_fill_preserve(cr);
    cairo_set_source(cr, pat);
    cairo_fill_preserve(cr);
    cairo_pattern_destroy(pat);
    cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  } else {
    wd_set_rgb(cr, c);
    cairo_rectangle(cr, x, y - 8, 34, 16);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  wd_text(cr, x + 40, y, 15, false, 0.0, 0.5, text);
  lg->x += need;
}

static void legend_modes(legend *lg) {
  for (int m = 0; m < WHAM_DRAW_N_MODES; m++)
    legend_item(lg, LG_BAND, wham_draw_mode_color(m), 0, 0, wham_draw_mode_name(m));
}

/* Layout of a time plot in a W x H image. */
static const double STRIP_H = 22.0, LEGEND_ROWS_H = 56.0;
static plot layout(int W, int H) {
  plot p;
  p.l = 100;
  p.t = TITLE_H + STRIP_H + 14;
  p.w = W - p.l - 30;
  p.h = H - p.t - 70 - LEGEND_ROWS_H;
  if (p.w < 10) p.w = 10;
  if (p.h < 10) p.h = 10;
  p.x0 = 0;
  p.x1 = 1;
  p.y0 = 0;
  p.y1 = 1;
  return p;
}

static void time_range(const wham_draw_run *run, bool with_states, plot *p) {
  range r = {0, 0, false};
  for (int i = 0; run->samples && i < run->n_samples; i++) range_add(&r, run->samples[i].t);
  for (int i = 0; with_states && run->states && i < run->n_states; i++) range_add(&r, run->states[i].t);
  if (!r.any) {
    r.lo = 0.0;
    r.hi = 1.0;
  }
  if (!(r.hi > r.lo)) r.hi = r.lo + 1.0;
  p->x0 = r.lo;
  p->x1 = r.hi;
}

/* The limit drawn in torque.png: the run's, else the torque finger's. */
static double torque_limit(const wham_draw_run *run) {
  if (isfinite(run->tau_limit) && run->tau_limit > 0.0) return run->tau_limit;
  if (run->scene && (run->velocity_finger == WHAM_LEFT || run->velocity_finger == WHAM_RIGHT)) {
    const wham_finger *f = &run->scene->finger[1 - run->velocity_finger];
    if (f->present && f->torque_limit > 0.0) return f->torque_limit;
  }
  return NAN;
}

static const char *finger_name(int f) {
  return f == WHAM_LEFT ? "left" : f == WHAM_RIGHT ? "right" : "";
}

wham_status wham_draw_torque(const wham_draw_run *run, const wham_draw_options *opt,
                             const char *path) {
  if (!run || !opt || !path || !*path) return WHAM_ERR_INVALID_ARG;
  int W = opt->width, H = opt->height;
  wd_page page;
  wham_status st = wd_page_open(&page, path, W, H);
  if (st != WHAM_OK) return st;
  cairo_t *cr = page.cr;
  int vf = run->velocity_finger;
  char title[200], what[128];
  if (vf == WHAM_LEFT || vf == WHAM_RIGHT)
    snprintf(what, sizeof what, "torque of the torque-controlled (%s) finger", finger_name(1 - vf));
  else
    snprintf(what, sizeof what, "torque of the torque-controlled finger");
  wd_title(run, opt, what, title, sizeof title);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  wd_text(cr, 0.5 * W, 0.5 * TITLE_H, 22, true, 0.5, 0.5, title);
  plot p = layout(W, H);
  const wham_draw_sample *s = run->samples;
  int n = s ? run->n_samples : 0;
  double lim = torque_limit(run);
  range yr = {0, 0, false};
  for (int i = 0; i < n; i++) {
    range_add(&yr, s[i].tau_t);
    for (int k = 0; k < 2; k++) {
      range_add(&yr, s[i].t_mu_min[k]);
      range_add(&yr, s[i].t_mu_max[k]);
      range_add(&yr, s[i].t_both[k]);
    }
  }
  if (isfinite(lim)) {
    range_add(&yr, lim);
    range_add(&yr, -lim);
  }
  range_finish(&yr, 0.06, 1.0);
  time_range(run, false, &p);
  p.y0 = yr.lo;
  p.y1 = yr.hi;
  draw_mode_bands(cr, run, &p, STRIP_H);
  draw_axes(cr, &p, "t [s]", TAU "_T [N m]");
  if (n <= 0) {
    wd_no_data(cr, p.l + 1, p.t + 1, p.w - 2, p.h - 2, "no data: no trajectory samples");
    return wd_page_close(&page);
  }
  cairo_save(cr);
  cairo_rectangle(cr, p.l, p.t, p.w, p.h);
  cairo_clip(cr);
  hatch_intersection(cr, run, &p);
  size_t stride = sizeof *s;
  wd_set_rgb(cr, RANGE_RGB);
  cairo_set_line_width(cr, 1.6);
  set_dash(cr, 7, 5);
  for (int k = 0; k < 2; k++) curve(cr, &p, &s[0].t, &s[0].t_mu_min[k], stride, n);
  cairo_set_dash(cr, NULL, 0, 0.0);
  for (int k = 0; k < 2; k++) curve(cr, &p, &s[0].t, &s[0].t_mu_max[k], stride, n);
  if (isfinite(lim)) {
    wd_set_rgb(cr, LIMIT_RGB);
    cairo_set_line_width(cr, 2.0);
    set_dash(cr, 12, 6);
    for (int sg = -1; sg <= 1; sg += 2) {
      cairo_move_to(cr, p.l, py(&p, sg * lim));
      cairo_line_to(cr, p.l + p.w, py(&p, sg * lim));
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, NULL, 0, 0.0);
  }
  wd_set_rgb(cr, TAU_RGB);
  cairo_set_line_width(cr, 3.5);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  curve(cr, &p, &s[0].t, &s[0].tau_t, stride, n);
  cairo_restore(cr);
  if (isfinite(lim)) {
    char buf[64];
    snprintf(buf, sizeof buf, TAU "_limit = %g N m", lim);
    double tw = wd_text_width(cr, 14, false, buf), ty = py(&p, lim) + 4;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, p.l + p.w - 10 - tw, ty - 1, tw + 8, 17);
    cairo_fill(cr);
    wd_set_rgb(cr, LIMIT_RGB);
    wd_text(cr, p.l + p.w - 6, ty, 14, false, 1.0, 0.0, buf);
  }
  legend lg = {cr, p.l, p.l, H - LEGEND_ROWS_H + 4, p.w};
  char a[80], b[80], c[80];
  if (run->scene) {
    snprintf(a, sizeof a, "T(" MU "_min), " MU "_min = %g", run->scene->friction.mu_min);
    snprintf(b, sizeof b, "T(" MU "_max), " MU "_max = %g", run->scene->friction.mu_max);
  } else {
    snprintf(a, sizeof a, "T(" MU "_min)");
    snprintf(b, sizeof b, "T(" MU "_max)");
  }
  snprintf(c, sizeof c, "actuator limit " PLUSMINUS TAU "_limit");
  legend_item(&lg, LG_LINE, TAU_RGB, 3.5, 0, TAU "_T planned");
  legend_item(&lg, LG_LINE, RANGE_RGB, 1.6, 7, a);
  legend_item(&lg, LG_LINE, RANGE_RGB, 1.6, 0, b);
  legend_item(&lg, LG_HATCH, RANGE_RGB, 0, 0, "T(" MU "_min) " CAP " T(" MU "_max)");
  if (isfinite(lim)) legend_item(&lg, LG_LINE, LIMIT_RGB, 2.0, 12, c);
  legend_modes(&lg);
  return wd_page_close(&page);
}

wham_status wham_draw_angle(const wham_draw_run *run, const wham_draw_options *opt,
                            const char *path) {
  if (!run || !opt || !path || !*path) return WHAM_ERR_INVALID_ARG;
  int W = opt->width, H = opt->height;
  wd_page page;
  wham_status st = wd_page_open(&page, path, W, H);
  if (st != WHAM_OK) return st;
  cairo_t *cr = page.cr;
  int vf = run->velocity_finger;
  bool have_vf = vf == WHAM_LEFT || vf == WHAM_RIGHT;
  char title[200], what[128];
  if (have_vf)
    snprintf(what, sizeof what, "angle of the velocity-controlled (%s) finger", finger_name(vf));
  else
    snprintf(what, sizeof what, "angle of the velocity-controlled finger");
  wd_title(run, opt, what, title, sizeof title);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  wd_text(cr, 0.5 * W, 0.5 * TITLE_H, 22, true, 0.5, 0.5, title);
  plot p = layout(W, H);
  const wham_draw_sample *s = run->samples;
  int n = s ? run->n_samples : 0;
  const wham_draw_state *x = run->states;
  int m = x && have_vf ? run->n_states : 0;
  range yr = {0, 0, false};
  for (int i = 0; i < n; i++) range_add(&yr, s[i].theta_v);
  for (int i = 0; i < m; i++) range_add(&yr, x[i].q.theta[vf]);
  range_finish(&yr, 0.08, 1.0);
  time_range(run, m > 0, &p);
  p.y0 = yr.lo;
  p.y1 = yr.hi;
  draw_mode_bands(cr, run, &p, STRIP_H);
  draw_axes(cr, &p, "t [s]", THETA "_V [rad]");
  if (n <= 0 && m <= 0) {
    wd_no_data(cr, p.l + 1, p.t + 1, p.w - 2, p.h - 2, "no data: no samples, no states");
    return wd_page_close(&page);
  }
  cairo_save(cr);
  cairo_rectangle(cr, p.l, p.t, p.w, p.h);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (n > 0) {
    wd_set_rgb(cr, PLANNED_RGB);
    cairo_set_line_width(cr, 4.0);
    curve(cr, &p, &s[0].t, &s[0].theta_v, sizeof *s, n);
  }
  if (m > 0) {
    wd_set_rgb(cr, EXECUTED_RGB);
    cairo_set_line_width(cr, 1.8);
    set_dash(cr, 8, 4);
    curve(cr, &p, &x[0].t, &x[0].q.theta[vf], sizeof *x, m);
    cairo_set_dash(cr, NULL, 0, 0.0);
  }
  cairo_restore(cr);
  legend lg = {cr, p.l, p.l, H - LEGEND_ROWS_H + 4, p.w};
  legend_item(&lg, LG_LINE, PLANNED_RGB, 4.0, 0, THETA "_V planned");
  const char *exec = m > 0                            ? THETA "_V executed"
                     : run->states && run->n_states > 0 ? THETA "_V executed (finger not known)"
                                                        : THETA "_V executed (no states)";
  legend_item(&lg, LG_LINE, EXECUTED_RGB, 1.8, 8, exec);
  legend_modes(&lg);
  return wd_page_close(&page);
}
