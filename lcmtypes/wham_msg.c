/* Validated decoding of the wham LCM types.
 *
 * The LCM wire format is big-endian and packed: an 8-byte fingerprint of the
 * top-level type, then the fields in declaration order (nested structs carry
 * no fingerprint); a string is an int32 length that counts the terminating
 * NUL, then the bytes and the NUL; a variable array is as many elements as
 * the integer field named in its declaration says. The walkers below follow
 * the .lcm files field by field; the round-trip tests in
 * tests/test_messages.c fail when a walker and its .lcm file disagree. */
#include "wham_msg.h"

#include <stdlib.h>
#include <string.h>

/* Encoded sizes (bytes) of the types without variable parts. */
enum {
  CONFIG_BYTES = 8 + 3 * 8 + 2 * 8,
  CONTACT_BYTES = 8 + 1 + 2 + 1 + 2 + 2 + 2 * 8 + 2 * 8 + 8 + 8 + 1,
  COMMAND_BYTES = 8 + 8 + 4 * 2 * 8 + 1 + 1,
  /* per trajectory sample: t, theta_v, theta_v_dot, tau_t, 6 range bounds, mode */
  SAMPLE_BYTES = 10 * 8 + 1,
};

typedef struct cursor {
  const unsigned char *p;
  size_t len, pos;
  wham_status err; /* first error found */
  size_t where;    /* its offset */
} cursor;

static int fail(cursor *c, wham_status st) {
  if (c->err == WHAM_OK) {
    c->err = st;
    c->where = c->pos;
  }
  return 0;
}

static int skip(cursor *c, size_t n) {
  if (c->err != WHAM_OK) return 0;
  if (c->len - c->pos < n) return fail(c, WHAM_ERR_PARSE);
  c->pos += n;
  return 1;
}

static int read_i32(cursor *c, int32_t *v) {
  if (c->err != WHAM_OK) return 0;
  if (c->len - c->pos < 4) return fail(c, WHAM_ERR_PARSE);
  const unsigned char *b = c->p + c->pos;
  uint32_t u = ((uint32_t)b[0] << 24) | ((uint32_t)b[1] << 16) | ((uint32_t)b[2] << 8) | (uint32_t)b[3];
  memcpy(v, &u, sizeof *v);
  c->pos += 4;
  return 1;
}

/* A count: non-negative, at most max, and at least min_bytes bytes per element left. */
static int read_count(cursor *c, int32_t max, size_t min_bytes, int32_t *n) {
  size_t at = c->pos;
  if (!read_i32(c, n)) return 0;
  if (*n < 0) {
    c->pos = at;
    return fail(c, WHAM_ERR_PARSE);
  }
  if (*n > max) {
    c->pos = at;
    return fail(c, WHAM_ERR_LIMIT);
  }
  if ((size_t)*n * min_bytes > c->len - c->pos) {
    c->pos = at;
    return fail(c, WHAM_ERR_PARSE);
  }
  return 1;
}

static int walk_string(cursor *c) {
  size_t at = c->pos;
  int32_t n;
  if (!read_i32(c, &n)) return 0;
  if (n < 1 || (size_t)n > c->len - c->pos) {
    c->pos = at;
    return fail(c, WHAM_ERR_PARSE);
  }
  if (n > WHAM_MSG_MAX_STRING + 1) {
    c->pos = at;
    return fail(c, WHAM_ERR_LIMIT);
  }
  /* exactly one NUL, the last byte: what strlen() will see is what was sent */
  if (memchr(c->p + c->pos, 0, (size_t)n) != c->p + c->pos + (size_t)n - 1) {
    c->pos = at;
    return fail(c, WHAM_ERR_PARSE);
  }
  return skip(c, (size_t)n);
}

static int walk_config(cursor *c) { return skip(c, CONFIG_BYTES); }
static int walk_contact(cursor *c) { return skip(c, CONTACT_BYTES); }
static int walk_command(cursor *c) { return skip(c, COMMAND_BYTES); }

static int walk_subgoal(cursor *c) {
  int32_t n;
  return skip(c, 8 + 4 + 4 + 1) && walk_config(c) &&
         read_count(c, WHAM_MSG_MAX_CONTACTS, CONTACT_BYTES, &n) &&
         skip(c, (size_t)n * CONTACT_BYTES) && skip(c, 3);
}

