/* wham-replay (tools/replay/replay.h): a run's log to its summary, its
 * re-simulation check and its pictures.
 *
 * The logs are written here with the eventlog API from a small consistent
 * run: the paper scene's text, a plan of three subgoals, a trajectory with
 * all three modes, and the commands and states of the plant (sim.h) stepped
 * with constant torques at a friction coefficient that only the plant's
 * status message names, so that the check has something real to
 * re-simulate. Expected values are computed from the fixture's own copy of
 * what it logged, not through the code under test. */
#include <cairo.h>
#include <check.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <lcm/eventlog.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "tmpdir.h"
#include "replay.h"
#include "wham/contact.h"
#include "wham/scene.h"
#include "wham/sim.h"
#include "wham_channels.h"
#include "wham_msg.h"
#include "wham_node.h"

extern char **environ;

/* Fontconfig (under cairo's text) keeps allocations of its own
 * configuration that LeakSanitizer reports as lost at exit; they are not
 * ours. Only a leak build reads this. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libfontconfig.so\n"; }

/* ---- the run the logs hold ---- */

#define N_TICKS 320      /* plant steps: 0.32 s at the scene's 1 ms */
#define N_SUBGOALS 3
#define PLAN_MS 12.5     /* planning time written into the plan */
#define PLANT_MU 0.05    /* only the plant's status says so; the scene's nominal is 0 */
#define EDITED_TICK 150
#define EDIT_DX 1e-4

static const double TAU[2] = {-0.35, 0.25}; /* joint torques about which the commands vary [N m] */

/* The torques of the command for tick k. */
static void tau_of(int k, double tau[2]) {
  tau[0] = TAU[0] * (1.0 + 0.3 * sin(0.05 * k));
  tau[1] = TAU[1] * (1.0 + 0.3 * cos(0.07 * k));
}

static wham_scene scene;
static char *scene_text;
static wham_sim_state fx_states[N_TICKS + 1]; /* the plant's states, tick 0..N */
static int fx_state_contacts[N_TICKS + 1];
static int fx_modes[N_TICKS];                 /* the trajectory's modes */

/* The mode of sample i: quasi-static, then dynamic, then caging. */
static int mode_of(int i) { return i < 120 ? 0 : i < 200 ? 1 : 2; }

static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  ck_assert_msg(f != NULL, "%s: %s", path, strerror(errno));
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = malloc((size_t)n + 1);
  ck_assert_ptr_nonnull(s);
  ck_assert_int_eq(fread(s, 1, (size_t)n, f), n);
  s[n] = '\0';
  fclose(f);
  return s;
}

static void load_scene(void) {
  char path[512];
  snprintf(path, sizeof path, "%s/paper_hexagon.yaml", WHAM_SCENES);
  wham_error err;
  ck_assert_int_eq(wham_scene_load(path, &scene, &err), WHAM_OK);
  free(scene_text);
  scene_text = read_text(path);
}

/* What to do to the log while writing it. */
typedef struct log_edits {
  bool edit_state;       /* add EDIT_DX to the x of the state of EDITED_TICK */
  bool drop_state;       /* leave the state of EDITED_TICK out */
  bool corrupt_command;  /* spoil the fingerprint of the command of EDITED_TICK */
  bool no_plant_mu;      /* the plant's status does not name its mu */
  bool only_others;      /* nothing on WHAM_ channels */
  bool wall_clock;       /* commands of ticks 100..109 are not heard: the plant steps
                          * on with the last one it heard (tick 99), as on the wall clock */
} log_edits;

typedef struct log_writer {
  lcm_eventlog_t *log;
  int64_t utime;
  int events;
} log_writer;

static void put_raw(log_writer *w, const char *channel, void *data, size_t len) {
  lcm_eventlog_event_t ev;
  memset(&ev, 0, sizeof ev);
  ev.timestamp = w->utime;
  ev.channellen = (int32_t)strlen(channel);
  ev.datalen = (int32_t)len;
  ev.channel = (char *)channel;
  ev.data = data;
  ck_assert_int_eq(lcm_eventlog_write_event(w->log, &ev), 0);
  w->events++;
}

static void put(log_writer *w, const char *channel, const wham_msg_type *type, const void *msg,
                bool corrupt) {
  void *buf;
  size_t len;
  ck_assert_int_eq(wham_msg_encode(type, msg, &buf, &len), WHAM_OK);
  if (corrupt) ((unsigned char *)buf)[0] ^= 0x5a;
  put_raw(w, channel, buf, len);
  free(buf);
}

static wham_contact_t contact_msg(const wham_contact *c) {
  wham_contact_t m;
  memset(&m, 0, sizeof m);
  m.body = (int8_t)c->body;
  m.kind = (int8_t)c->kind;
  m.point[0] = c->point.x;
  m.point[1] = c->point.y;
  m.normal[0] = c->normal.x;
  m.normal[1] = c->normal.y;
  m.gap = c->gap;
  m.mode = WHAM_CONTACT_T_MODE_UNKNOWN;
  return m;
}

static wham_config_t config_msg(const wham_config *q) {
  wham_config_t m = {0, q->x, q->y, q->phi, {q->theta[0], q->theta[1]}};
  return m;
}

