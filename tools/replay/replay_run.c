/* replay_run.c: wham-replay from options to exit status. */
#include <errno.h>
#include <libgen.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "replay.h"
#include "wham_node.h"

wham_replay_run_options wham_replay_run_options_default(void) {
  wham_replay_run_options o;
  memset(&o, 0, sizeof o);
  o.draw = true;
  o.verify_opt = wham_replay_verify_options_default();
  return o;
}

/* mkdir -p of one level (the parent must exist). */
static bool ensure_dir(const char *dir) {
  struct stat sb;
  if (stat(dir, &sb) == 0) return S_ISDIR(sb.st_mode);
  return mkdir(dir, 0777) == 0;
}

typedef struct listening {
  FILE *err;
  const char *url;
  const wham_replay_run_options *opt;
} listening;

/* Say so once subscribed: whoever waits for the line may start publishing. */
static void on_ready(void *user) {
  listening *l = user;
  fprintf(l->err, "wham-replay: listening on %s\n", l->url);
  fflush(l->err);
  if (l->opt->ready) l->opt->ready(l->opt->ready_user);
}

int wham_replay_run(const wham_replay_run_options *opt, FILE *out, FILE *err) {
  if (!opt || !out || !err) return 2;
  if (!opt->live && !opt->log_path) {
    fprintf(err, "wham-replay: no log to read\n");
    return 2;
  }
  wham_replay *r = wham_replay_create();
  if (!r) {
    fprintf(err, "wham-replay: out of memory\n");
    return 1;
  }
  int rc = 0;
  wham_replay_read_report rd;
  memset(&rd, 0, sizeof rd);
  const char *source = opt->live ? "the bus" : opt->log_path;
  char msg[600];
  if (opt->live) {
    const char *url = wham_node_url(opt->lcm_url);
    lcm_t *lcm = wham_node_lcm_create(url, msg, sizeof msg);
    if (!lcm) {
      fprintf(err, "wham-replay: %s\n", msg);
      wham_replay_destroy(r);
      return 2;
    }
    listening ctx = {err, url ? url : "LCM's default URL", opt};
    bool eor = false;
    wham_status st = wham_replay_listen(r, lcm, opt->timeout_s, on_ready, &ctx, &eor);
    lcm_destroy(lcm);
    if (st != WHAM_OK) {
      fprintf(err, "wham-replay: listening failed: %s\n", wham_status_str(st));
      wham_replay_destroy(r);
      return st == WHAM_ERR_INVALID_ARG ? 2 : 1;
    }
    if (!eor)
      fprintf(err, "wham-replay: warning: no end-of-run status heard; stopped by %s\n",
              wham_node_stop_signal() ? "a signal" : "the timeout");
  } else {
    wham_status st = wham_replay_read_file(r, opt->log_path, &rd, msg, sizeof msg);
    if (st != WHAM_OK) {
      fprintf(err, "wham-replay: %s\n", st == WHAM_ERR_IO ? msg : wham_status_str(st));
      wham_replay_destroy(r);
      return st == WHAM_ERR_NO_MEMORY ? 1 : 2;
    }
    if (rd.truncated && rd.events == 0) {
      fprintf(err,
              "wham-replay: warning: %s holds no complete LCM event in its %lld bytes (not an "
              "LCM log, or cut inside its first event)\n",
              opt->log_path, (long long)rd.bytes);
      rc = 1;
    } else if (rd.truncated) {
      fprintf(err,
              "wham-replay: warning: %s is truncated: the %lld bytes after its last complete "
              "event (event %lld, ending at byte %lld of %lld) do not make an event; read up to "
              "the cut\n",
              opt->log_path, (long long)(rd.bytes - rd.good_bytes), (long long)rd.events,
              (long long)rd.good_bytes, (long long)rd.bytes);
      rc = 1;
    }
  }
  if (rd.skipped_events > 0) {
    fprintf(err, "wham-replay: warning: %s: %lld event(s) missing from the log's numbering "
                 "(damaged or cut out)\n",
            opt->log_path, (long long)rd.skipped_events);
    rc = 1;
  }
  if (wham_replay_wham_events(r) == 0) {
    fprintf(err, "wham-replay: %s: no message on a WHAM_ channel (%lld on other channels); "
                 "not a log of a wham run\n",
            source, (long long)wham_replay_other_events(r));
    wham_replay_destroy(r);
    return 2;
  }

  wham_replay_summary sum;
  wham_replay_summarize(r, &sum);
  if (sum.undecodable_total > 0) {
    fprintf(err, "wham-replay: warning: %lld message(s) on WHAM_ channels do not decode\n",
            (long long)sum.undecodable_total);
    rc = 1;
  }
  /* A log begun late (a logger started mid-run): say what it lacks. */
  static const char *const once[3] = {"WHAM_SCENE (no re-simulation, no scene pictures)",
                                      "WHAM_PLAN (no subgoal pictures)", "WHAM_TRAJECTORY (no torque range pictures)"};
  bool has[3] = {sum.has_scene, sum.has_plan, sum.has_trajectory};
  for (int i = 0; i < 3; i++)
    if (!has[i])
      fprintf(err, "wham-replay: warning: %s: no %s; a logger started after it was published records it only "
                   "when a process publishes it again\n", source, once[i]);
  int n_states = 0;
  const wham_replay_state *states = wham_replay_states(r, &n_states);
  int64_t first_tick = -1, last_tick = -1;
  for (int i = 0; i < n_states; i++) {
    if (first_tick < 0 || states[i].tick < first_tick) first_tick = states[i].tick;
    if (states[i].tick > last_tick) last_tick = states[i].tick;
  }
  if (first_tick > 0)
    fprintf(err, "wham-replay: warning: the log starts at tick %lld: ticks 0..%lld were not recorded (a logger "
                 "started late?); the summary covers ticks %lld..%lld, and --verify re-simulates from tick %lld "
                 "without the plant's memory of the steps before (warm start, contacts), exact only from tick 0\n",
            (long long)first_tick, (long long)first_tick - 1, (long long)first_tick, (long long)last_tick,
            (long long)first_tick);
  if (sum.has_scene && !sum.scene_loaded) {
    fprintf(err, "wham-replay: warning: the logged scene does not load: %s\n", sum.scene_error);
    rc = 1;
  }
  wham_replay_verify_report ver;
  if (opt->verify) {
    wham_status st = wham_replay_verify(r, &opt->verify_opt, rd.truncated, &ver);
    if (st != WHAM_OK) {
      fprintf(err, "wham-replay: the check failed: %s\n", wham_status_str(st));
      wham_replay_destroy(r);
      return 1;
    }
    if (ver.outcome != WHAM_REPLAY_VERIFY_MATCH || !ver.log_ok) {
      static const char *const what[] = {"the re-simulation matches", "the re-simulation deviates",
                                         "the re-simulation is incomplete"};
      fprintf(err, "wham-replay: the check: %s, the log is %s; %lld problem(s)%s%s\n",
              what[ver.outcome], ver.log_ok ? "ok" : "broken", (long long)ver.problems,
              ver.n_listed ? ", first: " : "", ver.n_listed ? ver.problem[0] : "");
      rc = 1;
    }
  }

  /* the output directory */
  char dir[1024];
  if (opt->out_dir) {
    snprintf(dir, sizeof dir, "%s", opt->out_dir);
  } else if (opt->live) {
    snprintf(dir, sizeof dir, ".");
  } else {
    char tmp[1024];
    snprintf(tmp, sizeof tmp, "%s", opt->log_path);
    snprintf(dir, sizeof dir, "%s", dirname(tmp));
  }
  if (!ensure_dir(dir)) {
    fprintf(err, "wham-replay: %s: cannot be made a directory: %s\n", dir, strerror(errno));
    wham_replay_destroy(r);
    return 2;
  }
  if (opt->draw) {
    wham_draw_run run;
    wham_replay_draw_store store;
    if (wham_replay_draw_run(r, &run, &store) != WHAM_OK) {
      fprintf(err, "wham-replay: out of memory for the pictures\n");
      rc = 1;
    } else {
      wham_draw_options dopt = wham_draw_options_default();
      wham_draw_report drep;
      wham_status st = wham_draw_all(&run, &dopt, dir, &drep);
      if (st != WHAM_OK) {
        fprintf(err, "wham-replay: %s/%s: %s\n", dir, drep.failed, wham_status_str(st));
        rc = 1;
      }
      wham_replay_draw_release(&store);
    }
  }
  char path[1200];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  FILE *f = fopen(path, "w");
  if (!f) {
    fprintf(err, "wham-replay: %s: %s\n", path, strerror(errno));
    rc = 1;
  } else {
    wham_replay_write_json(f, &sum, opt->verify ? &ver : NULL);
    if (fclose(f) != 0) {
      fprintf(err, "wham-replay: %s: %s\n", path, strerror(errno));
      rc = 1;
    }
  }
  if (opt->json)
    wham_replay_write_json(out, &sum, opt->verify ? &ver : NULL);
  else
    wham_replay_write_text(out, &sum, opt->verify ? &ver : NULL);
  fflush(out);
  wham_replay_destroy(r);
  return rc;
}
