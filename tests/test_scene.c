/* Scene files: good scenes load with the right values (poses converted to
 * the centroid, defaults, inertias from closed forms), every bad scene in
 * tests/data/scenes/bad_*.yaml is refused with the line and message its
 * first comment line announces, and a few inputs that cannot carry such a
 * comment (no file, a directory, an empty file, deep nesting, a huge text)
 * are refused cleanly. The expected values are written out here by hand or
 * computed by small helpers of this file, never by the loader's code. */
#include <check.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wham/alloc.h"
#include "wham/scene.h"

#define DATA WHAM_TEST_DATA "/scenes"
#define DEG (3.14159265358979323846 / 180.0)

static wham_scene load_ok(const char *file) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", DATA, file);
  wham_scene s;
  wham_error err;
  wham_status st = wham_scene_load(path, &s, &err);
  ck_assert_msg(st == WHAM_OK, "%s: %s (line %d): %s", file, wham_status_str(st), err.line, err.message);
  ck_assert_str_eq(s.path, path);
  return s;
}

/* Closed forms for a w x h rectangle of mass m: about its centre
 * m (w^2 + h^2) / 12; a link [0, L] x [-t, t] about the joint at the origin
 * m (L^2 / 3 + (2t)^2 / 12). */
static double rect_inertia(double m, double w, double h) { return m * (w * w + h * h) / 12.0; }
static double link_inertia(double m, double L, double t) { return m * (L * L / 3.0 + 4.0 * t * t / 12.0); }

START_TEST(full_scene_values) {
  wham_scene s = load_ok("good_full.yaml");
  ck_assert_str_eq(s.name, "full-box");
  ck_assert_double_eq_tol(s.gravity, 9.80, 1e-15);
  ck_assert_double_eq_tol(s.tilt, 15 * DEG, 1e-15);
  ck_assert_double_eq_tol(s.g_eff, 9.80 * cos(15 * DEG), 1e-12);
  ck_assert_int_eq(s.n_palm, 2);
  ck_assert_double_eq_tol(s.palm[1].v[0].y, -0.06, 1e-15);
  ck_assert_int_eq(s.palm[0].n, 4);

  const wham_finger *l = &s.finger[WHAM_LEFT], *r = &s.finger[WHAM_RIGHT];
  ck_assert(l->present && r->present);
  ck_assert_double_eq_tol(l->joint.x, -0.10, 1e-15);
  ck_assert_double_eq_tol(r->joint.x, 0.10, 1e-15);
  ck_assert_int_eq(l->link.n, 4);
  ck_assert_double_eq_tol(l->mass, 0.12, 1e-15);
  ck_assert_double_eq_tol(l->inertia, 0.0009, 1e-18); /* given */
  ck_assert_double_eq_tol(r->inertia, link_inertia(0.10, 0.15, 0.006), 1e-15); /* computed */
  ck_assert_double_eq_tol(l->com.x, 0.075, 1e-15);
  ck_assert_double_eq_tol(l->com.y, 0.0, 1e-15);
  ck_assert_double_eq_tol(l->angle, 1.1, 1e-15);
  ck_assert_double_eq_tol(l->limits[0], -0.3, 1e-15);
  ck_assert_double_eq_tol(l->limits[1], 2.8, 1e-15);
  ck_assert_double_eq_tol(r->angle, 117 * DEG, 1e-14);
  ck_assert_double_eq_tol(r->limits[0], 20 * DEG, 1e-14);
  ck_assert_double_eq_tol(r->limits[1], 197 * DEG, 1e-14);
  ck_assert_double_eq_tol(l->torque_limit, 7.0, 1e-15);
  ck_assert_double_eq_tol(r->torque_limit, 6.5, 1e-15);

  /* the box [0, 0.06] x [0, 0.04] is stored about its centroid (0.03, 0.02) */
  ck_assert_double_eq_tol(s.object.frame_offset.x, 0.03, 1e-15);
  ck_assert_double_eq_tol(s.object.frame_offset.y, 0.02, 1e-15);
  ck_assert_double_eq_tol(s.object.polygon.v[0].x, -0.03, 1e-15);
  ck_assert_double_eq_tol(s.object.polygon.v[2].y, 0.02, 1e-15);
  ck_assert_double_eq_tol(s.object.mass, 0.353, 1e-15);
  ck_assert_double_eq_tol(s.object.inertia, 0.00021, 1e-18);
  /* frame pose (-0.03, 0, 0) puts the centroid at (0, 0.02) */
  ck_assert_double_eq_tol(s.object.pose.x, 0.0, 1e-15);
  ck_assert_double_eq_tol(s.object.pose.y, 0.02, 1e-15);
  ck_assert_double_eq_tol(s.object.pose.phi, 0.0, 1e-15);
  /* goal frame pose (0.05, 0.06, pi/2): centroid at (0.05 - 0.02, 0.06 + 0.03) */
  ck_assert_double_eq_tol(s.goal.pose.x, 0.03, 1e-15);
  ck_assert_double_eq_tol(s.goal.pose.y, 0.09, 1e-15);
  ck_assert_double_eq_tol(s.goal.pose.phi, 90 * DEG, 1e-15);
  ck_assert_double_eq_tol(s.goal.tolerance[0], 0.005, 1e-15);
  ck_assert_double_eq_tol(s.goal.tolerance[1], 0.006, 1e-15);
  ck_assert_double_eq_tol(s.goal.tolerance[2], 0.04, 1e-15);

  ck_assert_double_eq_tol(s.friction.mu_min, 0.02, 1e-15);
  ck_assert_double_eq_tol(s.friction.mu_max, 0.1, 1e-15);
  ck_assert_double_eq_tol(s.friction.nominal, 0.05, 1e-15);
  ck_assert_double_eq_tol(s.statics.f_min, 0.002, 1e-15);
  ck_assert_uint_eq(s.planner.seed, 42);
  ck_assert_int_eq(s.planner.max_iterations, 300);
  ck_assert_double_eq_tol(s.planner.joint_speed, 0.4, 1e-15);
  ck_assert_double_eq(s.planner.goal_share, 0.75);
  ck_assert_double_eq_tol(s.trajectory.tau_margin, 1.5, 1e-15);
  ck_assert_double_eq_tol(s.trajectory.tau_caging, 0.4, 1e-15);
  ck_assert_double_eq_tol(s.trajectory.segment_time, 0.6, 1e-15);
  ck_assert_double_eq_tol(s.trajectory.dt, 0.002, 1e-15);
  ck_assert_double_eq_tol(s.plant.dt, 0.0005, 1e-15);
  ck_assert_double_eq_tol(s.plant.kp, 50.0, 1e-15);
  ck_assert_double_eq_tol(s.plant.kd, 1.2, 1e-15);

  wham_config q = wham_scene_initial_config(&s);
  ck_assert_double_eq_tol(q.x, 0.0, 1e-15);
  ck_assert_double_eq_tol(q.y, 0.02, 1e-15);
  ck_assert_double_eq_tol(q.theta[WHAM_LEFT], 1.1, 1e-15);
  ck_assert_double_eq_tol(q.theta[WHAM_RIGHT], 117 * DEG, 1e-14);

  wham_error err;
  ck_assert_int_eq(wham_scene_validate(&s, &err), WHAM_OK);
}
END_TEST