static int walk_plan(cursor *c) {
  int32_t n;
  if (!(skip(c, 8) && walk_string(c) && skip(c, 8 + 1 + 4 + 8))) return 0;
  if (!read_count(c, WHAM_MSG_MAX_SUBGOALS, 8 + 4 + 4 + 1 + CONFIG_BYTES + 4 + 3, &n)) return 0;
  for (int32_t i = 0; i < n; i++)
    if (!walk_subgoal(c)) return 0;
  return read_count(c, WHAM_MSG_MAX_PATH, 4, &n) && skip(c, (size_t)n * 4);
}

static int walk_trajectory(cursor *c) {
  int32_t n;
  return skip(c, 8) && walk_string(c) && skip(c, 1 + 8 + 8) &&
         read_count(c, WHAM_MSG_MAX_SAMPLES, SAMPLE_BYTES, &n) && skip(c, (size_t)n * SAMPLE_BYTES);
}

static int walk_state(cursor *c) {
  int32_t n;
  return skip(c, 8 + 8 + 8) && walk_config(c) && skip(c, 3 * 8 + 2 * 8) &&
         read_count(c, WHAM_MSG_MAX_CONTACTS, CONTACT_BYTES, &n) &&
         skip(c, (size_t)n * CONTACT_BYTES) && skip(c, 8 + 4 + 4 + 4);
}

static int walk_status(cursor *c) {
  return skip(c, 8) && walk_string(c) && skip(c, 4 + 1 + 8) && walk_string(c) && skip(c, 1);
}

static int walk_scene(cursor *c) {
  return skip(c, 8) && walk_string(c) && walk_string(c) && walk_string(c);
}

/* Checks of a message in memory before it is encoded: the generated encoders
 * call strlen() on every string and read as many elements of every array as
 * its count says. */
static wham_status str_ok(const char *s) {
  if (!s) return WHAM_ERR_INVALID_ARG;
  return strlen(s) <= WHAM_MSG_MAX_STRING ? WHAM_OK : WHAM_ERR_LIMIT;
}
static wham_status arr_ok(const void *a, int32_t n, int32_t max) {
  if (n < 0 || n > max) return WHAM_ERR_LIMIT;
  return (n == 0 || a) ? WHAM_OK : WHAM_ERR_INVALID_ARG;
}
#define TRY(x)                           \
  do {                                   \
    wham_status st_ = (x);               \
    if (st_ != WHAM_OK) return st_;      \
  } while (0)

static wham_status ok_config(const void *m) { (void)m; return WHAM_OK; }
static wham_status ok_contact(const void *m) { (void)m; return WHAM_OK; }
static wham_status ok_command(const void *m) { (void)m; return WHAM_OK; }
static wham_status ok_subgoal(const void *m) {
  const wham_subgoal_t *s = m;
  return arr_ok(s->contacts, s->num_contacts, WHAM_MSG_MAX_CONTACTS);
}
static wham_status ok_plan(const void *m) {
  const wham_plan_t *p = m;
  TRY(str_ok(p->scene));
  TRY(arr_ok(p->subgoals, p->num_subgoals, WHAM_MSG_MAX_SUBGOALS));
  TRY(arr_ok(p->path, p->path_length, WHAM_MSG_MAX_PATH));
  for (int32_t i = 0; i < p->num_subgoals; i++) TRY(ok_subgoal(&p->subgoals[i]));
  return WHAM_OK;
}
static wham_status ok_trajectory(const void *m) {
  const wham_trajectory_t *t = m;
  const void *arrays[] = {t->t,            t->theta_v,      t->theta_v_dot,  t->tau_t,
                          t->mode,         t->range_min_lo, t->range_min_hi, t->range_max_lo,
                          t->range_max_hi, t->inter_lo,     t->inter_hi};
  TRY(str_ok(t->scene));
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++)
    TRY(arr_ok(arrays[i], t->num_samples, WHAM_MSG_MAX_SAMPLES));
  return WHAM_OK;
}
static wham_status ok_state(const void *m) {
  const wham_state_t *s = m;
  return arr_ok(s->contacts, s->num_contacts, WHAM_MSG_MAX_CONTACTS);
}
static wham_status ok_status(const void *m) {
  const wham_status_t *s = m;
  TRY(str_ok(s->process));
  return str_ok(s->message);
}
static wham_status ok_scene(const void *m) {
  const wham_scene_t *s = m;
  TRY(str_ok(s->name));
  TRY(str_ok(s->path));
  return str_ok(s->yaml);
}

