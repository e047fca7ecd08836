/* Messages: every wham LCM type round-trips, and decoding rejects every
 * truncated or corrupted buffer without a crash.
 *
 * The samples are filled field by field in declaration order from a counter
 * (the "fill rule" below, which lcmtypes/test_python_decode.py implements
 * again to check a log of these samples with the `lcm` Python package).
 * Equality is checked field by field, doubles bit for bit, and the expected
 * encoded sizes are computed here from the wire format, not taken from the
 * code under test.
 *
 * Fill rule, with a counter c that starts at 1 for each top-level message
 * and advances by one for every scalar, array element and count:
 *   int8 c % 100, int16 c % 30000, int32 c, int64 c * 4294967311,
 *   double c + 0.25, boolean c % 2, string "s<c>",
 *   count: the sample's length (typical: 3 contacts, 3 subgoals, path of 4,
 *   5 samples; empty: 0; largest: the WHAM_MSG_MAX_* limit).
 * Fixed-size arrays count one per element; nested structs restart nothing. */
#include <check.h>
#include <lcm/eventlog.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wham_msg.h"

enum variant { TYPICAL, EMPTY, LARGEST, SPECIAL, NUM_VARIANTS };
static const char *const variant_name[NUM_VARIANTS] = {"typical", "empty", "largest", "special doubles"};

typedef struct filler {
  int64_t c;
  enum variant v;
} filler;

static int8_t f_i8(filler *f) { return (int8_t)(f->c++ % 100); }
static int16_t f_i16(filler *f) { return (int16_t)(f->c++ % 30000); }
static int32_t f_i32(filler *f) { return (int32_t)f->c++; }
static int64_t f_i64(filler *f) { return f->c++ * INT64_C(4294967311); }
static int8_t f_bool(filler *f) { return (int8_t)(f->c++ % 2); }
static double f_f64(filler *f) {
  int64_t c = f->c++;
  if (f->v == SPECIAL) {
    /* values a text format would lose; the wire must keep their bits */
    uint64_t nan_payload = UINT64_C(0x7ff8000000000000) | (uint64_t)c;
    double nanp;
    memcpy(&nanp, &nan_payload, sizeof nanp);
    const double specials[6] = {nanp, INFINITY, -INFINITY, -0.0, 5e-324, -1.7976931348623157e308};
    return specials[c % 6];
  }
  return (double)c + 0.25;
}
static char *f_str(filler *f) {
  int64_t c = f->c++;
  if (f->v == EMPTY) return calloc(1, 1);
  if (f->v == LARGEST) {
    char *s = malloc(WHAM_MSG_MAX_STRING + 1);
    for (int i = 0; i < WHAM_MSG_MAX_STRING; i++) s[i] = (char)('a' + (i + c) % 26);
    s[WHAM_MSG_MAX_STRING] = 0;
    return s;
  }
  char *s = malloc(32);
  snprintf(s, 32, "s%lld", (long long)c);
  return s;
}
static int32_t f_count(filler *f, int32_t typical, int32_t largest) {
  f->c++;
  switch (f->v) {
  case EMPTY: return 0;
  case LARGEST: return largest;
  default: return typical;
  }
}

static void fill_config(filler *f, wham_config_t *m) {
  m->utime = f_i64(f);
  m->x = f_f64(f);
  m->y = f_f64(f);
  m->phi = f_f64(f);
  for (int i = 0; i < 2; i++) m->theta[i] = f_f64(f);
}

static void fill_contact(filler *f, wham_contact_t *m) {
  m->utime = f_i64(f);
  m->body = f_i8(f);
  m->body_index = f_i16(f);
  m->kind = f_i8(f);
  m->object_feature = f_i16(f);
  m->body_feature = f_i16(f);
  for (int i = 0; i < 2; i++) m->point[i] = f_f64(f);
  for (int i = 0; i < 2; i++) m->normal[i] = f_f64(f);
  m->gap = f_f64(f);
  m->p_n = f_f64(f);
  m->mode = f_i8(f);
}

