/// @file replay.h
/// The logic of wham-replay: collect the messages of a run (from an LCM log
/// file or live from the bus), summarise the run, re-simulate its commands
/// through the plant (sim.h) to check the log, and draw its pictures
/// (draw.h).
///
/// A wham_replay collects. Every message goes through wham_replay_add()
/// (the file reader and the live subscriber both call it), which decodes it
/// with wham_msg_decode() by its channel's type and keeps what the summary,
/// the check and the pictures need:
///  - WHAM_SCENE: the first scene_t; its YAML text is loaded with
///    wham_scene_load_string() (a text that fails to load is kept as an error);
///  - WHAM_PLAN, WHAM_TRAJECTORY: the first plan_t and trajectory_t (a
///    publisher may repeat them until they are heard; repeats are counted);
///  - WHAM_COMMAND, WHAM_STATE: every one, in order of arrival;
///  - WHAM_STATUS: the first status with end_of_run, and the plant's
///    friction setting when a status message carries one (see
///    wham_replay_plant_setting).
/// A message that does not decode as its channel's type is counted, not kept.
#ifndef WHAM_REPLAY_H
#define WHAM_REPLAY_H

#include <lcm/lcm.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "draw.h"
#include "wham/scene.h"
#include "wham/sim.h"
#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// The channels wham_replay counts one by one (the order of the arrays below).
enum {
  WHAM_REPLAY_CH_SCENE = 0,      ///< WHAM_SCENE
  WHAM_REPLAY_CH_PLAN = 1,       ///< WHAM_PLAN
  WHAM_REPLAY_CH_TRAJECTORY = 2, ///< WHAM_TRAJECTORY
  WHAM_REPLAY_CH_COMMAND = 3,    ///< WHAM_COMMAND
  WHAM_REPLAY_CH_STATE = 4,      ///< WHAM_STATE
  WHAM_REPLAY_CH_STATUS = 5,     ///< WHAM_STATUS
  WHAM_REPLAY_N_CHANNELS = 6     ///< number of channels above
};

/// The channel name of index c (WHAM_REPLAY_CH_*), NULL out of range.
const char *wham_replay_channel_name(int c);

/// One logged command (command_t, the fields a re-simulation needs).
typedef struct wham_replay_command {
  int64_t tick;      ///< the plant tick it is for
  double tau[2];     ///< joint torques [N m], [WHAM_LEFT], [WHAM_RIGHT]
  int mode;          ///< trajectory mode of the tick (wham_draw_mode)
  int vel_finger;    ///< 0 left, 1 right
} wham_replay_command;

/// One logged plant state (state_t without its contacts).
typedef struct wham_replay_state {
  int64_t tick;              ///< ticks stepped so far
  double t;                  ///< simulated time [s]
  wham_config q;             ///< configuration [m, m, rad, rad, rad]
  double x_dot[3];           ///< object velocity [m/s, m/s, rad/s]
  double theta_dot[2];       ///< joint velocities [rad/s]
  int64_t last_command_tick; ///< tick of the last command applied, -1 before the first
  int32_t ignored[3];        ///< commands ignored so far: wrong tick, stale, undecodable
  int first_contact;         ///< index of its first contact in the run's contact list
  int n_contacts;            ///< its number of contacts
} wham_replay_state;

/// The collected run (opaque).
typedef struct wham_replay wham_replay;

/// An empty collection; NULL when memory runs out.
wham_replay *wham_replay_create(void);

/// Free a collection; NULL is a no-op.
void wham_replay_destroy(wham_replay *r);

/// Take one message heard on channel (data[0..len), copied as needed).
/// Channels outside WHAM_ are counted as other events. Returns WHAM_OK also
/// for a message that does not decode (it is counted, see
/// wham_replay_undecodable); WHAM_ERR_INVALID_ARG for a NULL argument,
/// WHAM_ERR_NO_MEMORY.
wham_status wham_replay_add(wham_replay *r, const char *channel, const void *data, size_t len);

/// What wham_replay_read_file() read.
typedef struct wham_replay_read_report {
  int64_t events;        ///< complete events read
  int64_t bytes;         ///< size of the file [bytes]
  int64_t good_bytes;    ///< bytes up to the end of the last complete event
  bool truncated;        ///< bytes follow the last complete event that do not make an event
                         ///< (the log was cut mid-event, or is damaged there)
  int64_t skipped_events; ///< event numbers missing between consecutive events (a writer numbers
                          ///< them 0, 1, 2, ...; LCM's reader skips damaged bytes silently)
} wham_replay_read_report;

