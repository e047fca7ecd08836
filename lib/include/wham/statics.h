/// @file statics.h
/// The quasi-static model of Sec. II and III-B.1 of the paper: forward
/// kinematics (eq. 4), sliding velocities and their directions (eq. 2),
/// equilibrium with Coulomb friction opposing the sliding (eqs. 3, 5, 6),
/// the applicable torque range T(mu) of the torque-controlled finger
/// (eq. 7), its intersection over the friction bounds (eq. 8), a robust
/// range for per-contact coefficients, the quasi-static torque with margin
/// and Condition 2 of a contact transition.
///
/// The module works on matrices only (a wham_statics_problem), so it needs
/// no geometry: the contact module supplies G_n, G_t (3 x n) and J_n, J_t
/// (n x 2) in the conventions of contact.h, and the scene supplies g_O and
/// g_h (wham_scene_gravity_wrench, wham_scene_gravity_torques).
///
/// Unknowns and equations. With V the velocity-controlled finger and T the
/// torque-controlled one, write for contact i the friction-corrected columns
///     w_i = G_n[:,i] - mu_i xi_i G_t[:,i]        (3 entries)
///     c_i = J_n[i,T] - mu_i xi_i J_t[i,T]
/// Then eq. (5) reads  sum_i w_i f_i = -g_O  and  tau_T = g_T + sum_i c_i f_i,
/// and eq. (6) is f_i >= f_min. The 4 x n matrix M with columns (w_i; c_i)
/// is the "equilibrium matrix" below.
#ifndef WHAM_STATICS_H
#define WHAM_STATICS_H

#include <stdbool.h>

#include "wham/contact.h"
#include "wham/scene.h"
#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Largest number of contacts of a statics problem.
#define WHAM_STATICS_MAX_CONTACTS 32

/// Largest number of contacts for which the robust range enumerates its
/// 2^n friction corners.
#define WHAM_STATICS_MAX_ROBUST 10

/// The matrices of one configuration. A plain value; fill it with
/// wham_statics_problem_init (which checks it), then set xi from
/// wham_statics_fk (or by hand) before asking for torque ranges.
typedef struct wham_statics_problem {
  int n;                                     ///< number of contacts, 1..WHAM_STATICS_MAX_CONTACTS
  double Gn[3 * WHAM_STATICS_MAX_CONTACTS];  ///< 3 x n row-major, Gn[r * n + i] [1, 1, m]
  double Gt[3 * WHAM_STATICS_MAX_CONTACTS];  ///< 3 x n row-major, Gt[r * n + i] [1, 1, m]
  double Jn[2 * WHAM_STATICS_MAX_CONTACTS];  ///< n x 2 row-major, Jn[i * 2 + f] [m]
  double Jt[2 * WHAM_STATICS_MAX_CONTACTS];  ///< n x 2 row-major, Jt[i * 2 + f] [m]
  double g_O[3];                             ///< gravity wrench on the object [N, N, N m]
  double g_h[2];                             ///< holding torques of the fingers against gravity [N m]
  int vel_finger;                            ///< WHAM_LEFT (0) or WHAM_RIGHT (1); the other finger is torque-controlled
  double tau_limit;                          ///< actuator limit of the torque finger, |tau_T| <= tau_limit [N m], > 0
  double f_min;                              ///< smallest compressive normal force (eq. 6) [N], > 0
  int xi[WHAM_STATICS_MAX_CONTACTS];         ///< sliding direction sgn(v_ti) of each contact: -1, 0 (rolling) or +1; 0 after init
} wham_statics_problem;

/// Fill *p from the contact matrices (layouts as in the fields) and check
/// it: n in range, every entry finite, vel_finger 0 or 1, tau_limit > 0,
/// f_min > 0. Returns WHAM_ERR_INVALID_ARG (and leaves *p zeroed) otherwise.
/// xi is set to 0 for every contact.
wham_status wham_statics_problem_init(wham_statics_problem *p, int n, const double *Gn,
                                      const double *Gt, const double *Jn, const double *Jt,
                                      const double g_O[3], const double g_h[2], int vel_finger,
                                      double tau_limit, double f_min);

/// The index of the torque-controlled finger of p (1 - vel_finger).
int wham_statics_torque_finger(const wham_statics_problem *p);