static void fill_subgoal(filler *f, wham_subgoal_t *m) {
  m->utime = f_i64(f);
  m->id = f_i32(f);
  m->parent = f_i32(f);
  m->kind = f_i8(f);
  fill_config(f, &m->config);
  m->num_contacts = f_count(f, 3, WHAM_MSG_MAX_CONTACTS);
  m->contacts = m->num_contacts ? calloc((size_t)m->num_contacts, sizeof *m->contacts) : NULL;
  for (int i = 0; i < m->num_contacts; i++) fill_contact(f, &m->contacts[i]);
  m->vel_finger = f_i8(f);
  m->direction = f_i8(f);
  m->edge_kind = f_i8(f);
}

static void fill_plan(filler *f, wham_plan_t *m) {
  m->utime = f_i64(f);
  m->scene = f_str(f);
  m->seed = f_i64(f);
  m->found = f_bool(f);
  m->iterations = f_i32(f);
  m->planning_time_ms = f_f64(f);
  m->num_subgoals = f_count(f, 3, WHAM_MSG_MAX_SUBGOALS);
  m->subgoals = m->num_subgoals ? calloc((size_t)m->num_subgoals, sizeof *m->subgoals) : NULL;
  for (int i = 0; i < m->num_subgoals; i++) fill_subgoal(f, &m->subgoals[i]);
  m->path_length = f_count(f, 4, WHAM_MSG_MAX_PATH);
  m->path = m->path_length ? calloc((size_t)m->path_length, sizeof *m->path) : NULL;
  for (int i = 0; i < m->path_length; i++) m->path[i] = f_i32(f);
}

static double *f_f64_array(filler *f, int32_t n) {
  double *a = n ? calloc((size_t)n, sizeof *a) : NULL;
  for (int i = 0; i < n; i++) a[i] = f_f64(f);
  return a;
}

static void fill_trajectory(filler *f, wham_trajectory_t *m) {
  m->utime = f_i64(f);
  m->scene = f_str(f);
  m->vel_finger = f_i8(f);
  m->dt = f_f64(f);
  m->tau_limit = f_f64(f);
  int32_t n = m->num_samples = f_count(f, 5, WHAM_MSG_MAX_SAMPLES);
  m->t = f_f64_array(f, n);
  m->theta_v = f_f64_array(f, n);
  m->theta_v_dot = f_f64_array(f, n);
  m->tau_t = f_f64_array(f, n);
  m->mode = n ? calloc((size_t)n, 1) : NULL;
  for (int i = 0; i < n; i++) m->mode[i] = f_i8(f);
  m->range_min_lo = f_f64_array(f, n);
  m->range_min_hi = f_f64_array(f, n);
  m->range_max_lo = f_f64_array(f, n);
  m->range_max_hi = f_f64_array(f, n);
  m->inter_lo = f_f64_array(f, n);
  m->inter_hi = f_f64_array(f, n);
}

static void fill_command(filler *f, wham_command_t *m) {
  m->utime = f_i64(f);
  m->tick = f_i64(f);
  for (int i = 0; i < 2; i++) m->tau[i] = f_f64(f);
  for (int i = 0; i < 2; i++) m->theta_ref[i] = f_f64(f);
  for (int i = 0; i < 2; i++) m->theta_dot_ref[i] = f_f64(f);
  for (int i = 0; i < 2; i++) m->tau_ff[i] = f_f64(f);
  m->mode = f_i8(f);
  m->vel_finger = f_i8(f);
}

static void fill_state(filler *f, wham_state_t *m) {
  m->utime = f_i64(f);
  m->tick = f_i64(f);
  m->t = f_f64(f);
  fill_config(f, &m->q);
  for (int i = 0; i < 3; i++) m->qd_object[i] = f_f64(f);
  for (int i = 0; i < 2; i++) m->theta_dot[i] = f_f64(f);
  m->num_contacts = f_count(f, 3, WHAM_MSG_MAX_CONTACTS);
  m->contacts = m->num_contacts ? calloc((size_t)m->num_contacts, sizeof *m->contacts) : NULL;
  for (int i = 0; i < m->num_contacts; i++) fill_contact(f, &m->contacts[i]);
  m->last_command_tick = f_i64(f);
  m->ignored_wrong_tick = f_i32(f);
  m->ignored_stale = f_i32(f);
  m->ignored_undecodable = f_i32(f);
}

static void fill_status(filler *f, wham_status_t *m) {
  m->utime = f_i64(f);
  m->process = f_str(f);
  m->pid = f_i32(f);
  m->state = f_i8(f);
  m->tick = f_i64(f);
  m->message = f_str(f);
  m->end_of_run = f_bool(f);
}

