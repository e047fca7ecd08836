/* Scene files: YAML text -> node tree -> wham_scene -> validation.
 *
 * The text is parsed by libyaml's event API into a small tree of scalars,
 * lists and mappings, each node keeping the 1-based line it starts on. The
 * tree is then walked against the key set of DESIGN.md ("Scene files"):
 * every mapping is checked for unknown and repeated keys first, so a typo
 * never passes silently, then each value is read with the type it must
 * have. The walk records the line of every value it reads; validation runs
 * on the finished struct (the same code as wham_scene_validate) and uses
 * those lines to say where a value that breaks the contract was written.
 *
 * Nothing is written to the caller's scene until everything has passed; on
 * any failure the caller's scene is zeroed. */
#include "wham/scene.h"

#include "wham/alloc.h"

#include <errno.h>
#include <locale.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

/* Bounds on what a scene file may be: scene files are a few kilobytes. */
#define SCENE_MAX_BYTES (1u << 20) /* 1 MiB */
#define SCENE_MAX_DEPTH 32
#define SCENE_MAX_NODES 100000
/* Largest penetration accepted at the initial configuration [m]. */
#define SCENE_PENETRATION_TOL 1e-6

/* ------------------------------------------------------------------ */
/* Error reporting                                                      */

/* Line of every value the loader read, so that validation can name it. */
enum {
  FJ_JOINT, FJ_LINK, FJ_MASS, FJ_INERTIA, FJ_ANGLE, FJ_LIMITS, FJ_TORQUE, FJ_COUNT
};
enum field {
  F_ROOT, F_NAME, F_GRAVITY, F_TILT,
  F_PALM, F_PALM_0,
  F_FINGERS = F_PALM_0 + WHAM_MAX_PALM,
  F_FINGER_0,
  F_OBJECT = F_FINGER_0 + 2 * FJ_COUNT,
  F_OBJ_POLYGON, F_OBJ_MASS, F_OBJ_INERTIA, F_OBJ_POSE,
  F_GOAL_POSE, F_GOAL_TOL,
  F_MU_BOUNDS, F_MU_NOMINAL,
  F_F_MIN,
  F_SEED, F_MAX_ITER, F_JOINT_SPEED, F_GOAL_SHARE,
  F_TAU_MARGIN, F_TAU_CAGING, F_SEG_TIME, F_TRAJ_DT,
  F_PLANT_DT, F_KP, F_KD,
  F_COUNT
};
#define F_FINGER(side, k) (F_FINGER_0 + (side) * FJ_COUNT + (k))

typedef struct ctx {
  const char *file;    /* stands for the file in messages */
  wham_error *err;     /* may be NULL */
  bool failed;         /* the first error wins */
  int lines[F_COUNT];  /* 0 where nothing was read */
} ctx;

static void set_error(wham_error *err, const char *file, int line, const char *fmt, va_list ap) {
  if (!err) return;
  memset(err, 0, sizeof *err);
  snprintf(err->file, sizeof err->file, "%s", file ? file : "");
  err->line = line;
  vsnprintf(err->message, sizeof err->message, fmt, ap);
}

/* Record the first error and return the status, so that callers can write
 * `return fail(c, WHAM_ERR_..., line, "...")`. */
static wham_status fail(ctx *c, wham_status st, int line, const char *fmt, ...) {
  if (!c->failed) {
    va_list ap;
    va_start(ap, fmt);
    set_error(c->err, c->file, line, fmt, ap);
    va_end(ap);
    c->failed = true;
  }
  return st;
}

int wham_error_format(const wham_error *err, char *buf, size_t size) {
  if (!err) return snprintf(buf, size, "%s", "");
  if (err->file[0] == '\0') return snprintf(buf, size, "%s", err->message);
  if (err->line > 0) return snprintf(buf, size, "%s:%d: %s", err->file, err->line, err->message);
  return snprintf(buf, size, "%s: %s", err->file, err->message);
}

/* ------------------------------------------------------------------ */
/* The node tree                                                        */

typedef enum { N_SCALAR, N_SEQ, N_MAP } node_type;

typedef struct node {
  node_type type;
  int line;            /* 1-based line where the node starts */
  bool plain;          /* scalar written without quotes */
  char *str;           /* scalar text, NUL-terminated */
  size_t len;          /* its length (may hold NULs of "\0" escapes) */
  struct node **kid;   /* SEQ: items; MAP: key, value, key, value, ... */
  int n, cap;          /* number of entries in kid (a MAP holds 2 per pair) */
} node;

static void node_free(node *n) {
  if (!n) return;
  for (int i = 0; i < n->n; i++) node_free(n->kid[i]);
  wham_free(n->kid);
  wham_free(n->str);
  wham_free(n);
}

static bool node_append(node *parent, node *kid) {
  if (parent->n == parent->cap) {
    int cap = parent->cap ? 2 * parent->cap : 8;
    node **k = wham_realloc(parent->kid, (size_t)cap * sizeof *k);
    if (!k) return false;
    parent->kid = k;
    parent->cap = cap;
  }
  parent->kid[parent->n++] = kid;
  return true;
}

/* 1-based line of a byte offset (libyaml reports reader errors by offset). */
static int line_of_offset(const char *text, size_t len, size_t off) {
  int line = 1;
  if (off > len) off = len;
  for (size_t i = 0; i < off; i++)
    if (text[i] == '\n') line++;
  return line;
}

static wham_status yaml_failure(ctx *c, const yaml_parser_t *p, const char *text, size_t len) {
  if (p->error == YAML_MEMORY_ERROR) return fail(c, WHAM_ERR_NO_MEMORY, 0, "out of memory while parsing");
  if (p->error == YAML_READER_ERROR) {
    int line = line_of_offset(text, len, p->problem_offset);
    return fail(c, WHAM_ERR_PARSE, line, "not a YAML text file: %s (byte %zu)",
                p->problem ? p->problem : "unreadable characters", p->problem_offset);
  }
  /* At the end of the text libyaml may mark the line after the last one. */
  int line = (int)p->problem_mark.line + 1, last = line_of_offset(text, len, len);
  if (len > 0 && text[len - 1] == '\n') last--;
  if (line > last) line = last > 0 ? last : 1;
  if (p->context)
    return fail(c, WHAM_ERR_PARSE, line, "YAML syntax error: %s (%s on line %d)",
                p->problem ? p->problem : "malformed text", p->context, (int)p->context_mark.line + 1);
  return fail(c, WHAM_ERR_PARSE, line, "YAML syntax error: %s", p->problem ? p->problem : "malformed text");
}

