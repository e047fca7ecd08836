/* draw.c: what the pictures share: the palette, the world-to-image view,
 * text, pages, bodies, contacts, and wham_draw_all.
 *
 * Every picture is drawn with cairo on an image surface (PNG) or an SVG
 * surface; text uses cairo's toy font API with the "sans" face, which needs
 * fontconfig but no display. */
#include "draw_internal.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

/* ---- palette: defined once, used by every picture ---- */

static const wham_draw_rgb MODE_RGB[WHAM_DRAW_N_MODES] = {
    {0.20, 0.42, 0.72}, /* quasi-static: blue */
    {0.93, 0.50, 0.10}, /* dynamic: orange */
    {0.17, 0.62, 0.30}, /* caging: green */
};
static const wham_draw_rgb UNKNOWN_RGB = {0.55, 0.55, 0.55};

wham_draw_rgb wham_draw_mode_color(int mode) {
  if (mode < 0 || mode >= WHAM_DRAW_N_MODES) return UNKNOWN_RGB;
  return MODE_RGB[mode];
}

const char *wham_draw_mode_name(int mode) {
  switch (mode) {
    case WHAM_DRAW_QUASI_STATIC: return "quasi-static";
    case WHAM_DRAW_DYNAMIC: return "dynamic";
    case WHAM_DRAW_CAGING: return "caging";
  }
  return "unknown";
}

wham_draw_rgb wham_draw_body_rgb(wham_draw_body_color which) {
  static const wham_draw_rgb rgb[4] = {
      {1.00, 1.00, 1.00}, /* background */
      {0.60, 0.60, 0.60}, /* palm */
      {0.80, 0.63, 0.40}, /* link */
      {0.70, 0.58, 0.87}, /* object */
  };
  if ((int)which < 0 || (int)which > 3) return rgb[0];
  return rgb[which];
}

static const wham_draw_rgb INK = {0.10, 0.10, 0.12};
static const wham_draw_rgb NORMAL_RGB = {0.80, 0.08, 0.10};

/* ---- runs and options ---- */

wham_draw_run wham_draw_run_empty(void) {
  wham_draw_run r;
  memset(&r, 0, sizeof r);
  r.velocity_finger = -1;
  r.tau_limit = NAN;
  return r;
}

wham_draw_options wham_draw_options_default(void) {
  wham_draw_options o;
  o.width = 1200;
  o.height = 800;
  o.panel = 280;
  o.columns = 6;
  o.frame_width = 640;
  o.frame_height = 480;
  o.frame_interval = 0.1;
  o.max_frames = 1000;
  o.sheet_cell = 300;
  o.sheet_max = 60;
  o.margin = 0.08;
  o.title = NULL;
  return o;
}

/* ---- view ---- */

wham_draw_view wham_draw_view_fit(double xmin, double ymin, double xmax, double ymax,
                                  double left, double top, double w, double h, double margin) {
  wham_draw_view v;
  bool ok = isfinite(xmin) && isfinite(ymin) && isfinite(xmax) && isfinite(ymax) && xmax >= xmin &&
            ymax >= ymin;
  double cx = ok ? 0.5 * (xmin + xmax) : 0.0, cy = ok ? 0.5 * (ymin + ymax) : 0.0;
  double dx = ok ? xmax - xmin : 0.0, dy = ok ? ymax - ymin : 0.0;
  double ext = dx > dy ? dx : dy;
  if (!(ext > 0.0)) {
    dx = dy = ext = 0.1;
  }
  if (!(margin >= 0.0) || !isfinite(margin)) margin = 0.0;
  dx += 2.0 * margin * ext;
  dy += 2.0 * margin * ext;
  if (!(w > 0.0)) w = 1.0;
  if (!(h > 0.0)) h = 1.0;
  double sx = w / dx, sy = h / dy;
  v.scale = sx < sy ? sx : sy;
  v.u0 = left + 0.5 * w - v.scale * cx;
  v.v0 = top + 0.5 * h + v.scale * cy;
  return v;
}