static void fill_scene(filler *f, wham_scene_t *m) {
  m->utime = f_i64(f);
  m->name = f_str(f);
  m->path = f_str(f);
  m->yaml = f_str(f);
}

/* ---- field-by-field equality, doubles bit for bit ---- */

static int same_f64(const double *a, const double *b, int n) { return n == 0 || memcmp(a, b, (size_t)n * sizeof *a) == 0; }
static int same_str(const char *a, const char *b) { return a && b && strcmp(a, b) == 0; }

static int eq_config(const wham_config_t *a, const wham_config_t *b) {
  return a->utime == b->utime && same_f64(&a->x, &b->x, 1) && same_f64(&a->y, &b->y, 1) &&
         same_f64(&a->phi, &b->phi, 1) && same_f64(a->theta, b->theta, 2);
}

static int eq_contact(const wham_contact_t *a, const wham_contact_t *b) {
  return a->utime == b->utime && a->body == b->body && a->body_index == b->body_index && a->kind == b->kind &&
         a->object_feature == b->object_feature && a->body_feature == b->body_feature &&
         same_f64(a->point, b->point, 2) && same_f64(a->normal, b->normal, 2) && same_f64(&a->gap, &b->gap, 1) &&
         same_f64(&a->p_n, &b->p_n, 1) && a->mode == b->mode;
}

static int eq_subgoal(const wham_subgoal_t *a, const wham_subgoal_t *b) {
  if (!(a->utime == b->utime && a->id == b->id && a->parent == b->parent && a->kind == b->kind &&
        eq_config(&a->config, &b->config) && a->num_contacts == b->num_contacts && a->vel_finger == b->vel_finger &&
        a->direction == b->direction && a->edge_kind == b->edge_kind))
    return 0;
  for (int i = 0; i < a->num_contacts; i++)
    if (!eq_contact(&a->contacts[i], &b->contacts[i])) return 0;
  return 1;
}

static int eq_plan(const wham_plan_t *a, const wham_plan_t *b) {
  if (!(a->utime == b->utime && same_str(a->scene, b->scene) && a->seed == b->seed && a->found == b->found &&
        a->iterations == b->iterations && same_f64(&a->planning_time_ms, &b->planning_time_ms, 1) &&
        a->num_subgoals == b->num_subgoals && a->path_length == b->path_length))
    return 0;
  for (int i = 0; i < a->num_subgoals; i++)
    if (!eq_subgoal(&a->subgoals[i], &b->subgoals[i])) return 0;
  return a->path_length == 0 || memcmp(a->path, b->path, (size_t)a->path_length * sizeof *a->path) == 0;
}

static int eq_trajectory(const wham_trajectory_t *a, const wham_trajectory_t *b) {
  int n = a->num_samples;
  return a->utime == b->utime && same_str(a->scene, b->scene) && a->vel_finger == b->vel_finger &&
         same_f64(&a->dt, &b->dt, 1) && same_f64(&a->tau_limit, &b->tau_limit, 1) && n == b->num_samples &&
         same_f64(a->t, b->t, n) && same_f64(a->theta_v, b->theta_v, n) &&
         same_f64(a->theta_v_dot, b->theta_v_dot, n) && same_f64(a->tau_t, b->tau_t, n) &&
         (n == 0 || memcmp(a->mode, b->mode, (size_t)n) == 0) && same_f64(a->range_min_lo, b->range_min_lo, n) &&
         same_f64(a->range_min_hi, b->range_min_hi, n) && same_f64(a->range_max_lo, b->range_max_lo, n) &&
         same_f64(a->range_max_hi, b->range_max_hi, n) && same_f64(a->inter_lo, b->inter_lo, n) &&
         same_f64(a->inter_hi, b->inter_hi, n);
}

static int eq_command(const wham_command_t *a, const wham_command_t *b) {
  return a->utime == b->utime && a->tick == b->tick && same_f64(a->tau, b->tau, 2) &&
         same_f64(a->theta_ref, b->theta_ref, 2) && same_f64(a->theta_dot_ref, b->theta_dot_ref, 2) &&
         same_f64(a->tau_ff, b->tau_ff, 2) && a->mode == b->mode && a->vel_finger == b->vel_finger;
}

