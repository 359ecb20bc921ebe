#pragma once
/// Small iterative-solver building blocks of the coolant solver: preconditioned conjugate
/// gradients with a (possibly stale) factorisation as the preconditioner, and Anderson
/// acceleration of a fixed-point iteration.
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <deque>

#include "core/stop.hpp"

namespace pebsim::fluid {

/// Preconditioned CG for SPD A, warm-started from x. `precondition(r)` returns M^-1 r. Stops when
/// the true residual's largest entry is below abs_tol; returns the iterations used, or -1 when
/// max_iterations did not suffice (x then holds the last iterate). Throws pebsim::Interrupted on a
/// stop request (polled every iteration: one atomic load against O(n) work).
template <class Precondition>
int preconditioned_cg(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b,
                      Eigen::VectorXd& x, Precondition&& precondition, double abs_tol,
                      int max_iterations) {
  Eigen::VectorXd r = b - a * x;
  if (r.lpNorm<Eigen::Infinity>() <= abs_tol) return 0;
  Eigen::VectorXd z = precondition(r);
  Eigen::VectorXd p = z, q(x.size());
  double rz = r.dot(z);
  for (int it = 1; it <= max_iterations; ++it) {
    throw_if_stopped();
    q.noalias() = a * p;
    const double pq = p.dot(q);
    if (!(pq > 0.0)) return -1;
    const double alpha = rz / pq;
    x += alpha * p;
    r -= alpha * q;
    if (r.lpNorm<Eigen::Infinity>() <= abs_tol) {
      r = b - a * x;  // the recurrence drifts: confirm with the true residual
      if (r.lpNorm<Eigen::Infinity>() <= abs_tol) return it;
    }
    z = precondition(r);
    const double rz_new = r.dot(z);
    p = z + (rz_new / rz) * p;
    rz = rz_new;
  }
  return -1;
}

/// Right-preconditioned BiCGSTAB for A x = b, warm-started from x; stops when ||b - A x||_2 <=
/// rel_tol ||b||_2 (or abs_tol). Returns the iterations used, or -1 on breakdown or when
/// max_iterations did not suffice. Throws pebsim::Interrupted on a stop request.
template <class Precondition>
int preconditioned_bicgstab(const Eigen::SparseMatrix<double>& a, const Eigen::VectorXd& b,
                            Eigen::VectorXd& x, Precondition&& precondition, double rel_tol,
                            double abs_tol, int max_iterations) {
  Eigen::VectorXd r = b - a * x;
  const double target = std::max(rel_tol * b.norm(), abs_tol);
  if (r.norm() <= target) return 0;
  const Eigen::VectorXd r0 = r;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(x.size()), v = p, y, z, s, t;
  double rho = 1.0, alpha = 1.0, omega = 1.0;
  for (int it = 1; it <= max_iterations; ++it) {
    throw_if_stopped();
    const double rho_new = r0.dot(r);
    if (rho_new == 0.0) return -1;
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
    p = r + beta * (p - omega * v);
    y = precondition(p);
    v.noalias() = a * y;
    const double r0v = r0.dot(v);
    if (r0v == 0.0) return -1;
    alpha = rho / r0v;
    s = r - alpha * v;
    if (s.norm() <= target) {
      x += alpha * y;
      return it;
    }
    z = precondition(s);
    t.noalias() = a * z;
    const double tt = t.squaredNorm();
    if (tt == 0.0) return -1;
    omega = t.dot(s) / tt;
    x += alpha * y + omega * z;
    r = s - omega * t;
    if (r.norm() <= target) return it;
    if (omega == 0.0) return -1;
  }
  return -1;
}

/// Anderson acceleration (type II, depth m) of x <- g(x): given x_k and g_k = g(x_k), returns
/// x_{k+1}. Equivalent to GMRES on a linear fixed point; restarts its history on a bad step.
class AndersonMixer {
 public:
  explicit AndersonMixer(int depth = 6) : depth_(depth) {}
  void reset() { dg_.clear(), df_.clear(), have_last_ = false; }
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
    Eigen::VectorXd f = g - x;
    if (have_last_) {
      df_.push_back(f - f_last_);
      dg_.push_back(g - g_last_);
      if (static_cast<int>(df_.size()) > depth_) df_.pop_front(), dg_.pop_front();
    }
    f_last_ = f;
    g_last_ = g;
    have_last_ = true;
    const int m = static_cast<int>(df_.size());
    if (m == 0) return g;
    // Least squares min |f - dF gamma| by the (column-scaled, regularised) normal equations:
    // m is small, and n-long passes are what cost.
    Eigen::MatrixXd gram(m, m);
    Eigen::VectorXd proj(m), scale(m);
    for (int k = 0; k < m; ++k) {
      for (int l = 0; l <= k; ++l) gram(k, l) = gram(l, k) = df_[k].dot(df_[l]);
      proj[k] = df_[k].dot(f);
    }
    for (int k = 0; k < m; ++k) scale[k] = gram(k, k) > 0.0 ? 1.0 / std::sqrt(gram(k, k)) : 0.0;
    gram = scale.asDiagonal() * gram * scale.asDiagonal();
    gram.diagonal().array() += 1e-12;
    const Eigen::VectorXd gamma =
        scale.asDiagonal() * gram.ldlt().solve(scale.asDiagonal() * proj).eval();
    Eigen::VectorXd out = g;
    for (int k = 0; k < m; ++k) out -= gamma[k] * dg_[k];
    return out;
  }

 private:
  int depth_;
  std::deque<Eigen::VectorXd> dg_, df_;
  Eigen::VectorXd f_last_, g_last_;
  bool have_last_ = false;
};

}  // namespace pebsim::fluid
