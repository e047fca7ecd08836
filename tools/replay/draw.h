/// @file draw.h
/// The pictures of a run (DESIGN.md, "Pictures"; the paper's Figs. 1, 6, 7
/// and 8), drawn with cairo from plain C structs, independent of LCM.
///
/// The caller fills a wham_draw_run with what it knows (the scene, the
/// subgoal network, the trajectory samples, the executed states); every
/// pointer may be NULL with its count 0. Each function writes one file (PNG,
/// or PDF / SVG when the path ends so: wham_draw_format_of) and returns a
/// wham_status: WHAM_ERR_INVALID_ARG for a NULL run, options or
/// path, WHAM_ERR_IO when the file cannot be written, WHAM_ERR_NO_MEMORY
/// when cairo cannot make a surface. Missing data is not an error: the
/// picture then says "no data" where the data would be.
///
/// Pictures: world frame x to the right and y up, lengths in metres, angles
/// in radians, times in seconds, torques in N m. One colour per mode
/// (wham_draw_mode_color) in every picture.
#ifndef WHAM_DRAW_H
#define WHAM_DRAW_H

#include <stdbool.h>

#include "wham/contact.h"
#include "wham/geom.h"
#include "wham/scene.h"
#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Manipulation modes of Phase 2 (Sec. III-B), as the samples carry them.
typedef enum wham_draw_mode {
  WHAM_DRAW_QUASI_STATIC = 0, ///< quasi-static manipulation
  WHAM_DRAW_DYNAMIC = 1,      ///< dynamic manipulation
  WHAM_DRAW_CAGING = 2        ///< caging manipulation
} wham_draw_mode;

/// Number of modes (the valid values of wham_draw_mode).
#define WHAM_DRAW_N_MODES 3

/// Largest number of contacts one subgoal carries.
#define WHAM_DRAW_MAX_CONTACTS 8

/// A colour, each channel in [0, 1].
typedef struct wham_draw_rgb {
  double r; ///< red [0, 1]
  double g; ///< green [0, 1]
  double b; ///< blue [0, 1]
} wham_draw_rgb;

/// The colour of a mode, the same in every picture; grey for an unknown mode.
wham_draw_rgb wham_draw_mode_color(int mode);
/// The name of a mode: "quasi-static", "dynamic", "caging"; "unknown" otherwise.
const char *wham_draw_mode_name(int mode);

/// Fill colours of the bodies (what a test looks for in the pixels).
typedef enum wham_draw_body_color {
  WHAM_DRAW_COLOR_BACKGROUND = 0, ///< white page
  WHAM_DRAW_COLOR_PALM = 1,       ///< palm polygons
  WHAM_DRAW_COLOR_LINK = 2,       ///< finger links
  WHAM_DRAW_COLOR_OBJECT = 3      ///< the object
} wham_draw_body_color;

/// The fill colour of a kind of body.
wham_draw_rgb wham_draw_body_rgb(wham_draw_body_color which);

/// One contact as drawn: a dot at the point and a bold short line along the
/// normal (which points into the object).
typedef struct wham_draw_contact {
  wham_vec2 point;  ///< world frame [m]
  wham_vec2 normal; ///< unit normal into the object
  wham_body body;   ///< palm, left or right
} wham_draw_contact;

/// Edge from a subgoal's parent to the subgoal: how it is reached.
typedef enum wham_draw_edge {
  WHAM_DRAW_EDGE_QUASI_STATIC = 0, ///< by quasi-static manipulation
  WHAM_DRAW_EDGE_CAGING = 1        ///< by caging manipulation
} wham_draw_edge;

/// One node of the subgoal network (Sec. III-A).
typedef struct wham_draw_subgoal {
  int id;             ///< identifier, unique in the network
  int parent;         ///< id of the parent, -1 for a root (X_init)
  char kind;          ///< 'X' (four contacts) or 'Y' (five contacts)
  int edge;           ///< wham_draw_edge of the edge from the parent
  bool on_path;       ///< the node lies on the path from X_init to X_goal
  wham_config q;      ///< configuration [m, m, rad, rad, rad]
  int n_contacts;     ///< 0..WHAM_DRAW_MAX_CONTACTS
  wham_draw_contact contacts[WHAM_DRAW_MAX_CONTACTS]; ///< the subgoal's contacts
  int velocity_finger; ///< WHAM_LEFT or WHAM_RIGHT moved from here, -1 for none
  int direction;      ///< rotation of that finger: +1 counter-clockwise, -1 clockwise, 0 none
} wham_draw_subgoal;

