/* planner_node.h: wham-planner as the process of a run: plan, then publish
 * the scene on WHAM_SCENE and the plan on WHAM_PLAN until the trajectory
 * process acknowledges it. */
#ifndef WHAM_TOOLS_PLANNER_NODE_H
#define WHAM_TOOLS_PLANNER_NODE_H

#include <lcm/lcm.h>
#include <stdbool.h>
#include <stddef.h>

#include "planner_tool.h"
#include "wham/plan.h"
#include "wham/scene.h"
#include "wham/status.h"

typedef struct planner_node_options {
  wham_plan_options plan;  /* planner settings; default wham_plan_options_from_scene() */
  double resend_s;         /* re-publish the plan this often until acknowledged [s]; default 0.1 */
  double ack_timeout_s;    /* stop re-publishing after this long [s]; default 10 */
  bool serve;              /* after the acknowledgement, stay and serve the plan (publish it
                            * again to every wham-trajectory that starts) until a WHAM_STATUS
                            * with end_of_run or a signal; false: return at the
                            * acknowledgement (--once). Default false */
} planner_node_options;

planner_node_options planner_node_options_default(const wham_scene *s);

typedef struct planner_node_report {
  wham_plan_report plan;   /* what the planner found */
  double planning_ms;      /* its wall time [ms] */
  int published;           /* times the plan was published */
  bool acknowledged;       /* wham-trajectory said it has the plan (a status past STATE_STARTING) */
  int requests;            /* serving: times a wham-trajectory started again after the
                            * acknowledgement and was sent the plan */
  bool end_of_run;         /* serving ended with the run's end_of_run status */
} planner_node_report;

/* Plan s, then publish (scene_yaml may be NULL: no WHAM_SCENE message).
 * Returns WHAM_OK when planning ran (a path found or not: see rep->plan),
 * a planner or LCM failure otherwise (message in err). */
wham_status planner_node_run(lcm_t *lcm, const wham_scene *s, const char *scene_yaml,
                             const planner_node_options *opt, planner_node_report *rep, char *err,
                             size_t err_size);

/* main() in process mode (--lcm-url URL or --node): serves the plan until
 * the end of the run, or with a->once returns at the acknowledgement. Exit 0
 * a path was found and acknowledged (and, serving, the run ended or a signal
 * stopped it), 1 no path, no acknowledgement or a failure, 2 bad input. */
int planner_node_main(const planner_args *a, const char *url);

#endif