START_TEST(minimal_scene_defaults) {
  wham_scene s = load_ok("good_minimal.yaml");
  ck_assert_str_eq(s.name, "minimal");
  ck_assert_double_eq_tol(s.gravity, 9.81, 1e-15);
  ck_assert_double_eq(s.tilt, 0.0);
  ck_assert_double_eq_tol(s.g_eff, 9.81, 1e-15);
  ck_assert(!s.finger[0].present && !s.finger[1].present);
  ck_assert_double_eq_tol(s.object.inertia, rect_inertia(0.2, 0.08, 0.05), 1e-15);
  ck_assert_double_eq_tol(s.object.frame_offset.x, 0.0, 1e-15);
  ck_assert_double_eq_tol(s.object.frame_offset.y, 0.0, 1e-15);
  ck_assert_double_eq(s.goal.tolerance[0], 0.01);
  ck_assert_double_eq(s.goal.tolerance[1], 0.01);
  ck_assert_double_eq(s.goal.tolerance[2], 0.05);
  ck_assert_double_eq(s.friction.nominal, 0.0); /* default mu_min */
  ck_assert_double_eq(s.statics.f_min, 0.001);
  ck_assert_uint_eq(s.planner.seed, 1);
  ck_assert_int_eq(s.planner.max_iterations, 500);
  ck_assert_double_eq(s.planner.joint_speed, 0.5);
  ck_assert_double_eq(s.planner.goal_share, 1.0);
  ck_assert_double_eq(s.trajectory.tau_margin, 2.0);
  ck_assert_double_eq(s.trajectory.tau_caging, 0.5);
  ck_assert_double_eq(s.trajectory.segment_time, 0.5);
  ck_assert_double_eq(s.trajectory.dt, 0.001);
  ck_assert_double_eq(s.plant.dt, 0.001);
  ck_assert_double_eq(s.plant.kp, 60.0);
  ck_assert_double_eq(s.plant.kd, 1.5);
  wham_config q = wham_scene_initial_config(&s);
  ck_assert_double_eq(q.theta[0], 0.0);
  ck_assert_double_eq(q.theta[1], 0.0);
}
END_TEST

