/* lcp_io.c: reading LCPs from wham's text format and Siconos numerics' .dat
 * files into a wham_lcp_set. */
#include "wham/alloc.h"
#include "wham/lcp.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct entry {
  wham_lcp p;
  double *M, *Mx, *q;
  int *Mp, *Mi;
  char name[128];
} entry;

struct wham_lcp_set {
  int count, cap;
  entry *e;
};

/* A cursor over the file text that knows its line. */
typedef struct cursor {
  const char *s;
  size_t i, len;
  int line;
  char comment[128];   /* last comment line seen */
  const char *path;
  char *err;
  int errlen;
  int oom;             /* an allocation failed (the error is then WHAM_ERR_NO_MEMORY) */
} cursor;

static void fail(cursor *c, const char *what) {
  if (c->err && c->errlen > 0) snprintf(c->err, (size_t)c->errlen, "%s:%d: %s", c->path, c->line, what);
}

static void fail_oom(cursor *c) {
  c->oom = 1;
  fail(c, "out of memory");
}

/* Skip blanks, newlines and (text format) comment lines. */
static void skip_space(cursor *c, int comments) {
  while (c->i < c->len) {
    char ch = c->s[c->i];
    if (ch == '\n') {
      c->line++;
      c->i++;
    } else if (ch == ' ' || ch == '\t' || ch == '\r' || ch == ',') {
      c->i++;
    } else if (comments && ch == '#') {
      size_t j = c->i + 1;
      while (j < c->len && (c->s[j] == ' ' || c->s[j] == '\t')) j++;
      size_t k = j;
      while (k < c->len && c->s[k] != '\n') k++;
      size_t m = k;
      while (m > j && (c->s[m - 1] == ' ' || c->s[m - 1] == '\t' || c->s[m - 1] == '\r')) m--;
      size_t L = m - j < sizeof c->comment - 1 ? m - j : sizeof c->comment - 1;
      memcpy(c->comment, c->s + j, L);
      c->comment[L] = 0;
      c->i = k;
    } else {
      break;
    }
  }
}

static int at_end(cursor *c, int comments) {
  skip_space(c, comments);
  return c->i >= c->len;
}

/* Read one number; 0 on success. */
static int read_num(cursor *c, int comments, double *v, const char *what) {
  skip_space(c, comments);
  if (c->i >= c->len) {
    char m[160];
    snprintf(m, sizeof m, "end of file while reading %s", what);
    fail(c, m);
    return -1;
  }
  char buf[64];
  size_t k = 0;
  while (c->i < c->len && k < sizeof buf - 1) {
    char ch = c->s[c->i];
    if (ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == ',' || ch == '#') break;
    buf[k++] = ch;
    c->i++;
  }
  buf[k] = 0;
  char *end;
  errno = 0;
  double x = strtod(buf, &end);
  if (k == 0 || *end != 0) {
    char m[200];
    snprintf(m, sizeof m, "expected a number for %s, found \"%s\"", what, buf);
    fail(c, m);
    return -1;
  }
  *v = x;
  return 0;
}

static int read_int(cursor *c, int comments, int *v, const char *what, int lo, int hi) {
  double x;
  if (read_num(c, comments, &x, what)) return -1;
  if (x != floor(x) || x < lo || x > hi) {
    char m[200];
    snprintf(m, sizeof m, "%s must be an integer in [%d, %d], found %g", what, lo, hi, x);
    fail(c, m);
    return -1;
  }
  *v = (int)x;
  return 0;
}

/* Every number takes at least one byte and all but the last a separator, so
 * the rest of the text holds at most (left + 1) / 2 of them: a header that
 * announces more is wrong, and is found so before anything is allocated for
 * it (a few bytes claiming n = 10^8 must not ask for 10^16 doubles). */
static int room_for(cursor *c, size_t count, const char *what) {
  size_t left = c->len - c->i;
  if (count <= (left + 1) / 2) return 0;
  char m[200];
  snprintf(m, sizeof m, "%s: the file is too short for the %zu numbers announced", what, count);
  fail(c, m);
  return -1;
}

