/// @file wham_logger.h
/// The logic of wham-logger: record the channels of a run to an LCM log
/// file (the eventlog format that lcm-logplayer reads) until the run ends.
#ifndef WHAM_LOGGER_H
#define WHAM_LOGGER_H

#include <lcm/lcm.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// What wham_logger_run() records and when it stops.
typedef struct wham_logger_options {
  /// Log file to write; created, or truncated when it exists. Default "wham.lcmlog".
  const char *out_path;
  /// Regular expression of the channels to record, in the syntax of LCM's
  /// lcm_subscribe() (GLib's, Perl-like), which anchors it at both ends.
  /// Default "WHAM_.*" (every wham channel).
  const char *channels;
  /// s of wall time after which recording stops; 0 for no limit. Default 0.
  double timeout_s;
  /// Stop right after recording a WHAM_STATUS status_t whose end_of_run is true. Default true.
  bool stop_on_end_of_run;
  /// s between the logger's own WHAM_STATUS heartbeats (which it records
  /// too, as it hears them); 0 for none. Default 0.5.
  double heartbeat_period_s;
  /// Process name in the heartbeats. Default "wham-logger".
  const char *process_name;
  /// Called once when the logger has subscribed, before it waits for the
  /// first message (LCM drops messages published before anyone subscribed):
  /// an in-process publisher, e.g. a test over memq://, starts here. Default NULL.
  void (*ready)(lcm_t *lcm, void *user);
  /// Passed to ready. Default NULL.
  void *ready_user;
} wham_logger_options;

/// The defaults documented on each field.
wham_logger_options wham_logger_options_default(void);

/// Why recording stopped.
typedef enum wham_logger_outcome {
  WHAM_LOGGER_END_OF_RUN = 0, ///< a status_t with end_of_run arrived (and was recorded)
  WHAM_LOGGER_SIGNAL = 1,     ///< SIGINT or SIGTERM (see wham_node_signals_install())
  WHAM_LOGGER_TIMEOUT = 2     ///< timeout_s passed first
} wham_logger_outcome;

/// What wham_logger_run() did.
typedef struct wham_logger_report {
  wham_logger_outcome outcome; ///< why it stopped
  int stop_signal;             ///< the signal, for WHAM_LOGGER_SIGNAL; else 0
  int64_t events;              ///< events written to the file, its own heartbeats included
  int64_t own_events;          ///< of those, the logger's own heartbeats
  int64_t bytes;               ///< message bytes written (without the log's framing)
  int64_t bad_status;          ///< WHAM_STATUS messages that failed to decode (recorded all the same)
  double duration_s;           ///< s of wall time from subscribing to closing the file
  char ended_by[64];           ///< process name of the end-of-run status, for WHAM_LOGGER_END_OF_RUN
} wham_logger_report;

/// Subscribe lcm to opt->channels, record every message to opt->out_path in
/// order of arrival (receive time as the event timestamp), and stop as the
/// options say. Before it stops on a signal or timeout it records every
/// message that has already arrived; the file is flushed and closed on every
/// return. Its heartbeat counts in its tick the events recorded from others.
/// Returns WHAM_OK with *rep filled (rep may be NULL); WHAM_ERR_INVALID_ARG
/// for a NULL lcm or opt, an empty path, a negative timeout or a channel
/// pattern that LCM refuses; WHAM_ERR_IO when the file cannot be created or written or LCM
/// fails (then err, when not NULL, holds a message of at most err_size bytes
/// and *rep what was done until then).
wham_status wham_logger_run(lcm_t *lcm, const wham_logger_options *opt, wham_logger_report *rep, char *err,
                            size_t err_size);

#ifdef __cplusplus
}
#endif
#endif