START_TEST(scenes_with_fewer_fingers) {
  wham_scene s = load_ok("good_no_fingers.yaml");
  ck_assert(!s.finger[0].present && !s.finger[1].present);
  ck_assert_double_eq_tol(s.tilt, 15 * DEG, 1e-15);
  /* triangle (0,0) (0.05,0) (0.025,0.04): centroid (0.025, 0.04/3),
   * J_c = m (a^2 + b^2 + c^2) / 36 with the squared side lengths */
  ck_assert_double_eq_tol(s.object.frame_offset.x, 0.025, 1e-15);
  ck_assert_double_eq_tol(s.object.frame_offset.y, 0.04 / 3, 1e-15);
  double a2 = 0.05 * 0.05, b2 = 0.025 * 0.025 + 0.04 * 0.04;
  ck_assert_double_eq_tol(s.object.inertia, 0.1 * (a2 + 2 * b2) / 36, 1e-16);
  ck_assert_double_eq_tol(s.object.pose.y, 0.001 + 0.04 / 3, 1e-15);

  s = load_ok("good_one_finger.yaml");
  ck_assert(!s.finger[WHAM_LEFT].present);
  ck_assert(s.finger[WHAM_RIGHT].present);
  ck_assert_double_eq_tol(s.finger[WHAM_RIGHT].inertia, link_inertia(0.12, 0.15, 0.006), 1e-15);
  wham_config q = wham_scene_initial_config(&s);
  ck_assert_double_eq(q.theta[WHAM_LEFT], 0.0);
  ck_assert_double_eq_tol(q.theta[WHAM_RIGHT], 2.0, 1e-15);
  double g_h[2], th[2] = {0.4, 2.0};
  wham_scene_gravity_torques(&s, th, g_h);
  ck_assert_double_eq(g_h[WHAM_LEFT], 0.0);
}
END_TEST

/* The same scene as good_minimal.yaml in flow style, from memory. */
START_TEST(load_string_flow_style) {
  const char *text =
      "{name: minimal, palm: [[[-0.1, -0.02], [0.1, -0.02], [0.1, 0.0], [-0.1, 0.0]]],\n"
      " object: {polygon: [[-0.04, -0.025], [0.04, -0.025], [0.04, 0.025], [-0.04, 0.025]],\n"
      "          mass: 0.2, pose: [0.0, 0.025, 0.0]},\n"
      " goal: {pose: [0.01, 0.04, 1.5707963267948966]}, friction: {bounds: [0.0, 0.3]}}\n";
  wham_scene a, b = load_ok("good_minimal.yaml");
  wham_error err;
  ck_assert_int_eq(wham_scene_load_string(text, strlen(text), "<flow>", &a, &err), WHAM_OK);
  ck_assert_str_eq(a.path, "<flow>");
  memset(a.path, 0, sizeof a.path);
  memset(b.path, 0, sizeof b.path);
  ck_assert(memcmp(&a, &b, sizeof a) == 0);

  /* an error in a string names the given name and the line */
  const char *bad = "name: x\npalm: []\nobject: {polygon: [[0,0],[1,0],[0,1]], mass: -2, pose: [0, 0, 0]}\n";
  ck_assert_int_eq(wham_scene_load_string(bad, strlen(bad), "<mem>", &a, &err), WHAM_ERR_INVALID_SCENE);
  ck_assert_str_eq(err.file, "<mem>");
  ck_assert_int_eq(err.line, 1);
  ck_assert_ptr_nonnull(strstr(err.message, "'goal' is missing"));
}
END_TEST

START_TEST(pose_conversion) {
  /* a box written at its corner, the object tilted by phi */
  const char *text =
      "name: turned\npalm: [[[-0.1, -0.02], [0.1, -0.02], [0.1, 0.0], [-0.1, 0.0]]]\n"
      "object: {polygon: [[0, 0], [0.06, 0], [0.06, 0.04], [0, 0.04]], mass: 0.3, pose: [0.01, 0.2, 0.3]}\n"
      "goal: {pose: [-0.02, 0.3, -1.2]}\nfriction: {bounds: [0, 0.1]}\n";
  wham_scene s;
  wham_error err;
  ck_assert_int_eq(wham_scene_load_string(text, strlen(text), "<turned>", &s, &err), WHAM_OK);
  double c = cos(0.3), sn = sin(0.3);
  ck_assert_double_eq_tol(s.object.pose.x, 0.01 + c * 0.03 - sn * 0.02, 1e-15);
  ck_assert_double_eq_tol(s.object.pose.y, 0.2 + sn * 0.03 + c * 0.02, 1e-15);
  ck_assert_double_eq(s.object.pose.phi, 0.3);
  c = cos(-1.2), sn = sin(-1.2);
  ck_assert_double_eq_tol(s.goal.pose.x, -0.02 + c * 0.03 - sn * 0.02, 1e-15);
  ck_assert_double_eq_tol(s.goal.pose.y, 0.3 + sn * 0.03 + c * 0.02, 1e-15);
  wham_pose f = wham_scene_pose_to_frame(&s, s.object.pose);
  ck_assert_double_eq_tol(f.x, 0.01, 1e-15);
  ck_assert_double_eq_tol(f.y, 0.2, 1e-15);
  ck_assert_double_eq(f.phi, 0.3);
  srand(11);
  for (int k = 0; k < 100; k++) {
    wham_pose p = {rand() / (double)RAND_MAX - 0.5, rand() / (double)RAND_MAX, 6.0 * rand() / RAND_MAX - 3.0};
    wham_pose back = wham_scene_pose_to_frame(&s, wham_scene_pose_from_frame(&s, p));
    ck_assert_double_eq_tol(back.x, p.x, 1e-15);
    ck_assert_double_eq_tol(back.y, p.y, 1e-15);
    /* the world position of a polygon vertex does not depend on the frame */
    wham_pose cp = wham_scene_pose_from_frame(&s, p);
    double vx = p.x + cos(p.phi) * 0.06 - sin(p.phi) * 0.04;
    double wx = cp.x + cos(cp.phi) * s.object.polygon.v[2].x - sin(cp.phi) * s.object.polygon.v[2].y;
    ck_assert_double_eq_tol(wx, vx, 1e-15);
  }
}
END_TEST