wham_vec2 wham_draw_view_apply(wham_draw_view v, wham_vec2 p) {
  return wham_v2(v.u0 + v.scale * p.x, v.v0 - v.scale * p.y);
}

/* ---- text and colours ---- */

static void font(cairo_t *cr, double size, bool bold) {
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

void wd_text(cairo_t *cr, double x, double y, double size, bool bold, double ax, double ay,
             const char *text) {
  if (!text || !*text) return;
  font(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text, &e);
  /* vertical anchor from the font size, so that rows of text line up */
  double asc = 0.72 * size;
  double bx = x - ax * e.x_advance;
  double by = y + asc * (1.0 - ay);
  cairo_move_to(cr, bx, by);
  cairo_show_text(cr, text);
  cairo_new_path(cr);
}

double wd_text_width(cairo_t *cr, double size, bool bold, const char *text) {
  font(cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text, &e);
  return e.x_advance;
}

void wd_set_rgb(cairo_t *cr, wham_draw_rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }
void wd_set_rgba(cairo_t *cr, wham_draw_rgb c, double a) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, a);
}

/* ---- pages ---- */

wham_status wd_status_from_cairo(cairo_status_t st) {
  switch (st) {
    case CAIRO_STATUS_SUCCESS: return WHAM_OK;
    case CAIRO_STATUS_NO_MEMORY: return WHAM_ERR_NO_MEMORY;
    case CAIRO_STATUS_WRITE_ERROR:
    case CAIRO_STATUS_FILE_NOT_FOUND:
    case CAIRO_STATUS_READ_ERROR: return WHAM_ERR_IO;
    case CAIRO_STATUS_INVALID_SIZE: return WHAM_ERR_INVALID_ARG;
    default: return WHAM_ERR_IO;
  }
}

static bool ends_with(const char *s, const char *suffix) {
  size_t n = strlen(s), m = strlen(suffix);
  if (n < m) return false;
  for (size_t i = 0; i < m; i++)
    if (tolower((unsigned char)s[n - m + i]) != suffix[i]) return false;
  return true;
}

wham_draw_format wham_draw_format_of(const char *path, wham_draw_format fallback) {
  if (!path) return fallback;
  if (ends_with(path, ".png")) return WHAM_DRAW_PNG;
  if (ends_with(path, ".pdf")) return WHAM_DRAW_PDF;
  if (ends_with(path, ".svg")) return WHAM_DRAW_SVG;
  return fallback;
}

wham_status wd_page_open_as(wd_page *p, const char *path, wham_draw_format f, double width,
                            double height) {
  p->surface = NULL;
  p->cr = NULL;
  p->format = f;
  p->path = path;
  if (!(width >= 1.0) || !(height >= 1.0) || width > 32767 || height > 32767)
    return WHAM_ERR_INVALID_ARG;
  switch (f) {
    case WHAM_DRAW_PDF: p->surface = cairo_pdf_surface_create(path, width, height); break;
    case WHAM_DRAW_SVG: p->surface = cairo_svg_surface_create(path, width, height); break;
    default:
      p->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)width, (int)height);
      break;
  }
  wham_status st = wd_status_from_cairo(cairo_surface_status(p->surface));
  if (st != WHAM_OK) {
    wd_page_free(p);
    return st;
  }
  p->cr = cairo_create(p->surface);
  st = wd_status_from_cairo(cairo_status(p->cr));
  if (st != WHAM_OK) {
    wd_page_free(p);
    return st;
  }
  wd_set_rgb(p->cr, wham_draw_body_rgb(WHAM_DRAW_COLOR_BACKGROUND));
  cairo_paint(p->cr);
  return WHAM_OK;
}

wham_status wd_page_open(wd_page *p, const char *path, int width, int height) {
  return wd_page_open_as(p, path, wham_draw_format_of(path, WHAM_DRAW_PNG), width, height);
}