/// Numerical thresholds of the module.
typedef struct wham_statics_options {
  double rcond_min;      ///< a square matrix (eq. 4, or the 4 x 4 equilibrium matrix) with
                         ///< reciprocal condition estimate below this is singular [1]; default 1e-10
  double jnv_tol;        ///< J_nV counts as zero (not of full rank) when max_i |J_n[i,V]| <=
                         ///< jnv_tol * max |entry of [G_n^T -J_nT]| [1]; default 1e-12
  double slide_tol_abs;  ///< a contact with |v_ti| <= slide_tol_abs + slide_tol_rel * max_j |v_tj|
                         ///< is rolling (xi = 0) [m/s]; default 1e-12
  double slide_tol_rel;  ///< see slide_tol_abs [1]; default 1e-9
  double feas_tol;       ///< largest equilibrium residual and bound violation accepted from
                         ///< NLopt and by the compressive test of wham_statics_forces,
                         ///< relative to 1 + max(tau_limit, |g_O|, |g_T|) [1]; default 1e-9
  double nlopt_xtol_rel; ///< NLopt relative step tolerance [1]; default 1e-13
  int nlopt_maxeval;     ///< NLopt evaluation limit per solve; default 500
} wham_statics_options;

/// Defaults of the statics options.
wham_statics_options wham_statics_options_default(void);

/// Forward kinematics of a four-contact configuration.
typedef struct wham_statics_fk_result {
  double object_velocity[3];        ///< x_O' = (x', y', phi') [m/s, m/s, rad/s]
  double torque_finger_velocity;    ///< theta_T' [rad/s]
  double joint_velocity[2];         ///< theta' of both fingers (the velocity finger's is the input) [rad/s]
  double sliding_velocity[WHAM_STATICS_MAX_CONTACTS]; ///< v_t of eq. (2), object relative to body [m/s]
  int xi[WHAM_STATICS_MAX_CONTACTS];                  ///< sgn(v_ti), 0 inside the rolling band
  double rcond;                     ///< reciprocal condition estimate of [G_n^T -J_nT] [1]
} wham_statics_fk_result;

/// Eq. (4) for n = 4: solve [G_n^T  -J_nT] [x_O'; theta_T'] = J_nV theta_V'
/// for the object velocity and the torque finger's velocity, then eq. (2)
/// for the sliding velocities and their directions.
///
/// Singular configurations return WHAM_ERR_SINGULAR (out->rcond is still
/// filled, the velocities are not): the 4 x 4 matrix has rcond below
/// opt->rcond_min, or J_nV is not of full rank. J_nV is an n x 1 column, so
/// "full row rank" in the literal sense is impossible for n = 4; the
/// paper's condition is read as "J_nV has full (column) rank 1", i.e. the
/// velocity finger acts on at least one contact normal (see jnv_tol). With
/// J_nV = 0 the velocity finger would drive nothing and x_O' = 0 for every
/// theta_V', which is no manipulation.
/// Returns WHAM_ERR_INVALID_ARG when n != 4, an argument is NULL or
/// theta_v_dot is not finite. opt may be NULL (defaults).
wham_status wham_statics_fk(const wham_statics_problem *p, double theta_v_dot,
                            const wham_statics_options *opt, wham_statics_fk_result *out);

/// Sliding velocities v_t = G_t^T x_O' - J_t theta' (eq. 2) for any n, and
/// their directions with the rolling band of opt; xi may be NULL.
wham_status wham_statics_sliding(const wham_statics_problem *p, const double x_dot[3],
                                 const double theta_dot[2], const wham_statics_options *opt,
                                 double *v_t, int *xi);

/// A closed interval of torques of the torque-controlled finger, or the
/// empty set. lo and hi are 0 when empty, never lo > hi.
typedef struct wham_torque_range {
  bool empty;   ///< no torque satisfies the conditions
  double lo;    ///< smallest torque [N m] (valid when !empty)
  double hi;    ///< largest torque [N m] (valid when !empty)
} wham_torque_range;

/// The intersection of two ranges (empty when either is, or when they are disjoint).
wham_torque_range wham_torque_range_intersect(wham_torque_range a, wham_torque_range b);

