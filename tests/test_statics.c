/* Statics: forward kinematics against finite differences of the contact
 * constraints, equilibrium residuals from an independent force balance,
 * closed form against NLopt against a test-local vertex enumeration of the
 * linear programs, singular configurations, mirror symmetry, mu = 0,
 * robust ranges on interior friction grids, continuity along a motion.
 *
 * Everything geometric is local to this file: an object polygon resting on
 * a palm edge (the line y = 0) with two one-joint links touching it, either
 * with the link's tip on an object edge or with an object vertex on the
 * link's side. Contact points, normals and the matrices G_n, G_t, J_n, J_t
 * are built here from that closed-form geometry; nothing is shared with the
 * library but the problem struct that carries the matrices in. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wham/geom.h"
#include "wham/scene.h"
#include "wham/statics.h"

/* ---- test-local geometry --------------------------------------------- */

enum { B_PALM = 0, B_LEFT = 1, B_RIGHT = 2 };
enum { K_PALM_VERTEX, K_LINK_SIDE, K_LINK_TIP };

typedef struct tfeat {
  int kind;  /* K_PALM_VERTEX: object vertex `feat` on the palm line y = 0;
                K_LINK_SIDE: object vertex `feat` on the side of link `finger`;
                K_LINK_TIP: tip of link `finger` on object edge `feat` */
  int finger;
  int feat;
} tfeat;

typedef struct tgeo {
  int nv;
  wham_vec2 v[8];      /* object polygon about its centroid, CCW */
  double mass;         /* object [kg] */
  double g;            /* in-plane gravity [m/s^2] */
  wham_vec2 joint[2];  /* joint axes */
  double len[2];       /* tip distance along the link */
  double half[2];      /* half thickness: the side touched is at this offset */
  int side[2];         /* +1: the object is on the +w side of the link */
  double lmass[2];     /* link masses */
  double lcom[2];      /* link centre of mass, distance along the link */
  int nc;
  tfeat c[6];
} tgeo;

/* configuration: x, y, phi, theta_left, theta_right */
typedef struct tconf { double q[5]; } tconf;

static wham_vec2 tv(double x, double y) { wham_vec2 r = {x, y}; return r; }
static wham_vec2 tsub(wham_vec2 a, wham_vec2 b) { return tv(a.x - b.x, a.y - b.y); }
static double tdot(wham_vec2 a, wham_vec2 b) { return a.x * b.x + a.y * b.y; }
static double tcross(wham_vec2 a, wham_vec2 b) { return a.x * b.y - a.y * b.x; }

static wham_vec2 obj_vertex(const tgeo *g, const tconf *c, int k) {
  double cp = cos(c->q[2]), sp = sin(c->q[2]);
  wham_vec2 v = g->v[k % g->nv];
  return tv(c->q[0] + cp * v.x - sp * v.y, c->q[1] + sp * v.x + cp * v.y);
}
static wham_vec2 link_u(const tconf *c, int f) { return tv(cos(c->q[3 + f]), sin(c->q[3 + f])); }
static wham_vec2 link_w(const tconf *c, int f) { return tv(-sin(c->q[3 + f]), cos(c->q[3 + f])); }
static wham_vec2 link_tip(const tgeo *g, const tconf *c, int f) {
  wham_vec2 u = link_u(c, f);
  return tv(g->joint[f].x + g->len[f] * u.x, g->joint[f].y + g->len[f] * u.y);
}
/* outward unit normal of object edge j (from vertex j to j+1) in the world */
static wham_vec2 edge_out(const tgeo *g, const tconf *c, int j) {
  wham_vec2 e = tsub(obj_vertex(g, c, j + 1), obj_vertex(g, c, j));
  double l = hypot(e.x, e.y);
  return tv(e.y / l, -e.x / l);
}

/* The gap of feature contact k at configuration c [m]. */
static double gap(const tgeo *g, const tconf *c, int k) {
  const tfeat *t = &g->c[k];
  switch (t->kind) {
  case K_PALM_VERTEX: return obj_vertex(g, c, t->feat).y;
  case K_LINK_SIDE: {
    wham_vec2 w = link_w(c, t->finger);
    wham_vec2 d = tsub(obj_vertex(g, c, t->feat), g->joint[t->finger]);
    return t->finger >= 0 ? g->side[t->finger] * tdot(d, w) - g->half[t->finger] : 0;
  }
  default: {
    wham_vec2 n = edge_out(g, c, t->feat);
    return tdot(tsub(link_tip(g, c, t->finger), obj_vertex(g, c, t->feat)), n);
  }
  }
}

/* One contact as the matrices see it: body, point, normal into the object. */
typedef struct tcon { int body; wham_vec2 r, n; } tcon;

typedef struct tsys {
  int nc;
  tcon c[8];
  wham_vec2 centroid;
  double mass, g;
  wham_vec2 joint[2];
  wham_vec2 lcom[2];   /* world */
  double lmass[2];
} tsys;

static tsys system_at(const tgeo *g, const tconf *c) {
  tsys s;
  memset(&s, 0, sizeof s);
  s.nc = g->nc;
  s.centroid = tv(c->q[0], c->q[1]);
  s.mass = g->mass;
  s.g = g->g;
  for (int f = 0; f < 2; f++) {
    wham_vec2 u = link_u(c, f);
    s.joint[f] = g->joint[f];
    s.lcom[f] = tv(g->joint[f].x + g->lcom[f] * u.x, g->joint[f].y + g->lcom[f] * u.y);
    s.lmass[f] = g->lmass[f];
  }
  for (int k = 0; k < g->nc; k++) {
    const tfeat *t = &g->c[k];
    tcon *o = &s.c[k];
    switch (t->kind) {
    case K_PALM_VERTEX:
      o->body = B_PALM;
      o->r = obj_vertex(g, c, t->feat);
      o->n = tv(0, 1);
      break;
    case K_LINK_SIDE: {
      wham_vec2 w = link_w(c, t->finger);
      o->body = t->finger == WHAM_LEFT ? B_LEFT : B_RIGHT;
      o->r = obj_vertex(g, c, t->feat);
      o->n = tv(g->side[t->finger] * w.x, g->side[t->finger] * w.y);
      break;
    }
    default: {
      wham_vec2 n = edge_out(g, c, t->feat);
      o->body = t->finger == WHAM_LEFT ? B_LEFT : B_RIGHT;
      o->r = link_tip(g, c, t->finger);
      o->n = tv(-n.x, -n.y);
      break;
    }
    }
  }
  return s;
}

/* The matrices of eqs. (1)-(2) from points and normals, written out here. */
static void build_problem(const tsys *s, int vel, double tau_limit, double f_min,
                          wham_statics_problem *p) {
  int n = s->nc;
  double Gn[3 * 8], Gt[3 * 8], Jn[2 * 8], Jt[2 * 8];
  for (int i = 0; i < n; i++) {
    wham_vec2 r = s->c[i].r, nn = s->c[i].n, t = tv(-nn.y, nn.x);
    wham_vec2 rc = tsub(r, s->centroid);
    Gn[0 * n + i] = nn.x;
    Gn[1 * n + i] = nn.y;
    Gn[2 * n + i] = tcross(rc, nn);
    Gt[0 * n + i] = t.x;
    Gt[1 * n + i] = t.y;
    Gt[2 * n + i] = tcross(rc, t);
    for (int f = 0; f < 2; f++) {
      int on = s->c[i].body == (f == WHAM_LEFT ? B_LEFT : B_RIGHT);
      wham_vec2 rp = tsub(r, s->joint[f]);
      Jn[i * 2 + f] = on ? tcross(rp, nn) : 0.0;
      Jt[i * 2 + f] = on ? tcross(rp, t) : 0.0;
    }
  }
  double gO[3] = {0.0, -s->mass * s->g, 0.0};
  double gh[2];
  for (int f = 0; f < 2; f++) gh[f] = s->lmass[f] * s->g * (s->lcom[f].x - s->joint[f].x);
  ck_assert_int_eq(wham_statics_problem_init(p, n, Gn, Gt, Jn, Jt, gO, gh, vel, tau_limit, f_min),
                   WHAM_OK);
}

/* Force and moment balance of the object and of the torque finger, summed
 * directly from the contact forces f_i (n_i - mu_i xi_i t_i) at the points. */
static double balance_residual(const tsys *s, int torque_finger, const double *mu, const int *xi,
                               const double *f, double tau) {
  double Fx = 0.0, Fy = -s->mass * s->g, Mz = 0.0;
  wham_vec2 pT = s->joint[torque_finger];
  wham_vec2 gl = tv(0.0, -s->lmass[torque_finger] * s->g);
  double Mf = tau + tcross(tsub(s->lcom[torque_finger], pT), gl);
  int body_T = torque_finger == WHAM_LEFT ? B_LEFT : B_RIGHT;
  for (int i = 0; i < s->nc; i++) {
    wham_vec2 nn = s->c[i].n, t = tv(-nn.y, nn.x);
    double k = mu[i] * xi[i];
    wham_vec2 F = tv(f[i] * (nn.x - k * t.x), f[i] * (nn.y - k * t.y));
    Fx += F.x;
    Fy += F.y;
    Mz += tcross(tsub(s->c[i].r, s->centroid), F);
    if (s->c[i].body == body_T) Mf += tcross(tsub(s->c[i].r, pT), tv(-F.x, -F.y));
  }
  double w = fabs(Fx);
  if (fabs(Fy) > w) w = fabs(Fy);
  if (fabs(Mz) > w) w = fabs(Mz);
  if (fabs(Mf) > w) w = fabs(Mf);
  return w;
}