/* Write the run's log to path; returns the number of events. */
static int write_log(const char *path, const log_edits *ed) {
  load_scene();
  log_writer w = {lcm_eventlog_create(path, "w"), 1700000000000000LL, 0};
  ck_assert_ptr_nonnull(w.log);
  char self_test[] = "self test";
  put_raw(&w, "LCM_SELF_TEST", self_test, sizeof self_test);
  if (ed->only_others) {
    for (int i = 0; i < 5; i++) {
      w.utime += 1000;
      put_raw(&w, "OTHER_CHANNEL", self_test, sizeof self_test);
    }
    lcm_eventlog_destroy(w.log);
    return w.events;
  }

  wham_scene_t sm = {w.utime, (char *)"paper-hexagon", (char *)"scenes/paper_hexagon.yaml", scene_text};
  put(&w, WHAM_CHANNEL_SCENE, &wham_msg_scene, &sm, false);

  /* the plan: the initial configuration and two with the fingers turned */
  wham_subgoal_t sg[N_SUBGOALS];
  wham_contact_t sg_contacts[N_SUBGOALS][WHAM_MAX_CONTACTS];
  int32_t path_ids[N_SUBGOALS];
  for (int i = 0; i < N_SUBGOALS; i++) {
    wham_config q = wham_scene_initial_config(&scene);
    q.theta[WHAM_RIGHT] += 0.05 * i;
    wham_contact_options co = wham_contact_options_default();
    co.margin = 0.004;
    wham_contact c[WHAM_MAX_CONTACTS];
    int n = 0;
    wham_status cs = wham_contacts_find(&scene, &q, &co, c, WHAM_MAX_CONTACTS, &n);
    ck_assert(cs == WHAM_OK || cs == WHAM_ERR_LIMIT);
    for (int k = 0; k < n; k++) sg_contacts[i][k] = contact_msg(&c[k]);
    memset(&sg[i], 0, sizeof sg[i]);
    sg[i].id = i;
    sg[i].parent = i - 1;
    sg[i].kind = i == 1 ? WHAM_SUBGOAL_T_KIND_Y : WHAM_SUBGOAL_T_KIND_X;
    sg[i].config = config_msg(&q);
    sg[i].num_contacts = n;
    sg[i].contacts = sg_contacts[i];
    sg[i].vel_finger = 1;
    sg[i].direction = 1;
    sg[i].edge_kind = i == 0 ? WHAM_SUBGOAL_T_EDGE_ROOT : WHAM_SUBGOAL_T_EDGE_QUASI_STATIC;
    path_ids[i] = i;
  }
  w.utime += 1000;
  wham_plan_t pm = {w.utime, (char *)"paper-hexagon", 1, 1, 42, PLAN_MS, N_SUBGOALS, sg,
                    N_SUBGOALS, path_ids};
  put(&w, WHAM_CHANNEL_PLAN, &wham_msg_plan, &pm, false);

  /* the trajectory: one sample per tick */
  static double t[N_TICKS], th[N_TICKS], thd[N_TICKS], tau[N_TICKS], r[6][N_TICKS];
  static int8_t mode[N_TICKS];
  for (int i = 0; i < N_TICKS; i++) {
    t[i] = i * scene.plant.dt;
    th[i] = scene.finger[WHAM_RIGHT].angle + 0.1 * t[i];
    thd[i] = 0.1;
    tau[i] = TAU[WHAM_LEFT];
    fx_modes[i] = mode_of(i);
    mode[i] = (int8_t)fx_modes[i];
    double lo = -1.0 + sin(10 * t[i]), hi = 1.0 + 0.5 * cos(7 * t[i]);
    r[0][i] = lo;
    r[1][i] = hi;
    r[2][i] = lo - 0.5;
    r[3][i] = hi + 0.5;
    r[4][i] = fmax(r[0][i], r[2][i]);
    r[5][i] = fmin(r[1][i], r[3][i]);
    if (fx_modes[i] == 1) r[0][i] = r[1][i] = r[4][i] = r[5][i] = NAN;
  }
  w.utime += 1000;
  wham_trajectory_t tm = {w.utime, (char *)"paper-hexagon", 1, scene.plant.dt, 7.0, N_TICKS,
                          t, th, thd, tau, mode, r[0], r[1], r[2], r[3], r[4], r[5]};
  put(&w, WHAM_CHANNEL_TRAJECTORY, &wham_msg_trajectory, &tm, false);

  /* the plant, with its friction coefficient named only in its status */
  wham_status_t hello = {w.utime, (char *)"wham-plant", 4242, WHAM_STATUS_T_STATE_RUNNING, 0,
                         (char *)(ed->no_plant_mu ? "stepping" : "stepping mu=0.05 dt=0.001"), 0};
  put(&w, WHAM_CHANNEL_STATUS, &wham_msg_status, &hello, false);
  wham_sim_options so = wham_sim_options_default(&scene);
  so.mu = PLANT_MU;
  wham_status cst;
  wham_sim *sim = wham_sim_create(&scene, &so, &cst);
  ck_assert_ptr_nonnull(sim);
  int64_t applied = -1;  /* tick of the last command the plant applied */
  double held[2] = {0, 0};
  for (int k = 0; k <= N_TICKS; k++) {
    wham_sim_state s = wham_sim_get_state(sim);
    fx_states[k] = s;
    const wham_sim_contact *sc = NULL;
    int nc = wham_sim_contacts(sim, &sc);
    fx_state_contacts[k] = nc;
    wham_contact_t cm[WHAM_MAX_CONTACTS];
    for (int i = 0; i < nc; i++) {
      cm[i] = contact_msg(&sc[i].contact);
      cm[i].p_n = sc[i].p_n;
    }
    wham_state_t st;
    memset(&st, 0, sizeof st);
    st.utime = w.utime;
    st.tick = (int64_t)s.tick;
    st.t = s.t;
    st.q = config_msg(&s.q);
    if (ed->edit_state && k == EDITED_TICK) st.q.x += EDIT_DX;
    memcpy(st.qd_object, s.x_dot, sizeof st.qd_object);
    memcpy(st.theta_dot, s.theta_dot, sizeof st.theta_dot);
    st.num_contacts = nc;
    st.contacts = cm;
    st.last_command_tick = applied;
    st.ignored_stale = k >= 200 ? 2 : 0;
    if (!(ed->drop_state && k == EDITED_TICK)) put(&w, WHAM_CHANNEL_STATE, &wham_msg_state, &st, false);
    if (k == N_TICKS) break;
    w.utime += 1000;
    double tk[2];
    tau_of(k, tk);
    wham_command_t c = {w.utime, k, {tk[0], tk[1]}, {0, th[k]}, {0, thd[k]}, {0, 0},
                        (int8_t)fx_modes[k], 1};
    bool heard = !(ed->wall_clock && k >= 100 && k < 110);
    if (heard) {
      put(&w, WHAM_CHANNEL_COMMAND, &wham_msg_command, &c, ed->corrupt_command && k == EDITED_TICK);
      applied = k;
      memcpy(held, tk, sizeof held);
    }
    ck_assert_int_eq(wham_sim_step(sim, held), WHAM_OK);
  }
  wham_sim_destroy(sim);
  w.utime += 1000;
  wham_status_t bye = {w.utime, (char *)"wham-run", 4243, WHAM_STATUS_T_STATE_DONE, N_TICKS,
                       (char *)"run over", 1};
  put(&w, WHAM_CHANNEL_STATUS, &wham_msg_status, &bye, false);
  lcm_eventlog_destroy(w.log);
  return w.events;
}