static int eq_state(const wham_state_t *a, const wham_state_t *b) {
  if (!(a->utime == b->utime && a->tick == b->tick && same_f64(&a->t, &b->t, 1) && eq_config(&a->q, &b->q) &&
        same_f64(a->qd_object, b->qd_object, 3) && same_f64(a->theta_dot, b->theta_dot, 2) &&
        a->num_contacts == b->num_contacts && a->last_command_tick == b->last_command_tick &&
        a->ignored_wrong_tick == b->ignored_wrong_tick && a->ignored_stale == b->ignored_stale &&
        a->ignored_undecodable == b->ignored_undecodable))
    return 0;
  for (int i = 0; i < a->num_contacts; i++)
    if (!eq_contact(&a->contacts[i], &b->contacts[i])) return 0;
  return 1;
}

static int eq_status(const wham_status_t *a, const wham_status_t *b) {
  return a->utime == b->utime && same_str(a->process, b->process) && a->pid == b->pid && a->state == b->state &&
         a->tick == b->tick && same_str(a->message, b->message) && a->end_of_run == b->end_of_run;
}

static int eq_scene(const wham_scene_t *a, const wham_scene_t *b) {
  return a->utime == b->utime && same_str(a->name, b->name) && same_str(a->path, b->path) &&
         same_str(a->yaml, b->yaml);
}

/* ---- freeing what the fill functions allocated ---- */

static void free_subgoal(wham_subgoal_t *m) { free(m->contacts); }
static void free_plan(wham_plan_t *m) {
  for (int i = 0; i < m->num_subgoals; i++) free_subgoal(&m->subgoals[i]);
  free(m->subgoals);
  free(m->path);
  free(m->scene);
}
static void free_trajectory(wham_trajectory_t *m) {
  void *a[] = {m->scene,        m->t,            m->theta_v,      m->theta_v_dot, m->tau_t,    m->mode,
               m->range_min_lo, m->range_min_hi, m->range_max_lo, m->range_max_hi, m->inter_lo, m->inter_hi};
  for (size_t i = 0; i < sizeof a / sizeof a[0]; i++) free(a[i]);
}
static void free_state(wham_state_t *m) { free(m->contacts); }
static void free_status(wham_status_t *m) {
  free(m->process);
  free(m->message);
}
static void free_scene(wham_scene_t *m) {
  free(m->name);
  free(m->path);
  free(m->yaml);
}
static void free_nothing(void *m) { (void)m; }

/* ---- expected encoded sizes, from the wire format ---- */

static size_t wire_str(const char *s) { return 4 + strlen(s) + 1; }
enum { W_CONFIG = 8 + 5 * 8, W_CONTACT = 8 + 1 + 2 + 1 + 2 + 2 + 6 * 8 + 1 };
static size_t wire_subgoal(const wham_subgoal_t *m) {
  return 8 + 4 + 4 + 1 + W_CONFIG + 4 + (size_t)m->num_contacts * W_CONTACT + 3;
}
static size_t size_config(const void *m) { (void)m; return 8 + W_CONFIG; }
static size_t size_contact(const void *m) { (void)m; return 8 + W_CONTACT; }
static size_t size_subgoal(const void *m) { return 8 + wire_subgoal(m); }
static size_t size_plan(const void *v) {
  const wham_plan_t *m = v;
  size_t s = 8 + 8 + wire_str(m->scene) + 8 + 1 + 4 + 8 + 4;
  for (int i = 0; i < m->num_subgoals; i++) s += wire_subgoal(&m->subgoals[i]);
  return s + 4 + 4 * (size_t)m->path_length;
}
static size_t size_trajectory(const void *v) {
  const wham_trajectory_t *m = v;
  return 8 + 8 + wire_str(m->scene) + 1 + 8 + 8 + 4 + (size_t)m->num_samples * (10 * 8 + 1);
}
static size_t size_command(const void *m) { (void)m; return 8 + 8 + 8 + 8 * 8 + 2; }
static size_t size_state(const void *v) {
  const wham_state_t *m = v;
  return 8 + 8 + 8 + 8 + W_CONFIG + 5 * 8 + 4 + (size_t)m->num_contacts * W_CONTACT + 8 + 3 * 4;
}
static size_t size_status(const void *v) {
  const wham_status_t *m = v;
  return 8 + 8 + wire_str(m->process) + 4 + 1 + 8 + wire_str(m->message) + 1;
}
static size_t size_scene(const void *v) {
  const wham_scene_t *m = v;
  return 8 + 8 + wire_str(m->name) + wire_str(m->path) + wire_str(m->yaml);
}