/// One sample of the Phase 2 trajectory. Ranges are [lo, hi] in N m, NaN
/// (both ends) where the range is empty; an unbounded end is -INFINITY or
/// +INFINITY (its curve is then not drawn, the hatch runs to the plot's edge).
typedef struct wham_draw_sample {
  double t;             ///< time [s]
  double theta_v;       ///< planned angle of the velocity-controlled finger [rad]
  double tau_t;         ///< planned torque of the torque-controlled finger [N m]
  int mode;             ///< wham_draw_mode
  double t_mu_min[2];   ///< applicable range T(mu_min) [N m]
  double t_mu_max[2];   ///< applicable range T(mu_max) [N m]
  double t_both[2];     ///< their intersection T(mu~), eq. (8) [N m]
} wham_draw_sample;

/// One executed state of the plant.
typedef struct wham_draw_state {
  double t;             ///< time [s]
  wham_config q;        ///< configuration [m, m, rad, rad, rad]
  int n_contacts;       ///< number of entries in contacts (0 when not known)
  const wham_draw_contact *contacts; ///< contacts at this state; may be NULL when n_contacts is 0
} wham_draw_state;

/// Everything a run's pictures are drawn from. Pointers may be NULL with
/// their count 0; the structs are only read.
typedef struct wham_draw_run {
  const wham_scene *scene;           ///< the scene; NULL draws "no data" in the body pictures
  const wham_config *goal;           ///< goal configuration with joint angles; NULL: the last
                                     ///< subgoal on the path, else the last state, else the
                                     ///< scene's goal pose of the object alone
  const wham_draw_subgoal *subgoals; ///< the subgoal network
  int n_subgoals;                    ///< entries in subgoals
  const wham_draw_sample *samples;   ///< trajectory samples, increasing t
  int n_samples;                     ///< entries in samples
  const wham_draw_state *states;     ///< executed states, increasing t
  int n_states;                      ///< entries in states
  int velocity_finger;               ///< WHAM_LEFT or WHAM_RIGHT, the velocity-controlled finger
                                     ///< of Phase 2 (the other is torque-controlled); -1 unknown
  double tau_limit;                  ///< actuator limit [N m]; <= 0 or NaN: from the scene's
                                     ///< torque-controlled finger, none drawn when unknown
} wham_draw_run;

/// File formats. Every picture function writes the format its path's
/// extension names (".png", ".pdf", ".svg", case-insensitive); another
/// extension gets the picture's usual one (PNG; SVG for the network).
typedef enum wham_draw_format {
  WHAM_DRAW_PNG = 0, ///< raster image, sizes in px
  WHAM_DRAW_PDF = 1, ///< vector, sizes in pt
  WHAM_DRAW_SVG = 2  ///< vector, sizes in pt
} wham_draw_format;

/// The format a path's extension names, or `fallback`.
wham_draw_format wham_draw_format_of(const char *path, wham_draw_format fallback);

/// A run with nothing in it (every pointer NULL, velocity_finger -1).
wham_draw_run wham_draw_run_empty(void);

/// Sizes of the pictures, in px for PNG (in pt for a PDF or SVG path); the
/// network picture is sized from the network (wham_draw_network_size).
typedef struct wham_draw_options {
  int width;            ///< scene.png, torque.png, angle.png width [px]; default 1200
  int height;           ///< torque.png, angle.png height [px]; default 800 (scene.png: 3/4 of it)
  int panel;            ///< side of one subgoal panel in subgoals.png [px]; default 280
  int columns;          ///< panels per row in subgoals.png and motion.png; default 6
  int frame_width;      ///< one motion frame [px]; default 640
  int frame_height;     ///< [px]; default 480
  double frame_interval; ///< time between motion frames [s]; default 0.1
  int max_frames;       ///< at most this many frames are written; default 1000
  int sheet_cell;       ///< width of one thumbnail in motion.png [px]; default 300
  int sheet_max;        ///< at most this many thumbnails in motion.png (evenly chosen); default 60
  double margin;        ///< margin around the bodies, fraction of their extent; default 0.08
  const char *title;    ///< title prefix; NULL or "": the scene's name
} wham_draw_options;

/// The defaults above.
wham_draw_options wham_draw_options_default(void);

/// A world-to-image transform: u = u0 + scale x, v = v0 - scale y (y up).
typedef struct wham_draw_view {
  double scale; ///< pixels per metre [px/m]
  double u0;    ///< image column of the world origin [px]
  double v0;    ///< image row of the world origin [px]
} wham_draw_view;

/// The transform that fits the world box [xmin, xmax] x [ymin, ymax] [m],
/// grown by `margin` of its larger side on every side, centred into the
/// image rectangle at (left, top) of size w x h [px], with equal scale on
/// both axes. A degenerate or non-finite box gets a 0.1 m square about its
/// centre (or the origin).
wham_draw_view wham_draw_view_fit(double xmin, double ymin, double xmax, double ymax,
                                  double left, double top, double w, double h, double margin);

/// Map a world point [m] into the image [px].
wham_vec2 wham_draw_view_apply(wham_draw_view v, wham_vec2 p);