/* ---- temporary directories ---- */

static char tmpdir[256];

static void make_tmpdir(void) { ck_assert_ptr_nonnull(tmpdir_make(tmpdir, sizeof tmpdir, "wham_replay", "case")); }


static void drop_tmpdir(void) {
  if (getenv("WHAM_TEST_KEEP"))
    fprintf(stderr, "replay outputs kept in %s\n", tmpdir);
  else
    tmpdir_remove_tree(tmpdir);
}

static const char *in_tmp(const char *name) {
  static char p[4][512];
  static int k;
  k = (k + 1) % 4;
  snprintf(p[k], sizeof p[k], "%s/%s", tmpdir, name);
  return p[k];
}

/* ---- running the replay in this process ---- */

typedef struct run_result {
  int rc;
  char *out;
  char *err;
} run_result;

static run_result run_replay(const char *log, const char *out_dir, bool verify, bool json) {
  wham_replay_run_options o = wham_replay_run_options_default();
  o.log_path = log;
  o.out_dir = out_dir;
  o.verify = verify;
  o.json = json;
  run_result r;
  size_t n1, n2;
  FILE *out = open_memstream(&r.out, &n1), *err = open_memstream(&r.err, &n2);
  r.rc = wham_replay_run(&o, out, err);
  fclose(out);
  fclose(err);
  return r;
}

static void free_result(run_result *r) {
  free(r->out);
  free(r->err);
}

/* Collect a log in this process (for checking the report structs). */
static wham_replay *collect(const char *log, wham_replay_read_report *rd) {
  wham_replay *r = wham_replay_create();
  ck_assert_ptr_nonnull(r);
  char err[256];
  ck_assert_int_eq(wham_replay_read_file(r, log, rd, err, sizeof err), WHAM_OK);
  return r;
}

/* ---- reading pictures back ---- */

typedef struct png_stats {
  int width, height;
  double non_background; /* fraction of pixels that are not white */
  int colours;           /* distinct colours, up to 64 counted */
} png_stats;

static png_stats png_check(const char *path) {
  png_stats st = {0, 0, 0, 0};
  FILE *f = fopen(path, "rb");
  ck_assert_msg(f != NULL, "%s missing", path);
  unsigned char sig[8];
  ck_assert_int_eq(fread(sig, 1, 8, f), 8);
  fclose(f);
  static const unsigned char png_sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  ck_assert_msg(memcmp(sig, png_sig, 8) == 0, "%s is not a PNG", path);
  cairo_surface_t *s = cairo_image_surface_create_from_png(path);
  ck_assert_msg(cairo_surface_status(s) == CAIRO_STATUS_SUCCESS, "%s: %s", path,
                cairo_status_to_string(cairo_surface_status(s)));
  cairo_surface_flush(s);
  st.width = cairo_image_surface_get_width(s);
  st.height = cairo_image_surface_get_height(s);
  const unsigned char *data = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s);
  uint32_t seen[64];
  long nonbg = 0;
  for (int y = 0; y < st.height; y++)
    for (int x = 0; x < st.width; x++) {
      uint32_t c = ((const uint32_t *)(data + (size_t)y * stride))[x] & 0xFFFFFFu;
      if (c != 0xFFFFFFu) nonbg++;
      bool known = false;
      for (int i = 0; i < st.colours; i++) known |= seen[i] == c;
      if (!known && st.colours < 64) seen[st.colours++] = c;
    }
  st.non_background = (double)nonbg / ((double)st.width * st.height);
  cairo_surface_destroy(s);
  return st;
}

static void assert_picture(const char *path, int w, int h) {
  png_stats st = png_check(path);
  ck_assert_msg(st.width == w && st.height == h, "%s is %dx%d, not %dx%d", path, st.width,
                st.height, w, h);
  ck_assert_msg(st.non_background > 0.01, "%s is blank (%.4f drawn)", path, st.non_background);
  ck_assert_msg(st.colours >= 3, "%s has %d colours", path, st.colours);
}

static char *slurp(const char *path) { return read_text(path); }

/* ---- tests ---- */