static void entry_free(entry *e) {
  wham_free(e->M);
  wham_free(e->Mx);
  wham_free(e->q);
  wham_free(e->Mp);
  wham_free(e->Mi);
}

void wham_lcp_set_destroy(wham_lcp_set *s) {
  if (!s) return;
  for (int i = 0; i < s->count; i++) entry_free(&s->e[i]);
  wham_free(s->e);
  wham_free(s);
}

int wham_lcp_set_count(const wham_lcp_set *s) { return s ? s->count : 0; }

const wham_lcp *wham_lcp_set_get(const wham_lcp_set *s, int i) {
  if (!s || i < 0 || i >= s->count) return NULL;
  return &s->e[i].p;
}

const char *wham_lcp_set_name(const wham_lcp_set *s, int i) {
  if (!s || i < 0 || i >= s->count) return NULL;
  return s->e[i].name;
}

static entry *push(wham_lcp_set *s) {
  if (s->count == s->cap) {
    int nc = 2 * s->cap + 4;
    entry *ne = wham_realloc(s->e, sizeof *ne * (size_t)nc);
    if (!ne) return NULL;
    s->e = ne;
    s->cap = nc;
  }
  entry *e = &s->e[s->count++];
  memset(e, 0, sizeof *e);
  return e;
}

/* Triplets (possibly repeated) to CSC with duplicates summed. */
static int triplets_to_csc(entry *e, int n, int nnz, const int *ti, const int *tj, const double *tv) {
  e->Mp = wham_calloc((size_t)n + 1, sizeof *e->Mp);
  e->Mi = wham_malloc(sizeof *e->Mi * (size_t)(nnz > 0 ? nnz : 1));
  e->Mx = wham_malloc(sizeof *e->Mx * (size_t)(nnz > 0 ? nnz : 1));
  int *next = wham_malloc(sizeof *next * (size_t)(n > 0 ? n : 1));
  int *mark = wham_malloc(sizeof *mark * (size_t)(n > 0 ? n : 1));
  if (!e->Mp || !e->Mi || !e->Mx || !next || !mark) {
    wham_free(next);
    wham_free(mark);
    return -1;
  }
  for (int k = 0; k < nnz; k++) e->Mp[tj[k] + 1]++;
  for (int j = 0; j < n; j++) e->Mp[j + 1] += e->Mp[j];
  for (int j = 0; j < n; j++) next[j] = e->Mp[j];
  for (int k = 0; k < nnz; k++) {
    int t = next[tj[k]]++;
    e->Mi[t] = ti[k];
    e->Mx[t] = tv[k];
  }
  /* sum duplicates within each column */
  for (int i = 0; i < n; i++) mark[i] = -1;
  int out = 0;
  for (int j = 0; j < n; j++) {
    int start = out;
    for (int t = e->Mp[j]; t < e->Mp[j + 1]; t++) {
      int i = e->Mi[t];
      if (mark[i] >= start) {
        e->Mx[mark[i]] += e->Mx[t];
      } else {
        mark[i] = out;
        e->Mi[out] = i;
        e->Mx[out++] = e->Mx[t];
      }
    }
    e->Mp[j] = start;
  }
  e->Mp[n] = out;
  wham_free(next);
  wham_free(mark);
  return 0;
}

