/* wham-planner: Phase 1, the subgoal network from a scene file. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "planner_node.h"
#include "planner_tool.h"

static void usage(FILE *f) {
  fputs("usage: wham-planner SCENE [--seed N] [--max-iterations N] [--v-torque-share S]\n"
        "       [--goal-share S] [--once] [--network] [--json]\n"
        "  Builds the subgoal network of Phase 1 for SCENE (YAML) at the nominal friction\n"
        "  mu* and prints the path from the initial configuration to the goal.\n"
        "  --seed N            random seed (default: the scene's planner.seed)\n"
        "  --max-iterations N  MAIN_RANDOM_SEARCH iterations (default: planner.max_iterations)\n"
        "  --v-torque-share S  also ask that the velocity-controlled finger's own equilibrium\n"
        "                      torque stay within S times its torque_limit (0, the default:\n"
        "                      an ideal velocity finger, as in the paper)\n"
        "  --goal-share S      end the plan within S times the goal tolerance, S in (0, 1]\n"
        "                      (default: the scene's planner.goal_share, else 1)\n"
        "  --once              as a process: exit once wham-trajectory has the plan, instead\n"
        "                      of serving it (to every wham-trajectory that starts) until the\n"
        "                      run's end_of_run status or a signal; offline it always plans once\n"
        "  --network           list every subgoal of the network, not only the path\n"
        "  --json              one JSON object: found, iterations, subgoals, path_length, path, ms\n"
        "  --lcm-url URL, --node  run as the process of a run: plan, publish the\n"
        "               scene on WHAM_SCENE and the plan on WHAM_PLAN (again every 0.1 s\n"
        "               until wham-trajectory acknowledges it); --node uses $LCM_DEFAULT_URL\n"
        "  Exit 0 a path was found, 1 none within the limit, 2 bad input.\n", f);
}

int main(int argc, char **argv) {
  planner_args a;
  memset(&a, 0, sizeof a);
  const char *lcm_url = NULL;
  bool node = false;
  a.progress = true;
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    long long v = 0;
    if (!strcmp(arg, "--help") || !strcmp(arg, "-h")) {
      usage(stdout);
      return WHAM_EXIT_OK;
    } else if (!strcmp(arg, "--json")) {
      a.json = true;
    } else if (!strcmp(arg, "--network")) {
      a.network = true;
    } else if (!strcmp(arg, "--lcm-url") && i + 1 < argc) {
      lcm_url = argv[++i];
      node = true;
    } else if (!strcmp(arg, "--node")) {
      node = true;
    } else if (!strcmp(arg, "--once")) {
      a.once = true;
    } else if (!strcmp(arg, "--seed") && i + 1 < argc) {
      if (!wham_cli_parse_int(argv[++i], 0, 9223372036854775807LL, &v)) {
        fprintf(stderr, "wham-planner: --seed wants a non-negative integer, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.have_seed = true;
      a.seed = (unsigned long long)v;
    } else if (!strcmp(arg, "--max-iterations") && i + 1 < argc) {
      if (!wham_cli_parse_int(argv[++i], 0, 100000000, &v)) {
        fprintf(stderr, "wham-planner: --max-iterations wants an integer in [0, 1e8], got '%s'\n",
                argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.have_max_iterations = true;
      a.max_iterations = (int)v;
    } else if (!strcmp(arg, "--v-torque-share") && i + 1 < argc) {
      if (!wham_cli_parse_double(argv[++i], &a.v_torque_share) || !(a.v_torque_share >= 0.0) ||
          !(a.v_torque_share <= 100.0)) {
        fprintf(stderr, "wham-planner: --v-torque-share wants a number in [0, 100], got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
    } else if (!strcmp(arg, "--goal-share") && i + 1 < argc) {
      if (!wham_cli_parse_double(argv[++i], &a.goal_share) || !(a.goal_share > 0.0) || !(a.goal_share <= 1.0)) {
        fprintf(stderr, "wham-planner: --goal-share wants a number in (0, 1], got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.have_goal_share = true;
    } else {
      int rc = wham_cli_scene_arg("wham-planner", arg, &a.scene_path, usage);
      if (rc) return rc;
    }
  }
  if (!a.scene_path) {
    usage(stderr);
    return WHAM_EXIT_BAD_INPUT;
  }
  if (node) return planner_node_main(&a, lcm_url);
  return planner_tool_run(&a, stdout, stderr);
}