START_TEST(pictures_and_summary) {
  make_tmpdir();
  char log[512];
  snprintf(log, sizeof log, "%s", in_tmp("run.lcmlog"));
  log_edits ed = {0};
  int events = write_log(log, &ed);
  run_result res = run_replay(log, in_tmp("out"), false, false);
  ck_assert_msg(res.rc == 0, "exit %d: %s", res.rc, res.err);
  ck_assert_str_eq(res.err, "");
  ck_assert_ptr_nonnull(strstr(res.out, "scene: paper-hexagon"));

  /* the pictures, at the sizes the drawing library gives this run */
  wham_replay_read_report rd;
  wham_replay *r = collect(log, &rd);
  ck_assert_int_eq(rd.events, events);
  ck_assert(!rd.truncated);
  wham_draw_run run;
  wham_replay_draw_store store;
  ck_assert_int_eq(wham_replay_draw_run(r, &run, &store), WHAM_OK);
  ck_assert_int_eq(run.n_subgoals, N_SUBGOALS);
  ck_assert_int_eq(run.n_samples, N_TICKS);
  ck_assert_int_eq(run.n_states, N_TICKS + 1);
  ck_assert_int_eq(run.velocity_finger, WHAM_RIGHT);
  wham_draw_options dopt = wham_draw_options_default();
  int w, h;
  wham_draw_scene_size(&dopt, &w, &h);
  assert_picture(in_tmp("out/scene.png"), w, h);
  wham_draw_subgoals_size(&run, &dopt, &w, &h);
  assert_picture(in_tmp("out/subgoals.png"), w, h);
  assert_picture(in_tmp("out/torque.png"), dopt.width, dopt.height);
  assert_picture(in_tmp("out/angle.png"), dopt.width, dopt.height);
  wham_draw_motion_size(&run, &dopt, &w, &h);
  assert_picture(in_tmp("out/motion.png"), w, h);
  wham_draw_network_size(&run, &w, &h);
  assert_picture(in_tmp("out/network.png"), w, h);
  /* frames every 0.1 s of the 0.32 s run: 0, 0.1, 0.2, 0.3 */
  for (int i = 0; i < 4; i++) {
    char name[64];
    snprintf(name, sizeof name, "out/frames/frame_%03d.png", i);
    assert_picture(in_tmp(name), dopt.frame_width, dopt.frame_height);
  }
  ck_assert_int_ne(access(in_tmp("out/frames/frame_004.png"), F_OK), 0);
  char *svg = slurp(in_tmp("out/network.svg"));
  ck_assert_ptr_nonnull(strstr(svg, "<svg"));
  char size_attr[64];
  snprintf(size_attr, sizeof size_attr, "width=\"%d", w);
  ck_assert_msg(strstr(svg, size_attr) != NULL, "network.svg is not %d wide", w);
  ck_assert_ptr_nonnull(strstr(svg, "</svg>"));
  free(svg);
  wham_replay_draw_release(&store);

  /* the summary against the fixture */
  wham_replay_summary s;
  wham_replay_summarize(r, &s);
  ck_assert(s.scene_loaded);
  ck_assert_str_eq(s.scene_name, "paper-hexagon");
  ck_assert(s.has_plan && s.plan_found);
  ck_assert_int_eq(s.plan_subgoals, N_SUBGOALS);
  ck_assert_int_eq(s.plan_path_length, N_SUBGOALS);
  ck_assert_double_eq(s.planning_ms, PLAN_MS);
  ck_assert_int_eq(s.n_intervals, 3);
  double dt = scene.plant.dt;
  double t_switch[4] = {0, 120 * dt, 200 * dt, N_TICKS * dt};
  for (int i = 0; i < 3; i++) {
    ck_assert_int_eq(s.intervals[i].mode, i);
    ck_assert_double_eq_tol(s.intervals[i].t0, t_switch[i], 1e-12);
    ck_assert_double_eq_tol(s.intervals[i].t1, t_switch[i + 1], 1e-12);
  }
  ck_assert_int_eq(s.n_states, N_TICKS + 1);
  ck_assert_int_eq(s.n_commands, N_TICKS);
  ck_assert_int_eq(s.ticks, N_TICKS);
  ck_assert_double_eq_tol(s.duration, fx_states[N_TICKS].t, 1e-12);
  ck_assert_int_eq(s.ignored[1], 2);
  ck_assert(s.end_of_run);
  ck_assert_str_eq(s.ended_by, "wham-run");
  ck_assert_int_eq(s.other_events, 1);
  ck_assert_int_eq(s.wham_events, events - 1);
  /* final error from the fixture's last plant state and the scene's goal
   * (the shipped scene's polygon is written about its centroid) */
  const wham_sim_state *last = &fx_states[N_TICKS];
  double ex = fabs(last->q.x - scene.goal.pose.x), ey = fabs(last->q.y - scene.goal.pose.y);
  double ephi = fabs(last->q.phi - scene.goal.pose.phi);
  ck_assert_double_eq_tol(s.final_error[0], ex, 1e-5);
  ck_assert_double_eq_tol(s.final_error[1], ey, 1e-5);
  ck_assert_double_eq_tol(s.final_error[2], ephi, 1e-5);
  ck_assert(s.goal_reached == (ex <= scene.goal.tolerance[0] && ey <= scene.goal.tolerance[1] &&
                               ephi <= scene.goal.tolerance[2]));
  wham_replay_destroy(r);

  /* summary.json holds the same as --json prints */
  run_result js = run_replay(log, in_tmp("out"), false, true);
  ck_assert_int_eq(js.rc, 0);
  char *file = slurp(in_tmp("out/summary.json"));
  ck_assert_str_eq(file, js.out);
  ck_assert_ptr_nonnull(strstr(file, "\"planning_ms\":12.5"));
  ck_assert_ptr_nonnull(strstr(file, "{\"mode\":\"dynamic\",\"t0\":0.12"));
  free(file);
  free_result(&js);
  free_result(&res);
  drop_tmpdir();
}
END_TEST

START_TEST(verify_untouched_log) {
  make_tmpdir();
  char log[512];
  snprintf(log, sizeof log, "%s", in_tmp("run.lcmlog"));
  log_edits ed = {0};
  write_log(log, &ed);
  wham_replay_read_report rd;
  wham_replay *r = collect(log, &rd);
  wham_replay_verify_report v;
  ck_assert_int_eq(wham_replay_verify(r, NULL, rd.truncated, &v), WHAM_OK);
  ck_assert_msg(v.outcome == WHAM_REPLAY_VERIFY_MATCH, "outcome %d: %s", v.outcome,
                v.n_listed ? v.problem[0] : "");
  ck_assert(v.log_ok);
  ck_assert(v.mu_from_log);
  ck_assert_double_eq(v.mu, PLANT_MU);
  ck_assert_int_eq(v.start_tick, 0);
  ck_assert_int_eq(v.steps, N_TICKS);
  ck_assert_int_eq(v.compared, N_TICKS);
  ck_assert_double_eq(v.max_deviation, 0.0);
  ck_assert_double_eq(v.max_velocity_deviation, 0.0);
  ck_assert_int_eq(v.problems, 0);
  ck_assert_int_eq(v.state_ticks.missing, 0);
  ck_assert_int_eq(v.command_ticks.last, N_TICKS - 1);
  wham_replay_destroy(r);

  run_result res = run_replay(log, in_tmp("out"), true, false);
  ck_assert_msg(res.rc == 0, "exit %d: %s", res.rc, res.err);
  ck_assert_ptr_nonnull(strstr(res.out, "verify: match; log ok"));
  printf("verify, untouched log: %s", strstr(res.out, "  max deviation"));
  free_result(&res);
  drop_tmpdir();
}
END_TEST

/* The plant's friction matters to this run: without the plant's mu in the
 * log the check takes the scene's nominal 0 and finds the run different. */
START_TEST(verify_needs_the_plant_mu) {
  make_tmpdir();
  char log[512];
  snprintf(log, sizeof log, "%s", in_tmp("run.lcmlog"));
  log_edits ed = {0};
  ed.no_plant_mu = true;
  write_log(log, &ed);
  wham_replay_read_report rd;
  wham_replay *r = collect(log, &rd);
  wham_replay_verify_report v;
  ck_assert_int_eq(wham_replay_verify(r, NULL, rd.truncated, &v), WHAM_OK);
  ck_assert(!v.mu_from_log);
  ck_assert_double_eq(v.mu, scene.friction.nominal);
  ck_assert_int_eq(v.outcome, WHAM_REPLAY_VERIFY_DEVIATES);
  ck_assert_double_gt(v.max_deviation, 1e-9);
  printf("verify at the scene's mu instead of the plant's: max deviation %.3g at tick %lld\n",
         v.max_deviation, (long long)v.max_tick);
  wham_replay_destroy(r);
  drop_tmpdir();
}
END_TEST

