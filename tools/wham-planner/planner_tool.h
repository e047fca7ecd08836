/* planner_tool.h: what wham-planner does, callable from tests. */
#ifndef WHAM_TOOLS_PLANNER_TOOL_H
#define WHAM_TOOLS_PLANNER_TOOL_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

typedef struct planner_args {
  const char *scene_path;
  bool have_seed;
  uint64_t seed;          /* --seed, else the scene's planner.seed */
  bool have_max_iterations;
  int max_iterations;     /* --max-iterations, else the scene's planner.max_iterations */
  double v_torque_share;  /* --v-torque-share, 0 (off) by default */
  bool have_goal_share;
  double goal_share;      /* --goal-share, else the scene's planner.goal_share */
  bool once;              /* process mode: exit at the acknowledgement instead of serving the plan
                           * until the end of the run; offline the tool always plans once */
  bool network;           /* text output lists the whole network, not only the path */
  bool json;              /* one JSON summary object on out */
  bool progress;          /* a progress line on err after the first second */
} planner_args;

/* Load, plan, print. Returns a tool exit code: 0 a path was found, 1 none
 * within the limit (with the reason on err), 2 bad input. */
int planner_tool_run(const planner_args *a, FILE *out, FILE *err);

#endif
