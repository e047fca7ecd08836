/// @file plan.h
/// Phase 1 (Sec. III-A): the randomized subgoal network.
///
/// A four-contact subgoal X and a five-contact subgoal Y are configurations
/// of the object and both joints with that many contacts. MAIN_RANDOM_SEARCH
/// picks a Y at random (the initial configuration counts as one), four of its
/// contacts and a velocity-controlled finger with a direction that no earlier
/// child of that Y used, and NEW_SUBGOAL moves: the velocity finger turns
/// step by step, eq. (4) gives the velocity of the object and of the
/// torque-controlled finger, each step is projected back onto the four
/// contact constraints by Newton's method, and quasi-static feasibility at
/// mu* (a nonempty applicable torque range) or caging is checked. The motion
/// stops on an event, located by bisection on the velocity finger's angle:
/// a contact reaching the end of its edge (X_through: the contact changes
/// type, a new X subgoal is recorded and the motion goes on with the new
/// contact set), a fifth contact (Y_new, the motion ends), a contact that
/// would turn tensile, a joint limit, a singular configuration, penetration
/// or the goal.
///
/// Caging (Sec. III-B.3) is modelled simply: when the quasi-static torque
/// range is empty but the object has a single palm contact, an object
/// vertex (the pivot), and gravity's moment about the pivot turns the object
/// the way the four-contact kinematics is turning it, the motion goes on
/// (the object falls the planned way about the pivot, the fingers follow
/// with the same contact set) and the edge is marked caging.
///
/// The search runs in two passes. The first is the paper's. When it has
/// tried every choice at every Y without reaching the goal, a second pass
/// opens again the choices whose first stretch stopped singular at its very
/// start and lets every stretch from then on begin with degenerate_start:
/// where the velocity finger acts on no contact to first order (the link's
/// corner at the joint on an object edge flush with the link), the motion is
/// of second order in its angle, not blocked. A search that reaches the goal
/// in the first pass has the paper's network bit for bit (the shipped scenes
/// do, for every seed the tests sweep).
///
/// Everything is deterministic: the one generator is seeded from the
/// options, and no decision depends on time or on memory addresses.
#ifndef WHAM_PLAN_H
#define WHAM_PLAN_H

#include <stdbool.h>
#include <stdint.h>

#include "wham/contact.h"
#include "wham/scene.h"
#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Contacts of a subgoal: 4 (X) or 5 (Y).
#define WHAM_PLAN_MAX_CONTACTS 5

/// Kind of subgoal.
typedef enum wham_subgoal_kind {
  WHAM_SUBGOAL_X = 4, ///< four contacts (X_start, X_through, or the goal reached mid-motion)
  WHAM_SUBGOAL_Y = 5  ///< five contacts (Y_new), or the initial configuration
} wham_subgoal_kind;

/// How the motion along an edge is sustained.
typedef enum wham_edge_mode {
  WHAM_EDGE_NONE = 0,        ///< no edge (the initial subgoal)
  WHAM_EDGE_QUASI_STATIC = 1,///< a nonempty torque range at mu* all along
  WHAM_EDGE_CAGING = 2       ///< caging for part of the way (Sec. III-B.3)
} wham_edge_mode;

/// What ended one stretch of motion with a fixed contact set.
typedef enum wham_motion_event {
  WHAM_EVENT_NONE = 0,       ///< no event (the travel limit was reached)
  WHAM_EVENT_X_THROUGH,      ///< a contact reached the end of its edge
  WHAM_EVENT_Y_NEW,          ///< a fifth contact appeared
  WHAM_EVENT_INFEASIBLE,     ///< no compressive equilibrium at mu* and no caging
  WHAM_EVENT_JOINT_LIMIT,    ///< a joint reached a limit
  WHAM_EVENT_SINGULAR,       ///< eq. (4) singular, or the projection failed
  WHAM_EVENT_PENETRATION,    ///< a body not in the contact set penetrates the object
  WHAM_EVENT_GOAL,           ///< the object pose entered the goal tolerance
  WHAM_EVENT_NO_SUCCESSOR    ///< at an X_through no contact continues the motion
} wham_motion_event;

/// Name of an event ("x_through", "y_new", ...).
const char *wham_motion_event_name(wham_motion_event e);