/// How the torque range is computed.
typedef enum wham_statics_method {
  WHAM_STATICS_AUTO = 0,        ///< closed form when n = 3 or 4 and the system is nonsingular, else NLopt
  WHAM_STATICS_CLOSED_FORM = 1, ///< n = 4: f_n is affine in tau_T, the range an interval intersection;
                                ///< n = 3: eq. (5) fixes (f_n, tau_T), the range is that point or empty
  WHAM_STATICS_NLOPT = 2        ///< the linear programs of eq. (7) by NLopt's SLSQP, any n
} wham_statics_method;

/// The applicable torque range T(mu) at one set of friction coefficients.
typedef struct wham_statics_range_report {
  wham_torque_range range;                    ///< T(mu) intersected with [-tau_limit, tau_limit]
  wham_statics_method method;                 ///< the method actually used (never AUTO)
  double f_lo[WHAM_STATICS_MAX_CONTACTS];     ///< normal forces at tau = range.lo [N] (when !empty)
  double f_hi[WHAM_STATICS_MAX_CONTACTS];     ///< normal forces at tau = range.hi [N] (when !empty)
  double residual;                            ///< largest |residual| of eq. (5) over f_lo and f_hi [N, N m]
  int evaluations;                            ///< NLopt cost evaluations (0 for the closed form)
  double rcond;                               ///< rcond of the 4 x 4 equilibrium matrix (closed form), else 0
} wham_statics_range_report;

/// Eq. (7): tau_min and tau_max of the torque finger subject to eqs. (5),
/// (6) and |tau_T| <= tau_limit, with per-contact friction coefficients
/// mu[0..n-1] >= 0 and the directions p->xi. (The paper writes the cost
/// as tau_T^2; its intent, the ends of the interval, is the pair of linear
/// programs min tau_T and max tau_T, which is what is solved.)
///
/// An empty range is an outcome (rep->range.empty), not an error.
/// Returns WHAM_ERR_SINGULAR for the closed form with a singular equilibrium
/// matrix, WHAM_ERR_INVALID_ARG for the closed form with n not 3 or 4, or a bad
/// argument, WHAM_ERR_SOLVER / WHAM_ERR_LIMIT when NLopt fails, or stops
/// at a point that satisfies the constraints but disagrees between the two
/// programs. A rolling contact (xi = 0) carries no friction, as
/// eq. (3) with sgn(0) = 0 says.
wham_status wham_statics_torque_range(const wham_statics_problem *p, const double *mu,
                                      wham_statics_method method,
                                      const wham_statics_options *opt,
                                      wham_statics_range_report *rep);

/// Normal forces in equilibrium at a given torque.
typedef struct wham_statics_forces_report {
  double f[WHAM_STATICS_MAX_CONTACTS]; ///< normal forces [N]
  double residual;     ///< largest |residual| of eq. (5) [N, N m]
  double min_force;    ///< smallest f_i [N]
  bool compressive;    ///< every f_i >= f_min (within the feasibility tolerance)
  wham_statics_method method; ///< the method used
} wham_statics_forces_report;

/// The contact forces at torque tau. For n = 4 with a nonsingular
/// equilibrium matrix: the unique solution of eq. (5) (closed form, whatever
/// its signs). For n < 4, where eq. (5) has more rows than unknowns: the
/// least-squares solution, whatever the method asked for (reported as
/// CLOSED_FORM; the residual says whether tau is attainable). Otherwise,
/// through NLopt: the smallest-norm f >= f_min satisfying eq. (5), or the
/// closest point NLopt reaches when there is none (then compressive is
/// false). Returns WHAM_ERR_SINGULAR when the closed form is asked for with
/// n = 4 and the matrix is singular, WHAM_ERR_INVALID_ARG when it is asked
/// for with n > 4.
wham_status wham_statics_forces(const wham_statics_problem *p, const double *mu, double tau,
                                wham_statics_method method, const wham_statics_options *opt,
                                wham_statics_forces_report *rep);

/// Largest |residual| of eq. (5) for forces f and torque tau [N, N m].
double wham_statics_residual(const wham_statics_problem *p, const double *mu, const double *f,
                             double tau);

/// The velocity-controlled finger's joint torque that normal forces f hold in
/// equilibrium, its row of eq. (3): g_h[V] + sum_i (J_n[i,V] - mu_i xi_i
/// J_t[i,V]) f_i [N m]. The paper's velocity finger is ideal and never asks;
/// a real one must stay within its torque limit. NAN for a bad argument.
double wham_statics_velocity_torque(const wham_statics_problem *p, const double *mu,
                                    const double *f);