/* Solve A cos(th) + B sin(th) + C = 0 for the root nearest `guess`. */
static int solve_angle(double A, double B, double C, double guess, double *th) {
  double R = hypot(A, B);
  if (R <= 0.0 || fabs(C) > R) return 0;
  double psi = atan2(B, A), a = acos(-C / R);
  double t1 = psi + a, t2 = psi - a;
  double d1 = fabs(wham_wrap_angle(t1 - guess)), d2 = fabs(wham_wrap_angle(t2 - guess));
  *th = guess + wham_wrap_angle((d1 < d2 ? t1 : t2) - guess);
  return 1;
}

/* Place finger f so that its feature contact k closes (gap = 0), near guess. */
static int place_finger(const tgeo *g, tconf *c, int k, double guess) {
  const tfeat *t = &g->c[k];
  int f = t->finger;
  double A, B, C;
  if (t->kind == K_LINK_SIDE) {
    wham_vec2 d = tsub(obj_vertex(g, c, t->feat), g->joint[f]);
    A = g->side[f] * d.y;
    B = -g->side[f] * d.x;
    C = -g->half[f];
  } else {
    wham_vec2 n = edge_out(g, c, t->feat);
    A = g->len[f] * n.x;
    B = g->len[f] * n.y;
    C = tdot(tsub(g->joint[f], obj_vertex(g, c, t->feat)), n);
  }
  return solve_angle(A, B, C, guess, &c->q[3 + f]);
}

static void box_polygon(tgeo *g, double a, double b) {
  g->nv = 4;
  g->v[0] = tv(-a, -b);
  g->v[1] = tv(a, -b);
  g->v[2] = tv(a, b);
  g->v[3] = tv(-a, b);
}

/* regular hexagon of circumradius R with a flat bottom edge 0-1 */
static void hexagon_polygon(tgeo *g, double R) {
  g->nv = 6;
  for (int i = 0; i < 6; i++) {
    double a = WHAM_PI * (-2.0 / 3.0 + i / 3.0);
    g->v[i] = tv(R * cos(a), R * sin(a));
  }
}

/* A named case: object shape, contact types and the configuration. */
typedef struct tcase {
  const char *name;
  int hexagon;        /* 0 box, 1 hexagon */
  double size_a, size_b;
  double x0;          /* object centroid x */
  int left_kind, right_kind;  /* K_LINK_TIP or K_LINK_SIDE */
  int vel;            /* velocity-controlled finger */
  double jx, jy;      /* joints at (-jx, jy) and (jx, jy) */
  double len;
} tcase;

static const tcase CASES[] = {
  {"box-tip-tip-left", 0, 0.035, 0.025, 0.004, K_LINK_TIP, K_LINK_TIP, WHAM_LEFT, 0.10, 0.0, 0.09},
  {"box-tip-tip-right", 0, 0.035, 0.025, -0.006, K_LINK_TIP, K_LINK_TIP, WHAM_RIGHT, 0.10, 0.0, 0.09},
  {"box-side-tip-left", 0, 0.030, 0.030, 0.002, K_LINK_SIDE, K_LINK_TIP, WHAM_LEFT, 0.10, 0.005, 0.15},
  {"box-tip-side-right", 0, 0.040, 0.020, 0.0, K_LINK_TIP, K_LINK_SIDE, WHAM_RIGHT, 0.11, -0.005, 0.15},
  {"hexagon-tip-tip-left", 1, 0.04, 0.0, 0.003, K_LINK_TIP, K_LINK_TIP, WHAM_LEFT, 0.10, 0.0, 0.09},
  {"hexagon-side-side-right", 1, 0.04, 0.0, -0.002, K_LINK_SIDE, K_LINK_SIDE, WHAM_RIGHT, 0.10, 0.0, 0.15},
};
#define NCASES ((int)(sizeof CASES / sizeof CASES[0]))

/* Build the geometry and configuration of a case; 0 when a finger cannot reach. */
static int make_case(const tcase *k, tgeo *g, tconf *c) {
  memset(g, 0, sizeof *g);
  memset(c, 0, sizeof *c);
  if (k->hexagon) hexagon_polygon(g, k->size_a);
  else box_polygon(g, k->size_a, k->size_b);
  g->mass = 0.353;
  g->g = 9.81 * cos(15.0 * WHAM_PI / 180.0);
  g->joint[WHAM_LEFT] = tv(-k->jx, k->jy);
  g->joint[WHAM_RIGHT] = tv(k->jx, k->jy);
  for (int f = 0; f < 2; f++) {
    g->len[f] = k->len;
    g->half[f] = 0.006;
    g->lmass[f] = 0.12;
    g->lcom[f] = 0.075;
  }
  g->side[WHAM_LEFT] = -1;  /* the object lies below-right of the left link */
  g->side[WHAM_RIGHT] = 1;  /* and below-left of the right link */
  /* resting on bottom edge 0-1 */
  c->q[0] = k->x0;
  c->q[1] = -g->v[0].y;
  c->q[2] = 0.0;
  g->nc = 4;
  g->c[0] = (tfeat){K_PALM_VERTEX, -1, 0};
  g->c[1] = (tfeat){K_PALM_VERTEX, -1, 1};
  int top_left = k->hexagon ? 4 : 3, top_right = 2;
  int left_edge = k->hexagon ? 4 : 3, right_edge = 1;
  g->c[2] = k->left_kind == K_LINK_TIP ? (tfeat){K_LINK_TIP, WHAM_LEFT, left_edge}
                                       : (tfeat){K_LINK_SIDE, WHAM_LEFT, top_left};
  g->c[3] = k->right_kind == K_LINK_TIP ? (tfeat){K_LINK_TIP, WHAM_RIGHT, right_edge}
                                        : (tfeat){K_LINK_SIDE, WHAM_RIGHT, top_right};
  return place_finger(g, c, 2, 1.0) && place_finger(g, c, 3, WHAM_PI - 1.0);
}

/* A random configuration of the same family. */
static double urand(double a, double b) { return a + (b - a) * (rand() / (double)RAND_MAX); }

static void random_case(tcase *k) {
  k->name = "random";
  k->hexagon = rand() % 2;
  k->size_a = k->hexagon ? urand(0.025, 0.05) : urand(0.02, 0.05);
  k->size_b = urand(0.015, 0.04);
  k->x0 = urand(-0.015, 0.015);
  k->left_kind = rand() % 2 ? K_LINK_TIP : K_LINK_SIDE;
  k->right_kind = rand() % 2 ? K_LINK_TIP : K_LINK_SIDE;
  k->vel = rand() % 2;
  k->jx = urand(0.085, 0.12);
  k->jy = urand(-0.01, 0.01);
  k->len = k->left_kind == K_LINK_TIP && k->right_kind == K_LINK_TIP ? urand(0.08, 0.12) : 0.15;
}

/* ---- test-local reference for the torque range ------------------------ */

/* Gaussian elimination with partial pivoting; 0 when singular. */
static int gauss(int n, double *A, double *b) {
  for (int k = 0; k < n; k++) {
    int p = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(A[i * n + k]) > fabs(A[p * n + k])) p = i;
    if (fabs(A[p * n + k]) < 1e-13) return 0;
    if (p != k) {
      for (int j = 0; j < n; j++) {
        double t = A[k * n + j];
        A[k * n + j] = A[p * n + j];
        A[p * n + j] = t;
      }
      double t = b[k];
      b[k] = b[p];
      b[p] = t;
    }
    for (int i = k + 1; i < n; i++) {
      double m = A[i * n + k] / A[k * n + k];
      for (int j = k; j < n; j++) A[i * n + j] -= m * A[k * n + j];
      b[i] -= m * b[k];
    }
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = b[i];
    for (int j = i + 1; j < n; j++) s -= A[i * n + j] * b[j];
    b[i] = s / A[i * n + i];
  }
  return 1;
}

/* The range of eq. (7) by enumerating the vertices of the polyhedron in
 * (f, tau): every choice of n - 3 active constraints among f_i = f_min and
 * tau = +-limit, written with the balance of the object and the finger
 * straight from points and normals. Returns 1 and [lo, hi] when nonempty. */