static int read_text(cursor *c, wham_lcp_set *s) {
  while (!at_end(c, 1)) {
    /* header line: "n" or "n nnz" */
    int hline = c->line;
    char name[128];
    snprintf(name, sizeof name, "%s", c->comment);
    c->comment[0] = 0;
    int n, nnz = -1;
    if (read_int(c, 1, &n, "the size n", 0, 100000000)) return -1;
    while (c->i < c->len && (c->s[c->i] == ' ' || c->s[c->i] == '\t' || c->s[c->i] == '\r')) c->i++;
    if (c->i < c->len && c->s[c->i] != '\n' && c->s[c->i] != '#') {
      if (read_int(c, 1, &nnz, "the number of nonzeros", 0, 2000000000)) return -1;
    }
    size_t want = nnz < 0 ? (size_t)n * (size_t)n + (size_t)n : 3 * (size_t)nnz + (size_t)n;
    if (room_for(c, want, nnz < 0 ? "M and q" : "the triplets and q")) return -1;
    entry *e = push(s);
    if (!e) { fail_oom(c); return -1; }
    snprintf(e->name, sizeof e->name, "%s", name);
    e->q = wham_malloc(sizeof *e->q * (size_t)(n > 0 ? n : 1));
    if (!e->q) { fail_oom(c); return -1; }
    if (nnz < 0) {
      e->M = wham_malloc(sizeof *e->M * ((size_t)n * (size_t)n > 0 ? (size_t)n * (size_t)n : 1));
      if (!e->M) { fail_oom(c); return -1; }
      for (size_t k = 0; k < (size_t)n * (size_t)n; k++)
        if (read_num(c, 1, &e->M[k], "an entry of M")) return -1;
    } else {
      int *ti = wham_malloc(sizeof *ti * (size_t)(nnz > 0 ? nnz : 1));
      int *tj = wham_malloc(sizeof *tj * (size_t)(nnz > 0 ? nnz : 1));
      double *tv = wham_malloc(sizeof *tv * (size_t)(nnz > 0 ? nnz : 1));
      int bad = !ti || !tj || !tv;
      if (bad) fail_oom(c);
      for (int k = 0; k < nnz && !bad; k++) {
        if (read_int(c, 1, &ti[k], "a row index", 0, n - 1) || read_int(c, 1, &tj[k], "a column index", 0, n - 1) ||
            read_num(c, 1, &tv[k], "a value of M"))
          bad = 1;
      }
      if (!bad && triplets_to_csc(e, n, nnz, ti, tj, tv)) {
        fail_oom(c);
        bad = 1;
      }
      wham_free(ti);
      wham_free(tj);
      wham_free(tv);
      if (bad) return -1;
    }
    for (int k = 0; k < n; k++)
      if (read_num(c, 1, &e->q[k], "an entry of q")) return -1;
    e->p.n = n;
    e->p.nfree = 0;
    e->p.M = e->M;
    e->p.Mp = e->Mp;
    e->p.Mi = e->Mi;
    e->p.Mx = e->Mx;
    e->p.q = e->q;
    (void)hline;
  }
  return 0;
}

/* The body of a Siconos NumericsMatrix of n x n (after its storage type and
 * sizes) into M, row-major and zeroed by the caller. Dense storage: "rows
 * cols" then the numbers, which Siconos' own reader puts into its
 * column-major storage in file order, so they are M column by column (the
 * instances' names, e.g. Pang's isolated solution, hold only in that
 * reading). Sparse-block storage: blocks, block rows and columns, their
 * cumulative sizes, the block pattern, then each block column by column. */
