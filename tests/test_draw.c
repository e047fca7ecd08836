/* Pictures of a run (tools/replay/draw.h): every picture is written, read
 * back with cairo, has the expected size and is not blank; bodies land
 * where the world-to-image transform says; empty runs give "no data"
 * pictures; bad arguments and unwritable paths give clear statuses.
 *
 * The run drawn here is synthetic: the shipped paper scene, configurations
 * interpolated between its initial and goal poses (contacts found by the
 * contact module), smooth made-up trajectories and a small made-up network.
 * It only has to exercise the drawing, not to be physically consistent. */
#include <cairo.h>
#include <check.h>
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tmpdir.h"
#include "draw.h"
#include "wham/contact.h"
#include "wham/scene.h"

/* Fontconfig (under cairo's "sans" text) keeps allocations of its own
 * configuration that LeakSanitizer reports as lost at exit; they are not
 * ours. Only a leak build reads this. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libfontconfig.so\n"; }

/* ---- a temporary directory per test ---- */

static char tmpdir[256];

static void make_tmpdir(void) { ck_assert_ptr_nonnull(tmpdir_make(tmpdir, sizeof tmpdir, "wham_draw", "case")); }

/* Remove dir and the files in it (two levels: the pictures and frames/),
 * unless WHAM_TEST_KEEP is set (to look at the pictures). */

static void drop_tmpdir(void) {
  if (getenv("WHAM_TEST_KEEP"))
    fprintf(stderr, "pictures kept in %s\n", tmpdir);
  else
    tmpdir_remove_tree(tmpdir);
}

static const char *in_tmp(const char *name) {
  static char p[512];
  snprintf(p, sizeof p, "%s/%s", tmpdir, name);
  return p;
}

/* ---- reading pictures back ---- */

typedef struct png_stats {
  int width, height;
  double non_background; /* fraction of pixels that are not white */
  int colours;           /* distinct colours (up to 4096 counted) */
} png_stats;

static uint32_t pixel_at(cairo_surface_t *s, int x, int y) {
  const unsigned char *data = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s);
  return ((const uint32_t *)(data + (size_t)y * stride))[x] & 0xFFFFFFu;
}

/* Load a PNG, check it is one, and compute its statistics. */
static cairo_surface_t *load_png(const char *path, png_stats *st) {
  cairo_surface_t *s = cairo_image_surface_create_from_png(path);
  ck_assert_msg(cairo_surface_status(s) == CAIRO_STATUS_SUCCESS, "%s: %s", path,
                cairo_status_to_string(cairo_surface_status(s)));
  cairo_surface_flush(s);
  st->width = cairo_image_surface_get_width(s);
  st->height = cairo_image_surface_get_height(s);
  static uint32_t seen[8192];
  static bool used[8192];
  memset(used, 0, sizeof used);
  long nonbg = 0;
  st->colours = 0;
  for (int y = 0; y < st->height; y++)
    for (int x = 0; x < st->width; x++) {
      uint32_t c = pixel_at(s, x, y);
      if (c != 0xFFFFFFu) nonbg++;
      if (st->colours >= 4096) continue;
      uint32_t h = (c * 2654435761u) >> 19; /* 13 bits */
      while (used[h] && seen[h] != c) h = (h + 1) & 8191u;
      if (!used[h]) {
        used[h] = true;
        seen[h] = c;
        st->colours++;
      }
    }
  st->non_background = (double)nonbg / ((double)st->width * st->height);
  return s;
}

/* Pixels within tol (per channel, 0..1) of colour c. */
static long count_near(cairo_surface_t *s, wham_draw_rgb c, double tol) {
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  long n = 0;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      uint32_t p = pixel_at(s, x, y);
      double r = ((p >> 16) & 255) / 255.0, g = ((p >> 8) & 255) / 255.0, b = (p & 255) / 255.0;
      if (fabs(r - c.r) <= tol && fabs(g - c.g) <= tol && fabs(b - c.b) <= tol) n++;
    }
  return n;
}

/* The colour at a world point seen through a view. */
static bool colour_at_is(cairo_surface_t *s, wham_draw_view v, wham_vec2 p, wham_draw_rgb c) {
  /* the transform, written out here on its own: u = u0 + k x, v = v0 - k y */
  int x = (int)floor(v.u0 + v.scale * p.x), y = (int)floor(v.v0 - v.scale * p.y);
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  if (x < 0 || y < 0 || x >= w || y >= h) return false;
  uint32_t q = pixel_at(s, x, y);
  double r = ((q >> 16) & 255) / 255.0, g = ((q >> 8) & 255) / 255.0, b = (q & 255) / 255.0;
  return fabs(r - c.r) < 0.02 && fabs(g - c.g) < 0.02 && fabs(b - c.b) < 0.02;
}