/* ---- offsets of the count and string-length fields of a typical sample ---- */

/* Offsets (bytes from the start of the encoding) of the int32 length fields
 * of the typical sample; terminated by 0. */
static const size_t len_fields_config[] = {0};
static const size_t len_fields_contact[] = {0};
static const size_t len_fields_command[] = {0};
/* subgoal: fp 8, utime 8, id 4, parent 4, kind 1, config 48 -> 73 */
static const size_t len_fields_subgoal[] = {73, 0};
/* state: fp 8, utime 8, tick 8, t 8, q 48, qd 24, theta_dot 16 -> 120 */
static const size_t len_fields_state[] = {120, 0};
/* status: fp 8, utime 8 -> process at 16 ("s2": 4 + 3) -> pid 23, state 27,
 * tick 28 -> message at 36 */
static const size_t len_fields_status[] = {16, 36, 0};
/* scene: name at 16 ("s2", 7 bytes), path at 23 ("s3"), yaml at 30 ("s4") */
static const size_t len_fields_scene[] = {16, 23, 30, 0};
/* trajectory: scene at 16 ("s2", 7 bytes) -> vel_finger 23, dt 24,
 * tau_limit 32, num_samples 40 */
static const size_t len_fields_trajectory[] = {16, 40, 0};
/* plan: scene at 16 ("s2", 7) -> seed 23, found 31, iterations 32,
 * planning_time 36, num_subgoals 44, subgoal[0] at 48, its contacts count at
 * 48 + 65 = 113; each typical subgoal is 72 + 3*65 = 267 bytes, so the path
 * count is at 48 + 3*267 = 849 */
static const size_t len_fields_plan[] = {16, 44, 113, 849, 0};

typedef struct type_case {
  const wham_msg_type *type;
  const char *channel; /* for the sample log */
  size_t c_size;
  void (*fill)(filler *f, void *m);
  int (*eq)(const void *a, const void *b);
  void (*free_fill)(void *m);
  size_t (*wire_size)(const void *m);
  const size_t *len_fields;
} type_case;

#define CASE(T, FREE)                                                                                   \
  static void T##_fill_thunk(filler *f, void *m) { fill_##T(f, m); }                                  \
  static int T##_eq_thunk(const void *a, const void *b) { return eq_##T(a, b); }                      \
  static void T##_free_thunk(void *m) { FREE(m); }
CASE(config, free_nothing)
CASE(contact, free_nothing)
CASE(subgoal, free_subgoal)
CASE(plan, free_plan)
CASE(trajectory, free_trajectory)
CASE(command, free_nothing)
CASE(state, free_state)
CASE(status, free_status)
CASE(scene, free_scene)

