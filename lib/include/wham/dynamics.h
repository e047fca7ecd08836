/// @file dynamics.h
/// One time step of the forward dynamics of Sec. III-B.4, eqs. (9)-(14):
/// the object and the torque-controlled finger are dynamic, the
/// velocity-controlled finger follows a prescribed joint velocity, and the
/// contact impulses come from the mixed LCP (13)-(14).
///
/// Sign convention (settled from DESIGN.md and the physics, checked by the
/// closed-form tests in tests/test_dynamics.c):
///
/// - v = (x', y', phi', theta_T') [m/s, m/s, rad/s, rad/s]; M = diag(m, m,
///   I_O, I_T), I_O about the object's centroid, I_T the torque finger's
///   inertia about its joint [kg, kg m^2].
/// - A normal impulse p_n >= 0 acts on the object along n (into the object)
///   at the contact point and on the finger as its reaction, so its
///   generalized impulse is W_n p_n with W_n = [G_n; -J_nT] (4 x n).
/// - Friction p_f = (p_f+, p_f-) >= 0 acts on the object along +t and -t:
///   W_f = [W_t, -W_t], W_t = [G_t; -J_tT].
/// - The gap rate is v_n = W_n^T v - J_nV theta_V' and the sliding velocity
///   of the object relative to the body v_t = W_t^T v - J_tV theta_V'.
/// - A positive joint torque tau turns its finger counter-clockwise. The
///   scene's g_h (wham_scene_gravity_torques) is the torque that holds a
///   finger against gravity, so gravity's torque on finger i is -g_h[i], and
///   the applied generalized force is u = [g_O; tau_T - g_T]. (The paper
///   prints u = [g_O; -(g_T + tau_T)]; that is not consistent with its own
///   eq. (3), which reads tau - g_h - J_n^T f_n = 0 for the finger, and it is
///   the eq. (3) form that is used here.)
///
/// The LCP solved is exactly (13): the free block is v, the complementarity
/// rows are p_n (n), p_f (2n) and sigma (n), with
/// b = col(M v^l + h u, -J_nV theta_V' + gap_factor gap/h, -J_fV theta_V', 0).
/// By default v is eliminated first (M is diagonal), leaving a pure LCP of
/// size 4n; the mixed form can be solved as it stands (options.eliminate).
/// The workspace is made once; a step allocates nothing.
#ifndef WHAM_DYNAMICS_H
#define WHAM_DYNAMICS_H

#include <stdbool.h>

#include "wham/contact.h"
#include "wham/lcp.h"
#include "wham/scene.h"
#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Largest number of contacts of one dynamics step.
#define WHAM_DYN_MAX_CONTACTS 8

/// What a contact does over the step.
typedef enum wham_contact_mode {
  WHAM_MODE_SLIDING_POS = 0, ///< in contact, sliding along +t (v_t > vel_tol)
  WHAM_MODE_SLIDING_NEG = 1, ///< in contact, sliding along -t (v_t < -vel_tol)
  WHAM_MODE_ROLLING = 2,     ///< in contact, no slip (|v_t| <= vel_tol): the paper's "rolling"
  WHAM_MODE_BREAKING = 3     ///< separating: p_n <= impulse_tol and v_n > vel_tol
} wham_contact_mode;

/// "sliding+", "sliding-", "rolling", "breaking".
const char *wham_contact_mode_name(wham_contact_mode m);

/// Classify one contact from its step answer: normal impulse p_n [N s],
/// gap rate v_n [m/s] and sliding velocity v_t [m/s], with the tolerances
/// [N s] and [m/s]. Breaking wins when p_n is zero and the gap opens;
/// otherwise the sign of v_t decides between sliding and rolling.
wham_contact_mode wham_contact_mode_classify(double p_n, double v_n, double v_t,
                                             double impulse_tol, double vel_tol);

/// Settings of a dynamics step; make them with wham_dyn_options_default().
typedef struct wham_dyn_options {
  double vel_tol;      ///< speed below which a contact neither slides nor separates [m/s]; default 1e-6
  double impulse_tol;  ///< normal impulse at or below which a contact carries no load [N s]; default 1e-9
  double gap_factor;   ///< weight of gap/h in the normal rows (0: eq. (10) as printed) [-]; default 0
  bool eliminate;      ///< eliminate v (M is diagonal) and solve the pure LCP of size 4n (true), or
                       ///< hand the mixed LCP (13) to wham_mlcp_solve as it stands (false); default true
  wham_lcp_options lcp;///< solver settings; default wham_lcp_options_default()
  wham_lcp_trace_fn trace; ///< called after the step's solve with the LCP solved: the pure LCP of size
                       ///< 4n when eliminating, else (13) as one mixed LCP (nfree = nf, the free rows
                       ///< first); default NULL (none)
  void *trace_user;    ///< trace's first argument; default NULL
} wham_dyn_options;