/// Read every event of the LCM log file at path (lcm_eventlog_*) into r, up
/// to the first place where no complete event follows. Returns WHAM_OK
/// (also for a truncated log: see rep->truncated) or WHAM_ERR_IO when the
/// file cannot be opened (err, when not NULL, then holds why, at most
/// err_size bytes), WHAM_ERR_INVALID_ARG, WHAM_ERR_NO_MEMORY.
wham_status wham_replay_read_file(wham_replay *r, const char *path, wham_replay_read_report *rep,
                                  char *err, size_t err_size);

/// Subscribe lcm to every channel and collect until a status with
/// end_of_run arrives (then what has already arrived is taken too), a stop
/// signal (wham_node_signals_install) arrives, or timeout_s [s] pass (0:
/// no limit). ready (optional) is called once after subscribing.
/// *ended_by_eor (optional) says whether an end-of-run status ended it.
/// Returns WHAM_OK, WHAM_ERR_INVALID_ARG, WHAM_ERR_IO when LCM fails.
wham_status wham_replay_listen(wham_replay *r, lcm_t *lcm, double timeout_s,
                               void (*ready)(void *user), void *user, bool *ended_by_eor);

/// Events taken on WHAM_ channels, on other channels.
int64_t wham_replay_wham_events(const wham_replay *r);
int64_t wham_replay_other_events(const wham_replay *r);
/// Messages of channel c (WHAM_REPLAY_CH_*) taken, and of those that did not decode.
int64_t wham_replay_channel_events(const wham_replay *r, int c);
int64_t wham_replay_undecodable(const wham_replay *r, int c);

/// The scene: NULL when no scene_t was taken or its text did not load (then
/// err, when not NULL, receives the loader's error, file named after the scene_t's path).
const wham_scene *wham_replay_scene(const wham_replay *r, wham_error *err);

/// The commands / states taken, in order of arrival; *n receives their number.
/// Valid until the next wham_replay_add or destroy.
const wham_replay_command *wham_replay_commands(const wham_replay *r, int *n);
const wham_replay_state *wham_replay_states(const wham_replay *r, int *n);

/// The plant's friction setting as the log states it.
typedef struct wham_replay_plant_setting {
  bool known;                  ///< a WHAM_STATUS message carried "mu=VALUE" or "friction=random"
  wham_sim_friction friction;  ///< fixed or random
  double mu;                   ///< the fixed coefficient [-] (when fixed and known)
  bool has_seed;               ///< "seed=N" was given with friction=random
  uint64_t seed;               ///< that seed
  bool has_dt;                 ///< "dt=VALUE" was given (with mu= or friction=random)
  double dt;                   ///< the plant's step [s]
  char process[64];            ///< the process whose status carried it
} wham_replay_plant_setting;

/// The plant setting found in the status messages: the first status whose
/// message holds the words "mu=VALUE" (fixed coefficient) or
/// "friction=random" (optionally with "seed=N"), and optionally "dt=VALUE"
/// (the plant's step when it is not the scene's plant.dt), separated by spaces.
wham_replay_plant_setting wham_replay_plant(const wham_replay *r);

/// Parse one status message for the words above; false when it has none.
bool wham_replay_parse_plant_setting(const char *message, wham_replay_plant_setting *out);

/// Largest number of mode intervals a summary lists.
#define WHAM_REPLAY_MAX_INTERVALS 64

/// One interval of a single mode.
typedef struct wham_replay_interval {
  int mode;    ///< wham_draw_mode
  double t0;   ///< first sample's time [s]
  double t1;   ///< end: the next interval's first time, or the last sample's time plus dt [s]
} wham_replay_interval;