/* Parse the text into a tree. On success *root holds the document's top
 * node; on failure *root is NULL and the error is recorded. */
static wham_status build_tree(ctx *c, const char *text, size_t len, node **root) {
  *root = NULL;
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) return fail(c, WHAM_ERR_NO_MEMORY, 0, "out of memory while parsing");
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);

  node *stack[SCENE_MAX_DEPTH];
  int depth = 0, nodes = 0, documents = 0;
  node *top = NULL;
  wham_status st = WHAM_OK;
  bool done = false;
  while (!done && st == WHAM_OK) {
    yaml_event_t ev;
    if (!yaml_parser_parse(&parser, &ev)) {
      st = yaml_failure(c, &parser, text, len);
      break;
    }
    int line = (int)ev.start_mark.line + 1;
    node *nd = NULL;
    switch (ev.type) {
      case YAML_STREAM_END_EVENT:
        done = true;
        break;
      case YAML_DOCUMENT_START_EVENT:
        if (++documents > 1)
          st = fail(c, WHAM_ERR_PARSE, line, "a scene file holds one YAML document; a second one starts here");
        break;
      case YAML_ALIAS_EVENT:
        st = fail(c, WHAM_ERR_PARSE, line, "YAML aliases (*%s) are not supported in scene files",
                  ev.data.alias.anchor ? (const char *)ev.data.alias.anchor : "");
        break;
      case YAML_SCALAR_EVENT:
      case YAML_SEQUENCE_START_EVENT:
      case YAML_MAPPING_START_EVENT:
        if (++nodes > SCENE_MAX_NODES) {
          st = fail(c, WHAM_ERR_PARSE, line, "the file holds more than %d values; scene files are small",
                    SCENE_MAX_NODES);
          break;
        }
        nd = wham_calloc(1, sizeof *nd);
        if (!nd) {
          st = fail(c, WHAM_ERR_NO_MEMORY, line, "out of memory while parsing");
          break;
        }
        nd->line = line;
        if (ev.type == YAML_SCALAR_EVENT) {
          nd->type = N_SCALAR;
          nd->plain = ev.data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
          nd->len = ev.data.scalar.length;
          nd->str = wham_malloc(nd->len + 1);
          if (!nd->str) {
            wham_free(nd);
            st = fail(c, WHAM_ERR_NO_MEMORY, line, "out of memory while parsing");
            break;
          }
          memcpy(nd->str, ev.data.scalar.value, nd->len);
          nd->str[nd->len] = '\0';
        } else {
          nd->type = ev.type == YAML_SEQUENCE_START_EVENT ? N_SEQ : N_MAP;
        }
        /* A list or mapping that is the value of a key starts, for the
         * user, on the line of its key (libyaml marks its first item). */
        if (nd->type != N_SCALAR && depth > 0 && stack[depth - 1]->type == N_MAP && stack[depth - 1]->n % 2 == 1)
          nd->line = stack[depth - 1]->kid[stack[depth - 1]->n - 1]->line;
        if (depth == 0) {
          top = nd; /* the one top node: a second document is refused above */
        } else if (!node_append(stack[depth - 1], nd)) {
          node_free(nd);
          st = fail(c, WHAM_ERR_NO_MEMORY, line, "out of memory while parsing");
          break;
        }
        if (nd->type != N_SCALAR) {
          if (depth == SCENE_MAX_DEPTH) {
            st = fail(c, WHAM_ERR_PARSE, line, "lists and mappings nest deeper than %d levels", SCENE_MAX_DEPTH);
            break;
          }
          stack[depth++] = nd;
        }
        break;
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT:
        if (depth > 0) depth--;
        break;
      default:
        break;
    }
    yaml_event_delete(&ev);
  }
  yaml_parser_delete(&parser);
  if (st != WHAM_OK) {
    node_free(top);
    return st;
  }
  if (!top) return fail(c, WHAM_ERR_PARSE, 0, "the file is empty (it holds no YAML document)");
  *root = top;
  return WHAM_OK;
}

/* ------------------------------------------------------------------ */
/* Reading values                                                       */

static const char *type_name(const node *n) {
  switch (n->type) {
    case N_SCALAR:
      if (n->plain && (n->len == 0 || strcmp(n->str, "~") == 0 || strcmp(n->str, "null") == 0)) return "nothing";
      return n->plain ? "a single value" : "quoted text";
    case N_SEQ: return "a list";
    case N_MAP: return "a mapping";
  }
  return "a value";
}

static bool is_null(const node *n) {
  return n->type == N_SCALAR && n->plain &&
         (n->len == 0 || strcmp(n->str, "~") == 0 || strcmp(n->str, "null") == 0 ||
          strcmp(n->str, "Null") == 0 || strcmp(n->str, "NULL") == 0);
}

/* Check that n is a mapping whose keys are plain scalars from `allowed`
 * (NULL-terminated), each at most once. */
static wham_status check_map(ctx *c, const node *n, const char *path, const char *const *allowed) {
  const char *where = path[0] ? path : "the scene file";
  if (n->type != N_MAP) {
    if (is_null(n)) return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: is empty; expected a mapping of keys", where);
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: expected a mapping of keys, found %s", where, type_name(n));
  }
  for (int i = 0; i < n->n; i += 2) {
    const node *k = n->kid[i];
    if (k->type != N_SCALAR)
      return fail(c, WHAM_ERR_INVALID_SCENE, k->line, "%s: a key must be a plain word, found %s", where, type_name(k));
    bool known = false;
    for (int a = 0; allowed[a]; a++)
      if (strcmp(k->str, allowed[a]) == 0) known = true;
    if (!known || strlen(k->str) != k->len) {
      char list[200] = "";
      size_t used = 0;
      for (int a = 0; allowed[a] && used < sizeof list; a++)
        used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", a ? ", " : "", allowed[a]);
      return fail(c, WHAM_ERR_INVALID_SCENE, k->line, "%s%sunknown key '%.60s' (expected one of: %s)", path,
                  path[0] ? ": " : "", k->str, list);
    }
    for (int j = 0; j < i; j += 2)
      if (strcmp(n->kid[j]->str, k->str) == 0)
        return fail(c, WHAM_ERR_INVALID_SCENE, k->line, "%s%skey '%s' appears twice (first on line %d)", path,
                    path[0] ? ": " : "", k->str, n->kid[j]->line);
  }
  return WHAM_OK;
}

/* Value of key in a mapping already passed through check_map, or NULL. */
static const node *map_get(const node *map, const char *key) {
  for (int i = 0; i < map->n; i += 2)
    if (strcmp(map->kid[i]->str, key) == 0) return map->kid[i + 1];
  return NULL;
}