static void check_png(const char *path, int w, int h, double min_fraction, int min_colours) {
  png_stats st;
  cairo_surface_t *s = load_png(path, &st);
  ck_assert_int_eq(st.width, w);
  ck_assert_int_eq(st.height, h);
  ck_assert_msg(st.non_background >= min_fraction, "%s: only %.4f of the pixels drawn", path,
                st.non_background);
  ck_assert_msg(st.colours >= min_colours, "%s: only %d colours", path, st.colours);
  cairo_surface_destroy(s);
}

static char *read_text(const char *path, long *len) {
  FILE *f = fopen(path, "rb");
  ck_assert_ptr_nonnull(f);
  fseek(f, 0, SEEK_END);
  *len = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *buf = malloc((size_t)*len + 1);
  ck_assert_ptr_nonnull(buf);
  ck_assert_int_eq((long)fread(buf, 1, (size_t)*len, f), *len);
  buf[*len] = 0;
  fclose(f);
  return buf;
}

static int count_substr(const char *s, const char *needle) {
  int n = 0;
  for (const char *p = strstr(s, needle); p; p = strstr(p + 1, needle)) n++;
  return n;
}

/* ---- a synthetic run on the paper scene ---- */

#include "draw_fixture.h"

static wham_draw_run make_run(void) {
  wham_status st;
  wham_draw_run run = make_run_status(&st);
  ck_assert_int_eq(st, WHAM_OK);
  return run;
}

/* ---- the transform ---- */

START_TEST(view_fits_the_box) {
  /* a wide box into a tall rectangle and a tall box into a wide one */
  const double boxes[2][4] = {{-0.2, -0.03, 0.25, 0.15}, {1.0, 2.0, 1.1, 2.6}};
  const double rects[2][4] = {{10, 20, 300, 500}, {0, 50, 1200, 300}};
  for (int b = 0; b < 2; b++)
    for (int r = 0; r < 2; r++) {
      const double *B = boxes[b], *Rc = rects[r], m = 0.05;
      wham_draw_view v = wham_draw_view_fit(B[0], B[1], B[2], B[3], Rc[0], Rc[1], Rc[2], Rc[3], m);
      double ext = fmax(B[2] - B[0], B[3] - B[1]), pad = m * ext;
      /* the grown box fits, and touches the rectangle on one axis */
      double sx = Rc[2] / (B[2] - B[0] + 2 * pad), sy = Rc[3] / (B[3] - B[1] + 2 * pad);
      ck_assert_double_eq_tol(v.scale, fmin(sx, sy), 1e-9 * fmin(sx, sy));
      wham_vec2 lo = wham_draw_view_apply(v, wham_v2(B[0] - pad, B[1] - pad));
      wham_vec2 hi = wham_draw_view_apply(v, wham_v2(B[2] + pad, B[3] + pad));
      ck_assert(lo.x >= Rc[0] - 1e-9 && hi.x <= Rc[0] + Rc[2] + 1e-9);
      ck_assert(hi.y >= Rc[1] - 1e-9 && lo.y <= Rc[1] + Rc[3] + 1e-9);
      /* y up: the top of the box is higher in the image (smaller row) */
      ck_assert(hi.y < lo.y);
      /* centred */
      wham_vec2 c = wham_draw_view_apply(v, wham_v2(0.5 * (B[0] + B[2]), 0.5 * (B[1] + B[3])));
      ck_assert_double_eq_tol(c.x, Rc[0] + 0.5 * Rc[2], 1e-9);
      ck_assert_double_eq_tol(c.y, Rc[1] + 0.5 * Rc[3], 1e-9);
    }
  /* degenerate and non-finite boxes still give a usable view */
  wham_draw_view d = wham_draw_view_fit(0.3, 0.3, 0.3, 0.3, 0, 0, 100, 100, 0.0);
  ck_assert_double_eq_tol(d.scale, 1000.0, 1e-9);
  wham_draw_view e = wham_draw_view_fit(NAN, 0, 1, INFINITY, 0, 0, 100, 100, 0.1);
  ck_assert(isfinite(e.scale) && e.scale > 0 && isfinite(e.u0) && isfinite(e.v0));
}
END_TEST

START_TEST(palette_one_colour_per_mode) {
  for (int a = 0; a < WHAM_DRAW_N_MODES; a++) {
    ck_assert_str_ne(wham_draw_mode_name(a), "unknown");
    for (int b = a + 1; b < WHAM_DRAW_N_MODES; b++) {
      wham_draw_rgb x = wham_draw_mode_color(a), y = wham_draw_mode_color(b);
      ck_assert(fabs(x.r - y.r) + fabs(x.g - y.g) + fabs(x.b - y.b) > 0.3);
    }
  }
  ck_assert_str_eq(wham_draw_mode_name(7), "unknown");
}
END_TEST

/* ---- each picture ---- */

