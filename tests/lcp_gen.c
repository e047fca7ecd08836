/* lcp_gen.c: Stewart-Trinkle frictional contact LCPs of planar boxes. */
#include "lcp_gen.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define H_STEP 1e-3
#define G_ACC 9.81

typedef struct body {
  double x, y, th, hx, hy, m, I;
  double v[3], f[3];
} body;

typedef struct contact {
  int a, b;        /* bodies; b = -1 for the fixed environment */
  double r[2], n[2];
  double mu, phi;
} contact;

static uint64_t next_u64(uint64_t *s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

static double uni(uint64_t *s, double lo, double hi) {
  return lo + (hi - lo) * (double)(next_u64(s) >> 11) * (1.0 / 9007199254740992.0);
}

typedef struct trip {
  int *i, *j;
  double *v;
  int k, cap;
} trip;

static int trip_add(trip *t, int i, int j, double v) {
  if (v == 0.0) return 0;
  if (t->k == t->cap) {
    int nc = 2 * t->cap + 64;
    int *ni = realloc(t->i, sizeof *ni * (size_t)nc);
    if (!ni) return -1;
    t->i = ni;
    int *nj = realloc(t->j, sizeof *nj * (size_t)nc);
    if (!nj) return -1;
    t->j = nj;
    double *nv = realloc(t->v, sizeof *nv * (size_t)nc);
    if (!nv) return -1;
    t->v = nv;
    t->cap = nc;
  }
  t->i[t->k] = i;
  t->j[t->k] = j;
  t->v[t->k++] = v;
  return 0;
}

/* Triplets to compressed columns, duplicates summed. */
static int to_csc(const trip *t, int n, lcpgen_problem *out) {
  out->Mp = calloc((size_t)n + 1, sizeof *out->Mp);
  out->Mi = malloc(sizeof *out->Mi * (size_t)(t->k + 1));
  out->Mx = malloc(sizeof *out->Mx * (size_t)(t->k + 1));
  int *fill = malloc(sizeof *fill * (size_t)(n + 1));
  int *last = malloc(sizeof *last * (size_t)(n + 1));
  if (!out->Mp || !out->Mi || !out->Mx || !fill || !last) {
    free(fill);
    free(last);
    return -1;
  }
  for (int k = 0; k < t->k; k++) out->Mp[t->j[k] + 1]++;
  for (int j = 0; j < n; j++) out->Mp[j + 1] += out->Mp[j];
  memcpy(fill, out->Mp, sizeof *fill * (size_t)n);
  for (int k = 0; k < t->k; k++) {
    int p = fill[t->j[k]]++;
    out->Mi[p] = t->i[k];
    out->Mx[p] = t->v[k];
  }
  for (int i = 0; i < n; i++) last[i] = -1;
  int w = 0;
  for (int j = 0; j < n; j++) {
    int start = w;
    for (int p = out->Mp[j]; p < out->Mp[j + 1]; p++) {
      int i = out->Mi[p];
      if (last[i] >= start) {
        out->Mx[last[i]] += out->Mx[p];
      } else {
        last[i] = w;
        out->Mi[w] = i;
        out->Mx[w++] = out->Mx[p];
      }
    }
    out->Mp[j] = start;
  }
  out->Mp[n] = w;
  out->nnz = w;
  free(fill);
  free(last);
  return 0;
}

static void jac(const body *B, const contact *c, int side, double jn[3], double jt[3]) {
  const body *b = &B[side > 0 ? c->a : c->b];
  double rx = c->r[0] - b->x, ry = c->r[1] - b->y;
  double nx = c->n[0], ny = c->n[1], tx = -ny, ty = nx;
  double s = side > 0 ? 1.0 : -1.0;
  jn[0] = s * nx;
  jn[1] = s * ny;
  jn[2] = s * (rx * ny - ry * nx);
  jt[0] = s * tx;
  jt[1] = s * ty;
  jt[2] = s * (rx * ty - ry * tx);
}

/* Assemble M and q from bodies and contacts. */
static int build(const body *B, int nb, const contact *C, int nc, lcpgen_problem *out) {
  memset(out, 0, sizeof *out);
  int n = 4 * nc;
  out->n = n;
  out->contacts = nc;
  out->bodies = nb;
  out->q = calloc((size_t)(n > 0 ? n : 1), sizeof *out->q);
  /* contacts of each body */
  int *cnt = calloc((size_t)nb + 1, sizeof *cnt);
  int *lst = malloc(sizeof *lst * (size_t)(2 * nc + 1));
  int *sgn = malloc(sizeof *sgn * (size_t)(2 * nc + 1));
  trip t = {0};
  int bad = !out->q || !cnt || !lst || !sgn;
  if (!bad) {
    for (int i = 0; i < nc; i++) {
      cnt[C[i].a + 1]++;
      if (C[i].b >= 0) cnt[C[i].b + 1]++;
    }
    for (int b = 0; b < nb; b++) cnt[b + 1] += cnt[b];
    int *fill = malloc(sizeof *fill * (size_t)(nb + 1));
    bad = !fill;
    if (!bad) {
      memcpy(fill, cnt, sizeof *fill * (size_t)nb);
      for (int i = 0; i < nc; i++) {
        lst[fill[C[i].a]] = i;
        sgn[fill[C[i].a]++] = 1;
        if (C[i].b >= 0) {
          lst[fill[C[i].b]] = i;
          sgn[fill[C[i].b]++] = -1;
        }
      }
      free(fill);
    }
  }
  for (int b = 0; b < nb && !bad; b++) {
    double mi[3] = {1.0 / B[b].m, 1.0 / B[b].m, 1.0 / B[b].I};
    double vf[3];
    for (int k = 0; k < 3; k++) vf[k] = B[b].v[k] + H_STEP * mi[k] * B[b].f[k];
    for (int s = cnt[b]; s < cnt[b + 1]; s++) {
      int i = lst[s];
      double jni[3], jti[3];
      jac(B, &C[i], sgn[s], jni, jti);
      out->q[i] += jni[0] * vf[0] + jni[1] * vf[1] + jni[2] * vf[2];
      double tq = jti[0] * vf[0] + jti[1] * vf[1] + jti[2] * vf[2];
      out->q[nc + 2 * i] += tq;
      out->q[nc + 2 * i + 1] -= tq;
      for (int u = cnt[b]; u < cnt[b + 1]; u++) {
        int j = lst[u];
        double jnj[3], jtj[3];
        jac(B, &C[j], sgn[u], jnj, jtj);
        double nn = 0, nt = 0, tn = 0, tt = 0;
        for (int k = 0; k < 3; k++) {
          nn += jni[k] * mi[k] * jnj[k];
          nt += jni[k] * mi[k] * jtj[k];
          tn += jti[k] * mi[k] * jnj[k];
          tt += jti[k] * mi[k] * jtj[k];
        }
        bad = bad || trip_add(&t, i, j, nn) || trip_add(&t, i, nc + 2 * j, nt) || trip_add(&t, i, nc + 2 * j + 1, -nt) ||
              trip_add(&t, nc + 2 * i, j, tn) || trip_add(&t, nc + 2 * i + 1, j, -tn) ||
              trip_add(&t, nc + 2 * i, nc + 2 * j, tt) || trip_add(&t, nc + 2 * i, nc + 2 * j + 1, -tt) ||
              trip_add(&t, nc + 2 * i + 1, nc + 2 * j, -tt) || trip_add(&t, nc + 2 * i + 1, nc + 2 * j + 1, tt);
      }
    }
  }
  for (int i = 0; i < nc && !bad; i++) {
    out->q[i] += C[i].phi / H_STEP;
    bad = trip_add(&t, nc + 2 * i, 3 * nc + i, 1.0) || trip_add(&t, nc + 2 * i + 1, 3 * nc + i, 1.0) ||
          trip_add(&t, 3 * nc + i, i, C[i].mu) || trip_add(&t, 3 * nc + i, nc + 2 * i, -1.0) ||
          trip_add(&t, 3 * nc + i, nc + 2 * i + 1, -1.0);
  }
  if (!bad) bad = to_csc(&t, n, out);
  free(cnt);
  free(lst);
  free(sgn);
  free(t.i);
  free(t.j);
  free(t.v);
  if (bad) {
    lcpgen_free(out);
    return -1;
  }
  return 0;
}

static void box_init(body *b, double x, double y, double hx, double hy, double m) {
  memset(b, 0, sizeof *b);
  b->x = x;
  b->y = y;
  b->hx = hx;
  b->hy = hy;
  b->m = m;
  b->I = m * (4 * hx * hx + 4 * hy * hy) / 12.0;
  b->f[1] = -m * G_ACC;
}

/* A contact on body a at its local point (lx, ly) with normal (world) n. */
static contact mk(const body *B, int a, int b, double lx, double ly, double nx, double ny, double mu, double phi) {
  contact c;
  const body *o = &B[a];
  double cs = cos(o->th), sn = sin(o->th);
  c.a = a;
  c.b = b;
  c.r[0] = o->x + cs * lx - sn * ly;
  c.r[1] = o->y + sn * lx + cs * ly;
  double L = hypot(nx, ny);
  c.n[0] = nx / L;
  c.n[1] = ny / L;
  c.mu = mu;
  c.phi = phi;
  return c;
}

/* The box and contacts of lcpgen_polygon. */
static void polygon_scene(uint64_t seed, int ncontacts, body *B, contact *C) {
  uint64_t s = seed * 2654435761u + 17;
  box_init(B, 0, 0, uni(&s, 0.02, 0.06), uni(&s, 0.02, 0.06), uni(&s, 0.1, 1.0));
  B->th = uni(&s, -0.3, 0.3);
  for (int k = 0; k < 2; k++) B->v[k] = uni(&s, -0.2, 0.2);
  B->v[2] = uni(&s, -2, 2);
  B->f[0] = uni(&s, -5, 5);
  B->f[1] += uni(&s, -5, 5);
  B->f[2] = uni(&s, -0.2, 0.2);
  double hx = B->hx, hy = B->hy;
  for (int i = 0; i < ncontacts; i++) {
    /* bottom, bottom, left, right, top: which face of the box, a point on it,
     * the face's inward normal tilted a little */
    int face = i < 2 ? 0 : (i == 2 ? 1 : (i == 3 ? 2 : 3));
    double u = uni(&s, -1, 1), tilt = uni(&s, -0.25, 0.25);
    double lx, ly, nx, ny;
    switch (face) {
      case 0: lx = u * hx; ly = -hy; nx = 0; ny = 1; break;
      case 1: lx = -hx; ly = u * hy; nx = 1; ny = 0; break;
      case 2: lx = hx; ly = u * hy; nx = -1; ny = 0; break;
      default: lx = u * hx; ly = hy; nx = 0; ny = -1; break;
    }
    double cs = cos(B->th + tilt), sn = sin(B->th + tilt);
    double phi = face == 0 ? uni(&s, -1e-4, 1e-4) : uni(&s, -2e-5, 2e-4);
    C[i] = mk(B, 0, -1, lx, ly, cs * nx - sn * ny, sn * nx + cs * ny, uni(&s, 0, 1), phi);
  }
}

int lcpgen_polygon(uint64_t seed, int ncontacts, lcpgen_problem *out) {
  if (ncontacts < 1 || ncontacts > 5) return -1;
  body B[1];
  contact C[5];
  polygon_scene(seed, ncontacts, B, C);
  return build(B, 1, C, ncontacts, out);
}

int lcpgen_polygon_loop(uint64_t seed, int ncontacts, int copies, double drift, lcpgen_mlcp *out) {
  memset(out, 0, sizeof *out);
  if (ncontacts < 1 || ncontacts > 5 || copies < 1) return -1;
  body B[1];
  contact C[5];
  polygon_scene(seed, ncontacts, B, C);
  int nc = ncontacts, nf = 3 + copies, n = 4 * nc, N = nf + n;
  out->M = calloc((size_t)N * N, sizeof *out->M);
  out->q = calloc((size_t)N, sizeof *out->q);
  if (!out->M || !out->q) {
    lcpgen_mlcp_free(out);
    return -1;
  }
  out->nf = nf;
  out->n = n;
  double *M = out->M, *q = out->q;
#define MM(i, j) M[(size_t)(i) * N + (j)]
  /* the slider: the box's point at (lx, ly) keeps its velocity along s at 0 */
  uint64_t r = seed * 2654435761u + 101;
  double lx = uni(&r, -0.5, 0.5) * B->hx, ly = uni(&r, -0.5, 0.5) * B->hy, ang = uni(&r, -0.4, 0.4);
  double cs = cos(B->th), sn = sin(B->th), sx = cos(ang), sy = sin(ang);
  double rx = cs * lx - sn * ly, ry = sn * lx + cs * ly;
  double G[3] = {sx, sy, -sx * ry + sy * rx};
  double mass[3] = {B->m, B->m, B->I};
  for (int k = 0; k < 3; k++) {
    MM(k, k) = mass[k];
    q[k] = -(mass[k] * B->v[k] + H_STEP * B->f[k]);
  }
  for (int c = 0; c < copies; c++) {
    double sg = c % 2 ? -1.0 : 1.0; /* every other copy goes round the other way */
    for (int k = 0; k < 3; k++) {
      MM(k, 3 + c) = -sg * G[k];
      MM(3 + c, k) = sg * G[k];
    }
    q[3 + c] = sg * (c > 0 ? drift : 0.0);
  }
  for (int i = 0; i < nc; i++) {
    double jn[3], jt[3];
    jac(B, &C[i], 1, jn, jt);
    int rn = nf + i, rp = nf + nc + 2 * i, rm = rp + 1, rs = nf + 3 * nc + i;
    for (int k = 0; k < 3; k++) {
      MM(k, rn) = -jn[k];
      MM(k, rp) = -jt[k];
      MM(k, rm) = jt[k];
      MM(rn, k) = jn[k];
      MM(rp, k) = jt[k];
      MM(rm, k) = -jt[k];
    }
    q[rn] = C[i].phi / H_STEP;
    MM(rp, rs) = 1.0;
    MM(rm, rs) = 1.0;
    MM(rs, rn) = C[i].mu;
    MM(rs, rp) = -1.0;
    MM(rs, rm) = -1.0;
  }
#undef MM
  return 0;
}

void lcpgen_mlcp_free(lcpgen_mlcp *p) {
  if (!p) return;
  free(p->M);
  free(p->q);
  memset(p, 0, sizeof *p);
}

int lcpgen_stack(uint64_t seed, int K, lcpgen_problem *out) {
  if (K < 1) return -1;
  uint64_t s = seed * 2654435761u + 29;
  body *B = malloc(sizeof *B * (size_t)K);
  contact *C = malloc(sizeof *C * (size_t)(4 * K));
  if (!B || !C) {
    free(B);
    free(C);
    return -1;
  }
  double hx = 0.05, hy = 0.03, y = 0;
  int nc = 0;
  for (int k = 0; k < K; k++) {
    box_init(&B[k], uni(&s, -1e-3, 1e-3), y + hy, hx, hy, uni(&s, 0.2, 1.0));
    y += 2 * hy;
    B[k].v[0] = uni(&s, -0.05, 0.05);
    B[k].v[1] = uni(&s, -0.05, 0.01);
    B[k].v[2] = uni(&s, -0.2, 0.2);
    B[k].f[0] = uni(&s, -2, 2);
    double mu = uni(&s, 0, 1);
    /* two corners on the body below (or the ground), one each side on the walls */
    C[nc++] = mk(B, k, k - 1, -hx, -hy, 0, 1, mu, uni(&s, -2e-4, 1e-5));
    C[nc++] = mk(B, k, k - 1, hx, -hy, 0, 1, mu, uni(&s, -2e-4, 1e-5));
    C[nc++] = mk(B, k, -1, -hx, 0, 1, 0, uni(&s, 0, 1), uni(&s, 0, 1e-4));
    C[nc++] = mk(B, k, -1, hx, 0, -1, 0, uni(&s, 0, 1), uni(&s, 0, 1e-4));
  }
  int r = build(B, K, C, nc, out);
  free(B);
  free(C);
  return r;
}

int lcpgen_chain(uint64_t seed, int K, lcpgen_problem *out) {
  if (K < 1) return -1;
  uint64_t s = seed * 2654435761u + 43;
  body *B = malloc(sizeof *B * (size_t)K);
  contact *C = malloc(sizeof *C * (size_t)(4 * K));
  if (!B || !C) {
    free(B);
    free(C);
    return -1;
  }
  double hx = 0.04, hy = 0.03;
  int nc = 0;
  for (int k = 0; k < K; k++) {
    box_init(&B[k], (2 * k + 1) * hx, hy, hx, hy, uni(&s, 0.2, 1.0));
    B[k].v[0] = uni(&s, 0.0, 0.1);
    B[k].v[1] = uni(&s, -0.02, 0.0);
    B[k].v[2] = uni(&s, -0.1, 0.1);
  }
  B[0].f[0] = uni(&s, 1, 20);
  for (int k = 0; k < K; k++) {
    double mu = uni(&s, 0, 1);
    C[nc++] = mk(B, k, -1, -hx, -hy, 0, 1, mu, uni(&s, -1e-4, 1e-5));
    C[nc++] = mk(B, k, -1, hx, -hy, 0, 1, mu, uni(&s, -1e-4, 1e-5));
    /* the right face against the next box (normal into this box: -x), the
     * last box against a wall */
    int nb = k + 1 < K ? k + 1 : -1;
    double muc = uni(&s, 0, 1);
    C[nc++] = mk(B, k, nb, hx, -0.5 * hy, -1, 0, muc, uni(&s, -1e-4, 1e-4));
    C[nc++] = mk(B, k, nb, hx, 0.5 * hy, -1, 0, muc, uni(&s, -1e-4, 1e-4));
  }
  int r = build(B, K, C, nc, out);
  free(B);
  free(C);
  return r;
}

void lcpgen_slide_init(lcpgen_slide *s, uint64_t seed) {
  uint64_t r = seed * 2654435761u + 71;
  s->v[0] = uni(&r, 0.0, 0.2);
  s->v[1] = 0;
  s->v[2] = 0;
  s->mu = uni(&r, 0.2, 0.6);
  s->push = uni(&r, 0.5, 2.0) * s->mu * 0.5 * G_ACC;
  s->step = 0;
}

static void slide_scene(const lcpgen_slide *s, body *B, contact *C) {
  box_init(B, 0, 0.03, 0.05, 0.03, 0.5);
  memcpy(B->v, s->v, sizeof B->v);
  /* the push varies slowly so that the box sticks and slips in turns */
  B->f[0] = s->push * (1.0 + 0.8 * sin(0.01 * s->step));
  double xs[4] = {-0.05, -0.02, 0.02, 0.05};
  for (int i = 0; i < 4; i++) C[i] = mk(B, 0, -1, xs[i], -0.03, 0, 1, s->mu, 0.0);
}

int lcpgen_slide_problem(const lcpgen_slide *s, lcpgen_problem *out) {
  body B[1];
  contact C[4];
  slide_scene(s, B, C);
  return build(B, 1, C, 4, out);
}

void lcpgen_slide_advance(lcpgen_slide *s, const double *z) {
  body B[1];
  contact C[4];
  slide_scene(s, B, C);
  double p[3] = {B->f[0] * H_STEP, B->f[1] * H_STEP, B->f[2] * H_STEP};
  for (int i = 0; i < 4; i++) {
    double jn[3], jt[3];
    jac(B, &C[i], 1, jn, jt);
    double pt = z[4 + 2 * i] - z[4 + 2 * i + 1];
    for (int k = 0; k < 3; k++) p[k] += jn[k] * z[i] + jt[k] * pt;
  }
  s->v[0] += p[0] / B->m;
  s->v[1] += p[1] / B->m;
  s->v[2] += p[2] / B->I;
  s->step++;
}

double *lcpgen_dense(const lcpgen_problem *p) {
  double *M = calloc((size_t)p->n * (size_t)p->n + 1, sizeof *M);
  if (!M) return NULL;
  for (int j = 0; j < p->n; j++)
    for (int k = p->Mp[j]; k < p->Mp[j + 1]; k++) M[(size_t)p->Mi[k] * p->n + j] += p->Mx[k];
  return M;
}

void lcpgen_free(lcpgen_problem *p) {
  if (!p) return;
  free(p->Mp);
  free(p->Mi);
  free(p->Mx);
  free(p->q);
  memset(p, 0, sizeof *p);
}

/* ---- Siconos FC2D files ---------------------------------------------------- */

typedef struct fc2d_raw {
  int nc;
  trip W;          /* Delassus matrix, 2 nc x 2 nc, rows/columns [n, t] per contact */
  double *q, *mu;  /* 2 nc, nc */
} fc2d_raw;

static void fc2d_raw_free(fc2d_raw *r) {
  free(r->W.i);
  free(r->W.j);
  free(r->W.v);
  free(r->q);
  free(r->mu);
}

/* dim nc storage m n, W dense ("rows cols" then row by row) or as the
 * CSparse print of a compressed-column matrix ("col j : locations a to b"
 * then "i : v" lines), then q (2 nc) and mu (nc). */
static int fc2d_read_raw(FILE *f, fc2d_raw *r) {
  int dim, nc, storage, m, n2;
  if (fscanf(f, "%d %d %d %d %d", &dim, &nc, &storage, &m, &n2) != 5 || dim != 2 || nc < 1 || m != 2 * nc ||
      n2 != m)
    return -1;
  r->nc = nc;
  int N = 2 * nc;
  if (storage == 0) {
    int rows, cols;
    if (fscanf(f, "%d %d", &rows, &cols) != 2 || rows != N || cols != N) return -1;
    for (int i = 0; i < N; i++)
      for (int j = 0; j < N; j++) {
        double v;
        if (fscanf(f, "%lf", &v) != 1 || trip_add(&r->W, i, j, v)) return -1;
      }
  } else {
    char line[512];
    int col = -1;
    long pos = ftell(f);
    while (fgets(line, sizeof line, f)) {
      int j, a, b, i;
      double v;
      if (sscanf(line, " col %d : locations %d to %d", &j, &a, &b) == 3) {
        if (j < 0 || j >= N) return -1;
        col = j;
      } else if (col >= 0 && strchr(line, ':') && sscanf(line, " %d : %lf", &i, &v) == 2) {
        if (i < 0 || i >= N || trip_add(&r->W, i, col, v)) return -1;
      } else if (col >= 0) {
        if (fseek(f, pos, SEEK_SET)) return -1;
        break;
      }
      pos = ftell(f);
    }
  }
  r->q = malloc(sizeof *r->q * (size_t)N);
  r->mu = malloc(sizeof *r->mu * (size_t)nc);
  if (!r->q || !r->mu) return -1;
  for (int i = 0; i < N; i++)
    if (fscanf(f, "%lf", &r->q[i]) != 1) return -1;
  for (int i = 0; i < nc; i++)
    if (fscanf(f, "%lf", &r->mu[i]) != 1) return -1;
  return 0;
}

int lcpgen_fc2d_read(const char *path, lcpgen_problem *out) {
  memset(out, 0, sizeof *out);
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  fc2d_raw r = {0};
  int bad = fc2d_read_raw(f, &r);
  fclose(f);
  int nc = r.nc, n = 4 * nc;
  trip t = {0};
  if (!bad) {
    out->n = n;
    out->contacts = nc;
    out->q = calloc((size_t)n, sizeof *out->q);
    bad = !out->q;
  }
  /* [p_n (nc), p_t+ p_t- (2 nc), sigma (nc)]; W's rows and columns are
   * [n, t] per contact */
  for (int k = 0; k < r.W.k && !bad; k++) {
    int rr = r.W.i[k], cc = r.W.j[k], i = rr / 2, j = cc / 2;
    double v = r.W.v[k];
    int rn = rr % 2 == 0, cn = cc % 2 == 0;
    if (rn && cn) bad = trip_add(&t, i, j, v);
    else if (rn) bad = trip_add(&t, i, nc + 2 * j, v) || trip_add(&t, i, nc + 2 * j + 1, -v);
    else if (cn) bad = trip_add(&t, nc + 2 * i, j, v) || trip_add(&t, nc + 2 * i + 1, j, -v);
    else
      bad = trip_add(&t, nc + 2 * i, nc + 2 * j, v) || trip_add(&t, nc + 2 * i, nc + 2 * j + 1, -v) ||
            trip_add(&t, nc + 2 * i + 1, nc + 2 * j, -v) || trip_add(&t, nc + 2 * i + 1, nc + 2 * j + 1, v);
  }
  for (int i = 0; i < nc && !bad; i++) {
    bad = trip_add(&t, nc + 2 * i, 3 * nc + i, 1.0) || trip_add(&t, nc + 2 * i + 1, 3 * nc + i, 1.0) ||
          trip_add(&t, 3 * nc + i, i, r.mu[i]) || trip_add(&t, 3 * nc + i, nc + 2 * i, -1.0) ||
          trip_add(&t, 3 * nc + i, nc + 2 * i + 1, -1.0);
    out->q[i] = r.q[2 * i];
    out->q[nc + 2 * i] = r.q[2 * i + 1];
    out->q[nc + 2 * i + 1] = -r.q[2 * i + 1];
  }
  if (!bad) bad = to_csc(&t, n, out);
  free(t.i);
  free(t.j);
  free(t.v);
  fc2d_raw_free(&r);
  if (bad) {
    lcpgen_free(out);
    return -1;
  }
  return 0;
}