void wd_page_free(wd_page *p) {
  if (p->cr) cairo_destroy(p->cr);
  if (p->surface) cairo_surface_destroy(p->surface);
  p->cr = NULL;
  p->surface = NULL;
}

wham_status wd_page_close(wd_page *p) {
  wham_status st = wd_status_from_cairo(cairo_status(p->cr));
  if (p->format == WHAM_DRAW_PNG) {
    if (st == WHAM_OK) {
      cairo_surface_flush(p->surface);
      st = wd_status_from_cairo(cairo_surface_write_to_png(p->surface, p->path));
    }
  } else {
    cairo_destroy(p->cr);
    p->cr = NULL;
    cairo_surface_finish(p->surface);
    wham_status st2 = wd_status_from_cairo(cairo_surface_status(p->surface));
    if (st == WHAM_OK) st = st2;
  }
  wd_page_free(p);
  return st;
}

void wd_no_data(cairo_t *cr, double left, double top, double w, double h, const char *what) {
  cairo_save(cr);
  cairo_set_source_rgb(cr, 0.96, 0.96, 0.96);
  cairo_rectangle(cr, left, top, w, h);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
  double size = h * 0.12;
  if (size > 40.0) size = 40.0;
  if (size < 9.0) size = 9.0;
  wd_text(cr, left + 0.5 * w, top + 0.5 * h, size, true, 0.5, 0.5, what ? what : "no data");
  cairo_restore(cr);
}

void wd_title(const wham_draw_run *run, const wham_draw_options *opt, const char *what, char *buf,
              size_t size) {
  const char *prefix = opt->title && *opt->title ? opt->title
                       : run->scene && run->scene->name[0] ? run->scene->name
                                                           : "wham";
  snprintf(buf, size, "%s: %s", prefix, what);
}

bool wd_config_finite(const wham_config *q) {
  return isfinite(q->x) && isfinite(q->y) && isfinite(q->phi) && isfinite(q->theta[0]) &&
         isfinite(q->theta[1]);
}

/* ---- boxes ---- */

void wd_box_init(wd_box *b) {
  b->xmin = b->ymin = INFINITY;
  b->xmax = b->ymax = -INFINITY;
  b->any = false;
}

void wd_box_add(wd_box *b, wham_vec2 p) {
  if (!isfinite(p.x) || !isfinite(p.y)) return;
  if (p.x < b->xmin) b->xmin = p.x;
  if (p.x > b->xmax) b->xmax = p.x;
  if (p.y < b->ymin) b->ymin = p.y;
  if (p.y > b->ymax) b->ymax = p.y;
  b->any = true;
}

void wd_box_add_polygon(wd_box *b, const wham_polygon *p) {
  for (int i = 0; i < p->n && i < WHAM_MAX_VERTS; i++) wd_box_add(b, p->v[i]);
}

void wd_box_add_config(wd_box *b, const wham_scene *s, const wham_config *q) {
  for (int i = 0; i < s->n_palm && i < WHAM_MAX_PALM; i++) wd_box_add_polygon(b, &s->palm[i]);
  if (!wd_config_finite(q)) return;
  for (int f = 0; f < 2; f++) {
    if (!s->finger[f].present) continue;
    wham_polygon l = wham_link_world(s, q, f);
    wd_box_add_polygon(b, &l);
  }
  wham_polygon o = wham_object_world(s, q);
  wd_box_add_polygon(b, &o);
}

wham_draw_view wd_fit(const wd_box *b, double left, double top, double w, double h, double margin) {
  if (!b->any) return wham_draw_view_fit(-0.1, -0.1, 0.1, 0.1, left, top, w, h, margin);
  return wham_draw_view_fit(b->xmin, b->ymin, b->xmax, b->ymax, left, top, w, h, margin);
}

/* ---- bodies ---- */