START_TEST(scene_png_puts_bodies_where_the_view_says) {
  make_tmpdir();
  wham_draw_run run = make_run();
  wham_draw_options opt = wham_draw_options_default();
  ck_assert_int_eq(wham_draw_scene(&run, &opt, in_tmp("scene.png")), WHAM_OK);
  int W, H;
  wham_draw_scene_size(&opt, &W, &H);
  ck_assert_int_eq(W, 1200);
  ck_assert_int_eq(H, 600);
  check_png(in_tmp("scene.png"), W, H, 0.05, 8);
  wham_draw_view v[2];
  ck_assert_int_eq(wham_draw_scene_views(&run, &opt, v), WHAM_OK);
  png_stats st;
  cairo_surface_t *s = load_png(in_tmp("scene.png"), &st);
  wham_config q[2];
  bool has_goal = false;
  ck_assert_int_eq(wham_draw_scene_configs(&run, q, &has_goal), WHAM_OK);
  ck_assert(has_goal); /* from the last subgoal on the path */
  for (int i = 0; i < 2; i++) {
    /* a point inside the object, off its centroid mark, at each configuration */
    wham_vec2 in = wham_v2(q[i].x + 0.015 * cos(q[i].phi), q[i].y + 0.015 * sin(q[i].phi));
    ck_assert_msg(colour_at_is(s, v[i], in, wham_draw_body_rgb(WHAM_DRAW_COLOR_OBJECT)), "object, panel %d", i);
    /* the middle of the palm */
    ck_assert(colour_at_is(s, v[i], wham_v2(0.0, -0.015), wham_draw_body_rgb(WHAM_DRAW_COLOR_PALM)));
    /* the middle of each 0.15 m link: joint + 0.075 (cos theta, sin theta) */
    for (int f = 0; f < 2; f++) {
      wham_vec2 j = scene.finger[f].joint;
      wham_vec2 mid = wham_v2(j.x + 0.075 * cos(q[i].theta[f]), j.y + 0.075 * sin(q[i].theta[f]));
      ck_assert_msg(colour_at_is(s, v[i], mid, wham_draw_body_rgb(WHAM_DRAW_COLOR_LINK)), "link %d panel %d", f, i);
    }
  }
  /* the left panel lies in the left half, the right one in the right half */
  ck_assert(wham_draw_view_apply(v[0], wham_v2(0, 0)).x < W / 2.0);
  ck_assert(wham_draw_view_apply(v[1], wham_v2(0, 0)).x > W / 2.0);
  cairo_surface_destroy(s);
  drop_tmpdir();
}
END_TEST

START_TEST(path_order_follows_depth) {
  wham_draw_run run = make_run();
  int order[N_NODES];
  int n = wham_draw_path_order(&run, order, N_NODES);
  ck_assert_int_eq(n, 6);
  static const int want_ids[6] = {0, 2, 5, 8, 11, 13};
  for (int k = 0; k < n; k++) ck_assert_int_eq(run.subgoals[order[k]].id, want_ids[k]);
}
END_TEST

START_TEST(subgoals_png) {
  make_tmpdir();
  wham_draw_run run = make_run();
  wham_draw_options opt = wham_draw_options_default();
  opt.columns = 4;
  ck_assert_int_eq(wham_draw_subgoals(&run, &opt, in_tmp("subgoals.png")), WHAM_OK);
  int W, H;
  wham_draw_subgoals_size(&run, &opt, &W, &H);
  ck_assert_int_eq(W, 4 * opt.panel); /* 6 panels in rows of 4 */
  /* two rows of panels no taller than wide, no flatter than 0.4 */
  int P = opt.panel, PH = (H - 52 - 40) / 2;
  ck_assert_int_eq(H, 52 + 2 * PH + 40);
  ck_assert(PH >= 0.4 * P && PH <= P);
  check_png(in_tmp("subgoals.png"), W, H, 0.05, 8);
  /* contacts and their normals are drawn: the normals' red is there */
  png_stats st;
  cairo_surface_t *s = load_png(in_tmp("subgoals.png"), &st);
  wham_draw_rgb red = {0.80, 0.08, 0.10};
  ck_assert_int_gt(count_near(s, red, 0.05), 50);
  /* every one of the six panels has something in it, the two empty cells
   * of the last row do not */
  for (int k = 0; k < 8; k++) {
    int x0 = (k % 4) * P, y0 = 52 + (k / 4) * PH;
    long drawn = 0;
    for (int y = y0 + PH / 4; y < y0 + 3 * PH / 4; y++)
      for (int x = x0 + P / 4; x < x0 + 3 * P / 4; x++) drawn += pixel_at(s, x, y) != 0xFFFFFFu;
    if (k < 6)
      ck_assert_msg(drawn > P * PH / 40, "panel %d nearly empty", k + 1);
    else
      ck_assert_int_eq(drawn, 0);
  }
  cairo_surface_destroy(s);
  drop_tmpdir();
}
END_TEST

