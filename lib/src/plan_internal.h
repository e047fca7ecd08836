/* plan_internal.h: what the planner's source files share (private). */
#ifndef WHAM_PLAN_INTERNAL_H
#define WHAM_PLAN_INTERNAL_H

#include "wham/plan.h"

/* One stretch of motion: scene, options, velocity finger and direction. */
typedef struct plan_motion_ctx {
  const wham_scene *scene;
  const wham_plan_options *opt;
  int finger;
  int direction;
  bool check_goal;
} plan_motion_ctx;

/* Re-evaluate n contacts at q (wham_contact_update on each). */
void plan_update_contacts(const wham_scene *s, const wham_config *q, wham_contact *c, int n);
/* Largest |gap| of n contacts [m]. */
double plan_max_gap(const wham_contact *c, int n);
/* Newton projection onto n = 4 (theta[fV] held) or 5 contacts. */
bool plan_project(const wham_scene *s, wham_config *q, wham_contact *c, int n, int fV, double tol);
/* Eq. (4) rates per unit theta_V of the five coordinates. */
wham_status plan_fk(const wham_scene *s, const wham_config *q, const wham_contact c[4], int fV,
                    double rcond_min, double dq[5], double *rcond);

#endif