/// The defaults documented on each field.
wham_dyn_options wham_dyn_options_default(void);

/// One step's data. The pointers are the caller's, read during the call only.
typedef struct wham_dyn_problem {
  const wham_scene *scene;      ///< hand and object (masses, inertias, g_eff)
  wham_config q;                ///< configuration at t^l (the contact matrices are taken here)
  const wham_contact *contacts; ///< the contact set, n entries (from wham_contacts_find)
  int n;                        ///< number of contacts, 0..WHAM_DYN_MAX_CONTACTS
  const double *mu;             ///< friction coefficient of each contact, n entries, >= 0
  int torque_finger;            ///< WHAM_LEFT or WHAM_RIGHT: the torque-controlled finger T;
                                ///< -1: none (only the object is dynamic, both joints prescribed)
  double h;                     ///< time step [s], > 0
  double tau_T;                 ///< joint torque of finger T [N m] (ignored without T)
  double x_dot[3];              ///< object velocity at t^l: x', y' [m/s], phi' [rad/s]
  double theta_dot[2];          ///< joint velocities [rad/s]: for T its value at t^l; for the
                                ///< other finger(s) the prescribed theta_V' at t^(l+1)
} wham_dyn_problem;

/// One step's answer.
typedef struct wham_dyn_result {
  int n;                                    ///< number of contacts
  double x_dot[3];                          ///< object velocity at t^(l+1) [m/s, m/s, rad/s]
  double theta_dot[2];                      ///< joint velocities at t^(l+1) (T solved, V as prescribed) [rad/s]
  double p_n[WHAM_DYN_MAX_CONTACTS];        ///< normal impulses [N s]
  double p_f[2 * WHAM_DYN_MAX_CONTACTS];    ///< friction impulses p_f+ (first n) then p_f- (next n) [N s]
  double sigma[WHAM_DYN_MAX_CONTACTS];      ///< sliding speeds [m/s]
  double v_n[WHAM_DYN_MAX_CONTACTS];        ///< gap rates at t^(l+1) [m/s]
  double v_t[WHAM_DYN_MAX_CONTACTS];        ///< sliding velocities at t^(l+1) [m/s]
  wham_contact_mode mode[WHAM_DYN_MAX_CONTACTS]; ///< each contact's mode
  bool all_sliding;                         ///< every contact slides (the Phase 1 presumption)
  wham_lcp_report lcp;                      ///< what the solver did
} wham_dyn_result;

/// Opaque memory of dynamics steps (the LCP matrices and solver workspace).
typedef struct wham_dyn_workspace wham_dyn_workspace;

/// Create a workspace for steps of up to WHAM_DYN_MAX_CONTACTS contacts;
/// the caller owns it (wham_dyn_workspace_destroy). Returns NULL when out
/// of memory.
wham_dyn_workspace *wham_dyn_workspace_create(void);

/// Free a workspace; NULL is a no-op.
void wham_dyn_workspace_destroy(wham_dyn_workspace *ws);

/// Build the mixed LCP (13) of a step into the workspace without solving
/// it, and expose its blocks (valid until the next call with ws): the
/// problem has nf = 4 (3 without a torque finger) free rows and 4n
/// complementarity rows. For tests and for callers that want the matrices.
wham_status wham_dyn_build(wham_dyn_workspace *ws, const wham_dyn_problem *p,
                           wham_mlcp *out);

/// Solve one step. basis (optional, 4n entries) is the warm-start basis in
/// and the final basis out (see wham_lcp_solve). Returns WHAM_OK when the
/// LCP was solved (res->lcp.outcome == WHAM_LCP_SOLVED),
/// WHAM_ERR_INVALID_ARG for bad input (NULL, n out of range, h <= 0, a NaN,
/// mu < 0, an absent torque finger), WHAM_ERR_SOLVER when the LCP solver
/// did not find an answer (the outcome says why; the other fields of res
/// are then not meaningful).
wham_status wham_dyn_step(wham_dyn_workspace *ws, const wham_dyn_problem *p,
                          const wham_dyn_options *opt, int *basis, wham_dyn_result *res);

#ifdef __cplusplus
}
#endif
#endif