static int reference_range(const tsys *s, int T, const double *mu, const int *xi, double f_min,
                           double limit, double *lo, double *hi) {
  int n = s->nc, N = n + 1, nact = N - 4, ncons = n + 2;
  double rows[4][9], rhs[4];
  int body_T = T == WHAM_LEFT ? B_LEFT : B_RIGHT;
  wham_vec2 pT = s->joint[T];
  for (int i = 0; i < n; i++) {
    wham_vec2 nn = s->c[i].n, t = tv(-nn.y, nn.x);
    double k = mu[i] * xi[i];
    wham_vec2 F = tv(nn.x - k * t.x, nn.y - k * t.y);
    rows[0][i] = F.x;
    rows[1][i] = F.y;
    rows[2][i] = tcross(tsub(s->c[i].r, s->centroid), F);
    /* finger: tau + (c - p) x g_l - sum (r - p) x F f = 0 */
    rows[3][i] = s->c[i].body == body_T ? -tcross(tsub(s->c[i].r, pT), F) : 0.0;
  }
  rows[0][n] = rows[1][n] = rows[2][n] = 0.0;
  rows[3][n] = 1.0;
  rhs[0] = 0.0;
  rhs[1] = s->mass * s->g;
  rhs[2] = 0.0;
  rhs[3] = -tcross(tsub(s->lcom[T], pT), tv(0.0, -s->lmass[T] * s->g));
  int found = 0;
  int idx[4] = {0, 0, 0, 0};
  /* enumerate subsets of size nact of ncons constraints (nact <= 2 here) */
  int total = 1;
  for (int k = 0; k < nact; k++) total *= ncons;
  for (int code = 0; code < total; code++) {
    int c = code, ok = 1;
    for (int k = 0; k < nact; k++) {
      idx[k] = c % ncons;
      c /= ncons;
      if (k > 0 && idx[k] <= idx[k - 1]) ok = 0;
    }
    if (!ok) continue;
    double A[81], b[9];
    for (int r = 0; r < 4; r++) {
      for (int j = 0; j < N; j++) A[r * N + j] = rows[r][j];
      b[r] = rhs[r];
    }
    for (int k = 0; k < nact; k++) {
      for (int j = 0; j < N; j++) A[(4 + k) * N + j] = 0.0;
      if (idx[k] < n) {
        A[(4 + k) * N + idx[k]] = 1.0;
        b[4 + k] = f_min;
      } else {
        A[(4 + k) * N + n] = 1.0;
        b[4 + k] = idx[k] == n ? -limit : limit;
      }
    }
    if (!gauss(N, A, b)) continue;
    double tol = 1e-12 * (1.0 + limit);
    int feas = fabs(b[n]) <= limit + tol;
    for (int i = 0; i < n; i++)
      if (b[i] < f_min - 1e-12) feas = 0;
    if (!feas) continue;
    if (!found || b[n] < *lo) *lo = b[n];
    if (!found || b[n] > *hi) *hi = b[n];
    found = 1;
  }
  return found;
}

/* det of the 4 x 4 balance matrix of the object and the torque finger,
 * with columns (n_i - mu_i xi_i t_i, moment, finger moment) */
static double equilibrium_det(const tsys *s, int T, const double *mu, const int *xi) {
  double A[16];
  int body_T = T == WHAM_LEFT ? B_LEFT : B_RIGHT;
  for (int i = 0; i < 4; i++) {
    wham_vec2 nn = s->c[i].n, t = tv(-nn.y, nn.x);
    double k = mu[i] * xi[i];
    wham_vec2 F = tv(nn.x - k * t.x, nn.y - k * t.y);
    A[0 * 4 + i] = F.x;
    A[1 * 4 + i] = F.y;
    A[2 * 4 + i] = tcross(tsub(s->c[i].r, s->centroid), F);
    A[3 * 4 + i] = s->c[i].body == body_T ? tcross(tsub(s->c[i].r, s->joint[T]), F) : 0.0;
  }
  double det = 1.0;
  for (int k = 0; k < 4; k++) {
    int p = k;
    for (int i = k + 1; i < 4; i++)
      if (fabs(A[i * 4 + k]) > fabs(A[p * 4 + k])) p = i;
    if (A[p * 4 + k] == 0.0) return 0.0;
    if (p != k) {
      det = -det;
      for (int j = 0; j < 4; j++) {
        double t = A[k * 4 + j];
        A[k * 4 + j] = A[p * 4 + j];
        A[p * 4 + j] = t;
      }
    }
    det *= A[k * 4 + k];
    for (int i = k + 1; i < 4; i++) {
      double m = A[i * 4 + k] / A[k * 4 + k];
      for (int j = k; j < 4; j++) A[i * 4 + j] -= m * A[k * 4 + j];
    }
  }
  return det;
}

/* ---- helpers ----------------------------------------------------------- */

static void problem_of_case(const tcase *k, tgeo *g, tconf *c, tsys *s, wham_statics_problem *p,
                            wham_statics_fk_result *fk) {
  ck_assert_msg(make_case(k, g, c), "%s: a finger cannot reach the object", k->name);
  *s = system_at(g, c);
  build_problem(s, k->vel, 7.0, 0.001, p);
  ck_assert_int_eq(wham_statics_fk(p, 1.0, NULL, fk), WHAM_OK);
  for (int i = 0; i < p->n; i++) p->xi[i] = fk->xi[i];
}

static double rel_err(double a, double b, double scale) { return fabs(a - b) / scale; }

/* Newton on the four gap equations for (x, y, phi, theta_T) with theta_V fixed. */
static void close_contacts(const tgeo *g, tconf *c, int vel) {
  int T = 1 - vel, var[4] = {0, 1, 2, 3 + T};
  for (int it = 0; it < 30; it++) {
    double r[4], J[16], worst = 0.0;
    for (int i = 0; i < 4; i++) {
      r[i] = gap(g, c, i);
      if (fabs(r[i]) > worst) worst = fabs(r[i]);
    }
    if (worst < 1e-16) return;
    for (int j = 0; j < 4; j++) {
      tconf cp = *c, cm = *c;
      double h = 1e-7;
      cp.q[var[j]] += h;
      cm.q[var[j]] -= h;
      for (int i = 0; i < 4; i++) J[i * 4 + j] = (gap(g, &cp, i) - gap(g, &cm, i)) / (2 * h);
    }
    for (int i = 0; i < 4; i++) r[i] = -r[i];
    ck_assert(gauss(4, J, r));
    for (int j = 0; j < 4; j++) c->q[var[j]] += r[j];
  }
  for (int i = 0; i < 4; i++) ck_assert_double_le(fabs(gap(g, c, i)), 1e-14);
}

/* ---- forward kinematics ------------------------------------------------ */

START_TEST(fk_matches_finite_differences) {
  const tcase *k = &CASES[_i];
  tgeo g;
  tconf c0;
  tsys s;
  wham_statics_problem p;
  wham_statics_fk_result fk;
  problem_of_case(k, &g, &c0, &s, &p, &fk);
  int V = k->vel, T = 1 - V;
  double h = 1e-5;
  tconf cp = c0, cm = c0;
  cp.q[3 + V] += h;
  cm.q[3 + V] -= h;
  close_contacts(&g, &cp, V);
  close_contacts(&g, &cm, V);
  double d[4], a[4] = {fk.object_velocity[0], fk.object_velocity[1], fk.object_velocity[2],
                       fk.torque_finger_velocity};
  int var[4] = {0, 1, 2, 3 + T};
  double scale = 0.0;
  for (int j = 0; j < 4; j++) {
    d[j] = (cp.q[var[j]] - cm.q[var[j]]) / (2 * h);
    scale += d[j] * d[j];
  }
  scale = sqrt(scale);
  ck_assert_double_gt(scale, 1e-3);
  double worst = 0.0;
  for (int j = 0; j < 4; j++) {
    ck_assert_msg(rel_err(a[j], d[j], scale) < 1e-6, "%s: component %d fk %.12g fd %.12g",
                  k->name, j, a[j], d[j]);
    worst = fmax(worst, rel_err(a[j], d[j], scale));
  }
  fprintf(stderr, "%s: FK vs finite differences, relative error %.2g\n", k->name, worst);
  ck_assert_double_eq(fk.joint_velocity[V], 1.0);
  ck_assert_double_eq(fk.joint_velocity[T], fk.torque_finger_velocity);
}
END_TEST

/* v_t is the velocity of the object's material point at the contact minus
 * that of the body's, along t: check it from rigid-body kinematics. */