/* g_h is the derivative of the finger's potential energy m g_eff y_com(theta)
 * (so that it is the torque that holds the finger): compare with a central
 * difference of that energy, computed here from the link polygon. */
START_TEST(gravity_torques_and_wrench) {
  /* the second scene's link lies off its x axis, so that com.y counts */
  const char *text =
      "name: offset-link\npalm: []\n"
      "fingers: {left: {joint: [-0.1, 0.02], link: [[0, 0.01], [0.12, 0.01], [0.12, 0.03], [0, 0.03]],\n"
      "                 mass: 0.2, angle: -1.0, limits: [-1.5, 1.5], torque_limit: 5}}\n"
      "object: {polygon: [[-0.03, -0.02], [0.03, -0.02], [0.03, 0.02], [-0.03, 0.02]], mass: 0.3, pose: [0, 0.2, 0]}\n"
      "goal: {pose: [0, 0.2, 0]}\nfriction: {bounds: [0, 0.1]}\ntilt_deg: 30\n";
  wham_scene scenes[2];
  scenes[0] = load_ok("good_full.yaml");
  wham_error err;
  ck_assert_int_eq(wham_scene_load_string(text, strlen(text), "<offset>", &scenes[1], &err), WHAM_OK);
  for (int sc = 0; sc < 2; sc++) {
    const wham_scene *s = &scenes[sc];
    for (int k = 0; k < 50; k++) {
      double th[2] = {-3.0 + 0.12 * k, 2.5 - 0.1 * k}, g_h[2];
      wham_scene_gravity_torques(s, th, g_h);
      for (int i = 0; i < 2; i++) {
        const wham_finger *f = &s->finger[i];
        if (!f->present) {
          ck_assert_double_eq(g_h[i], 0.0);
          continue;
        }
        /* vertex mean = centroid for a rectangle */
        double cx = 0.0, cy = 0.0, h = 1e-6;
        for (int j = 0; j < f->link.n; j++) cx += f->link.v[j].x, cy += f->link.v[j].y;
        cx /= f->link.n, cy /= f->link.n;
        double V1 = f->mass * s->g_eff * (f->joint.y + sin(th[i] + h) * cx + cos(th[i] + h) * cy);
        double V0 = f->mass * s->g_eff * (f->joint.y + sin(th[i] - h) * cx + cos(th[i] - h) * cy);
        ck_assert_double_eq_tol(g_h[i], (V1 - V0) / (2 * h), 1e-8);
      }
    }
  }
  ck_assert_double_eq_tol(scenes[1].finger[0].com.y, 0.02, 1e-15);
  double g_O[3];
  wham_scene_gravity_wrench(&scenes[0], g_O);
  ck_assert_double_eq(g_O[0], 0.0);
  ck_assert_double_eq_tol(g_O[1], -0.353 * 9.80 * cos(15 * DEG), 1e-12);
  ck_assert_double_eq(g_O[2], 0.0);
  wham_scene_gravity_wrench(&scenes[1], g_O);
  ck_assert_double_eq_tol(g_O[1], -0.3 * 9.81 * cos(30 * DEG), 1e-12);
}
END_TEST

/* A scene built in code, mutated field by field. */
typedef struct mutation {
  const char *name;
  void (*apply)(wham_scene *s);
  const char *substring;
} mutation;

static void m_none(wham_scene *s) { (void)s; }
static void m_mass(wham_scene *s) { s->object.mass = -1.0; }
static void m_nan_inertia(wham_scene *s) { s->finger[0].inertia = NAN; }
static void m_cw(wham_scene *s) {
  wham_polygon p = s->palm[0];
  for (int i = 0; i < p.n; i++) s->palm[0].v[i] = p.v[p.n - 1 - i];
}
static void m_off_centre(wham_scene *s) { s->object.polygon.v[0].x += 0.01; }
static void m_g_eff(wham_scene *s) { s->g_eff = 9.81; }
static void m_com(wham_scene *s) { s->finger[1].com.x = 0.0; }
static void m_small_inertia(wham_scene *s) { s->finger[1].inertia = 0.5 * s->finger[1].mass * 0.075 * 0.075; }
static void m_limits(wham_scene *s) { s->finger[1].limits[0] = 3.0, s->finger[1].limits[1] = 2.9; }
static void m_dive(wham_scene *s) { s->object.pose.y = 0.0; }
static void m_sweep(wham_scene *s) { s->finger[0].angle = 0.3; }
static void m_iter(wham_scene *s) { s->planner.max_iterations = 0; }
static void m_n_palm(wham_scene *s) { s->n_palm = WHAM_MAX_PALM + 1; }
static void m_bodies(wham_scene *s) { s->n_palm = 0, s->finger[0].present = s->finger[1].present = false; }

