/* wham-run: the whole job with one command. */
#include <libgen.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "run.h"

static const char usage[] =
    "usage: wham-run [SCENE] [--seed N] [--mu MU|random] [--out DIR] [--json]\n"
    "\n"
    "Run SCENE (default scenes/paper_hexagon.yaml) through the processes: on a\n"
    "private LCM URL start wham-logger (log DIR/run.lcmlog), wham-plant,\n"
    "wham-trajectory and wham-planner (found next to wham-run), wait for the end of\n"
    "the run, stop them all and print a summary: plan statistics, mode timeline,\n"
    "whether the goal was reached and the final pose error, the run's duration.\n"
    "Then, when wham-replay exists next to wham-run, wham-replay LOG --out DIR.\n"
    "\n"
    "  --seed N        planner seed and seed of the plant's friction draws\n"
    "                  (default: the scene's planner.seed)\n"
    "  --mu MU|random  the plant's friction (default: the scene's friction.nominal)\n"
    "  --out DIR       output directory, created when missing (default out)\n"
    "  --json          the summary as one JSON object\n"
    "  --timeout S     give up after S seconds (default 120)\n"
    "  --plant-arg A   pass A to wham-plant (repeatable; e.g. --plant-arg --drop-commands\n"
    "                  --plant-arg 0.2 for a lossy link)\n"
    "  --no-replay     do not run wham-replay\n"
    "  --help          show this text\n"
    "\n"
    "wham-plant gets --idle-timeout with the run's timeout. wham-trajectory aborts\n"
    "the run when a second, different plan appears or the plant restarts mid-run\n"
    "(outcome 'aborted'); repeated identical plans, duplicate and stale commands\n"
    "are ignored (see the README, \"Faults on the bus\").\n"
    "\n"
    "Exit status: 0 goal reached; 1 the run failed (no plan, no trajectory, goal\n"
    "missed, a process died, the run was aborted: the message says which); 2 bad input.\n";

static int bad(const char *what, const char *arg) {
  fprintf(stderr, "wham-run: %s '%s' (see --help)\n", what, arg);
  return WHAM_EXIT_BAD_INPUT;
}

int main(int argc, char **argv) {
  run_options o = run_options_default();
  bool json = false, have_scene = false;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      fputs(usage, stdout);
      return WHAM_EXIT_OK;
    } else if (!strcmp(a, "--json")) {
      json = true;
    } else if (!strcmp(a, "--no-replay")) {
      o.replay = false;
    } else if (a[0] == '-' && a[1]) {
      if (i + 1 >= argc) return bad("missing value after", a);
      const char *v = argv[++i];
      long long n = 0;
      double d = 0;
      if (!strcmp(a, "--seed")) {
        if (!wham_cli_parse_int(v, 0, 9223372036854775807LL, &n)) return bad("--seed wants a non-negative integer, not", v);
        o.have_seed = true;
        o.seed = (uint64_t)n;
      } else if (!strcmp(a, "--mu")) {
        if (strcmp(v, "random") != 0 && (!wham_cli_parse_double(v, &d) || d < 0))
          return bad("--mu wants a coefficient >= 0 or 'random', not", v);
        o.mu = v;
      } else if (!strcmp(a, "--out")) {
        if (!*v) return bad("--out wants a directory, not", v);
        o.out_dir = v;
      } else if (!strcmp(a, "--timeout")) {
        if (!wham_cli_parse_double(v, &o.timeout_s) || o.timeout_s <= 0) return bad("--timeout wants seconds > 0, not", v);
      } else if (!strcmp(a, "--plant-arg")) {
        if (o.n_plant_args >= RUN_MAX_EXTRA_ARGS) return bad("too many --plant-arg, at", v);
        o.plant_args[o.n_plant_args++] = v;
      } else {
        return bad("unknown option", a);
      }
    } else if (have_scene) {
      return bad("more than one scene given:", a);
    } else {
      o.scene_path = a;
      have_scene = true;
    }
  }
  wham_scene s;
  wham_error e;
  if (wham_scene_load(o.scene_path, &s, &e) != WHAM_OK) {
    wham_cli_print_error("wham-run", &e);
    return WHAM_EXIT_BAD_INPUT;
  }
  static char self[PATH_MAX];
  ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
  if (len <= 0) {
    fprintf(stderr, "wham-run: cannot read /proc/self/exe to find the other processes\n");
    return WHAM_EXIT_FAILED;
  }
  self[len] = '\0';
  o.bin_dir = dirname(self);
  run_report r;
  int code = run_execute(&o, &s, &r, stderr);
  if (r.outcome == RUN_BAD_INPUT && !r.url[0]) {
    fprintf(stderr, "wham-run: %s\n", r.message);
    return code;
  }
  run_print_summary(&o, &r, &s, json, stdout);
  if (code != 0) fprintf(stderr, "wham-run: run failed (%s): %s\n", run_outcome_name(r.outcome), r.message);
  return code;
}
