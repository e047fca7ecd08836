/* traj_node.h: wham-trajectory as an LCM process (Phase 2 and the
 * controller), callable from tests over any LCM URL. */
#ifndef WHAM_TOOLS_TRAJ_NODE_H
#define WHAM_TOOLS_TRAJ_NODE_H

#include <lcm/lcm.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "wham/plan.h"
#include "wham/scene.h"
#include "wham/status.h"
#include "wham/traj.h"

typedef struct traj_node_options {
  const char *plan_log;   /* read the plan from this LCM log (first WHAM_PLAN event) instead of WHAM_PLAN; default NULL */
  double plan_timeout_s;  /* give up when no plan came within this time [s]; default 60 */
  double state_timeout_s; /* give up when the plant sent no state for this long once the trajectory is ready [s]; default 10 */
  double settle_s;        /* hold the last sample's commands this long after the trajectory's end [s]; default 0.5 */
  wham_traj_options traj; /* Phase 2 settings; default wham_traj_options_from_scene() */
  wham_plan_options plan; /* the planner's settings, to rebuild the path's edges; default wham_plan_options_from_scene() */
  const char *scene_yaml; /* the scene file's text, re-published on WHAM_SCENE with the plan and trajectory; NULL: none; default NULL */
  double republish_s;     /* during the run, re-publish scene, plan and trajectory every this many seconds, for a
                           * logger started late [s]; 0: only when a wham-logger asks; default 1 */
} traj_node_options;

traj_node_options traj_node_options_default(const wham_scene *s);

typedef enum traj_node_outcome {
  TRAJ_NODE_GOAL_REACHED = 0, /* the run ended with the object within the goal tolerance */
  TRAJ_NODE_GOAL_MISSED = 1,  /* the run ended outside it */
  TRAJ_NODE_NO_PLAN = 2,      /* no plan came, or it has no path */
  TRAJ_NODE_NO_TRAJECTORY = 3,/* Phase 2 found no trajectory for the path */
  TRAJ_NODE_BAD_PLAN = 4,     /* the plan message or log could not be used (bad input) */
  TRAJ_NODE_NO_STATE = 5,     /* the plant went silent */
  TRAJ_NODE_SIGNAL = 6,       /* SIGINT or SIGTERM */
  TRAJ_NODE_ABORTED = 7       /* the run cannot go on: a second, different plan, or the plant restarted mid-run */
} traj_node_outcome;

typedef struct traj_node_report {
  traj_node_outcome outcome;
  wham_traj_report traj;      /* what Phase 2 did (when it ran) */
  int64_t commands;           /* commands published, re-sends included */
  int64_t final_tick;         /* tick of the last state handled */
  wham_config final;          /* its configuration */
  double goal_error[3];       /* |dx|, |dy| [m], |dphi| [rad] from the goal at the end */
  int64_t end_tick;           /* the tick at which the run ends: ceil((duration + settle) / plant dt) */
  int64_t plans_repeated;     /* WHAM_PLAN messages after the first that equal it (utime and planning time aside), ignored */
  int64_t stale_states;       /* states older than the newest one handled (a late copy), not answered */
  int64_t republished;        /* times scene, plan and trajectory were published again (periodically or asked) */
  int32_t plant_pid;          /* pid of the wham-plant that drove the run (from its heartbeat), 0 when unheard */
} traj_node_report;

/* Faults on the bus. A later WHAM_PLAN equal to the first is ignored; a
 * different one aborts the run (the two are never mixed). A state older than
 * the newest one handled is not answered. A WHAM_STATUS of a wham-plant with
 * another pid than the plant of the run, once a command was sent, aborts the
 * run (a plant restarted mid-run starts again from tick 0 and cannot resume
 * the run; before the first command the newest plant is taken). During the
 * run scene, plan and trajectory are re-published every republish_s and when a
 * wham-logger's heartbeat says it misses one of them, so that a logger
 * started late still records them. An aborted run ends with a FAILED
 * end-of-run status whose message starts with "run aborted: ".
 *
 * Wait for the plan, generate the trajectory, publish WHAM_TRAJECTORY, then
 * answer every WHAM_STATE of tick k < end_tick with the WHAM_COMMAND of tick
 * k (wham_traj_control); at end_tick publish a WHAM_STATUS of process
 * "wham-trajectory" with end_of_run, state DONE when the goal is reached and
 * FAILED otherwise, and return. Heartbeat state STARTING until the plan has
 * arrived (the planner's acknowledgement), RUNNING after. The reason of a
 * failure is in err. Returns WHAM_OK whatever the outcome; WHAM_ERR_IO when
 * LCM fails, WHAM_ERR_INVALID_ARG, WHAM_ERR_NO_MEMORY. */
wham_status traj_node_run(lcm_t *lcm, const wham_scene *s, const traj_node_options *opt,
                          traj_node_report *rep, char *err, size_t err_size);



#include "traj_tool.h"

/* What main() runs in process mode: load a->scene_path, apply its
 * --seed/--segment-time/--time-per-rad/--planner-fingers, run the node on
 * url (NULL: LCM_DEFAULT_URL), log the outcome on stderr. Returns the exit
 * code: 0 goal reached, 1 no plan, no trajectory, goal missed or a failure,
 * 2 bad input (scene, URL, plan log). */
int traj_node_main(const traj_args *a, const char *url, const char *plan_log);
#endif
