/* Geometry: mass properties against closed forms, polygon checks, SAT. */
#include <check.h>
#include <math.h>
#include <stdlib.h>

#include "wham/geom.h"

static wham_polygon rect(double x0, double y0, double w, double h) {
  wham_polygon p = {4, {{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}, {x0, y0 + h}}};
  return p;
}

START_TEST(rectangle_mass_properties) {
  wham_polygon p = rect(0.3, -0.2, 0.08, 0.05);
  ck_assert_double_eq_tol(wham_polygon_area(&p), 0.08 * 0.05, 1e-15);
  wham_vec2 c = wham_polygon_centroid(&p);
  ck_assert_double_eq_tol(c.x, 0.34, 1e-14);
  ck_assert_double_eq_tol(c.y, -0.175, 1e-14);
  double m = 0.7, I = m * (0.08 * 0.08 + 0.05 * 0.05) / 12.0;
  ck_assert_double_eq_tol(wham_polygon_inertia(&p, m), I, 1e-12 * I);
  /* parallel axis theorem about a corner */
  wham_vec2 q = p.v[0];
  double d2 = (c.x - q.x) * (c.x - q.x) + (c.y - q.y) * (c.y - q.y);
  ck_assert_double_eq_tol(wham_polygon_inertia_about(&p, m, q), I + m * d2, 1e-12 * I);
}
END_TEST

START_TEST(triangle_mass_properties) {
  /* right triangle with legs a, b: centroid (a/3, b/3), J_c = m (a^2+b^2)/18 */
  double a = 0.09, b = 0.04, m = 0.2;
  wham_polygon p = {3, {{0, 0}, {a, 0}, {0, b}}};
  ck_assert_double_eq_tol(wham_polygon_area(&p), 0.5 * a * b, 1e-16);
  wham_vec2 c = wham_polygon_centroid(&p);
  ck_assert_double_eq_tol(c.x, a / 3, 1e-15);
  ck_assert_double_eq_tol(c.y, b / 3, 1e-15);
  double I = m * (a * a + b * b) / 18.0;
  ck_assert_double_eq_tol(wham_polygon_inertia(&p, m), I, 1e-12 * I);
}
END_TEST

START_TEST(regular_polygon_mass_properties) {
  /* regular k-gon of circumradius R: area k R^2 sin(2pi/k)/2,
   * J_c = m R^2 (1 + 2 cos^2(pi/k)) / 6 */
  for (int k = 3; k <= 12; k++) {
    double R = 0.05, m = 0.335;
    wham_polygon p = {.n = k};
    for (int i = 0; i < k; i++)
      p.v[i] = wham_v2(0.1 + R * cos(2 * WHAM_PI * i / k + 0.3), -0.02 + R * sin(2 * WHAM_PI * i / k + 0.3));
    double A = k * R * R * sin(2 * WHAM_PI / k) / 2;
    ck_assert_double_eq_tol(wham_polygon_area(&p), A, 1e-14);
    wham_vec2 c = wham_polygon_centroid(&p);
    ck_assert_double_eq_tol(c.x, 0.1, 1e-14);
    ck_assert_double_eq_tol(c.y, -0.02, 1e-14);
    double cp = cos(WHAM_PI / k);
    double I = m * R * R * (1 + 2 * cp * cp) / 6;
    ck_assert_double_eq_tol(wham_polygon_inertia(&p, m), I, 1e-12 * I);
    ck_assert_int_eq(wham_polygon_check(&p), WHAM_POLYGON_OK);
  }
}
END_TEST

START_TEST(polygon_defects) {
  wham_polygon ok = rect(0, 0, 1, 1);
  ck_assert_int_eq(wham_polygon_check(&ok), WHAM_POLYGON_OK);
  wham_polygon cw = {4, {{0, 0}, {0, 1}, {1, 1}, {1, 0}}};
  ck_assert_int_eq(wham_polygon_check(&cw), WHAM_POLYGON_CLOCKWISE);
  wham_polygon dart = {4, {{0, 0}, {2, 0}, {0.5, 0.5}, {0, 2}}};
  ck_assert_int_eq(wham_polygon_check(&dart), WHAM_POLYGON_NOT_CONVEX);
  wham_polygon star = {.n = 5};
  for (int i = 0; i < 5; i++) star.v[i] = wham_v2(cos(4 * WHAM_PI * i / 5), sin(4 * WHAM_PI * i / 5));
  ck_assert_int_eq(wham_polygon_check(&star), WHAM_POLYGON_NOT_CONVEX);
  wham_polygon two = {2, {{0, 0}, {1, 0}}};
  ck_assert_int_eq(wham_polygon_check(&two), WHAM_POLYGON_TOO_FEW);
  wham_polygon nan = rect(0, 0, 1, 1);
  nan.v[2].y = NAN;
  ck_assert_int_eq(wham_polygon_check(&nan), WHAM_POLYGON_NOT_FINITE);
  wham_polygon flat = {3, {{0, 0}, {1, 0}, {2, 0}}};
  ck_assert_int_eq(wham_polygon_check(&flat), WHAM_POLYGON_DEGENERATE);
  wham_polygon collinear = {4, {{0, 0}, {1, 0}, {2, 0}, {1, 1}}};
  ck_assert_int_eq(wham_polygon_check(&collinear), WHAM_POLYGON_NOT_CONVEX);
}
END_TEST

START_TEST(separating_axis_penetration) {
  wham_polygon a = rect(0, 0, 1, 1);
  wham_polygon b = rect(0.9, 0.2, 1, 1);
  ck_assert_double_eq_tol(wham_polygon_penetration(&a, &b), 0.1, 1e-14);
  wham_polygon c = rect(1.25, 0, 1, 1);
  ck_assert_double_eq_tol(wham_polygon_penetration(&a, &c), -0.25, 1e-14);
}
END_TEST

START_TEST(pose_round_trip) {
  srand(7);
  for (int k = 0; k < 100; k++) {
    wham_pose p = {rand() / (double)RAND_MAX - 0.5, rand() / (double)RAND_MAX, 6.0 * rand() / RAND_MAX - 3.0};
    wham_vec2 a = wham_v2(rand() / (double)RAND_MAX, -rand() / (double)RAND_MAX);
    wham_vec2 b = wham_pose_inverse_apply(p, wham_pose_apply(p, a));
    ck_assert_double_eq_tol(a.x, b.x, 1e-14);
    ck_assert_double_eq_tol(a.y, b.y, 1e-14);
  }
  ck_assert_double_eq_tol(wham_wrap_angle(3 * WHAM_PI / 2), -WHAM_PI / 2, 1e-15);
  ck_assert_double_eq_tol(wham_wrap_angle(-WHAM_PI), WHAM_PI, 1e-15);
}
END_TEST

int main(void) {
  Suite *s = suite_create("geom");
  TCase *tc = tcase_create("geom");
  tcase_add_test(tc, rectangle_mass_properties);
  tcase_add_test(tc, triangle_mass_properties);
  tcase_add_test(tc, regular_polygon_mass_properties);
  tcase_add_test(tc, polygon_defects);
  tcase_add_test(tc, separating_axis_penetration);
  tcase_add_test(tc, pose_round_trip);
  suite_add_tcase(s, tc);
  SRunner *sr = srunner_create(s);
  srunner_run_all(sr, CK_NORMAL);
  int failed = srunner_ntests_failed(sr);
  srunner_free(sr);
  return failed ? EXIT_FAILURE : EXIT_SUCCESS;
}