START_TEST(network_svg) {
  make_tmpdir();
  wham_draw_run run = make_run();
  wham_draw_options opt = wham_draw_options_default();
  ck_assert_int_eq(wham_draw_network(&run, &opt, in_tmp("network.svg")), WHAM_OK);
  long len;
  char *svg = read_text(in_tmp("network.svg"), &len);
  ck_assert(strncmp(svg, "<?xml", 5) == 0);
  ck_assert_ptr_nonnull(strstr(svg, "<svg"));
  ck_assert_ptr_nonnull(strstr(svg, "</svg>"));
  /* 13 edges and 14 nodes at least (text adds glyph paths on top) */
  ck_assert_int_ge(count_substr(svg, "<path"), 27);
  free(svg);
  /* an empty network is a valid SVG that says so */
  wham_draw_run empty = wham_draw_run_empty();
  ck_assert_int_eq(wham_draw_network(&empty, &opt, in_tmp("empty.svg")), WHAM_OK);
  char *e = read_text(in_tmp("empty.svg"), &len);
  ck_assert(strncmp(e, "<?xml", 5) == 0 && strstr(e, "<svg"));
  free(e);
  drop_tmpdir();
}
END_TEST

/* A network of the paper's size: 60 subgoals, 11 on the path. */
START_TEST(paper_sized_network) {
  make_tmpdir();
  wham_draw_run run = make_run();
  static wham_draw_subgoal big[60];
  uint32_t lcg = 12345u;
  for (int i = 0; i < 60; i++) {
    wham_draw_subgoal *g = &big[i];
    memset(g, 0, sizeof *g);
    g->id = 100 + i;
    lcg = lcg * 1664525u + 1013904223u;
    g->parent = i == 0 ? -1 : i <= 10 ? 100 + i - 1 : 100 + (int)((lcg >> 8) % (uint32_t)i);
    g->on_path = i <= 10;
    g->kind = i % 2 ? 'Y' : 'X';
    g->edge = i >= 8 && i <= 10 ? WHAM_DRAW_EDGE_CAGING : WHAM_DRAW_EDGE_QUASI_STATIC;
    g->q = between(i <= 10 ? i / 10.0 : (lcg >> 16) / 65536.0);
    contacts_of(&g->q, g->contacts, WHAM_DRAW_MAX_CONTACTS, &g->n_contacts);
    g->velocity_finger = WHAM_RIGHT;
    g->direction = (lcg >> 4) & 1 ? 1 : -1;
  }
  run.subgoals = big;
  run.n_subgoals = 60;
  int order[60];
  ck_assert_int_eq(wham_draw_path_order(&run, order, 60), 11);
  for (int k = 0; k < 11; k++) ck_assert_int_eq(order[k], k);
  wham_draw_options opt = wham_draw_options_default();
  ck_assert_int_eq(wham_draw_network(&run, &opt, in_tmp("network.png")), WHAM_OK);
  ck_assert_int_eq(wham_draw_network(&run, &opt, in_tmp("network.svg")), WHAM_OK);
  int W, H;
  wham_draw_network_size(&run, &W, &H);
  ck_assert(W >= 760 && W <= 60 * 40 + 80);
  ck_assert(H > 10 * 60 && H < 60 * 70 + 200); /* at least the path's 11 rows */
  check_png(in_tmp("network.png"), W, H, 0.01, 8);
  ck_assert_int_eq(wham_draw_subgoals(&run, &opt, in_tmp("subgoals.png")), WHAM_OK);
  wham_draw_subgoals_size(&run, &opt, &W, &H);
  ck_assert_int_eq(W, 6 * opt.panel);
  check_png(in_tmp("subgoals.png"), W, H, 0.05, 8);
  drop_tmpdir();
}
END_TEST

START_TEST(network_survives_broken_parents) {
  make_tmpdir();
  wham_draw_run run = make_run();
  /* a cycle 0 -> 2 -> 5 -> 0 and a parent that does not exist */
  wham_draw_subgoal g[N_NODES];
  memcpy(g, nodes, sizeof g);
  for (int i = 0; i < N_NODES; i++) {
    if (g[i].id == 0) g[i].parent = 5;
    if (g[i].id == 4) g[i].parent = 99;
  }
  run.subgoals = g;
  wham_draw_options opt = wham_draw_options_default();
  ck_assert_int_eq(wham_draw_network(&run, &opt, in_tmp("network.svg")), WHAM_OK);
  ck_assert_int_eq(wham_draw_subgoals(&run, &opt, in_tmp("subgoals.png")), WHAM_OK);
  drop_tmpdir();
}
END_TEST

