/* run.h: what wham-run does (start the processes of a run on a private LCM
 * URL, watch them, stop and reap them all, summarize), callable from tests. */
#ifndef WHAM_TOOLS_RUN_H
#define WHAM_TOOLS_RUN_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "wham/scene.h"

#define RUN_MAX_INTERVALS 64
#define RUN_MAX_EXTRA_ARGS 8

typedef struct run_options {
  const char *scene_path;  /* default scenes/paper_hexagon.yaml (set by main) */
  const char *out_dir;     /* created when missing; holds run.lcmlog and pids; default "out" */
  bool have_seed;
  uint64_t seed;           /* planner seed (and the plant's friction draws); default the scene's */
  const char *mu;          /* NULL (the scene's nominal), "random" or a coefficient, passed to wham-plant */
  const char *bin_dir;     /* where wham-logger, wham-plant, wham-trajectory, wham-planner (and wham-replay) are */
  const char *url;         /* NULL: a private URL (wham_node_private_url) */
  double timeout_s;        /* the whole run [s]; default 120 */
  double grace_s;          /* after the end, or when stopping, wait this long before SIGTERM, and again before SIGKILL [s]; default 2 */
  bool replay;             /* run wham-replay LOG --out DIR when it exists; default true */
  int n_plant_args;        /* extra arguments of wham-plant (tests: --drop-commands F) */
  const char *plant_args[RUN_MAX_EXTRA_ARGS];
} run_options;

run_options run_options_default(void);

typedef enum run_outcome {
  RUN_GOAL_REACHED = 0,
  RUN_GOAL_MISSED = 1,
  RUN_NO_PLAN = 2,
  RUN_NO_TRAJECTORY = 3,
  RUN_CHILD_DIED = 4,   /* a process ended before the run did (message names it) */
  RUN_TIMEOUT = 5,
  RUN_INTERRUPTED = 6,  /* SIGINT or SIGTERM to wham-run */
  RUN_START_FAILED = 7, /* a process could not be started, or the LCM URL could not be made */
  RUN_BAD_INPUT = 8,    /* the scene or an option is wrong */
  RUN_ABORTED = 9       /* wham-trajectory aborted the run: a second, different plan, or the plant restarted */
} run_outcome;

const char *run_outcome_name(run_outcome o);

typedef struct run_interval {
  int mode;            /* trajectory_t.MODE_* */
  double t0, t1;       /* [s] */
} run_interval;

typedef struct run_report {
  run_outcome outcome;
  char message[512];        /* why, for every outcome but RUN_GOAL_REACHED */
  char url[160];            /* the LCM URL of the run */
  char log_path[600];       /* DIR/run.lcmlog */
  int pids[4];              /* logger, plant, trajectory, planner (0: not started) */
  int exit_status[4];       /* their wait statuses (as waitpid gives them); -1 not reaped */
  bool have_plan;           /* a WHAM_PLAN message was seen */
  bool plan_found;
  int plan_iterations, plan_subgoals, plan_path_length;
  double planning_ms;
  bool have_trajectory;     /* a WHAM_TRAJECTORY message was seen */
  int traj_samples;
  double traj_duration;     /* [s] */
  int n_intervals;
  run_interval intervals[RUN_MAX_INTERVALS];
  bool have_state;
  int64_t final_tick;       /* of the last state (the largest tick seen) */
  double final_t;           /* [s] */
  wham_config final;        /* its configuration */
  int32_t ignored[3];       /* wrong tick, stale, undecodable: the plant's counters in that state */
  int64_t states_seen;      /* state messages received (re-sends included) */
  double goal_error[3];     /* |dx|, |dy| [m], |dphi| [rad] */
  bool reached;             /* within the scene's goal tolerance */
  char trajectory_verdict[256]; /* the message of wham-trajectory's end-of-run status */
  double wall_s;            /* wall time from start to the last child reaped [s] */
  bool replay_ran;
  int replay_status;        /* wham-replay's exit code, -1 not run */
} run_report;

/* Run the whole job. Returns the exit code: 0 goal reached, 1 the run
 * failed, 2 bad input; the report says what happened. Never returns with a
 * child running. progress (may be NULL) receives log lines. */
int run_execute(const run_options *opt, const wham_scene *s, run_report *rep, FILE *progress);

/* The summary (text or one JSON object). */
void run_print_summary(const run_options *opt, const run_report *rep, const wham_scene *s, bool json, FILE *out);

#endif
