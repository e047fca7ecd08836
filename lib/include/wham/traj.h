/// @file traj.h
/// Phase 2 (Sec. III-B): from the path of Phase 1, the joint-angle
/// trajectory theta_V(t) of the velocity-controlled finger and the
/// joint-torque trajectory tau_T(t) of the torque-controlled finger, with
/// the manipulation mode (quasi-static, dynamic, caging) of every control
/// step, and the controller that executes it.
///
/// MAIN_TRAJECTORY. The path's edges (parent subgoal to child subgoal, each
/// with a fixed four-contact set) are grouped into segments X_A..X_B: a
/// segment ends where the velocity-controlled finger changes or reverses.
/// Over a segment theta_V(t) is the quintic from theta_V(X_A) to
/// theta_V(X_B) with zero velocity and acceleration at both ends, over the
/// segment time dT = segment_time + time_per_rad |theta_V(X_B) -
/// theta_V(X_A)| (time_per_rad = 0 by default: every segment lasts the
/// scene's trajectory.segment_time).
///
/// GET_TRAJ, at every control step h = dt: eq. (4) for the velocities
/// (wham_statics_fk with the segment's direction for the sliding
/// directions), T(mu_min), T(mu_max), their intersection (eq. 8) and the
/// robust range (wham_statics_friction_ranges); then the mode:
///  - caging (Check_Caging, wham_traj_caging_check) from the first step of
///    a segment where the object pivots on one palm vertex and gravity's
///    moment about the pivot turns it the planned way, to the segment's
///    end: tau_T = tau_caging (clipped to the torque limit);
///  - quasi-static where the intersection is nonempty:
///    tau_static = tau_min + tau_margin clipped to the intersection (mirrored
///    for a finger that pushes with negative torque, wham_traj_tau_static), then
///    Check_Static: one forward-dynamics step (wham_dyn_step, the velocity
///    finger prescribed) from the planned state at mu_min and at mu_max; every
///    contact must slide the way the plan slides it (no rolling, no
///    breaking). Steps where some planned sliding speed is below 100 times
///    the dynamics' vel_tol (the rest at a segment's ends) are not checked.
///    When the check fails the torque is scanned through the intersection
///    (tau_scan values from tau_min up) until one passes, else the step is
///    counted as a failed check. Where the torque the velocity finger needs
///    for equilibrium, at the worse of mu_min and mu_max, would exceed
///    v_torque_share of its limit, the margin is lowered towards the weak end
///    of the intersection (judged at the mid friction alone, the finger
///    saturated at mu_max and fell behind the plan);
///  - dynamic where the intersection vanishes (case 2: a run of empty
///    steps) or splits (case 1: the ranges just before and just after a
///    contact transition do not intersect; the dynamic interval is a lead
///    time before the transition). tau_dyn is constant over the interval
///    and chosen by search (wham_traj_options.tau_scan torques over
///    [-tau_limit, tau_limit], and for case 1 the lead times of
///    wham_traj_options.lead): each candidate is verified by forward
///    dynamics from the planned state at the interval's start, for mu_min,
///    mu_max and interior values (mu_samples in all): by default the
///    paper's (dynamics.h, velocity finger prescribed), or the plant (sim.h)
///    with the controller below (options.dyn_check); it passes when no
///    contact rolls during the interval and the object ends the interval
///    within dyn_tol of the planned configuration. The chosen torque is the middle of the
///    longest run of passing torques; the margin is half that run's width.
///  - the configuration is advanced by the planner's motion (wham_plan_move:
///    eq. (4) stepped and projected onto the four contact constraints by
///    Newton's method), the edge's contact set switching at each subgoal.
///
/// Control-mode assignment (III-B.5). For each edge both fingers are
/// considered as the velocity-controlled one; the degree of constraint of
/// the object imposed by the velocity-controlled finger and the
/// environment is measured as the rank of the normal-wrench columns G_n of
/// the palm contacts and of that finger's contacts (the constraints that
/// do not comply), ties broken by their number; the smaller wins, further
/// ties keep the planner's finger. A finger that does not move along the
/// edge (|dtheta| < 1e-6 rad) or makes eq. (4) singular is not eligible.
/// When the trajectory with the assigned fingers cannot be generated it is
/// generated again with the planner's fingers (report: assignment_fallback).
#ifndef WHAM_TRAJ_H
#define WHAM_TRAJ_H

#include <stdbool.h>
#include <stdint.h>

