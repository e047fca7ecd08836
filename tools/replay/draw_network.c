/* draw_network.c: network.svg, the subgoal network of Phase 1 as a tree.
 *
 * Layout: a node's row is its depth below its root (X_init); leaves take
 * consecutive columns in depth-first order and a parent sits midway between
 * its first and last child, so subtrees never cross. Parents that are
 * missing or form a cycle make a node a root of its own. Drawn with cairo's
 * SVG surface, so the picture is vector and its text searchable. */
#include "draw_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double DX = 40.0, DY = 66.0, R = 13.0, MARGIN = 40.0, TITLE_H = 52.0,
                    LEGEND_H = 64.0;
static const wham_draw_rgb PATH_FILL = {1.00, 0.90, 0.45};

typedef struct net {
  int n;
  int *parent;    /* index of the parent, -1 for a root */
  int *first;     /* children of i: child[first[i] .. first[i+1]) */
  int *child;
  int *depth;
  double *col;    /* column (x in units of DX) */
  int max_depth;
  int leaves;
  double x0;      /* left of column 0 [px or pt], centres the tree on the page */
} net;

static void net_free(net *g) {
  free(g->parent);
  free(g->first);
  free(g->child);
  free(g->depth);
  free(g->col);
}

static int cmp_pair(const void *a, const void *b) {
  const int *x = a, *y = b;
  return x[0] != y[0] ? (x[0] < y[0] ? -1 : 1) : (x[1] < y[1] ? -1 : x[1] > y[1]);
}

/* Parent indices through a sorted (id, index) table: O(n log n). */
static bool net_parents(const wham_draw_run *run, net *g) {
  int n = g->n;
  int *tab = malloc(sizeof(int) * 2 * (size_t)n);
  if (!tab) return false;
  for (int i = 0; i < n; i++) {
    tab[2 * i] = run->subgoals[i].id;
    tab[2 * i + 1] = i;
  }
  qsort(tab, (size_t)n, 2 * sizeof(int), cmp_pair);
  for (int i = 0; i < n; i++) {
    int pid = run->subgoals[i].parent, lo = 0, hi = n - 1, found = -1;
    while (pid >= 0 && lo <= hi) {
      int mid = (lo + hi) / 2;
      if (tab[2 * mid] < pid)
        lo = mid + 1;
      else if (tab[2 * mid] > pid)
        hi = mid - 1;
      else {
        found = tab[2 * mid + 1]; /* first of equal ids: any will do */
        break;
      }
    }
    g->parent[i] = found == i ? -1 : found;
  }
  free(tab);
  /* break cycles: walk up at most n steps; a node that does not reach a root is one */
  for (int i = 0; i < n; i++) {
    int k = i, steps = 0;
    while (k >= 0 && steps <= n) {
      k = g->parent[k];
      steps++;
    }
    if (k >= 0) g->parent[i] = -1;
  }
  return true;
}

static bool net_build(const wham_draw_run *run, net *g) {
  memset(g, 0, sizeof *g);
  int n = g->n = run->n_subgoals;
  g->parent = malloc(sizeof(int) * (size_t)n);
  g->first = calloc((size_t)n + 1, sizeof(int));
  g->child = malloc(sizeof(int) * (size_t)n);
  g->depth = malloc(sizeof(int) * (size_t)n);
  g->col = malloc(sizeof(double) * (size_t)n);
  if (!g->parent || !g->first || !g->child || !g->depth || !g->col || !net_parents(run, g)) {
    net_free(g);
    return false;
  }
  for (int i = 0; i < n; i++)
    if (g->parent[i] >= 0) g->first[g->parent[i] + 1]++;
  for (int i = 0; i < n; i++) g->first[i + 1] += g->first[i];
  int *fill = g->depth; /* scratch for the fill pointers, overwritten below */
  for (int i = 0; i < n; i++) fill[i] = g->first[i];
  for (int i = 0; i < n; i++)
    if (g->parent[i] >= 0) g->child[fill[g->parent[i]]++] = i;
  /* depth-first from each root, explicit stack of (node, next child) */
  int *stack = malloc(sizeof(int) * 2 * (size_t)n);
  if (!stack) {
    net_free(g);
    return false;
  }
  g->leaves = 0;
  g->max_depth = 0;
  for (int r = 0; r < n; r++) {
    if (g->parent[r] >= 0) continue;
    int sp = 0;
    stack[0] = r;
    stack[1] = g->first[r];
    g->depth[r] = 0;
    sp = 1;
    while (sp > 0) {
      int v = stack[2 * (sp - 1)], *next = &stack[2 * (sp - 1) + 1];
      if (*next < g->first[v + 1]) {
        int c = g->child[(*next)++];
        g->depth[c] = g->depth[v] + 1;
        if (g->depth[c] > g->max_depth) g->max_depth = g->depth[c];
        stack[2 * sp] = c;
        stack[2 * sp + 1] = g->first[c];
        sp++;
      } else {
        if (g->first[v + 1] == g->first[v])
          g->col[v] = g->leaves++;
        else
          g->col[v] = 0.5 * (g->col[g->child[g->first[v]]] + g->col[g->child[g->first[v + 1] - 1]]);
        sp--;
      }
    }
  }
  free(stack);
  return true;
}

