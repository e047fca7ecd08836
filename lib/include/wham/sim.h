/// @file sim.h
/// The plant: a time-stepping rigid-body simulator of the object and both
/// fingers (5 DOF: x, y, phi, theta_left, theta_right) with joint torques in,
/// the stand-in for the hand of Sec. IV of the paper.
///
/// Each step (h = dt):
///  1. finds the contacts within a margin with wham_contacts_find (every
///     palm polygon, both links, the object) and the joint limits within an
///     angular margin; a vertex found behind an edge's line is kept against
///     the edge of that polygon it lies least deep behind (the largest
///     signed distance), since only through that edge can it have entered:
///     a vertex on a face near the face's end is not taken for a
///     penetration of the adjacent face;
///  2. builds the Stewart-Trinkle LCP in (p_n, p_f+, p_f-, sigma, p_lim)
///     after eliminating the velocities, v+ = v + M^-1 (W z + h u): the
///     normal rows are W_n^T v+ + gap/h >= 0 (a positive gap only limits
///     how far a contact may close in one step; a penetration is pushed out
///     at penetration_factor * depth / h), so contacts neither drift into
///     penetration nor bounce (inelastic impacts, no restitution);
///  3. solves it with the wham LCP solver, warm-started from the last
///     step's basis when the set of contacts and limits is unchanged;
///  4. integrates positions with the new velocities (semi-implicit Euler).
///
/// Signs are those of dynamics.h: a positive joint torque turns its finger
/// counter-clockwise; gravity (g_eff = gravity cos(tilt) along -y) acts on
/// the object and, as -g_h, on the fingers. The mass matrix is constant and
/// diagonal: m, m, I_O (about the centroid), I_left, I_right (about the
/// joints). An absent finger is a DOF that never moves.
#ifndef WHAM_SIM_H
#define WHAM_SIM_H

#include <stdbool.h>
#include <stdint.h>

#include "wham/contact.h"
#include "wham/dynamics.h"
#include "wham/lcp.h"
#include "wham/scene.h"
#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Largest number of joint-limit rows of one step (two per finger).
#define WHAM_SIM_MAX_LIMITS 4

/// How each contact's friction coefficient is chosen.
typedef enum wham_sim_friction {
  WHAM_SIM_MU_FIXED = 0,  ///< every contact uses options.mu
  WHAM_SIM_MU_RANDOM = 1  ///< each contact identity draws once, uniformly within the scene's [mu_min, mu_max]
} wham_sim_friction;

/// Settings of the plant; make them with wham_sim_options_default(scene).
typedef struct wham_sim_options {
  double dt;                  ///< time step [s]; default the scene's plant.dt
  double margin;              ///< contact search margin [m]; default 2e-3. It is widened each step to
                              ///< 1.5 h times the fastest body point speed, so that no contact is missed
  double limit_margin;        ///< joint limits closer than this enter the LCP [rad]; default 0.02 (widened likewise)
  wham_sim_friction friction; ///< fixed or random coefficients; default fixed
  double mu;                  ///< the fixed coefficient [-]; default the scene's friction.nominal
  uint64_t seed;              ///< seed of the random coefficients; default the scene's planner.seed
  double penetration_factor;  ///< share of a penetration removed per step [-]; default 0.2
  bool curvature;             ///< add each gap's second-order remainder along the free motion to its
                              ///< normal row (evaluated at q + h v*), so that a vertex sliding along a
                              ///< turning edge does not drift into it; default true
  bool saturate;              ///< clamp torques to the fingers' torque_limit; default true
  double vel_tol;             ///< contact mode tolerance on speeds [m/s]; default 1e-6
  double impulse_tol;         ///< contact mode tolerance on normal impulses [N s]; default 1e-9
  wham_lcp_options lcp;       ///< solver settings; default wham_lcp_options_default() with the dense
                              ///< back end (no allocation in a step)
  wham_lcp_trace_fn lcp_trace;///< called after each solve of a step's LCP (the relaxed retries too), with
                              ///< the problem, the warm-start basis offered (NULL when cold) and the report;
                              ///< default NULL (none)
  void *lcp_trace_user;       ///< lcp_trace's first argument; default NULL
} wham_sim_options;

/// The defaults documented on each field, taken from scene where they say so.
wham_sim_options wham_sim_options_default(const wham_scene *scene);

/// The plant's state.
typedef struct wham_sim_state {
  double t;              ///< time [s]
  uint64_t tick;         ///< steps taken
  wham_config q;         ///< object centroid pose [m, m, rad] and joint angles [rad]
  double x_dot[3];       ///< object velocity [m/s, m/s, rad/s]
  double theta_dot[2];   ///< joint velocities [rad/s]
} wham_sim_state;