/// Planner settings.
typedef struct wham_plan_options {
  uint64_t seed;          ///< random seed; default 1
  int max_iterations;     ///< MAIN_RANDOM_SEARCH iterations; default 500
  int max_subgoals;       ///< network capacity; default 5000
  double mu;              ///< nominal friction mu* of Phase 1; default 0
  double f_min;           ///< smallest compressive normal force [N], > 0; default 0.001
  double step;            ///< velocity-finger step [rad]; default 0.005
  double angle_tol;       ///< bisection tolerance on the velocity finger's angle [rad]; default 1e-10
  double gap_tol;         ///< Newton projection tolerance on every gap [m]; default 1e-12
  double rcond_min;       ///< eq. (4) counts as singular below this reciprocal condition; default 1e-7
  double max_travel;      ///< most a velocity finger turns in one NEW_SUBGOAL [rad]; default 2 pi
  bool caging;            ///< allow caging where quasi-static equilibrium fails; default true
  double goal_share;      ///< the search ends where wham_plan_goal_distance <= goal_share, in (0, 1];
                          ///< default 1 (scene: planner.goal_share)
  double v_torque_share;  ///< quasi-static feasibility also asks that the velocity-controlled finger's
                          ///< own equilibrium torque stay within this share of its torque_limit for
                          ///< some torque of T(mu*) (the paper's velocity finger is ideal; a real one
                          ///< saturates); 0 turns the test off [1]; default 0 (the paper's ideal finger)
  double degenerate_start;///< a stretch that starts where the velocity finger acts on no contact to first
                          ///< order (eq. (4) gives zero rates for every other coordinate, so the statics
                          ///< find no sliding direction: e.g. the link's corner at the joint on an object
                          ///< edge flush with the link) first turns the finger by this much with everything
                          ///< else held and projects, and goes on from there when that point is clean, else
                          ///< it stops as singular [rad]. wham_plan_move applies it always; the planner only
                          ///< in its second pass (wham_planner_run), once the paper's search has tried every
                          ///< choice. 0 turns it off; default 1e-4
  void (*progress)(void *user, int iteration, int subgoals); ///< called after every iteration (optional)
  void *progress_user;    ///< passed to progress
} wham_plan_options;

/// Defaults (the comments above).
wham_plan_options wham_plan_options_default(void);
/// Defaults with the scene's seed, iteration limit, mu* and f_min.
wham_plan_options wham_plan_options_from_scene(const wham_scene *s);

/// One subgoal of the network and the edge that produced it.
typedef struct wham_subgoal {
  int id;                    ///< index in the network; 0 is the initial configuration
  wham_subgoal_kind kind;    ///< X or Y
  wham_config q;             ///< configuration (object centroid pose, joint angles)
  int n_contacts;            ///< 4 or 5
  wham_contact contacts[WHAM_PLAN_MAX_CONTACTS]; ///< the contact set at q
  int parent;                ///< parent subgoal, -1 for the initial one
  int finger;                ///< velocity-controlled finger of the edge (WHAM_LEFT / WHAM_RIGHT), -1 for none
  int direction;             ///< +1 counter-clockwise, -1 clockwise, 0 for none
  wham_edge_mode mode;       ///< how the edge from the parent is sustained
  int edge_contacts[4];      ///< which of the parent's contacts the edge kept (indices into parent->contacts)
  double travel;             ///< how far the velocity finger turned along the edge [rad]
  wham_motion_event event;   ///< what produced this subgoal (X_THROUGH, Y_NEW or GOAL; NONE for the initial)
  bool at_goal;              ///< the object pose is within the goal tolerance (its goal_share of it)
} wham_subgoal;

/// What a planning run found.
typedef enum wham_plan_outcome {
  WHAM_PLAN_FOUND = 0,           ///< a path reaches the goal
  WHAM_PLAN_ITERATION_LIMIT = 1, ///< max_iterations used up without reaching the goal
  WHAM_PLAN_EXHAUSTED = 2,       ///< every choice at every Y was tried
  WHAM_PLAN_CAPACITY = 3         ///< the network reached max_subgoals
} wham_plan_outcome;

/// Name of an outcome ("found", "iteration_limit", ...).
const char *wham_plan_outcome_name(wham_plan_outcome o);

/// Statistics of a run.
typedef struct wham_plan_report {
  wham_plan_outcome outcome; ///< what was found
  int iterations;            ///< MAIN_RANDOM_SEARCH iterations run
  int subgoals;              ///< subgoals in the network (the initial one included)
  int x_subgoals;            ///< of which X
  int y_subgoals;            ///< of which Y
  int path_length;           ///< subgoals on the path, both ends included; 0 when none
  int motions;               ///< motion stretches integrated
  long long steps;           ///< integration steps taken, bisection included
  int events[WHAM_EVENT_NO_SUCCESSOR + 1]; ///< how many stretches each event ended
  int retried;               ///< choices the second pass opened again (0: it did not run, or had none)
  /// The stretch of motion whose end came closest to the goal, in units of
  /// the goal tolerance (the largest of |dx|/tol_x, |dy|/tol_y, |dphi|/tol_phi;
  /// <= 1 within the tolerance): where it ended, what ended it, and the
  /// subgoal, finger and direction it started from. Tells the user how far
  /// a failed search got and why it stopped there. closest_from is -1 when
  /// no stretch was integrated.
  double closest_distance;
  wham_config closest_q;          ///< where that stretch ended
  wham_motion_event closest_event;///< what ended it
  int closest_from;               ///< the subgoal it left from (the last X_through of its chain, or the Y)
  int closest_finger;             ///< its velocity finger
  int closest_direction;          ///< its direction (+1 / -1)
} wham_plan_report;

