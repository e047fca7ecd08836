/* wham-plant: the plant simulator as an LCM process. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "plant_node.h"
#include "wham_node.h"

static const char usage[] =
    "usage: wham-plant SCENE [--mu MU|random] [--seed N] [--realtime] [--duration S]\n"
    "                  [--drop-commands FRACTION] [--resend S] [--pace S] [--idle-timeout S]\n"
    "                  [--lcm-url URL]\n"
    "\n"
    "Simulate the hand and object of SCENE (YAML): publish WHAM_STATE, step on\n"
    "WHAM_COMMAND. In lock-step (the default) one step per command of the current\n"
    "tick, the state re-sent every 50 ms while the command is late; commands for\n"
    "another tick, stale or duplicate ones and undecodable ones are counted (in\n"
    "every state) and ignored. Stops at a WHAM_STATUS with end_of_run from another\n"
    "process, on SIGINT/SIGTERM, after --duration, or (failed) after --idle-timeout\n"
    "without a command. A command carries its tick: a copy of one already applied\n"
    "(a duplicate, or one overtaken by a newer one) is stale and never applied.\n"
    "\n"
    "  --mu MU|random   friction of every contact, or per contact drawn uniformly\n"
    "                   within the scene's bounds (default: friction.nominal)\n"
    "  --seed N         seed of the random friction draws and of --drop-commands\n"
    "                   (default: the scene's planner.seed)\n"
    "  --realtime       step every dt of wall clock with the latest command\n"
    "  --duration S     stop after S seconds of simulated time (default: none)\n"
    "  --drop-commands FRACTION  ignore that share of received commands, chosen\n"
    "                   by the seeded generator (a test of a lossy link)\n"
    "  --resend S       lock-step: re-send the state after S seconds without its\n"
    "                   command (default 0.05)\n"
    "  --pace S         lock-step, but at most one step per S seconds of wall clock\n"
    "                   (a slow plant: the command is held until its time; the run\n"
    "                   is the same, only slower; a test of runs that last)\n"
    "  --idle-timeout S stop, exit 1, when no command was applied for S seconds\n"
    "                   (default 600; 0 waits forever)\n"
    "  --lcm-url URL    LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)\n"
    "  --help           show this text\n"
    "\n"
    "Exit status: 0 stopped normally, 1 the simulator or LCM failed, 2 bad input.\n";

static int bad(const char *what, const char *arg) {
  fprintf(stderr, "wham-plant: %s '%s' (see --help)\n", what, arg);
  return WHAM_EXIT_BAD_INPUT;
}

int main(int argc, char **argv) {
  const char *scene_path = NULL, *url = NULL, *mu = NULL;
  bool realtime = false, have_seed = false;
  long long seed = 0;
  double duration = 0.0, drop = 0.0, resend = 0.05, pace = 0.0, idle = 600.0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      fputs(usage, stdout);
      return WHAM_EXIT_OK;
    } else if (!strcmp(a, "--realtime")) {
      realtime = true;
    } else if (a[0] == '-' && a[1]) {
      if (i + 1 >= argc) return bad("missing value after", a);
      const char *v = argv[++i];
      if (!strcmp(a, "--lcm-url")) url = v;
      else if (!strcmp(a, "--mu")) mu = v;
      else if (!strcmp(a, "--seed")) {
        if (!wham_cli_parse_int(v, 0, 9223372036854775807LL, &seed)) return bad("--seed wants a non-negative integer, not", v);
        have_seed = true;
      } else if (!strcmp(a, "--duration")) {
        if (!wham_cli_parse_double(v, &duration) || duration <= 0) return bad("--duration wants seconds > 0, not", v);
      } else if (!strcmp(a, "--resend")) {
        if (!wham_cli_parse_double(v, &resend) || resend <= 0) return bad("--resend wants seconds > 0, not", v);
      } else if (!strcmp(a, "--pace")) {
        if (!wham_cli_parse_double(v, &pace) || pace < 0 || pace > 10) return bad("--pace wants seconds in [0, 10], not", v);
      } else if (!strcmp(a, "--idle-timeout")) {
        if (!wham_cli_parse_double(v, &idle) || idle < 0) return bad("--idle-timeout wants seconds >= 0, not", v);
      } else if (!strcmp(a, "--drop-commands")) {
        if (!wham_cli_parse_double(v, &drop) || drop < 0 || drop >= 1) return bad("--drop-commands wants a fraction in [0, 1), not", v);
      } else {
        return bad("unknown option", a);
      }
    } else if (!scene_path) {
      scene_path = a;
    } else {
      return bad("more than one scene given:", a);
    }
  }
  if (!scene_path) {
    fprintf(stderr, "wham-plant: no scene given\n%s", usage);
    return WHAM_EXIT_BAD_INPUT;
  }
  wham_scene s;
  wham_error e;
  if (wham_scene_load(scene_path, &s, &e) != WHAM_OK) {
    wham_cli_print_error("wham-plant", &e);
    return WHAM_EXIT_BAD_INPUT;
  }
  plant_node_options opt = plant_node_options_default(&s);
  opt.realtime = realtime;
  opt.duration = duration;
  opt.drop_commands = drop;
  opt.resend_s = resend;
  opt.pace_s = pace;
  opt.idle_timeout_s = idle;
  if (have_seed) opt.sim.seed = opt.drop_seed = (uint64_t)seed;
  if (mu && !strcmp(mu, "random")) {
    opt.sim.friction = WHAM_SIM_MU_RANDOM;
  } else if (mu) {
    if (!wham_cli_parse_double(mu, &opt.sim.mu) || opt.sim.mu < 0) return bad("--mu wants a coefficient >= 0 or 'random', not", mu);
    opt.sim.friction = WHAM_SIM_MU_FIXED;
  }

  wham_node_log_set_name("wham-plant");
  if (wham_node_signals_install() != WHAM_OK) {
    wham_node_log("cannot install signal handlers");
    return WHAM_EXIT_FAILED;
  }
  char err[256];
  lcm_t *lcm = wham_node_lcm_create(wham_node_url(url), err, sizeof err);
  if (!lcm) {
    wham_node_log("%s", err);
    return WHAM_EXIT_BAD_INPUT;
  }
  plant_node_report rep;
  wham_status st = plant_node_run(lcm, &s, &opt, &rep, err, sizeof err);
  lcm_destroy(lcm);
  if (st != WHAM_OK) {
    wham_node_log("%s", err);
    return WHAM_EXIT_FAILED;
  }
  bool failed = rep.outcome == PLANT_NODE_FAILED || rep.outcome == PLANT_NODE_IDLE;
  static const char *const why[] = {"end of run", "signal", "duration reached", "failed", "idle"};
  wham_node_log("%s after %lld ticks (t = %.3f s); ignored commands: %d wrong tick, %d stale, %d undecodable; "
                "%lld dropped on purpose%s%s",
                why[rep.outcome], (long long)rep.ticks, rep.final.t, rep.ignored_wrong_tick, rep.ignored_stale,
                rep.ignored_undecodable, (long long)rep.dropped, failed ? ": " : "", failed ? err : "");
  return failed ? WHAM_EXIT_FAILED : WHAM_EXIT_OK;
}
