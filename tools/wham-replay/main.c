/* wham-replay: the pictures and summary of a run from its LCM log. */
#include <stdio.h>
#include <string.h>

#include "replay.h"
#include "wham_node.h"

static const char usage[] =
    "usage: wham-replay LOG [--out DIR] [--json] [--verify] [--tolerance X] [--no-pictures]\n"
    "       wham-replay --live [--lcm-url URL] [--timeout S] [--out DIR] [--json] [--verify]\n"
    "\n"
    "Read a run's LCM log (wham-logger's, or any log holding WHAM_ channels), draw\n"
    "its pictures into DIR (scene.png, subgoals.png, network.svg, network.png,\n"
    "torque.png, angle.png, frames/, motion.png), write DIR/summary.json and print\n"
    "the same summary.\n"
    "\n"
    "  --out DIR       output directory, created if missing (default: the log's\n"
    "                  directory; the current one with --live)\n"
    "  --json          print the summary as JSON (as in summary.json)\n"
    "  --verify        re-simulate the logged commands through the plant from the\n"
    "                  logged initial state, report the largest deviation from\n"
    "                  the logged states, and check the log (ticks in order, none\n"
    "                  missing, every message decodes)\n"
    "  --tolerance X   deviation still taken as none [m, rad] (default 1e-9)\n"
    "  --no-pictures   summary only\n"
    "  --live          listen on LCM instead of reading a file, until a\n"
    "                  WHAM_STATUS end-of-run, SIGINT/SIGTERM or the timeout\n"
    "  --lcm-url URL   LCM URL for --live (default: $LCM_DEFAULT_URL, else LCM's)\n"
    "  --timeout S     stop listening after S seconds (default: none)\n"
    "  --help          show this text\n"
    "\n"
    "Exit status: 0 ok; 1 when the log is broken (truncated, undecodable\n"
    "messages), --verify finds a deviation or cannot re-simulate, or an output\n"
    "cannot be written; 2 on bad usage, a missing log or one without WHAM_ channels.\n";

static int bad_usage(const char *what, const char *arg) {
  fprintf(stderr, "wham-replay: %s%s%s\n%s", what, arg ? " " : "", arg ? arg : "", usage);
  return 2;
}

int main(int argc, char **argv) {
  wham_replay_run_options opt = wham_replay_run_options_default();
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      fputs(usage, stdout);
      return 0;
    } else if (!strcmp(a, "--json")) {
      opt.json = true;
    } else if (!strcmp(a, "--verify")) {
      opt.verify = true;
    } else if (!strcmp(a, "--live")) {
      opt.live = true;
    } else if (!strcmp(a, "--no-pictures")) {
      opt.draw = false;
    } else if (!strcmp(a, "--out") || !strcmp(a, "--lcm-url") || !strcmp(a, "--timeout") ||
               !strcmp(a, "--tolerance")) {
      if (i + 1 >= argc) return bad_usage("missing value after", a);
      const char *v = argv[++i];
      if (!strcmp(a, "--out")) {
        if (!*v) return bad_usage("empty directory after", a);
        opt.out_dir = v;
      } else if (!strcmp(a, "--lcm-url")) {
        opt.lcm_url = v;
      } else if (!strcmp(a, "--timeout")) {
        if (!wham_node_parse_double(v, &opt.timeout_s) || opt.timeout_s <= 0)
          return bad_usage("--timeout needs a positive number of seconds, not", v);
      } else if (!wham_node_parse_double(v, &opt.verify_opt.tolerance) ||
                 opt.verify_opt.tolerance < 0) {
        return bad_usage("--tolerance needs a number >= 0, not", v);
      }
    } else if (a[0] == '-' && a[1]) {
      return bad_usage("unknown argument", a);
    } else if (opt.log_path) {
      return bad_usage("more than one log:", a);
    } else {
      opt.log_path = a;
    }
  }
  if (opt.live && opt.log_path) return bad_usage("--live reads no file, but got", opt.log_path);
  if (!opt.live && !opt.log_path) return bad_usage("no log given", NULL);
  if (!opt.live && (opt.lcm_url || opt.timeout_s > 0))
    return bad_usage("--lcm-url and --timeout go with --live", NULL);
  if (opt.live && wham_node_signals_install() != WHAM_OK) {
    fprintf(stderr, "wham-replay: cannot install signal handlers\n");
    return 1;
  }
  return wham_replay_run(&opt, stdout, stderr);
}
