/// @file wham_convert.h
/// Conversions between the library's structs (scene.h, contact.h, sim.h,
/// plan.h, traj.h) and the wham LCM messages (lcmtypes/). Every process and
/// the process tests convert through these, so that a message means the same
/// thing wherever it is written or read.
///
/// Functions that fill a message with arrays allocate them; release such a
/// message with the matching *_release() (not wham_msg_release(), which is
/// for decoded messages, though both free with free()).
#ifndef WHAM_CONVERT_H
#define WHAM_CONVERT_H

#include <stdint.h>

#include "wham/plan.h"
#include "wham/sim.h"
#include "wham/status.h"
#include "wham/traj.h"
#include "wham_msg.h"

#ifdef __cplusplus
extern "C" {
#endif

/// A configuration [m, m, rad, rad, rad] as config_t (utime 0).
wham_config_t wham_convert_config_to_msg(const wham_config *q);
/// config_t back to a configuration.
wham_config wham_convert_config_from_msg(const wham_config_t *m);

/// A contact as contact_t (utime 0) with its normal impulse or force p_n
/// [N s or N] and its mode (contact_t.MODE_*, e.g. WHAM_MODE_* of dynamics.h,
/// whose values are the same, or MODE_UNKNOWN).
wham_contact_t wham_convert_contact_to_msg(const wham_contact *c, double p_n, int mode);

/// The plant's state and the contacts of its last step as state_t: fills
/// tick, t, q, velocities and the contacts (the first min(n, cap) of c go to
/// buf[cap], which m->contacts then points to); utime, last_command_tick and
/// the ignored counters are the caller's. WHAM_ERR_INVALID_ARG for NULL
/// arguments (c and buf may be NULL when n or cap is 0).
wham_status wham_convert_state_to_msg(const wham_sim_state *st, const wham_sim_contact *c, int n,
                                      wham_contact_t *buf, int cap, wham_state_t *m);

/// state_t back to the plant's state (t, tick, q, velocities). A negative
/// tick gives WHAM_ERR_INVALID_ARG.
wham_status wham_convert_state_from_msg(const wham_state_t *m, wham_sim_state *st);

/// A controller output for plant tick `tick` as command_t (utime 0): tau,
/// the velocity finger's references (NaN for the torque finger, which has
/// none), tau_ff (the velocity finger's planned feed-forward torque
/// sample_tau_v_ff, the torque finger's whole open-loop torque), mode, finger.
wham_command_t wham_convert_command_to_msg(const wham_traj_command *c, double sample_tau_v_ff,
                                           int64_t tick);

/// The planner's network and path as plan_t (utime 0; found, iterations,
/// planning_time_ms [ms], scene name and seed as given). Allocates the
/// subgoal, contact and path arrays: release with wham_convert_plan_release().
/// WHAM_ERR_LIMIT when the network or a contact set is larger than the
/// message limits, WHAM_ERR_NO_MEMORY, WHAM_ERR_INVALID_ARG.
wham_status wham_convert_plan_to_msg(const wham_planner *p, const char *scene, uint64_t seed,
                                     double planning_time_ms, wham_plan_t *m);
/// Free what wham_convert_plan_to_msg() allocated and zero *m. NULL is a no-op.
void wham_convert_plan_release(wham_plan_t *m);

/// The path of a plan_t as the subgoals wham_traj_generate() takes, into
/// out[cap] (their number in *n). Each contact is rebuilt from its features
/// at the subgoal's configuration (wham_contact_update), so point, normal,
/// tangent, gap and edge_param are the geometry's own. plan_t does not say
/// which four of a five-contact parent's contacts an edge kept: the one the
/// child no longer has is the one left out; when two are missing (the child
/// is an X_through that replaced one) each choice is moved along the edge
/// with wham_plan_move (popt: the planner's options) and the one that ends
/// at the child's configuration is taken. Returns WHAM_ERR_INFEASIBLE when
/// the plan has no path (found false or fewer than two subgoals),
/// WHAM_ERR_PARSE when the message contradicts itself (an id out of range,
/// a path that does not follow parents, a contact set of the wrong size, an
/// edge no choice reproduces), WHAM_ERR_LIMIT when cap is too small.
wham_status wham_convert_path_from_msg(const wham_scene *s, const wham_plan_t *m,
                                       const wham_plan_options *popt, wham_subgoal *out, int cap,
                                       int *n);

/// A contact_t's features as a contact, re-evaluated at q (wham_contact_update).
wham_contact wham_convert_contact_from_msg(const wham_scene *s, const wham_config *q,
                                           const wham_contact_t *m);

/// The trajectory's samples as trajectory_t (utime 0; vel_finger of the
/// first sample, dt, the torque finger's torque limit of scene s, every range
/// bound NaN where the range is empty). Allocates the arrays: release with
/// wham_convert_trajectory_release(). WHAM_ERR_LIMIT above
/// WHAM_MSG_MAX_SAMPLES, WHAM_ERR_NO_MEMORY, WHAM_ERR_INVALID_ARG.
wham_status wham_convert_trajectory_to_msg(const wham_traj *tr, const wham_scene *s,
                                           wham_trajectory_t *m);
/// Free what wham_convert_trajectory_to_msg() allocated and zero *m. NULL is a no-op.
void wham_convert_trajectory_release(wham_trajectory_t *m);

#ifdef __cplusplus
}
#endif
#endif