static void node_xy(const net *g, int i, double *x, double *y) {
  *x = g->x0 + DX * g->col[i] + 0.5 * DX;
  *y = TITLE_H + MARGIN * 0.5 + DY * g->depth[i] + R;
}

static void node_shape(cairo_t *cr, char kind, double x, double y, double r) {
  cairo_new_path(cr);
  if (kind == 'Y')
    cairo_rectangle(cr, x - r, y - r, 2 * r, 2 * r);
  else
    cairo_arc(cr, x, y, r, 0, 2 * WHAM_PI);
}

static void edge_style(cairo_t *cr, int kind, bool path) {
  wham_draw_rgb c = wham_draw_mode_color(kind == WHAM_DRAW_EDGE_CAGING ? WHAM_DRAW_CAGING
                                                                       : WHAM_DRAW_QUASI_STATIC);
  wd_set_rgba(cr, c, path ? 1.0 : 0.75);
  cairo_set_line_width(cr, path ? 4.5 : 1.6);
  if (kind == WHAM_DRAW_EDGE_CAGING) {
    double d[2] = {7, 4};
    cairo_set_dash(cr, d, 2, 0);
  } else {
    cairo_set_dash(cr, NULL, 0, 0);
  }
}

static void legend(cairo_t *cr, double x, double y) {
  double fs = 13;
  node_shape(cr, 'X', x + 10, y, 9);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
  wd_text(cr, x + 26, y, fs, false, 0, 0.5, "X: four contacts");
  x += 150;
  node_shape(cr, 'Y', x + 10, y, 9);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_stroke(cr);
  wd_text(cr, x + 26, y, fs, false, 0, 0.5, "Y: five contacts");
  x += 150;
  node_shape(cr, 'X', x + 10, y, 9);
  wd_set_rgb(cr, PATH_FILL);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 3);
  cairo_stroke(cr);
  wd_text(cr, x + 26, y, fs, false, 0, 0.5, "on the path");
  x += 130;
  edge_style(cr, WHAM_DRAW_EDGE_QUASI_STATIC, false);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + 34, y);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  wd_text(cr, x + 40, y, fs, false, 0, 0.5, "quasi-static");
  x += 140;
  edge_style(cr, WHAM_DRAW_EDGE_CAGING, false);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + 34, y);
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  wd_text(cr, x + 40, y, fs, false, 0, 0.5, "caging");
}

/* The network's page size [px or pt]; builds the layout when n > 0. */
static bool network_layout(const wham_draw_run *run, net *g, double *W, double *H) {
  int n = run->subgoals ? run->n_subgoals : 0;
  memset(g, 0, sizeof *g);
  if (n > 0 && !net_build(run, g)) return false;
  *W = n > 0 ? 2 * MARGIN + DX * (g->leaves > 0 ? g->leaves : 1) : 700;
  if (*W < 760) *W = 760;
  g->x0 = 0.5 * (*W - DX * g->leaves);
  *H = n > 0 ? TITLE_H + MARGIN + DY * g->max_depth + 2 * R + LEGEND_H : 320;
  return true;
}

