/* wham-sim: the plant run offline from a scene's initial state with
 * constant joint torques; prints the final state or JSON samples. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "simtool.h"

static void usage(FILE *f) {
  fputs("usage: wham-sim SCENE [--duration T] [--torques tl,tr] [--mu MU|random] [--seed N]\n"
        "                [--sample DT] [--json]\n"
        "  Runs the plant (object and both fingers dynamic, contacts found every step)\n"
        "  from SCENE's initial state for T seconds (default 1) with constant joint\n"
        "  torques [N m] (default: those that hold the fingers against gravity at the\n"
        "  start). --mu sets one friction coefficient (default the scene's nominal);\n"
        "  'random' draws each contact's once within the scene's bounds from --seed\n"
        "  (default the scene's planner seed). Prints the final state, or with --json\n"
        "  one JSON object per sample (every DT seconds, default 0.01) with t, object\n"
        "  [x, y, phi], joints [left, right] and contacts (body, point, normal, p_n,\n"
        "  mode). Exit 0 ok, 1 the simulation failed, 2 bad input.\n", f);
}

int main(int argc, char **argv) {
  simtool_args a = simtool_args_default();
  for (int i = 1; i < argc; i++) {
    const char *arg = argv[i];
    if (!strcmp(arg, "--help") || !strcmp(arg, "-h")) {
      usage(stdout);
      return WHAM_EXIT_OK;
    } else if (!strcmp(arg, "--json")) {
      a.json = true;
    } else if (!strcmp(arg, "--duration") && i + 1 < argc) {
      if (!wham_cli_parse_double(argv[++i], &a.duration) || a.duration <= 0.0) {
        fprintf(stderr, "wham-sim: --duration wants a positive number of seconds, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
    } else if (!strcmp(arg, "--sample") && i + 1 < argc) {
      if (!wham_cli_parse_double(argv[++i], &a.sample) || a.sample <= 0.0) {
        fprintf(stderr, "wham-sim: --sample wants a positive number of seconds, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
    } else if (!strcmp(arg, "--torques") && i + 1 < argc) {
      if (!wham_cli_parse_numbers(argv[++i], a.torques, 2)) {
        fprintf(stderr, "wham-sim: --torques wants two numbers tl,tr [N m], got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.have_torques = true;
    } else if (!strcmp(arg, "--mu") && i + 1 < argc) {
      const char *v = argv[++i];
      if (!strcmp(v, "random")) {
        a.mu_random = true;
      } else if (wham_cli_parse_double(v, &a.mu) && a.mu >= 0.0) {
        a.have_mu = true;
      } else {
        fprintf(stderr, "wham-sim: --mu wants a coefficient >= 0 or 'random', got '%s'\n", v);
        return WHAM_EXIT_BAD_INPUT;
      }
    } else if (!strcmp(arg, "--seed") && i + 1 < argc) {
      long long seed;
      if (!wham_cli_parse_int(argv[++i], 0, 9223372036854775807LL, &seed)) {
        fprintf(stderr, "wham-sim: --seed wants a non-negative integer, got '%s'\n", argv[i]);
        return WHAM_EXIT_BAD_INPUT;
      }
      a.seed = (unsigned long long)seed;
      a.have_seed = true;
    } else {
      int rc = wham_cli_scene_arg("wham-sim", arg, &a.scene_path, usage);
      if (rc) return rc;
    }
  }
  if (!a.scene_path) {
    usage(stderr);
    return WHAM_EXIT_BAD_INPUT;
  }
  return simtool_run(&a, stdout, stderr);
}