/// The ranges over the friction bounds [mu_min, mu_max].
typedef struct wham_statics_bounds_report {
  wham_torque_range mu_min;        ///< T(mu_min), every contact at mu_min
  wham_torque_range mu_max;        ///< T(mu_max), every contact at mu_max
  wham_torque_range intersection;  ///< eq. (8): T(mu_min) and T(mu_max)
  bool has_robust;                 ///< the robust range was asked for and computed
  wham_torque_range robust;        ///< torques valid for every per-contact mu_i in [mu_min, mu_max]
  bool robust_exact;               ///< the corners provably suffice (n = 4, the sign of det M constant
                                   ///< over the box); false: the robust range is the corner
                                   ///< intersection (n != 4) or conservatively empty (det M vanishes)
  bool intersection_wider;         ///< the two-endpoint intersection is strictly wider than the robust range
  int corners;                     ///< friction corners evaluated
  double residual;                 ///< largest equilibrium residual over every range computed [N, N m]
} wham_statics_bounds_report;

/// T(mu_min), T(mu_max), their intersection (eq. 8) and, when robust is
/// true, the robust range over all per-contact coefficients in
/// [mu_min, mu_max] (needs n <= WHAM_STATICS_MAX_ROBUST, else WHAM_ERR_LIMIT).
/// With mu_min = mu_max (Phase 1's nominal mu*) every field is T(mu*).
/// Every range is computed by `method` (AUTO: closed form where it applies).
///
/// Why corners suffice for n = 4. For a fixed tau, tau is in T(mu) iff the
/// unique f = M(mu)^-1 r(tau) has every f_j >= f_min. Column i of M depends
/// on mu_i alone and affinely, so by Cramer's rule f_j = N_j(mu) / D(mu)
/// with N_j and D = det M affine in each mu_i separately. Where D keeps its
/// sign, f_j is then a linear-fractional, hence monotone, function of each
/// mu_i with the others fixed, and the minimum of such a function over a
/// box is attained at a corner (move one coordinate at a time to the end
/// that does not increase it). So min over the box of f_j >= f_min iff it
/// holds at all 2^4 corners, for every tau: the robust range is the
/// intersection of the corner ranges. D is itself multilinear, so it keeps
/// its sign over the box iff it has the same strict sign at every corner;
/// when it does not, M(mu) is singular on a surface through the box. Near
/// it f = adj(M) r(tau) / det M grows like v (u^T r(tau)) / det M (v, u the
/// right and left null vectors), with opposite signs on the two sides, so
/// every tau but the one with u^T r(tau) = 0 fails at some mu in the box:
/// the robust range is reported empty (robust_exact false), which is exact
/// up to that single torque. For n != 4 the set of forces for a fixed tau is a
/// polytope whose shape depends on mu and no such argument holds; the
/// corner intersection is reported with robust_exact false (the tests
/// check it on interior grids).
wham_status wham_statics_friction_ranges(const wham_statics_problem *p, double mu_min,
                                         double mu_max, wham_statics_method method, bool robust,
                                         const wham_statics_options *opt,
                                         wham_statics_bounds_report *rep);

/// tau_static = tau_min + tau_margin, clipped to the range [N m]. Returns
/// WHAM_ERR_INFEASIBLE when the range is empty, WHAM_ERR_INVALID_ARG for a
/// non-finite margin or NULL.
wham_status wham_statics_tau_static(wham_torque_range range, double tau_margin, double *tau);

/// Condition 2 of Sec. III-B.1: one torque keeps the equilibrium both just
/// before and just after a contact transition. True when the ranges
/// intersect; *common (optional) receives the intersection.
bool wham_statics_transition_possible(wham_torque_range before, wham_torque_range after,
                                      wham_torque_range *common);

/// Fill a problem from a contact set of a scene at configuration q: the
/// matrices of wham_contact_matrices, gravity from the scene
/// (wham_scene_gravity_wrench, wham_scene_gravity_torques at q), the torque
/// finger's torque_limit and statics.f_min. Returns WHAM_ERR_INVALID_ARG when
/// a finger is missing or n is out of range.
wham_status wham_statics_problem_from_contacts(wham_statics_problem *p, const wham_scene *s,
                                               const wham_config *q, const wham_contact *c, int n,
                                               int vel_finger);

#ifdef __cplusplus
}
#endif
#endif