struct wham_msg_type {
  const char *name;
  size_t size;
  int64_t (*hash)(void);
  int (*walk)(cursor *c);
  wham_status (*ok)(const void *msg);
  int (*encoded_size)(const void *msg);
  int (*encode)(void *buf, int offset, int maxlen, const void *msg);
  int (*decode)(const void *buf, int offset, int maxlen, void *msg);
  int (*cleanup)(void *msg);
};

/* Thunks with the generic signatures, so that no function is called through
 * a pointer of another type. */
#define WHAM_MSG_TYPE(T)                                                                         \
  static int T##_size_thunk(const void *m) { return wham_##T##_t_encoded_size(m); }              \
  static int T##_encode_thunk(void *b, int o, int n, const void *m) {                            \
    return wham_##T##_t_encode(b, o, n, m);                                                      \
  }                                                                                              \
  static int T##_decode_thunk(const void *b, int o, int n, void *m) {                            \
    return wham_##T##_t_decode(b, o, n, m);                                                      \
  }                                                                                              \
  static int T##_cleanup_thunk(void *m) { return wham_##T##_t_decode_cleanup(m); }               \
  const wham_msg_type wham_msg_##T = {"wham." #T "_t",  sizeof(wham_##T##_t), __wham_##T##_t_get_hash, \
                                      walk_##T,         ok_##T,               T##_size_thunk,          \
                                      T##_encode_thunk, T##_decode_thunk,     T##_cleanup_thunk};

WHAM_MSG_TYPE(config)
WHAM_MSG_TYPE(contact)
WHAM_MSG_TYPE(subgoal)
WHAM_MSG_TYPE(plan)
WHAM_MSG_TYPE(command)
WHAM_MSG_TYPE(state)
WHAM_MSG_TYPE(status)
WHAM_MSG_TYPE(scene)

/* trajectory_t has the one variable int8_t array (mode). For an empty one,
 * the generated code calls memcpy() with a NULL pointer (the array of an
 * empty message, and lcm_malloc(0) when decoding), which C leaves undefined
 * and UBSan rejects. The encoder is given a non-NULL dummy and an empty
 * trajectory is decoded here. */
static uint64_t be64(const unsigned char *b) {
  uint64_t u = 0;
  for (int i = 0; i < 8; i++) u = (u << 8) | b[i];
  return u;
}

static uint32_t be32(const unsigned char *b) {
  return ((uint32_t)b[0] << 24) | ((uint32_t)b[1] << 16) | ((uint32_t)b[2] << 8) | (uint32_t)b[3];
}

static int trajectory_size_thunk(const void *m) { return wham_trajectory_t_encoded_size(m); }

static int trajectory_encode_thunk(void *b, int o, int n, const void *m) {
  wham_trajectory_t t = *(const wham_trajectory_t *)m;
  int8_t dummy = 0;
  if (!t.mode) t.mode = &dummy;
  return wham_trajectory_t_encode(b, o, n, &t);
}

static int trajectory_decode_thunk(const void *b, int o, int n, void *m) {
  /* layout after wham_msg_check(): fingerprint 8, utime 8, scene (int32
   * length with its NUL, bytes), vel_finger 1, dt 8, tau_limit 8, num_samples 4 */
  const unsigned char *p = (const unsigned char *)b + o;
  size_t slen = be32(p + 16);
  size_t at = 20 + slen; /* vel_finger */
  if (be32(p + at + 1 + 8 + 8) != 0) return wham_trajectory_t_decode(b, o, n, m);
  wham_trajectory_t *t = m;
  memset(t, 0, sizeof *t);
  uint64_t u = be64(p + 8);
  memcpy(&t->utime, &u, sizeof u);
  t->scene = malloc(slen);
  if (!t->scene) return -1;
  memcpy(t->scene, p + 20, slen);
  t->vel_finger = (int8_t)p[at];
  u = be64(p + at + 1);
  memcpy(&t->dt, &u, sizeof u);
  u = be64(p + at + 9);
  memcpy(&t->tau_limit, &u, sizeof u);
  t->num_samples = 0;
  return (int)(at + 1 + 8 + 8 + 4);
}

static int trajectory_cleanup_thunk(void *m) { return wham_trajectory_t_decode_cleanup(m); }