static wham_status missing(ctx *c, const node *map, const char *path, const char *key) {
  if (path[0])
    return fail(c, WHAM_ERR_INVALID_SCENE, map->line, "%s: the required key '%s' is missing", path, key);
  return fail(c, WHAM_ERR_INVALID_SCENE, map->line, "the required key '%s' is missing", key);
}

static bool is_digit(char ch) { return ch >= '0' && ch <= '9'; }

/* A decimal number as YAML writes one: [-+]? digits [. digits] [e[-+]digits],
 * with digits on at least one side of the point. */
static bool decimal_syntax(const char *s) {
  const char *p = s;
  if (*p == '+' || *p == '-') p++;
  int before = 0, after = 0;
  while (is_digit(*p)) p++, before++;
  if (*p == '.') {
    p++;
    while (is_digit(*p)) p++, after++;
  }
  if (before + after == 0) return false;
  if (*p == 'e' || *p == 'E') {
    p++;
    if (*p == '+' || *p == '-') p++;
    if (!is_digit(*p)) return false;
    while (is_digit(*p)) p++;
  }
  return *p == '\0';
}

static bool names_non_finite(const char *s) {
  const char *p = s;
  if (*p == '+' || *p == '-') p++;
  if (*p == '.') p++;
  static const char *const words[] = {"nan", "NaN", "NAN", "inf", "Inf", "INF", "infinity", "Infinity", NULL};
  for (int i = 0; words[i]; i++)
    if (strcmp(p, words[i]) == 0) return true;
  return false;
}

static wham_status get_num(ctx *c, const node *n, const char *path, double *out) {
  if (n->type != N_SCALAR)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: expected a number, found %s", path, type_name(n));
  if (is_null(n)) return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: expected a number, found nothing", path);
  if (!n->plain)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: expected a number, found the quoted text \"%.40s\"", path,
                n->str);
  if (names_non_finite(n->str))
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: '%s' is not a finite number (NaN and infinity are refused)",
                path, n->str);
  if (strlen(n->str) != n->len || !decimal_syntax(n->str))
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: '%.40s' is not a decimal number", path, n->str);
  /* strtod reads the decimal point of the current locale (LC_NUMERIC);
   * YAML's is always '.', so put the locale's in its place. */
  char buf[160];
  const char *dp = localeconv()->decimal_point;
  size_t dl = dp && dp[0] ? strlen(dp) : 1, o = 0;
  if (n->len + dl >= sizeof buf)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: the number '%.40s...' is too long", path, n->str);
  for (const char *q = n->str; *q; q++) {
    if (*q == '.' && dp && dp[0]) {
      memcpy(buf + o, dp, dl);
      o += dl;
    } else {
      buf[o++] = *q;
    }
  }
  buf[o] = '\0';
  char *end;
  double v = strtod(buf, &end);
  if (*end != '\0')
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: '%.40s' could not be read as a number", path, n->str);
  if (!isfinite(v))
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: '%.40s' is out of the range of a double", path, n->str);
  *out = v;
  return WHAM_OK;
}

/* A non-negative integer up to `max`. */
static wham_status get_uint(ctx *c, const node *n, const char *path, uint64_t max, uint64_t *out) {
  if (n->type != N_SCALAR || !n->plain || is_null(n))
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: expected a whole number, found %s", path, type_name(n));
  const char *p = n->str;
  if (*p == '+') p++;
  bool digits = *p != '\0';
  for (const char *q = p; *q; q++)
    if (!is_digit(*q)) digits = false;
  if (!digits || strlen(n->str) != n->len) {
    if (n->str[0] == '-' && decimal_syntax(n->str))
      return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: must be a whole number >= 0, found %.40s", path, n->str);
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: '%.40s' is not a whole number", path, n->str);
  }
  errno = 0;
  unsigned long long v = strtoull(p, NULL, 10);
  if (errno == ERANGE || v > max)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: %.40s is too large (at most %llu)", path, n->str,
                (unsigned long long)max);
  *out = (uint64_t)v;
  return WHAM_OK;
}

/* A list of exactly k numbers; `shape` shows the user what is meant. */
static wham_status get_nums(ctx *c, const node *n, const char *path, int k, const char *shape, double *out) {
  if (n->type != N_SEQ)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: expected a list %s, found %s", path, shape, type_name(n));
  if (n->n != k)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: expected a list of %d numbers %s, found %d item%s", path, k,
                shape, n->n, n->n == 1 ? "" : "s");
  for (int i = 0; i < k; i++) {
    char sub[128];
    snprintf(sub, sizeof sub, "%s[%d]", path, i);
    wham_status st = get_num(c, n->kid[i], sub, &out[i]);
    if (st) return st;
  }
  return WHAM_OK;
}

static wham_status get_polygon(ctx *c, const node *n, const char *path, wham_polygon *poly) {
  if (n->type != N_SEQ)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: expected a polygon, a list of vertices [[x, y], ...], found %s",
                path, type_name(n));
  if (n->n > WHAM_MAX_VERTS)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: the polygon has %d vertices; wham supports at most %d", path, n->n,
                WHAM_MAX_VERTS);
  if (n->n < 3)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "%s: a polygon needs at least 3 vertices, found %d", path, n->n);
  memset(poly, 0, sizeof *poly);
  poly->n = n->n;
  for (int i = 0; i < n->n; i++) {
    char sub[96];
    double xy[2];
    snprintf(sub, sizeof sub, "%s[%d]", path, i);
    wham_status st = get_nums(c, n->kid[i], sub, 2, "[x, y]", xy);
    if (st) return st;
    poly->v[i] = wham_v2(xy[0], xy[1]);
  }
  return WHAM_OK;
}

static wham_status get_pose(ctx *c, const node *n, const char *path, wham_pose *pose) {
  double v[3];
  wham_status st = get_nums(c, n, path, 3, "[x, y, phi]", v);
  if (st) return st;
  pose->x = v[0];
  pose->y = v[1];
  pose->phi = v[2];
  return WHAM_OK;
}

/* Read an angle given either as `key` [rad] or as `key_deg` [deg] (both is an
 * error); `k` numbers (k = 1: a single number). Returns the node read, or
 * NULL when neither key is present. */