/// The summary of a run.
typedef struct wham_replay_summary {
  bool has_scene;               ///< a scene_t was taken
  bool scene_loaded;            ///< and its text loaded
  char scene_name[128];         ///< scene_t.name ("" without one)
  char scene_path[512];         ///< scene_t.path
  char scene_error[800];        ///< "FILE:LINE: message" when the text did not load
  bool has_plan;                ///< a plan_t was taken
  bool plan_found;              ///< plan_t.found
  int plan_subgoals;            ///< subgoals in the network
  int plan_path_length;         ///< subgoals on the path
  double planning_ms;           ///< planning time [ms]
  int plan_iterations;          ///< planner iterations
  int64_t plan_seed;            ///< planner seed
  bool has_trajectory;          ///< a trajectory_t was taken
  int traj_samples;             ///< its samples
  double traj_duration;         ///< last sample time plus dt [s]
  int vel_finger;               ///< its velocity-controlled finger, -1 unknown
  int n_intervals;              ///< mode intervals (from the trajectory; else from the commands)
  wham_replay_interval intervals[WHAM_REPLAY_MAX_INTERVALS]; ///< the first of them
  bool modes_from_commands;     ///< the intervals come from the commands (no trajectory)
  int n_commands;               ///< commands taken
  int n_states;                 ///< states taken
  int64_t ticks;                ///< the last state's tick (ticks stepped), 0 without states
  double duration;              ///< last state's t minus the first's [s]
  bool has_final;               ///< there is a last state
  wham_config final_q;          ///< its configuration
  double final_error[3];        ///< |x - x_goal|, |y - y_goal| [m], |phi - phi_goal| [rad] (needs the scene)
  bool goal_reached;            ///< each within the scene's goal tolerance
  int32_t ignored[3];           ///< the last state's ignored-command counters: wrong tick, stale, undecodable
  bool end_of_run;              ///< a status with end_of_run was taken
  char ended_by[64];            ///< its process
  char end_message[256];        ///< its message
  int64_t wham_events;          ///< events on WHAM_ channels
  int64_t other_events;         ///< events on other channels
  int64_t channel_events[WHAM_REPLAY_N_CHANNELS]; ///< per channel
  int64_t undecodable[WHAM_REPLAY_N_CHANNELS];    ///< of those, not decodable
  int64_t undecodable_total;    ///< sum of undecodable
} wham_replay_summary;

/// Summarise the collected run.
void wham_replay_summarize(const wham_replay *r, wham_replay_summary *s);

/// Settings of the re-simulation check.
typedef struct wham_replay_verify_options {
  double tolerance;   ///< largest deviation of a logged configuration component still taken as
                      ///< equal [m or rad]; default 1e-9 (a run of the same build deviates by 0)
  int max_problems;   ///< problems listed in the report (all are counted); default 8
} wham_replay_verify_options;

/// The defaults documented on each field.
wham_replay_verify_options wham_replay_verify_options_default(void);

/// Tick bookkeeping of one channel.
typedef struct wham_replay_ticks {
  int64_t first;         ///< first tick seen (-1 none)
  int64_t last;          ///< largest tick seen (-1 none)
  int64_t missing;       ///< ticks skipped between consecutive messages
  int64_t out_of_order;  ///< messages whose tick is below the one before
  int64_t repeated;      ///< messages with the tick of the one before (a plant re-sends its
                         ///< state while a command is late; not an error)
} wham_replay_ticks;

/// Why a re-simulation stopped early.
typedef enum wham_replay_verify_outcome {
  WHAM_REPLAY_VERIFY_MATCH = 0,     ///< every logged state re-simulated within tolerance
  WHAM_REPLAY_VERIFY_DEVIATES = 1,  ///< some state deviates by more than the tolerance
  WHAM_REPLAY_VERIFY_INCOMPLETE = 2,///< could not re-simulate (no scene, no states, a missing
                                    ///< command, a plant step failed): see problems
} wham_replay_verify_outcome;

/// Result of wham_replay_verify.
typedef struct wham_replay_verify_report {
  wham_replay_verify_outcome outcome; ///< see the enum
  bool log_ok;                ///< the log itself holds up: every message decoded, state and
                              ///< command ticks in order, none missing, not truncated
  wham_sim_friction friction; ///< the friction model used
  double mu;                  ///< the coefficient used (fixed) [-]
  bool mu_from_log;           ///< taken from a status message (else the scene's friction.nominal)
  double dt;                  ///< plant step used [s] (the scene's plant.dt)
  int64_t start_tick;         ///< tick of the logged state it started from
  int64_t steps;              ///< plant steps re-simulated
  int64_t compared;           ///< logged states compared
  double max_deviation;       ///< largest |difference| of any configuration component [m or rad]
  double max_dev[5];          ///< per component: x, y [m], phi, theta_left, theta_right [rad]
  double max_velocity_deviation; ///< largest |difference| of a velocity [m/s or rad/s]
  int64_t max_tick;           ///< the tick of max_deviation (-1 none)
  int64_t deviating;          ///< states deviating by more than the tolerance
  double tolerance;           ///< the tolerance used
  wham_replay_ticks state_ticks;   ///< the states' ticks
  wham_replay_ticks command_ticks; ///< the commands' ticks
  int64_t problems;           ///< problems found (each makes log_ok false or the outcome incomplete)
  int n_listed;               ///< of those, listed below
  char problem[8][160];       ///< the first ones, as sentences
} wham_replay_verify_report;