const wham_msg_type wham_msg_trajectory = {"wham.trajectory_t",      sizeof(wham_trajectory_t),
                                           __wham_trajectory_t_get_hash, walk_trajectory,
                                           ok_trajectory,            trajectory_size_thunk,
                                           trajectory_encode_thunk,  trajectory_decode_thunk,
                                           trajectory_cleanup_thunk};

const wham_msg_type *const wham_msg_all[WHAM_MSG_NUM_TYPES] = {
    &wham_msg_config, &wham_msg_contact, &wham_msg_subgoal, &wham_msg_plan,  &wham_msg_trajectory,
    &wham_msg_command, &wham_msg_state,  &wham_msg_status,  &wham_msg_scene,
};

const char *wham_msg_type_name(const wham_msg_type *type) { return type ? type->name : NULL; }

int64_t wham_msg_type_fingerprint(const wham_msg_type *type) { return type ? type->hash() : 0; }

size_t wham_msg_type_size(const wham_msg_type *type) { return type ? type->size : 0; }

static int64_t read_fingerprint(const unsigned char *b) {
  uint64_t u = 0;
  for (int i = 0; i < 8; i++) u = (u << 8) | b[i];
  int64_t v;
  memcpy(&v, &u, sizeof v);
  return v;
}

const wham_msg_type *wham_msg_type_of(const void *buf, size_t len) {
  if (!buf || len < 8) return NULL;
  int64_t fp = read_fingerprint(buf);
  for (int i = 0; i < WHAM_MSG_NUM_TYPES; i++)
    if (wham_msg_all[i]->hash() == fp) return wham_msg_all[i];
  return NULL;
}

wham_status wham_msg_check(const wham_msg_type *type, const void *buf, size_t len, size_t *where) {
  if (where) *where = 0;
  if (!type || (!buf && len > 0)) return WHAM_ERR_INVALID_ARG;
  /* the generated decoders count in int */
  if (len > (size_t)INT32_MAX) return WHAM_ERR_LIMIT;
  cursor c = {buf, len, 0, WHAM_OK, 0};
  if (len < 8 || read_fingerprint(buf) != type->hash()) {
    if (where) *where = 0;
    return WHAM_ERR_PARSE;
  }
  c.pos = 8;
  type->walk(&c);
  if (c.err == WHAM_OK && c.pos != c.len) {
    c.err = WHAM_ERR_PARSE; /* bytes left over: not one message of this type */
    c.where = c.pos;
  }
  if (where) *where = c.where;
  return c.err;
}

wham_status wham_msg_decode(const wham_msg_type *type, const void *buf, size_t len, void *out) {
  if (!type || !out) return WHAM_ERR_INVALID_ARG;
  memset(out, 0, type->size);
  wham_status st = wham_msg_check(type, buf, len, NULL);
  if (st != WHAM_OK) return st;
  /* After the walk every count the generated decoder reads is backed by
   * bytes in the buffer and below a WHAM_MSG_MAX_* limit, so it allocates no
   * more than a few megabytes. It does not check its allocations; a failed
   * one here would be an out-of-memory crash, as in any LCM decoder. */
  int n = type->decode(buf, 0, (int)len, out);
  if (n != (int)len) {
    memset(out, 0, type->size);
    return n < 0 ? WHAM_ERR_NO_MEMORY : WHAM_ERR_PARSE;
  }
  return WHAM_OK;
}

void wham_msg_release(const wham_msg_type *type, void *msg) {
  if (!type || !msg) return;
  type->cleanup(msg);
  memset(msg, 0, type->size);
}

wham_status wham_msg_encode(const wham_msg_type *type, const void *msg, void **buf, size_t *len) {
  if (buf) *buf = NULL;
  if (len) *len = 0;
  if (!type || !msg || !buf || !len) return WHAM_ERR_INVALID_ARG;
  wham_status st = type->ok(msg);
  if (st != WHAM_OK) return st;
  int n = type->encoded_size(msg);
  if (n <= 0) return WHAM_ERR_LIMIT;
  void *b = malloc((size_t)n);
  if (!b) return WHAM_ERR_NO_MEMORY;
  if (type->encode(b, 0, n, msg) != n) {
    free(b);
    return WHAM_ERR_LIMIT;
  }
  *buf = b;
  *len = (size_t)n;
  return WHAM_OK;
}