/// Distance of the object pose at q from the scene's goal in units of the
/// goal tolerance: max(|dx|/tol_x, |dy|/tol_y, |dphi|/tol_phi), dphi wrapped;
/// <= 1 exactly when wham_plan_at_goal holds.
double wham_plan_goal_distance(const wham_scene *s, const wham_config *q);

/// The planner: a scene, its options, the network and the generator.
typedef struct wham_planner wham_planner;

/// Make a planner for scene s (copied, as are the options); the caller owns
/// it and frees it with wham_planner_destroy. The initial configuration must have
/// four or five contacts (WHAM_ERR_INVALID_SCENE otherwise). NULL options
/// mean wham_plan_options_from_scene. *out is NULL on failure.
wham_status wham_planner_create(const wham_scene *s, const wham_plan_options *opt,
                                wham_planner **out);
/// Free a planner; NULL does nothing.
void wham_planner_destroy(wham_planner *p);

/// Run MAIN_RANDOM_SEARCH until the goal is reached or a limit (fresh
/// network, generator reseeded). Fills *rep. What was found is
/// rep->outcome; the status is WHAM_OK unless the call failed
/// (WHAM_ERR_NO_MEMORY when the network could not grow).
wham_status wham_planner_run(wham_planner *p, wham_plan_report *rep);

/// Run one MAIN_RANDOM_SEARCH iteration on the current network. *reached
/// (optional) says whether the goal was reached.
wham_status wham_planner_iterate(wham_planner *p, bool *reached);

/// Number of subgoals in the network.
int wham_planner_subgoal_count(const wham_planner *p);
/// Subgoal i, or NULL; valid until the next call that changes the network.
const wham_subgoal *wham_planner_subgoal(const wham_planner *p, int i);
/// The path from the initial subgoal to the goal as subgoal ids, and its
/// length in *n (0 when no path); valid until the network changes.
const int *wham_planner_path(const wham_planner *p, int *n);
/// The statistics so far.
wham_plan_report wham_planner_report(const wham_planner *p);

/// A stretch of motion with a fixed four-contact set, as NEW_SUBGOAL takes it.
typedef struct wham_motion {
  wham_motion_event event;   ///< what stopped it
  wham_config q;             ///< where it stopped (the event located to angle_tol)
  double travel;             ///< how far the velocity finger turned [rad], >= 0
  bool caging;               ///< caging was needed somewhere along it
  int steps;                 ///< integration and bisection steps
  int n_contacts;            ///< contact set at q after the event: the new four at
                             ///< X_THROUGH, five at Y_NEW, else the four kept
  wham_contact contacts[WHAM_PLAN_MAX_CONTACTS]; ///< that contact set
  int changed;               ///< X_THROUGH: which of the four was replaced; Y_NEW: 4 (the new one's index); else -1
} wham_motion;

/// Move from q0 (four contacts c, gaps within opt->gap_tol after a first
/// projection) with `finger` velocity-controlled turning in `direction`
/// (+1 / -1) until an event or until the finger has turned `max_travel`.
/// The goal event is tested only when check_goal is true.
wham_status wham_plan_move(const wham_scene *s, const wham_plan_options *opt,
                           const wham_config *q0, const wham_contact c[4],
                           int finger, int direction, double max_travel, bool check_goal,
                           wham_motion *out);

/// Quasi-static feasibility at q with four contacts c and finger f velocity
/// controlled turning in direction dir, through the statics module: eq. (4)
/// solved for the object and joint velocities per unit joint speed (into
/// xdot[3], thdot[2] when not NULL), the sliding directions from eq. (2),
/// then the applicable torque range of eq. (7) at friction mu for every
/// contact (into range[2] when not NULL: tau_min, tau_max [N m], within the
/// torque limit; 0, 0 when empty). *feasible says whether it is nonempty.
/// f_min > 0 [N]. WHAM_ERR_SINGULAR when eq. (4) is singular (rcond below
/// rcond_min); other statics failures are passed on.
wham_status wham_plan_quasi_static(const wham_scene *s, const wham_config *q,
                                   const wham_contact c[4], int f, int dir, double mu,
                                   double f_min, double rcond_min,
                                   double xdot[3], double thdot[2], double range[2],
                                   bool *feasible);

/// Whether the object pose at q is within the scene's goal tolerance (angle wrapped).
bool wham_plan_at_goal(const wham_scene *s, const wham_config *q);

#ifdef __cplusplus
}
#endif
#endif