/// Check the log and re-simulate: from the logged state with the smallest
/// tick (the initial one), step a plant made from the scene (friction and
/// step as the log states them, else the scene's fixed nominal coefficient
/// and plant.dt), and compare every logged state of a later tick with the
/// plant's state at that tick. The step from tick k to k + 1 applies the
/// torques of the first logged command whose tick is the last_command_tick
/// of the logged state of tick k + 1 (k itself in lock-step; none, zero
/// torques, when it is -1), or of the command for tick k when that state is
/// not in the log. truncated says whether
/// the log was cut (it makes log_ok false). Returns WHAM_OK with *rep filled
/// (failures of the run are in the report), WHAM_ERR_INVALID_ARG,
/// WHAM_ERR_NO_MEMORY.
wham_status wham_replay_verify(const wham_replay *r, const wham_replay_verify_options *opt,
                               bool truncated, wham_replay_verify_report *rep);

/// The draw structs of the collected run (pointing into r and *store); the
/// run stays valid while r and store live and r takes nothing new.
/// Release the store with wham_replay_draw_release.
typedef struct wham_replay_draw_store {
  wham_draw_subgoal *subgoals; ///< converted subgoals
  wham_draw_sample *samples;   ///< converted samples
  wham_draw_state *states;     ///< converted states
} wham_replay_draw_store;

/// Fill *run from r. Returns WHAM_ERR_NO_MEMORY (then nothing is held).
wham_status wham_replay_draw_run(const wham_replay *r, wham_draw_run *run,
                                 wham_replay_draw_store *store);

/// Free what wham_replay_draw_run allocated; NULL is a no-op.
void wham_replay_draw_release(wham_replay_draw_store *store);

/// The summary (and the check, when v is not NULL) as one JSON object and a newline.
void wham_replay_write_json(FILE *out, const wham_replay_summary *s,
                            const wham_replay_verify_report *v);

/// The same summary as text for a reader.
void wham_replay_write_text(FILE *out, const wham_replay_summary *s,
                            const wham_replay_verify_report *v);


/// What wham-replay does (wham_replay_run): the command line as a struct.
typedef struct wham_replay_run_options {
  const char *log_path;   ///< LCM log to read; NULL with live
  const char *out_dir;    ///< where the pictures and summary.json go; NULL: the log's
                          ///< directory (the current one for live)
  bool json;              ///< print the summary as JSON (else as text); default false
  bool verify;            ///< re-simulate and check the log; default false
  bool draw;              ///< draw the pictures; default true
  bool live;              ///< listen on LCM instead of reading a file; default false
  const char *lcm_url;    ///< URL for live (NULL: wham_node_url's default)
  double timeout_s;       ///< live: stop after this long [s], 0 for no limit; default 0
  wham_replay_verify_options verify_opt; ///< settings of the check
  void (*ready)(void *user); ///< live: called once subscribed (after the "listening" line)
  void *ready_user;       ///< passed to ready
} wham_replay_run_options;

/// The defaults documented on each field.
wham_replay_run_options wham_replay_run_options_default(void);

/// Run wham-replay: read (or listen), warn on stderr about a truncated log,
/// summarise, check when asked, draw into the output directory (created if
/// missing), write summary.json there and the summary to out. Messages go
/// to err as "wham-replay: ...". Returns the exit status: 0 ok; 1 when the
/// log is broken (truncated, a message that does not decode, a scene that
/// does not load), the check finds a deviation or cannot re-simulate, or a
/// picture or the summary cannot be written; 2 for bad input (no such log,
/// no WHAM_ channel in it, an LCM URL that does not open).
int wham_replay_run(const wham_replay_run_options *opt, FILE *out, FILE *err);

#ifdef __cplusplus
}
#endif
#endif