START_TEST(torque_png) {
  make_tmpdir();
  wham_draw_run run = make_run();
  wham_draw_options opt = wham_draw_options_default();
  ck_assert_int_eq(wham_draw_torque(&run, &opt, in_tmp("torque.png")), WHAM_OK);
  check_png(in_tmp("torque.png"), opt.width, opt.height, 0.05, 12);
  png_stats st;
  cairo_surface_t *s = load_png(in_tmp("torque.png"), &st);
  /* the thick red torque line and each mode's band are there */
  wham_draw_rgb red = {0.86, 0.08, 0.10};
  ck_assert_int_gt(count_near(s, red, 0.04), 2000);
  for (int m = 0; m < WHAM_DRAW_N_MODES; m++)
    ck_assert_msg(count_near(s, wham_draw_mode_color(m), 0.02) > 500, "mode %d band", m);
  /* the hatch: without any intersection the picture changes by many pixels,
   * also where the intersection is unbounded above (t > 2.2 s) */
  static wham_draw_sample none[N_SAMPLES];
  memcpy(none, samples, sizeof none);
  for (int i = 0; i < N_SAMPLES; i++) none[i].t_both[0] = none[i].t_both[1] = NAN;
  run.samples = none;
  ck_assert_int_eq(wham_draw_torque(&run, &opt, in_tmp("torque_none.png")), WHAM_OK);
  run.samples = samples;
  png_stats st2;
  cairo_surface_t *s2 = load_png(in_tmp("torque_none.png"), &st2);
  long differ = 0, differ_unbounded = 0;
  int x22 = 100 + (int)((opt.width - 130) * 2.25 / T_END); /* the plot spans t = 0..2.5 s */
  for (int y = 0; y < st.height; y++)
    for (int x = 0; x < st.width; x++)
      if (pixel_at(s, x, y) != pixel_at(s2, x, y)) {
        differ++;
        differ_unbounded += x >= x22 - 5 && x <= x22 + 5;
      }
  ck_assert_int_gt(differ, 20000);
  ck_assert_int_gt(differ_unbounded, 500);
  cairo_surface_destroy(s2);
  cairo_surface_destroy(s);
  /* without a run limit the torque finger's limit from the scene is used */
  run.tau_limit = NAN;
  ck_assert_int_eq(wham_draw_torque(&run, &opt, in_tmp("torque2.png")), WHAM_OK);
  check_png(in_tmp("torque2.png"), opt.width, opt.height, 0.05, 12);
  drop_tmpdir();
}
END_TEST

START_TEST(angle_png) {
  make_tmpdir();
  wham_draw_run run = make_run();
  wham_draw_options opt = wham_draw_options_default();
  opt.width = 900;
  opt.height = 500;
  ck_assert_int_eq(wham_draw_angle(&run, &opt, in_tmp("angle.png")), WHAM_OK);
  check_png(in_tmp("angle.png"), 900, 500, 0.05, 12);
  png_stats st;
  cairo_surface_t *s = load_png(in_tmp("angle.png"), &st);
  wham_draw_rgb planned = {0.10, 0.18, 0.42}, executed = {0.86, 0.08, 0.10};
  ck_assert_int_gt(count_near(s, planned, 0.04), 1000);
  ck_assert_int_gt(count_near(s, executed, 0.04), 300);
  cairo_surface_destroy(s);
  drop_tmpdir();
}
END_TEST

START_TEST(frames_and_motion_sheet) {
  make_tmpdir();
  wham_draw_run run = make_run();
  wham_draw_options opt = wham_draw_options_default();
  opt.frame_width = 320;
  opt.frame_height = 240;
  double t[64];
  int n = wham_draw_frame_times(&run, &opt, t, 64);
  ck_assert_int_eq(n, 26); /* 0.0, 0.1, ..., 2.5 s */
  for (int k = 0; k < n; k++) ck_assert_double_eq_tol(t[k], 0.1 * k, 1e-12);
  char dir[300];
  snprintf(dir, sizeof dir, "%s/frames", tmpdir);
  ck_assert_int_eq(mkdir(dir, 0777), 0);
  int count = -1;
  ck_assert_int_eq(wham_draw_frames(&run, &opt, dir, &count), WHAM_OK);
  ck_assert_int_eq(count, 26);
  for (int k = 0; k < count; k += 5) {
    char name[64];
    snprintf(name, sizeof name, "frames/frame_%03d.png", k);
    check_png(in_tmp(name), 320, 240, 0.05, 6);
  }
  ck_assert_int_eq(access(in_tmp("frames/frame_025.png"), R_OK), 0);
  ck_assert_int_ne(access(in_tmp("frames/frame_026.png"), F_OK), 0);
  /* the object moves: the first and last frames differ */
  png_stats a, b;
  cairo_surface_t *sa = load_png(in_tmp("frames/frame_000.png"), &a);
  cairo_surface_t *sb = load_png(in_tmp("frames/frame_025.png"), &b);
  long differ = 0;
  for (int y = 0; y < 240; y++)
    for (int x = 0; x < 320; x++) differ += pixel_at(sa, x, y) != pixel_at(sb, x, y);
  ck_assert_int_gt(differ, 320 * 240 / 50);
  cairo_surface_destroy(sa);
  cairo_surface_destroy(sb);
  /* a capped frame count */
  opt.max_frames = 7;
  ck_assert_int_eq(wham_draw_frame_times(&run, &opt, NULL, 0), 7);
  opt.max_frames = 1000;
  /* the contact sheet: 26 thumbnails in rows of 6 */
  ck_assert_int_eq(wham_draw_motion(&run, &opt, in_tmp("motion.png")), WHAM_OK);
  int W, H;
  wham_draw_motion_size(&run, &opt, &W, &H);
  ck_assert_int_eq(W, 6 * opt.sheet_cell);
  ck_assert_int_eq(H, 52 + 5 * (opt.sheet_cell * 240 / 320) + 8);
  check_png(in_tmp("motion.png"), W, H, 0.05, 8);
  drop_tmpdir();
}
END_TEST