START_TEST(verify_edited_state) {
  make_tmpdir();
  char log[512];
  snprintf(log, sizeof log, "%s", in_tmp("run.lcmlog"));
  log_edits ed = {0};
  ed.edit_state = true;
  write_log(log, &ed);
  wham_replay_read_report rd;
  wham_replay *r = collect(log, &rd);
  wham_replay_verify_report v;
  ck_assert_int_eq(wham_replay_verify(r, NULL, rd.truncated, &v), WHAM_OK);
  ck_assert_int_eq(v.outcome, WHAM_REPLAY_VERIFY_DEVIATES);
  ck_assert(v.log_ok); /* the log is well formed; its content disagrees */
  ck_assert_int_eq(v.deviating, 1);
  ck_assert_int_eq(v.max_tick, EDITED_TICK);
  ck_assert_double_eq_tol(v.max_deviation, EDIT_DX, 1e-15);
  ck_assert_double_eq_tol(v.max_dev[0], EDIT_DX, 1e-15);
  ck_assert_double_eq(v.max_dev[1], 0.0);
  ck_assert_int_eq(v.steps, N_TICKS);
  wham_replay_destroy(r);

  run_result res = run_replay(log, in_tmp("out"), true, false);
  ck_assert_int_eq(res.rc, 1);
  ck_assert_ptr_nonnull(strstr(res.out, "verify: deviates"));
  ck_assert_ptr_nonnull(strstr(res.out, "tick 150 deviates"));
  printf("verify, one state edited by %g m: %s", EDIT_DX, strstr(res.out, "  max deviation"));
  free_result(&res);
  drop_tmpdir();
}
END_TEST

/* A plant that steps on the wall clock applies the last command it heard;
 * the states say which, and the check follows them. */
START_TEST(verify_wall_clock_plant) {
  make_tmpdir();
  char log[512];
  snprintf(log, sizeof log, "%s", in_tmp("run.lcmlog"));
  log_edits ed = {0};
  ed.wall_clock = true;
  write_log(log, &ed);
  wham_replay_read_report rd;
  wham_replay *r = collect(log, &rd);
  wham_replay_verify_report v;
  ck_assert_int_eq(wham_replay_verify(r, NULL, rd.truncated, &v), WHAM_OK);
  ck_assert_int_eq(v.outcome, WHAM_REPLAY_VERIFY_MATCH);
  ck_assert_double_eq(v.max_deviation, 0.0);
  ck_assert_int_eq(v.compared, N_TICKS);
  ck_assert_int_eq(v.command_ticks.missing, 10); /* reported: a lock-step run has none */
  ck_assert(!v.log_ok);
  wham_replay_destroy(r);
  drop_tmpdir();
}
END_TEST

START_TEST(verify_missing_state_and_bad_command) {
  make_tmpdir();
  char log[512];
  snprintf(log, sizeof log, "%s", in_tmp("run.lcmlog"));
  log_edits ed = {0};
  ed.drop_state = true;
  write_log(log, &ed);
  wham_replay_read_report rd;
  wham_replay *r = collect(log, &rd);
  wham_replay_verify_report v;
  ck_assert_int_eq(wham_replay_verify(r, NULL, rd.truncated, &v), WHAM_OK);
  ck_assert(!v.log_ok);
  ck_assert_int_eq(v.state_ticks.missing, 1);
  ck_assert_int_eq(v.compared, N_TICKS - 1);
  ck_assert_double_eq(v.max_deviation, 0.0); /* the others still match */
  wham_replay_destroy(r);

  log_edits ed2 = {0};
  ed2.corrupt_command = true;
  write_log(log, &ed2);
  r = collect(log, &rd);
  ck_assert_int_eq(wham_replay_undecodable(r, WHAM_REPLAY_CH_COMMAND), 1);
  ck_assert_int_eq(wham_replay_verify(r, NULL, rd.truncated, &v), WHAM_OK);
  ck_assert(!v.log_ok);
  ck_assert_int_eq(v.outcome, WHAM_REPLAY_VERIFY_INCOMPLETE);
  ck_assert_int_eq(v.command_ticks.missing, 1);
  ck_assert_int_eq(v.steps, EDITED_TICK);
  wham_replay_destroy(r);
  run_result res = run_replay(log, in_tmp("out"), true, false);
  ck_assert_int_eq(res.rc, 1);
  ck_assert_ptr_nonnull(strstr(res.err, "do not decode"));
  ck_assert_ptr_nonnull(strstr(res.out, "no command for tick 150"));
  free_result(&res);
  drop_tmpdir();
}
END_TEST

/* Cut the file at path to size bytes. */
static void cut_file(const char *path, long size) { ck_assert_int_eq(truncate(path, size), 0); }

static long file_size(const char *path) {
  struct stat sb;
  ck_assert_int_eq(stat(path, &sb), 0);
  return (long)sb.st_size;
}