static void polygon_path(cairo_t *cr, wham_draw_view v, const wham_polygon *p) {
  cairo_new_path(cr);
  for (int i = 0; i < p->n && i < WHAM_MAX_VERTS; i++) {
    wham_vec2 u = wham_draw_view_apply(v, p->v[i]);
    if (i == 0)
      cairo_move_to(cr, u.x, u.y);
    else
      cairo_line_to(cr, u.x, u.y);
  }
  cairo_close_path(cr);
}

/* Line widths scale mildly with the picture so that small panels stay clean. */
static double stroke_px(wham_draw_view v) {
  double w = v.scale * 0.0012;
  if (w < 1.0) w = 1.0;
  if (w > 2.5) w = 2.5;
  return w;
}

static void fill_body(cairo_t *cr, wham_draw_view v, const wham_polygon *p, wham_draw_rgb fill,
                      wd_style style) {
  polygon_path(cr, v, p);
  double lw = stroke_px(v);
  if (style == WD_GHOST) {
    wd_set_rgba(cr, fill, 0.18);
    cairo_fill_preserve(cr);
    double dash[2] = {4.0 * lw, 3.0 * lw};
    cairo_set_dash(cr, dash, 2, 0.0);
    cairo_set_source_rgba(cr, INK.r, INK.g, INK.b, 0.55);
  } else {
    wd_set_rgb(cr, fill);
    cairo_fill_preserve(cr);
    wd_set_rgb(cr, INK);
  }
  cairo_set_line_width(cr, lw);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0.0);
}

void wd_draw_palm(cairo_t *cr, wham_draw_view v, const wham_scene *s) {
  for (int i = 0; i < s->n_palm && i < WHAM_MAX_PALM; i++)
    fill_body(cr, v, &s->palm[i], wham_draw_body_rgb(WHAM_DRAW_COLOR_PALM), WD_SOLID);
}

void wd_draw_links(cairo_t *cr, wham_draw_view v, const wham_scene *s, const wham_config *q,
                   wd_style style) {
  for (int f = 0; f < 2; f++) {
    if (!s->finger[f].present) continue;
    wham_vec2 j = wham_draw_view_apply(v, s->finger[f].joint);
    double r = v.scale * 0.005;
    if (r < 2.5) r = 2.5;
    if (r > 9.0) r = 9.0;
    if (wd_config_finite(q)) {
      wham_polygon l = wham_link_world(s, q, f);
      fill_body(cr, v, &l, wham_draw_body_rgb(WHAM_DRAW_COLOR_LINK), style);
    }
    if (style == WD_GHOST) continue;
    /* the joint: a white disc with a black rim and a centre dot */
    cairo_new_path(cr);
    cairo_arc(cr, j.x, j.y, r, 0.0, 2.0 * WHAM_PI);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_fill_preserve(cr);
    wd_set_rgb(cr, INK);
    cairo_set_line_width(cr, stroke_px(v));
    cairo_stroke(cr);
    cairo_arc(cr, j.x, j.y, 0.35 * r, 0.0, 2.0 * WHAM_PI);
    cairo_fill(cr);
  }
}

void wd_draw_object(cairo_t *cr, wham_draw_view v, const wham_scene *s, const wham_config *q,
                    wd_style style, bool label_vertices) {
  if (!wd_config_finite(q) || s->object.polygon.n < 3) return;
  wham_polygon o = wham_object_world(s, q);
  fill_body(cr, v, &o, wham_draw_body_rgb(WHAM_DRAW_COLOR_OBJECT), style);
  wham_vec2 c = wham_draw_view_apply(v, wham_v2(q->x, q->y));
  double r = v.scale * 0.003;
  if (r < 2.0) r = 2.0;
  if (r > 6.0) r = 6.0;
  /* the centroid: a cross */
  cairo_set_source_rgba(cr, INK.r, INK.g, INK.b, style == WD_GHOST ? 0.5 : 1.0);
  cairo_set_line_width(cr, 1.2);
  cairo_move_to(cr, c.x - r, c.y);
  cairo_line_to(cr, c.x + r, c.y);
  cairo_move_to(cr, c.x, c.y - r);
  cairo_line_to(cr, c.x, c.y + r);
  cairo_stroke(cr);
  if (!label_vertices) return;
  double size = v.scale * 0.007;
  if (size < 9.0) size = 9.0;
  if (size > 15.0) size = 15.0;
  for (int i = 0; i < o.n; i++) {
    wham_vec2 p = wham_draw_view_apply(v, o.v[i]);
    wham_vec2 d = wham_normalize(wham_sub(p, c));
    char buf[16];
    snprintf(buf, sizeof buf, "%d", i);
    wd_text(cr, p.x + d.x * 1.1 * size, p.y + d.y * 1.1 * size, size, false, 0.5, 0.5, buf);
  }
}

