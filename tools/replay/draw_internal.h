/* draw_internal.h: helpers shared by the drawing files of wham_draw (not
 * part of its interface). Every helper draws on a cairo context in image
 * units (pixels for PNG, points for SVG). */
#ifndef WHAM_DRAW_INTERNAL_H
#define WHAM_DRAW_INTERNAL_H

#include <cairo.h>
#include <math.h>
#include <stddef.h>

#include "draw.h"

/* Text anchors: horizontal 0 left, 0.5 centre, 1 right; vertical 0 top,
 * 0.5 middle, 1 baseline-bottom. */
void wd_text(cairo_t *cr, double x, double y, double size, bool bold, double ax, double ay,
             const char *text);
/* Width of a text at a size [px]. */
double wd_text_width(cairo_t *cr, double size, bool bold, const char *text);
void wd_set_rgb(cairo_t *cr, wham_draw_rgb c);
void wd_set_rgba(cairo_t *cr, wham_draw_rgb c, double alpha);

/* A page with a white background, of the format path's extension names
 * (wd_format_of); width and height in px (PNG) or pt (PDF, SVG). */
typedef struct wd_page {
  cairo_surface_t *surface;
  cairo_t *cr;
  wham_draw_format format;
  const char *path;
} wd_page;
wham_status wd_page_open(wd_page *p, const char *path, int width, int height);
/* Finish the page: write the PNG or complete the vector file; always frees. */
wham_status wd_page_close(wd_page *p);
/* Free without writing (a vector file may be left incomplete). */
void wd_page_free(wd_page *p);
/* Start an SVG page instead of the path's own format (network.svg). */
wham_status wd_page_open_as(wd_page *p, const char *path, wham_draw_format f, double width,
                            double height);
wham_status wd_status_from_cairo(cairo_status_t st);

/* A large grey "no data" (or another message) in the rectangle. */
void wd_no_data(cairo_t *cr, double left, double top, double w, double h, const char *what);

/* Title text of a picture: "<prefix>: <what>". */
void wd_title(const wham_draw_run *run, const wham_draw_options *opt, const char *what, char *buf,
              size_t size);

/* Finite number. */
static inline bool wd_finite(double v) { return isfinite(v); }
bool wd_config_finite(const wham_config *q);

/* Bounding box accumulation. */
typedef struct wd_box {
  double xmin, ymin, xmax, ymax;
  bool any;
} wd_box;
void wd_box_init(wd_box *b);
void wd_box_add(wd_box *b, wham_vec2 p);
void wd_box_add_polygon(wd_box *b, const wham_polygon *p);
/* Palm, links (present fingers) and object at q. */
void wd_box_add_config(wd_box *b, const wham_scene *s, const wham_config *q);
wham_draw_view wd_fit(const wd_box *b, double left, double top, double w, double h, double margin);

/* Body drawing styles. */
typedef enum wd_style {
  WD_SOLID = 0, /* filled bodies with outlines */
  WD_GHOST = 1  /* dashed outlines, faint fill */
} wd_style;
/* The palm polygons (always solid). */
void wd_draw_palm(cairo_t *cr, wham_draw_view v, const wham_scene *s);
/* The finger links and their joints at q. */
void wd_draw_links(cairo_t *cr, wham_draw_view v, const wham_scene *s, const wham_config *q,
                   wd_style style);
/* The object at q; vertex numbers #1.. when label_vertices. */
void wd_draw_object(cairo_t *cr, wham_draw_view v, const wham_scene *s, const wham_config *q,
                    wd_style style, bool label_vertices);
/* Contacts: dots and bold normal lines of length len_px. */
void wd_draw_contacts(cairo_t *cr, wham_draw_view v, const wham_draw_contact *c, int n,
                      double len_px);
/* A circular arrow around the joint of finger f showing direction dir. */
void wd_draw_rotation_arrow(cairo_t *cr, wham_draw_view v, const wham_scene *s, int f, int dir,
                            double radius_px);
/* A scale bar of a round length in cm, bottom-left at (x, y). */
void wd_draw_scale_bar(cairo_t *cr, wham_draw_view v, double x, double y, double max_px);

/* The mode at time t from the samples (the latest sample at or before t),
 * -1 when unknown. */
int wd_mode_at(const wham_draw_run *run, double t);

#endif