START_TEST(truncated_log) {
  make_tmpdir();
  char log[512];
  snprintf(log, sizeof log, "%s", in_tmp("run.lcmlog"));
  log_edits ed = {0};
  int events = write_log(log, &ed);
  long full = file_size(log);
  /* cut inside the last event's data (the end-of-run status), then inside
   * an event's header, 10 bytes after the second-to-last event began */
  static const long cuts[2] = {7, 0};
  for (int c = 0; c < 2; c++) {
    if (c == 1) {
      write_log(log, &ed);
      wham_replay_read_report rd0;
      wham_replay *r0 = collect(log, &rd0);
      wham_replay_destroy(r0);
      /* find where the last event starts: read all but it */
      lcm_eventlog_t *l = lcm_eventlog_create(log, "r");
      lcm_eventlog_event_t *ev;
      long start_last = 0;
      for (int i = 0; i < events - 1; i++) {
        ev = lcm_eventlog_read_next_event(l);
        lcm_eventlog_free_event(ev);
      }
      start_last = (long)ftello(l->f);
      lcm_eventlog_destroy(l);
      cut_file(log, start_last + 10);
    } else {
      cut_file(log, full - cuts[c]);
    }
    wham_replay_read_report rd;
    wham_replay *r = collect(log, &rd);
    ck_assert(rd.truncated);
    ck_assert_int_eq(rd.events, events - 1);
    ck_assert_int_lt(rd.good_bytes, rd.bytes);
    wham_replay_summary s;
    wham_replay_summarize(r, &s);
    ck_assert_int_eq(s.n_states, N_TICKS + 1);
    ck_assert(!s.end_of_run); /* the cut took the end-of-run status */
    wham_replay_destroy(r);
    run_result res = run_replay(log, in_tmp("out"), true, false);
    ck_assert_int_eq(res.rc, 1);
    ck_assert_msg(strstr(res.err, "is truncated") && strstr(res.err, "read up to the cut"),
                  "no clear warning: %s", res.err);
    ck_assert_ptr_nonnull(strstr(res.out, "the log is truncated"));
    ck_assert_int_eq(access(in_tmp("out/summary.json"), F_OK), 0);
    ck_assert_int_eq(access(in_tmp("out/torque.png"), F_OK), 0);
    if (c == 0) printf("truncated log warning: %s", res.err);
    free_result(&res);
  }
  drop_tmpdir();
}
END_TEST

/* An event cut out of the middle of the file: the reader notices the gap in
 * the event numbers, and the check the missing state tick. */
START_TEST(event_cut_out) {
  make_tmpdir();
  char log[512];
  snprintf(log, sizeof log, "%s", in_tmp("run.lcmlog"));
  log_edits ed = {0};
  int events = write_log(log, &ed);
  /* the byte range of event 300 (a state or command in the middle) */
  lcm_eventlog_t *l = lcm_eventlog_create(log, "r");
  long from = 0, to = 0;
  char channel[64] = "";
  for (int i = 0; i <= 300; i++) {
    from = (long)ftello(l->f);
    lcm_eventlog_event_t *ev = lcm_eventlog_read_next_event(l);
    ck_assert_ptr_nonnull(ev);
    snprintf(channel, sizeof channel, "%s", ev->channel);
    lcm_eventlog_free_event(ev);
  }
  to = (long)ftello(l->f);
  lcm_eventlog_destroy(l);
  char *bytes = NULL;
  FILE *f = fopen(log, "rb");
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  bytes = malloc((size_t)n);
  ck_assert_int_eq(fread(bytes, 1, (size_t)n, f), n);
  fclose(f);
  f = fopen(log, "wb");
  fwrite(bytes, 1, (size_t)from, f);
  fwrite(bytes + to, 1, (size_t)(n - to), f);
  fclose(f);
  free(bytes);

  wham_replay_read_report rd;
  wham_replay *r = collect(log, &rd);
  ck_assert_int_eq(rd.events, events - 1);
  ck_assert_int_eq(rd.skipped_events, 1);
  ck_assert(!rd.truncated);
  wham_replay_verify_report v;
  ck_assert_int_eq(wham_replay_verify(r, NULL, rd.truncated, &v), WHAM_OK);
  ck_assert(!v.log_ok);
  bool state = !strcmp(channel, WHAM_CHANNEL_STATE);
  ck_assert_int_eq(state ? v.state_ticks.missing : v.command_ticks.missing, 1);
  wham_replay_destroy(r);
  run_result res = run_replay(log, in_tmp("out"), true, false);
  ck_assert_int_eq(res.rc, 1);
  ck_assert_ptr_nonnull(strstr(res.err, "1 event(s) missing from the log's numbering"));
  free_result(&res);
  drop_tmpdir();
}
END_TEST

START_TEST(no_wham_channels) {
  make_tmpdir();
  char log[512];
  snprintf(log, sizeof log, "%s", in_tmp("other.lcmlog"));
  log_edits ed = {0};
  ed.only_others = true;
  write_log(log, &ed);
  run_result res = run_replay(log, in_tmp("out"), false, false);
  ck_assert_int_eq(res.rc, 2);
  ck_assert_ptr_nonnull(strstr(res.err, "no message on a WHAM_ channel (6 on other channels)"));
  ck_assert_str_eq(res.out, "");
  free_result(&res);
  res = run_replay(in_tmp("missing.lcmlog"), in_tmp("out"), false, false);
  ck_assert_int_eq(res.rc, 2);
  ck_assert_ptr_nonnull(strstr(res.err, "No such file"));
  free_result(&res);
  drop_tmpdir();
}
END_TEST

/* More mode intervals than the summary lists: the count is still one per
 * change of mode (it once grew by one per sample past the listed ones). */
START_TEST(many_intervals) {
  enum { N_ALT = 70, N_TAIL = 100, N = N_ALT + N_TAIL };
  double t[N], zero[N];
  int8_t mode[N];
  for (int i = 0; i < N; i++) {
    t[i] = 0.001 * i;
    zero[i] = 0.0;
    mode[i] = (int8_t)(i < N_ALT ? i % 2 : 2);
  }
  wham_trajectory_t m = {0, (char *)"x", 0, 0.001, 7.0, N, t, zero, zero, zero, mode,
                         zero, zero, zero, zero, zero, zero};
  void *buf;
  size_t len;
  ck_assert_int_eq(wham_msg_encode(&wham_msg_trajectory, &m, &buf, &len), WHAM_OK);
  wham_replay *r = wham_replay_create();
  ck_assert_int_eq(wham_replay_add(r, WHAM_CHANNEL_TRAJECTORY, buf, len), WHAM_OK);
  free(buf);
  wham_replay_summary s;
  wham_replay_summarize(r, &s);
  ck_assert_int_eq(s.n_intervals, N_ALT + 1);
  for (int i = 0; i < WHAM_REPLAY_MAX_INTERVALS; i++) {
    ck_assert_int_eq(s.intervals[i].mode, i % 2);
    ck_assert_double_eq_tol(s.intervals[i].t0, 0.001 * i, 1e-15);
  }
  wham_replay_destroy(r);
}
END_TEST

/* Ticks anywhere in the int64 range: gaps that do not fit an int64 are
 * counted saturated, and nothing overflows (the sanitizer build checks). */
