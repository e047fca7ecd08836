/* The statics module on the shipped scenes, through the contact module:
 * closed form against NLopt on random configurations of every scene, and
 * the applicable torque range along a quasi-static motion is continuous. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wham/contact.h"
#include "wham/scene.h"
#include "wham/statics.h"

static const char *const SHIPPED[] = {"paper_hexagon.yaml", "regular_hexagon.yaml", "pentagon.yaml"};

static wham_scene load(int i) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", WHAM_SCENES, SHIPPED[i]);
  wham_scene s;
  wham_error e;
  ck_assert_msg(wham_scene_load(path, &s, &e) == WHAM_OK, "%s:%d: %s", e.file, e.line, e.message);
  return s;
}

static double urand(unsigned *seed, double lo, double hi) {
  *seed = *seed * 1103515245u + 12345u;
  return lo + (hi - lo) * ((*seed >> 8) & 0xffffff) / (double)0xffffff;
}

static double rel(double a, double b) { return fabs(a - b) / fmax(1.0, fmax(fabs(a), fabs(b))); }

/* Random configurations around the initial one, with the initial contact
 * features re-evaluated there (the matrices of a nearby four-contact set). */
START_TEST(closed_form_matches_nlopt) {
  wham_scene s = load(_i);
  wham_config q0 = wham_scene_initial_config(&s);
  wham_contact c0[WHAM_MAX_CONTACTS];
  int n = 0;
  ck_assert_int_eq(wham_contacts_find(&s, &q0, NULL, c0, WHAM_MAX_CONTACTS, &n), WHAM_OK);
  ck_assert_int_eq(n, 4);
  unsigned seed = 77u + (unsigned)_i;
  int compared = 0, nonempty = 0;
  double worst = 0.0;
  for (int k = 0; k < 300; k++) {
    wham_config q = q0;
    q.x += urand(&seed, -0.01, 0.01);
    q.y += urand(&seed, -0.005, 0.005);
    q.phi += urand(&seed, -0.3, 0.3);
    q.theta[0] += urand(&seed, -0.2, 0.2);
    q.theta[1] += urand(&seed, -0.2, 0.2);
    wham_contact c[4];
    for (int i = 0; i < 4; i++) c[i] = wham_contact_update(&s, &q, &c0[i]);
    int vf = k % 2;
    double w = (k / 2) % 2 ? 0.5 : -0.5;
    wham_statics_problem p;
    ck_assert_int_eq(wham_statics_problem_from_contacts(&p, &s, &q, c, 4, vf), WHAM_OK);
    wham_statics_options opt = wham_statics_options_default();
    wham_statics_fk_result fk;
    if (wham_statics_fk(&p, w, &opt, &fk) != WHAM_OK) continue;
    memcpy(p.xi, fk.xi, sizeof p.xi);
    for (int m = 0; m < 2; m++) {
      double mu = m ? s.friction.mu_max : s.friction.mu_min;
      double mus[4] = {mu, mu, mu, mu};
      wham_statics_range_report a, b;
      if (wham_statics_torque_range(&p, mus, WHAM_STATICS_CLOSED_FORM, &opt, &a) != WHAM_OK) continue;
      if (wham_statics_torque_range(&p, mus, WHAM_STATICS_NLOPT, &opt, &b) != WHAM_OK) continue;
      compared++;
      ck_assert_msg(a.range.empty == b.range.empty, "%s k=%d: closed form %s, NLopt %s", s.name, k,
                    a.range.empty ? "empty" : "nonempty", b.range.empty ? "empty" : "nonempty");
      if (a.range.empty) continue;
      nonempty++;
      worst = fmax(worst, fmax(rel(a.range.lo, b.range.lo), rel(a.range.hi, b.range.hi)));
    }
  }
  printf("%s: %d ranges compared, %d nonempty, largest relative difference %.3e\n", s.name, compared,
         nonempty, worst);
  ck_assert_int_gt(nonempty, 50);
  ck_assert_msg(worst < 1e-8, "%s: closed form and NLopt differ by %.3e", s.name, worst);
}
END_TEST