static wham_status get_angles(ctx *c, const node *map, const char *path, const char *key, int k, const char *shape,
                              double *out, const node **found) {
  char deg_key[32], sub[96];
  snprintf(deg_key, sizeof deg_key, "%s_deg", key);
  const node *r = map_get(map, key), *d = map_get(map, deg_key);
  *found = NULL;
  if (r && d) {
    snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", deg_key);
    return fail(c, WHAM_ERR_INVALID_SCENE, d->line, "%s: give either '%s' (radians) or '%s' (degrees), not both", sub,
                key, deg_key);
  }
  const node *n = r ? r : d;
  if (!n) return WHAM_OK;
  snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", r ? key : deg_key);
  wham_status st = k == 1 ? get_num(c, n, sub, out) : get_nums(c, n, sub, k, shape, out);
  if (st) return st;
  if (d)
    for (int i = 0; i < k; i++) out[i] *= WHAM_PI / 180.0;
  *found = n;
  return WHAM_OK;
}

/* ------------------------------------------------------------------ */
/* Walking the tree                                                     */

static const char *const top_keys[] = {"name", "gravity", "tilt", "tilt_deg", "palm", "fingers", "object", "goal",
                                       "friction", "statics", "planner", "trajectory", "plant", NULL};
static const char *const finger_keys[] = {"joint", "mass", "inertia", "link", "angle", "angle_deg", "limits",
                                          "limits_deg", "torque_limit", NULL};
static const char *const fingers_keys[] = {"left", "right", NULL};
static const char *const object_keys[] = {"polygon", "mass", "pose", "inertia", NULL};
static const char *const goal_keys[] = {"pose", "tolerance", NULL};
static const char *const friction_keys[] = {"bounds", "nominal", NULL};
static const char *const statics_keys[] = {"f_min", NULL};
static const char *const planner_keys[] = {"seed", "max_iterations", "joint_speed", "goal_share", NULL};
static const char *const trajectory_keys[] = {"tau_margin", "tau_caging", "segment_time", "dt", NULL};
static const char *const plant_keys[] = {"dt", "kp", "kd", NULL};

/* Read an optional number: leaves *out (the default) when the key is absent. */
static wham_status opt_num(ctx *c, const node *map, const char *path, const char *key, int field, double *out) {
  const node *n = map_get(map, key);
  if (!n) return WHAM_OK;
  char sub[96];
  snprintf(sub, sizeof sub, "%s.%s", path, key);
  c->lines[field] = n->line;
  return get_num(c, n, sub, out);
}

static wham_status read_finger(ctx *c, const node *map, int side, wham_finger *f, bool *inertia_given) {
  const char *path = side == WHAM_LEFT ? "fingers.left" : "fingers.right";
  char sub[96];
  wham_status st = check_map(c, map, path, finger_keys);
  if (st) return st;
  static const char *const required[] = {"joint", "link", "mass", "torque_limit", NULL};
  for (int i = 0; required[i]; i++)
    if (!map_get(map, required[i])) return missing(c, map, path, required[i]);
  f->present = true;

  const node *n = map_get(map, "joint");
  double xy[2];
  snprintf(sub, sizeof sub, "%s.joint", path);
  c->lines[F_FINGER(side, FJ_JOINT)] = n->line;
  if ((st = get_nums(c, n, sub, 2, "[x, y]", xy))) return st;
  f->joint = wham_v2(xy[0], xy[1]);

  n = map_get(map, "link");
  snprintf(sub, sizeof sub, "%s.link", path);
  c->lines[F_FINGER(side, FJ_LINK)] = n->line;
  if ((st = get_polygon(c, n, sub, &f->link))) return st;

  n = map_get(map, "mass");
  snprintf(sub, sizeof sub, "%s.mass", path);
  c->lines[F_FINGER(side, FJ_MASS)] = n->line;
  if ((st = get_num(c, n, sub, &f->mass))) return st;

  *inertia_given = false;
  if ((n = map_get(map, "inertia"))) {
    snprintf(sub, sizeof sub, "%s.inertia", path);
    c->lines[F_FINGER(side, FJ_INERTIA)] = n->line;
    if ((st = get_num(c, n, sub, &f->inertia))) return st;
    *inertia_given = true;
  }

  const node *found;
  if ((st = get_angles(c, map, path, "angle", 1, "", &f->angle, &found))) return st;
  if (!found) return missing(c, map, path, "angle");
  c->lines[F_FINGER(side, FJ_ANGLE)] = found->line;
  if ((st = get_angles(c, map, path, "limits", 2, "[lower, upper]", f->limits, &found))) return st;
  if (!found) return missing(c, map, path, "limits");
  c->lines[F_FINGER(side, FJ_LIMITS)] = found->line;

  n = map_get(map, "torque_limit");
  snprintf(sub, sizeof sub, "%s.torque_limit", path);
  c->lines[F_FINGER(side, FJ_TORQUE)] = n->line;
  return get_num(c, n, sub, &f->torque_limit);
}

/* Walk the top mapping into s (which holds the defaults). Fills the derived
 * values (centroid frame, centroid poses, com, inertias, g_eff). */