/* Paint the network on any surface of size W x H. */
static void network_paint(cairo_t *cr, const wham_draw_run *run, const wham_draw_options *opt,
                          const net *gp, double W, double H) {
  const net g = *gp;
  int n = run->subgoals ? run->n_subgoals : 0;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  char title[160], what[96];
  int on = 0;
  for (int i = 0; i < n; i++) on += run->subgoals[i].on_path;
  snprintf(what, sizeof what, "subgoal network, %d subgoals, %d on the path", n, on);
  wd_title(run, opt, what, title, sizeof title);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
  wd_text(cr, 0.5 * W, 0.5 * TITLE_H, 20, true, 0.5, 0.5, title);
  if (n <= 0) {
    wd_no_data(cr, 20, TITLE_H, W - 40, H - TITLE_H - 20, "no data: no subgoals");
    return;
  }
  const wham_draw_subgoal *s = run->subgoals;
  /* edges first, off-path below path, then nodes on top */
  for (int pass = 0; pass < 2; pass++) {
    for (int i = 0; i < n; i++) {
      int p = g.parent[i];
      if (p < 0) continue;
      bool on_path = s[i].on_path && s[p].on_path;
      if (on_path != (pass == 1)) continue;
      double x0, y0, x1, y1;
      node_xy(&g, p, &x0, &y0);
      node_xy(&g, i, &x1, &y1);
      edge_style(cr, s[i].edge, on_path);
      double ym = 0.5 * (y0 + y1);
      cairo_move_to(cr, x0, y0 + R);
      cairo_curve_to(cr, x0, ym, x1, ym, x1, y1 - R);
      cairo_stroke(cr);
    }
  }
  cairo_set_dash(cr, NULL, 0, 0);
  int first_path = -1, last_path = -1;
  for (int i = 0; i < n; i++) {
    double x, y;
    node_xy(&g, i, &x, &y);
    node_shape(cr, s[i].kind, x, y, s[i].kind == 'Y' ? R * 0.9 : R);
    if (s[i].on_path) {
      wd_set_rgb(cr, PATH_FILL);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 3.0);
      if (first_path < 0 || g.depth[i] < g.depth[first_path]) first_path = i;
      if (last_path < 0 || g.depth[i] > g.depth[last_path]) last_path = i;
    } else {
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
      cairo_set_line_width(cr, 1.5);
    }
    cairo_stroke(cr);
    char buf[16];
    snprintf(buf, sizeof buf, "%d", s[i].id);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.12);
    wd_text(cr, x, y, s[i].id >= 100 ? 8.5 : 11, s[i].on_path, 0.5, 0.5, buf);
  }
  if (first_path >= 0) {
    double x, y;
    node_xy(&g, first_path, &x, &y);
    wd_text(cr, x + R + 4, y - R, 13, true, 0, 0.5, "X_init");
  }
  if (last_path >= 0 && last_path != first_path) {
    double x, y;
    node_xy(&g, last_path, &x, &y);
    wd_text(cr, x - R - 4, y + R, 13, true, 1.0, 0.5, "X_goal");
  }
  legend(cr, MARGIN * 0.5, H - LEGEND_H * 0.5);
}

wham_status wham_draw_network(const wham_draw_run *run, const wham_draw_options *opt,
                              const char *path) {
  if (!run || !opt || !path || !*path) return WHAM_ERR_INVALID_ARG;
  net g;
  double W, H;
  if (!network_layout(run, &g, &W, &H)) return WHAM_ERR_NO_MEMORY;
  wd_page page;
  wham_status st = wd_page_open_as(&page, path, wham_draw_format_of(path, WHAM_DRAW_SVG),
                                   ceil(W), ceil(H));
  if (st != WHAM_OK) {
    net_free(&g);
    return st;
  }
  network_paint(page.cr, run, opt, &g, W, H);
  net_free(&g);
  return wd_page_close(&page);
}

void wham_draw_network_size(const wham_draw_run *run, int *width, int *height) {
  net g;
  double W = 760, H = 320;
  if (run && network_layout(run, &g, &W, &H)) net_free(&g);
  *width = (int)ceil(W);
  *height = (int)ceil(H);
}
