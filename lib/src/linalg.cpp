// linalg.cpp: the only C++ file of libwham. It wraps the few dense operations
// wham needs from Eigen behind the C interface of linalg.h and turns every
// failure, including an exception, into a wham_status.
#include "linalg.h"

#include <Eigen/Dense>
#include <cmath>
#include <new>

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

extern "C" wham_status wham_linalg_solve(int n, const double *A, const double *b, double *x,
                                         double rcond_min, double *rcond) {
  if (n <= 0 || !A || !b || !x) return WHAM_ERR_INVALID_ARG;
  try {
    Eigen::Map<const RowMat> a(A, n, n);
    Eigen::Map<const Eigen::VectorXd> bb(b, n);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
    // rcond() of a rank-deficient LU estimates from a solve that zeroes the
    // missing pivots and can look well conditioned: report 0 instead.
    double rc = lu.isInvertible() ? lu.rcond() : 0.0;
    if (rcond) *rcond = rc;
    if (!(rc >= rcond_min) || !lu.isInvertible()) return WHAM_ERR_SINGULAR;
    Eigen::VectorXd sol = lu.solve(bb);
    if (!sol.allFinite()) return WHAM_ERR_NUMERIC;
    Eigen::Map<Eigen::VectorXd>(x, n) = sol;
    return WHAM_OK;
  } catch (const std::bad_alloc &) {
    return WHAM_ERR_NO_MEMORY;
  } catch (...) {
    return WHAM_ERR_SOLVER;
  }
}

extern "C" wham_status wham_linalg_singular_values(int m, int n, const double *A, double *s) {
  if (m <= 0 || n <= 0 || !A || !s) return WHAM_ERR_INVALID_ARG;
  try {
    Eigen::Map<const RowMat> a(A, m, n);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(a);
    Eigen::VectorXd sv = svd.singularValues();
    for (int i = 0; i < sv.size(); i++) s[i] = sv(i);
    return WHAM_OK;
  } catch (const std::bad_alloc &) {
    return WHAM_ERR_NO_MEMORY;
  } catch (...) {
    return WHAM_ERR_SOLVER;
  }
}

extern "C" int wham_linalg_rank(int m, int n, const double *A, double tol) {
  if (m <= 0 || n <= 0 || !A) return 0;
  try {
    Eigen::Map<const RowMat> a(A, m, n);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(a);
    Eigen::VectorXd sv = svd.singularValues();
    if (sv.size() == 0 || sv(0) == 0.0) return 0;
    int r = 0;
    for (int i = 0; i < sv.size(); i++)
      if (sv(i) > tol * sv(0)) r++;
    return r;
  } catch (...) {
    return -1;
  }
}

extern "C" wham_status wham_linalg_lstsq(int m, int n, const double *A, const double *b, double *x) {
  if (m <= 0 || n <= 0 || !A || !b || !x) return WHAM_ERR_INVALID_ARG;
  try {
    Eigen::Map<const RowMat> a(A, m, n);
    Eigen::Map<const Eigen::VectorXd> bb(b, m);
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(a);
    Eigen::VectorXd sol = cod.solve(bb);
    if (!sol.allFinite()) return WHAM_ERR_NUMERIC;
    Eigen::Map<Eigen::VectorXd>(x, n) = sol;
    return WHAM_OK;
  } catch (const std::bad_alloc &) {
    return WHAM_ERR_NO_MEMORY;
  } catch (...) {
    return WHAM_ERR_SOLVER;
  }
}

extern "C" wham_status wham_linalg_det(int n, const double *A, double *det) {
  if (n <= 0 || !A || !det) return WHAM_ERR_INVALID_ARG;
  try {
    Eigen::Map<const RowMat> a(A, n, n);
    double d = Eigen::PartialPivLU<Eigen::MatrixXd>(a).determinant();
    if (!std::isfinite(d)) return WHAM_ERR_NUMERIC;
    *det = d;
    return WHAM_OK;
  } catch (const std::bad_alloc &) {
    return WHAM_ERR_NO_MEMORY;
  } catch (...) {
    return WHAM_ERR_SOLVER;
  }
}