#include "wham/plan.h"
#include "wham/scene.h"
#include "wham/sim.h"
#include "wham/statics.h"
#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Manipulation mode of a control step.
typedef enum wham_traj_mode {
  WHAM_TRAJ_QUASI_STATIC = 0, ///< tau_static = tau_min + tau_margin
  WHAM_TRAJ_DYNAMIC = 1,      ///< constant tau_dyn over an interval
  WHAM_TRAJ_CAGING = 2        ///< constant tau_caging, gravity finishes the rotation
} wham_traj_mode;

/// "quasi-static", "dynamic", "caging".
const char *wham_traj_mode_name(wham_traj_mode m);

/// A fifth-order polynomial from th0 to th1 over [0, T] with zero velocity
/// and acceleration at both ends.
typedef struct wham_quintic {
  double th0;  ///< start angle [rad]
  double th1;  ///< end angle [rad]
  double T;    ///< duration [s], > 0
} wham_quintic;

/// Angle [rad], velocity [rad/s] and acceleration [rad/s^2] at time t [s]
/// (clamped to [0, T]); any output pointer may be NULL.
void wham_quintic_eval(const wham_quintic *q, double t, double *th, double *thd, double *thdd);

/// How a dynamic interval's torque is verified.
typedef enum wham_traj_dyn_check {
  WHAM_TRAJ_CHECK_PRESCRIBED = 0, ///< the paper's forward dynamics (dynamics.h, eqs. 9-14): the velocity
                                  ///< finger follows theta_V' exactly, the object and the torque finger
                                  ///< are stepped with the planned contact sets
  WHAM_TRAJ_CHECK_PLANT = 1       ///< the plant (sim.h) with the controller: both fingers dynamic, the
                                  ///< velocity finger PD-driven within its torque limit, contacts found anew
} wham_traj_dyn_check;

/// Settings of Phase 2.
typedef struct wham_traj_options {
  double dt;            ///< control step [s], > 0; default the scene's trajectory.dt
  double segment_time;  ///< base duration of a segment [s], > 0; default trajectory.segment_time
  double time_per_rad;  ///< added duration per radian of the segment's turn [s/rad], >= 0; default 0
  double tau_margin;    ///< [N m]; default trajectory.tau_margin
  double tau_caging;    ///< [N m]; default trajectory.tau_caging
  double mu_min;        ///< lower friction bound [-]; default friction.mu_min
  double mu_max;        ///< upper friction bound [-]; default friction.mu_max
  bool robust;          ///< also compute the robust range of every step; default true
  bool check_static;    ///< Check_Static by forward dynamics; default true
  bool assign_fingers;  ///< control-mode assignment (III-B.5); false keeps the planner's fingers; default true
  int tau_scan;         ///< torques tried per dynamic interval (and per failed static check), >= 2; default 15
  int mu_samples;       ///< friction values per dynamic check, mu_min..mu_max evenly, >= 2; default 3
  int n_lead;           ///< lead times tried before a split (case 1), 1..8; default 4
  double lead[8];       ///< those lead times [s]; default 0.1, 0.2, 0.3, 0.4
  double dyn_tol[3];    ///< pose error at a dynamic interval's end accepted (x, y [m], phi [rad]);
                        ///< default half the scene's goal tolerance
  double kp;            ///< PD gain of the controller [N m/rad]; default plant.kp
  double kd;            ///< PD gain [N m s/rad]; default plant.kd
  bool feedforward;     ///< add the velocity finger's planned quasi-static torque (gravity and
                        ///< contact forces at the mid friction) to the PD; default true
  wham_traj_dyn_check dyn_check; ///< how tau_dyn candidates are verified; default PRESCRIBED
  double v_torque_share;///< share of the velocity finger's torque limit its quasi-static torque may
                        ///< take at either friction bound; where tau_static would need more, the margin is lowered
                        ///< (towards the weak end of the intersection) until it does not [1]; default 0.8
  wham_lcp_trace_fn dyn_trace; ///< called after every LCP solve of the checks: the forward-dynamics
                        ///< steps of eq. (13) (dynamics.h, v eliminated: n = 16) of Check_Static and of
                        ///< the dynamic intervals' torque scan, and with dyn_check PLANT the plant's
                        ///< steps; default NULL (none)
  void *dyn_trace_user; ///< dyn_trace's first argument; default NULL
} wham_traj_options;

/// Defaults taken from scene s where the fields say so.
wham_traj_options wham_traj_options_from_scene(const wham_scene *s);