static wham_status read_scene(ctx *c, const node *root, wham_scene *s) {
  wham_status st = check_map(c, root, "", top_keys);
  if (st) return st;
  c->lines[F_ROOT] = root->line;
  static const char *const required[] = {"name", "palm", "object", "goal", "friction", NULL};
  for (int i = 0; required[i]; i++)
    if (!map_get(root, required[i])) return missing(c, root, "", required[i]);

  /* name */
  const node *n = map_get(root, "name");
  c->lines[F_NAME] = n->line;
  if (n->type != N_SCALAR) return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "name: expected a word, found %s", type_name(n));
  if (is_null(n)) return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "name: must not be empty");
  if (n->len >= sizeof s->name || strlen(n->str) != n->len)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "name: must be at most %d characters of text",
                (int)sizeof s->name - 1);
  memcpy(s->name, n->str, n->len + 1);

  /* gravity and tilt */
  if ((n = map_get(root, "gravity"))) {
    c->lines[F_GRAVITY] = n->line;
    if ((st = get_num(c, n, "gravity", &s->gravity))) return st;
  }
  const node *found;
  if ((st = get_angles(c, root, "", "tilt", 1, "", &s->tilt, &found))) return st;
  if (found) c->lines[F_TILT] = found->line;

  /* palm */
  n = map_get(root, "palm");
  c->lines[F_PALM] = n->line;
  if (n->type != N_SEQ)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "palm: expected a list of polygons, found %s", type_name(n));
  if (n->n > WHAM_MAX_PALM)
    return fail(c, WHAM_ERR_INVALID_SCENE, n->line, "palm: %d polygons; wham supports at most %d", n->n, WHAM_MAX_PALM);
  s->n_palm = n->n;
  for (int i = 0; i < n->n; i++) {
    char sub[32];
    snprintf(sub, sizeof sub, "palm[%d]", i);
    c->lines[F_PALM_0 + i] = n->kid[i]->line;
    if ((st = get_polygon(c, n->kid[i], sub, &s->palm[i]))) return st;
  }

  /* fingers */
  bool finger_inertia[2] = {false, false};
  if ((n = map_get(root, "fingers"))) {
    c->lines[F_FINGERS] = n->line;
    if ((st = check_map(c, n, "fingers", fingers_keys))) return st;
    const node *f;
    if ((f = map_get(n, "left")) && (st = read_finger(c, f, WHAM_LEFT, &s->finger[WHAM_LEFT], &finger_inertia[0])))
      return st;
    if ((f = map_get(n, "right")) && (st = read_finger(c, f, WHAM_RIGHT, &s->finger[WHAM_RIGHT], &finger_inertia[1])))
      return st;
  }

  /* object (read in the file's frame; converted below) */
  n = map_get(root, "object");
  c->lines[F_OBJECT] = n->line;
  if ((st = check_map(c, n, "object", object_keys))) return st;
  static const char *const obj_required[] = {"polygon", "mass", "pose", NULL};
  for (int i = 0; obj_required[i]; i++)
    if (!map_get(n, obj_required[i])) return missing(c, n, "object", obj_required[i]);
  wham_polygon file_poly;
  wham_pose frame_pose;
  const node *v = map_get(n, "polygon");
  c->lines[F_OBJ_POLYGON] = v->line;
  if ((st = get_polygon(c, v, "object.polygon", &file_poly))) return st;
  v = map_get(n, "mass");
  c->lines[F_OBJ_MASS] = v->line;
  if ((st = get_num(c, v, "object.mass", &s->object.mass))) return st;
  v = map_get(n, "pose");
  c->lines[F_OBJ_POSE] = v->line;
  if ((st = get_pose(c, v, "object.pose", &frame_pose))) return st;
  bool object_inertia = false;
  if ((v = map_get(n, "inertia"))) {
    c->lines[F_OBJ_INERTIA] = v->line;
    if ((st = get_num(c, v, "object.inertia", &s->object.inertia))) return st;
    object_inertia = true;
  }

  /* goal */
  n = map_get(root, "goal");
  if ((st = check_map(c, n, "goal", goal_keys))) return st;
  if (!(v = map_get(n, "pose"))) return missing(c, n, "goal", "pose");
  wham_pose goal_frame;
  c->lines[F_GOAL_POSE] = v->line;
  if ((st = get_pose(c, v, "goal.pose", &goal_frame))) return st;
  if ((v = map_get(n, "tolerance"))) {
    c->lines[F_GOAL_TOL] = v->line;
    if ((st = get_nums(c, v, "goal.tolerance", 3, "[dx, dy, dphi]", s->goal.tolerance))) return st;
  }

  /* friction */
  n = map_get(root, "friction");
  if ((st = check_map(c, n, "friction", friction_keys))) return st;
  if (!(v = map_get(n, "bounds"))) return missing(c, n, "friction", "bounds");
  double mu[2];
  c->lines[F_MU_BOUNDS] = v->line;
  if ((st = get_nums(c, v, "friction.bounds", 2, "[mu_min, mu_max]", mu))) return st;
  s->friction.mu_min = mu[0];
  s->friction.mu_max = mu[1];
  s->friction.nominal = mu[0];
  if ((st = opt_num(c, n, "friction", "nominal", F_MU_NOMINAL, &s->friction.nominal))) return st;

  /* parameters of the phases */
  if ((n = map_get(root, "statics"))) {
    if ((st = check_map(c, n, "statics", statics_keys))) return st;
    if ((st = opt_num(c, n, "statics", "f_min", F_F_MIN, &s->statics.f_min))) return st;
  }
  if ((n = map_get(root, "planner"))) {
    if ((st = check_map(c, n, "planner", planner_keys))) return st;
    if ((v = map_get(n, "seed"))) {
      c->lines[F_SEED] = v->line;
      if ((st = get_uint(c, v, "planner.seed", UINT64_MAX, &s->planner.seed))) return st;
    }
    if ((v = map_get(n, "max_iterations"))) {
      uint64_t it;
      c->lines[F_MAX_ITER] = v->line;
      if ((st = get_uint(c, v, "planner.max_iterations", 1000000000u, &it))) return st;
      s->planner.max_iterations = (int)it;
    }
    if ((st = opt_num(c, n, "planner", "joint_speed", F_JOINT_SPEED, &s->planner.joint_speed))) return st;
    if ((st = opt_num(c, n, "planner", "goal_share", F_GOAL_SHARE, &s->planner.goal_share))) return st;
  }
  if ((n = map_get(root, "trajectory"))) {
    if ((st = check_map(c, n, "trajectory", trajectory_keys))) return st;
    if ((st = opt_num(c, n, "trajectory", "tau_margin", F_TAU_MARGIN, &s->trajectory.tau_margin))) return st;
    if ((st = opt_num(c, n, "trajectory", "tau_caging", F_TAU_CAGING, &s->trajectory.tau_caging))) return st;
    if ((st = opt_num(c, n, "trajectory", "segment_time", F_SEG_TIME, &s->trajectory.segment_time))) return st;
    if ((st = opt_num(c, n, "trajectory", "dt", F_TRAJ_DT, &s->trajectory.dt))) return st;
  }
  if ((n = map_get(root, "plant"))) {
    if ((st = check_map(c, n, "plant", plant_keys))) return st;
    if ((st = opt_num(c, n, "plant", "dt", F_PLANT_DT, &s->plant.dt))) return st;
    if ((st = opt_num(c, n, "plant", "kp", F_KP, &s->plant.kp))) return st;
    if ((st = opt_num(c, n, "plant", "kd", F_KD, &s->plant.kd))) return st;
  }

  /* Derived values. A polygon that fails its check gives meaningless ones
   * here, but validation refuses that polygon before it looks at them. */
  s->g_eff = s->gravity * cos(s->tilt);
  for (int i = 0; i < 2; i++) {
    wham_finger *f = &s->finger[i];
    if (!f->present) continue;
    f->com = wham_polygon_centroid(&f->link);
    if (!finger_inertia[i]) f->inertia = wham_polygon_inertia_about(&f->link, f->mass, wham_v2(0.0, 0.0));
  }
  wham_vec2 cen = wham_polygon_centroid(&file_poly);
  s->object.frame_offset = cen;
  s->object.polygon = wham_polygon_translate(&file_poly, wham_scale(-1.0, cen));
  if (!object_inertia) s->object.inertia = wham_polygon_inertia(&s->object.polygon, s->object.mass);
  s->object.pose = wham_scene_pose_from_frame(s, frame_pose);
  s->goal.pose = wham_scene_pose_from_frame(s, goal_frame);
  return WHAM_OK;
}

