/* traj_tool.h: what wham-trajectory does, callable from tests. */
#ifndef WHAM_TOOLS_TRAJ_TOOL_H
#define WHAM_TOOLS_TRAJ_TOOL_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

typedef struct traj_args {
  const char *scene_path;
  bool have_seed;
  uint64_t seed;   /* --seed, else the scene's planner.seed */
  bool json;       /* one JSON object on out */
  bool samples;    /* --samples: every control step as well (JSON only) */
  bool execute;    /* --execute: run the plant for the friction set of the issue */
  bool trace;      /* --trace MU: plan beside plant every 10 steps at a fixed mu */
  double trace_mu;
  int draws;
  bool have_segment_time;
  double segment_time;  /* --segment-time S */
  bool have_time_per_rad;
  double time_per_rad;  /* --time-per-rad R */
  bool planner_fingers; /* --planner-fingers: no control-mode assignment */       /* --draws N: per-contact draws for --execute (default 20) */
} traj_args;

/* Load, plan (Phase 1), generate (Phase 2), print; with execute also run the
 * plant. Returns a tool exit code: 0 a trajectory exists (and with execute
 * every run reached the goal), 1 no path or no trajectory or a run missed
 * the goal (reason on err), 2 bad input. */
int traj_tool_run(const traj_args *a, FILE *out, FILE *err);

#endif