START_TEST(fk_sliding_velocity_from_rigid_motion) {
  const tcase *k = &CASES[_i];
  tgeo g;
  tconf c0;
  tsys s;
  wham_statics_problem p;
  wham_statics_fk_result fk;
  problem_of_case(k, &g, &c0, &s, &p, &fk);
  const double *xd = fk.object_velocity;
  for (int i = 0; i < s.nc; i++) {
    wham_vec2 r = s.c[i].r, t = tv(-s.c[i].n.y, s.c[i].n.x), rc = tsub(r, s.centroid);
    wham_vec2 vo = tv(xd[0] - xd[2] * rc.y, xd[1] + xd[2] * rc.x), vb = tv(0, 0);
    if (s.c[i].body != B_PALM) {
      int f = s.c[i].body == B_LEFT ? WHAM_LEFT : WHAM_RIGHT;
      wham_vec2 rp = tsub(r, s.joint[f]);
      double w = fk.joint_velocity[f];
      vb = tv(-w * rp.y, w * rp.x);
    }
    double vt = tdot(tsub(vo, vb), t);
    ck_assert_double_eq_tol(fk.sliding_velocity[i], vt, 1e-12);
    /* also: the normal velocity vanishes (the contacts stay closed) */
    ck_assert_double_eq_tol(tdot(tsub(vo, vb), s.c[i].n), 0.0, 1e-12);
    ck_assert_int_eq(fk.xi[i], vt > 0 ? 1 : -1);
  }
  ck_assert_double_gt(fk.rcond, 1e-10);
}
END_TEST

START_TEST(fk_rolling_band) {
  tgeo g;
  tconf c0;
  tsys s;
  wham_statics_problem p;
  wham_statics_fk_result fk;
  problem_of_case(&CASES[0], &g, &c0, &s, &p, &fk);
  /* bend G_t's column of contact 0 so that its sliding velocity becomes
   * `target`, then see how the band classifies it */
  const double targets[] = {0.0, 1e-13, -1e-13, 1e-6, -1e-6};
  const int expect[] = {0, 0, 0, 1, -1};
  double x2 = 0.0;
  for (int r = 0; r < 3; r++) x2 += fk.object_velocity[r] * fk.object_velocity[r];
  for (int k = 0; k < 5; k++) {
    wham_statics_problem q = p;
    double dv = targets[k] - fk.sliding_velocity[0];
    for (int r = 0; r < 3; r++) q.Gt[r * 4 + 0] += dv * fk.object_velocity[r] / x2;
    wham_statics_fk_result out;
    ck_assert_int_eq(wham_statics_fk(&q, 1.0, NULL, &out), WHAM_OK);
    ck_assert_double_eq_tol(out.sliding_velocity[0], targets[k], 1e-15);
    ck_assert_int_eq(out.xi[0], expect[k]);
    for (int i = 1; i < 4; i++) ck_assert_int_eq(out.xi[i], fk.xi[i]);
  }
}
END_TEST

/* Singular configurations, built from points and normals directly. */
static tsys crafted(int which) {
  tsys s;
  memset(&s, 0, sizeof s);
  s.nc = 4;
  s.centroid = tv(0.0, 0.03);
  s.mass = 0.3;
  s.g = 9.5;
  s.joint[0] = tv(-0.1, 0.0);
  s.joint[1] = tv(0.1, 0.0);
  s.lcom[0] = tv(-0.06, 0.06);
  s.lcom[1] = tv(0.06, 0.06);
  s.lmass[0] = s.lmass[1] = 0.1;
  s.c[0] = (tcon){B_PALM, {-0.03, 0.0}, {0, 1}};
  s.c[1] = (tcon){B_PALM, {0.03, 0.0}, {0, 1}};
  wham_vec2 nl = wham_normalize(tv(0.8, -0.3)), nr = wham_normalize(tv(-0.7, -0.4));
  s.c[2] = (tcon){B_LEFT, {-0.035, 0.04}, nl};
  s.c[3] = (tcon){B_RIGHT, {0.035, 0.045}, nr};
  switch (which) {
  case 1: /* right normal through the right joint: J_nR = 0 */
    s.c[3].n = wham_normalize(tsub(s.c[3].r, s.joint[1]));
    break;
  case 2: /* left normal through the left joint: J_nL = 0 */
    s.c[2].n = wham_normalize(tsub(s.c[2].r, s.joint[0]));
    break;
  case 3: /* every normal vertical: nothing holds the object sideways */
    s.c[2].n = tv(0, -1);
    s.c[3].n = tv(0, -1);
    break;
  default: break;
  }
  return s;
}

START_TEST(fk_singular_reported) {
  wham_statics_problem p;
  wham_statics_fk_result fk;
  tsys s = crafted(0);
  build_problem(&s, WHAM_LEFT, 7.0, 0.001, &p);
  ck_assert_int_eq(wham_statics_fk(&p, 0.5, NULL, &fk), WHAM_OK);
  /* torque finger right with J_nT = 0: the square matrix is singular */
  s = crafted(1);
  build_problem(&s, WHAM_LEFT, 7.0, 0.001, &p);
  ck_assert_int_eq(wham_statics_fk(&p, 0.5, NULL, &fk), WHAM_ERR_SINGULAR);
  ck_assert_double_lt(fk.rcond, 1e-10);
  /* the same with the roles swapped: J_nV = 0, velocity finger drives nothing */
  build_problem(&s, WHAM_RIGHT, 7.0, 0.001, &p);
  ck_assert_int_eq(wham_statics_fk(&p, 0.5, NULL, &fk), WHAM_ERR_SINGULAR);
  s = crafted(2);
  build_problem(&s, WHAM_LEFT, 7.0, 0.001, &p);
  ck_assert_int_eq(wham_statics_fk(&p, 0.5, NULL, &fk), WHAM_ERR_SINGULAR);
  s = crafted(3);
  build_problem(&s, WHAM_LEFT, 7.0, 0.001, &p);
  ck_assert_int_eq(wham_statics_fk(&p, 0.5, NULL, &fk), WHAM_ERR_SINGULAR);
  /* the closed form reports a singular equilibrium matrix, AUTO falls back to NLopt */
  double mu[4] = {0, 0, 0, 0};
  wham_statics_range_report rr;
  ck_assert_int_eq(wham_statics_torque_range(&p, mu, WHAM_STATICS_CLOSED_FORM, NULL, &rr),
                   WHAM_ERR_SINGULAR);
  ck_assert_int_eq(wham_statics_torque_range(&p, mu, WHAM_STATICS_AUTO, NULL, &rr), WHAM_OK);
  ck_assert_int_eq(rr.method, WHAM_STATICS_NLOPT);
}
END_TEST

START_TEST(bad_arguments) {
  wham_statics_problem p;
  double G[12] = {0}, J[8] = {0}, gO[3] = {0, -1, 0}, gh[2] = {0, 0};
  ck_assert_int_eq(wham_statics_problem_init(&p, 0, G, G, J, J, gO, gh, 0, 7, 1e-3),
                   WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_statics_problem_init(&p, 4, G, G, J, J, gO, gh, 2, 7, 1e-3),
                   WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_statics_problem_init(&p, 4, G, G, J, J, gO, gh, 0, -1, 1e-3),
                   WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_statics_problem_init(&p, 4, G, G, J, J, gO, gh, 0, 7, 0.0),
                   WHAM_ERR_INVALID_ARG);
  G[5] = NAN;
  ck_assert_int_eq(wham_statics_problem_init(&p, 4, G, G, J, J, gO, gh, 0, 7, 1e-3),
                   WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_statics_problem_init(NULL, 4, G, G, J, J, gO, gh, 0, 7, 1e-3),
                   WHAM_ERR_INVALID_ARG);
  tsys s = crafted(0);
  build_problem(&s, WHAM_LEFT, 7.0, 0.001, &p);
  wham_statics_fk_result fk;
  ck_assert_int_eq(wham_statics_fk(&p, NAN, NULL, &fk), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_statics_fk(&p, 1.0, NULL, NULL), WHAM_ERR_INVALID_ARG);
  double mu[4] = {0.1, -0.1, 0.1, 0.1};
  wham_statics_range_report rr;
  ck_assert_int_eq(wham_statics_torque_range(&p, mu, WHAM_STATICS_AUTO, NULL, &rr),
                   WHAM_ERR_INVALID_ARG);
  wham_statics_bounds_report br;
  ck_assert_int_eq(wham_statics_friction_ranges(&p, 0.2, 0.1, WHAM_STATICS_AUTO, true, NULL, &br),
                   WHAM_ERR_INVALID_ARG);
  wham_statics_problem five = p;
  five.n = 5;
  ck_assert_int_eq(wham_statics_fk(&five, 1.0, NULL, &fk), WHAM_ERR_INVALID_ARG);
  double mu5[5] = {0};
  ck_assert_int_eq(wham_statics_torque_range(&five, mu5, WHAM_STATICS_CLOSED_FORM, NULL, &rr),
                   WHAM_ERR_INVALID_ARG);
  p.xi[0] = 3;
  ck_assert_int_eq(wham_statics_fk(&p, 1.0, NULL, &fk), WHAM_ERR_INVALID_ARG);
}
END_TEST

/* The velocity finger's torque of equilibrium forces is the torque that the
 * same forces balance when that finger is the torque-controlled one: the
 * residual of the problem with the roles swapped (a different code path)
 * vanishes there and is 1 N m off by 1 N m. */