/// One control step of the trajectory.
typedef struct wham_traj_sample {
  double t;                  ///< time [s]
  int segment;               ///< segment index
  int edge;                  ///< path edge index (edge k runs from path subgoal k to k + 1)
  int vel_finger;            ///< velocity-controlled finger (WHAM_LEFT / WHAM_RIGHT)
  double theta_v;            ///< reference angle of the velocity finger [rad]
  double theta_v_dot;        ///< its velocity [rad/s]
  double theta_v_ddot;       ///< its acceleration [rad/s^2]
  double tau_t;              ///< torque of the torque-controlled finger [N m]
  double tau_v_ff;           ///< feed-forward torque of the velocity finger [N m]
  wham_traj_mode mode;       ///< manipulation mode
  wham_torque_range range_mu_min;  ///< T(mu_min)
  wham_torque_range range_mu_max;  ///< T(mu_max)
  wham_torque_range intersection;  ///< eq. (8)
  wham_torque_range robust;        ///< robust range (empty when not computed)
  bool caging_possible;      ///< Check_Caging held at this step
  bool static_ok;            ///< quasi-static step: Check_Static passed (true for other modes)
  wham_config q;             ///< planned configuration at t
  double x_dot[3];           ///< planned object velocity [m/s, m/s, rad/s]
  double theta_dot[2];       ///< planned joint velocities [rad/s]
} wham_traj_sample;

/// A segment X_A..X_B.
typedef struct wham_traj_segment {
  int first_edge;            ///< first path edge
  int last_edge;             ///< last path edge (inclusive)
  int vel_finger;            ///< velocity-controlled finger
  int planner_finger;        ///< the finger the planner drove the first edge with
  int direction;             ///< +1 counter-clockwise, -1 clockwise
  int constraint[2];         ///< degree of constraint with each finger velocity-controlled (first edge)
  wham_quintic quintic;      ///< theta_V(t - t0)
  double t0;                 ///< start time [s]
  int first_sample;          ///< index of its first sample
  int n_samples;             ///< number of its samples
} wham_traj_segment;

/// An interval of one mode.
typedef struct wham_traj_interval {
  wham_traj_mode mode;       ///< its mode
  int first;                 ///< first sample
  int last;                  ///< last sample (inclusive)
  double t0;                 ///< start time [s]
  double t1;                 ///< end time [s] (time of the last sample plus dt)
  int dyn_case;              ///< dynamic: 1 split, 2 vanished, 3 quasi-static steps whose
                             ///< Check_Static failed at every torque tried; 0 otherwise
  double tau;                ///< dynamic: tau_dyn; caging: tau_caging [N m]
  double tau_pass_lo;        ///< dynamic: smallest passing torque of the chosen run [N m]
  double tau_pass_hi;        ///< dynamic: largest passing torque of the chosen run [N m]
  double margin;             ///< dynamic: (tau_pass_hi - tau_pass_lo) / 2 [N m]; 0 when only one passed
  double lead;               ///< dynamic case 1: lead time before the transition [s]
  bool verified;             ///< dynamic: some torque passed the forward-dynamics check
  double dyn_error;          ///< dynamic: largest pose error (relative to dyn_tol) of the chosen torque [1]
  double mu_verified;        ///< dynamic: the largest friction sample m such that one torque passes at
                             ///< every sample from mu_min to m; -1 when none passes at mu_min [-]
  double tau_mu_verified;    ///< dynamic: that torque [N m]
  double fail_mu;            ///< dynamic, not verified (prescribed check): the first friction sample at
                             ///< which the chosen torque fails; -1 otherwise [-]
  double fail_error;         ///< its pose error at the interval's end relative to dyn_tol [1]
  int roll_sample;           ///< the first sample where a contact rolls there, -1 none
  wham_contact roll_contact; ///< that contact (valid when roll_sample >= 0)
} wham_traj_interval;

/// Outcome of Phase 2.
typedef enum wham_traj_outcome {
  WHAM_TRAJ_OK = 0,              ///< every step has a torque and every check passed
  WHAM_TRAJ_UNVERIFIED = 1,      ///< a trajectory exists but some check failed (see the counts)
  WHAM_TRAJ_NO_TRAJECTORY = 2    ///< the motion along the path could not be followed
} wham_traj_outcome;

/// "ok", "unverified", "no_trajectory".
const char *wham_traj_outcome_name(wham_traj_outcome o);

