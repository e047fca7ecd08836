/* run_log.h: a library run written as an LCM log, in the order and with the
 * messages a run's log holds (what wham-logger records from the processes),
 * for the fuzz seeds (tests/fuzz/make_seeds.c) and the replay benchmark
 * (tests/bench/bench_replay.c):
 *
 *   WHAM_SCENE       the scene file's text;
 *   WHAM_PLAN        Phase 1 at the scene's options;
 *   WHAM_TRAJECTORY  Phase 2 of its path (or only its first samples);
 *   WHAM_STATUS      the plant's status naming its mu and dt;
 *   WHAM_STATE and WHAM_COMMAND, a tick at a time: the plant's state (with
 *                    the contacts of its last step) and the command of the
 *                    trajectory's controller that steps it, up to the state
 *                    of the last tick;
 *   WHAM_STATUS      end_of_run.
 *
 * The log's clock starts at 1700000000000000 us and advances by event_us
 * after every event and by step_us before the plan, the trajectory, each
 * command and the end of run; the callers differ in these, and the same
 * scene and options always give the same bytes. */
#ifndef WHAM_TESTS_RUN_LOG_H
#define WHAM_TESTS_RUN_LOG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "wham_msg.h"

/* Called with every message before it is written (the trajectory as
 * written, i.e. cut to max_samples). */
typedef void (*run_log_hook)(void *ctx, const wham_msg_type *type, const void *msg);

typedef struct run_log_options {
  const char *scene_path; /* scene_t.path as logged (NULL: the path the scene was read from) */
  double plan_ms;         /* plan_t.planning_time_ms as logged; negative: the measured time */
  int max_samples;        /* the trajectory message holds at most its first max_samples (0: all) */
  bool to_end;            /* plant ticks: the trajectory's duration and 0.5 s more (true), or ticks */
  int ticks;
  int64_t event_us;       /* the log's clock, see above */
  int64_t step_us;
  const char *end_sender; /* the end-of-run status's sender */
  run_log_hook hook;      /* NULL: none */
  void *hook_ctx;
} run_log_options;

typedef struct run_log_report {
  double plan_ms;     /* Phase 1's wall time (create and run) [ms] */
  int subgoals;       /* the planner's network and path */
  int path;
  int samples;        /* the trajectory's whole length */
  int ticks;          /* the plant's ticks logged (the tick of the last state) */
  double sim_s;       /* the plant loop's wall time [s] */
  long events;        /* events written */
  const char *failed; /* NULL, or what ended the plant loop early ("controller",
                       * "plant step"; the end of run is still written) */
} run_log_report;

/* Load the scene at scene_file, run it as above and write the log to
 * log_path. Returns 0, or 1 with a message in err[err_size] when something
 * before the plant loop or a write failed (the log is then incomplete). */
int run_log_write(const char *scene_file, const char *log_path, const run_log_options *o,
                  run_log_report *r, char *err, size_t err_size);

#endif