static int read_nm_body(cursor *c, int n, int storage, double *M) {
  size_t nn = (size_t)n * (size_t)n;
  if (storage == 0) {
    int r, k;
    if (read_int(c, 0, &r, "the dense row count", n, n) || read_int(c, 0, &k, "the dense column count", n, n)) return -1;
    for (size_t t = 0; t < nn; t++)
      if (read_num(c, 0, &M[(t % (size_t)n) * (size_t)n + t / (size_t)n], "an entry of M")) return -1;
    return 0;
  }
  int nb, bn0, bn1;
  if (read_int(c, 0, &nb, "the number of blocks", 0, 100000000) ||
      read_int(c, 0, &bn0, "the number of block rows", 1, n) ||
      read_int(c, 0, &bn1, "the number of block columns", 1, n))
    return -1;
  if (room_for(c, (size_t)bn0 + (size_t)bn1 + 2 + 2 * (size_t)nb + (size_t)n, "the block structure and q"))
    return -1;
  int *bs0 = wham_malloc(sizeof *bs0 * (size_t)(bn0 + 1)), *bs1 = wham_malloc(sizeof *bs1 * (size_t)(bn1 + 1));
  int *i1 = NULL, *i2 = NULL;
  int bad = !bs0 || !bs1;
  if (bad) fail_oom(c);
  else bs0[0] = bs1[0] = 0;
  for (int i = 0; i < bn0 && !bad; i++) bad = read_int(c, 0, &bs0[i + 1], "a cumulative block row size", bs0[i] + 1, n);
  for (int i = 0; i < bn1 && !bad; i++) bad = read_int(c, 0, &bs1[i + 1], "a cumulative block column size", bs1[i] + 1, n);
  if (!bad && (bs0[bn0] != n || bs1[bn1] != n)) {
    fail(c, "block sizes do not add up to n");
    bad = 1;
  }
  int f1 = 0, f2 = 0;
  if (!bad) bad = read_int(c, 0, &f1, "filled1", bn0 + 1, bn0 + 1) || read_int(c, 0, &f2, "filled2", nb, nb);
  if (!bad) {
    i1 = wham_malloc(sizeof *i1 * (size_t)f1);
    i2 = wham_malloc(sizeof *i2 * (size_t)(f2 > 0 ? f2 : 1));
    if (!i1 || !i2) { fail_oom(c); bad = 1; }
  }
  for (int i = 0; i < f1 && !bad; i++) bad = read_int(c, 0, &i1[i], "a block row pointer", 0, nb);
  for (int i = 0; i < f2 && !bad; i++) bad = read_int(c, 0, &i2[i], "a block column index", 0, bn1 - 1);
  for (int br = 0; br < bn0 && !bad; br++) {
    for (int k = i1[br]; k < i1[br + 1] && !bad; k++) {
      int idx;
      bad = read_int(c, 0, &idx, "a block number", 0, nb);
      int bc = i2[k];
      int r0 = bs0[br], r1 = bs0[br + 1], c0 = bs1[bc], c1 = bs1[bc + 1];
      /* blocks are stored column by column */
      for (int j = c0; j < c1 && !bad; j++)
        for (int i = r0; i < r1 && !bad; i++) bad = read_num(c, 0, &M[(size_t)i * n + j], "a block entry");
    }
  }
  wham_free(bs0);
  wham_free(bs1);
  wham_free(i1);
  wham_free(i2);
  return bad ? -1 : 0;
}

/* A new entry named after the file, with M (n x n, zeroed) and q (n). */
static entry *push_siconos(cursor *c, wham_lcp_set *s, int n) {
  entry *e = push(s);
  if (!e) { fail_oom(c); return NULL; }
  const char *base = strrchr(c->path, '/');
  snprintf(e->name, sizeof e->name, "%s", base ? base + 1 : c->path);
  size_t nn = (size_t)n * (size_t)n;
  e->M = wham_calloc(nn > 0 ? nn : 1, sizeof *e->M);
  e->q = wham_malloc(sizeof *e->q * (size_t)(n > 0 ? n : 1));
  if (!e->M || !e->q) { fail_oom(c); return NULL; }
  return e;
}

/* e's problem as read: N rows, the first nfree of them free. */
static void entry_set(entry *e, int N, int nfree) {
  e->p.n = N - nfree;
  e->p.nfree = nfree;
  e->p.M = e->M;
  e->p.q = e->q;
}

/* The body of an N x N NumericsMatrix (its storage type and sizes read)
 * and q, as a new entry with nfree free rows. The numbers announced are
 * checked against the rest of the text first (dense storage: M and q;
 * sparse-block storage: at least q). */
static int read_matrix_and_q(cursor *c, wham_lcp_set *s, int N, int storage, int nfree) {
  if (room_for(c, storage == 0 ? (size_t)N * (size_t)N + (size_t)N : (size_t)N, storage == 0 ? "M and q" : "q"))
    return -1;
  entry *e = push_siconos(c, s, N);
  if (!e || read_nm_body(c, N, storage, e->M)) return -1;
  for (int k = 0; k < N; k++)
    if (read_num(c, 0, &e->q[k], "an entry of q")) return -1;
  entry_set(e, N, nfree);
  return 0;
}

/* Siconos numerics LCP file: n, then a NumericsMatrix, then q. */
static int read_siconos(cursor *c, wham_lcp_set *s) {
  int n, storage, s0, s1;
  if (read_int(c, 0, &n, "the size n", 0, 100000000)) return -1;
  if (read_int(c, 0, &storage, "the storage type (0 dense, 1 sparse-block)", 0, 1)) return -1;
  if (read_int(c, 0, &s0, "the matrix row count", n, n)) return -1;
  if (read_int(c, 0, &s1, "the matrix column count", n, n)) return -1;
  return read_matrix_and_q(c, s, n, storage, 0);
}