START_TEST(vector_formats_by_extension) {
  make_tmpdir();
  wham_draw_run run = make_run();
  wham_draw_options opt = wham_draw_options_default();
  ck_assert_int_eq(wham_draw_format_of("a/b.PDF", WHAM_DRAW_PNG), WHAM_DRAW_PDF);
  ck_assert_int_eq(wham_draw_format_of("x.svg", WHAM_DRAW_PNG), WHAM_DRAW_SVG);
  ck_assert_int_eq(wham_draw_format_of("x.png", WHAM_DRAW_SVG), WHAM_DRAW_PNG);
  ck_assert_int_eq(wham_draw_format_of("png", WHAM_DRAW_SVG), WHAM_DRAW_SVG);
  ck_assert_int_eq(wham_draw_torque(&run, &opt, in_tmp("torque.pdf")), WHAM_OK);
  ck_assert_int_eq(wham_draw_scene(&run, &opt, in_tmp("scene.svg")), WHAM_OK);
  ck_assert_int_eq(wham_draw_network(&run, &opt, in_tmp("network.png")), WHAM_OK);
  long len;
  char *pdf = read_text(in_tmp("torque.pdf"), &len);
  ck_assert(len > 1000 && strncmp(pdf, "%PDF-", 5) == 0);
  /* the trailer: binary streams come before it, so look at the tail only */
  ck_assert_ptr_nonnull(strstr(pdf + len - 16, "%%EOF"));
  free(pdf);
  char *svg = read_text(in_tmp("scene.svg"), &len);
  ck_assert(strncmp(svg, "<?xml", 5) == 0 && strstr(svg, "<svg") && strstr(svg, "</svg>"));
  free(svg);
  int W, H;
  wham_draw_network_size(&run, &W, &H);
  check_png(in_tmp("network.png"), W, H, 0.02, 8);
  ck_assert_int_eq(wham_draw_angle(&run, &opt, in_tmp("no/dir/angle.pdf")), WHAM_ERR_IO);
  drop_tmpdir();
}
END_TEST

/* Cairo numbers the surfaces of an SVG ("surface203") from a process-wide
 * counter; drop the numbers so that two drawings compare. */
static long strip_surface_ids(char *t, long len) {
  long w = 0;
  for (long r = 0; r < len;) {
    if (len - r >= 7 && memcmp(t + r, "surface", 7) == 0) {
      memmove(t + w, t + r, 7);
      w += 7;
      r += 7;
      while (r < len && t[r] >= '0' && t[r] <= '9') r++;
    } else {
      t[w++] = t[r++];
    }
  }
  return w;
}

/* The same run gives the same bytes (PNG; SVG but for cairo's surface
 * numbers): pictures of a log read from a file and of the same log heard
 * live can be compared with cmp. */
START_TEST(pictures_are_deterministic) {
  make_tmpdir();
  wham_draw_run run = make_run();
  wham_draw_options opt = wham_draw_options_default();
  static const char *const names[2][3] = {{"t1.png", "s1.png", "n1.svg"}, {"t2.png", "s2.png", "n2.svg"}};
  for (int k = 0; k < 2; k++) {
    ck_assert_int_eq(wham_draw_torque(&run, &opt, in_tmp(names[k][0])), WHAM_OK);
    ck_assert_int_eq(wham_draw_subgoals(&run, &opt, in_tmp(names[k][1])), WHAM_OK);
    ck_assert_int_eq(wham_draw_network(&run, &opt, in_tmp(names[k][2])), WHAM_OK);
  }
  for (int i = 0; i < 3; i++) {
    long la, lb;
    char *a = read_text(in_tmp(names[0][i]), &la), *b = read_text(in_tmp(names[1][i]), &lb);
    if (i == 2) {
      la = strip_surface_ids(a, la);
      lb = strip_surface_ids(b, lb);
    }
    ck_assert_int_eq(la, lb);
    ck_assert_msg(memcmp(a, b, (size_t)la) == 0, "%s and %s differ", names[0][i], names[1][i]);
    free(a);
    free(b);
  }
  drop_tmpdir();
}
END_TEST

