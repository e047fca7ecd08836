/// @file wham_node.h
/// Plumbing shared by every wham process: the LCM URL, a private URL for a
/// run, SIGINT/SIGTERM handling that wakes a waiting loop, a WHAM_STATUS
/// heartbeat, publishing with validated encoding, and logging to stderr.
///
/// A process's main() parses its arguments, then:
/// @code
///   wham_node_log_set_name("wham-plant");
///   wham_node_signals_install();
///   lcm_t *lcm = wham_node_lcm_create(wham_node_url(cli_url), err, sizeof err);
///   wham_heartbeat *hb = wham_heartbeat_create(lcm, "wham-plant", 0.5);
///   while (wham_node_handle(lcm, wham_heartbeat_due_ms(hb)) != WHAM_NODE_STOP)
///     wham_heartbeat_poll(hb);
/// @endcode
#ifndef WHAM_NODE_H
#define WHAM_NODE_H

#include <lcm/lcm.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "wham/scene.h"
#include "wham/status.h"
#include "wham_msg.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- LCM URL ---- */

/// The URL a process should use: cli_url when not NULL, else the
/// LCM_DEFAULT_URL environment variable when set and not empty, else NULL
/// (which lcm_create() takes as LCM's own default).
const char *wham_node_url(const char *cli_url);

/// lcm_create(url), with a message in err (of err_size bytes) when it fails.
/// Returns NULL on failure.
lcm_t *wham_node_lcm_create(const char *url, char *err, size_t err_size);

/// Multicast group of the private URLs.
#define WHAM_NODE_PRIVATE_GROUP "239.255.76.67"

/// Write into buf (of size bytes) a private udpm URL for one run:
/// udpm://239.255.76.67:PORT?ttl=0&recv_buf_size=4000000, with PORT a UDP
/// port that was free on 127.0.0.1 when asked (the kernel picks it), so that
/// concurrent runs and tests do not hear each other; ttl=0 keeps it on this
/// host and the large receive buffer keeps plans and trajectories from being
/// dropped. *port receives the number when port is not NULL.
/// Returns WHAM_ERR_IO when no socket could be bound, WHAM_ERR_LIMIT when buf is too small.
wham_status wham_node_private_url(char *buf, size_t size, int *port);

/* ---- signals ---- */

/// Install handlers of SIGINT and SIGTERM that record the signal and write
/// a byte to a pipe (so that wham_node_handle() wakes), and ignore SIGPIPE.
/// Safe to call more than once. Returns WHAM_ERR_IO when the pipe or a
/// handler cannot be set up.
wham_status wham_node_signals_install(void);

/// The signal (SIGINT or SIGTERM) that asked the process to stop, 0 when none has.
int wham_node_stop_signal(void);

/// File descriptor that becomes readable when a stop signal arrives; -1 before wham_node_signals_install().
int wham_node_signal_fd(void);

/// Forget a received stop signal (for tests that run several loops in one process).
void wham_node_signals_clear(void);

/* ---- the event loop ---- */

/// What wham_node_handle() did.
typedef enum wham_node_event {
  WHAM_NODE_ERROR = -1,  ///< lcm_handle() or poll() failed
  WHAM_NODE_TIMEOUT = 0, ///< nothing arrived within the timeout
  WHAM_NODE_HANDLED = 1, ///< one message was dispatched to its handlers
  WHAM_NODE_STOP = 2     ///< a stop signal has arrived (nothing dispatched)
} wham_node_event;

/// Wait up to timeout_ms (ms; negative: forever) for a message or a stop
/// signal; dispatch one message when one is ready and no stop was asked for.
wham_node_event wham_node_handle(lcm_t *lcm, int timeout_ms);

/// Dispatch every message that has already arrived, without waiting.
/// Returns how many were dispatched, or -1 when lcm_handle() failed.
int wham_node_drain(lcm_t *lcm);

/// Microseconds since the epoch (wall clock), as in every message's utime.
int64_t wham_node_now_us(void);

/// Seconds of a monotonic clock, for timeouts and periods.
double wham_node_monotonic_s(void);

/* ---- publishing ---- */

/// Encode msg (a wham_<name>_t of type) with wham_msg_encode() and publish it on channel.
/// Returns the encoder's status, or WHAM_ERR_IO when lcm_publish() fails.
wham_status wham_node_publish(lcm_t *lcm, const char *channel, const wham_msg_type *type, const void *msg);

/* ---- heartbeat ---- */

/// A process's WHAM_STATUS heartbeat (opaque).
typedef struct wham_heartbeat wham_heartbeat;

/// Create a heartbeat of process (copied) that publishes on WHAM_STATUS every
/// period_s seconds (0.5 s gives the usual 2 Hz; must be > 0), starting in
/// state STATE_STARTING. It publishes nothing until the first poll or set.
/// Returns NULL when an argument is invalid or memory runs out.
wham_heartbeat *wham_heartbeat_create(lcm_t *lcm, const char *process, double period_s);

/// Destroy a heartbeat (publishes nothing). NULL is a no-op.
void wham_heartbeat_destroy(wham_heartbeat *hb);

/// Set the state (wham_status_t STATE_*), the progress counter and the
/// message (copied; NULL for none). Publishes at once when the state changes.
wham_status wham_heartbeat_set(wham_heartbeat *hb, int8_t state, int64_t tick, const char *message);

/// Publish when a period has passed since the last status was published.
wham_status wham_heartbeat_poll(wham_heartbeat *hb);

/// Publish the current status now; end_of_run sets the end-of-run flag.
wham_status wham_heartbeat_publish(wham_heartbeat *hb, bool end_of_run);

/// Milliseconds until the next heartbeat is due (0 when it is), for wham_node_handle()'s timeout.
int wham_heartbeat_due_ms(const wham_heartbeat *hb);

/* ---- logging ---- */

/// Set the name that starts every log line (copied; at most 63 bytes kept).
void wham_node_log_set_name(const char *name);

/// Write "NAME[PID]: message" and a newline to stderr.
void wham_node_log(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/// Log a scene loading error as "FILE:LINE: message" (path stands for the
/// file when the error names none).
void wham_node_log_scene_error(const wham_error *e, const char *path);

/* ---- files ---- */

/// The whole text of the file at path, NUL-terminated, in memory from
/// malloc() (free() it); NULL when it cannot be read, is larger than
/// WHAM_MSG_MAX_STRING bytes, or memory runs out.
char *wham_node_read_text(const char *path);

/* ---- argument parsing ---- */

/// Parse a whole string as a finite double. Returns false (and leaves *out) otherwise.
bool wham_node_parse_double(const char *s, double *out);

/// Parse a whole string as a decimal int64. Returns false (and leaves *out) otherwise.
bool wham_node_parse_int64(const char *s, int64_t *out);

#ifdef __cplusplus
}
#endif
#endif