/* Solve a 4 x 4 system by Gaussian elimination with partial pivoting. */
static int solve4(double A[4][4], double b[4], double x[4]) {
  for (int c = 0; c < 4; c++) {
    int piv = c;
    for (int r = c + 1; r < 4; r++)
      if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
    if (fabs(A[piv][c]) < 1e-14) return -1;
    for (int k = 0; k < 4; k++) {
      double t = A[c][k];
      A[c][k] = A[piv][k];
      A[piv][k] = t;
    }
    double t = b[c];
    b[c] = b[piv];
    b[piv] = t;
    for (int r = c + 1; r < 4; r++) {
      double f = A[r][c] / A[c][c];
      for (int k = c; k < 4; k++) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = 3; r >= 0; r--) {
    double acc = b[r];
    for (int k = r + 1; k < 4; k++) acc -= A[r][k] * x[k];
    x[r] = acc / A[r][r];
  }
  return 0;
}

/* Put the four contacts back on their edges by Newton on (x, y, phi,
 * theta_T), the velocity finger held. */
static void project(const wham_scene *s, wham_config *q, const wham_contact *c0, int tf) {
  for (int it = 0; it < 20; it++) {
    wham_contact c[4];
    double g[4], worst = 0.0;
    for (int i = 0; i < 4; i++) {
      c[i] = wham_contact_update(s, q, &c0[i]);
      g[i] = -c[i].gap;
      worst = fmax(worst, fabs(g[i]));
    }
    if (worst < 1e-13) return;
    double Gn[12], Jn[8], A[4][4], d[4];
    wham_contact_matrices(s, q, c, 4, Gn, NULL, Jn, NULL);
    for (int i = 0; i < 4; i++) {
      for (int r = 0; r < 3; r++) A[i][r] = Gn[r * 4 + i];
      A[i][3] = -Jn[i * 2 + tf];
    }
    ck_assert_int_eq(solve4(A, g, d), 0);
    q->x += d[0];
    q->y += d[1];
    q->phi += d[2];
    q->theta[tf] += d[3];
  }
}

/* Walk the paper hexagon quasi-statically (left finger clockwise) and
 * return the largest jump of the intersection's bounds between steps. */
static double walk(double step, int steps, int *taken) {
  wham_scene s = load(0);
  wham_config q = wham_scene_initial_config(&s);
  wham_contact c0[WHAM_MAX_CONTACTS];
  int n = 0;
  ck_assert_int_eq(wham_contacts_find(&s, &q, NULL, c0, WHAM_MAX_CONTACTS, &n), WHAM_OK);
  ck_assert_int_eq(n, 4);
  const int vf = WHAM_LEFT, tf = WHAM_RIGHT;
  double prev_lo = NAN, prev_hi = NAN, jump = 0.0;
  *taken = 0;
  for (int k = 0; k < steps; k++) {
    wham_contact c[4];
    bool on_edges = true;
    for (int i = 0; i < 4; i++) {
      c[i] = wham_contact_update(&s, &q, &c0[i]);
      if (c[i].edge_param < 0.0 || c[i].edge_param > 1.0) on_edges = false;
    }
    if (!on_edges) break; /* a contact change: continuity is not claimed across it */
    wham_statics_problem p;
    ck_assert_int_eq(wham_statics_problem_from_contacts(&p, &s, &q, c, 4, vf), WHAM_OK);
    wham_statics_options opt = wham_statics_options_default();
    wham_statics_fk_result fk;
    ck_assert_int_eq(wham_statics_fk(&p, -1.0, &opt, &fk), WHAM_OK);
    memcpy(p.xi, fk.xi, sizeof p.xi);
    wham_statics_bounds_report r;
    ck_assert_int_eq(wham_statics_friction_ranges(&p, s.friction.mu_min, s.friction.mu_max,
                                                  WHAM_STATICS_CLOSED_FORM, false, &opt, &r), WHAM_OK);
    if (r.intersection.empty) break;
    if (!isnan(prev_lo))
      jump = fmax(jump, fmax(fabs(r.intersection.lo - prev_lo), fabs(r.intersection.hi - prev_hi)));
    prev_lo = r.intersection.lo;
    prev_hi = r.intersection.hi;
    /* move: the velocity finger by -step, the rest by eq. (4), then project */
    q.x += -step * fk.object_velocity[0];
    q.y += -step * fk.object_velocity[1];
    q.phi += -step * fk.object_velocity[2];
    q.theta[tf] += -step * fk.torque_finger_velocity;
    q.theta[vf] -= step;
    project(&s, &q, c0, tf);
    (*taken)++;
  }
  return jump;
}

START_TEST(range_is_continuous_along_a_motion) {
  int n1 = 0, n2 = 0;
  double j1 = walk(2e-3, 50, &n1);
  double j2 = walk(1e-3, 100, &n2);
  printf("range along the motion: largest jump %.3e N m per 2 mrad (%d steps), %.3e per 1 mrad (%d steps)\n",
         j1, n1, j2, n2);
  ck_assert_int_gt(n1, 10);
  ck_assert(j1 > 0.0);
  ck_assert_msg(j2 < 0.7 * j1, "halving the step did not shrink the jumps: %.3e -> %.3e", j1, j2);
}
END_TEST

int main(void) {
  Suite *su = suite_create("statics_scenes");
  TCase *tc = tcase_create("scenes");
  tcase_set_timeout(tc, 60);
  tcase_add_loop_test(tc, closed_form_matches_nlopt, 0, 3);
  tcase_add_test(tc, range_is_continuous_along_a_motion);
  suite_add_tcase(su, tc);
  SRunner *sr = srunner_create(su);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