/// The configurations scene.png shows: q[0] initial, q[1] goal (*has_goal
/// false when only the object's goal pose is known, then q[1] holds it with
/// the initial joint angles). WHAM_ERR_INVALID_ARG without a scene.
wham_status wham_draw_scene_configs(const wham_draw_run *run, wham_config q[2], bool *has_goal);

/// The views of the two panels of scene.png (initial left, goal right), in
/// the image of wham_draw_scene_size. WHAM_ERR_INVALID_ARG without a scene.
wham_status wham_draw_scene_views(const wham_draw_run *run, const wham_draw_options *opt,
                                  wham_draw_view views[2]);

/// Pixel size of scene.png for these options.
void wham_draw_scene_size(const wham_draw_options *opt, int *width, int *height);

/// scene.png: palm, fingers and object at the initial (left) and the goal
/// configuration (right), each with the other drawn as a ghost outline; scale
/// bar in cm; title (Fig. 1).
wham_status wham_draw_scene(const wham_draw_run *run, const wham_draw_options *opt, const char *path);

/// The subgoals on the path, in path order (by depth in the network; ties by
/// array order). Writes at most max indices into subgoals into out and
/// returns how many there are.
int wham_draw_path_order(const wham_draw_run *run, int *out, int max);

/// Pixel size of subgoals.png for these options and this run.
void wham_draw_subgoals_size(const wham_draw_run *run, const wham_draw_options *opt, int *width,
                             int *height);

/// subgoals.png: one small panel per subgoal on the path, numbered #1..#N,
/// with contacts as dots, contact normals as bold short lines, and an arrow
/// at the velocity finger's joint for its rotation direction (Fig. 6).
wham_status wham_draw_subgoals(const wham_draw_run *run, const wham_draw_options *opt,
                               const char *path);

/// network.svg: the whole subgoal network as a tree by depth; X nodes round,
/// Y nodes square, the path in bold, quasi-static and caging edges in the
/// modes' colours, caging dashed. Drawn with cairo's SVG surface (a ".png"
/// or ".pdf" path gets that format instead). PNG output is byte-identical
/// for the same run; SVG output too, except for the "surfaceN" ids that
/// cairo numbers from a process-wide counter.
wham_status wham_draw_network(const wham_draw_run *run, const wham_draw_options *opt,
                              const char *path);

/// Size of the network picture [px for PNG, pt for SVG].
void wham_draw_network_size(const wham_draw_run *run, int *width, int *height);

/// torque.png: tau_T(t) (thick red), T(mu_min) broken and T(mu_max) solid
/// (lo and hi), their intersection hatched, +-tau_limit dashed, mode bands
/// along the time axis, legend (Fig. 7a).
wham_status wham_draw_torque(const wham_draw_run *run, const wham_draw_options *opt,
                             const char *path);

/// angle.png: theta_V planned (samples) against executed (states), with the
/// same mode bands (Fig. 7b).
wham_status wham_draw_angle(const wham_draw_run *run, const wham_draw_options *opt,
                            const char *path);

/// The times of the motion frames: from the first state's time every
/// opt->frame_interval up to the last state's, at most max of them (and at
/// most opt->max_frames). Returns how many there are (0 without states).
int wham_draw_frame_times(const wham_draw_run *run, const wham_draw_options *opt, double *out,
                          int max);

/// frames/: writes dir/frame_000.png, frame_001.png, ... (one per frame
/// time, the latest state at or before it), and the number written into
/// *count (optional). The directory must exist. Without states nothing is
/// written and *count is 0.
wham_status wham_draw_frames(const wham_draw_run *run, const wham_draw_options *opt,
                             const char *dir, int *count);

/// Pixel size of motion.png for these options and this run.
void wham_draw_motion_size(const wham_draw_run *run, const wham_draw_options *opt, int *width,
                           int *height);

/// motion.png: a contact sheet of the motion frames with the time written on
/// each (Fig. 8); "no data" without states.
wham_status wham_draw_motion(const wham_draw_run *run, const wham_draw_options *opt,
                             const char *path);

/// Which files wham_draw_all wrote.
typedef struct wham_draw_report {
  int frames;            ///< frames written into DIR/frames
  wham_status first_error; ///< the first failure (WHAM_OK when every picture was written)
  char failed[64];       ///< the name of the picture that failed first ("" when none)
} wham_draw_report;

/// All the pictures into dir (created if missing): scene.png, subgoals.png,
/// network.svg, network.png, torque.png, angle.png, frames/ and motion.png. Carries on
/// after a failing picture and returns the first failure.
wham_status wham_draw_all(const wham_draw_run *run, const wham_draw_options *opt, const char *dir,
                          wham_draw_report *rep);

#ifdef __cplusplus
}
#endif
#endif
