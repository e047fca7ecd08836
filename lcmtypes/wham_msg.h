/// @file wham_msg.h
/// Encoding and validated decoding of the wham LCM types.
///
/// The decoders that lcm-gen 1.3.1 writes trust every length field: a
/// negative or huge count makes them allocate gigabytes or write through a
/// NULL pointer, and a decode that fails half-way leaks what it allocated.
/// Every wham process therefore decodes through wham_msg_decode(), which
/// walks the buffer first (fingerprint, every count against the limits
/// below and against the bytes left, every string ending in its only NUL) and
/// calls the generated decoder only on a buffer that passed.
#ifndef WHAM_MSG_H
#define WHAM_MSG_H

#include <stddef.h>
#include <stdint.h>

#include "wham/status.h"

#include "wham_command_t.h"
#include "wham_config_t.h"
#include "wham_contact_t.h"
#include "wham_plan_t.h"
#include "wham_scene_t.h"
#include "wham_state_t.h"
#include "wham_status_t.h"
#include "wham_subgoal_t.h"
#include "wham_trajectory_t.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Largest contact_t array of a subgoal_t or state_t (contacts).
#define WHAM_MSG_MAX_CONTACTS 64
/// Largest subgoal_t array of a plan_t (subgoals).
#define WHAM_MSG_MAX_SUBGOALS 4096
/// Largest path of a plan_t (subgoal ids).
#define WHAM_MSG_MAX_PATH 4096
/// Largest trajectory_t (samples); 20 s at 1 ms, about 1.6 MB encoded.
#define WHAM_MSG_MAX_SAMPLES 20000
/// Longest string of any type (bytes, without the terminating NUL); a scene's YAML text fits.
#define WHAM_MSG_MAX_STRING (1 << 20)

/// Description of one wham LCM type (opaque; use the instances below).
typedef struct wham_msg_type wham_msg_type;

extern const wham_msg_type wham_msg_config;     ///< wham.config_t (wham_config_t)
extern const wham_msg_type wham_msg_contact;    ///< wham.contact_t (wham_contact_t)
extern const wham_msg_type wham_msg_subgoal;    ///< wham.subgoal_t (wham_subgoal_t)
extern const wham_msg_type wham_msg_plan;       ///< wham.plan_t (wham_plan_t), channel WHAM_PLAN
extern const wham_msg_type wham_msg_trajectory; ///< wham.trajectory_t (wham_trajectory_t), channel WHAM_TRAJECTORY
extern const wham_msg_type wham_msg_command;    ///< wham.command_t (wham_command_t), channel WHAM_COMMAND
extern const wham_msg_type wham_msg_state;      ///< wham.state_t (wham_state_t), channel WHAM_STATE
extern const wham_msg_type wham_msg_status;     ///< wham.status_t (wham_status_t), channel WHAM_STATUS
extern const wham_msg_type wham_msg_scene;      ///< wham.scene_t (wham_scene_t), channel WHAM_SCENE

/// Number of entries of wham_msg_all.
#define WHAM_MSG_NUM_TYPES 9
/// Every wham type, in the order of the declarations above.
extern const wham_msg_type *const wham_msg_all[WHAM_MSG_NUM_TYPES];

/// The LCM type name, e.g. "wham.state_t".
const char *wham_msg_type_name(const wham_msg_type *type);

/// The 8-byte fingerprint that starts every encoding of the type.
int64_t wham_msg_type_fingerprint(const wham_msg_type *type);

/// sizeof the generated C struct (bytes), for callers that decode into a buffer.
size_t wham_msg_type_size(const wham_msg_type *type);

/// The type whose fingerprint starts buf, or NULL when none does (or len < 8).
const wham_msg_type *wham_msg_type_of(const void *buf, size_t len);

/// Check that buf[0..len) is exactly one well-formed encoding of type: its
/// fingerprint, every count within the WHAM_MSG_MAX_* limits and the bytes
/// that are left, every string with one NUL at its end and none inside, no
/// byte left over.
/// Returns WHAM_OK; WHAM_ERR_PARSE for a malformed or truncated buffer or a
/// wrong fingerprint; WHAM_ERR_LIMIT for a count that is well formed but
/// above a limit; WHAM_ERR_INVALID_ARG for a NULL argument. When where is
/// not NULL it receives the byte offset of the first field found wrong.
wham_status wham_msg_check(const wham_msg_type *type, const void *buf, size_t len, size_t *where);

/// Decode buf[0..len) into *out (a wham_<name>_t of type) after
/// wham_msg_check() passed; same results. On success release *out with
/// wham_msg_release(); on failure *out is zeroed and owns nothing.
wham_status wham_msg_decode(const wham_msg_type *type, const void *buf, size_t len, void *out);

/// Free the arrays and strings that wham_msg_decode() allocated in *msg and zero it. NULL is a no-op.
void wham_msg_release(const wham_msg_type *type, void *msg);

/// Encode *msg (a wham_<name>_t of type) into a new buffer of *len bytes
/// that the caller frees with free(). Returns WHAM_ERR_LIMIT when a count
/// is negative or above its WHAM_MSG_MAX_* limit or a string is longer than
/// WHAM_MSG_MAX_STRING (a receiver would reject the message),
/// WHAM_ERR_INVALID_ARG for a NULL argument, a NULL string or a NULL array
/// with a positive count, WHAM_ERR_NO_MEMORY.
wham_status wham_msg_encode(const wham_msg_type *type, const void *msg, void **buf, size_t *len);

#ifdef __cplusplus
}
#endif
#endif