static const mutation mutations[] = {
    {"unchanged", m_none, NULL},
    {"negative object mass", m_mass, "object.mass: must be positive"},
    {"NaN finger inertia", m_nan_inertia, "fingers.left.inertia: is not a finite number"},
    {"clockwise palm", m_cw, "palm[0]: the polygon runs clockwise"},
    {"object not about its centroid", m_off_centre, "must be stored about its centroid"},
    {"inconsistent g_eff", m_g_eff, "g_eff: must equal gravity*cos(tilt)"},
    {"wrong finger com", m_com, "fingers.right.com"},
    {"link inertia below the parallel-axis bound", m_small_inertia, "fingers.right.inertia: "},
    {"reversed limits", m_limits, "fingers.right.limits: the limits are not ordered"},
    {"object sunk into the palm", m_dive, "penetrates palm[0] by 20 mm"},
    {"link swept into the object", m_sweep, "penetrates the left finger's link"},
    {"no iterations", m_iter, "planner.max_iterations: must be positive"},
    {"too many palm polygons", m_n_palm, "wham supports 0 to 8"},
    {"no bodies", m_bodies, "no bodies"},
};

START_TEST(validate_built_scene) {
  const mutation *m = &mutations[_i];
  wham_scene s = load_ok("good_full.yaml");
  m->apply(&s);
  wham_error err;
  wham_status st = wham_scene_validate(&s, &err);
  if (!m->substring) {
    ck_assert_int_eq(st, WHAM_OK);
    return;
  }
  ck_assert_msg(st == WHAM_ERR_INVALID_SCENE, "%s: got %s", m->name, wham_status_str(st));
  ck_assert_msg(strstr(err.message, m->substring), "%s: message '%s' lacks '%s'", m->name, err.message, m->substring);
  ck_assert_int_eq(err.line, 0); /* built in code: no line */
}
END_TEST

START_TEST(default_scene) {
  wham_scene d = wham_scene_default();
  wham_error err;
  /* the defaults alone describe no bodies and no object */
  ck_assert_int_eq(wham_scene_validate(&d, &err), WHAM_ERR_INVALID_SCENE);
  ck_assert_double_eq(d.plant.kp, 60.0);
  ck_assert_int_eq(wham_scene_validate(NULL, &err), WHAM_ERR_INVALID_ARG);
  char buf[64];
  wham_error e = {"a.yaml", 3, "bad"};
  wham_error_format(&e, buf, sizeof buf);
  ck_assert_str_eq(buf, "a.yaml:3: bad");
  e.line = 0;
  wham_error_format(&e, buf, sizeof buf);
  ck_assert_str_eq(buf, "a.yaml: bad");
}
END_TEST

/* Every byte of the scene must be zero after a failed load. */
static bool all_zero(const wham_scene *s) {
  const unsigned char *p = (const unsigned char *)s;
  for (size_t i = 0; i < sizeof *s; i++)
    if (p[i]) return false;
  return true;
}

/* ---- out of memory ----
 * The suite installs a wham_allocator (wham/alloc.h) that can fail the k-th
 * allocation libwham makes. Each load below fails one allocation after
 * another until a load runs through without a failure: every failure must
 * come back as WHAM_ERR_NO_MEMORY with a zeroed scene, and the allocator
 * counts that every block taken was given back. */
static long alloc_countdown = -1; /* fail the allocation when it reaches 0; -1: never */
static long alloc_failed;
static long alloc_live;

static bool fail_now(void) {
  if (alloc_countdown < 0) return false;
  if (alloc_countdown-- > 0) return false;
  alloc_failed++;
  return true;
}
static void *t_malloc(size_t n) {
  if (fail_now()) return NULL;
  void *p = malloc(n);
  if (p) alloc_live++;
  return p;
}
static void *t_calloc(size_t n, size_t m) {
  if (fail_now()) return NULL;
  void *p = calloc(n, m);
  if (p) alloc_live++;
  return p;
}
static void *t_realloc(void *p, size_t n) {
  if (fail_now()) return NULL;
  void *q = realloc(p, n);
  if (q && !p) alloc_live++;
  return q;
}
static void t_free(void *p) {
  if (p) alloc_live--;
  free(p);
}
static const wham_allocator failing_allocator = {t_malloc, t_calloc, t_realloc, t_free};