void wd_draw_contacts(cairo_t *cr, wham_draw_view v, const wham_draw_contact *c, int n,
                      double len_px) {
  if (!c) return;
  for (int i = 0; i < n; i++) {
    if (!isfinite(c[i].point.x) || !isfinite(c[i].point.y)) continue;
    wham_vec2 p = wham_draw_view_apply(v, c[i].point);
    wham_vec2 nn = wham_normalize(c[i].normal);
    if (isfinite(nn.x) && isfinite(nn.y) && wham_norm(nn) > 0.5) {
      /* the normal into the object; the image flips y */
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_line_width(cr, len_px * 0.16 > 2.0 ? len_px * 0.16 : 2.0);
      wd_set_rgb(cr, NORMAL_RGB);
      cairo_move_to(cr, p.x, p.y);
      cairo_line_to(cr, p.x + len_px * nn.x, p.y - len_px * nn.y);
      cairo_stroke(cr);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    }
    double r = len_px * 0.18 > 2.5 ? len_px * 0.18 : 2.5;
    cairo_arc(cr, p.x, p.y, r, 0.0, 2.0 * WHAM_PI);
    wd_set_rgb(cr, INK);
    cairo_fill(cr);
  }
}

void wd_draw_rotation_arrow(cairo_t *cr, wham_draw_view v, const wham_scene *s, int f, int dir,
                            double radius_px) {
  if ((f != WHAM_LEFT && f != WHAM_RIGHT) || dir == 0 || !s->finger[f].present) return;
  if (!(v.scale > 0.0)) return;
  int sgn = dir > 0 ? 1 : -1;
  wham_vec2 j = s->finger[f].joint;
  double r = radius_px / v.scale;
  /* a 240 degree arc below the joint (where the link rarely is), walking
   * in the direction of rotation; world angles, so y up is honoured */
  double a0 = -WHAM_PI / 2.0 - sgn * (2.0 * WHAM_PI / 3.0);
  double span = sgn * (4.0 * WHAM_PI / 3.0);
  const int N = 40;
  cairo_new_path(cr);
  for (int k = 0; k <= N; k++) {
    double a = a0 + span * k / N;
    wham_vec2 p = wham_draw_view_apply(v, wham_add(j, wham_v2(r * cos(a), r * sin(a))));
    if (k == 0)
      cairo_move_to(cr, p.x, p.y);
    else
      cairo_line_to(cr, p.x, p.y);
  }
  wham_draw_rgb arrow = {0.05, 0.05, 0.05};
  wd_set_rgb(cr, arrow);
  double lw = radius_px * 0.12 > 1.5 ? radius_px * 0.12 : 1.5;
  cairo_set_line_width(cr, lw);
  cairo_stroke(cr);
  /* the head, along the tangent at the end */
  double ae = a0 + span;
  wham_vec2 tip = wham_draw_view_apply(v, wham_add(j, wham_v2(r * cos(ae), r * sin(ae))));
  wham_vec2 tw = wham_v2(-sgn * sin(ae), sgn * cos(ae)); /* world tangent */
  wham_vec2 t = wham_v2(tw.x, -tw.y);                  /* image tangent */
  wham_vec2 nrm = wham_v2(-t.y, t.x);
  double hl = 4.0 * lw, hw = 2.2 * lw;
  wham_vec2 front = wham_add(tip, wham_scale(hl * 0.6, t));
  wham_vec2 back = wham_sub(tip, wham_scale(hl * 0.4, t));
  cairo_move_to(cr, front.x, front.y);
  cairo_line_to(cr, back.x + hw * nrm.x, back.y + hw * nrm.y);
  cairo_line_to(cr, back.x - hw * nrm.x, back.y - hw * nrm.y);
  cairo_close_path(cr);
  cairo_fill(cr);
}

