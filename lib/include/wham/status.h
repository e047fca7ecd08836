/// @file status.h
/// Status codes shared by every wham module.
///
/// A library function returns a wham_status: 0 is success, a negative value
/// an error. What a solver or planner *found* (a ray, no path) is not a
/// status but an outcome in that module's report.
#ifndef WHAM_STATUS_H
#define WHAM_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/// Result of a library call.
typedef enum wham_status {
  WHAM_OK = 0,                 ///< success
  WHAM_ERR_INVALID_ARG = -1,   ///< an argument is NULL, out of range, NaN or of the wrong size
  WHAM_ERR_NO_MEMORY = -2,     ///< an allocation failed; nothing was changed
  WHAM_ERR_SINGULAR = -3,      ///< a matrix that must be invertible is not
  WHAM_ERR_IO = -4,            ///< a file could not be opened or read
  WHAM_ERR_PARSE = -5,         ///< input text is malformed (see the error's line)
  WHAM_ERR_INVALID_SCENE = -6, ///< a scene is well formed but breaks the contract
  WHAM_ERR_NUMERIC = -7,       ///< a computation produced a non-finite value
  WHAM_ERR_INFEASIBLE = -8,    ///< a constraint set has no solution
  WHAM_ERR_SOLVER = -9,        ///< an external solver (NLopt, KLU) failed
  WHAM_ERR_LIMIT = -10         ///< a fixed capacity (contacts, vertices) was exceeded
} wham_status;

/// A short, static, human-readable name of a status ("ok", "singular matrix", ...).
const char *wham_status_str(wham_status st);

#ifdef __cplusplus
}
#endif
#endif