static void walk_allocations(const char *file, wham_status final) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", DATA, file);
  wham_set_allocator(&failing_allocator);
  for (long k = 0;; k++) {
    ck_assert_msg(k < 100000, "%s: the loader never finished", file);
    wham_scene s;
    wham_error err;
    memset(&s, 0xab, sizeof s);
    long before = alloc_failed;
    alloc_countdown = k;
    wham_status st = wham_scene_load(path, &s, &err);
    alloc_countdown = -1;
    ck_assert_msg(alloc_live == 0, "%s: %ld blocks leaked with allocation %ld failing", file, alloc_live, k);
    if (alloc_failed == before) { /* ran through: the real outcome */
      wham_set_allocator(NULL);
      ck_assert_msg(st == final, "%s: %s after %ld allocations", file, wham_status_str(st), k);
      ck_assert_int_gt(k, 10); /* the allocator did see the loader's allocations */
      return;
    }
    ck_assert_msg(st == WHAM_ERR_NO_MEMORY, "%s: allocation %ld failed, got %s (%s)", file, k, wham_status_str(st),
                  err.message);
    ck_assert_msg(strstr(err.message, "out of memory"), "%s: '%s'", file, err.message);
    ck_assert(all_zero(&s));
  }
}

START_TEST(out_of_memory) {
  walk_allocations("good_full.yaml", WHAM_OK);
  walk_allocations("bad_clockwise_polygon.yaml", WHAM_ERR_INVALID_SCENE);
  walk_allocations("bad_yaml_syntax.yaml", WHAM_ERR_PARSE);
}
END_TEST

/* ---- the table of bad files ---- */

#define MAX_BAD 128
static char bad_files[MAX_BAD][256];
static int n_bad;

static int cmp_names(const void *a, const void *b) { return strcmp(a, b); }

static void scan_bad_files(void) {
  DIR *d = opendir(DATA);
  if (!d) return;
  struct dirent *e;
  while ((e = readdir(d)) && n_bad < MAX_BAD) {
    size_t l = strlen(e->d_name);
    if (strncmp(e->d_name, "bad_", 4) == 0 && l > 5 && strcmp(e->d_name + l - 5, ".yaml") == 0 && l < 256)
      snprintf(bad_files[n_bad++], sizeof bad_files[0], "%s", e->d_name);
  }
  closedir(d);
  qsort(bad_files, (size_t)n_bad, sizeof bad_files[0], cmp_names);
}

static char *read_all(const char *path, size_t *len) {
  FILE *fp = fopen(path, "rb");
  ck_assert_ptr_nonnull(fp);
  char *buf = malloc(1 << 16);
  ck_assert_ptr_nonnull(buf);
  *len = fread(buf, 1, 1 << 16, fp);
  ck_assert(feof(fp));
  fclose(fp);
  return buf;
}


START_TEST(enough_bad_files) { ck_assert_int_ge(n_bad, 20); }
END_TEST

START_TEST(bad_scene_file) {
  const char *file = bad_files[_i];
  char path[512];
  snprintf(path, sizeof path, "%s/%s", DATA, file);
  /* header: "# expect: LINE: SUBSTRING", optionally "# status: parse|invalid" */
  FILE *fp = fopen(path, "rb");
  ck_assert_ptr_nonnull(fp);
  char head[2][256] = {"", ""};
  for (int i = 0; i < 2; i++)
    if (!fgets(head[i], sizeof head[i], fp)) head[i][0] = '\0';
  fclose(fp);
  int line = -1, off = 0;
  ck_assert_msg(sscanf(head[0], "# expect: %d: %n", &line, &off) == 1 && off > 0, "%s: no '# expect:' line", file);
  char want[256];
  snprintf(want, sizeof want, "%s", head[0] + off);
  want[strcspn(want, "\r\n")] = '\0';
  wham_status want_st = WHAM_ERR_INVALID_SCENE;
  if (strncmp(head[1], "# status: parse", 15) == 0) want_st = WHAM_ERR_PARSE;

  wham_scene s;
  memset(&s, 0xab, sizeof s);
  wham_error err;
  wham_status st = wham_scene_load(path, &s, &err);
  ck_assert_msg(st == want_st, "%s: status %s, expected %s (%d: %s)", file, wham_status_str(st),
                wham_status_str(want_st), err.line, err.message);
  ck_assert_msg(err.line == line, "%s: line %d, expected %d (%s)", file, err.line, line, err.message);
  ck_assert_msg(strstr(err.message, want) != NULL, "%s: message '%s' lacks '%s'", file, err.message, want);
  ck_assert_str_eq(err.file, path);
  ck_assert_msg(all_zero(&s), "%s: scene not zeroed", file);
  /* without an error struct as well */
  ck_assert_int_eq(wham_scene_load(path, &s, NULL), want_st);
  /* and the same from memory */
  size_t len;
  char *text = read_all(path, &len);
  wham_error err2;
  ck_assert_int_eq(wham_scene_load_string(text, len, path, &s, &err2), want_st);
  free(text);
  ck_assert(memcmp(&err, &err2, sizeof err) == 0);
  ck_assert(all_zero(&s));
}
END_TEST

/* Every prefix of a good file and many random byte changes of it: each load
 * either succeeds with a scene that validates or fails with a line inside
 * the text, a message, and a zeroed scene. Under the sanitizers this walks
 * the error paths of the parser and the walker for leaks and overruns. */
