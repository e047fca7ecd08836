/// @file scene.h
/// The whole problem in one plain struct: hand, object, friction bounds,
/// start, goal and the parameters of each phase, loaded from a YAML scene
/// file (the format of DESIGN.md, "Scene files") and validated.
///
/// Internally the object polygon is stored about its centroid and every
/// object pose (start, goal, wham_config) is the pose of the centroid; the
/// offset of the file's polygon frame is kept in `object.frame_offset` so
/// that tools can convert back (wham_scene_pose_from_frame,
/// wham_scene_pose_to_frame).
#ifndef WHAM_SCENE_H
#define WHAM_SCENE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "wham/geom.h"
#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Largest number of palm polygons.
#define WHAM_MAX_PALM 8

/// Index of a finger: left is 0, right is 1 (theta[0] and theta[1]).
enum {
  WHAM_LEFT = 0, ///< the left finger
  WHAM_RIGHT = 1 ///< the right finger
};

/// One one-joint finger.
typedef struct wham_finger {
  bool present;          ///< false when the scene has no such finger
  wham_vec2 joint;       ///< joint axis in the world frame [m]
  wham_polygon link;     ///< convex CCW polygon in the link frame (joint at the origin, x along the link) [m]
  double mass;           ///< [kg], > 0
  double inertia;        ///< about the joint [kg m^2]; from the polygon when the file omits it
  wham_vec2 com;         ///< centre of mass in the link frame [m] (the polygon's centroid)
  double angle;          ///< initial joint angle [rad]
  double limits[2];      ///< joint limits [rad], limits[0] < limits[1]
  double torque_limit;   ///< actuator limit |tau| <= torque_limit [N m], > 0
} wham_finger;

/// A configuration of the system: object centroid pose and joint angles.
typedef struct wham_config {
  double x;        ///< object centroid x [m]
  double y;        ///< object centroid y [m]
  double phi;      ///< object orientation [rad]
  double theta[2]; ///< joint angles, theta[WHAM_LEFT] and theta[WHAM_RIGHT] [rad]
} wham_config;

/// Everything a scene file says, with defaults filled in. A plain value
/// that owns no memory: copy it freely, there is nothing to free. The
/// modules that keep a scene (planner, plant, trajectory) keep a copy.
typedef struct wham_scene {
  char name[64];            ///< scene name (key `name`)
  char path[512];           ///< file it was loaded from ("" when built in code)
  double gravity;           ///< [m/s^2], default 9.81
  double tilt;              ///< support plane tilt from vertical [rad] (`tilt_deg`), default 0
  double g_eff;             ///< in-plane gravity gravity*cos(tilt) [m/s^2], along -y

  int n_palm;               ///< number of palm polygons, 0..WHAM_MAX_PALM
  wham_polygon palm[WHAM_MAX_PALM]; ///< fixed bodies, world frame, CCW convex

  wham_finger finger[2];    ///< [WHAM_LEFT], [WHAM_RIGHT]

  struct {
    wham_polygon polygon;   ///< about the centroid, object frame [m]
    wham_vec2 frame_offset; ///< centroid in the file's polygon frame [m]
    double mass;            ///< [kg], > 0
    double inertia;         ///< about the centroid [kg m^2]; from the polygon unless given
    wham_pose pose;         ///< initial centroid pose
  } object;                 ///< the object to manipulate (key `object`)

  struct {
    wham_pose pose;         ///< goal centroid pose
    double tolerance[3];    ///< |dx|, |dy| [m], |dphi| [rad]; default 0.01, 0.01, 0.05
  } goal;                   ///< where the object must end (key `goal`)

  struct {
    double mu_min;          ///< lower bound of the friction coefficient, >= 0
    double mu_max;          ///< upper bound, >= mu_min
    double nominal;         ///< mu* for Phase 1, in [mu_min, mu_max]; default mu_min
  } friction;               ///< the friction coefficient's bounds (key `friction`)

  struct {
    double f_min;           ///< smallest normal force that counts as compressive [N], default 0.001
  } statics;                ///< quasi-static model settings (key `statics`)

  struct {
    uint64_t seed;          ///< random seed, default 1
    int max_iterations;     ///< default 500
    double joint_speed;     ///< velocity-finger speed in Phase 1 [rad/s], default 0.5
    double goal_share;      ///< a plan ends where the object is within this share of the goal
                            ///< tolerance, in (0, 1]; default 1 (the whole tolerance); less
                            ///< leaves the executed run a margin
  } planner;                ///< Phase 1 settings (key `planner`)

  struct {
    double tau_margin;      ///< [N m], default 2.0
    double tau_caging;      ///< [N m], default 0.5
    double segment_time;    ///< [s], default 0.5
    double dt;              ///< control step [s], default 0.001
  } trajectory;             ///< Phase 2 settings (key `trajectory`)

  struct {
    double dt;              ///< simulation step [s], default 0.001
    double kp;              ///< PD gain [N m/rad], default 60
    double kd;              ///< PD gain [N m s/rad], default 1.5
  } plant;                  ///< plant and controller settings (key `plant`)
} wham_scene;