/// What Phase 2 did.
typedef struct wham_traj_report {
  wham_traj_outcome outcome;   ///< see the enum
  int n_samples;               ///< control steps
  int n_segments;              ///< segments
  int n_intervals;             ///< mode intervals
  double duration;             ///< total duration [s]
  int static_failures;         ///< quasi-static steps whose Check_Static failed at every torque tried
  int static_raised;           ///< quasi-static steps whose torque was raised to pass Check_Static
  int static_rescued;          ///< steps whose Check_Static failed at every torque of the intersection,
                               ///< made dynamic manipulation (case 3) and verified as such
  int v_limited;               ///< quasi-static steps whose margin was lowered for the velocity finger's limit
  int dyn_unverified;          ///< dynamic intervals with no passing torque
  int sim_steps;               ///< forward-dynamics steps (dynamics.h or the plant) spent verifying dynamic intervals
  bool assignment_fallback;    ///< the assigned fingers failed, the planner's were used
  int fail_edge;               ///< NO_TRAJECTORY: the edge that could not be followed, else -1
  char message[160];           ///< NO_TRAJECTORY: what failed
} wham_traj_report;

/// The generated trajectory (opaque; owns its samples).
typedef struct wham_traj wham_traj;

/// Phase 2 for a path of n >= 2 subgoals (path[0] the initial one, each
/// path[k + 1] a child of path[k] with its finger, direction and
/// edge_contacts). opt NULL: wham_traj_options_from_scene. s, path and opt
/// are read during the call; the trajectory keeps its own copies. On
/// WHAM_OK, *out holds the trajectory whatever the outcome (NULL for
/// NO_TRAJECTORY); the caller owns it and destroys it with
/// wham_traj_destroy. Returns WHAM_ERR_INVALID_ARG for bad input,
/// WHAM_ERR_NO_MEMORY (then *out is NULL and nothing stays allocated).
wham_status wham_traj_generate(const wham_scene *s, const wham_subgoal *path, int n,
                               const wham_traj_options *opt, wham_traj **out,
                               wham_traj_report *rep);

/// The same for the path a planner found (WHAM_ERR_INFEASIBLE when it
/// has none). The trajectory does not refer to the planner, which may be
/// destroyed at once.
wham_status wham_traj_generate_from_planner(const wham_scene *s, const wham_planner *p,
                                            const wham_traj_options *opt, wham_traj **out,
                                            wham_traj_report *rep);

/// Free a trajectory; NULL is a no-op.
void wham_traj_destroy(wham_traj *tr);

/// Number of control steps (samples); 0 for NULL.
int wham_traj_sample_count(const wham_traj *tr);
/// Number of segments; 0 for NULL.
int wham_traj_segment_count(const wham_traj *tr);
/// Number of mode intervals (the timeline); 0 for NULL.
int wham_traj_interval_count(const wham_traj *tr);
/// Sample i, or NULL out of range; owned by the trajectory, valid until
/// wham_traj_destroy.
const wham_traj_sample *wham_traj_sample_at(const wham_traj *tr, int i);
/// Segment i, or NULL out of range; owned by the trajectory, valid until
/// wham_traj_destroy.
const wham_traj_segment *wham_traj_segment_at(const wham_traj *tr, int i);
/// Mode interval i, or NULL out of range; owned by the trajectory, valid
/// until wham_traj_destroy.
const wham_traj_interval *wham_traj_interval_at(const wham_traj *tr, int i);
/// Total duration [s].
double wham_traj_duration(const wham_traj *tr);
/// The options it was generated with.
wham_traj_options wham_traj_options_of(const wham_traj *tr);

/// Check_Caging: the object rests on exactly one palm contact, an object
/// vertex (the pivot), and gravity's moment about the pivot,
/// (c - r) x (0, -m g), is nonzero with the sign of the planned rotation
/// phi_dot (the centre of gravity has crossed the vertical through the
/// pivot, which is the pivot's contact normal on a horizontal palm). c[n].
bool wham_traj_caging_check(const wham_scene *s, const wham_config *q, const wham_contact *c,
                            int n, double phi_dot);

/// The direction in which the torque finger pushes, judged from a torque
/// range: +1 when its midpoint is >= 0, else -1 (0 is not returned; +1
/// for an empty range). The paper's torque finger pushes with positive
/// torque; the rules below mirror its convention for one that pushes with
/// negative torque.
int wham_traj_push_sign(wham_torque_range r);

/// tau_static of range r [N m]: the weakest push plus the margin, i.e.
/// tau_min + tau_margin for push sign +1 (the paper's rule) and
/// tau_max - tau_margin for push sign -1, clipped to r; 0 for an empty range.
/// tau_caging is likewise applied with the push sign of the segment's last
/// nonempty intersection.
double wham_traj_tau_static(wham_torque_range r, double tau_margin);