START_TEST(velocity_torque_is_the_swapped_balance) {
  for (int which = 0; which < 2; which++) {
    tsys s = crafted(which);
    wham_statics_problem pl, pr;
    build_problem(&s, WHAM_LEFT, 7.0, 0.001, &pl);
    build_problem(&s, WHAM_RIGHT, 7.0, 0.001, &pr);
    static const int xis[4] = {1, -1, 0, 1};
    for (int i = 0; i < 4; i++) pl.xi[i] = pr.xi[i] = xis[i];
    double mu[4] = {0.1, 0.05, 0.0, 0.08};
    wham_statics_forces_report fr;
    ck_assert_int_eq(wham_statics_forces(&pl, mu, 0.8, WHAM_STATICS_CLOSED_FORM, NULL, &fr), WHAM_OK);
    ck_assert_double_lt(fr.residual, 1e-9);
    double tv = wham_statics_velocity_torque(&pl, mu, fr.f);
    ck_assert(isfinite(tv));
    ck_assert_double_lt(wham_statics_residual(&pr, mu, fr.f, tv), 1e-9);
    ck_assert_double_lt(fabs(wham_statics_residual(&pr, mu, fr.f, tv + 1.0) - 1.0), 1e-9);
  }
  wham_statics_problem p;
  tsys s = crafted(0);
  build_problem(&s, WHAM_LEFT, 7.0, 0.001, &p);
  double f[4] = {1, 1, 1, 1}, bad[4] = {0.1, -0.1, 0.1, 0.1};
  ck_assert(isnan(wham_statics_velocity_torque(&p, bad, f)));
  ck_assert(isnan(wham_statics_velocity_torque(NULL, bad, f)));
}
END_TEST

/* ---- torque ranges ----------------------------------------------------- */

static void check_range_forces(const tsys *s, const wham_statics_problem *p, const double *mu,
                               const wham_statics_range_report *rr) {
  if (rr->range.empty) return;
  int T = wham_statics_torque_finger(p);
  ck_assert_double_lt(balance_residual(s, T, mu, p->xi, rr->f_lo, rr->range.lo), 1e-9);
  ck_assert_double_lt(balance_residual(s, T, mu, p->xi, rr->f_hi, rr->range.hi), 1e-9);
  for (int i = 0; i < p->n; i++) {
    ck_assert_double_ge(rr->f_lo[i], p->f_min - 1e-9);
    ck_assert_double_ge(rr->f_hi[i], p->f_min - 1e-9);
  }
  ck_assert_double_le(rr->range.lo, rr->range.hi);
  ck_assert_double_ge(rr->range.lo, -p->tau_limit);
  ck_assert_double_le(rr->range.hi, p->tau_limit);
}

static int same_range(wham_torque_range a, wham_torque_range b, double rel) {
  if (a.empty || b.empty) return a.empty == b.empty;
  double sc = fmax(1.0, fmax(fabs(a.lo), fabs(a.hi)));
  return fabs(a.lo - b.lo) <= rel * sc && fabs(a.hi - b.hi) <= rel * sc;
}

START_TEST(closed_form_nlopt_reference_agree) {
  srand(20240611);
  int nonempty = 0, total = 0;
  double worst = 0.0, res_closed = 0.0, res_nlopt = 0.0;
  while (total < 1000) {
    tcase k;
    random_case(&k);
    tgeo g;
    tconf c;
    if (!make_case(&k, &g, &c)) continue;
    tsys s = system_at(&g, &c);
    wham_statics_problem p;
    double limit = urand(1.0, 8.0);
    build_problem(&s, k.vel, limit, 0.001, &p);
    wham_statics_fk_result fk;
    if (wham_statics_fk(&p, rand() % 2 ? 0.5 : -0.5, NULL, &fk) != WHAM_OK) continue;
    for (int i = 0; i < 4; i++) p.xi[i] = fk.xi[i];
    double mu[4];
    for (int i = 0; i < 4; i++) mu[i] = urand(0.0, 0.4);
    wham_statics_range_report rc, rn;
    ck_assert_int_eq(wham_statics_torque_range(&p, mu, WHAM_STATICS_CLOSED_FORM, NULL, &rc),
                     WHAM_OK);
    ck_assert_int_eq(wham_statics_torque_range(&p, mu, WHAM_STATICS_NLOPT, NULL, &rn), WHAM_OK);
    wham_torque_range ref = {true, 0, 0};
    if (reference_range(&s, 1 - k.vel, mu, p.xi, p.f_min, limit, &ref.lo, &ref.hi))
      ref.empty = false;
    total++;
    /* a range narrower than 1e-7 N m is at the edge of existing; the
     * methods may then disagree on whether it is empty */
    if (!ref.empty && ref.hi - ref.lo < 1e-7) continue;
    ck_assert_msg(same_range(rc.range, ref, 1e-10), "closed form [%g %g]%d vs reference [%g %g]%d",
                  rc.range.lo, rc.range.hi, rc.range.empty, ref.lo, ref.hi, ref.empty);
    ck_assert_msg(same_range(rn.range, rc.range, 1e-8), "nlopt [%.12g %.12g]%d vs closed [%.12g %.12g]%d",
                  rn.range.lo, rn.range.hi, rn.range.empty, rc.range.lo, rc.range.hi,
                  rc.range.empty);
    check_range_forces(&s, &p, mu, &rc);
    check_range_forces(&s, &p, mu, &rn);
    if (!rc.range.empty) {
      nonempty++;
      int T = 1 - k.vel;
      res_closed = fmax(res_closed, fmax(balance_residual(&s, T, mu, p.xi, rc.f_lo, rc.range.lo),
                                         balance_residual(&s, T, mu, p.xi, rc.f_hi, rc.range.hi)));
      if (!rn.range.empty)
        res_nlopt = fmax(res_nlopt, fmax(balance_residual(&s, T, mu, p.xi, rn.f_lo, rn.range.lo),
                                         balance_residual(&s, T, mu, p.xi, rn.f_hi, rn.range.hi)));
      double sc = fmax(1.0, fmax(fabs(rc.range.lo), fabs(rc.range.hi)));
      worst = fmax(worst, fmax(fabs(rn.range.lo - rc.range.lo), fabs(rn.range.hi - rc.range.hi)) / sc);
    }
  }
  fprintf(stderr, "closed form vs NLopt: %d of %d ranges nonempty, largest relative difference %.3g\n",
          nonempty, total, worst);
  fprintf(stderr, "largest balance residual of the end forces: closed form %.2g, NLopt %.2g (N, N m)\n",
          res_closed, res_nlopt);
  ck_assert_int_gt(nonempty, total / 4);
  ck_assert_double_lt(worst, 1e-8);
}
END_TEST

/* Other contact counts through NLopt, checked against the vertex
 * enumeration: 3 (one palm vertex dropped: the range is at most a point),
 * 5 and 6 (extra support points along the bottom edge, an edge-edge palm
 * contact written as more than two points). */
static const int OTHER_N[] = {3, 5, 6};

/* contacts of the four-contact case rearranged to n; xi carried along */
static void reshape_contacts(tsys *s, const int *xi4, int n, int *xi) {
  tcon c[8];
  int x[8];
  memcpy(c, s->c, sizeof c);
  for (int i = 0; i < 4; i++) x[i] = xi4[i];
  if (n == 3) {
    s->c[0] = c[0], s->c[1] = c[2], s->c[2] = c[3];
    xi[0] = x[0], xi[1] = x[2], xi[2] = x[3];
  } else {
    for (int i = 0; i < 4; i++) xi[i] = x[i];
    for (int e = 0; e < n - 4; e++) {
      double w = (e + 1.0) / (n - 3.0);
      s->c[4 + e] = (tcon){B_PALM, {(1 - w) * c[0].r.x + w * c[1].r.x, 0.0}, {0, 1}};
      xi[4 + e] = x[0];
    }
  }
  s->nc = n;
}