START_TEST(extreme_ticks) {
  wham_replay *r = wham_replay_create();
  const int64_t ticks[3] = {INT64_MIN, 0, INT64_MAX};
  for (int i = 0; i < 3; i++) {
    wham_state_t m;
    memset(&m, 0, sizeof m);
    m.tick = ticks[i];
    m.last_command_tick = -1;
    wham_command_t c;
    memset(&c, 0, sizeof c);
    c.tick = ticks[2 - i];
    void *buf;
    size_t len;
    ck_assert_int_eq(wham_msg_encode(&wham_msg_state, &m, &buf, &len), WHAM_OK);
    ck_assert_int_eq(wham_replay_add(r, WHAM_CHANNEL_STATE, buf, len), WHAM_OK);
    free(buf);
    ck_assert_int_eq(wham_msg_encode(&wham_msg_command, &c, &buf, &len), WHAM_OK);
    ck_assert_int_eq(wham_replay_add(r, WHAM_CHANNEL_COMMAND, buf, len), WHAM_OK);
    free(buf);
  }
  wham_replay_verify_report v;
  ck_assert_int_eq(wham_replay_verify(r, NULL, false, &v), WHAM_OK);
  /* INT64_MIN to 0 misses 2^63 - 1 ticks, 0 to INT64_MAX another 2^63 - 2 */
  ck_assert_int_eq(v.state_ticks.missing, INT64_MAX);
  ck_assert_int_eq(v.state_ticks.first, INT64_MIN);
  ck_assert_int_eq(v.state_ticks.last, INT64_MAX);
  ck_assert_int_eq(v.command_ticks.out_of_order, 2);
  ck_assert_int_eq(v.command_ticks.missing, 0);
  ck_assert(!v.log_ok);
  wham_replay_summary s;
  wham_replay_summarize(r, &s);
  ck_assert_int_eq(s.n_intervals, 1);
  ck_assert_int_eq(s.ticks, INT64_MAX);
  wham_replay_destroy(r);
  /* one gap of exactly 2^63 - 2 ticks fits */
  r = wham_replay_create();
  for (int i = 1; i < 3; i++) {
    wham_state_t m;
    memset(&m, 0, sizeof m);
    m.tick = ticks[i];
    void *buf;
    size_t len;
    ck_assert_int_eq(wham_msg_encode(&wham_msg_state, &m, &buf, &len), WHAM_OK);
    ck_assert_int_eq(wham_replay_add(r, WHAM_CHANNEL_STATE, buf, len), WHAM_OK);
    free(buf);
  }
  ck_assert_int_eq(wham_replay_verify(r, NULL, false, &v), WHAM_OK);
  ck_assert_int_eq(v.state_ticks.missing, INT64_MAX - 1);
  wham_replay_destroy(r);
}
END_TEST

/* A state at a far-off negative tick: the check does not step the plant
 * tick by tick towards the next state with zero torques (it once did, for
 * 10^12 ticks); without a command for the tick it stops at once. */
START_TEST(far_negative_tick) {
  load_scene();
  wham_replay *r = wham_replay_create();
  wham_scene_t sm = {0, (char *)"paper-hexagon", (char *)"paper_hexagon.yaml", scene_text};
  void *buf;
  size_t len;
  ck_assert_int_eq(wham_msg_encode(&wham_msg_scene, &sm, &buf, &len), WHAM_OK);
  ck_assert_int_eq(wham_replay_add(r, WHAM_CHANNEL_SCENE, buf, len), WHAM_OK);
  free(buf);
  ck_assert_ptr_nonnull(wham_replay_scene(r, NULL));
  const int64_t ticks[2] = {-1000000000000LL, 0};
  for (int i = 0; i < 2; i++) {
    wham_state_t m;
    memset(&m, 0, sizeof m);
    m.tick = ticks[i];
    wham_config q0 = wham_scene_initial_config(&scene);
    m.q.x = q0.x;
    m.q.y = q0.y;
    m.q.phi = q0.phi;
    m.q.theta[0] = q0.theta[0];
    m.q.theta[1] = q0.theta[1];
    m.last_command_tick = -1;
    ck_assert_int_eq(wham_msg_encode(&wham_msg_state, &m, &buf, &len), WHAM_OK);
    ck_assert_int_eq(wham_replay_add(r, WHAM_CHANNEL_STATE, buf, len), WHAM_OK);
    free(buf);
  }
  wham_replay_verify_report v;
  ck_assert_int_eq(wham_replay_verify(r, NULL, false, &v), WHAM_OK);
  ck_assert_int_eq(v.steps, 0);
  ck_assert_int_eq(v.outcome, WHAM_REPLAY_VERIFY_INCOMPLETE);
  ck_assert_int_eq(v.start_tick, ticks[0]);
  bool said = false;
  for (int i = 0; i < v.n_listed; i++) said |= strstr(v.problem[i], "no command for tick -1000000000000") != NULL;
  ck_assert(said);
  wham_replay_destroy(r);
}
END_TEST

START_TEST(plant_setting_words) {
  wham_replay_plant_setting p;
  ck_assert(wham_replay_parse_plant_setting("running mu=0.25 dt=0.001", &p));
  ck_assert(p.known && p.friction == WHAM_SIM_MU_FIXED);
  ck_assert_double_eq(p.mu, 0.25);
  ck_assert(p.has_dt);
  ck_assert_double_eq(p.dt, 0.001);
  ck_assert(!p.has_seed);
  ck_assert(wham_replay_parse_plant_setting("friction=random seed=17", &p));
  ck_assert(p.friction == WHAM_SIM_MU_RANDOM && p.has_seed && p.seed == 17);
  ck_assert(!wham_replay_parse_plant_setting("mu=-1", &p));
  ck_assert(!wham_replay_parse_plant_setting("mu=abc", &p));
  ck_assert(!wham_replay_parse_plant_setting("emu=0.3", &p));
  ck_assert(!wham_replay_parse_plant_setting("", &p));
  ck_assert(!wham_replay_parse_plant_setting(NULL, &p));
}
END_TEST

/* ---- the tool as a process ---- */

static pid_t spawn(char *const argv[], const char *out_path, const char *err_path) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid;
  int e = posix_spawn(&pid, argv[0], &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  ck_assert_msg(e == 0, "cannot start %s: %s", argv[0], strerror(e));
  return pid;
}