#define ROW(T) \
  {&wham_msg_##T, "SAMPLE_" #T "_t", sizeof(wham_##T##_t), T##_fill_thunk, T##_eq_thunk, T##_free_thunk, size_##T, len_fields_##T}
static const type_case cases[] = {ROW(config),  ROW(contact), ROW(subgoal), ROW(plan),  ROW(trajectory),
                                  ROW(command), ROW(state),   ROW(status),  ROW(scene)};
#define NUM_CASES ((int)(sizeof cases / sizeof cases[0]))

static void *make(const type_case *tc, enum variant v) {
  void *m = calloc(1, tc->c_size);
  filler f = {1, v};
  tc->fill(&f, m);
  return m;
}

static void unmake(const type_case *tc, void *m) {
  tc->free_fill(m);
  free(m);
}

/* Every type, every variant: encode, expected size, decode, equal. */
START_TEST(round_trip) {
  const type_case *tc = &cases[_i / NUM_VARIANTS];
  enum variant v = (enum variant)(_i % NUM_VARIANTS);
  void *m = make(tc, v);
  void *buf;
  size_t len;
  ck_assert_msg(wham_msg_encode(tc->type, m, &buf, &len) == WHAM_OK, "%s %s: encode", tc->channel, variant_name[v]);
  ck_assert_uint_eq(len, tc->wire_size(m));
  ck_assert_ptr_eq(wham_msg_type_of(buf, len), tc->type);
  size_t where = 99;
  ck_assert_int_eq(wham_msg_check(tc->type, buf, len, &where), WHAM_OK);
  ck_assert_uint_eq(where, 0);
  void *out = calloc(1, tc->c_size);
  ck_assert_int_eq(wham_msg_decode(tc->type, buf, len, out), WHAM_OK);
  ck_assert_msg(tc->eq(m, out), "%s %s: decoded value differs", tc->channel, variant_name[v]);
  /* the decoded copy encodes to the same bytes */
  void *buf2;
  size_t len2;
  ck_assert_int_eq(wham_msg_encode(tc->type, out, &buf2, &len2), WHAM_OK);
  ck_assert_uint_eq(len2, len);
  ck_assert(memcmp(buf, buf2, len) == 0);
  wham_msg_release(tc->type, out);
  free(out);
  free(buf);
  free(buf2);
  unmake(tc, m);
}
END_TEST

/* A buffer must decode either to an error (with *out zeroed) or to a value
 * that encodes back to exactly the same bytes. */
static wham_status decode_faithfully(const type_case *tc, const unsigned char *buf, size_t len) {
  unsigned char *out = malloc(tc->c_size);
  memset(out, 0xA5, tc->c_size);
  wham_status st = wham_msg_decode(tc->type, buf, len, out);
  if (st == WHAM_OK) {
    void *again;
    size_t n;
    ck_assert_int_eq(wham_msg_encode(tc->type, out, &again, &n), WHAM_OK);
    ck_assert_uint_eq(n, len);
    ck_assert(memcmp(again, buf, len) == 0);
    free(again);
    wham_msg_release(tc->type, out);
  }
  for (size_t i = 0; i < tc->c_size; i++) ck_assert_uint_eq(out[i], 0);
  free(out);
  return st;
}

/* Every proper prefix of a valid encoding is rejected, each passed as a
 * copy of exactly its length so that ASan sees any read past its end. The
 * largest samples are megabytes long: there the prefixes within 64 bytes of
 * either end and 200 more spread over the middle, passed as shorter lengths
 * of the whole buffer. */
START_TEST(truncated_prefixes_rejected) {
  const type_case *tc = &cases[_i / NUM_VARIANTS];
  enum variant v = (enum variant)(_i % NUM_VARIANTS);
  void *m = make(tc, v);
  void *buf;
  size_t len;
  ck_assert_int_eq(wham_msg_encode(tc->type, m, &buf, &len), WHAM_OK);
  int big = len > 65536;
  size_t stride = big ? len / 200 : 1;
  for (size_t k = 0; k < len;
       k = (!big || k + 1 < 64 || k + 1 >= len - 64) ? k + 1 : (k + stride < len - 64 ? k + stride : len - 64)) {
    unsigned char *pre = big ? NULL : malloc(k ? k : 1);
    if (pre) memcpy(pre, buf, k);
    wham_status st = decode_faithfully(tc, big ? buf : pre, k);
    ck_assert_msg(st == WHAM_ERR_PARSE, "%s %s: prefix of %zu of %zu bytes gave %s", tc->channel, variant_name[v], k,
                  len, wham_status_str(st));
    free(pre);
  }
  /* one byte too many is not one message either */
  unsigned char *longer = malloc(len + 1);
  memcpy(longer, buf, len);
  longer[len] = 0;
  ck_assert_int_eq(decode_faithfully(tc, longer, len + 1), WHAM_ERR_PARSE);
  free(longer);
  free(buf);
  unmake(tc, m);
}
END_TEST

static void put_i32(unsigned char *p, int32_t v) {
  uint32_t u = (uint32_t)v;
  p[0] = (unsigned char)(u >> 24);
  p[1] = (unsigned char)(u >> 16);
  p[2] = (unsigned char)(u >> 8);
  p[3] = (unsigned char)u;
}
static int32_t get_i32(const unsigned char *p) {
  return (int32_t)(((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3]);
}

/* Corrupted typical samples: every fingerprint byte flipped, every length
 * field set to hostile values, every byte flipped two ways and zeroed. Each is either
 * rejected or decodes faithfully; none crashes (run under ASan/UBSan). */
START_TEST(corrupted_buffers_rejected) {
  const type_case *tc = &cases[_i];
  void *m = make(tc, TYPICAL);
  unsigned char *buf;
  size_t len;
  ck_assert_int_eq(wham_msg_encode(tc->type, m, (void **)&buf, &len), WHAM_OK);
  unsigned char *c = malloc(len);

  for (int i = 0; i < 8; i++)
    for (int bit = 0; bit < 8; bit++) {
      memcpy(c, buf, len);
      c[i] ^= (unsigned char)(1u << bit);
      ck_assert_int_eq(decode_faithfully(tc, c, len), WHAM_ERR_PARSE);
    }

  for (const size_t *off = tc->len_fields; *off; off++) {
    int32_t n = get_i32(buf + *off);
    ck_assert_msg(n >= 0 && n < 64, "%s: no length field at %zu (reads %d)", tc->channel, *off, n);
    const int32_t hostile[] = {-1, -2, INT32_MIN, INT32_MIN + 1, INT32_MAX, INT32_MAX - 7, 0x10000000, 0x7fff, n + 1,
                               n + 1000, -n};
    for (size_t h = 0; h < sizeof hostile / sizeof hostile[0]; h++) {
      if (hostile[h] == n) continue;
      memcpy(c, buf, len);
      put_i32(c + *off, hostile[h]);
      wham_status st = decode_faithfully(tc, c, len);
      ck_assert_msg(st == WHAM_ERR_PARSE || st == WHAM_ERR_LIMIT, "%s: length %d at %zu accepted", tc->channel,
                    hostile[h], *off);
    }
  }

  int accepted = 0;
  for (size_t i = 8; i < len; i++)
    for (int x = 0; x < 3; x++) {
      memcpy(c, buf, len);
      if (x == 2)
        c[i] = 0; /* inside a string: a NUL that strlen() would stop at */
      else
        c[i] ^= x ? 0xFF : 0x01;
      accepted += decode_faithfully(tc, c, len) == WHAM_OK;
    }
  /* flips of plain numbers are undetectable, so most flips decode */
  ck_assert_int_gt(accepted, 0);

  free(c);
  free(buf);
  unmake(tc, m);
}
END_TEST

/* Counts one past each limit: wham_msg_encode refuses them, and a buffer
 * made by the generated encoder (which has no limits) fails wham_msg_check
 * with WHAM_ERR_LIMIT. */
START_TEST(above_limits_rejected) {
  wham_trajectory_t t = {0};
  t.scene = "x";
  int32_t n = WHAM_MSG_MAX_SAMPLES + 1;
  double *d = calloc((size_t)n, sizeof *d);
  int8_t *mode = calloc((size_t)n, 1);
  t.num_samples = n;
  t.t = t.theta_v = t.theta_v_dot = t.tau_t = t.range_min_lo = t.range_min_hi = t.range_max_lo = t.range_max_hi =
      t.inter_lo = t.inter_hi = d;
  t.mode = mode;
  void *buf;
  size_t len;
  ck_assert_int_eq(wham_msg_encode(&wham_msg_trajectory, &t, &buf, &len), WHAM_ERR_LIMIT);
  ck_assert_ptr_null(buf);
  int raw_len = wham_trajectory_t_encoded_size(&t);
  unsigned char *raw = malloc((size_t)raw_len);
  ck_assert_int_eq(wham_trajectory_t_encode(raw, 0, raw_len, &t), raw_len);
  size_t where = 0;
  ck_assert_int_eq(wham_msg_check(&wham_msg_trajectory, raw, (size_t)raw_len, &where), WHAM_ERR_LIMIT);
  ck_assert_uint_eq(where, 8 + 8 + 4 + 2 + 1 + 8 + 8); /* the num_samples field */
  free(raw);
  t.num_samples = -1;
  ck_assert_int_eq(wham_msg_encode(&wham_msg_trajectory, &t, &buf, &len), WHAM_ERR_LIMIT);
  free(d);
  free(mode);

  wham_state_t s = {0};
  s.num_contacts = WHAM_MSG_MAX_CONTACTS + 1;
  wham_contact_t *cs = calloc((size_t)s.num_contacts, sizeof *cs);
  s.contacts = cs;
  ck_assert_int_eq(wham_msg_encode(&wham_msg_state, &s, &buf, &len), WHAM_ERR_LIMIT);
  s.num_contacts = 2;
  s.contacts = NULL;
  ck_assert_int_eq(wham_msg_encode(&wham_msg_state, &s, &buf, &len), WHAM_ERR_INVALID_ARG);
  free(cs);

  wham_status_t st = {0};
  st.process = "p";
  st.message = NULL;
  ck_assert_int_eq(wham_msg_encode(&wham_msg_status, &st, &buf, &len), WHAM_ERR_INVALID_ARG);
  char *huge = malloc(WHAM_MSG_MAX_STRING + 2);
  memset(huge, 'q', WHAM_MSG_MAX_STRING + 1);
  huge[WHAM_MSG_MAX_STRING + 1] = 0;
  st.message = huge;
  ck_assert_int_eq(wham_msg_encode(&wham_msg_status, &st, &buf, &len), WHAM_ERR_LIMIT);
  free(huge);
}
END_TEST

/* Fingerprints are those lcm-gen computed, distinct, and name their types. */
START_TEST(fingerprints_distinct) {
  const int64_t fp[] = {__wham_config_t_get_hash(), __wham_contact_t_get_hash(), __wham_subgoal_t_get_hash(),
                        __wham_plan_t_get_hash(),   __wham_trajectory_t_get_hash(), __wham_command_t_get_hash(),
                        __wham_state_t_get_hash(),  __wham_status_t_get_hash(),  __wham_scene_t_get_hash()};
  for (int i = 0; i < WHAM_MSG_NUM_TYPES; i++) {
    ck_assert_ptr_eq(wham_msg_all[i], cases[i].type);
    ck_assert(wham_msg_type_fingerprint(wham_msg_all[i]) == fp[i]);
    ck_assert_uint_eq(wham_msg_type_size(wham_msg_all[i]), cases[i].c_size);
    ck_assert_str_eq(wham_msg_type_name(wham_msg_all[i]) + 5, cases[i].channel + 7);
    for (int j = 0; j < i; j++) ck_assert(fp[i] != fp[j]);
  }
  ck_assert_ptr_null(wham_msg_type_of("short", 5));
  ck_assert_ptr_null(wham_msg_type_of("\0\0\0\0\0\0\0\0", 8));
  ck_assert_int_eq(wham_msg_check(NULL, "x", 1, NULL), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_msg_decode(&wham_msg_state, NULL, 10, &(wham_state_t){0}), WHAM_ERR_INVALID_ARG);
  wham_msg_release(&wham_msg_state, NULL);
}
END_TEST

/* Write one typical sample of every type to an LCM log, for
 * lcmtypes/test_python_decode.py. */
static int write_samples(const char *path) {
  lcm_eventlog_t *log = lcm_eventlog_create(path, "w");
  if (!log) {
    fprintf(stderr, "test_messages: cannot create %s\n", path);
    return 2;
  }
  int rc = 0;
  for (int i = 0; i < NUM_CASES && rc == 0; i++) {
    void *m = make(&cases[i], TYPICAL);
    void *buf;
    size_t len;
    if (wham_msg_encode(cases[i].type, m, &buf, &len) != WHAM_OK) {
      rc = 1;
    } else {
      lcm_eventlog_event_t ev = {.eventnum = i,
                                 .timestamp = 1000000 + i,
                                 .channellen = (int32_t)strlen(cases[i].channel),
                                 .datalen = (int32_t)len,
                                 .channel = (char *)cases[i].channel,
                                 .data = buf};
      if (lcm_eventlog_write_event(log, &ev) != 0) rc = 1;
      free(buf);
    }
    unmake(&cases[i], m);
  }
  lcm_eventlog_destroy(log);
  return rc;
}

int main(int argc, char **argv) {
  if (argc == 3 && strcmp(argv[1], "--write-samples") == 0) return write_samples(argv[2]);
  Suite *s = suite_create("messages");
  TCase *tc = tcase_create("codec");
  tcase_set_timeout(tc, 300);
  tcase_add_loop_test(tc, round_trip, 0, NUM_CASES * NUM_VARIANTS);
  tcase_add_loop_test(tc, truncated_prefixes_rejected, 0, NUM_CASES * NUM_VARIANTS);
  tcase_add_loop_test(tc, corrupted_buffers_rejected, 0, NUM_CASES);
  tcase_add_test(tc, above_limits_rejected);
  tcase_add_test(tc, fingerprints_distinct);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