/* Siconos numerics MLCP file: two flags saying which of its two storages
 * follow, n (equality rows and free variables) and m (complementarity
 * rows), then storage 1 (the row blocks as cumulative starts 0 ... n + m,
 * whether each block is complementarity, a NumericsMatrix of n + m and q)
 * and storage 2 (the blocks A n x n, B m x m, C n x m, D m x n row by row,
 * then a and b). Storage 1 is read when given (the rest is then not read),
 * else storage 2. wham's mixed form has the free block first: storage 1 must
 * put every free block before the complementarity ones. */
static int read_siconos_mlcp(cursor *c, wham_lcp_set *s) {
  int st1, st2, n, m;
  if (read_int(c, 0, &st1, "the flag of storage 1 (0 or 1)", 0, 1) ||
      read_int(c, 0, &st2, "the flag of storage 2 (0 or 1)", 0, 1) ||
      read_int(c, 0, &n, "the number of equality rows n", 0, 50000000) ||
      read_int(c, 0, &m, "the number of complementarity rows m", 0, 50000000))
    return -1;
  if (!st1 && !st2) {
    fail(c, "neither storage of the MLCP is given (both flags 0)");
    return -1;
  }
  int N = n + m;
  if (st1) {
    /* row blocks: starts, strictly increasing from 0 to n + m */
    int start, nb = 0, at_free = 0, free_rows = 0, seen_comp = 0;
    if (read_int(c, 0, &start, "the first block start", 0, 0)) return -1;
    int starts_line = c->line;
    int *bs = wham_malloc(sizeof *bs * (size_t)(N + 1));
    if (!bs) { fail_oom(c); return -1; }
    bs[0] = 0;
    while (bs[nb] < N) {
      if (read_int(c, 0, &bs[nb + 1], "a block start", bs[nb] + 1, N)) { wham_free(bs); return -1; }
      nb++;
    }
    for (int k = 0; k < nb; k++) {
      int comp;
      if (read_int(c, 0, &comp, "whether a block is complementarity (0 or 1)", 0, 1)) { wham_free(bs); return -1; }
      if (!comp) {
        if (seen_comp) at_free = 1;
        free_rows += bs[k + 1] - bs[k];
      }
      seen_comp |= comp;
    }
    wham_free(bs);
    if (at_free || free_rows != n) {
      char msg[200];
      if (at_free)
        snprintf(msg, sizeof msg, "a free block follows a complementarity block (only the free rows first are supported)");
      else
        snprintf(msg, sizeof msg, "the free blocks hold %d rows where n = %d", free_rows, n);
      c->line = starts_line;
      fail(c, msg);
      return -1;
    }
    int storage, s0, s1;
    if (read_int(c, 0, &storage, "the storage type (0 dense, 1 sparse-block)", 0, 1) ||
        read_int(c, 0, &s0, "the matrix row count", 1, 100000000) ||
        read_int(c, 0, &s1, "the matrix column count", 1, 100000000))
      return -1;
    if (s0 != N || s1 != N) {
      char msg[200];
      if (s0 != s1)
        snprintf(msg, sizeof msg, "a rectangular MLCP (%d rows, %d columns) is not supported", s0, s1);
      else
        snprintf(msg, sizeof msg, "the matrix is %d x %d where n + m = %d", s0, s1, N);
      fail(c, msg);
      return -1;
    }
    return read_matrix_and_q(c, s, N, storage, n);
  }
  if (room_for(c, (size_t)N * (size_t)N + (size_t)N, "A, B, C, D, a and b")) return -1;
  entry *e = push_siconos(c, s, N);
  if (!e) return -1;
  double *M = e->M;
  size_t W = (size_t)N;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      if (read_num(c, 0, &M[(size_t)i * W + j], "an entry of A")) return -1;
  for (int i = 0; i < m; i++)
    for (int j = 0; j < m; j++)
      if (read_num(c, 0, &M[(size_t)(n + i) * W + n + j], "an entry of B")) return -1;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < m; j++)
      if (read_num(c, 0, &M[(size_t)i * W + n + j], "an entry of C")) return -1;
  for (int i = 0; i < m; i++)
    for (int j = 0; j < n; j++)
      if (read_num(c, 0, &M[(size_t)(n + i) * W + j], "an entry of D")) return -1;
  for (int k = 0; k < N; k++)
    if (read_num(c, 0, &e->q[k], k < n ? "an entry of a" : "an entry of b")) return -1;
  entry_set(e, N, n);
  return 0;
}

