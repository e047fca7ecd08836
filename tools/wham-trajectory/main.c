/* wham-trajectory: Phase 2 offline, the trajectory of a scene's plan. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "traj_node.h"
#include "traj_tool.h"

static void usage(FILE *f) {
  fputs("usage: wham-trajectory SCENE [--seed N] [--json] [--samples] [--execute] [--draws N] [--trace MU]\n"
        "       [--segment-time S] [--time-per-rad R] [--planner-fingers]\n"
        "       wham-trajectory SCENE --lcm-url URL | --node [--plan-log FILE] [--seed N] ...\n"
        "  Plans SCENE (Phase 1, wham-planner's path), generates the trajectory of\n"
        "  Phase 2 and prints its mode timeline beside the paper's (Fig. 7).\n"
        "  --seed N     planner seed (default: the scene's planner.seed)\n"
        "  --json       one JSON object: segments, intervals, summary\n"
        "  --samples    with --json: every control step too\n"
        "  --execute    run the trajectory in the plant for mu = 0, 0.025, 0.05, 0.075, 0.1\n"
        "               (within the scene's bounds) and for per-contact draws\n"
        "  --draws N    per-contact draws for --execute (default 20)\n"
        "  --trace MU   run the plant once at friction MU, print plan and plant every 10 steps\n"
        "  --segment-time S   base duration of a segment (default: trajectory.segment_time)\n"
        "  --time-per-rad R   added duration per radian the velocity finger turns (default 0)\n"
        "  --planner-fingers  keep the planner's velocity fingers (no control-mode assignment)\n"
        "  --lcm-url URL, --node  run as the process of a run: take the plan from\n"
        "               WHAM_PLAN, publish WHAM_TRAJECTORY, then answer every WHAM_STATE\n"
        "               with the WHAM_COMMAND of its tick, and end the run (WHAM_STATUS\n"
        "               end_of_run) 0.5 s after the trajectory's end; --node uses\n"
        "               $LCM_DEFAULT_URL. Exit 0 goal reached, 1 no plan, no trajectory\n"
        "               or goal missed, 2 bad input\n"
        "  --plan-log FILE  with --node/--lcm-url: the plan from an LCM log instead\n"
        "  As a process it ignores a repeated identical plan; aborts the run (exit 1,\n"
        "  \"run aborted: ...\") on a second, different plan or when another wham-plant\n"
        "  appears mid-run (a restarted plant); does not answer a state older than the\n"
        "  newest; publishes scene, plan and trajectory again every 1 s and when a\n"
        "  wham-logger's heartbeat says it misses them (a logger started late).\n"
        "  Exit 0 a trajectory exists (with --execute: every run reached the goal),\n"
        "  1 no path or no trajectory or a run missed the goal, 2 bad input.\n", f);
}

int main(int argc, char **argv) {
  traj_args a;
  memset(&a, 0, sizeof a);
  const char *lcm_url = NULL, *plan_log = NULL;
  bool node = false;
  a.draws = 20;
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    long long v = 0;
    if (!strcmp(arg, "--help") || !strcmp(arg, "-h")) {
      usage(stdout);
      return WHAM_EXIT_OK;
    } else if (!strcmp(arg, "--json")) {
      a.json = true;
    } else if (!strcmp(arg, "--samples")) {
      a.samples = true;
    } else if (!strcmp(arg, "--execute")) {
      a.execute = true;
    } else if (!strcmp(arg, "--seed") && i + 1 < argc) {
      if (!wham_cli_parse_int(argv[++i], 0, 9223372036854775807LL, &v)) {
        fprintf(stderr, "wham-trajectory: --seed wants a non-negative integer, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.have_seed = true;
      a.seed = (unsigned long long)v;
    } else if (!strcmp(arg, "--trace") && i + 1 < argc) {
      if (!wham_cli_parse_double(argv[++i], &a.trace_mu) || !(a.trace_mu >= 0.0)) {
        fprintf(stderr, "wham-trajectory: --trace wants a friction coefficient >= 0, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.trace = true;
    } else if (!strcmp(arg, "--segment-time") && i + 1 < argc) {
      if (!wham_cli_parse_double(argv[++i], &a.segment_time) || !(a.segment_time > 0.0) ||
          !isfinite(a.segment_time)) {
        fprintf(stderr, "wham-trajectory: --segment-time wants a time > 0 in seconds, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.have_segment_time = true;
    } else if (!strcmp(arg, "--time-per-rad") && i + 1 < argc) {
      if (!wham_cli_parse_double(argv[++i], &a.time_per_rad) || !(a.time_per_rad >= 0.0) ||
          !isfinite(a.time_per_rad)) {
        fprintf(stderr, "wham-trajectory: --time-per-rad wants a value >= 0 in s/rad, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.have_time_per_rad = true;
    } else if (!strcmp(arg, "--lcm-url") && i + 1 < argc) {
      lcm_url = argv[++i];
      node = true;
    } else if (!strcmp(arg, "--plan-log") && i + 1 < argc) {
      plan_log = argv[++i];
      node = true;
    } else if (!strcmp(arg, "--node")) {
      node = true;
    } else if (!strcmp(arg, "--planner-fingers")) {
      a.planner_fingers = true;
    } else if (!strcmp(arg, "--draws") && i + 1 < argc) {
      if (!wham_cli_parse_int(argv[++i], 0, 100000, &v)) {
        fprintf(stderr, "wham-trajectory: --draws wants an integer in [0, 100000], got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.draws = (int)v;
    } else {
      int rc = wham_cli_scene_arg("wham-trajectory", arg, &a.scene_path, usage);
      if (rc) return rc;
    }
  }
  if (!a.scene_path) {
    fprintf(stderr, "wham-trajectory: no scene given\n");
    usage(stderr);
    return WHAM_EXIT_BAD_INPUT;
  }
  if (node) return traj_node_main(&a, lcm_url, plan_log);
  return traj_tool_run(&a, stdout, stderr);
}