/* ------------------------------------------------------------------ */
/* Validation                                                           */

#define LINE(f) (c->lines[(f)])

static wham_status check_polygon(ctx *c, const wham_polygon *p, const char *path, int line) {
  if (p->n > WHAM_MAX_VERTS)
    return fail(c, WHAM_ERR_INVALID_SCENE, line, "%s: the polygon has %d vertices; wham supports at most %d", path, p->n,
                WHAM_MAX_VERTS);
  wham_polygon_defect d = wham_polygon_check(p);
  if (d != WHAM_POLYGON_OK) return fail(c, WHAM_ERR_INVALID_SCENE, line, "%s: %s", path, wham_polygon_defect_str(d));
  return WHAM_OK;
}

static wham_status check_positive(ctx *c, double v, const char *path, const char *unit, int line) {
  if (!isfinite(v)) return fail(c, WHAM_ERR_INVALID_SCENE, line, "%s: is not a finite number", path);
  if (!(v > 0.0)) return fail(c, WHAM_ERR_INVALID_SCENE, line, "%s: must be positive, found %g %s", path, v, unit);
  return WHAM_OK;
}

static wham_status check_non_negative(ctx *c, double v, const char *path, const char *unit, int line) {
  if (!isfinite(v)) return fail(c, WHAM_ERR_INVALID_SCENE, line, "%s: is not a finite number", path);
  if (v < 0.0) return fail(c, WHAM_ERR_INVALID_SCENE, line, "%s: must not be negative, found %g %s", path, v, unit);
  return WHAM_OK;
}

static wham_status check_finite(ctx *c, const double *v, int k, const char *path, int line) {
  for (int i = 0; i < k; i++)
    if (!isfinite(v[i])) return fail(c, WHAM_ERR_INVALID_SCENE, line, "%s: holds a value that is not a finite number", path);
  return WHAM_OK;
}

static double polygon_scale(const wham_polygon *p) {
  double s = 0.0;
  for (int i = 0; i < p->n; i++) {
    double r = wham_norm(p->v[i]);
    if (r > s) s = r;
  }
  return s;
}

static wham_status check_finger(ctx *c, const wham_finger *f, int side) {
  const char *name = side == WHAM_LEFT ? "fingers.left" : "fingers.right";
  char path[64];
  wham_status st;
  double joint[2] = {f->joint.x, f->joint.y};
  snprintf(path, sizeof path, "%s.joint", name);
  if ((st = check_finite(c, joint, 2, path, LINE(F_FINGER(side, FJ_JOINT))))) return st;
  snprintf(path, sizeof path, "%s.link", name);
  if ((st = check_polygon(c, &f->link, path, LINE(F_FINGER(side, FJ_LINK))))) return st;
  snprintf(path, sizeof path, "%s.mass", name);
  if ((st = check_positive(c, f->mass, path, "kg", LINE(F_FINGER(side, FJ_MASS))))) return st;
  snprintf(path, sizeof path, "%s.inertia", name);
  if ((st = check_positive(c, f->inertia, path, "kg m^2", LINE(F_FINGER(side, FJ_INERTIA))))) return st;
  snprintf(path, sizeof path, "%s.limits", name);
  int lim_line = LINE(F_FINGER(side, FJ_LIMITS));
  if ((st = check_finite(c, f->limits, 2, path, lim_line))) return st;
  if (!(f->limits[0] < f->limits[1]))
    return fail(c, WHAM_ERR_INVALID_SCENE, lim_line,
                "%s: the limits are not ordered; the lower limit %g rad must be below the upper %g rad", path,
                f->limits[0], f->limits[1]);
  snprintf(path, sizeof path, "%s.angle", name);
  int ang_line = LINE(F_FINGER(side, FJ_ANGLE));
  if ((st = check_finite(c, &f->angle, 1, path, ang_line))) return st;
  if (f->angle < f->limits[0] || f->angle > f->limits[1])
    return fail(c, WHAM_ERR_INVALID_SCENE, ang_line,
                "%s: the initial angle %g rad (%g deg) lies outside the joint limits [%g, %g] rad ([%g, %g] deg)",
                path, f->angle, f->angle * 180.0 / WHAM_PI, f->limits[0], f->limits[1], f->limits[0] * 180.0 / WHAM_PI,
                f->limits[1] * 180.0 / WHAM_PI);
  snprintf(path, sizeof path, "%s.torque_limit", name);
  if ((st = check_positive(c, f->torque_limit, path, "N m", LINE(F_FINGER(side, FJ_TORQUE))))) return st;
  /* derived value, for scenes built in code */
  wham_vec2 com = wham_polygon_centroid(&f->link);
  double tol = 1e-9 * polygon_scale(&f->link);
  if (!(wham_norm(wham_sub(com, f->com)) <= tol))
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_FINGER(side, FJ_LINK)),
                "%s.com: must be the centroid of the link polygon (%g, %g) m", name, com.x, com.y);
  /* parallel axis theorem: about the joint at least the inertia of a point
   * mass at the com */
  double point = f->mass * wham_dot(f->com, f->com);
  if (!(f->inertia > point))
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_FINGER(side, FJ_INERTIA)),
                "%s.inertia: %g kg m^2 about the joint is not above %g kg m^2, that of the mass at the link's "
                "centroid alone (parallel axis theorem)",
                name, f->inertia, point);
  return WHAM_OK;
}

