/* wham-logger: record the wham channels of a run to an LCM log file. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wham_logger.h"
#include "wham_node.h"

static const char usage[] =
    "usage: wham-logger [--lcm-url URL] [--out FILE] [--channels REGEX] [--timeout S]\n"
    "\n"
    "Record every message on the wham channels to an LCM log file (readable by\n"
    "lcm-logplayer and the lcm Python package) until a WHAM_STATUS message marks\n"
    "the end of the run, SIGINT/SIGTERM arrives or the timeout passes.\n"
    "\n"
    "  --lcm-url URL     LCM URL (default: $LCM_DEFAULT_URL, else LCM's default)\n"
    "  --out FILE        log file, overwritten if it exists (default wham.lcmlog)\n"
    "  --channels REGEX  channels to record, a regular expression matched against\n"
    "                    the whole name, as lcm_subscribe() does (default WHAM_.*)\n"
    "  --timeout S       stop after S seconds (default: none)\n"
    "  --help            show this text\n"
    "\n"
    "While recording it publishes a WHAM_STATUS heartbeat (process wham-logger,\n"
    "state running, tick = events recorded from other processes) every 0.5 s.\n"
    "Until it has recorded a WHAM_SCENE, a WHAM_PLAN and a WHAM_TRAJECTORY (those\n"
    "its pattern takes), the heartbeat's message says which are missing\n"
    "(\"recording; missing WHAM_PLAN ...\"): a logger started late asks for them so,\n"
    "and wham-trajectory publishes them again.\n"
    "\n"
    "Exit status: 0 when the run ended or a signal stopped it, 1 on a timeout or\n"
    "when the file cannot be written, 2 on bad usage, URL or channel pattern.\n";

static int bad_usage(const char *what, const char *arg) {
  fprintf(stderr, "wham-logger: %s%s%s\n%s", what, arg ? " " : "", arg ? arg : "", usage);
  return 2;
}

int main(int argc, char **argv) {
  wham_logger_options opt = wham_logger_options_default();
  const char *url = NULL;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(usage, stdout);
      return 0;
    }
    if (strcmp(a, "--lcm-url") != 0 && strcmp(a, "--out") != 0 && strcmp(a, "--channels") != 0 &&
        strcmp(a, "--timeout") != 0)
      return bad_usage("unknown argument", a);
    if (i + 1 >= argc) return bad_usage("missing value after", a);
    const char *v = argv[++i];
    if (strcmp(a, "--lcm-url") == 0) {
      url = v;
    } else if (strcmp(a, "--out") == 0) {
      if (!*v) return bad_usage("empty file name after", a);
      opt.out_path = v;
    } else if (strcmp(a, "--channels") == 0) {
      if (!*v) return bad_usage("empty pattern after", a);
      opt.channels = v;
    } else if (!wham_node_parse_double(v, &opt.timeout_s) || opt.timeout_s <= 0) {
      return bad_usage("--timeout needs a positive number of seconds, not", v);
    }
  }

  wham_node_log_set_name("wham-logger");
  if (wham_node_signals_install() != WHAM_OK) {
    wham_node_log("cannot install signal handlers");
    return 1;
  }
  char err[256];
  lcm_t *lcm = wham_node_lcm_create(wham_node_url(url), err, sizeof err);
  if (!lcm) {
    wham_node_log("%s", err);
    return 2;
  }
  wham_logger_report rep;
  wham_status st = wham_logger_run(lcm, &opt, &rep, err, sizeof err);
  lcm_destroy(lcm);
  if (st != WHAM_OK) {
    wham_node_log("%s", err);
    return st == WHAM_ERR_INVALID_ARG ? 2 : 1;
  }
  static const char *const why[] = {"end of run", "signal", "timeout"};
  wham_node_log("%s: %lld events (%lld bytes) in %s, %.2f s%s%s", why[rep.outcome], (long long)rep.events,
                (long long)rep.bytes, opt.out_path, rep.duration_s, rep.outcome == WHAM_LOGGER_END_OF_RUN ? ", ended by " : "",
                rep.outcome == WHAM_LOGGER_END_OF_RUN ? rep.ended_by : "");
  return rep.outcome == WHAM_LOGGER_TIMEOUT ? 1 : 0;
}