static void check_outcome(const char *text, size_t len, const char *what) {
  wham_scene s;
  wham_error err;
  memset(&s, 0xab, sizeof s);
  wham_status st = wham_scene_load_string(text, len, "<fuzz>", &s, &err);
  if (st == WHAM_OK) {
    ck_assert_msg(wham_scene_validate(&s, &err) == WHAM_OK, "%s: loaded but invalid: %s", what, err.message);
    return;
  }
  ck_assert_msg(st == WHAM_ERR_PARSE || st == WHAM_ERR_INVALID_SCENE, "%s: %s", what, wham_status_str(st));
  int lines = 1;
  for (size_t i = 0; i < len; i++) lines += text[i] == '\n';
  ck_assert_msg(err.line >= 0 && err.line <= lines, "%s: line %d of %d", what, err.line, lines);
  ck_assert_msg(err.message[0] != '\0', "%s: no message", what);
  ck_assert_msg(all_zero(&s), "%s: scene not zeroed", what);
}

START_TEST(prefixes_and_mutations) {
  size_t len;
  char *text = read_all(DATA "/good_full.yaml", &len);
  char what[64];
  for (size_t k = 0; k <= len; k++) {
    snprintf(what, sizeof what, "prefix %zu", k);
    check_outcome(text, k, what);
  }
  static const char alphabet[] = " \t\n-:,[]{}#&*!|>'\"%@`0123456789.eE+xyz\x80\xff";
  char *m = malloc(len);
  ck_assert_ptr_nonnull(m);
  srand(2);
  int ok = 0;
  for (int k = 0; k < 3000; k++) {
    memcpy(m, text, len);
    int changes = 1 + rand() % 3;
    for (int j = 0; j < changes; j++) m[rand() % len] = alphabet[rand() % (int)(sizeof alphabet - 1)];
    snprintf(what, sizeof what, "mutation %d", k);
    check_outcome(m, len, what);
    wham_scene s;
    ok += wham_scene_load_string(m, len, "<fuzz>", &s, NULL) == WHAM_OK;
  }
  /* some changes land in comments or digits and leave a good scene */
  ck_assert_int_gt(ok, 0);
  ck_assert_int_lt(ok, 3000);
  free(m);
  free(text);
}
END_TEST

/* The scenes shipped in scenes/ load and validate. */
#define MAX_SHIPPED 64
static char shipped[MAX_SHIPPED][256];
static int n_shipped;

static void scan_shipped(void) {
  DIR *d = opendir(WHAM_SCENES);
  if (!d) return;
  struct dirent *e;
  while ((e = readdir(d)) && n_shipped < MAX_SHIPPED) {
    size_t l = strlen(e->d_name);
    if (l > 5 && l < 256 && strcmp(e->d_name + l - 5, ".yaml") == 0)
      snprintf(shipped[n_shipped++], sizeof shipped[0], "%s", e->d_name);
  }
  closedir(d);
  qsort(shipped, (size_t)n_shipped, sizeof shipped[0], cmp_names);
}

START_TEST(shipped_scene) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", WHAM_SCENES, shipped[_i]);
  wham_scene s;
  wham_error err;
  wham_status st = wham_scene_load(path, &s, &err);
  ck_assert_msg(st == WHAM_OK, "%s:%d: %s", shipped[_i], err.line, err.message);
  ck_assert_int_eq(wham_scene_validate(&s, &err), WHAM_OK);
}
END_TEST

/* ---- inputs that cannot carry a header comment ---- */

static char *repeat(const char *head, const char *unit, int n, const char *tail) {
  size_t hl = strlen(head), ul = strlen(unit), tl = strlen(tail);
  char *t = malloc(hl + ul * (size_t)n + tl + 1);
  ck_assert_ptr_nonnull(t);
  memcpy(t, head, hl);
  for (int i = 0; i < n; i++) memcpy(t + hl + ul * (size_t)i, unit, ul);
  memcpy(t + hl + ul * (size_t)n, tail, tl + 1);
  return t;
}

typedef struct special {
  const char *name;
  const char *path;    /* a file, or NULL for text */
  int kind;            /* 0 file, 1 deep nesting, 2 huge text, 3 NUL byte, 4 many nodes */
  wham_status status;
  int line;
  const char *substring;
} special;

static const special specials[] = {
    {"nonexistent file", DATA "/no_such_scene.yaml", 0, WHAM_ERR_IO, 0, "No such file or directory"},
    {"a directory", DATA, 0, WHAM_ERR_IO, 0, "Is a directory"},
    {"zero-byte file", DATA "/empty.yaml", 0, WHAM_ERR_PARSE, 0, "the file is empty"},
    {"nesting 10000 deep", NULL, 1, WHAM_ERR_PARSE, 2, "nest deeper than 32 levels"},
    {"two megabytes", NULL, 2, WHAM_ERR_PARSE, 0, "scene files may be at most 1048576 bytes"},
    {"a NUL byte", NULL, 3, WHAM_ERR_PARSE, 2, "not a YAML text file"},
    {"200000 values", NULL, 4, WHAM_ERR_PARSE, 2, "more than 100000 values"},
};