static wham_status validate(ctx *c, const wham_scene *s) {
  wham_status st;
  if (s->name[0] == '\0' || memchr(s->name, '\0', sizeof s->name) == NULL)
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_NAME), "name: must be a non-empty text of at most %d characters",
                (int)sizeof s->name - 1);
  if ((st = check_non_negative(c, s->gravity, "gravity", "m/s^2", LINE(F_GRAVITY)))) return st;
  if ((st = check_finite(c, &s->tilt, 1, "tilt", LINE(F_TILT)))) return st;
  if (fabs(s->tilt) > 0.5 * WHAM_PI)
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_TILT),
                "tilt: %g rad is steeper than a horizontal plane; |tilt| must be at most 90 degrees", s->tilt);
  if (!(fabs(s->g_eff - s->gravity * cos(s->tilt)) <= 1e-12 * (1.0 + s->gravity)))
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_GRAVITY), "g_eff: must equal gravity*cos(tilt) = %g m/s^2",
                s->gravity * cos(s->tilt));

  if (s->n_palm < 0 || s->n_palm > WHAM_MAX_PALM)
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_PALM), "palm: %d polygons; wham supports 0 to %d", s->n_palm, WHAM_MAX_PALM);
  for (int i = 0; i < s->n_palm; i++) {
    char path[32];
    snprintf(path, sizeof path, "palm[%d]", i);
    if ((st = check_polygon(c, &s->palm[i], path, LINE(F_PALM_0 + i)))) return st;
  }
  for (int i = 0; i < 2; i++)
    if (s->finger[i].present && (st = check_finger(c, &s->finger[i], i))) return st;
  if (s->n_palm == 0 && !s->finger[0].present && !s->finger[1].present)
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_PALM),
                "palm: the scene has no bodies; give at least one palm polygon or a finger");

  if ((st = check_polygon(c, &s->object.polygon, "object.polygon", LINE(F_OBJ_POLYGON)))) return st;
  wham_vec2 oc = wham_polygon_centroid(&s->object.polygon);
  if (!(wham_norm(oc) <= 1e-9 * polygon_scale(&s->object.polygon) + 1e-15))
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_OBJ_POLYGON),
                "object.polygon: must be stored about its centroid, which lies at (%g, %g) m", oc.x, oc.y);
  double off[2] = {s->object.frame_offset.x, s->object.frame_offset.y};
  if ((st = check_finite(c, off, 2, "object.frame_offset", LINE(F_OBJ_POLYGON)))) return st;
  if ((st = check_positive(c, s->object.mass, "object.mass", "kg", LINE(F_OBJ_MASS)))) return st;
  if ((st = check_positive(c, s->object.inertia, "object.inertia", "kg m^2", LINE(F_OBJ_INERTIA)))) return st;
  double pose[3] = {s->object.pose.x, s->object.pose.y, s->object.pose.phi};
  if ((st = check_finite(c, pose, 3, "object.pose", LINE(F_OBJ_POSE)))) return st;

  double goal[3] = {s->goal.pose.x, s->goal.pose.y, s->goal.pose.phi};
  if ((st = check_finite(c, goal, 3, "goal.pose", LINE(F_GOAL_POSE)))) return st;
  for (int i = 0; i < 3; i++)
    if ((st = check_positive(c, s->goal.tolerance[i], "goal.tolerance", i < 2 ? "m" : "rad", LINE(F_GOAL_TOL))))
      return st;

  double mu[3] = {s->friction.mu_min, s->friction.mu_max, s->friction.nominal};
  if ((st = check_finite(c, mu, 2, "friction.bounds", LINE(F_MU_BOUNDS)))) return st;
  if (mu[0] < 0.0)
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_MU_BOUNDS),
                "friction.bounds: a friction coefficient cannot be negative, found mu_min = %g", mu[0]);
  if (mu[0] > mu[1])
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_MU_BOUNDS),
                "friction.bounds: mu_min = %g is above mu_max = %g; write [mu_min, mu_max]", mu[0], mu[1]);
  int nominal_line = LINE(F_MU_NOMINAL) ? LINE(F_MU_NOMINAL) : LINE(F_MU_BOUNDS);
  if ((st = check_finite(c, &mu[2], 1, "friction.nominal", nominal_line))) return st;
  if (mu[2] < mu[0] || mu[2] > mu[1])
    return fail(c, WHAM_ERR_INVALID_SCENE, nominal_line,
                "friction.nominal: mu* = %g lies outside the friction bounds [%g, %g]", mu[2], mu[0], mu[1]);

  if ((st = check_positive(c, s->statics.f_min, "statics.f_min", "N", LINE(F_F_MIN)))) return st;
  if (s->planner.max_iterations <= 0)
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_MAX_ITER), "planner.max_iterations: must be positive, found %d",
                s->planner.max_iterations);
  if ((st = check_positive(c, s->planner.joint_speed, "planner.joint_speed", "rad/s", LINE(F_JOINT_SPEED)))) return st;
  if (!isfinite(s->planner.goal_share) || !(s->planner.goal_share > 0.0) || s->planner.goal_share > 1.0)
    return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_GOAL_SHARE),
                "planner.goal_share: must lie in (0, 1] (a share of the goal tolerance), found %g",
                s->planner.goal_share);
  if ((st = check_non_negative(c, s->trajectory.tau_margin, "trajectory.tau_margin", "N m", LINE(F_TAU_MARGIN))))
    return st;
  if ((st = check_non_negative(c, s->trajectory.tau_caging, "trajectory.tau_caging", "N m", LINE(F_TAU_CAGING))))
    return st;
  if ((st = check_positive(c, s->trajectory.segment_time, "trajectory.segment_time", "s", LINE(F_SEG_TIME)))) return st;
  if ((st = check_positive(c, s->trajectory.dt, "trajectory.dt", "s", LINE(F_TRAJ_DT)))) return st;
  if ((st = check_positive(c, s->plant.dt, "plant.dt", "s", LINE(F_PLANT_DT)))) return st;
  if ((st = check_non_negative(c, s->plant.kp, "plant.kp", "N m/rad", LINE(F_KP)))) return st;
  if ((st = check_non_negative(c, s->plant.kd, "plant.kd", "N m s/rad", LINE(F_KD)))) return st;

  /* No penetration at the initial configuration. */
  wham_polygon obj = wham_polygon_transform(&s->object.polygon, s->object.pose);
  for (int i = 0; i < s->n_palm; i++) {
    double d = wham_polygon_penetration(&obj, &s->palm[i]);
    if (d > SCENE_PENETRATION_TOL)
      return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_OBJ_POSE),
                  "object.pose: at the initial pose the object penetrates palm[%d] by %.3g mm", i, 1e3 * d);
  }
  for (int i = 0; i < 2; i++) {
    const wham_finger *f = &s->finger[i];
    if (!f->present) continue;
    wham_pose lp = {f->joint.x, f->joint.y, f->angle};
    wham_polygon link = wham_polygon_transform(&f->link, lp);
    double d = wham_polygon_penetration(&obj, &link);
    if (d > SCENE_PENETRATION_TOL)
      return fail(c, WHAM_ERR_INVALID_SCENE, LINE(F_OBJ_POSE),
                  "object.pose: at the initial configuration the object penetrates the %s finger's link by %.3g mm "
                  "(see also fingers.%s.angle on line %d)",
                  i == WHAM_LEFT ? "left" : "right", 1e3 * d, i == WHAM_LEFT ? "left" : "right",
                  LINE(F_FINGER(i, FJ_ANGLE)));
  }
  return WHAM_OK;
}

/* ------------------------------------------------------------------ */
/* Public functions                                                     */