/// Where and why loading failed. `line` is 1-based, 0 when no line applies.
typedef struct wham_error {
  char file[512];    ///< the file (or the name given to wham_scene_load_string); "" when none applies
  int line;          ///< 1-based line of the offending value, or of the mapping that lacks a key; 0 when none
  char message[256]; ///< what is wrong, naming the key path ("object.polygon: the polygon runs clockwise; ...")
} wham_error;

/// A scene with every optional value at its default (DESIGN.md, the
/// comments above) and no bodies: no palm polygon, no finger, a zero object.
/// A starting point for scenes built in code; the loader starts from it too.
wham_scene wham_scene_default(void);

/// Write "file:line: message" (or "file: message" when line is 0, or just the
/// message when file is empty) into buf of the given size, always
/// NUL-terminated. Returns the length the full text needs, like snprintf.
int wham_error_format(const wham_error *err, char *buf, size_t size);

/// Load and validate a scene file. On failure returns WHAM_ERR_IO,
/// WHAM_ERR_PARSE, WHAM_ERR_INVALID_SCENE or WHAM_ERR_NO_MEMORY (message
/// "out of memory"), fills *err (optional) and leaves *scene zeroed.
/// Nothing stays allocated after the call, whatever its outcome.
///
/// The file holds one YAML mapping (block or flow style) with exactly the
/// keys of DESIGN.md, "Scene files"; a key it does not know is an error, so
/// is a key given twice. Angles are in radians; `tilt_deg`, `angle_deg` and
/// `limits_deg` give the same values in degrees (`tilt`, `angle`, `limits`
/// in radians; never both). Required: name, palm (a list, empty only when
/// there is a finger), object {polygon, mass, pose}, goal {pose} and
/// friction {bounds}; in a finger: joint, link, mass, angle, limits and
/// torque_limit. Numbers are plain decimals (no quotes, no hex, no .nan or
/// .inf). Files larger than 1 MiB, nested deeper than 32 levels, with more
/// than 100000 values, with aliases or with more than one document are
/// refused (WHAM_ERR_PARSE).
///
/// The loader stores the object polygon about its centroid, turns the file's
/// frame poses (object.pose, goal.pose) into centroid poses, sets each
/// finger's com to the centroid of its link, computes the inertias the file
/// omits (object about its centroid, link about its joint, uniform laminas)
/// and g_eff = gravity cos(tilt). Then it runs wham_scene_validate, whose
/// messages name the file and line of the offending value. On success *err
/// is zeroed.
wham_status wham_scene_load(const char *path, wham_scene *scene, wham_error *err);

/// The same from a string in memory; `name` stands for the file in messages.
wham_status wham_scene_load_string(const char *text, size_t len, const char *name,
                                   wham_scene *scene, wham_error *err);

/// Validate a scene built in code (polygons, masses, limits, friction,
/// finiteness, no penetration at the initial configuration).
///
/// Checks: every polygon convex, counter-clockwise, finite, not degenerate;
/// the object polygon about its centroid; masses, inertias and torque limits
/// > 0; limits ordered with the initial angle inside; finger com at the link
/// centroid and finger inertia above mass |com|^2 (parallel axis theorem); g_eff = gravity cos(tilt), gravity >= 0, |tilt| <= pi/2;
/// 0 <= mu_min <= mu_max with nominal inside; tolerances, f_min, dt,
/// segment_time, joint_speed and max_iterations > 0; tau_margin, tau_caging,
/// kp, kd >= 0; at least one body; the object at its initial pose
/// penetrating no palm polygon and no link (at its initial angle) by more
/// than 1e-6 m. Messages name the key path; err->line is 0 and err->file is
/// scene->path. Returns WHAM_OK or WHAM_ERR_INVALID_SCENE (WHAM_ERR_INVALID_ARG
/// for a NULL scene).
wham_status wham_scene_validate(const wham_scene *scene, wham_error *err);

/// The initial configuration of the scene: the object centroid pose and the
/// joint angles (0 for an absent finger).
wham_config wham_scene_initial_config(const wham_scene *scene);

/// The centroid pose of an object whose file frame is at frame_pose:
/// position frame_pose applied to object.frame_offset, the same phi [m, rad].
wham_pose wham_scene_pose_from_frame(const wham_scene *scene, wham_pose frame_pose);
/// The inverse: the pose of the file's polygon frame for a centroid pose [m, rad].
wham_pose wham_scene_pose_to_frame(const wham_scene *scene, wham_pose centroid_pose);

/// Holding torques g_h of the fingers against gravity at joint angles theta:
/// g_h[i] = m_i g_eff (c_i - p_i).x, zero for an absent finger [N m].
void wham_scene_gravity_torques(const wham_scene *scene, const double theta[2], double g_h[2]);

/// Gravity wrench on the object g_O = (0, -m g_eff, 0) [N, N, N m].
void wham_scene_gravity_wrench(const wham_scene *scene, double g_O[3]);

#ifdef __cplusplus
}
#endif
#endif