/* Whether a .dat file holds an MLCP: its first four integers are two 0/1
 * flags, n and m (an LCP file starts n, storage, n, n), and with storage 1
 * given the fifth is the first block start, 0 (an LCP of n = 1 starts
 * 1 s 1 1 and then 1, the dense row count, or its number of blocks). */
static int looks_mlcp(const cursor *c0) {
  cursor c = *c0;
  c.err = NULL;
  c.errlen = 0;
  double t[5] = {0, 0, 0, 0, -1};
  for (int k = 0; k < 5; k++)
    if (read_num(&c, 0, &t[k], "a header number") && k < 4) return 0;
  int flags = (t[0] == 0 || t[0] == 1) && (t[1] == 0 || t[1] == 1);
  if (!flags) return 0;
  int lcp_like = t[2] == t[0] && t[3] == t[0];
  return !lcp_like || (t[0] == 1 && t[4] == 0);
}

wham_status wham_lcp_set_read(const char *path, wham_lcp_set **out, char *err, int errlen) {
  if (err && errlen > 0) err[0] = 0;
  if (!out) return WHAM_ERR_INVALID_ARG;
  *out = NULL;
  if (!path) return WHAM_ERR_INVALID_ARG;
  FILE *f = fopen(path, "rb");
  if (!f) {
    if (err && errlen > 0) snprintf(err, (size_t)errlen, "%s: cannot open: %s", path, strerror(errno));
    return WHAM_ERR_IO;
  }
  size_t cap = 1 << 16, len = 0;
  char *buf = wham_malloc(cap);
  while (buf) {
    size_t k = fread(buf + len, 1, cap - len, f);
    len += k;
    if (len < cap) break;
    cap *= 2;
    char *nb = wham_realloc(buf, cap);
    if (!nb) { wham_free(buf); buf = NULL; }
    else buf = nb;
  }
  int rerr = ferror(f);
  fclose(f);
  if (!buf || rerr) {
    wham_free(buf);
    if (err && errlen > 0) snprintf(err, (size_t)errlen, "%s: %s", path, buf ? "cannot read" : "out of memory");
    return buf ? WHAM_ERR_IO : WHAM_ERR_NO_MEMORY;
  }
  wham_status st = wham_lcp_set_parse(buf, len, path, out, err, errlen);
  wham_free(buf);
  return st;
}

wham_status wham_lcp_set_parse(const char *text, size_t len, const char *name, wham_lcp_set **out,
                               char *err, int errlen) {
  if (err && errlen > 0) err[0] = 0;
  if (!out) return WHAM_ERR_INVALID_ARG;
  *out = NULL;
  if (!name || (!text && len)) return WHAM_ERR_INVALID_ARG;
  wham_lcp_set *s = wham_calloc(1, sizeof *s);
  if (!s) {
    if (err && errlen > 0) snprintf(err, (size_t)errlen, "%s: out of memory", name);
    return WHAM_ERR_NO_MEMORY;
  }
  cursor c = {text ? text : "", 0, len, 1, "", name, err, errlen, 0};
  size_t pl = strlen(name);
  int siconos = pl >= 4 && strcmp(name + pl - 4, ".dat") == 0;
  int r = siconos ? (looks_mlcp(&c) ? read_siconos_mlcp(&c, s) : read_siconos(&c, s)) : read_text(&c, s);
  if (r) {
    wham_lcp_set_destroy(s);
    return c.oom ? WHAM_ERR_NO_MEMORY : WHAM_ERR_PARSE;
  }
  if (s->count == 0) {
    c.line = 1;
    fail(&c, "no problem in file");
    wham_lcp_set_destroy(s);
    return WHAM_ERR_PARSE;
  }
  *out = s;
  return WHAM_OK;
}