wham_scene wham_scene_default(void) {
  wham_scene s;
  memset(&s, 0, sizeof s);
  s.gravity = 9.81;
  s.tilt = 0.0;
  s.g_eff = s.gravity;
  s.goal.tolerance[0] = 0.01;
  s.goal.tolerance[1] = 0.01;
  s.goal.tolerance[2] = 0.05;
  s.statics.f_min = 0.001;
  s.planner.seed = 1;
  s.planner.max_iterations = 500;
  s.planner.joint_speed = 0.5;
  s.planner.goal_share = 1.0;
  s.trajectory.tau_margin = 2.0;
  s.trajectory.tau_caging = 0.5;
  s.trajectory.segment_time = 0.5;
  s.trajectory.dt = 0.001;
  s.plant.dt = 0.001;
  s.plant.kp = 60.0;
  s.plant.kd = 1.5;
  return s;
}

wham_status wham_scene_validate(const wham_scene *scene, wham_error *err) {
  if (err) memset(err, 0, sizeof *err);
  ctx c;
  memset(&c, 0, sizeof c);
  c.err = err;
  c.file = scene ? scene->path : "";
  if (!scene) return fail(&c, WHAM_ERR_INVALID_ARG, 0, "no scene given");
  return validate(&c, scene);
}

wham_status wham_scene_load_string(const char *text, size_t len, const char *name, wham_scene *scene, wham_error *err) {
  if (err) memset(err, 0, sizeof *err);
  ctx *c = wham_calloc(1, sizeof *c);
  wham_scene *s = wham_calloc(1, sizeof *s);
  wham_status st = WHAM_OK;
  if (scene) memset(scene, 0, sizeof *scene);
  if (!c || !s) {
    wham_free(c);
    wham_free(s);
    if (err) snprintf(err->message, sizeof err->message, "out of memory");
    return WHAM_ERR_NO_MEMORY;
  }
  c->err = err;
  c->file = name ? name : "";
  if (!text || !scene) {
    st = fail(c, WHAM_ERR_INVALID_ARG, 0, "no %s given", text ? "scene to fill" : "text");
  } else if (len > SCENE_MAX_BYTES) {
    st = fail(c, WHAM_ERR_PARSE, 0, "the file is %zu bytes; scene files may be at most %u bytes", len,
              SCENE_MAX_BYTES);
  } else {
    node *root = NULL;
    st = build_tree(c, text, len, &root);
    if (st == WHAM_OK) {
      *s = wham_scene_default();
      snprintf(s->path, sizeof s->path, "%s", c->file);
      st = read_scene(c, root, s);
      if (st == WHAM_OK) st = validate(c, s);
    }
    node_free(root);
  }
  if (st == WHAM_OK) *scene = *s;
  wham_free(s);
  wham_free(c);
  return st;
}

wham_status wham_scene_load(const char *path, wham_scene *scene, wham_error *err) {
  if (err) memset(err, 0, sizeof *err);
  if (scene) memset(scene, 0, sizeof *scene);
  ctx c;
  memset(&c, 0, sizeof c);
  c.err = err;
  c.file = path ? path : "";
  if (!path || !scene) return fail(&c, WHAM_ERR_INVALID_ARG, 0, "no %s given", path ? "scene to fill" : "file name");
  FILE *fp = fopen(path, "rb");
  if (!fp) return fail(&c, WHAM_ERR_IO, 0, "cannot open the scene file: %s", strerror(errno));
  /* Read in growing chunks up to one byte past the bound, so that a larger
   * file is refused without reading it all. */
  size_t cap = 0, len = 0;
  char *buf = NULL;
  int read_errno = 0;
  bool bad = false;
  while (len <= SCENE_MAX_BYTES) {
    if (len == cap) {
      size_t ncap = cap ? 2 * cap : 8192;
      if (ncap > SCENE_MAX_BYTES + 1) ncap = SCENE_MAX_BYTES + 1;
      char *nb = wham_realloc(buf, ncap);
      if (!nb) {
        wham_free(buf);
        fclose(fp);
        return fail(&c, WHAM_ERR_NO_MEMORY, 0, "out of memory");
      }
      buf = nb;
      cap = ncap;
    }
    errno = 0;
    size_t got = fread(buf + len, 1, cap - len, fp);
    len += got;
    if (got == 0 || len < cap) {
      read_errno = errno;
      bad = ferror(fp) != 0;
      if (bad || feof(fp)) break;
    }
  }
  fclose(fp);
  if (bad) {
    wham_free(buf);
    return fail(&c, WHAM_ERR_IO, 0, "cannot read the scene file: %s", strerror(read_errno));
  }
  if (len > SCENE_MAX_BYTES) {
    wham_free(buf);
    return fail(&c, WHAM_ERR_PARSE, 0, "the file is larger than %u bytes; scene files are small", SCENE_MAX_BYTES);
  }
  wham_status st = wham_scene_load_string(buf, len, path, scene, err);
  wham_free(buf);
  return st;
}

wham_config wham_scene_initial_config(const wham_scene *scene) {
  wham_config q;
  memset(&q, 0, sizeof q);
  q.x = scene->object.pose.x;
  q.y = scene->object.pose.y;
  q.phi = scene->object.pose.phi;
  for (int i = 0; i < 2; i++) q.theta[i] = scene->finger[i].present ? scene->finger[i].angle : 0.0;
  return q;
}

wham_pose wham_scene_pose_from_frame(const wham_scene *scene, wham_pose frame_pose) {
  wham_vec2 c = wham_pose_apply(frame_pose, scene->object.frame_offset);
  wham_pose r = {c.x, c.y, frame_pose.phi};
  return r;
}

wham_pose wham_scene_pose_to_frame(const wham_scene *scene, wham_pose centroid_pose) {
  wham_vec2 d = wham_rotate(centroid_pose.phi, scene->object.frame_offset);
  wham_pose r = {centroid_pose.x - d.x, centroid_pose.y - d.y, centroid_pose.phi};
  return r;
}

void wham_scene_gravity_torques(const wham_scene *scene, const double theta[2], double g_h[2]) {
  for (int i = 0; i < 2; i++) {
    const wham_finger *f = &scene->finger[i];
    /* (c_i - p_i).x with c_i the com in the world: the x of R(theta) com */
    g_h[i] = f->present ? f->mass * scene->g_eff * wham_rotate(theta[i], f->com).x : 0.0;
  }
}

void wham_scene_gravity_wrench(const wham_scene *scene, double g_O[3]) {
  g_O[0] = 0.0;
  g_O[1] = -scene->object.mass * scene->g_eff;
  g_O[2] = 0.0;
}