/// Input of the mode assignment at one step.
typedef struct wham_traj_step_ranges {
  int edge;                        ///< path edge of the step
  int segment;                     ///< segment of the step
  wham_torque_range intersection;  ///< eq. (8) at the step
  bool caging_possible;            ///< Check_Caging at the step
} wham_traj_step_ranges;

/// The mode of each of n steps from their ranges (the rules in the file
/// comment): caging sticky from its first step to the segment's end,
/// quasi-static where the intersection is nonempty, dynamic case 2 over
/// each run of empty steps, dynamic case 1 over lead_steps steps before an
/// edge change whose ranges do not intersect. mode[n]; the dynamic
/// intervals go to iv[max_iv] (first, last, dyn_case set), their number to
/// *n_iv (WHAM_ERR_LIMIT when more than max_iv).
wham_status wham_traj_assign_modes(const wham_traj_step_ranges *in, int n, int lead_steps,
                                   wham_traj_mode *mode, wham_traj_interval *iv, int max_iv,
                                   int *n_iv);

/// The degree of constraint of the object (see the file comment) with
/// finger f velocity-controlled, for contacts c[n] at q; -1 on error.
int wham_traj_constraint_degree(const wham_scene *s, const wham_config *q, const wham_contact *c,
                                int n, int f);

/// Controller output.
typedef struct wham_traj_command {
  double tau[2];        ///< joint torques [WHAM_LEFT], [WHAM_RIGHT] [N m]
  int sample;           ///< sample used
  int vel_finger;       ///< the velocity-controlled finger
  double theta_ref;     ///< its reference angle [rad]
  double theta_dot_ref; ///< its reference velocity [rad/s]
  wham_traj_mode mode;  ///< mode of the sample
} wham_traj_command;

/// The controller (item 4): at time t [s] (the sample floor(t / dt + 1e-9),
/// the last one after the end) with joint angles theta and velocities
/// theta_dot of the plant, the velocity finger gets PD tracking of
/// theta_V(t) plus (options.feedforward) its feed-forward torque and the
/// torque finger the planned open-loop torque; both are clipped to the
/// fingers' torque limits.
wham_status wham_traj_control(const wham_traj *tr, const wham_scene *s, double t,
                              const double theta[2], const double theta_dot[2],
                              wham_traj_command *out);

/// How an execution in the plant went.
typedef struct wham_traj_exec_report {
  bool reached;            ///< the object's final pose is within the scene's goal tolerance
  bool plant_failed;       ///< a plant step failed (then the run stopped there)
  wham_status plant_status;///< the failing step's status (WHAM_OK when none failed)
  double fail_time;        ///< time of the failing step [s]
  wham_sim_report fail_report; ///< the plant's report of the failing step
  wham_config final;       ///< configuration at the end [m, m, rad, rad, rad]
  double goal_error[3];    ///< |x - x_goal|, |y - y_goal| [m], |phi - phi_goal| [rad] at the end
  double max_dev[3];       ///< largest deviation from the planned configuration while the
                           ///< trajectory runs: x, y [m], phi [rad]
  int first_off;           ///< first sample where the deviation exceeds the goal tolerance, -1 none
  int first_off_segment;   ///< its segment, -1 none
  wham_traj_mode first_off_mode; ///< its mode
  int steps;               ///< plant steps taken
} wham_traj_exec_report;

/// Called by wham_traj_execute before every plant step with trace_user, the
/// plant's state, the sample in use and the torques sent [N m]; the
/// pointers are valid during the call only.
typedef void (*wham_traj_trace_fn)(void *user, const wham_sim_state *state,
                                   const wham_traj_sample *sample, const double tau[2]);

/// Execute the trajectory in the plant (sim.h) from the scene's initial
/// state: at every plant step (sim_opt->dt, or the scene's plant.dt when
/// sim_opt is NULL) the controller's torques (wham_traj_control), then
/// hold_time [s] >= 0 more with the last sample's commands; compare the
/// final pose with the goal. trace (optional) is called before every step.
/// Returns WHAM_OK when the run was made (a failed plant step is reported
/// in rep->plant_failed), WHAM_ERR_INVALID_ARG for bad input,
/// WHAM_ERR_NO_MEMORY when the plant could not be created.
wham_status wham_traj_execute(const wham_traj *tr, const wham_scene *s,
                              const wham_sim_options *sim_opt, double hold_time,
                              wham_traj_trace_fn trace, void *trace_user,
                              wham_traj_exec_report *rep);

#ifdef __cplusplus
}
#endif
#endif