START_TEST(everything_into_a_directory) {
  make_tmpdir();
  wham_draw_run run = make_run();
  wham_draw_options opt = wham_draw_options_default();
  opt.frame_width = 240;
  opt.frame_height = 180;
  char dir[300];
  snprintf(dir, sizeof dir, "%s/out", tmpdir);
  wham_draw_report rep;
  ck_assert_int_eq(wham_draw_all(&run, &opt, dir, &rep), WHAM_OK);
  ck_assert_int_eq(rep.first_error, WHAM_OK);
  ck_assert_str_eq(rep.failed, "");
  ck_assert_int_eq(rep.frames, 26);
  static const char *const files[] = {"out/scene.png", "out/subgoals.png", "out/network.svg", "out/network.png",
                                      "out/torque.png", "out/angle.png", "out/motion.png",
                                      "out/frames/frame_000.png", "out/frames/frame_025.png"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
    ck_assert_msg(access(in_tmp(files[i]), R_OK) == 0, "%s missing", files[i]);
  if (getenv("WHAM_TEST_KEEP")) {
    fprintf(stderr, "pictures kept in %s/out\n", tmpdir);
  } else {
    tmpdir_remove_tree(dir);
    drop_tmpdir();
  }
}
END_TEST

/* ---- empty and bad input ---- */

START_TEST(empty_run_says_no_data) {
  make_tmpdir();
  wham_draw_options opt = wham_draw_options_default();
  wham_draw_run empty = wham_draw_run_empty();
  /* no scene at all, then a scene and nothing else */
  for (int with_scene = 0; with_scene < 2; with_scene++) {
    wham_draw_run run = empty;
    if (with_scene) {
      make_run();
      run.scene = &scene;
    }
    ck_assert_int_eq(wham_draw_scene(&run, &opt, in_tmp("scene.png")), WHAM_OK);
    int W, H;
    wham_draw_scene_size(&opt, &W, &H);
    check_png(in_tmp("scene.png"), W, H, with_scene ? 0.02 : 0.005, 3);
    ck_assert_int_eq(wham_draw_subgoals(&run, &opt, in_tmp("subgoals.png")), WHAM_OK);
    wham_draw_subgoals_size(&run, &opt, &W, &H);
    check_png(in_tmp("subgoals.png"), W, H, 0.005, 3);
    ck_assert_int_eq(wham_draw_torque(&run, &opt, in_tmp("torque.png")), WHAM_OK);
    check_png(in_tmp("torque.png"), opt.width, opt.height, 0.005, 3);
    ck_assert_int_eq(wham_draw_angle(&run, &opt, in_tmp("angle.png")), WHAM_OK);
    check_png(in_tmp("angle.png"), opt.width, opt.height, 0.005, 3);
    ck_assert_int_eq(wham_draw_motion(&run, &opt, in_tmp("motion.png")), WHAM_OK);
    wham_draw_motion_size(&run, &opt, &W, &H);
    check_png(in_tmp("motion.png"), W, H, 0.005, 3);
    int count = -1;
    ck_assert_int_eq(wham_draw_frames(&run, &opt, tmpdir, &count), WHAM_OK);
    ck_assert_int_eq(count, 0);
    ck_assert_int_eq(wham_draw_network(&run, &opt, in_tmp("network.svg")), WHAM_OK);
    wham_config q[2];
    ck_assert_int_eq(wham_draw_scene_configs(&run, q, NULL), with_scene ? WHAM_OK : WHAM_ERR_INVALID_ARG);
  }
  /* counts that disagree with their pointers: NULL with a count, negative counts */
  for (int sign = -1; sign <= 1; sign += 2) {
    wham_draw_run odd = empty;
    odd.scene = &scene;
    odd.n_subgoals = odd.n_samples = odd.n_states = 5 * sign;
    if (sign < 0) {
      odd.subgoals = nodes;
      odd.samples = samples;
      odd.states = states;
    }
    wham_draw_report rep;
    char out[300];
    snprintf(out, sizeof out, "%s/odd%d", tmpdir, sign + 1);
    ck_assert_int_eq(wham_draw_all(&odd, &opt, out, &rep), WHAM_OK);
    ck_assert_int_eq(rep.frames, 0);
    tmpdir_remove_tree(out);
  }
  /* a scene alone: the goal is the scene's object pose */
  wham_draw_run run = empty;
  run.scene = &scene;
  wham_config q[2];
  bool has_goal = true;
  ck_assert_int_eq(wham_draw_scene_configs(&run, q, &has_goal), WHAM_OK);
  ck_assert(!has_goal);
  ck_assert_double_eq(q[1].phi, scene.goal.pose.phi);
  /* a single state: one frame */
  wham_draw_state one = {0.7, wham_scene_initial_config(&scene), 0, NULL};
  run.states = &one;
  run.n_states = 1;
  int count = 0;
  ck_assert_int_eq(wham_draw_frames(&run, &opt, tmpdir, &count), WHAM_OK);
  ck_assert_int_eq(count, 1);
  check_png(in_tmp("frame_000.png"), opt.frame_width, opt.frame_height, 0.05, 5);
  /* non-finite samples and states are skipped, not drawn or crashed on */
  wham_draw_sample bad[3];
  for (int i = 0; i < 3; i++) {
    bad[i].t = i == 1 ? NAN : 0.1 * i;
    bad[i].theta_v = bad[i].tau_t = i == 2 ? INFINITY : 0.3;
    bad[i].mode = i - 5;
    for (int k = 0; k < 2; k++) bad[i].t_mu_min[k] = bad[i].t_mu_max[k] = bad[i].t_both[k] = NAN;
  }
  run.samples = bad;
  run.n_samples = 3;
  ck_assert_int_eq(wham_draw_torque(&run, &opt, in_tmp("torque.png")), WHAM_OK);
  ck_assert_int_eq(wham_draw_angle(&run, &opt, in_tmp("angle.png")), WHAM_OK);
  /* values so large that a tick step vanishes against them, and so far
   * apart that their span overflows */
  bad[0].tau_t = 1e21;
  bad[1].tau_t = 1e21 + 5e4;
  bad[2].tau_t = 1e21 + 1e5;
  bad[0].theta_v = -1.7e308;
  bad[2].theta_v = 1.7e308;
  ck_assert_int_eq(wham_draw_torque(&run, &opt, in_tmp("torque.png")), WHAM_OK);
  ck_assert_int_eq(wham_draw_angle(&run, &opt, in_tmp("angle.png")), WHAM_OK);
  check_png(in_tmp("angle.png"), opt.width, opt.height, 0.005, 3);
  drop_tmpdir();
}
END_TEST

START_TEST(bad_arguments) {
  make_tmpdir();
  wham_draw_run run = wham_draw_run_empty();
  wham_draw_options opt = wham_draw_options_default();
  ck_assert_int_eq(wham_draw_scene(NULL, &opt, in_tmp("a.png")), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_draw_torque(&run, NULL, in_tmp("a.png")), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_draw_angle(&run, &opt, NULL), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_draw_network(&run, &opt, ""), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_draw_frames(&run, &opt, NULL, NULL), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_draw_all(&run, &opt, NULL, NULL), WHAM_ERR_INVALID_ARG);
  /* a directory that does not exist cannot take a file */
  ck_assert_int_eq(wham_draw_torque(&run, &opt, in_tmp("no/such/dir/t.png")), WHAM_ERR_IO);
  ck_assert_int_eq(wham_draw_network(&run, &opt, in_tmp("no/such/dir/n.svg")), WHAM_ERR_IO);
  /* a file where the output directory should be */
  FILE *f = fopen(in_tmp("file"), "w");
  ck_assert_ptr_nonnull(f);
  fclose(f);
  wham_draw_report rep;
  ck_assert_int_eq(wham_draw_all(&run, &opt, in_tmp("file"), &rep), WHAM_ERR_IO);
  ck_assert_int_eq(rep.first_error, WHAM_ERR_IO);
  /* sizes cairo cannot make */
  opt.width = 0;
  ck_assert_int_eq(wham_draw_torque(&run, &opt, in_tmp("a.png")), WHAM_ERR_INVALID_ARG);
  ck_assert_int_ne(access(in_tmp("a.png"), F_OK), 0);
  drop_tmpdir();
}
END_TEST

int main(void) {
  Suite *s = suite_create("draw");
  TCase *tc = tcase_create("draw");
  tcase_set_timeout(tc, 120);
  tcase_add_test(tc, view_fits_the_box);
  tcase_add_test(tc, palette_one_colour_per_mode);
  tcase_add_test(tc, scene_png_puts_bodies_where_the_view_says);
  tcase_add_test(tc, path_order_follows_depth);
  tcase_add_test(tc, subgoals_png);
  tcase_add_test(tc, network_svg);
  tcase_add_test(tc, paper_sized_network);
  tcase_add_test(tc, network_survives_broken_parents);
  tcase_add_test(tc, torque_png);
  tcase_add_test(tc, angle_png);
  tcase_add_test(tc, frames_and_motion_sheet);
  tcase_add_test(tc, vector_formats_by_extension);
  tcase_add_test(tc, pictures_are_deterministic);
  tcase_add_test(tc, everything_into_a_directory);
  tcase_add_test(tc, empty_run_says_no_data);
  tcase_add_test(tc, bad_arguments);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