START_TEST(special_input) {
  const special *sp = &specials[_i];
  wham_scene s;
  memset(&s, 0xab, sizeof s);
  wham_error err;
  wham_status st;
  if (sp->kind == 0) {
    st = wham_scene_load(sp->path, &s, &err);
  } else {
    char *t = NULL;
    size_t len;
    if (sp->kind == 1) t = repeat("name: x\npalm: ", "[", 10000, "");
    if (sp->kind == 2) t = repeat("name: x\n", "# padding padding padding padding padding padding\n", 42000, "");
    if (sp->kind == 3) t = repeat("name: x\npalm: [", "", 0, "]\n");
    if (sp->kind == 4) t = repeat("name: x\npalm: [", "1,", 200000, "1]\n");
    len = strlen(t);
    if (sp->kind == 3) t[len - 2] = '\0'; /* "]" becomes NUL: len stays */
    st = wham_scene_load_string(t, len, "<text>", &s, &err);
    free(t);
  }
  ck_assert_msg(st == sp->status, "%s: %s (%d: %s)", sp->name, wham_status_str(st), err.line, err.message);
  ck_assert_msg(err.line == sp->line, "%s: line %d, expected %d (%s)", sp->name, err.line, sp->line, err.message);
  ck_assert_msg(strstr(err.message, sp->substring), "%s: '%s' lacks '%s'", sp->name, err.message, sp->substring);
  ck_assert(all_zero(&s));
}
END_TEST

/* Files read through several buffer sizes: a good scene padded with
 * comments to 20000 bytes loads, one padded past 1 MiB is refused. */
static void write_padded(const char *path, size_t pad, char *name, size_t name_size) {
  size_t len;
  char *text = read_all(DATA "/good_minimal.yaml", &len);
  snprintf(name, name_size, "%s", path);
  FILE *fp = fopen(name, "wb");
  ck_assert_ptr_nonnull(fp);
  fwrite(text, 1, len, fp);
  for (size_t i = 0; i + 20 <= pad; i += 20) fputs("# padding padding..\n", fp);
  fclose(fp);
  free(text);
}

START_TEST(large_files) {
  char name[256];
  wham_scene s;
  wham_error err;
  write_padded("test_scene_padded.yaml", 20000, name, sizeof name);
  ck_assert_int_eq(wham_scene_load(name, &s, &err), WHAM_OK);
  ck_assert_str_eq(s.name, "minimal");
  write_padded("test_scene_huge.yaml", 1100000, name, sizeof name);
  ck_assert_int_eq(wham_scene_load(name, &s, &err), WHAM_ERR_PARSE);
  ck_assert_ptr_nonnull(strstr(err.message, "larger than 1048576 bytes"));
  ck_assert(all_zero(&s));
  remove("test_scene_padded.yaml");
  remove("test_scene_huge.yaml");
}
END_TEST

START_TEST(null_arguments) {
  wham_scene s;
  wham_error err;
  ck_assert_int_eq(wham_scene_load(NULL, &s, &err), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_scene_load(DATA "/good_full.yaml", NULL, &err), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_scene_load_string(NULL, 0, "x", &s, &err), WHAM_ERR_INVALID_ARG);
  ck_assert_int_eq(wham_scene_load_string("name: x", 7, NULL, NULL, NULL), WHAM_ERR_INVALID_ARG);
}
END_TEST

int main(void) {
  scan_bad_files();
  scan_shipped();
  Suite *su = suite_create("scene");
  TCase *good = tcase_create("good");
  tcase_add_test(good, full_scene_values);
  tcase_add_test(good, minimal_scene_defaults);
  tcase_add_test(good, scenes_with_fewer_fingers);
  tcase_add_test(good, load_string_flow_style);
  tcase_add_test(good, pose_conversion);
  tcase_add_test(good, gravity_torques_and_wrench);
  tcase_add_test(good, default_scene);
  tcase_add_loop_test(good, validate_built_scene, 0, (int)(sizeof mutations / sizeof mutations[0]));
  suite_add_tcase(su, good);
  TCase *bad = tcase_create("bad");
  tcase_add_test(bad, enough_bad_files);
  tcase_add_loop_test(bad, bad_scene_file, 0, n_bad);
  tcase_add_loop_test(bad, special_input, 0, (int)(sizeof specials / sizeof specials[0]));
  tcase_add_test(bad, null_arguments);
  tcase_add_test(bad, large_files);
  tcase_add_test(bad, prefixes_and_mutations);
  tcase_add_test(bad, out_of_memory);
  TCase *ship = tcase_create("shipped");
  tcase_add_loop_test(ship, shipped_scene, 0, n_shipped);
  suite_add_tcase(su, ship);
  tcase_set_timeout(bad, 30);
  suite_add_tcase(su, bad);
  SRunner *sr = srunner_create(su);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