START_TEST(nlopt_other_contact_counts) {
  const int n = OTHER_N[_i];
  srand(99 + n);
  int nonempty = 0, total = 0, nlopt3_ok = 0;
  double worst = 0.0;
  while (total < 100) {
    tcase k;
    random_case(&k);
    tgeo g;
    tconf c;
    if (!make_case(&k, &g, &c)) continue;
    tsys s = system_at(&g, &c);
    wham_statics_problem p4;
    build_problem(&s, k.vel, 7.0, 0.001, &p4);
    wham_statics_fk_result fk;
    if (wham_statics_fk(&p4, 0.5, NULL, &fk) != WHAM_OK) continue;
    int xi[8];
    reshape_contacts(&s, fk.xi, n, xi);
    wham_statics_problem p;
    build_problem(&s, k.vel, 7.0, 0.001, &p);
    for (int i = 0; i < n; i++) p.xi[i] = xi[i];
    double mu[8];
    for (int i = 0; i < n; i++) mu[i] = urand(0.0, 0.3);
    wham_statics_range_report rn;
    wham_statics_method meth = n == 3 ? WHAM_STATICS_CLOSED_FORM : WHAM_STATICS_NLOPT;
    ck_assert_int_eq(wham_statics_torque_range(&p, mu, WHAM_STATICS_AUTO, NULL, &rn), WHAM_OK);
    ck_assert_int_eq(rn.method, meth);
    wham_torque_range ref = {true, 0, 0};
    if (reference_range(&s, 1 - k.vel, mu, p.xi, p.f_min, 7.0, &ref.lo, &ref.hi)) ref.empty = false;
    total++;
    if (n > 3 && !ref.empty && ref.hi - ref.lo < 1e-7) continue;
    ck_assert_msg(same_range(rn.range, ref, 1e-8), "n %d: nlopt [%.12g %.12g]%d vs reference [%.12g %.12g]%d",
                  n, rn.range.lo, rn.range.hi, rn.range.empty, ref.lo, ref.hi, ref.empty);
    check_range_forces(&s, &p, mu, &rn);
    if (n == 3) {
      /* NLopt on the square system: the right answer or a status, never a wrong range */
      wham_statics_range_report r3;
      wham_status st3 = wham_statics_torque_range(&p, mu, WHAM_STATICS_NLOPT, NULL, &r3);
      if (st3 == WHAM_OK) {
        ck_assert_msg(same_range(r3.range, ref, 1e-8), "n 3: nlopt [%.12g %.12g]%d vs reference [%.12g %.12g]%d",
                      r3.range.lo, r3.range.hi, r3.range.empty, ref.lo, ref.hi, ref.empty);
        nlopt3_ok++;
      }
    }
    if (rn.range.empty) continue;
    nonempty++;
    double sc = fmax(1.0, fmax(fabs(ref.lo), fabs(ref.hi)));
    worst = fmax(worst, fmax(fabs(rn.range.lo - ref.lo), fabs(rn.range.hi - ref.hi)) / sc);
    /* the smallest-norm compressive forces inside the range */
    wham_statics_forces_report fr;
    double tau = 0.5 * (rn.range.lo + rn.range.hi);
    ck_assert_int_eq(wham_statics_forces(&p, mu, tau, WHAM_STATICS_AUTO, NULL, &fr), WHAM_OK);
    ck_assert_int_eq(fr.method, n < 4 ? WHAM_STATICS_CLOSED_FORM : WHAM_STATICS_NLOPT);
    ck_assert(fr.compressive);
    ck_assert_double_lt(balance_residual(&s, 1 - k.vel, mu, p.xi, fr.f, tau), 1e-9);
  }
  fprintf(stderr, "n = %d: AUTO vs vertex enumeration: %d of %d nonempty, largest relative difference %.3g\n",
          n, nonempty, total, worst);
  if (n == 3) fprintf(stderr, "n = 3: NLopt concluded on %d of %d (the others: a status)\n", nlopt3_ok, total);
  ck_assert_int_gt(nonempty, n == 3 ? 0 : total / 4);
}
END_TEST

/* For n != 4 the corner intersection is reported as not proven; look for
 * interior coefficients where it fails, and check what the report says. */
START_TEST(robust_corners_five_contacts) {
  srand(7);
  int total = 0, nonempty = 0, violations = 0, grid = 0;
  while (total < 20) {
    tcase k;
    random_case(&k);
    tgeo g;
    tconf c;
    if (!make_case(&k, &g, &c)) continue;
    tsys s = system_at(&g, &c);
    wham_statics_problem p4;
    build_problem(&s, k.vel, 7.0, 0.001, &p4);
    wham_statics_fk_result fk;
    if (wham_statics_fk(&p4, 0.5, NULL, &fk) != WHAM_OK) continue;
    int xi[8];
    reshape_contacts(&s, fk.xi, 5, xi);
    wham_statics_problem p;
    build_problem(&s, k.vel, 7.0, 0.001, &p);
    for (int i = 0; i < 5; i++) p.xi[i] = xi[i];
    wham_statics_bounds_report br;
    ck_assert_int_eq(wham_statics_friction_ranges(&p, 0.0, 0.2, WHAM_STATICS_AUTO, true, NULL, &br),
                     WHAM_OK);
    ck_assert(!br.robust_exact);
    ck_assert_int_eq(br.corners, 32);
    total++;
    if (br.robust.empty) continue;
    nonempty++;
    ck_assert_double_ge(br.robust.lo, br.intersection.lo - 1e-12);
    ck_assert_double_le(br.robust.hi, br.intersection.hi + 1e-12);
    for (int code = 0; code < 243; code++) {
      double mu[5];
      for (int i = 0, cc = code; i < 5; i++, cc /= 3) mu[i] = 0.2 * (cc % 3) / 2.0;
      wham_statics_range_report rr;
      ck_assert_int_eq(wham_statics_torque_range(&p, mu, WHAM_STATICS_AUTO, NULL, &rr), WHAM_OK);
      grid++;
      if (rr.range.empty || rr.range.lo > br.robust.lo + 1e-8 || rr.range.hi < br.robust.hi - 1e-8)
        violations++;
    }
  }
  fprintf(stderr, "n = 5 corner intersection: %d of %d nonempty, %d of %d grid points outside it\n",
          nonempty, total, violations, grid);
  ck_assert_int_gt(nonempty, 0);
}
END_TEST

START_TEST(forces_at_torque) {
  const tcase *k = &CASES[_i];
  tgeo g;
  tconf c;
  tsys s;
  wham_statics_problem p;
  wham_statics_fk_result fk;
  problem_of_case(k, &g, &c, &s, &p, &fk);
  double mu[4] = {0.05, 0.1, 0.02, 0.08};
  wham_statics_range_report rr;
  ck_assert_int_eq(wham_statics_torque_range(&p, mu, WHAM_STATICS_AUTO, NULL, &rr), WHAM_OK);
  ck_assert_msg(!rr.range.empty, "%s: empty range", k->name);
  check_range_forces(&s, &p, mu, &rr);
  for (int j = 0; j <= 4; j++) {
    double tau = rr.range.lo + (rr.range.hi - rr.range.lo) * j / 4.0;
    wham_statics_forces_report fr;
    for (int m = 0; m < 2; m++) {
      wham_statics_method meth = m ? WHAM_STATICS_NLOPT : WHAM_STATICS_CLOSED_FORM;
      ck_assert_int_eq(wham_statics_forces(&p, mu, tau, meth, NULL, &fr), WHAM_OK);
      ck_assert_double_lt(balance_residual(&s, 1 - k->vel, mu, p.xi, fr.f, tau), 1e-9);
      ck_assert(fr.compressive);
      ck_assert_double_lt(fr.residual, 1e-9);
      ck_assert_double_ge(fr.min_force, p.f_min - 1e-9);
      ck_assert_double_eq_tol(fr.residual, wham_statics_residual(&p, mu, fr.f, tau), 1e-15);
    }
  }
  /* outside the range the unique forces are not all compressive */
  wham_statics_forces_report fr;
  if (rr.range.hi < p.tau_limit - 1e-3) {
    ck_assert_int_eq(wham_statics_forces(&p, mu, rr.range.hi + 1e-3, WHAM_STATICS_AUTO, NULL, &fr),
                     WHAM_OK);
    ck_assert(!fr.compressive);
  }
  if (rr.range.lo > -p.tau_limit + 1e-3) {
    ck_assert_int_eq(wham_statics_forces(&p, mu, rr.range.lo - 1e-3, WHAM_STATICS_AUTO, NULL, &fr),
                     WHAM_OK);
    ck_assert(!fr.compressive);
  }
}
END_TEST

/* Mirror every point and normal in x and swap the fingers: the object
 * velocity mirrors, sliding velocities change sign, torques change sign. */
static tsys mirror(const tsys *s) {
  tsys m = *s;
  m.centroid.x = -s->centroid.x;
  for (int f = 0; f < 2; f++) {
    m.joint[1 - f] = tv(-s->joint[f].x, s->joint[f].y);
    m.lcom[1 - f] = tv(-s->lcom[f].x, s->lcom[f].y);
    m.lmass[1 - f] = s->lmass[f];
  }
  for (int i = 0; i < s->nc; i++) {
    m.c[i].r.x = -s->c[i].r.x;
    m.c[i].n.x = -s->c[i].n.x;
    m.c[i].body = s->c[i].body == B_LEFT ? B_RIGHT : (s->c[i].body == B_RIGHT ? B_LEFT : B_PALM);
  }
  return m;
}

