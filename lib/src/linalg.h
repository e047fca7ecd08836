/* linalg.h: the one wrapper around Eigen, behind a C interface (private).
 *
 * Matrices are dense, row-major, double. No Eigen type crosses this header;
 * errors come back as wham_status. */
#ifndef WHAM_LINALG_H
#define WHAM_LINALG_H

#include "wham/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Solve A x = b for square A (n x n) by LU with full pivoting. Returns
 * WHAM_ERR_SINGULAR when the reciprocal condition estimate is below rcond_min
 * (then x is untouched). *rcond (optional) receives the estimate. */
wham_status wham_linalg_solve(int n, const double *A, const double *b, double *x,
                              double rcond_min, double *rcond);

/* Singular values of an m x n matrix, largest first, into s (min(m,n)). */
wham_status wham_linalg_singular_values(int m, int n, const double *A, double *s);

/* Numerical rank of an m x n matrix: singular values above tol * s_max. */
int wham_linalg_rank(int m, int n, const double *A, double tol);

/* Least-squares / minimum-norm solution of A x = b (m x n) by complete
 * orthogonal decomposition. */
wham_status wham_linalg_lstsq(int m, int n, const double *A, const double *b, double *x);

/* Determinant of a square n x n matrix by LU with partial pivoting. */
wham_status wham_linalg_det(int n, const double *A, double *det);

#ifdef __cplusplus
}
#endif
#endif