static int wait_exit(pid_t pid) {
  int status;
  ck_assert_int_eq(waitpid(pid, &status, 0), pid);
  ck_assert_msg(WIFEXITED(status), "process %d did not exit (signal %d)", (int)pid,
                WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return WEXITSTATUS(status);
}

START_TEST(cli_exit_codes) {
  make_tmpdir();
  char log[512];
  snprintf(log, sizeof log, "%s", in_tmp("other.lcmlog"));
  log_edits ed = {0};
  ed.only_others = true;
  write_log(log, &ed);
  char *argv1[] = {(char *)WHAM_REPLAY_BIN, (char *)log, "--out", (char *)in_tmp("o"), NULL};
  ck_assert_int_eq(wait_exit(spawn(argv1, in_tmp("stdout"), in_tmp("stderr"))), 2);
  char *err = slurp(in_tmp("stderr"));
  ck_assert_ptr_nonnull(strstr(err, "no message on a WHAM_ channel"));
  free(err);
  char *argv2[] = {(char *)WHAM_REPLAY_BIN, "--bogus", NULL};
  ck_assert_int_eq(wait_exit(spawn(argv2, in_tmp("stdout"), in_tmp("stderr"))), 2);
  char *argv3[] = {(char *)WHAM_REPLAY_BIN, (char *)log, "--live", NULL};
  ck_assert_int_eq(wait_exit(spawn(argv3, in_tmp("stdout"), in_tmp("stderr"))), 2);
  log_edits ok = {0};
  ok.edit_state = true;
  char run_log[512];
  snprintf(run_log, sizeof run_log, "%s", in_tmp("run.lcmlog"));
  write_log(run_log, &ok);
  char *argv4[] = {(char *)WHAM_REPLAY_BIN, (char *)run_log, "--verify", "--no-pictures", NULL};
  ck_assert_int_eq(wait_exit(spawn(argv4, in_tmp("stdout"), in_tmp("stderr"))), 1);
  ck_assert_int_eq(access(in_tmp("summary.json"), F_OK), 0); /* the log's directory */
  drop_tmpdir();
}
END_TEST

static bool file_has(const char *path, const char *text) {
  FILE *f = fopen(path, "rb");
  if (!f) return false;
  char buf[4096];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  return strstr(buf, text) != NULL;
}

/* lcm-logplayer replaying the log into --live gives the same summary.json
 * as reading the file. */
START_TEST(live_equals_file) {
  if (access("/usr/bin/lcm-logplayer", X_OK) != 0) {
    printf("live_equals_file: /usr/bin/lcm-logplayer missing (Debian liblcm-bin)\n");
    ck_abort_msg("lcm-logplayer is not installed");
  }
  make_tmpdir();
  char log[512];
  snprintf(log, sizeof log, "%s", in_tmp("run.lcmlog"));
  log_edits ed = {0};
  write_log(log, &ed);
  run_result res = run_replay(log, in_tmp("file"), true, true);
  ck_assert_msg(res.rc == 0, "exit %d: %s", res.rc, res.err);
  free_result(&res);

  char url[256];
  ck_assert_int_eq(wham_node_private_url(url, sizeof url, NULL), WHAM_OK);
  char *replay_argv[] = {(char *)WHAM_REPLAY_BIN, "--live", "--lcm-url", url, "--timeout", "60",
                         "--out", (char *)in_tmp("live"), "--verify", "--json", NULL};
  pid_t rp = spawn(replay_argv, in_tmp("live.out"), in_tmp("live.err"));
  /* wait until it listens (LCM keeps nothing for late subscribers) */
  double t0 = wham_node_monotonic_s();
  while (!file_has(in_tmp("live.err"), "listening on")) {
    ck_assert_msg(wham_node_monotonic_s() - t0 < 20, "wham-replay --live never listened");
    nanosleep(&(struct timespec){0, 20000000L}, NULL);
  }
  char lurl[300];
  snprintf(lurl, sizeof lurl, "--lcm-url=%s", url);
  char *player_argv[] = {"/usr/bin/lcm-logplayer", lurl, (char *)log, NULL};
  pid_t pp = spawn(player_argv, in_tmp("player.out"), in_tmp("player.err"));
  ck_assert_int_eq(wait_exit(pp), 0);
  int rc = wait_exit(rp);
  char *live_err = slurp(in_tmp("live.err"));
  if (rc != 0) fprintf(stderr, "wham-replay --live said:\n%s", live_err);
  ck_assert_msg(rc == 0, "wham-replay --live exit %d", rc);
  free(live_err);
  char *a = slurp(in_tmp("file/summary.json")), *b = slurp(in_tmp("live/summary.json"));
  ck_assert_str_eq(a, b);
  char *printed = slurp(in_tmp("live.out"));
  ck_assert_str_eq(printed, b);
  free(printed);
  free(a);
  free(b);
  png_stats st = png_check(in_tmp("live/torque.png"));
  ck_assert_int_gt(st.width, 0);
  drop_tmpdir();
}
END_TEST

static Suite *replay_suite(void) {
  Suite *s = suite_create("replay");
  TCase *tc = tcase_create("file");
  tcase_set_timeout(tc, 300);
  tcase_add_test(tc, pictures_and_summary);
  tcase_add_test(tc, verify_untouched_log);
  tcase_add_test(tc, verify_needs_the_plant_mu);
  tcase_add_test(tc, verify_edited_state);
  tcase_add_test(tc, verify_wall_clock_plant);
  tcase_add_test(tc, verify_missing_state_and_bad_command);
  tcase_add_test(tc, truncated_log);
  tcase_add_test(tc, event_cut_out);
  tcase_add_test(tc, no_wham_channels);
  tcase_add_test(tc, plant_setting_words);
  tcase_add_test(tc, many_intervals);
  tcase_add_test(tc, extreme_ticks);
  tcase_add_test(tc, far_negative_tick);
  suite_add_tcase(s, tc);
  TCase *tp = tcase_create("process");
  tcase_set_timeout(tp, 300);
  tcase_add_test(tp, cli_exit_codes);
  tcase_add_test(tp, live_equals_file);
  suite_add_tcase(s, tp);
  return s;
}

int main(void) {
  SRunner *sr = srunner_create(replay_suite());
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  free(scene_text);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