START_TEST(mirror_symmetry) {
  const tcase *k = &CASES[_i];
  tgeo g;
  tconf c;
  tsys s;
  wham_statics_problem p, q;
  wham_statics_fk_result fk, fm;
  problem_of_case(k, &g, &c, &s, &p, &fk);
  tsys m = mirror(&s);
  build_problem(&m, 1 - k->vel, 7.0, 0.001, &q);
  ck_assert_int_eq(wham_statics_fk(&q, -1.0, NULL, &fm), WHAM_OK);
  ck_assert_double_eq_tol(fm.object_velocity[0], -fk.object_velocity[0], 1e-12);
  ck_assert_double_eq_tol(fm.object_velocity[1], fk.object_velocity[1], 1e-12);
  ck_assert_double_eq_tol(fm.object_velocity[2], -fk.object_velocity[2], 1e-12);
  ck_assert_double_eq_tol(fm.torque_finger_velocity, -fk.torque_finger_velocity, 1e-12);
  for (int i = 0; i < 4; i++) {
    ck_assert_double_eq_tol(fm.sliding_velocity[i], -fk.sliding_velocity[i], 1e-12);
    ck_assert_int_eq(fm.xi[i], -fk.xi[i]);
    q.xi[i] = fm.xi[i];
  }
  wham_statics_bounds_report a, b;
  for (int meth = WHAM_STATICS_CLOSED_FORM; meth <= WHAM_STATICS_NLOPT; meth++) {
    ck_assert_int_eq(wham_statics_friction_ranges(&p, 0.0, 0.1, meth, true, NULL, &a), WHAM_OK);
    ck_assert_int_eq(wham_statics_friction_ranges(&q, 0.0, 0.1, meth, true, NULL, &b), WHAM_OK);
    const wham_torque_range *ra[4] = {&a.mu_min, &a.mu_max, &a.intersection, &a.robust};
    const wham_torque_range *rb[4] = {&b.mu_min, &b.mu_max, &b.intersection, &b.robust};
    for (int j = 0; j < 4; j++) {
      ck_assert_int_eq(ra[j]->empty, rb[j]->empty);
      if (ra[j]->empty) continue;
      ck_assert_double_eq_tol(rb[j]->lo, -ra[j]->hi, 1e-9);
      ck_assert_double_eq_tol(rb[j]->hi, -ra[j]->lo, 1e-9);
    }
    ck_assert_int_eq(a.intersection_wider, b.intersection_wider);
  }
}
END_TEST

/* mu = 0: the friction terms vanish exactly, whatever xi, G_t and J_t say. */
START_TEST(mu_zero_is_frictionless) {
  const tcase *k = &CASES[_i];
  tgeo g;
  tconf c;
  tsys s;
  wham_statics_problem p;
  wham_statics_fk_result fk;
  problem_of_case(k, &g, &c, &s, &p, &fk);
  double mu[4] = {0, 0, 0, 0};
  for (int m = WHAM_STATICS_CLOSED_FORM; m <= WHAM_STATICS_NLOPT; m++) {
    wham_statics_range_report base, other;
    ck_assert_int_eq(wham_statics_torque_range(&p, mu, m, NULL, &base), WHAM_OK);
    check_range_forces(&s, &p, mu, &base);
    wham_statics_problem q = p;
    for (int i = 0; i < 4; i++) q.xi[i] = -p.xi[i];
    for (int i = 0; i < 12; i++) q.Gt[i] = 1e3 * (i + 1);
    for (int i = 0; i < 8; i++) q.Jt[i] = -7e2 * (i + 3);
    ck_assert_int_eq(wham_statics_torque_range(&q, mu, m, NULL, &other), WHAM_OK);
    ck_assert_int_eq(base.range.empty, other.range.empty);
    ck_assert(base.range.lo == other.range.lo && base.range.hi == other.range.hi);
    for (int i = 0; i < 4; i++) ck_assert(base.f_lo[i] == other.f_lo[i]);
    /* and the frictionless balance written here holds with xi = 0 */
    int zero[4] = {0, 0, 0, 0};
    if (!base.range.empty)
      ck_assert_double_lt(balance_residual(&s, 1 - k->vel, mu, zero, base.f_lo, base.range.lo), 1e-9);
  }
}
END_TEST

/* The robust range holds at every per-contact coefficient of an interior
 * grid, it is the intersection of the corner ranges, and it lies inside the
 * paper's two-endpoint intersection. */
START_TEST(robust_range_on_grid) {
  const tcase *k = &CASES[_i];
  tgeo g;
  tconf c;
  tsys s;
  wham_statics_problem p;
  wham_statics_fk_result fk;
  problem_of_case(k, &g, &c, &s, &p, &fk);
  const double lo_mu = 0.0, hi_mu = 0.3;
  wham_statics_bounds_report br;
  ck_assert_int_eq(wham_statics_friction_ranges(&p, lo_mu, hi_mu, WHAM_STATICS_AUTO, true, NULL, &br),
                   WHAM_OK);
  ck_assert(br.has_robust);
  ck_assert_int_eq(br.corners, 16);
  /* the same through NLopt at every corner */
  wham_statics_bounds_report bn;
  ck_assert_int_eq(wham_statics_friction_ranges(&p, lo_mu, hi_mu, WHAM_STATICS_NLOPT, true, NULL, &bn),
                   WHAM_OK);
  ck_assert_int_eq(bn.robust_exact, br.robust_exact);
  ck_assert_msg(same_range(bn.robust, br.robust, 1e-8), "%s: nlopt [%.12g %.12g]%d closed [%.12g %.12g]%d",
                k->name, bn.robust.lo, bn.robust.hi, bn.robust.empty, br.robust.lo, br.robust.hi,
                br.robust.empty);
  ck_assert(same_range(bn.intersection, br.intersection, 1e-8));
  ck_assert_int_eq(bn.intersection_wider, br.intersection_wider);
  ck_assert_double_lt(br.residual, 1e-9);
  wham_torque_range I = br.intersection, R = br.robust;
  if (!R.empty) {
    ck_assert(!I.empty);
    ck_assert_double_ge(R.lo, I.lo - 1e-12);
    ck_assert_double_le(R.hi, I.hi + 1e-12);
  }
  ck_assert(same_range(I, wham_torque_range_intersect(br.mu_min, br.mu_max), 0.0));
  /* grid: 5 values per contact, 625 combinations, plus random interior points */
  wham_torque_range all = {false, -p.tau_limit, p.tau_limit}, grid_all = all;
  int checked = 0;
  for (int code = 0; code < 625 + 200; code++) {
    double mu[4];
    int corner = 1;
    for (int i = 0, cc = code; i < 4; i++, cc /= 5) {
      if (code < 625) {
        mu[i] = lo_mu + (hi_mu - lo_mu) * (cc % 5) / 4.0;
        corner &= (cc % 5 == 0) || (cc % 5 == 4);
      } else {
        mu[i] = urand(lo_mu, hi_mu);
        corner = 0;
      }
    }
    wham_statics_range_report rr;
    ck_assert_int_eq(wham_statics_torque_range(&p, mu, WHAM_STATICS_AUTO, NULL, &rr), WHAM_OK);
    check_range_forces(&s, &p, mu, &rr);
    if (corner) all = wham_torque_range_intersect(all, rr.range);
    grid_all = wham_torque_range_intersect(grid_all, rr.range);
    if (br.robust_exact && !R.empty) {
      ck_assert_msg(!rr.range.empty, "%s: robust range but empty T(mu)", k->name);
      ck_assert_double_le(rr.range.lo, R.lo + 1e-10);
      ck_assert_double_ge(rr.range.hi, R.hi - 1e-10);
      /* and the forces at the robust ends are compressive at this mu */
      wham_statics_forces_report fr;
      ck_assert_int_eq(wham_statics_forces(&p, mu, R.lo, WHAM_STATICS_AUTO, NULL, &fr), WHAM_OK);
      ck_assert_double_ge(fr.min_force, p.f_min - 1e-9);
      checked++;
    }
  }
  if (br.robust_exact) ck_assert(same_range(all, R, 1e-12));
  /* the corner test of det M, redone here: exact iff one strict sign */
  int pos = 0, neg = 0;
  for (int corner = 0; corner < 16; corner++) {
    double mu[4];
    for (int i = 0; i < 4; i++) mu[i] = (corner >> i) & 1 ? hi_mu : lo_mu;
    double d = equilibrium_det(&s, 1 - k->vel, mu, p.xi);
    pos += d > 0;
    neg += d < 0;
  }
  ck_assert_int_eq(br.robust_exact, pos == 16 || neg == 16);
  if (!br.robust_exact) {
    /* M(mu) is singular inside the box: no torque holds at every grid point */
    ck_assert(R.empty);
    ck_assert_msg(grid_all.empty, "%s: grid intersection [%g %g]", k->name, grid_all.lo, grid_all.hi);
  }
  if (br.robust_exact && !R.empty) ck_assert_int_eq(checked, 825);
  if (!R.empty) ck_assert_int_eq(br.intersection_wider, !same_range(I, R, 1e-9));
}
END_TEST

/* Somewhere among random configurations the paper's intersection is wider
 * than the robust range; count how often, and check each such report. */