/// One contact of the last step.
typedef struct wham_sim_contact {
  wham_contact contact;   ///< body, features, point [m], normal (into the object), gap [m] at the step's start
  double mu;              ///< its friction coefficient [-]
  double p_n;             ///< normal impulse over the step [N s]
  double p_t;             ///< tangential impulse on the object along t, p_f+ - p_f- [N s]
  double v_n;             ///< gap rate after the step [m/s]
  double v_t;             ///< sliding velocity of the object relative to the body after the step [m/s]
  wham_contact_mode mode; ///< sliding+/-, rolling or breaking
} wham_sim_contact;

/// What the last step did.
typedef struct wham_sim_report {
  int n_contacts;         ///< contacts in the LCP
  int n_limits;           ///< joint-limit rows in the LCP
  double limit_impulse[2];///< net joint-limit impulse on each joint, positive counter-clockwise [N m s]
  double tau[2];          ///< torques applied after saturation [N m]
  bool warm;              ///< a warm-start basis was offered
  bool relaxed;           ///< the LCP with the position terms was not solved and was solved again
                          ///< with only the positive gaps (no penetration recovery, no curvature term),
                          ///< and once more with a compliance of 1e-10 of its largest diagonal entry on
                          ///< the normal rows when that failed too, and at last with a pivot
                          ///< tolerance (lcp.zero_tol) of 1e-9 when it was finer
  wham_lcp_report lcp;    ///< what the solver did
} wham_sim_report;

/// Opaque simulator.
typedef struct wham_sim wham_sim;

/// Create a plant at the scene's initial state (time 0, at rest). The scene
/// and the options are copied; the caller owns the plant and frees it with
/// wham_sim_destroy. A step allocates nothing. opt may be NULL for the defaults. Returns NULL and sets *status
/// (optional) to WHAM_ERR_INVALID_ARG for a NULL scene, a non-finite or
/// non-positive dt, margin or coefficient, or a negative mu, or to
/// WHAM_ERR_NO_MEMORY.
wham_sim *wham_sim_create(const wham_scene *scene, const wham_sim_options *opt, wham_status *status);

/// Free a plant; NULL is a no-op.
void wham_sim_destroy(wham_sim *sim);

/// One step of length options.dt with joint torques tau[WHAM_LEFT],
/// tau[WHAM_RIGHT] [N m] (an absent finger's torque is ignored).
/// On any failure the state is left as it was: WHAM_ERR_INVALID_ARG (NULL,
/// a NaN or infinite torque), WHAM_ERR_LIMIT (more contacts than
/// WHAM_MAX_CONTACTS), WHAM_ERR_SOLVER (the LCP was not solved; the report
/// says why), WHAM_ERR_NUMERIC (the new state is not finite).
wham_status wham_sim_step(wham_sim *sim, const double tau[2]);

/// The same with an explicit time step dt [s]; dt <= 0 or NaN gives
/// WHAM_ERR_INVALID_ARG and changes nothing.
wham_status wham_sim_step_dt(wham_sim *sim, const double tau[2], double dt);

/// The current state.
wham_sim_state wham_sim_get_state(const wham_sim *sim);

/// Replace the state (for instance to start from a crafted configuration).
/// WHAM_ERR_INVALID_ARG when a value is not finite.
wham_status wham_sim_set_state(wham_sim *sim, const wham_sim_state *state);

/// The contacts of the last successful step; *out stays valid until the
/// next step or destroy. Returns their number (0 before the first step).
int wham_sim_contacts(const wham_sim *sim, const wham_sim_contact **out);

/// The report of the last step (successful or not).
wham_sim_report wham_sim_last_report(const wham_sim *sim);

/// Mechanical energy of the current state: kinetic energy of the object and
/// the fingers plus their potential energy in the in-plane gravity [J].
double wham_sim_energy(const wham_sim *sim);

/// A 64-bit FNV-1a hash of the bytes of the state (t, tick, q, velocities):
/// equal hashes for bit-identical states.
uint64_t wham_sim_state_hash(const wham_sim *sim);

/// The friction coefficient a contact gets under opt (its identity is body,
/// body_index, kind and the two features): opt->mu when fixed, else a draw
/// in [mu_min, mu_max] from a generator seeded by opt->seed and the
/// identity, the same at every step the contact exists.
double wham_sim_contact_mu(const wham_scene *scene, const wham_sim_options *opt, const wham_contact *c);

#ifdef __cplusplus
}
#endif
#endif