void wd_draw_scale_bar(cairo_t *cr, wham_draw_view v, double x, double y, double max_px) {
  static const double cm[] = {0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500};
  double L = 0.0;
  for (size_t i = 0; i < sizeof cm / sizeof cm[0]; i++)
    if (cm[i] * 0.01 * v.scale <= max_px) L = cm[i];
  if (L <= 0.0) return;
  double px = L * 0.01 * v.scale;
  wd_set_rgb(cr, INK);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, x, y - 6);
  cairo_line_to(cr, x, y);
  cairo_line_to(cr, x + px, y);
  cairo_line_to(cr, x + px, y - 6);
  cairo_stroke(cr);
  char buf[32];
  snprintf(buf, sizeof buf, "%g cm", L);
  wd_text(cr, x + 0.5 * px, y - 8, 14, false, 0.5, 1.0, buf);
}

int wd_mode_at(const wham_draw_run *run, double t) {
  if (!run->samples || run->n_samples <= 0 || !isfinite(t)) return -1;
  int lo = 0, hi = run->n_samples - 1;
  if (t < run->samples[0].t) return run->samples[0].mode;
  while (lo < hi) { /* the last sample with time <= t */
    int mid = (lo + hi + 1) / 2;
    if (run->samples[mid].t <= t)
      lo = mid;
    else
      hi = mid - 1;
  }
  return run->samples[lo].mode;
}

/* ---- everything ---- */

static wham_status make_dir(const char *path) {
  if (mkdir(path, 0777) == 0) return WHAM_OK;
  if (errno == EEXIST) {
    struct stat sb;
    if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode)) return WHAM_OK;
  }
  return WHAM_ERR_IO;
}

static void note(wham_draw_report *rep, wham_status st, const char *name) {
  if (st != WHAM_OK && rep->first_error == WHAM_OK) {
    rep->first_error = st;
    snprintf(rep->failed, sizeof rep->failed, "%s", name);
  }
}

wham_status wham_draw_all(const wham_draw_run *run, const wham_draw_options *opt, const char *dir,
                          wham_draw_report *rep) {
  wham_draw_report local;
  if (!rep) rep = &local;
  memset(rep, 0, sizeof *rep);
  rep->first_error = WHAM_OK;
  if (!run || !opt || !dir || !*dir) return rep->first_error = WHAM_ERR_INVALID_ARG;
  size_t len = strlen(dir);
  if (len > 4000) return rep->first_error = WHAM_ERR_INVALID_ARG;
  char path[4200];
  wham_status st = make_dir(dir);
  if (st != WHAM_OK) {
    note(rep, st, dir);
    return st;
  }
  static const struct {
    const char *name;
    wham_status (*fn)(const wham_draw_run *, const wham_draw_options *, const char *);
  } pics[] = {
      {"scene.png", wham_draw_scene},   {"subgoals.png", wham_draw_subgoals},
      {"network.svg", wham_draw_network}, {"network.png", wham_draw_network},
      {"torque.png", wham_draw_torque},
      {"angle.png", wham_draw_angle},   {"motion.png", wham_draw_motion},
  };
  for (size_t i = 0; i < sizeof pics / sizeof pics[0]; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, pics[i].name);
    note(rep, pics[i].fn(run, opt, path), pics[i].name);
  }
  snprintf(path, sizeof path, "%s/frames", dir);
  st = make_dir(path);
  if (st == WHAM_OK) st = wham_draw_frames(run, opt, path, &rep->frames);
  note(rep, st, "frames");
  return rep->first_error;
}