START_TEST(intersection_wider_found) {
  srand(4242);
  int wider = 0, robust_nonempty = 0, total = 0, det_change = 0, det_change_corners_nonempty = 0;
  while (total < 300) {
    tcase k;
    random_case(&k);
    tgeo g;
    tconf c;
    if (!make_case(&k, &g, &c)) continue;
    tsys s = system_at(&g, &c);
    wham_statics_problem p;
    build_problem(&s, k.vel, 7.0, 0.001, &p);
    wham_statics_fk_result fk;
    if (wham_statics_fk(&p, 0.5, NULL, &fk) != WHAM_OK) continue;
    for (int i = 0; i < 4; i++) p.xi[i] = fk.xi[i];
    wham_statics_bounds_report br;
    ck_assert_int_eq(wham_statics_friction_ranges(&p, 0.0, 0.3, WHAM_STATICS_AUTO, true, NULL, &br),
                     WHAM_OK);
    total++;
    robust_nonempty += !br.robust.empty;
    if (!br.robust_exact) {
      wham_torque_range acc = {false, -7, 7};
      for (int corner = 0; corner < 16; corner++) {
        double mu[4];
        for (int i = 0; i < 4; i++) mu[i] = (corner >> i) & 1 ? 0.3 : 0.0;
        wham_statics_range_report rr;
        ck_assert_int_eq(wham_statics_torque_range(&p, mu, WHAM_STATICS_AUTO, NULL, &rr), WHAM_OK);
        acc = wham_torque_range_intersect(acc, rr.range);
      }
      wham_torque_range g = acc;
      for (int code = 0; code < 6561 && !acc.empty; code++) {
        double mu[4];
        for (int i = 0, cc = code; i < 4; i++, cc /= 9) mu[i] = 0.3 * (cc % 9) / 8.0;
        wham_statics_range_report rr;
        ck_assert_int_eq(wham_statics_torque_range(&p, mu, WHAM_STATICS_AUTO, NULL, &rr), WHAM_OK);
        g = wham_torque_range_intersect(g, rr.range);
      }
      /* det M changes sign in the box: the library says empty; when the
       * corners alone would leave torques, a 9^4 grid must cut them down */
      ck_assert(br.robust.empty);
      det_change++;
      if (!acc.empty) {
        det_change_corners_nonempty++;
        ck_assert(g.empty || g.hi - g.lo < acc.hi - acc.lo);
      }
    }
    if (br.intersection_wider) {
      wider++;
      /* a torque in the intersection but outside the robust range fails at some corner */
      double tau = br.robust.empty ? 0.5 * (br.intersection.lo + br.intersection.hi)
                   : (br.intersection.lo < br.robust.lo - 1e-9 ? 0.5 * (br.intersection.lo + br.robust.lo)
                                                             : 0.5 * (br.intersection.hi + br.robust.hi));
      int fails = 0;
      for (int corner = 0; corner < 16; corner++) {
        double mu[4];
        for (int i = 0; i < 4; i++) mu[i] = (corner >> i) & 1 ? 0.3 : 0.0;
        wham_statics_forces_report fr;
        ck_assert_int_eq(wham_statics_forces(&p, mu, tau, WHAM_STATICS_AUTO, NULL, &fr), WHAM_OK);
        fails += !fr.compressive;
      }
      ck_assert_int_gt(fails, 0);
    }
  }
  fprintf(stderr, "intersection wider than robust in %d of %d configurations (%d robust nonempty)\n",
          wider, total, robust_nonempty);
  fprintf(stderr, "det M changes sign over [0, 0.3]^4 in %d of %d; corner intersection nonempty in %d of those\n",
          det_change, total, det_change_corners_nonempty);
  ck_assert_int_gt(robust_nonempty, 0);
}
END_TEST

/* Along a smooth motion (the object sliding along the palm, the fingers
 * following) the range ends are continuous: halving the step halves the
 * largest jump between samples. */
static double largest_jump(const tcase *k, int steps, double span) {
  double prev_lo = 0, prev_hi = 0, jump = 0.0;
  for (int j = 0; j <= steps; j++) {
    tcase kk = *k;
    kk.x0 = k->x0 + span * j / steps;
    tgeo g;
    tconf c;
    tsys s;
    wham_statics_problem p;
    wham_statics_fk_result fk;
    problem_of_case(&kk, &g, &c, &s, &p, &fk);
    wham_statics_bounds_report br;
    ck_assert_int_eq(wham_statics_friction_ranges(&p, 0.0, 0.1, WHAM_STATICS_AUTO, false, NULL, &br),
                     WHAM_OK);
    ck_assert_msg(!br.intersection.empty, "%s: empty at step %d", k->name, j);
    if (j > 0) {
      jump = fmax(jump, fabs(br.intersection.lo - prev_lo));
      jump = fmax(jump, fabs(br.intersection.hi - prev_hi));
    }
    prev_lo = br.intersection.lo;
    prev_hi = br.intersection.hi;
  }
  return jump;
}

START_TEST(range_continuous_along_motion) {
  const tcase *k = &CASES[_i];
  double j1 = largest_jump(k, 50, 0.004), j2 = largest_jump(k, 100, 0.004);
  ck_assert_double_gt(j1, 0.0);
  ck_assert_msg(j2 / j1 > 0.4 && j2 / j1 < 0.6, "%s: jumps %g then %g", k->name, j1, j2);
}
END_TEST

START_TEST(tau_static_and_transition) {
  wham_torque_range r = {false, 1.0, 4.0}, e = {true, 0, 0};
  double tau = 0;
  ck_assert_int_eq(wham_statics_tau_static(r, 2.0, &tau), WHAM_OK);
  ck_assert_double_eq(tau, 3.0);
  ck_assert_int_eq(wham_statics_tau_static(r, 5.0, &tau), WHAM_OK);
  ck_assert_double_eq(tau, 4.0);
  ck_assert_int_eq(wham_statics_tau_static(e, 2.0, &tau), WHAM_ERR_INFEASIBLE);
  ck_assert_int_eq(wham_statics_tau_static(r, NAN, &tau), WHAM_ERR_INVALID_ARG);
  wham_torque_range a = {false, -1.0, 2.0}, b = {false, 1.5, 3.0}, d = {false, 2.5, 3.0}, common;
  ck_assert(wham_statics_transition_possible(a, b, &common));
  ck_assert(!common.empty && common.lo == 1.5 && common.hi == 2.0);
  ck_assert(!wham_statics_transition_possible(a, d, &common));
  ck_assert(common.empty && common.lo == 0.0 && common.hi == 0.0);
  ck_assert(!wham_statics_transition_possible(a, e, NULL));
  /* one point in common is enough */
  wham_torque_range t = {false, 2.0, 2.0};
  ck_assert(wham_statics_transition_possible(a, t, NULL));

  /* a real transition: the velocity finger's tip on the box meets a
   * configuration of the other kind; tau_static lies in the range and the
   * forces there are compressive */
  tgeo g;
  tconf c;
  tsys s;
  wham_statics_problem p;
  wham_statics_fk_result fk;
  problem_of_case(&CASES[0], &g, &c, &s, &p, &fk);
  wham_statics_bounds_report br;
  ck_assert_int_eq(wham_statics_friction_ranges(&p, 0.0, 0.1, WHAM_STATICS_AUTO, false, NULL, &br),
                   WHAM_OK);
  ck_assert_int_eq(wham_statics_tau_static(br.intersection, 0.05, &tau), WHAM_OK);
  ck_assert_double_ge(tau, br.intersection.lo);
  ck_assert_double_le(tau, br.intersection.hi);
  for (int m = 0; m < 2; m++) {
    double mu[4];
    for (int i = 0; i < 4; i++) mu[i] = m ? 0.1 : 0.0;
    wham_statics_forces_report fr;
    ck_assert_int_eq(wham_statics_forces(&p, mu, tau, WHAM_STATICS_AUTO, NULL, &fr), WHAM_OK);
    ck_assert(fr.compressive);
  }
}
END_TEST

int main(void) {
  Suite *s = suite_create("statics");
  TCase *tk = tcase_create("kinematics");
  tcase_add_loop_test(tk, fk_matches_finite_differences, 0, NCASES);
  tcase_add_loop_test(tk, fk_sliding_velocity_from_rigid_motion, 0, NCASES);
  tcase_add_test(tk, fk_rolling_band);
  tcase_add_test(tk, fk_singular_reported);
  tcase_add_test(tk, bad_arguments);
  tcase_add_test(tk, velocity_torque_is_the_swapped_balance);
  suite_add_tcase(s, tk);
  TCase *tr = tcase_create("ranges");
  tcase_set_timeout(tr, 120);
  tcase_add_test(tr, closed_form_nlopt_reference_agree);
  tcase_add_loop_test(tr, nlopt_other_contact_counts, 0, 3);
  tcase_add_test(tr, robust_corners_five_contacts);
  tcase_add_loop_test(tr, forces_at_torque, 0, NCASES);
  tcase_add_loop_test(tr, mirror_symmetry, 0, NCASES);
  tcase_add_loop_test(tr, mu_zero_is_frictionless, 0, NCASES);
  tcase_add_loop_test(tr, robust_range_on_grid, 0, NCASES);
  tcase_add_test(tr, intersection_wider_found);
  tcase_add_loop_test(tr, range_continuous_along_motion, 0, NCASES);
  tcase_add_test(tr, tau_static_and_transition);
  suite_add_tcase(s, tr);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
