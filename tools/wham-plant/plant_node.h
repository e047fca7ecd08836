/* plant_node.h: the plant simulator (sim.h) as an LCM process, callable from
 * tests over any LCM URL. */
#ifndef WHAM_TOOLS_PLANT_NODE_H
#define WHAM_TOOLS_PLANT_NODE_H

#include <lcm/lcm.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "wham/sim.h"
#include "wham/status.h"

/* Settings of the plant process; make them with plant_node_options_default(). */
typedef struct plant_node_options {
  wham_sim_options sim;  /* the simulator's settings (friction, mu, seed, dt) */
  bool realtime;         /* step on the wall clock every sim.dt with the latest command; default false (lock-step) */
  double resend_s;       /* lock-step: re-publish the state when no command came for this long [s]; default 0.05 */
  double drop_commands;  /* share of received commands ignored on purpose (a lossy link), in [0, 1); default 0 */
  uint64_t drop_seed;    /* seed of that choice; default 1 */
  double duration;       /* stop after this much simulated time [s]; 0: no limit; default 0 */
  double pace_s;         /* lock-step: at least this much wall clock between two steps [s] (a slow plant; the
                          * command of the tick is held until then); 0: step at once; default 0 */
  double idle_timeout_s; /* stop (failed) when no command was applied for this long [s]; 0: wait forever; default 0 */
} plant_node_options;

plant_node_options plant_node_options_default(const wham_scene *s);

/* Why the plant stopped. */
typedef enum plant_node_outcome {
  PLANT_NODE_END_OF_RUN = 0, /* another process published a status with end_of_run */
  PLANT_NODE_SIGNAL = 1,     /* SIGINT or SIGTERM */
  PLANT_NODE_DURATION = 2,   /* the simulated duration was reached */
  PLANT_NODE_FAILED = 3,     /* a simulator step failed (message in err) */
  PLANT_NODE_IDLE = 4        /* no command applied within idle_timeout_s (message in err) */
} plant_node_outcome;

typedef struct plant_node_report {
  plant_node_outcome outcome;
  int64_t ticks;                /* steps taken */
  int64_t states_published;     /* state messages sent, re-sends included */
  int32_t ignored_wrong_tick;   /* commands for a tick other than the current one */
  int32_t ignored_stale;        /* commands for a tick already applied */
  int32_t ignored_undecodable;  /* commands that failed to decode or carried a non-finite torque */
  int64_t dropped;              /* commands dropped by drop_commands */
  wham_sim_state final;         /* the state at the end */
} plant_node_report;

/* Run the plant on lcm until it stops (see the outcomes). Publishes
 * WHAM_STATE at start, after every step and (lock-step) again when a
 * command is late; heartbeat of process "wham-plant" on WHAM_STATUS.
 * Returns WHAM_OK whatever the outcome, WHAM_ERR_INVALID_ARG for bad
 * options, WHAM_ERR_NO_MEMORY, WHAM_ERR_IO when LCM fails (message in err). */
wham_status plant_node_run(lcm_t *lcm, const wham_scene *s, const plant_node_options *opt,
                           plant_node_report *rep, char *err, size_t err_size);

#endif
